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
pub mod firmware_defs;
mod firmware_measures;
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

mod impulse;
pub use impulse::{Impulse, ShaperError};
