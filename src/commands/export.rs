//! `--export klipper|rrf|marlin|json`: a shaper in a firmware's words
//! (`workflow::shaper::export_text`), for `shaper`, `tune` and `identify
//! --design`, its refusals named by the command line's flags.

use beamlab::shaping::Impulse;
use beamlab::shaping::firmware;
use beamlab::workflow::BadSetting;
use beamlab::workflow::shaper::export_text;

use crate::failure::{BadInput, Failure};

/// The text `--export TARGET` writes for these impulses.
pub(crate) fn shaper_text(
    target: &str,
    kind: &str,
    freq_hz: f64,
    damping_ratio: f64,
    impulses: &[Impulse],
    for_axis: &str,
) -> Result<String, Failure> {
    export_text(target, kind, freq_hz, damping_ratio, impulses, for_axis)
        .map_err(|e| BadInput(e.said_as(BadSetting::flag)).into())
}

/// The text `--export TARGET` writes for a firmware family (the fit's
/// pick, by the firmware's name).
pub(crate) fn firmware_text(
    target: &str,
    family: &str,
    freq_hz: f64,
    damping_ratio: f64,
    for_axis: &str,
) -> Result<String, Failure> {
    let (kind_name, imp) = firmware::design(family, freq_hz, damping_ratio)
        .ok_or_else(|| BadInput(format!("no firmware family {family}")))?;
    shaper_text(target, kind_name, freq_hz, damping_ratio, &imp, for_axis)
}
