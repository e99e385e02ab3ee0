//! The help window (F1): "start here" (three things to try), the lessons
//! (a click opens one), the docs to read next, and the keys and the mouse.

use super::action::Action;
use super::lesson_card;

/// Three things a newcomer can try in the first minutes (F1's "start here").
pub const START_HERE: [&str; 3] = [
    "Press Space to play the move: the unshaped beam (its label \"none\") rings; the shaped one stops. The 'residual' readout in the view's corner says how much is left, as % of unshaped.",
    "Press 1, 2, 3 and 4 to switch the shaper (none, ZV, ZVD, EI) and watch the 'delay' and the sensitivity curve in the Shaper panel change.",
    "Drag the mistune slider under the Shaper panel to ±10 %: the beam is no longer the one the shaper was designed for. Which shaper still stops it?",
];

/// The docs a newcomer reads next, in the repository (and on its site).
pub const DOCS: [(&str, &str); 4] = [
    (
        "docs/guide/getting-started.md",
        "the first hour, step by step",
    ),
    ("docs/guide/sandbox-tour.md", "every panel of this window"),
    (
        "docs/guide/teaching.md",
        "lessons, presentation mode, writing your own",
    ),
    (
        "docs/guide/cli-reference.md",
        "the commands (also: beamlab help)",
    ),
];

/// The help window's id (where its area is kept).
pub const HELP_WINDOW: &str = "beamlab help";

/// The help window (F1): where to start, the lessons (a click opens one),
/// the docs, and what the keys and the mouse do.
pub fn help_ui(
    ctx: &egui::Context,
    open: &mut bool,
    lessons: &lesson_card::LessonView,
    out: &mut Vec<Action>,
) {
    // inside any window from 1024×700 up: no taller than the screen less
    // a margin, its contents scrolled (the wheel scrolls them)
    let screen = ctx.content_rect();
    egui::Window::new("Help")
        .id(egui::Id::unique(HELP_WINDOW))
        .constrain_to(super::banner_room::below_banner(ctx))
        .open(open)
        .collapsible(false)
        .resizable(false)
        .default_width(520.0)
        .max_width((screen.width() - 40.0).max(300.0))
        .max_height((screen.height() - 60.0).max(200.0))
        .vscroll(true)
        .anchor(egui::Align2::CENTER_CENTER, [0.0, 0.0])
        .show(ctx, |ui| {
            ui.heading("Start here");
            for (k, line) in START_HERE.iter().enumerate() {
                ui.label(format!("{}. {line}", k + 1));
            }
            ui.separator();
            ui.strong("Lessons: a teacher's steps, each with what to watch");
            for (title, path) in &lessons.available {
                if ui.link(title).clicked() {
                    out.push(Action::Lesson(lesson_card::LessonRequest::Open(
                        path.clone(),
                    )));
                }
            }
            ui.separator();
            ui.strong("Read next");
            for (path, what) in DOCS {
                ui.horizontal(|ui| {
                    ui.monospace(path);
                    ui.label(what);
                });
            }
            ui.separator();
            egui::CollapsingHeader::new("Keys and mouse")
                .default_open(false)
                .show(ui, |ui| {
                    egui::Grid::new("keys").striped(true).show(ui, |ui| {
                        for (k, what) in [
                            ("Space", "play / pause"),
                            ("Right arrow", "step forward 10 ms"),
                            ("Left arrow", "step back 10 ms (from the history)"),
                            ("- / =", "slower / faster (1/128× to 4×)"),
                            ("R", "restart the run"),
                            ("1 / 2 / 3 / 4", "shaper: none / ZV / ZVD / EI"),
                            ("F1", "this help"),
                            ("F3", "the window's frame rate, over the 3D view"),
                            ("F11", "presentation mode (full screen, large readouts)"),
                            ("F12", "screenshot of the window (beamlab-screenshot-N.png)"),
                            ("left drag", "orbit the camera"),
                            ("right drag", "pan"),
                            ("wheel", "zoom"),
                            ("timeline", "scrub through the run"),
                            ("sensitivity plot", "drag to move the design frequency"),
                            (
                                "Shift + left drag",
                                "grab the hub in the 3D view (live jog)",
                            ),
                            (
                                "Ctrl + left drag from a tip",
                                "pull the beam's tip aside (its deflection and force shown); let go and it rings",
                            ),
                            (
                                "Ctrl+Z / Ctrl+Shift+Z",
                                "undo / redo any change of the scene (over the path canvas: its path)",
                            ),
                            ("canvas: draw", "press and drag a path for the hub"),
                            (
                                "canvas: waypoints",
                                "click to add, drag to move, right-click to delete",
                            ),
                            ("canvas: jog", "drag the hub itself; the shaper acts live"),
                            (
                                "fields",
                                "type a value, Enter applies it (a dragged Shaper value waits for \"Apply to the run\")",
                            ),
                        ] {
                            ui.monospace(k);
                            ui.label(what);
                            ui.end_row();
                        }
                    });
                });
        });
}
