//! `--export klipper|rrf|marlin|json`: a shaper in a firmware's words
//! (`workflow::shaper::export_text`), for `shaper`, `tune` and `identify
//! --design`, its refusals named by the command line's flags.

use beamlab::shaping::Impulse;
use beamlab::shaping::{firmware, firmware_defs};
use beamlab::workflow::BadSetting;
use beamlab::workflow::shaper::{WithinFirmware, export_text};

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

/// The text `--export TARGET` writes for a shaper designed within that
/// firmware's limits (`workflow::shaper::design_within`): what the limit
/// cost, where it bound, as a comment in the firmware's G-code first.
pub(crate) fn within_text(
    target: &str,
    within: &WithinFirmware,
    for_axis: &str,
) -> Result<String, Failure> {
    let d = &within.designed;
    let text = shaper_text(target, &d.name, d.freq_hz, d.damping, &d.impulses, for_axis)?;
    Ok(match &within.limit {
        Some(l) => format!("; {l}\n{text}"),
        None => text,
    })
}

/// The text `--export TARGET` writes for a firmware family (the fit's
/// pick, by the firmware's name).
pub(crate) fn firmware_text(
    version: firmware_defs::Klipper,
    target: &str,
    family: &str,
    freq_hz: f64,
    damping_ratio: f64,
    for_axis: &str,
) -> Result<String, Failure> {
    let (kind_name, imp) = firmware::design(version, family, freq_hz, damping_ratio)
        .ok_or_else(|| BadInput(format!("no firmware family {family}")))?;
    shaper_text(target, kind_name, freq_hz, damping_ratio, &imp, for_axis)
}
