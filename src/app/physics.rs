//! The window's physics threads: one per variant of the scene being shown.
//!
//! Variant 0 is the scene itself; the compare panel adds up to three more,
//! the same scene under another shaper or controller (a shaped default
//! scene starts with the unshaped one beside it). Every command goes to all of them, so they
//! play, pause, step and scrub together.

use crate::scene::Scene;
use crate::sim::thread::{Program, SimCommand, SimThread};

/// One variant: its label (the shaper kind) and its thread.
pub(super) struct Variant {
    pub label: String,
    pub thread: SimThread,
    /// How many programs the thread was given after its first: the
    /// generation its snapshots carry once it runs the latest.
    pub generation: u64,
}

impl Variant {
    /// Whether `s` is of the latest program, published (its run has an end).
    pub fn loaded(&self, s: &crate::sim::thread::Snapshot) -> bool {
        s.generation == self.generation && s.end_s > 0.0
    }
}

/// Makes the repaint hook each new thread calls after it publishes.
pub(super) type RepaintHook = Box<dyn Fn() -> Box<dyn Fn() + Send>>;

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
    /// The hook a new thread gets.
    repaint: RepaintHook,
}

/// The colour scale a new scene starts from (strain, deflection m).
const COLOR_SCALE_START: [f64; 2] = [1e-6, 1e-4];

impl Physics {
    /// No threads yet; `repaint` makes each thread's hook (called after each
    /// publish). [`Physics::load`] gives them their programs.
    pub fn new(side_by_side: bool, repaint: impl Fn() -> Box<dyn Fn() + Send> + 'static) -> Self {
        Self {
            variants: Vec::new(),
            side_by_side,
            sent_playing: false,
            sent_speed: 1.0,
            sent_jog: None,
            color_scale: COLOR_SCALE_START,
            repaint: Box::new(repaint),
        }
    }

    /// Gives each variant its program (labelled, the scene's own first): the
    /// threads there are load theirs (`SimCommand::Load`) and restart from
    /// t = 0 as they were, playing or paused; a thread is started for a new
    /// variant and told what the others were, and one left over is stopped.
    pub fn load(&mut self, programs: Vec<(String, Program)>) {
        let keep = programs.len().min(self.variants.len());
        self.variants.truncate(programs.len());
        for (i, (label, program)) in programs.into_iter().enumerate() {
            if i < keep {
                let v = &mut self.variants[i];
                v.label = label;
                v.thread.load(program);
                v.generation += 1;
                continue;
            }
            let thread = SimThread::run(program, (self.repaint)());
            if self.sent_speed != 1.0 {
                thread.send(SimCommand::SetSpeed(self.sent_speed));
            }
            if self.sent_playing {
                thread.send(SimCommand::Play);
            }
            self.variants.push(Variant {
                label,
                thread,
                generation: 0,
            });
        }
        self.sent_jog = None;
        self.color_scale = COLOR_SCALE_START;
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
