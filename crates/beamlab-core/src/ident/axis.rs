//! One signal out of an accelerometer's one to three axes: gravity and the
//! sensor's offset removed (each axis's mean), then the axis with the most
//! oscillating energy, or the principal direction of the oscillation (a
//! phone taped to the beam at an angle shakes along no axis of its own).

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use super::IdentError;

/// Which signal to take from a 3-axis record (`--axis`).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum AxisChoice {
    /// The best single axis, or the principal direction where it holds
    /// clearly more of the oscillation ([`AUTO_AXIS_SHARE`]).
    #[default]
    Auto,
    /// That axis.
    Axis(char),
    /// The principal direction of the oscillation.
    Principal,
}

impl AxisChoice {
    /// The names `--axis` takes.
    pub const NAMES: &'static str = "x, y, z, auto or principal";

    /// Parses a command-line name.
    pub fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "auto" => Self::Auto,
            "principal" => Self::Principal,
            "x" | "y" | "z" => Self::Axis(s.chars().next()?),
            _ => return None,
        })
    }
}

/// `Auto` keeps the best single axis while it holds at least this share of
/// the principal direction's oscillating energy: an axis is easier to
/// explain, and a sensor mounted square to the beam loses nothing by it.
pub const AUTO_AXIS_SHARE: f64 = 0.9;

/// The signal chosen, and what was done, in words.
#[derive(Debug, Clone, PartialEq)]
pub struct Chosen {
    /// The signal.
    pub signal: Vec<f64>,
    /// Which channel or direction it is, in words.
    pub channel: String,
    /// What removing the means took away (gravity and offset), in words.
    pub removed: Option<String>,
    /// The unit direction projected on (a component an output), where the
    /// signal is a principal direction.
    pub direction: Option<Vec<f64>>,
}

/// Each series minus its mean; the means.
fn centred(outputs: &[(String, Vec<f64>)]) -> (Vec<Vec<f64>>, Vec<f64>) {
    let means: Vec<f64> = outputs
        .iter()
        .map(|(_, y)| y.iter().sum::<f64>() / y.len().max(1) as f64)
        .collect();
    let c = outputs
        .iter()
        .zip(&means)
        .map(|((_, y), m)| y.iter().map(|v| v - m).collect())
        .collect();
    (c, means)
}

/// The covariance of centred series (upper 3×3; unused rows zero).
fn covariance(c: &[Vec<f64>]) -> Matrix3<f64> {
    let mut m = Matrix3::zeros();
    let n = c.first().map_or(1, Vec::len).max(1) as f64;
    for i in 0..c.len() {
        for j in i..c.len() {
            let v = c[i].iter().zip(&c[j]).map(|(a, b)| a * b).sum::<f64>() / n;
            m[(i, j)] = v;
            m[(j, i)] = v;
        }
    }
    m
}

/// The centred series `c` projected on the direction `v` (its sign chosen
/// to make the largest component positive), named with the axes' letters.
fn along(
    c: &[Vec<f64>],
    mut v: Vector3<f64>,
    letters: &[String],
    why: &str,
    removed: Option<String>,
) -> Chosen {
    if v[v.iamax()] < 0.0 {
        v = -v;
    }
    let n = c[0].len();
    let signal = (0..n)
        .map(|s| (0..c.len()).map(|i| v[i] * c[i][s]).sum())
        .collect();
    let direction = (0..c.len())
        // a component under the printed digits is 0, not "-0.000"
        .map(|i| {
            format!(
                "{:+.3} {}",
                if v[i].abs() < 5e-4 { 0.0 } else { v[i] },
                letters[i]
            )
        })
        .collect::<Vec<_>>()
        .join(" ");
    Chosen {
        signal,
        channel: format!("along the principal direction of the oscillation, {direction} ({why})"),
        removed,
        direction: Some((0..c.len()).map(|i| v[i]).collect()),
    }
}

/// Chooses the signal of `outputs` (SI, with their names; `axes` their
/// letters). `acceleration`: the means are gravity and offset, and are
/// removed and said; otherwise the first output is taken as it is (a
/// deflection's offset is the methods' to fit).
pub fn choose(
    outputs: &[(String, Vec<f64>)],
    axes: &[Option<char>],
    choice: AxisChoice,
    acceleration: bool,
) -> Result<Chosen, IdentError> {
    if !acceleration || outputs.len() == 1 && choice == AxisChoice::Auto {
        let (c, means) = centred(&outputs[..1]);
        let removed = acceleration
            .then(|| format!("gravity and offset removed: the mean, {:.4} m/s²", means[0]));
        return Ok(Chosen {
            signal: if acceleration {
                c.into_iter().next().unwrap_or_default()
            } else {
                outputs[0].1.clone()
            },
            channel: format!("column \"{}\"", outputs[0].0),
            removed,
            direction: None,
        });
    }
    let (c, means) = centred(outputs);
    let letters: Vec<String> = outputs
        .iter()
        .zip(axes)
        .map(|((name, _), a)| a.map_or(name.clone(), String::from))
        .collect();
    let g = means.iter().map(|m| m * m).sum::<f64>().sqrt();
    let removed = Some(format!(
        "gravity and offset removed: the means, {} m/s² (|mean| {g:.4} m/s²)",
        letters
            .iter()
            .zip(&means)
            .map(|(l, m)| format!("{l} {m:.4}"))
            .collect::<Vec<_>>()
            .join(", ")
    ));
    let cov = covariance(&c);
    let energy: Vec<f64> = (0..c.len()).map(|i| cov[(i, i)]).collect();
    let best = (0..c.len())
        .max_by(|&a, &b| energy[a].total_cmp(&energy[b]))
        .unwrap_or(0);
    let eig = SymmetricEigen::new(cov);
    let k = eig.eigenvalues.imax();
    let lambda = eig.eigenvalues[k].max(1e-300);
    let axis_pick = |i: usize, why: &str| Chosen {
        signal: c[i].clone(),
        channel: format!(
            "column \"{}\" ({why}: {:.0} % of the oscillation's energy)",
            outputs[i].0,
            100.0 * energy[i] / lambda
        ),
        removed: removed.clone(),
        direction: None,
    };
    match choice {
        AxisChoice::Axis(a) => {
            let i = axes.iter().position(|x| *x == Some(a)).ok_or_else(|| {
                IdentError::Setting(crate::setting::BadSetting::new(
                    "axis",
                    a,
                    &format!(
                        "the record has no {a} axis; its outputs are {}",
                        letters.join(", ")
                    ),
                ))
            })?;
            Ok(axis_pick(i, "as chosen"))
        }
        AxisChoice::Auto if energy[best] >= AUTO_AXIS_SHARE * lambda => {
            Ok(axis_pick(best, "the axis with the most oscillating energy"))
        }
        AxisChoice::Auto | AxisChoice::Principal => {
            let v: Vector3<f64> = eig.eigenvectors.column(k).into();
            let why = if choice == AxisChoice::Principal {
                "the principal direction, as chosen".to_string()
            } else {
                format!(
                    "the best single axis, {}, holds {:.0} % of it",
                    letters[best],
                    100.0 * energy[best] / lambda
                )
            };
            Ok(along(&c, v, &letters, &why, removed))
        }
    }
}
