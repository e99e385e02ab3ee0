//! A table's data rows read in parallel: the text after the header cut at
//! line ends into chunks, each chunk's rows split and their cells parsed
//! on its own thread, the chunks joined in order. Reading a printer's
//! 300,000-row dump is most of what `tune` and `psd` do, and a number's
//! parse is independent of every other's.
//!
//! It reads what the `csv` reader reads of a file with no quotes and no
//! bare carriage returns (`table` gives it those only): `#` comment lines
//! and blank lines skipped, rows of only empty cells skipped, a short row
//! padded with empty cells and a long one cut, each cell trimmed. A
//! column's kind and its first bad cell are those of the first chunk that
//! has one, so the result is the sequential reader's.

use rayon::prelude::*;

use super::IdentError;
use super::cells::{Column, read_cell};

/// Rows per chunk, about: small enough to share the work, large enough
/// that the joins cost nothing.
const CHUNK_BYTES: usize = 256 * 1024;

/// The rows read: every column's values, each row's line, and the
/// firmware's closing lines met among them.
pub(super) struct Rows {
    /// The columns, values filled.
    pub columns: Vec<Column>,
    /// Each data row's line (1-based).
    pub lines: Vec<usize>,
    /// Lines that are a firmware's closing words (`m956::is_closing_line`).
    pub trailer: Vec<(usize, String)>,
    /// What was left out, in words (a last row cut short).
    pub notes: Vec<String>,
}

/// One chunk's rows, lines counted from the chunk's start.
struct Chunk {
    columns: Vec<Column>,
    known: Vec<bool>,
    lines: Vec<usize>,
    trailer: Vec<(usize, String)>,
    newlines: usize,
}

/// Whether `text` can be read here: no quotes, no carriage return but
/// before a line feed.
pub(super) fn readable(text: &[u8]) -> bool {
    memchr::memchr(b'"', text).is_none()
        && memchr::memchr_iter(b'\r', text).all(|k| text.get(k + 1) == Some(&b'\n'))
}

/// Reads the rows of `text`, whose first byte is on line `first_line`,
/// into columns under `empty` (headers, no values); `sep` the separator,
/// `path` for messages.
pub(super) fn read(
    text: &[u8],
    first_line: usize,
    empty: &[Column],
    sep: char,
    path: &str,
) -> Result<Rows, IdentError> {
    let (text, notes) = without_a_cut_last_row(text, first_line);
    let chunks = split(text);
    let parsed: Vec<Result<Chunk, (usize, usize)>> = chunks
        .par_iter()
        .map(|c| read_chunk(c, empty, sep))
        .collect();
    // the whole length reserved once: growing by doubling would copy and
    // fault in a long record's columns several times over
    let total: usize = parsed
        .iter()
        .map(|c| c.as_ref().map_or(0, |c| c.lines.len()))
        .sum();
    let mut columns: Vec<Column> = empty.to_vec();
    for c in &mut columns {
        c.values.reserve_exact(total);
    }
    let mut known = vec![false; columns.len()];
    let (mut lines, mut trailer) = (Vec::with_capacity(total), Vec::new());
    let mut offset = first_line;
    for chunk in parsed {
        let chunk = chunk.map_err(|(line, column)| {
            IdentError::Record(format!(
                "{path}: line {}, column {column}: not text (a binary file?)",
                offset + line
            ))
        })?;
        for ((col, k), (part, pk)) in columns
            .iter_mut()
            .zip(known.iter_mut())
            .zip(chunk.columns.into_iter().zip(chunk.known))
        {
            if !*k && pk {
                *k = true;
                col.kind = part.kind;
            }
            if col.first_bad.is_none() {
                col.first_bad = part.first_bad.map(|(l, raw)| (offset + l, raw));
            }
            col.missed += part.missed;
            col.values.extend(part.values);
        }
        lines.extend(chunk.lines.into_iter().map(|l| offset + l));
        trailer.extend(chunk.trailer.into_iter().map(|(l, t)| (offset + l, t)));
        offset += chunk.newlines;
    }
    Ok(Rows {
        columns,
        lines,
        trailer,
        notes,
    })
}

/// The digits after the point of a cell (None without a point).
fn decimals(cell: &str) -> Option<usize> {
    cell.trim().split_once('.').map(|(_, d)| d.len())
}

/// `text` without its last row where that row was cut short: a file copied
/// while it was written ends in the middle of a row, with no line end, and
/// its last number cut (`-9861.337` read as `-99`). Such a row is known by
/// the digits of its last cell, which a logger writes to fixed decimals:
/// fewer than the row before has. With what was left out, in words.
fn without_a_cut_last_row(text: &[u8], first_line: usize) -> (&[u8], Vec<String>) {
    if text.last().is_none_or(|&c| c == b'\n') {
        return (text, Vec::new());
    }
    let Some(end) = memchr::memrchr(b'\n', text) else {
        return (text, Vec::new());
    };
    let before = memchr::memrchr(b'\n', &text[..end]).map_or(0, |k| k + 1);
    let (Ok(last), Ok(prev)) = (
        std::str::from_utf8(&text[end + 1..]),
        std::str::from_utf8(&text[before..end]),
    ) else {
        return (text, Vec::new());
    };
    let tail = |l: &str| {
        l.trim_end()
            .rsplit([',', ';', '\t'])
            .next()
            .map(str::to_string)
    };
    let (Some(a), Some(b)) = (tail(last), tail(prev)) else {
        return (text, Vec::new());
    };
    let cut = match (decimals(&a), decimals(&b)) {
        (None, Some(d)) => d > 0,
        (Some(x), Some(d)) => x < d,
        _ => false,
    };
    if !cut || prev.starts_with('#') {
        return (text, Vec::new());
    }
    let line = first_line + memchr::memchr_iter(b'\n', text).count();
    let said = format!(
        "the last row (line {line}, \"{}\") stops with no line end and its last number short of the row before's digits: a file cut short (copied while it was written?); the row is left out",
        last.trim_end()
    );
    (&text[..end + 1], vec![said])
}

/// `text` cut into chunks of about `CHUNK_BYTES`, each ending at a line
/// feed (the last at the end).
fn split(text: &[u8]) -> Vec<&[u8]> {
    let mut out = Vec::new();
    let mut start = 0;
    while start < text.len() {
        let at = (start + CHUNK_BYTES).min(text.len());
        let end = memchr::memchr(b'\n', &text[at - 1..]).map_or(text.len(), |k| at + k);
        out.push(&text[start..end]);
        start = end;
    }
    out
}

/// One chunk's rows; Err((line, column)) for a cell that is not UTF-8.
fn read_chunk(bytes: &[u8], empty: &[Column], sep: char) -> Result<Chunk, (usize, usize)> {
    // the chunk's text checked once; a chunk that is not UTF-8 is looked
    // through line by line for the cell that is not
    let Ok(text) = std::str::from_utf8(bytes) else {
        return Err(first_not_text(bytes, sep));
    };
    let mut columns: Vec<Column> = empty.to_vec();
    let mut known = vec![false; columns.len()];
    let rows_about = memchr::memchr_iter(b'\n', bytes).count() + 1;
    for c in &mut columns {
        c.values.reserve(rows_about);
    }
    let (mut lines, mut trailer) = (Vec::with_capacity(rows_about), Vec::new());
    let mut newlines = 0;
    let mut cells: Vec<&str> = Vec::with_capacity(columns.len() + 1);
    let mut start = 0;
    while start < text.len() {
        let end = memchr::memchr(b'\n', &bytes[start..]).map_or(text.len(), |k| start + k);
        let line_no = newlines;
        let mut line = &text[start..end];
        if end < text.len() {
            newlines += 1;
        }
        start = end + 1;
        if let Some(l) = line.strip_suffix('\r') {
            line = l;
        }
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        cells.clear();
        cells.extend(line.split(sep));
        if cells.iter().all(|c| c.is_empty()) {
            continue;
        }
        if super::m956::is_closing_line(cells[0]) {
            trailer.push((line_no, line.to_string()));
            continue;
        }
        for (k, (col, kn)) in columns.iter_mut().zip(known.iter_mut()).enumerate() {
            let raw = cells.get(k).map_or("", |c| c.trim());
            let v = read_cell(col, kn, raw, sep, line_no);
            if v.is_nan() {
                col.missed += 1;
            }
            col.values.push(v);
        }
        lines.push(line_no);
    }
    Ok(Chunk {
        columns,
        known,
        lines,
        trailer,
        newlines,
    })
}

/// Where in `bytes` the first cell that is not UTF-8 lies: its line (from
/// the chunk's start) and column (1-based).
fn first_not_text(bytes: &[u8], sep: char) -> (usize, usize) {
    for (line, l) in bytes.split(|&c| c == b'\n').enumerate() {
        if std::str::from_utf8(l).is_err() {
            let column = l
                .split(|&c| c == sep as u8)
                .position(|c| std::str::from_utf8(c).is_err())
                .unwrap_or(0);
            return (line, column + 1);
        }
    }
    (0, 1)
}
