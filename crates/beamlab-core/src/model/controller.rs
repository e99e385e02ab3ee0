//! Controllers with states of their own: positive position feedback's filter
//! and LQR's Kalman observer. Both are linear systems beside the plant,
//!
//!   ξ̇ = F ξ + G x + h u_c,    u_c = u_r − k_xᵀ x − k_ξᵀ ξ,
//!
//! on the plant's physical state x = [y, ẏ] (y = [h, q]), with u_r the
//! command's terms and u_c the force the controller commands. The static
//! gains k_x fold into the plant's matrices (`feedback`); the rest couples
//! the plant to ξ, so the closed loop is one first-order system
//!
//!   [ẋ; ξ̇] = [[A − B k_xᵀ, −B k_ξᵀ], [G − h k_xᵀ, F − h k_ξᵀ]] [x; ξ] + [B; h] u_r.
//!
//! - PPF: ξ = [η, η̇] with η̈ + 2ζ_f ω_f η̇ + ω_f² η = ω_f² w(L) (no h), and
//!   k_ξ = [−g, 0]: the filter's output adds g·η to the force.
//! - Observer: ξ = x̂ with x̂̇ = A x̂ + B u_c + L (y_m − C x̂), so F = A − LC,
//!   G = LC (the true plant's x is what the sensors see) and h = B; L is
//!   the steady-state Kalman gain, from the dual Riccati equation
//!   A P + P Aᵀ − P Cᵀ V⁻¹ C P + B W Bᵀ = 0, L = P Cᵀ V⁻¹, with W the
//!   unknown hub force's density² and V the sensors' densities².
//!   Measurement noise ν enters as ξ̇ += L ν.

use nalgebra::{Complex, DMatrix, DVector};

use super::error::ModelError;
use super::galerkin::Galerkin;
use super::params::{BeamSensor, Observer, Ppf};

/// What a controller's own states are, for their poles' labels.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StatesOf {
    /// PPF's filter.
    Filter,
    /// An observer's estimate.
    Observer,
}

impl StatesOf {
    /// The label of the poles these states bring.
    pub fn label(self) -> &'static str {
        match self {
            Self::Filter => "filter",
            Self::Observer => "observer",
        }
    }
}

/// A controller's own dynamics (see the module's equations).
#[derive(Debug, Clone)]
pub struct Dynamics {
    /// What the states are.
    pub states_of: StatesOf,
    /// F (m×m).
    pub f: DMatrix<f64>,
    /// G (m × 2nf), on x = [y, ẏ].
    pub g: DMatrix<f64>,
    /// h (m): where the commanded force enters.
    pub h: DVector<f64>,
    /// k_ξ (m): the force is … − k_ξᵀ ξ.
    pub gain: DVector<f64>,
    /// How the sensors' noise enters ξ̇ (m × sensors).
    pub noise_input: DMatrix<f64>,
    /// Each sensor's noise density that the run adds (per √Hz); empty when
    /// the run adds none.
    pub noise_density: Vec<f64>,
    /// The noise's seed.
    pub seed: u64,
    /// ξ starts at the plant's state (an observer knows where it starts: at
    /// rest where the hub is), else at zero (a filter).
    pub starts_at_state: bool,
}

impl Dynamics {
    /// The number of states m.
    pub fn len(&self) -> usize {
        self.f.nrows()
    }

    /// No states (never: a controller with none is static).
    pub fn is_empty(&self) -> bool {
        self.f.nrows() == 0
    }

    /// The closed loop's first-order matrices in [x; ξ] from the plant's
    /// first-order (A, B) with the static gains already folded in (A − Bk_xᵀ)
    /// and those gains k_x (for the −h k_xᵀ term).
    pub fn closed_loop(
        &self,
        a_folded: &DMatrix<f64>,
        b: &DVector<f64>,
        static_gain: &DVector<f64>,
    ) -> (DMatrix<f64>, DVector<f64>) {
        let (nx, m) = (a_folded.nrows(), self.len());
        let mut a = DMatrix::zeros(nx + m, nx + m);
        a.view_mut((0, 0), (nx, nx)).copy_from(a_folded);
        a.view_mut((0, nx), (nx, m))
            .copy_from(&(-(b * self.gain.transpose())));
        a.view_mut((nx, 0), (m, nx))
            .copy_from(&(&self.g - &self.h * static_gain.transpose()));
        a.view_mut((nx, nx), (m, m))
            .copy_from(&(&self.f - &self.h * self.gain.transpose()));
        let mut bb = DVector::zeros(nx + m);
        bb.rows_mut(0, nx).copy_from(b);
        bb.rows_mut(nx, m).copy_from(&self.h);
        (a, bb)
    }

    /// The controller's force per unit plant state at s (the loop broken at
    /// the plant input): k_xᵀ + k_ξᵀ (sI − F + h k_ξᵀ)⁻¹ (G − h k_xᵀ), applied
    /// to x(s); None where sI − F̃ is singular.
    pub fn force_per_state(
        &self,
        s: Complex<f64>,
        x: &DVector<Complex<f64>>,
        static_gain: &DVector<f64>,
    ) -> Option<Complex<f64>> {
        let m = self.len();
        let c = |v: f64| Complex::new(v, 0.0);
        let ft = &self.f - &self.h * self.gain.transpose();
        let gt = &self.g - &self.h * static_gain.transpose();
        let lhs = DMatrix::from_fn(m, m, |i, j| {
            (if i == j { s } else { c(0.0) }) - c(ft[(i, j)])
        });
        let rhs = DVector::from_fn(m, |i, _| {
            (0..x.len())
                .map(|j| c(gt[(i, j)]) * x[j])
                .sum::<Complex<f64>>()
        });
        let xi = lhs.lu().solve(&rhs)?;
        let own: Complex<f64> = (0..x.len()).map(|j| c(static_gain[j]) * x[j]).sum();
        Some(
            own + (0..m)
                .map(|i| c(self.gain[i]) * xi[i])
                .sum::<Complex<f64>>(),
        )
    }
}

/// PPF's filter on a direction with `g`'s tip values (nf = n + 1 plant
/// coordinates).
pub fn ppf(g: &Galerkin, p: Ppf) -> Dynamics {
    let n = g.n();
    let nf = n + 1;
    let w = std::f64::consts::TAU * p.freq_hz;
    let f = DMatrix::from_row_slice(2, 2, &[0.0, 1.0, -w * w, -2.0 * p.damping_ratio * w]);
    let mut gm = DMatrix::zeros(2, 2 * nf);
    for j in 0..n {
        gm[(1, 1 + j)] = w * w * g.tip[j];
    }
    Dynamics {
        states_of: StatesOf::Filter,
        f,
        g: gm,
        h: DVector::zeros(2),
        gain: DVector::from_column_slice(&[-p.gain_n_per_m, 0.0]),
        noise_input: DMatrix::zeros(2, 0),
        noise_density: Vec::new(),
        seed: 0,
        starts_at_state: false,
    }
}

/// The measurement matrix C (2 × 2nf) of the hub's position and the beam
/// sensor, on x = [y, ẏ].
pub fn sensors(g: &Galerkin, sensor: BeamSensor) -> DMatrix<f64> {
    let n = g.n();
    let nf = n + 1;
    let mut c = DMatrix::zeros(2, 2 * nf);
    c[(0, 0)] = 1.0;
    for j in 0..n {
        c[(1, 1 + j)] = match sensor {
            BeamSensor::Tip => g.tip[j],
            BeamSensor::Root { surface_m } => surface_m * g.modes[j].eval(0.0, g.length_m).d2,
        };
    }
    c
}

/// A steady-state Kalman observer's design: L and the filter's Riccati
/// solution P.
#[derive(Debug, Clone)]
pub struct Kalman {
    /// The observer gain L (2nf × 2).
    pub gain: DMatrix<f64>,
    /// P, the estimate's steady covariance.
    pub covariance: DMatrix<f64>,
    /// The weights it was designed with: B W Bᵀ and V.
    pub process: DMatrix<f64>,
    /// V (2×2).
    pub measurement: DMatrix<f64>,
}

/// The Kalman observer of the plant (A, B) (the design beam's) with
/// sensors C, and the LQR gain `regulator` it feeds. The unknown force it
/// assumes acts on the hub. (One at the tip as well pulls the observer's
/// poles onto the lightly damped zeros of the pinned-tip beam, 15.6 Hz at
/// ζ ≈ 0.006 on the seed beam: an estimate that rings for seconds.)
pub fn observer(
    a: &DMatrix<f64>,
    b: &DVector<f64>,
    c: &DMatrix<f64>,
    o: Observer,
    regulator: &DVector<f64>,
) -> Result<(Dynamics, Kalman), ModelError> {
    let w = o.force_noise_n_per_rt_hz.powi(2);
    let process = b * b.transpose() * w;
    let measurement = DMatrix::from_diagonal(&DVector::from_column_slice(&[
        o.hub_noise_m_per_rt_hz.powi(2),
        o.sensor_noise_per_rt_hz.powi(2),
    ]));
    // the filter's equation is the regulator's for (Aᵀ, Cᵀ): L = Kᵀ
    let dual = super::lqr::care(&a.transpose(), &c.transpose(), &process, &measurement, None)
        .map_err(|e| ModelError::Numerical(format!("Kalman observer: {e}")))?;
    let l = dual.gain.transpose();
    let lc = &l * c;
    let dynamics = Dynamics {
        states_of: StatesOf::Observer,
        f: a - &lc,
        g: lc,
        h: b.clone(),
        gain: regulator.clone(),
        noise_input: l.clone(),
        noise_density: if o.noisy {
            vec![o.hub_noise_m_per_rt_hz, o.sensor_noise_per_rt_hz]
        } else {
            Vec::new()
        },
        seed: o.seed,
        starts_at_state: true,
    };
    Ok((
        dynamics,
        Kalman {
            gain: l,
            covariance: dual.riccati,
            process,
            measurement,
        },
    ))
}
