//! What drives one bending direction over a step: the hub's command and an
//! external force, shared by the kinematic and the force-driven cores.

/// The input to one direction over a step end point.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct AxisInput {
    /// Hub command position (m).
    pub pos_m: f64,
    /// Hub command velocity (m/s).
    pub vel_m_s: f64,
    /// Hub command acceleration (m/s²).
    pub acc_m_s2: f64,
    /// External force on the hub (N), force drive only.
    pub force_n: f64,
}
