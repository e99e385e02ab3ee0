//! The class's table: each submission checked against the teacher's class
//! file and answers (one row a challenge: the hidden beam, its modes, the
//! best score each shaper kind can reach) and scored here on the hidden
//! beam, whatever it says of itself; refused, with why, where it cannot be
//! read, names no numbers, is another class's, another mode's or another
//! student's, was made from an edited exam file or names a challenge the
//! class does not have; the rest a row each.

use std::path::Path;

use super::file::Challenge;
use super::score::{KINDS, Score, best_of_kind, score_scene, true_modes};
use super::seal::practice_signing_key;
use super::submission::Submission;
use super::teacher::{Kept, Teacher};
use super::{ChallengeError, Mode};

/// One challenge's answers.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Answer {
    /// Its number.
    pub number: u32,
    /// Its id.
    pub id: String,
    /// Its level.
    pub level: String,
    /// Free length (m).
    pub length_m: f64,
    /// Strip width (m).
    pub width_m: f64,
    /// Strip thickness (m).
    pub thickness_m: f64,
    /// The metal.
    pub material: String,
    /// Young's modulus (Pa).
    pub youngs_pa: f64,
    /// Density (kg/m³).
    pub density_kg_m3: f64,
    /// The tip mass it carries (kg).
    pub tip_mass_kg: f64,
    /// The tip mass it is said to carry (kg).
    pub nominal_tip_mass_kg: f64,
    /// Modal damping ratio.
    pub damping_ratio: f64,
    /// The standard move's duration (s).
    pub move_duration_s: f64,
    /// The sensor's fastest rate (Hz).
    pub sensor_rate_hz: f64,
    /// Its noise (m/s²).
    pub sensor_noise_m_s2: f64,
    /// Its offset (m/s²).
    pub sensor_offset_m_s2: f64,
    /// Its range (g).
    pub sensor_range_g: f64,
    /// Mode 1 (Hz).
    pub f1_hz: f64,
    /// Mode 1's damping ratio.
    pub zeta1: f64,
    /// Mode 2 (Hz).
    pub f2_hz: f64,
    /// Mode 2's damping ratio.
    pub zeta2: f64,
    /// The best residual each kind reaches (designed at the true mode 1),
    /// % of unshaped, in [`KINDS`]' order.
    pub best_pct: Vec<f64>,
}

/// A challenge's answers.
pub fn answer(ch: &Challenge) -> Result<Answer, ChallengeError> {
    let [(f1, z1), (f2, z2)] = true_modes(ch)?;
    let b = &ch.hidden.beam;
    let best: Vec<f64> = KINDS
        .iter()
        .map(|k| best_of_kind(ch, k))
        .collect::<Result<_, _>>()?;
    Ok(Answer {
        number: ch.public.number,
        id: ch.public.id.clone(),
        level: ch.public.level.name().into(),
        length_m: b.length_m,
        width_m: b.width_m,
        thickness_m: b.thickness_m,
        material: b.material.clone(),
        youngs_pa: b.youngs_pa,
        density_kg_m3: b.density_kg_m3,
        tip_mass_kg: b.tip_mass_kg,
        nominal_tip_mass_kg: b.nominal_tip_mass_kg,
        damping_ratio: b.damping_ratio,
        move_duration_s: ch.public.level.move_duration_s(),
        sensor_rate_hz: b.sensor.max_rate_hz,
        sensor_noise_m_s2: b.sensor.noise_m_s2,
        sensor_offset_m_s2: b.sensor.offset_m_s2,
        sensor_range_g: b.sensor.range_g,
        f1_hz: f1,
        zeta1: z1,
        f2_hz: f2,
        zeta2: z2,
        best_pct: best,
    })
}

/// The answers file's header.
pub fn answers_header() -> String {
    let mut h = "number,id,level,length_m,width_m,thickness_m,material,youngs_pa,density_kg_m3,tip_mass_kg,nominal_tip_mass_kg,damping_ratio,move_duration_s,sensor_rate_hz,sensor_noise_m_s2,sensor_offset_m_s2,sensor_range_g,f1_hz,zeta1,f2_hz,zeta2".to_string();
    for k in KINDS {
        h.push_str(&format!(",best_{k}_pct"));
    }
    h
}

impl Answer {
    /// Its row of the answers file.
    pub fn row(&self) -> String {
        let mut r = format!(
            "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.6},{:.6},{:.6},{:.6}",
            self.number,
            self.id,
            self.level,
            self.length_m,
            self.width_m,
            self.thickness_m,
            self.material,
            self.youngs_pa,
            self.density_kg_m3,
            self.tip_mass_kg,
            self.nominal_tip_mass_kg,
            self.damping_ratio,
            self.move_duration_s,
            self.sensor_rate_hz,
            self.sensor_noise_m_s2,
            self.sensor_offset_m_s2,
            self.sensor_range_g,
            self.f1_hz,
            self.zeta1,
            self.f2_hz,
            self.zeta2
        );
        for b in &self.best_pct {
            r.push_str(&format!(",{b:.4}"));
        }
        r
    }
}

/// Reads the answers file (the `#` lines are notes).
pub fn read_answers(path: &Path) -> Result<Vec<Answer>, ChallengeError> {
    let shown = path.display().to_string();
    let text = std::fs::read_to_string(path)
        .map_err(|e| ChallengeError::File(format!("{shown}: cannot read: {e}")))?;
    let mut lines = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !l.starts_with('#') && !l.trim().is_empty());
    let header = lines.next().map(|(_, h)| h.to_string()).unwrap_or_default();
    if header != answers_header() {
        return Err(ChallengeError::File(format!(
            "{shown}: not a class's answers.csv (its header is not `beamlab challenge new`'s)"
        )));
    }
    lines
        .map(|(i, l)| {
            let c: Vec<&str> = l.split(',').collect();
            let num = |k: usize| -> Result<f64, ChallengeError> {
                c.get(k).and_then(|v| v.parse().ok()).ok_or_else(|| {
                    ChallengeError::File(format!("{shown}:{}:{}: expected a number", i + 1, k + 1))
                })
            };
            Ok(Answer {
                number: num(0)? as u32,
                id: c.get(1).unwrap_or(&"").to_string(),
                level: c.get(2).unwrap_or(&"").to_string(),
                length_m: num(3)?,
                width_m: num(4)?,
                thickness_m: num(5)?,
                material: c.get(6).unwrap_or(&"").to_string(),
                youngs_pa: num(7)?,
                density_kg_m3: num(8)?,
                tip_mass_kg: num(9)?,
                nominal_tip_mass_kg: num(10)?,
                damping_ratio: num(11)?,
                move_duration_s: num(12)?,
                sensor_rate_hz: num(13)?,
                sensor_noise_m_s2: num(14)?,
                sensor_offset_m_s2: num(15)?,
                sensor_range_g: num(16)?,
                f1_hz: num(17)?,
                zeta1: num(18)?,
                f2_hz: num(19)?,
                zeta2: num(20)?,
                best_pct: (21..21 + KINDS.len()).map(num).collect::<Result<_, _>>()?,
            })
        })
        .collect()
}

/// One row of the class's table.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Row {
    /// Exam or practice, from the teacher's class.
    pub mode: Mode,
    /// The student.
    pub student: String,
    /// The challenge and its number.
    pub challenge: String,
    /// Its number.
    pub number: u32,
    /// The shaper handed in.
    pub shaper: String,
    /// Its score, computed here on the hidden beam.
    pub score: Score,
    /// The best the same kind reaches on this beam (%), if the answers list it.
    pub best_pct: Option<f64>,
    /// The f1 the student designed at (Hz), and the true one.
    pub f1_hz: (f64, f64),
    /// The ζ1 the student designed at, and the true one.
    pub zeta1: (f64, f64),
    /// An exam's records as the teacher issued them, a practice
    /// challenge's experiments as its signed submission counts them.
    pub experiments: u32,
}

/// One cell of the class's table.
enum Cell {
    /// Words.
    Text(String),
    /// A number, and the decimals the Markdown table shows (the CSV keeps
    /// every digit).
    Num(f64, usize),
    /// A signed number, likewise.
    Signed(f64, usize),
    /// Nothing to show.
    Empty,
}

impl Cell {
    /// As the Markdown table shows it.
    fn markdown(&self) -> String {
        match self {
            Self::Text(t) => t.clone(),
            Self::Num(v, d) => format!("{v:.*}", d),
            Self::Signed(v, d) => format!("{v:+.*}", d),
            Self::Empty => "—".into(),
        }
    }

    /// As the CSV holds it.
    fn csv(&self) -> String {
        match self {
            Self::Text(t) => t.replace(',', ";"),
            Self::Num(v, _) | Self::Signed(v, _) => format!("{v}"),
            Self::Empty => String::new(),
        }
    }
}

/// A column: its Markdown header, its CSV header, whether the Markdown
/// table aligns it right (numbers), and a row's cell (one list, so the two
/// tables cannot drift).
type Column = (&'static str, &'static str, bool, fn(&Row) -> Cell);

/// The columns of the class's table.
const COLUMNS: [Column; 13] = [
    ("student", "student", false, |r| {
        Cell::Text(r.student.clone())
    }),
    ("challenge", "challenge", false, |r| {
        Cell::Text(r.number.to_string())
    }),
    ("shaper", "shaper", false, |r| Cell::Text(r.shaper.clone())),
    ("residual (% of unshaped)", "residual_pct", true, |r| {
        Cell::Num(r.score.residual_pct, 2)
    }),
    ("best of the kind (%)", "best_pct", true, |r| {
        r.best_pct.map_or(Cell::Empty, |b| Cell::Num(b, 2))
    }),
    ("delay (s)", "delay_s", true, |r| {
        Cell::Num(r.score.delay_s, 4)
    }),
    ("f1 given (Hz)", "f1_given_hz", true, |r| {
        Cell::Num(r.f1_hz.0, 4)
    }),
    ("f1 true (Hz)", "f1_true_hz", true, |r| {
        Cell::Num(r.f1_hz.1, 4)
    }),
    ("f1 error (%)", "f1_error_pct", true, |r| {
        Cell::Signed(100.0 * (r.f1_hz.0 / r.f1_hz.1 - 1.0), 2)
    }),
    ("ζ1 given", "zeta1_given", true, |r| {
        Cell::Num(r.zeta1.0, 4)
    }),
    ("ζ1 true", "zeta1_true", true, |r| Cell::Num(r.zeta1.1, 4)),
    ("experiments", "experiments", false, |r| {
        Cell::Text(r.experiments.to_string())
    }),
    ("mode", "mode", false, |r| Cell::Text(r.mode.name().into())),
];

/// The table as Markdown.
pub fn table_markdown(rows: &[Row]) -> String {
    let align: String = COLUMNS
        .iter()
        .map(|c| if c.2 { "---:|" } else { "---|" })
        .collect();
    let mut s = format!("| {} |\n|{align}\n", COLUMNS.map(|c| c.0).join(" | "));
    for r in rows {
        let cells = COLUMNS.map(|c| c.3(r).markdown());
        s.push_str(&format!("| {} |\n", cells.join(" | ")));
    }
    s
}

/// The table as CSV, every digit kept.
pub fn table_csv(rows: &[Row]) -> String {
    let mut s = COLUMNS.map(|c| c.1).join(",") + "\n";
    for r in rows {
        s.push_str(&(COLUMNS.map(|c| c.3(r).csv()).join(",") + "\n"));
    }
    s
}

/// Why submission `s` is not graded against the teacher's `kept`
/// challenge, if it is not: another class's, another mode's, another
/// student's exam file, an edited exam file, a signature that does not
/// check.
fn refusal(s: &Submission, kept: &Kept, teacher: &Teacher) -> Result<(), String> {
    let mode = teacher.class.mode;
    if s.mode != mode {
        return Err(format!(
            "a {} submission; this class is run as {} (hand in from the file you were given)",
            s.mode.name(),
            mode.name()
        ));
    }
    match mode {
        Mode::Exam => {
            let token = s.exam.as_deref().unwrap_or_default();
            if kept.exam.as_deref() != Some(token) {
                return Err(
                    match teacher
                        .challenge
                        .iter()
                        .find(|c| c.exam.as_deref() == Some(token))
                    {
                        Some(other) => format!(
                            "made from exam file {} ({}), not challenge {}'s: another student's file",
                            other.number,
                            other.student.as_deref().unwrap_or("another student"),
                            kept.number
                        ),
                        None => format!(
                            "its exam identifier is not challenge {}'s: not made from the exam file this class was given",
                            kept.number
                        ),
                    },
                );
            }
            if s.exam_digest != kept.exam_digest {
                return Err(format!(
                    "made from an edited exam file (exam file {}'s text is not the one handed out)",
                    kept.number
                ));
            }
        }
        Mode::Practice => {
            let key = teacher.key().map_err(|e| e.to_string())?;
            if !s.checks(&practice_signing_key(&key, &kept.id)) {
                return Err("its signature does not check: the file was edited, or signed for another challenge".into());
            }
        }
    }
    if let Some(named) = &kept.student
        && named != &s.student
    {
        let file = match mode {
            Mode::Exam => "exam file",
            Mode::Practice => "challenge",
        };
        return Err(format!(
            "{file} {} was made for {named}; the submission names {}: another student's file",
            kept.number, s.student
        ));
    }
    Ok(())
}

/// The table of `subs` (each with the path it came from, or why it could
/// not be read), every score computed here on the hidden beam in the
/// teacher's class file: the rows, and each refused one with why.
pub fn grade(
    subs: &[(String, Result<Submission, ChallengeError>)],
    answers: &[Answer],
    teacher: &Teacher,
) -> (Vec<Row>, Vec<String>) {
    let (mut rows, mut refused) = (Vec::new(), Vec::new());
    let class = &teacher.class.class;
    // who handed in from each challenge's file first: one file, one student
    let mut first: Vec<(String, String, String)> = Vec::new();
    for (path, s) in subs {
        let s = match s {
            Ok(s) => s,
            Err(e) => {
                refused.push(e.to_string());
                continue;
            }
        };
        if &s.class != class {
            refused.push(format!(
                "{path}: a submission for class {}, not this class ({class})",
                s.class
            ));
            continue;
        }
        let (Some(kept), Some(a)) = (
            teacher.find(&s.challenge),
            answers.iter().find(|a| a.id == s.challenge),
        ) else {
            refused.push(format!(
                "{path}: a submission for challenge {}, which this class does not have",
                s.challenge
            ));
            continue;
        };
        if let Err(why) = refusal(s, kept, teacher) {
            refused.push(format!("{path}: {why}"));
            continue;
        }
        match first.iter().find(|(id, _, _)| id == &s.challenge) {
            Some((_, who, from)) if who != &s.student => {
                refused.push(format!(
                    "{path}: challenge {}'s file was handed in already by {who} ({from}): another student's file",
                    kept.number
                ));
                continue;
            }
            Some(_) => {}
            None => first.push((s.challenge.clone(), s.student.clone(), path.clone())),
        }
        let score = match score_scene(&kept.scene, &s.shaper, s.freq_hz, s.damping_ratio) {
            Ok(v) => v,
            Err(e) => {
                refused.push(format!("{path}: {e}"));
                continue;
            }
        };
        rows.push(Row {
            mode: teacher.class.mode,
            student: s.student.clone(),
            challenge: s.challenge.clone(),
            number: a.number,
            shaper: s.shaper.clone(),
            score,
            best_pct: KINDS
                .iter()
                .position(|k| *k == s.shaper)
                .map(|i| a.best_pct[i]),
            f1_hz: (s.freq_hz, a.f1_hz),
            zeta1: (s.damping_ratio, a.zeta1),
            experiments: match teacher.class.mode {
                Mode::Exam => kept.records.unwrap_or(0),
                Mode::Practice => s.experiments.unwrap_or(0),
            },
        });
    }
    rows.sort_by(|a, b| a.student.cmp(&b.student).then(a.number.cmp(&b.number)));
    (rows, refused)
}

/// A class graded: the teacher's class, mode and level, the rows, and each
/// refused submission with why.
#[derive(Debug, Clone, PartialEq)]
pub struct ClassGrades {
    /// The class's name.
    pub class: String,
    /// Exam or practice.
    pub mode: Mode,
    /// The level's name.
    pub level: &'static str,
    /// One row per graded submission.
    pub rows: Vec<Row>,
    /// Each refused submission, with why.
    pub refused: Vec<String>,
}

/// Grades the submission files at `paths` against the teacher's folder
/// `teacher_dir` (its `class.toml` and answers): every score computed here
/// on the hidden beams. `beamlab challenge grade` and the Python package's
/// `grade` both call it.
pub fn grade_class(
    paths: &[std::path::PathBuf],
    teacher_dir: &Path,
) -> Result<ClassGrades, ChallengeError> {
    let teacher = Teacher::read(teacher_dir)?;
    let answers_path = Teacher::answers_path(teacher_dir);
    let answers = read_answers(&answers_path)?;
    let class = teacher.class.class.clone();
    if answers
        .first()
        .is_some_and(|a| !a.id.starts_with(class.as_str()))
    {
        return Err(ChallengeError::File(format!(
            "{}: the answers are another class's ({}), not {class}'s",
            answers_path.display(),
            answers[0].id
        )));
    }
    let subs: Vec<_> = paths
        .iter()
        .map(|p| (p.display().to_string(), Submission::read(p)))
        .collect();
    let (rows, refused) = grade(&subs, &answers, &teacher);
    Ok(ClassGrades {
        class,
        mode: teacher.class.mode,
        level: teacher.class.level.name(),
        rows,
        refused,
    })
}
