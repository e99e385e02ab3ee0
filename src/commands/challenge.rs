//! `challenge`: a teacher's class of mystery beams (`new`: exam files or
//! practice challenges for the students, the teacher's folder apart), a
//! student's experiments on a practice challenge (`experiment`) and the
//! shaper they hand in (`submit`), and the teacher's table of the class
//! (`grade`), every score computed from the teacher's own files.

use std::path::Path;

use beamlab::challenge::Mode;
use beamlab::challenge::class::{self, ClassSpec};
use beamlab::challenge::exam::{self, Exam};
use beamlab::challenge::experiment::{self, Kind};
use beamlab::challenge::file::Challenge;
use beamlab::challenge::grade::{
    ClassGrades, Row, answer, answers_header, grade_class, table_csv, table_markdown,
};
use beamlab::challenge::level::Level;
use beamlab::challenge::submission::Submission;
use beamlab::challenge::teacher::{ANSWERS_FILE, CLASS_FILE, Teacher};
use beamlab::plot::{Figure, Panel, Series};

use crate::cli_challenge::ChallengeAction;
use crate::failure::{BadInput, Failure};

/// A bad file or flag: exit 2.
fn bad(e: impl std::fmt::Display) -> Failure {
    Failure::from(BadInput(e.to_string()))
}

/// Writes `text` to `path`, saying so.
fn write(path: &Path, text: &str) -> Result<(), Failure> {
    std::fs::write(path, text).map_err(|e| bad(format!("{}: cannot write: {e}", path.display())))
}

/// `beamlab challenge …`.
pub(crate) fn challenge_cmd(a: &ChallengeAction) -> Result<(), Failure> {
    match a {
        ChallengeAction::New {
            mode,
            count,
            students,
            seed,
            difficulty,
            base,
            records,
            out,
        } => {
            let mode = Mode::parse(mode)
                .ok_or_else(|| bad(format!("--mode {mode}: expected {}", Mode::NAMES)))?;
            let names: Vec<Option<String>> = match (students, count) {
                (Some(p), _) => {
                    let text = std::fs::read_to_string(p).map_err(|e| {
                        bad(format!("--students {}: cannot read: {e}", p.display()))
                    })?;
                    class::roster(&text, &p.display().to_string())
                        .map_err(bad)?
                        .into_iter()
                        .map(Some)
                        .collect()
                }
                (None, Some(n)) if (1..=class::MAX_COUNT).contains(n) => vec![None; *n as usize],
                (None, n) => {
                    return Err(bad(format!(
                        "--count {}: expected 1 to {}",
                        n.unwrap_or(0),
                        class::MAX_COUNT
                    )));
                }
            };
            new_class(mode, names, *seed, difficulty, base, records, out)
        }
        ChallengeAction::Experiment {
            file,
            kind,
            rate,
            duration,
            csv,
        } => run_experiment(file, kind, *rate, *duration, csv),
        ChallengeAction::Submit {
            file,
            shaper,
            freq,
            damping,
            student,
            out,
        } => submit(file, shaper, *freq, *damping, student, out),
        ChallengeAction::Grade {
            submissions,
            teacher,
            csv,
            png,
        } => grade_cmd(submissions, teacher, csv.as_deref(), png.as_deref()),
    }
}

/// `challenge new`.
fn new_class(
    mode: Mode,
    students: Vec<Option<String>>,
    seed: u64,
    difficulty: &str,
    base: &Path,
    records: &[String],
    out: &Path,
) -> Result<(), Failure> {
    let level = Level::parse(difficulty).ok_or_else(|| {
        bad(format!(
            "--difficulty {difficulty}: expected {}",
            Level::NAMES
        ))
    })?;
    let kinds = records
        .iter()
        .map(|r| {
            Kind::parse(r.trim())
                .ok_or_else(|| bad(format!("--records {r}: expected {}", Kind::NAMES)))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let (to_students, to_teacher) = (out.join("students"), out.join("teacher"));
    if to_teacher.join(CLASS_FILE).exists() || to_students.exists() {
        return Err(bad(format!(
            "--out {}: it holds a class already (students/, teacher/); choose another folder",
            out.display()
        )));
    }
    let text = beamlab::scene::library::read(base)
        .map_err(|e| bad(format!("--base {}: cannot read: {e}", base.display())))?;
    let base_shown = base.display().to_string();
    let class = class::make(&ClassSpec {
        seed,
        level,
        mode,
        students,
        base: &text,
        base_path: &base_shown,
    })
    .map_err(bad)?;
    let mut answers = format!(
        "# beamlab class {}: {} {} {} challenges on {}, seed {seed}. The teacher's: keep it from the students.\n{}\n",
        class.id,
        class.challenges.len(),
        level.name(),
        mode.name(),
        base.display(),
        answers_header()
    );
    let mut files = Vec::new();
    let mut handed = Vec::new();
    for ch in &class.challenges {
        let n = ch.public.number;
        let (name, text, issued) = match mode {
            Mode::Exam => {
                let issued = exam::make(ch, &class.key, &kinds).map_err(bad)?;
                (
                    format!("exam-{n:02}.toml"),
                    issued.text.clone(),
                    Some(issued),
                )
            }
            Mode::Practice => (
                format!("challenge-{n:02}.toml"),
                ch.to_text().map_err(bad)?,
                None,
            ),
        };
        handed.push((name.clone(), text));
        files.push((name, issued));
        answers.push_str(&answer(ch).map_err(bad)?.row());
        answers.push('\n');
    }
    for d in [&to_students, &to_teacher] {
        std::fs::create_dir_all(d).map_err(|e| bad(format!("--out {}: {e}", d.display())))?;
    }
    for (name, text) in &handed {
        write(&to_students.join(name), text)?;
    }
    let teacher = Teacher::new(&class, seed, &base_shown, files);
    write(&to_teacher.join(CLASS_FILE), &teacher.to_text())?;
    write(&to_teacher.join(ANSWERS_FILE), &answers)?;
    let what = match mode {
        Mode::Exam => "exam files (records only: no beam to open)",
        Mode::Practice => "practice challenges (sealed beams, for practice)",
    };
    println!(
        "class {}: {} {} {what}\nhand out: {} ({} …)\nkeep to yourself: {} ({CLASS_FILE}: the class key and the hidden beams; {ANSWERS_FILE})",
        class.id,
        class.challenges.len(),
        level.name(),
        to_students.display(),
        handed[0].0,
        to_teacher.display()
    );
    Ok(())
}

/// `challenge experiment`.
fn run_experiment(
    file: &Path,
    kind: &str,
    rate: Option<f64>,
    duration: Option<f64>,
    csv: &Path,
) -> Result<(), Failure> {
    let k =
        Kind::parse(kind).ok_or_else(|| bad(format!("--kind {kind}: expected {}", Kind::NAMES)))?;
    let mut ch = Challenge::read(file).map_err(bad)?;
    let (used, draw) = experiment::next(&ch, file).map_err(bad)?;
    let m =
        experiment::run(&ch, k, rate, duration, draw).map_err(|e| crate::failure::refused(&e))?;
    write(csv, &m.to_csv(&ch, k))?;
    experiment::record_use(&mut ch, file, k, m.rate_hz).map_err(bad)?;
    let left = match ch.public.budget {
        0 => String::new(),
        b => format!(", {} of {b} left", b - used - 1),
    };
    println!(
        "{} (practice): {} experiment, {} samples at {} Hz{left}\nwrote {}",
        ch.public.id,
        k.name(),
        m.t_s.len(),
        beamlab::ident::format_rate(m.rate_hz),
        csv.display()
    );
    Ok(())
}

/// `challenge submit`: from an exam file or a practice challenge.
fn submit(
    file: &Path,
    shaper: &str,
    freq: f64,
    damping: f64,
    student: &str,
    out: &Path,
) -> Result<(), Failure> {
    let text = std::fs::read_to_string(file)
        .map_err(|e| bad(format!("{}: cannot read: {e}", file.display())))?;
    if Exam::is_exam(&text) {
        let e = Exam::parse(&text, &file.display().to_string()).map_err(bad)?;
        let s = Submission::exam(&e, student, shaper, freq, damping).map_err(bad)?;
        write(out, &s.to_text())?;
        println!(
            "{} (exam): {shaper} at {freq} Hz, ζ {damping}, handed in by {}\nwrote {}: your teacher computes its score on your beam",
            e.public.id,
            s.student,
            out.display()
        );
        return Ok(());
    }
    let ch = Challenge::read(file).map_err(bad)?;
    let s = Submission::practice(&ch, student, shaper, freq, damping).map_err(bad)?;
    write(out, &s.to_text())?;
    let (score, used) = (s.score.unwrap_or_default(), ch.hidden.experiments);
    println!(
        "{} (practice): {shaper} at {freq} Hz, ζ {damping}: residual {:.2} % of the unshaped move's, delay {:.4} s ({used} experiment{} used)\nwrote {}",
        ch.public.id,
        score.residual_pct,
        score.delay_s,
        if used == 1 { "" } else { "s" },
        out.display()
    );
    Ok(())
}

/// `challenge grade`.
fn grade_cmd(
    submissions: &[std::path::PathBuf],
    teacher_dir: &Path,
    csv: Option<&Path>,
    png: Option<&Path>,
) -> Result<(), Failure> {
    let ClassGrades {
        class,
        mode,
        level,
        rows,
        refused,
    } = grade_class(submissions, teacher_dir).map_err(bad)?;
    let class = &class;
    print!(
        "class {class} ({}, {}): every score computed here on the hidden beams\n{}",
        mode.name(),
        level,
        table_markdown(&rows)
    );
    for r in &refused {
        eprintln!("refused: {r}");
    }
    if let Some(p) = csv {
        write(p, &table_csv(&rows))?;
    }
    if let Some(p) = png {
        histogram(&rows, class)
            .save(p)
            .map_err(|e| bad(format!("--png {}: {e}", p.display())))?;
    }
    // the table stands for what checked; a refused one is still an error
    match (rows.is_empty(), refused.len()) {
        (true, _) => Err(bad("no submission could be graded".to_string())),
        (false, 0) => Ok(()),
        (false, n) => Err(bad(format!(
            "{n} submission{} refused (named above); the table holds the rest",
            if n == 1 { " was" } else { "s were" }
        ))),
    }
}

/// The class's scores as a histogram: students per 5 % of residual.
fn histogram(rows: &[Row], class: &str) -> Figure {
    const BIN_PCT: f64 = 5.0;
    let top = rows
        .iter()
        .map(|r| r.score.residual_pct)
        .fold(BIN_PCT, f64::max);
    let bins = (top / BIN_PCT).ceil() as usize;
    let mut counts = vec![0usize; bins.max(1)];
    for r in rows {
        let k = ((r.score.residual_pct / BIN_PCT) as usize).min(counts.len() - 1);
        counts[k] += 1;
    }
    // bars as a stepped outline
    let mut pts = vec![(0.0, 0.0)];
    for (k, c) in counts.iter().enumerate() {
        let (a, b) = (k as f64 * BIN_PCT, (k + 1) as f64 * BIN_PCT);
        pts.extend([(a, *c as f64), (b, *c as f64), (b, 0.0)]);
    }
    let mut panel = Panel::new(
        "residual vibration (% of the unshaped move's)",
        "students",
        vec![Series {
            name: format!("{} submissions", rows.len()),
            points: pts,
            color: [40, 110, 220],
            dots: false,
        }],
    );
    panel.y_step = Some(1.0);
    Figure {
        title: format!("Class {class}: scores in bins of {BIN_PCT:.0} %"),
        panels: vec![panel],
    }
}
