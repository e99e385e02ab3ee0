//! What a beamlab beam can physically be, and the checks `params::validate`
//! makes with it: a number within its range, or at least zero, refused with
//! the parameter, the value as written and what is allowed.

use super::error::ModelError;
use super::param::Param;

/// What a beamlab beam can physically be: from a hair-thin wire a millimetre
/// long to a 10 m boom. Outside these a scene is a typo (a unit slip of 10⁶
/// or more), and the model would run into numbers it cannot resolve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhysicalRanges {
    /// Beam length (m): 1 mm to 10 m.
    pub length_m: (f64, f64),
    /// Mass per length (kg/m): 10⁻⁶ (a 10 µm fibre) to 10⁴ (a solid steel
    /// bar 1.3 m across).
    pub linear_density_kg_m: (f64, f64),
    /// EI (N·m²): 10⁻¹² (a fibre) to 10¹⁰ (a bridge girder).
    pub bending_stiffness_n_m2: (f64, f64),
    /// Hub mass and the largest tip mass (kg): 1 g to 100 t.
    pub mass_kg: (f64, f64),
}

/// The ranges `validate` allows.
pub const PHYSICAL_RANGES: PhysicalRanges = PhysicalRanges {
    length_m: (1e-3, 10.0),
    linear_density_kg_m: (1e-6, 1e4),
    bending_stiffness_n_m2: (1e-12, 1e10),
    mass_kg: (1e-3, 1e5),
};

/// A number as an error message prints it: plain between 10⁻⁴ and 10⁷,
/// else in exponent form (1e-30, not 0.000…0001).
pub(crate) fn readable(v: f64) -> String {
    if v == 0.0 || !v.is_finite() || (1e-4..1e7).contains(&v.abs()) {
        v.to_string()
    } else {
        format!("{v:e}")
    }
}

/// `v` finite and within [lo, hi] (in `unit`).
pub(crate) fn within(
    param: Param,
    v: f64,
    (lo, hi): (f64, f64),
    unit: &str,
) -> Result<(), ModelError> {
    if v.is_finite() && v >= lo && v <= hi {
        Ok(())
    } else {
        Err(ModelError::OutOfRange {
            param,
            value: readable(v),
            allowed: format!("a number from {} to {} {unit}", readable(lo), readable(hi)),
        })
    }
}

pub(crate) fn non_negative(param: Param, v: f64) -> Result<(), ModelError> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(ModelError::OutOfRange {
            param,
            value: v.to_string(),
            allowed: "a finite number ≥ 0".into(),
        })
    }
}
