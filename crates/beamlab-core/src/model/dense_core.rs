//! The dense core of a force-driven direction: hub and beam in balanced
//! free-hub modal coordinates, the controller folded in (or sampled and
//! held), and a controller's own states (PPF's filter, an observer) beside
//! the plant's in one first-order system, propagated exactly: as 2×2 blocks
//! in the system's real eigenbasis (`block_propagator`) where that basis is
//! sound, else in full (`propagator::DensePropagator`). A step reads only
//! what it needs of the state (`step_row`: the force, the hub, the tip, the
//! damped rates) through one product (`readout`); y and ẏ in full are read
//! on demand, for the outputs.

use nalgebra::{DMatrix, DVector};
use rand::rngs::Xoshiro256PlusPlus as NoiseRng;
use rand::{RngExt, SeedableRng};
use rand_distr::StandardNormal;

use super::axis_input::AxisInput;
use super::block_propagator::BlockPropagator;
use super::controller::Dynamics;
use super::error::ModelError;
use super::feedback::LoopMatrices;
use super::galerkin::Galerkin;
use super::modal::generalized_symmetric_eigen;
use super::modes::MAX_MODES;
use super::propagator::DensePropagator;
use super::readout::{LANES, Readout};
use super::step_rows::{StepRows, step_row};

/// How the state advances over a step.
#[derive(Debug, Clone)]
pub(super) enum Transition {
    /// e^{A dt} in full, on the balanced state (a defective or badly
    /// conditioned loop, such as a free hub's double pole at zero).
    Dense(DensePropagator),
    /// e^{A dt} as 2×2 blocks in A's real eigenbasis, on w with z = V w.
    Blocks(BlockPropagator),
}

/// The most values a [`Readout`] of y and ẏ gives: 2 (MAX_MODES + 1),
/// rounded up to whole blocks.
pub(super) const MAX_PHYSICAL: usize = (2 * (MAX_MODES + 1)).div_ceil(LANES) * LANES;

/// A force-driven hub with its beam, in balanced free-hub modal coordinates.
#[derive(Debug, Clone)]
pub struct DenseCore {
    /// Φ_f for y = [h, q]: y = Φ_f η.
    pub(super) shapes: DMatrix<f64>,
    /// Velocity scale s_r of the balanced state [η, η̇/s].
    pub(super) scale: Vec<f64>,
    pub(super) prop: Transition,
    /// The command's gains [on r, on ṙ] (`LoopMatrices::reference_gain`).
    pub(super) reference_gain: [f64; 2],
    /// The controller's own states (PPF's filter, an observer), after the
    /// plant's in the balanced state.
    pub(super) own: Option<Own>,
    /// A controller evaluated at each step's start, held over the step and
    /// clamped to the actuator's limit (`hub.max_force`), instead of folded in.
    pub(super) sampled: Option<Sampled>,
    /// The propagated state: the balanced one z = [η, η̇/s, ξ], or its modal
    /// coordinates w (z = V w) under `Transition::Blocks`.
    pub(super) z: DVector<f64>,
    /// The next step's, so a step allocates nothing.
    pub(super) z_next: DVector<f64>,
    /// y and ẏ from the propagated state, read on demand.
    pub(super) physical: Readout,
    /// The values each step reads (`step_row`)...
    pub(super) step_rows: Readout,
    /// ...and their reading at the state now (padded to whole blocks).
    pub(super) now: Vec<f64>,
    /// Full mass matrix [[J, Eᵀ], [E, M_qq]].
    pub(super) mass_full: DMatrix<f64>,
    /// The propagated state's jump per N·s of a knock at the tip: the
    /// balanced velocities jump by Φᵀ [1, φ(L)] (Φ is M-orthonormal, so
    /// Φ⁻¹ M⁻¹ = Φᵀ), over the velocity scale. Made once, so a knock
    /// allocates nothing.
    pub(super) knock_step: DVector<f64>,
    /// The propagated state's response over one step to a unit force at the
    /// tip held over it: ∫₀^dt e^{As} ds b_tip, b_tip's velocity rows being
    /// the knock's (a knock is a tip force's impulse).
    pub(super) tip_force_step: DVector<f64>,
    /// Λ of the beam's own damping C_qq = U Λ Uᵀ (without feedback): the
    /// power it dissipates is Σ λᵢ dᵢ², d being `step_row::DAMPING`'s rows.
    pub(super) damping_weights: Vec<f64>,
    /// Flexible stiffness K_qq.
    pub(super) stiffness_qq: DMatrix<f64>,
    pub(super) n: usize,
}

/// A sampled, saturating controller: its gains (as in `LoopMatrices`), the
/// limit, and the force it holds over the current step.
#[derive(Debug, Clone)]
pub(super) struct Sampled {
    pub(super) position_gain: DVector<f64>,
    pub(super) rate_gain: DVector<f64>,
    /// The limit (N; infinite without one).
    pub(super) max_force_n: f64,
    /// Steps between two updates of the force.
    pub(super) every: u32,
    /// Steps until the next update (0: at this step's start).
    pub(super) countdown: u32,
    pub(super) held_n: f64,
    /// The held force was clamped.
    pub(super) at_limit: bool,
}

/// A controller's own states in the dense core: their gain on the force,
/// how they start, and the measurement noise the run adds to them.
#[derive(Debug, Clone)]
pub(super) struct Own {
    /// k_ξ: the force is … − k_ξᵀ ξ.
    pub(super) gain: DVector<f64>,
    /// Where ξ starts in the balanced state (2nf).
    pub(super) offset: usize,
    /// ξ starts at the plant's state (an observer), else at zero.
    pub(super) starts_at_state: bool,
    /// Γ: the propagated state's response over one step to each sensor's
    /// noise held over it, ∫₀^dt e^{As} ds [0; N] (in w under blocks).
    pub(super) noise_step: DMatrix<f64>,
    /// Each sensor's noise rms per step (density / √dt).
    pub(super) noise_rms: Vec<f64>,
    pub(super) seed: u64,
    pub(super) rng: NoiseRng,
}

impl Own {
    fn new(dy: &Dynamics, a: &DMatrix<f64>, dt_s: f64) -> Self {
        let dim = a.nrows();
        let m = dy.len();
        let sensors = dy.noise_density.len();
        let noise_step = if sensors == 0 {
            DMatrix::zeros(dim, 0)
        } else {
            // ∫₀^dt e^{As} ds B_n from exp([[A dt, B_n dt], [0, 0]])
            let mut block = DMatrix::zeros(dim + sensors, dim + sensors);
            block.view_mut((0, 0), (dim, dim)).copy_from(&(a * dt_s));
            block
                .view_mut((dim - m, dim), (m, sensors))
                .copy_from(&(dy.noise_input.columns(0, sensors) * dt_s));
            block.exp().view((0, dim), (dim, sensors)).into_owned()
        };
        Self {
            gain: dy.gain.clone(),
            offset: dim - m,
            starts_at_state: dy.starts_at_state,
            noise_step,
            noise_rms: dy.noise_density.iter().map(|d| d / dt_s.sqrt()).collect(),
            seed: dy.seed,
            rng: NoiseRng::seed_from_u64(dy.seed),
        }
    }
}

/// A controller that is sampled rather than folded in: its limit and how
/// many steps it holds each force (`hub.max_force`, `hub.control_rate`).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sampling {
    /// The actuator's limit (N).
    pub max_force_n: Option<f64>,
    /// Steps between updates (None: continuous unless limited, then 1).
    pub every_steps: Option<u32>,
}

/// The first-order plant ż = A z + b f in the balanced modal state
/// z = [η, η̇/s] of the basis Φ (y = Φη), for stiffness K and damping C
/// (the feedback folded into both).
fn balanced(
    phi: &DMatrix<f64>,
    scale: &[f64],
    k_full: &DMatrix<f64>,
    c_full: &DMatrix<f64>,
) -> (DMatrix<f64>, DVector<f64>) {
    let nf = phi.nrows();
    let d = phi.transpose() * c_full * phi;
    let kt = phi.transpose() * k_full * phi;
    let bin = phi.row(0).transpose();
    let mut a = DMatrix::zeros(2 * nf, 2 * nf);
    let mut b = DVector::zeros(2 * nf);
    for r in 0..nf {
        a[(r, nf + r)] = scale[r];
        for s in 0..nf {
            a[(nf + r, s)] = -kt[(r, s)] / scale[r];
            a[(nf + r, nf + s)] = -d[(r, s)] * scale[s] / scale[r];
        }
        b[nf + r] = bin[r] / scale[r];
    }
    (a, b)
}

/// T with [y; ẏ] = T z: y = Φη, ẏ = Φ(s∘z₂), zero on a controller's own
/// states (2nf × dim).
fn physical(phi: &DMatrix<f64>, scale: &[f64], dim: usize) -> DMatrix<f64> {
    let nf = phi.nrows();
    let mut t = DMatrix::zeros(2 * nf, dim);
    t.view_mut((0, 0), (nf, nf)).copy_from(phi);
    for r in 0..nf {
        for i in 0..nf {
            t[(nf + i, nf + r)] = phi[(i, r)] * scale[r];
        }
    }
    t
}

/// The balanced plant (a, b) with a controller's own states after its
/// own, coupled through the physical state x = T z (y = Φη, ẏ = Φ(s∘z₂)).
fn with_controller_states(
    dy: &Dynamics,
    (a, b): (&DMatrix<f64>, &DVector<f64>),
    (phi, scale): (&DMatrix<f64>, &[f64]),
    static_gain: &DVector<f64>,
) -> (DMatrix<f64>, DVector<f64>) {
    let nf = phi.nrows();
    let t = physical(phi, scale, 2 * nf);
    let (mut aa, bb) = dy.closed_loop(a, b, &DVector::zeros(2 * nf));
    let coupling = (&dy.g - &dy.h * static_gain.transpose()) * &t;
    aa.view_mut((2 * nf, 0), (dy.len(), 2 * nf))
        .copy_from(&coupling);
    (aa, bb)
}

impl DenseCore {
    /// The core of a force-driven direction with stiffness `k`: `looped` is
    /// its loop (`feedback::direction_loop`), `plant` the same without
    /// feedback, propagated instead when the controller is sampled.
    pub(super) fn new(
        g: &Galerkin,
        k: &DMatrix<f64>,
        looped: LoopMatrices,
        plant: LoopMatrices,
        sampling: Sampling,
        dt_s: f64,
    ) -> Result<Self, ModelError> {
        let n = g.n();
        let nf = n + 1;
        let (loop_m, sampled) = choose_loop(looped, plant, sampling)?;
        let reference_gain = loop_m.reference_gain;
        let static_gain = loop_m.static_gain();
        let (m_full, k_full, c_full, c_qq) = (
            loop_m.mass,
            loop_m.stiffness,
            loop_m.damping,
            loop_m.damping_qq,
        );
        // the basis: the modes of the stiffness's symmetric part (feedback
        // on q, as LQR's, makes row 0 of K unsymmetric); K and C are then
        // both taken in it in full
        let k_sym = (&k_full + k_full.transpose()) * 0.5;
        let (lam, phi) = generalized_symmetric_eigen(&k_sym, &m_full)?;
        let omega: Vec<f64> = lam.iter().map(|&l| l.max(0.0).sqrt()).collect();
        let scale: Vec<f64> = omega.iter().map(|&w| w.max(1.0)).collect();
        let (mut a, mut b) = balanced(&phi, &scale, &k_full, &c_full);
        let mut own = match &loop_m.dynamics {
            None => None,
            Some(dy) => {
                (a, b) = with_controller_states(dy, (&a, &b), (&phi, &scale), &static_gain);
                Some(Own::new(dy, &a, dt_s))
            }
        };
        let dim = a.nrows();
        // y and ẏ on the balanced state, and what a step reads of them
        let mut physical_rows = physical(&phi, &scale, dim);
        let damping = c_qq.clone().symmetric_eigen();
        let damping_weights = damping.eigenvalues.as_slice().to_vec();
        let rows = StepRows {
            tip: &g.tip,
            static_gain: &static_gain,
            own: own.as_ref().map(|o| (o.offset, &o.gain)),
            damping_axes: &damping.eigenvectors,
        };
        let mut rows = rows.on(&physical_rows);
        let mut tip_load = DVector::zeros(nf);
        tip_load[0] = 1.0;
        tip_load.rows_mut(1, n).copy_from(&g.tip);
        let knock_eta_dot = phi.transpose() * tip_load;
        let mut knock_step = DVector::zeros(dim);
        for r in 0..nf {
            knock_step[nf + r] = knock_eta_dot[r] / scale[r];
        }
        let mut tip_force_step = DensePropagator::new(&a, &knock_step, dt_s).g0;
        let dense = DensePropagator::new(&a, &b, dt_s);
        let prop = match BlockPropagator::try_new(&a, &dense) {
            Some(blocks) => {
                let (v, v_inv) = (&blocks.to_state, &blocks.from_state);
                rows *= v;
                physical_rows *= v;
                knock_step = v_inv * knock_step;
                tip_force_step = v_inv * tip_force_step;
                if let Some(o) = own.as_mut() {
                    o.noise_step = v_inv * &o.noise_step;
                }
                Transition::Blocks(blocks)
            }
            None => Transition::Dense(dense),
        };
        let state_len = match &prop {
            Transition::Dense(_) => dim,
            Transition::Blocks(b) => b.state_len(),
        };
        let step_rows = Readout::new(&rows);
        Ok(Self {
            shapes: phi,
            scale,
            prop,
            reference_gain,
            own,
            sampled,
            z: DVector::zeros(state_len),
            z_next: DVector::zeros(state_len),
            physical: Readout::new(&physical_rows),
            now: vec![0.0; step_rows.len()],
            step_rows,
            mass_full: m_full,
            knock_step,
            tip_force_step,
            damping_weights,
            stiffness_qq: k.clone(),
            n,
        })
    }

    /// Hub force from the controller and the external force at the state
    /// y = [h, q], ẏ and the input: f = f_ext + g_y[0] r + g_ẏ[0] ṙ − g_yᵀy − g_ẏᵀẏ
    /// − k_ξᵀξ (a sampled controller: the force it holds).
    pub(super) fn hub_force(&self, input: &AxisInput) -> f64 {
        if let Some(s) = &self.sampled {
            return input.force_n + s.held_n;
        }
        self.input(input) - self.now[step_row::FORCE]
    }

    /// A sampled controller's force now, clamped; and whether it was.
    pub(super) fn sampled_force(&self, s: &Sampled, input: &AxisInput) -> (f64, bool) {
        let nf = self.n + 1;
        let mut x = [0.0; MAX_PHYSICAL];
        self.physical_into(&mut x);
        let (y, y_dot) = (&x[..nf], &x[nf..2 * nf]);
        let dot =
            |g: &DVector<f64>, v: &[f64]| -> f64 { g.iter().zip(v).map(|(a, b)| a * b).sum() };
        let f = s.position_gain[0] * input.pos_m + s.rate_gain[0] * input.vel_m_s
            - dot(&s.position_gain, y)
            - dot(&s.rate_gain, y_dot);
        let clamped = f.clamp(-s.max_force_n, s.max_force_n);
        (clamped, clamped != f)
    }

    /// [y, ẏ] (y = [h, q]) into `out`: 2 (n + 1) values, then padding.
    pub(super) fn physical_into(&self, out: &mut [f64; MAX_PHYSICAL]) {
        self.physical
            .read(self.z.as_slice(), &mut out[..self.physical.len()]);
    }

    /// The scalar FOH input u = f_ext + g_y[0]·r + g_ẏ[0]·ṙ of the dense
    /// core (the feedback terms are in its matrices).
    pub(super) fn input(&self, input: &AxisInput) -> f64 {
        input.force_n
            + self.reference_gain[0] * input.pos_m
            + self.reference_gain[1] * input.vel_m_s
    }

    /// The balanced state z = [η, η̇/s, ξ] (allocates; for resets and reads
    /// between runs, not for steps).
    fn balanced_state(&self) -> DVector<f64> {
        match &self.prop {
            Transition::Dense(_) => self.z.clone(),
            Transition::Blocks(b) => &b.to_state * &self.z,
        }
    }

    /// The length of the balanced state (the plant's and the controller's).
    fn balanced_len(&self) -> usize {
        match &self.prop {
            Transition::Dense(_) => self.z.len(),
            Transition::Blocks(b) => b.to_state.nrows(),
        }
    }

    /// Takes the balanced state `zb` and reads y and ẏ from it.
    fn set_balanced_state(&mut self, zb: DVector<f64>) {
        self.z = match &self.prop {
            Transition::Dense(_) => zb,
            Transition::Blocks(b) => &b.from_state * zb,
        };
        self.read_out();
    }

    /// Starts from rest with the hub at `input`'s position and velocity;
    /// an observer knows where it starts (the beam at rest, the hub where
    /// it is), PPF's filter starts at zero.
    pub(super) fn reset(&mut self, input: &AxisInput) {
        if let Some(s) = self.sampled.as_mut() {
            s.held_n = 0.0;
            s.countdown = 0;
            s.at_limit = false;
        }
        let nf = self.n + 1;
        let mut y = DVector::zeros(2 * nf);
        y[0] = input.pos_m;
        y[nf] = input.vel_m_s;
        let mut zb = DVector::zeros(self.balanced_len());
        zb.rows_mut(0, 2 * nf)
            .copy_from(&self.plant_from_physical(&y));
        if let Some(o) = self.own.as_mut() {
            if o.starts_at_state {
                zb.rows_mut(o.offset, 2 * nf).copy_from(&y);
            }
            o.rng = NoiseRng::seed_from_u64(o.seed);
        }
        self.set_balanced_state(zb);
    }

    /// Sets the beam's Galerkin coordinates q and q̇ (the hub and any
    /// controller states kept).
    pub(super) fn set_beam_state(&mut self, q: &DVector<f64>, q_dot: &DVector<f64>) {
        let n = self.n;
        let mut x = [0.0; MAX_PHYSICAL];
        self.physical_into(&mut x);
        let mut y = DVector::from_column_slice(&x[..2 * (n + 1)]);
        y.rows_mut(1, n).copy_from(q);
        y.rows_mut(n + 2, n).copy_from(q_dot);
        let mut zb = self.balanced_state();
        zb.rows_mut(0, 2 * (n + 1))
            .copy_from(&self.plant_from_physical(&y));
        self.set_balanced_state(zb);
    }

    /// The plant's balanced state [η, η̇/s] for the physical [y, ẏ]
    /// (η = Φ⁻¹ y; Φ is small, inverted on demand at reset / set-state time).
    fn plant_from_physical(&self, y: &DVector<f64>) -> DVector<f64> {
        let nf = self.n + 1;
        let inv = self
            .shapes
            .clone()
            .try_inverse()
            .unwrap_or_else(|| self.shapes.transpose());
        let eta = &inv * y.rows(0, nf);
        let eta_dot = &inv * y.rows(nf, nf);
        DVector::from_fn(2 * nf, |r, _| {
            if r < nf {
                eta[r]
            } else {
                eta_dot[r - nf] / self.scale[r - nf]
            }
        })
    }

    /// A knock of `p_n_s` (N·s) at the tip.
    pub(super) fn knock(&mut self, p_n_s: f64) {
        self.z.axpy(p_n_s, &self.knock_step, 1.0);
        self.read_out();
    }

    /// One step with the FOH input from `u0` to `u1`, a tip force held over
    /// it and, with an observer that has them, the sensors' noise.
    pub(super) fn advance(&mut self, u0: f64, u1: f64, tip_force_n: f64) {
        match &self.prop {
            Transition::Dense(p) => p.step_into(&self.z, u0, u1, &mut self.z_next),
            Transition::Blocks(p) => {
                p.step_into(self.z.as_slice(), u0, u1, self.z_next.as_mut_slice())
            }
        }
        if tip_force_n != 0.0 {
            self.z_next.axpy(tip_force_n, &self.tip_force_step, 1.0);
        }
        std::mem::swap(&mut self.z, &mut self.z_next);
        if let Some(o) = self.own.as_mut() {
            // the sensors' noise, held over the step
            for j in 0..o.noise_rms.len() {
                let v: f64 = o.rng.sample(StandardNormal);
                self.z
                    .axpy(v * o.noise_rms[j], &o.noise_step.column(j), 1.0);
            }
        }
        self.read_out();
    }

    /// The controller's own states ξ (an observer's estimate, PPF's filter);
    /// empty without.
    pub(super) fn controller_state(&self) -> Vec<f64> {
        match &self.own {
            Some(o) => self.balanced_state().as_slice()[o.offset..].to_vec(),
            None => Vec::new(),
        }
    }

    /// The values each step reads (`step_row`), from the propagated state.
    fn read_out(&mut self) {
        self.step_rows.read(self.z.as_slice(), &mut self.now);
    }

    /// The power the beam's own damping dissipates now (W): q̇ᵀ C_qq q̇.
    pub(super) fn dissipation_w(&self) -> f64 {
        let d = &self.now[step_row::DAMPING..step_row::DAMPING + self.n];
        self.damping_weights
            .iter()
            .zip(d)
            .map(|(l, d)| l * d * d)
            .sum()
    }
}

/// The loop the core propagates, and the sampled controller beside it: a
/// saturating or sampled servo cannot be folded in (it is not linear), so
/// the plant alone is propagated and the servo evaluated at each step.
fn choose_loop(
    looped: LoopMatrices,
    plant: LoopMatrices,
    sampling: Sampling,
) -> Result<(LoopMatrices, Option<Sampled>), ModelError> {
    let is_sampled = sampling.max_force_n.is_some() || sampling.every_steps.is_some();
    let has_servo = looped.reference_gain != [0.0, 0.0] || looped.lqr.is_some();
    if !(is_sampled && has_servo) {
        return Ok((looped, None));
    }
    if looped.dynamics.is_some() {
        return Err(ModelError::Numerical(
            "a sampled or limited controller is modelled for pd, pd+srf and lqr on the true state; ppf and an observer run continuous (drop the force limit and the control rate)".into(),
        ));
    }
    let s = Sampled {
        position_gain: looped.position_gain.clone(),
        rate_gain: looped.rate_gain.clone(),
        max_force_n: sampling.max_force_n.unwrap_or(f64::INFINITY),
        every: sampling.every_steps.unwrap_or(1).max(1),
        countdown: 0,
        held_n: 0.0,
        at_limit: false,
    };
    Ok((plant, Some(s)))
}

/// Steps per update of a controller at `rate_hz` (a whole number of steps
/// of `dt_s`, within 1e-6 of one), None without a rate.
pub fn control_steps(rate_hz: Option<f64>, dt_s: f64) -> Result<Option<u32>, ModelError> {
    let Some(rate) = rate_hz else {
        return Ok(None);
    };
    let steps = 1.0 / (rate * dt_s);
    let whole = steps.round();
    let ok = rate.is_finite() && rate > 0.0 && (1.0..=1e6).contains(&whole);
    if ok && (steps - whole).abs() < 1e-6 * whole {
        Ok(Some(whole as u32))
    } else {
        Err(ModelError::OutOfRange {
            param: super::param::Param::ControlRate,
            value: rate.to_string(),
            allowed: format!(
                "a rate in Hz whose period is a whole number of steps of the time step, {dt_s} s (at most {} Hz)",
                1.0 / dt_s
            ),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::Transition;
    use crate::model::beam_model::BeamModel;
    use crate::model::linear_axis::Core;

    /// The shipped feedback scenes step in blocks, and a free hub (a double
    /// pole at zero, no eigenbasis) keeps the full transition.
    #[test]
    fn the_feedback_scenes_step_in_blocks_and_a_free_hub_does_not() {
        let kind = |path: &str| {
            let scene = crate::scene::load(std::path::Path::new(path), &[]).unwrap();
            let model = BeamModel::new(&scene.params, scene.dt_s).unwrap();
            match &model.axes[0].core {
                Core::Dense(c) => matches!(c.prop, Transition::Blocks(_)),
                Core::Modal(_) => panic!("{path}: a force-driven hub has a dense core"),
            }
        };
        for s in ["pd", "srf", "ppf", "lqr", "mismatch"] {
            let path = format!("{}/scenes/feedback-{s}.toml", crate::REPO_DIR);
            assert!(kind(&path), "{path} steps the full matrix");
        }
        let mut p = crate::model::ModelParams::p0_planar();
        p.hub.drive = crate::model::Drive::Force { servo: None };
        let free = BeamModel::new(&p, 1e-3).unwrap();
        assert!(matches!(
            &free.axes[0].core,
            Core::Dense(c) if matches!(c.prop, Transition::Dense(_))
        ));
    }
}
