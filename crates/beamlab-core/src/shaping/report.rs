//! A designed shaper's report: its impulses, duration, insensitivity and
//! residual vibration at 0.9, 1.0 and 1.1 times its frequency, as the JSON
//! of docs/formats.md (`beamlab shaper --json`, `identify --design`, the
//! Python package's `Shaper.report`).

use super::ops::duration_s;

use super::analysis::{insensitivity, residual_vibration};

use super::impulse::Impulse;

/// The `shaper` JSON of docs/formats.md for a designed impulse list:
/// `kind`, the design point (Hz, ratio), the impulses (`t` in s, `a`), the
/// duration (s), the insensitivity at `vtol` and V at 0.9/1.0/1.1 × f.
pub fn shaper_json(
    kind: &str,
    imp: &[Impulse],
    freq_hz: f64,
    damping: f64,
    vtol: f64,
) -> serde_json::Value {
    let v = |r: f64| residual_vibration(imp, r * freq_hz, damping);
    serde_json::json!({
        "kind": kind, "freq_hz": freq_hz, "damping_ratio": damping,
        "impulses": imp.iter().map(|i| serde_json::json!({"t": i.t_s, "a": i.amplitude})).collect::<Vec<_>>(),
        "duration_s": duration_s(imp),
        "insensitivity": insensitivity(imp, freq_hz, damping, vtol),
        "vibration_at": {"0.9": v(0.9), "1.0": v(1.0), "1.1": v(1.1)},
    })
}
