//! `shaper` and `export`: a shaper designed by the core's one design
//! workflow, its impulses as arrays and its residual vibration at any
//! frequency; its settings in a printer firmware's words.

use numpy::PyArray1;
use pyo3::prelude::*;

use beamlab_core::shaping::{Impulse, duration_s, residual_vibration};
use beamlab_core::workflow::shaper::{
    DEFAULT_EXPORT_AXIS, DesignError, Request, design, export_text,
};

use crate::convert::{bad_setting, err, to_py};

/// An input shaper: impulses at `times` (s) with `amplitudes` (summing to
/// 1), designed for a mode at `freq_hz` with damping ratio `zeta`.
#[pyclass(frozen, module = "beamlab")]
#[derive(Clone)]
pub struct Shaper {
    /// The kind's name (zv, zvd, ei, …).
    #[pyo3(get)]
    kind: String,
    /// The design frequency (Hz).
    #[pyo3(get)]
    freq_hz: f64,
    /// The design damping ratio.
    #[pyo3(get)]
    zeta: f64,
    pub(crate) impulses: Vec<Impulse>,
    report: serde_json::Value,
}

impl Shaper {
    /// A shaper of these impulses, with its report.
    pub fn new(
        kind: String,
        freq_hz: f64,
        zeta: f64,
        impulses: Vec<Impulse>,
        report: serde_json::Value,
    ) -> Self {
        Self {
            kind,
            freq_hz,
            zeta,
            impulses,
            report,
        }
    }
}

#[pymethods]
impl Shaper {
    /// The impulses' times (s), from 0.
    #[getter]
    fn times<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.impulses.iter().map(|i| i.t_s).collect())
    }

    /// The impulses' amplitudes (summing to 1).
    #[getter]
    fn amplitudes<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.impulses.iter().map(|i| i.amplitude).collect())
    }

    /// The delay it adds: its last impulse's time (s).
    #[getter]
    fn duration_s(&self) -> f64 {
        duration_s(&self.impulses)
    }

    /// The report `beamlab shaper --json` prints, as a dict: impulses,
    /// duration, insensitivity, V at 0.9, 1.0 and 1.1 × the frequency.
    #[getter]
    fn report(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        to_py(py, &self.report)
    }

    /// The residual vibration V (a fraction of the unshaped move's) the
    /// shaper leaves on a mode at `f_ratio` times its design frequency
    /// and its design damping: a number for a number, an array for an
    /// array.
    fn sensitivity<'py>(
        &self,
        py: Python<'py>,
        f_ratio: &Bound<'py, PyAny>,
    ) -> PyResult<Py<PyAny>> {
        let v = |r: f64| residual_vibration(&self.impulses, r * self.freq_hz, self.zeta);
        if let Ok(r) = f_ratio.extract::<f64>() {
            return Ok(v(r).into_pyobject(py)?.into_any().unbind());
        }
        let ratios: crate::convert::ArrayIn<'py> = f_ratio.extract()?;
        let out: Vec<f64> = ratios.as_array().iter().map(|r| v(*r)).collect();
        Ok(PyArray1::from_vec(py, out).into_any().unbind())
    }

    fn __repr__(&self) -> String {
        format!(
            "Shaper({} at {} Hz, ζ = {}: {} impulses over {:.6} s)",
            self.kind,
            self.freq_hz,
            self.zeta,
            self.impulses.len(),
            duration_s(&self.impulses)
        )
    }
}

/// Designs an input shaper of `kind` (zv, zvd, zvdd, zvdn, mzv, ei, ei2,
/// ei3, ei-fit, ei2-fit, ei3-fit, si, umzv, sna, custom) for a mode at
/// `freq_hz` (Hz) with damping ratio `zeta`.
///
/// `tolerance` is the tolerable vibration of the EI family and of the
/// insensitivity band (a fraction, default 0.05); `order` ZVDⁿ's n;
/// `negative` SNA's negative impulse; `si_range` SI's band as multiples
/// of `freq_hz` (default 0.8 to 1.2); `freq2_hz` a second mode the same
/// SI covers; `times` (s) and `amplitudes` a custom shaper's impulses;
/// `rounding_s` a controller period the times are rounded to.
#[pyfunction]
#[pyo3(signature = (kind, freq_hz, zeta=0.0, *, tolerance=None, order=None, negative=None, si_range=None, freq2_hz=None, times=None, amplitudes=None, rounding_s=None))]
#[allow(clippy::too_many_arguments)]
fn shaper(
    kind: &str,
    freq_hz: f64,
    zeta: f64,
    tolerance: Option<f64>,
    order: Option<u32>,
    negative: Option<f64>,
    si_range: Option<(f64, f64)>,
    freq2_hz: Option<f64>,
    times: Option<Vec<f64>>,
    amplitudes: Option<Vec<f64>>,
    rounding_s: Option<f64>,
) -> PyResult<Shaper> {
    let mut r = Request::new(kind, freq_hz, zeta);
    r.tolerance = tolerance.unwrap_or(r.tolerance);
    r.order = order.unwrap_or(r.order);
    r.negative = negative.unwrap_or(r.negative);
    if let Some((lo, hi)) = si_range {
        r.si_range = vec![lo, hi];
    }
    r.freq2_hz = freq2_hz;
    r.times_s = times.unwrap_or_default();
    r.amplitudes = amplitudes.unwrap_or_default();
    r.rounding_s = rounding_s;
    let d = design(&r).map_err(|e| match e {
        DesignError::Setting(s) => bad_setting(&s),
        DesignError::Design(e) => err(e),
    })?;
    let report = d.json();
    Ok(Shaper::new(
        d.name, d.freq_hz, d.damping, d.impulses, report,
    ))
}

/// The shaper's settings in a printer firmware's words: `firmware` is
/// klipper, rrf, marlin or json; `for_axis` the printer's axes, x, y or
/// xy (default x). A shaper the firmware has no family for is refused
/// with the nearest one it has.
#[pyfunction]
#[pyo3(signature = (shaper, firmware="klipper", for_axis=DEFAULT_EXPORT_AXIS))]
fn export(shaper: &Shaper, firmware: &str, for_axis: &str) -> PyResult<String> {
    export_text(
        firmware,
        &shaper.kind,
        shaper.freq_hz,
        shaper.zeta,
        &shaper.impulses,
        for_axis,
    )
    .map_err(|e| bad_setting(&e))
}

/// Adds this file's functions and class to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Shaper>()?;
    m.add_function(wrap_pyfunction!(shaper, m)?)?;
    m.add_function(wrap_pyfunction!(export, m)?)?;
    Ok(())
}
