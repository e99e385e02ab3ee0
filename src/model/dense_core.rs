//! The dense core of a force-driven direction: hub and beam in balanced
//! free-hub modal coordinates, the controller folded in (or sampled and
//! held), and a controller's own states (PPF's filter, an observer) beside
//! the plant's in one first-order system, propagated exactly
//! (`propagator::DensePropagator`).

use nalgebra::{DMatrix, DVector};
use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus as NoiseRng;

use super::axis_input::AxisInput;
use super::controller::Dynamics;
use super::error::ModelError;
use super::feedback::LoopMatrices;
use super::galerkin::Galerkin;
use super::modal::generalized_symmetric_eigen;
use super::propagator::DensePropagator;

/// A force-driven hub with its beam, in balanced free-hub modal coordinates.
#[derive(Debug, Clone)]
pub struct DenseCore {
    /// Φ_f for y = [h, q]: y = Φ_f η.
    pub(super) shapes: DMatrix<f64>,
    /// Velocity scale s_r of the balanced state [η, η̇/s].
    pub(super) scale: Vec<f64>,
    pub(super) prop: DensePropagator,
    /// The controller's gains on y = [h, q] and on ẏ (`feedback::LoopMatrices`),
    /// folded into the propagator (zero here when `sampled`).
    pub(super) position_gain: DVector<f64>,
    pub(super) rate_gain: DVector<f64>,
    /// The command's gains [on r, on ṙ] (`LoopMatrices::reference_gain`).
    pub(super) reference_gain: [f64; 2],
    /// The controller's own states (PPF's filter, an observer), after the
    /// plant's in `z`.
    pub(super) own: Option<Own>,
    /// A controller evaluated at each step's start, held over the step and
    /// clamped to the actuator's limit (`hub.max_force`), instead of folded in.
    pub(super) sampled: Option<Sampled>,
    /// Balanced state.
    pub(super) z: DVector<f64>,
    /// The next step's, so a step allocates nothing.
    pub(super) z_next: DVector<f64>,
    /// Full mass matrix [[J, Eᵀ], [E, M_qq]].
    pub(super) mass_full: DMatrix<f64>,
    /// The balanced velocities' jump per N·s of a knock at the tip: η̇ jumps
    /// by Φᵀ [1, φ(L)] (Φ is M-orthonormal, so Φ⁻¹ M⁻¹ = Φᵀ), over the
    /// velocity scale. Made once, so a knock allocates nothing.
    pub(super) knock_velocity: DVector<f64>,
    /// The whole state's response over one step to a unit force at the tip
    /// held over it: ∫₀^dt e^{As} ds b_tip, b_tip's velocity rows being
    /// `knock_velocity` (a knock is a tip force's impulse).
    pub(super) tip_force_step: DVector<f64>,
    /// Flexible damping matrix C_qq.
    pub(super) damping_qq: DMatrix<f64>,
    /// Flexible stiffness K_qq.
    pub(super) stiffness_qq: DMatrix<f64>,
    pub(super) y: DVector<f64>,
    pub(super) y_dot: DVector<f64>,
    /// A buffer of nf values (the scaled velocities), so a step allocates nothing.
    pub(super) work: DVector<f64>,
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
    /// Where ξ starts in `z` (2nf).
    pub(super) offset: usize,
    /// ξ starts at the plant's state (an observer), else at zero.
    pub(super) starts_at_state: bool,
    /// Γ: the whole state's response over one step to each sensor's noise
    /// held over it, ∫₀^dt e^{As} ds [0; N].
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

    /// k_ξᵀ ξ.
    fn force_term(&self, z: &DVector<f64>) -> f64 {
        self.gain.dot(&z.rows(self.offset, self.gain.len()))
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
        let is_sampled = sampling.max_force_n.is_some() || sampling.every_steps.is_some();
        let has_servo = looped.reference_gain != [0.0, 0.0] || looped.lqr.is_some();
        // a saturating servo cannot be folded in (it is not linear): the
        // plant alone is propagated, the servo evaluated at each step
        let (loop_m, sampled) = if is_sampled && has_servo {
            if looped.dynamics.is_some() {
                return Err(ModelError::Numerical(
                    "a sampled or limited controller is modelled for pd, pd+srf and lqr on the true state; ppf and an observer run continuous (drop hub.max_force and hub.control_rate)".into(),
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
            (plant, Some(s))
        } else {
            (looped, None)
        };
        let reference_gain = loop_m.reference_gain;
        let dynamics = loop_m.dynamics.clone();
        let static_gain = loop_m.static_gain();
        let (m_full, k_full, c_full, c_qq) = (
            loop_m.mass,
            loop_m.stiffness,
            loop_m.damping,
            loop_m.damping_qq,
        );
        let (position_gain, rate_gain) = (loop_m.position_gain, loop_m.rate_gain);
        // the basis: the modes of the stiffness's symmetric part (feedback
        // on q, as LQR's, makes row 0 of K unsymmetric); K and C are then
        // both taken in it in full
        let k_sym = (&k_full + k_full.transpose()) * 0.5;
        let (lam, phi) = generalized_symmetric_eigen(&k_sym, &m_full)?;
        let omega: Vec<f64> = lam.iter().map(|&l| l.max(0.0).sqrt()).collect();
        let scale: Vec<f64> = omega.iter().map(|&w| w.max(1.0)).collect();
        let (mut a, mut b) = balanced(&phi, &scale, &k_full, &c_full);
        let own = match &dynamics {
            None => None,
            Some(dy) => {
                (a, b) = with_controller_states(dy, (&a, &b), (&phi, &scale), &static_gain);
                Some(Own::new(dy, &a, dt_s))
            }
        };
        let prop = DensePropagator::new(&a, &b, dt_s);
        let mut tip_load = DVector::zeros(nf);
        tip_load[0] = 1.0;
        tip_load.rows_mut(1, n).copy_from(&g.tip);
        let knock_eta_dot = phi.transpose() * tip_load;
        let knock_velocity =
            DVector::from_iterator(nf, (0..nf).map(|r| knock_eta_dot[r] / scale[r]));
        let dim = a.nrows();
        let mut b_tip = DVector::zeros(dim);
        b_tip.rows_mut(nf, nf).copy_from(&knock_velocity);
        let tip_force_step = DensePropagator::new(&a, &b_tip, dt_s).g0;
        Ok(Self {
            shapes: phi,
            scale,
            prop,
            position_gain,
            rate_gain,
            reference_gain,
            own,
            sampled,
            z: DVector::zeros(dim),
            z_next: DVector::zeros(dim),
            mass_full: m_full,
            knock_velocity,
            tip_force_step,
            damping_qq: c_qq,
            stiffness_qq: k.clone(),
            y: DVector::zeros(nf),
            y_dot: DVector::zeros(nf),
            work: DVector::zeros(nf),
            n,
        })
    }

    /// Hub force from the controller and the external force at the state
    /// y = [h, q], ẏ and the input: f = f_ext + g_y[0] r + g_ẏ[0] ṙ − g_yᵀy − g_ẏᵀẏ
    /// (a sampled controller: the force it holds).
    pub(super) fn hub_force(&self, input: &AxisInput) -> f64 {
        if let Some(s) = &self.sampled {
            return input.force_n + s.held_n;
        }
        let own = self.own.as_ref().map_or(0.0, |o| o.force_term(&self.z));
        self.input(input) - self.position_gain.dot(&self.y) - self.rate_gain.dot(&self.y_dot) - own
    }

    /// A sampled controller's force now, clamped; and whether it was.
    pub(super) fn sampled_force(&self, s: &Sampled, input: &AxisInput) -> (f64, bool) {
        let f = s.position_gain[0] * input.pos_m + s.rate_gain[0] * input.vel_m_s
            - s.position_gain.dot(&self.y)
            - s.rate_gain.dot(&self.y_dot);
        let clamped = f.clamp(-s.max_force_n, s.max_force_n);
        (clamped, clamped != f)
    }

    /// The scalar FOH input u = f_ext + g_y[0]·r + g_ẏ[0]·ṙ of the dense
    /// core (the feedback terms are in its matrices).
    pub(super) fn input(&self, input: &AxisInput) -> f64 {
        input.force_n
            + self.reference_gain[0] * input.pos_m
            + self.reference_gain[1] * input.vel_m_s
    }

    pub(super) fn load_state_from_y(&mut self) {
        // η = Φ⁻¹ y; Φ is small, invert on demand (only at reset / set-state time).
        let inv = self
            .shapes
            .clone()
            .try_inverse()
            .unwrap_or_else(|| self.shapes.transpose());
        let eta = &inv * &self.y;
        let eta_dot = &inv * &self.y_dot;
        let nf = self.n + 1;
        for r in 0..nf {
            self.z[r] = eta[r];
            self.z[nf + r] = eta_dot[r] / self.scale[r];
        }
    }

    pub(super) fn store_y_from_state(&mut self) {
        let nf = self.n + 1;
        // y = Φ η and ẏ = Φ (s ∘ z₂), column by column (Φ is column-major)
        for r in 0..nf {
            self.work[r] = self.z[nf + r] * self.scale[r];
        }
        self.y.gemv(1.0, &self.shapes, &self.z.rows(0, nf), 0.0);
        self.y_dot.gemv(1.0, &self.shapes, &self.work, 0.0);
    }
}
