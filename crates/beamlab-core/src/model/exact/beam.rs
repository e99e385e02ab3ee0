//! The geometrically exact beam as a run steps it: state, the implicit
//! midpoint step, and what it reports.
//!
//! The coordinates q are the Galerkin model's (bending along X and along Y
//! in the clamped–free modes) plus twist amplitudes; the chain (`chain`)
//! turns them into the beam's exact shape. The elastic energy ½qᵀKq is exact
//! in these coordinates (K is the Galerkin stiffness, and GJ on the twist),
//! so the nonlinearity is all in the kinetic energy and in the weight, which
//! the chain integrates link by link.
//!
//! The step is the implicit midpoint rule on (q, p), p = M(q)q̇, which is
//! symplectic: without damping and with the hub still, energy oscillates at
//! O(dt²) and does not drift. The midpoint velocity is found by Newton's
//! method with the matrix M + (dt/2)C + (dt²/4)K, M taken at the step's
//! start (factored once a step; each iteration is one O(S·N) sweep). The hub's
//! acceleration enters as a uniform field, gravity less the acceleration, in
//! the hub's frame. While the hub, the loads and the beam stay in the XZ
//! plane, only the X coordinates are stepped: the out-of-plane and twist
//! forces vanish there exactly, by symmetry.

use super::chain::{Chain, Loads, Sweep};
use super::dense;
use super::hub::FreeHub;
use super::mass::MassScratch;
use crate::model::error::ModelError;
use crate::model::galerkin::Galerkin;
use crate::model::linear_axis::LinearAxis;
use crate::model::params::{Drive, Gravity, ModelParams, STANDARD_GRAVITY};

/// Twist shapes carried by the exact beam: sin((2i − 1)πs/2L), i = 1..3.
pub const TWIST_MODES: usize = 3;
/// Links of the chain drawn on screen (the model's own field, finer).
pub const DRAWN_LINKS: usize = 64;
/// A joint turning more than this (rad) means the links no longer resolve
/// the curvature.
pub const MAX_JOINT_RAD: f64 = 0.5;
/// Newton iterations before a step is refused.
pub const MAX_ITERATIONS: usize = 40;
/// The iteration at which a slow step refreshes Newton's matrix.
pub const SLOW_ITERATIONS: usize = 8;
/// Newton's relative tolerance on the midpoint velocity.
pub const TOLERANCE: f64 = 1e-10;

/// Where [`ExactBeam::residual`] writes.
#[derive(Clone, Copy)]
pub(super) enum Resid {
    Rhs,
    Base,
    Column(usize),
}

type V3 = [f64; 3];

/// A geometrically exact beam on a position- or force-driven hub.
#[derive(Debug, Clone)]
pub struct ExactBeam {
    pub(super) chain: Chain,
    pub(super) drawn: Chain,
    pub(super) nq: usize,
    pub(super) length_m: f64,
    pub(super) dt_s: f64,
    /// K, row-major nq × nq.
    pub(super) stiffness: Vec<f64>,
    /// C, row-major nq × nq: the linear model's modal damping.
    pub(super) damping: Vec<f64>,
    pub(super) gravity_m_s2: V3,
    pub(super) q: Vec<f64>,
    pub(super) p: Vec<f64>,
    pub(super) v: Vec<f64>,
    pub(super) accel: Vec<f64>,
    /// The last three steps' midpoint velocities (rows of nq, newest first)
    /// and how many of them follow on from one another.
    pub(super) past_vm: Vec<f64>,
    pub(super) past_steps: usize,
    pub(super) spatial: bool,
    pub(super) sweep: Sweep,
    pub(super) mass: MassScratch,
    /// The factor of the mass matrix at the current q.
    pub(super) mass_factor: Vec<f64>,
    /// Newton's matrix: Cholesky-factored from the mass matrix, or
    /// LU-factored by differences.
    pub(super) newton: Vec<f64>,
    pub(super) pivot: Vec<usize>,
    pub(super) vm: Vec<f64>,
    pub(super) force: Vec<f64>,
    pub(super) r0: Vec<f64>,
    /// A force-driven hub (`hub`), None on a position-driven one.
    pub(super) hub: Option<FreeHub>,

    pub(super) q_mid: Vec<f64>,
    pub(super) rhs: Vec<f64>,
    /// First moment Σmp of the straight beam (kg·m), for the weight's zero.
    pub(super) straight_moment_kg_m: V3,
    /// Energy dissipated and work done by the hub (J).
    pub dissipated_j: f64,
    /// Work of the hub's acceleration and of the tip force on the beam (J).
    pub work_j: f64,
    /// Newton iterations of the last step.
    pub iterations: usize,
}

impl ExactBeam {
    /// The exact beam of `params` with `links` links, on the Galerkin
    /// matrices `g` and the linear directions `axes` (their modal damping).
    pub fn new(
        params: &ModelParams,
        g: &Galerkin,
        axes: &[LinearAxis],
        links: usize,
        dt_s: f64,
    ) -> Result<Self, ModelError> {
        let b = &params.beam;
        let (l, n) = (b.length_m, g.n());
        let slope = |r: usize, s: f64| g.modes[r].eval(s, l).d1;
        let twist = |i: usize, s: f64| {
            let k = (2 * i + 1) as f64 * std::f64::consts::PI / (2.0 * l);
            (k * s).sin()
        };
        let build = |links| {
            Chain::new(
                l,
                links,
                n,
                TWIST_MODES,
                b.linear_density_kg_m,
                b.twist_inertia_kg_m,
                b.tip_mass_kg,
                slope,
                twist,
            )
        };
        let chain = build(links);
        let nq = chain.nq();
        let (stiffness, damping) = super::linear::matrices(params, g, axes, TWIST_MODES, dt_s)?;
        let gz = match params.gravity {
            Gravity::Off => 0.0,
            // the clamp's frame has z along the beam: up when upright
            Gravity::Upright => -STANDARD_GRAVITY,
            Gravity::Hanging => STANDARD_GRAVITY,
        };
        let mut beam = Self {
            drawn: build(DRAWN_LINKS),
            chain,
            nq,
            length_m: l,
            dt_s,
            stiffness,
            damping,
            gravity_m_s2: [0.0, 0.0, gz],
            q: vec![0.0; nq],
            p: vec![0.0; nq],
            v: vec![0.0; nq],
            accel: vec![0.0; nq],
            past_vm: vec![0.0; 3 * nq],
            past_steps: 0,
            spatial: false,
            sweep: Sweep::new(links, nq),
            mass: MassScratch::new(links, nq),
            mass_factor: vec![0.0; nq * nq],
            newton: vec![0.0; nq * nq],
            pivot: vec![0; nq],
            vm: vec![0.0; nq],
            force: vec![0.0; nq],
            r0: vec![0.0; nq],
            hub: matches!(params.hub.drive, Drive::Force { .. }).then(|| {
                let beam_kg = b.linear_density_kg_m * l + b.tip_mass_kg;
                FreeHub::new([params.hub.mass_x_kg, params.hub.mass_y_kg], beam_kg, nq)
            }),

            q_mid: vec![0.0; nq],
            rhs: vec![0.0; nq],
            straight_moment_kg_m: [0.0; 3],
            dissipated_j: 0.0,
            work_j: 0.0,
            iterations: 0,
        };
        beam.refresh_from_velocity()?;
        beam.straight_moment_kg_m = beam.sweep.first_moment_kg_m;
        Ok(beam)
    }

    /// Coordinates in all (X bending, Y bending, twist).
    pub fn nq(&self) -> usize {
        self.nq
    }

    /// Straight and at rest, the bookkeeping cleared.
    pub fn reset(&mut self) {
        self.q.fill(0.0);
        self.v.fill(0.0);
        self.accel.fill(0.0);
        self.spatial = false;
        self.dissipated_j = 0.0;
        self.work_j = 0.0;
        if let Some(h) = self.hub.as_mut() {
            h.reset();
        }
        // a straight beam's mass matrix is positive definite
        let _ = self.refresh_from_velocity();
    }

    /// Puts a free hub at `pos_m` moving at `vel_m_s` with the beam on it
    /// (nothing on a position drive).
    pub fn place_hub(&mut self, pos_m: [f64; 2], vel_m_s: [f64; 2]) {
        let Some(h) = self.hub.as_mut() else {
            return;
        };
        h.pos_m = pos_m;
        h.vel_m_s = vel_m_s;
        if vel_m_s[1] != 0.0 {
            self.spatial = true;
        }
        // a straight beam's mass matrix is positive definite
        let _ = self.refresh_from_velocity();
    }

    /// Sets one bending direction's coordinates and rates (0 = X, 1 = Y),
    /// or the twist's (2).
    pub fn set_coordinates(
        &mut self,
        group: usize,
        q: &[f64],
        q_dot: &[f64],
    ) -> Result<(), ModelError> {
        let n = self.chain.n_bend;
        let (start, len) = match group {
            0 => (0, n),
            1 => (n, n),
            _ => (2 * n, TWIST_MODES),
        };
        for i in 0..len {
            self.q[start + i] = q.get(i).copied().unwrap_or(0.0);
            self.v[start + i] = q_dot.get(i).copied().unwrap_or(0.0);
        }
        if group > 0 && (q.iter().chain(q_dot).any(|&x| x != 0.0)) {
            self.spatial = true;
        }
        self.accel.fill(0.0);
        self.refresh_from_velocity()
    }

    /// One bending direction's coordinates and their rates (0 = X, 1 = Y),
    /// as `set_coordinates` takes them.
    pub fn bending_state(&self, group: usize) -> (&[f64], &[f64]) {
        let n = self.chain.n_bend;
        let at = group.min(1) * n;
        (&self.q[at..][..n], &self.v[at..][..n])
    }

    /// A knock: the tip's momentum jumps by `impulse_n_s` (X, Y).
    pub fn apply_tip_impulse(&mut self, impulse_n_s: [f64; 2]) -> Result<(), ModelError> {
        if impulse_n_s[1] != 0.0 && !self.spatial {
            self.spatial = true;
            self.refresh_from_velocity()?;
        }
        // Jᵀ·impulse: the sweep's load of a tip "force" on a beam at rest
        self.rhs.fill(0.0);
        let kick = Loads {
            tip_force_n: [impulse_n_s[0], impulse_n_s[1], 0.0],
            ..Loads::default()
        };
        self.chain
            .sweep(&self.q, &self.rhs, kick, self.spatial, &mut self.sweep);
        let nk = self.chain.active(self.spatial);
        for k in 0..nk {
            self.p[k] += self.sweep.force[k];
        }
        // the tip moves with a free hub: its momentum takes the impulse too
        if let Some(h) = self.hub.as_mut() {
            h.momentum[0] += impulse_n_s[0];
            h.momentum[1] += impulse_n_s[1];
        }
        self.past_steps = 0;
        self.refresh_from_momentum()
    }

    /// Builds and factors the mass matrix at the current q, sets p = M q̇,
    /// and sweeps there.
    pub(super) fn refresh_from_velocity(&mut self) -> Result<(), ModelError> {
        self.past_steps = 0;
        self.factor_mass()?;
        let loads = Loads {
            field_m_s2: self.gravity_m_s2,
            clamp_vel_m_s: self
                .hub
                .as_ref()
                .map_or([0.0; 3], |h| FreeHub::clamp(h.vel_m_s)),
            ..Loads::default()
        };
        self.chain
            .sweep(&self.q, &self.v, loads, self.spatial, &mut self.sweep);
        let nk = self.chain.active(self.spatial);
        self.p[..nk].copy_from_slice(&self.sweep.momentum[..nk]);
        if let Some(h) = self.hub.as_mut() {
            let pm = self.sweep.linear_momentum_kg_m_s;
            h.momentum = std::array::from_fn(|a| h.mass_kg[a] * h.vel_m_s[a] + pm[a]);
            self.sweep.kinetic_j += 0.5 * (0..2).map(|a| h.vel_m_s[a] * h.momentum[a]).sum::<f64>();
        }
        Ok(())
    }

    /// Builds and factors the mass matrix at the current q and sets
    /// q̇ = M⁻¹p (with a free hub, the augmented matrix's solve for q̇ and
    /// ḣ); the kinetic energy and the tip follow without a sweep.
    pub(super) fn refresh_from_momentum(&mut self) -> Result<(), ModelError> {
        self.factor_mass()?;
        let (nk, nq) = (self.chain.active(self.spatial), self.nq);
        self.v[..nk].copy_from_slice(&self.p[..nk]);
        dense::solve(&self.mass_factor, nk, nq, &mut self.v[..nk]);
        // ½[q̇; ḣ]·[p; p_h]: the hub's share only on a free hub
        let mut hub_j = 0.0;
        if let Some(h) = self.hub.as_mut() {
            let coupling = &self.mass.hub_coupling[..nk];
            h.prepare(&self.mass_factor, nk, nq, coupling);
            h.vel_m_s = h.solve(&mut self.v[..nk], nq, coupling, h.momentum);
            hub_j = 0.5 * (0..2).map(|a| h.vel_m_s[a] * h.momentum[a]).sum::<f64>();
        }
        self.sweep.kinetic_j = 0.5 * dense::dot(&self.v[..nk], &self.p[..nk]) + hub_j;
        self.sweep.tip_m = self.mass.tip_m;
        self.sweep.first_moment_kg_m = self.mass.first_moment_kg_m;
        self.sweep.max_joint_rad = self.mass.max_joint_rad;
        Ok(())
    }

    fn factor_mass(&mut self) -> Result<(), ModelError> {
        self.chain.mass_into(&self.q, self.spatial, &mut self.mass);
        let nk = self.chain.active(self.spatial);
        // the active block only (a planar beam's is a sixth of the buffer)
        for i in 0..nk {
            let row = i * self.nq..i * self.nq + nk;
            self.mass_factor[row.clone()].copy_from_slice(&self.mass.mass[row]);
        }
        if !dense::cholesky(&mut self.mass_factor, nk, self.nq) {
            return Err(ModelError::Numerical(
                "the exact beam's mass matrix is not positive definite".into(),
            ));
        }
        Ok(())
    }

    /// One step of dt under the hub accelerations `acc_start`/`acc_end`
    /// (m/s², X and Y, at the step's ends) and a tip force held over it.
    pub fn step(
        &mut self,
        time_s: f64,
        acc_start: [f64; 2],
        acc_end: [f64; 2],
        tip_force_n: [f64; 2],
    ) -> Result<(), ModelError> {
        let a = [
            0.5 * (acc_start[0] + acc_end[0]),
            0.5 * (acc_start[1] + acc_end[1]),
        ];
        self.advance(time_s, a, tip_force_n)
    }

    /// One step of dt of a force-driven hub under `hub_force_n` (N, X and
    /// Y, held over the step) and a tip force.
    pub fn step_free(
        &mut self,
        time_s: f64,
        hub_force_n: [f64; 2],
        tip_force_n: [f64; 2],
    ) -> Result<(), ModelError> {
        if let Some(h) = self.hub.as_mut() {
            h.force_n = hub_force_n;
        }
        self.advance(time_s, [0.0; 2], tip_force_n)
    }

    /// The step under the hub's acceleration `a` (a position drive; zero on
    /// a free hub, whose force is already set) and a tip force.
    fn advance(
        &mut self,
        time_s: f64,
        a: [f64; 2],
        tip_force_n: [f64; 2],
    ) -> Result<(), ModelError> {
        let dt = self.dt_s;
        let hub_y = self
            .hub
            .as_ref()
            .is_some_and(|h| h.force_n[1] != 0.0 || h.vel_m_s[1] != 0.0);
        if !self.spatial && (a[1] != 0.0 || tip_force_n[1] != 0.0 || hub_y) {
            self.spatial = true;
            self.refresh_from_velocity()?;
        }
        let g = self.gravity_m_s2;
        let field = [g[0] - a[0], g[1] - a[1], g[2]];
        let push = [tip_force_n[0], tip_force_n[1], 0.0];
        let (nq, nk) = (self.nq, self.chain.active(self.spatial));
        self.solve_midpoint(time_s, field, push)?;
        // the work of the hub (its acceleration's on the beam, or its force)
        // and of the tip force (the sweep's tip velocity is absolute on a
        // free hub), and the loss to damping
        let pm = self.sweep.linear_momentum_kg_m_s;
        let tv = self.sweep.tip_vel_m_s;
        let hub_work = match self.hub.as_ref() {
            Some(h) => h.force_n[0] * h.mid_vel[0] + h.force_n[1] * h.mid_vel[1],
            None => -(a[0] * pm[0] + a[1] * pm[1]),
        };
        self.work_j += dt * (hub_work + tip_force_n[0] * tv[0] + tip_force_n[1] * tv[1]);
        let loss: f64 = (0..nk)
            .map(|i| self.vm[i] * dense::dot(&self.damping[i * nq..i * nq + nk], &self.vm[..nk]))
            .sum();
        self.dissipated_j += dt * loss;
        for k in 0..nk {
            self.q[k] += dt * self.vm[k];
            self.p[k] += dt * self.force[k];
            self.r0[k] = self.v[k];
        }
        let hub_before = self.hub.as_mut().map(|h| h.advance(dt));
        self.past_vm.copy_within(0..2 * nq, nq);
        self.past_vm[..nk].copy_from_slice(&self.vm[..nk]);
        self.past_steps = (self.past_steps + 1).min(3);
        self.refresh_from_momentum()
            .map_err(|_| self.failed(time_s, "its mass matrix lost positive definiteness"))?;
        for k in 0..nk {
            self.accel[k] = (self.v[k] - self.r0[k]) / dt;
        }
        if let (Some(h), Some(before)) = (self.hub.as_mut(), hub_before) {
            h.settle(before, dt);
        }
        self.check(time_s + dt)
    }

    pub(super) fn failed(&self, time_s: f64, what: &str) -> ModelError {
        ModelError::Diverged {
            time_s,
            cause: format!(
                "the exact beam's step failed ({what}): the load or the motion is beyond what {} links \
                 and dt = {} s resolve; reduce sim.dt, raise model.segments, or soften the motion",
                self.chain.links, self.dt_s
            ),
        }
    }

    /// Refuses a state that is not finite or that turns a joint too far.
    fn check(&self, time_s: f64) -> Result<(), ModelError> {
        if !self.q.iter().chain(&self.v).all(|x| x.is_finite()) {
            return Err(ModelError::Diverged {
                time_s,
                cause: "the exact beam's state became non-finite; reduce sim.dt".into(),
            });
        }
        let (turn, link) = self.sweep.max_joint_rad;
        if turn > MAX_JOINT_RAD {
            return Err(ModelError::Diverged {
                time_s,
                cause: format!(
                    "the beam turns {:.0}° within one of its {} links (near s = {:.3} m): it bends more \
                     sharply than they resolve; raise model.segments (now {}), add modes (beam.modes), \
                     or soften the motion",
                    turn.to_degrees(),
                    self.chain.links,
                    (link as f64 + 0.5) * self.chain.link_m,
                    self.chain.links
                ),
            });
        }
        Ok(())
    }

    /// The tip's position relative to the clamp (m): X, Y, and along the
    /// beam less L (its shortening, negative).
    pub fn tip_deflection_m(&self) -> [f64; 3] {
        let t = self.sweep.tip_m;
        [t[0], t[1], t[2] - self.length_m]
    }

    /// The masses' first moment Σ m p about the clamp (kg·m).
    pub fn first_moment_kg_m(&self) -> V3 {
        self.sweep.first_moment_kg_m
    }

    /// Kinetic energy (J): relative to the hub on a position drive, in all
    /// (the hub's with it) on a free one.
    pub fn kinetic_j(&self) -> f64 {
        self.sweep.kinetic_j
    }

    /// Elastic energy and the weight's potential from the straight beam (J).
    pub fn potential_j(&self) -> f64 {
        let nq = self.nq;
        let mut e = 0.0;
        for i in 0..nq {
            for j in 0..nq {
                e += 0.5 * self.q[i] * self.stiffness[i * nq + j] * self.q[j];
            }
        }
        let (g, m, m0) = (
            self.gravity_m_s2,
            self.sweep.first_moment_kg_m,
            self.straight_moment_kg_m,
        );
        e - (g[0] * (m[0] - m0[0]) + g[1] * (m[1] - m0[1]) + g[2] * (m[2] - m0[2]))
    }

    /// The centerline for drawing: `points` positions from the clamp to the
    /// tip along the model's own field on a finer chain, and each drawn link's
    /// frame (columns: the section's axes and the tangent).
    pub fn centerline_into(&self, out: &mut Vec<V3>, frames: Option<&mut Vec<[V3; 3]>>) {
        self.drawn.nodes_into(&self.q, self.spatial, out, frames);
    }
}
