//! The exact beam inside a [`BeamModel`]: its step, outputs and centerline
//! where the Galerkin axes would give theirs, and on a force-driven hub its
//! controller. The axes stay built beside it (the linear analysis, modes
//! and shaper design read them); only the exact beam is stepped.

use super::beam::ExactBeam;
use crate::model::beam_model::BeamModel;
use crate::model::error::ModelError;
use crate::model::io::{HubInput, Outputs};

impl BeamModel {
    /// The exact beam, when this is one (`model.kind = "exact"`).
    pub fn exact(&self) -> Option<&ExactBeam> {
        self.exact.as_deref()
    }

    /// Back to a straight beam at rest; a free hub where `input` puts it,
    /// its controller restarted there.
    pub(crate) fn reset_exact(&mut self, input: HubInput) {
        let Some(e) = self.exact.as_deref_mut() else {
            return;
        };
        e.reset();
        e.place_hub(input.pos_m, input.vel_m_s);
        if let Some(c) = self.exact_loop.as_deref_mut() {
            c.reset(|a, x| e.plant_state(a, x));
        }
    }

    /// One step of the exact beam to `next`, with the scene's knock and tip
    /// force on the same clock as the other models; on a force-driven hub,
    /// its controller's force sampled now and held, with the external force.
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
        let now = self.input;
        if let Some(e) = self.exact.as_deref_mut() {
            if let Some(d) = knock {
                e.apply_tip_impulse(d.impulse_n_s)?;
            }
            match self.exact_loop.as_deref_mut() {
                Some(c) => {
                    let command = [0, 1].map(|a| (now.pos_m[a], now.vel_m_s[a]));
                    let f = c.force_n(command, |a, x| e.plant_state(a, x));
                    let hub = [0, 1].map(|a| f[a] + 0.5 * (now.force_n[a] + next.force_n[a]));
                    e.step_free(t, hub, force)?;
                }
                None => e.step(t, now.acc_m_s2, next.acc_m_s2, force)?,
            }
        }
        self.input = *next;
        self.time_s += dt;
        Ok(())
    }

    /// The outputs of the exact beam: the hub at its command (or, free, where
    /// it is), the tip from the chain (its shortening along the axis in the
    /// third entry).
    pub(crate) fn exact_outputs(&self, e: &ExactBeam) -> Outputs {
        let (hub_m, hub_vel_m_s) = match &e.hub {
            Some(h) => (h.pos_m, h.vel_m_s),
            None => (self.input.pos_m, self.input.vel_m_s),
        };
        let (hub_force_n, saturated_steps) = match (&e.hub, self.exact_loop.as_deref()) {
            (Some(h), Some(c)) => (h.force_n, c.saturated_steps),
            _ => ([0.0; 2], 0),
        };
        Outputs {
            time_s: self.time_s,
            hub_m,
            hub_vel_m_s,
            tip_deflection_m: e.tip_deflection_m(),
            kinetic_j: e.kinetic_j(),
            potential_j: e.potential_j(),
            dissipated_j: e.dissipated_j,
            work_j: e.work_j,
            hub_force_n,
            saturated_steps,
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
