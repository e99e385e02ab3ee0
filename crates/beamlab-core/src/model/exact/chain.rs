//! The exact beam's kinematics: a chain of rigid links whose joint rotations
//! follow a Galerkin expansion of the curvature field.
//!
//! The beam is cut into S links of length h = L/S. Link j is straight,
//! centred at s = (j + ½)h; its orientation is the clamp's rotated by three
//! joints per link, about the body's Y (bending along X), X (bending along Y)
//! and Z (twist). Each joint angle is linear in the coordinates: the curvature
//! κ(s) = Σ qₖ Bₖ(s) integrated over the joint's stretch of the beam, so the
//! angles are exact integrals of the mode shapes' slopes (φ′) and of the twist
//! shapes, and a link's angle in the small-amplitude limit is φ′ at its centre
//! exactly. Links never stretch, so the beam is inextensible by construction;
//! the only approximation in the geometry is the links' straightness, O(h²).
//!
//! One sweep from the clamp to the tip gives, for a state (q, q̇) and a
//! uniform acceleration field (gravity less the hub's acceleration): the
//! momentum M(q)q̇, the kinetic energy's gradient ∂T/∂q at fixed q̇, the field's
//! generalised force and the tip's Jacobian; and, when asked, the mass matrix.
//! Each joint is a revolute axis u in space, so a point p after it moves by
//! u × (p − o) per radian (o the joint's node): running sums Aₖ = Σβuₖ and
//! Bₖ = Σβ u × o make every Jacobian column Aₖ × p − Bₖ, O(S·N) per sweep.

use super::dense;
pub(super) use super::vec3::V3;
use super::vec3::{add, axpy, cross, dot, scale, turn};

/// Which coordinates a joint's angle depends on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Group {
    /// Bending along X (rotation about the body's Y axis).
    BendX,
    /// Bending along Y (rotation about the body's X axis, sign reversed).
    BendY,
    /// Twist (rotation about the beam's axis).
    Twist,
}

/// The chain's fixed geometry: links, joints and how the angles follow q.
#[derive(Debug, Clone)]
pub struct Chain {
    /// Links S.
    pub links: usize,
    /// Link length h (m).
    pub link_m: f64,
    /// Bending coordinates per direction.
    pub n_bend: usize,
    /// Twist coordinates.
    pub n_twist: usize,
    /// Mass of one link (kg), at its centre.
    pub link_mass_kg: f64,
    /// Rotary inertia of one link about its own axis (kg·m²).
    pub link_twist_inertia_kg_m2: f64,
    /// The tip's point mass (kg).
    pub tip_mass_kg: f64,
    /// Joint angle per coordinate: per link, n_bend (about Y, for the X
    /// group), n_bend (about X, Y group) then n_twist values.
    pub(super) beta: Vec<f64>,
    /// The same table by coordinate: coordinate k's joint angles over the
    /// links, contiguous (`joints`).
    pub(super) beta_t: Vec<f64>,
}

/// What a sweep is taken under: the uniform field (gravity less the hub's
/// acceleration, in the clamp's frame), the force on the tip, and the
/// clamp's velocity (zero on a position-driven hub, whose frame the sweep
/// works in; a free hub's own, so that the momenta and ∂T/∂q are the
/// absolute ones, docs/exact.md §2).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Loads {
    /// The uniform field (m/s²).
    pub field_m_s2: V3,
    /// The force on the tip (N).
    pub tip_force_n: V3,
    /// The clamp's velocity (m/s).
    pub clamp_vel_m_s: V3,
}

/// Output of one sweep, and its scratch.
#[derive(Debug, Clone)]
pub struct Sweep {
    /// M(q) q̇: the momentum conjugate to q.
    pub momentum: Vec<f64>,
    /// ∂T/∂q at fixed q̇ plus the generalised force of the uniform field and
    /// of the tip force: all of the step's force but the springs' and the
    /// dampers'.
    pub force: Vec<f64>,
    /// The tip's position relative to the clamp (m), z along the beam.
    pub tip_m: V3,
    /// The tip's velocity relative to the clamp (m/s).
    pub tip_vel_m_s: V3,
    /// Kinetic energy relative to the clamp (J).
    pub kinetic_j: f64,
    /// Σ m p: the masses' first moment about the clamp (kg·m).
    pub first_moment_kg_m: V3,
    /// Σ m ṗ: the linear momentum relative to the clamp (kg·m/s).
    pub linear_momentum_kg_m_s: V3,
    /// The largest joint angle (rad) and the link it turns.
    pub max_joint_rad: (f64, usize),
    // per joint: axis, angular velocity after it; per link: node, its
    // velocity, centre, centre's velocity, tangent, spin
    pub(super) u: Vec<V3>,
    pub(super) omega: Vec<V3>,
    pub(super) node: Vec<V3>,
    pub(super) node_dot: Vec<V3>,
    pub(super) centre: Vec<V3>,
    pub(super) centre_dot: Vec<V3>,
    pub(super) tangent: Vec<V3>,
    pub(super) spin: Vec<f64>,
    // per joint, by group (`joints`): angle, rate, and from the backward
    // pass its momentum, ∂T/∂θ and load
    pub(super) th: Vec<f64>,
    pub(super) th_dot: Vec<f64>,
    pub(super) joint_momentum: Vec<f64>,
    pub(super) joint_force: Vec<f64>,
}

impl Sweep {
    /// Scratch for a chain of `links` links and `nq` coordinates.
    pub fn new(links: usize, nq: usize) -> Self {
        Self {
            momentum: vec![0.0; nq],
            force: vec![0.0; nq],
            tip_m: [0.0; 3],
            tip_vel_m_s: [0.0; 3],
            kinetic_j: 0.0,
            first_moment_kg_m: [0.0; 3],
            linear_momentum_kg_m_s: [0.0; 3],
            max_joint_rad: (0.0, 0),
            u: vec![[0.0; 3]; 3 * links],
            omega: vec![[0.0; 3]; 3 * links],
            node: vec![[0.0; 3]; links],
            node_dot: vec![[0.0; 3]; links],
            centre: vec![[0.0; 3]; links],
            centre_dot: vec![[0.0; 3]; links],
            tangent: vec![[0.0; 3]; links],
            spin: vec![0.0; links],
            th: vec![0.0; 3 * links],
            th_dot: vec![0.0; 3 * links],
            joint_momentum: vec![0.0; 3 * links],
            joint_force: vec![0.0; 3 * links],
        }
    }
}

impl Sweep {
    /// The coordinates' momentum and force (∂T/∂q and loads) from the joints', and the
    /// kinetic energy ½ q̇·p at the rates `v`.
    pub(super) fn project(&mut self, chain: &Chain, spatial: bool, v: &[f64]) {
        chain.project(&self.joint_momentum, spatial, &mut self.momentum);
        chain.project(&self.joint_force, spatial, &mut self.force);
        let nk = chain.active(spatial);
        self.kinetic_j = 0.5 * dense::dot(&v[..nk], &self.momentum[..nk]);
    }

    /// Records link `j` (length `h`) starting at the node `r` moving at
    /// `r_dot`, along `t` turning at ω × t = `wxt`, and moves the node to the
    /// link's end.
    #[inline]
    pub(super) fn link(
        &mut self,
        j: usize,
        h: f64,
        (r, r_dot): (&mut V3, &mut V3),
        t: V3,
        wxt: V3,
    ) {
        self.node[j] = *r;
        self.node_dot[j] = *r_dot;
        self.centre[j] = add(*r, scale(0.5 * h, t));
        self.centre_dot[j] = add(*r_dot, scale(0.5 * h, wxt));
        *r = add(*r, scale(h, t));
        *r_dot = add(*r_dot, scale(h, wxt));
    }

    /// Records the tip at the chain's end.
    #[inline]
    pub(super) fn tip(&mut self, r: V3, r_dot: V3) {
        self.tip_m = r;
        self.tip_vel_m_s = r_dot;
    }
}

impl Chain {
    /// The chain of `links` links on a beam of `length_m` whose bending
    /// coordinates follow the slopes `slope(r, s)` of n_bend mode shapes and
    /// whose twist follows `twist(i, s)` (angle per unit coordinate).
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        length_m: f64,
        links: usize,
        n_bend: usize,
        n_twist: usize,
        linear_density_kg_m: f64,
        twist_inertia_kg_m: f64,
        tip_mass_kg: f64,
        slope: impl Fn(usize, f64) -> f64,
        twist: impl Fn(usize, f64) -> f64,
    ) -> Self {
        let h = length_m / links as f64;
        let per = 2 * n_bend + n_twist;
        let mut beta = Vec::with_capacity(links * per);
        for j in 0..links {
            let a = if j == 0 { 0.0 } else { (j as f64 - 0.5) * h };
            let b = (j as f64 + 0.5) * h;
            for r in 0..n_bend {
                beta.push(slope(r, b) - slope(r, a));
            }
            for r in 0..n_bend {
                // deflection along +Y is a turn about −X
                beta.push(-(slope(r, b) - slope(r, a)));
            }
            for i in 0..n_twist {
                beta.push(twist(i, b) - twist(i, a));
            }
        }
        let beta_t = (0..per)
            .flat_map(|k| (0..links).map(move |j| (j, k)))
            .map(|(j, k)| beta[j * per + k])
            .collect();
        Self {
            beta_t,
            links,
            link_m: h,
            n_bend,
            n_twist,
            link_mass_kg: linear_density_kg_m * h,
            link_twist_inertia_kg_m2: twist_inertia_kg_m * h,
            tip_mass_kg,
            beta,
        }
    }

    /// Coordinates in all: X bending, Y bending, twist.
    pub fn nq(&self) -> usize {
        2 * self.n_bend + self.n_twist
    }

    /// The joints of one link in order: (body axis, first coordinate, count).
    pub(super) fn joints(&self, spatial: bool) -> &'static [(usize, Group)] {
        const ALL: [(usize, Group); 3] = [(1, Group::BendX), (0, Group::BendY), (2, Group::Twist)];
        if spatial { &ALL } else { &ALL[..1] }
    }

    pub(super) fn group_range(&self, g: Group) -> (usize, usize) {
        let n = self.n_bend;
        match g {
            Group::BendX => (0, n),
            Group::BendY => (n, n),
            Group::Twist => (2 * n, self.n_twist),
        }
    }

    /// Coordinates the sweep touches: X bending only (planar), or all.
    pub fn active(&self, spatial: bool) -> usize {
        if spatial { self.nq() } else { self.n_bend }
    }

    /// The nodes for `q`, for drawing: `out` gets S + 1 positions (m) from
    /// the clamp to the tip, `frames` (if given) each link's frame.
    pub fn nodes_into(
        &self,
        q: &[f64],
        spatial: bool,
        out: &mut Vec<V3>,
        mut frames: Option<&mut Vec<[V3; 3]>>,
    ) {
        out.clear();
        if let Some(f) = frames.as_deref_mut() {
            f.clear();
        }
        let per = self.nq();
        let mut frame = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let mut r = [0.0; 3];
        out.push(r);
        for j in 0..self.links {
            let row = &self.beta[j * per..(j + 1) * per];
            for &(axis, g) in self.joints(spatial) {
                let (k0, n) = self.group_range(g);
                let th: f64 = (0..n).map(|i| row[k0 + i] * q[k0 + i]).sum();
                turn(&mut frame, axis, th);
            }
            if let Some(f) = frames.as_deref_mut() {
                f.push(frame);
            }
            axpy(&mut r, self.link_m, frame[2]);
            out.push(r);
        }
    }

    /// One sweep at (q, q̇) in the uniform field `field_m_s2` (gravity less
    /// the hub's acceleration, in the clamp's frame) with `tip_force_n` on
    /// the tip. Forward from the clamp: the joints' axes and the links'
    /// motion. Back from the tip: the outboard mass's momentum P, angular
    /// momentum H, first moment and weight, from which each joint's
    /// momentum, ∂T/∂θ and load follow in O(1) (docs/exact.md §2), then
    /// spread over the coordinates by β.
    pub fn sweep(&self, q: &[f64], v: &[f64], loads: Loads, spatial: bool, out: &mut Sweep) {
        if !spatial {
            return self.sweep_planar(q, v, loads, out);
        }
        let Loads {
            field_m_s2,
            tip_force_n,
            clamp_vel_m_s,
        } = loads;
        let ns = self.links;
        let joints = self.joints(spatial);
        let (m, ct, h) = (
            self.link_mass_kg,
            self.link_twist_inertia_kg_m2,
            self.link_m,
        );
        self.joint_angles(q, Some(v), spatial, &mut out.th, &mut out.th_dot);
        let mut frame = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let (mut r, mut r_dot, mut omega) = ([0.0; 3], clamp_vel_m_s, [0.0; 3]);
        out.max_joint_rad = (0.0, 0);
        for j in 0..ns {
            let mut turned = 0.0f64;
            for (ji, &(axis, _)) in joints.iter().enumerate() {
                let (th, th_dot) = (out.th[ji * ns + j], out.th_dot[ji * ns + j]);
                turned = turned.max(th.abs());
                out.u[3 * j + ji] = frame[axis];
                axpy(&mut omega, th_dot, frame[axis]);
                out.omega[3 * j + ji] = omega;
                turn(&mut frame, axis, th);
            }
            if turned > out.max_joint_rad.0 {
                out.max_joint_rad = (turned, j);
            }
            let t = frame[2];
            out.tangent[j] = t;
            out.spin[j] = dot(omega, t);
            out.link(j, h, (&mut r, &mut r_dot), t, cross(omega, t));
        }
        let mt = self.tip_mass_kg;
        out.tip(r, r_dot);
        // back from the tip: what lies outboard of each joint
        let (mut mass, mut moment, mut p, mut hm) = (
            mt,
            scale(mt, r),
            scale(mt, r_dot),
            scale(mt, cross(r, r_dot)),
        );
        // the tip force's moment about the clamp, r × F, and F
        let f_moment = cross(r, tip_force_n);
        for j in (0..ns).rev() {
            let (c, c_dot, t) = (out.centre[j], out.centre_dot[j], out.tangent[j]);
            mass += m;
            axpy(&mut moment, m, c);
            axpy(&mut p, m, c_dot);
            hm = add(
                hm,
                add(scale(m, cross(c, c_dot)), scale(ct * out.spin[j], t)),
            );
            let (o, o_dot) = (out.node[j], out.node_dot[j]);
            // angular momentum about the node, and the loads' moment there
            let l = add(hm, scale(-1.0, cross(o, p)));
            let weight = cross(add(moment, scale(-mass, o)), field_m_s2);
            let push = add(f_moment, scale(-1.0, cross(o, tip_force_n)));
            let odp = cross(o_dot, p);
            for ji in 0..joints.len() {
                let (u, w) = (out.u[3 * j + ji], out.omega[3 * j + ji]);
                out.joint_momentum[ji * ns + j] = dot(u, l);
                // ∂T/∂θ and the loads' moment about the joint's axis
                out.joint_force[ji * ns + j] =
                    dot(cross(w, u), l) - dot(u, odp) + dot(u, add(weight, push));
            }
        }
        out.first_moment_kg_m = moment;
        out.linear_momentum_kg_m_s = p;
        out.project(self, spatial, v);
    }
}

/// A chain for the unit tests: 9 links whose bending follows slopes s, s²,
/// s³ (any smooth field serves) and twist sin(s), sin(2s).
#[cfg(test)]
pub(super) fn test_chain() -> Chain {
    let slope = |r: usize, s: f64| s.powi(r as i32 + 1);
    let twist = |i: usize, s: f64| ((i + 1) as f64 * s).sin();
    Chain::new(0.5, 9, 3, 2, 0.3, 1e-4, 0.05, slope, twist)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn chain() -> Chain {
        test_chain()
    }

    #[test]
    fn the_planar_sweep_is_the_spatial_one_on_a_planar_state() {
        let c = chain();
        let nq = c.nq();
        let mut q = vec![0.0; nq];
        let mut v = vec![0.0; nq];
        q[..3].copy_from_slice(&[0.9, -0.4, 0.3]);
        v[..3].copy_from_slice(&[1.5, 0.7, -2.0]);
        let field = [3.0, 0.0, -9.81];
        let push = [0.2, 0.0, 0.1];
        let (mut a, mut b) = (Sweep::new(9, nq), Sweep::new(9, nq));
        let loads = Loads {
            field_m_s2: field,
            tip_force_n: push,
            clamp_vel_m_s: [0.4, 0.0, 0.0],
        };
        c.sweep(&q, &v, loads, false, &mut a);
        c.sweep(&q, &v, loads, true, &mut b);
        for k in 0..3 {
            for (x, y) in [(a.momentum[k], b.momentum[k]), (a.force[k], b.force[k])] {
                assert!((x - y).abs() < 1e-12 * (1.0 + y.abs()), "{x} against {y}");
            }
        }
        // out of the plane, the forces vanish: the planar state stays planar
        for k in 3..nq {
            assert!(b.force[k].abs() < 1e-12 && b.momentum[k].abs() < 1e-12);
        }
        assert!((a.kinetic_j - b.kinetic_j).abs() < 1e-14);
    }

    #[test]
    fn the_kinetic_gradient_is_the_derivative_of_the_kinetic_energy() {
        // ∂T/∂q at fixed q̇, against central differences of T, in 3D
        let c = chain();
        let nq = c.nq();
        let q: Vec<f64> = (0..nq)
            .map(|i| 0.3 * ((i * 7 % 5) as f64 - 2.0) / 2.0)
            .collect();
        let v: Vec<f64> = (0..nq).map(|i| ((i * 3 % 4) as f64 - 1.5) * 0.8).collect();
        let mut s = Sweep::new(9, nq);
        c.sweep(&q, &v, Loads::default(), true, &mut s);
        // without a field or a push, the force is ∂T/∂q alone
        let grad = s.force.clone();
        let h = 1e-6;
        for k in 0..nq {
            let t = |d: f64| {
                let mut qq = q.clone();
                qq[k] += d;
                let mut s = Sweep::new(9, nq);
                c.sweep(&qq, &v, Loads::default(), true, &mut s);
                s.kinetic_j
            };
            let fd = (t(h) - t(-h)) / (2.0 * h);
            assert!(
                (fd - grad[k]).abs() < 1e-7 * (1.0 + fd.abs()),
                "q{k}: {} against {fd}",
                grad[k]
            );
        }
    }
}
