//! The printer firmware's shaper auto-tune, reproduced rule for rule from
//! Klipper (`klippy/extras/shaper_calibrate.py`,
//! `klippy/extras/shaper_defs.py`, `scripts/calibrate_shaper.py`): its git
//! master by default, which a printer installed from git runs, and the
//! v0.13.0 release on request (`FitOptions::firmware`,
//! `shaping::firmware_defs`): so that `beamlab tune --method firmware`
//! gives the numbers the firmware gives on the same record.
//!
//! On a spectrum normalised to the frequency (`ident::psd`), for each
//! family: candidate frequencies from the family's minimum to 150 Hz in
//! 0.2 Hz steps, each shaper designed at damping 0.1; its remaining
//! vibration the worst over the test damping ratios 0.075, 0.1, 0.15 of
//! Σ max(V·psd − psd_max/20, 0) over Σ max(psd − psd_max/20, 0) (bins up
//! to 200 Hz); its smoothing at 5000 mm/s² and a square-corner velocity of
//! 5 mm/s; its max_accel where the smoothing reaches 0.12; its score
//! smoothing · (v^1.5 + 0.2 v + 0.01). A family's pick: the frequency of
//! least vibration, then the least score within 1.1 × that vibration (and
//! 0.05 points more, on master); between families, one that improves the
//! score by 20 %, or the score by 5 % and the smoothing by 10 %.
//!
//! Master adds: several records of one axis are fitted together, each
//! candidate's vibration the worst over them (v0.13.0 averaged their
//! spectra); an optional cap on the remaining vibration that overrides
//! the score; a candidate of the family just fitted that leaves less
//! vibration and less smoothing than the pick so far takes its place; and
//! a zv pick gives way to the first other family that leaves 10 % less
//! vibration.
//!
//! The smoothing is `shaping::smoothing` (the same measure).

use super::analysis::smoothing;
use super::firmware_defs::Klipper;
use super::impulse::Impulse;
use crate::ident::psd::Spectrum;

use super::design::{ShaperKind, ShaperOptions};
pub use super::firmware_defs::{FAMILIES, kind_of_family};
use super::firmware_measures::Weighed;
pub use super::firmware_measures::{
    MAX_FREQ_HZ, TARGET_SMOOTHING, VIBRATION_REDUCTION, max_accel, response, vibrations,
};

/// beamlab's kind for a firmware family's name, and that family designed
/// at `freq_hz` and `damping_ratio` as the firmware `version` defines it;
/// None for a name the firmware lacks.
pub fn design(
    version: Klipper,
    family: &str,
    freq_hz: f64,
    damping_ratio: f64,
) -> Option<(&'static str, Vec<Impulse>)> {
    let kind = version.kind(family)?;
    Some((kind, version.design(family, freq_hz, damping_ratio)?))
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

/// The acceleration the smoothing is measured at (mm/s²).
pub const SMOOTHING_ACCEL_MM_S2: f64 = 5000.0;

/// The square-corner velocity (mm/s).
pub const SCV_MM_S: f64 = 5.0;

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
    /// The firmware version whose rules the fit follows.
    pub firmware: Klipper,
    /// The most remaining vibration (a fraction) a pick may leave, on
    /// master: a family that leaves more gives way to one that leaves
    /// less, whatever its score.
    pub max_vibrations: Option<f64>,
}

impl Default for FitOptions {
    fn default() -> Self {
        Self {
            shapers: AUTOTUNE.iter().map(|s| s.to_string()).collect(),
            damping_ratio: DEFAULT_DAMPING_RATIO,
            scv_mm_s: SCV_MM_S,
            max_smoothing: None,
            test_damping_ratios: TEST_DAMPING_RATIOS.to_vec(),
            firmware: Klipper::default(),
            max_vibrations: None,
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

impl FitOptions {
    /// These options under the firmware version named `firmware`
    /// (`Klipper::parse`; master when None) and with a cap on the
    /// remaining vibration in percent (at least 0.1, as the firmware's
    /// script takes it; master only).
    pub fn following(
        mut self,
        firmware: Option<&str>,
        max_vibrations_percent: Option<f64>,
    ) -> Result<Self, crate::setting::BadSetting> {
        use crate::setting::BadSetting;
        if let Some(f) = firmware {
            self.firmware = Klipper::parse(f)?;
        }
        if let Some(p) = max_vibrations_percent {
            if !(p.is_finite() && p >= 0.1) {
                return Err(BadSetting::new(
                    "max_vibrations",
                    p,
                    "expected at least 0.1 % (as the firmware's)",
                ));
            }
            if self.firmware == Klipper::V0_13 {
                return Err(BadSetting::new(
                    "max_vibrations",
                    p,
                    "Klipper v0.13.0 has no cap on the remaining vibration; follow its master to use one",
                ));
            }
            self.max_vibrations = Some(p / 100.0);
        }
        Ok(self)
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
    /// The firmware version whose rules gave it.
    pub firmware: Klipper,
}

/// The candidates of a family from `min_hz`: numpy's arange(start, 150, 0.2).
fn candidates(min_hz: f64) -> Vec<f64> {
    let start = min_hz.min(MAX_SHAPER_FREQ_HZ - 1e-7);
    let n = ((MAX_SHAPER_FREQ_HZ - start) / FREQ_STEP_HZ).ceil() as usize;
    (0..n).map(|k| start + k as f64 * FREQ_STEP_HZ).collect()
}

/// Every candidate of one family, highest frequency first, and the one
/// the family picks.
struct FamilyFit {
    results: Vec<Fitted>,
    selected: usize,
}

/// One family's fit on the normalised spectra `sets` (the response for
/// the graph on the first set's bins).
fn fit_family(name: &str, min_hz: f64, sets: &[Weighed], o: &FitOptions) -> Option<FamilyFit> {
    let master = o.firmware == Klipper::Master;
    let kind = ShaperKind::parse(o.firmware.kind(name)?, &ShaperOptions::default())?;
    let mut best: Option<usize> = None;
    let mut results: Vec<Fitted> = Vec::new();
    for f in candidates(min_hz).into_iter().rev() {
        let imp = kind.design(f, o.damping_ratio).ok()?;
        let smooth = smoothing(&imp, SMOOTHING_ACCEL_MM_S2, o.scv_mm_s);
        if let (Some(limit), Some(b)) = (o.max_smoothing, best)
            && smooth > limit
        {
            // the firmware returns its least vibration here, unselected
            return Some(FamilyFit {
                results,
                selected: b,
            });
        }
        let mut vibrations = 0.0f64;
        let mut worst = vec![0.0f64; sets[0].freqs.len()];
        for (k, set) in sets.iter().enumerate() {
            for &dr in &o.test_damping_ratios {
                let (v, vals) = set.remaining(&imp, dr);
                if k == 0 {
                    for (w, x) in worst.iter_mut().zip(vals) {
                        *w = w.max(x);
                    }
                }
                vibrations = vibrations.max(v);
            }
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
    // lowest frequency up; on master, over a vibration cap the best leaves,
    // the highest such frequency
    let near = results[best].vibrations * 1.1 + if master { 0.0005 } else { 0.0 };
    let over_cap = master
        && o.max_vibrations
            .is_some_and(|m| results[best].vibrations > m);
    let mut selected = best;
    for k in (0..results.len()).rev() {
        if results[k].vibrations < near && (results[k].score < results[selected].score || over_cap)
        {
            selected = k;
        }
    }
    Some(FamilyFit { results, selected })
}

/// Whether the family's pick `s` takes the recommendation from `r`: a
/// score 20 % better, or 5 % better with 10 % less smoothing; on master
/// also less vibration where `r` leaves more than the cap.
fn takes_over(s: &Fitted, r: &Fitted, o: &FitOptions) -> bool {
    let capped = o.firmware == Klipper::Master
        && o.max_vibrations.is_some_and(|m| r.vibrations > m)
        && s.vibrations < r.vibrations;
    s.score * 1.2 < r.score
        || (s.score * 1.05 < r.score && s.smoothing * 1.1 < r.smoothing)
        || capped
}

/// The firmware's fit on `spectrum` (normalised to the frequency): every
/// family asked for, and the recommendation; None when no family can be
/// fitted (no family named, or a spectrum with no vibration above its
/// threshold).
pub fn tune(spectrum: &Spectrum, o: &FitOptions) -> Option<Tuned> {
    tune_records(std::slice::from_ref(spectrum), o)
}

/// The firmware's fit on several records of one axis (each normalised to
/// the frequency), combined as the version followed combines them: on
/// master each candidate's vibration is the worst over the records; on
/// v0.13.0 their spectra are averaged (on the first one's bins) first.
pub fn tune_records(spectra: &[Spectrum], o: &FitOptions) -> Option<Tuned> {
    if spectra.is_empty() {
        return None;
    }
    let averaged;
    let used: &[Spectrum] = if o.firmware == Klipper::V0_13 && spectra.len() > 1 {
        averaged = [average(spectra)];
        &averaged
    } else {
        spectra
    };
    let sets: Vec<Weighed> = used.iter().map(Weighed::new).collect::<Option<_>>()?;
    let (shapers, recommended) = match o.firmware {
        Klipper::V0_13 => recommend_release(&sets, o),
        Klipper::Master => recommend_master(&sets, o),
    };
    Some(Tuned {
        shapers,
        recommended: recommended?,
        firmware: o.firmware,
    })
}

/// The families asked for, in the order the version tries them: the
/// firmware's own order on v0.13.0, the order named on master.
fn families_in_order(o: &FitOptions) -> Vec<(&'static str, f64)> {
    let known = |n: &str| FAMILIES.iter().find(|f| f.0 == n).map(|f| (f.0, f.2));
    match o.firmware {
        Klipper::V0_13 => FAMILIES
            .iter()
            .filter(|f| o.shapers.iter().any(|s| s == f.0))
            .map(|f| (f.0, f.2))
            .collect(),
        Klipper::Master => o.shapers.iter().filter_map(|s| known(s)).collect(),
    }
}

/// Every family asked for fitted, in the version's order (each on its
/// own thread: the families are independent, the recommendation after
/// them is not).
fn fit_families(sets: &[Weighed], o: &FitOptions) -> Vec<FamilyFit> {
    use rayon::prelude::*;
    families_in_order(o)
        .par_iter()
        .filter_map(|&(name, min_hz)| fit_family(name, min_hz, sets, o))
        .collect()
}

/// v0.13.0's recommendation: each family's pick against the best so far.
fn recommend_release(sets: &[Weighed], o: &FitOptions) -> (Vec<Fitted>, Option<usize>) {
    let mut shapers: Vec<Fitted> = Vec::new();
    let mut recommended: Option<usize> = None;
    for mut fit in fit_families(sets, o) {
        shapers.push(fit.results.swap_remove(fit.selected));
        let new = shapers.len() - 1;
        if recommended.is_none_or(|b| takes_over(&shapers[new], &shapers[b], o)) {
            recommended = Some(new);
        }
    }
    (shapers, recommended)
}

/// Master's recommendation: as v0.13.0's, then any candidate of the
/// family just fitted with less vibration and less smoothing than the
/// recommendation so far becomes both the family's pick and the
/// recommendation (lowest frequency first); a zv recommendation gives way
/// to the first other family leaving 10 % less vibration.
fn recommend_master(sets: &[Weighed], o: &FitOptions) -> (Vec<Fitted>, Option<usize>) {
    let mut shapers: Vec<Fitted> = Vec::new();
    let mut best: Option<Fitted> = None;
    let mut recommended: Option<usize> = None;
    for fit in fit_families(sets, o) {
        let mut pick = fit.results[fit.selected].clone();
        let mut pick_is_best = false;
        if best.as_ref().is_none_or(|b| takes_over(&pick, b, o)) {
            best = Some(pick.clone());
            pick_is_best = true;
        }
        for s in fit.results.iter().rev() {
            let b = best.as_ref().expect("a recommendation is set above");
            if s.vibrations < b.vibrations && s.smoothing < b.smoothing {
                best = Some(s.clone());
                pick = s.clone();
                pick_is_best = true;
            }
        }
        shapers.push(pick);
        if pick_is_best {
            recommended = Some(shapers.len() - 1);
        }
    }
    if let Some(r) = recommended
        && shapers[r].name == "zv"
        && let Some(k) = shapers
            .iter()
            .position(|s| s.name != "zv" && s.vibrations * 1.1 < shapers[r].vibrations)
    {
        recommended = Some(k);
    }
    (shapers, recommended)
}

/// The mean of several spectra on the first one's bins (each other one
/// interpolated linearly, held at its ends), as v0.13.0 combines records.
fn average(spectra: &[Spectrum]) -> Spectrum {
    let bins = &spectra[0].freq_hz;
    let mut psd = vec![0.0; bins.len()];
    for s in spectra {
        for (p, &f) in psd.iter_mut().zip(bins) {
            *p += interpolate(&s.freq_hz, &s.psd, f);
        }
    }
    let n = spectra.len() as f64;
    Spectrum {
        freq_hz: bins.clone(),
        psd: psd.into_iter().map(|p| p / n).collect(),
    }
}

/// numpy's interp: `ys` at `x` on the rising `xs`, held at the ends.
fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    match xs.iter().position(|&v| v >= x) {
        None => ys.last().copied().unwrap_or(0.0),
        Some(0) => ys[0],
        Some(k) => {
            let t = (x - xs[k - 1]) / (xs[k] - xs[k - 1]);
            ys[k - 1] + t * (ys[k] - ys[k - 1])
        }
    }
}
