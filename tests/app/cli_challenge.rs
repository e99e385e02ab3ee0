//! `beamlab challenge` through the command line: practice (the sealed beam
//! cannot be read or edited, the budget is counted inside the file and a
//! rewound count is refused), keys (random, in the teacher's folder only;
//! the seed draws the same beams again), and the helpers the exam's tests
//! (`cli_exam`) share.

use std::path::{Path, PathBuf};

use crate::common::{beamlab, temp_file};

/// A fresh folder for a class.
pub(crate) fn class_dir(tag: &str) -> PathBuf {
    let d = temp_file(tag, "class");
    let _ = std::fs::remove_dir_all(&d);
    d
}

/// Runs beamlab, asserting success; its standard output.
pub(crate) fn ok(args: &[&str]) -> String {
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
pub(crate) fn refused(args: &[&str], says: &str) {
    let out = beamlab(args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert!(err.contains(says), "{args:?}: {err}");
}

/// Makes a class with `challenge new` and these arguments in `dir`.
pub(crate) fn new_class(args: &[&str], dir: &Path) -> String {
    let mut all = vec!["challenge", "new"];
    all.extend(args);
    all.extend(["--out", p(dir)]);
    ok(&all)
}

/// The answers' rows by column name.
pub(crate) fn answers(dir: &Path) -> Vec<std::collections::HashMap<String, String>> {
    let text = std::fs::read_to_string(dir.join("teacher/answers.csv")).unwrap();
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

pub(crate) fn p(path: &Path) -> &str {
    path.to_str().unwrap()
}

/// Every decimal form of `v` a file might hide it in: 2 to 6 decimals, in
/// its unit, ×100 and ×1000.
pub(crate) fn forms(v: f64) -> Vec<String> {
    [1.0, 100.0, 1e3]
        .iter()
        .flat_map(|scale| (2..=6).map(move |d| format!("{:.*}", d, v * scale)))
        .collect()
}

/// The hidden values the answers list, by name.
pub(crate) const HIDDEN: [&str; 9] = [
    "length_m",
    "width_m",
    "thickness_m",
    "tip_mass_kg",
    "damping_ratio",
    "youngs_pa",
    "f1_hz",
    "zeta1",
    "f2_hz",
];

/// The score of `kind` at `f1`, `z1` on the beam the answers' row `a`
/// describes, rebuilt on the base scene and run through `compare`.
pub(crate) fn rebuilt_score(
    a: &std::collections::HashMap<String, String>,
    kind: &str,
    f1: f64,
    z1: f64,
) -> f64 {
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
    let scene = temp_file("challenge-rebuilt", "rebuilt.toml");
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
    let mut args = vec!["compare", p(&scene), "--shapers", kind, "--json"];
    for o in &over {
        args.extend(["--set", o.as_str()]);
    }
    let rows: serde_json::Value = serde_json::from_str(&ok(&args)).unwrap();
    rows[0]["residual_pct"].as_f64().unwrap()
}

/// Practice: sealed (no hidden value in the file in any decimal form,
/// scene commands refuse it, an edited file is refused), labelled practice
/// in the file, the card and the table; the budget counted inside the
/// file (no log beside it to delete), a rewound or edited count refused.
#[test]
fn a_practice_challenge_is_sealed_and_its_budget_lives_in_the_file() {
    let dir = class_dir("practice");
    new_class(
        &[
            "--mode",
            "practice",
            "--count",
            "2",
            "--seed",
            "11",
            "--difficulty",
            "hard",
        ],
        &dir,
    );
    let ch = dir.join("students/challenge-01.toml");
    let text = std::fs::read_to_string(&ch).unwrap();
    assert!(
        text.starts_with("# A beamlab practice challenge") && text.contains("mode = \"practice\"")
    );
    let a = &answers(&dir)[0];
    for key in HIDDEN {
        let v: f64 = a[key].parse().unwrap();
        for s in forms(v) {
            assert!(!text.contains(&s), "{key} = {v} as {s} in the file");
        }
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

    let rec = dir.join("r.csv");
    for k in 0..4 {
        let out = ok(&[
            "challenge",
            "experiment",
            p(&ch),
            "--kind",
            "tap",
            "--duration",
            "2",
            "--csv",
            p(&rec),
        ]);
        assert!(
            out.contains(&format!("{} of 4 left", 3 - k)) && out.contains("(practice)"),
            "{out}"
        );
    }
    let beside: Vec<_> = std::fs::read_dir(dir.join("students")).unwrap().collect();
    assert_eq!(beside.len(), 2, "no log beside the challenges");
    refused(
        &[
            "challenge",
            "experiment",
            p(&ch),
            "--kind",
            "tap",
            "--csv",
            p(&rec),
        ],
        "the budget of 4 experiments is spent",
    );
    refuses_a_rewound_or_edited_log(&dir, &ch, &rec);

    let sub = dir.join("cy.json");
    let card = ok(&[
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
        p(&sub),
    ]);
    assert!(
        card.contains("(practice)") && card.contains("4 experiments used"),
        "{card}"
    );
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&sub).unwrap()).unwrap();
    a_forged_card_is_refused_and_the_rest_regraded(&dir, &sub, &s);
    let _ = std::fs::remove_dir_all(dir.parent().unwrap());
}

/// A practice file whose last experiment was cut out, or whose first was
/// changed, is refused in words (the seal counts them).
fn refuses_a_rewound_or_edited_log(dir: &Path, ch: &Path, rec: &Path) {
    // cut the last experiment out, or change one: refused in words
    let spent = std::fs::read_to_string(ch).unwrap();
    let rewound = dir.join("rewound.toml");
    std::fs::write(&rewound, &spent[..spent.rfind("[[experiment]]").unwrap()]).unwrap();
    refused(
        &[
            "challenge",
            "experiment",
            p(&rewound),
            "--kind",
            "tap",
            "--csv",
            p(rec),
        ],
        "its experiments were rewound: the seal counts 4 experiments, the file lists 3",
    );
    std::fs::write(
        &rewound,
        spent.replacen("kind = \"tap\"", "kind = \"chirp\"", 1),
    )
    .unwrap();
    refused(
        &[
            "challenge",
            "submit",
            p(&rewound),
            "--shaper",
            "zv",
            "--freq",
            "3",
            "--student",
            "Cy",
            "--out",
            "/tmp/never.json",
        ],
        "experiment 1 in the file was edited",
    );
}

/// The teacher's grade recomputes a practice card's score: a card whose
/// score was edited is refused, the true one graded at its own number.
fn a_forged_card_is_refused_and_the_rest_regraded(dir: &Path, sub: &Path, s: &serde_json::Value) {
    // a forged card: the grade recomputes the score and refuses the edit
    let mut g = s.clone();
    g["score"]["residual_pct"] = serde_json::json!(0.0001);
    let forged = dir.join("forged.json");
    std::fs::write(&forged, serde_json::to_string_pretty(&g).unwrap()).unwrap();
    let out = beamlab(&[
        "challenge",
        "grade",
        p(sub),
        p(&forged),
        "--teacher",
        p(&dir.join("teacher")),
    ]);
    let (table, err) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("forged.json: its signature does not check"),
        "{err}"
    );
    let row = table
        .lines()
        .find(|l| l.starts_with("| Cy |"))
        .expect(&table);
    let card_pct = s["score"]["residual_pct"].as_f64().unwrap();
    assert!(row.contains(&format!("| {card_pct:.2} |")), "{row}");
    assert!(row.ends_with("| 4 | practice |"), "{row}");
}

/// Keys: each class's key comes from the operating system (two classes of
/// one seed have different keys and names), it is in the teacher's folder
/// and in no student's file; the seed draws the same beams again.
#[test]
fn class_keys_are_random_and_the_seed_draws_the_same_beams() {
    let (a, b) = (class_dir("keys-a"), class_dir("keys-b"));
    for d in [&a, &b] {
        ok(&[
            "challenge",
            "new",
            "--mode",
            "practice",
            "--count",
            "2",
            "--seed",
            "5",
            "--difficulty",
            "medium",
            "--out",
            p(d),
        ]);
    }
    let key = |d: &Path| -> (String, String) {
        let t: toml::Table =
            toml::from_str(&std::fs::read_to_string(d.join("teacher/class.toml")).unwrap())
                .unwrap();
        let c = t["class"].as_table().unwrap();
        (
            c["class"].as_str().unwrap().into(),
            c["key"].as_str().unwrap().into(),
        )
    };
    let ((ca, ka), (cb, kb)) = (key(&a), key(&b));
    assert_ne!(ka, kb, "two keys");
    assert_ne!(ca, cb, "two class names");
    for f in ["challenge-01.toml", "challenge-02.toml"] {
        let t = std::fs::read_to_string(a.join("students").join(f)).unwrap();
        assert!(!t.contains(&ka) && !t.contains(&ka[..16]), "the key in {f}");
    }
    let beams = |d: &Path| -> Vec<Vec<String>> {
        answers(d)
            .iter()
            .map(|r| HIDDEN.iter().map(|k| r[*k].clone()).collect())
            .collect()
    };
    assert_eq!(beams(&a), beams(&b), "the same beams from the same seed");
    refused(
        &[
            "challenge",
            "new",
            "--mode",
            "practice",
            "--count",
            "2",
            "--seed",
            "5",
            "--out",
            p(&a),
        ],
        "holds a class already",
    );
    bad_options_are_refused_in_words(&a);
    for d in [a, b] {
        let _ = std::fs::remove_dir_all(d.parent().unwrap());
    }
}

/// A class's and an experiment's bad options, each refused with what is
/// allowed (`a` holds a practice class already).
fn bad_options_are_refused_in_words(a: &Path) {
    refused(
        &[
            "challenge",
            "new",
            "--mode",
            "test",
            "--count",
            "1",
            "--seed",
            "1",
            "--out",
            p(&a.join("x")),
        ],
        "--mode test: expected exam or practice",
    );
    refused(
        &[
            "challenge",
            "new",
            "--mode",
            "exam",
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
            "--mode",
            "exam",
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
    refused(
        &[
            "challenge",
            "new",
            "--mode",
            "exam",
            "--count",
            "1",
            "--seed",
            "1",
            "--difficulty",
            "hard",
            "--records",
            "tap,tap,chirp,step,step",
            "--out",
            p(&a.join("x")),
        ],
        "the hard level allows 1 to 4 experiments",
    );
    let ch2 = a.join("students/challenge-02.toml");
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
}
