//! What an identification is asked for (modes, band, what the columns
//! measure) and the quality bars every method's modes must pass: one place
//! for the thresholds the report, the figures and the sandbox all quote.

use super::frf::InputKind;

/// A mode must stand this far above the noise floor to be reported (dB).
pub const MIN_SNR_DB: f64 = 20.0;

/// At most this many modes are searched for in one record.
pub const MAX_MODES_SEARCHED: usize = 8;

/// A frequency-response mode needs at least this R² of the modal fit over
/// its ±25 % band.
pub const MIN_FRF_R2: f64 = 0.8;

/// What the output column measures.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum OutputKind {
    /// Deflection relative to the hub (m).
    #[default]
    Deflection,
    /// The measured point's absolute position (m); the hub is subtracted.
    Absolute,
    /// The measured point's absolute acceleration (m/s²), as an accelerometer
    /// on the beam reads it.
    Acceleration,
    /// A strain gauge (any units): frequencies and damping only.
    Strain,
}

impl OutputKind {
    /// The unit a record's output of this kind is read into ("as recorded"
    /// for a strain gauge, which has none beamlab converts to).
    pub fn si_unit(self) -> &'static str {
        match self {
            Self::Acceleration => "m/s²",
            Self::Strain => "as recorded",
            Self::Deflection | Self::Absolute => "m",
        }
    }

    /// The names the command line takes.
    pub const NAMES: &'static str = "deflection, absolute, acceleration or strain";

    /// Parses a command-line name.
    pub fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "deflection" => Self::Deflection,
            "absolute" => Self::Absolute,
            "acceleration" => Self::Acceleration,
            "strain" => Self::Strain,
            _ => return None,
        })
    }
}

/// What to identify.
#[derive(Debug, Clone, PartialEq)]
pub struct IdentifyOptions {
    /// Modes wanted: the lowest this many that pass the quality test.
    pub modes: usize,
    /// Frequency band (Hz); default from 3 cycles over the record to 98 % of Nyquist.
    pub band_hz: Option<(f64, f64)>,
    /// What the input column is.
    pub input_kind: InputKind,
    /// What the output column is.
    pub output_kind: OutputKind,
}

impl Default for IdentifyOptions {
    fn default() -> Self {
        Self {
            modes: 2,
            band_hz: None,
            input_kind: InputKind::Position,
            output_kind: OutputKind::Deflection,
        }
    }
}

/// Below this SNR (dB), mode 1 is reported but called poor: a shaper
/// designed from it should be a deliberate choice.
pub const POOR_SNR_DB: f64 = 30.0;

/// Above this NRMSE the fit is called poor.
pub const POOR_NRMSE: f64 = 0.3;

/// Why a candidate with this SNR is not reported, if it is not.
pub(super) fn snr_failure(snr_db: f64) -> Option<String> {
    (snr_db < MIN_SNR_DB).then(|| format!("SNR {snr_db:.1} dB, below the {MIN_SNR_DB} dB needed"))
}
