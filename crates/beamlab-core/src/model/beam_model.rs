//! The beam model a run steps: one or two bending directions plus the cubic terms.
//!
//! `BeamModel` is what the simulation layer owns. It is built once from
//! `ModelParams` and a fixed step, then advanced with `step(next_input)`; the
//! input is the hub command (and, for the force drive, an external force) at the
//! end of the step, held linearly from the previous one. The planar model has
//! one direction (X); the spatial model has X and Y, a derived axial tip
//! displacement, and optionally the cubic inextensional coupling, applied with
//! the exponential predictor–corrector of docs/physics.md §4.

use std::sync::Arc;

use nalgebra::DVector;

use super::dense_core::Sampling;
use super::error::ModelError;
use super::galerkin::{CubicTensors, Galerkin};
use super::linear_axis::{Core, LinearAxis};
use super::modes::MAX_MODES;
use super::nonlinear::{Coupling, CubicTerms, MAX_NL_MODES, SubState};
use super::param::Param;
use super::params::{Gravity, ModelKind, ModelParams};

/// Strip sections above this rigidity ratio keep the stiff direction linear (§8.5).
pub const STRIP_EI_RATIO: f64 = 4.0;

pub use super::io::{HubInput, Outputs};

/// The cubic part of a nonlinear model and its scratch state.
#[derive(Debug, Clone)]
struct Nonlinear {
    terms: CubicTerms,
    /// Which model axis plays `a` and which `b` in the cubic terms.
    axis_a: usize,
    axis_b: Option<usize>,
    /// Modal forces −Φᵀf^NL at the current state, per axis (length n).
    p_now: [Vec<f64>; 2],
    p_pred: [Vec<f64>; 2],
    saved_eta: [Vec<f64>; 2],
    saved_eta_dot: [Vec<f64>; 2],
}

/// A planar or spatial beam model advanced with a fixed step.
#[derive(Debug, Clone)]
pub struct BeamModel {
    /// The parameters it was built from.
    pub params: ModelParams,
    /// The Galerkin matrices (shared by both directions, and with every other
    /// model of the same beam: `Scene::galerkin`).
    pub galerkin: Arc<Galerkin>,
    /// One linear core per bending direction: [X] or [X, Y].
    pub axes: Vec<LinearAxis>,
    // boxed: the step moves it out and back, which should cost a pointer, not a kilobyte
    nonlinear: Option<Box<Nonlinear>>,
    /// The geometrically exact beam, which steps instead of the axes.
    pub(crate) exact: Option<Box<super::exact::ExactBeam>>,
    /// Its controllers on a force-driven hub.
    pub(crate) exact_loop: Option<Box<super::exact::control::ExactLoop>>,
    pub(crate) dt_s: f64,
    pub(crate) time_s: f64,
    pub(crate) input: HubInput,
    /// Centerline sample heights (m) and shape tables there.
    center_s: Vec<f64>,
    center_phi: Vec<f64>,
    center_d1: Vec<f64>,
    /// Non-fatal remarks about the model (e.g. a strip keeping one axis linear).
    pub notes: Vec<String>,
}

/// Number of centerline samples handed to the renderer.
pub const CENTERLINE_POINTS: usize = 65;

impl BeamModel {
    /// Validates the parameters, checks buckling and builds the model with step `dt_s`.
    pub fn new(params: &ModelParams, dt_s: f64) -> Result<Self, ModelError> {
        params.validate()?;
        Self::on(params, Arc::new(Galerkin::of(params)), dt_s)
    }

    /// As [`BeamModel::new`], on matrices already built for this beam (they
    /// must [`Galerkin::fits`] it; other ones are built anew).
    pub fn on(
        params: &ModelParams,
        galerkin: Arc<Galerkin>,
        dt_s: f64,
    ) -> Result<Self, ModelError> {
        params.validate()?;
        let g = if galerkin.fits(params) {
            galerkin
        } else {
            Arc::new(Galerkin::of(params))
        };
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return Err(ModelError::OutOfRange {
                param: Param::Dt,
                value: dt_s.to_string(),
                allowed: "a finite step > 0 s".into(),
            });
        }
        let b = &params.beam;
        let sampling = Sampling {
            max_force_n: params.hub.max_force_n,
            every_steps: super::dense_core::control_steps(params.hub.control_rate_hz, dt_s)?,
        };
        let n_axes = if params.kind.has_y() { 2 } else { 1 };
        let eis = [b.ei_x_n_m2, b.ei_y_n_m2];
        // the exact beam may buckle: its post-buckled shapes are part of it
        if params.gravity == Gravity::Upright && params.kind != ModelKind::Exact {
            super::modal::check_buckling(params, n_axes, &eis)?;
        }
        let mut axes = Vec::with_capacity(n_axes);
        for (i, axis) in ["x", "y"].into_iter().enumerate().take(n_axes) {
            let k = g.stiffness(eis[i]);
            let axis = match super::feedback::direction_loop(params, &g, axis)? {
                None => LinearAxis::position(&g, &k, &b.damping, dt_s)?,
                Some((looped, plant)) => LinearAxis::force(
                    &g,
                    super::dense_core::DenseCore::new(&g, &k, looped, plant, sampling, dt_s)?,
                ),
            };
            axes.push(axis);
        }
        let mut notes = Vec::new();
        let nonlinear = if params.nonlinear {
            Some(Box::new(build_nonlinear(params, &g, &axes, &mut notes)?))
        } else {
            None
        };
        let (exact, exact_loop) = if params.kind == ModelKind::Exact {
            let e = super::exact::ExactBeam::new(params, &g, &axes, params.segments, dt_s)?;
            let control = super::exact::control::ExactLoop::of(params, &g, sampling, dt_s)?;
            (Some(Box::new(e)), control)
        } else {
            (None, None)
        };
        let center_s: Vec<f64> = (0..CENTERLINE_POINTS)
            .map(|i| b.length_m * i as f64 / (CENTERLINE_POINTS - 1) as f64)
            .collect();
        let mut center_phi = Vec::with_capacity(CENTERLINE_POINTS * b.modes);
        let mut center_d1 = Vec::with_capacity(CENTERLINE_POINTS * b.modes);
        for &s in &center_s {
            for m in &g.modes {
                let v = m.eval(s, b.length_m);
                center_phi.push(v.phi);
                center_d1.push(v.d1);
            }
        }
        Ok(Self {
            params: params.clone(),
            galerkin: g,
            axes,
            nonlinear,
            exact,
            exact_loop,
            dt_s,
            time_s: 0.0,
            input: HubInput::default(),
            center_s,
            center_phi,
            center_d1,
            notes,
        })
    }

    /// The fixed step (s).
    pub fn dt_s(&self) -> f64 {
        self.dt_s
    }

    /// Current simulated time (s).
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// Restarts at time `t0_s` from a straight beam at rest with the given input.
    pub fn reset(&mut self, t0_s: f64, input: HubInput) {
        self.time_s = t0_s;
        self.input = input;
        for (i, a) in self.axes.iter_mut().enumerate() {
            a.reset(input.axis(i));
        }
        self.reset_exact(input);
        self.refresh_nonlinear_forces();
    }

    /// Sets the Galerkin coordinates of one direction (e.g. an initial deflection).
    pub fn set_galerkin_state(&mut self, axis: usize, q: &[f64], q_dot: &[f64]) {
        let n = self.galerkin.n();
        let qv = DVector::from_iterator(n, (0..n).map(|i| q.get(i).copied().unwrap_or(0.0)));
        let qd = DVector::from_iterator(n, (0..n).map(|i| q_dot.get(i).copied().unwrap_or(0.0)));
        if let Some(a) = self.axes.get_mut(axis) {
            a.set_galerkin_state(&qv, &qd);
        }
        if let Some(e) = &mut self.exact {
            // a straight or gently bent beam's mass matrix is positive definite
            let _ = e.set_coordinates(axis, q, q_dot);
        }
        self.refresh_nonlinear_forces();
    }

    /// A knock at the tip now: its momentum jumps by `impulse_n_s` (N·s,
    /// along X and Y; a planar model takes X only).
    pub fn apply_tip_impulse(&mut self, impulse_n_s: [f64; 2]) {
        if let Some(e) = &mut self.exact {
            let _ = e.apply_tip_impulse(impulse_n_s);
        }
        for (ai, axis) in self.axes.iter_mut().enumerate() {
            if impulse_n_s[ai] != 0.0 {
                axis.apply_tip_impulse(impulse_n_s[ai]);
            }
        }
        self.refresh_nonlinear_forces();
    }

    /// Advances one step from `start` (the input just after t, which may differ
    /// from the last step's end for a discontinuous input such as a force step)
    /// to `end` (the input just before t + dt).
    pub fn step_from(&mut self, start: &HubInput, end: &HubInput) -> Result<(), ModelError> {
        self.input = *start;
        for (i, a) in self.axes.iter_mut().enumerate() {
            a.set_last_input(start.axis(i));
        }
        self.refresh_nonlinear_forces();
        self.step(end)
    }

    /// Advances one step to `next` (the input at t + dt).
    pub fn step(&mut self, next: &HubInput) -> Result<(), ModelError> {
        if self.exact.is_some() {
            return self.step_exact(next);
        }
        let dt = self.dt_s;
        // a knock within [t, t + dt) lands at the step's start
        if let Some(d) = self.params.disturbance
            && d.at_s >= self.time_s - 1e-9 * dt
            && d.at_s < self.time_s + dt * (1.0 - 1e-9)
        {
            self.apply_tip_impulse(d.impulse_n_s);
        }
        if let Some(f) = self.params.tip_force {
            // on from the step that holds its start
            let on = f.from_s < self.time_s + dt * (1.0 - 1e-9);
            for (ai, axis) in self.axes.iter_mut().enumerate() {
                axis.set_tip_force(if on { f.force_n[ai] } else { 0.0 });
            }
        }
        if let Some(mut nl) = self.nonlinear.take() {
            for (ai, axis) in self.axes.iter_mut().enumerate() {
                if let Core::Modal(c) = &axis.core {
                    nl.saved_eta[ai].copy_from_slice(&c.eta);
                    nl.saved_eta_dot[ai].copy_from_slice(&c.eta_dot);
                }
            }
            let saved: [(f64, f64, f64); 2] = {
                let mut s = [(0.0, 0.0, 0.0); 2];
                for (ai, axis) in self.axes.iter().enumerate() {
                    s[ai] = (axis.dissipated_j, axis.work_j, axis.impulse_n_s);
                }
                s
            };
            let prev_input = self.input;
            // predictor: hold the cubic force constant over the step
            for (ai, axis) in self.axes.iter_mut().enumerate() {
                axis.step(next.axis(ai), &nl.p_now[ai], &nl.p_now[ai], dt);
            }
            self.input = *next;
            let mut p_pred = std::mem::take(&mut nl.p_pred);
            self.eval_nonlinear(&nl, &mut p_pred);
            // corrector: restart from the saved state with the trapezoidal force
            for (ai, axis) in self.axes.iter_mut().enumerate() {
                if let Core::Modal(c) = &mut axis.core {
                    c.eta.copy_from_slice(&nl.saved_eta[ai]);
                    c.eta_dot.copy_from_slice(&nl.saved_eta_dot[ai]);
                }
                axis.restore_bookkeeping(prev_input.axis(ai), saved[ai]);
                axis.step(next.axis(ai), &nl.p_now[ai], &p_pred[ai], dt);
            }
            nl.p_pred = p_pred;
            let mut p_now = std::mem::take(&mut nl.p_now);
            self.eval_nonlinear(&nl, &mut p_now);
            nl.p_now = p_now;
            self.nonlinear = Some(nl);
        } else {
            for (ai, axis) in self.axes.iter_mut().enumerate() {
                axis.step(next.axis(ai), &[], &[], dt);
            }
            self.input = *next;
        }
        self.time_s += dt;
        self.check_health()
    }

    fn check_health(&self) -> Result<(), ModelError> {
        let l = self.params.beam.length_m;
        for a in &self.axes {
            if !a.is_finite() {
                return Err(ModelError::Diverged {
                    time_s: self.time_s,
                    cause: "the state became non-finite (NaN or infinite); check the inputs and the step".into(),
                });
            }
            let d = a.tip_deflection_m();
            if self.nonlinear.is_some() && d.abs() > super::range::CUBIC_LIMIT_OF_L * l {
                return Err(ModelError::LeftRange {
                    time_s: self.time_s,
                    tip_of_l: d.abs() / l,
                    range_of_l: super::range::CUBIC_RANGE_OF_L,
                });
            }
            if d.abs() > 10.0 * l {
                return Err(ModelError::Diverged {
                    time_s: self.time_s,
                    cause: format!(
                        "tip deflection {d:.3} m exceeds {:.2} m, far outside the model's validity: \
                         the motion is too violent for this beam",
                        10.0 * l
                    ),
                });
            }
        }
        Ok(())
    }

    /// Recomputes the cubic forces at the current state (after a reset or set-state).
    pub(super) fn refresh_nonlinear_forces(&mut self) {
        if let Some(mut nl) = self.nonlinear.take() {
            let mut p = std::mem::take(&mut nl.p_now);
            self.eval_nonlinear(&nl, &mut p);
            nl.p_now = p;
            self.nonlinear = Some(nl);
        }
    }

    fn sub_state(&self, nl: &Nonlinear) -> SubState {
        let mut s = SubState::default();
        let m = nl.terms.m();
        // q = Φ η on the first m Galerkin coordinates; Φ is column-major (rows = coordinates)
        let fill =
            |axis: &LinearAxis, q: &mut [f64; MAX_NL_MODES], qd: &mut [f64; MAX_NL_MODES]| {
                if let Core::Modal(c) = &axis.core {
                    let rows = c.shapes.nrows();
                    let phi = c.shapes.as_slice();
                    for (r, (&e, &ed)) in c.eta.iter().zip(&c.eta_dot).enumerate() {
                        let col = &phi[r * rows..r * rows + m];
                        for i in 0..m {
                            q[i] += col[i] * e;
                            qd[i] += col[i] * ed;
                        }
                    }
                }
            };
        fill(&self.axes[nl.axis_a], &mut s.a, &mut s.a_dot);
        if let Some(b) = nl.axis_b {
            fill(&self.axes[b], &mut s.b, &mut s.b_dot);
        }
        s
    }

    /// Evaluates −Φᵀf^NL at the current state and input into `out`.
    fn eval_nonlinear(&self, nl: &Nonlinear, out: &mut [Vec<f64>; 2]) {
        let m = nl.terms.m();
        let s = self.sub_state(nl);
        let lin_acc = |ai: usize| {
            let mut acc = [0.0; MAX_NL_MODES];
            if let Core::Modal(c) = &self.axes[ai].core {
                let hacc = self.input.acc_m_s2[ai];
                // every linear force the step propagates: the hub's
                // acceleration and the step force on the tip (left out, the
                // cubic mass term turned the tip force's own acceleration
                // into a static softening)
                let tip_f = self.axes[ai].tip_force_n();
                let rows = c.shapes.nrows();
                let phi = c.shapes.as_slice();
                for r in 0..c.eta.len() {
                    let w = c.omega_rad_s[r];
                    let etadd = -c.participation[r] * hacc + c.tip_per_mode[r] * tip_f
                        - 2.0 * c.zeta[r] * w * c.eta_dot[r]
                        - w * w * c.eta[r];
                    let col = &phi[r * rows..r * rows + m];
                    for i in 0..m {
                        acc[i] += col[i] * etadd;
                    }
                }
            }
            acc
        };
        let acc_a = lin_acc(nl.axis_a);
        let acc_b = nl.axis_b.map(lin_acc).unwrap_or([0.0; MAX_NL_MODES]);
        let f = nl.terms.forces(&s, &acc_a, &acc_b);
        for o in out.iter_mut() {
            o.iter_mut().for_each(|x| *x = 0.0);
        }
        let mut project = |ai: usize, forces: &[f64; MAX_NL_MODES]| {
            if let Core::Modal(c) = &self.axes[ai].core {
                let rows = c.shapes.nrows();
                let phi = c.shapes.as_slice();
                for (r, o) in out[ai].iter_mut().enumerate().take(c.eta.len()) {
                    let col = &phi[r * rows..r * rows + m];
                    *o = -col.iter().zip(forces).map(|(p, f)| p * f).sum::<f64>();
                }
            }
        };
        project(nl.axis_a, &f.a);
        if let Some(b) = nl.axis_b {
            project(b, &f.b);
        }
    }

    /// The model's outputs at the current time.
    pub fn outputs(&self) -> Outputs {
        if let Some(e) = &self.exact {
            return self.exact_outputs(e);
        }
        let mut o = Outputs {
            time_s: self.time_s,
            ..Default::default()
        };
        let n = self.galerkin.n();
        let mut q = [0.0; MAX_MODES];
        let mut qd = [0.0; MAX_MODES];
        let mut foreshortening = 0.0;
        for (i, a) in self.axes.iter().enumerate() {
            let (h, hv) = a.hub();
            o.hub_m[i] = h;
            o.hub_vel_m_s[i] = hv;
            o.tip_deflection_m[i] = a.tip_deflection_m();
            let (kinetic_j, potential_j) = a.energies_j();
            o.kinetic_j += kinetic_j;
            o.potential_j += potential_j;
            o.dissipated_j += a.dissipated_j;
            o.work_j += a.work_j;
            o.hub_force_n[i] = a.hub_force_n();
            o.saturated_steps += a.saturated_steps;
            if self.params.kind == ModelKind::Spatial {
                a.galerkin_state(&mut q[..n], &mut qd[..n]);
                let g = &self.galerkin.slope;
                for r in 0..n {
                    for s in 0..n {
                        foreshortening += q[r] * g[(r, s)] * q[s];
                    }
                }
            }
        }
        if self.params.kind == ModelKind::Planar {
            // the planar hub moves along X only; Y stays at its command
            o.hub_m[1] = self.input.pos_m[1];
        }
        o.tip_deflection_m[2] = -0.5 * foreshortening;
        if let Some(nl) = &self.nonlinear {
            let s = self.sub_state(nl);
            o.kinetic_j += nl.terms.kinetic4_j(&s);
            o.potential_j += nl.terms.potential4_j(&s);
        }
        o
    }

    /// Writes the deflected centerline, relative to the hub's top centre, into
    /// `out` as [x, y, z] points from root to tip (z along the beam axis, up for an
    /// upright or planar beam, down for a hanging one).
    pub fn centerline_into(&self, out: &mut Vec<[f64; 3]>) {
        if let Some(e) = &self.exact {
            return self.exact_centerline(e, out);
        }
        out.clear();
        let n = self.galerkin.n();
        let mut q = [[0.0; MAX_MODES]; 2];
        let mut qd = [0.0; MAX_MODES];
        for (i, a) in self.axes.iter().enumerate() {
            a.galerkin_state(&mut q[i][..n], &mut qd[..n]);
        }
        let sign = self.params.gravity.axis_sign();
        let mut w = 0.0;
        let mut prev_x = 0.0;
        let mut prev_s = 0.0;
        for (p, &s) in self.center_s.iter().enumerate() {
            let row = &self.center_phi[p * n..(p + 1) * n];
            let drow = &self.center_d1[p * n..(p + 1) * n];
            let mut pos = [0.0; 2];
            let mut slope_sq = 0.0;
            for (ai, qa) in q.iter().enumerate().take(self.axes.len()) {
                let (mut u, mut du) = (0.0, 0.0);
                for r in 0..n {
                    u += row[r] * qa[r];
                    du += drow[r] * qa[r];
                }
                pos[ai] = u;
                slope_sq += du * du;
            }
            if p > 0 {
                w -= 0.25 * (slope_sq + prev_x) * (s - prev_s);
            }
            prev_x = slope_sq;
            prev_s = s;
            let axial = if self.params.kind == ModelKind::Spatial {
                w
            } else {
                0.0
            };
            out.push([pos[0], pos[1], sign * (s + axial)]);
        }
    }
}

fn build_nonlinear(
    params: &ModelParams,
    g: &Galerkin,
    axes: &[LinearAxis],
    notes: &mut Vec<String>,
) -> Result<Nonlinear, ModelError> {
    let b = &params.beam;
    let m = params.nonlinear_modes.min(b.modes).min(MAX_NL_MODES);
    let ratio = (b.ei_x_n_m2 / b.ei_y_n_m2).max(b.ei_y_n_m2 / b.ei_x_n_m2);
    let (coupling, axis_a, axis_b, ei) = if ratio > STRIP_EI_RATIO {
        let weak = if b.ei_x_n_m2 <= b.ei_y_n_m2 { 0 } else { 1 };
        notes.push(format!(
            "strip section (EI ratio {ratio:.0} > {STRIP_EI_RATIO}): cubic terms on the weak direction only, \
             the stiff direction stays linear (torsion is not modelled)"
        ));
        (
            Coupling::PlanarWeak,
            weak,
            None,
            [b.ei_x_n_m2, b.ei_y_n_m2][weak],
        )
    } else {
        if ratio > 1.0 + 1e-12 {
            notes.push(format!(
                "unequal rigidities (ratio {ratio:.3}): cubic curvature terms use the mean EI; the V_Δ correction is neglected"
            ));
        }
        (
            Coupling::Spatial,
            0,
            Some(1),
            0.5 * (b.ei_x_n_m2 + b.ei_y_n_m2),
        )
    };
    let tensors = CubicTensors::new(g, m);
    // subspace block of M₀⁻¹ = ΦΦᵀ
    let minv = |ai: usize| -> Vec<f64> {
        let mut out = vec![0.0; m * m];
        if let Some(LinearAxis {
            core: Core::Modal(c),
            ..
        }) = axes.get(ai)
        {
            for i in 0..m {
                for j in 0..m {
                    out[i * m + j] = (0..c.eta.len())
                        .map(|r| c.shapes[(i, r)] * c.shapes[(j, r)])
                        .sum();
                }
            }
        }
        out
    };
    let ma = minv(axis_a);
    let mb = axis_b.map(minv).unwrap_or_else(|| vec![0.0; m * m]);
    let n = b.modes;
    Ok(Nonlinear {
        terms: CubicTerms::new(tensors, ei, coupling, &ma, &mb),
        axis_a,
        axis_b,
        p_now: [vec![0.0; n], vec![0.0; n]],
        p_pred: [vec![0.0; n], vec![0.0; n]],
        saved_eta: [vec![0.0; n], vec![0.0; n]],
        saved_eta_dot: [vec![0.0; n], vec![0.0; n]],
    })
}
