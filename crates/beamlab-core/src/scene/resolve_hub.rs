//! `[hub.controller]` and `[disturbance]` resolved: the feedback's sensor
//! gains and LQR weights (docs/control.md), and the knock at the tip.

use super::context::Ctx;
use super::error::SceneError;
use super::file::SceneFile;
use super::schema::{int_or_default, word_or_default};

/// `[hub.controller]`'s beam-sensor gain for `sensor` ("tip": g_v in
/// N·s/m; "root": N·s per unit strain rate), 0 when the controller has no
/// such sensor.
pub(crate) fn sensor_gain(cx: &Ctx, f: &SceneFile, sensor: &str) -> Result<f64, SceneError> {
    let Some(c) = &f.hub.controller else {
        return Ok(0.0);
    };
    let chosen = word_or_default("hub.controller.sensor", c.sensor.as_deref());
    if !matches!(chosen, "tip" | "root") {
        return Err(cx.invalid(
            "hub.controller.sensor",
            chosen,
            "\"tip\" (the tip deflection's rate) or \"root\" (the root strain's rate)",
        ));
    }
    match word_or_default("hub.controller.kind", c.kind.as_deref()) {
        // PPF's gain is its own (`ppf`)
        "ppf" => Ok(0.0),
        "pd" | "lqr" => {
            if c.gain.is_some() {
                return Err(cx.invalid(
                    "hub.controller.gain",
                    "given",
                    "a beam-sensor gain only with kind = \"pd+srf\"",
                ));
            }
            Ok(0.0)
        }
        "pd+srf" if chosen != sensor => Ok(0.0),
        "pd+srf" if sensor == "root" && root_surface_m(f) == 0.0 => Err(cx.invalid(
            "hub.controller.sensor",
            "root",
            "a root strain gauge needs beam.section's thickness (or diameter): the strain is its half times the curvature",
        )),
        "pd+srf" => {
            let allowed = if sensor == "tip" {
                "the tip-rate gain g_v in N·s/m (docs/control.md §2)"
            } else {
                "the root strain-rate gain in N·s (per unit strain rate)"
            };
            let g = c
                .gain
                .ok_or_else(|| cx.invalid("hub.controller.gain", "missing", allowed))?;
            if g.is_finite() && g.abs() <= 1e9 {
                Ok(g)
            } else {
                Err(cx.invalid("hub.controller.gain", g, "a finite gain within ±1e9"))
            }
        }
        other => Err(cx.invalid(
            "hub.controller.kind",
            other,
            "\"pd\", \"pd+srf\", \"ppf\" or \"lqr\"",
        )),
    }
}

/// How far the root strain gauge sits from the neutral axis (m): half the
/// section's thickness along X (half its diameter), 0 with no section.
pub(crate) fn root_surface_m(f: &SceneFile) -> f64 {
    let s = f.beam.section.as_ref();
    s.and_then(|t| t.thickness.or(t.diameter))
        .map_or(0.0, |t| 0.5 * t)
}

/// `[hub.controller]`'s LQR weights, when its kind is `lqr` (defaults: 1 per
/// mm² of hub error, 1 per 0.1 mJ of beam energy, 1 per 100 N²).
pub(crate) fn lqr_weights(
    cx: &Ctx,
    f: &SceneFile,
) -> Result<Option<crate::model::LqrWeights>, SceneError> {
    let Some(c) = &f.hub.controller else {
        return Ok(None);
    };
    let weights = [
        ("q_hub", c.q_hub),
        ("q_beam", c.q_beam),
        ("r_force", c.r_force),
    ];
    if c.kind.as_deref() != Some("lqr") {
        if let Some((k, _)) = weights.iter().find(|(_, v)| v.is_some()) {
            return Err(cx.invalid(
                &format!("hub.controller.{k}"),
                "given",
                "LQR weights only with kind = \"lqr\"",
            ));
        }
        return Ok(None);
    }
    Ok(Some(crate::model::LqrWeights {
        hub_per_m2: cx.number("hub.controller.q_hub", c.q_hub)?,
        beam_per_j: cx.number("hub.controller.q_beam", c.q_beam)?,
        force_per_n2: cx.number("hub.controller.r_force", c.r_force)?,
    }))
}

/// `[disturbance]`: the knock at the tip and the step force on it, each if
/// given (at least one must be), both at `at`.
pub(crate) fn disturbance(
    cx: &Ctx,
    f: &SceneFile,
) -> Result<
    (
        Option<crate::model::TipImpulse>,
        Option<crate::model::TipForce>,
    ),
    SceneError,
> {
    let Some(d) = &f.disturbance else {
        return Ok((None, None));
    };
    if d.tip_impulse.is_none() && d.tip_force.is_none() {
        return Err(cx.invalid(
            "disturbance.tip_impulse",
            "missing",
            "a knock (tip_impulse, N·s) or a step force (tip_force, N) at the tip",
        ));
    }
    let at_s = cx.number("disturbance.at", d.at)?;
    let knock = match &d.tip_impulse {
        None => None,
        Some(v) => Some(crate::model::TipImpulse {
            impulse_n_s: pair(cx, "disturbance.tip_impulse", v, "an impulse in N·s")?,
            at_s,
        }),
    };
    let force = match &d.tip_force {
        None => None,
        Some(v) => Some(crate::model::TipForce {
            force_n: pair(cx, "disturbance.tip_force", v, "a force in N")?,
            from_s: at_s,
        }),
    };
    Ok((knock, force))
}

/// A number (along X) or [x, y], each within ±100, for `key`.
fn pair(cx: &Ctx, key: &str, v: &toml::Value, what: &str) -> Result<[f64; 2], SceneError> {
    let allowed = format!("{what}: a number (along X) or [x, y], each within ±100");
    let ok = |v: f64| v.is_finite() && v.abs() <= 100.0;
    let num = |v: &toml::Value| v.as_float().or(v.as_integer().map(|i| i as f64));
    match v {
        toml::Value::Array(a) if a.len() == 2 => match (num(&a[0]), num(&a[1])) {
            (Some(x), Some(y)) if ok(x) && ok(y) => Ok([x, y]),
            _ => Err(cx.invalid(key, format!("{a:?}"), allowed)),
        },
        other => match num(other) {
            Some(x) if ok(x) => Ok([x, 0.0]),
            _ => Err(cx.invalid(key, other, allowed)),
        },
    }
}

/// `[hub.controller]`'s PPF filter, when its kind is `ppf`: `freq` (Hz, or
/// "auto": `mode1_hz`, mode 1 of the loop under the PD alone), `damping`
/// (default 0.3, a common first tuning) and `gain` (N/m, required).
pub(crate) fn ppf(
    cx: &Ctx,
    f: &SceneFile,
    mode1_hz: impl FnOnce() -> Option<f64>,
) -> Result<Option<crate::model::Ppf>, SceneError> {
    let Some(c) = &f.hub.controller else {
        return Ok(None);
    };
    let is_ppf = c.kind.as_deref() == Some("ppf");
    if !is_ppf {
        if c.freq.is_some() || c.damping.is_some() {
            let key = if c.freq.is_some() { "freq" } else { "damping" };
            return Err(cx.invalid(
                &format!("hub.controller.{key}"),
                "given",
                "a filter frequency and damping only with kind = \"ppf\"",
            ));
        }
        return Ok(None);
    }
    if c.sensor.as_deref().is_some_and(|s| s != "tip") {
        return Err(cx.invalid(
            "hub.controller.sensor",
            c.sensor.as_deref().unwrap_or_default(),
            "\"tip\": PPF reads the tip's deflection",
        ));
    }
    let allowed_freq =
        "a filter frequency in Hz from 0.01 to 10000, or \"auto\" (mode 1 under the PD)";
    let freq_hz = match &c.freq {
        None => mode1_hz(),
        Some(toml::Value::String(s)) if s == "auto" => mode1_hz(),
        Some(v) => match v.as_float().or(v.as_integer().map(|i| i as f64)) {
            Some(x) if (0.01..=1e4).contains(&x) => Some(x),
            _ => return Err(cx.invalid("hub.controller.freq", v, allowed_freq)),
        },
    }
    .ok_or_else(|| {
        cx.invalid(
            "hub.controller.freq",
            "auto",
            "a number: the loop under the PD has no oscillating beam mode to tune to",
        )
    })?;
    let damping_ratio = cx.number("hub.controller.damping", c.damping)?;
    let gain_n_per_m = match c.gain {
        Some(g) if g.is_finite() && g.abs() <= 1e9 => g,
        Some(g) => {
            return Err(cx.invalid("hub.controller.gain", g, "a finite gain within ±1e9 N/m"));
        }
        None => {
            return Err(cx.invalid(
                "hub.controller.gain",
                "missing",
                "PPF's gain in N/m: hub force per metre of the filter's output",
            ));
        }
    };
    Ok(Some(crate::model::Ppf {
        freq_hz,
        damping_ratio,
        gain_n_per_m,
    }))
}

/// `[hub.controller]`'s observer, when its kind is `lqr` and `observer =
/// "kalman"`: the beam sensor (`sensor`, default the tip), the densities
/// the design assumes (unknown force 0.1 N/√Hz, hub encoder 1 µm/√Hz, tip
/// 1 µm/√Hz, root strain 10⁻⁸/√Hz: about the same deflection of mode 1)
/// and whether the run adds that noise.
pub(crate) fn observer(
    cx: &Ctx,
    f: &SceneFile,
) -> Result<Option<crate::model::Observer>, SceneError> {
    let Some(c) = &f.hub.controller else {
        return Ok(None);
    };
    let wants = match c.observer.as_deref() {
        None | Some("none") => false,
        Some("kalman") => true,
        Some(other) => {
            return Err(cx.invalid(
                "hub.controller.observer",
                other,
                "\"kalman\" (LQR on a steady-state Kalman estimate) or \"none\" (on the true state)",
            ));
        }
    };
    let keys = [
        ("force_noise", c.force_noise.is_some()),
        ("hub_noise", c.hub_noise.is_some()),
        ("sensor_noise", c.sensor_noise.is_some()),
        ("noise", c.noise.is_some()),
        ("seed", c.seed.is_some()),
    ];
    let lqr = c.kind.as_deref() == Some("lqr");
    if wants && !lqr {
        return Err(cx.invalid(
            "hub.controller.observer",
            "kalman",
            "an observer only with kind = \"lqr\"",
        ));
    }
    if !wants {
        if let Some((k, _)) = keys.iter().find(|(_, given)| *given) {
            return Err(cx.invalid(
                &format!("hub.controller.{k}"),
                "given",
                "observer settings only with observer = \"kalman\"",
            ));
        }
        if lqr && c.sensor.is_some() {
            return Err(cx.invalid(
                "hub.controller.sensor",
                c.sensor.as_deref().unwrap_or_default(),
                "a beam sensor for LQR only with observer = \"kalman\" (without one LQR reads the whole state)",
            ));
        }
        return Ok(None);
    }
    let sensor = match word_or_default("hub.controller.sensor", c.sensor.as_deref()) {
        "root" if root_surface_m(f) == 0.0 => {
            return Err(cx.invalid(
                "hub.controller.sensor",
                "root",
                "a root strain gauge needs beam.section's thickness (or diameter): the strain is its half times the curvature",
            ));
        }
        "root" => crate::model::BeamSensor::Root {
            surface_m: root_surface_m(f),
        },
        _ => crate::model::BeamSensor::Tip,
    };
    let default_sensor = match sensor {
        crate::model::BeamSensor::Tip => 1e-6,
        crate::model::BeamSensor::Root { .. } => 1e-8,
    };
    let density = |key: &str, v: Option<f64>, default: f64| -> Result<f64, SceneError> {
        let x = v.unwrap_or(default);
        if x.is_finite() && x > 0.0 && x <= 1e3 {
            Ok(x)
        } else {
            Err(cx.invalid(key, x, "a noise density > 0 (and at most 1000) per √Hz: the design needs some noise to weigh"))
        }
    };
    Ok(Some(crate::model::Observer {
        sensor,
        force_noise_n_per_rt_hz: density("hub.controller.force_noise", c.force_noise, 0.1)?,
        hub_noise_m_per_rt_hz: density("hub.controller.hub_noise", c.hub_noise, 1e-6)?,
        sensor_noise_per_rt_hz: density(
            "hub.controller.sensor_noise",
            c.sensor_noise,
            default_sensor,
        )?,
        noisy: c.noise.unwrap_or(false),
        seed: c
            .seed
            .unwrap_or(int_or_default("hub.controller.seed", None).unsigned_abs()),
    }))
}

/// `[hub]`: the masses, the drive, the servo and its controller (PPF's
/// filter tuned later, on the beam), the actuator's limit and rate.
pub(crate) fn hub(cx: &Ctx, f: &SceneFile) -> Result<crate::model::HubParams, SceneError> {
    use crate::model::{Drive, Servo};
    let h = &f.hub;
    let mass = cx.number("hub.mass", h.mass)?;
    let mass_x = cx.positive("hub.mass_x", h.mass_x, mass)?;
    let mass_y = cx.positive("hub.mass_y", h.mass_y, mass)?;
    let drive = match word_or_default("hub.drive", h.drive.as_deref()) {
        "position" => {
            if h.servo.is_some() {
                return Err(cx.invalid(
                    "hub.servo",
                    "given",
                    "a servo only with hub.drive = \"force\"",
                ));
            }
            Drive::Position
        }
        "force" => Drive::Force {
            servo: match &h.servo {
                None => None,
                Some(s) => Some(Servo {
                    kp_n_per_m: cx.non_negative("hub.servo.kp", Some(s.kp), 0.0)?,
                    kd_n_s_per_m: cx.non_negative("hub.servo.kd", Some(s.kd), 0.0)?,
                    tip_rate_gain_n_s_per_m: sensor_gain(cx, f, "tip")?,
                    root_rate_gain_n_s_m: sensor_gain(cx, f, "root")? * root_surface_m(f),
                    lqr: lqr_weights(cx, f)?,
                    // PPF's filter is tuned below, on the beam
                    ppf: None,
                    observer: observer(cx, f)?,
                }),
            },
        },
        other => return Err(cx.invalid("hub.drive", other, "\"position\" or \"force\"")),
    };
    if h.controller.is_some() && !matches!(drive, Drive::Force { servo: Some(_) }) {
        return Err(cx.invalid(
            "hub.controller",
            "given",
            "a controller only with hub.drive = \"force\" and a hub.servo (its PD part)",
        ));
    }
    // a limit and a rate belong to a servo's force
    let has_servo = matches!(drive, Drive::Force { servo: Some(_) });
    let servo_only = |key: &str, v: Option<f64>, what: &str| -> Result<Option<f64>, SceneError> {
        match v {
            None => Ok(None),
            Some(_) if !has_servo => Err(cx.invalid(
                key,
                "given",
                format!("{what} only with hub.drive = \"force\" and a hub.servo"),
            )),
            Some(x) => Ok(Some(x)),
        }
    };
    let max_force_n = match servo_only("hub.max_force", h.max_force, "an actuator limit")? {
        Some(m) if !(m.is_finite() && m > 0.0) => {
            return Err(cx.invalid("hub.max_force", m, "a force > 0 in N"));
        }
        m => m,
    };
    let control_rate_hz = servo_only("hub.control_rate", h.control_rate, "a controller rate")?;
    Ok(crate::model::HubParams {
        mass_x_kg: mass_x,
        mass_y_kg: mass_y,
        drive,
        max_force_n,
        control_rate_hz,
    })
}
