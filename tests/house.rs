//! The house rules that a reader checks by eye, checked here by reading the
//! sources: the `use` edges between source files (`crate::`, `super::`,
//! `beamlab::`) form no loop, in the library and in the binary.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Every .rs file under `dir`.
fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            sources(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// A file's module path under src/ (`ident/mod.rs` → ["ident"]).
fn module_of(src: &Path, file: &Path) -> Vec<String> {
    let rel = file.strip_prefix(src).unwrap().with_extension("");
    let mut parts: Vec<String> = rel
        .components()
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .collect();
    if parts
        .last()
        .is_some_and(|l| l == "mod" || l == "lib" || l == "main")
    {
        parts.pop();
    }
    parts
}

/// The paths a file names: `crate::a::b`, `super::a`, `beamlab::a::b`, and
/// the items of a `use x::{a, b}` group, with the tests left out.
fn named_paths(text: &str) -> Vec<(String, Vec<String>)> {
    let code = text.split("#[cfg(test)]").next().unwrap_or("");
    let mut out = Vec::new();
    let bytes: Vec<char> = code.chars().collect();
    let mut i = 0;
    while i < bytes.len() {
        let starts_word = i == 0 || !(bytes[i - 1].is_alphanumeric() || bytes[i - 1] == '_');
        let rest: String = bytes[i..bytes.len().min(i + 9)].iter().collect();
        let root = ["crate::", "super::", "beamlab::"]
            .into_iter()
            .find(|r| rest.starts_with(r));
        if let (true, Some(root)) = (starts_word, root) {
            let mut j = i + root.len();
            let mut path = Vec::new();
            let mut word = String::new();
            while j < bytes.len() {
                let c = bytes[j];
                if c.is_alphanumeric() || c == '_' {
                    word.push(c);
                    j += 1;
                } else if c == ':' && bytes.get(j + 1) == Some(&':') {
                    path.push(std::mem::take(&mut word));
                    j += 2;
                } else {
                    break;
                }
            }
            if !word.is_empty() {
                path.push(word);
            }
            out.push((root.trim_end_matches("::").to_string(), path));
            i = j;
        } else {
            i += 1;
        }
    }
    out
}

/// The file edges of one crate rooted at `root_file`, over `files`.
fn edges(src: &Path, files: &[PathBuf]) -> BTreeMap<PathBuf, BTreeSet<PathBuf>> {
    let by_module: BTreeMap<Vec<String>, PathBuf> = files
        .iter()
        .map(|f| (module_of(src, f), f.clone()))
        .collect();
    let resolve = |parts: &[String]| -> Option<PathBuf> {
        (1..=parts.len())
            .rev()
            .find_map(|k| by_module.get(&parts[..k]).cloned())
    };
    let mut map = BTreeMap::new();
    for f in files {
        let me = module_of(src, f);
        let text = std::fs::read_to_string(f).unwrap();
        let mut to = BTreeSet::new();
        for (root, path) in named_paths(&text) {
            let full: Vec<String> = match root.as_str() {
                "super" => me[..me.len().saturating_sub(1)]
                    .iter()
                    .cloned()
                    .chain(path)
                    .collect(),
                _ => path,
            };
            if let Some(target) = resolve(&full)
                && &target != f
            {
                to.insert(target);
            }
        }
        map.insert(f.clone(), to);
    }
    map
}

/// A loop in the edges, if there is one (depth-first search).
fn find_loop(map: &BTreeMap<PathBuf, BTreeSet<PathBuf>>) -> Option<Vec<PathBuf>> {
    fn visit(
        v: &PathBuf,
        map: &BTreeMap<PathBuf, BTreeSet<PathBuf>>,
        state: &mut BTreeMap<PathBuf, u8>,
        stack: &mut Vec<PathBuf>,
    ) -> Option<Vec<PathBuf>> {
        state.insert(v.clone(), 1);
        stack.push(v.clone());
        for w in map.get(v).into_iter().flatten() {
            match state.get(w) {
                Some(1) => {
                    let at = stack.iter().position(|s| s == w).unwrap();
                    return Some(stack[at..].to_vec());
                }
                None => {
                    if let Some(l) = visit(w, map, state, stack) {
                        return Some(l);
                    }
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(v.clone(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for v in map.keys() {
        if !state.contains_key(v)
            && let Some(l) = visit(v, map, &mut state, &mut Vec::new())
        {
            return Some(l);
        }
    }
    None
}

#[test]
fn no_import_cycles_between_source_files() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut all = Vec::new();
    sources(&src, &mut all);
    // the binary: main.rs, cli.rs, failure.rs and commands/; the library: the rest
    let in_bin = |f: &PathBuf| {
        let m = module_of(&src, f);
        f.ends_with("main.rs")
            || m.first()
                .is_some_and(|x| x == "cli" || x == "failure" || x == "commands")
    };
    let (bin, lib): (Vec<PathBuf>, Vec<PathBuf>) = all.into_iter().partition(in_bin);
    assert!(
        lib.len() > 50 && bin.len() > 5,
        "{} {}",
        lib.len(),
        bin.len()
    );
    for (name, files) in [("library", lib), ("binary", bin)] {
        let map = edges(&src, &files);
        let n_edges: usize = map.values().map(|s| s.len()).sum();
        assert!(n_edges > files.len(), "{name}: the edges were read");
        if let Some(l) = find_loop(&map) {
            panic!("{name}: an import loop: {l:?}");
        }
    }
}

#[test]
fn the_loop_finder_finds_a_loop() {
    let p = |s: &str| PathBuf::from(s);
    let mut map = BTreeMap::new();
    map.insert(p("a"), BTreeSet::from([p("b")]));
    map.insert(p("b"), BTreeSet::from([p("c")]));
    map.insert(p("c"), BTreeSet::from([p("a")]));
    assert_eq!(find_loop(&map).map(|l| l.len()), Some(3));
    map.insert(p("c"), BTreeSet::new());
    assert_eq!(find_loop(&map), None);
}
