//! The class's table: each submission checked against the class's key and
//! the teacher's answers (one row a challenge: the hidden beam, its modes,
//! the best score each shaper kind can reach), refused where it was
//! edited, is another class's or names a challenge the answers do not
//! have; the rest a row each.

use std::path::Path;

use super::ChallengeError;
use super::file::Challenge;
use super::score::{KINDS, Score, score, true_modes};
use super::seal::ClassKey;
use super::submission::Submission;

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
        .map(|k| score(ch, k, f1, z1).map(|s| s.residual_pct))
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
    /// The student.
    pub student: String,
    /// The challenge and its number.
    pub challenge: String,
    /// Its number.
    pub number: u32,
    /// The shaper handed in.
    pub shaper: String,
    /// Its score.
    pub score: Score,
    /// The best the same kind reaches on this beam (%), if the answers list it.
    pub best_pct: Option<f64>,
    /// The f1 the student designed at (Hz), and the true one.
    pub f1_hz: (f64, f64),
    /// The ζ1 the student designed at, and the true one.
    pub zeta1: (f64, f64),
    /// Experiments used.
    pub experiments: u32,
}

/// The table of `subs` (each with the path it came from): the rows, and
/// each refused one with why.
pub fn grade(
    subs: &[(String, Submission)],
    answers: &[Answer],
    class: &str,
    key: &ClassKey,
) -> (Vec<Row>, Vec<String>) {
    let (mut rows, mut refused) = (Vec::new(), Vec::new());
    for (path, s) in subs {
        if s.class != class {
            refused.push(format!(
                "{path}: a submission for class {}, not this class ({class})",
                s.class
            ));
            continue;
        }
        if !s.checks(key) {
            refused.push(format!("{path}: its signature does not check: the file was edited, or signed with another class's key"));
            continue;
        }
        let Some(a) = answers.iter().find(|a| a.id == s.challenge) else {
            refused.push(format!(
                "{path}: a submission for challenge {}, which the answers do not list",
                s.challenge
            ));
            continue;
        };
        rows.push(Row {
            student: s.student.clone(),
            challenge: s.challenge.clone(),
            number: a.number,
            shaper: s.shaper.clone(),
            score: s.score,
            best_pct: KINDS
                .iter()
                .position(|k| *k == s.shaper)
                .map(|i| a.best_pct[i]),
            f1_hz: (s.freq_hz, a.f1_hz),
            zeta1: (s.damping_ratio, a.zeta1),
            experiments: s.experiments,
        });
    }
    rows.sort_by(|a, b| a.student.cmp(&b.student).then(a.number.cmp(&b.number)));
    (rows, refused)
}
