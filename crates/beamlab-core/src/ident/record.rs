//! A measured record from a table (`table` reads the text): a time column,
//! an optional hub column and one or more output columns, chosen by name
//! (`read_csv`) or by `recognise` (`assemble`).
//!
//! Units come from the header (`[mm]`, `_mm`, `[m]`, `[g]`, `[m/s^2]`,
//! `(m/s^2)`, `(mm/s^2)`; time `[ms]`, `_ms`, `[s]`) or from the caller; a
//! time column of date-time stamps is in seconds already. Every bad cell is
//! reported with its file, line and column.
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
pub fn unit_of(header: &str) -> (String, Option<f64>) {
    let h = header.trim();
    // brackets, parentheses (as phone apps write them) or an underscore
    const SUFFIXES: [(&str, f64); 26] = [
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
        ("(mm/s²)", 1e-3),
        ("[mm/s^2]", 1e-3),
        ("[mm/s²]", 1e-3),
        ("(mm/s2)", 1e-3),
    ];
    for (suffix, scale) in SUFFIXES {
        if let Some(base) = h.strip_suffix(suffix) {
            return (base.trim().to_string(), Some(scale));
        }
    }
    (h.to_string(), None)
}

/// The time column read as a sample counter, when `--rate` gives the
/// rate, or when its values are whole numbers with no unit and a `#` line
/// names a rate (a USB IMU logger writes `# data rate: 400 Hz` and then a
/// counter); else `t` as it is. Says which, and from where, in `warnings`.
fn counter_time(
    t: Vec<f64>,
    header: &str,
    time: &TimeReading,
    stated: Option<(f64, String)>,
    warnings: &mut Vec<String>,
) -> Vec<f64> {
    let whole = t.iter().all(|v| v.fract() == 0.0);
    let (rate, from) = match time.rate_hz {
        Some(r) => (r, "as given".to_string()),
        None if whole && unit_of(header).1.is_none() && !time.scale_given => match stated {
            Some((r, from)) => (r, from),
            None => return t,
        },
        None => return t,
    };
    warnings.push(format!(
        "time from the sample counter \"{header}\" at {} Hz ({from})",
        super::format_rate(rate)
    ));
    t.iter().map(|v| v / rate).collect()
}

/// How the time column is read: its scale to seconds when its header does
/// not say, whether the caller gave that scale, and the counter's rate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TimeReading {
    /// Scale to seconds (1 when nobody said).
    pub scale: f64,
    /// The scale came from the caller (`--time-units`), so the column is
    /// never a counter read at the file's rate.
    pub scale_given: bool,
    /// `--rate`: the column is a sample counter at this rate (Hz).
    pub rate_hz: Option<f64>,
}

/// The columns of a table that make a record, by index, each with its
/// scale to SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Selection {
    /// The time column and how to read it.
    pub time: (usize, TimeReading),
    /// The hub column, if any, and its scale.
    pub input: Option<(usize, f64)>,
    /// The output columns and their scales.
    pub outputs: Vec<(usize, f64)>,
}

/// Parses `text` (from `path`, for messages) with the columns `cols` names.
pub fn read_csv(text: &str, path: &str, cols: &CsvColumns) -> Result<Record, IdentError> {
    let table = super::table::read_table(text.as_bytes(), path)?;
    let bad = |m: String| IdentError::Record(format!("{path}: {m}"));
    let found = find_columns(&table.headers(), cols).map_err(bad)?;
    let selection = Selection {
        time: (
            found.time.0,
            TimeReading {
                scale: found.time.1,
                scale_given: cols.time_scale.is_some(),
                rate_hz: cols.rate_hz,
            },
        ),
        input: found.input,
        outputs: found.outputs,
    };
    assemble(&table, &selection)
}

/// The record `selection` picks out of `table`: missed reads repaired,
/// a counter timed, rows put in time order, a jittered clock resampled.
pub fn assemble(table: &super::table::Table, selection: &Selection) -> Result<Record, IdentError> {
    let path = &table.path;
    let bad = |m: String| IdentError::Record(format!("{path}: {m}"));
    let (ti, time) = selection.time;
    let mut indices = vec![(ti, time.scale)];
    indices.extend(selection.input);
    indices.extend(selection.outputs.iter().copied());
    let headers = table.headers();
    let mut warnings = Vec::new();
    // a record with no missed read and no text needs no repair: its
    // columns as they are (the common case, and a long record's copies
    // are most of its assembly)
    let whole = indices.iter().all(|&(i, _)| {
        let c = &table.columns[i];
        c.missed == 0 && c.first_bad.is_none()
    });
    let (mut columns, mut kept_lines) = if whole {
        let columns: Vec<Vec<f64>> = indices
            .iter()
            .map(|&(i, scale)| table.columns[i].values.iter().map(|v| v * scale).collect())
            .collect();
        (columns, table.lines.clone())
    } else {
        let rows = indices
            .iter()
            .map(|&(i, scale)| table.cells(i, scale))
            .collect::<Result<Vec<_>, _>>()
            .map_err(bad)?;
        let names: Vec<&str> = indices.iter().map(|&(i, _)| headers[i]).collect();
        let repaired =
            super::gaps::repair(&rows, &table.lines, &names, &mut warnings).map_err(bad)?;
        drop(rows);
        let mut kept_lines = table.lines[repaired.first_row..].to_vec();
        kept_lines.truncate(repaired.columns[0].len());
        (repaired.columns, kept_lines)
    };
    columns[0] = counter_time(
        std::mem::take(&mut columns[0]),
        headers[ti],
        &time,
        table.stated_rate(),
        &mut warnings,
    );
    warnings.extend(table.notes.iter().cloned());
    super::order::in_time_order(
        &mut columns,
        &mut kept_lines,
        headers[ti],
        ti + 1,
        &mut warnings,
    )
    .map_err(bad)?;
    let t = columns.remove(0);
    let inp = if selection.input.is_some() {
        Some(columns.remove(0))
    } else {
        None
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
        (t, inp, outputs, 1.0 / dt_mean)
    } else {
        let mut sorted = steps;
        sorted.sort_by(f64::total_cmp);
        warnings.push(jitter_warning(&t, &sorted, dt));
        let n = ((t[t.len() - 1] - t[0]) / dt).floor() as usize + 1;
        let grid: Vec<f64> = (0..n).map(|k| t[0] + k as f64 * dt).collect();
        let input = inp.map(|x| resample_uniform(&t, &x, &grid));
        let outputs = outputs
            .iter()
            .map(|y| resample_uniform(&t, y, &grid))
            .collect();
        (grid, input, outputs, 1.0 / dt)
    };
    let output_names = selection
        .outputs
        .iter()
        .map(|&(i, _)| unit_of(headers[i]).0);
    Ok(Record {
        rate_hz,
        t_s: t_uniform,
        input,
        outputs: output_names.zip(outputs).collect(),
        warnings,
    })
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
        return Err("no output column given".into());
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

/// The record's steps, sorted, and their median (s); a gap of more than
/// `MAX_GAP_STEPS` median steps is refused (the record should be split
/// there).
fn median_step(t: &[f64]) -> Result<(Vec<f64>, f64), String> {
    let mut steps: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    // the median by selection: a long record's full sort costs more than
    // the rest of its assembly (the steps come back in no order)
    let mid = steps.len() / 2;
    let dt = *steps.select_nth_unstable_by(mid, f64::total_cmp).1;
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
