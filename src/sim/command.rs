//! The command a scene drives the hub with: its unshaped trajectory, the
//! impulses of its shaper per axis (designed from the model's own modes when
//! the frequency or damping is `auto`), and the two convolved.

use super::error::RunError;
use crate::model::frequencies::natural_modes;
use crate::motion::{Shaped, Trajectory};
use crate::scene::resolve::{AutoOr, Scene, ShaperAxes, ShaperChoice};
use crate::shaping::{Impulse, ShaperKind, convolve, round_to_period};

/// The unshaped command of a scene.
pub fn scene_trajectory(scene: &Scene) -> Result<Box<dyn Trajectory>, RunError> {
    Ok(scene.motion.build()?)
}

/// A single unit impulse: no shaping.
pub fn unit_impulse() -> Vec<Impulse> {
    vec![Impulse {
        t_s: 0.0,
        amplitude: 1.0,
    }]
}

/// The impulses the scene's shaper applies to each axis (a single unit
/// impulse when unshaped).
pub fn shaper_impulses(scene: &Scene) -> Result<[Vec<Impulse>; 2], RunError> {
    impulses_for(scene, &scene.shaper)
}

/// One mode a shaper is designed for: the frequency and damping in use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DesignPoint {
    /// Design frequency (Hz).
    pub freq_hz: f64,
    /// Design damping ratio.
    pub damping_ratio: f64,
}

/// What a shaper choice is designed for on a scene's model, per axis (X, Y)
/// and per shaped mode: the one place `auto` is resolved.
///
/// - `freq = auto`: mode k of the axis for the scene's drive; a given frequency
///   is mode 1's, and higher shaped modes keep the model's ratio to mode 1.
/// - `damping = auto`: the model's ratio of that mode (0 for the undamped-only
///   negative shapers), clamped into the shaper's valid range.
/// - `modes = k`: modes 1..k.
/// - `common`: the X axis' design on both axes.
///
/// Empty lists when unshaped or for a custom impulse list.
pub fn design_points(
    scene: &Scene,
    choice: &ShaperChoice,
) -> Result<[Vec<DesignPoint>; 2], RunError> {
    let Some(kind) = &choice.kind else {
        return Ok([Vec::new(), Vec::new()]);
    };
    if matches!(kind, ShaperKind::Custom(_)) {
        return Ok([Vec::new(), Vec::new()]);
    }
    // designed for the nominal beam, whatever the true one (beam.freq_error)
    let modes = natural_modes(&scene.design_params())?;
    let design_axis = |axis: usize| -> Vec<DesignPoint> {
        let am = &modes[axis.min(modes.len() - 1)];
        (0..choice.modes.min(am.modes.len()))
            .map(|k| {
                let m = am.modes[k];
                let freq_hz = match choice.freq {
                    AutoOr::Auto => m.freq_hz,
                    AutoOr::Value(v) => v * m.freq_hz / am.modes[0].freq_hz,
                };
                let damping_ratio = if kind.undamped_only() {
                    0.0
                } else {
                    match choice.damping {
                        // the EI fits are valid to ζ = 0.2 at the least
                        AutoOr::Auto => m.damping_ratio.min(0.19),
                        AutoOr::Value(v) => v,
                    }
                };
                DesignPoint {
                    freq_hz,
                    damping_ratio,
                }
            })
            .collect()
    };
    let x = design_axis(0);
    let y = match choice.axes {
        ShaperAxes::Common => x.clone(),
        ShaperAxes::PerAxis => design_axis(1),
    };
    Ok([x, y])
}

/// The impulses a shaper choice gives on a scene's model, per axis: the
/// designs at its [`design_points`] convolved, rounded to the controller
/// period when asked.
pub fn impulses_for(scene: &Scene, choice: &ShaperChoice) -> Result<[Vec<Impulse>; 2], RunError> {
    let Some(kind) = &choice.kind else {
        return Ok([unit_impulse(), unit_impulse()]);
    };
    if let ShaperKind::Custom(list) = kind {
        let l = round(list.clone(), choice.rounding_s)?;
        return Ok([l.clone(), l]);
    }
    let points = design_points(scene, choice)?;
    let design = |axis: &[DesignPoint]| -> Result<Vec<Impulse>, RunError> {
        let mut out = unit_impulse();
        for p in axis {
            out = convolve(&out, &kind.design(p.freq_hz, p.damping_ratio)?);
        }
        round(out, choice.rounding_s)
    };
    let x = design(&points[0])?;
    let y = match choice.axes {
        ShaperAxes::Common => x.clone(),
        ShaperAxes::PerAxis => design(&points[1])?,
    };
    Ok([x, y])
}

fn round(list: Vec<Impulse>, period_s: Option<f64>) -> Result<Vec<Impulse>, RunError> {
    Ok(match period_s {
        Some(p) => round_to_period(&list, p)?,
        None => list,
    })
}

/// A command convolved with per-axis impulses.
pub fn shape(
    inner: Box<dyn Trajectory>,
    impulses: &[Vec<Impulse>; 2],
) -> Shaped<Box<dyn Trajectory>> {
    Shaped {
        inner,
        impulses: [
            impulses[0].iter().map(|i| (i.amplitude, i.t_s)).collect(),
            impulses[1].iter().map(|i| (i.amplitude, i.t_s)).collect(),
        ],
    }
}

/// The scene's command convolved with its shaper, per axis.
pub fn shaped_command(scene: &Scene) -> Result<Shaped<Box<dyn Trajectory>>, RunError> {
    Ok(shape(scene_trajectory(scene)?, &shaper_impulses(scene)?))
}

/// What is legal in a scene but probably not what its author meant, in
/// words for a warning line: a shaper whose delay outlasts the run (the
/// motion never finishes), and a mode that matters (an axis's fundamental,
/// or one the shaper is designed for) above the Nyquist frequency of the
/// simulation step: integrated exactly, but no sample can show it, and its
/// input is seen only at the step's ends. Higher modes above it are normal
/// (a stiff direction's second mode) and go unmentioned.
pub fn scene_warnings(scene: &Scene) -> Vec<String> {
    let mut out = Vec::new();
    if let Ok(imp) = shaper_impulses(scene) {
        let delay_s = imp
            .iter()
            .map(|axis| crate::shaping::duration_s(axis))
            .fold(0.0, f64::max);
        if delay_s > scene.duration_s {
            out.push(format!(
                "the shaper lasts {delay_s:.4} s, longer than the run's sim.duration = {} s: the motion never finishes",
                scene.duration_s
            ));
        }
    }
    if let Ok(axes) = natural_modes(&scene.params) {
        let nyquist_hz = 0.5 / scene.dt_s;
        let shaped = if scene.shaper.kind.is_some() {
            scene.shaper.modes
        } else {
            0
        };
        for a in &axes {
            let unresolved = a
                .modes
                .iter()
                .take(shaped.max(1))
                .find(|m| m.freq_hz > nyquist_hz);
            if let Some(m) = unresolved {
                out.push(format!(
                    "mode {}{} at {:.1} Hz is above the step's Nyquist frequency {nyquist_hz:.1} Hz (sim.dt = {} s): no sample can show it; lower sim.dt",
                    m.mode, a.axis, m.freq_hz, scene.dt_s
                ));
            }
        }
    }
    out
}
