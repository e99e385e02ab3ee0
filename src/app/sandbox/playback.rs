//! The sandbox's playback and picture: the run advanced and scrubbed, the
//! tip tapped, the hub jogged, the status lines, the 3D picture and its labels.

use std::sync::Arc;

use crate::frame::{BeamState, ColorBy, PictureExtras, color_values, picture, static_mode_shape};
use crate::scene::Scene;
use crate::sim::thread::{SimCommand, Snapshot};
use crate::ui::PlotSample;

use super::*;

/// A lesson's card whose left edge is at least this share of the view's
/// width from its left leaves the beams in the middle in sight.
const CARD_FREES_THE_MIDDLE: f32 = 0.6;

impl Sandbox {
    /// What presentation mode's readouts say: the tip now, the residual of
    /// the scene's shaper from the compare table, the shaper in use.
    pub fn readouts(&self) -> crate::ui::present::Readouts {
        let point = self.snapshot().point;
        let tip_deflection_m = if point.tip_deflection_m[0].abs() >= point.tip_deflection_m[1].abs()
        {
            point.tip_deflection_m[0]
        } else {
            point.tip_deflection_m[1]
        };
        let kind = &self.view.compare.scene_kind;
        let residual_pct = self
            .view
            .compare
            .table
            .as_ref()
            .ok()
            .and_then(|rows| rows.iter().find(|m| &m.shaper == kind))
            .map(|m| m.residual_pct)
            // the unshaped run is the 100 % the residual is measured against
            .or((kind == "none").then_some(100.0));
        // the shaper the run uses, as the scene's analysis designed it:
        // never the shaper panel's edit before it is applied
        let in_use = self.session.scene().shaper.name();
        let shaper = if in_use == "none" {
            "none (unshaped)".to_string()
        } else {
            let design = run_design(&self.session.analysis().design);
            format!(
                "{} at {}",
                in_use.to_uppercase(),
                crate::ui::shaper_panel::design_text(&design, crate::ui::shaper_panel::hz_text)
            )
        };
        crate::ui::present::Readouts {
            tip_deflection_m,
            residual_pct,
            shaper,
        }
    }

    /// The labels over the 3D view: each beam's shaper and its tip (world m),
    /// as of the last `frame`.
    pub fn beam_labels(&self) -> &[(String, glam::Vec3)] {
        &self.labels
    }

    /// Each beam's tip on screen (points), as of the last `frame`: where a
    /// step that says "watch the tip" points.
    pub fn tips_on_screen(&self) -> Vec<egui::Pos2> {
        self.labelled_tips().into_iter().map(|(_, at)| at).collect()
    }

    /// Each beam's label and its tip on screen (points), those in front of
    /// the camera.
    fn labelled_tips(&self) -> Vec<(&String, egui::Pos2)> {
        self.labels
            .iter()
            .filter_map(|(name, tip)| Some((name, self.on_screen(*tip)?)))
            .collect()
    }

    /// The 3D view's size in whole points, as the camera takes it.
    fn view_size(&self) -> (u32, u32) {
        let r = self.view3d.rect;
        (r.width().max(1.0) as u32, r.height().max(1.0) as u32)
    }

    /// Where the world point `p` (m) is drawn on screen (points), if it is
    /// in front of the camera.
    pub(super) fn on_screen(&self, p: glam::Vec3) -> Option<egui::Pos2> {
        let (w, h) = self.view_size();
        let (x, y) = self.camera.project(p, w, h)?;
        Some(self.view3d.rect.min + egui::vec2(x, y))
    }

    /// The world point (m) of the level plane at height `z_m` that the
    /// screen point `at` (points) shows, if the plane is in sight there.
    pub(super) fn on_level_plane(&self, at: egui::Pos2, z_m: f32) -> Option<glam::Vec2> {
        let (w, h) = self.view_size();
        let local = at - self.view3d.rect.min;
        self.camera.pick_plane_z(local.x, local.y, w, h, z_m)
    }

    /// The font of what is written by a beam in the 3D view: from the back
    /// row in presentation mode, a share of the screen.
    pub(super) fn label_font(&self, ctx: &egui::Context) -> egui::FontId {
        let size = if self.view.present {
            crate::ui::present::LABEL_HEIGHT * ctx.content_rect().height()
        } else {
            14.0
        };
        egui::FontId::proportional(size)
    }

    /// Names each beam by its shaper, just above its tip, when several are
    /// shown (projected onto the 3D view's rectangle, painted inside it).
    pub(super) fn label_beams(&self, ui: &egui::Ui) {
        if self.labels.len() < 2 {
            return;
        }
        let rect = self.view3d.rect;
        let painter = ui
            .ctx()
            .layer_painter(egui::LayerId::background())
            .with_clip_rect(rect);
        let font = self.label_font(ui.ctx());
        // each label above its tip, stacked where it would cover another
        let shown: Vec<(&String, std::sync::Arc<egui::Galley>, egui::Pos2)> = self
            .labelled_tips()
            .into_iter()
            .map(|(name, at)| {
                let galley =
                    painter.layout_no_wrap(name.clone(), font.clone(), egui::Color32::WHITE);
                (name, galley, at)
            })
            .collect();
        let wanted: Vec<(egui::Pos2, egui::Vec2)> =
            shown.iter().map(|(_, g, at)| (*at, g.size())).collect();
        for ((name, _, _), r) in shown
            .iter()
            .zip(crate::ui::labels::stack_labels(&wanted, rect))
        {
            painter.text(
                r.center_bottom(),
                egui::Align2::CENTER_BOTTOM,
                name,
                font.clone(),
                egui::Color32::from_gray(230),
            );
        }
    }

    /// "Tap the tip": a knock of the beam's mass × `TAP_SPEED_M_S`, along X,
    /// on every variant's run.
    pub(super) fn tap(&mut self, scene: &Scene) {
        let b = &scene.params.beam;
        let impulse = b.linear_density_kg_m * b.length_m * TAP_SPEED_M_S;
        self.physics.send(SimCommand::Tap([impulse, 0.0]));
        self.physics.sent_playing = true;
        self.view.playing = true;
        self.say(format!("tapped the tip: {:.1} mN·s", impulse * 1e3));
    }

    /// Restarts the run from rest.
    pub(super) fn reset_run(&mut self) {
        let ph = &mut self.physics;
        ph.send(SimCommand::Reset);
        ph.sent_playing = false;
        ph.sent_jog = None;
    }

    /// Scrubbing pauses playback and shows that instant (from the history).
    pub(super) fn seek(&mut self, t_s: f64) {
        self.view.playing = false;
        let ph = &mut self.physics;
        ph.send(SimCommand::Pause);
        ph.sent_playing = false;
        ph.send(SimCommand::Seek(t_s));
    }

    /// A status line that stays until the scene next changes (the lines
    /// after `status_base` are redone every frame, so a one-off message
    /// joins the base instead of flashing for one frame). A new one replaces
    /// the last of its kind (its text up to the first ':').
    pub(super) fn say(&mut self, line: String) {
        let kind = line.split(':').next().unwrap_or("").to_string();
        let base = &mut self.view.status[..self.status_base];
        if let Some(old) = base
            .iter_mut()
            .rev()
            .find(|l| l.split(':').next() == Some(&kind))
        {
            *old = line;
        } else {
            self.view.status.insert(self.status_base, line);
            self.status_base += 1;
        }
    }

    /// Sends the jog target (canvas or 3D view) when it moved.
    pub(super) fn jog(&mut self, target: Option<[f64; 2]>) {
        if let Some(t) = target
            && self.physics.sent_jog != Some(t)
        {
            self.physics.send(SimCommand::Jog(t));
            self.physics.sent_jog = Some(t);
            self.physics.sent_playing = true;
            self.view.playing = true;
        }
    }

    /// Tells the physics threads what the panels changed.
    pub(super) fn advance(&mut self) {
        let scene = self.session.scene().clone();
        let snap = self.snaps[0].clone();
        if self.hold.pulling() {
            // a held tip stops the clock: nothing to play, loop or restart
            // until it is let go
            return self.finish_advance(&scene, &snap);
        }
        let ph = &mut self.physics;
        let want = self.view.playing && !self.view.static_shape;
        let at_end = !snap.playing && snap.t_s >= snap.end_s - scene.dt_s;
        if want && at_end {
            if ph.sent_playing && !self.view.plots.looping {
                // the run reached its end and nothing asked for a loop: it
                // stays at its end, paused, until Play starts it again
                self.view.playing = false;
                ph.sent_playing = false;
                return self.finish_advance(&scene, &snap);
            }
            // looping, or Play pressed at the end: from the start again
            ph.send(SimCommand::Reset);
            ph.sent_playing = false;
            ph.sent_jog = None;
        }
        if want != ph.sent_playing {
            ph.send(if want {
                SimCommand::Play
            } else {
                SimCommand::Pause
            });
            ph.sent_playing = want;
        }
        if (self.view.speed - ph.sent_speed).abs() > 1e-12 {
            ph.send(SimCommand::SetSpeed(self.view.speed));
            ph.sent_speed = self.view.speed;
        }
        // loop over the selection on the timeline
        let [from, to] = self.view.plots.loop_s;
        if self.view.plots.looping
            && want
            && to > from + scene.dt_s
            && (snap.t_s >= to || snap.t_s + scene.dt_s < from)
        {
            ph.send(SimCommand::Seek(from));
        }
        self.finish_advance(&scene, &snap);
    }

    /// The end of every frame's `advance`: a run's failure, the plots.
    fn finish_advance(&mut self, scene: &Scene, snap: &Snapshot) {
        self.view.error = self
            .physics
            .variants
            .iter()
            .zip(&self.snaps)
            .find_map(|(v, s)| s.error.clone().map(|e| (v.label.clone(), e)))
            .map(|(label, e)| format!("{e} (variant {label})"));
        self.show_run(scene, snap);
    }

    /// The plots and the canvas from the run so far (the scene's snapshot
    /// `snap` and the variants'): at most ~8000 points a curve (the plots
    /// reduce each to its envelope at their own width).
    pub(super) fn show_run(&mut self, scene: &Scene, snap: &Snapshot) {
        let n = snap.history_points().count();
        let step = (n / 8000).max(1);
        let variants = self.physics.variants[1..]
            .iter()
            .zip(&self.snaps[1..])
            .map(|(v, s)| {
                let pts = s
                    .history_points()
                    .step_by(step)
                    .map(|p| [p.t_s, p.tip_deflection_m[0]])
                    .collect();
                (v.label.clone(), pts)
            })
            .collect();
        // the run's data, replaced each frame; the panel's own settings
        // (legends, the popped-out plot, exports, the loop) kept
        let plots = &mut self.view.plots;
        // the loop spans the whole run until the user picks a span: a
        // lesson step or an edit that lengthens the run lengthens it too
        let whole = [0.0, plots.run_s];
        if plots.loop_s == [0.0, 0.0] || plots.loop_s == whole {
            plots.loop_s = [0.0, scene.duration_s];
        }
        plots.loop_s[1] = plots.loop_s[1].min(scene.duration_s);
        plots.run_s = scene.duration_s;
        plots.samples = snap
            .history_points()
            .step_by(step)
            .map(|p| PlotSample {
                t_s: p.t_s,
                tip_deflection_m: p.tip_deflection_m,
                cmd_x_m: p.cmd_m[0],
                ref_x_m: p.ref_m[0],
                hub_x_m: p.hub_m[0],
                hub_force_x_n: p.hub_force_n[0],
            })
            .collect();
        plots.show_force = matches!(scene.params.hub.drive, crate::model::Drive::Force { .. });
        plots.t_s = snap.t_s;
        plots.duration_s = snap.end_s.max(scene.duration_s);
        plots.variants = variants;
        // the canvas: where the hub has been and is
        let hub_step = (n / 1000).max(1);
        self.view.canvas.hub_trace = snap
            .history_points()
            .step_by(hub_step)
            .map(|p| p.hub_m)
            .collect();
        self.view.canvas.hub_now = snap.point.hub_m;
    }

    /// The 3D picture of this instant: the scene's beam and the variants'.
    /// Framed anew (until the user moves the camera) in presentation mode,
    /// and beside a lesson's card that would cover the beams.
    pub fn frame(&mut self) -> crate::render::FrameData {
        let frame = self.picture();
        // presentation mode frames the beams and rails beside the readouts,
        // until the user moves the camera
        if self.camera == self.framed.1 {
            if self.view.present {
                self.fit_for_presentation(&frame);
            } else if let Some(region) = self.beside_the_card() {
                self.fit_region(&frame, region);
            }
        }
        let r = self.view3d.rect;
        let aspect = r.width().max(1.0) / r.height().max(1.0);
        self.view3d.texts = crate::render::mesh::overlay_texts(&frame, aspect);
        frame
    }

    /// Where a lesson's card leaves the beams in sight, when it would cover
    /// the middle of the view they stand in (a small window: at 1024×700
    /// it hid the tip a step says to watch): left of it, under room for the
    /// labels ([left, right, top, bottom], points from the view's corner).
    /// None where the card leaves the middle free, as in a larger window.
    fn beside_the_card(&self) -> Option<[f32; 4]> {
        let rect = self.view3d.rect;
        let (w, h) = (rect.width(), rect.height());
        let card = self.features.lessons.card_rect()?;
        let card_left = card.left() - rect.left();
        if w < 10.0 || card_left >= CARD_FREES_THE_MIDDLE * w {
            return None;
        }
        let right = card_left - 0.02 * w;
        (right >= 0.35 * w).then_some([
            0.03 * w,
            right,
            crate::ui::present::LABEL_ROOM * h,
            0.95 * h,
        ])
    }

    /// Frames the camera on `frame`'s beams and rails in the part of the
    /// view the readouts leave: right of them, under room for the labels.
    fn fit_for_presentation(&mut self, frame: &crate::render::FrameData) {
        let rect = self.view3d.rect;
        if rect.width() < 10.0 || rect.height() < 10.0 {
            return;
        }
        let (w, h) = (rect.width(), rect.height());
        let left = self
            .readout_rect
            .map_or(0.05 * w, |r| r.right() - rect.left() + 0.03 * w);
        // under the lesson's card, where it would cover the beams' tips
        let card_bottom = self
            .features
            .lessons
            .card_rect()
            .filter(|c| c.left() - rect.left() < 0.97 * w)
            .map_or(0.0, |c| c.bottom() - rect.top());
        let top = crate::ui::present::LABEL_ROOM * h + card_bottom;
        let (right, bottom) = (0.97 * w, 0.95 * h);
        if bottom - top < 0.3 * h {
            // no room under the card: frame as if it were not there
            return self.fit_region(
                frame,
                [left, right, crate::ui::present::LABEL_ROOM * h, bottom],
            );
        }
        self.fit_region(frame, [left, right, top, bottom]);
    }

    /// Frames the camera on `frame`'s beams and rails inside `region`
    /// ([left, right, top, bottom], points from the view's corner).
    fn fit_region(
        &mut self,
        frame: &crate::render::FrameData,
        [left, right, top, bottom]: [f32; 4],
    ) {
        let rect = self.view3d.rect;
        let (w, h) = (rect.width(), rect.height());
        let scene = self.session.scene();
        let points = crate::frame::framing_points(
            frame,
            scene.params.beam.length_m as f32,
            scene.params.gravity.axis_sign() as f32,
        );
        // normalised device coordinates: x right, y up, −1…1
        let (x0, x1) = (2.0 * left / w - 1.0, 2.0 * right / w - 1.0);
        let (y0, y1) = (1.0 - 2.0 * bottom / h, 1.0 - 2.0 * top / h);
        if x1 - x0 < 0.2 {
            return;
        }
        self.camera.fit(
            &points,
            w / h,
            [(x1 - x0) / 2.0, (y1 - y0) / 2.0],
            [(x0 + x1) / 2.0, (y0 + y1) / 2.0],
        );
        self.framed.1 = self.camera;
    }

    /// The picture of the runs as they now are, the beams' labels noted.
    pub(super) fn picture(&mut self) -> crate::render::FrameData {
        let scene = self.session.scene().clone();
        let scene = &*scene;
        let sign = scene.params.gravity.axis_sign();
        let color_by = self.view.color_by;
        // the picture's exaggeration is the view's (its slider), not the file's
        let exaggeration = Some(self.view.exaggeration);
        // a sealed beam's picture measures nothing
        let no_scale = self.features.challenge.is_open();
        let snap: Arc<Snapshot> = self.snapshot();
        if self.view.static_shape || snap.centerline.is_empty() {
            self.labels.clear();
            self.hold.note_beams(std::iter::empty(), 1.0, 0.0, 1.0);
            let line =
                static_mode_shape(scene.params.beam.length_m, self.view.tip_deflection_m, sign);
            let still = BeamState {
                centerline_rel: &line,
                hub_m: [0.0; 2],
            };
            let extras = PictureExtras {
                exaggeration,
                no_scale,
                ..Default::default()
            };
            return picture(scene, still, &extras);
        }
        let others: Vec<Arc<Snapshot>> = self.snaps.iter().skip(1).cloned().collect();
        let slot = usize::from(color_by == ColorBy::Deflection);
        if color_by != ColorBy::Solid {
            let now = color_values(scene, color_by, &snap.centerline)
                .iter()
                .fold(0.0f64, |m, v| m.max(v.abs()));
            self.physics.color_scale[slot] = self.physics.color_scale[slot].max(now);
        }
        let mut extras = PictureExtras {
            color_by,
            color_full_scale: self.physics.color_scale[slot],
            tip_marker: true,
            command_path_m: &self.view.canvas.planned,
            shaped_path_m: &self.view.canvas.shaped,
            exaggeration,
            no_scale,
            ..Default::default()
        };
        // a run that stopped says so on its beam, which stands where it stopped
        let named = |label: &str, s: &Snapshot| match s.error {
            Some(_) => format!("{label} (stopped at {:.2} s)", s.t_s),
            None => label.to_string(),
        };
        let mut names = vec![named(&self.physics.variants[0].label, &snap)];
        for (i, g) in others.iter().enumerate() {
            if !g.centerline.is_empty() {
                names.push(named(&self.physics.variants[i + 1].label, g));
                extras.ghosts.push((
                    BeamState {
                        centerline_rel: &g.centerline,
                        hub_m: g.point.hub_m,
                    },
                    self.physics.shift_m(scene, i + 1),
                ));
            }
        }
        let frame = picture(
            scene,
            BeamState {
                centerline_rel: &snap.centerline,
                hub_m: snap.point.hub_m,
            },
            &extras,
        );
        self.hold.note_beams(
            frame
                .beams
                .iter()
                .filter_map(|b| Some((b.hub, *b.centerline.last()?))),
            crate::frame::drawn_exaggeration(scene, exaggeration),
            scene.params.beam.length_m as f32,
            sign as f32,
        );
        // the scene's beam first, then the ghosts in the order they were given
        self.labels = frame
            .beams
            .iter()
            .zip(names)
            .filter_map(|(b, name)| b.centerline.last().map(|t| (name, *t)))
            .collect();
        frame
    }

    /// The cubic model's warning once the run's tip has gone past its range
    /// (`model::range`), for the status line; none for the other models.
    pub(super) fn range_warning(&self, snap: &Snapshot) -> Option<String> {
        let params = &self.session.scene().params;
        crate::model::range::run_warning(params, snap.history_points().map(|p| p.tip_deflection_m))
    }
}

/// The run's design points per axis, as the shaper panel's `design_text`
/// takes them: one for a common shaper (both axes alike), else each axis
/// that has one.
fn run_design(
    design: &Result<[Vec<crate::sim::command::DesignPoint>; 2], crate::sim::RunError>,
) -> Vec<crate::ui::AxisDesign> {
    let Ok(axes) = design else {
        return Vec::new();
    };
    let mut out: Vec<crate::ui::AxisDesign> = axes
        .iter()
        .zip(['x', 'y'])
        .filter(|(d, _)| !d.is_empty())
        .map(|(d, axis)| crate::ui::AxisDesign {
            axis,
            points: d.iter().map(|q| (q.freq_hz, q.damping_ratio)).collect(),
        })
        .collect();
    if out.len() == 2 && out[0].points == out[1].points {
        out.truncate(1);
    }
    out
}
