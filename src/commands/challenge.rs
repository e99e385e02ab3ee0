//! `challenge`: a teacher's class of mystery beams (`new`), a student's
//! experiments on one (`experiment`) and the shaper they hand in
//! (`submit`), and the teacher's table of the class (`grade`).

use std::path::Path;

use beamlab::challenge::class;
use beamlab::challenge::experiment::{self, Kind};
use beamlab::challenge::file::{Challenge, key_text, read_key};
use beamlab::challenge::grade::{Row, answer, answers_header, grade, read_answers};
use beamlab::challenge::level::Level;
use beamlab::challenge::submission::Submission;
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
            count,
            seed,
            difficulty,
            base,
            out,
        } => new_class(*count, *seed, difficulty, base, out),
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
        } => {
            let ch = Challenge::read(file).map_err(bad)?;
            let used = experiment::used(&ch, file).map_err(bad)?;
            let s = Submission::make(&ch, student, shaper, *freq, *damping, used).map_err(bad)?;
            write(out, &s.to_text())?;
            println!(
                "{}: {} at {freq} Hz, ζ {damping}: residual {:.2} % of the unshaped move's, delay {:.4} s ({used} experiment{} used)\nwrote {}",
                ch.public.id,
                shaper,
                s.score.residual_pct,
                s.score.delay_s,
                if used == 1 { "" } else { "s" },
                out.display()
            );
            Ok(())
        }
        ChallengeAction::Grade {
            submissions,
            answers,
            key,
            csv,
            png,
        } => grade_cmd(submissions, answers, key, csv.as_deref(), png.as_deref()),
    }
}

/// `challenge new`.
fn new_class(
    count: u32,
    seed: u64,
    difficulty: &str,
    base: &Path,
    out: &Path,
) -> Result<(), Failure> {
    let level = Level::parse(difficulty).ok_or_else(|| {
        bad(format!(
            "--difficulty {difficulty}: expected {}",
            Level::NAMES
        ))
    })?;
    let text = beamlab::scene::library::read(base)
        .map_err(|e| bad(format!("--base {}: cannot read: {e}", base.display())))?;
    let (key, challenges) =
        class::make(seed, count, level, &text, &base.display().to_string()).map_err(bad)?;
    if out.join("answers.csv").exists() || out.join("class.key").exists() {
        return Err(bad(format!(
            "--out {}: it holds a class already (answers.csv, class.key); choose another folder",
            out.display()
        )));
    }
    std::fs::create_dir_all(out).map_err(|e| bad(format!("--out {}: {e}", out.display())))?;
    let mut answers = format!(
        "# beamlab class {}: {count} {} challenges on {}, seed {seed}. The teacher's: keep it from the students.\n{}\n",
        challenges[0].public.class,
        level.name(),
        base.display(),
        answers_header()
    );
    for ch in &challenges {
        write(
            &out.join(format!("challenge-{:02}.toml", ch.public.number)),
            &ch.to_text(),
        )?;
        answers.push_str(&answer(ch).map_err(bad)?.row());
        answers.push('\n');
    }
    write(&out.join("answers.csv"), &answers)?;
    write(&out.join("class.key"), &key_text(&key))?;
    println!(
        "class {}: {count} {} challenges (challenge-01.toml …), answers.csv and class.key in {}",
        challenges[0].public.class,
        level.name(),
        out.display()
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
    let ch = Challenge::read(file).map_err(bad)?;
    let (used, draw) = experiment::next(&ch, file).map_err(bad)?;
    let m = experiment::run(&ch, k, rate, duration, draw).map_err(bad)?;
    write(csv, &m.to_csv(&ch, k))?;
    experiment::record_use(&ch, file, k, used + 1).map_err(bad)?;
    let left = match ch.public.budget {
        0 => String::new(),
        b => format!(", {} of {b} left", b - used - 1),
    };
    println!(
        "{}: {} experiment, {} samples at {} Hz{left}\nwrote {}",
        ch.public.id,
        k.name(),
        m.t_s.len(),
        beamlab::ident::format_rate(m.rate_hz),
        csv.display()
    );
    Ok(())
}

/// `challenge grade`.
fn grade_cmd(
    submissions: &[std::path::PathBuf],
    answers: &Path,
    key: &Path,
    csv: Option<&Path>,
    png: Option<&Path>,
) -> Result<(), Failure> {
    let (class, key) = read_key(key).map_err(bad)?;
    let answers = read_answers(answers).map_err(bad)?;
    if answers.first().is_some_and(|a| !a.id.starts_with(&class)) {
        return Err(bad(format!(
            "the answers are another class's ({}), not the key's ({class})",
            answers[0].id
        )));
    }
    let subs = submissions
        .iter()
        .map(|p| Submission::read(p).map(|s| (p.display().to_string(), s)))
        .collect::<Result<Vec<_>, _>>()
        .map_err(bad)?;
    let (rows, refused) = grade(&subs, &answers, &class, &key);
    let table = table(&rows);
    print!("{table}");
    for r in &refused {
        eprintln!("refused: {r}");
    }
    if let Some(p) = csv {
        write(p, &table_csv(&rows))?;
    }
    if let Some(p) = png {
        histogram(&rows, &class)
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

/// The table as text.
fn table(rows: &[Row]) -> String {
    let mut s = String::from(
        "| student | challenge | shaper | residual (% of unshaped) | best of the kind (%) | delay (s) | f1 given (Hz) | f1 true (Hz) | f1 error (%) | ζ1 given | ζ1 true | experiments |\n|---|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for r in rows {
        s.push_str(&format!(
            "| {} | {} | {} | {:.2} | {} | {:.4} | {:.4} | {:.4} | {:+.2} | {:.4} | {:.4} | {} |\n",
            r.student,
            r.number,
            r.shaper,
            r.score.residual_pct,
            r.best_pct.map_or("—".into(), |b| format!("{b:.2}")),
            r.score.delay_s,
            r.f1_hz.0,
            r.f1_hz.1,
            100.0 * (r.f1_hz.0 / r.f1_hz.1 - 1.0),
            r.zeta1.0,
            r.zeta1.1,
            r.experiments
        ));
    }
    s
}

/// The table as CSV.
fn table_csv(rows: &[Row]) -> String {
    let mut s = String::from(
        "student,challenge,shaper,residual_pct,best_pct,delay_s,f1_given_hz,f1_true_hz,zeta1_given,zeta1_true,experiments\n",
    );
    for r in rows {
        s.push_str(&format!(
            "{},{},{},{:.4},{},{:.5},{},{:.6},{},{:.6},{}\n",
            r.student,
            r.challenge,
            r.shaper,
            r.score.residual_pct,
            r.best_pct.map_or(String::new(), |b| format!("{b:.4}")),
            r.score.delay_s,
            r.f1_hz.0,
            r.f1_hz.1,
            r.zeta1.0,
            r.zeta1.1,
            r.experiments
        ));
    }
    s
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
