//! The exact beam's mass matrix M(q) and its coupling to a free hub, from
//! the chain's joint axes; the planar path's is in `planar`.

use super::chain::Chain;
use super::dense;
use super::vec3::{V3, add, axpy, cross, dot, scale, turn};

/// Scratch for the mass matrix: the running axis sums per coordinate.
#[derive(Debug, Clone)]
pub struct MassScratch {
    /// The mass matrix, row-major with stride nq, the active block filled.
    pub mass: Vec<f64>,
    /// The tip's position (m), on the way.
    pub tip_m: V3,
    /// Σ m p (kg·m), on the way.
    pub first_moment_kg_m: V3,
    /// The largest joint angle (rad) and its link, on the way.
    pub max_joint_rad: (f64, usize),
    pub(super) a: Vec<V3>,
    pub(super) b: Vec<V3>,
    /// B: Σ m Jₖ over every mass, its X and Y (kg·m per unit coordinate):
    /// how each coordinate's rate moves the beam's linear momentum, the
    /// coupling to a free hub (`hub`).
    pub hub_coupling: Vec<[f64; 2]>,
    /// W by coordinate (`Chain::mass_into`): nq rows of 4S + 3.
    pub(super) weighted: Vec<f64>,
    /// The joint angles, by group (`joints`).
    pub(super) th: Vec<f64>,
}

impl MassScratch {
    /// M = WᵀW over the `nk` active coordinates into `mass` (stride
    /// `stride`), W's columns `rows` long in `weighted`: one long dot
    /// product an entry.
    pub(super) fn gram(&mut self, nk: usize, stride: usize, rows: usize) {
        for k in 0..nk {
            let wk = &self.weighted[k * rows..(k + 1) * rows];
            for l in k..nk {
                let v = dense::dot(wk, &self.weighted[l * rows..(l + 1) * rows]);
                self.mass[k * stride + l] = v;
                self.mass[l * stride + k] = v;
            }
        }
    }

    /// Scratch for a chain of `links` links and `nq` coordinates.
    pub fn new(links: usize, nq: usize) -> Self {
        Self {
            mass: vec![0.0; nq * nq],
            tip_m: [0.0; 3],
            first_moment_kg_m: [0.0; 3],
            max_joint_rad: (0.0, 0),
            a: vec![[0.0; 3]; nq],
            b: vec![[0.0; 3]; nq],
            hub_coupling: vec![[0.0; 2]; nq],
            weighted: vec![0.0; nq * (4 * links + 3)],
            th: vec![0.0; 3 * links],
        }
    }
}

impl Chain {
    /// The mass matrix M(q) over the active coordinates into `out.mass`
    /// (row-major, stride nq): Σ m JᵀJ over the links' centres and the tip,
    /// plus the links' spin, each Jacobian column Aₖ × p − Bₖ; as WᵀW, W the
    /// weighted Jacobians stacked, so that each entry is one long dot product
    /// rather than a sum of short updates.
    pub fn mass_into(&self, q: &[f64], spatial: bool, out: &mut MassScratch) {
        if !spatial {
            return self.mass_planar(q, out);
        }
        let nk = self.active(spatial);
        let (per, stride) = (self.nq(), self.nq());
        let (m, ct, h) = (
            self.link_mass_kg,
            self.link_twist_inertia_kg_m2,
            self.link_m,
        );
        for k in 0..nk {
            out.a[k] = [0.0; 3];
            out.b[k] = [0.0; 3];
        }
        out.first_moment_kg_m = [0.0; 3];
        // W's rows (by coordinate, contiguous): √m times each centre's
        // Jacobian, √c_t times its spin's, √m_t times the tip's
        let rows = 4 * self.links + 3;
        let (sm, sct) = (m.sqrt(), ct.sqrt());
        out.max_joint_rad = (0.0, 0);
        let ns = self.links;
        self.joint_angles(q, None, spatial, &mut out.th, &mut []);
        let mut frame = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let mut r = [0.0; 3];
        for j in 0..ns {
            let row = &self.beta[j * per..(j + 1) * per];
            let mut turned = 0.0f64;
            for (ji, &(axis, g)) in self.joints(spatial).iter().enumerate() {
                let th = out.th[ji * ns + j];
                let (k0, n) = self.group_range(g);
                turned = turned.max(th.abs());
                let u = frame[axis];
                let uxo = cross(u, r);
                for i in 0..n {
                    axpy(&mut out.a[k0 + i], row[k0 + i], u);
                    axpy(&mut out.b[k0 + i], row[k0 + i], uxo);
                }
                turn(&mut frame, axis, th);
            }
            if turned > out.max_joint_rad.0 {
                out.max_joint_rad = (turned, j);
            }
            let t = frame[2];
            let c = add(r, scale(0.5 * h, t));
            axpy(&mut out.first_moment_kg_m, m, c);
            // this link's rows of W: its centre's Jacobian and its spin's
            for k in 0..nk {
                let jc = add(cross(out.a[k], c), scale(-1.0, out.b[k]));
                let row = &mut out.weighted[k * rows + 4 * j..k * rows + 4 * j + 4];
                row.copy_from_slice(&[sm * jc[0], sm * jc[1], sm * jc[2], sct * dot(out.a[k], t)]);
            }
            r = add(r, scale(h, t));
        }
        let mt = self.tip_mass_kg;
        axpy(&mut out.first_moment_kg_m, mt, r);
        out.tip_m = r;
        let smt = mt.sqrt();
        for k in 0..nk {
            let jt = add(cross(out.a[k], r), scale(-1.0, out.b[k]));
            let row = &mut out.weighted[k * rows + 4 * self.links..(k + 1) * rows];
            row.copy_from_slice(&[smt * jt[0], smt * jt[1], smt * jt[2]]);
        }
        // B from W's translation rows (each √m times a Jacobian)
        for k in 0..nk {
            let w = &out.weighted[k * rows..(k + 1) * rows];
            let mut b = [0.0; 2];
            for j in 0..self.links {
                b[0] += sm * w[4 * j];
                b[1] += sm * w[4 * j + 1];
            }
            let t = 4 * self.links;
            out.hub_coupling[k] = [b[0] + smt * w[t], b[1] + smt * w[t + 1]];
        }
        out.gram(nk, stride, rows);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::exact::chain::{Loads, Sweep, test_chain};

    #[test]
    fn the_mass_matrix_and_hub_coupling_are_the_sweeps_momentum_and_the_first_moments_slope() {
        let c = test_chain();
        let nq = c.nq();
        let q: Vec<f64> = (0..nq)
            .map(|i| 0.25 * ((i * 5 % 7) as f64 - 3.0) / 3.0)
            .collect();
        let v: Vec<f64> = (0..nq).map(|i| ((i * 3 % 4) as f64 - 1.5) * 0.8).collect();
        let hub = [0.4, -0.3];
        let mut planar_q = vec![0.0; nq];
        planar_q[..3].copy_from_slice(&q[..3]);
        let (mut ma, mut mb) = (MassScratch::new(9, nq), MassScratch::new(9, nq));
        // the planar path's matrix and coupling are the spatial one's on a planar state
        c.mass_into(&planar_q, false, &mut ma);
        c.mass_into(&planar_q, true, &mut mb);
        for i in 0..3 {
            for j in 0..3 {
                assert!((ma.mass[i * nq + j] - mb.mass[i * nq + j]).abs() < 1e-14);
            }
            assert!((ma.hub_coupling[i][0] - mb.hub_coupling[i][0]).abs() < 1e-14);
        }
        for (qq, spatial) in [(&planar_q, false), (&q, true)] {
            let mut m = MassScratch::new(9, nq);
            c.mass_into(qq, spatial, &mut m);
            let nk = c.active(spatial);
            // M q̇ + B ḣ is the momentum a sweep gives with the clamp moving at ḣ
            let mut s = Sweep::new(9, nq);
            let clamp = [hub[0], if spatial { hub[1] } else { 0.0 }, 0.0];
            let loads = Loads {
                clamp_vel_m_s: clamp,
                ..Loads::default()
            };
            c.sweep(qq, &v, loads, spatial, &mut s);
            for i in 0..nk {
                let mv: f64 = (0..nk).map(|j| m.mass[i * nq + j] * v[j]).sum::<f64>()
                    + m.hub_coupling[i][0] * clamp[0]
                    + m.hub_coupling[i][1] * clamp[1];
                assert!(
                    (mv - s.momentum[i]).abs() < 1e-13,
                    "row {i}: {mv} against {}",
                    s.momentum[i]
                );
            }
            // B is the slope of the first moment Σ m p, by central differences
            for k in 0..nk {
                let moment = |d: f64| {
                    let mut qd = qq.clone();
                    qd[k] += d;
                    let mut m = MassScratch::new(9, nq);
                    c.mass_into(&qd, spatial, &mut m);
                    m.first_moment_kg_m
                };
                let (up, down) = (moment(1e-6), moment(-1e-6));
                for a in 0..2 {
                    let fd = (up[a] - down[a]) / 2e-6;
                    assert!(
                        (fd - m.hub_coupling[k][a]).abs() < 1e-8,
                        "B[{k}][{a}]: {} against {fd}",
                        m.hub_coupling[k][a]
                    );
                }
            }
        }
    }
}
