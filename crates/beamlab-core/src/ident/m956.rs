//! The accelerometer files of the printer firmware RepRapFirmware, as its
//! `M956` command writes them (`src/Accelerometers/Accelerometers.cpp`):
//! a header `Sample,X,Y,Z` naming only the axes asked for; one row per
//! sample, its number and then each axis in g; and a trailer
//! `Rate 1344, overflows 0`, the only place the rate is written.
//!
//! The firmware's other closing words are read here too. A capture that
//! never began holds "Failed to start accelerometer". One that broke off
//! ends its rows with "Failed to collect data from accelerometer", or, from
//! an accelerometer on an expansion board, "Received bad data" or
//! "Received mismatched data", and no trailer: its rows are kept, and the
//! rate must be given. An overflow is a batch of samples the accelerometer
//! dropped; the sample numbers run on over it, so the file cannot say
//! where.

use super::IdentError;
use super::asks::ASK_RATE;
use crate::setting::Refusal;

/// The family's name in reports.
pub const FAMILY: &str = "RepRapFirmware accelerometer file (M956)";

/// The trailer's first word.
const TRAILER: &str = "Rate ";

/// The words the firmware writes when a capture never starts.
const FAILED_START: &str = "Failed to start accelerometer";

/// The words it writes when a capture breaks off.
const BROKE_OFF: [&str; 3] = [
    "Failed to collect data from accelerometer",
    "Received bad data",
    "Received mismatched data",
];

/// Whether a row's first cell is one of the firmware's closing lines
/// rather than a sample.
pub(crate) fn is_closing_line(first_cell: &str) -> bool {
    // every sample's first cell is a number: one look at its first letter
    // settles nearly every row
    if !matches!(
        first_cell.trim_start().as_bytes().first(),
        Some(b'R' | b'F')
    ) {
        return false;
    }
    let c = first_cell.trim();
    c == TRAILER.trim() || c.starts_with(TRAILER) || c == FAILED_START || BROKE_OFF.contains(&c)
}

/// What to check on the printer when its accelerometer fails.
const CHECK: &str = "check the accelerometer's cable and its M955 configuration on the printer (M955 P<board> with no other parameters reports whether it is found), then run M956 again";

/// Refuses a file whose first line is the firmware's "Failed to start
/// accelerometer": the capture never began.
pub(crate) fn refuse_failed_start(first: &str, line: usize, path: &str) -> Result<(), IdentError> {
    if first.trim() == FAILED_START {
        return Err(failed_start(path, line));
    }
    Ok(())
}

/// The refusal of a capture that never began, its words at `line`.
fn failed_start(path: &str, line: usize) -> IdentError {
    IdentError::Record(format!(
        "{path}: line {line}: the printer wrote \"{FAILED_START}\": RepRapFirmware's capture never began, and the file holds no samples; {CHECK}"
    ))
}

/// Whether `headers` are M956's: `Sample`, then one to three of X, Y, Z in
/// that order.
fn is_m956(headers: &[&str]) -> bool {
    let axes: Vec<&str> = headers.iter().skip(1).map(|s| s.trim()).collect();
    headers.first().is_some_and(|s| s.trim() == "Sample")
        && !axes.is_empty()
        && axes.len() <= 3
        && axes.windows(2).all(|w| w[0] < w[1])
        && axes.iter().all(|a| ["X", "Y", "Z"].contains(a))
}

/// The trailer's rate and overflows: `Rate 1344, overflows 0`.
fn read_trailer(text: &str) -> Option<(f64, u64)> {
    let rest = text.trim().strip_prefix(TRAILER)?;
    let (rate, over) = rest.split_once(',')?;
    let over = over.trim().strip_prefix("overflows")?.trim();
    Some((rate.trim().parse().ok()?, over.parse().ok()?))
}

/// A table as this reader sees it: its headers, the header's line, each
/// data row's line, and the firmware's closing lines after them.
pub(crate) struct Seen<'a> {
    /// The file, for messages.
    pub path: &'a str,
    /// The headers, in order.
    pub headers: Vec<&'a str>,
    /// The header's line.
    pub header_line: usize,
    /// Each data row's line.
    pub lines: &'a [usize],
    /// The closing lines, with their lines.
    pub trailer: &'a [(usize, String)],
}

/// What an M956 file's closing lines say of it.
#[derive(Debug, Default)]
pub(crate) struct Adopted {
    /// The family, where the file is one of RepRapFirmware's.
    pub family: Option<&'static str>,
    /// The rate the trailer states (Hz), with where, in words.
    pub stated_rate: Option<(f64, String)>,
    /// Samples lost, a capture that broke off, in words.
    pub notes: Vec<String>,
}

/// Reads an M956 file's closing lines: its family, the trailer's rate,
/// and notes on samples lost or a capture that broke off. Refuses a
/// capture that never began, a trailer with no usable rate, and the
/// firmware's closing lines under another program's header.
pub(crate) fn adopt(t: &Seen) -> Result<Adopted, IdentError> {
    let mut out = Adopted::default();
    if t.trailer.is_empty() && !is_m956(&t.headers) {
        return Ok(out);
    }
    let path = t.path;
    let Some((line, text)) = t.trailer.first().cloned() else {
        // the header alone, or rows with nothing after them: a file cut
        // short (copied while it was written, or truncated)
        out.family = Some(FAMILY);
        out.notes.push(format!(
            "the file ends after line {} with no \"Rate …\" trailer: a capture cut short (copied before RepRapFirmware finished writing it?); its rate is not in the file",
            t.lines.last().copied().unwrap_or(t.header_line)
        ));
        return Ok(out);
    };
    if !is_m956(&t.headers) {
        return Err(IdentError::Record(format!(
            "{path}: line {line}: \"{text}\" is RepRapFirmware's closing line, but the header (line {}) is not its Sample,X,Y,Z: the file mixes two programs' output; keep one capture per file",
            t.header_line
        )));
    }
    out.family = Some(FAMILY);
    let rows = t.lines.len();
    if text.trim() == FAILED_START {
        return Err(failed_start(path, line));
    }
    if BROKE_OFF.contains(&text.trim()) {
        out.notes.push(format!(
            "the capture broke off at line {line} (\"{}\"): the {rows} samples before it are kept; the firmware writes its rate only in the trailer that then never came",
            text.trim()
        ));
        return Ok(out);
    }
    let Some((rate, overflows)) = read_trailer(&text) else {
        return Err(IdentError::Record(format!(
            "{path}: line {line}: \"{text}\" is not RepRapFirmware's trailer (expected \"Rate <Hz>, overflows <count>\")"
        )));
    };
    if !(rate.is_finite() && rate > 0.0) {
        return Err(Refusal::new(
            format!(
                "{path}: line {line}: the trailer \"{}\" gives a rate of {rate} Hz, which cannot time the samples (the accelerometer reported no rate)",
                text.trim()
            ),
            "give the sample rate the accelerometer was set to (M955 reports it)",
            &[ASK_RATE],
        )
        .into());
    }
    out.stated_rate = Some((
        rate,
        format!("RepRapFirmware's trailer \"{}\", line {line}", text.trim()),
    ));
    if overflows > 0 {
        out.notes.push(format!(
            "the accelerometer overflowed {overflows} time{} (the trailer, line {line}): at least {overflows} sample{} lost, anywhere among the {rows} rows, since the sample numbers run on over a loss; the times after each loss run early by what was lost",
            if overflows == 1 { "" } else { "s" },
            if overflows == 1 { " was" } else { "s were" },
        ));
    }
    if let Some((l, extra)) = t.trailer.get(1) {
        out.notes.push(format!(
            "line {l} (\"{}\") follows the trailer, and is not read",
            extra.trim()
        ));
    }
    Ok(out)
}
