//! `track`: the markers in a phone's clip or a folder of frames, followed
//! to a fraction of a pixel and written as a record `identify` reads; and
//! the tracker as `identify VIDEO` runs it first.

use std::path::Path;

use beamlab::ident::open::{OpenOptions, Opened};
use beamlab::track::{HubChoice, MarkerSpec, Roi, Scale, Track, TrackOptions, track_path};

use super::track_figures::track_figure;
use crate::cli_track::{TrackArgs, VideoArgs};
use crate::failure::{BadInput, Failure};

/// A bad flag or file: exit 2.
fn bad(m: String) -> Failure {
    Failure::from(BadInput(m))
}

/// Parses `X,Y` (px).
fn point(s: &str) -> Option<(f64, f64)> {
    let (x, y) = s.split_once(',')?;
    let p = (x.trim().parse::<f64>().ok()?, y.trim().parse::<f64>().ok()?);
    (p.0.is_finite() && p.1.is_finite() && p.0 >= 0.0 && p.1 >= 0.0).then_some(p)
}

/// The tracker's options from the video flags.
pub(crate) fn video_options(v: &VideoArgs) -> Result<TrackOptions, Failure> {
    let marker = MarkerSpec::parse(&v.marker).ok_or_else(|| {
        bad(format!(
            "--marker {}: expected {}",
            v.marker,
            MarkerSpec::NAMES
        ))
    })?;
    let roi = v
        .roi
        .as_deref()
        .map(|r| {
            Roi::parse(r).ok_or_else(|| {
                bad(format!(
                    "--roi {r}: expected X,Y,W,H in pixels (whole numbers, W and H above 0)"
                ))
            })
        })
        .transpose()?;
    let scale = match (v.scale, v.calibrate.as_deref()) {
        (Some(s), _) if !(s.is_finite() && s > 0.0) => {
            return Err(bad(format!("--scale {s}: expected millimetres per pixel, above 0")));
        }
        (Some(s), _) => Scale::MmPerPx(s),
        (None, Some(c)) => Scale::calibrate(c).ok_or_else(|| {
            bad(format!(
                "--calibrate {c}: expected X1,Y1,X2,Y2,MM: two points at least 1 px apart and the length between them in mm, above 0"
            ))
        })?,
        (None, None) => Scale::Pixels,
    };
    let hub = HubChoice::parse(&v.hub).ok_or_else(|| {
        bad(format!(
            "--hub {}: expected auto, none or a marker's number (1, 2, …)",
            v.hub
        ))
    })?;
    if v.points == Some(0) {
        return Err(bad("--points 0: expected 1 or more".into()));
    }
    let at = v
        .pick
        .iter()
        .map(|p| point(p).ok_or_else(|| bad(format!("--pick {p}: expected X,Y in pixels"))))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(TrackOptions {
        points: v.points,
        roi,
        marker,
        scale,
        fps: v.fps,
        hub,
        at,
    })
}

/// Tracks `path` with a progress bar on a terminal.
pub(crate) fn run_tracker(path: &Path, opts: &TrackOptions) -> Result<Track, Failure> {
    use std::io::IsTerminal;
    let bar = std::io::stderr().is_terminal().then(|| {
        let b = indicatif::ProgressBar::new(0);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "tracking {bar:40} {pos}/{len} frames  {per_sec}  eta {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        b
    });
    let track = track_path(path, opts, &mut |done, total| {
        if let Some(b) = &bar {
            if let Some(n) = total {
                b.set_length(n as u64);
            }
            b.set_position(done as u64);
        }
    });
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    track.map_err(|e| bad(e.to_string()))
}

/// The record of a tracked clip, opened as `identify` opens a file (with
/// `opts`' kinds and units), and the track.
pub(crate) fn tracked_record(
    path: &Path,
    video: &VideoArgs,
    opts: &OpenOptions,
) -> Result<(Opened, Track), Failure> {
    let track = run_tracker(path, &video_options(video)?)?;
    let opened = beamlab::track::chain::opened(&track, opts).map_err(|e| bad(e.to_string()))?;
    Ok((opened, track))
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
