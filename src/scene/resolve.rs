//! From a parsed scene file to validated SI parameters, a motion and a shaper.

use super::SceneError;
use super::file::{MaterialFile, SceneFile};
use super::locate::locate_key;
use crate::model::{
    BeamModel, BeamParams, Damping, Drive, Gravity, HubParams, ModelKind, ModelParams, Servo,
};
pub use crate::motion::MotionSpec;
use crate::motion::{
    Corner, CurveShape, Limits, MotionError, MoveProfile, Signal, Sweep, check_limit,
};
use crate::shaping::{ShaperKind, ShaperOptions};

/// The beam's cross-section as drawn (and, with a material, as computed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Section {
    /// A strip: `width_m` along Y, `thickness_m` along X.
    Rectangle {
        /// m, along Y.
        width_m: f64,
        /// m, along X.
        thickness_m: f64,
    },
    /// A round rod.
    Circle {
        /// m.
        diameter_m: f64,
    },
}

/// Frequency or damping of a shaper: the model's own, or given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AutoOr {
    /// Taken from the model (mode 1 for the scene's drive, per axis).
    Auto,
    /// Given.
    Value(f64),
}

/// Per-axis or common shaping.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ShaperAxes {
    /// One shaper per axis from that axis' frequency.
    #[default]
    PerAxis,
    /// One shaper for both axes (from the X axis' frequency).
    Common,
}

/// The scene's shaper.
#[derive(Debug, Clone, PartialEq)]
pub struct ShaperChoice {
    /// None means unshaped.
    pub kind: Option<ShaperKind>,
    /// Design frequency.
    pub freq: AutoOr,
    /// Design damping.
    pub damping: AutoOr,
    /// Modes to shape (convolved).
    pub modes: usize,
    /// Per axis or common.
    pub axes: ShaperAxes,
    /// Controller period the impulse times are rounded to (s), if any.
    pub rounding_s: Option<f64>,
    /// SI for an uncertain payload: the tip masses [low, high] (kg) the beam
    /// may carry; the shaper covers the frequencies they produce.
    pub tip_mass_range_kg: Option<[f64; 2]>,
}

impl ShaperChoice {
    /// The shaper's name ("none" for an unshaped command).
    pub fn name(&self) -> String {
        self.kind
            .as_ref()
            .map(|k| k.name())
            .unwrap_or_else(|| "none".into())
    }
}

/// Camera and picture settings.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewSpec {
    /// Camera preset name.
    pub camera: String,
    /// Deflection scale in the picture.
    pub exaggeration: f64,
    /// Static tip deflection (m) for a still picture, if given.
    pub tip_deflection_m: Option<f64>,
}

/// A validated scene.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// Display name.
    pub name: String,
    /// What it shows.
    pub description: String,
    /// Model parameters.
    pub params: ModelParams,
    /// Cross-section for the picture.
    pub section: Section,
    /// The unshaped command.
    pub motion: MotionSpec,
    /// The shaper.
    pub shaper: ShaperChoice,
    /// Initial tip deflection in the first-mode shape [x, y] (m).
    pub initial_tip_m: [f64; 2],
    /// `beam.freq_error`: the true beam's frequencies over the design's,
    /// minus 1. `params` is the true beam; `design_params` the designed-for one.
    pub freq_error: f64,
    /// `beam.tip_mass` when `beam.true_tip_mass` is given: the payload the
    /// shaper is designed for, while `params` carries the true one. None
    /// when the two are the same.
    pub design_tip_mass_kg: Option<f64>,
    /// Simulated time (s).
    pub duration_s: f64,
    /// Fixed step (s).
    pub dt_s: f64,
    /// Output interval (s); the step when absent.
    pub output_dt_s: f64,
    /// Picture settings.
    pub view: ViewSpec,
}

impl Scene {
    /// The beam the shaper is designed for: `params` with the mistune of
    /// `freq_error` taken out (EI / (1 + e)²) and the nominal tip mass.
    pub fn design_params(&self) -> ModelParams {
        let mut p = self.params.clone();
        if let Some(m) = self.design_tip_mass_kg {
            p.beam.tip_mass_kg = m;
        }
        if self.freq_error != 0.0 {
            let s = (1.0 + self.freq_error) * (1.0 + self.freq_error);
            p.beam.ei_x_n_m2 /= s;
            p.beam.ei_y_n_m2 /= s;
        }
        p
    }
}

struct Ctx<'a> {
    text: &'a str,
    path: &'a str,
    overridden: bool,
    overrides: &'a [String],
}

impl Ctx<'_> {
    fn location(&self, key: &str) -> String {
        if self.overridden {
            let prefix = format!("{key}=");
            if self
                .overrides
                .iter()
                .any(|o| o.trim_start().starts_with(&prefix))
            {
                return "--set".to_string();
            }
        }
        match locate_key(self.text, key) {
            Some((l, c)) => format!("{}:{l}:{c}", self.path),
            None => self.path.to_string(),
        }
    }

    fn invalid(&self, key: &str, value: impl ToString, allowed: impl Into<String>) -> SceneError {
        SceneError::Invalid {
            location: self.location(key),
            key: key.to_string(),
            value: value.to_string(),
            allowed: allowed.into(),
        }
    }

    /// A motion planning error at its key.
    fn motion(&self, e: MotionError) -> SceneError {
        self.invalid(&e.key, e.value, e.allowed)
    }

    fn positive(&self, key: &str, v: Option<f64>, default: f64) -> Result<f64, SceneError> {
        let x = v.unwrap_or(default);
        if x.is_finite() && x > 0.0 {
            Ok(x)
        } else {
            Err(self.invalid(key, x, "a finite number > 0"))
        }
    }

    fn non_negative(&self, key: &str, v: Option<f64>, default: f64) -> Result<f64, SceneError> {
        let x = v.unwrap_or(default);
        if x.is_finite() && x >= 0.0 {
            Ok(x)
        } else {
            Err(self.invalid(key, x, "a finite number ≥ 0"))
        }
    }

    fn point(
        &self,
        key: &str,
        v: &Option<Vec<f64>>,
        default: [f64; 2],
    ) -> Result<[f64; 2], SceneError> {
        match v {
            None => Ok(default),
            Some(p) if p.len() == 2 && p.iter().all(|x| x.is_finite()) => Ok([p[0], p[1]]),
            Some(p) => Err(self.invalid(key, format!("{p:?}"), "two finite numbers [x, y] in m")),
        }
    }
}

/// Validates a parsed scene.
pub fn resolve(
    f: &SceneFile,
    text: &str,
    path: &str,
    overridden: bool,
    overrides: &[String],
) -> Result<Scene, SceneError> {
    let cx = Ctx {
        text,
        path,
        overridden,
        overrides,
    };
    let b = &f.beam;
    let length = cx.positive("beam.length", b.length, 0.45)?;
    let modes_raw = b.modes.unwrap_or(6);
    if !(1..=30).contains(&modes_raw) {
        return Err(cx.invalid("beam.modes", modes_raw, "an integer in 1..=30"));
    }
    let section = match &b.section {
        None => None,
        Some(s) => Some(match s.shape.as_str() {
            "rectangle" => Section::Rectangle {
                width_m: cx.positive("beam.section.width", s.width, f64::NAN)?,
                thickness_m: cx.positive("beam.section.thickness", s.thickness, f64::NAN)?,
            },
            "circle" => Section::Circle {
                diameter_m: cx.positive("beam.section.diameter", s.diameter, f64::NAN)?,
            },
            other => {
                return Err(cx.invalid("beam.section.shape", other, "\"rectangle\" or \"circle\""));
            }
        }),
    };
    let material = match &b.material {
        None => None,
        Some(MaterialFile::Named(n)) => Some(match n.as_str() {
            "steel" => (2.0e11, 7850.0),
            "aluminium" | "aluminum" => (6.9e10, 2700.0),
            other => {
                return Err(cx.invalid(
                    "beam.material",
                    other,
                    "\"steel\", \"aluminium\" or { youngs_modulus, density }",
                ));
            }
        }),
        Some(MaterialFile::Props {
            youngs_modulus,
            density,
        }) => Some((
            cx.positive("beam.material.youngs_modulus", Some(*youngs_modulus), 0.0)?,
            cx.positive("beam.material.density", Some(*density), 0.0)?,
        )),
    };
    let (ei_x, ei_y, rho) = match (material, section) {
        (Some((e, dens)), Some(sec)) => {
            for key in ["ei_x", "ei_y", "linear_density"] {
                let given = match key {
                    "ei_x" => b.ei_x.is_some(),
                    "ei_y" => b.ei_y.is_some(),
                    _ => b.linear_density.is_some(),
                };
                if given {
                    return Err(cx.invalid(
                        &format!("beam.{key}"),
                        "given",
                        "either beam.ei_x / ei_y / linear_density, or a section with a material, not both",
                    ));
                }
            }
            match sec {
                Section::Rectangle {
                    width_m: w,
                    thickness_m: t,
                } => (
                    e * w * t.powi(3) / 12.0,
                    e * t * w.powi(3) / 12.0,
                    dens * w * t,
                ),
                Section::Circle { diameter_m: d } => {
                    let i = std::f64::consts::PI * d.powi(4) / 64.0;
                    (e * i, e * i, dens * std::f64::consts::PI * d * d / 4.0)
                }
            }
        }
        (Some(_), None) => {
            return Err(cx.invalid(
                "beam.material",
                "given",
                "a material together with beam.section",
            ));
        }
        _ => {
            let ei_x = cx.positive("beam.ei_x", b.ei_x, 0.332714)?;
            // a strip's stiff direction follows its aspect ratio unless given
            let default_y = match section {
                Some(Section::Rectangle {
                    width_m,
                    thickness_m,
                }) => ei_x * (width_m / thickness_m).powi(2),
                _ => ei_x,
            };
            (
                ei_x,
                cx.positive("beam.ei_y", b.ei_y, default_y)?,
                cx.positive("beam.linear_density", b.linear_density, 0.2)?,
            )
        }
    };
    let section = section.unwrap_or(Section::Circle {
        diameter_m: length / 60.0,
    });
    let damping = match &b.damping {
        None => Damping::default(),
        Some(d) => {
            let given = [d.ratio.is_some(), d.ratios.is_some(), d.rayleigh.is_some()]
                .iter()
                .filter(|x| **x)
                .count();
            if given > 1 {
                return Err(cx.invalid(
                    "beam.damping",
                    "several forms",
                    "one of ratio, ratios or rayleigh",
                ));
            }
            if let Some(r) = &d.rayleigh {
                Damping::Rayleigh {
                    alpha_per_s: cx.non_negative(
                        "beam.damping.rayleigh.alpha",
                        Some(r.alpha),
                        0.0,
                    )?,
                    beta_s: cx.non_negative("beam.damping.rayleigh.beta", Some(r.beta), 0.0)?,
                }
            } else if let Some(list) = &d.ratios {
                if list.is_empty() {
                    return Err(cx.invalid("beam.damping.ratios", "[]", "at least one ratio ≥ 0"));
                }
                for &z in list {
                    cx.non_negative("beam.damping.ratios", Some(z), 0.0)?;
                }
                Damping::Ratios(list.clone())
            } else {
                Damping::Ratio(cx.non_negative("beam.damping.ratio", d.ratio, 0.0075)?)
            }
        }
    };
    let tip_mass = cx.non_negative("beam.tip_mass", b.tip_mass, 0.0)?;
    let true_tip_mass = match b.true_tip_mass {
        None => None,
        Some(m) => Some(cx.non_negative("beam.true_tip_mass", Some(m), 0.0)?),
    };
    let initial_tip_m = match &b.initial {
        None => [0.0; 2],
        Some(i) => [i.tip_x.unwrap_or(0.0), i.tip_y.unwrap_or(0.0)],
    };
    if initial_tip_m
        .iter()
        .any(|x| !x.is_finite() || x.abs() > 0.5 * length)
    {
        return Err(cx.invalid(
            "beam.initial",
            format!("{initial_tip_m:?}"),
            format!(
                "tip deflections within ±{:.3} m (half the length)",
                0.5 * length
            ),
        ));
    }

    let h = &f.hub;
    let mass = cx.positive("hub.mass", h.mass, 1.5)?;
    let mass_x = cx.positive("hub.mass_x", h.mass_x, mass)?;
    let mass_y = cx.positive("hub.mass_y", h.mass_y, mass)?;
    let drive = match h.drive.as_deref().unwrap_or("position") {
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
                    tip_rate_gain_n_s_per_m: sensor_gain(&cx, f, "tip")?,
                    root_rate_gain_n_s_m: sensor_gain(&cx, f, "root")? * root_surface_m(f),
                    lqr: lqr_weights(&cx, f)?,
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
    let disturbance = tip_impulse(&cx, f)?;
    let max_force_n = match h.max_force {
        None => None,
        Some(_) if !matches!(drive, Drive::Force { servo: Some(_) }) => {
            return Err(cx.invalid(
                "hub.max_force",
                "given",
                "an actuator limit only with hub.drive = \"force\" and a hub.servo",
            ));
        }
        Some(m) if m.is_finite() && m > 0.0 => Some(m),
        Some(m) => return Err(cx.invalid("hub.max_force", m, "a force > 0 in N")),
    };
    let control_rate_hz = match h.control_rate {
        None => None,
        Some(_) if !matches!(drive, Drive::Force { servo: Some(_) }) => {
            return Err(cx.invalid(
                "hub.control_rate",
                "given",
                "a controller rate only with hub.drive = \"force\" and a hub.servo",
            ));
        }
        Some(r) => Some(r),
    };

    let m = &f.model;
    let kind = match m.kind.as_deref().unwrap_or("planar") {
        "planar" => ModelKind::Planar,
        "spatial" => ModelKind::Spatial,
        other => return Err(cx.invalid("model.kind", other, "\"planar\" or \"spatial\"")),
    };
    let gravity = match m.gravity.as_deref().unwrap_or("off") {
        "off" => Gravity::Off,
        "hanging" => Gravity::Hanging,
        "upright" => Gravity::Upright,
        other => {
            return Err(cx.invalid(
                "model.gravity",
                other,
                "\"off\", \"hanging\" or \"upright\"",
            ));
        }
    };
    let nonlinear = m.nonlinear.unwrap_or(false);
    let nl_modes = m.nonlinear_modes.unwrap_or(3);
    if !(1..=6).contains(&nl_modes) {
        return Err(cx.invalid("model.nonlinear_modes", nl_modes, "an integer in 1..=6"));
    }
    let freq_error = f.beam.freq_error.unwrap_or(0.0);
    if !(-0.5..=1.0).contains(&freq_error) {
        return Err(cx.invalid(
            "beam.freq_error",
            freq_error,
            "a fraction from -0.5 to 1 (the true beam's frequencies 50 % under to 100 % over the design's)",
        ));
    }
    // the physics runs on the true beam; the shaper's design undoes this
    // (`Scene::design_params`)
    let true_scale = (1.0 + freq_error) * (1.0 + freq_error);
    let params = ModelParams {
        beam: BeamParams {
            length_m: length,
            linear_density_kg_m: rho,
            ei_x_n_m2: ei_x * true_scale,
            ei_y_n_m2: ei_y * true_scale,
            tip_mass_kg: true_tip_mass.unwrap_or(tip_mass),
            modes: modes_raw as usize,
            damping,
        },
        hub: HubParams {
            mass_x_kg: mass_x,
            mass_y_kg: mass_y,
            drive,
            max_force_n,
            control_rate_hz,
        },
        kind,
        gravity,
        nonlinear,
        nonlinear_modes: nl_modes as usize,
        disturbance,
    };
    params.validate().map_err(|e| model_error(&cx, e))?;

    let motion = resolve_motion(&cx, f)?;
    let shaper = resolve_shaper(&cx, f)?;

    let duration_s = cx.positive("sim.duration", f.sim.duration, 3.0)?;
    let dt_s = cx.positive("sim.dt", f.sim.dt, 0.001)?;
    // a controller's period must be a whole number of steps
    crate::model::beam_model::control_steps(params.hub.control_rate_hz, dt_s)
        .map_err(|e| model_error(&cx, e))?;
    if dt_s > duration_s {
        return Err(cx.invalid(
            "sim.dt",
            dt_s,
            format!("a step no longer than sim.duration = {duration_s} s"),
        ));
    }
    let trajectory = motion.build().map_err(|e| cx.motion(e))?;
    if let MotionSpec::Move { start_s, .. } = motion {
        // the model is exact for any step, but the output must resolve the move
        let md = trajectory.end_time_s() - start_s;
        let limit = md / 20.0;
        if dt_s > limit {
            return Err(cx.invalid(
                "sim.dt",
                dt_s,
                format!("a step of at most {limit:.3e} s (1/20 of the {md:.4} s move) so the move is resolved"),
            ));
        }
    }
    if duration_s / dt_s > 5.0e7 {
        return Err(cx.invalid(
            "sim.dt",
            dt_s,
            "a step giving at most 5e7 steps over sim.duration",
        ));
    }
    let output_dt_s = cx.positive("sim.output_dt", f.sim.output_dt, dt_s)?;
    if output_dt_s < dt_s * (1.0 - 1e-9) {
        return Err(cx.invalid(
            "sim.output_dt",
            output_dt_s,
            format!("at least sim.dt = {dt_s} s"),
        ));
    }

    let v = &f.view;
    let camera = v.camera.clone().unwrap_or_else(|| "iso".into());
    if !["iso", "front", "side", "top"].contains(&camera.as_str()) {
        return Err(cx.invalid("view.camera", &camera, "iso, front, side or top"));
    }
    let exaggeration = cx.positive("view.exaggeration", v.exaggeration, 1.0)?;
    if let Some(d) = v.tip_deflection
        && (!d.is_finite() || d.abs() > 0.5 * length)
    {
        return Err(cx.invalid(
            "view.tip_deflection",
            d,
            format!("a deflection within ±{:.3} m", 0.5 * length),
        ));
    }
    let scene = Scene {
        name: f.name.clone().unwrap_or_else(|| "untitled".into()),
        description: f.description.clone().unwrap_or_default(),
        params,
        section,
        motion,
        shaper,
        initial_tip_m,
        freq_error,
        design_tip_mass_kg: true_tip_mass.map(|_| tip_mass),
        duration_s,
        dt_s,
        output_dt_s,
        view: ViewSpec {
            camera,
            exaggeration,
            tip_deflection_m: v.tip_deflection,
        },
    };
    // the model itself refuses buckled beams; say so where the gravity is set
    BeamModel::new(&scene.params, scene.dt_s).map_err(|e| model_error(&cx, e))?;
    Ok(scene)
}

fn resolve_motion(cx: &Ctx, f: &SceneFile) -> Result<MotionSpec, SceneError> {
    let mo = &f.motion;
    let kind = mo.kind.as_deref().unwrap_or("hold");
    let from = cx.point("motion.from", &mo.from, [0.0, 0.0])?;
    let start_s = cx.non_negative("motion.start", mo.start, 0.0)?;
    let limit = |key: &str, v: Option<f64>| check_limit(key, v).map_err(|e| cx.motion(e));
    let limits = Limits {
        velocity: limit("motion.max_velocity", mo.max_velocity)?,
        acceleration: limit("motion.max_acceleration", mo.max_acceleration)?,
        jerk: limit("motion.max_jerk", mo.max_jerk)?,
    };
    let points = |key: &str| -> Result<Vec<[f64; 2]>, SceneError> {
        let list = mo
            .points
            .as_ref()
            .ok_or_else(|| cx.invalid(key, "missing", "a list of points [[x, y], ...] in m"))?;
        list.iter()
            .map(|p| match p.as_slice() {
                [x, y] => Ok([*x, *y]),
                _ => Err(cx.invalid(key, format!("{p:?}"), "points of two numbers [x, y] in m")),
            })
            .collect()
    };
    // keys that belong to other kinds are refused, so a typo'd kind does not go unnoticed
    let allowed: &[&str] = match kind {
        "hold" => &["from"],
        "move" => &[
            "from",
            "to",
            "duration",
            "profile",
            "start",
            "max_velocity",
            "max_acceleration",
            "max_jerk",
        ],
        "path" => &[
            "from",
            "points",
            "start",
            "max_velocity",
            "max_acceleration",
            "max_jerk",
            "corner",
        ],
        "drawn" => &[
            "from",
            "points",
            "start",
            "max_velocity",
            "max_acceleration",
        ],
        "circle" => &["from", "center", "radius", "duration", "laps", "start"],
        "figure8" => &["from", "center", "size", "duration", "laps", "start"],
        "chirp" => &[
            "from",
            "axis",
            "amplitude",
            "f0",
            "f1",
            "duration",
            "start",
            "sweep",
        ],
        "multisine" => &["from", "axis", "amplitude", "freqs", "duration", "start"],
        other => {
            return Err(cx.invalid(
                "motion.kind",
                other,
                "one of move, path, circle, figure8, drawn, chirp, multisine, hold",
            ));
        }
    };
    // (a kind switched by --set may leave the old kind's keys behind: allowed)
    let kind_overridden = cx.overridden
        && cx
            .overrides
            .iter()
            .any(|o| o.trim_start().starts_with("motion.kind="));
    for key in mo.given_keys() {
        if !kind_overridden && key != "kind" && !allowed.contains(&key) {
            return Err(cx.invalid(
                &format!("motion.{key}"),
                "given",
                format!("only {} with kind = \"{kind}\"", allowed.join(", ")),
            ));
        }
    }
    let axis = || match mo.axis.as_deref().unwrap_or("x") {
        "x" => Ok(0),
        "y" => Ok(1),
        other => Err(cx.invalid("motion.axis", other, "\"x\" or \"y\"")),
    };
    Ok(match kind {
        "hold" => MotionSpec::Hold { at_m: from },
        "move" => {
            let name = mo.profile.as_deref().unwrap_or("quintic");
            let profile = MoveProfile::parse(name).ok_or_else(|| {
                cx.invalid(
                    "motion.profile",
                    name,
                    "\"quintic\", \"cycloidal\", \"trapezoid\" or \"scurve\"",
                )
            })?;
            MotionSpec::Move {
                from_m: from,
                to_m: cx.point("motion.to", &mo.to, [0.05, 0.0])?,
                start_s,
                duration_s: mo.duration,
                profile,
                limits,
            }
        }
        "path" => {
            let corner = match &mo.corner {
                None => Corner::Stop,
                Some(toml::Value::String(s)) if s == "stop" => Corner::Stop,
                Some(toml::Value::Float(r)) => Corner::Blend(*r),
                Some(toml::Value::Integer(r)) => Corner::Blend(*r as f64),
                Some(other) => {
                    return Err(cx.invalid(
                        "motion.corner",
                        other,
                        "\"stop\" or a blend radius > 0 m",
                    ));
                }
            };
            MotionSpec::Path {
                points_m: points("motion.points")?,
                start_s,
                limits,
                corner,
            }
        }
        "drawn" => MotionSpec::Drawn {
            points_m: points("motion.points")?,
            start_s,
            limits,
        },
        "circle" | "figure8" => {
            let shape = if kind == "circle" {
                CurveShape::Circle {
                    radius_m: cx.positive("motion.radius", mo.radius, 0.05)?,
                }
            } else {
                let size = cx.point("motion.size", &mo.size, [0.1, 0.05])?;
                CurveShape::Figure8 { size_m: size }
            };
            MotionSpec::Curve {
                center_m: cx.point("motion.center", &mo.center, from)?,
                shape,
                lap_s: cx.positive(
                    "motion.duration",
                    mo.duration,
                    if kind == "circle" { 1.0 } else { 2.0 },
                )?,
                laps: cx.positive("motion.laps", mo.laps, 1.0)?,
                start_s,
            }
        }
        "chirp" | "multisine" => {
            let signal = if kind == "chirp" {
                let sweep = match mo.sweep.as_deref().unwrap_or("linear") {
                    "linear" => Sweep::Linear,
                    "exponential" => Sweep::Exponential,
                    other => {
                        return Err(cx.invalid(
                            "motion.sweep",
                            other,
                            "\"linear\" or \"exponential\"",
                        ));
                    }
                };
                Signal::Chirp {
                    f0_hz: cx.non_negative("motion.f0", mo.f0, 0.5)?,
                    f1_hz: cx.positive("motion.f1", mo.f1, 30.0)?,
                    sweep,
                }
            } else {
                Signal::Multisine {
                    freqs_hz: mo.freqs.clone().ok_or_else(|| {
                        cx.invalid("motion.freqs", "missing", "a list of frequencies in Hz")
                    })?,
                }
            };
            MotionSpec::Excitation {
                from_m: from,
                axis: axis()?,
                amplitude_m: cx.positive("motion.amplitude", mo.amplitude, 0.002)?,
                start_s,
                duration_s: cx.positive("motion.duration", mo.duration, 20.0)?,
                signal,
            }
        }
        _ => unreachable!("kinds checked above"),
    })
}

/// `[hub.controller]`'s beam-sensor gain for `sensor` ("tip": g_v in
/// N·s/m; "root": N·s per unit strain rate), 0 when the controller has no
/// such sensor.
fn sensor_gain(cx: &Ctx, f: &SceneFile, sensor: &str) -> Result<f64, SceneError> {
    let Some(c) = &f.hub.controller else {
        return Ok(0.0);
    };
    let chosen = c.sensor.as_deref().unwrap_or("tip");
    if !matches!(chosen, "tip" | "root") {
        return Err(cx.invalid(
            "hub.controller.sensor",
            chosen,
            "\"tip\" (the tip deflection's rate) or \"root\" (the root strain's rate)",
        ));
    }
    match c.kind.as_deref().unwrap_or("pd") {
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
                "the tip-rate gain g_v in N·s/m (control.md §2)"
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
            "\"pd\", \"pd+srf\" or \"lqr\"",
        )),
    }
}

/// How far the root strain gauge sits from the neutral axis (m): half the
/// section's thickness along X (half its diameter), 0 with no section.
fn root_surface_m(f: &SceneFile) -> f64 {
    let s = f.beam.section.as_ref();
    s.and_then(|t| t.thickness.or(t.diameter))
        .map_or(0.0, |t| 0.5 * t)
}

/// `[hub.controller]`'s LQR weights, when its kind is `lqr` (defaults: 1 per
/// mm² of hub error, 1 per 0.1 mJ of beam energy, 1 per 100 N²).
fn lqr_weights(cx: &Ctx, f: &SceneFile) -> Result<Option<crate::model::LqrWeights>, SceneError> {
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
        hub_per_m2: cx.non_negative("hub.controller.q_hub", c.q_hub, 1e6)?,
        beam_per_j: cx.non_negative("hub.controller.q_beam", c.q_beam, 1e4)?,
        force_per_n2: cx.positive("hub.controller.r_force", c.r_force, 1e-2)?,
    }))
}

/// `[disturbance]`: the knock at the tip, if any.
fn tip_impulse(cx: &Ctx, f: &SceneFile) -> Result<Option<crate::model::TipImpulse>, SceneError> {
    let Some(d) = &f.disturbance else {
        return Ok(None);
    };
    let allowed = "an impulse in N·s: a number (along X) or [x, y], each within ±100";
    let ok = |v: f64| v.is_finite() && v.abs() <= 100.0;
    let impulse_n_s = match &d.tip_impulse {
        None => return Err(cx.invalid("disturbance.tip_impulse", "missing", allowed)),
        Some(toml::Value::Float(x)) if ok(*x) => [*x, 0.0],
        Some(toml::Value::Integer(i)) if ok(*i as f64) => [*i as f64, 0.0],
        Some(toml::Value::Array(a)) if a.len() == 2 => {
            let num = |v: &toml::Value| v.as_float().or(v.as_integer().map(|i| i as f64));
            match (num(&a[0]), num(&a[1])) {
                (Some(x), Some(y)) if ok(x) && ok(y) => [x, y],
                _ => return Err(cx.invalid("disturbance.tip_impulse", format!("{a:?}"), allowed)),
            }
        }
        Some(other) => return Err(cx.invalid("disturbance.tip_impulse", other, allowed)),
    };
    let at_s = cx.non_negative("disturbance.at", d.at, 0.0)?;
    Ok(Some(crate::model::TipImpulse { impulse_n_s, at_s }))
}

fn auto_or(
    cx: &Ctx,
    key: &str,
    v: &Option<toml::Value>,
    lo: f64,
    hi: f64,
) -> Result<AutoOr, SceneError> {
    match v {
        None => Ok(AutoOr::Auto),
        Some(toml::Value::String(s)) if s == "auto" => Ok(AutoOr::Auto),
        Some(toml::Value::Float(x)) if x.is_finite() && *x >= lo && *x < hi => {
            Ok(AutoOr::Value(*x))
        }
        Some(toml::Value::Integer(i)) if (*i as f64) >= lo && (*i as f64) < hi => {
            Ok(AutoOr::Value(*i as f64))
        }
        Some(other) => Err(cx.invalid(key, other, format!("\"auto\" or a number in [{lo}, {hi})"))),
    }
}

fn resolve_shaper(cx: &Ctx, f: &SceneFile) -> Result<ShaperChoice, SceneError> {
    let s = &f.shaper;
    let order = s.order.unwrap_or(2);
    if !(0..=8).contains(&order) {
        return Err(cx.invalid("shaper.order", order, "an integer in 0..=8"));
    }
    let vtol = s.tolerance.unwrap_or(crate::shaping::EI_VTOL);
    if !(vtol.is_finite() && vtol > 0.0 && vtol <= 0.2) {
        return Err(cx.invalid(
            "shaper.tolerance",
            vtol,
            "a tolerable vibration in (0, 0.2]",
        ));
    }
    let negative = s.negative.unwrap_or(0.5);
    if !(negative.is_finite() && negative > 0.0 && negative <= 2.0) {
        return Err(cx.invalid(
            "shaper.negative",
            negative,
            "a negative-impulse magnitude in (0, 2]",
        ));
    }
    let si_range = match s.range.as_deref() {
        None => ShaperOptions::default().si_range,
        Some([lo, hi])
            if lo.is_finite() && hi.is_finite() && *lo > 0.0 && lo < hi && *hi <= 10.0 =>
        {
            [*lo, *hi]
        }
        Some(other) => {
            return Err(cx.invalid(
                "shaper.range",
                format!("{other:?}"),
                "[low, high], multiples of the design frequency with 0 < low < high ≤ 10",
            ));
        }
    };
    let opts = ShaperOptions {
        order: order as u32,
        vtol,
        negative,
        si_range,
    };
    let name = s.kind.as_deref().unwrap_or("none");
    let kind = match name {
        "none" => None,
        "custom" => {
            let times = s.times.clone().ok_or_else(|| {
                cx.invalid(
                    "shaper.times",
                    "missing",
                    "impulse times [0, ...] (s) for a custom shaper",
                )
            })?;
            let amps = s.amplitudes.clone().ok_or_else(|| {
                cx.invalid(
                    "shaper.amplitudes",
                    "missing",
                    "impulse amplitudes summing to 1 for a custom shaper",
                )
            })?;
            let list = crate::shaping::custom(&times, &amps).map_err(|e| match e {
                crate::shaping::ShaperError::Parameter {
                    name,
                    value,
                    allowed,
                } => cx.invalid(&format!("shaper.{name}"), value, allowed),
                other => cx.invalid("shaper.times", "given", other.to_string()),
            })?;
            Some(ShaperKind::Custom(list))
        }
        _ => Some(ShaperKind::parse(name, &opts).ok_or_else(|| {
            cx.invalid("shaper.kind", name, format!("none, {}", ShaperKind::NAMES))
        })?),
    };
    if kind
        .as_ref()
        .is_some_and(|k| !matches!(k, ShaperKind::Custom(_)))
        && (s.times.is_some() || s.amplitudes.is_some())
    {
        return Err(cx.invalid(
            "shaper.times",
            "given",
            "impulse lists only with kind = \"custom\"",
        ));
    }
    let freq = auto_or(cx, "shaper.freq", &s.freq, 1e-6, 1e6)?;
    let damping = auto_or(cx, "shaper.damping", &s.damping, 0.0, 1.0)?;
    let modes = s.modes.unwrap_or(1);
    if !(1..=f.beam.modes.unwrap_or(6).max(1)).contains(&modes) {
        return Err(cx.invalid("shaper.modes", modes, "an integer from 1 to beam.modes"));
    }
    let axes = match s.axes.as_deref().unwrap_or("per-axis") {
        "per-axis" => ShaperAxes::PerAxis,
        "common" => ShaperAxes::Common,
        other => return Err(cx.invalid("shaper.axes", other, "\"per-axis\" or \"common\"")),
    };
    let rounding_s = match s.rounding {
        None => None,
        Some(p) if p.is_finite() && p > 0.0 && p <= 0.1 => Some(p),
        Some(p) => {
            return Err(cx.invalid("shaper.rounding", p, "a controller period in (0, 0.1] s"));
        }
    };
    let tip_mass_range_kg = match s.tip_mass_range.as_deref() {
        None => None,
        Some(_) if !matches!(kind, Some(ShaperKind::Si { .. })) => {
            return Err(cx.invalid(
                "shaper.tip_mass_range",
                "given",
                "a payload range only with kind = \"si\"",
            ));
        }
        Some(_) if s.range.is_some() => {
            return Err(cx.invalid(
                "shaper.tip_mass_range",
                "given with shaper.range",
                "one of the two: the payload range sets the frequency range",
            ));
        }
        Some(_) if freq != AutoOr::Auto => {
            return Err(cx.invalid(
                "shaper.tip_mass_range",
                "given with shaper.freq",
                "shaper.freq = \"auto\": the payload range sets the frequencies",
            ));
        }
        Some([lo, hi]) if lo.is_finite() && hi.is_finite() && *lo >= 0.0 && lo < hi => {
            Some([*lo, *hi])
        }
        Some(other) => {
            return Err(cx.invalid(
                "shaper.tip_mass_range",
                format!("{other:?}"),
                "[low, high] tip masses in kg with 0 ≤ low < high",
            ));
        }
    };
    Ok(ShaperChoice {
        kind,
        freq,
        damping,
        modes: modes as usize,
        axes,
        rounding_s,
        tip_mass_range_kg,
    })
}

/// A model's refusal as a scene error, placed at the key it names (file,
/// line and column, or `--set`): a range at its own key, buckling at the
/// gravity setting.
fn model_error(cx: &Ctx, e: crate::model::error::ModelError) -> SceneError {
    use crate::model::error::ModelError;
    match e {
        ModelError::OutOfRange {
            key,
            value,
            allowed,
        } => cx.invalid(&key, value, allowed),
        other => SceneError::Model {
            location: cx.location("model.gravity"),
            message: other.to_string(),
        },
    }
}
