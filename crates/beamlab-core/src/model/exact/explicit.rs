//! The references the exact beam's step is checked against: its
//! small-amplitude frequencies (which the tests hold to the Galerkin
//! model's), and a straightforward explicit integration of its equations,
//! which benches/exact.rs measures the implicit step against: classic RK4 on (q, p), q̇ = M(q)⁻¹p,
//! ṗ = ∂T/∂q + Q − Kq − Cq̇, each stage a mass matrix, its factor and a
//! sweep. Stable only for dt under 2.8 over the discretisation's highest
//! frequency (the third twist shape's, or the last bending mode's), which
//! is what makes it slow; it allocates its stages, being a reference.

use super::beam::ExactBeam;
use super::chain::{Loads, Sweep};
use super::dense;
use super::mass::MassScratch;
use crate::model::error::ModelError;

impl ExactBeam {
    /// One RK4 step of `dt_s` (any, not the model's) with the hub's
    /// acceleration `acc_m_s2` held and a tip force: the reference on a
    /// position-driven hub (a free hub's coordinates are not stepped here).
    pub fn step_explicit(
        &mut self,
        dt_s: f64,
        acc_m_s2: [f64; 2],
        tip_force_n: [f64; 2],
    ) -> Result<(), ModelError> {
        if acc_m_s2[1] != 0.0 || tip_force_n[1] != 0.0 {
            self.go_spatial()?;
        }
        let n = self.nq();
        let (q0, p0) = (self.q_slice().to_vec(), self.p_slice().to_vec());
        let mut kq = vec![vec![0.0; n]; 4];
        let mut kp = vec![vec![0.0; n]; 4];
        let weights = [0.0, 0.5, 0.5, 1.0];
        for stage in 0..4 {
            let c = weights[stage] * dt_s;
            let (q, p): (Vec<f64>, Vec<f64>) = if stage == 0 {
                (q0.clone(), p0.clone())
            } else {
                (
                    (0..n).map(|i| q0[i] + c * kq[stage - 1][i]).collect(),
                    (0..n).map(|i| p0[i] + c * kp[stage - 1][i]).collect(),
                )
            };
            let (dq, dp) = self.rates(&q, &p, acc_m_s2, tip_force_n)?;
            kq[stage] = dq;
            kp[stage] = dp;
        }
        let q: Vec<f64> = (0..n)
            .map(|i| q0[i] + dt_s / 6.0 * (kq[0][i] + 2.0 * kq[1][i] + 2.0 * kq[2][i] + kq[3][i]))
            .collect();
        let p: Vec<f64> = (0..n)
            .map(|i| p0[i] + dt_s / 6.0 * (kp[0][i] + 2.0 * kp[1][i] + 2.0 * kp[2][i] + kp[3][i]))
            .collect();
        self.set_state(&q, &p)
    }

    /// Steps the out-of-plane coordinates from now on.
    pub fn go_spatial(&mut self) -> Result<(), ModelError> {
        if !self.spatial {
            self.spatial = true;
            self.refresh_from_velocity()?;
        }
        Ok(())
    }

    /// The coordinates q (X bending, Y bending, twist).
    pub fn q_slice(&self) -> &[f64] {
        &self.q
    }

    /// The momenta p = M(q)q̇.
    pub fn p_slice(&self) -> &[f64] {
        &self.p
    }

    /// Sets (q, p) and everything that follows from them.
    pub fn set_state(&mut self, q: &[f64], p: &[f64]) -> Result<(), ModelError> {
        self.q.copy_from_slice(q);
        self.p.copy_from_slice(p);
        if self.q[self.chain.n_bend..]
            .iter()
            .chain(&self.p[self.chain.n_bend..])
            .any(|&x| x != 0.0)
        {
            self.spatial = true;
        }
        self.past_steps = 0;
        self.refresh_from_momentum()?;
        let g = self.gravity_m_s2;
        self.chain.sweep(
            &self.q,
            &self.v,
            Loads {
                field_m_s2: g,
                ..Loads::default()
            },
            self.spatial,
            &mut self.sweep,
        );
        Ok(())
    }

    /// The rates (q̇, ṗ) at (q, p) under the hub's acceleration and a tip
    /// force: the explicit reference's right-hand side.
    pub fn rates(
        &self,
        q: &[f64],
        p: &[f64],
        acc_m_s2: [f64; 2],
        tip_force_n: [f64; 2],
    ) -> Result<(Vec<f64>, Vec<f64>), ModelError> {
        let nq = self.nq;
        let spatial = self.spatial;
        let nk = self.chain.active(spatial);
        let mut mass = MassScratch::new(self.chain.links, nq);
        self.chain.mass_into(q, spatial, &mut mass);
        if !dense::cholesky(&mut mass.mass, nk, nq) {
            return Err(ModelError::Numerical(
                "the exact beam's mass matrix is not positive definite".into(),
            ));
        }
        let mut v = vec![0.0; nq];
        v[..nk].copy_from_slice(&p[..nk]);
        dense::solve(&mass.mass, nk, nq, &mut v[..nk]);
        let g = self.gravity_m_s2;
        let field = [g[0] - acc_m_s2[0], g[1] - acc_m_s2[1], g[2]];
        let mut sweep = Sweep::new(self.chain.links, nq);
        self.chain.sweep(
            q,
            &v,
            Loads {
                field_m_s2: field,
                tip_force_n: [tip_force_n[0], tip_force_n[1], 0.0],
                ..Loads::default()
            },
            spatial,
            &mut sweep,
        );
        let mut dp = vec![0.0; nq];
        for k in 0..nk {
            let mut f = sweep.force[k];
            for j in 0..nk {
                f -= self.stiffness[k * nq + j] * q[j] + self.damping[k * nq + j] * v[j];
            }
            dp[k] = f;
        }
        Ok((v, dp))
    }

    /// The chain's small-amplitude frequencies (Hz), lowest first: the
    /// eigenvalues of K against the straight beam's mass matrix over every
    /// coordinate (bending both ways and twist), without gravity's
    /// stiffness. The Galerkin model's as the links grow finer.
    pub fn linear_frequencies_hz(&self) -> Result<Vec<f64>, ModelError> {
        let nq = self.nq;
        let mut scratch = MassScratch::new(self.chain.links, nq);
        self.chain.mass_into(&vec![0.0; nq], true, &mut scratch);
        let m = nalgebra::DMatrix::from_row_slice(nq, nq, &scratch.mass);
        let k = nalgebra::DMatrix::from_row_slice(nq, nq, &self.stiffness);
        let (lam, _) = crate::model::modal::generalized_symmetric_eigen(&k, &m)?;
        Ok(lam
            .iter()
            .map(|l| l.max(0.0).sqrt() / (2.0 * std::f64::consts::PI))
            .collect())
    }
}
