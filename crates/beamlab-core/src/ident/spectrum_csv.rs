//! The printer firmware's processed spectrum CSV (`calibrate_shaper.py
//! --csv`): a header `freq,psd_x,psd_y,psd_z,psd_xyz`, optionally followed
//! by one `name(freq)` column per fitted shaper, then a row per bin. As the
//! firmware's script reads it: a file whose header names the `mzv` shaper
//! holds the spectrum already normalised to the frequency; one without it
//! is normalised on reading.

use super::IdentError;
use super::psd::AxesSpectra;

/// The columns the file must have, in order.
pub const COLUMNS: [&str; 5] = ["freq", "psd_x", "psd_y", "psd_z", "psd_xyz"];

/// Whether `text`'s first line that is not a `#` comment is a spectrum
/// header.
pub fn is_spectrum_csv(text: &str) -> bool {
    text.lines()
        .find(|l| !l.trim_start().starts_with('#') && !l.trim().is_empty())
        .is_some_and(|l| l.trim_start().starts_with("freq,"))
}

/// A spectrum file read: the spectra, and whether they are normalised
/// already (the file carries fitted shapers).
#[derive(Debug, Clone, PartialEq)]
pub struct SpectrumFile {
    /// The spectra per axis; `axes` x, y, z; the sum is `psd_xyz`.
    pub spectra: AxesSpectra,
    /// `psd_xyz` as written.
    pub sum: Vec<f64>,
    /// The file's spectra are normalised to the frequency already.
    pub normalised: bool,
}

/// Reads a spectrum CSV (`path` for messages): a missing column, a bad
/// cell or a frequency that does not increase is refused with its line.
pub fn read_spectrum_csv(text: &str, path: &str) -> Result<SpectrumFile, IdentError> {
    let bad = |m: String| IdentError::Record(format!("{path}: {m}"));
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim_end_matches('\r')))
        .filter(|(_, l)| !l.trim().is_empty() && !l.trim_start().starts_with('#'));
    let (hline, header) = lines
        .next()
        .ok_or_else(|| bad("the file is empty".into()))?;
    let heads: Vec<&str> = header.split(',').map(str::trim).collect();
    for (k, want) in COLUMNS.iter().enumerate() {
        if heads.get(k) != Some(want) {
            return Err(bad(format!(
                "line {hline}: column {} is \"{}\", where a spectrum file has \"{want}\" (the columns must begin {})",
                k + 1,
                heads.get(k).copied().unwrap_or(""),
                COLUMNS.join(",")
            )));
        }
    }
    let normalised = heads.iter().skip(5).any(|h| h.starts_with("mzv("));
    let mut cols: [Vec<f64>; 5] = Default::default();
    for (lineno, line) in lines {
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        if cells.len() < 5 {
            return Err(bad(format!(
                "line {lineno}: {} cells, where the header names {}",
                cells.len(),
                heads.len()
            )));
        }
        for (k, col) in cols.iter_mut().enumerate() {
            let v: f64 = cells[k]
                .parse()
                .ok()
                .filter(|v: &f64| v.is_finite())
                .ok_or_else(|| {
                    bad(format!(
                        "line {lineno}, column {} (\"{}\"): \"{}\" is not a number",
                        k + 1,
                        COLUMNS[k],
                        cells[k]
                    ))
                })?;
            col.push(v);
        }
        let f = &cols[0];
        if f.len() > 1 && f[f.len() - 1] <= f[f.len() - 2] {
            return Err(bad(format!(
                "line {lineno}: the frequency {} Hz does not increase (the line before has {} Hz)",
                f[f.len() - 1],
                f[f.len() - 2]
            )));
        }
    }
    if cols[0].len() < 2 {
        return Err(bad("fewer than two frequency bins".into()));
    }
    let [freq, x, y, z, sum] = cols;
    Ok(SpectrumFile {
        spectra: AxesSpectra {
            freq_hz: freq,
            axes: [Some(x), Some(y), Some(z)],
            repairs: Vec::new(),
            series_mm: (Vec::new(), 0.0),
        },
        sum,
        normalised,
    })
}
