//! The exact beam on a force-driven hub: the hub as two more coordinates.
//!
//! On a free hub of mass m_h (per axis) the kinetic energy is
//! ½ m_h |ḣ|² + ½ Σ m |ḣ + ṙ|² (+ the links' spin), so the sweep is taken
//! with the clamp moving at ḣ (absolute velocities, `chain::Loads`) and no
//! acceleration field, and the hub's momentum is m_h ḣ + P, P the beam's
//! absolute linear momentum. The augmented mass matrix is
//! [[M, B], [Bᵀ, (m_h + m_b) I]], B = Σ m Jᵀ in the hub's plane
//! (`MassScratch::hub_coupling`), m_b the beam's mass with the tip's; it
//! is solved through the Schur complement of its beam block, a 2 × 2
//! matrix, so every factor and sweep of the position-driven step serves
//! unchanged.

use super::dense;

/// A free hub's state and its share of the step.
#[derive(Debug, Clone)]
pub struct FreeHub {
    /// The hub's own moving mass per axis (kg).
    pub mass_kg: [f64; 2],
    /// Its mass with the beam's (kg): the hub block of the mass matrix.
    pub total_kg: [f64; 2],
    /// Position (m) and velocity (m/s).
    pub pos_m: [f64; 2],
    /// Velocity (m/s).
    pub vel_m_s: [f64; 2],
    /// Its momentum m_h ḣ + P (kg·m/s), the state the step advances.
    pub momentum: [f64; 2],
    /// The force on it over the step (N).
    pub force_n: [f64; 2],
    /// The midpoint velocity Newton solves for (m/s), and the last step's
    /// change of velocity over dt (m/s²), its first guess.
    pub(super) mid_vel: [f64; 2],
    pub(super) accel: [f64; 2],
    /// A⁻¹B by column (2 rows of nq), A the beam block being solved with.
    pub(super) a_inv_b: Vec<f64>,
    /// The Schur complement's inverse, (m_h + m_b)I − BᵀA⁻¹B inverted.
    pub(super) schur_inv: [[f64; 2]; 2],
}

impl FreeHub {
    /// A hub of `mass_kg` at rest at the origin, carrying a beam of
    /// `beam_kg` (tip mass included), for `nq` coordinates.
    pub fn new(mass_kg: [f64; 2], beam_kg: f64, nq: usize) -> Self {
        Self {
            mass_kg,
            total_kg: [mass_kg[0] + beam_kg, mass_kg[1] + beam_kg],
            pos_m: [0.0; 2],
            vel_m_s: [0.0; 2],
            momentum: [0.0; 2],
            force_n: [0.0; 2],
            mid_vel: [0.0; 2],
            accel: [0.0; 2],
            a_inv_b: vec![0.0; 2 * nq],
            schur_inv: [[0.0; 2]; 2],
        }
    }

    /// At rest at the origin, no force on it (its masses kept).
    pub fn reset(&mut self) {
        (self.pos_m, self.vel_m_s, self.momentum) = ([0.0; 2], [0.0; 2], [0.0; 2]);
        (self.force_n, self.mid_vel, self.accel) = ([0.0; 2], [0.0; 2], [0.0; 2]);
    }

    /// A hub velocity as the sweep's clamp velocity (m/s, in the hub's plane).
    pub(super) fn clamp(vel_m_s: [f64; 2]) -> [f64; 3] {
        [vel_m_s[0], vel_m_s[1], 0.0]
    }

    /// The step's end for the hub: moved by dt at the midpoint velocity,
    /// its momentum by the force's impulse; returns the velocity before,
    /// for [`FreeHub::settle`].
    pub(super) fn advance(&mut self, dt_s: f64) -> [f64; 2] {
        for a in 0..2 {
            self.pos_m[a] += dt_s * self.mid_vel[a];
            self.momentum[a] += dt_s * self.force_n[a];
        }
        self.vel_m_s
    }

    /// After the rates are solved at the step's end: the change of velocity
    /// from `before` over dt, the next step's first guess.
    pub(super) fn settle(&mut self, before: [f64; 2], dt_s: f64) {
        self.accel = std::array::from_fn(|a| (self.vel_m_s[a] - before[a]) / dt_s);
    }

    /// Prepares the Schur solve with the beam block factored in `factor`
    /// (Cholesky, `dense`) and the coupling B (`coupling[k]` = B's row k).
    pub(super) fn prepare(&mut self, factor: &[f64], nk: usize, nq: usize, coupling: &[[f64; 2]]) {
        let mut s = [[self.total_kg[0], 0.0], [0.0, self.total_kg[1]]];
        for c in 0..2 {
            let col = &mut self.a_inv_b[c * nq..c * nq + nk];
            for (x, b) in col.iter_mut().zip(coupling) {
                *x = b[c];
            }
            dense::solve(factor, nk, nq, col);
            for (r, row) in s.iter_mut().enumerate() {
                row[c] -= (0..nk).map(|k| coupling[k][r] * col[k]).sum::<f64>();
            }
        }
        let det = s[0][0] * s[1][1] - s[0][1] * s[1][0];
        self.schur_inv = [
            [s[1][1] / det, -s[0][1] / det],
            [-s[1][0] / det, s[0][0] / det],
        ];
    }

    /// Solves [[A, B], [Bᵀ, (m_h + m_b)I]] [x; y] = [r; r_h] in place, given
    /// z = A⁻¹r in `z` (becomes x); returns y.
    pub(super) fn solve(
        &self,
        z: &mut [f64],
        nq: usize,
        coupling: &[[f64; 2]],
        r_h: [f64; 2],
    ) -> [f64; 2] {
        let nk = z.len();
        let bz = |c: usize| (0..nk).map(|k| coupling[k][c] * z[k]).sum::<f64>();
        let rhs = [r_h[0] - bz(0), r_h[1] - bz(1)];
        let s = &self.schur_inv;
        let y = [
            s[0][0] * rhs[0] + s[0][1] * rhs[1],
            s[1][0] * rhs[0] + s[1][1] * rhs[1],
        ];
        for c in 0..2 {
            for (x, w) in z.iter_mut().zip(&self.a_inv_b[c * nq..c * nq + nk]) {
                *x -= w * y[c];
            }
        }
        y
    }
}
