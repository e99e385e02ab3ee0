//! The exact beam's sweep and mass matrix for a beam in the XZ plane
//! (hub, loads and beam there): every joint turns about Y, so a link is an
//! angle and each cross product one number; the same sums as
//! `chain::Chain::sweep` and `mass_into`, a quarter of the work (a unit test
//! there holds the two to each other).

use super::chain::{Chain, MassScratch, Sweep, V3, add, axpy, scale};

impl Chain {
    /// [`Chain::sweep`] for a beam in the XZ plane: every joint turns about
    /// Y, so a link is an angle, its tangent (sin θ, cos θ), and every cross
    /// product one component (the same sums, a quarter of the work).
    pub(super) fn sweep_planar(&self, q: &[f64], v: &[f64], field: V3, push: V3, out: &mut Sweep) {
        let (nk, per) = (self.n_bend, self.nq());
        let (m, h) = (self.link_mass_kg, self.link_m);
        // (a × b)·ŷ for vectors in the XZ plane
        let cy = |a: V3, b: V3| a[2] * b[0] - a[0] * b[2];
        let (mut th, mut om) = (0.0, 0.0);
        let (mut r, mut r_dot) = ([0.0; 3], [0.0; 3]);
        out.kinetic_j = 0.0;
        out.max_joint_rad = (0.0, 0);
        for j in 0..self.links {
            let row = &self.beta[j * per..j * per + nk];
            let (mut dth, mut dom) = (0.0, 0.0);
            for k in 0..nk {
                dth += row[k] * q[k];
                dom += row[k] * v[k];
            }
            if dth.abs() > out.max_joint_rad.0 {
                out.max_joint_rad = (dth.abs(), j);
            }
            th += dth;
            om += dom;
            let (s, c) = th.sin_cos();
            let (t, wxt) = ([s, 0.0, c], [om * c, 0.0, -om * s]);
            out.link(j, h, m, (&mut r, &mut r_dot), t, wxt);
        }
        let mt = self.tip_mass_kg;
        out.tip(mt, r, r_dot);
        let (mut mass, mut moment, mut p) = (mt, scale(mt, r), scale(mt, r_dot));
        let mut hy = mt * cy(r, r_dot);
        let f_moment = cy(r, push);
        out.momentum[..nk].fill(0.0);
        out.dt_dq[..nk].fill(0.0);
        out.load[..nk].fill(0.0);
        for j in (0..self.links).rev() {
            let (c, c_dot) = (out.centre[j], out.centre_dot[j]);
            mass += m;
            axpy(&mut moment, m, c);
            axpy(&mut p, m, c_dot);
            hy += m * cy(c, c_dot);
            let (o, o_dot) = (out.node[j], out.node_dot[j]);
            let pi = hy - cy(o, p);
            let dtheta = -cy(o_dot, p);
            let tau = cy(add(moment, scale(-mass, o)), field) + f_moment - cy(o, push);
            let row = &self.beta[j * per..j * per + nk];
            for k in 0..nk {
                out.momentum[k] += row[k] * pi;
                out.dt_dq[k] += row[k] * dtheta;
                out.load[k] += row[k] * tau;
            }
        }
        out.first_moment_kg_m = moment;
        out.linear_momentum_kg_m_s = p;
    }

    /// [`Chain::mass_into`] in the XZ plane: each Jacobian column of a point
    /// p is Aₖ ŷ × p − Bₖ with Aₖ a number and Bₖ in the plane.
    pub(super) fn mass_planar(&self, q: &[f64], out: &mut MassScratch) {
        let (nk, per, stride) = (self.n_bend, self.nq(), self.nq());
        let (m, h) = (self.link_mass_kg, self.link_m);
        for k in 0..nk {
            out.a[k] = [0.0; 3];
            out.b[k] = [0.0; 3];
        }
        for i in 0..nk {
            out.mass[i * stride..i * stride + nk].fill(0.0);
        }
        out.first_moment_kg_m = [0.0; 3];
        out.max_joint_rad = (0.0, 0);
        let mut th = 0.0;
        let mut r = [0.0; 3];
        for j in 0..self.links {
            let row = &self.beta[j * per..j * per + nk];
            let dth: f64 = (0..nk).map(|k| row[k] * q[k]).sum();
            if dth.abs() > out.max_joint_rad.0 {
                out.max_joint_rad = (dth.abs(), j);
            }
            th += dth;
            // ŷ × o = (o_z, 0, −o_x), kept in a[k][0] (A) and b[k] (B)
            for k in 0..nk {
                out.a[k][0] += row[k];
                out.b[k][0] += row[k] * r[2];
                out.b[k][2] -= row[k] * r[0];
            }
            let (s, c) = th.sin_cos();
            let cen = [r[0] + 0.5 * h * s, 0.0, r[2] + 0.5 * h * c];
            axpy(&mut out.first_moment_kg_m, m, cen);
            for k in 0..nk {
                let a = out.a[k][0];
                out.jc[k] = [a * cen[2] - out.b[k][0], 0.0, -a * cen[0] - out.b[k][2]];
            }
            for k in 0..nk {
                let jk = out.jc[k];
                for l in k..nk {
                    out.mass[k * stride + l] += m * (jk[0] * out.jc[l][0] + jk[2] * out.jc[l][2]);
                }
            }
            r = [r[0] + h * s, 0.0, r[2] + h * c];
        }
        let mt = self.tip_mass_kg;
        axpy(&mut out.first_moment_kg_m, mt, r);
        out.tip_m = r;
        for k in 0..nk {
            let a = out.a[k][0];
            out.jc[k] = [a * r[2] - out.b[k][0], 0.0, -a * r[0] - out.b[k][2]];
        }
        for k in 0..nk {
            for l in k..nk {
                out.mass[k * stride + l] +=
                    mt * (out.jc[k][0] * out.jc[l][0] + out.jc[k][2] * out.jc[l][2]);
                out.mass[l * stride + k] = out.mass[k * stride + l];
            }
        }
    }
}
