//! A headless run of a scene: the command, the shaper, the stepping loop, the
//! samples (the CSV rows of interface.md) and the summary metrics of shaping.md §5.

use crate::model::frequencies::natural_modes;
use crate::model::{BeamModel, HubInput, ModelError};
use crate::motion::{Hold, Kinematics, Move, Shaped, Trajectory};
use crate::scene::resolve::{AutoOr, MotionSpec, Scene, ShaperAxes};
use crate::shaping::{Impulse, ShaperError, convolve};

/// One output sample.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Sample {
    /// s
    pub t_s: f64,
    /// Unshaped command (m).
    pub cmd_m: [f64; 2],
    /// Shaped command that drives the hub (m).
    pub ref_m: [f64; 2],
    /// Hub position (m).
    pub hub_m: [f64; 2],
    /// Tip deflection x, y, axial (m).
    pub defl_m: [f64; 3],
    /// Kinetic, potential, dissipated energy and work (J).
    pub energy_j: [f64; 4],
}

/// A finished run with its metrics.
#[derive(Debug, Clone, PartialEq)]
pub struct RunResult {
    /// Samples at the output interval.
    pub samples: Vec<Sample>,
    /// Time the shaped command ends (s).
    pub command_end_s: f64,
    /// Delay the shaper adds (s).
    pub delay_s: f64,
    /// Max |tip deflection| (planar magnitude) over the residual window (m).
    pub residual_m: f64,
    /// Max |tip deflection| over the whole run (m).
    pub peak_m: f64,
    /// Time from the command start until the deflection stays inside the band (s).
    pub settling_s: Option<f64>,
    /// Impulses per axis.
    pub impulses: [Vec<Impulse>; 2],
}

/// Why a run could not be done.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The model refused the parameters or diverged.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The shaper could not be designed.
    #[error(transparent)]
    Shaper(#[from] ShaperError),
}

/// The unshaped command of a scene.
pub fn scene_trajectory(scene: &Scene) -> Box<dyn Trajectory> {
    match scene.motion {
        MotionSpec::Hold { at_m } => Box::new(Hold { at_m }),
        MotionSpec::Move {
            from_m,
            to_m,
            start_s,
            duration_s,
            profile,
        } => Box::new(Move {
            from_m,
            to_m,
            start_s,
            duration_s,
            profile,
        }),
    }
}

/// The impulses the scene's shaper applies to each axis (a single unit impulse when unshaped).
pub fn shaper_impulses(scene: &Scene) -> Result<[Vec<Impulse>; 2], RunError> {
    let unit = vec![Impulse {
        t_s: 0.0,
        amplitude: 1.0,
    }];
    let Some(kind) = scene.shaper.kind else {
        return Ok([unit.clone(), unit]);
    };
    let modes = natural_modes(&scene.params)?;
    let design_axis = |axis: usize| -> Result<Vec<Impulse>, RunError> {
        let am = &modes[axis.min(modes.len() - 1)];
        let mut out = unit.clone();
        for k in 0..scene.shaper.modes.min(am.modes.len()) {
            let m = am.modes[k];
            // a given frequency applies to mode 1; higher modes scale with the model
            let f = match scene.shaper.freq {
                AutoOr::Auto => m.freq_hz,
                AutoOr::Value(v) => v * m.freq_hz / am.modes[0].freq_hz,
            };
            let z = match scene.shaper.damping {
                AutoOr::Auto => m.damping_ratio.min(0.39),
                AutoOr::Value(v) => v,
            };
            out = convolve(&out, &kind.design(f, z)?);
        }
        Ok(out)
    };
    let x = design_axis(0)?;
    let y = match scene.shaper.axes {
        ShaperAxes::Common => x.clone(),
        ShaperAxes::PerAxis => design_axis(1)?,
    };
    Ok([x, y])
}

fn to_input(k: Kinematics) -> HubInput {
    HubInput {
        pos_m: k.pos_m,
        vel_m_s: k.vel_m_s,
        acc_m_s2: k.acc_m_s2,
        force_n: [0.0; 2],
    }
}

/// Builds a model for the scene with its initial deflection and the hub at the command's start.
pub fn initial_model(scene: &Scene, first: &Kinematics) -> Result<BeamModel, ModelError> {
    let mut model = BeamModel::new(&scene.params, scene.dt_s)?;
    model.reset(0.0, to_input(*first));
    for axis in 0..model.axes.len() {
        let tip = scene.initial_tip_m[axis];
        if tip != 0.0 {
            // first-mode shape: φ₁(L) = 2
            model.set_galerkin_state(axis, &[tip / 2.0], &[]);
        }
    }
    Ok(model)
}

/// The scene's command convolved with its shaper, per axis.
pub fn shaped_command(scene: &Scene) -> Result<Shaped<Box<dyn Trajectory>>, RunError> {
    let impulses = shaper_impulses(scene)?;
    Ok(Shaped {
        inner: scene_trajectory(scene),
        impulses: [
            impulses[0].iter().map(|i| (i.amplitude, i.t_s)).collect(),
            impulses[1].iter().map(|i| (i.amplitude, i.t_s)).collect(),
        ],
    })
}

/// Runs the scene to its duration.
pub fn run_scene(scene: &Scene) -> Result<RunResult, RunError> {
    let impulses = shaper_impulses(scene)?;
    let shaped = shaped_command(scene)?;
    let first = shaped.sample(0.0);
    let mut model = initial_model(scene, &first)?;
    let steps = (scene.duration_s / scene.dt_s).round() as usize;
    let every = ((scene.output_dt_s / scene.dt_s).round() as usize).max(1);
    let mut samples = Vec::with_capacity(steps / every + 1);
    let record = |model: &BeamModel, t: f64, samples: &mut Vec<Sample>| {
        let o = model.outputs();
        samples.push(Sample {
            t_s: t,
            cmd_m: shaped.inner.sample(t).pos_m,
            ref_m: shaped.sample(t).pos_m,
            hub_m: o.hub_m,
            defl_m: o.tip_deflection_m,
            energy_j: [o.kinetic_j, o.potential_j, o.dissipated_j, o.work_j],
        });
    };
    record(&model, 0.0, &mut samples);
    for k in 1..=steps {
        let t = k as f64 * scene.dt_s;
        model.step(&to_input(shaped.sample(t)))?;
        if k % every == 0 {
            record(&model, t, &mut samples);
        }
    }
    let delay_s = impulses
        .iter()
        .map(|v| crate::shaping::duration_s(v))
        .fold(0.0, f64::max);
    let command_end_s = shaped.end_time_s();
    let mag = |s: &Sample| s.defl_m[0].hypot(s.defl_m[1]);
    let f1 = natural_modes(&scene.params)?
        .first()
        .and_then(|m| m.modes.first().map(|x| x.freq_hz))
        .unwrap_or(1.0);
    let window = (5.0 / f1).max(1.0);
    let residual_m = samples
        .iter()
        .filter(|s| s.t_s >= command_end_s && s.t_s <= command_end_s + window)
        .map(mag)
        .fold(0.0, f64::max);
    let peak_m = samples.iter().map(mag).fold(0.0, f64::max);
    let band = 0.05 * peak_m;
    let start = match scene.motion {
        MotionSpec::Move { start_s, .. } => start_s,
        MotionSpec::Hold { .. } => 0.0,
    };
    let settling_s = samples
        .iter()
        .rposition(|s| mag(s) > band)
        .and_then(|i| samples.get(i + 1))
        .map(|s| s.t_s - start);
    Ok(RunResult {
        samples,
        command_end_s,
        delay_s,
        residual_m,
        peak_m,
        settling_s,
        impulses,
    })
}
