//! The printer firmware's shaper auto-tune, reproduced rule for rule from
//! Klipper v0.13.0 (`klippy/extras/shaper_calibrate.py`,
//! `klippy/extras/shaper_defs.py`, `scripts/calibrate_shaper.py`), the
//! newest release: so that `beamlab tune --method firmware` gives the
//! numbers the firmware gives on the same record.
//!
//! On a spectrum normalised to the frequency (`ident::psd`), for each
//! family: candidate frequencies from the family's minimum to 150 Hz in
//! 0.2 Hz steps, each shaper designed at damping 0.1; its remaining
//! vibration the worst over the test damping ratios 0.075, 0.1, 0.15 of
//! Σ max(V·psd − psd_max/20, 0) over Σ max(psd − psd_max/20, 0) (bins up
//! to 200 Hz); its smoothing at 5000 mm/s² and a square-corner velocity of
//! 5 mm/s; its max_accel where the smoothing reaches 0.12; its score
//! smoothing · (v^1.5 + 0.2 v + 0.01). A family's pick: the frequency of
//! least vibration, then the least score within 1.1 × that vibration;
//! between families, one that improves the score by 20 %, or the score by
//! 5 % and the smoothing by 10 %.
//!
//! The smoothing is `shaping::smoothing` (the same measure). The
//! families' impulses are beamlab's own designs (`shaping::design`),
//! which equal the firmware's: zv, mzv, zvd, ei, and the two- and
//! three-hump EI (`ei2`, `ei3`) at V_tol = 5 %.

use super::analysis::smoothing;
use super::design::{ShaperKind, ShaperOptions};
use super::impulse::Impulse;
use crate::ident::psd::Spectrum;

/// The firmware's families: its name, beamlab's kind, and the lowest
/// candidate frequency (Hz).
pub const FAMILIES: [(&str, &str, f64); 6] = [
    ("zv", "zv", 21.0),
    ("mzv", "mzv", 23.0),
    ("zvd", "zvd", 29.0),
    ("ei", "ei", 29.0),
    ("2hump_ei", "ei2", 39.0),
    ("3hump_ei", "ei3", 48.0),
];

/// beamlab's kind for a firmware family's name (`2hump_ei` is beamlab's
/// `ei2`); None for a name the firmware lacks.
pub fn kind_of_family(family: &str) -> Option<&'static str> {
    FAMILIES.iter().find(|f| f.0 == family).map(|f| f.1)
}

/// beamlab's kind for a firmware family's name, and that family designed
/// at `freq_hz` and `damping_ratio`; None for a name the firmware lacks.
pub fn design(
    family: &str,
    freq_hz: f64,
    damping_ratio: f64,
) -> Option<(&'static str, Vec<Impulse>)> {
    let kind = FAMILIES.iter().find(|f| f.0 == family)?.1;
    let imp = ShaperKind::parse(kind, &ShaperOptions::default())?
        .design(freq_hz, damping_ratio)
        .ok()?;
    Some((kind, imp))
}

/// The families the firmware tries when none are named (not zvd).
pub const AUTOTUNE: [&str; 5] = ["zv", "mzv", "ei", "2hump_ei", "3hump_ei"];

/// The damping ratio the candidates are designed at.
pub const DEFAULT_DAMPING_RATIO: f64 = 0.1;

/// The damping ratios the remaining vibration is pessimised over.
pub const TEST_DAMPING_RATIOS: [f64; 3] = [0.075, 0.1, 0.15];

/// The highest candidate frequency (Hz, not included).
pub const MAX_SHAPER_FREQ_HZ: f64 = 150.0;

/// The candidates' step (Hz).
pub const FREQ_STEP_HZ: f64 = 0.2;

/// Bins up to this (Hz) count in the remaining vibration.
pub const MAX_FREQ_HZ: f64 = 200.0;

/// A shaper reduces vibration at most this many times: what lies under
/// psd_max over it is ignored.
pub const VIBRATION_REDUCTION: f64 = 20.0;

/// The acceleration the smoothing is measured at (mm/s²).
pub const SMOOTHING_ACCEL_MM_S2: f64 = 5000.0;

/// The square-corner velocity (mm/s).
pub const SCV_MM_S: f64 = 5.0;

/// max_accel is where the smoothing reaches this.
pub const TARGET_SMOOTHING: f64 = 0.12;

/// What the fit may be told (the firmware script's options).
#[derive(Debug, Clone, PartialEq)]
pub struct FitOptions {
    /// The families to try (the firmware's names).
    pub shapers: Vec<String>,
    /// The damping ratio the candidates are designed at.
    pub damping_ratio: f64,
    /// The square-corner velocity (mm/s).
    pub scv_mm_s: f64,
    /// Stop at a frequency whose smoothing exceeds this.
    pub max_smoothing: Option<f64>,
    /// The damping ratios to pessimise over.
    pub test_damping_ratios: Vec<f64>,
}

impl Default for FitOptions {
    fn default() -> Self {
        Self {
            shapers: AUTOTUNE.iter().map(|s| s.to_string()).collect(),
            damping_ratio: DEFAULT_DAMPING_RATIO,
            scv_mm_s: SCV_MM_S,
            max_smoothing: None,
            test_damping_ratios: TEST_DAMPING_RATIOS.to_vec(),
        }
    }
}

impl FitOptions {
    /// The options a caller set, each checked: the families to try (the
    /// firmware's names; all it tries by default without them), the
    /// smoothing to stop at, the square-corner velocity (mm/s) and the
    /// damping ratio the candidates are designed at.
    pub fn checked(
        shapers: Option<&[String]>,
        max_smoothing: Option<f64>,
        scv_mm_s: f64,
        damping_ratio: Option<f64>,
    ) -> Result<Self, crate::setting::BadSetting> {
        use crate::setting::BadSetting;
        let mut o = Self::default();
        if let Some(list) = shapers {
            o.shapers = list.iter().map(|s| s.trim().to_lowercase()).collect();
            if let Some(s) = o
                .shapers
                .iter()
                .find(|s| !FAMILIES.iter().any(|f| f.0 == s.as_str()))
            {
                let names: Vec<&str> = FAMILIES.iter().map(|f| f.0).collect();
                return Err(BadSetting::new(
                    "shapers",
                    s,
                    &format!("expected some of {}", names.join(", ")),
                ));
            }
        }
        if let Some(s) = max_smoothing {
            if !(s.is_finite() && s >= 0.05) {
                return Err(BadSetting::new(
                    "max_smoothing",
                    s,
                    "must be at least 0.05 (as the firmware's)",
                ));
            }
            o.max_smoothing = Some(s);
        }
        if !(scv_mm_s.is_finite() && scv_mm_s > 0.0) {
            return Err(BadSetting::new(
                "scv",
                scv_mm_s,
                "expected a velocity above 0 mm/s",
            ));
        }
        o.scv_mm_s = scv_mm_s;
        if let Some(z) = damping_ratio {
            if !(z.is_finite() && z > 0.0 && z < 1.0) {
                return Err(BadSetting::new("damping_ratio", z, "expected (0, 1)"));
            }
            o.damping_ratio = z;
        }
        Ok(o)
    }
}

/// One family's fitted shaper.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Fitted {
    /// The firmware's name of the family.
    pub name: String,
    /// Its frequency (Hz).
    pub freq_hz: f64,
    /// Remaining vibration (a fraction).
    pub vibrations: f64,
    /// Smoothing (mm) at 5000 mm/s².
    pub smoothing: f64,
    /// The acceleration where the smoothing reaches 0.12 (mm/s²).
    pub max_accel: f64,
    /// The firmware's score.
    pub score: f64,
    /// Its response over the spectrum's bins (the worst over the test
    /// damping ratios), for the graph.
    #[serde(skip)]
    pub response: Vec<f64>,
}

/// A max_accel (mm/s²) as the firmware's script suggests it: rounded to
/// a hundred, as it prints it.
pub fn suggested_max_accel(max_accel_mm_s2: f64) -> f64 {
    (max_accel_mm_s2 / 100.0).round() * 100.0
}

impl Fitted {
    /// The max_accel the firmware's script suggests for this family
    /// (mm/s²): where the smoothing reaches its target, rounded.
    pub fn suggested_max_accel(&self) -> f64 {
        suggested_max_accel(self.max_accel)
    }
}

/// The fit of every family asked for, and the one recommended.
#[derive(Debug, Clone, PartialEq)]
pub struct Tuned {
    /// Each family's pick, in the firmware's order.
    pub shapers: Vec<Fitted>,
    /// The index of the recommended one.
    pub recommended: usize,
}

/// The shaper's response at each of `freqs` for a system of damping `dr`:
/// the firmware's `_estimate_shaper` (the residual after the last impulse).
pub fn response(imp: &[Impulse], dr: f64, freqs: &[f64]) -> Vec<f64> {
    let sum_a: f64 = imp.iter().map(|i| i.amplitude).sum();
    let t_end = imp.last().map_or(0.0, |i| i.t_s);
    let root = (1.0 - dr * dr).sqrt();
    freqs
        .iter()
        .map(|f| {
            let w = std::f64::consts::TAU * f;
            let (mut s, mut c) = (0.0, 0.0);
            for i in imp {
                let weight = i.amplitude * (-dr * w * (t_end - i.t_s)).exp();
                s += weight * (w * root * i.t_s).sin();
                c += weight * (w * root * i.t_s).cos();
            }
            (s * s + c * c).sqrt() / sum_a
        })
        .collect()
}

/// The share of the spectrum's vibration above psd_max / 20 that the
/// shaper leaves, with its response.
fn remaining(imp: &[Impulse], dr: f64, freqs: &[f64], psd: &[f64]) -> (f64, Vec<f64>) {
    let vals = response(imp, dr, freqs);
    let max = psd.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let threshold = max / VIBRATION_REDUCTION;
    let left: f64 = vals
        .iter()
        .zip(psd)
        .map(|(v, p)| (v * p - threshold).max(0.0))
        .sum();
    let all: f64 = psd.iter().map(|p| (p - threshold).max(0.0)).sum();
    (left / all, vals)
}

/// The firmware's remaining vibration of `imp` on the normalised spectrum
/// `s` (bins up to 200 Hz), the worst over `test_damping_ratios`: the
/// measure `tune` fits by, for any shaper (beamlab's own too).
pub fn vibrations(imp: &[Impulse], s: &Spectrum, test_damping_ratios: &[f64]) -> f64 {
    let keep = s.freq_hz.iter().filter(|f| **f <= MAX_FREQ_HZ).count();
    test_damping_ratios
        .iter()
        .map(|&dr| remaining(imp, dr, &s.freq_hz[..keep], &s.psd[..keep]).0)
        .fold(0.0, f64::max)
}

/// The acceleration (mm/s²) at which the smoothing reaches 0.12, by the
/// firmware's bisection (to 1e-8 of a doubling bracket).
pub fn max_accel(imp: &[Impulse], scv: f64) -> f64 {
    let ok = |a: f64| smoothing(imp, a, scv) <= TARGET_SMOOTHING;
    let (mut left, mut right) = (1.0f64, 1.0f64);
    if !ok(1e-9) {
        return 0.0;
    }
    while !ok(left) {
        right = left;
        left *= 0.5;
    }
    if right == left {
        while ok(right) {
            right *= 2.0;
        }
    }
    while right - left > 1e-8 {
        let middle = 0.5 * (left + right);
        if ok(middle) {
            left = middle;
        } else {
            right = middle;
        }
    }
    left
}

/// The candidates of a family from `min_hz`: numpy's arange(start, 150, 0.2).
fn candidates(min_hz: f64) -> Vec<f64> {
    let start = min_hz.min(MAX_SHAPER_FREQ_HZ - 1e-7);
    let n = ((MAX_SHAPER_FREQ_HZ - start) / FREQ_STEP_HZ).ceil() as usize;
    (0..n).map(|k| start + k as f64 * FREQ_STEP_HZ).collect()
}

/// One family's fit on the normalised spectrum (bins up to 200 Hz).
fn fit_family(
    name: &str,
    kind: &ShaperKind,
    min_hz: f64,
    freqs: &[f64],
    psd: &[f64],
    o: &FitOptions,
) -> Option<Fitted> {
    let mut best: Option<usize> = None;
    let mut results: Vec<Fitted> = Vec::new();
    for f in candidates(min_hz).into_iter().rev() {
        let imp = kind.design(f, o.damping_ratio).ok()?;
        let smooth = smoothing(&imp, SMOOTHING_ACCEL_MM_S2, o.scv_mm_s);
        if let (Some(limit), Some(b)) = (o.max_smoothing, best)
            && smooth > limit
        {
            return Some(results.swap_remove(b));
        }
        let mut vibrations = 0.0f64;
        let mut worst = vec![0.0f64; freqs.len()];
        for &dr in &o.test_damping_ratios {
            let (v, vals) = remaining(&imp, dr, freqs, psd);
            for (w, x) in worst.iter_mut().zip(vals) {
                *w = w.max(x);
            }
            vibrations = vibrations.max(v);
        }
        let score = smooth * (vibrations.powf(1.5) + 0.2 * vibrations + 0.01);
        results.push(Fitted {
            name: name.to_string(),
            freq_hz: f,
            vibrations,
            smoothing: smooth,
            max_accel: max_accel(&imp, o.scv_mm_s),
            score,
            response: worst,
        });
        let last = results.len() - 1;
        if best.is_none_or(|b| results[b].vibrations > vibrations) {
            best = Some(last);
        }
    }
    let best = best?;
    // the least score among those not much worse than the best, from the
    // lowest frequency up
    let mut selected = best;
    for k in (0..results.len()).rev() {
        if results[k].vibrations < results[best].vibrations * 1.1
            && results[k].score < results[selected].score
        {
            selected = k;
        }
    }
    Some(results.swap_remove(selected))
}

/// The firmware's fit on `spectrum` (normalised to the frequency): every
/// family asked for, and the recommendation; None when no family can be
/// fitted (no family named, or a spectrum with no vibration above its
/// threshold).
pub fn tune(spectrum: &Spectrum, o: &FitOptions) -> Option<Tuned> {
    let keep = spectrum
        .freq_hz
        .iter()
        .filter(|f| **f <= MAX_FREQ_HZ)
        .count();
    let freqs = &spectrum.freq_hz[..keep];
    let psd = &spectrum.psd[..keep];
    let max = psd.iter().copied().fold(0.0f64, f64::max);
    if !(max > 0.0 && max.is_finite()) {
        return None;
    }
    let opts = ShaperOptions::default();
    let mut shapers: Vec<Fitted> = Vec::new();
    let mut recommended: Option<usize> = None;
    for (name, kind_name, min_hz) in FAMILIES {
        if !o.shapers.iter().any(|s| s == name) {
            continue;
        }
        let kind = ShaperKind::parse(kind_name, &opts)?;
        let Some(fit) = fit_family(name, &kind, min_hz, freqs, psd, o) else {
            continue;
        };
        shapers.push(fit);
        let new = shapers.len() - 1;
        let better = recommended.is_none_or(|b| {
            let (s, r) = (&shapers[new], &shapers[b]);
            s.score * 1.2 < r.score || (s.score * 1.05 < r.score && s.smoothing * 1.1 < r.smoothing)
        });
        if better {
            recommended = Some(new);
        }
    }
    Some(Tuned {
        shapers,
        recommended: recommended?,
    })
}
