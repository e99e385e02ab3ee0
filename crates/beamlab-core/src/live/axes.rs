//! The one channel a stream of a three-axis device carries, chosen as a
//! file's is (`ident::axis`: an axis, the principal direction, or auto:
//! the best single axis while it holds `AUTO_AXIS_SHARE` of the
//! oscillation, else the principal direction), but judged as the stream
//! goes: on a running covariance of the samples about their slow running
//! mean, since a stream cannot look ahead. The deviations are what is
//! streamed, so a direction that turns adds no step: gravity stays in the
//! mean.

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use super::error::LiveError;
use crate::ident::axis::{AUTO_AXIS_SHARE, AxisChoice};

/// The running mean's time constant (s): slow beside any ringing.
const MEAN_TAU_S: f64 = 5.0;
/// The running covariance's time constant (s): a pluck takes it over
/// within a few periods, and it forgets the last one in seconds.
const COVARIANCE_TAU_S: f64 = 2.0;
/// Samples between two choices of the direction.
const CHOOSE_EVERY: usize = 16;

/// Which channel, and the running state that chooses it.
#[derive(Debug, Clone)]
pub struct Pick {
    choice: AxisChoice,
    axes: Vec<char>,
    /// The axis asked for by name, as an index.
    fixed: Option<usize>,
    mean_alpha: f64,
    cov_alpha: f64,
    mean: Vector3<f64>,
    cov: Matrix3<f64>,
    direction: Vector3<f64>,
    seen: usize,
}

impl Pick {
    /// The pick `choice` makes among a device's `axes` at `rate_hz`.
    pub fn new(choice: AxisChoice, axes: &[char], rate_hz: f64) -> Result<Self, LiveError> {
        let fixed = match choice {
            AxisChoice::Axis(c) => Some(axes.iter().position(|a| *a == c).ok_or_else(|| {
                LiveError::Open(format!(
                    "the source has no {c} axis; its axes are {}",
                    axes.iter()
                        .map(char::to_string)
                        .collect::<Vec<_>>()
                        .join(", ")
                ))
            })?),
            _ if axes.len() == 1 => Some(0),
            _ => None,
        };
        let mut direction = Vector3::zeros();
        direction[0] = 1.0;
        Ok(Self {
            choice,
            axes: axes.to_vec(),
            fixed,
            mean_alpha: 1.0 / (MEAN_TAU_S * rate_hz).max(1.0),
            cov_alpha: 1.0 / (COVARIANCE_TAU_S * rate_hz).max(1.0),
            mean: Vector3::zeros(),
            cov: Matrix3::zeros(),
            direction,
            seen: 0,
        })
    }

    /// The channel, in words.
    pub fn describe(&self) -> String {
        match (self.fixed, self.choice) {
            (Some(i), _) => format!("the {} axis", self.axes[i]),
            (None, AxisChoice::Principal) => {
                "the principal direction, followed as the stream goes".into()
            }
            _ => "auto: the axis that rings most, or the principal direction where no axis holds most of it, judged as the stream goes".into(),
        }
    }

    /// One sample's components, as the channel's value.
    pub fn project(&mut self, values: [f64; 3]) -> f64 {
        if let Some(i) = self.fixed {
            return values[i];
        }
        let v = Vector3::from(values);
        self.seen += 1;
        // the first samples average plainly, then the mean forgets slowly
        let a = (1.0 / self.seen as f64).max(self.mean_alpha);
        self.mean += (v - self.mean) * a;
        let e = v - self.mean;
        self.cov += (e * e.transpose() - self.cov) * self.cov_alpha.max(a);
        if self.seen.is_multiple_of(CHOOSE_EVERY) {
            self.direction = self.chosen_direction();
        }
        e.dot(&self.direction)
    }

    /// The direction now: the principal one, or under auto the best
    /// axis where it holds enough; turned to the side of the last one.
    fn chosen_direction(&self) -> Vector3<f64> {
        let eig = SymmetricEigen::new(self.cov);
        let k = eig.eigenvalues.imax();
        let (top, mut d) = (eig.eigenvalues[k], eig.eigenvectors.column(k).into_owned());
        if self.choice == AxisChoice::Auto {
            let n = self.axes.len();
            let best = (0..n)
                .max_by(|a, b| self.cov[(*a, *a)].total_cmp(&self.cov[(*b, *b)]))
                .unwrap_or(0);
            if self.cov[(best, best)] >= AUTO_AXIS_SHARE * top {
                d = Vector3::zeros();
                d[best] = 1.0;
            }
        }
        if d.dot(&self.direction) < 0.0 { -d } else { d }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_ringing_between_two_axes_is_followed_and_an_axis_is_kept_where_it_holds_most() {
        let rate = 500.0;
        let w = 2.0 * std::f64::consts::PI * 5.0;
        // gravity on z, a ringing along (0.6, 0.8, 0) after a quiet second
        let ring = |k: usize, dir: [f64; 2]| {
            let t = k as f64 / rate;
            let s = if t > 1.0 { (w * t).sin() } else { 0.0 };
            [dir[0] * s, dir[1] * s, 9.81]
        };
        let mut p = Pick::new(AxisChoice::Principal, &['x', 'y', 'z'], rate).unwrap();
        let mut last = 0.0;
        for k in 0..1500 {
            last = p.project(ring(k, [0.6, 0.8]));
        }
        // at 3 s the stream is the ringing itself, gravity left out
        let t = 1499.0 / rate;
        assert!((last.abs() - (w * t).sin().abs()).abs() < 0.02, "{last}");
        let mut auto = Pick::new(AxisChoice::Auto, &['x', 'y', 'z'], rate).unwrap();
        for k in 0..1500 {
            auto.project(ring(k, [0.2, 0.98]));
        }
        assert!((auto.direction - Vector3::new(0.0, 1.0, 0.0)).norm() < 1e-12);
        let e = Pick::new(AxisChoice::Axis('z'), &['x'], rate).unwrap_err();
        assert_eq!(e.to_string(), "the source has no z axis; its axes are x");
    }
}
