//! A robustness map: each shaper, designed for the nominal beam, over the
//! grid of true beams, per mode where the model allows it (`modal`), else
//! simulated point by point (`grid`).

use rayon::prelude::*;

use super::super::command::impulses_for;
use super::grid::{
    MapAxis, RobustnessMap, ShaperMap, is_modal, nominal_value, simulated_residuals_pct, true_scene,
};
use super::modal::{modal_residuals_pct, scaled_map};
use crate::scene::edit::SceneDoc;
use crate::scene::{Scene, ShaperChoice};
use crate::shaping::Impulse;

/// Told the grid points done and their number as a map is computed, from
/// whichever thread computed the last one.
pub type Progress<'a> = &'a (dyn Fn(usize, usize) + Sync);

/// The map of `shapers` (each designed on `nominal`) over `nx` × `ny`
/// points of `x` and `y`.
pub fn robustness_map(
    doc: &SceneDoc,
    nominal: &Scene,
    shapers: &[ShaperChoice],
    axes: [&MapAxis; 2],
    grid: (usize, usize),
) -> Result<RobustnessMap, String> {
    robustness_map_with(doc, nominal, shapers, axes, grid, &|_, _| {})
}

/// `robustness_map`, telling `progress` the points done as they are (a
/// map computed per mode at once is told done when it is).
pub fn robustness_map_with(
    doc: &SceneDoc,
    nominal: &Scene,
    shapers: &[ShaperChoice],
    axes: [&MapAxis; 2],
    grid: (usize, usize),
    progress: Progress,
) -> Result<RobustnessMap, String> {
    let [xa, ya] = axes;
    let (nx, ny) = grid;
    let design = [
        nominal_value(doc, nominal, &xa.key)?,
        nominal_value(doc, nominal, &ya.key)?,
    ];
    for (a, d) in [(xa, design[0]), (ya, design[1])] {
        if a.relative && d == 0.0 {
            return Err(format!(
                "{}: its nominal value is 0, so a range in % of it is empty; give absolute bounds",
                a.key
            ));
        }
    }
    let x = xa.values(nx, design[0]);
    let y = ya.values(ny, design[1]);
    // the impulses stay those designed for the nominal beam
    let impulses: Vec<[Vec<Impulse>; 2]> = shapers
        .iter()
        .map(|c| impulses_for(nominal, c).map_err(|e| e.to_string()))
        .collect::<Result<_, _>>()?;
    let modal = is_modal(nominal);
    let cells = match scaled_map(nominal, [&xa.key, &ya.key], &x, &y, &impulses)? {
        Some(cells) => {
            progress(nx * ny, nx * ny);
            cells
        }
        None => general_map(doc, nominal, [xa, ya], [&x, &y], &impulses, progress)?,
    };
    let maps = shapers
        .iter()
        .enumerate()
        .map(|(k, c)| ShaperMap {
            shaper: c.name(),
            residual_pct: (0..ny)
                .map(|j| (0..nx).map(|i| cells[j * nx + i][k]).collect())
                .collect(),
        })
        .collect();
    Ok(RobustnessMap {
        x_key: xa.key.clone(),
        y_key: ya.key.clone(),
        x,
        y,
        design,
        method: if modal { "modal" } else { "simulated" }.into(),
        maps,
    })
}

/// Each grid point's true scene resolved from the text and computed (per
/// mode where it is linear, else simulated), points in parallel.
fn general_map(
    doc: &SceneDoc,
    nominal: &Scene,
    axes: [&MapAxis; 2],
    values: [&[f64]; 2],
    impulses: &[[Vec<Impulse>; 2]],
    progress: Progress,
) -> Result<Vec<Vec<f64>>, String> {
    let [xa, ya] = axes;
    let [x, y] = values;
    let modal = is_modal(nominal);
    let points: Vec<(usize, usize)> = (0..y.len())
        .flat_map(|j| (0..x.len()).map(move |i| (i, j)))
        .collect();
    let total = points.len();
    // told about two hundred times over the map, and at its end
    let stride = (total / 200).max(1);
    let done = std::sync::atomic::AtomicUsize::new(0);
    let tell = || {
        let d = done.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
        if d.is_multiple_of(stride) || d == total {
            progress(d, total);
        }
    };
    points
        .par_iter()
        .map(|&(i, j)| {
            let _told = Told(&tell);
            let at = |e: &dyn std::fmt::Display| {
                format!("at {} = {}, {} = {}: {e}", xa.key, x[i], ya.key, y[j])
            };
            let scene = true_scene(doc, &[(&xa.key, x[i]), (&ya.key, y[j])]).map_err(|e| at(&e))?;
            if modal && is_modal(&scene) {
                modal_residuals_pct(&scene, impulses).map_err(|e| at(&e))
            } else {
                simulated_residuals_pct(&scene, impulses).map_err(|e| at(&e))
            }
        })
        .collect()
}

/// Tells its closure when dropped: a point is done whether it succeeded
/// or not.
struct Told<'a>(&'a (dyn Fn() + Sync));

impl Drop for Told<'_> {
    fn drop(&mut self) {
        (self.0)();
    }
}
