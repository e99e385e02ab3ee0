//! Rows out of time order and timestamps written twice, as loggers that
//! buffer their reads produce them: a row a step or two early is put back
//! in its place; a later row with the same timestamp as an earlier one is
//! dropped (the read written twice); a clock that jumps back further (a
//! reset) is refused with its line, for the file to be split there. Each
//! repair is said, with its lines.

/// A backward step up to this many median steps is a row out of place;
/// past it, the clock was reset.
pub const MAX_DISORDER_STEPS: f64 = 5.0;

/// Puts the rows of `columns` (the time first; `lines` each row's line in
/// the file, kept in step) in time order and drops duplicated timestamps,
/// saying what it did in `warnings`. `time` is the time column's header
/// and `column` its number, for the refusal of a reset clock.
pub fn in_time_order(
    columns: &mut [Vec<f64>],
    lines: &mut Vec<usize>,
    time: &str,
    column: usize,
    warnings: &mut Vec<String>,
) -> Result<(), String> {
    let t = &columns[0];
    if t.windows(2).all(|w| w[1] > w[0]) {
        return Ok(());
    }
    let mut steps: Vec<f64> = t
        .windows(2)
        .map(|w| w[1] - w[0])
        .filter(|d| *d > 0.0)
        .collect();
    steps.sort_by(f64::total_cmp);
    let dt = steps.get(steps.len() / 2).copied().unwrap_or(0.0);
    if let Some(k) = (1..t.len()).find(|&k| t[k - 1] - t[k] > MAX_DISORDER_STEPS * dt) {
        return Err(format!(
            "line {}, column {column} (\"{time}\"): time jumps back by {:.6} s (from {} s to {} s), more than {MAX_DISORDER_STEPS} sample periods: the clock was reset; split the file there",
            lines[k],
            t[k - 1] - t[k],
            t[k - 1],
            t[k]
        ));
    }
    // back in order: a stable sort by time keeps a duplicate's first row first
    let mut order: Vec<usize> = (0..t.len()).collect();
    order.sort_by(|&a, &b| t[a].total_cmp(&t[b]));
    let moved: Vec<usize> = order
        .iter()
        .enumerate()
        .filter(|&(at, &from)| at != from)
        .map(|(_, &from)| lines[from])
        .collect();
    // the later rows with a timestamp already seen
    let mut keep: Vec<usize> = Vec::with_capacity(order.len());
    let mut dropped = Vec::new();
    for &r in &order {
        match keep.last() {
            Some(&prev) if t[prev] == t[r] => dropped.push(lines[r]),
            _ => keep.push(r),
        }
    }
    if !moved.is_empty() {
        warnings.push(format!(
            "{} row(s) out of time order (first at line {}) put back in order",
            moved.len(),
            moved.iter().min().copied().unwrap_or(0)
        ));
    }
    if !dropped.is_empty() {
        let shown: Vec<String> = dropped.iter().take(4).map(|l| l.to_string()).collect();
        warnings.push(format!(
            "{} row(s) repeat an earlier row's timestamp (line {}{}): the repeats are left out",
            dropped.len(),
            shown.join(", "),
            if dropped.len() > 4 { ", …" } else { "" }
        ));
    }
    for c in columns.iter_mut() {
        *c = keep.iter().map(|&r| c[r]).collect();
    }
    *lines = keep.iter().map(|&r| lines[r]).collect();
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn swapped_rows_are_put_back_repeats_dropped_and_a_reset_refused() {
        let mut cols = vec![
            vec![0.0, 0.01, 0.03, 0.02, 0.04, 0.04, 0.05],
            vec![0.0, 1.0, 3.0, 2.0, 4.0, 9.0, 5.0],
        ];
        let mut lines: Vec<usize> = (2..9).collect();
        let mut w = Vec::new();
        in_time_order(&mut cols, &mut lines, "t", 1, &mut w).unwrap();
        assert_eq!(cols[0], [0.0, 0.01, 0.02, 0.03, 0.04, 0.05]);
        assert_eq!(
            cols[1],
            [0.0, 1.0, 2.0, 3.0, 4.0, 5.0],
            "the first of a repeat is kept"
        );
        assert_eq!(lines, [2, 3, 5, 4, 6, 8]);
        assert!(
            w[0].contains("2 row(s) out of time order (first at line 4)"),
            "{w:?}"
        );
        assert!(w[1].contains("line 7"), "{w:?}");
        // a clock reset a second back: refused where it happens
        let mut cols = vec![vec![1.0, 1.01, 1.02, 1.03, 0.0, 0.01]];
        let e = in_time_order(
            &mut cols,
            &mut vec![2, 3, 4, 5, 6, 7],
            "t",
            1,
            &mut Vec::new(),
        )
        .unwrap_err();
        assert!(e.contains("line 6") && e.contains("reset"), "{e}");
    }
}
