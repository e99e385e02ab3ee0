//! Excitation signals along one axis for identification: linear and
//! exponential chirps and a multisine (Schroeder phases, for a low crest
//! factor). A quintic taper over the first and last stretch makes the hub
//! start and end at rest; every signal has analytic velocity and acceleration.

use super::error::{MotionError, MotionField};
use super::trajectory::{Kinematics, Trajectory};
use std::f64::consts::PI;

/// How a chirp's frequency moves from f0 to f1.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sweep {
    /// f(t) = f0 + (f1 − f0) t/T.
    Linear,
    /// f(t) = f0 (f1/f0)^{t/T}.
    Exponential,
}

/// What is played.
#[derive(Debug, Clone, PartialEq)]
pub enum Signal {
    /// A sweep from `f0_hz` to `f1_hz`.
    Chirp {
        /// Hz
        f0_hz: f64,
        /// Hz
        f1_hz: f64,
        /// Linear or exponential.
        sweep: Sweep,
    },
    /// Equal sines at `freqs_hz`, amplitude split evenly.
    Multisine {
        /// Hz
        freqs_hz: Vec<f64>,
    },
}

/// An excitation of the hub along X (`axis` 0) or Y (1) around `from_m`.
#[derive(Debug, Clone, PartialEq)]
pub struct Excitation {
    from_m: [f64; 2],
    axis: usize,
    amplitude_m: f64,
    start_s: f64,
    duration_s: f64,
    taper_s: f64,
    signal: Signal,
}

/// Quintic smoothstep and its two derivatives on τ.
fn smoothstep(tau: f64) -> (f64, f64, f64) {
    let t = tau.clamp(0.0, 1.0);
    (
        t * t * t * (10.0 - 15.0 * t + 6.0 * t * t),
        30.0 * t * t * (1.0 - t) * (1.0 - t),
        60.0 * t * (1.0 - t) * (1.0 - 2.0 * t),
    )
}

impl Excitation {
    /// Checks and builds an excitation.
    pub fn new(
        from_m: [f64; 2],
        axis: usize,
        amplitude_m: f64,
        start_s: f64,
        duration_s: f64,
        signal: Signal,
    ) -> Result<Self, MotionError> {
        if !(amplitude_m.is_finite() && amplitude_m > 0.0 && amplitude_m <= 1.0) {
            return Err(MotionError::new(
                MotionField::Amplitude,
                amplitude_m,
                "an amplitude in (0, 1] m",
            ));
        }
        if !(duration_s.is_finite() && duration_s > 0.0) {
            return Err(MotionError::new(
                MotionField::Duration,
                duration_s,
                "a duration > 0 s",
            ));
        }
        let freq_ok = |f: f64| f.is_finite() && (0.0..=1e4).contains(&f);
        match &signal {
            Signal::Chirp {
                f0_hz,
                f1_hz,
                sweep,
            } => {
                if !freq_ok(*f0_hz) {
                    return Err(MotionError::new(
                        MotionField::F0,
                        f0_hz,
                        "a frequency in [0, 10000] Hz",
                    ));
                }
                if !(freq_ok(*f1_hz) && *f1_hz > 0.0) {
                    return Err(MotionError::new(
                        MotionField::F1,
                        f1_hz,
                        "a frequency in (0, 10000] Hz",
                    ));
                }
                if *sweep == Sweep::Exponential && (*f0_hz <= 0.0 || f0_hz == f1_hz) {
                    return Err(MotionError::new(
                        MotionField::F0,
                        f0_hz,
                        "a frequency > 0 Hz and different from f1 for an exponential sweep",
                    ));
                }
            }
            Signal::Multisine { freqs_hz } => {
                if freqs_hz.is_empty() || !freqs_hz.iter().all(|f| freq_ok(*f) && *f > 0.0) {
                    return Err(MotionError::new(
                        MotionField::Freqs,
                        format!("{freqs_hz:?}"),
                        "one or more frequencies in (0, 10000] Hz",
                    ));
                }
            }
        }
        Ok(Self {
            from_m,
            axis,
            amplitude_m,
            start_s,
            duration_s,
            taper_s: (0.1 * duration_s).min(1.0),
            signal,
        })
    }

    /// Unit-amplitude signal (x, ẋ, ẍ) at `t` from the start.
    fn carrier(&self, t: f64) -> (f64, f64, f64) {
        let big_t = self.duration_s;
        match &self.signal {
            Signal::Chirp {
                f0_hz,
                f1_hz,
                sweep,
            } => {
                let (phi, dphi, ddphi) = match sweep {
                    Sweep::Linear => {
                        let k = (f1_hz - f0_hz) / big_t;
                        (
                            2.0 * PI * (f0_hz * t + 0.5 * k * t * t),
                            2.0 * PI * (f0_hz + k * t),
                            2.0 * PI * k,
                        )
                    }
                    Sweep::Exponential => {
                        let ln_k = (f1_hz / f0_hz).ln();
                        let f = f0_hz * (ln_k * t / big_t).exp();
                        (
                            2.0 * PI * f0_hz * big_t * ((ln_k * t / big_t).exp() - 1.0) / ln_k,
                            2.0 * PI * f,
                            2.0 * PI * f * ln_k / big_t,
                        )
                    }
                };
                let (s, c) = phi.sin_cos();
                (s, c * dphi, -s * dphi * dphi + c * ddphi)
            }
            Signal::Multisine { freqs_hz } => {
                let n = freqs_hz.len() as f64;
                let mut out = (0.0, 0.0, 0.0);
                for (k, f) in freqs_hz.iter().enumerate() {
                    let phase = -PI * (k * (k + 1)) as f64 / n;
                    let w = 2.0 * PI * f;
                    let (s, c) = (w * t + phase).sin_cos();
                    out.0 += s / n;
                    out.1 += w * c / n;
                    out.2 += -w * w * s / n;
                }
                out
            }
        }
    }
}

impl Trajectory for Excitation {
    fn sample(&self, t_s: f64) -> Kinematics {
        let t = t_s - self.start_s;
        let mut k = Kinematics {
            pos_m: self.from_m,
            ..Default::default()
        };
        if t <= 0.0 || t >= self.duration_s {
            return k;
        }
        // taper e(t): up over the first taper_s, down over the last
        let ts = self.taper_s;
        let (e, de, dde) = if t < ts {
            let (e, d, dd) = smoothstep(t / ts);
            (e, d / ts, dd / (ts * ts))
        } else if t > self.duration_s - ts {
            let (e, d, dd) = smoothstep((self.duration_s - t) / ts);
            (e, -d / ts, dd / (ts * ts))
        } else {
            (1.0, 0.0, 0.0)
        };
        let (x, dx, ddx) = self.carrier(t);
        let a = self.amplitude_m;
        let i = self.axis;
        k.pos_m[i] += a * e * x;
        k.vel_m_s[i] = a * (de * x + e * dx);
        k.acc_m_s2[i] = a * (dde * x + 2.0 * de * dx + e * ddx);
        k
    }
    fn end_time_s(&self) -> f64 {
        self.start_s + self.duration_s
    }
    fn breakpoints_s(&self) -> Vec<f64> {
        let s = self.start_s;
        vec![
            s,
            s + self.taper_s,
            s + self.duration_s - self.taper_s,
            s + self.duration_s,
        ]
    }
}
