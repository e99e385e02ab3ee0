//! The house rules that a reader checks by eye, checked here by reading the
//! sources: the `use` edges between source files (`crate::`, `super::`,
//! `beamlab::`, `self::`, a declared child's `child::`, each item of a
//! `use` group) form no loop, in the core crate, the app's library and its
//! binary, a parent module and its children included; no function outside
//! the tests is over 100 lines (`const`, `async` and `unsafe` ones too),
//! no source file over 600, no test over 150 and no test file over 800;
//! and the core crate's dependency tree (Cargo.lock) holds no GPU, window
//! or widget crate. Each blind spot the reader once had has a small bad
//! tree here that it must reject.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Every .rs file under `dir`.
pub(crate) fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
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

/// The submodules a file declares (`mod x;`, `pub mod x;`, …), whose
/// paths it may name from itself (`use x::Item`, `x::f()`).
fn children(text: &str) -> Vec<String> {
    text.lines()
        .filter_map(|l| {
            let t = l.trim_start();
            let t = ["pub(crate) ", "pub(super) ", "pub "]
                .iter()
                .find_map(|p| t.strip_prefix(p))
                .unwrap_or(t);
            let name = t.strip_prefix("mod ")?.strip_suffix(';')?;
            Some(name.trim().to_string())
        })
        .collect()
}

/// Reads one use tree at `c[j..]` with `prefix` before it: `a::b`, a group
/// `a::{b, c::d, self}` (nested too), each full path pushed on `out`.
/// Returns where the tree ends.
fn use_tree(c: &[char], mut j: usize, mut path: Vec<String>, out: &mut Vec<Vec<String>>) -> usize {
    let mut word = String::new();
    while j < c.len() {
        let ch = c[j];
        if ch.is_alphanumeric() || ch == '_' {
            word.push(ch);
            j += 1;
        } else if ch == ':' && c.get(j + 1) == Some(&':') {
            path.push(std::mem::take(&mut word));
            j += 2;
        } else if ch == '{' && word.is_empty() {
            // a group: each item a tree of its own under the path so far
            j += 1;
            loop {
                while j < c.len() && c[j].is_whitespace() {
                    j += 1;
                }
                if j >= c.len() || c[j] == '}' {
                    return j + 1;
                }
                j = use_tree(c, j, path.clone(), out);
                // an item's `as alias`, up to the next item or the end
                while j < c.len() && c[j] != ',' && c[j] != '}' {
                    j += 1;
                }
                if j < c.len() && c[j] == ',' {
                    j += 1;
                }
            }
        } else {
            break;
        }
    }
    if !word.is_empty() && word != "self" {
        path.push(word);
    }
    out.push(path);
    j
}

/// The paths a file names, with the tests left out: `crate::a::b`,
/// `super::a`, `beamlab::a::b`, `self::a`, a declared child's `child::a`,
/// each item of a `use x::{a, b::c}` group on its own; the root first.
fn named_paths(text: &str) -> Vec<(String, Vec<String>)> {
    let code = text.split("#[cfg(test)]").next().unwrap_or("");
    let kids = children(code);
    let mut roots: Vec<String> = ["crate", "super", "beamlab", "self"]
        .iter()
        .map(|r| r.to_string())
        .collect();
    roots.extend(kids.iter().cloned());
    let c: Vec<char> = code.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < c.len() {
        // a root starts a word and is not itself inside a longer path
        let starts_word =
            i == 0 || !(c[i - 1].is_alphanumeric() || c[i - 1] == '_' || c[i - 1] == ':');
        let found = starts_word
            .then(|| {
                roots.iter().find(|r| {
                    let n = r.len();
                    c.len() > i + n + 1
                        && c[i..i + n].iter().collect::<String>() == **r
                        && c[i + n] == ':'
                        && c[i + n + 1] == ':'
                })
            })
            .flatten();
        let Some(root) = found else {
            i += 1;
            continue;
        };
        let mut trees = Vec::new();
        let end = use_tree(&c, i + root.len() + 2, Vec::new(), &mut trees);
        let tag = if kids.contains(root) {
            format!("child:{root}")
        } else {
            root.clone()
        };
        out.extend(trees.into_iter().map(|p| (tag.clone(), p)));
        i = end.max(i + 1);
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
                "super" => {
                    // `super::super::x`: one level up for each
                    let ups = 1 + path.iter().take_while(|w| *w == "super").count();
                    me[..me.len().saturating_sub(ups)]
                        .iter()
                        .cloned()
                        .chain(path.into_iter().skip(ups - 1))
                        .collect()
                }
                "self" => me.iter().cloned().chain(path).collect(),
                r => match r.strip_prefix("child:") {
                    Some(child) => me
                        .iter()
                        .cloned()
                        .chain(std::iter::once(child.to_string()))
                        .chain(path)
                        .collect(),
                    None => path,
                },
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
            || m.first().is_some_and(|x| {
                x == "cli" || x.starts_with("cli_") || x == "failure" || x == "commands"
            })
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
    let mut problems = Vec::new();
    for (name, root, files) in [
        ("library", &src, lib),
        ("binary", &src, bin),
        ("core", &core, core_files),
    ] {
        let map = edges(root, &files);
        let n_edges: usize = map.values().map(|s| s.len()).sum();
        assert!(n_edges > files.len(), "{name}: the edges were read");
        let found = loops(map);
        problems.push(format!(
            "{name}: {} import loops:\n{}",
            found.len(),
            found
                .iter()
                .map(|l| l
                    .iter()
                    .map(|f| f.strip_prefix(root).unwrap_or(f).display().to_string())
                    .collect::<Vec<_>>()
                    .join(" → "))
                .collect::<Vec<_>>()
                .join("\n")
        ));
        if found.is_empty() {
            problems.pop();
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// Every loop, one at a time: each found is listed and broken at its
/// closing edge, until none is left.
fn loops(mut map: BTreeMap<PathBuf, BTreeSet<PathBuf>>) -> Vec<Vec<PathBuf>> {
    let mut out = Vec::new();
    while let Some(l) = find_loop(&map) {
        let (last, first) = (l[l.len() - 1].clone(), l[0].clone());
        if let Some(to) = map.get_mut(&last) {
            to.remove(&first);
        }
        out.push(l);
    }
    out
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
    lengths(text.split("#[cfg(test)]").next().unwrap_or(""))
}

/// The test code of a source: a test file's whole text, else what follows
/// its `#[cfg(test)]`.
fn test_code(text: &str, is_test_file: bool) -> &str {
    if is_test_file {
        text
    } else {
        text.split_once("#[cfg(test)]").map_or("", |(_, t)| t)
    }
}

/// Each function's name and length in `code`: `fn`, with any of `pub`,
/// `pub(crate)`, `pub(super)`, `const`, `async`, `unsafe` before it.
fn lengths(code: &str) -> Vec<(String, usize)> {
    let lines = code_lines(code);
    let mut out = Vec::new();
    for (i, l) in lines.iter().enumerate() {
        let mut t = l.trim_start();
        while let Some(rest) = [
            "pub(crate) ",
            "pub(super) ",
            "pub ",
            "const ",
            "async ",
            "unsafe ",
        ]
        .iter()
        .find_map(|p| t.strip_prefix(p))
        {
            t = rest;
        }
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

/// The test files' caps: a file of tests may be longer than a source
/// file, and a test that sets up a whole experiment longer than a
/// function, but not without bound.
const TEST_FILE_LINES: usize = 800;
const TEST_FN_LINES: usize = 150;

/// What in `text` is over the caps: the file's lines over `file_cap`,
/// each function of `code` over `fn_cap`.
fn over_caps(shown: &str, text: &str, code: &str, file_cap: usize, fn_cap: usize) -> Vec<String> {
    let mut out = Vec::new();
    let lines = text.lines().count();
    if lines > file_cap {
        out.push(format!("{shown}: {lines} lines (at most {file_cap})"));
    }
    for (name, n) in lengths(code) {
        if n > fn_cap {
            out.push(format!("{shown}: fn {name}, {n} lines (at most {fn_cap})"));
        }
    }
    out
}

#[test]
fn no_test_is_over_150_lines_and_no_test_file_over_800() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut tests = Vec::new();
    sources(&root.join("tests"), &mut tests);
    sources(&root.join("crates/beamlab-core/tests"), &mut tests);
    assert!(tests.len() > 40, "the test files were found");
    let mut sources_with_tests = Vec::new();
    sources(&root.join("src"), &mut sources_with_tests);
    sources(
        &root.join("crates/beamlab-core/src"),
        &mut sources_with_tests,
    );
    let mut long = Vec::new();
    for f in &tests {
        let text = std::fs::read_to_string(f).unwrap();
        let shown = f.display().to_string();
        long.extend(over_caps(
            &shown,
            &text,
            &text,
            TEST_FILE_LINES,
            TEST_FN_LINES,
        ));
    }
    for f in &sources_with_tests {
        let text = std::fs::read_to_string(f).unwrap();
        let shown = f.display().to_string();
        // a source's test module: its functions under the test cap (the
        // file as a whole is under the source cap, above)
        long.extend(over_caps(
            &shown,
            "",
            test_code(&text, false),
            usize::MAX,
            TEST_FN_LINES,
        ));
    }
    assert!(long.is_empty(), "too long:\n{}", long.join("\n"));
}

/// A small tree of source files written to a fresh folder: (path, text).
fn tree(name: &str, files: &[(&str, &str)]) -> (PathBuf, Vec<PathBuf>) {
    let dir = std::env::temp_dir().join(format!("beamlab-house-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    let mut out = Vec::new();
    for (path, text) in files {
        let p = dir.join(path);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(&p, text).unwrap();
        out.push(p);
    }
    (dir, out)
}

#[test]
fn a_parent_that_imports_its_child_that_imports_it_is_a_loop() {
    let (dir, files) = tree(
        "parent-child",
        &[
            ("lib.rs", "pub mod a;\n"),
            (
                "a/mod.rs",
                "mod b;\npub use b::Thing;\npub struct Shared;\n",
            ),
            ("a/b.rs", "use super::Shared;\npub struct Thing(Shared);\n"),
            ("a/c/mod.rs", "use super::super::top::Top;\n"),
            ("top.rs", "pub struct Top;\n"),
        ],
    );
    let map = edges(&dir, &files);
    assert!(
        map[&dir.join("a/c/mod.rs")].contains(&dir.join("top.rs")),
        "super::super climbs two levels"
    );
    let l = find_loop(&map).expect("the loop a/mod.rs ⇄ a/b.rs");
    assert_eq!(l.len(), 2, "{l:?}");
    // with the shared item in a file of its own, there is none
    let (dir2, files2) = tree(
        "parent-child-fixed",
        &[
            ("lib.rs", "pub mod a;\n"),
            (
                "a/mod.rs",
                "mod b;\nmod shared;\npub use b::Thing;\npub use shared::Shared;\n",
            ),
            ("a/shared.rs", "pub struct Shared;\n"),
            (
                "a/b.rs",
                "use super::shared::Shared;\npub struct Thing(Shared);\n",
            ),
        ],
    );
    assert_eq!(find_loop(&edges(&dir2, &files2)), None);
    let _ = std::fs::remove_dir_all(dir);
    let _ = std::fs::remove_dir_all(dir2);
}

#[test]
fn each_item_of_a_use_group_is_an_edge() {
    let (dir, files) = tree(
        "groups",
        &[
            (
                "x.rs",
                "use crate::{\n    y::Y,\n    z::{self, deep::D as E},\n};\n",
            ),
            ("y.rs", "pub struct Y;\n"),
            ("z/mod.rs", "pub mod deep;\n"),
            ("z/deep.rs", "use crate::x::X;\npub struct D;\n"),
        ],
    );
    let map = edges(&dir, &files);
    let from_x: Vec<String> = map[&dir.join("x.rs")]
        .iter()
        .map(|p| p.strip_prefix(&dir).unwrap().display().to_string())
        .collect();
    assert_eq!(from_x, ["y.rs", "z/deep.rs", "z/mod.rs"]);
    assert!(
        find_loop(&map).is_some(),
        "x → z/deep → x through the group"
    );
    let _ = std::fs::remove_dir_all(dir);
}

#[test]
fn a_long_const_fn_and_a_long_test_are_counted() {
    let body = "    x();\n".repeat(120);
    let text = format!("pub const fn long() {{\n{body}}}\nasync fn short() {{}}\n");
    assert_eq!(
        function_lengths(&text),
        vec![("long".to_string(), 122), ("short".to_string(), 1)]
    );
    let test = format!(
        "fn f() {{}}\n#[cfg(test)]\nmod tests {{\n#[test]\nfn slow() {{\n{}}}\n}}\n",
        "    y();\n".repeat(160)
    );
    assert!(function_lengths(&test).iter().all(|(n, _)| n != "slow"));
    let over = over_caps(
        "t.rs",
        "",
        test_code(&test, false),
        usize::MAX,
        TEST_FN_LINES,
    );
    assert_eq!(over, ["t.rs: fn slow, 162 lines (at most 150)"]);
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
