//! The window: winit + egui-winit + egui-wgpu around the shared renderer.
//!
//! The physics runs on its own thread (`sim::thread`): the window sends it
//! commands (play, pause, speed, step, seek, reset, a changed scene) and each
//! frame reads its latest snapshot, builds the picture from the snapshot's
//! centerline, draws it into the surface with the same `Renderer` the
//! headless path uses, then draws the egui panels over it. A shaped scene
//! also runs unshaped on a second physics thread, drawn as a ghost beside it.
//! `--exit-after-frames N` stops after N frames (smoke tests), optionally
//! writing the last frame, panels included, to a PNG.

use std::path::PathBuf;
use std::sync::Arc;
use std::time::Instant;

use anyhow::{Context as _, Result};
use winit::application::ApplicationHandler;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::keyboard::{Key, NamedKey};
use winit::window::{Window, WindowId};

mod panels;
mod physics;

pub use panels::{
    command_paths, compare_rows, duration_for, mode_rows, panel_choice, panel_from_scene,
    path_edits, points_toml, run_ident, scene_values, shaper_edits, shaper_info, with_shaper_kind,
};
use physics::Physics;

use crate::frame::{
    BeamState, ColorBy, PictureExtras, color_values, frame_data, picture, scene_camera,
    static_mode_shape,
};
use crate::model::frequencies::natural_modes;
use crate::render::{Camera, Gpu, Offscreen, Renderer};
use crate::scene::Scene;
use crate::scene::edit::{Edit, EditError, SceneDoc};
use crate::sim::thread::{SimCommand, Snapshot};
use crate::ui::{
    PlotData, PlotSample, ViewState, banner_ui, canvas_ui, help_ui, plots_ui, side_panel_ui,
};

/// Options of the window.
#[derive(Debug, Clone, Default)]
pub struct AppOptions {
    /// Quit after this many frames.
    pub exit_after_frames: Option<u64>,
    /// Write the last frame to this PNG.
    pub screenshot: Option<PathBuf>,
    /// Window size in physical pixels.
    pub size: (u32, u32),
    /// The file the scene came from (for "reset to preset").
    pub scene_path: Option<PathBuf>,
}

/// Opens the window on `scene` (the text of `doc`) and runs until it is closed.
pub fn run(doc: SceneDoc, scene: Scene, options: AppOptions) -> Result<()> {
    let event_loop = EventLoop::new()
        .context("cannot connect to a display (is DISPLAY set? under CI use xvfb-run)")?;
    let mut app = App {
        scene,
        doc: Some(doc),
        options,
        state: None,
        error: None,
    };
    event_loop.run_app(&mut app).context("event loop failed")?;
    match app.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

struct Live {
    window: Arc<Window>,
    gpu: Gpu,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    renderer: Renderer,
    egui_ctx: egui::Context,
    egui_state: egui_winit::State,
    egui_renderer: egui_wgpu::Renderer,
    camera: Camera,
    view: ViewState,
    physics: Physics,
    frames: u64,
    last_frame: Instant,
    drag: Option<(MouseButton, (f64, f64))>,
    cursor: (f64, f64),
    /// The scene's text, edited by the panels.
    doc: SceneDoc,
    /// Earlier texts of the scene, for "undo the last change".
    scene_undo: Vec<String>,
    /// Shift+drag in the 3D view jogs the hub.
    shift_held: bool,
    /// The jog target picked in the 3D view (m).
    view_jog: Option<[f64; 2]>,
}

struct App {
    scene: Scene,
    doc: Option<SceneDoc>,
    options: AppOptions,
    state: Option<Live>,
    error: Option<anyhow::Error>,
}

impl App {
    fn start(&mut self, event_loop: &ActiveEventLoop) -> Result<Live> {
        let (w, h) = if self.options.size.0 > 0 {
            self.options.size
        } else {
            (1280, 800)
        };
        let attrs = Window::default_attributes()
            .with_title(format!("beamlab — {}", self.scene.name))
            .with_inner_size(winit::dpi::PhysicalSize::new(w, h));
        let window = Arc::new(
            event_loop
                .create_window(attrs)
                .context("cannot open a window")?,
        );
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_with_display_handle_from_env(
                Box::new(event_loop.owned_display_handle()),
            ));
        let surface = instance
            .create_surface(window.clone())
            .context("cannot create a drawing surface for the window")?;
        let gpu = Gpu::with_instance(instance, Some(&surface))?;
        log::info!("window adapter: {}", gpu.adapter_summary());
        let caps = surface.get_capabilities(&gpu.adapter);
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| f.is_srgb())
            .or_else(|| caps.formats.first().copied())
            .context("the surface offers no colour format")?;
        let size = window.inner_size();
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode: wgpu::PresentMode::AutoVsync,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps.alpha_modes[0],
            view_formats: vec![],
            color_space: Default::default(),
        };
        surface.configure(&gpu.device, &config);
        let renderer = Renderer::with_samples(&gpu.device, format, 4);
        let egui_ctx = egui::Context::default();
        let egui_state = egui_winit::State::new(
            egui_ctx.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            None,
            Some(gpu.max_texture_side() as usize),
        );
        let egui_renderer = egui_wgpu::Renderer::new(&gpu.device, format, Default::default());
        let mut view = ViewState::new(self.scene.view.exaggeration);
        view.compare = default_compare(&self.scene);
        let physics = Physics::start(&self.scene, &view.compare, repaint_with(&egui_ctx));
        let doc = self
            .doc
            .take()
            .unwrap_or_else(|| SceneDoc::new(String::new(), None));
        let mut live = Live {
            doc,
            scene_undo: Vec::new(),
            shift_held: false,
            view_jog: None,
            physics,
            window,
            gpu,
            surface,
            config,
            renderer,
            egui_ctx,
            egui_state,
            egui_renderer,
            camera: scene_camera(&self.scene),
            view,
            frames: 0,
            last_frame: Instant::now(),
            drag: None,
            cursor: (0.0, 0.0),
        };
        live.view.scene_path = self.options.scene_path.clone();
        live.view.presets = scene_presets();
        live.view.scene.file_path = live
            .doc
            .path
            .as_ref()
            .map(|p| p.display().to_string())
            .unwrap_or_else(|| "my-scene.toml".into());
        live.sync_panels(&self.scene);
        Ok(live)
    }
}

/// The repaint hook for physics threads: egui's `request_repaint`.
fn repaint_with(ctx: &egui::Context) -> impl Fn() -> Box<dyn Fn() + Send> + use<> {
    let ctx = ctx.clone();
    move || -> Box<dyn Fn() + Send> {
        let c = ctx.clone();
        Box::new(move || c.request_repaint())
    }
}

/// The compare panel for a newly opened scene: a shaped scene is shown
/// beside its unshaped run; planar scenes side by side, spatial overlaid.
fn default_compare(scene: &Scene) -> crate::ui::ComparePanel {
    let kind = scene
        .shaper
        .kind
        .as_ref()
        .map(|k| k.name())
        .unwrap_or_else(|| "none".into());
    crate::ui::ComparePanel {
        extra: if kind == "none" {
            Vec::new()
        } else {
            vec!["none".into()]
        },
        side_by_side: scene.params.kind == crate::model::ModelKind::Planar,
        scene_kind: kind,
        ..Default::default()
    }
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
    match natural_modes(&scene.params) {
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
    }
}

impl Live {
    /// Starts the physics again for the scene and the compare panel's variants.
    fn restart(&mut self, scene: &Scene) {
        self.physics = Physics::start(scene, &self.view.compare, repaint_with(&self.egui_ctx));
        self.view.compare.table = if self.physics.variants.len() > 1 {
            compare_rows(scene, &self.view.compare.kinds())
        } else {
            Ok(Vec::new())
        };
    }

    /// Makes every panel show the scene as it now is.
    fn sync_panels(&mut self, scene: &Scene) {
        use crate::motion::MotionSpec;
        self.view.status = mode_lines(scene);
        self.view.shaper = panel_from_scene(scene);
        self.view.scene.refresh(scene_values(scene, &self.doc));
        self.view.scene.modes = mode_rows(scene);
        self.view.scene.modified = self.doc.modified;
        self.view.compare.scene_kind = self.view.shaper.kind.clone();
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
        if self.view.compare.table.is_ok() && self.physics.variants.len() > 1 {
            self.view.compare.table = compare_rows(scene, &self.view.compare.kinds());
        }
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
        let edits = path_edits(scene, &self.doc, &kind, &points);
        match self.apply_edits(scene, &edits) {
            Ok(()) => self.view.canvas.error = None,
            Err(e) => self.view.canvas.error = Some(e.to_string()),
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
        self.last_frame = Instant::now();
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
        // the plots: the run so far, at most ~2000 points
        let n = snap.history_points().count();
        let step = (n / 2000).max(1);
        let looping = self.view.plots.looping;
        let mut loop_s = self.view.plots.loop_s;
        if loop_s == [0.0, 0.0] {
            loop_s = [0.0, scene.duration_s];
        }
        self.view.plots = PlotData {
            samples: snap
                .history_points()
                .step_by(step)
                .map(|p| PlotSample {
                    t_s: p.t_s,
                    tip_m: p.tip_m,
                    cmd_x_m: p.cmd_m[0],
                    ref_x_m: p.ref_m[0],
                    hub_x_m: p.hub_m[0],
                })
                .collect(),
            t_s: snap.t_s,
            duration_s: snap.end_s.max(scene.duration_s),
            variants: ph.variants[1..]
                .iter()
                .map(|v| {
                    let s = v.thread.snapshot();
                    let pts = s
                        .history_points()
                        .step_by(step)
                        .map(|p| [p.t_s, p.tip_m[0]])
                        .collect();
                    (v.label.clone(), pts)
                })
                .collect(),
            looping,
            loop_s,
        };
        // the canvas: where the hub has been and is
        let hub_step = (n / 1000).max(1);
        self.view.canvas.hub_trace = snap
            .history_points()
            .step_by(hub_step)
            .map(|p| p.hub_m)
            .collect();
        self.view.canvas.hub_now = snap.point.hub_m;
    }

    /// Keeps the shaper panel's diagram and curve current, and applies it when asked.
    fn shaper_panel(&mut self, scene: &mut Scene) {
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
                Ok(()) => self.view.status.push(format!("shaper applied: {kind}")),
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

    fn frame(&mut self, scene: &Scene) -> crate::render::FrameData {
        let sign = scene.params.gravity.axis_sign();
        let color_by = self.view.color_by;
        let snap: Arc<Snapshot> = self.physics.main().snapshot();
        if self.view.static_shape || snap.centerline.is_empty() {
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
        for (i, g) in others.iter().enumerate() {
            if !g.centerline.is_empty() {
                extras.ghosts.push((
                    BeamState {
                        centerline_rel: &g.centerline,
                        hub_m: g.point.hub_m,
                    },
                    self.physics.shift_m(scene, i + 1),
                ));
            }
        }
        picture(
            scene,
            BeamState {
                centerline_rel: &snap.centerline,
                hub_m: snap.point.hub_m,
            },
            &extras,
        )
    }

    /// Opens a scene the user picked; a file that fails to open leaves the
    /// current scene as it was and says why.
    fn open_scene(&mut self, scene: &mut Scene) {
        let Some(path) = self.view.open_request.take() else {
            return;
        };
        match SceneDoc::open(&path) {
            Ok((doc, s)) => {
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
                self.view.scene.file_path = path.display().to_string();
                self.view.scene.message = Some(format!("opened {}", path.display()));
                self.view.scene_path = Some(path);
                self.view.error = None;
                self.view.notice = None;
                self.window.set_title(&format!("beamlab — {}", scene.name));
            }
            Err(e) => self.view.notice = Some(format!("not opened: {e}")),
        }
    }

    fn redraw(&mut self, scene: &mut Scene, screenshot: Option<&PathBuf>) -> Result<()> {
        self.open_scene(scene);
        let theme = if self.view.light_theme {
            egui::Theme::Light
        } else {
            egui::Theme::Dark
        };
        if self.egui_ctx.theme() != theme {
            self.egui_ctx.set_theme(theme);
        }
        self.undo_scene(scene);
        self.scene_requests(scene);
        self.canvas_commit(scene);
        self.save();
        self.identification(scene);
        self.shaper_panel(scene);
        let target = self.view.canvas.jog_target.or(self.view_jog);
        self.jog(target);
        self.advance(scene);
        {
            let snap = self.physics.main().snapshot();
            self.view.status.truncate(mode_lines(scene).len());
            self.view.status.push(format!("t = {:7.3} s", snap.t_s));
            self.view
                .status
                .push(format!("tip = {:+8.3} mm", snap.point.tip_m[0] * 1e3));
            for (i, v) in self.physics.variants.iter().enumerate().skip(1) {
                let gs = v.thread.snapshot();
                self.view.status.push(format!(
                    "beam {} ({}) tip = {:+8.3} mm",
                    i + 1,
                    v.label,
                    gs.point.tip_m[0] * 1e3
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
        let frame = self.frame(scene);
        if self.view.follow_hub
            && let Some(b) = frame.beams.first()
        {
            self.camera.target.x = b.hub.x;
            self.camera.target.y = b.hub.y;
        }
        let raw = self.egui_state.take_egui_input(&self.window);
        let name = scene.name.clone();
        let view = &mut self.view;
        let mut out = self.egui_ctx.run_ui(raw, |ui| {
            let ctx = ui.ctx().clone();
            help_ui(&ctx, &mut view.help_open);
            banner_ui(ui, view);
            side_panel_ui(ui, view, &name);
            if let Some(t) = plots_ui(ui, &mut view.plots) {
                view.seek_request = Some(t);
            }
            canvas_ui(&ctx, &mut view.canvas);
        });
        self.egui_state
            .handle_platform_output(&self.window, out.platform_output);
        let ppp = out.pixels_per_point;
        let jobs = self.egui_ctx.tessellate(out.shapes, ppp);
        let mut textures = std::mem::take(&mut out.textures_delta);
        for (id, deltas) in &textures.set {
            for delta in deltas {
                self.egui_renderer
                    .update_texture(&self.gpu.device, &self.gpu.queue, *id, delta);
            }
        }
        let to_free = std::mem::take(&mut textures.free);
        textures.clear();
        let size = (self.config.width, self.config.height);
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [size.0, size.1],
            pixels_per_point: ppp,
        };
        let surface_tex = match self.surface.get_current_texture() {
            wgpu::CurrentSurfaceTexture::Success(t)
            | wgpu::CurrentSurfaceTexture::Suboptimal(t) => t,
            other => {
                log::warn!("surface not ready ({other:?}); reconfiguring");
                self.surface.configure(&self.gpu.device, &self.config);
                return Ok(());
            }
        };
        let target = surface_tex.texture.create_view(&Default::default());
        let shot = screenshot
            .map(|_| Offscreen::with_format(&self.gpu.device, size.0, size.1, self.config.format));
        self.renderer.prepare(
            &self.gpu.device,
            &self.gpu.queue,
            &frame,
            &self.camera,
            size,
        );
        let mut enc = self
            .gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("window frame"),
            });
        self.renderer.render(&mut enc, &target, frame.clear_color);
        let extra = self.egui_renderer.update_buffers(
            &self.gpu.device,
            &self.gpu.queue,
            &mut enc,
            &jobs,
            &screen,
        );
        {
            let mut pass = egui_pass(&mut enc, &target).forget_lifetime();
            self.egui_renderer.render(&mut pass, &jobs, &screen);
        }
        if let Some(shot) = shot.as_ref() {
            // the same prepared frame and panels, drawn again into a readable texture
            self.renderer
                .render(&mut enc, &shot.view, frame.clear_color);
            {
                let mut pass = egui_pass(&mut enc, &shot.view).forget_lifetime();
                self.egui_renderer.render(&mut pass, &jobs, &screen);
            }
            shot.copy_to_buffer(&mut enc);
        }
        self.gpu
            .queue
            .submit(extra.into_iter().chain([enc.finish()]));
        self.window.pre_present_notify();
        self.gpu.queue.present(surface_tex);
        for id in &to_free {
            self.egui_renderer.free_texture(id);
        }
        if let (Some(shot), Some(path)) = (shot, screenshot) {
            let img = shot.read(&self.gpu)?;
            img.save(path)
                .with_context(|| format!("cannot write the screenshot {}", path.display()))?;
            log::info!("screenshot written to {}", path.display());
        }
        self.frames += 1;
        Ok(())
    }
}

fn egui_pass<'a>(
    enc: &'a mut wgpu::CommandEncoder,
    target: &'a wgpu::TextureView,
) -> wgpu::RenderPass<'a> {
    enc.begin_render_pass(&wgpu::RenderPassDescriptor {
        label: Some("egui pass"),
        color_attachments: &[Some(wgpu::RenderPassColorAttachment {
            view: target,
            depth_slice: None,
            resolve_target: None,
            ops: wgpu::Operations {
                load: wgpu::LoadOp::Load,
                store: wgpu::StoreOp::Store,
            },
        })],
        depth_stencil_attachment: None,
        timestamp_writes: None,
        occlusion_query_set: None,
        multiview_mask: None,
    })
}

impl ApplicationHandler for App {
    fn resumed(&mut self, event_loop: &ActiveEventLoop) {
        if self.state.is_some() {
            return;
        }
        match self.start(event_loop) {
            Ok(live) => {
                live.window.request_redraw();
                self.state = Some(live);
            }
            Err(e) => {
                self.error = Some(e);
                event_loop.exit();
            }
        }
    }

    fn window_event(&mut self, event_loop: &ActiveEventLoop, _id: WindowId, event: WindowEvent) {
        let Some(live) = &mut self.state else { return };
        let consumed = live
            .egui_state
            .on_window_event(&live.window, &event)
            .consumed;
        match event {
            WindowEvent::CloseRequested => event_loop.exit(),
            WindowEvent::Resized(size) => {
                live.config.width = size.width.max(1);
                live.config.height = size.height.max(1);
                live.surface.configure(&live.gpu.device, &live.config);
            }
            WindowEvent::RedrawRequested => {
                let last = self
                    .options
                    .exit_after_frames
                    .is_some_and(|n| live.frames + 1 >= n);
                let shot = if last {
                    self.options.screenshot.as_ref()
                } else {
                    None
                };
                if let Err(e) = live.redraw(&mut self.scene, shot) {
                    self.error = Some(e);
                    event_loop.exit();
                    return;
                }
                if last {
                    println!(
                        "window: {} frames on {}",
                        live.frames,
                        live.gpu.adapter_summary()
                    );
                    event_loop.exit();
                    return;
                }
                live.window.request_redraw();
            }
            WindowEvent::KeyboardInput { event: ref k, .. }
                if !consumed && k.state == ElementState::Pressed =>
            {
                match &k.logical_key {
                    Key::Named(NamedKey::Space) => live.view.playing = !live.view.playing,
                    Key::Named(NamedKey::F1) => live.view.help_open = !live.view.help_open,
                    Key::Named(NamedKey::ArrowRight) => {
                        live.view.playing = false;
                        live.physics.sent_playing = false;
                        live.physics.send(SimCommand::Step(10));
                    }
                    Key::Named(NamedKey::ArrowLeft) => {
                        live.view.playing = false;
                        live.physics.sent_playing = false;
                        let t = live.physics.main().snapshot().t_s;
                        live.physics.send(SimCommand::Seek((t - 0.01).max(0.0)));
                    }
                    Key::Character(c) if c.as_str() == "r" => live.view.reset_request = true,
                    Key::Character(c) if c.as_str() == "=" => {
                        live.view.speed = (live.view.speed * 2.0).min(4.0)
                    }
                    Key::Character(c) if c.as_str() == "-" => {
                        live.view.speed = (live.view.speed / 2.0).max(1.0 / 128.0)
                    }
                    _ => {}
                }
            }
            WindowEvent::MouseInput { state, button, .. } => {
                if state == ElementState::Pressed && !live.egui_ctx.egui_wants_pointer_input() {
                    live.drag = Some((button, live.cursor));
                } else if state == ElementState::Released {
                    live.drag = None;
                    live.view_jog = None;
                }
            }
            WindowEvent::ModifiersChanged(m) => live.shift_held = m.state().shift_key(),
            WindowEvent::CursorMoved { position, .. } => {
                let p = (position.x, position.y);
                if let Some((button, last)) = live.drag {
                    let (dx, dy) = ((p.0 - last.0) as f32, (p.1 - last.1) as f32);
                    match button {
                        // Shift+drag grabs the hub: the point of the hub's plane under the pointer
                        MouseButton::Left if live.shift_held => {
                            let (w, h) = (live.config.width, live.config.height);
                            live.view_jog = live
                                .camera
                                .pick_plane_z(p.0 as f32, p.1 as f32, w, h, 0.0)
                                .map(|v| [v.x as f64, v.y as f64]);
                        }
                        MouseButton::Left => live.camera.orbit(dx, dy),
                        _ => live.camera.pan(dx, dy),
                    }
                    live.drag = Some((button, p));
                }
                live.cursor = p;
            }
            WindowEvent::MouseWheel { delta, .. } if !consumed => {
                let steps = match delta {
                    MouseScrollDelta::LineDelta(_, y) => y,
                    MouseScrollDelta::PixelDelta(d) => d.y as f32 / 50.0,
                };
                live.camera.zoom(steps);
            }
            _ => {}
        }
    }
}
