//! From a parsed scene file to validated SI parameters, a motion and a
//! shaper: the beam, hub and model here, the motion in `resolve_motion`, the
//! shaper in `resolve_shaper`, the controller and the knock in `resolve_hub`,
//! each refusal placed at its key through `context::Ctx`.

use super::context::Ctx;
use super::error::SceneError;
use super::file::SceneFile;
pub use super::resolve_beam::Section;
use super::resolve_beam::beam;
use super::resolve_hub::{disturbance, hub, ppf};
use super::resolve_motion::resolve_motion;
use super::resolve_shaper::resolve_shaper;
pub use super::resolve_shaper::{AutoOr, ShaperAxes, ShaperChoice};
use std::sync::Arc;

use super::camera_preset::CameraPreset;
use super::schema::{int_or_default, number_or_default, word_or_default};
use crate::model::galerkin::Galerkin;
use crate::model::{BeamModel, BeamParams, Drive, Gravity, ModelKind, ModelParams};
pub use crate::motion::MotionSpec;

/// Camera and picture settings.
#[derive(Debug, Clone, PartialEq)]
pub struct ViewSpec {
    /// Camera preset.
    pub camera: CameraPreset,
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
    /// Initial tip deflection [x, y] (m), in the shape `initial_shape`.
    pub initial_tip_deflection_m: [f64; 2],
    /// The initially bent beam's shape (`beam.initial.shape`).
    pub initial_shape: crate::model::InitialShape,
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
    /// The Galerkin matrices the loader built for `params`' beam.
    pub matrices: Matrices,
}

/// The Galerkin matrices the loader built when it checked the scene's model,
/// kept so that every model of this beam (the analysis, the physics threads,
/// the compare runs) shares them instead of building its own. A cache, not
/// part of what the scene says: it is ignored by `==`, and used only where
/// it fits the beam asked for ([`Galerkin::fits`]).
#[derive(Clone, Default)]
pub struct Matrices(Option<Arc<Galerkin>>);

impl PartialEq for Matrices {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

impl std::fmt::Debug for Matrices {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(if self.0.is_some() {
            "Matrices(built)"
        } else {
            "Matrices(none)"
        })
    }
}

impl Scene {
    /// The Galerkin matrices of the scene's beam, the loader's when they fit.
    pub fn galerkin(&self) -> Arc<Galerkin> {
        self.galerkin_for(&self.params)
    }

    /// The Galerkin matrices of `p`'s beam: the scene's own when they fit it
    /// (a mistuned design beam differs only in its rigidities), else new ones.
    pub fn galerkin_for(&self, p: &ModelParams) -> Arc<Galerkin> {
        match &self.matrices.0 {
            Some(g) if g.fits(p) => g.clone(),
            _ => Arc::new(Galerkin::of(p)),
        }
    }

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
    let bp = beam(&cx, f)?;
    let (length, ei_x, ei_y, tip_mass) = (bp.length_m, bp.ei_x_n_m2, bp.ei_y_n_m2, bp.tip_mass_kg);
    let true_tip_mass = bp.true_tip_mass_kg;
    let hub_params = hub(&cx, f)?;
    let (disturbance, tip_force) = disturbance(&cx, f)?;
    let (kind, gravity, nonlinear, nl_modes, freq_error) = model_form(&cx, f)?;
    // the physics runs on the true beam; the shaper's design undoes this
    // (`Scene::design_params`)
    let true_scale = (1.0 + freq_error) * (1.0 + freq_error);
    let mut params = ModelParams {
        beam: BeamParams {
            length_m: length,
            linear_density_kg_m: bp.linear_density_kg_m,
            ei_x_n_m2: ei_x * true_scale,
            ei_y_n_m2: ei_y * true_scale,
            tip_mass_kg: true_tip_mass.unwrap_or(tip_mass),
            torsion_gj_n_m2: bp.torsion_gj_n_m2 * true_scale,
            twist_inertia_kg_m: bp.twist_inertia_kg_m,
            modes: bp.modes,
            damping: bp.damping,
        },
        hub: hub_params,
        kind,
        gravity,
        nonlinear,
        nonlinear_modes: nl_modes,
        segments: segments_of(&cx, f)?,
        disturbance,
        tip_force,
        design_beam: None,
    };
    params.validate().map_err(|e| model_error(&cx, e))?;
    // the beam's matrices, built once here: the checks below, the scene's
    // model and everything that later models this beam share them
    let matrices = Arc::new(Galerkin::of(&params));
    let filter = ppf(&cx, f, || {
        // "auto": mode 1 of the nominal beam under the PD alone
        let mut nominal = params.clone();
        nominal.beam.ei_x_n_m2 = ei_x;
        nominal.beam.ei_y_n_m2 = ei_y;
        nominal.beam.tip_mass_kg = tip_mass;
        let poles = if matrices.fits(&nominal) {
            crate::model::feedback::closed_loop_poles_on(&nominal, &matrices)
        } else {
            crate::model::feedback::closed_loop_poles(&nominal)
        }
        .ok()??;
        poles
            .iter()
            .find(|p| p.label == "mode 1")
            .map(|p| p.freq_hz)
    })?;
    if let Drive::Force { servo: Some(s) } = &mut params.hub.drive {
        s.ppf = filter;
    }
    let motion = resolve_motion(&cx, f)?;
    let shaper = resolve_shaper(&cx, f)?;
    let (duration_s, dt_s, output_dt_s) = run_times(&cx, f, &motion, &params)?;
    let view = view_spec(&cx, f, length)?;
    let mut scene = Scene {
        name: f.name.clone().unwrap_or_else(|| "untitled".into()),
        description: f.description.clone().unwrap_or_default(),
        params,
        section: bp.section,
        motion,
        shaper,
        initial_tip_deflection_m: bp.initial_tip_deflection_m,
        initial_shape: bp.initial_shape,
        freq_error,
        design_tip_mass_kg: true_tip_mass.map(|_| tip_mass),
        duration_s,
        dt_s,
        output_dt_s,
        view,
        matrices: Matrices::default(),
    };
    // a controller is designed, as a shaper is, on the nominal beam
    if scene.freq_error != 0.0 || scene.design_tip_mass_kg.is_some() {
        scene.params.design_beam = Some(scene.design_params().beam);
    }
    // the model itself refuses buckled beams; say so where the gravity is set
    // (and validates the parameters with the filter in, once)
    let model =
        BeamModel::on(&scene.params, matrices, scene.dt_s).map_err(|e| model_error(&cx, e))?;
    scene.matrices = Matrices(Some(model.galerkin));
    Ok(scene)
}

/// `model.segments`: the exact model's links.
fn segments_of(cx: &Ctx, f: &SceneFile) -> Result<usize, SceneError> {
    use crate::model::params::SEGMENTS_RANGE;
    let n = int_or_default("model.segments", f.model.segments);
    let (lo, hi) = SEGMENTS_RANGE;
    if !(lo as i64..=hi as i64).contains(&n) {
        return Err(cx.invalid("model.segments", n, format!("an integer in {lo}..={hi}")));
    }
    Ok(n as usize)
}

/// `[model]` and `beam.freq_error`: the model's kind, gravity, whether it is
/// nonlinear and on how many modes, and the true beam's mistune.
fn model_form(
    cx: &Ctx,
    f: &SceneFile,
) -> Result<(ModelKind, Gravity, bool, usize, f64), SceneError> {
    let m = &f.model;
    let kind = match word_or_default("model.kind", m.kind.as_deref()) {
        "planar" => ModelKind::Planar,
        "spatial" => ModelKind::Spatial,
        "exact" => ModelKind::Exact,
        other => {
            return Err(cx.invalid("model.kind", other, "\"planar\", \"spatial\" or \"exact\""));
        }
    };
    let gravity = match word_or_default("model.gravity", m.gravity.as_deref()) {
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
    let nl_modes = int_or_default("model.nonlinear_modes", m.nonlinear_modes);
    if !(1..=6).contains(&nl_modes) {
        return Err(cx.invalid("model.nonlinear_modes", nl_modes, "an integer in 1..=6"));
    }
    let freq_error = number_or_default("beam.freq_error", f.beam.freq_error);
    if !(-0.5..=1.0).contains(&freq_error) {
        return Err(cx.invalid(
            "beam.freq_error",
            freq_error,
            "a fraction from -0.5 to 1 (the true beam's frequencies 50 % under to 100 % over the design's)",
        ));
    }
    Ok((kind, gravity, nonlinear, nl_modes as usize, freq_error))
}

/// `[sim]`: the run's length, step and output interval, checked against
/// the motion (the step resolves a move) and the controller (its period is
/// a whole number of steps).
fn run_times(
    cx: &Ctx,
    f: &SceneFile,
    motion: &MotionSpec,
    params: &ModelParams,
) -> Result<(f64, f64, f64), SceneError> {
    let duration_s = cx.number("sim.duration", f.sim.duration)?;
    let dt_s = cx.number("sim.dt", f.sim.dt)?;
    // a controller's period must be a whole number of steps
    crate::model::dense_core::control_steps(params.hub.control_rate_hz, dt_s)
        .map_err(|e| model_error(cx, e))?;
    if dt_s > duration_s {
        return Err(cx.invalid(
            "sim.dt",
            dt_s,
            format!("a step no longer than sim.duration = {duration_s} s"),
        ));
    }
    let trajectory = motion.build().map_err(|e| cx.motion(e))?;
    if let MotionSpec::Move { start_s, .. } = *motion {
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
    Ok((duration_s, dt_s, output_dt_s))
}

/// `[view]`: the camera, the exaggeration and a still picture's deflection.
fn view_spec(cx: &Ctx, f: &SceneFile, length: f64) -> Result<ViewSpec, SceneError> {
    let v = &f.view;
    let camera = match v.camera.as_deref() {
        None => CameraPreset::default(),
        Some(name) => CameraPreset::parse(name)
            .ok_or_else(|| cx.invalid("view.camera", name, CameraPreset::NAMES.join(", ")))?,
    };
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
    Ok(ViewSpec {
        camera,
        exaggeration,
        tip_deflection_m: v.tip_deflection,
    })
}

/// A model's refusal as a scene error, placed at the key it names (file,
/// line and column, or `--set`): a range at its own key, buckling at the
/// gravity setting.
fn model_error(cx: &Ctx, e: crate::model::error::ModelError) -> SceneError {
    use crate::model::error::ModelError;
    match e {
        ModelError::OutOfRange {
            param,
            value,
            allowed,
        } => cx.invalid(super::param_keys::model_key(param), value, allowed),
        other => SceneError::Model {
            location: cx.location("model.gravity"),
            message: other.to_string(),
        },
    }
}
