//! What a beam model takes and gives each step: the hub's input and the
//! model's outputs, the same for every model family.

use super::linear_axis::AxisInput;

/// The hub input at one instant: command kinematics and external force, per axis.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct HubInput {
    /// Command position [x, y] (m).
    pub pos_m: [f64; 2],
    /// Command velocity (m/s).
    pub vel_m_s: [f64; 2],
    /// Command acceleration (m/s²).
    pub acc_m_s2: [f64; 2],
    /// External hub force (N), force drive only.
    pub force_n: [f64; 2],
}

impl HubInput {
    /// One direction's share (0 = X, 1 = Y).
    pub(crate) fn axis(&self, i: usize) -> AxisInput {
        AxisInput {
            pos_m: self.pos_m[i],
            vel_m_s: self.vel_m_s[i],
            acc_m_s2: self.acc_m_s2[i],
            force_n: self.force_n[i],
        }
    }
}

/// What the model reports after each step.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Outputs {
    /// Simulated time (s).
    pub time_s: f64,
    /// Hub position [x, y] (m).
    pub hub_m: [f64; 2],
    /// Hub velocity (m/s).
    pub hub_vel_m_s: [f64; 2],
    /// Tip deflection relative to the hub along X, Y and the beam axis (m).
    pub tip_deflection_m: [f64; 3],
    /// Kinetic energy (J): relative to the hub for the position drive.
    pub kinetic_j: f64,
    /// Elastic and gravity potential energy (J).
    pub potential_j: f64,
    /// Energy dissipated by damping so far (J).
    pub dissipated_j: f64,
    /// Work done by the drive so far (J).
    pub work_j: f64,
    /// The force on the hub now [x, y] (N), force drive.
    pub hub_force_n: [f64; 2],
    /// Steps so far in which the actuator was at its limit (`hub.max_force`).
    pub saturated_steps: u64,
}
