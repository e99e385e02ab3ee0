//! Where a scene file writes each model parameter and motion field: the one
//! map from the model's and the motion's typed names (`model::Param`,
//! `motion::MotionField`) to scene keys, so their refusals land at file:line
//! of the key they concern.

use crate::model::Param;
use crate::motion::MotionField;

/// The scene key of a model parameter.
pub fn model_key(p: Param) -> &'static str {
    match p {
        Param::Length => "beam.length",
        Param::LinearDensity => "beam.linear_density",
        Param::EiX => "beam.ei_x",
        Param::EiY => "beam.ei_y",
        Param::TipMass => "beam.tip_mass",
        Param::HubMassX => "hub.mass_x",
        Param::HubMassY => "hub.mass_y",
        Param::Modes => "beam.modes",
        Param::DampingRatio => "beam.damping.ratio",
        Param::DampingRatios => "beam.damping.ratios",
        Param::RayleighAlpha => "beam.damping.rayleigh.alpha",
        Param::RayleighBeta => "beam.damping.rayleigh.beta",
        Param::ServoKp => "hub.servo.kp",
        Param::ServoKd => "hub.servo.kd",
        Param::LqrHubWeight => "hub.controller.q_hub",
        Param::LqrBeamWeight => "hub.controller.q_beam",
        Param::LqrForceWeight => "hub.controller.r_force",
        Param::FilterFreq => "hub.controller.freq",
        Param::FilterDamping => "hub.controller.damping",
        Param::ControllerGain => "hub.controller.gain",
        Param::Observer => "hub.controller.observer",
        Param::MaxForce => "hub.max_force",
        Param::ControlRate => "hub.control_rate",
        Param::Nonlinear => "model.nonlinear",
        Param::NonlinearModes => "model.nonlinear_modes",
        Param::Dt => "sim.dt",
        Param::Kind => "model.kind",
        Param::Segments => "model.segments",
        Param::TorsionStiffness => "beam.gj",
        Param::TwistInertia => "beam.section",
    }
}

/// The model parameter a scene key sets, if it sets one.
pub fn param_of_key(key: &str) -> Option<Param> {
    Param::ALL.into_iter().find(|p| model_key(*p) == key)
}

/// The scene key of a motion field; none for a recorded signal's samples,
/// which no scene writes.
pub fn motion_key(f: MotionField) -> Option<&'static str> {
    Some(match f {
        MotionField::Duration => "motion.duration",
        MotionField::To => "motion.to",
        MotionField::Radius => "motion.radius",
        MotionField::Size => "motion.size",
        MotionField::Laps => "motion.laps",
        MotionField::Points => "motion.points",
        MotionField::MaxVelocity => "motion.max_velocity",
        MotionField::MaxAcceleration => "motion.max_acceleration",
        MotionField::MaxJerk => "motion.max_jerk",
        MotionField::Corner => "motion.corner",
        MotionField::Amplitude => "motion.amplitude",
        MotionField::F0 => "motion.f0",
        MotionField::F1 => "motion.f1",
        MotionField::Freqs => "motion.freqs",
        MotionField::Samples => return None,
    })
}
