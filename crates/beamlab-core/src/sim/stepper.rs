//! The one stepping loop: a model, the command its hub follows, and the
//! clock of fixed steps. Every run steps through it: `run` (the CSV rows),
//! the sandbox's physics thread (which may hand it a jogged command
//! instead), the headless frames and the virtual experiments.
//!
//! The model starts at rest where the command starts (with the scene's
//! initial deflection, `run::initial_model`); step k ends at t₀ + k·dt and
//! takes the command sampled there, so every caller sees the same states at
//! the same times.

use crate::model::{BeamModel, HubInput, InitialShape, ModelError};
use crate::motion::{Kinematics, Trajectory};
use crate::scene::resolve::Scene;

/// The model's hub input for a command sample.
pub fn to_input(k: Kinematics) -> HubInput {
    HubInput {
        pos_m: k.pos_m,
        vel_m_s: k.vel_m_s,
        acc_m_s2: k.acc_m_s2,
        force_n: [0.0; 2],
    }
}

/// The number of steps of `dt_s` in `t_s` (its index on the fixed step's
/// grid, rounded: a time read back from `k · dt` lands on k again). The
/// one place a time becomes a step count.
pub fn steps_in(t_s: f64, dt_s: f64) -> usize {
    (t_s / dt_s).round() as usize
}

/// Builds a model for the scene with its initial deflection and the hub at
/// the command's start, on the scene's matrices (`Scene::galerkin`).
pub fn initial_model(scene: &Scene, first: &Kinematics) -> Result<BeamModel, ModelError> {
    scene.params.validate()?;
    let mut model = BeamModel::on(&scene.params, scene.galerkin(), scene.dt_s)?;
    model.reset(0.0, to_input(*first));
    let tip_m = scene.initial_tip_deflection_m;
    match scene.initial_shape {
        InitialShape::FirstMode => {
            for axis in 0..model.axes.len() {
                if tip_m[axis] != 0.0 {
                    model.set_initial_tip(axis, tip_m[axis]);
                }
            }
        }
        InitialShape::TipLoad if tip_m != [0.0; 2] => {
            model.pull_tip(tip_m)?;
        }
        InitialShape::TipLoad => {}
    }
    Ok(model)
}

/// A model stepping under a command at a fixed step.
pub struct Stepper<C: Trajectory> {
    model: BeamModel,
    command: C,
    t0_s: f64,
    dt_s: f64,
    step: usize,
}

impl<C: Trajectory> Stepper<C> {
    /// The scene's model at rest where `command` starts at t = 0.
    pub fn new(scene: &Scene, command: C) -> Result<Self, ModelError> {
        Self::starting_at(scene, command, 0.0)
    }

    /// The same, starting at `t0_s` (a replayed record's first sample).
    pub fn starting_at(scene: &Scene, command: C, t0_s: f64) -> Result<Self, ModelError> {
        let model = initial_model(scene, &command.sample(t0_s))?;
        Ok(Self {
            model,
            command,
            t0_s,
            dt_s: scene.dt_s,
            step: 0,
        })
    }

    /// The model as it is now.
    pub fn model(&self) -> &BeamModel {
        &self.model
    }

    /// The model, to knock it or set its state.
    pub fn model_mut(&mut self) -> &mut BeamModel {
        &mut self.model
    }

    /// The command the hub follows.
    pub fn command(&self) -> &C {
        &self.command
    }

    /// Steps taken.
    pub fn steps(&self) -> usize {
        self.step
    }

    /// The time now (s).
    pub fn time_s(&self) -> f64 {
        self.time_at(self.step)
    }

    /// The time step `k` ends at (s).
    pub fn time_at(&self, k: usize) -> f64 {
        self.t0_s + k as f64 * self.dt_s
    }

    /// One step under the command at its end; returns the new time.
    pub fn step(&mut self) -> Result<f64, ModelError> {
        let t = self.time_at(self.step + 1);
        let input = self.command.sample(t);
        self.step_under(input)
    }

    /// One step under `input` instead of the command (the sandbox's jog, a
    /// command sampled by the caller); returns the new time.
    pub fn step_under(&mut self, input: Kinematics) -> Result<f64, ModelError> {
        self.model.step(&to_input(input))?;
        self.step += 1;
        Ok(self.time_s())
    }

    /// Steps until `last` steps are taken, calling `sample(self, k)` now and
    /// after every step k that is a multiple of `every` (the output interval).
    pub fn run<E: From<ModelError>>(
        &mut self,
        last: usize,
        every: usize,
        mut sample: impl FnMut(&Self, usize) -> Result<(), E>,
    ) -> Result<(), E> {
        let every = every.max(1);
        if self.step.is_multiple_of(every) {
            sample(self, self.step)?;
        }
        while self.step < last {
            self.step()?;
            if self.step.is_multiple_of(every) {
                sample(self, self.step)?;
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::{Move, Profile};

    #[test]
    fn it_steps_as_the_model_does_by_hand_and_samples_on_the_interval() {
        let (_, scene) = crate::scene::edit::SceneDoc::open(
            &std::path::Path::new(crate::REPO_DIR).join("scenes/seed-1d-beam.toml"),
        )
        .unwrap();
        let mv = Move {
            from_m: [0.0; 2],
            to_m: [0.05, 0.0],
            start_s: 0.01,
            duration_s: 0.1,
            profile: Profile::Quintic,
        };
        let mut by_hand = initial_model(&scene, &mv.sample(0.0)).unwrap();
        let mut stepper = Stepper::new(&scene, mv).unwrap();
        let mut seen = Vec::new();
        stepper
            .run(200, 50, |s, k| -> Result<(), ModelError> {
                seen.push((k, s.time_s(), s.model().outputs().tip_deflection_m[0]));
                Ok(())
            })
            .unwrap();
        let mut want = vec![(0, 0.0, 0.0)];
        for k in 1..=200 {
            let t = k as f64 * scene.dt_s;
            by_hand.step(&to_input(mv.sample(t))).unwrap();
            if k % 50 == 0 {
                want.push((k, t, by_hand.outputs().tip_deflection_m[0]));
            }
        }
        assert_eq!(seen, want);
        assert_eq!(stepper.steps(), 200);
        assert!(seen[4].2 != 0.0, "the move bent the beam");
    }
}
