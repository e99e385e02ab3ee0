//! A folder of frames (PNG or JPEG), in the order of their names (numbers
//! compared as numbers: `frame_9` before `frame_10`), timed by a time in
//! their names (`frame_0012_50.000ms.png`, `t=0.2083s.jpg`) or by `--fps`.
//! Frames are decoded a batch at a time on every core, ahead of the
//! tracker.

use std::path::{Path, PathBuf};

use rayon::prelude::*;

use super::error::TrackError;
use super::frame::Frame;
use super::source::{Feed, FrameSource, SourceInfo, decode_ahead, dropped_frames};

/// The file name endings of a folder's frames, read as a clip.
pub const FRAME_EXTENSIONS: [&str; 3] = ["png", "jpg", "jpeg"];

/// The PNG and JPEG files directly in `dir`, in the order of their names
/// (numbers compared as numbers).
fn frame_files(dir: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.extension()
                .and_then(|e| e.to_str())
                .is_some_and(|e| FRAME_EXTENSIONS.contains(&e.to_lowercase().as_str()))
        })
        .collect();
    files.sort_by_cached_key(|p| natural_key(&p.file_name().unwrap_or_default().to_string_lossy()));
    Ok(files)
}

/// How many frames a folder holds, if they are a clip's: at least two
/// PNG or JPEG files named alike but for their numbers (`frame_0001.png`,
/// `frame_0002.png`; a time in the name is a number too), the first and
/// the last of one size. A folder of unrelated images (screenshots of
/// different windows, photos) is not one, though it holds images.
pub fn frame_sequence(dir: &Path) -> Option<usize> {
    let files = frame_files(dir).ok()?;
    if files.len() < 2 {
        return None;
    }
    let skeleton = |p: &PathBuf| -> String {
        p.file_name()
            .unwrap_or_default()
            .to_string_lossy()
            .chars()
            .filter(|c| !c.is_ascii_digit())
            .collect()
    };
    let first = skeleton(&files[0]);
    if files.iter().any(|p| skeleton(p) != first) {
        return None;
    }
    let size = |p: &PathBuf| image::image_dimensions(p).ok();
    let (a, b) = (size(&files[0])?, size(&files[files.len() - 1])?);
    (a == b).then_some(files.len())
}

/// Frames decoded in parallel, and queued, at a time.
const BATCH: usize = 8;

/// A folder of frames being read.
pub(super) struct ImageFolder {
    info: SourceInfo,
    frames: std::sync::mpsc::Receiver<Result<(f64, Frame), TrackError>>,
}

/// A name split into text and whole numbers, for natural order.
fn natural_key(name: &str) -> Vec<(String, u128)> {
    let mut out = Vec::new();
    let mut text = String::new();
    let mut chars = name.chars().peekable();
    while let Some(c) = chars.next() {
        if c.is_ascii_digit() {
            let mut n = c.to_digit(10).unwrap_or(0) as u128;
            while let Some(d) = chars.peek().and_then(|d| d.to_digit(10)) {
                n = n.saturating_mul(10).saturating_add(d as u128);
                chars.next();
            }
            out.push((std::mem::take(&mut text), n));
        } else {
            text.push(c);
        }
    }
    out.push((text, 0));
    out
}

/// The time a file name carries (s): its last number followed by a unit
/// (`s`, `ms`, `us`, `µs`, `ns`).
pub(super) fn time_in_name(stem: &str) -> Option<f64> {
    let bytes: Vec<char> = stem.chars().collect();
    let mut found = None;
    let mut i = 0;
    while i < bytes.len() {
        if !bytes[i].is_ascii_digit() {
            i += 1;
            continue;
        }
        let start = i;
        while i < bytes.len() && (bytes[i].is_ascii_digit() || bytes[i] == '.') {
            i += 1;
        }
        let number: String = bytes[start..i].iter().collect();
        let unit_end = (i..bytes.len())
            .find(|&j| !bytes[j].is_alphabetic())
            .unwrap_or(bytes.len());
        let unit: String = bytes[i..unit_end].iter().collect();
        let scale = match unit.as_str() {
            "s" => Some(1.0),
            "ms" => Some(1e-3),
            "us" | "µs" => Some(1e-6),
            "ns" => Some(1e-9),
            _ => None,
        };
        if let (Some(s), Ok(v)) = (scale, number.trim_end_matches('.').parse::<f64>()) {
            found = Some(v * s);
        }
        i = unit_end.max(i);
    }
    found
}

/// Decodes one image file as RGB.
fn decode(path: &Path) -> Result<Frame, TrackError> {
    let img = image::ImageReader::open(path)
        .and_then(|r| r.with_guessed_format())
        .map_err(|e| TrackError::Source(format!("{}: cannot read: {e}", path.display())))?
        .decode()
        .map_err(|e| TrackError::Source(format!("{}: not a readable image: {e}", path.display())))?
        .into_rgb8();
    let (w, h) = img.dimensions();
    Ok(Frame::rgb(w as usize, h as usize, img.into_raw()))
}

impl ImageFolder {
    /// Lists the folder's frames and decodes the first to learn their size.
    pub(super) fn open(dir: &Path, fps: Option<f64>) -> Result<Self, TrackError> {
        let shown = dir.display().to_string();
        let files = frame_files(dir)
            .map_err(|e| TrackError::Source(format!("{shown}: cannot read the folder: {e}")))?;
        if files.is_empty() {
            return Err(TrackError::Source(format!(
                "{shown}: the folder holds no PNG or JPEG frames (.png, .jpg, .jpeg)"
            )));
        }
        let named: Option<Vec<f64>> = files
            .iter()
            .map(|p| time_in_name(&p.file_stem().unwrap_or_default().to_string_lossy()))
            .collect();
        let (times, fps, timing) = match (fps, named) {
            (Some(f), _) => (
                (0..files.len()).map(|k| k as f64 / f).collect::<Vec<_>>(),
                f,
                format!("{} fps (as given)", crate::ident::format_rate(f)),
            ),
            (None, Some(t)) => {
                let t0 = t[0];
                let t: Vec<f64> = t.iter().map(|v| v - t0).collect();
                if t.windows(2)
                    .any(|w| w[1].partial_cmp(&w[0]) != Some(std::cmp::Ordering::Greater))
                {
                    return Err(crate::setting::Refusal::new(
                        format!(
                            "{shown}: the times in the frames' names do not increase in the names' order"
                        ),
                        "give the camera's capture rate",
                        &[super::error::ASK_FPS],
                    )
                    .into());
                }
                let rate = (t.len() - 1) as f64 / t[t.len() - 1].max(1e-12);
                (
                    t,
                    rate,
                    format!(
                        "{} fps, from the frames' names",
                        crate::ident::format_rate(rate)
                    ),
                )
            }
            (None, None) => {
                return Err(crate::setting::Refusal::new(
                    format!(
                        "{shown}: the frames' names carry no time (as frame_0012_50.000ms.png does) and no capture rate is given"
                    ),
                    "give the camera's capture rate",
                    &[super::error::ASK_FPS],
                )
                .into());
            }
        };
        let first = decode(&files[0])?;
        let info = SourceInfo {
            format: format!(
                "{} frames",
                files[0]
                    .extension()
                    .and_then(|e| e.to_str())
                    .unwrap_or("image")
                    .to_uppercase()
            ),
            width: first.width,
            height: first.height,
            frames: Some(files.len()),
            fps,
            timing,
            dropped: dropped_frames(&times),
        };
        let frames = decode_ahead(2 * BATCH, move |tx| feed(files, times, first, tx));
        Ok(Self { info, frames })
    }
}

/// Decodes `files` a batch at a time in parallel, sending them in order;
/// stops at the first error (a bad file, a size unlike the first frame's).
fn feed(files: Vec<PathBuf>, times: Vec<f64>, first: Frame, tx: Feed) {
    let (w, h) = (first.width, first.height);
    if tx.send(Ok((times[0], first))).is_err() {
        return;
    }
    for (b, chunk) in files[1..].chunks(BATCH).enumerate() {
        let decoded: Vec<Result<Frame, TrackError>> = chunk.par_iter().map(|p| decode(p)).collect();
        for (k, (frame, path)) in decoded.into_iter().zip(chunk).enumerate() {
            let item = frame.and_then(|f| {
                if f.width == w && f.height == h {
                    Ok((times[1 + b * BATCH + k], f))
                } else {
                    Err(TrackError::Source(format!(
                        "{}: the frame is {}×{} px, the first one {w}×{h} px: every frame must be the same size",
                        path.display(),
                        f.width,
                        f.height
                    )))
                }
            });
            let stop = item.is_err();
            if tx.send(item).is_err() || stop {
                return;
            }
        }
    }
}

impl FrameSource for ImageFolder {
    fn info(&self) -> &SourceInfo {
        &self.info
    }

    fn next_frame(&mut self) -> Option<Result<(f64, Frame), TrackError>> {
        self.frames.recv().ok()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Writes a grey PNG of `w`×`h` to `path`.
    fn png(path: &Path, w: u32, h: u32) {
        image::GrayImage::from_pixel(w, h, image::Luma([90]))
            .save(path)
            .unwrap();
    }

    #[test]
    fn numbered_frames_of_one_size_are_a_clip_and_screenshots_are_not() {
        let root = std::env::temp_dir().join(format!("beamlab-seq-{}", std::process::id()));
        let (clip, shots, mixed) = (root.join("clip"), root.join("shots"), root.join("mixed"));
        for d in [&clip, &shots, &mixed] {
            std::fs::create_dir_all(d).unwrap();
        }
        for k in [1, 2, 10] {
            png(
                &clip.join(format!("frame_{k:04}_{}.000ms.png", 40 * k)),
                32,
                24,
            );
        }
        assert_eq!(frame_sequence(&clip), Some(3));
        // screenshots of other names and sizes
        png(&shots.join("beamlab-screenshot-1.png"), 32, 24);
        png(&shots.join("desktop.png"), 64, 48);
        assert_eq!(frame_sequence(&shots), None);
        // named alike, but the last of another size
        png(&mixed.join("shot-1.png"), 32, 24);
        png(&mixed.join("shot-2.png"), 40, 24);
        assert_eq!(frame_sequence(&mixed), None);
        // one image is no clip
        std::fs::remove_file(mixed.join("shot-2.png")).unwrap();
        assert_eq!(frame_sequence(&mixed), None);
        std::fs::remove_dir_all(&root).unwrap();
    }
}
