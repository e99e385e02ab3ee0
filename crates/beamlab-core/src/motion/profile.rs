//! Normalised rest-to-rest profiles s(τ) on τ ∈ [0, 1] with s(0) = 0, s(1) = 1.

/// A rest-to-rest move profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Profile {
    /// Minimum-jerk quintic 10τ³ − 15τ⁴ + 6τ⁵: zero velocity and acceleration at both ends.
    #[default]
    Quintic,
    /// Cycloidal τ − sin(2πτ)/(2π): zero velocity and acceleration at both ends.
    Cycloidal,
}

impl Profile {
    /// (s, ds/dτ, d²s/dτ²) at τ, clamped to the ends outside [0, 1].
    pub fn eval(self, tau: f64) -> (f64, f64, f64) {
        if tau <= 0.0 {
            return (0.0, 0.0, 0.0);
        }
        if tau >= 1.0 {
            return (1.0, 0.0, 0.0);
        }
        match self {
            Profile::Quintic => {
                let t2 = tau * tau;
                let t3 = t2 * tau;
                (
                    t3 * (10.0 - 15.0 * tau + 6.0 * t2),
                    30.0 * t2 * (1.0 - tau) * (1.0 - tau),
                    60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau),
                )
            }
            Profile::Cycloidal => {
                let w = 2.0 * std::f64::consts::PI;
                (
                    tau - (w * tau).sin() / w,
                    1.0 - (w * tau).cos(),
                    w * (w * tau).sin(),
                )
            }
        }
    }

    /// The peak |d²s/dτ²| of the profile (for limit checks and dt advice).
    pub fn peak_accel(self) -> f64 {
        match self {
            Profile::Quintic => 10.0 / 3f64.sqrt(),
            Profile::Cycloidal => 2.0 * std::f64::consts::PI,
        }
    }
}
