//! The grid of a map and the true beams on it: an axis `KEY:LO..HI`
//! (a scene key, or every frequency off by a fraction), the nominal value
//! of a key, the scene of a grid point, and a point's residual by
//! simulation where the model is not linear and position-driven.

use super::super::RunError;
use super::super::command::unit_impulse;
use super::super::metrics::residual_window_s;
use crate::model::params::Drive;
use crate::scene::Scene;
use crate::scene::edit::{Edit, SceneDoc};
use crate::shaping::Impulse;

/// The pseudo-key that scales every frequency of the true beam by 1 + e
/// (EI by (1 + e)²).
pub const FREQ_ERROR: &str = "freq_error";

/// One axis of a map: a scene key (or `freq_error`) from `lo` to `hi`.
#[derive(Debug, Clone, PartialEq)]
pub struct MapAxis {
    /// The scene key, e.g. "beam.tip_mass", or `FREQ_ERROR`.
    pub key: String,
    /// First value.
    pub lo: f64,
    /// Last value.
    pub hi: f64,
    /// `lo` and `hi` are fractions of the nominal value (written with %).
    pub relative: bool,
}

impl MapAxis {
    /// Parses `KEY:LO..HI`; a `%` on the bounds makes them relative to the
    /// nominal value (for `freq_error`, the error itself in %).
    pub fn parse(s: &str) -> Result<Self, String> {
        let (key, range) = s
            .split_once(':')
            .ok_or_else(|| format!("{s}: expected KEY:LO..HI, e.g. beam.tip_mass:0..0.02"))?;
        let (lo, hi) = range
            .split_once("..")
            .ok_or_else(|| format!("{s}: expected a range LO..HI after the key"))?;
        let pct = lo.trim().ends_with('%') || hi.trim().ends_with('%');
        let num = |t: &str| -> Result<f64, String> {
            let t = t.trim().trim_end_matches('%');
            let v: f64 = t
                .trim_start_matches('+')
                .parse()
                .map_err(|_| format!("{s}: {t:?} is not a number"))?;
            Ok(if pct { v / 100.0 } else { v })
        };
        let (lo, hi) = (num(lo)?, num(hi)?);
        if !(lo.is_finite() && hi.is_finite()) || lo >= hi {
            return Err(format!("{s}: expected LO < HI"));
        }
        let key = key.trim().to_string();
        if key.is_empty() {
            return Err(format!("{s}: the key is empty"));
        }
        // freq_error is itself a fraction: "%" only says how it is written
        let relative = pct && key != FREQ_ERROR;
        Ok(Self {
            key,
            lo,
            hi,
            relative,
        })
    }

    /// `n` values from `lo` to `hi` in the key's own unit (relative bounds
    /// scaled by `nominal`).
    pub fn values(&self, n: usize, nominal: f64) -> Vec<f64> {
        let scale = |v: f64| {
            if self.relative {
                nominal * (1.0 + v)
            } else {
                v
            }
        };
        (0..n)
            .map(|k| {
                let u = if n > 1 {
                    k as f64 / (n - 1) as f64
                } else {
                    0.5
                };
                scale(self.lo + (self.hi - self.lo) * u)
            })
            .collect()
    }
}

/// One shaper's map.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ShaperMap {
    /// The shaper's name.
    pub shaper: String,
    /// Residual (% of the unshaped move's on the same true beam), one row per y value.
    pub residual_pct: Vec<Vec<f64>>,
}

/// The maps of several shapers over one grid.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct RobustnessMap {
    /// The x axis's key.
    pub x_key: String,
    /// The y axis's key.
    pub y_key: String,
    /// The x values (the key's unit; freq_error as a fraction).
    pub x: Vec<f64>,
    /// The y values.
    pub y: Vec<f64>,
    /// The nominal beam's point (x, y): where the shapers are designed.
    pub design: [f64; 2],
    /// "modal" (per mode, exact) or "simulated".
    pub method: String,
    /// One map per shaper, in the order asked.
    pub maps: Vec<ShaperMap>,
}

/// The nominal value of `key`: as written in the scene, or, for a key the
/// scene leaves to its default, the value the resolved scene uses (0 for
/// `freq_error`).
pub fn nominal_value(doc: &SceneDoc, scene: &Scene, key: &str) -> Result<f64, String> {
    if key == FREQ_ERROR {
        return Ok(0.0);
    }
    if let Some(text) = doc.get(key) {
        return text
            .trim()
            .parse::<f64>()
            .map_err(|_| format!("{key} = {text}: not a number, so it cannot be an axis"));
    }
    crate::scene::param_keys::param_of_key(key)
        .and_then(|p| scene.params.value(p))
        .ok_or_else(|| {
            format!(
                "{key}: not written in the scene, so its nominal value is unknown here; \
                 write it in the scene or use another key"
            )
        })
}

/// The true beam at one grid point: the scene with `key = value` for each
/// axis (`freq_error` scales EI by (1 + e)²).
pub fn true_scene(doc: &SceneDoc, point: &[(&str, f64)]) -> Result<Scene, String> {
    let edits: Vec<Edit> = point
        .iter()
        .filter(|(k, _)| *k != FREQ_ERROR)
        .map(|(k, v)| Edit::set(k, format!("{v}")))
        .collect();
    let mut d = doc.clone();
    let mut scene = if edits.is_empty() {
        d.scene().map_err(|e| e.to_string())?
    } else {
        d.apply(&edits).map_err(|e| e.to_string())?
    };
    if let Some((_, e)) = point.iter().find(|(k, _)| *k == FREQ_ERROR) {
        if *e <= -1.0 {
            return Err(format!(
                "{FREQ_ERROR} = {e}: the frequencies must stay positive"
            ));
        }
        let s = (1.0 + e) * (1.0 + e);
        scene.params.beam.ei_x_n_m2 *= s;
        scene.params.beam.ei_y_n_m2 *= s;
    }
    Ok(scene)
}

/// Whether a scene's residual can be computed per mode (linear, position
/// drive, starting at rest).
pub fn is_modal(scene: &Scene) -> bool {
    !scene.params.nonlinear
        && scene.params.hub.drive == Drive::Position
        && scene.initial_tip_deflection_m == [0.0; 2]
}

/// Each shaper's residual on `scene` (% of unshaped), by full simulation.
pub fn simulated_residuals_pct(
    scene: &Scene,
    impulses: &[[Vec<Impulse>; 2]],
) -> Result<Vec<f64>, RunError> {
    let window = residual_window_s(scene)?;
    let unshaped = crate::sim::run::run_with(scene, &[unit_impulse(), unit_impulse()])?;
    let reference = crate::sim::metrics::residual_m(&unshaped, window);
    impulses
        .iter()
        .map(|imp| {
            let run = crate::sim::run::run_with(scene, imp)?;
            Ok(pct(
                crate::sim::metrics::residual_m(&run, window),
                reference,
            ))
        })
        .collect()
}

/// `residual_m` as % of `reference_m` (0 when there is no reference).
pub(super) fn pct(residual_m: f64, reference_m: f64) -> f64 {
    if reference_m > 0.0 {
        100.0 * residual_m / reference_m
    } else {
        0.0
    }
}
