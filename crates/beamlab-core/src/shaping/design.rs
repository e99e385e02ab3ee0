//! The shaper family of docs/shaping.md §2, designed from a frequency (Hz) and a
//! damping ratio: the zero-vibration family (ZV, ZVD, ZVDD, ZVDⁿ), MZV, the
//! extra-insensitive family (one, two and three humps, closed form or damped
//! curve fit), the negative UM-ZV and SNA, and custom lists.
//!
//! Default EI form: the closed form (with the damped period and the factor K).
//! It is exact at ζ = 0 (V = V_tol at the design frequency, zeros either
//! side), accepts any tolerance, and for the lightly damped beams beamlab is
//! about (ζ ≲ 0.02) it differs from the curve fit by well under a percent of
//! V. The curve fit (`ei-fit`, `ei2-fit`, `ei3-fit`) holds the humps near 5 %
//! at heavier damping, where the closed form's hump sinks (3.55 % at ζ = 0.1),
//! and is offered for that case.

use super::impulse::{Impulse, ShaperError};

use super::ei_fit;
use std::f64::consts::PI;

/// A default as the number the code uses and the text the scene schema
/// shows (`scene::schema`, the docs made from it), both from one literal.
macro_rules! default_value {
    ($(#[$doc:meta])* $name:ident, $text:ident: $ty:ty = $v:expr) => {
        $(#[$doc])*
        pub const $name: $ty = $v;
        #[doc = concat!("[`", stringify!($name), "`] as a scene file writes it.")]
        pub const $text: &str = stringify!($v);
    };
}

default_value!(
    /// Default tolerable vibration of the EI family and of SI (5 %).
    EI_VTOL, EI_VTOL_TEXT: f64 = 0.05
);
default_value!(
    /// Default ZVDⁿ order.
    ZVDN_ORDER, ZVDN_ORDER_TEXT: u32 = 2
);
default_value!(
    /// Default magnitude of SNA's negative impulse.
    SNA_NEGATIVE, SNA_NEGATIVE_TEXT: f64 = 0.5
);
default_value!(
    /// Default SI band, as multiples of the design frequency.
    SI_RANGE, SI_RANGE_TEXT: [f64; 2] = [0.8, 1.2]
);

/// How an extra-insensitive shaper is computed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EiForm {
    /// The closed form at tolerance `vtol` (a fraction, e.g. 0.05).
    Closed {
        /// Tolerable vibration V_tol.
        vtol: f64,
    },
    /// The damped curve fit at V_tol = 5 %.
    Fit,
}

/// The shapers beamlab designs.
#[derive(Debug, Clone, PartialEq)]
pub enum ShaperKind {
    /// Zero vibration, two impulses.
    Zv,
    /// Zero vibration and derivative, three impulses.
    Zvd,
    /// ZVD with a second derivative, four impulses.
    Zvdd,
    /// General ZVDⁿ with n derivative constraints (n = 0 is ZV, 1 ZVD, ...).
    ZvdN(u32),
    /// Modified ZV: three positive impulses over 0.75 T_d.
    Mzv,
    /// Extra-insensitive with 1, 2 or 3 humps.
    Ei {
        /// 1, 2 or 3.
        humps: u8,
        /// Closed form or curve fit.
        form: EiForm,
    },
    /// Unity-magnitude negative ZV (1, −1, 1 over T/3), undamped design.
    UmZv,
    /// Specified negative amplitude (a, −n, a), undamped design.
    Sna {
        /// The magnitude n of the negative impulse, in (0, 2].
        negative: f64,
    },
    /// Specified insensitivity: the shortest positive shaper with V ≤ `vtol`
    /// over [range₀·f, range₁·f] (`si::design_si`).
    Si {
        /// The range as multiples of the design frequency.
        range: [f64; 2],
        /// The tolerable vibration V over it.
        vtol: f64,
    },
    /// A user's list (already checked by `ops::custom`); frequency ignored.
    Custom(Vec<Impulse>),
}

/// How one named kind is made from the options.
type MakeKind = fn(&ShaperOptions) -> ShaperKind;

/// Every kind `parse` makes, by the name scene files, the command line and
/// the panels use: the one list of them (`SHAPER_KINDS` is read off it).
const KINDS: [(&str, MakeKind); 14] = [
    ("zv", |_| ShaperKind::Zv),
    ("zvd", |_| ShaperKind::Zvd),
    ("zvdd", |_| ShaperKind::Zvdd),
    ("zvdn", |o| ShaperKind::ZvdN(o.order)),
    ("mzv", |_| ShaperKind::Mzv),
    ("ei", |o| ShaperKind::ei(1, o)),
    ("ei2", |o| ShaperKind::ei(2, o)),
    ("ei3", |o| ShaperKind::ei(3, o)),
    ("ei-fit", |_| ShaperKind::Ei {
        humps: 1,
        form: EiForm::Fit,
    }),
    ("ei2-fit", |_| ShaperKind::Ei {
        humps: 2,
        form: EiForm::Fit,
    }),
    ("ei3-fit", |_| ShaperKind::Ei {
        humps: 3,
        form: EiForm::Fit,
    }),
    ("si", |o| ShaperKind::Si {
        range: o.si_range,
        vtol: o.vtol,
    }),
    ("umzv", |_| ShaperKind::UmZv),
    ("sna", |o| ShaperKind::Sna {
        negative: o.negative,
    }),
];

/// What each value of `shaper.kind` is, in one sentence with where it is
/// defined (the panels' tooltips): `docs/shaping.md` §2 has every formula.
pub const KIND_SUMMARIES: [(&str, &str); SHAPER_KINDS.len()] = [
    (
        "none",
        "No shaping: the planned move as it is (the 100 % the residual is measured against).",
    ),
    (
        "zv",
        "Zero vibration: two impulses half a damped period apart; the shortest positive shaper, and the least robust (shaping.md §2).",
    ),
    (
        "zvd",
        "Zero vibration and derivative: three impulses over one period; a flat notch that forgives a ±10 % frequency error (shaping.md §2).",
    ),
    (
        "zvdd",
        "ZVD with a second derivative: four impulses over 1.5 periods, a wider notch still (shaping.md §2).",
    ),
    (
        "zvdn",
        "ZVDⁿ: n derivatives, n + 2 binomial impulses over (n + 1)/2 periods; wider and slower as n grows (shaping.md §2).",
    ),
    (
        "mzv",
        "Modified ZV: three impulses over 0.75 period, between ZV and ZVD in length and robustness; a printer firmware's common pick (shaping.md §2).",
    ),
    (
        "ei",
        "Extra-insensitive: allows V_tol (5 %) at the design frequency to widen the band under it, one period long (shaping.md §2).",
    ),
    (
        "ei2",
        "Two-hump EI: four impulses over 1.5 periods, two humps of V_tol, a wider band than EI (shaping.md §2).",
    ),
    (
        "ei3",
        "Three-hump EI: five impulses over two periods, the widest band of the EI family (shaping.md §2).",
    ),
    (
        "ei-fit",
        "EI from a firmware's curve fit in ζ: more exact than the closed form on a damped beam (shaping.md §2).",
    ),
    (
        "ei2-fit",
        "Two-hump EI from the firmware's curve fit in ζ (shaping.md §2).",
    ),
    (
        "ei3-fit",
        "Three-hump EI from the firmware's curve fit in ζ (shaping.md §2).",
    ),
    (
        "si",
        "Specified insensitivity: the shortest shaper keeping V under V_tol over a chosen frequency range, found by optimisation (shaping.md §2).",
    ),
    (
        "umzv",
        "Unity-magnitude ZV: impulses +1, −1, +1 over a third of a period; very short, but it can excite higher modes (shaping.md §2).",
    ),
    (
        "sna",
        "Specified negative amplitude: three impulses with a negative middle one of chosen size; shorter than ZV (shaping.md §2).",
    ),
    (
        "custom",
        "Your own list of impulse amplitudes and times (shaper.amplitudes, shaper.times).",
    ),
];

/// The one-sentence summary of a `shaper.kind` value, if it is one.
pub fn kind_summary(name: &str) -> Option<&'static str> {
    KIND_SUMMARIES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, s)| *s)
}

/// Every value of `shaper.kind`: "none", the kinds `parse` makes, in their
/// order, and "custom" (which needs its impulse lists). Made from `KINDS`.
pub const SHAPER_KINDS: [&str; KINDS.len() + 2] = {
    let mut out = ["none"; KINDS.len() + 2];
    let mut i = 0;
    while i < KINDS.len() {
        out[i + 1] = KINDS[i].0;
        i += 1;
    }
    out[KINDS.len() + 1] = "custom";
    out
};

/// Extra parameters some shapers take.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShaperOptions {
    /// ZVDⁿ order n.
    pub order: u32,
    /// EI closed-form tolerance V_tol.
    pub vtol: f64,
    /// SNA's negative amplitude magnitude.
    pub negative: f64,
    /// SI's frequency range, as multiples of the design frequency.
    pub si_range: [f64; 2],
}

impl Default for ShaperOptions {
    fn default() -> Self {
        Self {
            order: ZVDN_ORDER,
            vtol: EI_VTOL,
            negative: SNA_NEGATIVE,
            si_range: SI_RANGE,
        }
    }
}

impl ShaperKind {
    /// The closed-form EI with `humps` at the options' tolerance.
    fn ei(humps: u8, o: &ShaperOptions) -> Self {
        Self::Ei {
            humps,
            form: EiForm::Closed { vtol: o.vtol },
        }
    }

    /// Parses a scene / CLI name. `custom` is not parsed here: it needs its list
    /// (`ops::custom`).
    pub fn parse(name: &str, opts: &ShaperOptions) -> Option<Self> {
        KINDS
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, make)| make(opts))
    }

    /// Every kind's name, comma-separated, for what a message allows
    /// ("custom" last: it needs its impulse lists).
    pub fn names() -> String {
        SHAPER_KINDS[1..].join(", ")
    }

    /// The short name (the inverse of `parse`).
    pub fn name(&self) -> String {
        match self {
            Self::Zv => "zv".into(),
            Self::Zvd => "zvd".into(),
            Self::Zvdd => "zvdd".into(),
            Self::ZvdN(n) => format!("zvd{n}"),
            Self::Mzv => "mzv".into(),
            Self::Ei { humps, form } => {
                let base = if *humps == 1 {
                    "ei".to_string()
                } else {
                    format!("ei{humps}")
                };
                match form {
                    EiForm::Closed { .. } => base,
                    EiForm::Fit => format!("{base}-fit"),
                }
            }
            Self::UmZv => "umzv".into(),
            Self::Sna { .. } => "sna".into(),
            Self::Si { .. } => "si".into(),
            Self::Custom(_) => "custom".into(),
        }
    }

    /// Whether the design is undamped only (the negative shapers).
    pub fn undamped_only(&self) -> bool {
        matches!(self, Self::UmZv | Self::Sna { .. })
    }

    /// The damping ratio this kind is designed at for a mode of damping
    /// `zeta`: the mode's own, but 0 for a kind that is undamped only
    /// (UMZV, SNA), whose design holds for a lightly damped mode too.
    pub fn design_zeta(&self, zeta: f64) -> f64 {
        if self.undamped_only() { 0.0 } else { zeta }
    }

    /// The damping ratios the design accepts, as [0, max).
    fn max_damping(&self) -> f64 {
        match self {
            Self::Ei { humps: 1, .. } => 0.4,
            Self::Ei { humps: 2, .. } => 0.3,
            Self::Ei { .. } => 0.2,
            Self::Si { .. } => 0.5,
            _ => 1.0,
        }
    }

    /// Refuses a damping ratio the shaper cannot be designed for: an
    /// undamped design takes 0 only, the others [0, their maximum).
    fn check_damping(&self, zeta: f64) -> Result<(), ShaperError> {
        let damping_err = |allowed: String| ShaperError::Damping {
            shaper: self.name(),
            value: zeta,
            allowed,
        };
        if self.undamped_only() {
            if zeta != 0.0 {
                return Err(damping_err(
                    "0 (an undamped design; use zv, zvd or ei for a damped mode)".into(),
                ));
            }
        } else {
            let max = self.max_damping();
            if !(zeta.is_finite() && (0.0..max).contains(&zeta)) {
                return Err(damping_err(format!("a ratio in [0, {max})")));
            }
        }
        Ok(())
    }

    /// Designs the shaper for frequency `freq_hz` and damping ratio `zeta`;
    /// amplitudes normalised to sum to 1, the first time 0.
    pub fn design(&self, freq_hz: f64, zeta: f64) -> Result<Vec<Impulse>, ShaperError> {
        if let Self::Custom(list) = self {
            return Ok(list.clone());
        }
        if !(freq_hz.is_finite() && freq_hz > 0.0) {
            return Err(ShaperError::Frequency(freq_hz));
        }
        self.check_damping(zeta)?;
        if let Self::Si { range, vtol } = self {
            return super::si::design_si(range[0] * freq_hz, range[1] * freq_hz, zeta, *vtol);
        }
        let root = (1.0 - zeta * zeta).sqrt();
        let t_undamped = 1.0 / freq_hz;
        let td = t_undamped / root;
        let k = (-zeta * PI / root).exp();
        let (amps, times): (Vec<f64>, Vec<f64>) = match self {
            Self::Zv => binomial(1, k, td),
            Self::Zvd => binomial(2, k, td),
            Self::Zvdd => binomial(3, k, td),
            Self::ZvdN(n) => {
                if *n > 8 {
                    return Err(ShaperError::Parameter {
                        name: "order".into(),
                        value: n.to_string(),
                        allowed: "an order in 0..=8".into(),
                    });
                }
                binomial(n + 1, k, td)
            }
            Self::Mzv => {
                let kp = (-0.75 * zeta * PI / root).exp();
                let s = std::f64::consts::FRAC_1_SQRT_2;
                (
                    vec![1.0 - s, (2f64.sqrt() - 1.0) * kp, (1.0 - s) * kp * kp],
                    vec![0.0, 0.375 * td, 0.75 * td],
                )
            }
            Self::Ei { humps, form } => match form {
                EiForm::Fit => match humps {
                    1 => ei_fit::ei1(EI_VTOL, zeta, td),
                    2 => ei_fit::ei2(zeta, t_undamped),
                    _ => ei_fit::ei3(zeta, t_undamped),
                },
                EiForm::Closed { vtol } => {
                    let v = *vtol;
                    if !(v.is_finite() && v > 0.0 && v <= 0.2) {
                        return Err(ShaperError::Parameter {
                            name: "tolerance".into(),
                            value: v.to_string(),
                            allowed: "a tolerable vibration in (0, 0.2]".into(),
                        });
                    }
                    ei_closed(*humps, v, k, td)
                }
            },
            Self::UmZv => (
                vec![1.0, -1.0, 1.0],
                vec![0.0, t_undamped / 6.0, t_undamped / 3.0],
            ),
            Self::Sna { negative } => sna(*negative, freq_hz)?,
            Self::Custom(_) | Self::Si { .. } => unreachable!("handled above"),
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

/// The SNA shaper's amplitudes and times for a negative impulse of size
/// `negative` in (0, 2] at `freq_hz`, before normalisation.
fn sna(negative: f64, freq_hz: f64) -> Result<(Vec<f64>, Vec<f64>), ShaperError> {
    let n = negative;
    if !(n.is_finite() && n > 0.0 && n <= 2.0) {
        return Err(ShaperError::Parameter {
            name: "negative".into(),
            value: n.to_string(),
            allowed: "a negative-impulse magnitude in (0, 2]".into(),
        });
    }
    let b = -n;
    let a = (1.0 - b) / 2.0;
    let w = 2.0 * PI * freq_hz;
    Ok((
        vec![a, b, a],
        vec![
            0.0,
            (-b / (2.0 * a)).acos() / w,
            (b * b / (2.0 * a * a) - 1.0).acos() / w,
        ],
    ))
}

/// The closed-form EI family at tolerance `v`, before normalisation.
fn ei_closed(humps: u8, v: f64, k: f64, td: f64) -> (Vec<f64>, Vec<f64>) {
    let times = |n: usize| (0..n).map(|i| i as f64 * 0.5 * td).collect::<Vec<_>>();
    match humps {
        1 => (
            vec![
                (1.0 + v) / 4.0,
                (1.0 - v) / 2.0 * k,
                (1.0 + v) / 4.0 * k * k,
            ],
            times(3),
        ),
        2 => {
            let x = (v * v * ((1.0 - v * v).sqrt() + 1.0)).cbrt();
            let a1 = (3.0 * x * x + 2.0 * x + 3.0 * v * v) / (16.0 * x);
            (
                vec![a1, (0.5 - a1) * k, (0.5 - a1) * k * k, a1 * k.powi(3)],
                times(4),
            )
        }
        _ => {
            let a1 = (1.0 + 3.0 * v + 2.0 * (2.0 * (v + 1.0) * v).sqrt()) / 16.0;
            let a2 = (1.0 - v) / 4.0;
            (
                vec![
                    a1,
                    a2 * k,
                    ((1.0 + v) / 2.0 - 2.0 * a1) * k * k,
                    a2 * k.powi(3),
                    a1 * k.powi(4),
                ],
                times(5),
            )
        }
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

#[cfg(test)]
mod summary_tests {
    #[test]
    fn every_kind_has_its_summary_in_the_kinds_order() {
        let named: Vec<&str> = super::KIND_SUMMARIES.iter().map(|(n, _)| *n).collect();
        assert_eq!(named, super::SHAPER_KINDS);
        assert!(super::KIND_SUMMARIES.iter().all(|(_, s)| s.ends_with('.')));
    }
}
