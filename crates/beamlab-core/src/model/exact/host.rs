//! The exact beam inside a [`BeamModel`]: its step, outputs and centerline
//! where the Galerkin axes would give theirs. The axes stay built beside it
//! (the linear analysis, modes and shaper design read them); only the exact
//! beam is stepped.

use super::beam::ExactBeam;
use crate::model::beam_model::BeamModel;
use crate::model::error::ModelError;
use crate::model::io::{HubInput, Outputs};

impl BeamModel {
    /// The exact beam, when this is one (`model.kind = "exact"`).
    pub fn exact(&self) -> Option<&ExactBeam> {
        self.exact.as_deref()
    }

    /// One step of the exact beam to `next`, with the scene's knock and tip
    /// force on the same clock as the other models.
    pub(crate) fn step_exact(&mut self, next: &HubInput) -> Result<(), ModelError> {
        let (dt, t) = (self.dt_s, self.time_s);
        let knock = self
            .params
            .disturbance
            .filter(|d| d.at_s >= t - 1e-9 * dt && d.at_s < t + dt * (1.0 - 1e-9));
        let force = match self.params.tip_force {
            Some(f) if f.from_s < t + dt * (1.0 - 1e-9) => f.force_n,
            _ => [0.0; 2],
        };
        let start = self.input.acc_m_s2;
        if let Some(e) = self.exact.as_deref_mut() {
            if let Some(d) = knock {
                e.apply_tip_impulse(d.impulse_n_s)?;
            }
            e.step(t, start, next.acc_m_s2, force)?;
        }
        self.input = *next;
        self.time_s += dt;
        Ok(())
    }

    /// The outputs of the exact beam: the hub at its command, the tip from
    /// the chain (its shortening along the axis in the third entry).
    pub(crate) fn exact_outputs(&self, e: &ExactBeam) -> Outputs {
        Outputs {
            time_s: self.time_s,
            hub_m: self.input.pos_m,
            hub_vel_m_s: self.input.vel_m_s,
            tip_deflection_m: e.tip_deflection_m(),
            kinetic_j: e.kinetic_j(),
            potential_j: e.potential_j(),
            dissipated_j: e.dissipated_j,
            work_j: e.work_j,
            ..Default::default()
        }
    }

    /// The drawn centerline: the exact field on the drawn chain's nodes,
    /// flipped along the axis for a hanging beam.
    pub(crate) fn exact_centerline(&self, e: &ExactBeam, out: &mut Vec<[f64; 3]>) {
        e.centerline_into(out, None);
        let sign = self.params.gravity.axis_sign();
        for p in out.iter_mut() {
            p[2] *= sign;
        }
    }
}
