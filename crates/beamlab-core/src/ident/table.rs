//! A delimited text record read into columns of numbers, as loggers, phone
//! apps, printer firmware and spreadsheets write them. The text after the
//! header is read into memory (records are capped at `open::MAX_FILE_BYTES`)
//! and its rows parsed in parallel chunks (`rows`); a file with quoted
//! cells or bare carriage returns goes through the `csv` crate's reader
//! instead.
//!
//! Before the data come the prelude's lines: `#` metadata lines (a logger's
//! `# data rate: 400 Hz`, a firmware's `##` status lines) and the header.
//! The header is the first line that is not a comment; or, when that line
//! is already numbers, the last single-`#` line before it that names as
//! many columns (a printer firmware writes `#time,accel_x,accel_y,accel_z`).
//! The header decides the separator (`;`, tab, else `,`); under `;` a
//! decimal comma is read as a point.
//!
//! Each cell is a number, a date-time stamp (read as seconds since 1970,
//! UTC), or a missed read (`MISSING`, kept as NaN for `gaps` to repair);
//! a column that holds text instead keeps its first such cell, so that it
//! is refused with its line only if it is the column asked for.

use std::io::BufRead;

use super::IdentError;
use super::cells::cell_number;
use super::cells::read_cell;
pub use super::cells::{CellKind, Column, MISSING, date_time_s};

/// The most prelude lines (metadata and blank lines) read before a header
/// must have come: a text file that never reaches one is not a record.
const MAX_PRELUDE_LINES: usize = 10_000;

/// A record's text read into columns.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The file, for messages.
    pub path: String,
    /// The columns, in the file's order.
    pub columns: Vec<Column>,
    /// Each data row's line in the file (1-based).
    pub lines: Vec<usize>,
    /// The `#` lines before the data, without their `#`s, with their lines.
    pub metadata: Vec<(usize, String)>,
    /// The header's line.
    pub header_line: usize,
    /// The separator.
    pub separator: char,
    /// The family of file, where its container already says (a `.stdata`
    /// archive's runs) or its own lines do (RepRapFirmware's M956 file);
    /// None for text whose headers tell.
    pub family: Option<&'static str>,
    /// A sample rate (Hz) the file states outside `#` lines, with where it
    /// says so in words (RepRapFirmware's trailer).
    pub stated_rate: Option<(f64, String)>,
    /// The firmware's own closing lines after the rows (RepRapFirmware's
    /// `Rate …` trailer, or the words it stopped with), with their lines.
    pub trailer: Vec<(usize, String)>,
    /// What the file's family says of the record, in words (samples lost,
    /// a capture that broke off), for the report.
    pub notes: Vec<String>,
}

impl Table {
    /// The sample rate (Hz) the file states, and where, in words: its
    /// family's own statement (RepRapFirmware's trailer), else a `#` line
    /// naming one (`metadata_rate`).
    pub fn stated_rate(&self) -> Option<(f64, String)> {
        self.stated_rate.clone().or_else(|| {
            metadata_rate(&self.metadata).map(|(r, line)| (r, format!("the file's \"{line}\"")))
        })
    }

    /// The headers, in order.
    pub fn headers(&self) -> Vec<&str> {
        self.columns.iter().map(|c| c.header.as_str()).collect()
    }

    /// A column's cells for `gaps`: a missed read as None; a text cell
    /// refused with its line and column.
    pub fn cells(&self, index: usize, scale: f64) -> Result<Vec<Option<f64>>, String> {
        let c = &self.columns[index];
        if let Some((line, raw)) = &c.first_bad {
            return Err(bad_cell(
                *line,
                index,
                &c.header,
                raw,
                self.separator,
                if raw.parse::<f64>().is_ok() {
                    "is not a finite number"
                } else {
                    "is not a number"
                },
            ));
        }
        Ok(c.values
            .iter()
            .map(|v| (!v.is_nan()).then_some(v * scale))
            .collect())
    }
}

/// The sample rate a `#` metadata line names ("# data rate: 400 Hz",
/// "#ODR=1600Hz"), with the line.
pub fn metadata_rate(metadata: &[(usize, String)]) -> Option<(f64, String)> {
    for (_, body) in metadata {
        let lower = body.to_lowercase();
        if !["rate", "odr", "frequency"]
            .iter()
            .any(|w| lower.contains(w))
        {
            continue;
        }
        let tokens: Vec<&str> = lower
            .split(|c: char| c.is_whitespace() || ":=,;".contains(c))
            .filter(|t| !t.is_empty())
            .collect();
        for (k, tok) in tokens.iter().enumerate() {
            let number = match tok.strip_suffix("hz") {
                Some(n) if !n.is_empty() => n,
                _ if tokens.get(k + 1).is_some_and(|n| n.starts_with("hz")) => tok,
                _ => continue,
            };
            if let Ok(r) = number.parse::<f64>()
                && r.is_finite()
                && r > 0.0
            {
                return Some((r, format!("#{}", body.trim_end())));
            }
        }
    }
    None
}

/// The message for an unreadable cell: where it is and what it says.
fn bad_cell(line: usize, index: usize, header: &str, raw: &str, sep: char, what: &str) -> String {
    let hint = if sep == ',' && raw.contains(';') {
        " (is the separator ';'? the header decides)"
    } else {
        ""
    };
    format!(
        "line {line}, column {} (\"{header}\"): \"{raw}\" {what}{hint}",
        index + 1
    )
}

/// One cell's value as a data row's is read: Some(number), Some(NaN) for
/// a missed read, None for text (a line of a live source, read as a file's
/// row would be).
pub fn cell_value(raw: &str, sep: char) -> Option<f64> {
    cell_number(raw.trim(), sep)
}

/// The separator a header line uses: `;` or tab when present, else `,`.
pub fn separator_of(header: &str) -> char {
    if header.contains(';') {
        ';'
    } else if header.contains('\t') {
        '\t'
    } else {
        ','
    }
}

/// Splits one line into cells as the data rows are split (quotes, the
/// separator), for the header and a header-less first row.
fn split_line(line: &str, sep: char) -> Vec<String> {
    let mut r = csv::ReaderBuilder::new()
        .delimiter(sep as u8)
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .from_reader(line.as_bytes());
    match r.records().next() {
        Some(Ok(rec)) => rec
            .iter()
            .map(|c| c.trim_matches('"').to_string())
            .collect(),
        _ => line.split(sep).map(|c| c.trim().to_string()).collect(),
    }
}

/// A line of the prelude, as text: refused when it is not UTF-8 or holds
/// NUL bytes (a binary file).
fn text_line(bytes: &[u8], line: usize, path: &str) -> Result<String, IdentError> {
    let binary = || {
        IdentError::Record(format!(
            "{path}: line {line} is not text (a binary file? beamlab reads CSV and tab-separated text records, and .stdata archives)"
        ))
    };
    if bytes.contains(&0) {
        return Err(binary());
    }
    let s = std::str::from_utf8(bytes).map_err(|_| binary())?;
    Ok(s.trim_end_matches(['\n', '\r']).to_string())
}

/// The prelude: the `#` lines, the header, and (for a `#` header) the
/// first data row's text, with their lines; the reader is left at the
/// line after the first non-comment line.
struct Prelude {
    metadata: Vec<(usize, String)>,
    header: (usize, String),
    first_row: Option<(usize, String)>,
    lines_read: usize,
}

/// Reads the prelude from `r` (see the module's words on the header).
fn read_prelude<R: BufRead>(r: &mut R, path: &str) -> Result<Prelude, IdentError> {
    let mut metadata = Vec::new();
    let mut buf = Vec::new();
    let mut lineno = 0;
    loop {
        buf.clear();
        let got = r
            .read_until(b'\n', &mut buf)
            .map_err(|e| IdentError::Record(format!("{path}: cannot read: {e}")))?;
        if got == 0 {
            return Err(IdentError::Record(if lineno == 0 {
                format!("{path}: the file is empty")
            } else {
                format!("{path}: the file has no header line and no data")
            }));
        }
        lineno += 1;
        let bytes = if lineno == 1 {
            buf.strip_prefix(b"\xef\xbb\xbf").unwrap_or(&buf)
        } else {
            &buf
        };
        let line = text_line(bytes, lineno, path)?;
        if line.trim().is_empty() {
            if lineno > MAX_PRELUDE_LINES {
                return Err(IdentError::Record(format!(
                    "{path}: no header line in the first {MAX_PRELUDE_LINES} lines"
                )));
            }
            continue;
        }
        if let Some(rest) = line.trim_start().strip_prefix('#') {
            metadata.push((lineno, rest.to_string()));
            if lineno > MAX_PRELUDE_LINES {
                return Err(IdentError::Record(format!(
                    "{path}: no header line in the first {MAX_PRELUDE_LINES} lines"
                )));
            }
            continue;
        }
        let sep = separator_of(&line);
        let cells = split_line(&line, sep);
        let first = cells.first().map(String::as_str).unwrap_or("");
        let numbers =
            cell_number(first, sep).is_some_and(|v| !v.is_nan()) || date_time_s(first).is_some();
        if !numbers {
            return Ok(Prelude {
                metadata,
                header: (lineno, line),
                first_row: None,
                lines_read: lineno,
            });
        }
        // a `##` line is a status line, never a header
        let commented = metadata
            .iter()
            .rev()
            .find(|(_, m)| !m.starts_with('#'))
            .filter(|(_, m)| split_line(m, sep).len() == cells.len())
            .cloned();
        return match commented {
            Some(h) => Ok(Prelude {
                metadata,
                header: h,
                first_row: Some((lineno, line)),
                lines_read: lineno,
            }),
            None => Err(IdentError::Record(format!(
                "{path}: line {lineno} is numbers, not a header: the first line that is not a comment must name the columns (for example t,accel_x)"
            ))),
        };
    }
}

/// A column for each header, no rows yet.
fn empty_columns(headers: &[String]) -> Vec<Column> {
    headers
        .iter()
        .map(|h| Column {
            header: h.clone(),
            values: Vec::new(),
            kind: CellKind::Number,
            first_bad: None,
            missed: 0,
        })
        .collect()
}

/// Reads a table from `r` (`path` for messages).
pub fn read_table<R: BufRead>(mut r: R, path: &str) -> Result<Table, IdentError> {
    let p = read_prelude(&mut r, path)?;
    super::m956::refuse_failed_start(&p.header.1, p.header.0, path)?;
    let sep = separator_of(&p.header.1);
    let headers = split_line(&p.header.1, sep);
    // the rows' text, from the first data row (the prelude's, under a `#`
    // header) on
    let (mut text, first_line) = match &p.first_row {
        Some((line, row)) => (format!("{row}\n").into_bytes(), *line),
        None => (Vec::new(), p.lines_read + 1),
    };
    r.read_to_end(&mut text)
        .map_err(|e| IdentError::Record(format!("{path}: cannot read: {e}")))?;
    let empty = empty_columns(&headers);
    // the common file, no quotes: its rows parsed in parallel
    let rows = if super::rows::readable(&text) {
        super::rows::read(&text, first_line, &empty, sep, path)?
    } else {
        read_quoted(&text, first_line, empty, sep, path)?
    };
    finish(path, rows, p, sep)
}

/// One quoted-file row's cells read into `columns` (`known`: each
/// column's kind is settled), padded with empty cells or cut to the
/// columns; nothing for a row of only empty cells. Err for a cell that is
/// not UTF-8.
fn push_cells(
    columns: &mut [Column],
    known: &mut [bool],
    line: usize,
    cells: &mut dyn Iterator<Item = Result<&str, ()>>,
    sep: char,
    path: &str,
) -> Result<bool, IdentError> {
    let mut row: Vec<Result<&str, ()>> = cells.collect();
    if row.iter().all(|c| matches!(c, Ok(s) if s.is_empty())) {
        return Ok(false);
    }
    row.resize(columns.len(), Ok(""));
    for (k, (col, cell)) in columns.iter_mut().zip(row).enumerate() {
        let raw = cell.map_err(|_| {
            IdentError::Record(format!(
                "{path}: line {line}, column {}: not text (a binary file?)",
                k + 1
            ))
        })?;
        let v = read_cell(col, &mut known[k], raw.trim_matches('"').trim(), sep, line);
        if v.is_nan() {
            col.missed += 1;
        }
        col.values.push(v);
    }
    Ok(true)
}

/// The rows of `text` (its first byte on line `first_line`) read by the
/// `csv` crate, for a file with quoted cells or bare carriage returns.
fn read_quoted(
    text: &[u8],
    first_line: usize,
    mut columns: Vec<Column>,
    sep: char,
    path: &str,
) -> Result<super::rows::Rows, IdentError> {
    let mut lines = Vec::new();
    let mut trailer: Vec<(usize, String)> = Vec::new();
    let mut kinds_known = vec![false; columns.len()];
    let mut push_row = |line: usize, cells: &mut dyn Iterator<Item = Result<&str, ()>>| {
        if push_cells(&mut columns, &mut kinds_known, line, cells, sep, path)? {
            lines.push(line);
        }
        Ok::<(), IdentError>(())
    };
    // the csv reader's own line count skips blank and comment lines: each
    // row's line comes from the text's own newlines
    let newlines: Vec<u64> = memchr::memchr_iter(b'\n', text).map(|k| k as u64).collect();
    let mut reader = csv::ReaderBuilder::new()
        .delimiter(sep as u8)
        .has_headers(false)
        .flexible(true)
        .comment(Some(b'#'))
        .from_reader(text);
    let mut seen = 0usize;
    let mut line_at = |byte: u64| {
        while seen < newlines.len() && newlines[seen] < byte {
            seen += 1;
        }
        first_line + seen
    };
    let mut rec = csv::ByteRecord::new();
    loop {
        match reader.read_byte_record(&mut rec) {
            Ok(false) => break,
            Ok(true) => {}
            Err(e) => {
                let line = e
                    .position()
                    .map_or(0, |q| q.line() as usize + first_line - 1);
                return Err(IdentError::Record(format!(
                    "{path}: line {line}: cannot read the row: {e}"
                )));
            }
        }
        // the record ends just before where the next begins: its line is
        // the one its last byte is on (csv's record start would count a
        // blank line skipped before it)
        let end = reader.position().byte();
        let line = line_at(end.saturating_sub(1));
        if let Some(first) = rec.get(0).and_then(|b| std::str::from_utf8(b).ok())
            && super::m956::is_closing_line(first)
        {
            let cells: Vec<&str> = rec
                .iter()
                .filter_map(|b| std::str::from_utf8(b).ok())
                .collect();
            trailer.push((line, cells.join(&sep.to_string())));
            continue;
        }
        push_row(
            line,
            &mut rec.iter().map(|b| std::str::from_utf8(b).map_err(|_| ())),
        )?;
    }
    Ok(super::rows::Rows {
        columns,
        lines,
        trailer,
        notes: Vec::new(),
    })
}

/// The table of the rows read, its family's closing lines adopted.
fn finish(path: &str, rows: super::rows::Rows, p: Prelude, sep: char) -> Result<Table, IdentError> {
    let cut = rows.notes;
    let mut table = Table {
        path: path.to_string(),
        columns: rows.columns,
        lines: rows.lines,
        metadata: p.metadata,
        header_line: p.header.0,
        separator: sep,
        family: None,
        stated_rate: None,
        trailer: rows.trailer,
        notes: Vec::new(),
    };
    let adopted = super::m956::adopt(&super::m956::Seen {
        path,
        headers: table.headers(),
        header_line: table.header_line,
        lines: &table.lines,
        trailer: &table.trailer,
    })?;
    table.family = adopted.family;
    table.stated_rate = adopted.stated_rate;
    table.notes = cut;
    table.notes.extend(adopted.notes);
    Ok(table)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_firmware_header_after_status_lines_and_a_bad_cell_kept_for_later() {
        let text = "##status ok\n#time,accel_x\n1.0,2.5\n1.5,x\n\n2.0,-\n";
        let t = read_table(text.as_bytes(), "a.csv").unwrap();
        assert_eq!(t.headers(), ["time", "accel_x"]);
        assert_eq!(t.lines, [3, 4, 6]);
        assert_eq!(t.columns[1].first_bad, Some((4, "x".into())));
        assert_eq!(t.columns[1].missed, 2);
        let e = t.cells(1, 1.0).unwrap_err();
        assert!(e.contains("line 4, column 2 (\"accel_x\")"), "{e}");
        // CRLF, a comment and a blank line among the rows: each row's own line
        let text = "t;y\r\n0;1,5\r\n# paused\r\n\r\n0,1;2\r\n0,2;3";
        let t = read_table(text.as_bytes(), "b.csv").unwrap();
        assert_eq!(t.lines, [2, 5, 6]);
        assert_eq!(t.columns[1].values, [1.5, 2.0, 3.0]);
    }
}
