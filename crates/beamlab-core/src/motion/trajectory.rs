//! Trajectories in the hub's plane: hold, profiled moves, constant-jerk
//! sequences and shaped (impulse-convolved) commands.

use super::profile::Profile;
use super::scalar::{Piece, SpeedProfile};

/// Position, velocity and acceleration in the plane at one instant.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Kinematics {
    /// Position [x, y] (m).
    pub pos_m: [f64; 2],
    /// Velocity (m/s).
    pub vel_m_s: [f64; 2],
    /// Acceleration (m/s²).
    pub acc_m_s2: [f64; 2],
}

/// A planar hub command with analytic derivatives.
pub trait Trajectory: Send + Sync + std::fmt::Debug {
    /// Kinematics at time `t_s`.
    fn sample(&self, t_s: f64) -> Kinematics;
    /// The time after which the command is at rest for good (s).
    fn end_time_s(&self) -> f64;
    /// Times where the acceleration has a kink or jump (for step alignment).
    fn breakpoints_s(&self) -> Vec<f64> {
        Vec::new()
    }
}

/// The hub stays at one point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hold {
    /// Where (m).
    pub at_m: [f64; 2],
}

impl Trajectory for Hold {
    fn sample(&self, _t_s: f64) -> Kinematics {
        Kinematics {
            pos_m: self.at_m,
            ..Default::default()
        }
    }
    fn end_time_s(&self) -> f64 {
        0.0
    }
}

/// A straight rest-to-rest move with a normalised profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Move {
    /// Start point (m).
    pub from_m: [f64; 2],
    /// End point (m).
    pub to_m: [f64; 2],
    /// When the move begins (s).
    pub start_s: f64,
    /// How long it takes (s).
    pub duration_s: f64,
    /// Its shape in time.
    pub profile: Profile,
}

impl Trajectory for Move {
    fn sample(&self, t_s: f64) -> Kinematics {
        let tau = (t_s - self.start_s) / self.duration_s;
        let (s, ds, dds) = self.profile.eval(tau);
        let mut k = Kinematics::default();
        for i in 0..2 {
            let d = self.to_m[i] - self.from_m[i];
            k.pos_m[i] = self.from_m[i] + d * s;
            k.vel_m_s[i] = d * ds / self.duration_s;
            k.acc_m_s2[i] = d * dds / (self.duration_s * self.duration_s);
        }
        k
    }
    fn end_time_s(&self) -> f64 {
        self.start_s + self.duration_s
    }
    fn breakpoints_s(&self) -> Vec<f64> {
        vec![self.start_s, self.end_time_s()]
    }
}

/// A straight move whose scalar progress is a `SpeedProfile`: S-curves,
/// trapezoids, anything built of constant-jerk pieces. Exact at every breakpoint.
#[derive(Debug, Clone, PartialEq)]
pub struct PiecewiseJerk {
    /// Start point (m).
    pub from_m: [f64; 2],
    /// Unit direction of travel.
    pub direction: [f64; 2],
    /// When the motion begins (s).
    pub start_s: f64,
    /// Progress along the direction.
    pub profile: SpeedProfile,
}

impl PiecewiseJerk {
    /// Builds a rest-to-rest trajectory from (duration s, jerk m/s³) segments.
    pub fn new(
        from_m: [f64; 2],
        direction: [f64; 2],
        start_s: f64,
        segments: Vec<(f64, f64)>,
    ) -> Self {
        let mut a = 0.0;
        let pieces = segments
            .iter()
            .map(|&(d, j)| {
                let p = Piece {
                    dur_s: d,
                    a0: a,
                    jerk: j,
                };
                a += j * d;
                p
            })
            .collect();
        Self::from_profile(from_m, direction, start_s, SpeedProfile::new(0.0, pieces))
    }

    /// A straight move along `direction` following `profile`.
    pub fn from_profile(
        from_m: [f64; 2],
        direction: [f64; 2],
        start_s: f64,
        profile: SpeedProfile,
    ) -> Self {
        Self {
            from_m,
            direction,
            start_s,
            profile,
        }
    }

    /// The symmetric jerk-limited S-curve of docs/physics.md test 12 and similar:
    /// jerk time `tj`, constant-acceleration time `ta`, coast time `tv`, peak acceleration `a`.
    pub fn symmetric_scurve(
        from_m: [f64; 2],
        direction: [f64; 2],
        start_s: f64,
        tj: f64,
        ta: f64,
        tv: f64,
        accel: f64,
    ) -> Self {
        let j = accel / tj;
        let mut segs = vec![(tj, j), (ta, 0.0), (tj, -j)];
        if tv > 0.0 {
            segs.push((tv, 0.0));
        }
        segs.extend([(tj, -j), (ta, 0.0), (tj, j)]);
        segs.retain(|s| s.0 > 0.0);
        Self::new(from_m, direction, start_s, segs)
    }

    /// Total distance travelled (m).
    pub fn distance_m(&self) -> f64 {
        self.profile.distance_m()
    }
}

impl Trajectory for PiecewiseJerk {
    fn sample(&self, t_s: f64) -> Kinematics {
        let u = t_s - self.start_s;
        let (s, v, a) = if u <= 0.0 {
            (0.0, 0.0, 0.0)
        } else {
            self.profile.eval(u)
        };
        let mut k = Kinematics::default();
        for i in 0..2 {
            k.pos_m[i] = self.from_m[i] + self.direction[i] * s;
            k.vel_m_s[i] = self.direction[i] * v;
            k.acc_m_s2[i] = self.direction[i] * a;
        }
        k
    }
    fn end_time_s(&self) -> f64 {
        self.start_s + self.profile.duration_s()
    }
    fn breakpoints_s(&self) -> Vec<f64> {
        self.profile
            .breakpoints_s()
            .map(|t| t + self.start_s)
            .collect()
    }
}

/// A command convolved with an impulse sequence, per axis:
/// u_s(t) = Σ A_i u(t − t_i), exact in position, velocity and acceleration.
#[derive(Debug)]
pub struct Shaped<T: Trajectory> {
    /// The unshaped command.
    pub inner: T,
    /// Impulses (amplitude, time s) for X and for Y.
    pub impulses: [Vec<(f64, f64)>; 2],
}

impl<T: Trajectory> Trajectory for Shaped<T> {
    fn sample(&self, t_s: f64) -> Kinematics {
        let mut k = Kinematics::default();
        for axis in 0..2 {
            for &(a, ti) in &self.impulses[axis] {
                let s = self.inner.sample(t_s - ti);
                k.pos_m[axis] += a * s.pos_m[axis];
                k.vel_m_s[axis] += a * s.vel_m_s[axis];
                k.acc_m_s2[axis] += a * s.acc_m_s2[axis];
            }
        }
        k
    }
    fn end_time_s(&self) -> f64 {
        let delay = self
            .impulses
            .iter()
            .flat_map(|v| v.iter().map(|x| x.1))
            .fold(0.0, f64::max);
        self.inner.end_time_s() + delay
    }
    fn breakpoints_s(&self) -> Vec<f64> {
        let inner = self.inner.breakpoints_s();
        let mut out: Vec<f64> = self
            .impulses
            .iter()
            .flat_map(|v| {
                v.iter()
                    .flat_map(|&(_, ti)| inner.iter().map(move |b| b + ti))
            })
            .collect();
        out.sort_by(f64::total_cmp);
        out.dedup();
        out
    }
}

impl Trajectory for Box<dyn Trajectory> {
    fn sample(&self, t_s: f64) -> Kinematics {
        self.as_ref().sample(t_s)
    }
    fn end_time_s(&self) -> f64 {
        self.as_ref().end_time_s()
    }
    fn breakpoints_s(&self) -> Vec<f64> {
        self.as_ref().breakpoints_s()
    }
}
