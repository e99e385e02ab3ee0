//! Records bundled in one text file: an exam file's tap, chirp and step,
//! each a CSV held in a TOML `[[record]]` table (`name`, `about`, `csv`),
//! the whole file closed by a `check = "sha256:…"` line over every byte
//! before it, so that a hand edit is refused rather than identified.
//!
//! The bundle knows nothing of challenges: `challenge::exam` writes the
//! header table and the records, and `ident::open` reads a bundle's records
//! as an archive's runs (`--run tap` picks one).

use std::io::BufReader;

use sha2::{Digest, Sha256};

use super::IdentError;
use super::table::{Table, read_table};

/// How a bundle's first line begins: what `ident::open` sniffs.
pub const FIRST_LINE: &str = "# A beamlab exam";

/// The prefix of the closing line.
const CHECK_PREFIX: &str = "check = \"sha256:";

/// One record of a bundle.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Bundled {
    /// Its name: the run `--run` picks.
    pub name: String,
    /// What it is, in words.
    pub about: String,
    /// The record, as CSV text any record reader takes.
    pub csv: String,
}

/// Whether `head` (a file's first bytes) is a bundle's.
pub fn sniff(head: &[u8]) -> bool {
    head.starts_with(FIRST_LINE.as_bytes())
}

/// Whether the file at `path` is a bundle, by its first bytes (false for
/// one that cannot be read: its reader says why).
pub fn is_bundle_file(path: &std::path::Path) -> bool {
    use std::io::Read as _;
    let mut head = [0u8; FIRST_LINE.len()];
    std::fs::File::open(path)
        .and_then(|mut f| f.read_exact(&mut head))
        .is_ok_and(|()| sniff(&head))
}

/// The SHA-256 of `body`, as lowercase hex.
pub fn digest(body: &str) -> String {
    Sha256::digest(body.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// Closes `body` (which must start with [`FIRST_LINE`] and end with a
/// newline) with its check line: the file's text, and the digest.
pub fn close(body: &str) -> (String, String) {
    let d = digest(body);
    (format!("{body}{CHECK_PREFIX}{d}\"\n"), d)
}

/// Splits a bundle's text into the body its check covers and the digest,
/// refusing a missing or wrong check: what was edited.
pub fn checked<'a>(text: &'a str, path: &str) -> Result<(&'a str, String), IdentError> {
    let edited = |why: &str| {
        IdentError::Record(format!(
            "{path}: the exam file was edited by hand ({why}): ask your teacher for the file as it was handed out"
        ))
    };
    let trimmed = text.trim_end_matches(['\n', '\r']);
    let start = trimmed.rfind('\n').map_or(0, |i| i + 1);
    let last = &trimmed[start..];
    let claimed = last
        .strip_prefix(CHECK_PREFIX)
        .and_then(|r| r.strip_suffix('"'))
        .ok_or_else(|| edited("its last line is not its check"))?;
    let body = &text[..start];
    let d = digest(body);
    if d != claimed {
        return Err(edited("its text does not match its check line"));
    }
    Ok((body, d))
}

/// The records of the bundle `text` (`path` for messages), checked, each
/// as a table under its name; and the header table (everything but the
/// records) for the caller to read.
pub fn read(text: &str, path: &str) -> Result<(toml::Table, Vec<(Bundled, Table)>), IdentError> {
    let (body, _) = checked(text, path)?;
    let mut doc: toml::Table = toml::from_str(body)
        .map_err(|e| IdentError::Record(format!("{path}: not an exam file ({})", e.message())))?;
    let records = doc
        .remove("record")
        .unwrap_or(toml::Value::Array(Vec::new()));
    let records: Vec<Bundled> = records.try_into().map_err(|e: toml::de::Error| {
        IdentError::Record(format!("{path}: a damaged record table ({})", e.message()))
    })?;
    if records.is_empty() {
        return Err(IdentError::Record(format!(
            "{path}: the exam file holds no record"
        )));
    }
    let tables = records
        .into_iter()
        .map(|r| {
            let shown = format!("{path} (record \"{}\")", r.name);
            let t = read_table(BufReader::new(r.csv.as_bytes()), &shown)?;
            Ok((r, t))
        })
        .collect::<Result<_, IdentError>>()?;
    Ok((doc, tables))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A closed body checks; one changed byte anywhere, a dropped check
    /// line or a changed digest does not.
    #[test]
    fn the_check_line_refuses_any_edit() {
        let body = format!("{FIRST_LINE}: test\n[exam]\nid = \"x\"\n");
        let (text, d) = close(&body);
        assert_eq!(checked(&text, "f").unwrap(), (body.as_str(), d.clone()));
        let edited = text.replace("\"x\"", "\"y\"");
        let e = checked(&edited, "f").unwrap_err().to_string();
        assert!(e.contains("does not match its check line"), "{e}");
        assert!(checked(&body, "f").is_err(), "no check line");
        let wrong = text.replace(&d[..4], "0000");
        assert!(checked(&wrong, "f").is_err());
    }
}
