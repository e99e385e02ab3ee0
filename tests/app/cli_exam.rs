//! `beamlab challenge` in exam mode through the command line: the files
//! hold records only (no beam's number in any form), `identify` reads
//! them, a plain submission is scored by the teacher's grade on the hidden
//! beam (the score recomputed here from the answers' numbers with
//! `compare`), and every bad submission is refused in words with the rest
//! graded.

use std::path::Path;

use crate::cli_challenge::{
    HIDDEN, answers, class_dir, forms, new_class, ok, p, rebuilt_score, refused,
};
use crate::common::{beamlab, temp_file};

/// An exam round trip: the records identify to the hidden f1 within 1 %,
/// the plain submission carries no score, the teacher's grade computes
/// the one the answers' own numbers give, and the CSV and histogram
/// follow.
#[test]
fn an_exam_is_identified_submitted_and_graded_by_the_teacher() {
    let dir = class_dir("exam-trip");
    let roster = temp_file("exam-trip", "roster.txt");
    std::fs::write(&roster, "# class 3B\nAda L.\nBob K.\n\nCy M.\n").unwrap();
    let said = new_class(
        &["--mode", "exam", "--students", p(&roster), "--seed", "7"],
        &dir,
    );
    assert!(
        said.contains("hand out:") && said.contains("keep to yourself:"),
        "{said}"
    );
    let mut handed: Vec<String> = std::fs::read_dir(dir.join("students"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    handed.sort();
    assert_eq!(handed, ["exam-01.toml", "exam-02.toml", "exam-03.toml"]);
    let exam = dir.join("students/exam-02.toml");
    let v: serde_json::Value =
        serde_json::from_str(&ok(&["identify", p(&exam), "--run", "tap", "--json"])).unwrap();
    let (f1, z1) = (
        v["modes"][0]["freq_hz"].as_f64().unwrap(),
        v["modes"][0]["damping_ratio"].as_f64().unwrap(),
    );
    let a = &answers(&dir)[1];
    let truth: f64 = a["f1_hz"].parse().unwrap();
    println!("exam 2: the tap record identifies f1 {f1} Hz, ζ1 {z1}; hidden f1 {truth} Hz");
    assert!((f1 / truth - 1.0).abs() < 0.01, "{f1} against {truth}");
    // every record reads: identify prints each run
    let all = ok(&["identify", p(&exam)]);
    for run in ["run \"tap\"", "run \"chirp\"", "run \"step\""] {
        assert!(all.contains(run), "{run}: {all}");
    }
    let sub = dir.join("bob.json");
    let said = ok(&[
        "challenge",
        "submit",
        p(&exam),
        "--shaper",
        "zv",
        "--freq",
        &format!("{f1}"),
        "--damping",
        &format!("{z1}"),
        "--out",
        p(&sub),
    ]);
    assert!(said.contains("your teacher computes its score"), "{said}");
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&sub).unwrap()).unwrap();
    assert_eq!(s["student"], "Bob K.", "the name the exam was made for");
    assert!(
        s.get("score").is_none() && s.get("experiments").is_none(),
        "{s}"
    );

    let table_csv = dir.join("grade.csv");
    let png = dir.join("grade.png");
    let table = ok(&[
        "challenge",
        "grade",
        p(&sub),
        "--teacher",
        p(&dir.join("teacher")),
        "--csv",
        p(&table_csv),
        "--png",
        p(&png),
    ]);
    assert!(table.contains("| Bob K. | 2 | zv |"), "{table}");
    let row = std::fs::read_to_string(&table_csv).unwrap();
    let header: Vec<&str> = row.lines().next().unwrap().split(',').collect();
    let cells: Vec<&str> = row.lines().nth(1).unwrap().split(',').collect();
    let cell = |name: &str| cells[header.iter().position(|h| *h == name).unwrap()];
    let again = rebuilt_score(a, "zv", f1, z1);
    let graded: f64 = cell("residual_pct").parse().unwrap();
    println!("exam 2: graded {graded} %, rebuilt from the answers {again} %");
    assert!(
        (graded - again).abs() < 1e-9,
        "graded {graded}, rebuilt {again}"
    );
    assert!((cell("f1_true_hz").parse::<f64>().unwrap() - truth).abs() < 1e-9);
    let err: f64 = cell("f1_error_pct").parse().unwrap();
    assert!((err - 100.0 * (f1 / truth - 1.0)).abs() < 1e-9, "{row}");
    assert_eq!((cell("mode"), cell("experiments")), ("exam", "3"));
    assert!(image::open(&png).is_ok(), "the histogram");
    let _ = std::fs::remove_dir_all(dir.parent().unwrap());
}

/// An exam file holds none of the beam's numbers: outside the records'
/// rows no decimal form of any hidden value (m, ×100, ×1000; 2 to 6
/// decimals) and only the public keys; in the rows, times on the sample
/// clock, readings on the sensor's resolution and the hub on the public
/// move, so no digit is free to carry a hidden value. A hand edit is
/// refused by identify and submit.
#[test]
fn an_exam_file_holds_none_of_the_beams_numbers_and_refuses_edits() {
    let dir = class_dir("exam-hunt");
    new_class(
        &[
            "--mode",
            "exam",
            "--count",
            "2",
            "--seed",
            "11",
            "--difficulty",
            "hard",
        ],
        &dir,
    );
    let file = dir.join("students/exam-01.toml");
    let text = std::fs::read_to_string(&file).unwrap();
    let a = &answers(&dir)[0];
    let is_row = |l: &str| l.starts_with(|c: char| c.is_ascii_digit() || c == '-');
    let (rows, rest): (Vec<&str>, Vec<&str>) = text.lines().partition(|l| is_row(l));
    let rest = rest.join("\n");
    assert!(rows.len() > 10_000, "the records: {} rows", rows.len());
    for key in HIDDEN {
        let v: f64 = a[key].parse().unwrap();
        for s in forms(v) {
            assert!(!rest.contains(&s), "{key} = {v} as {s} outside the records");
        }
    }
    // the public keys alone
    let doc: toml::Table = toml::from_str(&text[..text.rfind("check = ").unwrap()]).unwrap();
    let mut keys: Vec<&String> = doc["exam"].as_table().unwrap().keys().collect();
    keys.sort();
    assert_eq!(
        keys,
        [
            "class",
            "exam",
            "format",
            "id",
            "level",
            "max_rate_hz",
            "nominal_tip_mass_kg",
            "number",
            "standard_move"
        ]
    );
    for r in doc["record"].as_array().unwrap() {
        let mut k: Vec<&String> = r.as_table().unwrap().keys().collect();
        k.sort();
        assert_eq!(k, ["about", "csv", "name"]);
    }
    // the rows: hard's sensor at 200 Hz, a reading a count of 0.04 m/s²
    let (rate, lsb) = (200.0, 0.04);
    let mut hub_values = std::collections::BTreeSet::new();
    for row in &rows {
        let c: Vec<f64> = row.split(',').map(|x| x.parse().unwrap()).collect();
        let ticks = c[0] * rate * 5.0;
        assert!(
            (ticks - ticks.round()).abs() < 1e-3,
            "time {} off the clock",
            c[0]
        );
        let counts = c[c.len() - 1] / lsb;
        assert!(
            (counts - counts.round()).abs() < 1e-6,
            "reading {} off the resolution",
            c[c.len() - 1]
        );
        if c.len() == 3 {
            hub_values.insert((c[1] * 1e7).round() as i64);
        }
    }
    // the step's hub ends on the public move's 50 mm
    assert!(hub_values.contains(&500_000), "the standard move's end");

    let edited = dir.join("edited.toml");
    std::fs::write(&edited, text.replacen("0.0", "0.1", 1)).unwrap();
    refused(
        &["identify", p(&edited)],
        "the exam file was edited by hand",
    );
    refused(
        &[
            "challenge",
            "submit",
            p(&edited),
            "--shaper",
            "zv",
            "--freq",
            "3",
            "--student",
            "X",
            "--out",
            "/tmp/never.json",
        ],
        "the exam file was edited by hand",
    );
    // nothing runs experiments on an exam, and no scene command reads it
    refused(
        &[
            "challenge",
            "experiment",
            p(&file),
            "--kind",
            "tap",
            "--csv",
            "/tmp/never.csv",
        ],
        "an exam file",
    );
    refused(&["modes", p(&file)], "a beamlab exam file");
    let _ = std::fs::remove_dir_all(dir.parent().unwrap());
}

/// Bad submissions: another class's, another student's file (by name, and
/// the same exam file handed in twice), an unknown challenge, an edited
/// exam file's, one with no numbers, one that is no submission: each
/// refused in words, exit 2, and the rest still graded.
#[test]
fn bad_submissions_are_refused_and_the_rest_graded() {
    let (dir, other) = (class_dir("exam-bad"), class_dir("exam-other"));
    let roster = temp_file("exam-bad", "roster.txt");
    std::fs::write(&roster, "Ada\nBob\n").unwrap();
    new_class(
        &["--mode", "exam", "--students", p(&roster), "--seed", "3"],
        &dir,
    );
    new_class(&["--mode", "exam", "--count", "1", "--seed", "3"], &other);
    let submit = |exam: &Path, student: &str, out: &Path| {
        ok(&[
            "challenge",
            "submit",
            p(exam),
            "--shaper",
            "zv",
            "--freq",
            "3",
            "--damping",
            "0.01",
            "--student",
            student,
            "--out",
            p(out),
        ]);
    };
    let (ada, bob) = (
        dir.join("students/exam-01.toml"),
        dir.join("students/exam-02.toml"),
    );
    let good = dir.join("ada.json");
    submit(&ada, "Ada", &good);
    refused(
        &[
            "challenge",
            "submit",
            p(&ada),
            "--shaper",
            "zv",
            "--freq",
            "3",
            "--student",
            "Bob",
            "--out",
            "/tmp/never.json",
        ],
        "this file was made for Ada, not Bob",
    );
    let foreign = dir.join("foreign.json");
    submit(&other.join("students/exam-01.toml"), "Dee", &foreign);
    // by hand: Bob's name on Ada's file, an unknown challenge, a digest
    // of another text, no numbers, not JSON
    let by_hand = |name: &str, edit: &dyn Fn(&mut serde_json::Value)| {
        let mut v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&good).unwrap()).unwrap();
        edit(&mut v);
        let f = dir.join(name);
        std::fs::write(&f, serde_json::to_string_pretty(&v).unwrap()).unwrap();
        f
    };
    let swapped = by_hand("swapped.json", &|v| v["student"] = "Bob".into());
    let unknown = by_hand("unknown.json", &|v| {
        let id = v["challenge"].as_str().unwrap().replace("-01", "-09");
        v["challenge"] = id.into();
    });
    let digest = by_hand("digest.json", &|v| v["exam_digest"] = "00".into());
    let nonum = by_hand("nonum.json", &|v| {
        v.as_object_mut().unwrap().remove("freq_hz");
    });
    let badnum = by_hand("badnum.json", &|v| v["freq_hz"] = (-3.0).into());
    let junk = dir.join("junk.json");
    std::fs::write(&junk, "shaper = zv\n").unwrap();
    let bob_sub = dir.join("bob.json");
    submit(&bob, "Bob", &bob_sub);
    let subs = [
        &good, &foreign, &swapped, &unknown, &digest, &nonum, &badnum, &junk, &bob_sub,
    ];
    let teacher = dir.join("teacher");
    let mut args = vec!["challenge", "grade"];
    args.extend(subs.iter().map(|s| p(s)));
    args.extend(["--teacher", p(&teacher)]);
    let out = beamlab(&args);
    let (table, err) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(table.matches("| Ada |").count(), 1, "{table}");
    assert_eq!(table.matches("| Bob |").count(), 1, "{table}");
    for says in [
        "foreign.json: a submission for class",
        "swapped.json: exam file 1 was made for Ada; the submission names Bob: another student's file",
        "unknown.json: a submission for challenge",
        "which this class does not have",
        "digest.json: made from an edited exam file",
        "nonum.json: no \"freq_hz\" (the shaper's design frequency (Hz))",
        "badnum.json: design frequency -3 Hz",
        "junk.json: not a beamlab submission",
        "7 submissions were refused",
    ] {
        assert!(err.contains(says), "{says}: {err}");
    }
    // the same exam file handed in by two students
    let twice = dir.join("twice.json");
    std::fs::copy(&good, &twice).unwrap();
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&twice).unwrap()).unwrap();
    v["student"] = "Ada".into();
    std::fs::write(&twice, serde_json::to_string(&v).unwrap()).unwrap();
    ok(&[
        "challenge",
        "grade",
        p(&good),
        p(&twice),
        "--teacher",
        p(&dir.join("teacher")),
    ]);
    refused(
        &[
            "challenge",
            "grade",
            p(&good),
            "--teacher",
            p(&dir.join("students")),
        ],
        "cannot read",
    );
    for d in [dir, other] {
        let _ = std::fs::remove_dir_all(d.parent().unwrap());
    }
}
