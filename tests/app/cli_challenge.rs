//! `beamlab challenge` through the command line: a class made, a mystery
//! beam probed, identified with the ordinary `identify`, shaped, submitted
//! and graded; the seal against reading and editing; determinism by seed;
//! the budget; each bad input's exit 2.

use std::path::{Path, PathBuf};

use crate::common::{beamlab, temp_file};

/// A fresh folder for a class.
fn class_dir(tag: &str) -> PathBuf {
    let d = temp_file(tag, "class");
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Runs beamlab, asserting success; its standard output.
fn ok(args: &[&str]) -> String {
    let out = beamlab(args);
    assert!(
        out.status.success(),
        "{args:?}: {}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// Runs beamlab, asserting exit 2 and that stderr says `says`.
fn refused(args: &[&str], says: &str) {
    let out = beamlab(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(says), "{args:?}: {err}");
}

/// The answers' rows by column name.
fn answers(dir: &Path) -> Vec<std::collections::HashMap<String, String>> {
    let text = std::fs::read_to_string(dir.join("answers.csv")).unwrap();
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(str::to_string)
        .collect();
    lines
        .map(|l| {
            header
                .iter()
                .cloned()
                .zip(l.split(',').map(str::to_string))
                .collect()
        })
        .collect()
}

fn p(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// The whole round trip: the record identifies to the hidden f1 within
/// 1 % (easy), the submission's score is the one the answers' own numbers
/// give when the beam is rebuilt from them with `--set` and `compare`, and
/// the grade table says so.
#[test]
fn a_class_is_probed_identified_shaped_submitted_and_graded() {
    let dir = class_dir("challenge-trip");
    ok(&[
        "challenge",
        "new",
        "--count",
        "3",
        "--seed",
        "7",
        "--out",
        p(&dir),
    ]);
    let ch = dir.join("challenge-02.toml");
    let rec = dir.join("tap.csv");
    ok(&[
        "challenge",
        "experiment",
        p(&ch),
        "--kind",
        "tap",
        "--csv",
        p(&rec),
    ]);
    let v: serde_json::Value = serde_json::from_str(&ok(&["identify", p(&rec), "--json"])).unwrap();
    let (f1, z1) = (
        v["modes"][0]["freq_hz"].as_f64().unwrap(),
        v["modes"][0]["damping_ratio"].as_f64().unwrap(),
    );
    let a = &answers(&dir)[1];
    let truth: f64 = a["f1_hz"].parse().unwrap();
    println!("challenge 2: identified f1 {f1} Hz, ζ1 {z1}; hidden f1 {truth} Hz");
    assert!((f1 / truth - 1.0).abs() < 0.01, "{f1} against {truth}");
    let sub = dir.join("ada.json");
    ok(&[
        "challenge",
        "submit",
        p(&ch),
        "--shaper",
        "zv",
        "--freq",
        &format!("{f1}"),
        "--damping",
        &format!("{z1}"),
        "--student",
        "Ada",
        "--out",
        p(&sub),
    ]);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&sub).unwrap()).unwrap();
    let score = s["score"]["residual_pct"].as_f64().unwrap();
    assert_eq!(s["experiments"], 1);

    // the score again, from the answers' numbers on the base scene
    let set = |k: &str, v: &str| format!("{k}={v}");
    let over = [
        set("beam.length", &a["length_m"]),
        set(
            "beam.section",
            &format!(
                "{{ shape = \"rectangle\", width = {}, thickness = {} }}",
                a["width_m"], a["thickness_m"]
            ),
        ),
        set(
            "beam.material",
            &format!(
                "{{ youngs_modulus = {}, density = {} }}",
                a["youngs_pa"], a["density_kg_m3"]
            ),
        ),
        set("beam.tip_mass", &a["tip_mass_kg"]),
        set("beam.damping.ratio", &a["damping_ratio"]),
        set("motion.duration", &a["move_duration_s"]),
        set("shaper.freq", &format!("{f1}")),
        set("shaper.damping", &format!("{z1}")),
        set("shaper.modes", "1"),
    ];
    let scene = temp_file("challenge-trip", "rebuilt.toml");
    let base = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/seed-paper-shapers.toml"),
    )
    .unwrap();
    // the answers give the beam by its section and material
    let base: String = base
        .lines()
        .filter(|l| !l.starts_with("linear_density") && !l.starts_with("ei_x"))
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(&scene, base).unwrap();
    let mut args = vec!["compare", p(&scene), "--shapers", "zv", "--json"];
    for o in &over {
        args.extend(["--set", o.as_str()]);
    }
    let rows: serde_json::Value = serde_json::from_str(&ok(&args)).unwrap();
    let again = rows[0]["residual_pct"].as_f64().unwrap();
    assert!(
        (again - score).abs() < 1e-9,
        "submitted {score} %, recomputed {again} %"
    );

    let table_csv = dir.join("grade.csv");
    let png = dir.join("grade.png");
    let table = ok(&[
        "challenge",
        "grade",
        p(&sub),
        "--answers",
        p(&dir.join("answers.csv")),
        "--key",
        p(&dir.join("class.key")),
        "--csv",
        p(&table_csv),
        "--png",
        p(&png),
    ]);
    assert!(table.contains("| Ada | 2 | zv |"), "{table}");
    let row = std::fs::read_to_string(&table_csv).unwrap();
    let cells: Vec<&str> = row.lines().nth(1).unwrap().split(',').collect();
    assert_eq!(cells[0], "Ada");
    assert!(
        (cells[3].parse::<f64>().unwrap() - score).abs() < 1e-3,
        "{row}"
    );
    assert!(
        (cells[7].parse::<f64>().unwrap() - truth).abs() < 1e-5,
        "{row}"
    );
    assert!(image::open(&png).is_ok(), "the histogram");
    let _ = std::fs::remove_dir_all(dir.parent().unwrap());
}

/// Sealed: no hidden value in the file in any decimal form (m, mm, g, %),
/// the public part carries no digit of them at all, scene commands refuse
/// the file, an edited challenge is refused, and an edited or foreign
/// submission is named and left out of the table.
#[test]
fn the_hidden_beam_cannot_be_read_or_edited() {
    let dir = class_dir("challenge-seal");
    ok(&[
        "challenge",
        "new",
        "--count",
        "2",
        "--seed",
        "11",
        "--difficulty",
        "hard",
        "--out",
        p(&dir),
    ]);
    let ch = dir.join("challenge-01.toml");
    let text = std::fs::read_to_string(&ch).unwrap();
    let public: String = text
        .lines()
        .filter(|l| !l.starts_with("sealed"))
        .collect::<Vec<_>>()
        .join("\n");
    let a = &answers(&dir)[0];
    for key in [
        "length_m",
        "width_m",
        "thickness_m",
        "tip_mass_kg",
        "damping_ratio",
        "f1_hz",
        "zeta1",
        "f2_hz",
    ] {
        let v: f64 = a[key].parse().unwrap();
        for scale in [1.0, 1e3, 100.0] {
            for d in 2..=6 {
                let s = format!("{:.*}", d, v * scale);
                assert!(!text.contains(&s), "{key} = {v} as {s} in the file");
            }
        }
        let digits = format!("{:.3}", v)
            .replace("0.", "")
            .trim_start_matches('0')
            .to_string();
        assert!(
            digits.len() < 3 || !public.contains(&digits),
            "{key}'s digits {digits} in the public part"
        );
    }
    for cmd in [
        vec!["modes", p(&ch)],
        vec!["simulate", p(&ch)],
        vec!["render", p(&ch), "--out", "/tmp/never.png"],
    ] {
        refused(&cmd, "a beamlab challenge, whose beam is sealed");
    }
    let edited = dir.join("edited.toml");
    std::fs::write(&edited, text.replace("budget = 4", "budget = 40")).unwrap();
    refused(
        &[
            "challenge",
            "experiment",
            p(&edited),
            "--kind",
            "tap",
            "--csv",
            "/tmp/never.csv",
        ],
        "was edited",
    );
    let i = text.find("sealed = \"").unwrap() + 20;
    let mut bytes = text.clone().into_bytes();
    bytes[i] = if bytes[i] == b'A' { b'B' } else { b'A' };
    std::fs::write(&edited, bytes).unwrap();
    refused(
        &[
            "challenge",
            "submit",
            p(&edited),
            "--shaper",
            "zv",
            "--freq",
            "3",
            "--out",
            "/tmp/never.json",
        ],
        "was edited",
    );

    let good = dir.join("good.json");
    ok(&[
        "challenge",
        "submit",
        p(&ch),
        "--shaper",
        "zvd",
        "--freq",
        "3.1",
        "--damping",
        "0.01",
        "--student",
        "Cy",
        "--out",
        p(&good),
    ]);
    let forged = dir.join("forged.json");
    let mut g: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&good).unwrap()).unwrap();
    g["score"]["residual_pct"] = serde_json::json!(0.0001);
    std::fs::write(&forged, serde_json::to_string_pretty(&g).unwrap()).unwrap();
    let other = class_dir("challenge-other");
    ok(&[
        "challenge",
        "new",
        "--count",
        "1",
        "--seed",
        "12",
        "--out",
        p(&other),
    ]);
    let foreign = dir.join("foreign.json");
    ok(&[
        "challenge",
        "submit",
        p(&other.join("challenge-01.toml")),
        "--shaper",
        "zv",
        "--freq",
        "3",
        "--out",
        p(&foreign),
    ]);
    let out = beamlab(&[
        "challenge",
        "grade",
        p(&good),
        p(&forged),
        p(&foreign),
        "--answers",
        p(&dir.join("answers.csv")),
        "--key",
        p(&dir.join("class.key")),
    ]);
    // the table of what checked, each refused one named, and exit 2
    assert_eq!(out.status.code(), Some(2));
    let (table, err) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert_eq!(table.matches("| Cy |").count(), 1, "{table}");
    assert!(
        err.contains("forged.json: its signature does not check"),
        "{err}"
    );
    assert!(
        err.contains("foreign.json: a submission for class"),
        "{err}"
    );
    assert!(err.contains("2 submissions were refused"), "{err}");
    // the other class's key, answers from another class, a missing file
    refused(
        &[
            "challenge",
            "grade",
            p(&good),
            "--answers",
            p(&dir.join("answers.csv")),
            "--key",
            p(&other.join("class.key")),
        ],
        "another class's",
    );
    refused(
        &[
            "challenge",
            "grade",
            p(&good),
            "--answers",
            p(&dir.join("none.csv")),
            "--key",
            p(&dir.join("class.key")),
        ],
        "cannot read",
    );
    refused(
        &[
            "challenge",
            "experiment",
            "no/such.toml",
            "--kind",
            "tap",
            "--csv",
            "/tmp/never.csv",
        ],
        "cannot read",
    );
    let _ = std::fs::remove_dir_all(dir.parent().unwrap());
    let _ = std::fs::remove_dir_all(other.parent().unwrap());
}

/// The same seed makes the same class, byte for byte; another seed
/// another; a submission for a challenge the answers do not list is
/// refused; a medium class's budget of six experiments holds.
#[test]
fn classes_are_made_by_seed_and_budgets_hold() {
    let (a, b, c) = (
        class_dir("challenge-a"),
        class_dir("challenge-b"),
        class_dir("challenge-c"),
    );
    for (d, seed, n) in [(&a, "5", "2"), (&b, "5", "2"), (&c, "6", "2")] {
        ok(&[
            "challenge",
            "new",
            "--count",
            n,
            "--seed",
            seed,
            "--difficulty",
            "medium",
            "--out",
            p(d),
        ]);
    }
    for f in [
        "challenge-01.toml",
        "challenge-02.toml",
        "answers.csv",
        "class.key",
    ] {
        assert_eq!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
            "{f}"
        );
        assert_ne!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(c.join(f)).unwrap(),
            "{f}"
        );
    }
    refused(
        &[
            "challenge",
            "new",
            "--count",
            "2",
            "--seed",
            "5",
            "--out",
            p(&a),
        ],
        "holds a class already",
    );
    let more = class_dir("challenge-more");
    ok(&[
        "challenge",
        "new",
        "--count",
        "3",
        "--seed",
        "5",
        "--difficulty",
        "medium",
        "--out",
        p(&more),
    ]);
    let third = a.join("third.json");
    ok(&[
        "challenge",
        "submit",
        p(&more.join("challenge-03.toml")),
        "--shaper",
        "zv",
        "--freq",
        "3",
        "--out",
        p(&third),
    ]);
    let out = beamlab(&[
        "challenge",
        "grade",
        p(&third),
        "--answers",
        p(&a.join("answers.csv")),
        "--key",
        p(&a.join("class.key")),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(
        String::from_utf8_lossy(&out.stderr).contains("which the answers do not list"),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );

    let ch = a.join("challenge-01.toml");
    for k in 0..6 {
        let out = ok(&[
            "challenge",
            "experiment",
            p(&ch),
            "--kind",
            "tap",
            "--duration",
            "2",
            "--csv",
            p(&a.join("r.csv")),
        ]);
        assert!(out.contains(&format!("{} of 6 left", 5 - k)), "{out}");
    }
    refused(
        &[
            "challenge",
            "experiment",
            p(&ch),
            "--kind",
            "tap",
            "--csv",
            p(&a.join("r.csv")),
        ],
        "the budget of 6 experiments is spent",
    );
    let ch2 = a.join("challenge-02.toml");
    refused(
        &[
            "challenge",
            "experiment",
            p(&ch2),
            "--kind",
            "pluck",
            "--csv",
            p(&a.join("r.csv")),
        ],
        "--kind pluck: expected tap, chirp or step",
    );
    refused(
        &[
            "challenge",
            "experiment",
            p(&ch2),
            "--kind",
            "tap",
            "--rate",
            "1000",
            "--csv",
            p(&a.join("r.csv")),
        ],
        "samples at up to 200 Hz",
    );
    refused(
        &[
            "challenge",
            "new",
            "--count",
            "0",
            "--seed",
            "1",
            "--out",
            p(&a.join("x")),
        ],
        "--count 0",
    );
    refused(
        &[
            "challenge",
            "new",
            "--count",
            "1",
            "--seed",
            "1",
            "--difficulty",
            "extreme",
            "--out",
            p(&a.join("x")),
        ],
        "--difficulty extreme",
    );
    for d in [a, b, c, more] {
        let _ = std::fs::remove_dir_all(d.parent().unwrap());
    }
}
