//! The exact beam's sweep and mass matrix for a beam in the XZ plane
//! (hub, loads and beam there): every joint turns about Y, so a link is an
//! angle and each cross product one number; the same sums as
//! `chain::Chain::sweep` and `mass_into`, a quarter of the work (a unit test
//! there holds the two to each other).

use super::chain::{Chain, Loads, Sweep};
use super::mass::MassScratch;
use super::vec3::{V3, add, axpy, rotate, scale};

impl Chain {
    /// [`Chain::sweep`] for a beam in the XZ plane: every joint turns about
    /// Y, so a link is an angle, its tangent (sin θ, cos θ), and every cross
    /// product one component (the same sums, a quarter of the work).
    pub(super) fn sweep_planar(&self, q: &[f64], v: &[f64], loads: Loads, out: &mut Sweep) {
        let (field, push) = (loads.field_m_s2, loads.tip_force_n);
        let (m, h) = (self.link_mass_kg, self.link_m);
        self.joint_angles(q, Some(v), false, &mut out.th, &mut out.th_dot);
        // (a × b)·ŷ for vectors in the XZ plane
        let cy = |a: V3, b: V3| a[2] * b[0] - a[0] * b[2];
        let ((mut s, mut c), mut om) = ((0.0, 1.0), 0.0);
        let (mut r, mut r_dot) = ([0.0; 3], [loads.clamp_vel_m_s[0], 0.0, 0.0]);
        out.max_joint_rad = (0.0, 0);
        for j in 0..self.links {
            let (dth, dom) = (out.th[j], out.th_dot[j]);
            if dth.abs() > out.max_joint_rad.0 {
                out.max_joint_rad = (dth.abs(), j);
            }
            (s, c) = rotate((s, c), dth);
            om += dom;
            let (t, wxt) = ([s, 0.0, c], [om * c, 0.0, -om * s]);
            out.link(j, h, (&mut r, &mut r_dot), t, wxt);
        }
        let mt = self.tip_mass_kg;
        out.tip(r, r_dot);
        let (mut mass, mut moment, mut p) = (mt, scale(mt, r), scale(mt, r_dot));
        let mut hy = mt * cy(r, r_dot);
        let f_moment = cy(r, push);
        for j in (0..self.links).rev() {
            let (c, c_dot) = (out.centre[j], out.centre_dot[j]);
            mass += m;
            axpy(&mut moment, m, c);
            axpy(&mut p, m, c_dot);
            hy += m * cy(c, c_dot);
            let (o, o_dot) = (out.node[j], out.node_dot[j]);
            out.joint_momentum[j] = hy - cy(o, p);
            // ∂T/∂θ, then the loads' moment
            out.joint_force[j] =
                -cy(o_dot, p) + cy(add(moment, scale(-mass, o)), field) + f_moment - cy(o, push);
        }
        out.first_moment_kg_m = moment;
        out.linear_momentum_kg_m_s = p;
        out.project(self, false, v);
    }

    /// [`Chain::mass_into`] in the XZ plane: M = WᵀW with W the points'
    /// Jacobians weighted by √m, two rows a point. Joint a moves a point p
    /// outboard of it by ŷ × (p − o_a) = ((p − o_a)_z, −(p − o_a)_x), so with
    /// the running sums Aₖ = Σβ_ak and Bₖ = Σβ_ak o_a over the joints passed,
    /// a point's column k is (Aₖp_z − B_kz, −(Aₖp_x − B_kx)).
    pub(super) fn mass_planar(&self, q: &[f64], out: &mut MassScratch) {
        let (nk, stride, ns) = (self.n_bend, self.nq(), self.links);
        let (m, h, mt) = (self.link_mass_kg, self.link_m, self.tip_mass_kg);
        let rows = 2 * ns + 2;
        let (sm, smt) = (m.sqrt(), mt.sqrt());
        self.joint_angles(q, None, false, &mut out.th, &mut []);
        out.max_joint_rad = (0.0, 0);
        for k in 0..nk {
            out.a[k] = [0.0; 3];
            out.b[k] = [0.0; 3];
        }
        let (mut s, mut c) = (0.0, 1.0);
        // the node (x, z) and the first moment
        let (mut r, mut moment) = ([0.0; 2], [0.0; 2]);
        for j in 0..ns {
            let dth = out.th[j];
            if dth.abs() > out.max_joint_rad.0 {
                out.max_joint_rad = (dth.abs(), j);
            }
            for k in 0..nk {
                let bt = self.beta_t[k * ns + j];
                out.a[k][0] += bt;
                out.b[k][0] += bt * r[0];
                out.b[k][2] += bt * r[1];
            }
            (s, c) = rotate((s, c), dth);
            let cen = [r[0] + 0.5 * h * s, r[1] + 0.5 * h * c];
            moment = [moment[0] + m * cen[0], moment[1] + m * cen[1]];
            out.planar_rows(nk, rows, 2 * j, sm, cen);
            r = [r[0] + h * s, r[1] + h * c];
        }
        out.tip_m = [r[0], 0.0, r[1]];
        out.first_moment_kg_m = [moment[0] + mt * r[0], 0.0, moment[1] + mt * r[1]];
        out.planar_rows(nk, rows, 2 * ns, smt, r);
        for k in 0..nk {
            let w = &out.weighted[k * rows..(k + 1) * rows];
            let links: f64 = (0..ns).map(|j| w[2 * j]).sum();
            out.hub_coupling[k] = [sm * links + smt * w[2 * ns], 0.0];
        }
        out.gram(nk, stride, rows);
    }
}

impl MassScratch {
    /// Rows `row` and `row + 1` of W (of `rows` a coordinate) for the point
    /// `p` (x, z) weighted by `w` = √m.
    #[inline]
    fn planar_rows(&mut self, nk: usize, rows: usize, row: usize, w: f64, p: [f64; 2]) {
        for k in 0..nk {
            let (a, b) = (self.a[k][0], self.b[k]);
            let dst = &mut self.weighted[k * rows + row..k * rows + row + 2];
            dst[0] = w * (a * p[1] - b[2]);
            dst[1] = -w * (a * p[0] - b[0]);
        }
    }
}
