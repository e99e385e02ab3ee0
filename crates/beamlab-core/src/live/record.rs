//! What came in, written as it comes: a CSV of the device's own rows (its
//! time stamps, its components in SI, headers with their units) that
//! `beamlab identify` and `replay://` read back with no flag. Each write is
//! flushed, so a stream ended by Ctrl+C, a crash or a pulled cable keeps
//! every row it delivered.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use super::error::LiveError;
use super::rows::{Device, Row};
use crate::ident::analysis::OutputKind;

/// A record being written.
pub struct Recorder {
    path: PathBuf,
    out: BufWriter<File>,
    axes: usize,
    rows: usize,
}

impl Recorder {
    /// Creates `path` for `device`'s rows, its header written.
    pub fn create(path: &Path, device: &Device) -> Result<Self, LiveError> {
        let bad = |e: std::io::Error| {
            LiveError::Open(format!("{}: cannot write the record: {e}", path.display()))
        };
        let mut out = BufWriter::new(File::create(path).map_err(bad)?);
        let (name, unit) = match device.output_kind {
            OutputKind::Acceleration => ("acc", "m/s^2"),
            _ => ("position", "m"),
        };
        let mut header = String::from("time [s]");
        for a in &device.axes {
            header.push_str(&format!(",{name}_{a} [{unit}]"));
        }
        writeln!(out, "{header}").map_err(bad)?;
        Ok(Self {
            path: path.to_path_buf(),
            out,
            axes: device.axes.len(),
            rows: 0,
        })
    }

    /// Appends `rows`, flushed.
    pub fn write(&mut self, rows: &[Row]) -> Result<(), LiveError> {
        let bad = |e: std::io::Error| {
            LiveError::Open(format!(
                "{}: cannot write the record: {e}",
                self.path.display()
            ))
        };
        for r in rows {
            let mut line = format!("{:.6}", r.t_s);
            for v in &r.values[..self.axes] {
                line.push_str(&format!(",{v:.6e}"));
            }
            writeln!(self.out, "{line}").map_err(bad)?;
        }
        self.rows += rows.len();
        self.out.flush().map_err(bad)
    }

    /// Where it is written, and how many rows so far.
    pub fn written(&self) -> (&Path, usize) {
        (&self.path, self.rows)
    }
}
