//! A measured record from CSV, as spreadsheets, loggers and cameras write
//! them: a time column, an optional hub column and one or more output
//! columns, chosen by name.
//!
//! The reader takes what real files carry: a UTF-8 byte-order mark, CRLF line
//! ends, `#` comment lines, `,`, `;` or tab separators (the header decides),
//! decimal commas when the separator is `;`, and units in the header
//! (`[mm]`, `_mm`, `[m]`, `[g]`, `[m/s^2]`, `(m/s^2)`; time `[ms]`, `_ms`,
//! `[s]`) or from the caller; a time column of date-time stamps
//! (`2026-12-19 17:23:55.4640`) is read in seconds. Every bad cell is reported with its file, line and column.
//!
//! A missed read (an empty cell, `NaN`, `-`, `n/a`) is not a refusal:
//! `gaps` interpolates a short run of them and splits the record at a long
//! one, and says which lines it touched; `order` puts rows a step out of
//! place back in time order and leaves out a timestamp written twice.
//!
//! Timestamps need not be uniform: a camera's ±4 ms jitter is resampled onto
//! a uniform grid at the median step by a cubic spline, with a warning that
//! names the jitter. Only a gap longer than five sample periods is refused,
//! and the message says where it is.

use super::IdentError;
use super::resample::resample_uniform;

/// Standard gravity (m/s² per g), for accelerometer columns in g.
pub const STANDARD_GRAVITY_M_S2: f64 = 9.80665;

/// Jitter below this fraction of the step is taken as uniform sampling
/// (the rounding of printed timestamps).
const UNIFORM_TOLERANCE: f64 = 0.01;

/// A gap longer than this many median steps is refused rather than bridged.
const MAX_GAP_STEPS: f64 = 5.0;

/// Which columns to read and how to scale them.
#[derive(Debug, Clone, PartialEq)]
pub struct CsvColumns {
    /// The time column's name.
    pub time: String,
    /// The hub column's name, or `None` for a free decay without one.
    pub input: Option<String>,
    /// Output columns' names (at least one).
    pub outputs: Vec<String>,
    /// Scale of the time column to seconds when its header does not say.
    pub time_scale: Option<f64>,
    /// Scale of the hub column to SI when its header does not say.
    pub input_scale: Option<f64>,
    /// Scale of the output columns to SI when their headers do not say.
    pub output_scale: Option<f64>,
    /// The time column is a sample counter at this rate (Hz) (`--rate`);
    /// without it, a counter is read at the rate the file's `#` lines give.
    pub rate_hz: Option<f64>,
}

/// A uniformly sampled record.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Times (s), uniform.
    pub t_s: Vec<f64>,
    /// The hub column (m or m/s²), if the record has one.
    pub input: Option<Vec<f64>>,
    /// Output columns (SI), with their header names.
    pub outputs: Vec<(String, Vec<f64>)>,
    /// Sample rate (Hz).
    pub rate_hz: f64,
    /// What was done to the record on the way in (resampling), for the report.
    pub warnings: Vec<String>,
}

/// The unit scale a header's suffix gives (to SI), and the bare name.
fn unit_of(header: &str) -> (String, Option<f64>) {
    let h = header.trim();
    // brackets, parentheses (as phone apps write them) or an underscore
    const SUFFIXES: [(&str, f64); 22] = [
        ("[mm]", 1e-3),
        ("_mm", 1e-3),
        ("(mm)", 1e-3),
        ("[m]", 1.0),
        ("_m", 1.0),
        ("(m)", 1.0),
        ("[ms]", 1e-3),
        ("_ms", 1e-3),
        ("(ms)", 1e-3),
        ("[s]", 1.0),
        ("_s", 1.0),
        ("(s)", 1.0),
        ("[g]", STANDARD_GRAVITY_M_S2),
        ("_g", STANDARD_GRAVITY_M_S2),
        ("(g)", STANDARD_GRAVITY_M_S2),
        ("[m/s^2]", 1.0),
        ("[m/s2]", 1.0),
        ("[m/s²]", 1.0),
        ("(m/s^2)", 1.0),
        ("(m/s2)", 1.0),
        ("(m/s²)", 1.0),
        ("(mm/s^2)", 1e-3),
    ];
    for (suffix, scale) in SUFFIXES {
        if let Some(base) = h.strip_suffix(suffix) {
            return (base.trim().to_string(), Some(scale));
        }
    }
    (h.to_string(), None)
}

/// The header line and its number: the first line that is not a comment;
/// or, when that line is already numbers, the last comment line before it
/// that names as many columns. A printer firmware's accelerometer dump
/// writes its header so, `#time,accel_x,accel_y,accel_z`, after `##`
/// status lines.
fn header_of<'a>(lines: impl Iterator<Item = (usize, &'a str)>) -> Option<(usize, &'a str)> {
    let mut commented: Option<(usize, &str)> = None;
    for (i, l) in lines {
        let trimmed = l.trim_start();
        if let Some(rest) = trimmed.strip_prefix('#') {
            // a `##` line is a status line, never a header
            if !rest.starts_with('#') {
                commented = Some((i, rest));
            }
            continue;
        }
        let sep = separator_of(l);
        let first = l.split(sep).next().unwrap_or("").trim().trim_matches('"');
        let numbers = parse_cell(first, sep, "").is_ok_and(|v| v.is_some());
        return match commented {
            Some((ci, c)) if numbers && c.split(sep).count() == l.split(sep).count() => {
                Some((ci, c))
            }
            _ => Some((i, l)),
        };
    }
    None
}

/// The time column read as a sample counter, when `--rate` gives the
/// rate, or when its values are whole numbers with no unit and a `#` line
/// names a rate (a USB IMU logger writes `# data rate: 400 Hz` and then a
/// counter); else `t` as it is. Says which, and from where, in `warnings`.
fn counter_time(
    t: Vec<f64>,
    header: &str,
    cols: &CsvColumns,
    text: &str,
    warnings: &mut Vec<String>,
) -> Vec<f64> {
    let whole = t.iter().all(|v| v.fract() == 0.0);
    let (rate, from) = match cols.rate_hz {
        Some(r) => (r, "--rate".to_string()),
        None if whole && unit_of(header).1.is_none() && cols.time_scale.is_none() => {
            match metadata_rate(text) {
                Some((r, line)) => (r, format!("the file's \"{line}\"")),
                None => return t,
            }
        }
        None => return t,
    };
    warnings.push(format!(
        "time from the sample counter \"{header}\" at {} Hz ({from})",
        super::format_rate(rate)
    ));
    t.iter().map(|v| v / rate).collect()
}

/// The sample rate a `#` metadata line names ("# data rate: 400 Hz",
/// "#ODR=1600Hz"), with the line.
fn metadata_rate(text: &str) -> Option<(f64, String)> {
    for line in text.lines() {
        let Some(body) = line.trim_start().strip_prefix('#') else {
            continue;
        };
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
                return Some((r, line.trim().to_string()));
            }
        }
    }
    None
}

/// The separator a header line uses: `;` or tab when present, else `,`.
fn separator_of(header: &str) -> char {
    if header.contains(';') {
        ';'
    } else if header.contains('\t') {
        '\t'
    } else {
        ','
    }
}

/// Parses `text` (from `path`, for messages).
pub fn read_csv(text: &str, path: &str, cols: &CsvColumns) -> Result<Record, IdentError> {
    let bad = |m: String| IdentError::Record(format!("{path}: {m}"));
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    // `lines` already drops the '\r' of CRLF line ends
    let numbered = || {
        text.lines()
            .enumerate()
            .map(|(i, l)| (i + 1, l.trim_end_matches('\r')))
            .filter(|(_, l)| !l.trim().is_empty())
    };
    let (header_line, header) =
        header_of(numbered()).ok_or_else(|| bad("the file has no header line".into()))?;
    let lines = numbered().filter(|&(i, l)| i > header_line && !l.trim_start().starts_with('#'));
    let sep = separator_of(header);
    let headers: Vec<&str> = header
        .split(sep)
        .map(|h| h.trim().trim_matches('"'))
        .collect();
    let Found {
        time: (ti, tscale),
        input,
        outputs: outs,
    } = find_columns(&headers, cols).map_err(bad)?;
    // every row's cells, a missed read as None, with its line number
    let mut scales = vec![tscale];
    scales.extend(input.map(|(_, s)| s));
    scales.extend(outs.iter().map(|&(_, s)| s));
    let mut indices = vec![ti];
    indices.extend(input.map(|(i, _)| i));
    indices.extend(outs.iter().map(|&(i, _)| i));
    let (rows, linenos) = read_rows(lines, sep, &headers, &indices, &scales).map_err(bad)?;
    let names: Vec<&str> = indices.iter().map(|&i| headers[i]).collect();
    let mut warnings = Vec::new();
    let repaired = super::gaps::repair(&rows, &linenos, &names, &mut warnings).map_err(bad)?;
    let mut kept_lines = linenos[repaired.first_row..].to_vec();
    let mut columns = repaired.columns;
    columns[0] = counter_time(
        std::mem::take(&mut columns[0]),
        headers[ti],
        cols,
        text,
        &mut warnings,
    );
    super::order::in_time_order(
        &mut columns,
        &mut kept_lines,
        headers[ti],
        ti + 1,
        &mut warnings,
    )
    .map_err(bad)?;
    let t = columns.remove(0);
    let inp = if input.is_some() {
        columns.remove(0)
    } else {
        Vec::new()
    };
    let outputs = columns;
    if t.len() < 32 {
        return Err(IdentError::TooShort(format!(
            "{path}: {} data rows; at least 32 are needed",
            t.len()
        )));
    }
    let (steps, dt) = median_step(&t).map_err(bad)?;
    let max_step_dev = steps.iter().map(|s| (s - dt).abs()).fold(0.0f64, f64::max);
    let (t_uniform, input, outputs, rate_hz) = if max_step_dev <= UNIFORM_TOLERANCE * dt {
        let dt_mean = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
        let input = input.map(|_| inp);
        (t, input, outputs, 1.0 / dt_mean)
    } else {
        warnings.push(jitter_warning(&t, &steps, dt));
        let n = ((t[t.len() - 1] - t[0]) / dt).floor() as usize + 1;
        let grid: Vec<f64> = (0..n).map(|k| t[0] + k as f64 * dt).collect();
        let input = input.map(|_| resample_uniform(&t, &inp, &grid));
        let outputs = outputs
            .iter()
            .map(|y| resample_uniform(&t, y, &grid))
            .collect();
        (grid, input, outputs, 1.0 / dt)
    };
    Ok(Record {
        rate_hz,
        t_s: t_uniform,
        input,
        outputs: cols.outputs.iter().cloned().zip(outputs).collect(),
        warnings,
    })
}

/// The cells of `indices`' columns in every data line, scaled, a missed
/// read as None, and each row's line number.
type Rows = (Vec<Vec<Option<f64>>>, Vec<usize>);

/// Reads the data lines' cells of the columns at `indices` (their
/// `scales` to SI); an unreadable cell is refused with its line and column.
fn read_rows<'a>(
    lines: impl Iterator<Item = (usize, &'a str)>,
    sep: char,
    headers: &[&str],
    indices: &[usize],
    scales: &[f64],
) -> Result<Rows, String> {
    let mut rows: Vec<Vec<Option<f64>>> = vec![Vec::new(); indices.len()];
    let mut linenos = Vec::new();
    for (lineno, line) in lines {
        let cells: Vec<&str> = line
            .split(sep)
            .map(|c| c.trim().trim_matches('"'))
            .collect();
        for (k, &i) in indices.iter().enumerate() {
            let name = headers.get(i).copied().unwrap_or("?");
            let raw = cells.get(i).copied().unwrap_or("");
            let at = format!("line {lineno}, column {} (\"{name}\")", i + 1);
            // the time column (the first) may be a date-time stamp, in s
            let value = match parse_cell(raw, sep, &at) {
                Err(e) if k == 0 => date_time_s(raw).ok_or(e)?.map(Some)?,
                other => other?.map(|v| v * scales[k]),
            };
            rows[k].push(value);
        }
        linenos.push(lineno);
    }
    Ok((rows, linenos))
}

/// The columns a record reads, each as (index, the scale its unit brings).
struct Found {
    time: (usize, f64),
    input: Option<(usize, f64)>,
    outputs: Vec<(usize, f64)>,
}

/// Where `cols`' columns are among the header's names, each with the scale
/// its unit brings (a name's bracketed unit, else the one given, else 1).
fn find_columns(headers: &[&str], cols: &CsvColumns) -> Result<Found, String> {
    let find = |name: &str| -> Result<(usize, Option<f64>), String> {
        headers
            .iter()
            .enumerate()
            .find_map(|(i, h)| {
                let (base, scale) = unit_of(h);
                (*h == name || base == name).then_some((i, scale))
            })
            .ok_or_else(|| {
                format!(
                    "no column \"{name}\"; the columns are: {}",
                    headers.join(", ")
                )
            })
    };
    let (ti, tscale) = find(&cols.time)?;
    let tscale = tscale.or(cols.time_scale).unwrap_or(1.0);
    let input = match &cols.input {
        Some(name) => {
            let (i, s) = find(name)?;
            Some((i, s.or(cols.input_scale).unwrap_or(1.0)))
        }
        None => None,
    };
    if cols.outputs.is_empty() {
        return Err("no output column given (--output COL)".into());
    }
    let outs = cols
        .outputs
        .iter()
        .map(|c| find(c).map(|(i, s)| (i, s.or(cols.output_scale).unwrap_or(1.0))))
        .collect::<Result<_, _>>()?;
    Ok(Found {
        time: (ti, tscale),
        input,
        outputs: outs,
    })
}

/// A date-time stamp as seconds since 1970 (UTC): `2026-12-19 17:23:55.4640`
/// as a phone app writes it, or with a `T` and a zone offset
/// (`2026-12-19T17:23:55.464Z`); a stamp without a zone is read as UTC
/// (only the differences between rows matter). None when `raw` is not one.
fn date_time_s(raw: &str) -> Option<Result<f64, String>> {
    let nanos = if let Ok(ts) = raw.parse::<jiff::Timestamp>() {
        ts.as_nanosecond()
    } else {
        let dt = raw.parse::<jiff::civil::DateTime>().ok()?;
        match jiff::tz::TimeZone::UTC.to_timestamp(dt) {
            Ok(ts) => ts.as_nanosecond(),
            Err(e) => return Some(Err(format!("{raw}: {e}"))),
        }
    };
    Some(Ok(nanos as f64 * 1e-9))
}

/// What loggers and spreadsheets write for a read they missed (compared
/// without case).
const MISSING: [&str; 7] = ["", "nan", "-", "n/a", "na", "null", "none"];

/// A cell's number, or None for a missed read (`MISSING`): a decimal comma
/// read as a point under the ';' separator; unreadable or infinite cells
/// refused, saying `at` (line, column and its name).
fn parse_cell(raw: &str, sep: char, at: &str) -> Result<Option<f64>, String> {
    if MISSING.iter().any(|m| raw.eq_ignore_ascii_case(m)) {
        return Ok(None);
    }
    let text: std::borrow::Cow<str> = if sep == ';' && raw.contains(',') {
        raw.replace(',', ".").into()
    } else {
        raw.into()
    };
    let v: f64 = text.parse().map_err(|_| {
        format!(
            "{at}: \"{raw}\" is not a number{}",
            if sep == ',' && raw.contains(';') {
                " (is the separator ';'? the header decides)"
            } else {
                ""
            }
        )
    })?;
    if !v.is_finite() {
        return Err(format!("{at}: {raw} is not a finite number"));
    }
    Ok(Some(v))
}

/// The record's steps, sorted, and their median (s); a gap of more than
/// `MAX_GAP_STEPS` median steps is refused (the record should be split
/// there).
fn median_step(t: &[f64]) -> Result<(Vec<f64>, f64), String> {
    let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    steps.sort_by(f64::total_cmp);
    let dt = steps[steps.len() / 2];
    if let Some(i) = (1..t.len()).find(|&i| t[i] - t[i - 1] > MAX_GAP_STEPS * dt) {
        return Err(format!(
            "a gap of {:.6} s between t = {} s and t = {} s (data rows {} and {}) is more than {MAX_GAP_STEPS} sample periods of {:.6} s: split the record there",
            t[i] - t[i - 1],
            t[i - 1],
            t[i],
            i,
            i + 1,
            dt
        ));
    }
    Ok((steps, dt))
}

/// What resampling a jittered clock onto a uniform grid of step `dt` says:
/// the steps' spread and the largest offset from a uniform clock.
fn jitter_warning(t: &[f64], sorted_steps: &[f64], dt: f64) -> String {
    let n = t.len();
    let jitter = t
        .iter()
        .enumerate()
        .map(|(i, ti)| ti - (t[0] + i as f64 * (t[n - 1] - t[0]) / (n - 1) as f64))
        .fold(0.0f64, |m, d| m.max(d.abs()));
    format!(
        "the timestamps are not uniform (steps from {:.4} to {:.4} ms around the median {:.4} ms, up to {:.4} ms off a uniform clock): resampled to a uniform {} Hz grid by a cubic spline",
        1e3 * sorted_steps[0],
        1e3 * sorted_steps[sorted_steps.len() - 1],
        1e3 * dt,
        1e3 * jitter,
        super::format_rate(1.0 / dt)
    )
}
