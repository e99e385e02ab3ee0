//! Animated GIFs of rendered frames: one writer for `render --gif`,
//! `render --ui --gif` and the window's Record GIF button, so all three make
//! the same file from the same frames. Frames are quantised by the `image`
//! crate's NeuQuant (speed 10: a good palette at a few tens of ms a frame)
//! and the GIF loops forever.

use std::io::BufWriter;
use std::path::{Path, PathBuf};

use image::codecs::gif::{GifEncoder, Repeat};

/// Why a GIF could not be written.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {reason}")]
pub struct GifError {
    /// The file.
    pub path: String,
    /// Why.
    pub reason: String,
}

/// A GIF being written, a frame at a time.
pub struct GifWriter {
    enc: GifEncoder<BufWriter<std::fs::File>>,
    path: PathBuf,
    delay: image::Delay,
    frames: usize,
}

impl GifWriter {
    /// Creates `path` (and its folder) for frames shown `fps` times a second
    /// (GIF delays are in 10 ms steps: 100 frames/s at most).
    pub fn create(path: &Path, fps: f64) -> Result<Self, GifError> {
        let err = |e: &dyn std::fmt::Display| GifError {
            path: path.display().to_string(),
            reason: e.to_string(),
        };
        if !(fps.is_finite() && fps > 0.0) {
            return Err(err(&format!(
                "frame rate {fps}: expected a positive number"
            )));
        }
        if let Some(parent) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(parent).map_err(|e| err(&e))?;
        }
        let f = std::fs::File::create(path).map_err(|e| err(&e))?;
        let mut enc = GifEncoder::new_with_speed(BufWriter::new(f), 10);
        enc.set_repeat(Repeat::Infinite).map_err(|e| err(&e))?;
        let delay_ms = (1000.0 / fps).round().max(10.0) as u32;
        Ok(Self {
            enc,
            path: path.to_path_buf(),
            delay: image::Delay::from_numer_denom_ms(delay_ms, 1),
            frames: 0,
        })
    }

    /// Appends a frame shown for the writer's frame interval.
    pub fn push(&mut self, img: &image::RgbaImage) -> Result<(), GifError> {
        self.push_for(img, self.delay)
    }

    /// Appends a frame shown for `delay_ms` (a live recording, whose frames
    /// come when the window draws them).
    pub fn push_shown_ms(&mut self, img: &image::RgbaImage, delay_ms: u32) -> Result<(), GifError> {
        // GIF counts in hundredths of a second
        let ms = (delay_ms.div_ceil(10) * 10).max(10);
        self.push_for(img, image::Delay::from_numer_denom_ms(ms, 1))
    }

    fn push_for(&mut self, img: &image::RgbaImage, delay: image::Delay) -> Result<(), GifError> {
        let f = image::Frame::from_parts(img.clone(), 0, 0, delay);
        self.enc.encode_frame(f).map_err(|e| GifError {
            path: self.path.display().to_string(),
            reason: e.to_string(),
        })?;
        self.frames += 1;
        Ok(())
    }

    /// Frames written so far.
    pub fn frames(&self) -> usize {
        self.frames
    }

    /// The file being written.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_come_back_in_order_with_their_delay() {
        let dir = std::env::temp_dir().join(format!("beamlab-gif-{}", std::process::id()));
        let path = dir.join("t.gif");
        let mut g = GifWriter::create(&path, 20.0).unwrap();
        for k in 0..3u8 {
            let img = image::RgbaImage::from_pixel(16, 8, image::Rgba([80 * k, 0, 200, 255]));
            g.push(&img).unwrap();
        }
        assert_eq!(g.frames(), 3);
        drop(g);
        use image::AnimationDecoder as _;
        let dec = image::codecs::gif::GifDecoder::new(std::io::BufReader::new(
            std::fs::File::open(&path).unwrap(),
        ))
        .unwrap();
        let frames = dec.into_frames().collect_frames().unwrap();
        assert_eq!(frames.len(), 3);
        for (k, f) in frames.iter().enumerate() {
            let (n, d) = f.delay().numer_denom_ms();
            assert_eq!(n / d, 50, "20 frames/s is 50 ms a frame");
            let p = f.buffer().get_pixel(4, 4).0;
            assert!(
                p[0].abs_diff(80 * k as u8) <= 8 && p[2].abs_diff(200) <= 8,
                "{p:?}"
            );
        }
        assert!(GifWriter::create(&path, 0.0).is_err());
        let _ = std::fs::remove_dir_all(dir);
    }
}
