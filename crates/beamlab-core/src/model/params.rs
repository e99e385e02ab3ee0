//! Physical parameters of the beam, the hub and the model, with their validation.
//!
//! These are the plain numbers the model is built from, already in SI units and
//! already resolved from whatever a scene file said (a section and a material, or
//! EI and ρ directly). `validate` is the one place that decides what is legal, so
//! the scene loader, the command line and the UI all refuse the same things with
//! the same words.

use super::error::ModelError;
use super::modes::MAX_MODES;
use super::param::Param;
pub use super::physical::{PHYSICAL_RANGES, PhysicalRanges};
use super::physical::{non_negative, within};

/// Largest subspace the cubic terms may use per direction.
pub const MAX_NL_MODES: usize = 6;

/// Standard gravity in m/s².
pub const STANDARD_GRAVITY: f64 = 9.81;

/// How the beam stands in the gravity field (docs/physics.md §8.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Gravity {
    /// No gravity in the plane of bending (a horizontal beam, or gravity ignored).
    #[default]
    Off,
    /// Tip below the hub: gravity stiffens the beam (κ = −1).
    Hanging,
    /// Tip above the hub: gravity softens the beam and can buckle it (κ = +1).
    Upright,
}

impl Gravity {
    /// κ of docs/physics.md eq. (10): +1 upright, −1 hanging, 0 off.
    pub fn kappa(self) -> f64 {
        match self {
            Gravity::Off => 0.0,
            Gravity::Hanging => -1.0,
            Gravity::Upright => 1.0,
        }
    }

    /// The sign of the beam axis along world Z: +1 upright (and off), −1 hanging.
    pub fn axis_sign(self) -> f64 {
        match self {
            Gravity::Hanging => -1.0,
            _ => 1.0,
        }
    }
}

/// Damping of the flexible coordinates (never of the hub, docs/physics.md §8.2).
#[derive(Debug, Clone, PartialEq)]
pub enum Damping {
    /// One modal damping ratio for every mode.
    Ratio(f64),
    /// A modal damping ratio per mode; modes past the end of the list use the last one.
    Ratios(Vec<f64>),
    /// Rayleigh damping C = α M_qq + β K on the flexible block.
    Rayleigh {
        /// Mass-proportional coefficient α in 1/s.
        alpha_per_s: f64,
        /// Stiffness-proportional coefficient β in s.
        beta_s: f64,
    },
}

impl Default for Damping {
    fn default() -> Self {
        Damping::Ratio(0.0075)
    }
}

impl Damping {
    /// The damping ratio of a mode with circular frequency `omega_rad_s` (mode index from 0).
    pub fn ratio_for(&self, mode_index: usize, omega_rad_s: f64) -> f64 {
        match self {
            Damping::Ratio(z) => *z,
            Damping::Ratios(list) => list.get(mode_index).or(list.last()).copied().unwrap_or(0.0),
            Damping::Rayleigh {
                alpha_per_s,
                beta_s,
            } => {
                if omega_rad_s > 0.0 {
                    0.5 * (alpha_per_s / omega_rad_s + beta_s * omega_rad_s)
                } else {
                    0.0
                }
            }
        }
    }
}

/// The beam: geometry, stiffness, mass and the number of Galerkin modes.
#[derive(Debug, Clone, PartialEq)]
pub struct BeamParams {
    /// Length L in m.
    pub length_m: f64,
    /// Mass per unit length ρ in kg/m.
    pub linear_density_kg_m: f64,
    /// Bending rigidity for deflection along X, in N·m².
    pub ei_x_n_m2: f64,
    /// Bending rigidity for deflection along Y, in N·m².
    pub ei_y_n_m2: f64,
    /// Point mass at the tip in kg (its rotary inertia is neglected).
    pub tip_mass_kg: f64,
    /// Torsional rigidity GJ in N·m² (the exact model's twist).
    pub torsion_gj_n_m2: f64,
    /// Rotary inertia per length about the beam's axis, ρI_p, in kg·m
    /// (the exact model's twist).
    pub twist_inertia_kg_m: f64,
    /// Galerkin modes per bending direction, 1..=30.
    pub modes: usize,
    /// Damping of the flexible coordinates.
    pub damping: Damping,
}

impl BeamParams {
    /// The reference beam P0 of docs/physics.md (the seed's strip), clamped-hub model.
    pub fn p0() -> Self {
        Self {
            length_m: 0.45,
            linear_density_kg_m: 0.2,
            ei_x_n_m2: 0.332714,
            ei_y_n_m2: 0.332714,
            tip_mass_kg: 0.0,
            // a round rod of the same EI and ν = 0.3: GJ = EI/(1 + ν), ρI_p = ρd²/8
            torsion_gj_n_m2: 0.332714 / 1.3,
            twist_inertia_kg_m: 0.2 * (0.45f64 / 60.0).powi(2) / 8.0,
            modes: 6,
            damping: Damping::default(),
        }
    }

    /// Dimensionless self-weight parameter ρgL³/EI for bending along X.
    pub fn self_weight_parameter(&self) -> f64 {
        self.linear_density_kg_m * STANDARD_GRAVITY * self.length_m.powi(3) / self.ei_x_n_m2
    }
}

/// Proportional–derivative servo that lets a command drive a force-driven hub.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Servo {
    /// Proportional gain in N/m.
    pub kp_n_per_m: f64,
    /// Derivative gain in N·s/m.
    pub kd_n_s_per_m: f64,
    /// Tip-rate feedback g_v in N·s/m (docs/control.md §2, `pd+srf` with the tip
    /// sensor): f = … − g_v ẇ(L). 0 for plain PD.
    pub tip_rate_gain_n_s_per_m: f64,
    /// Root-curvature-rate feedback g_κ in N·s·m (`pd+srf` with the root
    /// strain sensor; the scene's gain per unit strain rate times the
    /// surface's distance from the neutral axis): f = … − g_κ ẇ''(0).
    pub root_rate_gain_n_s_m: f64,
    /// Full-state LQR instead of PD (`lqr`): its weights. The PD gains are
    /// then only the design's stabilising start.
    pub lqr: Option<LqrWeights>,
    /// Positive position feedback from the tip deflection (`ppf`), added to
    /// the PD servo's force.
    pub ppf: Option<Ppf>,
    /// LQR on an observer's estimate instead of the true state (`lqr` with
    /// `observer = "kalman"`).
    pub observer: Option<Observer>,
}

/// Positive position feedback (Goh & Caughey): a second-order filter fed by
/// the tip deflection, η̈ + 2ζ_f ω_f η̇ + ω_f² η = ω_f² w(L), whose output
/// adds g·η to the hub force. Tuned near a mode, η lags w(L) by a quarter
/// period there, so g·η acts as a damper on that mode; far above ω_f the
/// filter rolls off, so the higher modes are not pushed unstable as rate
/// feedback pushes them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ppf {
    /// The filter's frequency f_f = ω_f / 2π (Hz).
    pub freq_hz: f64,
    /// Its damping ratio ζ_f.
    pub damping_ratio: f64,
    /// g: hub force per metre of the filter's output (N/m).
    pub gain_n_per_m: f64,
}

/// The beam sensor an observer reads beside the hub's position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum BeamSensor {
    /// The tip's deflection relative to the hub, w(L) (m).
    Tip,
    /// The surface strain at the root, κ(0) times the gauge's distance from
    /// the neutral axis (dimensionless).
    Root {
        /// The gauge's distance from the neutral axis (m).
        surface_m: f64,
    },
}

/// A steady-state Kalman observer: it estimates the hub and modal state from
/// the hub's measured position and one beam sensor, and LQR acts on the
/// estimate. Its design assumes an unknown white force on the hub and white
/// noise on both measurements, of the densities below; the run adds that
/// measurement noise only when `noisy` is set.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observer {
    /// The beam sensor.
    pub sensor: BeamSensor,
    /// The unknown force's density (N/√Hz).
    pub force_noise_n_per_rt_hz: f64,
    /// The hub encoder's noise density (m/√Hz).
    pub hub_noise_m_per_rt_hz: f64,
    /// The beam sensor's noise density (m/√Hz for the tip, strain/√Hz for
    /// the root).
    pub sensor_noise_per_rt_hz: f64,
    /// Add the measurement noise in the run (white at the step: each step
    /// holds a normal sample of rms density/√dt).
    pub noisy: bool,
    /// The noise's seed, so a run repeats exactly.
    pub seed: u64,
}

/// The weights of an LQR design: the cost is the integral over time of
/// q_hub (h − r)², q_beam times twice the beam's strain and relative kinetic
/// energy (qᵀKq + q̇ᵀM_qq q̇), and r_force f².
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LqrWeights {
    /// Weight on the hub's error (1/m²).
    pub hub_per_m2: f64,
    /// Weight on twice the beam's energy (1/J).
    pub beam_per_j: f64,
    /// Weight on the hub force (1/N²).
    pub force_per_n2: f64,
}

/// How the hub is driven (docs/physics.md §8.3).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Drive {
    /// The hub follows its command exactly (clamped frequencies).
    #[default]
    Position,
    /// A force acts on a hub of finite mass (free-hub frequencies); with a servo,
    /// the force is a PD law on the command error, plus any external force.
    Force {
        /// The servo, if the hub follows a command.
        servo: Option<Servo>,
    },
}

/// The hub carriage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HubParams {
    /// Moving mass along X in kg.
    pub mass_x_kg: f64,
    /// Moving mass along Y in kg (gantries differ by axis).
    pub mass_y_kg: f64,
    /// Position or force drive.
    pub drive: Drive,
    /// The actuator's largest force (N), force drive with a servo only: the
    /// controller is then sampled every step (held over it) and clamped.
    pub max_force_n: Option<f64>,
    /// A digital controller's rate (Hz): its force is computed at this rate
    /// and held in between (zero-order hold); 1 / rate must be a whole number
    /// of steps. None: continuous (or, with `max_force_n`, every step).
    pub control_rate_hz: Option<f64>,
}

impl Default for HubParams {
    fn default() -> Self {
        Self {
            mass_x_kg: 1.5,
            mass_y_kg: 1.5,
            drive: Drive::Position,
            max_force_n: None,
            control_rate_hz: None,
        }
    }
}

/// Which model family to build.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ModelKind {
    /// Hub along X, beam bends along X only.
    #[default]
    Planar,
    /// Vertical beam on an XY hub, bending along X and Y, axial foreshortening.
    Spatial,
    /// The geometrically exact beam on an XY hub: bending both ways and
    /// twist at any deflection its links resolve (`model::exact`).
    Exact,
}

impl ModelKind {
    /// Whether the model has both bending directions (spatial or exact).
    pub fn has_y(self) -> bool {
        self != ModelKind::Planar
    }
}

/// Links of the exact model's chain unless the scene says otherwise.
pub const DEFAULT_SEGMENTS: usize = 24;
/// The range `model.segments` allows.
pub const SEGMENTS_RANGE: (usize, usize) = (4, 400);

/// Everything that defines a model, apart from the motion it is given.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelParams {
    /// The beam.
    pub beam: BeamParams,
    /// The hub.
    pub hub: HubParams,
    /// Planar or spatial.
    pub kind: ModelKind,
    /// Gravity orientation.
    pub gravity: Gravity,
    /// Cubic inextensional coupling (spatial only).
    pub nonlinear: bool,
    /// Modes per direction that carry the cubic terms (docs/physics.md §3.4), 1..=6.
    pub nonlinear_modes: usize,
    /// Links of the exact model's chain (`ModelKind::Exact`).
    pub segments: usize,
    /// A knock at the tip during the run, if any.
    pub disturbance: Option<TipImpulse>,
    /// A step force at the tip during the run, if any.
    pub tip_force: Option<TipForce>,
    /// The beam the controller (LQR, its observer) is designed on, when it is
    /// not the true one (`beam.freq_error`, `beam.true_tip_mass`): the gains
    /// come from this beam's model and act on `beam`.
    pub design_beam: Option<BeamParams>,
}

/// A step force on the beam's tip: `force_n` from the step that holds
/// `from_s` on (held over each step, so a step on the step grid is exact).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipForce {
    /// N along X and Y.
    pub force_n: [f64; 2],
    /// When it starts (s).
    pub from_s: f64,
}

/// An impulse on the beam's tip (a knock): the tip's momentum jumps by
/// `impulse_n_s` at `at_s`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipImpulse {
    /// N·s along X and Y.
    pub impulse_n_s: [f64; 2],
    /// When (s).
    pub at_s: f64,
}

impl ModelParams {
    /// P0 on a position-held hub, planar, linear: the seed's experiment.
    pub fn p0_planar() -> Self {
        Self {
            beam: BeamParams::p0(),
            hub: HubParams::default(),
            kind: ModelKind::Planar,
            gravity: Gravity::Off,
            nonlinear: false,
            nonlinear_modes: 3,
            segments: DEFAULT_SEGMENTS,
            disturbance: None,
            tip_force: None,
            design_beam: None,
        }
    }

    /// The bending directions the model has: (name, EI in N·m², hub mass in
    /// kg), X only for the planar model.
    pub fn directions(&self) -> Vec<(&'static str, f64, f64)> {
        let b = &self.beam;
        let x = ("x", b.ei_x_n_m2, self.hub.mass_x_kg);
        match self.kind {
            ModelKind::Planar => vec![x],
            ModelKind::Spatial | ModelKind::Exact => {
                vec![x, ("y", b.ei_y_n_m2, self.hub.mass_y_kg)]
            }
        }
    }

    /// The value of a parameter that is one number in SI units (the beam's
    /// and the hub's physical constants); none for the others.
    pub fn value(&self, p: Param) -> Option<f64> {
        let b = &self.beam;
        Some(match p {
            Param::Length => b.length_m,
            Param::LinearDensity => b.linear_density_kg_m,
            Param::EiX => b.ei_x_n_m2,
            Param::EiY => b.ei_y_n_m2,
            Param::TipMass => b.tip_mass_kg,
            Param::HubMassX => self.hub.mass_x_kg,
            Param::HubMassY => self.hub.mass_y_kg,
            _ => return None,
        })
    }

    /// Checks every number; the message names the parameter, the value and what is allowed.
    pub fn validate(&self) -> Result<(), ModelError> {
        let b = &self.beam;
        let r = &PHYSICAL_RANGES;
        within(Param::Length, b.length_m, r.length_m, "m")?;
        within(
            Param::LinearDensity,
            b.linear_density_kg_m,
            r.linear_density_kg_m,
            "kg/m",
        )?;
        within(Param::EiX, b.ei_x_n_m2, r.bending_stiffness_n_m2, "N·m²")?;
        within(Param::EiY, b.ei_y_n_m2, r.bending_stiffness_n_m2, "N·m²")?;
        within(Param::TipMass, b.tip_mass_kg, (0.0, r.mass_kg.1), "kg")?;
        within(Param::HubMassX, self.hub.mass_x_kg, r.mass_kg, "kg")?;
        within(Param::HubMassY, self.hub.mass_y_kg, r.mass_kg, "kg")?;
        if !(1..=MAX_MODES).contains(&b.modes) {
            return Err(ModelError::OutOfRange {
                param: Param::Modes,
                value: b.modes.to_string(),
                allowed: format!("an integer in 1..={MAX_MODES}"),
            });
        }
        match &b.damping {
            Damping::Ratio(z) => non_negative(Param::DampingRatio, *z)?,
            Damping::Ratios(list) => {
                if list.is_empty() {
                    return Err(ModelError::OutOfRange {
                        param: Param::DampingRatios,
                        value: "[]".into(),
                        allowed: "at least one ratio".into(),
                    });
                }
                for z in list {
                    non_negative(Param::DampingRatios, *z)?;
                }
            }
            Damping::Rayleigh {
                alpha_per_s,
                beta_s,
            } => {
                non_negative(Param::RayleighAlpha, *alpha_per_s)?;
                non_negative(Param::RayleighBeta, *beta_s)?;
            }
        }
        if let Drive::Force { servo: Some(s) } = self.hub.drive {
            self.validate_servo(&s)?;
        }
        if self.kind == ModelKind::Exact {
            self.validate_exact()?;
        }
        if self.nonlinear {
            if self.kind != ModelKind::Spatial {
                return Err(ModelError::OutOfRange {
                    param: Param::Nonlinear,
                    value: "true".into(),
                    allowed: "true only for the spatial model".into(),
                });
            }
            if !matches!(self.hub.drive, Drive::Position) {
                return Err(ModelError::OutOfRange {
                    param: Param::Nonlinear,
                    value: "true".into(),
                    allowed: "true only with a position-driven hub (the cubic model is driven kinematically)".into(),
                });
            }
            if !(1..=MAX_NL_MODES).contains(&self.nonlinear_modes) {
                return Err(ModelError::OutOfRange {
                    param: Param::NonlinearModes,
                    value: self.nonlinear_modes.to_string(),
                    allowed: format!("an integer in 1..={}", MAX_NL_MODES),
                });
            }
        }
        Ok(())
    }

    /// The exact model's own numbers: its links, the twist's constants, and
    /// the drive it supports.
    fn validate_exact(&self) -> Result<(), ModelError> {
        let b = &self.beam;
        let r = &PHYSICAL_RANGES;
        within(
            Param::TorsionStiffness,
            b.torsion_gj_n_m2,
            r.bending_stiffness_n_m2,
            "N·m²",
        )?;
        within(
            Param::TwistInertia,
            b.twist_inertia_kg_m,
            (1e-18, 1e6),
            "kg·m",
        )?;
        let (lo, hi) = SEGMENTS_RANGE;
        if !(lo..=hi).contains(&self.segments) {
            return Err(ModelError::OutOfRange {
                param: Param::Segments,
                value: self.segments.to_string(),
                allowed: format!("an integer in {lo}..={hi}"),
            });
        }
        if self.segments < b.modes {
            // fewer joints than modes: the links cannot tell the modes apart
            return Err(ModelError::OutOfRange {
                param: Param::Segments,
                value: self.segments.to_string(),
                allowed: format!(
                    "at least beam.modes ({}) links, one joint per mode at the least",
                    b.modes
                ),
            });
        }
        if self.nonlinear {
            return Err(ModelError::OutOfRange {
                param: Param::Nonlinear,
                value: "true".into(),
                allowed: "false with model.kind = \"exact\" (the exact model needs no cubic terms)"
                    .into(),
            });
        }
        Ok(())
    }

    /// A force-driven hub's servo and controller: gains finite, weights and
    /// the filter within their ranges, and the observer and filter only
    /// where they are modelled.
    fn validate_servo(&self, s: &Servo) -> Result<(), ModelError> {
        non_negative(Param::ServoKp, s.kp_n_per_m)?;
        non_negative(Param::ServoKd, s.kd_n_s_per_m)?;
        if let Some(w) = s.lqr {
            for (param, v) in [
                (Param::LqrHubWeight, w.hub_per_m2),
                (Param::LqrBeamWeight, w.beam_per_j),
            ] {
                non_negative(param, v)?;
            }
            if !(w.force_per_n2.is_finite() && w.force_per_n2 > 0.0) {
                return Err(ModelError::OutOfRange {
                    param: Param::LqrForceWeight,
                    value: w.force_per_n2.to_string(),
                    allowed: "a weight > 0 in 1/N²".into(),
                });
            }
        }
        if let Some(p) = s.ppf {
            within(Param::FilterFreq, p.freq_hz, (0.01, 1e4), "Hz")?;
            within(Param::FilterDamping, p.damping_ratio, (1e-6, 2.0), "")?;
            within(Param::ControllerGain, p.gain_n_per_m, (-1e9, 1e9), "N/m")?;
        }
        if s.observer.is_some() && s.lqr.is_none() {
            return Err(ModelError::OutOfRange {
                param: Param::Observer,
                value: "kalman".into(),
                allowed: "an observer only with an LQR controller".into(),
            });
        }
        let dynamic = s.ppf.is_some() || s.observer.is_some();
        for (param, given) in [
            (Param::MaxForce, self.hub.max_force_n.is_some()),
            (Param::ControlRate, self.hub.control_rate_hz.is_some()),
        ] {
            if dynamic && given {
                return Err(ModelError::OutOfRange {
                    param,
                    value: "given".into(),
                    allowed: "a limit or a rate only for pd, pd+srf and lqr on the true state (a sampled filter or observer is not modelled)".into(),
                });
            }
        }
        if !(s.tip_rate_gain_n_s_per_m.is_finite() && s.root_rate_gain_n_s_m.is_finite()) {
            return Err(ModelError::OutOfRange {
                param: Param::ControllerGain,
                value: s.tip_rate_gain_n_s_per_m.to_string(),
                allowed: "a finite gain in N·s/m".into(),
            });
        }
        Ok(())
    }
}
