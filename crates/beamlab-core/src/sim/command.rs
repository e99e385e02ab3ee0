//! The command a scene drives the hub with: its unshaped trajectory, the
//! impulses of its shaper per axis (designed from the model's own modes when
//! the frequency or damping is `auto`), and the two convolved.

use super::error::RunError;
use crate::model::feedback::{Pole, closed_loop_poles_on};
use crate::model::frequencies::{AxisModes, natural_modes, natural_modes_on};
use crate::motion::{Shaped, Trajectory};
use crate::scene::resolve::{AutoOr, Scene, ShaperAxes, ShaperChoice};
use crate::shaping::si::{Band, design_si_bands};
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
/// - `freq = auto`: mode k of the axis for the scene's drive (of the closed
///   loop, where a servo holds a force-driven hub); a given frequency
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
    if !designed(choice) {
        return Ok([Vec::new(), Vec::new()]);
    }
    Ok(design_points_on(&design_modes(scene)?, choice))
}

/// Whether a choice is designed from the beam's modes (not unshaped, not a
/// custom list).
pub(crate) fn designed(choice: &ShaperChoice) -> bool {
    !matches!(choice.kind, None | Some(ShaperKind::Custom(_)))
}

/// [`design_points`] from the design beam's modes (`design_modes`).
pub fn design_points_on(modes: &DesignModes, choice: &ShaperChoice) -> [Vec<DesignPoint>; 2] {
    let Some(kind) = choice.kind.as_ref().filter(|_| designed(choice)) else {
        return [Vec::new(), Vec::new()];
    };
    let design_axis = |axis: usize| -> Vec<DesignPoint> {
        let am = &modes[axis.min(modes.len() - 1)];
        (0..choice.modes.min(am.len()))
            .map(|k| {
                let (f, z) = am[k];
                let freq_hz = match choice.freq {
                    AutoOr::Auto => f,
                    AutoOr::Value(v) => v * f / am[0].0,
                };
                let damping_ratio = kind.design_zeta(match choice.damping {
                    // the EI fits are valid to ζ = 0.2 at the least
                    AutoOr::Auto => z.clamp(0.0, 0.19),
                    AutoOr::Value(v) => v,
                });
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
    [x, y]
}

/// The modes a shaper is designed for, per axis, as (frequency Hz, damping
/// ratio), lowest first.
pub type DesignModes = Vec<Vec<(f64, f64)>>;

/// The beam's modes a shaper is designed for, per axis: those of the nominal
/// beam (whatever the true one, `beam.freq_error`), the natural modes or,
/// where a servo closes the loop on a force-driven hub, the closed loop's
/// beam poles (the hub's left out), which are what the beam rings at.
pub fn design_modes(scene: &Scene) -> Result<DesignModes, RunError> {
    let params = scene.design_params();
    let g = scene.galerkin_for(&params);
    let natural = natural_modes_on(&params, &g)?;
    let poles = closed_loop_poles_on(&params, &g)?;
    Ok(design_modes_of(&natural, poles.as_deref()))
}

/// The design modes from a beam's natural modes and its closed-loop poles.
pub fn design_modes_of(natural: &[AxisModes], poles: Option<&[Pole]>) -> DesignModes {
    let Some(poles) = poles else {
        return natural
            .iter()
            .map(|a| {
                a.modes
                    .iter()
                    .map(|m| (m.freq_hz, m.damping_ratio))
                    .collect()
            })
            .collect();
    };
    natural
        .iter()
        .map(|a| {
            poles
                .iter()
                .filter(|p| p.axis == a.axis && p.label != "hub")
                .map(|p| (p.freq_hz, p.damping_ratio))
                .collect()
        })
        .collect()
}

/// The impulses a shaper choice gives on a scene's model, per axis: the
/// designs at its [`design_points`] convolved, rounded to the controller
/// period when asked.
pub fn impulses_for(scene: &Scene, choice: &ShaperChoice) -> Result<[Vec<Impulse>; 2], RunError> {
    if !designed(choice) {
        return impulses_on(scene, choice, &Vec::new());
    }
    impulses_on(scene, choice, &design_modes(scene)?)
}

/// [`impulses_for`] from the design beam's modes (`design_modes`).
pub fn impulses_on(
    scene: &Scene,
    choice: &ShaperChoice,
    modes: &DesignModes,
) -> Result<[Vec<Impulse>; 2], RunError> {
    let Some(kind) = &choice.kind else {
        return Ok([unit_impulse(), unit_impulse()]);
    };
    if let ShaperKind::Custom(list) = kind {
        let l = round(list.clone(), choice.rounding_s)?;
        return Ok([l.clone(), l]);
    }
    let points = design_points_on(modes, choice);
    let bands = si_bands(scene, choice, &points)?;
    let design = |axis: usize| -> Result<Vec<Impulse>, RunError> {
        if let (ShaperKind::Si { vtol, .. }, Some(b)) = (kind, &bands) {
            return round(design_si_bands(&b[axis], *vtol)?, choice.rounding_s);
        }
        let mut out = unit_impulse();
        for p in &points[axis] {
            out = convolve(&out, &kind.design(p.freq_hz, p.damping_ratio)?);
        }
        round(out, choice.rounding_s)
    };
    let x = design(0)?;
    let y = match choice.axes {
        ShaperAxes::Common => x.clone(),
        ShaperAxes::PerAxis => design(1)?,
    };
    Ok([x, y])
}

/// Tip masses a payload range is sampled at to find each mode's band: the
/// frequencies fall as the mass grows, so the ends bound them, and the
/// samples between guard a band that is not monotone.
const PAYLOAD_SAMPLES: usize = 9;

/// The frequency bands an SI shaper covers, per axis (one band per shaped
/// mode, designed as one shaper): each design point's `range` × f, or, with
/// a payload (`shaper.tip_mass_range`), the span of each mode's frequency
/// as the tip mass runs over that range. None for other kinds.
pub fn si_bands(
    scene: &Scene,
    choice: &ShaperChoice,
    points: &[Vec<DesignPoint>; 2],
) -> Result<Option<[Vec<Band>; 2]>, RunError> {
    let Some(ShaperKind::Si { range, .. }) = &choice.kind else {
        return Ok(None);
    };
    let Some([m_lo, m_hi]) = choice.tip_mass_range_kg else {
        let axis = |p: &[DesignPoint]| -> Vec<Band> {
            p.iter()
                .map(|d| Band {
                    lo_hz: range[0] * d.freq_hz,
                    hi_hz: range[1] * d.freq_hz,
                    zeta: d.damping_ratio,
                })
                .collect()
        };
        return Ok(Some([axis(&points[0]), axis(&points[1])]));
    };
    let mut spans: [Vec<(f64, f64)>; 2] = [
        vec![(f64::INFINITY, 0.0); points[0].len()],
        vec![(f64::INFINITY, 0.0); points[1].len()],
    ];
    for k in 0..PAYLOAD_SAMPLES {
        let mut p = scene.design_params();
        p.beam.tip_mass_kg = m_lo + (m_hi - m_lo) * k as f64 / (PAYLOAD_SAMPLES - 1) as f64;
        let modes = natural_modes(&p)?;
        for (axis, span) in spans.iter_mut().enumerate() {
            let am = &modes[axis.min(modes.len() - 1)];
            for (j, s) in span.iter_mut().enumerate() {
                let f = am.modes[j].freq_hz;
                *s = (s.0.min(f), s.1.max(f));
            }
        }
    }
    let axis = |axis: usize| -> Vec<Band> {
        spans[axis]
            .iter()
            .zip(&points[axis])
            .map(|(&(lo_hz, hi_hz), d)| Band {
                lo_hz,
                hi_hz,
                zeta: d.damping_ratio,
            })
            .collect()
    };
    Ok(Some([axis(0), axis(1)]))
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

/// The warnings of a scene from its analysis' parts: a shaper whose delay
/// outlasts the run (the motion never finishes), a disturbance after the
/// run's end, a closed loop with an unstable pole, and a mode that matters
/// (an axis's fundamental, or one the shaper is designed for) above the
/// Nyquist frequency of the simulation step: integrated exactly, but no
/// sample can show it, and its input is seen only at the step's ends.
/// Higher modes above it are normal (a stiff direction's second mode) and
/// go unmentioned.
pub fn warnings_from(
    scene: &Scene,
    impulses: Option<&[Vec<Impulse>; 2]>,
    poles: Option<&[Pole]>,
    modes: Option<&[AxisModes]>,
) -> Vec<String> {
    let mut out = Vec::new();
    if let Some(imp) = impulses {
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
    let at =
        (scene.params.disturbance.map(|d| d.at_s)).or(scene.params.tip_force.map(|f| f.from_s));
    if let Some(at_s) = at
        && at_s >= scene.duration_s
    {
        out.push(format!(
            "the disturbance at disturbance.at = {at_s} s comes after the run's end (sim.duration = {} s): it never happens",
            scene.duration_s
        ));
    }
    if let Some(poles) = poles {
        for p in poles.iter().filter(|p| p.unstable()) {
            out.push(format!(
                "the closed loop is unstable: its {} pole along {} at {:.2} Hz has ζ = {:+.5}, so any disturbance grows (spillover: lower hub.controller.gain)",
                p.label, p.axis, p.freq_hz, p.damping_ratio
            ));
        }
    }
    if let Some(axes) = modes {
        let nyquist_hz = 0.5 / scene.dt_s;
        let shaped = if scene.shaper.kind.is_some() {
            scene.shaper.modes
        } else {
            0
        };
        for a in axes {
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
