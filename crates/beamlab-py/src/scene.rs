//! Scenes from Python (a path, TOML text or a dict), and what is done
//! with them: `simulate`'s time series, `robustness`'s maps and
//! `recommend`'s ranking, by the core's workflows.

use std::collections::BTreeMap;
use std::path::PathBuf;

use numpy::{PyArray1, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};

use beamlab_core::scene::Scene;
use beamlab_core::scene::edit::{Edit, SceneDoc};
use beamlab_core::sim::robustness::RobustnessMap as CoreMap;
use beamlab_core::workflow::robustness::{
    self as workflow, DEFAULT_GRID, DEFAULT_POINTS, DEFAULT_SHAPERS, DEFAULT_TOLERANCE_PCT,
    DEFAULT_X, DEFAULT_Y, MapError,
};

use crate::convert::{bad_setting, err, from_py, to_py};
use crate::track::Progress;

/// The scene `scene` names: a path to a scene file (a `str` without a
/// newline or `=`, or any `os.PathLike`), a scene's TOML text, or a dict
/// of its tables; with the `set` edits ("key=value") made.
fn scene_of(scene: &Bound<'_, PyAny>, set: &[String]) -> PyResult<(SceneDoc, Scene)> {
    let mut doc = if let Ok(d) = scene.cast::<PyDict>() {
        let v = from_py(d.as_any(), "")?;
        let text = toml::to_string(&v).map_err(|e| err(format!("the scene dict: {e}")))?;
        SceneDoc::new(text, None)
    } else if let Ok(text) = scene.cast::<PyString>().map(|s| s.extract::<String>())
        && let Ok(text) = text
        && (text.contains('\n') || text.contains('='))
    {
        SceneDoc::new(text, None)
    } else {
        let path: PathBuf = scene.extract().map_err(|_| {
            err("scene: expected a path to a scene file, a scene's TOML text or a dict of its tables")
        })?;
        SceneDoc::open(&path).map_err(err)?.0
    };
    let edits = Edit::from_set_pairs(set);
    let resolved = if edits.is_empty() {
        doc.scene().map_err(err)?
    } else {
        doc.apply(&edits).map_err(|e| err(format!("set: {e}")))?
    };
    Ok((doc, resolved))
}

/// Runs a scene headless and returns its time series: a dict of arrays
/// keyed by the columns of `beamlab simulate --csv` (t in s; cmd_x, ref_x,
/// hub_x, defl_x, … in m; the energies in J; the hub's force in N).
///
/// `scene` is a path, the scene's TOML text or a dict of its tables;
/// `set` a list of "key=value" edits, as the command line's `--set`.
#[pyfunction]
#[pyo3(signature = (scene, *, set=None))]
fn simulate<'py>(
    py: Python<'py>,
    scene: &Bound<'py, PyAny>,
    set: Option<Vec<String>>,
) -> PyResult<Bound<'py, PyDict>> {
    let (_, scene) = scene_of(scene, &set.unwrap_or_default())?;
    let columns = py
        .detach(|| {
            beamlab_core::sim::evaluate(&scene)
                .map(|(run, _)| beamlab_core::sim::series::columns(&run.samples))
        })
        .map_err(err)?;
    let out = PyDict::new(py);
    for (name, v) in columns {
        out.set_item(name, PyArray1::from_vec(py, v))?;
    }
    Ok(out)
}

/// A robustness map: each shaper's residual vibration (% of the unshaped
/// move's) over a grid of true beams.
#[pyclass(frozen, module = "beamlab")]
pub struct RobustnessMap {
    map: CoreMap,
}

#[pymethods]
impl RobustnessMap {
    /// The x axis's scene key (or freq_error).
    #[getter]
    fn x_key(&self) -> &str {
        &self.map.x_key
    }

    /// The y axis's scene key.
    #[getter]
    fn y_key(&self) -> &str {
        &self.map.y_key
    }

    /// The x axis's values, in the key's own unit.
    #[getter]
    fn x<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.map.x.clone())
    }

    /// The y axis's values, in the key's own unit.
    #[getter]
    fn y<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.map.y.clone())
    }

    /// The nominal beam's point (x, y): what the shapers are designed for.
    #[getter]
    fn design(&self) -> (f64, f64) {
        (self.map.design[0], self.map.design[1])
    }

    /// How the residuals were computed (per mode, or simulated).
    #[getter]
    fn method(&self) -> &str {
        &self.map.method
    }

    /// Each shaper's map: a 2-D array (len(y), len(x)) of the residual
    /// (% of the unshaped move's), row j at y[j], column i at x[i].
    #[getter]
    fn maps<'py>(&self, py: Python<'py>) -> PyResult<BTreeMap<String, Bound<'py, PyArray2<f64>>>> {
        self.map
            .maps
            .iter()
            .map(|m| {
                let a = PyArray2::from_vec2(py, &m.residual_pct).map_err(err)?;
                Ok((m.shaper.clone(), a))
            })
            .collect()
    }

    /// The map as `beamlab robustness --json` prints it, as a dict.
    #[getter]
    fn report(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        to_py(py, &serde_json::to_value(&self.map).map_err(err)?)
    }

    fn __repr__(&self) -> String {
        format!(
            "RobustnessMap({} by {} over {} x {}: {})",
            self.map.x_key,
            self.map.y_key,
            self.map.x.len(),
            self.map.y.len(),
            self.map
                .maps
                .iter()
                .map(|m| m.shaper.as_str())
                .collect::<Vec<_>>()
                .join(", ")
        )
    }
}

/// A map's or a recommendation's refusal as a Python exception.
fn map_err(e: MapError) -> PyErr {
    match e {
        MapError::Setting(s) => bad_setting(&s),
        MapError::Failed(m) => err(m),
    }
}

/// Robustness maps: each shaper in `shapers`, designed for the scene's
/// nominal beam, and its residual vibration (% of the unshaped move's) on
/// every true beam of a grid.
///
/// `x` and `y` are the axes, "KEY:LO..HI" (any numeric scene key, or
/// freq_error: every frequency × (1 + e); a % makes the bounds relative);
/// `grid` the points along each (nx, ny). Without them: zv, zvd and ei,
/// freq_error ±20 % by the damping ratio 0.0025 to 0.025, 41 × 21, as the
/// command line. `progress(done, total)` is told the grid points done.
#[pyfunction]
#[pyo3(signature = (scene, shapers=None, *, x=None, y=None, grid=None, set=None, progress=None))]
#[allow(clippy::too_many_arguments)]
fn robustness(
    py: Python<'_>,
    scene: &Bound<'_, PyAny>,
    shapers: Option<Vec<String>>,
    x: Option<String>,
    y: Option<String>,
    grid: Option<(u32, u32)>,
    set: Option<Vec<String>>,
    progress: Option<Py<PyAny>>,
) -> PyResult<RobustnessMap> {
    let (doc, scene) = scene_of(scene, &set.unwrap_or_default())?;
    let shapers =
        shapers.unwrap_or_else(|| DEFAULT_SHAPERS.split(',').map(str::to_string).collect());
    let (x, y) = (
        x.unwrap_or_else(|| DEFAULT_X.into()),
        y.unwrap_or_else(|| DEFAULT_Y.into()),
    );
    let progress = Progress::new(progress);
    let tell = |d: usize, t: usize| progress.tell(d, Some(t));
    let grid = grid.unwrap_or(DEFAULT_GRID);
    let map = py
        .detach(|| workflow::map(&doc, &scene, &shapers, [&x, &y], grid, &tell))
        .map_err(map_err)?;
    progress.raised()?;
    Ok(RobustnessMap { map })
}

/// A recommendation: every shaper kind ranked by the delay it adds among
/// those that keep the residual under the tolerance over the whole
/// uncertainty box, then the rest by their worst case.
#[pyclass(frozen, module = "beamlab")]
pub struct Recommendation {
    /// The tolerance (% of the unshaped move's residual).
    #[pyo3(get)]
    tolerance_pct: f64,
    /// The shortest shaper within the tolerance, if any is.
    #[pyo3(get)]
    fastest: Option<String>,
    /// The shaper with the smallest worst case.
    #[pyo3(get)]
    most_robust: Option<String>,
    ranking: serde_json::Value,
    map: Option<Py<RobustnessMap>>,
}

#[pymethods]
impl Recommendation {
    /// Every candidate, best first: a dict of its `shaper`, `delay_s`,
    /// `worst_pct` and whether it `passes`.
    #[getter]
    fn ranking(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        to_py(py, &self.ranking)
    }

    /// The map over the box: each candidate's residual at every point
    /// (one row for a box of one axis).
    #[getter]
    fn map(&self, py: Python<'_>) -> Option<Py<RobustnessMap>> {
        self.map.as_ref().map(|m| m.clone_ref(py))
    }

    fn __repr__(&self) -> String {
        format!(
            "Recommendation(fastest {}, most robust {}, within {} %)",
            self.fastest.as_deref().unwrap_or("none"),
            self.most_robust.as_deref().unwrap_or("none"),
            self.tolerance_pct
        )
    }
}

/// Recommends a shaper for the scene's beam: every kind, designed for the
/// nominal beam, evaluated over an uncertainty box.
///
/// `uncertainty` holds one or two axes "KEY:LO..HI" (default every
/// frequency ±10 %), `points` the points along each (default 41),
/// `tolerance_pct` the residual a shaper must stay under everywhere (% of
/// the unshaped move's, default 5), `max_delay_s` leaves out longer
/// shapers; `progress(done, total)` is told the box's points done.
#[pyfunction]
#[pyo3(signature = (scene, *, uncertainty=None, tolerance_pct=DEFAULT_TOLERANCE_PCT, points=DEFAULT_POINTS, max_delay_s=None, set=None, progress=None))]
#[allow(clippy::too_many_arguments)]
fn recommend(
    py: Python<'_>,
    scene: &Bound<'_, PyAny>,
    uncertainty: Option<Vec<String>>,
    tolerance_pct: f64,
    points: u32,
    max_delay_s: Option<f64>,
    set: Option<Vec<String>>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Recommendation> {
    let (doc, scene) = scene_of(scene, &set.unwrap_or_default())?;
    let specs = uncertainty.unwrap_or_default();
    let progress = Progress::new(progress);
    let tell = |d: usize, t: usize| progress.tell(d, Some(t));
    let (r, map) = py
        .detach(|| {
            workflow::recommend(
                &doc,
                &scene,
                &specs,
                points,
                tolerance_pct,
                max_delay_s,
                &tell,
            )
        })
        .map_err(map_err)?;
    progress.raised()?;
    Ok(Recommendation {
        tolerance_pct: r.tolerance_pct,
        fastest: r.fastest,
        most_robust: r.most_robust,
        ranking: serde_json::to_value(&r.ranking).map_err(err)?,
        map: map
            .map(|map| Py::new(py, RobustnessMap { map }))
            .transpose()?,
    })
}

/// Adds this file's functions and classes to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<RobustnessMap>()?;
    m.add_class::<Recommendation>()?;
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_function(wrap_pyfunction!(robustness, m)?)?;
    m.add_function(wrap_pyfunction!(recommend, m)?)?;
    Ok(())
}
