//! The cubic inextensional coupling of docs/physics.md eq. (15), in the first m modes.
//!
//! Given the subspace coordinates a, b (one per direction), their rates and the
//! linear part of their accelerations, this module solves the small system
//! (I + M⁻¹ΔM(q)) q̈ = q̈_lin − M⁻¹ f_rest for the accelerations and returns the
//! generalized cubic forces f^NL. It also evaluates the quartic energies T₄ and
//! V₄ used for the energy balance. Everything is on fixed-size stack arrays:
//! nothing here allocates, so it can run inside the step loop.

use super::galerkin::CubicTensors;
pub use super::params::MAX_NL_MODES;
const MAX_DIM: usize = 2 * MAX_NL_MODES;

/// Which directions carry the cubic terms.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Coupling {
    /// Both directions, fully coupled (round or square sections).
    Spatial,
    /// Only direction `a` (the weak axis of a strip); `b` stays linear and is
    /// taken as zero inside the cubic terms.
    PlanarWeak,
}

/// Subspace state of both directions: a, b and their rates.
#[derive(Debug, Clone, Copy, Default)]
pub struct SubState {
    /// a (m): Galerkin coordinates of the first direction.
    pub a: [f64; MAX_NL_MODES],
    /// b (m): Galerkin coordinates of the second direction.
    pub b: [f64; MAX_NL_MODES],
    /// ȧ (m/s).
    pub a_dot: [f64; MAX_NL_MODES],
    /// ḃ (m/s).
    pub b_dot: [f64; MAX_NL_MODES],
}

/// The cubic terms with their precomputed tensors.
#[derive(Debug, Clone)]
pub struct CubicTerms {
    /// Q, Y and R.
    pub tensors: CubicTensors,
    /// Z = EĪ·Q + Y.
    z: Vec<f64>,
    /// Coupling mode.
    pub coupling: Coupling,
    /// (M₀⁻¹) restricted to the subspace, per direction, row-major m×m.
    minv_a: [f64; MAX_NL_MODES * MAX_NL_MODES],
    minv_b: [f64; MAX_NL_MODES * MAX_NL_MODES],
}

/// Forces on both directions (N in Galerkin coordinates), subspace only.
#[derive(Debug, Clone, Copy, Default)]
pub struct SubForces {
    /// f^NL on the a-equations.
    pub a: [f64; MAX_NL_MODES],
    /// f^NL on the b-equations.
    pub b: [f64; MAX_NL_MODES],
}

impl CubicTerms {
    /// Builds the terms; `ei_n_m2` is EĪ (or the weak axis' EI for `PlanarWeak`),
    /// `minv_*` the subspace blocks of M₀⁻¹ (row-major m×m).
    pub fn new(
        tensors: CubicTensors,
        ei_n_m2: f64,
        coupling: Coupling,
        minv_a: &[f64],
        minv_b: &[f64],
    ) -> Self {
        let z = tensors
            .q
            .iter()
            .zip(&tensors.y)
            .map(|(q, y)| ei_n_m2 * q + y)
            .collect();
        let mut ma = [0.0; MAX_NL_MODES * MAX_NL_MODES];
        let mut mb = [0.0; MAX_NL_MODES * MAX_NL_MODES];
        ma[..minv_a.len()].copy_from_slice(minv_a);
        mb[..minv_b.len()].copy_from_slice(minv_b);
        Self {
            tensors,
            z,
            coupling,
            minv_a: ma,
            minv_b: mb,
        }
    }

    /// Subspace size m.
    pub fn m(&self) -> usize {
        self.tensors.m
    }

    fn pairs(&self, s: &SubState) -> ([f64; 36], [f64; 36]) {
        match self.m() {
            1 => self.pairs_m::<1>(s),
            2 => self.pairs_m::<2>(s),
            3 => self.pairs_m::<3>(s),
            4 => self.pairs_m::<4>(s),
            5 => self.pairs_m::<5>(s),
            _ => self.pairs_m::<MAX_NL_MODES>(s),
        }
    }

    fn pairs_m<const M: usize>(&self, s: &SubState) -> ([f64; 36], [f64; 36]) {
        // A_kl = a_k a_l + b_k b_l and S_kl = ȧ_k ȧ_l + ḃ_k ḃ_l
        let m = M;
        let mut big_a = [0.0; 36];
        let mut big_s = [0.0; 36];
        let use_b = self.coupling == Coupling::Spatial;
        for k in 0..m {
            for l in 0..m {
                let mut av = s.a[k] * s.a[l];
                let mut sv = s.a_dot[k] * s.a_dot[l];
                if use_b {
                    av += s.b[k] * s.b[l];
                    sv += s.b_dot[k] * s.b_dot[l];
                }
                big_a[k * m + l] = av;
                big_s[k * m + l] = sv;
            }
        }
        (big_a, big_s)
    }

    /// Solves for the subspace accelerations and returns the cubic forces.
    ///
    /// `acc_lin_*` are the accelerations the linear model alone would have
    /// (q̈_lin = Φ(p_lin − 2ζωη̇ − ω²η) restricted to the subspace).
    pub fn forces(
        &self,
        s: &SubState,
        acc_lin_a: &[f64; MAX_NL_MODES],
        acc_lin_b: &[f64; MAX_NL_MODES],
    ) -> SubForces {
        // one copy per subspace size, so the loops have constant bounds
        // (unrolled, no bounds checks): this is the hot path of the spatial model
        match self.m() {
            1 => self.forces_m::<1>(s, acc_lin_a, acc_lin_b),
            2 => self.forces_m::<2>(s, acc_lin_a, acc_lin_b),
            3 => self.forces_m::<3>(s, acc_lin_a, acc_lin_b),
            4 => self.forces_m::<4>(s, acc_lin_a, acc_lin_b),
            5 => self.forces_m::<5>(s, acc_lin_a, acc_lin_b),
            _ => self.forces_m::<MAX_NL_MODES>(s, acc_lin_a, acc_lin_b),
        }
    }

    fn forces_m<const M: usize>(
        &self,
        s: &SubState,
        acc_lin_a: &[f64; MAX_NL_MODES],
        acc_lin_b: &[f64; MAX_NL_MODES],
    ) -> SubForces {
        let m = M;
        let t = &self.tensors;
        let (big_a, big_s) = self.pairs_m::<M>(s);
        let spatial = self.coupling == Coupling::Spatial;
        let dim = if spatial { 2 * m } else { m };
        // Contract the tensors with the state once, shared by both directions:
        // G_pj = Σ_kl (R_pjkl S_kl + ½ Z_pjkl A_kl), H^a_pjl = Σ_k R_pjkl a_k, H^b likewise.
        // Then f_rest(p) = Σ_j q_j G_pj and ΔM(p, l) = Σ_j q_j H_pjl: m⁴ work, not 2m⁴ per row.
        let m2 = m * m;
        let r = &t.r[..m2 * m2];
        let z = &self.z[..m2 * m2];
        let mut g = [0.0; MAX_NL_MODES * MAX_NL_MODES];
        let mut ha = [0.0; MAX_NL_MODES * MAX_NL_MODES * MAX_NL_MODES];
        let mut hb = [0.0; MAX_NL_MODES * MAX_NL_MODES * MAX_NL_MODES];
        for pj in 0..m2 {
            let rs = &r[pj * m2..(pj + 1) * m2];
            let zs = &z[pj * m2..(pj + 1) * m2];
            let mut acc = 0.0;
            for kl in 0..m2 {
                acc += rs[kl] * big_s[kl] + 0.5 * zs[kl] * big_a[kl];
            }
            g[pj] = acc;
            for l in 0..m {
                let (mut xa, mut xb) = (0.0, 0.0);
                for k in 0..m {
                    let rv = rs[k * m + l];
                    xa += rv * s.a[k];
                    xb += rv * s.b[k];
                }
                ha[pj * m + l] = xa;
                hb[pj * m + l] = xb;
            }
        }
        let mut rest = [0.0; MAX_DIM];
        let mut dm = [0.0; MAX_DIM * MAX_DIM];
        let sides = if spatial { 2 } else { 1 };
        for side in 0..sides {
            let coord = if side == 0 { &s.a } else { &s.b };
            for p in 0..m {
                let row = side * m + p;
                let mut f = 0.0;
                for j in 0..m {
                    f += coord[j] * g[p * m + j];
                }
                rest[row] = f;
                for l in 0..m {
                    let (mut da, mut db) = (0.0, 0.0);
                    for j in 0..m {
                        let h = (p * m + j) * m + l;
                        da += coord[j] * ha[h];
                        db += coord[j] * hb[h];
                    }
                    dm[row * dim + l] = da;
                    if spatial {
                        dm[row * dim + m + l] = db;
                    }
                }
            }
        }
        self.solve_coupled::<M>(&rest, &dm, acc_lin_a, acc_lin_b)
    }

    /// The forces with the cubic inertia's coupling solved in: with
    /// W = blkdiag(M⁻¹_a, M⁻¹_b), (I + W ΔM) q̈ = q̈_lin − W f_rest, and the
    /// force f_rest + ΔM q̈ (`dm` row-major, `dim` × `dim`). Inlined, so
    /// `forces_m`'s loops are compiled as one.
    #[inline(always)]
    fn solve_coupled<const M: usize>(
        &self,
        rest: &[f64; MAX_DIM],
        dm: &[f64; MAX_DIM * MAX_DIM],
        acc_lin_a: &[f64; MAX_NL_MODES],
        acc_lin_b: &[f64; MAX_NL_MODES],
    ) -> SubForces {
        let m = M;
        let dim = if self.coupling == Coupling::Spatial {
            2 * m
        } else {
            m
        };
        let mut sys = [0.0; MAX_DIM * MAX_DIM];
        let mut rhs = [0.0; MAX_DIM];
        for i in 0..dim {
            let (side, ii) = (i / m, i % m);
            let w = if side == 0 {
                &self.minv_a
            } else {
                &self.minv_b
            };
            let mut r = if side == 0 {
                acc_lin_a[ii]
            } else {
                acc_lin_b[ii]
            };
            for kk in 0..m {
                r -= w[ii * m + kk] * rest[side * m + kk];
            }
            rhs[i] = r;
            for j in 0..dim {
                let mut v = if i == j { 1.0 } else { 0.0 };
                for kk in 0..m {
                    v += w[ii * m + kk] * dm[(side * m + kk) * dim + j];
                }
                sys[i * dim + j] = v;
            }
        }
        let acc = solve_small::<M>(&mut sys, &mut rhs, dim);
        let mut out = SubForces::default();
        for i in 0..dim {
            let mut f = rest[i];
            for j in 0..dim {
                f += dm[i * dim + j] * acc[j];
            }
            if i < m {
                out.a[i] = f;
            } else {
                out.b[i - m] = f;
            }
        }
        out
    }

    /// Quartic kinetic energy T₄ = ½ Σ R_jlkm P_jl P_km, P_jl = a_j ȧ_l + b_j ḃ_l (J).
    pub fn kinetic4_j(&self, s: &SubState) -> f64 {
        let m = self.m();
        let spatial = self.coupling == Coupling::Spatial;
        let mut p = [0.0; 36];
        for j in 0..m {
            for l in 0..m {
                let mut v = s.a[j] * s.a_dot[l];
                if spatial {
                    v += s.b[j] * s.b_dot[l];
                }
                p[j * m + l] = v;
            }
        }
        let mut e = 0.0;
        for ij in 0..m * m {
            for kl in 0..m * m {
                e += self.tensors.r[ij * m * m + kl] * p[ij] * p[kl];
            }
        }
        0.5 * e
    }

    /// Quartic potential V₄ = ⅛ Σ Z_ijkl A_ij A_kl (J).
    pub fn potential4_j(&self, s: &SubState) -> f64 {
        let m = self.m();
        let (big_a, _) = self.pairs(s);
        let mut e = 0.0;
        for ij in 0..m * m {
            for kl in 0..m * m {
                e += self.z[ij * m * m + kl] * big_a[ij] * big_a[kl];
            }
        }
        0.125 * e
    }
}

/// Gaussian elimination with partial pivoting on a row-major dim×dim system
/// (dim ≤ 2M).
fn solve_small<const M: usize>(
    a: &mut [f64; MAX_DIM * MAX_DIM],
    b: &mut [f64; MAX_DIM],
    dim: usize,
) -> [f64; MAX_DIM] {
    let dim = dim.min(2 * M);
    for col in 0..dim {
        let mut piv = col;
        for r in col + 1..dim {
            if a[r * dim + col].abs() > a[piv * dim + col].abs() {
                piv = r;
            }
        }
        if piv != col {
            for c in 0..dim {
                a.swap(col * dim + c, piv * dim + c);
            }
            b.swap(col, piv);
        }
        let d = a[col * dim + col];
        for r in col + 1..dim {
            let f = a[r * dim + col] / d;
            if f != 0.0 {
                for c in col..dim {
                    a[r * dim + c] -= f * a[col * dim + c];
                }
                b[r] -= f * b[col];
            }
        }
    }
    let mut x = [0.0; MAX_DIM];
    for r in (0..dim).rev() {
        let mut s = b[r];
        for c in r + 1..dim {
            s -= a[r * dim + c] * x[c];
        }
        x[r] = s / a[r * dim + r];
    }
    x
}
