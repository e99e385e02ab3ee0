//! `track`: the markers in a phone's clip or a folder of frames, followed
//! to a fraction of a pixel and written as a record `identify` reads; and
//! the tracker as `identify VIDEO` runs it first.

use std::path::Path;

use beamlab::track::{Track, TrackOptions, track_path};
use beamlab::workflow::BadSetting;
use beamlab::workflow::track::{Words, options};

use super::track_figures::track_figure;
use crate::cli_track::{TrackArgs, VideoArgs};
use crate::failure::{BadInput, Failure};

/// A bad flag or file: exit 2.
fn bad(m: String) -> Failure {
    Failure::from(BadInput(m))
}

/// The tracker's options the video flags give, each checked.
pub(crate) fn video_options(v: &VideoArgs) -> Result<TrackOptions, Failure> {
    let words = Words {
        points: v.points,
        roi: v.roi.clone(),
        marker: v.marker.clone(),
        pick: v.pick.clone(),
        scale_mm_per_px: v.scale,
        calibrate: v.calibrate.clone(),
        fps: v.fps,
        hub: v.hub.clone(),
    };
    options(&words).map_err(|e| bad(e.said_as(BadSetting::flag)))
}

/// The tracker's progress on a terminal: frames done of the total, their
/// rate and the time left (nothing where stderr is not a terminal).
pub(crate) struct ProgressBar(Option<indicatif::ProgressBar>);

impl ProgressBar {
    /// A bar on stderr, if stderr is a terminal.
    pub(crate) fn new() -> Self {
        use std::io::IsTerminal;
        Self(std::io::stderr().is_terminal().then(|| {
            let b = indicatif::ProgressBar::new(0);
            b.set_style(
                indicatif::ProgressStyle::with_template(
                    "tracking {bar:40} {pos}/{len} frames  {per_sec}  eta {eta}",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
            b
        }))
    }

    /// Shows `done` frames of `total` (where known).
    pub(crate) fn show(&self, done: usize, total: Option<usize>) {
        if let Some(b) = &self.0 {
            if let Some(n) = total {
                b.set_length(n as u64);
            }
            b.set_position(done as u64);
        }
    }

    /// Clears the bar.
    pub(crate) fn finish(self) {
        if let Some(b) = self.0 {
            b.finish_and_clear();
        }
    }
}

/// Tracks the markers in the clip or folder at `path`, with a progress bar.
fn run_tracker(path: &Path, opts: &TrackOptions) -> Result<Track, Failure> {
    let bar = ProgressBar::new();
    let track = track_path(path, opts, &mut |done, total| bar.show(done, total));
    bar.finish();
    track.map_err(|e| crate::failure::refused(&e))
}

/// `beamlab track`.
pub(crate) fn track_cmd(a: &TrackArgs) -> Result<(), Failure> {
    if a.csv.is_none() && a.plot.is_none() && !a.json {
        return Err(bad(format!(
            "{}: nothing to write: give --csv OUT (and --plot FILE, or --json)",
            a.input.display()
        )));
    }
    if let Some(p) = &a.plot
        && !p
            .extension()
            .is_some_and(|e| e.eq_ignore_ascii_case("png") || e.eq_ignore_ascii_case("svg"))
    {
        return Err(bad(format!(
            "--plot {}: expected a .png or .svg file",
            p.display()
        )));
    }
    let opts = video_options(&a.video)?;
    let track = run_tracker(&a.input, &opts)?;
    if let Some(out) = &a.csv {
        std::fs::write(out, track.to_csv())
            .map_err(|e| bad(format!("--csv {}: cannot write: {e}", out.display())))?;
    }
    if let Some(p) = &a.plot {
        track_figure(&track, None)
            .save(p)
            .map_err(|e| bad(format!("--plot {}: {e}", p.display())))?;
    }
    if a.json {
        let mut v = track.json();
        v["csv"] = serde_json::json!(a.csv);
        println!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
    } else {
        for line in track.lines() {
            println!("{line}");
        }
        if let Some(out) = &a.csv {
            println!("wrote {}", out.display());
        }
    }
    Ok(())
}
