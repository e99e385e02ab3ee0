//! Modes found by several methods become one mode: candidates closer than
//! the record resolves are merged, the values in use taken from the
//! soundest, preferred estimate, every method's estimate kept beside them.

use super::IdentifiedMode;
use super::options::{MIN_FRF_R2, POOR_SNR_DB};

/// One mode per frequency: candidates within max(`resolution_hz`, 1 %) of
/// each other are one mode, its values from the preferred method, numbered
/// from 1 in frequency order.
pub(super) fn merge(
    mut candidates: Vec<IdentifiedMode>,
    resolution_hz: f64,
) -> Vec<IdentifiedMode> {
    candidates.sort_by(|a, b| a.freq_hz.total_cmp(&b.freq_hz));
    let mut merged: Vec<IdentifiedMode> = Vec::new();
    for m in candidates {
        match merged.last_mut() {
            Some(last)
                if (m.freq_hz - last.freq_hz).abs() <= resolution_hz.max(0.01 * last.freq_hz) =>
            {
                if rank(&m) < rank(last) {
                    let other = std::mem::replace(last, m);
                    last.absorb(other);
                } else {
                    last.absorb(m);
                }
            }
            _ => merged.push(m),
        }
    }
    for (i, m) in merged.iter_mut().enumerate() {
        m.mode = i + 1;
    }
    merged
}

/// Which estimate's values are used when several methods found a mode: a
/// sound one (SNR ≥ [`POOR_SNR_DB`], R² ≥ [`MIN_FRF_R2`]) before a poor one;
/// among equals, the fit of the free decay (where the beam is unforced and
/// the input's noise plays no part), then the modal fit of the response.
/// (The SNRs of the two methods are not on one scale, so past soundness
/// they do not decide.)
fn rank(m: &IdentifiedMode) -> (bool, usize) {
    let sound = m.snr_db >= POOR_SNR_DB && m.r2.is_none_or(|r2| r2 >= MIN_FRF_R2);
    (!sound, preference(m.method))
}

/// The methods in their order of preference.
fn preference(method: &str) -> usize {
    match method {
        "damped-sinusoids" => 0,
        "modal-fit" => 1,
        _ => 2,
    }
}
