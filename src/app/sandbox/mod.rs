//! The sandbox without its window: the panels' state, the physics threads,
//! the scene document and everything that happens between frames. The
//! window (`app`) owns one and draws its picture and panels; the UI tests
//! drive one through egui_kittest with no window or GPU at all.

mod compare;
mod features;
mod playback;
mod pluck;
mod scene_ops;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use crate::app::feature::Place;
use crate::frame::scene_camera;
use crate::render::Camera;
use crate::scene::Scene;
use crate::scene::edit::SceneDoc;
use crate::sim::Analysis;
use crate::sim::thread::Snapshot;
use crate::ui::action::Action;
use crate::ui::{ViewState, banner_ui, canvas_ui, help_ui, plots_ui, side_panel_ui};

use super::physics::Physics;
use super::session::Session;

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
    /// The scene's text, the scene and its analysis.
    session: Session,
    /// This frame's snapshot of every variant's run, the scene's first:
    /// taken once per frame, so that the plots, the status and the picture
    /// show one instant.
    snaps: Vec<Arc<Snapshot>>,
    /// The 3D view's camera.
    pub camera: Camera,
    /// The preset the camera was last framed by, and the camera it gave:
    /// while the user has not moved it, an edit that changes the beam's
    /// size or hanging frames it again.
    framed: (crate::render::CameraPreset, Camera),
    /// egui's context, for the physics threads' repaint requests.
    ctx: egui::Context,
    /// What the 3D view's pointer holds: the hub's jog, a tip pulled aside.
    hold: crate::app::pointer::PointerHold,
    /// A new window title, when the scene changed.
    pub title: Option<String>,
    /// Status lines that describe the scene (its modes); the rest are redone each frame.
    status_base: usize,
    /// The user chose to quit (after saving, or without): the window closes.
    pub quit: bool,
    /// Where each variant's beam tip is in the world (m) and its shaper, for
    /// the labels drawn over the 3D view when there are several.
    labels: Vec<(String, glam::Vec3)>,
    /// A measurement being read on a thread (`Action::OpenMeasured`).
    opening: Option<crate::app::opening::Opening>,
    /// The 3D view: where it is on screen, its texture and overlay text.
    pub view3d: crate::ui::view3d::View3d,
    /// The features (`app::feature`): the lessons, Identify, Explore, the
    /// firmware export, challenge mode.
    pub features: crate::app::features::Features,
    /// Where presentation mode's readouts (and the curve a lesson step
    /// shows beside them) were drawn last (points).
    pub readout_rect: Option<egui::Rect>,
    /// Presentation mode was on last frame (leaving it frames the camera
    /// by its preset again).
    was_present: bool,
    /// The window's frame rate as measured, for its readout.
    frame_rate: crate::app::frame_rate::FrameRate,
}

impl Sandbox {
    /// A sandbox on `scene` (the text of `doc`); `scene_path` is what "reset
    /// to preset" opens.
    pub fn new(
        doc: SceneDoc,
        scene: Scene,
        ctx: egui::Context,
        scene_path: Option<PathBuf>,
    ) -> Self {
        let mut view = ViewState::new(scene.view.exaggeration);
        view.compare = default_compare(&scene);
        let camera = scene_camera(&scene);
        let framed = (scene.view.camera, camera);
        let session = Session::new(doc, scene);
        let physics = Physics::new(view.compare.side_by_side, repaint_with(&ctx));
        let mut sb = Self {
            view,
            physics,
            session,
            snaps: Vec::new(),
            camera,
            framed,
            ctx,
            hold: Default::default(),
            title: None,
            status_base: 0,
            quit: false,
            labels: Vec::new(),
            opening: None,
            view3d: Default::default(),
            features: Default::default(),
            readout_rect: None,
            was_present: false,
            frame_rate: Default::default(),
        };
        sb.view.scene_path = scene_path;
        sb.set_library(Vec::new());
        sb.view.scene.file_path = sb
            .doc()
            .path
            .as_ref()
            .map(|p| crate::scene::library::own_name(p).display().to_string())
            .unwrap_or_else(|| "my-scene.toml".into());
        sb.restart();
        sb.sync_panels();
        sb.view.canvas.fit_view();
        sb.take_snapshots();
        sb
    }

    /// Adds a user's library folders (`--library DIR`: scenes, and lessons
    /// in its `lessons/`) to the shipped ones in the menus.
    pub fn set_library(&mut self, extra: Vec<PathBuf>) {
        self.view.presets = scene_presets(&extra);
        self.features.lessons.view.available = lesson_list(&extra);
    }

    /// Frames the camera by `preset` on the scene's beam.
    pub(super) fn frame_camera(&mut self, preset: crate::render::CameraPreset) {
        let scene = self.session.scene();
        self.camera = Camera::preset(
            preset,
            scene.params.beam.length_m as f32,
            scene.params.gravity.axis_sign() as f32,
        );
        self.framed = (preset, self.camera);
    }

    /// After an edit: the camera framed again on the beam as it now is,
    /// unless the user has moved it since it was last framed.
    pub(super) fn reframe(&mut self) {
        if self.camera == self.framed.1 {
            self.frame_camera(self.framed.0);
        }
    }

    /// The scene's text, as the panels edited it.
    pub fn doc(&self) -> &SceneDoc {
        self.session.doc()
    }

    /// The scene as it now is.
    pub fn scene(&self) -> &Scene {
        self.session.scene()
    }

    /// The scene's analysis (modes, poles, the shaper's design).
    pub fn analysis(&self) -> &Analysis {
        self.session.analysis()
    }

    /// The window is being closed: true if it may close now; with unsaved
    /// edits, false, and the sandbox asks whether to save them first.
    pub fn request_close(&mut self) -> bool {
        if self.doc().modified && !self.quit {
            self.view.close_prompt = true;
            false
        } else {
            true
        }
    }

    /// The answer to "save the edits before quitting?".
    fn close_answer(&mut self, answer: crate::ui::CloseAnswer) {
        match answer {
            crate::ui::CloseAnswer::Save => {
                self.save(PathBuf::from(self.view.scene.file_path.trim()));
                // quit only once the edits are on disk; a failed save says why and stays
                if !self.doc().modified {
                    self.quit = true;
                }
                self.view.close_prompt = self.view.scene.confirm_overwrite.is_some() || !self.quit;
            }
            crate::ui::CloseAnswer::Discard => self.quit = true,
            crate::ui::CloseAnswer::Cancel => self.view.close_prompt = false,
        }
    }

    /// The scene's own run as of this frame.
    pub fn snapshot(&self) -> Arc<Snapshot> {
        self.snaps
            .first()
            .cloned()
            .unwrap_or_else(|| self.physics.main().snapshot())
    }

    /// This frame's snapshot of every variant, the scene's first, with its label.
    pub fn variant_snapshots(&self) -> Vec<(String, Arc<Snapshot>)> {
        self.physics
            .variants
            .iter()
            .zip(&self.snaps)
            .map(|(v, s)| (v.label.clone(), s.clone()))
            .collect()
    }

    /// Whether every physics thread has published the run of the scene as
    /// it now is (after an edit, each loads it and publishes its first state).
    pub fn runs_current(&self) -> bool {
        self.physics
            .variants
            .iter()
            .all(|v| v.loaded(&v.thread.snapshot()))
    }

    /// The physics threads' ids, the scene's first.
    pub fn thread_ids(&self) -> Vec<Option<std::thread::ThreadId>> {
        self.physics
            .variants
            .iter()
            .map(|v| v.thread.id())
            .collect()
    }

    /// Takes this frame's snapshots, one per variant.
    fn take_snapshots(&mut self) {
        self.snaps = self
            .physics
            .variants
            .iter()
            .map(|v| v.thread.snapshot())
            .collect();
    }

    /// Everything between two frames: the panels' requests applied, the
    /// physics told, this frame's snapshots taken, the status lines written.
    pub fn update(&mut self) {
        self.apply_actions();
        self.take_opened(false);
        self.update_features(false);
        let target = self.view.canvas.jog_target.or(self.hold.jog_m);
        self.jog(target);
        self.take_snapshots();
        self.advance();
        {
            let snap = self.snaps[0].clone();
            self.view.status.truncate(self.status_base);
            self.view.status.push(format!("t = {:7.3} s", snap.t_s));
            self.view.status.push(tip_line("tip", &snap));
            for (i, (v, gs)) in self
                .physics
                .variants
                .iter()
                .zip(&self.snaps)
                .enumerate()
                .skip(1)
            {
                let name = format!("beam {} ({}) tip", i + 1, v.label);
                self.view.status.push(tip_line(&name, gs));
            }
            if let Some(t) = snap.jog_target_m {
                self.view
                    .status
                    .push(format!("jogging to ({:+.3}, {:+.3}) m", t[0], t[1]));
            }
            if let Some(p) = &snap.pull {
                let words = crate::app::pointer::pull_words(p);
                self.view.status.push(format!("{words}; let go to pluck"));
            }
            if let Some(w) = self.range_warning(&snap) {
                self.view.status.push(format!("cubic model: {w}"));
            }
        }
    }

    /// Applies what the controls asked for since the last frame, in order;
    /// the window's own (a screenshot, a recording) stay queued for it.
    fn apply_actions(&mut self) {
        for action in std::mem::take(&mut self.view.actions) {
            if !self.features.challenge.allows(&action) {
                continue;
            }
            let scene = self.session.scene().clone();
            match action {
                Action::Open(path) => self.open_scene(&path),
                Action::UndoScene => self.undo_scene(),
                Action::RedoScene => self.redo_scene(),
                Action::Tap => self.tap(&scene),
                Action::Reset => self.reset_run(),
                Action::Seek(t_s) => self.seek(t_s),
                Action::Camera(p) => self.frame_camera(p),
                Action::Edit(edits) => self.panel_edits(&edits),
                Action::Save(path) => self.save(path),
                Action::Export(a) => self.act_on(a, |f| &mut f.export),
                Action::Lesson(a) => self.act_on(a, |f| &mut f.lessons),
                Action::ShaperEdited => self.shaper_edited(),
                Action::ApplyShaper => self.apply_shaper(),
                Action::Mistune(pct) => self.mistune(pct),
                Action::OpenMeasured { path, run } => self.open_measured(&path, run.as_deref()),
                Action::Identify(a) => self.act_on(a, |f| &mut f.identify),
                Action::Video(a) => self.act_on(a, |f| &mut f.video),
                Action::Resonance(a) => self.act_on(a, |f| &mut f.resonance),
                Action::Live(a) => self.act_on(a, |f| &mut f.live),
                Action::Challenge(a) => self.act_on(a, |f| &mut f.challenge),
                Action::CommitPath { kind, points_m } => self.commit_path(&kind, &points_m),
                Action::Close(answer) => self.close_answer(answer),
                Action::CompareChanged => self.restart(),
                Action::Explore(a) => self.act_on(a, |f| &mut f.explore),
                // the window's: one of each is enough (without a window
                // nobody takes them)
                Action::Screenshot | Action::Record => {
                    if !self.view.actions.contains(&action) {
                        self.view.actions.push(action);
                    }
                }
            }
        }
    }

    /// All the panels (side panel, banner, plots, canvas, help).
    pub fn ui(&mut self, ui: &mut egui::Ui, scene_name: &str) {
        let ctx = ui.ctx().clone();
        // the text sizes, on whichever context draws the sandbox (the
        // window's, a capture's, a test's)
        if ctx
            .global_style()
            .text_styles
            .values()
            .any(|f| f.size < crate::ui::SMALLEST_TEXT)
        {
            crate::ui::apply_style(&ctx);
        }
        self.keyboard(&ctx);
        self.dropped_files(&ctx);
        self.frame_rate.frame(ctx.input(|i| i.unstable_dt));
        // presentation mode: a larger scale, the panels away, the readouts
        let zoom = if self.view.present { PRESENT_ZOOM } else { 1.0 };
        if self.was_present && !self.view.present && self.camera == self.framed.1 {
            // out of presentation: the preset's framing back
            self.frame_camera(self.framed.0);
        }
        self.was_present = self.view.present;
        if ctx.zoom_factor() != zoom {
            ctx.set_zoom_factor(zoom);
        }
        let readouts = self.readouts();
        let busy = self.opening_busy();
        let view = &mut self.view;
        asked_once(&ctx, view);
        let features = &mut self.features;
        help_ui(
            &ctx,
            &mut view.help_open,
            &features.lessons.view,
            &mut view.actions,
        );
        // beside the lesson card (as placed last frame), not over it
        let banner_rect = match features.lessons.card_rect() {
            Some(c) if c.left() > self.view3d.rect.left() + 240.0 => {
                self.view3d.rect.with_max_x(c.left() - 8.0)
            }
            _ => self.view3d.rect,
        };
        banner_ui(&ctx, banner_rect, view, busy);
        let challenge = features.challenge.is_open();
        if view.present {
            let mut left = crate::ui::present::present_ui(&ctx, &readouts, &view.warnings);
            // a lesson step that points at the shaper's curve shows it here
            if features.lessons.step_opens("shaper")
                && let Some(r) = crate::ui::shaper_panel::present_curve_ui(&ctx, &mut view.shaper)
            {
                left = left.union(r);
            }
            self.readout_rect = Some(left);
            // and one that names the plots shows them below the view
            if features.lessons.step_quotes(crate::ui::plots::TIP_PLOT)
                && let Some(t) = plots_ui(ui, &mut view.plots)
            {
                view.ask(Action::Seek(t));
            }
        } else if challenge {
            // a challenge: its panel alone, and nothing that shows the
            // beam's numbers
            crate::ui::side_panel_alone_ui(ui, &mut |ui| {
                features.ui(Place::WholePanel, ui, &mut view.actions)
            });
        } else {
            side_panel_ui(ui, view, scene_name, &mut |place, ui, out| {
                features.ui(place, ui, out)
            });
            if let Some(t) = plots_ui(ui, &mut view.plots) {
                view.ask(Action::Seek(t));
            }
            canvas_ui(&ctx, &mut view.canvas, &mut view.actions);
            crate::ui::present::readout_box_ui(&ctx, self.view3d.rect, &readouts, &view.warnings);
            crate::ui::shaper_panel::sensitivity_window_ui(&ctx, &mut view.shaper);
            features.ui(Place::Window, ui, &mut view.actions);
        }
        features
            .lessons
            .card_ui(&ctx, self.view3d.rect, view.present, &mut view.actions);
        crate::ui::close_prompt_ui(&ctx, view);
        // last: the central panel takes what the other panels left
        if features.challenge.is_exam() {
            // an exam file holds no beam: nothing to draw in the view
            crate::ui::challenge_panel::exam_view_ui(ui);
            return;
        }
        let pointer = crate::ui::view3d::view3d_ui(ui, &mut self.view3d, &mut self.camera);
        self.pointer(pointer);
        self.label_beams(ui);
        self.paint_pull(ui);
        if self.view.show_frame_rate {
            self.frame_rate.ui(&ctx, self.view3d.rect);
        }
    }
}

impl Sandbox {
    /// A file dropped on the window: a scene, lesson or challenge opens as
    /// one, a record, spectrum or clip in the identification panel.
    fn dropped_files(&mut self, ctx: &egui::Context) {
        let dropped: Vec<std::path::PathBuf> = ctx.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_path_buf())
                .collect()
        });
        use crate::workflow::input::{InputKind, kind_of};
        if let Some(path) = dropped.into_iter().next() {
            match kind_of(&path) {
                InputKind::Scene | InputKind::Lesson | InputKind::Challenge | InputKind::Exam => {
                    self.view.ask(Action::Open(path))
                }
                InputKind::Record | InputKind::Spectrum | InputKind::Video | InputKind::Frames => {
                    self.view.ask(Action::OpenMeasured { path, run: None })
                }
            }
        }
    }
}

/// What was asked for the next frame only: sections to open (a lesson
/// step's, a file opened), and controls a lesson step names to bring into
/// sight.
fn asked_once(ctx: &egui::Context, view: &mut ViewState) {
    if !view.open_once.is_empty() {
        crate::ui::open_sections_once(ctx, &std::mem::take(&mut view.open_once));
    }
    if !view.in_sight_once.is_empty() {
        crate::ui::in_sight_once(ctx, std::mem::take(&mut view.in_sight_once));
    }
}

/// A run's status line: its tip's deflection, or, once the run has
/// stopped, that it stopped and when (its last deflection is not a live
/// reading).
fn tip_line(name: &str, snap: &Snapshot) -> String {
    if snap.error.is_some() {
        return format!("{name}: stopped at t = {:.3} s", snap.t_s);
    }
    format!("{name} = {:+8.3} mm", snap.point.tip_deflection_m[0] * 1e3)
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

/// The lessons of the library folders (`scene::library::folders`): (title, file).
fn lesson_list(extra: &[PathBuf]) -> Vec<(String, PathBuf)> {
    crate::scene::library::folders(extra)
        .iter()
        .flat_map(|d| crate::scene::lesson::lessons_in(d))
        .filter_map(|l| l.ok().map(|l| (l.title, l.path)))
        .collect()
}

/// The scene files of the library folders, by name; a user's folder's own
/// are named with their folder.
fn scene_presets(extra: &[PathBuf]) -> Vec<(String, PathBuf)> {
    let shipped = PathBuf::from(crate::scene::library::SHIPPED_DIR);
    let mut out = Vec::new();
    for dir in crate::scene::library::folders(extra) {
        let mut here: Vec<(String, PathBuf)> = crate::scene::library::scene_files(&dir)
            .into_iter()
            .map(|p| {
                let stem = p
                    .file_stem()
                    .map(|s| s.to_string_lossy().into_owned())
                    .unwrap_or_default();
                let name = if dir == shipped {
                    // a file on disk that is not the shipped text is the
                    // user's copy, read in its place (`scene::library::read`)
                    if crate::scene::library::users_copy(Path::new("."), &p) {
                        format!("{stem} (your copy in {})", dir.display())
                    } else {
                        stem
                    }
                } else {
                    format!("{stem} ({})", dir.display())
                };
                (name, p)
            })
            .collect();
        here.sort();
        out.extend(here);
    }
    out
}

/// The status lines that describe the scene: its first modes per axis and,
/// with a servo, the closed loop's poles the run rings at.
fn mode_lines(analysis: &Analysis) -> Vec<String> {
    let mut lines = match &analysis.modes {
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
    if let Ok(Some(poles)) = &analysis.closed_loop {
        lines.push("closed loop:".into());
        lines.extend(poles.iter().take(4).map(|p| {
            format!(
                "  {} {}: {:.4} Hz  ζ = {:+.4}",
                p.label, p.axis, p.freq_hz, p.damping_ratio
            )
        }));
    }
    lines
}
