//! The tip held aside by hand: the beam at rest in the static shape a dead
//! load at its tip gives it, with the tip at a chosen deflection, on every
//! model (the sandbox's Ctrl+drag, a scene's `beam.initial.shape =
//! "tip_load"`).
//!
//! The shape is the one of least potential energy among those with the tip
//! there, the energy being the model's own (bending, gravity, the cubic
//! model's quartic terms, the exact beam's chain); the load is the
//! constraint's Lagrange multiplier. Newton's method solves the stationarity
//! conditions ∇V = F·∇T, T = x, with the derivatives of V and of the tip T
//! taken by central differences of the model's own energy and tip, so no
//! model needs a second, hand-derived copy of its statics. On the linear
//! models V is quadratic and T linear, so one step lands (the cantilever's
//! F L³ / 3EI shape); on the exact beam it is the elastica. A long pull is
//! taken in stages, each from the last one's shape.

use nalgebra::{DMatrix, DVector};

use super::beam_model::BeamModel;
use super::error::ModelError;

/// Newton's most steps per stage, and its tolerance on the step (of the
/// coordinates' scale).
const NEWTON_STEPS: usize = 30;
const NEWTON_TOLERANCE: f64 = 1e-11;
/// The difference step of the energy's derivatives, of the coordinates'
/// scale: small enough that the central differences' truncation is far
/// below the solve's tolerance, large enough that rounding stays out.
const DIFFERENCE_STEP: f64 = 1e-5;
/// The farthest a stage moves the tip, over L: a long pull on the exact
/// beam is solved from a shape nearby, where Newton's method converges.
const STAGE_OF_L: f64 = 0.05;

/// A tip held aside: where it is and the dead load that holds it there.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct TipPull {
    /// The tip's deflection from the hub's axis along X and Y (m).
    pub tip_m: [f64; 2],
    /// The load at the tip that holds it there, along X and Y (N).
    pub force_n: [f64; 2],
}

impl BeamModel {
    /// The farthest the tip can be pulled aside (m): where the model holds
    /// (`model::range::pull_reach_of_l`).
    pub fn pull_reach_m(&self) -> f64 {
        super::range::pull_reach_of_l(&self.params).0 * self.params.beam.length_m
    }

    /// Holds the beam at rest with its tip at `tip_m` (X, Y from the hub's
    /// axis; a planar model takes X), in the static shape of a dead tip
    /// load, and returns the load. The hub stays where it is. A target past
    /// `pull_reach_m` is refused.
    pub fn pull_tip(&mut self, tip_m: [f64; 2]) -> Result<TipPull, ModelError> {
        let reach_m = self.pull_reach_m();
        // Y joins where the model has it and it is asked or already bent
        // (a planar run on the exact beam stays on its planar fast path)
        let bent_y = self.outputs().tip_deflection_m[1] != 0.0;
        let axes: Vec<usize> = if self.params.kind.has_y() && (tip_m[1] != 0.0 || bent_y) {
            vec![0, 1]
        } else {
            vec![0]
        };
        let target: Vec<f64> = axes.iter().map(|&a| tip_m[a]).collect();
        let across = target.iter().map(|x| x * x).sum::<f64>().sqrt();
        if !across.is_finite() || across > reach_m * (1.0 + 1e-9) {
            return Err(ModelError::PastReach {
                tip_m: across,
                reach_m,
                why: super::range::pull_reach_of_l(&self.params).1,
            });
        }
        let mut pull = Pull::new(self, axes);
        let before = pull.state(self);
        let held = pull.in_stages(self, &target);
        match held {
            Ok(force) => {
                pull.place(self, &pull.c.clone());
                self.refresh_nonlinear_forces();
                let tip = self.outputs().tip_deflection_m;
                let mut out = TipPull::default();
                for (i, &a) in pull.axes.iter().enumerate() {
                    out.tip_m[a] = tip[a];
                    out.force_n[a] = force[i];
                }
                Ok(out)
            }
            Err(e) => {
                // a pull that could not be held leaves the beam as it was
                pull.restore(self, &before);
                self.refresh_nonlinear_forces();
                Err(e)
            }
        }
    }
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).powi(2))
        .sum::<f64>()
        .sqrt()
}

/// The solve's state: the axes pulled, their coordinates stacked, and the
/// coordinates' scale.
struct Pull {
    axes: Vec<usize>,
    /// Coordinates per axis.
    n: usize,
    /// The stacked coordinates, as of the last solve.
    c: Vec<f64>,
    /// Their difference step.
    h: f64,
}

impl Pull {
    /// Starts from the model's present shape.
    fn new(model: &BeamModel, axes: Vec<usize>) -> Self {
        let exact = model.exact.as_deref();
        let n = match exact {
            Some(e) => e.bending_state(0).0.len(),
            None => model.galerkin.n(),
        };
        // Galerkin coordinates are lengths (the tip is 2 q₁); the exact
        // beam's are slopes
        let scale = match exact {
            Some(_) => 1.0,
            None => model.params.beam.length_m,
        };
        let mut pull = Self {
            axes,
            n,
            c: Vec::new(),
            h: DIFFERENCE_STEP * scale,
        };
        pull.c = pull.state(model).into_iter().flat_map(|(q, _)| q).collect();
        pull
    }

    /// Each pulled axis's coordinates and rates now.
    fn state(&self, model: &BeamModel) -> Vec<(Vec<f64>, Vec<f64>)> {
        self.axes
            .iter()
            .map(|&a| match model.exact.as_deref() {
                Some(e) => {
                    let (q, v) = e.bending_state(a);
                    (q.to_vec(), v.to_vec())
                }
                None => {
                    let (mut q, mut qd) = (vec![0.0; self.n], vec![0.0; self.n]);
                    model.axes[a].galerkin_state(&mut q, &mut qd);
                    (q, qd)
                }
            })
            .collect()
    }

    /// Puts the pulled axes back at `state`, coordinates and rates.
    fn restore(&self, model: &mut BeamModel, state: &[(Vec<f64>, Vec<f64>)]) {
        for (&a, (q, qd)) in self.axes.iter().zip(state) {
            match model.exact.as_deref_mut() {
                Some(e) => {
                    // the state it had: its mass matrix was positive definite
                    let _ = e.set_coordinates(a, q, qd);
                }
                None => model.axes[a].set_galerkin_state(
                    &DVector::from_column_slice(q),
                    &DVector::from_column_slice(qd),
                ),
            }
        }
    }

    /// Puts the beam at rest at coordinates `c`.
    fn place(&self, model: &mut BeamModel, c: &[f64]) {
        for (i, &a) in self.axes.iter().enumerate() {
            let q = &c[i * self.n..(i + 1) * self.n];
            match model.exact.as_deref_mut() {
                Some(e) => {
                    // a bent beam's mass matrix stays positive definite
                    // within the chain's reach; outside it the energy
                    // below comes out non-finite and the step is refused
                    let _ = e.set_coordinates(a, q, &[]);
                }
                None => {
                    let n = q.len();
                    model.axes[a]
                        .set_galerkin_state(&DVector::from_column_slice(q), &DVector::zeros(n));
                }
            }
        }
    }

    /// The potential energy (J) and the tips of the pulled axes (m, in
    /// the order of `axes`; at most two) at `c`.
    fn evaluate(&self, model: &mut BeamModel, c: &[f64]) -> (f64, [f64; 2]) {
        self.place(model, c);
        let o = model.outputs();
        let mut tips = [0.0; 2];
        for (t, &a) in tips.iter_mut().zip(&self.axes) {
            *t = o.tip_deflection_m[a];
        }
        (o.potential_j, tips)
    }

    /// From the present shape to `target` in stages short enough for
    /// Newton's method; the loads (N).
    fn in_stages(&mut self, model: &mut BeamModel, target: &[f64]) -> Result<Vec<f64>, ModelError> {
        let start = self.tip(model);
        let length_m = model.params.beam.length_m;
        let stages = (distance(&start, target) / (STAGE_OF_L * length_m))
            .ceil()
            .max(1.0) as usize;
        let mut force = vec![0.0; target.len()];
        for s in 1..=stages {
            let f = s as f64 / stages as f64;
            let goal: Vec<f64> = start
                .iter()
                .zip(target)
                .map(|(a, b)| a + f * (b - a))
                .collect();
            force = self.solve(model, &goal, &force)?;
        }
        Ok(force)
    }

    /// The pulled axes' tips now (m).
    fn tip(&self, model: &mut BeamModel) -> Vec<f64> {
        let c = self.c.clone();
        self.evaluate(model, &c).1[..self.axes.len()].to_vec()
    }

    /// Newton's method on ∇V − Σ Fₐ ∇Tₐ = 0, Tₐ = goalₐ from the last
    /// coordinates and the loads `force`; returns the loads (N).
    fn solve(
        &mut self,
        model: &mut BeamModel,
        goal: &[f64],
        force: &[f64],
    ) -> Result<Vec<f64>, ModelError> {
        let (m, k) = (self.c.len(), goal.len());
        let mut f = force.to_vec();
        for _ in 0..NEWTON_STEPS {
            let d = self.derivatives(model)?;
            // the Lagrangian's Hessian and gradient, the constraints' residual
            let mut kkt = DMatrix::zeros(m + k, m + k);
            let mut rhs = DVector::zeros(m + k);
            for i in 0..m {
                let mut g = d.grad_v[i];
                for a in 0..k {
                    g -= f[a] * d.grad_t[a][i];
                    kkt[(i, m + a)] = -d.grad_t[a][i];
                    kkt[(m + a, i)] = -d.grad_t[a][i];
                }
                rhs[i] = -g;
                for j in 0..m {
                    let mut h = d.hess_v[(i, j)];
                    for (a, fa) in f.iter().enumerate() {
                        h -= fa * d.hess_t[a][(i, j)];
                    }
                    kkt[(i, j)] = h;
                }
            }
            for a in 0..k {
                rhs[m + a] = d.tip[a] - goal[a];
            }
            let step = kkt.lu().solve(&rhs).ok_or_else(|| {
                ModelError::Numerical("the pulled beam's static solve is singular".into())
            })?;
            for i in 0..m {
                self.c[i] += step[i];
            }
            for a in 0..k {
                f[a] += step[m + a];
            }
            let size = step.rows(0, m).amax() / self.h * DIFFERENCE_STEP;
            if !size.is_finite() {
                break;
            }
            if size < NEWTON_TOLERANCE {
                return Ok(f);
            }
        }
        Err(ModelError::Numerical(
            "the pulled beam's static shape did not converge: pull it less far".into(),
        ))
    }

    /// V's and the tips' gradients and Hessians at the coordinates, by
    /// central differences; a non-finite energy (past the chain's reach) is
    /// refused.
    fn derivatives(&self, model: &mut BeamModel) -> Result<Derivatives, ModelError> {
        let (m, h) = (self.c.len(), self.h);
        let base = self.c.clone();
        let (v0, t0) = self.evaluate(model, &base);
        let k = self.axes.len();
        // one scratch point, stepped and put back for each evaluation
        let mut c = base.clone();
        let mut at = |offsets: &[(usize, f64)]| {
            for &(i, s) in offsets {
                c[i] += s * h;
            }
            let got = self.evaluate(model, &c);
            for &(i, _) in offsets {
                c[i] = base[i];
            }
            got
        };
        let mut d = Derivatives {
            grad_v: vec![0.0; m],
            grad_t: vec![vec![0.0; m]; k],
            hess_v: DMatrix::zeros(m, m),
            hess_t: vec![DMatrix::zeros(m, m); k],
            tip: t0[..k].to_vec(),
        };
        for i in 0..m {
            let (vp, tp) = at(&[(i, 1.0)]);
            let (vm, tm) = at(&[(i, -1.0)]);
            d.grad_v[i] = (vp - vm) / (2.0 * h);
            d.hess_v[(i, i)] = (vp - 2.0 * v0 + vm) / (h * h);
            for a in 0..k {
                d.grad_t[a][i] = (tp[a] - tm[a]) / (2.0 * h);
                d.hess_t[a][(i, i)] = (tp[a] - 2.0 * t0[a] + tm[a]) / (h * h);
            }
            for j in 0..i {
                let pp = at(&[(i, 1.0), (j, 1.0)]);
                let pm = at(&[(i, 1.0), (j, -1.0)]);
                let mp = at(&[(i, -1.0), (j, 1.0)]);
                let mm = at(&[(i, -1.0), (j, -1.0)]);
                let hv = (pp.0 - pm.0 - mp.0 + mm.0) / (4.0 * h * h);
                d.hess_v[(i, j)] = hv;
                d.hess_v[(j, i)] = hv;
                for a in 0..k {
                    let ht = (pp.1[a] - pm.1[a] - mp.1[a] + mm.1[a]) / (4.0 * h * h);
                    d.hess_t[a][(i, j)] = ht;
                    d.hess_t[a][(j, i)] = ht;
                }
            }
        }
        if !(v0.is_finite() && d.hess_v.iter().all(|x| x.is_finite())) {
            return Err(ModelError::Numerical(
                "the pulled beam left the shapes its chain can take: pull it less far".into(),
            ));
        }
        Ok(d)
    }
}

/// The energy's and the tips' derivatives at one point.
struct Derivatives {
    grad_v: Vec<f64>,
    grad_t: Vec<Vec<f64>>,
    hess_v: DMatrix<f64>,
    hess_t: Vec<DMatrix<f64>>,
    tip: Vec<f64>,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{ModelKind, ModelParams};

    /// What a pull that could not be held does: the beam is put back as it
    /// was, moving as it was, whatever the solve tried on the way.
    #[test]
    fn a_restored_beam_has_its_shape_and_its_motion_back() {
        for kind in [ModelKind::Planar, ModelKind::Exact] {
            let mut p = ModelParams::p0_planar();
            p.kind = kind;
            let mut m = BeamModel::new(&p, 1e-3).unwrap();
            m.apply_tip_impulse([0.02, 0.0]);
            for _ in 0..30 {
                m.step(&crate::model::HubInput::default()).unwrap();
            }
            let was = m.outputs();
            let pull = Pull::new(&m, vec![0]);
            let before = pull.state(&m);
            let elsewhere: Vec<f64> = pull.c.iter().map(|q| 3.0 * q + 1e-3).collect();
            pull.place(&mut m, &elsewhere);
            assert!((m.outputs().tip_deflection_m[0] - was.tip_deflection_m[0]).abs() > 1e-4);
            pull.restore(&mut m, &before);
            m.refresh_nonlinear_forces();
            let back = m.outputs();
            assert!(
                (back.tip_deflection_m[0] - was.tip_deflection_m[0]).abs() < 1e-12
                    && (back.kinetic_j / was.kinetic_j - 1.0).abs() < 1e-9
                    && was.kinetic_j > 0.0,
                "{kind:?}: {back:?} against {was:?}"
            );
        }
    }
}
