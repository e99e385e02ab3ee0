//! An impulse of a shaper, and why a shaper cannot be designed.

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
