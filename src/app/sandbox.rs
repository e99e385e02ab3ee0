//! The sandbox without its window: the panels' state, the physics threads,
//! the scene document and everything that happens between frames. The
//! window (`app`) owns one and draws its picture and panels; the UI tests
//! drive one through egui_kittest with no window or GPU at all.

use std::path::PathBuf;
use std::sync::Arc;

use crate::frame::{
    BeamState, ColorBy, PictureExtras, color_values, frame_data, picture, scene_camera,
    static_mode_shape,
};
use crate::model::frequencies::natural_modes;
use crate::render::Camera;
use crate::scene::Scene;
use crate::scene::edit::{Edit, EditError, SceneDoc};
use crate::sim::thread::{SimCommand, Snapshot};
use crate::ui::view3d::JogInput;
use crate::ui::{PlotSample, ViewState, banner_ui, canvas_ui, help_ui, plots_ui, side_panel_ui};

use super::panels::*;
use super::physics::Physics;

/// The tip speed a "tap the tip" gives the beam's own mass (m/s): a knock
/// that shows on any beam.
const TAP_SPEED_M_S: f64 = 0.25;

/// The UI scale of presentation mode.
pub const PRESENT_ZOOM: f32 = 1.5;

/// The sandbox's state between frames.
pub struct Sandbox {
    /// What the panels show and ask.
    pub view: ViewState,
    /// The physics threads, one per variant.
    pub(super) physics: Physics,
    /// The scene's text, edited by the panels.
    pub doc: SceneDoc,
    /// Earlier texts of the scene, for "undo the last change".
    scene_undo: Vec<String>,
    /// The 3D view's camera.
    pub camera: Camera,
    /// egui's context, for the physics threads' repaint requests.
    ctx: egui::Context,
    /// The jog target picked in the 3D view (m), while the hub is dragged there.
    pub view_jog: Option<[f64; 2]>,
    /// A new window title, when the scene changed.
    pub title: Option<String>,
    /// Status lines that describe the scene (its modes); the rest are redone each frame.
    status_base: usize,
    /// The user chose to quit (after saving, or without): the window closes.
    pub quit: bool,
    /// Where each variant's beam tip is in the world (m) and its shaper, for
    /// the labels drawn over the 3D view when there are several.
    labels: Vec<(String, glam::Vec3)>,
    /// The open lesson, if any.
    lesson: Option<crate::scene::lesson::Lesson>,
    /// The 3D view: where it is on screen, its texture and overlay text.
    pub view3d: crate::ui::view3d::View3d,
    /// The Explore window's computation.
    pub(super) explore_work: super::explore::ExploreWork,
}

impl Sandbox {
    /// A sandbox on `scene` (the text of `doc`); `scene_path` is what "reset
    /// to preset" opens.
    pub fn new(
        doc: SceneDoc,
        scene: &Scene,
        ctx: egui::Context,
        scene_path: Option<PathBuf>,
    ) -> Self {
        let mut view = ViewState::new(scene.view.exaggeration);
        view.compare = default_compare(scene);
        let variants = variant_scenes(scene, &doc, &view.compare.specs())
            .unwrap_or_else(|_| vec![(scene.shaper.name(), scene.clone())]);
        let physics = Physics::start(variants, view.compare.side_by_side, repaint_with(&ctx));
        let mut sb = Self {
            view,
            physics,
            doc,
            scene_undo: Vec::new(),
            camera: scene_camera(scene),
            ctx,
            view_jog: None,
            title: None,
            status_base: 0,
            quit: false,
            labels: Vec::new(),
            lesson: None,
            view3d: Default::default(),
            explore_work: Default::default(),
        };
        sb.view.scene_path = scene_path;
        sb.view.presets = scene_presets();
        sb.view.lesson.available = lesson_list();
        sb.view.scene.file_path = sb
            .doc
            .path
            .as_ref()
            .map(|p| p.display().to_string())
            .unwrap_or_else(|| "my-scene.toml".into());
        sb.sync_panels(scene);
        sb.view.canvas.fit_view();
        sb.view.compare.table = sb.compare_variants(scene).1;
        sb
    }

    /// The window is being closed: true if it may close now; with unsaved
    /// edits, false, and the sandbox asks whether to save them first.
    pub fn request_close(&mut self) -> bool {
        if self.doc.modified && !self.quit {
            self.view.close_prompt = true;
            false
        } else {
            true
        }
    }

    /// The answer to "save the edits before quitting?".
    fn close_answer(&mut self) {
        match self.view.close_answer.take() {
            Some(crate::ui::CloseAnswer::Save) => {
                self.view.scene.save_request =
                    Some(PathBuf::from(self.view.scene.file_path.trim()));
                self.save();
                // quit only once the edits are on disk; a failed save says why and stays
                if !self.doc.modified {
                    self.quit = true;
                }
                self.view.close_prompt = self.view.scene.confirm_overwrite.is_some() || !self.quit;
            }
            Some(crate::ui::CloseAnswer::Discard) => self.quit = true,
            Some(crate::ui::CloseAnswer::Cancel) => self.view.close_prompt = false,
            None => {}
        }
    }

    /// The scene's own physics thread's latest snapshot.
    pub fn snapshot(&self) -> Arc<Snapshot> {
        self.physics.main().snapshot()
    }

    /// The latest snapshot of every variant, the scene's first, with its label.
    pub fn variant_snapshots(&self) -> Vec<(String, Arc<Snapshot>)> {
        self.physics
            .variants
            .iter()
            .map(|v| (v.label.clone(), v.thread.snapshot()))
            .collect()
    }

    /// Everything between two frames: the panels' requests applied, the
    /// physics told, the status lines written.
    pub fn update(&mut self, scene: &mut Scene) {
        self.open_scene(scene);
        self.lessons(scene);
        self.undo_scene(scene);
        self.scene_requests(scene);
        self.canvas_commit(scene);
        self.save();
        self.close_answer();
        self.identification(scene);
        self.shaper_panel(scene);
        self.explore(scene, false);
        let target = self.view.canvas.jog_target.or(self.view_jog);
        self.jog(target);
        self.tap(scene);
        self.advance(scene);
        {
            let snap = self.physics.main().snapshot();
            self.view.status.truncate(self.status_base);
            self.view.status.push(format!("t = {:7.3} s", snap.t_s));
            self.view.status.push(format!(
                "tip = {:+8.3} mm",
                snap.point.tip_deflection_m[0] * 1e3
            ));
            for (i, v) in self.physics.variants.iter().enumerate().skip(1) {
                let gs = v.thread.snapshot();
                self.view.status.push(format!(
                    "beam {} ({}) tip = {:+8.3} mm",
                    i + 1,
                    v.label,
                    gs.point.tip_deflection_m[0] * 1e3
                ));
            }
            if let Some(t) = snap.jog_target_m {
                self.view
                    .status
                    .push(format!("jogging to ({:+.3}, {:+.3}) m", t[0], t[1]));
            }
        }
        if let Some(p) = self.view.camera_request.take() {
            self.camera = Camera::preset(
                p,
                scene.params.beam.length_m as f32,
                scene.params.gravity.axis_sign() as f32,
            );
        }
    }

    /// All the panels (side panel, banner, plots, canvas, help).
    pub fn ui(&mut self, ui: &mut egui::Ui, scene_name: &str) {
        let ctx = ui.ctx().clone();
        self.keyboard(&ctx);
        // presentation mode: a larger scale, the panels away, the readouts
        let zoom = if self.view.present { PRESENT_ZOOM } else { 1.0 };
        if ctx.zoom_factor() != zoom {
            ctx.set_zoom_factor(zoom);
        }
        let readouts = self.readouts();
        let view = &mut self.view;
        help_ui(&ctx, &mut view.help_open);
        banner_ui(ui, view);
        if view.present {
            crate::ui::present::present_ui(&ctx, &readouts);
        } else {
            side_panel_ui(ui, view, scene_name);
            if let Some(t) = plots_ui(ui, &mut view.plots) {
                view.seek_request = Some(t);
            }
            canvas_ui(&ctx, &mut view.canvas);
            crate::ui::explore_panel::explore_ui(&ctx, &mut view.explore);
        }
        crate::ui::lesson_card::lesson_card_ui(&ctx, &mut view.lesson, self.view3d.rect);
        crate::ui::close_prompt_ui(&ctx, view);
        // last: the central panel takes what the other panels left
        match crate::ui::view3d::view3d_ui(ui, &mut self.view3d, &mut self.camera) {
            JogInput::None => {}
            JogInput::To(p) => self.view_jog = Some(p),
            JogInput::Released => self.view_jog = None,
        }
        self.label_beams(ui);
    }

    /// What presentation mode's readouts say: the tip now, the residual of
    /// the scene's shaper from the compare table, the shaper in use.
    pub fn readouts(&self) -> crate::ui::present::Readouts {
        let point = self.physics.main().snapshot().point;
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
            .map(|m| m.residual_pct);
        let s = &self.view.shaper;
        let shaper = if s.kind == "none" {
            "none (unshaped)".to_string()
        } else {
            format!(
                "{} at {}",
                s.kind.to_uppercase(),
                crate::ui::shaper_panel::design_text(
                    &s.info.design,
                    crate::ui::shaper_panel::hz_text
                )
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

    /// Names each beam by its shaper, just above its tip, when several are
    /// shown (projected onto the 3D view's rectangle, painted inside it).
    fn label_beams(&self, ui: &egui::Ui) {
        if self.labels.len() < 2 {
            return;
        }
        let rect = self.view3d.rect;
        let (w, h) = (rect.width().max(1.0) as u32, rect.height().max(1.0) as u32);
        let painter = ui
            .ctx()
            .layer_painter(egui::LayerId::background())
            .with_clip_rect(rect);
        let font = egui::FontId::proportional(14.0);
        // each label above its tip, stacked where it would cover another
        let shown: Vec<(&String, std::sync::Arc<egui::Galley>, egui::Pos2)> = self
            .labels
            .iter()
            .filter_map(|(name, world)| {
                let (x, y) = self.camera.project(*world, w, h)?;
                let galley =
                    painter.layout_no_wrap(name.clone(), font.clone(), egui::Color32::WHITE);
                Some((name, galley, rect.min + egui::vec2(x, y)))
            })
            .collect();
        let wanted: Vec<(egui::Pos2, egui::Vec2)> =
            shown.iter().map(|(_, g, at)| (*at, g.size())).collect();
        for ((name, _, _), r) in shown.iter().zip(crate::ui::labels::stack_labels(&wanted)) {
            painter.text(
                r.center_bottom(),
                egui::Align2::CENTER_BOTTOM,
                name,
                font.clone(),
                egui::Color32::from_gray(230),
            );
        }
    }

    /// Starts the physics again for the scene and the compare panel's variants.
    fn restart(&mut self, scene: &Scene) {
        // variant 0 is the scene itself, under whatever shaper and
        // controller it now has
        let c = &mut self.view.compare;
        c.scene_kind = scene.shaper.name();
        c.scene_controller = scene_controller(scene);
        if c.scene_controller.is_none() {
            // a controller variant needs a servo to switch
            c.extra.iter_mut().for_each(|v| v.controller = None);
        }
        let (variants, table) = self.compare_variants(scene);
        self.physics = Physics::start(
            variants,
            self.view.compare.side_by_side,
            repaint_with(&self.ctx),
        );
        self.view.compare.table = table;
    }

    /// The compare panel's variants as scenes (the scene alone when one
    /// cannot be made), and the table: one row per variant (none for one),
    /// or why a variant could not be made.
    fn compare_variants(&self, scene: &Scene) -> (Vec<(String, Scene)>, CompareTable) {
        match variant_scenes(scene, &self.doc, &self.view.compare.specs()) {
            Err(e) => (vec![(scene.shaper.name(), scene.clone())], Err(e)),
            Ok(v) if v.len() > 1 => {
                let table = variant_rows(scene, &v);
                (v, table)
            }
            Ok(v) => (v, Ok(Vec::new())),
        }
    }

    /// Makes every panel show the scene as it now is.
    fn sync_panels(&mut self, scene: &Scene) {
        use crate::motion::MotionSpec;
        self.view.status = mode_lines(scene);
        self.view.status.extend(
            crate::sim::command::scene_warnings(scene)
                .into_iter()
                .map(|w| format!("warning: {w}")),
        );
        self.status_base = self.view.status.len();
        self.view.shaper = panel_from_scene(scene);
        self.view.scene.refresh(scene_values(scene, &self.doc));
        self.view.scene.modes = mode_rows(scene);
        self.view.scene.pole_map = pole_map(scene);
        self.view.scene.modified = self.doc.modified;
        match &scene.motion {
            MotionSpec::Path { points_m, .. } => {
                self.view.canvas.show_scene_path("path", points_m.clone())
            }
            MotionSpec::Drawn { points_m, .. } => {
                self.view.canvas.show_scene_path("drawn", points_m.clone())
            }
            _ => {}
        }
        let (planned, shaped) = command_paths(scene);
        self.view.canvas.planned = planned;
        self.view.canvas.shaped = shaped;
        self.view.can_undo_scene = !self.scene_undo.is_empty();
    }

    /// Applies edits to the scene if they make a valid one: the run restarts
    /// with the trajectory kept, and a motion longer than the run lengthens it.
    fn apply_edits(&mut self, scene: &mut Scene, edits: &[Edit]) -> Result<(), EditError> {
        let before = self.doc.text().to_string();
        let mut new = self.doc.apply(edits)?;
        if edits.iter().any(|e| e.key().starts_with("motion"))
            && let Some(d) = duration_for(&new)
            && let Ok(longer) = self.doc.apply(&[Edit::set("sim.duration", format!("{d}"))])
        {
            new = longer;
        }
        self.scene_undo.push(before);
        *scene = new;
        self.restart(scene);
        self.sync_panels(scene);
        Ok(())
    }

    /// The beam, hub and motion panels' requests; a refusal is shown at its key.
    fn scene_requests(&mut self, scene: &mut Scene) {
        for batch in std::mem::take(&mut self.view.scene.requests) {
            let first = batch
                .first()
                .map(|e| e.key().to_string())
                .unwrap_or_default();
            match self.apply_edits(scene, &batch) {
                Ok(()) => {
                    for e in &batch {
                        self.view.scene.errors.remove(e.key());
                    }
                    self.view.scene.refresh(scene_values(scene, &self.doc));
                }
                Err(e) => {
                    let msg = if e.key == first {
                        e.message.clone()
                    } else {
                        e.to_string()
                    };
                    self.view.scene.errors.insert(first, msg);
                }
            }
        }
    }

    /// A path finished on the canvas becomes the scene's motion.
    fn canvas_commit(&mut self, scene: &mut Scene) {
        let Some((kind, points)) = self.view.canvas.commit.take() else {
            return;
        };
        // no path (cleared, or undone back to before the first one): the hub holds
        let edits = if points.is_empty() {
            vec![Edit::remove("motion"), Edit::set("motion.kind", "hold")]
        } else {
            path_edits(scene, &self.doc, &kind, &points)
        };
        match self.apply_edits(scene, &edits) {
            Ok(()) => self.view.canvas.error = None,
            Err(e) => self.view.canvas.error = Some(e.to_string()),
        }
    }

    /// "Tap the tip": a knock of the beam's mass × `TAP_SPEED_M_S`, along X,
    /// on every variant's run.
    fn tap(&mut self, scene: &Scene) {
        if std::mem::take(&mut self.view.tap_request) {
            let b = &scene.params.beam;
            let impulse = b.linear_density_kg_m * b.length_m * TAP_SPEED_M_S;
            self.physics.send(SimCommand::Tap([impulse, 0.0]));
            self.physics.sent_playing = true;
            self.view.playing = true;
            self.say(format!("tapped the tip: {:.1} mN·s", impulse * 1e3));
        }
    }

    /// A status line that stays until the scene next changes (the lines
    /// after `status_base` are redone every frame, so a one-off message
    /// joins the base instead of flashing for one frame). A new one replaces
    /// the last of its kind (its text up to the first ':').
    fn say(&mut self, line: String) {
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
    fn jog(&mut self, target: Option<[f64; 2]>) {
        if let Some(t) = target
            && self.physics.sent_jog != Some(t)
        {
            self.physics.send(SimCommand::Jog(t));
            self.physics.sent_jog = Some(t);
            self.physics.sent_playing = true;
            self.view.playing = true;
        }
    }

    /// Saves the scene where the file field says; an existing other file is
    /// only replaced after the user says so, and a failed save changes nothing.
    fn save(&mut self) {
        let Some(path) = self.view.scene.save_request.take() else {
            return;
        };
        let own = self.doc.path.as_ref() == Some(&path);
        let confirmed = self.view.scene.overwrite_ok.as_ref() == Some(&path);
        if path.exists() && !own && !confirmed {
            self.view.scene.confirm_overwrite = Some(path);
            return;
        }
        match self.doc.save(&path) {
            Ok(()) => {
                self.view.scene.message = Some(format!("saved to {}", path.display()));
                self.view.scene.modified = false;
                self.view.scene_path = Some(path);
            }
            Err(e) => {
                self.view.scene.message = Some(format!("not saved ({}): {e}", path.display()))
            }
        }
        self.view.scene.overwrite_ok = None;
    }

    /// Takes back the last scene change.
    fn undo_scene(&mut self, scene: &mut Scene) {
        if !std::mem::take(&mut self.view.undo_scene_request) {
            return;
        }
        let Some(text) = self.scene_undo.pop() else {
            return;
        };
        let mut doc = SceneDoc::new(text, self.doc.path.clone());
        doc.modified = true;
        if let Ok(s) = doc.scene() {
            self.doc = doc;
            *scene = s;
            self.restart(scene);
            self.sync_panels(scene);
        }
    }

    /// Tells the physics threads what the panels changed.
    fn advance(&mut self, scene: &mut Scene) {
        scene.view.exaggeration = self.view.exaggeration;
        if std::mem::take(&mut self.view.compare.changed) {
            self.restart(scene);
        }
        let ph = &mut self.physics;
        if self.view.reset_request {
            self.view.reset_request = false;
            ph.send(SimCommand::Reset);
            ph.sent_playing = false;
            ph.sent_jog = None;
        }
        let want = self.view.playing && !self.view.static_shape;
        let snap = ph.main().snapshot();
        if want && !snap.playing && ph.sent_playing && snap.t_s >= snap.end_s - scene.dt_s {
            // the run reached its end: loop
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
        self.view.error = ph
            .variants
            .iter()
            .find_map(|v| {
                v.thread
                    .snapshot()
                    .error
                    .clone()
                    .map(|e| (v.label.clone(), e))
            })
            .map(|(label, e)| format!("{e} (variant {label})"));
        if let Some(t) = self.view.seek_request.take() {
            // scrubbing pauses playback and shows that instant (from the history)
            self.view.playing = false;
            ph.send(SimCommand::Pause);
            ph.sent_playing = false;
            ph.send(SimCommand::Seek(t));
        }
        // the plots: the run so far, at most ~8000 points (the plots reduce
        // each curve to its envelope at their own width)
        let n = snap.history_points().count();
        let step = (n / 8000).max(1);
        let variants = ph.variants[1..]
            .iter()
            .map(|v| {
                let s = v.thread.snapshot();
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
        if plots.loop_s == [0.0, 0.0] {
            plots.loop_s = [0.0, scene.duration_s];
        }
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

    /// Keeps the Explore window's maps current and applies its picks.
    fn explore(&mut self, scene: &mut Scene, block: bool) {
        let asked =
            self.explore_work
                .update(&mut self.view.explore, &self.doc, scene, &self.ctx, block);
        for (edits, status) in asked {
            match self.apply_edits(scene, &edits) {
                Ok(()) => self.say(status),
                Err(e) => self.view.explore.error = Some(e.to_string()),
            }
        }
    }

    /// Opens the Explore window and waits for its maps (a headless capture:
    /// the picture shows them, whatever the machine's speed).
    pub fn explore_now(&mut self, scene: &mut Scene) {
        self.view.explore.open = true;
        self.explore(scene, true);
    }

    /// Keeps the shaper panel's diagram and curve current, and applies it when asked.
    fn shaper_panel(&mut self, scene: &mut Scene) {
        if let Some(pct) = self.view.shaper.mistune_request.take() {
            let edit = Edit::set("beam.freq_error", format!("{}", pct / 100.0));
            match self.apply_edits(scene, &[edit]) {
                Ok(()) => self.say(format!(
                    "true beam: frequencies {pct:+.1} % against the shaper's design"
                )),
                Err(e) => self.view.shaper.info.error = Some(e.to_string()),
            }
        }
        let p = &mut self.view.shaper;
        if std::mem::take(&mut p.dirty) {
            p.info = shaper_info(scene, p);
        }
        if std::mem::take(&mut p.apply_request) {
            let edits = match panel_choice(p, scene) {
                Ok(_) if p.info.error.is_none() => shaper_edits(p),
                // the run is kept as it was; the panel shows why
                Ok(_) => return,
                Err(e) => {
                    p.info.error = Some(e);
                    return;
                }
            };
            let kind = p.kind.clone();
            match self.apply_edits(scene, &edits) {
                Ok(()) => self.say(format!("shaper applied: {kind}")),
                Err(e) => self.view.shaper.info.error = Some(e.to_string()),
            }
        }
    }

    /// Runs the identification panel's experiment, and hands its result to the shaper.
    fn identification(&mut self, scene: &mut Scene) {
        if std::mem::take(&mut self.view.ident.run_request) {
            self.view.ident.outcome = Some(run_ident(scene, &self.view.ident));
        }
        if let Some((f, z)) = self.view.ident.use_request.take() {
            let kind = scene
                .shaper
                .kind
                .as_ref()
                .map(|k| k.name())
                .unwrap_or_else(|| "zv".into());
            let edits = [
                Edit::set("shaper.kind", kind),
                Edit::set("shaper.freq", format!("{f}")),
                Edit::set("shaper.damping", format!("{z}")),
                Edit::set("shaper.modes", "1"),
            ];
            match self.apply_edits(scene, &edits) {
                Ok(()) => self
                    .view
                    .status
                    .push(format!("shaper now designed at {f:.4} Hz, ζ = {z:.5}")),
                Err(e) => self.view.notice = Some(format!("shaper not changed: {e}")),
            }
        }
    }

    /// The 3D picture of this instant: the scene's beam and the variants'.
    pub fn frame(&mut self, scene: &Scene) -> crate::render::FrameData {
        let frame = self.picture(scene);
        let r = self.view3d.rect;
        let aspect = r.width().max(1.0) / r.height().max(1.0);
        self.view3d.texts = crate::render::mesh::overlay_texts(&frame, aspect);
        frame
    }

    /// The picture of the runs as they now are, the beams' labels noted.
    fn picture(&mut self, scene: &Scene) -> crate::render::FrameData {
        let sign = scene.params.gravity.axis_sign();
        let color_by = self.view.color_by;
        let snap: Arc<Snapshot> = self.physics.main().snapshot();
        if self.view.static_shape || snap.centerline.is_empty() {
            self.labels.clear();
            return frame_data(
                scene,
                &static_mode_shape(scene.params.beam.length_m, self.view.tip_deflection_m, sign),
                [0.0; 2],
            );
        }
        let others: Vec<Arc<Snapshot>> = self.physics.variants[1..]
            .iter()
            .map(|v| v.thread.snapshot())
            .collect();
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
            ..Default::default()
        };
        let mut names = vec![self.physics.variants[0].label.clone()];
        for (i, g) in others.iter().enumerate() {
            if !g.centerline.is_empty() {
                names.push(self.physics.variants[i + 1].label.clone());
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
        // the scene's beam first, then the ghosts in the order they were given
        self.labels = frame
            .beams
            .iter()
            .zip(names)
            .filter_map(|(b, name)| b.centerline.last().map(|t| (name, *t)))
            .collect();
        frame
    }

    /// Makes `s` (the text of `doc`, read from `path`) the scene: a fresh
    /// run, camera, canvas and panels, the undo history cleared.
    fn install(&mut self, scene: &mut Scene, doc: SceneDoc, s: Scene, path: &std::path::Path) {
        *scene = s;
        self.doc = doc;
        self.scene_undo.clear();
        self.view.compare = default_compare(scene);
        self.restart(scene);
        self.camera = scene_camera(scene);
        self.view.exaggeration = scene.view.exaggeration;
        self.view.scene.errors.clear();
        self.view.scene.typed.clear();
        let open = self.view.canvas.open;
        self.view.canvas = crate::ui::Canvas::default();
        self.view.canvas.open = open;
        self.sync_panels(scene);
        self.view.canvas.fit_view();
        self.view.scene.file_path = path.display().to_string();
        self.view.scene_path = Some(path.to_path_buf());
        self.view.error = None;
        self.view.notice = None;
        self.title = Some(format!("beamlab — {}", scene.name));
    }

    /// The lessons' requests: open a lesson at its first step, go to a
    /// step (the base scene with the step's edits, in the user's editable
    /// text), leave. A request that fails says why in the menu.
    fn lessons(&mut self, scene: &mut Scene) {
        use crate::ui::lesson_card::LessonRequest;
        let Some(request) = self.view.lesson.request.take() else {
            return;
        };
        let step = match request {
            LessonRequest::Close => {
                self.lesson = None;
                let available = std::mem::take(&mut self.view.lesson.available);
                self.view.lesson = crate::ui::lesson_card::LessonView {
                    available,
                    ..Default::default()
                };
                return;
            }
            LessonRequest::Open(path) => match crate::scene::lesson::Lesson::open(&path) {
                Ok(l) => {
                    self.view.lesson.title = Some(l.title.clone());
                    self.view.lesson.steps = l.steps.clone();
                    self.lesson = Some(l);
                    0
                }
                Err(e) => {
                    self.view.lesson.error = Some(e.to_string());
                    return;
                }
            },
            LessonRequest::Go(k) => k,
        };
        let Some(lesson) = &self.lesson else {
            return;
        };
        let path = lesson.scene_path();
        let edits: Vec<Edit> = Edit::from_set_pairs(&lesson.steps[step].set);
        let loaded = SceneDoc::open(&path)
            .map_err(|e| e.to_string())
            .and_then(|(mut doc, _)| {
                let s = doc.apply(&edits).map_err(|e| e.to_string())?;
                // the lesson's edits are the lesson's, not the user's: nothing
                // to save until the user changes something
                doc.modified = false;
                Ok((doc, s))
            });
        match loaded {
            Ok((doc, s)) => {
                self.install(scene, doc, s, &path);
                self.view.lesson.step = step;
                self.view.lesson.error = None;
            }
            Err(e) => self.view.lesson.error = Some(e),
        }
    }

    /// Opens a scene the user picked; a file that fails to open leaves the
    /// current scene as it was and says why.
    fn open_scene(&mut self, scene: &mut Scene) {
        let Some(path) = self.view.open_request.take() else {
            return;
        };
        match SceneDoc::open(&path) {
            Ok((doc, s)) => {
                self.install(scene, doc, s, &path);
                self.view.scene.message = Some(format!("opened {}", path.display()));
            }
            Err(e) => self.view.notice = Some(format!("not opened: {e}")),
        }
    }
}

/// The repaint hook for physics threads: egui's `request_repaint`.
pub(super) fn repaint_with(ctx: &egui::Context) -> impl Fn() -> Box<dyn Fn() + Send> + use<> {
    let ctx = ctx.clone();
    move || -> Box<dyn Fn() + Send> {
        let c = ctx.clone();
        Box::new(move || c.request_repaint())
    }
}

/// The compare panel's table: one row per variant, or why a variant could
/// not be made.
type CompareTable = Result<Vec<crate::sim::Metrics>, String>;

/// The compare panel for a newly opened scene: a shaped scene is shown
/// beside its unshaped run; planar scenes side by side, spatial overlaid.
pub(super) fn default_compare(scene: &Scene) -> crate::ui::ComparePanel {
    let kind = scene.shaper.name();
    crate::ui::ComparePanel {
        extra: if kind == "none" {
            Vec::new()
        } else {
            vec![crate::ui::compare_panel::VariantSpec::shaper("none")]
        },
        side_by_side: true,
        scene_kind: kind,
        scene_controller: scene_controller(scene),
        ..Default::default()
    }
}

/// The scene's controller kind on a force-driven hub with a servo (what
/// compare variants may switch), else None.
fn scene_controller(scene: &Scene) -> Option<String> {
    let crate::model::Drive::Force { servo: Some(s) } = scene.params.hub.drive else {
        return None;
    };
    Some(
        if s.lqr.is_some() {
            "lqr"
        } else if s.ppf.is_some() {
            "ppf"
        } else if s.tip_rate_gain_n_s_per_m != 0.0 || s.root_rate_gain_n_s_m != 0.0 {
            "pd+srf"
        } else {
            "pd"
        }
        .to_string(),
    )
}

/// The lessons in `scenes/lessons/` (next to the working directory): (title, file).
fn lesson_list() -> Vec<(String, PathBuf)> {
    crate::scene::lesson::lessons_in(std::path::Path::new("scenes/lessons"))
        .into_iter()
        .filter_map(|l| l.ok().map(|l| (l.title, l.path)))
        .collect()
}

/// The scene files in `scenes/` (next to the working directory), by name.
fn scene_presets() -> Vec<(String, PathBuf)> {
    let mut out: Vec<(String, PathBuf)> = std::fs::read_dir("scenes")
        .map(|d| {
            d.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|e| e == "toml"))
                .map(|p| {
                    let name = p
                        .file_stem()
                        .map(|s| s.to_string_lossy().into_owned())
                        .unwrap_or_default();
                    (name, p)
                })
                .collect()
        })
        .unwrap_or_default();
    out.sort();
    out
}

fn mode_lines(scene: &Scene) -> Vec<String> {
    let mut lines = match natural_modes(&scene.params) {
        Ok(axes) => axes
            .iter()
            .flat_map(|a| {
                a.modes.iter().take(3).map(move |m| {
                    format!(
                        "f{}{} = {:8.4} Hz  ζ = {:.4}",
                        m.mode, a.axis, m.freq_hz, m.damping_ratio
                    )
                })
            })
            .collect(),
        Err(e) => vec![e.to_string()],
    };
    // with a servo, the poles the run rings at are the closed loop's
    if let Ok(Some(poles)) = crate::model::feedback::closed_loop_poles(&scene.params) {
        lines.push("closed loop:".into());
        lines.extend(poles.iter().take(4).map(|p| {
            format!(
                "  {:<7}{} {:8.4} Hz  ζ = {:+.4}",
                p.label, p.axis, p.freq_hz, p.damping_ratio
            )
        }));
    }
    lines
}
