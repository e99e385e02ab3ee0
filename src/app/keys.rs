//! The sandbox's keyboard, read from egui's input each frame (so a kittest
//! harness drives it exactly as a window does), unless a text field has the
//! keyboard:
//!
//! - Space plays or pauses, R resets, = and - double or halve the speed;
//! - → steps 10 physics steps, ← steps back 10 ms (in a lesson: its next
//!   and previous steps);
//! - 1 to 4 switch the shaper to none, ZV, ZVD, EI (designed as the panel's
//!   auto settings say);
//! - F1 opens the help, F3 shows or hides the frame rate, F11 enters or
//!   leaves presentation mode, F12 writes
//!   a screenshot of the window (beamlab-screenshot-N.png);
//! - Ctrl+Z takes back the last scene change (an edit, a shaper key, a
//!   scene opened or reset to its preset, a lesson's step), Ctrl+Shift+Z
//!   or Ctrl+Y makes it again (over the path canvas: the path's own).

use super::sandbox::Sandbox;
use crate::sim::thread::SimCommand;
use crate::ui::action::Action;

/// The shapers the number keys choose, in order.
pub const SHAPER_KEYS: [(egui::Key, &str); 4] = [
    (egui::Key::Num1, "none"),
    (egui::Key::Num2, "zv"),
    (egui::Key::Num3, "zvd"),
    (egui::Key::Num4, "ei"),
];

impl Sandbox {
    /// Applies this frame's key presses.
    pub(super) fn keyboard(&mut self, ctx: &egui::Context) {
        if ctx.egui_wants_keyboard_input() {
            return;
        }
        let pressed = |k: egui::Key| ctx.input(|i| i.key_pressed(k) && !i.modifiers.command);
        let view = &mut self.view;
        // Ctrl+Z and Ctrl+Shift+Z (or Ctrl+Y) take back and make again any
        // scene change; over the path canvas, its own path's steps
        let (undo, redo) = ctx.input(|i| {
            let (cmd, z) = (i.modifiers.command, i.key_pressed(egui::Key::Z));
            (
                cmd && z && !i.modifiers.shift,
                cmd && ((z && i.modifiers.shift) || i.key_pressed(egui::Key::Y)),
            )
        });
        if !(view.canvas.open && view.canvas.hovered) {
            if undo {
                view.ask(Action::UndoScene);
            }
            if redo {
                view.ask(Action::RedoScene);
            }
        }
        let lessons = &self.features.lessons.view;
        if pressed(egui::Key::Space) {
            view.playing = !view.playing;
        }
        if pressed(egui::Key::R) {
            view.ask(Action::Reset);
        }
        if pressed(egui::Key::F1) {
            view.help_open = !view.help_open;
        }
        if pressed(egui::Key::F3) {
            view.show_frame_rate = !view.show_frame_rate;
        }
        if pressed(egui::Key::F11) {
            view.present = !view.present;
        }
        if pressed(egui::Key::F12) {
            view.ask(Action::Screenshot);
        }
        if pressed(egui::Key::Equals) || pressed(egui::Key::Plus) {
            view.speed = (view.speed * 2.0).min(4.0);
        }
        if pressed(egui::Key::Minus) {
            view.speed = (view.speed / 2.0).max(1.0 / 128.0);
        }
        for (key, kind) in SHAPER_KEYS {
            if pressed(key) {
                view.shaper.kind = kind.to_string();
                view.ask(Action::ShaperEdited);
                view.ask(Action::ApplyShaper);
            }
        }
        // in a lesson the arrows walk its steps; else they step the run
        if lessons.active() {
            if pressed(egui::Key::ArrowRight)
                && let Some(a) = lessons.go_by(1)
            {
                view.ask(a);
            }
            if pressed(egui::Key::ArrowLeft)
                && let Some(a) = lessons.go_by(-1)
            {
                view.ask(a);
            }
            return;
        }
        if pressed(egui::Key::ArrowRight) {
            view.playing = false;
            self.physics.sent_playing = false;
            self.physics.send(SimCommand::Step(10));
        }
        if pressed(egui::Key::ArrowLeft) {
            view.playing = false;
            self.physics.sent_playing = false;
            let t = self.physics.main().snapshot().t_s;
            self.physics.send(SimCommand::Seek((t - 0.01).max(0.0)));
        }
    }
}
