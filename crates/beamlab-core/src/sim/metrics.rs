//! The metrics of a shaped move (docs/shaping.md §5): residual vibration after the
//! command ends (m, and % of the unshaped move's), settling time into a band
//! of 5 % of the unshaped move's peak, the delay the shaper adds, the peak
//! transient deflection, and the contour error of the shaped path against
//! the command. `compare` runs one scene under several shapers.

use super::command::{impulses_for, unit_impulse};
use super::error::RunError;
use super::run::{RunResult, Sample, run_with};
use crate::model::frequencies::natural_modes_on;
use crate::scene::resolve::{Scene, ShaperChoice};
use crate::shaping::duration_s;

/// Settling band as a fraction of the unshaped move's peak deflection.
pub const SETTLING_BAND: f64 = 0.05;

/// What one run of a move achieved.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Metrics {
    /// Shaper name ("none" unshaped).
    pub shaper: String,
    /// Max |tip deflection| over the residual window after the shaped command (m).
    pub residual_m: f64,
    /// `residual_m` as % of the unshaped move's.
    pub residual_pct: f64,
    /// From the command's start until the deflection stays in the band (s).
    pub settling_s: Option<f64>,
    /// The shaper's duration: the delay it adds (s).
    pub delay_s: f64,
    /// Max |tip deflection| over the run (m).
    pub peak_m: f64,
    /// Max distance from the shaped path to the commanded one (m).
    pub contour_error_m: f64,
    /// Unshaped command duration plus delay (s).
    pub move_time_s: f64,
    /// Max |hub force| over the run's samples (N; 0 on a position drive).
    pub peak_force_n: f64,
    /// The control effort ∫ |f|² dt over the run (N²·s).
    pub effort_n2_s: f64,
    /// Time the actuator spent at its limit (s; `hub.max_force`).
    pub saturated_s: f64,
}

fn magnitude(s: &Sample) -> f64 {
    s.tip_deflection_m[0].hypot(s.tip_deflection_m[1])
}

/// The residual window after the shaped command ends: 1 s or five periods of
/// the slowest mode 1, whichever is longer.
pub fn residual_window_s(scene: &Scene) -> Result<f64, RunError> {
    let f1 = natural_modes_on(&scene.params, &scene.galerkin())?
        .iter()
        .filter_map(|a| a.modes.first().map(|m| m.freq_hz))
        .fold(f64::INFINITY, f64::min);
    Ok(residual_window_for_f1(f1))
}

/// The residual window for a slowest mode 1 at `f1_hz`: 1 s or five of its
/// periods, whichever is longer (1 s with no mode).
pub fn residual_window_for_f1(f1_hz: f64) -> f64 {
    if f1_hz.is_finite() && f1_hz > 0.0 {
        (5.0 / f1_hz).max(1.0)
    } else {
        1.0
    }
}

/// Max |deflection| in [from, from + window] after the shaped command
/// ends: the §5 residual (m).
pub fn residual_m(run: &RunResult, window_s: f64) -> f64 {
    let from = run.command_end_s;
    run.samples
        .iter()
        .filter(|s| s.t_s >= from && s.t_s <= from + window_s)
        .map(magnitude)
        .fold(0.0, f64::max)
}

fn peak(run: &RunResult) -> f64 {
    run.samples.iter().map(magnitude).fold(0.0, f64::max)
}

/// Time from the command start until |deflection| stays ≤ `band_m` (None if it never does).
fn settling(run: &RunResult, band_m: f64) -> Option<f64> {
    let last_out = run.samples.iter().rposition(|s| magnitude(s) > band_m);
    let t = match last_out {
        None => run.command_start_s,
        Some(i) => run.samples.get(i + 1)?.t_s,
    };
    Some((t - run.command_start_s).max(0.0))
}

/// Distance from point p to segment ab.
fn point_segment(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let d = [b[0] - a[0], b[1] - a[1]];
    let len2 = d[0] * d[0] + d[1] * d[1];
    let u = if len2 > 0.0 {
        (((p[0] - a[0]) * d[0] + (p[1] - a[1]) * d[1]) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (p[0] - a[0] - u * d[0]).hypot(p[1] - a[1] - u * d[1])
}

/// Contour error: the largest distance from a shaped-path sample to the
/// commanded path (the polyline of the command samples). The shaped point at t
/// is a weighted mean of command points in [t − t_N, t], so only that stretch
/// of the command is searched.
pub fn contour_error_m(samples: &[Sample], delay_s: f64) -> f64 {
    if samples.len() < 2 {
        return 0.0;
    }
    let dt = (samples[1].t_s - samples[0].t_s).max(1e-12);
    let back = (delay_s / dt).ceil() as usize + 2;
    let mut worst: f64 = 0.0;
    // the last sample at which the command moved: where the whole stretch
    // searched is one resting point (before and after a move, the long tail
    // of a run), the distance is to that point, in O(1) instead of O(back)
    let mut moved_at = 0;
    for (i, s) in samples.iter().enumerate() {
        if i > 0 && samples[i].cmd_m != samples[i - 1].cmd_m {
            moved_at = i;
        }
        let lo = i.saturating_sub(back);
        let hi = (i + 2).min(samples.len() - 1);
        let at_rest = samples[lo].cmd_m;
        if moved_at <= lo
            && samples[hi].cmd_m == at_rest
            && samples[i + 1..=hi].iter().all(|q| q.cmd_m == at_rest)
        {
            worst = worst.max((s.ref_m[0] - at_rest[0]).hypot(s.ref_m[1] - at_rest[1]));
            continue;
        }
        let mut best = f64::INFINITY;
        for j in lo..hi {
            best = best.min(point_segment(
                s.ref_m,
                samples[j].cmd_m,
                samples[j + 1].cmd_m,
            ));
        }
        if hi == lo {
            best = (s.ref_m[0] - samples[lo].cmd_m[0]).hypot(s.ref_m[1] - samples[lo].cmd_m[1]);
        }
        worst = worst.max(best);
    }
    worst
}

/// The metrics of `run`, against the unshaped run's residual and peak.
pub fn metrics(name: &str, run: &RunResult, unshaped: &RunResult, window_s: f64) -> Metrics {
    let residual_m = self::residual_m(run, window_s);
    let ref_residual = self::residual_m(unshaped, window_s);
    let delay_s = run
        .impulses
        .iter()
        .map(|v| duration_s(v))
        .fold(0.0, f64::max);
    Metrics {
        shaper: name.to_string(),
        residual_m,
        residual_pct: if ref_residual > 0.0 {
            100.0 * residual_m / ref_residual
        } else {
            0.0
        },
        settling_s: settling(run, SETTLING_BAND * peak(unshaped)),
        delay_s,
        peak_m: peak(run),
        contour_error_m: contour_error_m(&run.samples, delay_s),
        move_time_s: run.command_unshaped_end_s - run.command_start_s + delay_s,
        peak_force_n: run
            .samples
            .iter()
            .fold(0.0, |m, s| m.max(s.hub_force_n[0].hypot(s.hub_force_n[1]))),
        effort_n2_s: effort_n2_s(&run.samples),
        saturated_s: saturated_s(run),
    }
}

/// ∫ |f|² dt over the samples, by the trapezoid rule.
fn effort_n2_s(samples: &[Sample]) -> f64 {
    samples
        .windows(2)
        .map(|w| {
            let sq = |s: &Sample| s.hub_force_n[0].powi(2) + s.hub_force_n[1].powi(2);
            0.5 * (sq(&w[0]) + sq(&w[1])) * (w[1].t_s - w[0].t_s)
        })
        .sum()
}

/// The time at the actuator's limit: the steps counted at it by the end.
fn saturated_s(run: &RunResult) -> f64 {
    run.samples
        .last()
        .map_or(0.0, |s| s.saturated_steps as f64 * run.step_s)
}

/// The scene's own run and its metrics (the unshaped reference run as well
/// when the scene is shaped).
pub fn evaluate(scene: &Scene) -> Result<(RunResult, Metrics), RunError> {
    let window = residual_window_s(scene)?;
    let unshaped = run_with(scene, &[unit_impulse(), unit_impulse()])?;
    let name = scene.shaper.name();
    if scene.shaper.kind.is_none() {
        let m = metrics(&name, &unshaped, &unshaped, window);
        return Ok((unshaped, m));
    }
    let run = run_with(scene, &impulses_for(scene, &scene.shaper)?)?;
    let m = metrics(&name, &run, &unshaped, window);
    Ok((run, m))
}

/// The scene's move under each shaper choice (its frequency, damping, modes
/// and axes settings kept, the kind replaced), one row each, in order.
pub fn compare(scene: &Scene, choices: &[ShaperChoice]) -> Result<Vec<Metrics>, RunError> {
    let window = residual_window_s(scene)?;
    let unshaped = run_with(scene, &[unit_impulse(), unit_impulse()])?;
    choices
        .iter()
        .map(|c| {
            let name = c.name();
            let run = if c.kind.is_none() {
                unshaped.clone()
            } else {
                run_with(scene, &impulses_for(scene, c)?)?
            };
            Ok(metrics(&name, &run, &unshaped, window))
        })
        .collect()
}

/// Variants of a scene (another shaper, another controller), each run
/// under its own shaper, one row each, in order, named by their labels. The
/// residual's share, the settling band and the window are the base
/// scene's unshaped run's, so every row is measured against one reference.
pub fn compare_scenes(
    base: &Scene,
    variants: &[(String, Scene)],
) -> Result<Vec<Metrics>, RunError> {
    let window = residual_window_s(base)?;
    let unshaped = run_with(base, &[unit_impulse(), unit_impulse()])?;
    variants
        .iter()
        .map(|(name, v)| {
            let impulses = if v.shaper.kind.is_none() {
                [unit_impulse(), unit_impulse()]
            } else {
                impulses_for(v, &v.shaper)?
            };
            Ok(metrics(name, &run_with(v, &impulses)?, &unshaped, window))
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The search over every command segment within the delay, no shortcut.
    fn brute_force(samples: &[Sample], delay_s: f64) -> f64 {
        let dt = samples[1].t_s - samples[0].t_s;
        let back = (delay_s / dt).ceil() as usize + 2;
        (0..samples.len())
            .map(|i| {
                let lo = i.saturating_sub(back);
                let hi = (i + 2).min(samples.len() - 1);
                (lo..hi)
                    .map(|j| {
                        point_segment(samples[i].ref_m, samples[j].cmd_m, samples[j + 1].cmd_m)
                    })
                    .fold(f64::INFINITY, f64::min)
            })
            .fold(0.0, f64::max)
    }

    #[test]
    fn the_resting_shortcut_gives_the_full_search_s_contour_error() {
        // rest, a corner move, rest, another move, a long rest; the shaped
        // path a delayed, smoothed copy that ends a hair off the command
        let cmd = |t: f64| -> [f64; 2] {
            let s = |a: f64, b: f64| ((t - a) / (b - a)).clamp(0.0, 1.0);
            [0.05 * s(0.1, 0.3) - 0.02 * s(0.6, 0.7), 0.03 * s(0.2, 0.4)]
        };
        let dt = 1e-3;
        let delay_s = 0.05;
        let samples: Vec<Sample> = (0..3000)
            .map(|k| {
                let t = k as f64 * dt;
                let (a, b) = (cmd(t), cmd(t - 0.5 * delay_s));
                let c = cmd(t - delay_s);
                Sample {
                    t_s: t,
                    cmd_m: a,
                    ref_m: [
                        (a[0] + b[0] + c[0]) / 3.0 + 1e-7,
                        (a[1] + b[1] + c[1]) / 3.0,
                    ],
                    ..Default::default()
                }
            })
            .collect();
        let fast = contour_error_m(&samples, delay_s);
        assert!(fast > 1e-4, "a corner is cut: {fast}");
        assert_eq!(fast, brute_force(&samples, delay_s));
    }
}
