//! `identify` (arrays) and `identify_file` (any record beamlab reads, a
//! video or a folder of frames): a beam's modes, by the core's one
//! identify workflow, with the report `beamlab identify --json` prints.

use std::path::PathBuf;

use pyo3::prelude::*;

use beamlab_core::ident::analysis::Identification as CoreIdentification;
use beamlab_core::ident::axis::AxisChoice;
use beamlab_core::ident::recognise::Choices;
use beamlab_core::workflow::BadSetting;
use beamlab_core::workflow::identify::{
    LENGTH_UNITS, Measured, Settings, Words, from_arrays, identify_measured, open_file,
    output_kind_of, report_json, scale_of_unit,
};

use beamlab_core::setting::SaidAs;
use beamlab_core::workflow::input::{InputKind, kind_of};
use beamlab_core::workflow::resonance::{read_resonance_test, swept_band, test_modes, what_test};

use crate::convert::{ArrayIn, Keywords, bad_setting, err, refused, to_py, values};
use crate::track::{Progress, track_options};

/// One identified mode.
#[pyclass(frozen, module = "beamlab")]
#[derive(Clone)]
pub struct Mode {
    /// The mode's number (1-based, in frequency order).
    #[pyo3(get)]
    mode: usize,
    /// Its undamped natural frequency (Hz).
    #[pyo3(get)]
    f_hz: f64,
    /// Its damping ratio (a fraction of critical).
    #[pyo3(get)]
    zeta: f64,
    /// How far it stands above the noise floor (dB).
    #[pyo3(get)]
    snr_db: f64,
    /// Every method that found it, the one its values come from first.
    #[pyo3(get)]
    found_by: Vec<String>,
    /// R² of the fit it comes from, where there is one.
    #[pyo3(get)]
    r2: Option<f64>,
    /// The coherence at its peak, where the response was averaged.
    #[pyo3(get)]
    coherence: Option<f64>,
}

#[pymethods]
impl Mode {
    fn __repr__(&self) -> String {
        format!(
            "Mode({}: f_hz={:.6}, zeta={:.6}, snr_db={:.1}, found_by={:?})",
            self.mode, self.f_hz, self.zeta, self.snr_db, self.found_by
        )
    }
}

/// A record's identification: its modes, and its report.
#[pyclass(frozen, module = "beamlab")]
pub struct Identification {
    modes: Vec<Mode>,
    more_modes: Vec<Mode>,
    report: serde_json::Value,
    /// The NRMSE of the fit the modes come from.
    #[pyo3(get)]
    nrmse: f64,
    /// The band searched (Hz).
    #[pyo3(get)]
    band_hz: (f64, f64),
    /// The record's sample rate (Hz).
    #[pyo3(get)]
    rate_hz: f64,
    /// Why the result should not be trusted without a look, if it should not.
    #[pyo3(get)]
    poor: Option<String>,
}

#[pymethods]
impl Identification {
    /// The modes asked for, lowest first.
    #[getter]
    fn modes(&self) -> Vec<Mode> {
        self.modes.clone()
    }

    /// Modes found above those asked for.
    #[getter]
    fn more_modes(&self) -> Vec<Mode> {
        self.more_modes.clone()
    }

    /// The report `beamlab identify --json` prints for this record, as a
    /// dict: what was read (`read`), the modes, lines, notes and fit.
    #[getter]
    fn report(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        to_py(py, &self.report)
    }

    fn __repr__(&self) -> String {
        let modes: Vec<String> = self
            .modes
            .iter()
            .map(|m| format!("{:.4} Hz (ζ {:.4})", m.f_hz, m.zeta))
            .collect();
        format!(
            "Identification({} samples at {} Hz: {})",
            self.report["samples"],
            self.rate_hz,
            modes.join(", ")
        )
    }
}

/// A core mode as the Python class.
fn mode_of(m: &beamlab_core::ident::IdentifiedMode) -> Mode {
    Mode {
        mode: m.mode,
        f_hz: m.freq_hz,
        zeta: m.damping_ratio,
        snr_db: m.snr_db,
        found_by: m.methods.iter().map(|s| s.to_string()).collect(),
        r2: m.r2,
        coherence: m.coherence,
    }
}

/// The Python result of an identification of `m`.
fn result_of(m: &Measured, id: &CoreIdentification) -> Identification {
    Identification {
        modes: id.modes.iter().map(mode_of).collect(),
        more_modes: id.more_modes.iter().map(mode_of).collect(),
        report: report_json(m, id),
        nrmse: id.nrmse,
        band_hz: id.band_hz,
        rate_hz: m.rate_hz,
        poor: id.poor_reason(),
    }
}

/// The settings the keywords give, checked (the command line's defaults
/// where they say nothing).
fn settings(
    modes: Option<usize>,
    band_hz: Option<(f64, f64)>,
    hub_kind: Option<&str>,
) -> PyResult<Settings> {
    Settings::checked(
        modes.unwrap_or(Settings::default().modes),
        band_hz,
        hub_kind,
    )
    .map_err(|e| bad_setting(&e))
}

/// Identifies a beam's modes from arrays: times `t` (s), the tip's signal
/// `y` and, if the hub moved, its position `hub`.
///
/// The arrays go through the steps a file's columns do (a jittered clock
/// resampled, gaps and missed reads, written as NaN, repaired, gravity and
/// offsets removed, the ringing of a long free decay found), then the
/// core's identification. `units` is the unit of `y` and `hub` (m, mm,
/// m/s2, mm/s2 or g; SI without it), `hub_units` the hub's where it
/// differs; `output_kind` what `y` is (deflection, absolute,
/// acceleration, strain; inferred without it); `hub_kind` position or
/// acceleration; `modes` how many to report (1 to 6, default 2);
/// `band_hz` the band to search (low, high).
#[pyfunction]
#[pyo3(signature = (t, y, hub=None, *, units=None, hub_units=None, output_kind=None, hub_kind=None, modes=None, band_hz=None))]
#[allow(clippy::too_many_arguments)]
fn identify(
    py: Python<'_>,
    t: ArrayIn<'_>,
    y: ArrayIn<'_>,
    hub: Option<ArrayIn<'_>>,
    units: Option<&str>,
    hub_units: Option<&str>,
    output_kind: Option<&str>,
    hub_kind: Option<&str>,
    modes: Option<usize>,
    band_hz: Option<(f64, f64)>,
) -> PyResult<Identification> {
    let scale = |u: Option<&str>, setting: &'static str| -> PyResult<Option<f64>> {
        u.map(|u| {
            scale_of_unit(u).ok_or_else(|| {
                bad_setting(&BadSetting::new(
                    setting,
                    u,
                    &format!("expected {LENGTH_UNITS}"),
                ))
            })
        })
        .transpose()
    };
    let output_scale = scale(units, "units")?;
    let choices = Choices {
        time_scale: Some(1.0),
        input_scale: scale(hub_units, "hub_units")?.or(output_scale),
        output_scale,
        output_kind: output_kind_of(output_kind).map_err(|e| bad_setting(&e))?,
        ..Default::default()
    };
    let s = settings(modes, band_hz, hub_kind)?;
    let (t, y) = (values(&t), values(&y));
    let hub = hub.as_ref().map(values);
    py.detach(|| {
        let m = from_arrays(&t, hub.as_deref(), &y, choices, AxisChoice::default())?;
        let id = identify_measured(&m, &s)?;
        Ok::<_, beamlab_core::ident::IdentError>(result_of(&m, &id))
    })
    .map_err(|e| refused(&e))
}

/// Identifies a beam's modes from a file: any record beamlab reads (a
/// CSV or TSV of any of the instrument families it knows, an archive's
/// run, an exam file), a video of the beam or a folder of its frames
/// (tracked first; `progress(done, total)` is told the frames done).
///
/// Each keyword fixes what beamlab would otherwise infer, as the
/// command line's flags do: `time`, `hub` (or "none") and `output` name
/// columns; `time_units` (s, ms), `units` (the hub's, and the output's
/// where `output_units` does not say: m, mm, m/s2, mm/s2, g); `rate_hz`
/// for a sample counter; `output_kind`, `hub_kind`; `axis` (auto, x, y,
/// z, principal); `run`, an archive's run, which a file of several runs
/// needs; `modes` (1 to 6, default 2); `band_hz` (low, high). A video
/// takes `track`'s keywords (its `hub` as `hub_marker`).
#[pyfunction]
#[pyo3(signature = (path, *, run=None, axis=None, time=None, hub=None, output=None, time_units=None, units=None, output_units=None, rate_hz=None, output_kind=None, hub_kind=None, modes=None, band_hz=None, progress=None, marker=None, points=None, roi=None, pick=None, scale_mm_per_px=None, calibrate=None, fps=None, hub_marker=None))]
#[allow(clippy::too_many_arguments)]
fn identify_file(
    py: Python<'_>,
    path: PathBuf,
    run: Option<String>,
    axis: Option<String>,
    time: Option<String>,
    hub: Option<String>,
    output: Option<String>,
    time_units: Option<String>,
    units: Option<String>,
    output_units: Option<String>,
    rate_hz: Option<f64>,
    output_kind: Option<String>,
    hub_kind: Option<&str>,
    modes: Option<usize>,
    band_hz: Option<(f64, f64)>,
    progress: Option<Py<PyAny>>,
    marker: Option<String>,
    points: Option<usize>,
    roi: Option<String>,
    pick: Option<Vec<String>>,
    scale_mm_per_px: Option<f64>,
    calibrate: Option<String>,
    fps: Option<f64>,
    hub_marker: Option<String>,
) -> PyResult<Identification> {
    let words = Words {
        time,
        time_units,
        input: hub,
        output,
        units,
        output_units,
        rate_hz,
        output_kind,
        axis,
        run,
    };
    let opts = words.open_options().map_err(|e| bad_setting(&e))?;
    let track = track_options(
        marker,
        points,
        roi,
        pick,
        scale_mm_per_px,
        calibrate,
        fps,
        hub_marker,
    )?;
    let s = settings(modes, band_hz, hub_kind)?;
    let progress = Progress::new(progress);
    let shown = path.display().to_string();
    if kind_of(&path) == InputKind::Spectrum {
        return Err(err(resonance_test(&path, &shown, None, rate_hz)));
    }
    let (runs, outcome) = py
        .detach(|| {
            let records = open_file(&path, &opts, &track, &mut |d, t| progress.tell(d, t))
                .map_err(|e| e.said_as(&Keywords))?;
            let names: Vec<String> = records
                .iter()
                .filter_map(|m| m.report.as_ref().and_then(|r| r.run.clone()))
                .collect();
            if records.len() > 1 {
                return Ok((names, None));
            }
            let m = &records[0];
            if let Some(band) = swept_band(m) {
                return Err(resonance_test(&path, &shown, Some(band), rate_hz));
            }
            let id = identify_measured(m, &s).map_err(|e| e.said_as(&Keywords))?;
            Ok::<_, String>((names, Some(result_of(m, &id))))
        })
        .map_err(err)?;
    progress.raised()?;
    outcome.ok_or_else(|| {
        err(format!(
            "{shown}: the file holds {} runs ({}); identify_file takes one: name it with run=",
            runs.len(),
            runs.join(", ")
        ))
    })
}

/// Why `identify_file` gives no fit of a resonance test (a firmware's
/// spectrum, or a raw record sweeping `band_hz`): what it is, its modes as
/// `tune` finds them, and `tune` to call instead, as `beamlab identify`
/// says it.
fn resonance_test(
    path: &std::path::Path,
    shown: &str,
    band_hz: Option<(f64, f64)>,
    rate_hz: Option<f64>,
) -> String {
    let test = match read_resonance_test(path, rate_hz) {
        Ok(t) => t,
        Err(e) => return e.said_as(&Keywords),
    };
    let modes: Vec<String> = test_modes(&test)
        .iter()
        .enumerate()
        .map(|(k, m)| m.describe(k + 1))
        .collect();
    format!(
        "{shown} is {}: beamlab.tune fits it as the printer firmware does; its modes, as tune finds them: {}",
        what_test(&test, band_hz),
        if modes.is_empty() {
            "none".into()
        } else {
            modes.join("; ")
        }
    )
}

/// Adds this file's functions and classes to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Mode>()?;
    m.add_class::<Identification>()?;
    m.add_function(wrap_pyfunction!(identify, m)?)?;
    m.add_function(wrap_pyfunction!(identify_file, m)?)?;
    Ok(())
}
