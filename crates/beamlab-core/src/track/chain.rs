//! Tracking then identification: a track's CSV record read by
//! `ident::open` as any record is (its `tip_deflection` the output, its
//! `hub` column the input where the clamp moves), so a video and the CSV
//! `track` writes of it identify alike.

use std::io::BufReader;

use super::result::Track;
use crate::ident::IdentError;
use crate::ident::open::{OpenOptions, Opened, open_reader};

/// The record `track` makes, opened for identification with `opts` (the
/// columns are the track's own, in mm or, with no scale, px: f and ζ
/// hold in any unit).
pub fn opened(track: &Track, opts: &OpenOptions) -> Result<Opened, IdentError> {
    let csv = track.to_csv();
    let mut runs = open_reader(
        BufReader::new(csv.as_bytes()),
        &track.source_name,
        false,
        opts,
    )?;
    let mut one = runs.remove(0);
    one.report.format = format!("video track ({})", track.info.format);
    Ok(one)
}
