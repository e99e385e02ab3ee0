//! A ruler clamped to a table and plucked by hand, as an accelerometer on
//! its tip feels it: quiet, then at each release a closed-form damped
//! ringing of its first mode, `A e^{-ζωt} cos(ω_d t)`, along one direction
//! in the sensor's frame, gravity on another axis, seeded sensor noise on
//! every axis. Written from the closed form only, so a live source's
//! identification is checked against nothing of beamlab's.

use crate::noise::Noise;

/// How a live source's test streams a plucked ruler: its mode 1, its
/// plucks (s, m/s²), the device's rate, how much faster than real time the
/// device's clock runs in the test, and how much of its time is streamed.
#[derive(Debug, Clone, Copy)]
pub struct Streamed {
    /// Mode 1 (Hz).
    pub f_hz: f64,
    /// Its damping ratio.
    pub zeta: f64,
    /// The plucks: when (s) and how hard (m/s²).
    pub plucks: [(f64, f64); 2],
    /// The device's rate (Hz).
    pub rate_hz: f64,
    /// The device's clock over real time.
    pub speedup: f64,
    /// The device time streamed (s).
    pub streamed_s: f64,
}

/// A ruler plucked twice, each pluck rung down before the next, at a
/// phone's or a microcontroller's 500 Hz, its clock run four times fast:
/// two seconds of a test.
pub const PLUCKED_TWICE: Streamed = Streamed {
    f_hz: 6.5,
    zeta: 0.04,
    plucks: [(1.0, 2.0), (5.0, 1.5)],
    rate_hz: 500.0,
    speedup: 4.0,
    streamed_s: 9.0,
};

/// A plucked ruler, and the sensor on it.
pub struct Ruler {
    /// Its mode 1 (Hz).
    pub f_hz: f64,
    /// Its damping ratio.
    pub zeta: f64,
    /// When it is plucked (s), and how hard (m/s² at release).
    pub plucks: Vec<(f64, f64)>,
    /// The direction it rings along, in the sensor's axes (unit).
    pub direction: [f64; 3],
    /// Gravity in the sensor's axes (m/s²).
    pub gravity: [f64; 3],
    /// The sensor's noise (m/s² RMS on each axis).
    pub noise_rms: f64,
    noise: Noise,
}

impl Ruler {
    /// A ruler at `f_hz` and `zeta`, plucked as `plucks` says, ringing
    /// along `direction`, with 9.81 m/s² of gravity on z and `noise_rms`
    /// of noise seeded by `seed`.
    pub fn new(
        f_hz: f64,
        zeta: f64,
        plucks: &[(f64, f64)],
        direction: [f64; 3],
        noise_rms: f64,
        seed: u64,
    ) -> Self {
        Self {
            f_hz,
            zeta,
            plucks: plucks.to_vec(),
            direction,
            gravity: [0.0, 0.0, 9.81],
            noise_rms,
            noise: Noise::new(seed),
        }
    }

    /// The ringing alone at `t_s` (m/s², along `direction`).
    pub fn ringing(&self, t_s: f64) -> f64 {
        let w = 2.0 * std::f64::consts::PI * self.f_hz;
        let wd = w * (1.0 - self.zeta * self.zeta).sqrt();
        self.plucks
            .iter()
            .filter(|(at, _)| t_s >= *at)
            .map(|(at, a)| a * (-self.zeta * w * (t_s - at)).exp() * (wd * (t_s - at)).cos())
            .sum()
    }

    /// What the sensor reads at `t_s` (m/s², three axes), noise drawn.
    pub fn read(&mut self, t_s: f64) -> [f64; 3] {
        let r = self.ringing(t_s);
        let mut out = [0.0; 3];
        for (k, o) in out.iter_mut().enumerate() {
            *o = self.gravity[k] + r * self.direction[k] + self.noise_rms * self.noise.normal();
        }
        out
    }
}
