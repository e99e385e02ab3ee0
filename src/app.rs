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

use crate::frame::{
    BeamState, ColorBy, PictureExtras, color_values, frame_data, ghost_shift, picture,
    scene_camera, static_mode_shape,
};
use crate::model::frequencies::natural_modes;
use crate::render::{Camera, Gpu, Offscreen, Renderer};
use crate::scene::Scene;
use crate::sim::thread::{SimCommand, SimThread, Snapshot};
use crate::ui::{PlotData, PlotSample, ViewState, help_ui, plots_ui, side_panel_ui};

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

/// Opens the window on `scene` and runs until it is closed.
pub fn run(scene: Scene, options: AppOptions) -> Result<()> {
    let event_loop = EventLoop::new()
        .context("cannot connect to a display (is DISPLAY set? under CI use xvfb-run)")?;
    let mut app = App {
        scene,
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

/// The physics threads and what the window last told them.
struct Physics {
    main: SimThread,
    /// The same scene unshaped, for the ghost (only when the scene is shaped).
    ghost: Option<SimThread>,
    sent_playing: bool,
    sent_speed: f64,
    /// Largest |strain| and |deflection| seen so far: the colour scale grows, never jumps down.
    color_scale: [f64; 2],
}

impl Physics {
    /// The scene without its shaper: what the ghost runs.
    fn unshaped(scene: &Scene) -> Scene {
        let mut plain = scene.clone();
        plain.shaper.kind = None;
        plain
    }

    fn start(scene: &Scene, ctx: &egui::Context) -> Self {
        let repaint =
            |c: egui::Context| -> Box<dyn Fn() + Send> { Box::new(move || c.request_repaint()) };
        let ghost = scene
            .shaper
            .kind
            .is_some()
            .then(|| SimThread::spawn(Self::unshaped(scene), repaint(ctx.clone())));
        Self {
            main: SimThread::spawn(scene.clone(), repaint(ctx.clone())),
            ghost,
            sent_playing: false,
            sent_speed: 1.0,
            color_scale: [1e-6, 1e-4],
        }
    }

    /// Sends a command to both threads.
    fn send(&self, c: SimCommand) {
        if let Some(g) = &self.ghost {
            g.send(c.clone());
        }
        self.main.send(c);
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
}

struct App {
    scene: Scene,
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
        let view = ViewState::new(
            self.scene.params.beam.length_m,
            self.scene.view.exaggeration,
        );
        let physics = Physics::start(&self.scene, &egui_ctx);
        let mut live = Live {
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
        live.view.status = mode_lines(&self.scene);
        live.view.shaper = panel_from_scene(&self.scene);
        live.view.scene_path = self.options.scene_path.clone();
        live.view.presets = scene_presets();
        Ok(live)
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

/// The shaper panel's settings for a scene's current shaper.
pub fn panel_from_scene(scene: &Scene) -> crate::ui::ShaperPanel {
    use crate::scene::resolve::{AutoOr, ShaperAxes};
    use crate::shaping::ShaperKind;
    let c = &scene.shaper;
    let mut p = crate::ui::ShaperPanel::default();
    p.kind = match &c.kind {
        None => "none".into(),
        Some(ShaperKind::ZvdN(n)) => {
            p.order = *n;
            "zvdn".into()
        }
        Some(k) => k.name(),
    };
    if let AutoOr::Value(f) = c.freq {
        p.freq_auto = false;
        p.freq_hz = f;
    }
    if let AutoOr::Value(z) = c.damping {
        p.damping_auto = false;
        p.damping = z;
    }
    p.modes = c.modes;
    p.common = c.axes == ShaperAxes::Common;
    if let Some(r) = c.rounding_s {
        p.rounding = true;
        p.rounding_ms = r * 1e3;
    }
    p
}

/// The shaper choice the panel describes, or why it cannot be one.
pub fn panel_choice(
    p: &crate::ui::ShaperPanel,
    scene: &Scene,
) -> Result<crate::scene::ShaperChoice, String> {
    use crate::scene::resolve::{AutoOr, ShaperAxes};
    use crate::shaping::{ShaperKind, ShaperOptions};
    let kind = if p.kind == "none" {
        None
    } else {
        let opts = ShaperOptions {
            order: p.order,
            ..Default::default()
        };
        Some(
            ShaperKind::parse(&p.kind, &opts)
                .ok_or_else(|| format!("unknown shaper {}", p.kind))?,
        )
    };
    if !(p.freq_hz.is_finite() && p.freq_hz > 0.0) {
        return Err(format!("frequency {} Hz: expected > 0", p.freq_hz));
    }
    if !(p.damping.is_finite() && (0.0..1.0).contains(&p.damping)) {
        return Err(format!("damping {}: expected a ratio in [0, 1)", p.damping));
    }
    if p.modes < 1 || p.modes > scene.params.beam.modes {
        return Err(format!(
            "modes {}: expected 1 to beam.modes = {}",
            p.modes, scene.params.beam.modes
        ));
    }
    Ok(crate::scene::ShaperChoice {
        kind,
        freq: if p.freq_auto {
            AutoOr::Auto
        } else {
            AutoOr::Value(p.freq_hz)
        },
        damping: if p.damping_auto {
            AutoOr::Auto
        } else {
            AutoOr::Value(p.damping)
        },
        modes: p.modes,
        axes: if p.common {
            ShaperAxes::Common
        } else {
            ShaperAxes::PerAxis
        },
        rounding_s: p.rounding.then_some(p.rounding_ms * 1e-3),
    })
}

/// What the shaper panel shows for its settings on the scene's beam: the X
/// impulses, V against f / f_design with the true modes marked, V at the true
/// mode 1, the delay and I(5 %).
pub fn shaper_info(scene: &Scene, p: &crate::ui::ShaperPanel) -> crate::ui::ShaperInfo {
    use crate::shaping::{duration_s, insensitivity, residual_vibration, sensitivity_curve};
    let fail = |e: String| crate::ui::ShaperInfo {
        error: Some(e),
        ..Default::default()
    };
    let choice = match panel_choice(p, scene) {
        Ok(c) => c,
        Err(e) => return fail(e),
    };
    let modes = match natural_modes(&scene.params) {
        Ok(m) => m,
        Err(e) => return fail(e.to_string()),
    };
    let Some(m1) = modes.first().and_then(|a| a.modes.first()).copied() else {
        return fail("the model has no modes".into());
    };
    let imp = match crate::sim::command::impulses_for(scene, &choice) {
        Ok(i) => i[0].clone(),
        Err(e) => return fail(e.to_string()),
    };
    let design_hz = if p.freq_auto { m1.freq_hz } else { p.freq_hz };
    let z = m1.damping_ratio;
    crate::ui::ShaperInfo {
        impulses: imp.iter().map(|i| (i.t_s, i.amplitude)).collect(),
        curve: sensitivity_curve(&imp, design_hz, z, 0.0, 3.0, 600)
            .iter()
            .map(|(r, v)| [*r, 100.0 * v])
            .collect(),
        true_ratios: modes[0]
            .modes
            .iter()
            .map(|m| m.freq_hz / design_hz)
            .filter(|r| *r <= 3.0)
            .collect(),
        mode1_hz: m1.freq_hz,
        vibration_pct: 100.0 * residual_vibration(&imp, m1.freq_hz, z),
        delay_s: duration_s(&imp),
        insensitivity: insensitivity(&imp, design_hz, z, 0.05),
        error: None,
    }
}

/// The identification panel's virtual experiment on the scene's beam, and
/// what was found (the app calls it when the panel asks; tests call it directly).
pub fn run_ident(scene: &Scene, state: &crate::ui::IdentState) -> crate::ui::IdentOutcome {
    use crate::sim::experiment::{Experiment, Sensor, run_experiment};
    use crate::sim::identify::{IdentifyOptions, identify};
    use crate::ui::{IdentExperiment, IdentOutcome};
    let experiment = match state.experiment {
        IdentExperiment::Decay => Experiment::Decay,
        IdentExperiment::Chirp => Experiment::Chirp(crate::motion::Sweep::Linear),
    };
    let sensor = Sensor {
        noise: state.noise,
        ..Default::default()
    };
    let fail = |e: String| IdentOutcome {
        error: Some(e),
        ..Default::default()
    };
    let rec = match run_experiment(scene, experiment, &sensor, None) {
        Ok(r) => r,
        Err(e) => return fail(e.to_string()),
    };
    let out = &rec.outputs[0].1;
    let id = match identify(
        &rec.t_s,
        &rec.hub_m,
        out,
        rec.rate_hz,
        &IdentifyOptions::default(),
    ) {
        Ok(i) => i,
        Err(e) => return fail(e.to_string()),
    };
    let mut o = IdentOutcome {
        modes: id
            .modes
            .iter()
            .map(|m| (m.mode, m.freq_hz, m.damping_ratio, m.method))
            .collect(),
        ..Default::default()
    };
    if let Some((frf, modes, c, _)) = &id.frf {
        let (lo, hi) = id.band_hz;
        for (f, h) in frf.freqs_hz.iter().zip(&frf.h) {
            if *f >= lo && *f <= hi {
                o.measured.push([*f, h.norm()]);
                let w = 2.0 * std::f64::consts::PI * f;
                o.fit
                    .push([*f, crate::ident::fit::model_at(modes, *c, w).norm()]);
            }
        }
        o.log_y = true;
    } else {
        o.measured = rec.t_s.iter().zip(out).map(|(t, y)| [*t, *y]).collect();
        if let Some(d) = &id.decay {
            let (a, sigma, _) = d.envelope;
            o.fit = rec
                .t_s
                .iter()
                .map(|t| [*t, a * (-sigma * t).exp()])
                .collect();
        }
    }
    o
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
    /// Tells the physics threads what the panels changed.
    fn advance(&mut self, scene: &mut Scene) {
        self.last_frame = Instant::now();
        let ph = &mut self.physics;
        if (self.view.length_m - scene.params.beam.length_m).abs() > 1e-9 {
            scene.params.beam.length_m = self.view.length_m;
            self.view.status = mode_lines(scene);
            self.view.shaper.dirty = true;
            // a changed parameter re-runs the scene, the trajectory kept
            ph.main.send(SimCommand::Load(Box::new(scene.clone())));
            if let Some(g) = &ph.ghost {
                g.send(SimCommand::Load(Box::new(Physics::unshaped(scene))));
            }
            ph.sent_playing = false;
        }
        scene.view.exaggeration = self.view.exaggeration;
        if self.view.reset_request {
            self.view.reset_request = false;
            ph.send(SimCommand::Reset);
            ph.sent_playing = false;
        }
        let want = self.view.playing && !self.view.static_shape;
        let snap = ph.main.snapshot();
        if want && !snap.playing && ph.sent_playing && snap.t_s >= scene.duration_s - scene.dt_s {
            // the run reached its end: loop
            ph.send(SimCommand::Reset);
            ph.sent_playing = false;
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
        self.view.error = snap.error.as_ref().map(|e| format!("{e} — press Reset"));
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
            duration_s: scene.duration_s,
        };
    }

    /// Keeps the shaper panel's diagram and curve current, and applies it when asked.
    fn shaper_panel(&mut self, scene: &mut Scene) {
        let p = &mut self.view.shaper;
        if std::mem::take(&mut p.dirty) {
            p.info = shaper_info(scene, p);
        }
        if std::mem::take(&mut p.apply_request) {
            match panel_choice(p, scene) {
                Ok(c) if p.info.error.is_none() => {
                    scene.shaper = c;
                    self.physics = Physics::start(scene, &self.egui_ctx);
                    self.view.status.push(format!("shaper applied: {}", p.kind));
                }
                // the run is kept as it was; the panel shows why
                Ok(_) => {}
                Err(e) => p.info.error = Some(e),
            }
        }
    }

    /// Runs the identification panel's experiment, and hands its result to the shaper.
    fn identification(&mut self, scene: &mut Scene) {
        if std::mem::take(&mut self.view.ident.run_request) {
            self.view.ident.outcome = Some(run_ident(scene, &self.view.ident));
        }
        if let Some((f, z)) = self.view.ident.use_request.take() {
            use crate::scene::resolve::AutoOr;
            if scene.shaper.kind.is_none() {
                scene.shaper.kind = Some(crate::shaping::ShaperKind::Zv);
            }
            scene.shaper.freq = AutoOr::Value(f);
            scene.shaper.damping = AutoOr::Value(z);
            scene.shaper.modes = 1;
            // new threads: the shaped run, and the unshaped ghost beside it
            self.physics = Physics::start(scene, &self.egui_ctx);
            self.view.shaper = panel_from_scene(scene);
            self.view
                .status
                .push(format!("shaper now designed at {f:.4} Hz, ζ = {z:.5}"));
        }
    }

    fn frame(&mut self, scene: &Scene) -> crate::render::FrameData {
        let sign = scene.params.gravity.axis_sign();
        let color_by = self.view.color_by;
        let snap: Arc<Snapshot> = self.physics.main.snapshot();
        if self.view.static_shape || snap.centerline.is_empty() {
            return frame_data(
                scene,
                &static_mode_shape(scene.params.beam.length_m, self.view.tip_deflection_m, sign),
                [0.0; 2],
            );
        }
        let ghost = self.physics.ghost.as_ref().map(|g| g.snapshot());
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
            ..Default::default()
        };
        let shift = ghost_shift(scene);
        if let Some(g) = &ghost
            && !g.centerline.is_empty()
        {
            extras.ghosts.push((
                BeamState {
                    centerline_rel: &g.centerline,
                    hub_m: g.point.hub_m,
                },
                shift,
            ));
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
        match crate::scene::load(&path, &[]) {
            Ok(s) => {
                *scene = s;
                self.physics = Physics::start(scene, &self.egui_ctx);
                self.camera = scene_camera(scene);
                self.view.length_m = scene.params.beam.length_m;
                self.view.exaggeration = scene.view.exaggeration;
                self.view.shaper = panel_from_scene(scene);
                self.view.status = mode_lines(scene);
                self.view.scene_path = Some(path);
                self.view.error = None;
                self.window.set_title(&format!("beamlab — {}", scene.name));
            }
            Err(e) => self.view.error = Some(format!("not opened: {e}")),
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
        self.identification(scene);
        self.shaper_panel(scene);
        self.advance(scene);
        {
            let snap = self.physics.main.snapshot();
            self.view.status.truncate(mode_lines(scene).len());
            self.view.status.push(format!("t = {:7.3} s", snap.t_s));
            self.view
                .status
                .push(format!("tip = {:+8.3} mm", snap.point.tip_m[0] * 1e3));
            if let Some(g) = &self.physics.ghost {
                let gs = g.snapshot();
                self.view.status.push(format!(
                    "unshaped ghost tip = {:+8.3} mm",
                    gs.point.tip_m[0] * 1e3
                ));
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
            side_panel_ui(ui, view, &name);
            if let Some(t) = plots_ui(ui, &view.plots) {
                view.seek_request = Some(t);
            }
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
                        let t = live.physics.main.snapshot().t_s;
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
                }
            }
            WindowEvent::CursorMoved { position, .. } => {
                let p = (position.x, position.y);
                if let Some((button, last)) = live.drag {
                    let (dx, dy) = ((p.0 - last.0) as f32, (p.1 - last.1) as f32);
                    match button {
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
