//! Builds the shipped scenes and lessons (the repository's `scenes/`) into
//! the library: `OUT_DIR/shipped.rs` holds one `(path, text)` pair per
//! file, so that `scene::library` finds them whatever folder beamlab is
//! started from.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

fn main() {
    // the manifest's folder as cargo gives it to this run, not as it was
    // when the script was compiled: a build script shared between two
    // checkouts of the same version would read the other one's scenes
    let manifest = std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
    let root = Path::new(&manifest).join("../../scenes");
    println!("cargo:rerun-if-changed={}", root.display());
    let mut files = Vec::new();
    collect(&root, "scenes", &mut files);
    files.sort();
    let mut out = String::from(
        "/// The shipped files: (path under the repository, text), by path.\n\
         pub(super) static FILES: &[(&str, &str)] = &[\n",
    );
    for (rel, abs) in &files {
        println!("cargo:rerun-if-changed={}", abs.display());
        let abs = abs.canonicalize().expect("a shipped scene file");
        writeln!(
            out,
            "    ({rel:?}, include_str!({:?})),",
            abs.display().to_string()
        )
        .expect("a String takes any write");
    }
    out.push_str("];\n");
    let dest = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
    std::fs::write(dest.join("shipped.rs"), out).expect("OUT_DIR is writable");
}

/// The `.toml` files under `dir` (and its folders), as (`prefix/name`, path).
fn collect(dir: &Path, prefix: &str, out: &mut Vec<(String, PathBuf)>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let path = e.path();
        let name = e.file_name().to_string_lossy().into_owned();
        if path.is_dir() {
            println!("cargo:rerun-if-changed={}", path.display());
            collect(&path, &format!("{prefix}/{name}"), out);
        } else if name.ends_with(".toml") {
            out.push((format!("{prefix}/{name}"), path));
        }
    }
}
