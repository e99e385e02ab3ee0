//! `track`: the markers in a clip or a folder of frames, followed to a
//! fraction of a pixel by the core's tracker, their paths as arrays; and
//! the progress callback the long calls share.

use std::path::PathBuf;
use std::sync::Mutex;

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;

use beamlab_core::track::{Track as CoreTrack, TrackOptions, track_path};
use beamlab_core::workflow::track::{Words, options};

use crate::convert::{bad_setting, refused, to_py};

/// A Python callable told `(done, total)` as a long call goes on, from
/// whichever thread computes; what it raises is kept and raised when the
/// call returns.
pub struct Progress {
    callback: Option<Py<PyAny>>,
    raised: Mutex<Option<PyErr>>,
}

impl Progress {
    /// The callback, if one was given.
    pub fn new(callback: Option<Py<PyAny>>) -> Self {
        Self {
            callback,
            raised: Mutex::new(None),
        }
    }

    /// Tells the callback `done` of `total` (None where not known), until
    /// it has raised once.
    pub fn tell(&self, done: usize, total: Option<usize>) {
        let Some(cb) = &self.callback else { return };
        let Ok(mut raised) = self.raised.lock() else {
            return;
        };
        if raised.is_some() {
            return;
        }
        if let Err(e) = Python::attach(|py| cb.call1(py, (done, total))) {
            *raised = Some(e);
        }
    }

    /// What the callback raised, if it did.
    pub fn raised(&self) -> PyResult<()> {
        match self.raised.lock().ok().and_then(|mut r| r.take()) {
            Some(e) => Err(e),
            None => Ok(()),
        }
    }
}

/// The tracker's options `track`'s keywords give (each None: its
/// default), checked.
#[allow(clippy::too_many_arguments)]
pub fn track_options(
    marker: Option<String>,
    points: Option<usize>,
    roi: Option<String>,
    pick: Option<Vec<String>>,
    scale_mm_per_px: Option<f64>,
    calibrate: Option<String>,
    fps: Option<f64>,
    hub_marker: Option<String>,
) -> PyResult<TrackOptions> {
    let d = Words::default();
    let w = Words {
        points,
        roi,
        marker: marker.unwrap_or(d.marker),
        pick: pick.unwrap_or_default(),
        scale_mm_per_px,
        calibrate,
        fps,
        hub: hub_marker.unwrap_or(d.hub),
    };
    options(&w).map_err(|e| bad_setting(&e))
}

/// Markers followed through a clip: each one's path in pixels, the tip's
/// deflection along the beam's direction, the clamp's motion.
#[pyclass(frozen, module = "beamlab")]
pub struct Track {
    track: CoreTrack,
}

#[pymethods]
impl Track {
    /// Each frame's time (s).
    #[getter]
    fn t_s<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.track.t_s.clone())
    }

    /// Each marker's path: a dict of `x_px` and `y_px` (image axes, y
    /// down; NaN where lost) and `confidence` (0 to 1), arrays of one
    /// value per frame.
    #[getter]
    fn markers<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.track
            .points
            .iter()
            .map(|p| {
                let d = PyDict::new(py);
                d.set_item("x_px", PyArray1::from_vec(py, p.x_px.clone()))?;
                d.set_item("y_px", PyArray1::from_vec(py, p.y_px.clone()))?;
                d.set_item("confidence", PyArray1::from_vec(py, p.confidence.clone()))?;
                Ok(d)
            })
            .collect()
    }

    /// The tip's deflection from the clamp, across the beam, each frame
    /// (mm where the track has a scale, else px).
    #[getter]
    fn deflection<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.track.deflection.clone())
    }

    /// The clamp's motion across the beam, each frame (as `deflection`),
    /// where a clamp marker was found.
    #[getter]
    fn hub_motion<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.track
            .hub_motion
            .as_ref()
            .map(|h| PyArray1::from_vec(py, h.clone()))
    }

    /// The tip's marker (an index into `markers`).
    #[getter]
    fn tip(&self) -> usize {
        self.track.tip
    }

    /// The clamp's marker (an index into `markers`), if one was found.
    #[getter]
    fn hub(&self) -> Option<usize> {
        self.track.hub
    }

    /// The report `beamlab track --json` prints, as a dict.
    #[getter]
    fn report(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        to_py(py, &self.track.json())
    }

    /// The record the track is, as the CSV `beamlab track --csv` writes
    /// (which `identify_file` reads back).
    fn to_csv(&self) -> String {
        self.track.to_csv()
    }

    fn __repr__(&self) -> String {
        format!(
            "Track({} markers over {} frames of {})",
            self.track.points.len(),
            self.track.t_s.len(),
            self.track.source_name
        )
    }
}

/// Tracks the markers in a clip (any video ffmpeg decodes) or a folder of
/// PNG or JPEG frames.
///
/// `marker` says what the markers are (auto, a colour, #rrggbb, bright,
/// dark, tip); `points` how many to keep; `roi` a region "X,Y,W,H" in
/// pixels; `pick` points "X,Y" in the first frame to track the nearest
/// markers of; `scale_mm_per_px`, or `calibrate` "X1,Y1,X2,Y2,MM", the
/// scale; `fps` the capture rate where the clip's is not the true one;
/// `hub_marker` the clamp's marker (auto, none or its number);
/// `progress(done, total)` is told the frames done.
#[pyfunction]
#[pyo3(signature = (path, *, marker=None, points=None, roi=None, pick=None, scale_mm_per_px=None, calibrate=None, fps=None, hub_marker=None, progress=None))]
#[allow(clippy::too_many_arguments)]
fn track(
    py: Python<'_>,
    path: PathBuf,
    marker: Option<String>,
    points: Option<usize>,
    roi: Option<String>,
    pick: Option<Vec<String>>,
    scale_mm_per_px: Option<f64>,
    calibrate: Option<String>,
    fps: Option<f64>,
    hub_marker: Option<String>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Track> {
    let opts = track_options(
        marker,
        points,
        roi,
        pick,
        scale_mm_per_px,
        calibrate,
        fps,
        hub_marker,
    )?;
    let progress = Progress::new(progress);
    let track = py
        .detach(|| track_path(&path, &opts, &mut |d, t| progress.tell(d, t)))
        .map_err(|e| refused(&e))?;
    progress.raised()?;
    Ok(Track { track })
}

/// Adds this file's function and class to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Track>()?;
    m.add_function(wrap_pyfunction!(track, m)?)?;
    Ok(())
}
