//! Undamped lines: mains hum at 50 or 60 Hz (or a harmonic), a fan, a
//! motor. They ring at full strength from the first sample of a free decay
//! to the last, where a beam's mode dies away; they are listed as
//! interference, never as a mode, and no shaper is designed from them.

/// A component damped less than this, whose amplitude holds up over the
/// record ([`PERSISTS`]), is a line: the lightest-damped beam meets here
/// (a steel ruler, ζ ≈ 0.1 %) loses a fifth of its ringing over any
/// record long enough to resolve it.
pub const LINE_MAX_DAMPING: f64 = 1e-3;

/// A line keeps at least this share of its first quarter's amplitude in
/// the last quarter of the record.
pub const PERSISTS: f64 = 0.8;

/// Mains frequencies and their harmonics that name a line "mains hum"
/// (Hz), within [`MAINS_TOLERANCE`].
const MAINS_HZ: [f64; 6] = [50.0, 60.0, 100.0, 120.0, 150.0, 180.0];

/// Relative distance from a mains frequency that still names it.
const MAINS_TOLERANCE: f64 = 0.01;

/// A line found in a record.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Line {
    /// Its frequency (Hz).
    pub freq_hz: f64,
    /// Its amplitude in the last quarter over the first.
    pub persistence: f64,
    /// What it likely is, in words.
    pub source: String,
}

impl Line {
    /// The line as every report words it: where it is, what it likely is,
    /// and why it is not taken for a mode.
    pub fn describe(&self) -> String {
        format!(
            "interference: a line at {:.3} Hz, {} (it keeps {:.0} % of its amplitude to the record's end): not a beam mode",
            self.freq_hz,
            self.source,
            100.0 * self.persistence
        )
    }
}

/// The amplitude of `y` at `freq_hz` (cycles per sample × rate) over the
/// samples `from..to`, by a Hann-windowed single-bin DFT.
fn amplitude_at(y: &[f64], rate_hz: f64, freq_hz: f64) -> f64 {
    let n = y.len().max(1) as f64;
    let w = std::f64::consts::TAU * freq_hz / rate_hz;
    let (mut re, mut im) = (0.0, 0.0);
    for (k, v) in y.iter().enumerate() {
        let hann = 0.5 - 0.5 * (std::f64::consts::TAU * k as f64 / n).cos();
        re += hann * v * (w * k as f64).cos();
        im += hann * v * (w * k as f64).sin();
    }
    (re * re + im * im).sqrt() / n
}

/// The component at `freq_hz` with damping `damping_ratio` in the free
/// decay `seg`, as a line, if it is one.
pub fn as_line(seg: &[f64], rate_hz: f64, freq_hz: f64, damping_ratio: f64) -> Option<Line> {
    let q = seg.len() / 4;
    // a quarter must hold a few cycles for its amplitude to mean anything
    if damping_ratio >= LINE_MAX_DAMPING || (q as f64) < 4.0 * rate_hz / freq_hz {
        return None;
    }
    let first = amplitude_at(&seg[..q], rate_hz, freq_hz);
    let last = amplitude_at(&seg[seg.len() - q..], rate_hz, freq_hz);
    let persistence = last / first.max(f64::MIN_POSITIVE);
    (persistence >= PERSISTS).then(|| Line {
        freq_hz,
        persistence,
        source: match MAINS_HZ
            .iter()
            .find(|m| (freq_hz / **m - 1.0).abs() < MAINS_TOLERANCE)
        {
            Some(m) => format!("mains hum ({m} Hz)"),
            None => "a steady line (a fan or a motor?)".into(),
        },
    })
}
