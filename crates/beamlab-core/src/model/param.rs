//! The model's parameters by name: what a refusal (`ModelError::OutOfRange`)
//! points at. The model knows what each parameter is, not where a scene file
//! writes it; `scene::schema::model_key` maps each one to its scene key.

use std::fmt;

/// One parameter of `ModelParams` (or of the model's build, like the step).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Param {
    /// The beam's length (m).
    Length,
    /// The beam's mass per length (kg/m).
    LinearDensity,
    /// Bending stiffness for deflection along X (N·m²).
    EiX,
    /// Bending stiffness for deflection along Y (N·m²).
    EiY,
    /// The tip mass (kg).
    TipMass,
    /// The hub's mass along X (kg).
    HubMassX,
    /// The hub's mass along Y (kg).
    HubMassY,
    /// The number of Galerkin modes.
    Modes,
    /// One damping ratio for every mode.
    DampingRatio,
    /// A damping ratio per mode.
    DampingRatios,
    /// Rayleigh damping's mass-proportional coefficient (1/s).
    RayleighAlpha,
    /// Rayleigh damping's stiffness-proportional coefficient (s).
    RayleighBeta,
    /// The servo's position gain (N/m).
    ServoKp,
    /// The servo's velocity gain (N·s/m).
    ServoKd,
    /// LQR's weight on the hub's position error (1/m²).
    LqrHubWeight,
    /// LQR's weight on the beam's energy (1/J).
    LqrBeamWeight,
    /// LQR's weight on the force (1/N²).
    LqrForceWeight,
    /// The PPF filter's frequency (Hz).
    FilterFreq,
    /// The PPF filter's damping ratio.
    FilterDamping,
    /// The controller's feedback gain (PPF's N/m, tip-rate feedback's N·s/m).
    ControllerGain,
    /// The state observer.
    Observer,
    /// The hub's force limit (N).
    MaxForce,
    /// The controller's sampling rate (Hz).
    ControlRate,
    /// The cubic (nonlinear) coupling switch.
    Nonlinear,
    /// How many modes the cubic coupling keeps.
    NonlinearModes,
    /// The integration step (s).
    Dt,
    /// The model family (planar, spatial, exact).
    Kind,
    /// The exact model's links.
    Segments,
    /// The torsional rigidity GJ (N·m²).
    TorsionStiffness,
    /// The rotary inertia per length about the axis (kg·m).
    TwistInertia,
}

impl Param {
    /// Every parameter, for tables and tests.
    pub const ALL: [Param; 30] = [
        Param::Length,
        Param::LinearDensity,
        Param::EiX,
        Param::EiY,
        Param::TipMass,
        Param::HubMassX,
        Param::HubMassY,
        Param::Modes,
        Param::DampingRatio,
        Param::DampingRatios,
        Param::RayleighAlpha,
        Param::RayleighBeta,
        Param::ServoKp,
        Param::ServoKd,
        Param::LqrHubWeight,
        Param::LqrBeamWeight,
        Param::LqrForceWeight,
        Param::FilterFreq,
        Param::FilterDamping,
        Param::ControllerGain,
        Param::Observer,
        Param::MaxForce,
        Param::ControlRate,
        Param::Nonlinear,
        Param::NonlinearModes,
        Param::Dt,
        Param::Kind,
        Param::Segments,
        Param::TorsionStiffness,
        Param::TwistInertia,
    ];

    /// The parameter in words, as a message outside a scene names it.
    pub fn words(self) -> &'static str {
        match self {
            Param::Length => "the beam's length",
            Param::LinearDensity => "the beam's linear density",
            Param::EiX => "the beam's bending stiffness EI along X",
            Param::EiY => "the beam's bending stiffness EI along Y",
            Param::TipMass => "the tip mass",
            Param::HubMassX => "the hub's mass along X",
            Param::HubMassY => "the hub's mass along Y",
            Param::Modes => "the number of modes",
            Param::DampingRatio => "the damping ratio",
            Param::DampingRatios => "the modal damping ratios",
            Param::RayleighAlpha => "Rayleigh damping's alpha",
            Param::RayleighBeta => "Rayleigh damping's beta",
            Param::ServoKp => "the servo's kp",
            Param::ServoKd => "the servo's kd",
            Param::LqrHubWeight => "LQR's hub weight",
            Param::LqrBeamWeight => "LQR's beam weight",
            Param::LqrForceWeight => "LQR's force weight",
            Param::FilterFreq => "the filter's frequency",
            Param::FilterDamping => "the filter's damping ratio",
            Param::ControllerGain => "the controller's gain",
            Param::Observer => "the observer",
            Param::MaxForce => "the hub's force limit",
            Param::ControlRate => "the control rate",
            Param::Nonlinear => "the nonlinear model",
            Param::NonlinearModes => "the number of nonlinear modes",
            Param::Dt => "the time step",
            Param::Kind => "the model",
            Param::Segments => "the exact model's links",
            Param::TorsionStiffness => "the beam's torsional rigidity GJ",
            Param::TwistInertia => "the beam's rotary inertia about its axis",
        }
    }
}

impl fmt::Display for Param {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.words())
    }
}
