//! Finding where a dotted key stands in a TOML text, for error messages.
//!
//! serde reports spans only for syntax and type errors; a value that parses but
//! is out of range is found here by scanning table headers and `key =` lines.
//! It understands `[a.b]` headers, `key = value` lines and inline tables one
//! level deep (`section = { width = ... }`), which is what scene files use.

/// 1-based (line, column) of the value of `dotted` (e.g. "beam.length"), if present.
pub fn locate_key(text: &str, dotted: &str) -> Option<(usize, usize)> {
    let parts: Vec<&str> = dotted.split('.').collect();
    let mut table: Vec<String> = Vec::new();
    for (ln, raw) in text.lines().enumerate() {
        let line = raw.split('#').next().unwrap_or("");
        let trimmed = line.trim();
        if trimmed.starts_with('[') && trimmed.ends_with(']') {
            table = trimmed
                .trim_matches(|c| c == '[' || c == ']')
                .split('.')
                .map(|s| s.trim().to_string())
                .collect();
            continue;
        }
        let Some(eq) = line.find('=') else { continue };
        let key = line[..eq].trim();
        let mut path: Vec<String> = table.clone();
        path.extend(
            key.split('.')
                .map(|s| s.trim().trim_matches('"').to_string()),
        );
        let value_col = eq + 1 + (line[eq + 1..].len() - line[eq + 1..].trim_start().len()) + 1;
        if path.len() == parts.len() && path.iter().zip(&parts).all(|(a, b)| a == b) {
            return Some((ln + 1, value_col));
        }
        // one level of inline table: key = { inner = ... }
        if path.len() + 1 == parts.len() && path.iter().zip(&parts).all(|(a, b)| a == b) {
            let rest = &line[eq + 1..];
            if let Some(pos) = find_inline_key(rest, parts[parts.len() - 1]) {
                return Some((ln + 1, eq + 2 + pos));
            }
            return Some((ln + 1, value_col));
        }
    }
    None
}

fn find_inline_key(s: &str, key: &str) -> Option<usize> {
    let mut start = 0;
    while let Some(i) = s[start..].find(key) {
        let at = start + i;
        let before_ok = at == 0
            || !s.as_bytes()[at - 1].is_ascii_alphanumeric() && s.as_bytes()[at - 1] != b'_';
        let after = &s[at + key.len()..];
        if before_ok && after.trim_start().starts_with('=') {
            return Some(at);
        }
        start = at + key.len();
    }
    None
}

/// 1-based (line, column) of a byte offset.
pub fn line_column(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rfind('\n').map(|p| offset - p).unwrap_or(offset + 1);
    (line, col)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_keys_in_tables_and_inline_tables() {
        let t = "name = \"x\"\n[beam]\nlength = 0.45\nsection = { shape = \"circle\", diameter = 0.004 }\n[beam.damping]\nratio = 0.1\n";
        assert_eq!(locate_key(t, "beam.length"), Some((3, 10)));
        assert_eq!(locate_key(t, "beam.damping.ratio"), Some((6, 9)));
        assert_eq!(locate_key(t, "beam.section.diameter").map(|p| p.0), Some(4));
        assert_eq!(locate_key(t, "hub.mass"), None);
        assert_eq!(line_column(t, 0), (1, 1));
        assert_eq!(line_column(t, 11), (2, 1));
    }
}
