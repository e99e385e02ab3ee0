//! The per-mode computation of a robustness map (see the parent module):
//! each mode's free ringing after the command from the profile's Laplace
//! transform at its pole, the window sampled as the simulation samples it.

use rayon::prelude::*;

use crate::model::BeamModel;
use crate::model::linear_axis::Core;
use crate::motion::Trajectory;
use crate::scene::Scene;
use crate::shaping::Impulse;
use crate::sim::RunError;
use crate::sim::command::{scene_trajectory, unit_impulse};
use crate::sim::metrics::{residual_window_for_f1, residual_window_s};

use super::grid::{FREQ_ERROR, is_modal, pct, simulated_residuals_pct};

/// Simpson nodes of the profile per simulation step: at two, h·|s| stays
/// under 0.6 for the seed beam's sixth mode at +20 % (Simpson's error
/// (h|s|)⁴/180 < 1e-3 of a mode that carries 1e-4 of the residual), and
/// under 0.02 for mode 1.
const NODES_PER_STEP: f64 = 2.0;

/// A complex number as (re, im): all the map needs.
type C = (f64, f64);

fn mul(a: C, b: C) -> C {
    (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0)
}

/// e^{z}.
fn exp(z: C) -> C {
    let m = z.0.exp();
    (m * z.1.cos(), m * z.1.sin())
}

/// One mode of one direction as the map needs it.
#[derive(Debug, Clone, Copy)]
struct ModeData {
    /// ω (rad/s).
    omega: f64,
    /// ζ.
    zeta: f64,
    /// −ψ·tip: the mode's tip deflection per unit of its forcing.
    drive: f64,
}

/// A linear beam's modes, per direction.
#[derive(Debug, Clone)]
struct ModalBeam {
    dirs: Vec<Vec<ModeData>>,
}

impl ModalBeam {
    /// The modes of a position-driven linear scene (None if a direction is
    /// not modal).
    fn of(scene: &Scene) -> Result<Option<Self>, RunError> {
        let model = BeamModel::new(&scene.params, scene.dt_s)?;
        let mut dirs = Vec::new();
        for a in &model.axes {
            let Core::Modal(c) = &a.core else {
                return Ok(None);
            };
            dirs.push(
                (0..c.omega_rad_s.len())
                    .filter(|&r| c.omega_rad_s[r] > 0.0 && c.zeta[r] < 1.0)
                    .map(|r| ModeData {
                        omega: c.omega_rad_s[r],
                        zeta: c.zeta[r],
                        drive: -c.participation[r] * c.tip_per_mode[r],
                    })
                    .collect(),
            );
        }
        Ok(Some(Self { dirs }))
    }

    /// The same beam with every frequency × (1 + e) and, when given, every
    /// damping ratio set to ζ (K × (1 + e)² keeps the eigenvectors, so the
    /// participations stay).
    fn scaled(&self, e: f64, zeta: Option<f64>) -> Self {
        Self {
            dirs: self
                .dirs
                .iter()
                .map(|d| {
                    d.iter()
                        .map(|m| ModeData {
                            omega: m.omega * (1.0 + e),
                            zeta: zeta.unwrap_or(m.zeta),
                            drive: m.drive,
                        })
                        .collect()
                })
                .collect(),
        }
    }

    /// The slowest direction's mode 1 (Hz), for the residual window.
    fn f1_hz(&self) -> f64 {
        self.dirs
            .iter()
            .filter_map(|d| d.first().map(|m| m.omega / std::f64::consts::TAU))
            .fold(f64::INFINITY, f64::min)
    }
}

/// A direction's profile acceleration at Simpson nodes, weights folded in,
/// for P(s) = ∫ a(τ) e^{s(T_p − τ)} dτ ≈ Σ_k w_k a_k e^{s(T_p − t_k)}: the
/// Laplace transform times e^{sT_p}, so every exponent met is ≤ 0 (a well
/// damped high mode would overflow e^{−sτ}). Nodes are uniform within each
/// segment between breakpoints, so e^{−s·step} advances them.
#[derive(Debug, Clone)]
struct ProfileNodes {
    /// Per segment: its first node's time (s), the node spacing (s) and the
    /// weighted accelerations.
    segments: Vec<(f64, f64, Vec<f64>)>,
}

impl ProfileNodes {
    fn of(traj: &dyn Trajectory, axis: usize, h: f64) -> Self {
        let end = traj.end_time_s();
        let mut cuts: Vec<f64> = std::iter::once(0.0)
            .chain(
                traj.breakpoints_s()
                    .into_iter()
                    .filter(|t| *t > 0.0 && *t < end),
            )
            .chain(std::iter::once(end))
            .collect();
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        let mut segments = Vec::new();
        for w in cuts.windows(2) {
            let (a, b) = (w[0], w[1]);
            if b <= a {
                continue;
            }
            // an even number of panels, each at most h
            let n = (((b - a) / h).ceil() as usize).max(2).next_multiple_of(2);
            let dx = (b - a) / n as f64;
            let weighted: Vec<f64> = (0..=n)
                .map(|k| {
                    let wgt = if k == 0 || k == n {
                        1.0
                    } else if k % 2 == 1 {
                        4.0
                    } else {
                        2.0
                    };
                    wgt * dx / 3.0 * traj.sample(a + dx * k as f64).acc_m_s2[axis]
                })
                .collect();
            if weighted.iter().any(|v| *v != 0.0) {
                segments.push((a, dx, weighted));
            }
        }
        Self { segments }
    }

    /// P(s) for a profile ending at `end` (s).
    fn transform(&self, s: C, end: f64) -> C {
        let mut sum = (0.0, 0.0);
        for (t0, dx, w) in &self.segments {
            let mut e = exp((s.0 * (end - t0), s.1 * (end - t0)));
            let back = exp((-s.0 * dx, -s.1 * dx));
            for v in w {
                sum = (sum.0 + v * e.0, sum.1 + v * e.1);
                e = mul(e, back);
            }
        }
        sum
    }
}

/// A mode ready for the window: pole s, tip gain per unit of Im(·), P(s),
/// the step e^{s·dt} and the modulus's decay over four steps e^{4·Re(s)·dt}.
type Pole = (C, f64, C, C, f64);

/// What the residual of one grid point needs besides the impulses.
struct PointModel<'a> {
    beam: &'a ModalBeam,
    profile: &'a [ProfileNodes],
    profile_end_s: f64,
    window_s: f64,
    out_dt_s: f64,
}

impl PointModel<'_> {
    /// Each shaper's residual (% of unshaped); None when a number is not finite.
    fn residuals_pct(&self, impulses: &[[Vec<Impulse>; 2]]) -> Option<Vec<f64>> {
        let poles: Vec<Vec<Pole>> = self
            .beam
            .dirs
            .iter()
            .zip(self.profile)
            .map(|(modes, prof)| {
                modes
                    .iter()
                    .map(|m| {
                        let wd = m.omega * (1.0 - m.zeta * m.zeta).sqrt();
                        let s = (-m.zeta * m.omega, wd);
                        let dt = self.out_dt_s;
                        (
                            s,
                            m.drive / wd,
                            prof.transform(s, self.profile_end_s),
                            exp((s.0 * dt, s.1 * dt)),
                            (4.0 * s.0 * dt).exp(),
                        )
                    })
                    .collect()
            })
            .collect();
        let reference = self.residual_m(&poles, &[unit_impulse(), unit_impulse()]);
        let out: Vec<f64> = impulses
            .iter()
            .map(|imp| pct(self.residual_m(&poles, imp), reference))
            .collect();
        (reference.is_finite() && out.iter().all(|v| v.is_finite())).then_some(out)
    }

    /// Max |tip| over the window's samples after the shaped command ends.
    fn residual_m(&self, poles: &[Vec<Pole>], imp: &[Vec<Impulse>; 2]) -> f64 {
        let delay = imp
            .iter()
            .flat_map(|v| v.iter().map(|i| i.t_s))
            .fold(0.0, f64::max);
        let t_end = self.profile_end_s + delay;
        let dt = self.out_dt_s;
        // the samples the simulation keeps in [t_end, t_end + window]
        let k0 = (t_end / dt - 1e-9).ceil() as i64;
        let k1 = ((t_end + self.window_s) / dt + 1e-9).floor() as i64;
        let t0 = k0 as f64 * dt;
        // each mode's phasor at t0 (its imaginary part is the tip's share)
        // and its step e^{s·dt}, per direction, as separate arrays (the
        // sample loop below then runs over plain slices)
        let mut dirs: Vec<Phasors> = Vec::with_capacity(poles.len());
        for (axis, modes) in poles.iter().enumerate() {
            let mut d = Phasors::with_capacity(modes.len());
            for &(s, gain, p, step, decay4) in modes {
                // Σ A_i e^{s(t0 − T_p − t_i)}: t0 is after every impulse's
                // copy of the profile, so no exponent is > 0
                let shaper = imp[axis].iter().fold((0.0, 0.0), |acc, i| {
                    let d = t0 - self.profile_end_s - i.t_s;
                    let e = exp((s.0 * d, s.1 * d));
                    (acc.0 + i.amplitude * e.0, acc.1 + i.amplitude * e.1)
                });
                let z = mul(p, shaper);
                d.push((gain * z.0, gain * z.1), step, decay4);
            }
            d.drop_negligible();
            dirs.push(d);
        }
        // the largest |tip|² so far
        let mut worst = 0.0f64;
        for k in k0..=k1 {
            // the envelope Σ|z| only decays: once it is under the largest
            // value seen, no later sample can exceed it (checked every four
            // samples, the moduli decayed by their factor over four steps)
            if (k - k0) % 4 == 0 {
                let bound: f64 = dirs.iter_mut().map(|d| d.envelope_sq_then_decay()).sum();
                if bound <= worst {
                    break;
                }
            }
            let mut m = 0.0;
            for d in dirs.iter_mut() {
                let tip = d.tip_then_step();
                m += tip * tip;
            }
            // squared: a square root per sample is most of the map's time
            if !m.is_finite() {
                return f64::NAN;
            }
            worst = worst.max(m);
        }
        worst.sqrt()
    }
}

/// One direction's modes in the window: phasors z (re, im), their steps
/// e^{s·dt}, and the moduli |z| with their decay over four steps.
#[derive(Debug)]
struct Phasors {
    re: Vec<f64>,
    im: Vec<f64>,
    step_re: Vec<f64>,
    step_im: Vec<f64>,
    modulus: Vec<f64>,
    decay4: Vec<f64>,
}

/// A mode whose phasor is under this share of the direction's largest is
/// left out of the window's samples: together (six modes at most a
/// direction) they move the residual by under 6e-6 of that largest phasor,
/// far under the map's four digits.
const NEGLIGIBLE: f64 = 1e-6;

impl Phasors {
    fn with_capacity(n: usize) -> Self {
        Self {
            re: Vec::with_capacity(n),
            im: Vec::with_capacity(n),
            step_re: Vec::with_capacity(n),
            step_im: Vec::with_capacity(n),
            modulus: Vec::with_capacity(n),
            decay4: Vec::with_capacity(n),
        }
    }

    fn push(&mut self, z: C, step: C, decay4: f64) {
        self.re.push(z.0);
        self.im.push(z.1);
        self.step_re.push(step.0);
        self.step_im.push(step.1);
        self.modulus.push((z.0 * z.0 + z.1 * z.1).sqrt());
        self.decay4.push(decay4);
    }

    /// Leaves out the modes under [`NEGLIGIBLE`] of the largest.
    fn drop_negligible(&mut self) {
        let top = self.modulus.iter().copied().fold(0.0, f64::max);
        if self.modulus.iter().all(|m| *m >= NEGLIGIBLE * top) {
            return;
        }
        let keep: Vec<bool> = self
            .modulus
            .iter()
            .map(|m| *m >= NEGLIGIBLE * top)
            .collect();
        for v in [
            &mut self.re,
            &mut self.im,
            &mut self.step_re,
            &mut self.step_im,
            &mut self.modulus,
            &mut self.decay4,
        ] {
            let mut k = keep.iter();
            v.retain(|_| *k.next().unwrap_or(&true));
        }
    }

    /// (Σ|z|)² now; then the moduli as they will be four steps on.
    fn envelope_sq_then_decay(&mut self) -> f64 {
        let env: f64 = self.modulus.iter().sum();
        for (m, d) in self.modulus.iter_mut().zip(&self.decay4) {
            *m *= d;
        }
        env * env
    }

    /// The tip now (Σ Im z); then every phasor one step on.
    fn tip_then_step(&mut self) -> f64 {
        let mut tip = 0.0;
        for i in 0..self.re.len() {
            let (zr, zi) = (self.re[i], self.im[i]);
            tip += zi;
            let (sr, si) = (self.step_re[i], self.step_im[i]);
            self.re[i] = zr * sr - zi * si;
            self.im[i] = zr * si + zi * sr;
        }
        tip
    }
}

/// Each shaper's residual on a linear position-driven `scene` (% of the
/// unshaped move's), per mode, with no time simulation.
pub fn modal_residuals_pct(
    scene: &Scene,
    impulses: &[[Vec<Impulse>; 2]],
) -> Result<Vec<f64>, RunError> {
    let Some(beam) = ModalBeam::of(scene)? else {
        // not modal after all (is_modal said it would be): simulate
        return simulated_residuals_pct(scene, impulses);
    };
    let traj = scene_trajectory(scene)?;
    let profile: Vec<ProfileNodes> = (0..beam.dirs.len())
        .map(|axis| ProfileNodes::of(traj.as_ref(), axis, scene.dt_s / NODES_PER_STEP))
        .collect();
    let point = PointModel {
        beam: &beam,
        profile: &profile,
        profile_end_s: traj.end_time_s(),
        window_s: residual_window_s(scene)?,
        out_dt_s: scene.output_dt_s,
    };
    match point.residuals_pct(impulses) {
        Some(v) => Ok(v),
        // never a NaN on a map: the simulation says what the modes could not
        None => simulated_residuals_pct(scene, impulses),
    }
}

/// The fast path of a map over `freq_error` and a uniform
/// `beam.damping.ratio` on a beam with no gravity: the nominal modes scaled,
/// no scene resolved or model built per point. None when it does not apply.
pub(super) fn scaled_map(
    nominal: &Scene,
    keys: [&str; 2],
    x: &[f64],
    y: &[f64],
    impulses: &[[Vec<Impulse>; 2]],
) -> Result<Option<Vec<Vec<f64>>>, String> {
    use crate::model::params::{Damping, Gravity};
    const DAMPING: &str = "beam.damping.ratio";
    let fast = keys.iter().all(|k| *k == FREQ_ERROR || *k == DAMPING)
        && nominal.params.gravity == Gravity::Off
        && matches!(nominal.params.beam.damping, Damping::Ratio(_))
        && is_modal(nominal);
    if !fast {
        return Ok(None);
    }
    let Some(beam) = ModalBeam::of(nominal).map_err(|e| e.to_string())? else {
        return Ok(None);
    };
    let traj = scene_trajectory(nominal).map_err(|e| e.to_string())?;
    let profile: Vec<ProfileNodes> = (0..beam.dirs.len())
        .map(|axis| ProfileNodes::of(traj.as_ref(), axis, nominal.dt_s / NODES_PER_STEP))
        .collect();
    let f1 = beam.f1_hz();
    let points: Vec<(usize, usize)> = (0..y.len())
        .flat_map(|j| (0..x.len()).map(move |i| (i, j)))
        .collect();
    let value = |k: &str, i: usize, j: usize| -> Option<f64> {
        if keys[0] == k {
            Some(x[i])
        } else if keys[1] == k {
            Some(y[j])
        } else {
            None
        }
    };
    points
        .par_iter()
        .map(|&(i, j)| {
            let e = value(FREQ_ERROR, i, j).unwrap_or(0.0);
            if e <= -1.0 {
                return Err(format!(
                    "{FREQ_ERROR} = {e}: the frequencies must stay positive"
                ));
            }
            let zeta = value(DAMPING, i, j);
            if let Some(z) = zeta
                && !(0.0..1.0).contains(&z)
            {
                return Err(format!("{DAMPING} = {z}: expected a ratio in [0, 1)"));
            }
            let b = beam.scaled(e, zeta);
            let f1 = f1 * (1.0 + e);
            let point = PointModel {
                beam: &b,
                profile: &profile,
                profile_end_s: traj.end_time_s(),
                window_s: residual_window_for_f1(f1),
                out_dt_s: nominal.output_dt_s,
            };
            point.residuals_pct(impulses).ok_or_else(|| {
                format!(
                    "at {} = {}, {} = {}: the residual is not finite",
                    keys[0], x[i], keys[1], y[j]
                )
            })
        })
        .collect::<Result<Vec<_>, _>>()
        .map(Some)
}
