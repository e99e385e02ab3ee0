//! The force-driven hub in closed loop (docs/control.md): the second-
//! order matrices of hub and beam with the feedback folded in, and the
//! closed-loop poles they give.
//!
//! With y = [h, q], the plant is M ÿ + C ẏ + K y = [f, 0] (§1), and the
//! controllers here are linear in the state, so they move into C and K:
//!
//! - PD on the hub, f = k_p (r − h) + k_d (ṙ − ḣ): k_p into K₀₀, k_d into C₀₀
//!   (the command terms k_p r + k_d ṙ stay on the right-hand side);
//! - tip-rate feedback (strain-rate feedback from a tip sensor), f = … − g_v
//!   ẇ(L) with ẇ(L) = φ(L)ᵀ q̇: g_v φ(L)ᵀ into row 0 of C, which is no longer
//!   symmetric: the loop is not collocated, and a high gain pushes a higher
//!   mode unstable (spillover); from a root strain gauge, f = … − g_κ ẇ''(0),
//!   g_κ φ''(0)ᵀ likewise;
//!
//! The poles are the eigenvalues of the first-order form [[0, I], [−M⁻¹K,
//! −M⁻¹C]], reported as |λ|/2π and −Re λ/|λ|, each labelled "hub" (the one
//! nearest the servo's pole on a rigid beam) or as the next beam mode.

use nalgebra::{Complex, DMatrix, DVector};

use super::controller::{Dynamics, Kalman};
use super::error::ModelError;
use super::galerkin::Galerkin;
use super::modal::generalized_symmetric_eigen;
use super::params::{Damping, Drive, ModelParams, Servo};

/// The closed-loop second-order matrices of one force-driven direction.
#[derive(Debug, Clone)]
pub struct LoopMatrices {
    /// [[J, Eᵀ], [E, M_qq]].
    pub mass: DMatrix<f64>,
    /// The beam's damping C_qq (§8.2) with the feedback's rate terms.
    pub damping: DMatrix<f64>,
    /// [[k_p, 0], [0, K]] with the feedback's position terms.
    pub stiffness: DMatrix<f64>,
    /// The beam's own damping C_qq, without feedback (for the dissipation).
    pub damping_qq: DMatrix<f64>,
    /// The controller as f = g_y[0] r + g_ẏ[0] ṙ − g_yᵀ y − g_ẏᵀ ẏ (plus any
    /// external force): its gains on y = [h, q] (N/m)...
    pub position_gain: DVector<f64>,
    /// ...and on ẏ (N·s/m). Zero without a servo.
    pub rate_gain: DVector<f64>,
    /// The command's gains (N/m on r, N·s/m on ṙ): the servo's, or LQR's
    /// on the hub error and its rate (with an observer the state gains act
    /// on the estimate, in `dynamics`, and `position_gain` is zero).
    pub reference_gain: [f64; 2],
    /// The LQR design, when the controller is one.
    pub lqr: Option<super::lqr::Lqr>,
    /// The controller's own states (PPF's filter, an observer), if any.
    pub dynamics: Option<Dynamics>,
    /// The observer's design, when there is one.
    pub kalman: Option<Kalman>,
}

impl LoopMatrices {
    /// The closed loop as one first-order system ż = A z + B u_r on
    /// z = [y, ẏ] (and the controller's states after them).
    pub fn first_order(&self) -> Result<(DMatrix<f64>, DVector<f64>), ModelError> {
        let (a, b) = first_order(&self.mass, &self.damping, &self.stiffness)?;
        Ok(match &self.dynamics {
            None => (a, b),
            Some(d) => d.closed_loop(&a, &b, &self.static_gain()),
        })
    }

    /// k_x = [position_gain, rate_gain] on x = [y, ẏ].
    pub fn static_gain(&self) -> DVector<f64> {
        let nf = self.position_gain.len();
        let mut k = DVector::zeros(2 * nf);
        k.rows_mut(0, nf).copy_from(&self.position_gain);
        k.rows_mut(nf, nf).copy_from(&self.rate_gain);
        k
    }
}

/// A force-driven direction: how it is damped, its hub, its servo, and the
/// plant (without feedback) of the beam the controller is designed on when
/// that is not this one.
#[derive(Debug, Clone, Copy)]
pub struct ForceDrive<'a> {
    /// The beam's damping.
    pub damping: &'a Damping,
    /// The hub's moving mass (kg).
    pub hub_mass_kg: f64,
    /// The servo and its controller.
    pub servo: Option<Servo>,
    /// The design beam's plant, None to design on this one.
    pub design: Option<&'a LoopMatrices>,
}

/// Full (hub + beam) mass and stiffness matrices of the free-hub system.
pub fn free_hub_matrices(
    g: &Galerkin,
    k: &DMatrix<f64>,
    hub_mass_kg: f64,
) -> (DMatrix<f64>, DMatrix<f64>) {
    let n = g.n();
    let mut m = DMatrix::zeros(n + 1, n + 1);
    m[(0, 0)] = hub_mass_kg + g.linear_density_kg_m * g.length_m + g.tip_mass_kg;
    for i in 0..n {
        m[(0, i + 1)] = g.coupling[i];
        m[(i + 1, 0)] = g.coupling[i];
    }
    m.view_mut((1, 1), (n, n)).copy_from(&g.mass);
    let mut kf = DMatrix::zeros(n + 1, n + 1);
    kf.view_mut((1, 1), (n, n)).copy_from(k);
    (m, kf)
}

/// The beam's damping matrix C_qq = M V diag(2ζω) Vᵀ M from its clamped modes
/// (docs/physics.md §8.2).
pub fn clamped_damping(
    g: &Galerkin,
    k: &DMatrix<f64>,
    damping: &Damping,
) -> Result<DMatrix<f64>, ModelError> {
    let (lam, phi) = generalized_symmetric_eigen(k, &g.mass)?;
    let n = g.n();
    let diag = DMatrix::from_fn(n, n, |i, j| {
        if i == j {
            let w = lam[i].max(0.0).sqrt();
            2.0 * damping.ratio_for(i, w) * w
        } else {
            0.0
        }
    });
    let mphi = &g.mass * &phi;
    Ok(&mphi * diag * mphi.transpose())
}

/// The matrices of a force-driven direction with hub mass `hub_mass_kg` and
/// its servo (if any) folded in, designed on this beam.
pub fn loop_matrices(
    g: &Galerkin,
    k: &DMatrix<f64>,
    damping: &Damping,
    hub_mass_kg: f64,
    servo: Option<Servo>,
) -> Result<LoopMatrices, ModelError> {
    designed_loop(
        g,
        k,
        ForceDrive {
            damping,
            hub_mass_kg,
            servo,
            design: None,
        },
    )
}

/// The matrices of a force-driven direction `d` with its controller folded
/// in (its dynamic part beside them), designed on `d.design` if given.
pub fn designed_loop(
    g: &Galerkin,
    k: &DMatrix<f64>,
    d: ForceDrive,
) -> Result<LoopMatrices, ModelError> {
    let n = g.n();
    let nf = n + 1;
    let c_qq = clamped_damping(g, k, d.damping)?;
    let (mass, mut stiffness) = free_hub_matrices(g, k, d.hub_mass_kg);
    let mut c = DMatrix::zeros(nf, nf);
    c.view_mut((1, 1), (n, n)).copy_from(&c_qq);
    let mut position_gain = DVector::zeros(nf);
    let mut rate_gain = DVector::zeros(nf);
    let mut lqr = None;
    let mut dynamics = None;
    let mut kalman = None;
    if let Some(s) = d.servo {
        position_gain[0] = s.kp_n_per_m;
        rate_gain[0] = s.kd_n_s_per_m;
        for i in 0..n {
            let root_curvature = g.modes[i].eval(0.0, g.length_m).d2;
            rate_gain[i + 1] =
                s.tip_rate_gain_n_s_per_m * g.tip[i] + s.root_rate_gain_n_s_m * root_curvature;
        }
        if let Some(w) = s.lqr {
            // on the design beam's plant when it is not this one
            let (pm, pc, pk) = match d.design {
                Some(p) => (&p.mass, &p.damping, &p.stiffness),
                None => (&mass, &c, &stiffness),
            };
            let k_qq = pk.view((1, 1), (n, n)).into_owned();
            let r = regulator([pm, pc, pk], &k_qq, w, [&position_gain, &rate_gain])?;
            position_gain = r.gain.rows(0, nf).into_owned();
            rate_gain = r.gain.rows(nf, nf).into_owned();
            if let Some(o) = s.observer {
                let (a, b) = first_order(pm, pc, pk)?;
                let sensors = super::controller::sensors(g, o.sensor);
                let (dy, kf) = super::controller::observer(&a, &b, &sensors, o, &r.gain)?;
                dynamics = Some(dy);
                kalman = Some(kf);
            }
            lqr = Some(r);
        }
        if let Some(p) = s.ppf {
            dynamics = Some(super::controller::ppf(g, p));
        }
    }
    let reference_gain = [position_gain[0], rate_gain[0]];
    if dynamics
        .as_ref()
        .is_some_and(|d| d.states_of == super::controller::StatesOf::Observer)
    {
        // the state gains act on the estimate
        position_gain.fill(0.0);
        rate_gain.fill(0.0);
    }
    // f's feedback terms move to the left-hand side, into row 0
    for j in 0..nf {
        stiffness[(0, j)] += position_gain[j];
        c[(0, j)] += rate_gain[j];
    }
    Ok(LoopMatrices {
        mass,
        damping: c,
        stiffness,
        damping_qq: c_qq,
        position_gain,
        rate_gain,
        reference_gain,
        lqr,
        dynamics,
        kalman,
    })
}

/// The loop of direction `axis` ("x" or "y") of a force-driven scene with
/// the controller designed on `params.design_beam` when given, and the
/// plant without feedback; None for a position drive.
pub fn direction_loop(
    params: &ModelParams,
    g: &Galerkin,
    axis: &str,
) -> Result<Option<(LoopMatrices, LoopMatrices)>, ModelError> {
    let Drive::Force { servo } = params.hub.drive else {
        return Ok(None);
    };
    let pick = |b: &super::params::BeamParams| {
        if axis == "y" {
            b.ei_y_n_m2
        } else {
            b.ei_x_n_m2
        }
    };
    let hub_mass_kg = if axis == "y" {
        params.hub.mass_y_kg
    } else {
        params.hub.mass_x_kg
    };
    let k = g.stiffness(pick(&params.beam));
    let damping = &params.beam.damping;
    let plant = loop_matrices(g, &k, damping, hub_mass_kg, None)?;
    let design = match &params.design_beam {
        Some(b) if servo.is_some_and(|s| s.lqr.is_some()) => {
            let mut p = params.clone();
            p.beam = b.clone();
            // a mistune changes only the rigidities, which the matrices do
            // not hold: only another tip mass needs matrices of its own
            let own;
            let gd = if g.fits(&p) {
                g
            } else {
                own = Galerkin::of(&p);
                &own
            };
            Some(loop_matrices(
                gd,
                &gd.stiffness(pick(b)),
                damping,
                hub_mass_kg,
                None,
            )?)
        }
        _ => None,
    };
    let looped = designed_loop(
        g,
        &k,
        ForceDrive {
            damping,
            hub_mass_kg,
            servo,
            design: design.as_ref(),
        },
    )?;
    Ok(Some((looped, plant)))
}

/// The first-order plant ẋ = A x + B f of x = [y, ẏ] for second-order
/// matrices (M, C, K).
pub fn first_order(
    mass: &DMatrix<f64>,
    damping: &DMatrix<f64>,
    stiffness: &DMatrix<f64>,
) -> Result<(DMatrix<f64>, DVector<f64>), ModelError> {
    let nf = mass.nrows();
    let minv = mass
        .clone()
        .cholesky()
        .ok_or_else(|| {
            ModelError::Numerical("the hub and beam mass matrix is not positive definite".into())
        })?
        .inverse();
    let mut a = DMatrix::zeros(2 * nf, 2 * nf);
    a.view_mut((0, nf), (nf, nf)).fill_with_identity();
    a.view_mut((nf, 0), (nf, nf))
        .copy_from(&(-&minv * stiffness));
    a.view_mut((nf, nf), (nf, nf))
        .copy_from(&(-&minv * damping));
    let mut b = DVector::zeros(2 * nf);
    b.rows_mut(nf, nf).copy_from(&minv.column(0));
    Ok((a, b))
}

/// Q of an LQR design on x = [h, q, ḣ, q̇]: the hub's error, and twice the
/// beam's strain and relative kinetic energy (qᵀKq + q̇ᵀM_qq q̇).
fn state_weights(
    mass: &DMatrix<f64>,
    k_qq: &DMatrix<f64>,
    w: super::params::LqrWeights,
) -> DMatrix<f64> {
    let nf = mass.nrows();
    let n = nf - 1;
    let mut q = DMatrix::zeros(2 * nf, 2 * nf);
    q[(0, 0)] = w.hub_per_m2;
    q.view_mut((1, 1), (n, n)).copy_from(&(k_qq * w.beam_per_j));
    let m_qq = mass.view((1, 1), (n, n)).into_owned();
    q.view_mut((nf + 1, nf + 1), (n, n))
        .copy_from(&(m_qq * w.beam_per_j));
    q
}

/// The LQR design on the plant (M, C, K without feedback) with the weights
/// `w`, started from the servo's gains.
fn regulator(
    plant: [&DMatrix<f64>; 3],
    k_qq: &DMatrix<f64>,
    w: super::params::LqrWeights,
    start: [&DVector<f64>; 2],
) -> Result<super::lqr::Lqr, ModelError> {
    let [mass, damping, stiffness] = plant;
    let nf = mass.nrows();
    let (a, b) = first_order(mass, damping, stiffness)?;
    let q = state_weights(mass, k_qq, w);
    let mut k0 = DVector::zeros(2 * nf);
    k0.rows_mut(0, nf).copy_from(start[0]);
    k0.rows_mut(nf, nf).copy_from(start[1]);
    super::lqr::design(&a, &b, &q, w.force_per_n2, &k0)
}

/// An LQR direction's problem and design, for checking it: the plant
/// (A, B), the weights Q and R, and the design; None without LQR.
pub type LqrProblem = (
    DMatrix<f64>,
    DVector<f64>,
    DMatrix<f64>,
    f64,
    super::lqr::Lqr,
);

/// The LQR problem of a force-driven direction (see [`LqrProblem`]).
pub fn lqr_problem(
    g: &Galerkin,
    k: &DMatrix<f64>,
    damping: &Damping,
    hub_mass_kg: f64,
    servo: Servo,
) -> Result<Option<LqrProblem>, ModelError> {
    let Some(w) = servo.lqr else {
        return Ok(None);
    };
    let plant = loop_matrices(g, k, damping, hub_mass_kg, None)?;
    let looped = loop_matrices(g, k, damping, hub_mass_kg, Some(servo))?;
    let (a, b) = first_order(&plant.mass, &plant.damping, &plant.stiffness)?;
    let q = state_weights(&plant.mass, k, w);
    Ok(looped.lqr.map(|d| (a, b, q, w.force_per_n2, d)))
}

/// One closed-loop pole.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Pole {
    /// "x" or "y".
    pub axis: &'static str,
    /// |λ| / 2π (Hz).
    pub freq_hz: f64,
    /// −Re λ / |λ|: negative when the pole is unstable.
    pub damping_ratio: f64,
    /// "hub", "mode k" (the k-th oscillating beam pole by frequency),
    /// "observer" or "filter" (the controller's own states), or "real" (an
    /// overdamped pole).
    pub label: String,
}

impl Pole {
    /// Re λ > 0: the loop grows at this pole.
    pub fn unstable(&self) -> bool {
        self.damping_ratio < 0.0
    }
}

/// The closed-loop poles of a force-driven scene with a servo, per direction,
/// sorted by frequency (one of each conjugate pair); None for a position
/// drive or a hub with no servo (no loop is closed).
pub fn closed_loop_poles(params: &ModelParams) -> Result<Option<Vec<Pole>>, ModelError> {
    params.validate()?;
    let Drive::Force { servo: Some(_) } = params.hub.drive else {
        return Ok(None);
    };
    closed_loop_poles_on(params, &Galerkin::of(params))
}

/// As [`closed_loop_poles`], on matrices already built for this beam (`g`
/// must [`Galerkin::fits`] `params`).
pub fn closed_loop_poles_on(
    params: &ModelParams,
    g: &Galerkin,
) -> Result<Option<Vec<Pole>>, ModelError> {
    params.validate()?;
    let Drive::Force { servo: Some(_) } = params.hub.drive else {
        return Ok(None);
    };
    debug_assert!(g.fits(params), "matrices of another beam");
    let mut out = Vec::new();
    for (axis, _, _) in params.directions() {
        if let Some((m, _)) = direction_loop(params, g, axis)? {
            out.extend(axis_poles(axis, &m)?);
        }
    }
    out.sort_by(|p, q| p.freq_hz.total_cmp(&q.freq_hz));
    Ok(Some(out))
}

/// The poles of one direction, labelled: a controller's own states' poles
/// (an observer's, PPF's filter) are the ones nearest the poles of F (with
/// an exact model, the observer's are eig(A − LC) exactly: the separation
/// principle); the hub's is the one nearest the pole the servo would give a
/// rigid beam (J s² + k_d s + k_p = 0, J the whole moving mass, the
/// command's gains); the others are the beam's modes by frequency.
fn axis_poles(axis: &'static str, m: &LoopMatrices) -> Result<Vec<Pole>, ModelError> {
    let (a, _) = m.first_order()?;
    let upper = |v: &nalgebra::DVector<Complex<f64>>| -> Vec<Complex<f64>> {
        v.iter().copied().filter(|l| l.im >= 0.0).collect()
    };
    // one of each conjugate pair (and each real pole once), slowest first
    let mut poles = upper(&a.complex_eigenvalues());
    poles.sort_by(|p, q| p.norm().total_cmp(&q.norm()));
    let mut own: Vec<Option<&'static str>> = vec![None; poles.len()];
    if let Some(d) = &m.dynamics {
        for target in upper(&d.f.complex_eigenvalues()) {
            let free = (0..poles.len()).filter(|&k| own[k].is_none());
            if let Some(k) = free.min_by(|&p, &q| {
                (poles[p] - target)
                    .norm()
                    .total_cmp(&(poles[q] - target).norm())
            }) {
                own[k] = Some(d.states_of.label());
            }
        }
    }
    let (j, [kp, kd]) = (m.mass[(0, 0)], m.reference_gain);
    let disc = Complex::new(kd * kd - 4.0 * j * kp, 0.0).sqrt();
    let rigid = (Complex::new(-kd, 0.0) + disc) / (2.0 * j);
    let rigid = Complex::new(rigid.re, rigid.im.abs());
    let hub = (0..poles.len())
        .filter(|&k| own[k].is_none())
        .min_by(|&p, &q| {
            (poles[p] - rigid)
                .norm()
                .total_cmp(&(poles[q] - rigid).norm())
        });
    let mut beam_modes = 0;
    Ok(poles
        .iter()
        .enumerate()
        .map(|(k, l)| {
            let label = if let Some(own) = own[k] {
                own.to_string()
            } else if Some(k) == hub {
                "hub".to_string()
            } else if l.im.abs() <= 1e-9 * l.norm() {
                // a real pole: no oscillation to call a mode
                "real".to_string()
            } else {
                beam_modes += 1;
                format!("mode {beam_modes}")
            };
            Pole {
                axis,
                freq_hz: l.norm() / std::f64::consts::TAU,
                damping_ratio: if l.norm() > 0.0 {
                    -l.re / l.norm()
                } else {
                    1.0
                },
                label,
            }
        })
        .collect())
}
