//! A video file (MP4, MOV, … with H.264, HEVC or anything else ffmpeg
//! decodes) read through the system's `ffmpeg` and `ffprobe`, which are
//! run, never downloaded: `ffprobe` says the size, the rate, the
//! slow-motion capture rate (`com.android.capture.fps` and its kin in the
//! metadata) and every packet's timestamp; `ffmpeg` pipes the decoded
//! frames as raw YUV 4:2:0 (the decoder's own planes, converted to RGB
//! only where the tracker looks), read on a thread a few frames ahead of
//! the tracker into buffers the tracker hands back.
//!
//! Times are the packets' presentation times, so a frame the phone dropped
//! shows as a longer step; a slow-motion clip's are scaled from playback
//! to real time by the ratio of its playback and capture rates.

use std::io::Read;
use std::path::Path;
use std::process::{Command, Stdio};

use super::error::TrackError;
use super::frame::{Frame, Layout, yuv420_len};
use super::source::{Feed, FrameSource, SourceInfo, decode_ahead, dropped_frames};
use crate::ident::format_rate;

/// A clip stored at this rate or faster was filmed at it (a high-speed
/// recording kept at its capture rate).
const HIGH_SPEED_FPS: f64 = 100.0;

/// A video being read.
pub(super) struct Video {
    info: SourceInfo,
    frames: std::sync::mpsc::Receiver<Result<(f64, Frame), TrackError>>,
    /// Frames' pixels handed back, for the reader to fill again.
    spare: std::sync::mpsc::Sender<Vec<u8>>,
}

/// What to say when ffmpeg is not installed.
fn missing(tool: &str) -> TrackError {
    TrackError::Source(format!(
        "reading a video needs {tool}, from the ffmpeg package, which is not installed: install it (Debian or Ubuntu: apt install ffmpeg; Fedora: dnf install ffmpeg; macOS: brew install ffmpeg; Windows: winget install ffmpeg), or save the clip's frames as PNG files in a folder and track the folder"
    ))
}

/// Runs `ffprobe` with `args` on `path`; its standard output.
fn probe(path: &Path, args: &[&str]) -> Result<String, TrackError> {
    let out = Command::new("ffprobe")
        .args(["-v", "error"])
        .args(args)
        .arg(path)
        .stdin(Stdio::null())
        .output()
        .map_err(|e| match e.kind() {
            std::io::ErrorKind::NotFound => missing("ffprobe"),
            _ => TrackError::Source(format!("ffprobe could not run: {e}")),
        })?;
    if !out.status.success() {
        let err = String::from_utf8_lossy(&out.stderr);
        let last = err.lines().last().unwrap_or("no reason given").trim();
        return Err(TrackError::Source(format!(
            "{}: ffmpeg cannot read it as a video ({last})",
            path.display()
        )));
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

/// A rate written `num/den` or as a number.
fn rate_of(s: &str) -> Option<f64> {
    let r = match s.split_once('/') {
        Some((n, d)) => n.trim().parse::<f64>().ok()? / d.trim().parse::<f64>().ok()?,
        None => s.trim().parse().ok()?,
    };
    (r.is_finite() && r > 0.0).then_some(r)
}

/// The capture rate a phone writes in the metadata, and its key.
fn capture_rate(meta: &serde_json::Value) -> Option<(f64, String)> {
    let tags = [&meta["format"]["tags"], &meta["streams"][0]["tags"]];
    tags.iter()
        .filter_map(|t| t.as_object())
        .flat_map(|o| o.iter())
        .find_map(|(k, v)| {
            let key = k.to_lowercase();
            let capture = key.contains("capture") && (key.contains("fps") || key.contains("rate"));
            let value = v.as_str().and_then(rate_of).or_else(|| v.as_f64());
            capture.then_some(value).flatten().map(|r| (r, k.clone()))
        })
}

/// The real capture rate (fps), the factor from playback to real time and
/// the words that say where they come from.
fn timing(
    path: &Path,
    playback: f64,
    capture: Option<(f64, String)>,
    fps: Option<f64>,
) -> Result<(f64, f64, String), TrackError> {
    let play = format_rate(playback);
    Ok(match (fps, capture) {
        (Some(f), _) => (
            f,
            playback / f,
            format!(
                "{} fps (as given; the clip plays at {play} fps)",
                format_rate(f)
            ),
        ),
        (None, Some((c, key))) if c > 1.05 * playback => (
            c,
            playback / c,
            format!(
                "{} fps, the capture rate in the clip's metadata ({key}); it plays at {play} fps, {:.0}× slow motion",
                format_rate(c),
                c / playback
            ),
        ),
        (None, _) if playback >= HIGH_SPEED_FPS => (
            playback,
            1.0,
            format!(
                "{play} fps, the clip's own rate (a high-speed clip stored at its capture rate)"
            ),
        ),
        (None, _) => {
            return Err(crate::setting::Refusal::new(
                format!(
                    "{}: the clip plays at {play} fps and its metadata gives no capture rate",
                    path.display()
                ),
                format!(
                    "if it was filmed in slow motion give the real capture rate (240 fps, say), or {play} fps if it was not"
                ),
                &[super::error::ASK_FPS],
            )
            .into());
        }
    })
}

/// What ffprobe says of `path`: the source, each frame's real time (s),
/// and how the decoded planes hold the colours.
fn probe_stream(
    path: &Path,
    fps: Option<f64>,
) -> Result<(SourceInfo, Vec<f64>, Layout), TrackError> {
    let shown = path.display().to_string();
    let json = probe(
        path,
        &[
            "-print_format",
            "json",
            "-show_format",
            "-show_streams",
            "-select_streams",
            "v:0",
        ],
    )?;
    let meta: serde_json::Value = serde_json::from_str(&json)
        .map_err(|e| TrackError::Source(format!("{shown}: ffprobe's answer is not JSON: {e}")))?;
    let stream = &meta["streams"][0];
    let size = |k: &str| stream[k].as_u64().filter(|v| *v > 0).map(|v| v as usize);
    let (Some(mut width), Some(mut height)) = (size("width"), size("height")) else {
        return Err(TrackError::Source(format!(
            "{shown}: ffmpeg finds no video stream in it"
        )));
    };
    // ffmpeg turns a phone's portrait clip upright as it decodes
    let rotation = stream["side_data_list"]
        .as_array()
        .into_iter()
        .flatten()
        .find_map(|s| s["rotation"].as_f64())
        .unwrap_or(0.0);
    if (rotation.abs() - 90.0).abs() < 1.0 || (rotation.abs() - 270.0).abs() < 1.0 {
        std::mem::swap(&mut width, &mut height);
    }
    let playback = ["avg_frame_rate", "r_frame_rate"]
        .iter()
        .find_map(|k| stream[*k].as_str().and_then(rate_of))
        .ok_or_else(|| {
            TrackError::from(crate::setting::Refusal::new(
                format!("{shown}: the clip does not say its frame rate"),
                "give the camera's capture rate",
                &[super::error::ASK_FPS],
            ))
        })?;
    let (rate, factor, words) = timing(path, playback, capture_rate(&meta), fps)?;
    let packets = probe(
        path,
        &[
            "-select_streams",
            "v:0",
            "-show_entries",
            "packet=pts_time",
            "-of",
            "csv=p=0",
        ],
    )?;
    let mut times: Vec<f64> = packets
        .lines()
        .filter_map(|l| l.trim().trim_end_matches(',').parse::<f64>().ok())
        .collect();
    times.sort_by(f64::total_cmp);
    let t0 = times.first().copied().unwrap_or(0.0);
    let times: Vec<f64> = times.iter().map(|t| (t - t0) * factor).collect();
    let codec = stream["codec_name"]
        .as_str()
        .unwrap_or("video")
        .to_uppercase();
    let layout = Layout::Yuv420 {
        full_range: stream["color_range"].as_str() == Some("pc")
            || stream["pix_fmt"]
                .as_str()
                .is_some_and(|p| p.starts_with("yuvj")),
        bt709: stream["color_space"].as_str() == Some("bt709")
            || stream["color_space"].as_str().is_none() && height >= 720,
    };
    let info = SourceInfo {
        format: format!("{codec} video"),
        width,
        height,
        frames: (!times.is_empty()).then_some(times.len()),
        fps: rate,
        timing: words,
        dropped: dropped_frames(&times),
    };
    Ok((info, times, layout))
}

impl Video {
    /// Probes `path` and starts decoding it.
    pub(super) fn open(path: &Path, fps: Option<f64>) -> Result<Self, TrackError> {
        let shown = path.display().to_string();
        let (info, times, layout) = probe_stream(path, fps)?;
        let (width, height, rate) = (info.width, info.height, info.fps);
        let mut child = Command::new("ffmpeg")
            .args(["-v", "error", "-nostdin", "-i"])
            .arg(path)
            // the decoder's own planes: converting each frame to RGB here
            // would cost more than decoding it
            .args([
                "-map",
                "0:v:0",
                "-fps_mode",
                "passthrough",
                "-f",
                "rawvideo",
                "-pix_fmt",
                "yuv420p",
                "pipe:1",
            ])
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| match e.kind() {
                std::io::ErrorKind::NotFound => missing("ffmpeg"),
                _ => TrackError::Source(format!("ffmpeg could not run: {e}")),
            })?;
        let (spare, spares) = std::sync::mpsc::channel();
        let frames = decode_ahead(4, move |tx| {
            let stdout = child.stdout.take();
            let stderr = child.stderr.take();
            pipe(
                stdout,
                (width, height, layout),
                &times,
                rate,
                (&tx, &spares),
                &shown,
            );
            let mut err = String::new();
            if let Some(mut e) = stderr {
                let _ = e.read_to_string(&mut err);
            }
            if let Ok(status) = child.wait()
                && !status.success()
            {
                let last = err
                    .lines()
                    .last()
                    .unwrap_or("no reason given")
                    .trim()
                    .to_string();
                let _ = tx.send(Err(TrackError::Source(format!(
                    "{shown}: ffmpeg stopped decoding it ({last})"
                ))));
            }
        });
        Ok(Self {
            info,
            frames,
            spare,
        })
    }
}

/// Reads frames of `size` (px) as raw RGB from ffmpeg's output, timing
/// frame k by `times[k]` (past their end, by `rate`).
fn pipe(
    stdout: Option<std::process::ChildStdout>,
    (w, h, layout): (usize, usize, Layout),
    times: &[f64],
    rate: f64,
    (tx, spares): (&Feed, &std::sync::mpsc::Receiver<Vec<u8>>),
    shown: &str,
) {
    let Some(mut out) = stdout else { return };
    for k in 0.. {
        let mut data = spares
            .try_recv()
            .unwrap_or_else(|_| vec![0u8; yuv420_len(w, h)]);
        match out.read_exact(&mut data) {
            Ok(()) => {}
            Err(e) if e.kind() == std::io::ErrorKind::UnexpectedEof => return,
            Err(e) => {
                let _ = tx.send(Err(TrackError::Source(format!(
                    "{shown}: reading ffmpeg's frames: {e}"
                ))));
                return;
            }
        }
        let t = match times.get(k) {
            Some(t) => *t,
            None => times.last().copied().unwrap_or(0.0) + (k + 1 - times.len()) as f64 / rate,
        };
        let frame = Frame {
            width: w,
            height: h,
            layout,
            data,
        };
        if tx.send(Ok((t, frame))).is_err() {
            return;
        }
    }
}

impl FrameSource for Video {
    fn info(&self) -> &SourceInfo {
        &self.info
    }

    fn next_frame(&mut self) -> Option<Result<(f64, Frame), TrackError>> {
        self.frames.recv().ok()
    }

    fn recycle(&mut self, frame: Frame) {
        let _ = self.spare.send(frame.data);
    }
}
