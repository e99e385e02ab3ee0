//! One cell of a record's table, and one column of them: what a cell's
//! text is (a number, a date-time stamp read as seconds since 1970 UTC, a
//! missed read, or text), read the same by the sequential and the
//! parallel readers (`table`, `rows`).

/// What loggers and spreadsheets write for a read they missed (compared
/// without case).
pub const MISSING: [&str; 7] = ["", "nan", "-", "n/a", "na", "null", "none"];

/// What a column's cells are.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CellKind {
    /// Numbers.
    Number,
    /// Date-time stamps, read as seconds since 1970 (UTC).
    DateTime,
}

/// One column of a table.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// Its header, as written (quotes and spaces trimmed).
    pub header: String,
    /// Its values, one a row; NaN where the read was missed or the cell is
    /// not a number.
    pub values: Vec<f64>,
    /// What its first readable cell was.
    pub kind: CellKind,
    /// The first cell that is neither a number, a date-time stamp nor a
    /// missed read: its line and its text.
    pub first_bad: Option<(usize, String)>,
    /// How many cells are missed reads.
    pub missed: usize,
}

impl Column {
    /// Whether the column holds numbers (or stamps) and nothing else.
    pub fn is_numeric(&self) -> bool {
        self.first_bad.is_none() && self.missed < self.values.len()
    }
}

/// A cell's value: Some(number) (a decimal comma read as a point under
/// the ';' separator), Some(NaN) for a missed read, None for text.
/// Infinite values are text here (no sensor writes them).
pub(super) fn cell_number(raw: &str, sep: char) -> Option<f64> {
    // a number first (nearly every cell is one), then a missed read
    if let Some(v) = plain_decimal(raw) {
        return Some(v);
    }
    let parsed = if sep == ';' && raw.contains(',') {
        raw.replace(',', ".").parse::<f64>()
    } else {
        raw.parse::<f64>()
    };
    if let Ok(v) = parsed
        && v.is_finite()
    {
        return Some(v);
    }
    if MISSING.iter().any(|m| raw.eq_ignore_ascii_case(m)) {
        return Some(f64::NAN);
    }
    None
}

/// Powers of ten a double holds exactly.
const EXACT_POWERS_OF_TEN: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// A plain decimal (`-12.345`, no exponent) whose digits make an integer
/// up to 2⁵³ with at most 22 after the point, read as that integer over
/// a power of ten: both exact, their quotient rounded once, so the value
/// is the correctly rounded one `str::parse` gives (Clinger's fast path),
/// several times sooner. None for anything else, which `parse` reads.
fn plain_decimal(raw: &str) -> Option<f64> {
    let b = raw.as_bytes();
    let (negative, digits) = match b.first()? {
        b'-' => (true, &b[1..]),
        b'+' => (false, &b[1..]),
        _ => (false, b),
    };
    let (mut m, mut after_point, mut point, mut any) = (0u64, 0usize, false, false);
    for &c in digits {
        match c {
            b'0'..=b'9' => {
                m = m.checked_mul(10)?.checked_add(u64::from(c - b'0'))?;
                after_point += usize::from(point);
                any = true;
            }
            b'.' if !point => point = true,
            _ => return None,
        }
    }
    if !any || m > (1u64 << 53) || after_point >= EXACT_POWERS_OF_TEN.len() {
        return None;
    }
    let v = m as f64 / EXACT_POWERS_OF_TEN[after_point];
    Some(if negative { -v } else { v })
}

/// A date-time stamp as seconds since 1970 (UTC): `2026-12-19 17:23:55.4640`
/// as a phone app writes it, or with a `T` and a zone offset
/// (`2026-12-19T17:23:55.464Z`); a stamp without a zone is read as UTC
/// (only the differences between rows matter). None when `raw` is not one.
pub fn date_time_s(raw: &str) -> Option<f64> {
    // a cheap test first: every stamp starts with a four-digit year and '-'
    let b = raw.as_bytes();
    if b.len() < 10 || !b[..4].iter().all(u8::is_ascii_digit) || b[4] != b'-' {
        return None;
    }
    let nanos = if let Ok(ts) = raw.parse::<jiff::Timestamp>() {
        ts.as_nanosecond()
    } else {
        let dt = raw.parse::<jiff::civil::DateTime>().ok()?;
        jiff::tz::TimeZone::UTC
            .to_timestamp(dt)
            .ok()?
            .as_nanosecond()
    };
    Some(nanos as f64 * 1e-9)
}

/// One cell's value for `col` (NaN for a missed read or text, whose first
/// instance the column keeps); the column's kind is set by its first
/// readable cell (`known`).
pub(super) fn read_cell(
    col: &mut Column,
    known: &mut bool,
    raw: &str,
    sep: char,
    line: usize,
) -> f64 {
    if let Some(v) = cell_number(raw, sep) {
        *known |= !v.is_nan();
        return v;
    }
    if let Some(s) = date_time_s(raw) {
        if !*known {
            *known = true;
            col.kind = CellKind::DateTime;
        }
        return s;
    }
    col.first_bad.get_or_insert_with(|| (line, raw.to_string()));
    f64::NAN
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_plain_decimal_is_read_as_the_standard_parser_reads_it() {
        // every kind of cell a logger writes, and the edges of the fast path
        let mut cells: Vec<String> = [
            "0",
            "-0.000",
            "5.",
            ".5",
            "+3.25",
            "1234.5678",
            "-9806.650",
            "100.000312",
            "9007199254740992",
            "9007199254740993",
            "0.1234567890123456789012",
            "12345678901234567890",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        let mut seed = 7u64;
        for _ in 0..20000 {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let v = ((seed >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 2e4;
            cells.push(format!("{v:.*}", (seed % 9) as usize));
        }
        for c in &cells {
            let want: f64 = c.parse().unwrap();
            if let Some(got) = plain_decimal(c) {
                assert_eq!(got.to_bits(), want.to_bits(), "{c}");
            }
            assert_eq!(
                cell_number(c, ',').map(f64::to_bits),
                Some(want.to_bits()),
                "{c}"
            );
        }
        // not plain: left to the standard parser, or text
        for c in ["1e3", "nan", "-", "1.2.3", "0x10", "", "inf"] {
            assert!(plain_decimal(c).is_none(), "{c}");
        }
    }
}
