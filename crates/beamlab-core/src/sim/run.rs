//! A headless run of a scene: its `Stepper` to the scene's duration and the
//! samples it records (the CSV rows of docs/formats.md).

use super::command::{scene_trajectory, shape, shaper_impulses};
use super::error::RunError;
use super::stepper::Stepper;
pub use super::stepper::{initial_model, to_input};
use crate::motion::{Shaped, Trajectory};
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

/// Runs the scene with its own shaper to its duration.
pub fn run_scene(scene: &Scene) -> Result<RunResult, RunError> {
    run_with(scene, &shaper_impulses(scene)?)
}

/// Runs the scene with the given per-axis impulses (the scene's shaper ignored).
pub fn run_with(scene: &Scene, impulses: &[Vec<Impulse>; 2]) -> Result<RunResult, RunError> {
    let shaped: Shaped<Box<dyn Trajectory>> = shape(scene_trajectory(scene)?, impulses);
    let mut stepper = Stepper::new(scene, shaped)?;
    let steps = super::stepper::steps_in(scene.duration_s, scene.dt_s);
    let every = super::stepper::steps_in(scene.output_dt_s, scene.dt_s).max(1);
    let mut samples = Vec::with_capacity(steps / every + 1);
    stepper.run(steps, every, |s, _| -> Result<(), RunError> {
        let (o, t) = (s.model().outputs(), s.time_s());
        samples.push(Sample {
            t_s: t,
            cmd_m: s.command().inner.sample(t).pos_m,
            ref_m: s.command().sample(t).pos_m,
            hub_m: o.hub_m,
            tip_deflection_m: o.tip_deflection_m,
            energy_j: [o.kinetic_j, o.potential_j, o.dissipated_j, o.work_j],
            hub_force_n: o.hub_force_n,
            saturated_steps: o.saturated_steps,
        });
        Ok(())
    })?;
    let shaped = stepper.command();
    Ok(RunResult {
        samples,
        command_start_s: scene.motion.start_s(),
        command_unshaped_end_s: shaped.inner.end_time_s(),
        command_end_s: shaped.end_time_s(),
        impulses: impulses.clone(),
        step_s: scene.dt_s,
    })
}
