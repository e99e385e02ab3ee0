//! The printer tuning plugin's archive (`.stdata`): a zstd-compressed
//! stream of JSON lines, one run a line, `{"name": ..., "samples": [[t, x,
//! y, z], ...]}`, the samples as the printer firmware's accelerometer
//! writes them (t in s, accelerations in mm/s²). Decoded streaming; each
//! run becomes a table with the firmware dump's own column names.

use std::io::{BufRead, BufReader, Read};

use super::IdentError;
use super::table::{CellKind, Column, Table};

/// The four bytes every zstd frame starts with.
pub const ZSTD_MAGIC: [u8; 4] = [0x28, 0xb5, 0x2f, 0xfd];

/// The family name the report gives the archive's runs.
pub const FAMILY: &str = "printer tuning plugin archive (.stdata)";

/// The columns a run's samples fill, as the firmware's dump names them.
const COLUMNS: [&str; 4] = ["time", "accel_x", "accel_y", "accel_z"];

/// One line of the archive.
#[derive(serde::Deserialize)]
struct Run {
    name: String,
    samples: Vec<[f64; 4]>,
}

/// The runs in the archive `r` (`path` for messages), each as its name and
/// a table.
pub fn read_stdata<R: Read>(r: R, path: &str) -> Result<Vec<(String, Table)>, IdentError> {
    let damaged = |e: String| {
        IdentError::Record(format!(
            "{path}: the compressed archive is damaged or cut short ({e})"
        ))
    };
    let decoder = ruzstd::decoding::StreamingDecoder::new(r).map_err(|e| damaged(e.to_string()))?;
    let mut lines = BufReader::new(decoder);
    let mut runs = Vec::new();
    let mut buf = Vec::new();
    let mut lineno = 0;
    loop {
        buf.clear();
        let got = lines
            .read_until(b'\n', &mut buf)
            .map_err(|e| damaged(e.to_string()))?;
        if got == 0 {
            break;
        }
        lineno += 1;
        if buf.iter().all(u8::is_ascii_whitespace) {
            continue;
        }
        let run: Run = serde_json::from_slice(&buf).map_err(|e| {
            IdentError::Record(format!(
                "{path}: line {lineno} of the archive is not a run ({{\"name\": ..., \"samples\": [[t, x, y, z], ...]}}): {e}"
            ))
        })?;
        let columns = COLUMNS
            .iter()
            .enumerate()
            .map(|(k, h)| Column {
                header: h.to_string(),
                values: run.samples.iter().map(|s| s[k]).collect(),
                kind: CellKind::Number,
                first_bad: None,
                missed: 0,
            })
            .collect();
        let table = Table {
            path: format!("{path} (run \"{}\")", run.name),
            columns,
            // a sample's place in its run stands for its line
            lines: (1..=run.samples.len()).collect(),
            metadata: Vec::new(),
            header_line: 0,
            separator: ',',
            family: Some(FAMILY),
            stated_rate: None,
            trailer: Vec::new(),
            notes: Vec::new(),
        };
        runs.push((run.name, table));
    }
    if runs.is_empty() {
        return Err(IdentError::Record(format!(
            "{path}: the archive holds no run"
        )));
    }
    Ok(runs)
}
