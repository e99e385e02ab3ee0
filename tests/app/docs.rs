//! The docs cannot rot: every console example in the README and the guide
//! runs as written (trycmd: the command after `$ `, its exit status after
//! `? `, its output below, `...` and `[..]` standing for what varies), and
//! the generated reference pages are what the program generates now.

use std::path::Path;

fn repo(rel: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// How many console examples a Markdown file holds (trycmd passes a file
/// with none, so the count is asserted apart).
fn console_blocks(rel: &str) -> usize {
    std::fs::read_to_string(repo(rel))
        .unwrap_or_else(|e| panic!("{rel}: {e}"))
        .lines()
        .filter(|l| l.trim_start() == "```console")
        .count()
}

#[test]
fn the_console_examples_in_the_readme_and_the_guide_run_as_written() {
    assert!(console_blocks("README.md") >= 2, "the README's examples");
    let guide: usize = [
        "getting-started",
        "identify",
        "shapers",
        "feedback",
        "teaching",
        "live",
    ]
    .iter()
    .map(|p| console_blocks(&format!("docs/guide/{p}.md")))
    .sum();
    assert!(guide >= 16, "the guide's examples: {guide}");
    trycmd::TestCases::new()
        .register_bin("beamlab", Path::new(env!("CARGO_BIN_EXE_beamlab")))
        .case("README.md")
        .case("docs/guide/*.md");
}

#[test]
fn the_command_reference_is_the_one_the_program_makes() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_beamlab"))
        .arg("cli-reference")
        .output()
        .unwrap();
    assert!(out.status.success());
    let made = String::from_utf8(out.stdout).unwrap();
    let written = std::fs::read_to_string(repo("docs/guide/cli-reference.md")).unwrap();
    assert!(
        made == written,
        "docs/guide/cli-reference.md is out of date: run `cargo run -- cli-reference > docs/guide/cli-reference.md`"
    );
    // every visible subcommand has its section
    for sub in [
        "simulate",
        "modes",
        "shaper",
        "compare",
        "robustness",
        "recommend",
        "render",
        "identify",
        "track",
        "challenge",
        "keys",
    ] {
        assert!(written.contains(&format!("## beamlab {sub}\n")), "{sub}");
    }
}

#[test]
fn the_guide_links_to_pages_that_exist() {
    for page in [
        "README.md",
        "docs/guide/getting-started.md",
        "docs/guide/sandbox-tour.md",
        "docs/guide/identify.md",
        "docs/guide/video.md",
        "docs/guide/shapers.md",
        "docs/guide/feedback.md",
        "docs/guide/teaching.md",
        "docs/guide/python.md",
        "docs/guide/live.md",
    ] {
        let text = std::fs::read_to_string(repo(page)).unwrap();
        let dir = repo(page).parent().unwrap().to_path_buf();
        for (i, _) in text.match_indices("](") {
            let rest = &text[i + 2..];
            let target = &rest[..rest.find(')').unwrap()];
            if target.starts_with("http") || target.starts_with('#') {
                continue;
            }
            let file = target.split('#').next().unwrap();
            assert!(
                dir.join(file).exists(),
                "{page}: a link to {target}, which is not there"
            );
        }
    }
}

#[test]
fn the_readme_is_short_and_starts_with_the_two_commands() {
    let text = std::fs::read_to_string(repo("README.md")).unwrap();
    let words = text.split_whitespace().count();
    assert!(
        words <= 1000,
        "README.md has {words} words; the guide is the place for more"
    );
    let first_block: Vec<&str> = text
        .split("```sh\n")
        .nth(1)
        .and_then(|b| b.split("```").next())
        .unwrap()
        .lines()
        .collect();
    assert_eq!(first_block, ["cargo run --release", "cargo test"]);
}
