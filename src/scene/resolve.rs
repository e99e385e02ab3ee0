//! From a parsed scene file to validated SI parameters, a motion and a
//! shaper: the beam, hub and model here, the motion in `resolve_motion`, the
//! shaper in `resolve_shaper`, the controller and the knock in `resolve_hub`,
//! each refusal placed at its key through `context::Ctx`.

use super::SceneError;
use super::context::Ctx;
use super::file::{MaterialFile, SceneFile};
use super::resolve_hub::{disturbance, lqr_weights, observer, ppf, root_surface_m, sensor_gain};
use super::resolve_motion::resolve_motion;
use super::resolve_shaper::resolve_shaper;
pub use super::resolve_shaper::{AutoOr, ShaperAxes, ShaperChoice};
use crate::model::{
    BeamModel, BeamParams, Damping, Drive, Gravity, HubParams, ModelKind, ModelParams, Servo,
};
pub use crate::motion::MotionSpec;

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
        p.design_beam = None;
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
    let length = cx.number("beam.length", b.length)?;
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
            let ei_x = cx.number("beam.ei_x", b.ei_x)?;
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
                cx.number("beam.linear_density", b.linear_density)?,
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
                Damping::Ratio(cx.number("beam.damping.ratio", d.ratio)?)
            }
        }
    };
    let tip_mass = cx.number("beam.tip_mass", b.tip_mass)?;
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
    let mass = cx.number("hub.mass", h.mass)?;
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
                    // PPF's filter is tuned below, on the beam
                    ppf: None,
                    observer: observer(&cx, f)?,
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
    let (disturbance, tip_force) = disturbance(&cx, f)?;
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
    let mut params = ModelParams {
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
        tip_force,
        design_beam: None,
    };
    params.validate().map_err(|e| model_error(&cx, e))?;
    let filter = ppf(&cx, f, || {
        // "auto": mode 1 of the nominal beam under the PD alone
        let mut nominal = params.clone();
        nominal.beam.ei_x_n_m2 = ei_x;
        nominal.beam.ei_y_n_m2 = ei_y;
        nominal.beam.tip_mass_kg = tip_mass;
        let poles = crate::model::feedback::closed_loop_poles(&nominal).ok()??;
        poles
            .iter()
            .find(|p| p.label == "mode 1")
            .map(|p| p.freq_hz)
    })?;
    if let Drive::Force { servo: Some(s) } = &mut params.hub.drive {
        s.ppf = filter;
    }
    params.validate().map_err(|e| model_error(&cx, e))?;

    let motion = resolve_motion(&cx, f)?;
    let shaper = resolve_shaper(&cx, f)?;

    let duration_s = cx.number("sim.duration", f.sim.duration)?;
    let dt_s = cx.number("sim.dt", f.sim.dt)?;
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
    let exaggeration = cx.number("view.exaggeration", v.exaggeration)?;
    if let Some(d) = v.tip_deflection
        && (!d.is_finite() || d.abs() > 0.5 * length)
    {
        return Err(cx.invalid(
            "view.tip_deflection",
            d,
            format!("a deflection within ±{:.3} m", 0.5 * length),
        ));
    }
    let mut scene = Scene {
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
    // a controller is designed, as a shaper is, on the nominal beam
    if scene.freq_error != 0.0 || scene.design_tip_mass_kg.is_some() {
        scene.params.design_beam = Some(scene.design_params().beam);
    }
    // the model itself refuses buckled beams; say so where the gravity is set
    BeamModel::new(&scene.params, scene.dt_s).map_err(|e| model_error(&cx, e))?;
    Ok(scene)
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
