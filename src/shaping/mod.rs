//! Input shapers: impulse sequences that cancel a mode's residual vibration
//! (shared/spec/shaping.md), with the residual-vibration function V and
//! convolution for multi-mode shaping. Pure functions of frequency and damping.

use thiserror::Error;

/// One impulse of a shaper.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Impulse {
    /// Time (s), the first is 0.
    pub t_s: f64,
    /// Amplitude; a shaper's amplitudes sum to 1.
    pub amplitude: f64,
}

/// The shaper families beamlab designs from a frequency and a damping ratio.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShaperKind {
    /// Zero vibration, two impulses.
    Zv,
    /// Zero vibration and derivative, three impulses.
    Zvd,
    /// ZVD with a second derivative, four impulses.
    Zvdd,
    /// General ZVDⁿ with n derivative constraints (n = 0 is ZV).
    ZvdN(u32),
    /// Specified-negative-amplitude-free modified ZV (three impulses over 0.75 T_d).
    Mzv,
    /// Extra-insensitive, closed form at V_tol = 5 %.
    Ei,
}

/// A shaper request that cannot be designed.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum ShaperError {
    /// Frequency not positive and finite.
    #[error("shaper frequency {0} Hz is not allowed: expected a finite frequency > 0 Hz")]
    Frequency(f64),
    /// Damping outside the shaper's range.
    #[error("shaper damping ratio {value} is not allowed: expected {allowed}")]
    Damping {
        /// The ratio given.
        value: f64,
        /// The valid range in words.
        allowed: String,
    },
}

/// Default tolerable vibration of the EI family (5 %).
pub const EI_VTOL: f64 = 0.05;

impl ShaperKind {
    /// Parses the scene / CLI name (`zv`, `zvd`, `zvdd`, `zvdn` with an order, `mzv`, `ei`).
    pub fn parse(name: &str, order: u32) -> Option<Self> {
        Some(match name {
            "zv" => Self::Zv,
            "zvd" => Self::Zvd,
            "zvdd" => Self::Zvdd,
            "zvdn" => Self::ZvdN(order),
            "mzv" => Self::Mzv,
            "ei" => Self::Ei,
            _ => return None,
        })
    }

    /// The names `parse` accepts.
    pub const NAMES: &'static str = "zv, zvd, zvdd, zvdn, mzv, ei";

    /// Designs the shaper for frequency `freq_hz` and damping ratio `zeta`.
    pub fn design(self, freq_hz: f64, zeta: f64) -> Result<Vec<Impulse>, ShaperError> {
        if !(freq_hz.is_finite() && freq_hz > 0.0) {
            return Err(ShaperError::Frequency(freq_hz));
        }
        let max_zeta = if self == Self::Ei { 0.4 } else { 0.99 };
        if !(zeta.is_finite() && (0.0..max_zeta).contains(&zeta)) {
            return Err(ShaperError::Damping {
                value: zeta,
                allowed: format!("a ratio in [0, {max_zeta})"),
            });
        }
        let root = (1.0 - zeta * zeta).sqrt();
        let td = 1.0 / (freq_hz * root);
        let k = (-zeta * std::f64::consts::PI / root).exp();
        let (amps, times): (Vec<f64>, Vec<f64>) = match self {
            Self::Zv => binomial(1, k, td),
            Self::Zvd => binomial(2, k, td),
            Self::Zvdd => binomial(3, k, td),
            Self::ZvdN(n) => binomial(n + 1, k, td),
            Self::Mzv => {
                let kp = (-0.75 * zeta * std::f64::consts::PI / root).exp();
                let s = std::f64::consts::FRAC_1_SQRT_2;
                (
                    vec![1.0 - s, (2f64.sqrt() - 1.0) * kp, (1.0 - s) * kp * kp],
                    vec![0.0, 0.375 * td, 0.75 * td],
                )
            }
            Self::Ei => {
                let v = EI_VTOL;
                (
                    vec![
                        (1.0 + v) / 4.0,
                        (1.0 - v) / 2.0 * k,
                        (1.0 + v) / 4.0 * k * k,
                    ],
                    vec![0.0, 0.5 * td, td],
                )
            }
        };
        let sum: f64 = amps.iter().sum();
        Ok(amps
            .iter()
            .zip(&times)
            .map(|(&a, &t)| Impulse {
                t_s: t,
                amplitude: a / sum,
            })
            .collect())
    }
}

/// ZVDⁿ amplitudes C(m, i) Kⁱ at i·T_d/2, i = 0..=m.
fn binomial(m: u32, k: f64, td: f64) -> (Vec<f64>, Vec<f64>) {
    let mut amps = Vec::with_capacity(m as usize + 1);
    let mut c = 1.0;
    for i in 0..=m {
        amps.push(c * k.powi(i as i32));
        c = c * (m - i) as f64 / (i + 1) as f64;
    }
    let times = (0..=m).map(|i| i as f64 * 0.5 * td).collect();
    (amps, times)
}

/// Residual vibration V(f, ζ) of an impulse sequence on a mode, as a fraction
/// of a single unit impulse (shaping.md §1).
pub fn residual_vibration(impulses: &[Impulse], freq_hz: f64, zeta: f64) -> f64 {
    let w = 2.0 * std::f64::consts::PI * freq_hz;
    let wd = w * (1.0 - zeta * zeta).max(0.0).sqrt();
    let tn = impulses.iter().map(|i| i.t_s).fold(0.0, f64::max);
    let (mut c, mut s) = (0.0, 0.0);
    for i in impulses {
        let e = (zeta * w * (i.t_s - tn)).exp();
        c += i.amplitude * e * (wd * i.t_s).cos();
        s += i.amplitude * e * (wd * i.t_s).sin();
    }
    (c * c + s * s).sqrt()
}

/// Convolution of two shapers, coincident times merged (multi-mode shaping).
pub fn convolve(a: &[Impulse], b: &[Impulse]) -> Vec<Impulse> {
    let mut out: Vec<Impulse> = Vec::with_capacity(a.len() * b.len());
    for x in a {
        for y in b {
            out.push(Impulse {
                t_s: x.t_s + y.t_s,
                amplitude: x.amplitude * y.amplitude,
            });
        }
    }
    out.sort_by(|p, q| p.t_s.total_cmp(&q.t_s));
    let mut merged: Vec<Impulse> = Vec::with_capacity(out.len());
    for i in out {
        match merged.last_mut() {
            Some(last) if (last.t_s - i.t_s).abs() < 1e-12 => last.amplitude += i.amplitude,
            _ => merged.push(i),
        }
    }
    merged
}

/// Duration t_N of a shaper: the delay it adds to a move.
pub fn duration_s(impulses: &[Impulse]) -> f64 {
    impulses.iter().map(|i| i.t_s).fold(0.0, f64::max)
}
