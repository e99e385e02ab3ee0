//! The window's frame rate, measured as it runs: the time between the
//! last frames egui was given (its `unstable_dt`, the wall time since the
//! frame before), kept over a second's worth of frames and averaged, for
//! the optional readout over the 3D view (F3, or the picture options'
//! checkbox). What it shows is what the window took, rendering and all.
//! `RunTime` times a whole run of the window for its closing line.

use std::collections::VecDeque;

/// Frames the mean is taken over.
const WINDOW: usize = 60;

/// The last frames' times.
#[derive(Debug, Clone, Default)]
pub struct FrameRate {
    /// The last frames' times (s), oldest first.
    times_s: VecDeque<f32>,
}

impl FrameRate {
    /// Counts a frame that came `dt_s` after the one before.
    pub fn frame(&mut self, dt_s: f32) {
        if !(dt_s.is_finite() && dt_s > 0.0) {
            return;
        }
        self.times_s.push_back(dt_s);
        if self.times_s.len() > WINDOW {
            self.times_s.pop_front();
        }
    }

    /// The mean frame time over the last frames (s), once there are any.
    pub fn mean_s(&self) -> Option<f32> {
        (!self.times_s.is_empty())
            .then(|| self.times_s.iter().sum::<f32>() / self.times_s.len() as f32)
    }

    /// The readout: frames per second and the frame time, or a wait.
    pub fn text(&self) -> String {
        match self.mean_s() {
            Some(t) => format!(
                "{:.1} frames/s ({:.1} ms a frame, mean of the last {})",
                1.0 / t,
                1e3 * t,
                self.times_s.len()
            ),
            None => "frame rate: measuring…".into(),
        }
    }

    /// Paints the readout in the top left corner of the 3D view `view`.
    pub fn ui(&self, ctx: &egui::Context, view: egui::Rect) {
        let painter = ctx
            .layer_painter(egui::LayerId::new(
                egui::Order::Foreground,
                egui::Id::unique("beamlab frame rate"),
            ))
            .with_clip_rect(view);
        let font = egui::FontId::monospace(13.0);
        let galley = painter.layout_no_wrap(self.text(), font, egui::Color32::from_gray(235));
        let at = view.min + egui::vec2(10.0, 10.0);
        let back = egui::Rect::from_min_size(at, galley.size()).expand(4.0);
        painter.rect_filled(back, 3.0, egui::Color32::from_black_alpha(170));
        painter.galley(at, galley, egui::Color32::WHITE);
    }
}

/// The frames a window drew since its third, when start-up is over, and
/// when that was: its mean frame time for the closing line (what
/// `benches/window.sh` reads).
#[derive(Debug, Clone, Default)]
pub struct RunTime {
    from: Option<std::time::Instant>,
    frames: u64,
}

/// The frames a run's timing leaves out: the first two take start-up.
const START_UP_FRAMES: u64 = 2;

impl RunTime {
    /// Counts the window's frame number `n` (from 1), drawn just now.
    pub fn frame(&mut self, n: u64) {
        if n == START_UP_FRAMES {
            self.from = Some(std::time::Instant::now());
        } else if self.from.is_some() {
            self.frames += 1;
        }
    }

    /// "; 36.1 ms a frame (27.7 frames/s) over the last 239", or nothing
    /// before a frame was timed.
    pub fn summary(&self) -> String {
        match self.from {
            Some(from) if self.frames > 0 => {
                let ms = 1e3 * from.elapsed().as_secs_f64() / self.frames as f64;
                format!(
                    "; {ms:.1} ms a frame ({:.1} frames/s) over the last {}",
                    1e3 / ms,
                    self.frames
                )
            }
            _ => String::new(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_mean_is_over_the_last_frames_and_bad_times_are_not_counted() {
        let mut r = FrameRate::default();
        assert_eq!(r.mean_s(), None);
        for _ in 0..100 {
            r.frame(0.1);
        }
        for _ in 0..WINDOW {
            r.frame(0.04);
        }
        r.frame(f32::NAN);
        r.frame(0.0);
        assert!((r.mean_s().unwrap() - 0.04).abs() < 1e-6);
        assert!(
            r.text().starts_with("25.0 frames/s (40.0 ms a frame"),
            "{}",
            r.text()
        );
    }
}
