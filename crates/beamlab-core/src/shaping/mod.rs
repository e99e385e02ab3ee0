//! Input shapers: impulse sequences that cancel a mode's residual vibration
//! (docs/shaping.md). Designing a shaper is a pure function of a
//! frequency and a damping ratio (`design`); analysing one (residual
//! vibration V, the sensitivity curve, insensitivity, smoothing) is in
//! `analysis`; combining them (convolution for several modes, rounding of the
//! impulse times to a controller period, custom lists) is in `ops`.

pub mod analysis;
pub mod design;
mod ei_fit;
pub mod export;
pub mod firmware;
pub mod model_tune;
pub mod ops;
pub mod report;
pub mod si;

pub use analysis::{insensitivity, residual_vibration, sensitivity_curve, smoothing};
pub use design::{
    EI_VTOL, EI_VTOL_TEXT, EiForm, KIND_SUMMARIES, SHAPER_KINDS, SI_RANGE, SI_RANGE_TEXT,
    SNA_NEGATIVE, SNA_NEGATIVE_TEXT, ShaperKind, ShaperOptions, ZVDN_ORDER, ZVDN_ORDER_TEXT,
    kind_summary,
};
pub use ops::{convolve, custom, duration_s, round_to_period};

use thiserror::Error;

/// One impulse of a shaper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Impulse {
    /// Time (s), the first is 0.
    pub t_s: f64,
    /// Amplitude; a shaper's amplitudes sum to 1.
    pub amplitude: f64,
}

/// A shaper request that cannot be designed.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ShaperError {
    /// Frequency not positive and finite.
    #[error("shaper frequency {0} Hz is not allowed: expected a finite frequency > 0 Hz")]
    Frequency(f64),
    /// Damping outside the shaper's range.
    #[error("shaper damping ratio {value} is not allowed for {shaper}: expected {allowed}")]
    Damping {
        /// The shaper's name.
        shaper: String,
        /// The ratio given.
        value: f64,
        /// The valid range in words.
        allowed: String,
    },
    /// Another parameter of the shaper out of its range.
    #[error("shaper parameter {name} = {value} is not allowed: expected {allowed}")]
    Parameter {
        /// Which parameter.
        name: String,
        /// The value given.
        value: String,
        /// The valid range in words.
        allowed: String,
    },
}
