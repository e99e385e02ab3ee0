//! Where scenes and lessons come from: the files on disk, then the ones
//! shipped inside the binary.
//!
//! beamlab ships the repository's `scenes/` (its presets) and
//! `scenes/lessons/` built in (`build.rs`), so that the menus, the lessons
//! and a command such as `beamlab modes scenes/seed-1d-beam.toml` work from
//! any folder, not only from a checkout. A path is read from disk first: a
//! user's own `scenes/seed-1d-beam.toml` in the working directory wins over
//! the shipped one, and saving a shipped scene writes a file that then wins.
//! A user's own folders (`--library DIR`) add their scenes and their
//! `lessons/` to the menus.

use std::path::{Component, Path, PathBuf};

include!(concat!(env!("OUT_DIR"), "/shipped.rs"));

/// The folder name the shipped files live under, as their paths start.
pub const SHIPPED_DIR: &str = "scenes";

/// The shipped text at `path`, if `path` names a shipped file (as
/// `scenes/...`, relative; `./` and `x/..` allowed).
pub fn shipped(path: &Path) -> Option<&'static str> {
    let key = normal(path)?;
    FILES
        .binary_search_by(|(p, _)| (*p).cmp(key.as_str()))
        .ok()
        .map(|i| FILES[i].1)
}

/// `path` as the shipped table spells it: relative, `/`-separated, with no
/// `.` or `..`; None for an absolute path or one that climbs out.
fn normal(path: &Path) -> Option<String> {
    let mut parts: Vec<String> = Vec::new();
    for c in path.components() {
        match c {
            Component::Normal(s) => parts.push(s.to_string_lossy().into_owned()),
            Component::CurDir => {}
            Component::ParentDir => {
                parts.pop()?;
            }
            Component::RootDir | Component::Prefix(_) => return None,
        }
    }
    Some(parts.join("/"))
}

/// The text of a scene or lesson file: from disk, or else the shipped
/// file of that path. The error is the disk's when neither has it.
pub fn read(path: &Path) -> std::io::Result<String> {
    match std::fs::read_to_string(path) {
        Ok(text) => Ok(text),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            shipped(path).map(str::to_string).ok_or(e)
        }
        Err(e) => Err(e),
    }
}

/// Whether the file `path` (relative, as the shipped table names it)
/// under the folder `root` is a user's copy standing in for a shipped
/// file: it is on disk there, and its text is not the shipped text.
pub fn users_copy(root: &Path, path: &Path) -> bool {
    let Some(own) = shipped(path) else {
        return false;
    };
    std::fs::read_to_string(root.join(path)).is_ok_and(|text| text != own)
}

/// The file a scene opened from `path` is offered to be saved to: the
/// path itself, but for a shipped preset a name of the user's own in the
/// working folder (`my-NAME.toml`), so that saving an edited preset never
/// puts a copy in `scenes/` that would stand in for the shipped one
/// (`users_copy`) unasked.
pub fn own_name(path: &Path) -> PathBuf {
    if shipped(path).is_none() {
        return path.to_path_buf();
    }
    let stem = path
        .file_stem()
        .map_or_else(|| "scene".into(), |s| s.to_string_lossy().into_owned());
    PathBuf::from(format!("my-{stem}.toml"))
}

/// Whether `path` is read from the shipped files (no such file on disk).
pub fn is_shipped(path: &Path) -> bool {
    !path.exists() && shipped(path).is_some()
}

/// The scene files (`*.toml`) directly in the library folder `dir`, and
/// the shipped ones when `dir` is the shipped folder, by path.
pub fn scene_files(dir: &Path) -> Vec<PathBuf> {
    files_in(dir)
}

/// The lesson files in `dir/lessons/`, disk and shipped, by path.
pub fn lesson_files(dir: &Path) -> Vec<PathBuf> {
    files_in(&dir.join("lessons"))
}

/// The lesson `name` names: a file (on disk or shipped) as given, else a
/// shipped lesson by its number (`3`) or its file's stem
/// (`3-robustness-mistuned`, with or without `.toml`); the name unchanged
/// when none matches, so that opening it says what is missing.
pub fn lesson_named(name: &Path) -> PathBuf {
    if name.exists() || shipped(name).is_some() || name.components().count() > 1 {
        return name.to_path_buf();
    }
    let wanted = name.to_string_lossy();
    let wanted = wanted.strip_suffix(".toml").unwrap_or(&wanted);
    lesson_files(Path::new(SHIPPED_DIR))
        .into_iter()
        .find(|p| {
            let stem = p
                .file_stem()
                .map(|s| s.to_string_lossy())
                .unwrap_or_default();
            stem == wanted || stem.split('-').next() == Some(wanted)
        })
        .unwrap_or_else(|| name.to_path_buf())
}

/// The `*.toml` files directly in `dir`: on disk, and shipped when `dir`
/// names a shipped folder; sorted, each once.
fn files_in(dir: &Path) -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(dir)
        .map(|d| {
            d.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "toml"))
                .collect()
        })
        .unwrap_or_default();
    if let Some(key) = normal(dir) {
        let prefix = format!("{key}/");
        for (p, _) in FILES {
            if let Some(rest) = p.strip_prefix(&prefix)
                && !rest.contains('/')
            {
                let path = dir.join(rest);
                if !out.contains(&path) {
                    out.push(path);
                }
            }
        }
    }
    out.sort_by(|a, b| natural_order(a, b));
    out
}

/// Paths in the order a reader expects: runs of digits compared as
/// numbers, so lesson 2 comes before lesson 10 ("2-…" < "10-…").
pub fn natural_order(a: &Path, b: &Path) -> std::cmp::Ordering {
    /// The text as alternating runs: a number, or a piece of text.
    fn runs(s: &str) -> Vec<(u64, String)> {
        let mut out: Vec<(u64, String)> = Vec::new();
        let mut digits = String::new();
        for c in s.chars() {
            if c.is_ascii_digit() {
                digits.push(c);
                continue;
            }
            if !digits.is_empty() {
                out.push((digits.parse().unwrap_or(u64::MAX), String::new()));
                digits.clear();
            }
            match out.last_mut() {
                Some((_, text)) if !text.is_empty() => text.push(c),
                _ => out.push((0, c.to_string())),
            }
        }
        if !digits.is_empty() {
            out.push((digits.parse().unwrap_or(u64::MAX), String::new()));
        }
        out
    }
    runs(&a.to_string_lossy())
        .cmp(&runs(&b.to_string_lossy()))
        .then_with(|| a.cmp(b))
}

/// The library folders the menus list: the shipped `scenes` (with the
/// working directory's own `scenes/`, which it stands for), then `extra`
/// in order, each once.
pub fn folders(extra: &[PathBuf]) -> Vec<PathBuf> {
    let mut out = vec![PathBuf::from(SHIPPED_DIR)];
    for d in extra {
        if !out.contains(d) {
            out.push(d.clone());
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_table_is_sorted_and_holds_the_lessons() {
        assert!(FILES.windows(2).all(|w| w[0].0 < w[1].0));
        // what the menus are made of: the repository's scenes and lessons
        let on_disk = |sub: &str| {
            let dir = Path::new(crate::REPO_DIR).join("scenes").join(sub);
            std::fs::read_dir(dir)
                .unwrap()
                .filter(|e| {
                    e.as_ref()
                        .unwrap()
                        .path()
                        .extension()
                        .is_some_and(|x| x == "toml")
                })
                .count()
        };
        let shipped_in = |pre: &str| {
            FILES
                .iter()
                .filter(|(p, _)| p.strip_prefix(pre).is_some_and(|r| !r.contains('/')))
                .count()
        };
        assert_eq!(shipped_in("scenes/"), on_disk(""));
        assert_eq!(shipped_in("scenes/lessons/"), on_disk("lessons"));
    }

    #[test]
    fn paths_are_matched_as_written_relative() {
        let text = shipped(Path::new("scenes/seed-1d-beam.toml")).unwrap();
        assert_eq!(
            shipped(Path::new("./scenes/lessons/../seed-1d-beam.toml")),
            Some(text)
        );
        assert_eq!(shipped(Path::new("/scenes/seed-1d-beam.toml")), None);
        assert_eq!(shipped(Path::new("../scenes/seed-1d-beam.toml")), None);
        assert_eq!(shipped(Path::new("scenes/no-such.toml")), None);
    }

    #[test]
    fn a_folder_with_no_shipped_files_lists_its_own() {
        let dir = std::env::temp_dir().join(format!("beamlab-library-{}", std::process::id()));
        std::fs::create_dir_all(dir.join("lessons")).unwrap();
        std::fs::write(dir.join("mine.toml"), "").unwrap();
        std::fs::write(dir.join("notes.txt"), "").unwrap();
        std::fs::write(dir.join("lessons/l.toml"), "").unwrap();
        assert_eq!(scene_files(&dir), vec![dir.join("mine.toml")]);
        assert_eq!(lesson_files(&dir), vec![dir.join("lessons/l.toml")]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_changed_file_in_a_shipped_ones_place_is_the_users_copy() {
        let root = std::env::temp_dir().join(format!("beamlab-copy-{}", std::process::id()));
        std::fs::create_dir_all(root.join("scenes")).unwrap();
        let path = Path::new("scenes/seed-zv-shaped.toml");
        assert!(!users_copy(&root, path), "none on disk");
        let shipped_text = shipped(path).unwrap();
        std::fs::write(root.join(path), shipped_text).unwrap();
        assert!(!users_copy(&root, path), "the shipped text itself");
        std::fs::write(root.join(path), shipped_text.replace("0.45", "0.3")).unwrap();
        assert!(users_copy(&root, path), "an edited copy");
        assert!(
            !users_copy(&root, Path::new("scenes/mine.toml")),
            "not a shipped name"
        );
        std::fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn a_lesson_is_found_by_its_number_or_its_name() {
        let by_path = Path::new("scenes/lessons/3-robustness-mistuned.toml");
        for name in ["3", "3-robustness-mistuned", "3-robustness-mistuned.toml"] {
            assert_eq!(lesson_named(Path::new(name)), by_path, "{name}");
        }
        // 1 is lesson 1, not 10 or 11
        assert_eq!(
            lesson_named(Path::new("1")),
            Path::new("scenes/lessons/1-why-a-fast-move-rings.toml")
        );
        assert_eq!(lesson_named(by_path), by_path);
        assert_eq!(lesson_named(Path::new("99")), Path::new("99"));
    }

    #[test]
    fn a_shipped_preset_is_offered_a_name_of_the_users_own() {
        let preset = Path::new("scenes/seed-zv-shaped.toml");
        assert_eq!(own_name(preset), Path::new("my-seed-zv-shaped.toml"));
        let mine = Path::new("/home/me/beams/long.toml");
        assert_eq!(own_name(mine), mine);
    }
}
