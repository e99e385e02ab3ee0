//! The 3D view's pointer on the scene: the Shift+drag jog of the hub, and
//! plucking with the mouse. A Ctrl+drag that starts on a beam's tip pulls
//! it aside: the pointer is read on the level plane through the straight
//! beam's tip, less the drawn exaggeration, and every variant's beam is
//! held at that deflection (`SimCommand::Pull`, the static shape of a dead
//! tip load: the elastica on the exact beam), with the clock stopped. The
//! deflection and force painted beside the tip are the ones the physics
//! thread holds. Letting go rings it (`SimCommand::Release`).

use super::Sandbox;
use crate::app::pointer::{Grip, pull_words};
use crate::sim::thread::SimCommand;
use crate::ui::view3d::PointerInput;

/// How near a beam's tip on screen (points) a pull must start.
const GRAB_RADIUS_PT: f32 = 40.0;
/// The share of the model's reach a pull stops at, so that the last
/// pointer move past it still holds (`BeamModel::pull_reach_m`).
const REACH_SHARE: f64 = 0.999;

impl Sandbox {
    /// Whether a beam's tip is held aside by the pointer.
    pub fn pulling(&self) -> bool {
        self.hold.pulling()
    }

    /// What the pointer asked this frame in the 3D view.
    pub(super) fn pointer(&mut self, input: PointerInput) {
        match input {
            PointerInput::None => {}
            PointerInput::JogTo(p) => self.hold.jog_m = Some(p),
            PointerInput::JogReleased => self.hold.jog_m = None,
            PointerInput::Pull { from, at } => self.pull(from, at),
            PointerInput::PullReleased => self.let_go(),
        }
    }

    /// A Ctrl+drag from `from`, now at `at` (screen points).
    fn pull(&mut self, from: egui::Pos2, at: egui::Pos2) {
        if self.hold.pulling.is_none() {
            if self.hold.missed {
                return;
            }
            if self.features.challenge.is_open() {
                // the challenge's panel stands where the status lines do
                self.hold.missed = true;
                self.view.notice = Some(crate::ui::Notice::problem(
                    "pluck: not on a sealed beam (the pull's force would give it away); use Tap",
                ));
                return;
            }
            let near = self
                .hold
                .grips
                .iter()
                .filter_map(|g| Some((g, self.on_screen(g.tip)?.distance(from))))
                .filter(|(_, d)| *d <= GRAB_RADIUS_PT)
                .min_by(|a, b| a.1.total_cmp(&b.1))
                .map(|(g, _)| *g);
            match near {
                Some(g) => self.hold.pulling = Some(g),
                None => {
                    self.hold.missed = true;
                    return self.say(
                        "pluck: start the Ctrl+drag on a beam's tip (the ball at its end)".into(),
                    );
                }
            }
        }
        let Some(g) = self.hold.pulling else { return };
        let Some(deflection_m) = self.pointer_deflection(&g, at) else {
            return;
        };
        if self.hold.sent_m != Some(deflection_m) {
            self.physics.send(SimCommand::Pull(deflection_m));
            self.hold.sent_m = Some(deflection_m);
        }
    }

    /// The deflection (m, X and Y from the hub's axis) the pointer at `at`
    /// asks of grip `g`'s beam, within what the model holds.
    fn pointer_deflection(&self, g: &Grip, at: egui::Pos2) -> Option<[f64; 2]> {
        let on_plane = self.on_level_plane(at, g.straight_tip_z_m)?;
        let scene = self.session.scene();
        let ex = f64::from(g.exaggeration.max(1e-6));
        let mut d = [
            f64::from(on_plane.x - g.root.x) / ex,
            f64::from(on_plane.y - g.root.y) / ex,
        ];
        if !scene.params.kind.has_y() {
            d[1] = 0.0;
        }
        let (reach_of_l, _) = crate::model::range::pull_reach_of_l(&scene.params);
        let reach_m = REACH_SHARE * reach_of_l * scene.params.beam.length_m;
        let across = d[0].hypot(d[1]);
        if across > reach_m {
            d = d.map(|x| x * reach_m / across);
        }
        d.iter().all(|x| x.is_finite()).then_some(d)
    }

    /// The drag ended: a held tip is let go and rings.
    fn let_go(&mut self) {
        self.hold.missed = false;
        self.hold.sent_m = None;
        if self.hold.pulling.take().is_none() {
            return;
        }
        self.physics.send(SimCommand::Release);
        self.physics.sent_playing = true;
        self.view.playing = true;
        let held = self.snaps.first().and_then(|s| s.pull);
        if let Some(p) = held {
            self.say(format!("plucked: let go, {}", pull_words(&p)));
        }
    }

    /// The held pull's deflection and force beside its tip, and a refusal
    /// in orange under it.
    pub(super) fn paint_pull(&self, ui: &egui::Ui) {
        let (Some(g), Some(snap)) = (self.hold.pulling, self.snaps.first()) else {
            return;
        };
        let rect = self.view3d.rect;
        let Some(tip) = self.on_screen(g.tip) else {
            return;
        };
        let painter = ui
            .ctx()
            .layer_painter(egui::LayerId::new(
                egui::Order::Foreground,
                egui::Id::unique("beamlab pull"),
            ))
            .with_clip_rect(rect);
        let font = self.label_font(ui.ctx());
        let at = tip + egui::vec2(14.0, 0.0);
        let mut lines = Vec::new();
        if let Some(p) = &snap.pull {
            lines.push((pull_words(p), egui::Color32::from_gray(235)));
        }
        if let Some(why) = &snap.pull_refused {
            lines.push((why.clone(), egui::Color32::from_rgb(255, 170, 60)));
        }
        let mut top = at.y;
        for (text, color) in lines {
            let galley = painter.layout(text, font.clone(), color, 0.45 * rect.width());
            let place = egui::pos2(at.x.min(rect.max.x - galley.size().x - 6.0), top);
            let back = egui::Rect::from_min_size(place, galley.size()).expand(4.0);
            painter.rect_filled(back, 3.0, egui::Color32::from_black_alpha(170));
            top = back.max.y + 2.0;
            painter.galley(place, galley, color);
        }
    }
}
