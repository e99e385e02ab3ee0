//! Between the coordinates and the joints: every joint's angle is linear in
//! the coordinates of its group (θ = βq), and every joint-space force or
//! momentum reaches the coordinates by the same table transposed (βᵀπ).
//!
//! A sweep first turns q and q̇ into all the joints' angles and rates, runs
//! its recursions in joint space, and last spreads what they give over the
//! coordinates. Done as whole matrix–vector products on β stored by
//! coordinate (each coordinate's column of joint angles contiguous), these
//! are loops without a chain of dependent additions, which the compiler runs
//! several entries at a time; inside the recursions they were a few short
//! dot products per joint, each waiting on its own additions.

use super::chain::Chain;
use super::dense;

impl Chain {
    /// The group (0 bending along X, 1 along Y, 2 twist) of coordinate `k`.
    fn group_of(&self, k: usize) -> usize {
        (k / self.n_bend).min(2)
    }

    /// Joint groups a sweep turns: X bending alone (planar) or all three.
    pub(super) fn groups(&self, spatial: bool) -> usize {
        if spatial { 3 } else { 1 }
    }

    /// The joints' angles βq into `th` and, given `v`, their rates βq̇ into
    /// `th_dot`, by group: entry g·S + j is link j's joint of group g.
    pub(super) fn joint_angles(
        &self,
        q: &[f64],
        v: Option<&[f64]>,
        spatial: bool,
        th: &mut [f64],
        th_dot: &mut [f64],
    ) {
        let s = self.links;
        let groups = self.groups(spatial);
        th[..groups * s].fill(0.0);
        if v.is_some() {
            th_dot[..groups * s].fill(0.0);
        }
        for k in 0..self.active(spatial) {
            let g = self.group_of(k);
            let col = &self.beta_t[k * s..(k + 1) * s];
            for (t, b) in th[g * s..(g + 1) * s].iter_mut().zip(col) {
                *t += b * q[k];
            }
            if let Some(v) = v {
                for (t, b) in th_dot[g * s..(g + 1) * s].iter_mut().zip(col) {
                    *t += b * v[k];
                }
            }
        }
    }

    /// Spreads a joint-space quantity `x` (by group, as
    /// [`Chain::joint_angles`] lays it out) over the coordinates:
    /// out_k = Σ_j β_jk x_j over the joints of k's group.
    pub(super) fn project(&self, x: &[f64], spatial: bool, out: &mut [f64]) {
        let s = self.links;
        for (k, o) in out.iter_mut().enumerate().take(self.active(spatial)) {
            let g = self.group_of(k);
            *o = dense::dot(&self.beta_t[k * s..(k + 1) * s], &x[g * s..(g + 1) * s]);
        }
    }
}
