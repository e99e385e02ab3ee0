//! Missed reads in a record: a logger that drops a sample writes an empty
//! cell (or `NaN`, `-`, `n/a`). A short run of them is bridged by linear
//! interpolation from its neighbours (in time, the time column by row); a
//! long one splits the record there, and the longest piece is kept; a run
//! at either end is cut off. Nothing is dropped without a line in the
//! report that says which lines and which column.

/// The longest run of missed reads bridged by interpolation (rows): a few
/// samples of a beam's ringing are a small part of its period at any rate
/// worth identifying from; a longer run hides what happened in it.
pub const MAX_BRIDGED_ROWS: usize = 3;

/// The record's columns with every missed read repaired, and the first row
/// (of the file's data rows) they start at.
#[derive(Debug, Clone, PartialEq)]
pub struct Repaired {
    /// The columns, in the order given, all of the same length.
    pub columns: Vec<Vec<f64>>,
    /// The index of the first data row kept.
    pub first_row: usize,
}

/// A run of missed reads in one column: its first row and its length.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Run {
    start: usize,
    len: usize,
}

/// The runs of None in `column`.
fn runs(column: &[Option<f64>]) -> Vec<Run> {
    let mut out = Vec::new();
    let mut k = 0;
    while k < column.len() {
        if column[k].is_none() {
            let start = k;
            while k < column.len() && column[k].is_none() {
                k += 1;
            }
            out.push(Run {
                start,
                len: k - start,
            });
        } else {
            k += 1;
        }
    }
    out
}

/// Lines `a`–`b` as a person reads them.
fn lines(linenos: &[usize], start: usize, len: usize) -> String {
    let (a, b) = (linenos[start], linenos[start + len - 1]);
    if a == b {
        format!("line {a}")
    } else {
        format!("lines {a}–{b}")
    }
}

/// Repairs `rows` (one column each, the time first; `names` their
/// headers, `linenos` each row's line in the file), saying what was done
/// in `warnings`. Refused when no piece of at least two rows is left.
pub fn repair(
    rows: &[Vec<Option<f64>>],
    linenos: &[usize],
    names: &[&str],
    warnings: &mut Vec<String>,
) -> Result<Repaired, String> {
    let n = linenos.len();
    let cut = cuts(rows, linenos, names, warnings);
    let (mut from, mut to) = longest_piece(&cut);
    // a short run in one column beside another column's cut: nothing to
    // bridge it from on that side, so the piece ends before it
    let missing_at = |k: usize| rows.iter().any(|c| c[k].is_none());
    while from < to && missing_at(from) {
        from += 1;
    }
    while to > from && missing_at(to - 1) {
        to -= 1;
    }
    if to < from + 2 {
        return Err("no stretch of the record is left between its missed reads".into());
    }
    if cut.iter().any(|&c| c) {
        warnings.push(format!(
            "identified on {} ({} of {} rows), the longest stretch without a long run of missed reads",
            lines(linenos, from, to - from),
            to - from,
            n
        ));
    }
    let mut columns: Vec<Vec<Option<f64>>> = rows.iter().map(|c| c[from..to].to_vec()).collect();
    bridge(&mut columns, &linenos[from..to], names, warnings);
    Ok(Repaired {
        columns: columns
            .into_iter()
            .map(|c| c.into_iter().map(|v| v.unwrap_or(f64::NAN)).collect())
            .collect(),
        first_row: from,
    })
}

/// The rows a long run of missed reads (or one at an end) cuts the record
/// at, each run said in `warnings`.
fn cuts(
    rows: &[Vec<Option<f64>>],
    linenos: &[usize],
    names: &[&str],
    warnings: &mut Vec<String>,
) -> Vec<bool> {
    let n = linenos.len();
    let mut cut = vec![false; n];
    for (c, column) in rows.iter().enumerate() {
        for r in runs(column) {
            let at_end = r.start == 0 || r.start + r.len == n;
            if at_end || r.len > MAX_BRIDGED_ROWS {
                cut[r.start..r.start + r.len]
                    .iter_mut()
                    .for_each(|x| *x = true);
                warnings.push(format!(
                    "{}: {} missed read(s) in \"{}\"{}",
                    lines(linenos, r.start, r.len),
                    r.len,
                    names[c],
                    if at_end {
                        ", at the record's end: cut off".to_string()
                    } else {
                        format!(
                            ", more than {MAX_BRIDGED_ROWS} in a row: the record is split there"
                        )
                    }
                ));
            }
        }
    }
    cut
}

/// The longest stretch of rows no cut falls in: [from, to).
fn longest_piece(cut: &[bool]) -> (usize, usize) {
    let n = cut.len();
    let (mut best, mut start): ((usize, usize), Option<usize>) = ((0, 0), None);
    for k in 0..=n {
        match (k < n && !cut[k], start) {
            (true, None) => start = Some(k),
            (false, Some(s)) => {
                if k - s > best.1 - best.0 {
                    best = (s, k);
                }
                start = None;
            }
            _ => {}
        }
    }
    best
}

/// Bridges the short runs inside `columns` (the time first, by row; the
/// others linearly in time), each column's said in `warnings`.
fn bridge(
    columns: &mut [Vec<Option<f64>>],
    linenos: &[usize],
    names: &[&str],
    warnings: &mut Vec<String>,
) {
    let index: Vec<f64> = (0..linenos.len()).map(|k| k as f64).collect();
    for c in 0..columns.len() {
        let short = runs(&columns[c]);
        if short.is_empty() {
            continue;
        }
        let along: Vec<f64> = if c == 0 {
            index.clone()
        } else {
            columns[0].iter().map(|v| v.unwrap_or(f64::NAN)).collect()
        };
        for r in &short {
            let (a, b) = (r.start - 1, r.start + r.len);
            let (xa, xb) = (along[a], along[b]);
            let (ya, yb) = (columns[c][a].unwrap_or(0.0), columns[c][b].unwrap_or(0.0));
            for k in r.start..b {
                let u = if xb > xa {
                    (along[k] - xa) / (xb - xa)
                } else {
                    0.5
                };
                columns[c][k] = Some(ya + u * (yb - ya));
            }
        }
        let count: usize = short.iter().map(|r| r.len).sum();
        let at: Vec<String> = short
            .iter()
            .take(4)
            .map(|r| lines(linenos, r.start, r.len))
            .collect();
        warnings.push(format!(
            "{count} missed read(s) in \"{}\" ({}{}) interpolated from their neighbours",
            names[c],
            at.join(", "),
            if short.len() > 4 { ", …" } else { "" }
        ));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn col(v: &[Option<f64>]) -> Vec<Option<f64>> {
        v.to_vec()
    }

    #[test]
    fn short_runs_are_bridged_long_ones_split_and_ends_cut() {
        let t: Vec<Option<f64>> = (0..12).map(|k| Some(f64::from(k))).collect();
        let mut y: Vec<Option<f64>> = (0..12).map(|k| Some(2.0 * f64::from(k))).collect();
        y[3] = None; // bridged
        y[0] = None; // at the start: cut off
        let linenos: Vec<usize> = (2..14).collect();
        let mut w = Vec::new();
        let r = repair(&[t.clone(), y.clone()], &linenos, &["t", "y"], &mut w).unwrap();
        assert_eq!(r.first_row, 1);
        assert_eq!(r.columns[1][2], 6.0, "linear between its neighbours");
        assert_eq!(r.columns[0].len(), 11);
        assert!(
            w.iter()
                .any(|l| l.contains("line 2") && l.contains("cut off")),
            "{w:?}"
        );
        assert!(
            w.iter()
                .any(|l| l.contains("line 5") && l.contains("interpolated")),
            "{w:?}"
        );
        // four in a row: split, the longer side kept
        let mut y2 = y.clone();
        y2[0] = Some(0.0);
        for k in 3..7 {
            y2[k] = None;
        }
        let mut w = Vec::new();
        let r = repair(&[t, col(&y2)], &linenos, &["t", "y"], &mut w).unwrap();
        assert_eq!((r.first_row, r.columns[0].len()), (7, 5));
        assert!(
            w.iter()
                .any(|l| l.contains("lines 5–8") && l.contains("split")),
            "{w:?}"
        );
        assert!(
            w.iter()
                .any(|l| l.contains("lines 9–13") && l.contains("5 of 12")),
            "{w:?}"
        );
    }

    #[test]
    fn a_record_of_missed_reads_is_refused() {
        let none = vec![None; 5];
        let e = repair(
            &[none.clone(), none],
            &[2, 3, 4, 5, 6],
            &["t", "y"],
            &mut Vec::new(),
        )
        .unwrap_err();
        assert!(e.contains("no stretch"), "{e}");
    }
}
