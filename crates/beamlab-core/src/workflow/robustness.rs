//! Robustness maps and the recommendation, as callers ask for them: the
//! shapers by name, the axes as `KEY:LO..HI` specs, a grid size or a
//! number of points, each checked here with what is allowed, then handed
//! to `sim::robustness`. `beamlab robustness` and `beamlab recommend`, and
//! the Python package's `robustness` and `recommend`, ask through here.

use super::BadSetting;
use crate::scene::edit::SceneDoc;
use crate::scene::{Scene, ShaperChoice};
use crate::shaping::{ShaperKind, ShaperOptions};
use crate::sim::robustness::{
    MapAxis, Progress, Recommendation, RobustnessMap, nominal_value, recommend as rank,
    robustness_map_with,
};

/// Most grid points a map may have.
pub const MAX_GRID_POINTS: u32 = 1_000_000;

/// Most points a recommendation's uncertainty axis may have.
pub const MAX_AXIS_POINTS: u32 = 1001;

/// The uncertainty box a recommendation weighs without one given: every
/// frequency 10 % off either way.
pub const DEFAULT_UNCERTAINTY: &str = "freq_error:-10%..10%";

/// The shapers a map draws without a list: ZV, ZVD and EI.
pub const DEFAULT_SHAPERS: &str = "zv,zvd,ei";

/// A map's x axis without one given: every frequency ±20 %.
pub const DEFAULT_X: &str = "freq_error:-20%..20%";

/// A map's y axis without one given: the damping ratio from 0.25 % to 2.5 %.
pub const DEFAULT_Y: &str = "beam.damping.ratio:0.0025..0.025";

/// A map's grid without one given (points along x and y).
pub const DEFAULT_GRID: (u32, u32) = (41, 21);

/// A recommendation's points per uncertainty axis without a number given.
pub const DEFAULT_POINTS: u32 = 41;

/// The residual a recommended shaper must stay under without one given
/// (% of the unshaped move's).
pub const DEFAULT_TOLERANCE_PCT: f64 = 5.0;

/// Why a map or a recommendation was not made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MapError {
    /// A setting that is not allowed.
    #[error(transparent)]
    Setting(#[from] BadSetting),
    /// The scene or a true beam of the box cannot be run.
    #[error("{0}")]
    Failed(String),
}

/// The scene's shaper settings under each kind named (`none` for none),
/// in order.
pub fn shaper_choices(scene: &Scene, names: &[String]) -> Result<Vec<ShaperChoice>, BadSetting> {
    let opts = ShaperOptions::default();
    let mut choices = Vec::with_capacity(names.len());
    for n in names {
        let n = n.trim();
        let mut c = scene.shaper.clone();
        c.kind = if n == "none" {
            None
        } else {
            Some(ShaperKind::parse(n, &opts).ok_or_else(|| {
                BadSetting::said(
                    "shapers",
                    format!(
                        ": unknown shaper {n}: expected none or one of {} (custom only in a scene)",
                        ShaperKind::names()
                    ),
                )
            })?)
        };
        choices.push(c);
    }
    if choices.is_empty() {
        return Err(BadSetting::said("shapers", ": give at least one shaper"));
    }
    Ok(choices)
}

/// The axis `spec` (`KEY:LO..HI`) of the setting `setting`, parsed.
fn axis(setting: &'static str, spec: &str) -> Result<MapAxis, BadSetting> {
    MapAxis::parse(spec).map_err(|e| BadSetting::said(setting, e))
}

/// The robustness map of the scene in `doc` (resolved as `scene`): each
/// shaper named, designed for the nominal beam, over the `x` by `y` grid of
/// true beams (`grid` points along each); `progress` is told the points
/// done.
pub fn map(
    doc: &SceneDoc,
    scene: &Scene,
    shapers: &[String],
    [x, y]: [&str; 2],
    (nx, ny): (u32, u32),
    progress: Progress,
) -> Result<RobustnessMap, MapError> {
    let (xa, ya) = (axis("x", x)?, axis("y", y)?);
    if xa.key == ya.key {
        return Err(BadSetting::said(
            "y",
            format!(": the x and y axes are both {}: give two keys", xa.key),
        )
        .into());
    }
    if nx < 2 || ny < 2 || nx.saturating_mul(ny) > MAX_GRID_POINTS {
        return Err(BadSetting::new(
            "grid",
            format!("{nx}x{ny}"),
            &format!("expected at least 2x2 and at most {MAX_GRID_POINTS} points"),
        )
        .into());
    }
    let choices = shaper_choices(scene, shapers)?;
    robustness_map_with(
        doc,
        scene,
        &choices,
        [&xa, &ya],
        (nx as usize, ny as usize),
        progress,
    )
    .map_err(MapError::Failed)
}

/// The recommendation for the scene in `doc`: every kind designed for the
/// nominal beam, ranked by delay among those whose residual stays under
/// `tolerance_pct` % over the uncertainty box (one or two `KEY:LO..HI`
/// axes, `points` along each; none given is `DEFAULT_UNCERTAINTY`), and
/// the map of the box; `progress` is told its points done.
pub fn recommend(
    doc: &SceneDoc,
    scene: &Scene,
    uncertainty: &[String],
    points: u32,
    tolerance_pct: f64,
    max_delay_s: Option<f64>,
    progress: Progress,
) -> Result<(Recommendation, Option<RobustnessMap>), MapError> {
    if !(tolerance_pct.is_finite() && tolerance_pct > 0.0 && tolerance_pct < 100.0) {
        return Err(BadSetting::new(
            "tolerance_pct",
            tolerance_pct,
            "expected a residual in % of unshaped, between 0 and 100",
        )
        .into());
    }
    let specs: Vec<&str> = if uncertainty.is_empty() {
        vec![DEFAULT_UNCERTAINTY]
    } else {
        uncertainty.iter().map(String::as_str).collect()
    };
    if specs.len() > 2 {
        return Err(BadSetting::said("uncertainty", ": at most two axes").into());
    }
    let axes = specs
        .iter()
        .map(|s| axis("uncertainty", s))
        .collect::<Result<Vec<_>, _>>()?;
    if !(2..=MAX_AXIS_POINTS).contains(&points) {
        return Err(BadSetting::new(
            "points",
            points,
            &format!("expected 2 to {MAX_AXIS_POINTS}"),
        )
        .into());
    }
    // one axis: the second is the nominal damping, a single row
    let n = points as usize;
    let (second, grid) = match axes.get(1) {
        Some(y) => (y.clone(), (n, n)),
        None => {
            let key = if axes[0].key == "beam.damping.ratio" {
                "beam.length"
            } else {
                "beam.damping.ratio"
            };
            let v = nominal_value(doc, scene, key).map_err(MapError::Failed)?;
            (
                MapAxis {
                    key: key.into(),
                    lo: v,
                    hi: v,
                    relative: false,
                },
                (n, 1),
            )
        }
    };
    rank(
        doc,
        scene,
        [&axes[0], &second],
        grid,
        tolerance_pct,
        max_delay_s,
        progress,
    )
    .map_err(MapError::Failed)
}
