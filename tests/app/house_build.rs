//! The build's own house rule: the numerical core's dependency tree resolves
//! to the same features whether cargo builds the whole workspace (the tests'
//! build, `cargo test`) or the Python package alone (the wheel's build,
//! maturin's `cargo rustc -p beamlab-py`). Where they differ, the wheel's
//! build compiles the core and half its tree a second time, which cost CI
//! minutes; crates/beamlab-unify names the union once, and this test says
//! which crate and which features to add there when a new dependency
//! brings a difference. Read from `cargo tree`, offline, on Cargo.lock.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;
use std::process::Command;

/// A package and its version, as `cargo tree` prints them.
type Package = (String, String);

/// `cargo tree` with `args`, each package printed once a line with its
/// features: the features of every package the resolution holds (a package
/// printed twice, for the host and the target, gets both sets together).
fn resolved(args: &[&str]) -> BTreeMap<Package, BTreeSet<String>> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .current_dir(Path::new(env!("CARGO_MANIFEST_DIR")))
        .args(["tree", "--offline", "--locked", "--prefix", "none"])
        .args(["--no-dedupe", "--format", "{p} [{f}]"])
        .args(args)
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "cargo tree {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut packages: BTreeMap<Package, BTreeSet<String>> = BTreeMap::new();
    for line in String::from_utf8_lossy(&out.stdout).lines() {
        let Some((head, features)) = line.rsplit_once(" [") else {
            continue;
        };
        let mut words = head.split_whitespace();
        let (Some(name), Some(version)) = (words.next(), words.next()) else {
            continue;
        };
        let set = packages
            .entry((name.to_string(), version.to_string()))
            .or_default();
        set.extend(
            features
                .trim_end_matches(']')
                .split(',')
                .filter(|f| !f.is_empty())
                .map(str::to_string),
        );
    }
    packages
}

#[test]
fn the_wheel_and_the_tests_resolve_the_cores_tree_alike() {
    let core = resolved(&["-p", "beamlab-core", "-e", "normal,build"]);
    // the tests' build: every default member, dev-dependencies included
    let tests = resolved(&["--workspace", "--exclude", "beamlab-py"]);
    // the wheel's: the Python package alone, as a library
    let wheel = resolved(&["-p", "beamlab-py", "-e", "normal,build"]);
    assert!(
        core.keys().any(|(name, _)| name == "nalgebra"),
        "the core's tree was read: {core:?}"
    );
    let mut differ = Vec::new();
    for package in core.keys() {
        let (Some(t), Some(w)) = (tests.get(package), wheel.get(package)) else {
            differ.push(format!("{} {}: in one build only", package.0, package.1));
            continue;
        };
        if t != w {
            differ.push(format!(
                "{} {}: the tests' build alone turns on {:?}, the wheel's alone {:?}",
                package.0,
                package.1,
                t.difference(w).collect::<Vec<_>>(),
                w.difference(t).collect::<Vec<_>>()
            ));
        }
    }
    assert!(
        differ.is_empty(),
        "name these features in crates/beamlab-unify/Cargo.toml, or the wheel's build compiles the core again:\n{}",
        differ.join("\n")
    );
}
