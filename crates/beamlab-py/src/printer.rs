//! `psd` and `tune`: a printer's resonance test read, its spectra as
//! arrays, and the shaper fit its firmware's script makes, by the core's
//! resonance workflow.

use std::collections::BTreeMap;
use std::path::PathBuf;

use numpy::PyArray1;
use pyo3::prelude::*;

use beamlab_core::shaping::firmware::{self, FitOptions, Tuned as CoreTuned};
use beamlab_core::workflow::resonance::{
    ResonanceTest, axis_name, fit, psd_json, read_resonance_test, tune_json,
};

use beamlab_core::setting::SaidAs;

use crate::convert::{Keywords, bad_setting, err, refused, to_py};
use crate::shaper::Shaper;

/// A resonance test's spectra: every axis's power spectral density.
#[pyclass(frozen, module = "beamlab")]
pub struct Spectra {
    test: ResonanceTest,
}

#[pymethods]
impl Spectra {
    /// The bins (Hz).
    #[getter]
    fn freq_hz<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.test.spectra.freq_hz.clone())
    }

    /// Each axis's density ((mm/s²)²/Hz) over the bins, keyed psd_x,
    /// psd_y, psd_z and psd_xyz (their sum), for the axes the test has.
    #[getter]
    fn psd<'py>(&self, py: Python<'py>) -> BTreeMap<&'static str, Bound<'py, PyArray1<f64>>> {
        ['x', 'y', 'z', 'a']
            .into_iter()
            .filter_map(|c| {
                let s = self.test.spectra.axis(c)?;
                Some((axis_name(c), PyArray1::from_vec(py, s.psd)))
            })
            .collect()
    }

    /// What the file was: a raw accelerometer record, or the firmware's
    /// spectrum CSV.
    #[getter]
    fn source(&self) -> &str {
        self.test.source
    }

    /// What reading the record repaired, in words.
    #[getter]
    fn repairs(&self) -> Vec<String> {
        self.test.spectra.repairs.clone()
    }

    /// The JSON `beamlab psd --axis all --json` prints, as a dict: each
    /// axis's resonances (Hz), bins and density.
    #[getter]
    fn report(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let shown: Vec<_> = ['x', 'y', 'z', 'a']
            .into_iter()
            .filter_map(|c| self.test.spectra.axis(c).map(|s| (c, s)))
            .collect();
        to_py(py, &psd_json(&shown))
    }

    fn __repr__(&self) -> String {
        format!(
            "Spectra({} bins, from {})",
            self.test.spectra.freq_hz.len(),
            self.test.source
        )
    }
}

/// Reads a resonance test: a raw accelerometer record (a printer
/// firmware's dump, or any record `identify_file` reads) or the
/// firmware's spectrum CSV, and returns its spectra as the firmware
/// computes them (Welch, Kaiser β = 6, half-overlapping segments).
#[pyfunction]
fn psd(py: Python<'_>, path: PathBuf) -> PyResult<Spectra> {
    let test = py
        .detach(|| read_resonance_test(&path, None))
        .map_err(|e| refused(&e))?;
    Ok(Spectra { test })
}

/// A resonance test's fit: every shaper family the firmware tries, and
/// the one it recommends.
#[pyclass(frozen, module = "beamlab")]
pub struct Tuned {
    tuned: CoreTuned,
    damping_ratio: f64,
}

#[pymethods]
impl Tuned {
    /// The recommended family, by the firmware's name.
    #[getter]
    fn recommended(&self) -> &str {
        &self.tuned.shapers[self.tuned.recommended].name
    }

    /// The recommended family's frequency (Hz).
    #[getter]
    fn freq_hz(&self) -> f64 {
        self.tuned.shapers[self.tuned.recommended].freq_hz
    }

    /// Each family's fit: a dict of its `name`, `freq_hz`, remaining
    /// `vibrations` (a fraction), `smoothing`, `max_accel` (mm/s²) and
    /// `score`, as `beamlab tune --json` lists them.
    #[getter]
    fn shapers(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        to_py(py, &serde_json::to_value(&self.tuned.shapers).map_err(err)?)
    }

    /// The firmware version whose rules the fit follows (Klipper's
    /// master at a named commit, or v0.13.0).
    #[getter]
    fn follows(&self) -> String {
        self.tuned.firmware.follows()
    }

    /// The JSON `beamlab tune --json` prints, as a dict.
    #[getter]
    fn report(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        to_py(py, &tune_json(&self.tuned))
    }

    /// The recommended shaper (or the family `name`), as designed by the
    /// firmware at the fit's damping ratio: for `export`, or to look at.
    #[pyo3(signature = (name=None))]
    fn shaper(&self, name: Option<&str>) -> PyResult<Shaper> {
        let f = match name {
            None => &self.tuned.shapers[self.tuned.recommended],
            Some(n) => self
                .tuned
                .shapers
                .iter()
                .find(|s| s.name == n)
                .ok_or_else(|| {
                    let fitted: Vec<&str> =
                        self.tuned.shapers.iter().map(|s| s.name.as_str()).collect();
                    err(format!(
                        "name {n}: expected one of the families fitted ({})",
                        fitted.join(", ")
                    ))
                })?,
        };
        let (kind, imp) =
            firmware::design(self.tuned.firmware, &f.name, f.freq_hz, self.damping_ratio)
                .ok_or_else(|| err(format!("no firmware family {}", f.name)))?;
        let report = beamlab_core::shaping::report::shaper_json(
            kind,
            &imp,
            f.freq_hz,
            self.damping_ratio,
            beamlab_core::shaping::EI_VTOL,
        );
        Ok(Shaper::new(
            kind.to_string(),
            f.freq_hz,
            self.damping_ratio,
            imp,
            report,
        ))
    }

    fn __repr__(&self) -> String {
        format!(
            "Tuned(recommended {} at {:.1} Hz, {} families, {})",
            self.recommended(),
            self.freq_hz(),
            self.tuned.shapers.len(),
            self.follows()
        )
    }
}

/// Fits shapers to a resonance test as the printer firmware's own script
/// does, and recommends one.
///
/// `firmware` is klipper (its git master, as a printer installed from git
/// runs it), klipper@master or klipper@0.13 (the v0.13.0 release);
/// `max_vibrations` the most remaining vibration a pick may leave (%,
/// master only); `shapers` the families to
/// try (the firmware's names; all it tries by default without them);
/// `max_smoothing` the smoothing to stop at; `scv_mm_s` the
/// square-corner velocity (mm/s, default 5); `damping_ratio` what the
/// candidates are designed at (default 0.1).
#[pyfunction]
#[pyo3(signature = (path, firmware="klipper", *, shapers=None, max_smoothing=None, scv_mm_s=firmware::SCV_MM_S, damping_ratio=None, max_vibrations=None))]
#[allow(clippy::too_many_arguments)] // the firmware script's options, each a keyword
fn tune(
    py: Python<'_>,
    path: PathBuf,
    firmware: &str,
    shapers: Option<Vec<String>>,
    max_smoothing: Option<f64>,
    scv_mm_s: f64,
    damping_ratio: Option<f64>,
    max_vibrations: Option<f64>,
) -> PyResult<Tuned> {
    let o = FitOptions::checked(shapers.as_deref(), max_smoothing, scv_mm_s, damping_ratio)
        .and_then(|o| o.following(Some(firmware), max_vibrations))
        .map_err(|e| bad_setting(&e))?;
    let shown = path.display().to_string();
    let tuned = py
        .detach(|| {
            let test = read_resonance_test(&path, None).map_err(|e| e.said_as(&Keywords))?;
            fit(&test.fitted, &o, &shown).map_err(|e| e.to_string())
        })
        .map_err(err)?;
    Ok(Tuned {
        tuned,
        damping_ratio: o.damping_ratio,
    })
}

/// Adds this file's functions and classes to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Spectra>()?;
    m.add_class::<Tuned>()?;
    m.add_function(wrap_pyfunction!(psd, m)?)?;
    m.add_function(wrap_pyfunction!(tune, m)?)?;
    Ok(())
}
