//! Live jog: the hub follows a target the user drags, with the shaper applied live.
//!
//! A pointer jumps; a hub cannot. The target goes through a critically damped
//! third-order tracking filter (three poles at −ω), whose state is the jog
//! command's position, velocity and acceleration, all continuous: the beam is
//! driven as by a real, smooth servo. The shaper acts on that command exactly
//! as on a planned one, by the convolution sum Σ Aᵢ·c(t − tᵢ), reading the
//! command's past from the filter's recorded states; before the jog began the
//! past is the run's own planned command, so switching from a planned move
//! to jogging leaves the shaped command continuous.

use crate::motion::{Kinematics, Trajectory};

/// Tracking-filter bandwidth: fast enough to feel direct, slow enough that
/// a flick of the mouse is a move a gantry could make.
pub const JOG_BANDWIDTH_HZ: f64 = 2.0;

/// The jog command since it began.
#[derive(Debug, Clone)]
pub struct Jog {
    /// When jogging began (s).
    pub t0_s: f64,
    dt_s: f64,
    omega: f64,
    target_m: [f64; 2],
    /// Filter state at t0 + k·dt.
    states: Vec<Kinematics>,
}

impl Jog {
    /// Starts jogging at `t0_s` from the command's state `start` then.
    pub fn new(t0_s: f64, dt_s: f64, start: Kinematics) -> Self {
        Self {
            t0_s,
            dt_s,
            omega: 2.0 * std::f64::consts::PI * JOG_BANDWIDTH_HZ,
            target_m: start.pos_m,
            states: vec![start],
        }
    }

    /// Where the hub is being dragged to (m).
    pub fn set_target(&mut self, target_m: [f64; 2]) {
        if target_m.iter().all(|v| v.is_finite()) {
            self.target_m = target_m;
        }
    }

    /// The target (m).
    pub fn target_m(&self) -> [f64; 2] {
        self.target_m
    }

    /// The last time the command is known at (s).
    pub fn end_s(&self) -> f64 {
        self.t0_s + (self.states.len() - 1) as f64 * self.dt_s
    }

    /// Advances the filter by one dt (jerk = ω³(r − x) − 3ω²v − 3ωa, held over
    /// the step and integrated exactly for the triple integrator).
    pub fn advance(&mut self) {
        let s = *self.states.last().expect("a jog has a first state");
        let (w, h) = (self.omega, self.dt_s);
        let mut n = s;
        for axis in 0..2 {
            let (x, v, a) = (s.pos_m[axis], s.vel_m_s[axis], s.acc_m_s2[axis]);
            let j = w * w * w * (self.target_m[axis] - x) - 3.0 * w * w * v - 3.0 * w * a;
            n.acc_m_s2[axis] = a + j * h;
            n.vel_m_s[axis] = v + a * h + j * h * h / 2.0;
            n.pos_m[axis] = x + v * h + a * h * h / 2.0 + j * h * h * h / 6.0;
        }
        self.states.push(n);
    }

    /// The unshaped command at `t_s`: `before` up to the jog, the filter after
    /// (linear between its steps).
    pub fn unshaped(&self, before: &dyn Trajectory, t_s: f64) -> Kinematics {
        if t_s < self.t0_s {
            return before.sample(t_s);
        }
        let x = (t_s - self.t0_s) / self.dt_s;
        let k = (x.floor() as usize).min(self.states.len() - 1);
        let f = (x - k as f64).clamp(0.0, 1.0);
        let a = self.states[k];
        let b = self.states[(k + 1).min(self.states.len() - 1)];
        let lerp = |p: [f64; 2], q: [f64; 2]| [p[0] + f * (q[0] - p[0]), p[1] + f * (q[1] - p[1])];
        Kinematics {
            pos_m: lerp(a.pos_m, b.pos_m),
            vel_m_s: lerp(a.vel_m_s, b.vel_m_s),
            acc_m_s2: lerp(a.acc_m_s2, b.acc_m_s2),
        }
    }

    /// The shaped command at `t_s`: Σ Aᵢ·c(t − tᵢ) per axis, impulses as
    /// (amplitude, time s).
    pub fn shaped(
        &self,
        before: &dyn Trajectory,
        impulses: &[Vec<(f64, f64)>; 2],
        t_s: f64,
    ) -> Kinematics {
        let mut k = Kinematics::default();
        for (axis, imp) in impulses.iter().enumerate() {
            for &(a, ti) in imp {
                let s = self.unshaped(before, t_s - ti);
                k.pos_m[axis] += a * s.pos_m[axis];
                k.vel_m_s[axis] += a * s.vel_m_s[axis];
                k.acc_m_s2[axis] += a * s.acc_m_s2[axis];
            }
        }
        k
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::motion::Hold;

    #[test]
    fn the_filter_reaches_the_target_smoothly() {
        let mut j = Jog::new(0.0, 1e-3, Kinematics::default());
        j.set_target([0.05, -0.02]);
        let mut max_jump = 0.0f64;
        let mut last = j.unshaped(&Hold { at_m: [0.0; 2] }, 0.0);
        for _ in 0..3000 {
            j.advance();
            let k = j.unshaped(&Hold { at_m: [0.0; 2] }, j.end_s());
            max_jump = max_jump.max((k.acc_m_s2[0] - last.acc_m_s2[0]).abs());
            last = k;
        }
        // 3 s is 6 time constants... of a triple pole at 2 Hz: settled
        assert!((last.pos_m[0] - 0.05).abs() < 1e-6, "{:?}", last.pos_m);
        assert!((last.pos_m[1] + 0.02).abs() < 1e-6);
        assert!(last.vel_m_s[0].abs() < 1e-5);
        // continuous acceleration: steps of at most ω³·Δr·dt
        let w = 2.0 * std::f64::consts::PI * JOG_BANDWIDTH_HZ;
        assert!(max_jump <= w.powi(3) * 0.05 * 1e-3 * 1.01, "{max_jump}");
    }

    #[test]
    fn before_the_jog_the_planned_command_is_read() {
        let hold = Hold { at_m: [0.01, 0.02] };
        let j = Jog::new(1.0, 1e-3, hold.sample(1.0));
        assert_eq!(j.unshaped(&hold, 0.5).pos_m, [0.01, 0.02]);
        // a two-impulse shaper straddling t0 sums both sides
        let s = j.shaped(
            &hold,
            &[vec![(0.5, 0.0), (0.5, 0.2)], vec![(1.0, 0.0)]],
            1.1,
        );
        assert!((s.pos_m[0] - 0.01).abs() < 1e-15 && (s.pos_m[1] - 0.02).abs() < 1e-15);
    }
}
