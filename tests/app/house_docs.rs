//! The house's words and map, checked by reading them: no tracker
//! numbers and no one machine's description in code or docs, and
//! ARCHITECTURE.md naming every module of the three crates and only paths
//! that exist.

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use crate::house::sources;

/// Every word of `text` that a reader takes for a tracker's number or for
/// one machine's description: "issue 12", "this 2-core …", "this VM".
fn tracker_words(text: &str) -> Vec<String> {
    let lower = text.to_lowercase();
    let mut out = Vec::new();
    for (i, _) in lower.match_indices("issue ") {
        if lower[i + 6..].starts_with(|c: char| c.is_ascii_digit()) {
            out.push(lower[i..(i + 9).min(lower.len())].trim().to_string());
        }
    }
    for phrase in ["this 2-core", "this vm", "issue's target"] {
        if lower.contains(phrase) {
            out.push(phrase.to_string());
        }
    }
    out
}

#[test]
fn no_tracker_numbers_or_machine_descriptions_in_code_or_docs() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in ["src", "crates", "tests", "benches", "docs"] {
        let mut all = Vec::new();
        every_file(&root.join(dir), &mut all);
        files.extend(all);
    }
    files.extend(["README.md", "ARCHITECTURE.md", "CODE_STYLE.md"].map(|f| root.join(f)));
    let me = root.join("tests/app/house_docs.rs");
    let mut found = Vec::new();
    for f in files.iter().filter(|f| **f != me) {
        let ext = f.extension().and_then(|e| e.to_str()).unwrap_or("");
        if !["rs", "md", "py", "toml", "pyi"].contains(&ext) {
            continue;
        }
        let Ok(text) = std::fs::read_to_string(f) else {
            continue;
        };
        for w in tracker_words(&text) {
            found.push(format!("{}: {w}", f.display()));
        }
    }
    assert!(files.len() > 100, "the files were found");
    assert!(
        found.is_empty(),
        "say the requirement, not its ticket:\n{}",
        found.join("\n")
    );
    assert_eq!(
        tracker_words("as issue 14 asks, on this VM"),
        ["issue 14", "this vm"]
    );
}

/// Every file under `dir`, the build's output left out.
fn every_file(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries {
        let p = e.unwrap().path();
        if p.is_dir() {
            if !p.ends_with("target") && !p.ends_with("teaching.out") {
                every_file(&p, out);
            }
        } else {
            out.push(p);
        }
    }
}

/// The paths ARCHITECTURE.md names in backticks (`src/app/`, `docs/physics.md`):
/// words with a `/` or a file's extension.
fn named_in_map(text: &str) -> Vec<String> {
    text.split('`')
        .skip(1)
        .step_by(2)
        .filter(|w| !w.contains(' ') && !w.contains("::"))
        .filter(|w| w.contains('/') || w.ends_with(".rs") || w.ends_with(".md"))
        .map(|w| w.trim_end_matches(['.', ',']).to_string())
        .collect()
}

#[test]
fn the_map_names_every_module_and_only_paths_that_exist() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let map = std::fs::read_to_string(root.join("ARCHITECTURE.md")).unwrap();
    let files = tree(root);
    let mut missing_paths = Vec::new();
    for p in named_in_map(&map) {
        // a row names its folder's files and folders from the folder
        // (`src/app/`, then `sandbox/` and `mod.rs`)
        let exists = root.join(&p).exists() || p.contains('{') || in_tree(&files, &p);
        if !exists {
            missing_paths.push(p);
        }
    }
    let mut unnamed = Vec::new();
    for dir in ["src", "crates/beamlab-core/src", "crates/beamlab-py/src"] {
        let mut files = Vec::new();
        sources(&root.join(dir), &mut files);
        for f in files {
            let stem = f.file_stem().unwrap().to_string_lossy().into_owned();
            let name = if ["mod", "lib", "main"].contains(&stem.as_str()) {
                continue;
            } else {
                stem
            };
            if !map.contains(&format!("`{name}`")) && !map.contains(&format!("`{name}.rs`")) {
                unnamed.push(f.strip_prefix(root).unwrap().display().to_string());
            }
        }
    }
    assert!(
        missing_paths.is_empty() && unnamed.is_empty(),
        "ARCHITECTURE.md names paths that are not there:\n{}\nand does not name these modules:\n{}",
        missing_paths.join("\n"),
        unnamed.join("\n")
    );
}

/// Every file under the folders the map may name, relative to `root`.
fn tree(root: &Path) -> Vec<PathBuf> {
    let mut files = Vec::new();
    for dir in ["src", "crates", "tests", "benches", "docs"] {
        every_file(&root.join(dir), &mut files);
    }
    files
        .into_iter()
        .map(|f| f.strip_prefix(root).unwrap_or(&f).to_path_buf())
        .collect()
}

/// Whether a file or folder of `tree` ends with `rel` (`session.rs`,
/// `sandbox/`, `commands/render.rs`).
fn in_tree(tree: &[PathBuf], rel: &str) -> bool {
    let rel = rel.trim_end_matches('/');
    tree.iter().any(|f| {
        f.ancestors()
            .any(|a| a != Path::new("") && a.ends_with(rel))
    })
}

/// Every command-line flag (`--time`) written inside a string literal of
/// `code`, comments left out: the core says what is wrong and which
/// setting fixes it as data, and each front end names the setting.
fn flags_in_strings(code: &str) -> Vec<String> {
    let mut out = Vec::new();
    for line in code.lines() {
        let mut in_string = false;
        let mut chars = line.char_indices().peekable();
        while let Some((i, c)) = chars.next() {
            match c {
                '/' if !in_string && line[i..].starts_with("//") => break,
                '\\' if in_string => {
                    chars.next();
                }
                '"' => in_string = !in_string,
                '-' if in_string
                    && line[i..].starts_with("--")
                    && line[i + 2..].starts_with(|c: char| c.is_ascii_lowercase()) =>
                {
                    let word: String = line[i + 2..]
                        .chars()
                        .take_while(|c| c.is_ascii_lowercase() || *c == '-')
                        .collect();
                    out.push(format!("--{word}"));
                    chars.next();
                }
                _ => {}
            }
        }
    }
    out
}

#[test]
fn no_core_message_names_a_command_line_flag() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("crates/beamlab-core/src");
    let mut files = Vec::new();
    sources(&root, &mut files);
    // the key reference's heading is a page about the command line's --set
    let allowed = [root.join("scene/schema.rs")];
    let mut found = Vec::new();
    for f in files.iter().filter(|f| !allowed.contains(f)) {
        let text = std::fs::read_to_string(f).unwrap();
        let code = text.split("#[cfg(test)]").next().unwrap_or("");
        for flag in flags_in_strings(code) {
            found.push(format!("{}: {flag}", f.display()));
        }
    }
    assert!(files.len() > 50, "the core's files were found");
    assert!(
        found.is_empty(),
        "say the setting as data (setting::Refusal, BadSetting) and let the front end name it:\n{}",
        found.join("\n")
    );
    assert_eq!(
        flags_in_strings(
            "let a = \"give --rate HZ\"; // not --this\nlet b = \"a \\\"--q\\\" and -- x ---\";"
        ),
        ["--rate", "--q"]
    );
}

/// The `a::b` paths in the code spans of `text` (`sim::Stepper`,
/// `Sandbox::apply_actions`), each as its segments.
fn item_paths(text: &str) -> Vec<Vec<String>> {
    let ident = |s: &str| {
        !s.is_empty()
            && s.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
            && !s.starts_with(|c: char| c.is_ascii_digit())
    };
    text.split('`')
        .skip(1)
        .step_by(2)
        .filter(|span| span.contains("::"))
        .map(|span| span.split("::").map(str::to_string).collect::<Vec<_>>())
        .filter(|parts| parts.iter().all(|p| ident(p)))
        .collect()
}

/// Every name declared in `code` (an item after its keyword, a module, an
/// enum's variant or a field at the start of its line) and every source
/// file's and folder's name, gathered once: the map's paths are then
/// looked up, not searched for name by name.
fn declared_names(code: &str, files: &[PathBuf]) -> BTreeSet<String> {
    let is_ident = |c: char| c.is_alphanumeric() || c == '_';
    let leading = |t: &str| t[..t.find(|c: char| !is_ident(c)).unwrap_or(t.len())].to_string();
    let mut names = BTreeSet::new();
    for kw in [
        "fn", "struct", "enum", "trait", "const", "static", "type", "mod",
    ] {
        for (i, m) in code.match_indices(&format!("{kw} ")) {
            names.insert(leading(&code[i + m.len()..]));
        }
    }
    for l in code.lines() {
        let t = l
            .trim_start()
            .trim_start_matches("pub ")
            .trim_start_matches("pub(crate) ");
        let name = leading(t);
        if t[name.len()..].is_empty() || t[name.len()..].starts_with(['(', ' ', ',', '{', ':']) {
            names.insert(name);
        }
    }
    for f in files {
        names.extend(f.file_stem().map(|s| s.to_string_lossy().into_owned()));
        names.extend(
            f.parent()
                .and_then(|p| p.file_name())
                .map(|s| s.to_string_lossy().into_owned()),
        );
    }
    names.remove("");
    names
}

#[test]
fn the_journeys_in_the_map_name_only_items_the_code_has() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let map = std::fs::read_to_string(root.join("ARCHITECTURE.md")).unwrap();
    let mut files = Vec::new();
    for dir in ["src", "crates/beamlab-core/src", "crates/beamlab-py/src"] {
        sources(&root.join(dir), &mut files);
    }
    let code: String = files
        .iter()
        .map(|f| std::fs::read_to_string(f).unwrap())
        .collect::<Vec<_>>()
        .join("\n");
    let declared = declared_names(&code, &files);
    let paths = item_paths(&map);
    assert!(
        paths.len() > 40,
        "the map's paths were found: {}",
        paths.len()
    );
    let missing: Vec<String> = paths
        .iter()
        .filter(|p| p.iter().any(|seg| !declared.contains(seg)))
        .map(|p| p.join("::"))
        .collect();
    assert!(
        missing.is_empty(),
        "ARCHITECTURE.md names what the code does not have:\n{}",
        missing.join("\n")
    );
    // the checker itself: a renamed function is caught
    assert!(declared.contains("apply_actions"));
    assert!(!declared.contains("apply_every_action"));
    let toy = declared_names(
        "pub(crate) const fn half_m() {}\nenum Kind {\n    Zv,\n    Ei(f64),\n}\nlet fnord = 1;",
        &[PathBuf::from("src/app/live.rs")],
    );
    assert_eq!(
        toy.iter().map(String::as_str).collect::<Vec<_>>(),
        [
            "Ei", "Kind", "Zv", "app", "const", "enum", "fn", "half_m", "let", "live"
        ],
        "an item after its keyword, a variant at its line's start (any line's first word counts, as a field's would), a file and its folder"
    );
    assert_eq!(
        item_paths("see `sim::Stepper` and `a b::c`, not `x`"),
        [vec!["sim".to_string(), "Stepper".to_string()]]
    );
}
