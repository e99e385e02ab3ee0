//! A headless run of a scene: the stepping loop at the scene's fixed dt and
//! the samples it records (the CSV rows of interface.md).

use super::command::{scene_trajectory, shape, shaper_impulses};
use super::error::RunError;
use crate::model::{BeamModel, HubInput, ModelError};
use crate::motion::{Kinematics, Shaped, Trajectory};
use crate::scene::resolve::Scene;
use crate::shaping::Impulse;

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
    pub tip_deflection_m: [f64; 3],
    /// Kinetic, potential, dissipated energy and work (J).
    pub energy_j: [f64; 4],
    /// The force on the hub [x, y] (N), force drive.
    pub hub_force_n: [f64; 2],
    /// Steps so far at the actuator's limit (`hub.max_force`).
    pub saturated_steps: u64,
}

/// A finished run: its samples and what shaped it.
#[derive(Debug, Clone, PartialEq)]
pub struct RunResult {
    /// Samples at the output interval.
    pub samples: Vec<Sample>,
    /// When the unshaped command begins (s).
    pub command_start_s: f64,
    /// When the unshaped command ends (s).
    pub command_unshaped_end_s: f64,
    /// Time the shaped command ends (s).
    pub command_end_s: f64,
    /// Impulses per axis.
    pub impulses: [Vec<Impulse>; 2],
    /// The simulation's step (s).
    pub step_s: f64,
}

/// The model's hub input for a command sample.
pub fn to_input(k: Kinematics) -> HubInput {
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

/// Runs the scene with its own shaper to its duration.
pub fn run_scene(scene: &Scene) -> Result<RunResult, RunError> {
    run_with(scene, &shaper_impulses(scene)?)
}

/// Runs the scene with the given per-axis impulses (the scene's shaper ignored).
pub fn run_with(scene: &Scene, impulses: &[Vec<Impulse>; 2]) -> Result<RunResult, RunError> {
    let shaped: Shaped<Box<dyn Trajectory>> = shape(scene_trajectory(scene)?, impulses);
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
            tip_deflection_m: o.tip_deflection_m,
            energy_j: [o.kinetic_j, o.potential_j, o.dissipated_j, o.work_j],
            hub_force_n: o.hub_force_n,
            saturated_steps: o.saturated_steps,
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
    Ok(RunResult {
        samples,
        command_start_s: scene.motion.start_s(),
        command_unshaped_end_s: shaped.inner.end_time_s(),
        command_end_s: shaped.end_time_s(),
        impulses: impulses.clone(),
        step_s: scene.dt_s,
    })
}
