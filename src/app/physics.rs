//! The window's physics threads: one per variant of the scene being shown.
//!
//! Variant 0 is the scene itself; the compare panel adds up to three more,
//! the same scene under another shaper or controller (a shaped default
//! scene starts with the unshaped one beside it). Every command goes to all of them, so they
//! play, pause, step and scrub together.

use crate::scene::Scene;
use crate::sim::thread::{SimCommand, SimThread};

/// One variant: its label (the shaper kind) and its thread.
pub(super) struct Variant {
    pub label: String,
    pub thread: SimThread,
}

/// The threads and what the window last told them.
pub(super) struct Physics {
    /// Variant 0 is the scene itself.
    pub variants: Vec<Variant>,
    /// Draw the variants side by side, else overlaid.
    pub side_by_side: bool,
    pub sent_playing: bool,
    pub sent_speed: f64,
    /// The last jog target sent, so a still pointer sends nothing.
    pub sent_jog: Option<[f64; 2]>,
    /// Largest |strain| and |deflection| seen so far: the colour scale grows, never jumps down.
    pub color_scale: [f64; 2],
}

impl Physics {
    /// Starts a thread for each variant (labelled scenes, the scene's own
    /// first); `repaint` is called after each publish.
    pub fn start(
        variants: Vec<(String, Scene)>,
        side_by_side: bool,
        repaint: impl Fn() -> Box<dyn Fn() + Send>,
    ) -> Self {
        let variants = variants
            .into_iter()
            .map(|(label, s)| Variant {
                label,
                thread: SimThread::spawn(s, repaint()),
            })
            .collect();
        Self {
            variants,
            side_by_side,
            sent_playing: false,
            sent_speed: 1.0,
            sent_jog: None,
            color_scale: [1e-6, 1e-4],
        }
    }

    /// The scene's own thread.
    pub fn main(&self) -> &SimThread {
        &self.variants[0].thread
    }

    /// Sends a command to every variant.
    pub fn send(&self, c: SimCommand) {
        for v in &self.variants {
            v.thread.send(c.clone());
        }
    }

    /// Where variant `i`'s hub is drawn relative to the scene's (m).
    pub fn shift_m(&self, scene: &Scene, i: usize) -> [f64; 2] {
        if !self.side_by_side {
            return [0.0; 2];
        }
        let base = crate::frame::side_by_side_step(scene);
        [base[0] * i as f64, base[1] * i as f64]
    }
}
