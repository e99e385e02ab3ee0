//! A measured record from CSV: a time column, a hub column and one or more
//! deflection columns, chosen by name. Units: metres unless a header carries
//! a suffix (`[mm]`, `_mm`, `[m]`) or the caller overrides them. Every bad
//! cell is reported with its line and column; time must increase at a uniform
//! step (within 1 %).

use super::IdentError;

/// A uniformly sampled record.
#[derive(Debug, Clone, PartialEq)]
pub struct Record {
    /// Times (s).
    pub t_s: Vec<f64>,
    /// The hub column (m or m/s²).
    pub input: Vec<f64>,
    /// Deflection columns (m), with their header names.
    pub outputs: Vec<(String, Vec<f64>)>,
    /// Sample rate (Hz).
    pub rate_hz: f64,
}

/// The unit scale a header's suffix gives (to metres), and the bare name.
fn unit_of(header: &str) -> (String, Option<f64>) {
    let h = header.trim();
    for (suffix, scale) in [("[mm]", 1e-3), ("_mm", 1e-3), ("[m]", 1.0), ("_m", 1.0)] {
        if let Some(base) = h.strip_suffix(suffix) {
            return (base.trim().to_string(), Some(scale));
        }
    }
    (h.to_string(), None)
}

/// Parses `text` (from `path`, for messages). `scale_override` converts the
/// hub and deflection columns to metres when the headers do not say.
pub fn read_csv(
    text: &str,
    path: &str,
    time_col: &str,
    input_col: &str,
    output_cols: &[String],
    scale_override: Option<f64>,
) -> Result<Record, IdentError> {
    let bad = |m: String| IdentError::Record(format!("{path}: {m}"));
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty());
    let (_, header) = lines
        .next()
        .ok_or_else(|| bad("the file is empty".into()))?;
    let headers: Vec<&str> = header.split(',').map(|h| h.trim()).collect();
    let find = |name: &str| -> Result<(usize, Option<f64>), IdentError> {
        headers
            .iter()
            .enumerate()
            .find_map(|(i, h)| {
                let (base, scale) = unit_of(h);
                (*h == name || base == name).then_some((i, scale))
            })
            .ok_or_else(|| {
                bad(format!(
                    "no column \"{name}\"; the columns are: {}",
                    headers.join(", ")
                ))
            })
    };
    let (ti, _) = find(time_col)?;
    let (ii, iscale) = find(input_col)?;
    if output_cols.is_empty() {
        return Err(bad("no output column given (--output COL)".into()));
    }
    let outs: Vec<(usize, Option<f64>)> = output_cols
        .iter()
        .map(|c| find(c))
        .collect::<Result<_, _>>()?;
    let mut t = Vec::new();
    let mut input = Vec::new();
    let mut outputs: Vec<Vec<f64>> = vec![Vec::new(); outs.len()];
    for (lineno, line) in lines {
        let cells: Vec<&str> = line.split(',').map(|c| c.trim()).collect();
        let cell = |i: usize| -> Result<f64, IdentError> {
            let name = headers.get(i).copied().unwrap_or("?");
            let raw = cells.get(i).copied().unwrap_or("");
            if raw.is_empty() {
                return Err(bad(format!(
                    "line {}: column \"{name}\" is empty",
                    lineno + 1
                )));
            }
            let v: f64 = raw.parse().map_err(|_| {
                bad(format!(
                    "line {}: column \"{name}\": \"{raw}\" is not a number",
                    lineno + 1
                ))
            })?;
            if !v.is_finite() {
                return Err(bad(format!(
                    "line {}: column \"{name}\": {raw} is not a finite number",
                    lineno + 1
                )));
            }
            Ok(v)
        };
        let tv = cell(ti)?;
        if let Some(&prev) = t.last()
            && tv <= prev
        {
            return Err(bad(format!(
                "line {}: column \"{}\": time {tv} does not increase (previous {prev})",
                lineno + 1,
                headers[ti]
            )));
        }
        t.push(tv);
        input.push(cell(ii)? * iscale.or(scale_override).unwrap_or(1.0));
        for (k, &(oi, oscale)) in outs.iter().enumerate() {
            outputs[k].push(cell(oi)? * oscale.or(scale_override).unwrap_or(1.0));
        }
    }
    if t.len() < 32 {
        return Err(IdentError::TooShort(format!(
            "{path}: {} rows; at least 32 are needed",
            t.len()
        )));
    }
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    if let Some(i) = (1..t.len()).find(|&i| ((t[i] - t[i - 1]) - dt).abs() > 0.01 * dt) {
        return Err(bad(format!(
            "row {}: time step {} s differs from the mean step {dt} s by more than 1 %: resample the record to a uniform rate",
            i + 1,
            t[i] - t[i - 1]
        )));
    }
    Ok(Record {
        rate_hz: 1.0 / dt,
        t_s: t,
        input,
        outputs: output_cols.iter().cloned().zip(outputs).collect(),
    })
}
