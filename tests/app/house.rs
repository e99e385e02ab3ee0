//! The house rules that a reader checks by eye, checked here by reading the
//! sources: the `use` edges between source files (`crate::`, `super::`,
//! `beamlab::`) form no loop, in the core crate, the app's library and its
//! binary; no function outside the tests is over 100 lines, and no source
//! file over 600; and the core crate's dependency tree (Cargo.lock) holds
//! no GPU, window or widget crate.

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
        lib.len() > 30 && bin.len() > 5,
        "{} {}",
        lib.len(),
        bin.len()
    );
    let core = Path::new(env!("CARGO_MANIFEST_DIR")).join("crates/beamlab-core/src");
    let mut core_files = Vec::new();
    sources(&core, &mut core_files);
    assert!(core_files.len() > 50, "the core crate's files were found");
    for (name, root, files) in [
        ("library", &src, lib),
        ("binary", &src, bin),
        ("core", &core, core_files),
    ] {
        let map = edges(root, &files);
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

/// The code of a source with its comments and the insides of its string
/// and char literals blanked (so their braces do not count), line by line.
fn code_lines(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut in_block = 0usize;
    for line in text.lines() {
        let c: Vec<char> = line.chars().collect();
        let mut kept = String::new();
        let mut i = 0;
        let mut in_str = false;
        while i < c.len() {
            if in_block > 0 {
                if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                    in_block -= 1;
                    i += 2;
                } else {
                    i += 1;
                }
                continue;
            }
            if in_str {
                match c[i] {
                    '\\' => i += 2,
                    '"' => {
                        in_str = false;
                        kept.push('"');
                        i += 1;
                    }
                    _ => i += 1,
                }
                continue;
            }
            match (c[i], c.get(i + 1)) {
                ('/', Some('/')) => break,
                ('/', Some('*')) => {
                    in_block += 1;
                    i += 2;
                }
                ('"', _) => {
                    in_str = true;
                    kept.push('"');
                    i += 1;
                }
                // a char literal such as '{' or '\'' (not a lifetime 'a)
                ('\'', _) if c.get(i + 2) == Some(&'\'') || c.get(i + 1) == Some(&'\\') => {
                    let close = (i + 2..c.len())
                        .find(|&j| c[j] == '\'')
                        .unwrap_or(c.len() - 1);
                    i = close + 1;
                }
                (ch, _) => {
                    kept.push(ch);
                    i += 1;
                }
            }
        }
        out.push(kept);
    }
    out
}

/// Each function's name and length in lines (its signature to its closing
/// brace), outside the tests.
fn function_lengths(text: &str) -> Vec<(String, usize)> {
    let code = text.split("#[cfg(test)]").next().unwrap_or("");
    let lines = code_lines(code);
    let mut out = Vec::new();
    for (i, l) in lines.iter().enumerate() {
        let t = l.trim_start();
        let t = t
            .strip_prefix("pub(crate) ")
            .or_else(|| t.strip_prefix("pub(super) "))
            .or_else(|| t.strip_prefix("pub "))
            .unwrap_or(t);
        let Some(rest) = t.strip_prefix("fn ") else {
            continue;
        };
        let name: String = rest
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        let (mut depth, mut opened) = (0i64, false);
        for (j, l) in lines.iter().enumerate().skip(i) {
            for ch in l.chars() {
                match ch {
                    '{' => {
                        depth += 1;
                        opened = true;
                    }
                    '}' => depth -= 1,
                    // a declaration without a body (in a trait)
                    ';' if !opened && depth == 0 => break,
                    _ => {}
                }
            }
            if opened && depth == 0 {
                out.push((name.clone(), j - i + 1));
                break;
            }
            if !opened && l.trim_end().ends_with(';') {
                break;
            }
        }
    }
    out
}

#[test]
fn no_function_is_over_100_lines_and_no_file_over_600() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    sources(&root.join("src"), &mut files);
    sources(&root.join("crates/beamlab-core/src"), &mut files);
    sources(&root.join("crates/beamlab-py/src"), &mut files);
    let mut long = Vec::new();
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let lines = text.lines().count();
        if lines > 600 {
            long.push(format!("{}: {lines} lines", f.display()));
        }
        for (name, n) in function_lengths(&text) {
            if n > 100 {
                long.push(format!("{}: fn {name}, {n} lines", f.display()));
            }
        }
    }
    assert!(long.is_empty(), "too long:\n{}", long.join("\n"));
}

#[test]
fn the_length_counter_counts_a_function_and_skips_braces_in_text() {
    let text = "fn a() {\n    let s = \"{{{\";\n    let c = '{';\n    // }\n    if x {\n        y();\n    }\n}\nfn b();\n";
    assert_eq!(
        function_lengths(text),
        vec![("a".to_string(), 8)],
        "{:?}",
        code_lines(text)
    );
}

/// The packages `name` depends on, transitively, as Cargo.lock records them
/// (normal, build and dev dependencies alike: the lock does not tell them
/// apart, so this is the widest tree).
fn lock_tree(lock: &str, name: &str) -> BTreeSet<String> {
    let mut deps: BTreeMap<String, Vec<String>> = BTreeMap::new();
    for pkg in lock.split("[[package]]").skip(1) {
        let field = |k: &str| {
            pkg.lines()
                .find_map(|l| l.strip_prefix(&format!("{k} = \"")))
                .map(|v| v.trim_end_matches('"').to_string())
        };
        let Some(n) = field("name") else { continue };
        let list = pkg
            .split("dependencies = [")
            .nth(1)
            .and_then(|d| d.split(']').next())
            .unwrap_or("")
            .lines()
            .filter_map(|l| l.trim().trim_end_matches(',').strip_prefix('"'))
            .map(|d| d.split([' ', '"']).next().unwrap_or("").to_string())
            .collect();
        deps.entry(n).or_default().extend::<Vec<String>>(list);
    }
    let mut seen = BTreeSet::new();
    let mut todo = vec![name.to_string()];
    while let Some(p) = todo.pop() {
        for d in deps.get(&p).into_iter().flatten() {
            if seen.insert(d.clone()) {
                todo.push(d.clone());
            }
        }
    }
    seen
}

#[test]
fn the_core_crate_has_no_gpu_window_or_widget_crate_in_its_tree() {
    let lock =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("Cargo.lock")).unwrap();
    let core = lock_tree(&lock, "beamlab-core");
    assert!(
        core.contains("nalgebra") && core.contains("toml"),
        "the tree was read: {core:?}"
    );
    let app = lock_tree(&lock, "beamlab");
    assert!(
        app.contains("wgpu") && app.contains("egui"),
        "the app's tree has them"
    );
    for gpu in [
        "wgpu",
        "wgpu-core",
        "egui",
        "epaint",
        "winit",
        "naga",
        "egui-wgpu",
    ] {
        assert!(!core.contains(gpu), "beamlab-core depends on {gpu}");
    }
}
