//! The whole sandbox rendered offscreen, with no window and no display
//! (`beamlab render SCENE --ui`): the same `Sandbox`, panels, plots and 3D
//! view the window shows, the picture drawn by the same `Renderer` into the
//! central panel's texture (`view_texture`) and egui-wgpu drawing the
//! window into an `Offscreen` target and written as PNGs (and optionally a GIF). For
//! documentation and tests.
//!
//! Deterministic: playback is paused and each frame's time is reached by
//! seeking every physics thread there (the run is computed up to it), egui
//! gets the frame's time from the frame itself and no animation, and the 3D
//! view uses one sample per pixel.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::{Context as _, Result, bail};

use super::sandbox::Sandbox;
use crate::gif::GifWriter;
use crate::render::{Gpu, Offscreen};
use crate::scene::Scene;
use crate::scene::edit::SceneDoc;
use crate::sim::thread::SimCommand;
use crate::ui::action::Action;
use crate::ui::lesson_card::LessonRequest;

/// What to capture.
#[derive(Debug, Clone, PartialEq)]
pub struct UiCapture {
    /// Image size in pixels (one point per pixel).
    pub size: (u32, u32),
    /// The simulated times of the frames (s).
    pub times_s: Vec<f64>,
    /// Where frame_0000.png, … go.
    pub out_dir: PathBuf,
    /// A lesson to open and the step to show (from 0).
    pub lesson: Option<(PathBuf, usize)>,
    /// Presentation mode.
    pub present: bool,
    /// The file the scene came from.
    pub scene_path: Option<PathBuf>,
    /// Also an animated GIF of the frames, at this path and frame rate (1/s).
    pub gif: Option<(PathBuf, f64)>,
    /// Side-panel sections held open (true) or shut, by name
    /// (`ui::SECTION_NAMES`), and "canvas" for the path canvas.
    pub open: Vec<(String, bool)>,
    /// The compare panel's variants after the scene's own (shaper kinds;
    /// empty: the panel's default).
    pub compare: Vec<String>,
    /// Run the Identify panel's experiment ("decay" or "chirp") at this
    /// noise (fraction of RMS) before the frames, as its button does.
    pub identify: Option<(String, f64)>,
}

/// An option of the capture the sandbox cannot follow (an unknown section,
/// shaper kind or experiment, a lesson step it lacks): the user's to fix.
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct BadOption(pub String);

/// Longest wait for the physics threads to reach a frame's time.
const SEEK_TIMEOUT: Duration = Duration::from_secs(60);

/// Passes egui runs per captured frame: it lays out in its first pass what
/// it paints in later ones, and a new area (a card, the readouts) takes a
/// few passes to settle.
pub const SETTLE_PASSES: u32 = 6;

/// The sandbox drawn offscreen: the sandbox, its GPU, renderers and target.
/// `render_ui` makes the documentation's frames with it; the benchmarks time it.
pub struct UiRenderer {
    gpu: Gpu,
    target: Offscreen,
    /// The 3D view's renderer and the texture the central panel shows.
    view: super::view_texture::View3dTexture,
    egui_renderer: egui_wgpu::Renderer,
    ctx: egui::Context,
    /// The sandbox drawn (and the scene it shows).
    pub sandbox: Sandbox,
    zoom: f32,
    size: (u32, u32),
}

impl UiRenderer {
    /// The sandbox on `scene` (the text of `doc`) at `size` px, paused, in
    /// presentation mode or not, a lesson step open or not (see `UiCapture`).
    pub fn new(doc: SceneDoc, scene: Scene, c: &UiCapture) -> Result<Self> {
        let (w, h) = c.size;
        let gpu = Gpu::headless()?;
        // egui draws the panels and the 3D view's texture into a plain 8-bit
        // target, as into the window's surface
        let target = Offscreen::with_format(&gpu.device, w, h, wgpu::TextureFormat::Rgba8Unorm);
        let mut egui_renderer = egui_wgpu::Renderer::new(
            &gpu.device,
            wgpu::TextureFormat::Rgba8Unorm,
            super::view_texture::egui_options(),
        );
        // one sample: the frames are the same bytes on every run
        let view = super::view_texture::View3dTexture::new(
            &gpu,
            &mut egui_renderer,
            1,
            wgpu::TextureFormat::Rgba8Unorm,
        );
        let ctx = egui::Context::default();
        ctx.all_styles_mut(|s| s.animation_time = 0.0);
        // the scale presentation mode asks for, from the first pass on (the
        // screen's size in points follows it)
        let zoom = if c.present {
            super::sandbox::PRESENT_ZOOM
        } else {
            1.0
        };
        ctx.set_zoom_factor(zoom);
        let mut sandbox = Sandbox::new(doc, scene, ctx.clone(), c.scene_path.clone());
        sandbox.view.playing = false;
        sandbox.view.present = c.present;
        sandbox.view3d.picture = Some(super::view_texture::View3dTexture::callback());
        apply_options(&mut sandbox, &ctx, c)?;
        Ok(Self {
            gpu,
            target,
            view,
            egui_renderer,
            ctx,
            sandbox,
            zoom,
            size: (w, h),
        })
    }

    /// The sandbox at simulated time `t` (s), after `passes` egui passes
    /// (`SETTLE_PASSES` for a finished picture; 1 is what a window frame costs).
    pub fn frame(&mut self, t: f64, passes: u32) -> Result<image::RgbaImage> {
        let (w, h) = self.size;
        let (gpu, sandbox) = (&self.gpu, &mut self.sandbox);
        seek_all(sandbox, t)?;
        let max_side = gpu.max_texture_side() as usize;
        let zoom = self.zoom;
        let raw = |pass: u32| egui::RawInput {
            screen_rect: Some(egui::Rect::from_min_size(
                egui::Pos2::ZERO,
                egui::vec2(w as f32 / zoom, h as f32 / zoom),
            )),
            time: Some(t + 1e-3 * f64::from(pass)),
            // as the window tells egui: large text needs a large font atlas
            max_texture_side: Some(max_side),
            ..Default::default()
        };
        let name = sandbox.scene().name.clone();
        let mut out: Option<egui::FullOutput> = None;
        for pass in 0..passes.max(1) {
            // the picture first: it places the beams' labels the panels draw
            let _ = sandbox.frame();
            if let Some(o) = out.take() {
                super::upload_textures(gpu, &mut self.egui_renderer, o.textures_delta);
            }
            out = Some(self.ctx.run_ui(raw(pass), |ui| sandbox.ui(ui, &name)));
        }
        let mut out = out.expect("at least one pass ran");
        let textures = std::mem::take(&mut out.textures_delta);
        let jobs = self.ctx.tessellate(out.shapes, out.pixels_per_point);
        let to_free = super::upload_textures(gpu, &mut self.egui_renderer, textures);
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [w, h],
            pixels_per_point: out.pixels_per_point,
        };
        let frame = sandbox.frame();
        let mut enc = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("ui capture"),
            });
        // the picture into the central panel's texture, then egui draws the
        // window (the panels and that texture) in one pass, as the window does
        let view_px = sandbox.view3d.size_px(out.pixels_per_point);
        self.view.draw(
            gpu,
            &mut self.egui_renderer,
            &mut enc,
            &frame,
            &sandbox.camera,
            view_px,
        );
        let extra =
            self.egui_renderer
                .update_buffers(&gpu.device, &gpu.queue, &mut enc, &jobs, &screen);
        {
            // its own context keeps the panels' fills: black under them
            let mut pass =
                super::backdrop::egui_pass(&mut enc, &self.target.view, wgpu::Color::BLACK)
                    .forget_lifetime();
            self.egui_renderer.render(&mut pass, &jobs, &screen);
        }
        self.target.copy_to_buffer(&mut enc);
        gpu.queue.submit(extra.into_iter().chain([enc.finish()]));
        for id in &to_free {
            self.egui_renderer.free_texture(id);
        }
        Ok(self.target.read(gpu)?)
    }
}

/// Sets the sandbox up as the capture asks: panels open, compare variants,
/// an identification run, a lesson step.
fn apply_options(sandbox: &mut Sandbox, ctx: &egui::Context, c: &UiCapture) -> Result<()> {
    let bad = |m: String| anyhow::Error::from(BadOption(m));
    let (windows, sections): (Vec<_>, Vec<_>) = c
        .open
        .iter()
        .cloned()
        .partition(|(n, _)| n == "canvas" || n == "explore");
    for (name, open) in &windows {
        match name.as_str() {
            "canvas" => sandbox.view.canvas.open = *open,
            _ if *open => {
                // the window's shaper: the scene's, if it is mapped
                sandbox.features.explore.panel.shaper = sandbox.scene().shaper.name();
                sandbox.explore_now();
            }
            _ => sandbox.features.explore.panel.open = false,
        }
    }
    if !c.compare.is_empty() {
        use crate::ui::compare_panel::{MAX_VARIANTS, VariantSpec};
        let specs = c
            .compare
            .iter()
            .map(|k| VariantSpec::parse(k).map_err(|e| bad(format!("--compare {e}"))))
            .collect::<Result<Vec<_>, _>>()?;
        if specs.iter().any(|v| v.controller.is_some())
            && !matches!(
                sandbox.scene().params.hub.drive,
                crate::model::Drive::Force { servo: Some(_) }
            )
        {
            return Err(bad(
                "--compare KIND@CONTROLLER: a controller variant needs hub.drive = \"force\" and a hub.servo".into(),
            ));
        }
        if c.compare.len() >= MAX_VARIANTS {
            return Err(bad(format!(
                "--compare: at most {} variants beside the scene's own",
                MAX_VARIANTS - 1
            )));
        }
        sandbox.view.compare.extra = specs;
        sandbox.view.ask(Action::CompareChanged);
        sandbox.update();
    }
    if let Some((experiment, noise)) = &c.identify {
        use crate::ui::ident_panel::IdentExperiment;
        sandbox.features.identify.state.experiment = match experiment.as_str() {
            "decay" => IdentExperiment::Decay,
            "chirp" => IdentExperiment::Chirp,
            other => return Err(bad(format!("--identify {other}: expected decay or chirp"))),
        };
        if !(0.0..=1.0).contains(noise) {
            return Err(bad(format!(
                "--identify-noise {noise}: expected a fraction of the RMS in [0, 1]"
            )));
        }
        sandbox.features.identify.state.noise = *noise;
        sandbox
            .view
            .ask(Action::Identify(crate::ui::action::IdentifyAction::Run));
        sandbox.update();
    }
    let unknown = crate::ui::open_sections(ctx, &sections);
    if !unknown.is_empty() {
        return Err(bad(format!(
            "--open {}: expected canvas, explore or a section: {}",
            unknown.join(","),
            crate::ui::SECTION_NAMES
        )));
    }
    if let Some((path, step)) = &c.lesson {
        sandbox
            .view
            .ask(Action::Lesson(LessonRequest::Open(path.clone())));
        sandbox.update();
        if let Some(e) = &sandbox.features.lessons.view.error {
            return Err(bad(e.to_string()));
        }
        let n = sandbox.features.lessons.view.steps.len();
        if *step >= n {
            return Err(bad(format!(
                "--step {}: the lesson has steps 1 to {n}",
                step + 1
            )));
        }
        sandbox.view.ask(Action::Lesson(LessonRequest::Go(*step)));
        sandbox.update();
    }
    Ok(())
}

/// Renders the frames; returns the files written.
pub fn render_ui(doc: SceneDoc, scene: Scene, c: &UiCapture) -> Result<Vec<PathBuf>> {
    let mut r = UiRenderer::new(doc, scene, c)?;
    std::fs::create_dir_all(&c.out_dir)
        .with_context(|| format!("cannot create {}", c.out_dir.display()))?;
    let mut written = Vec::new();
    let mut gif = match &c.gif {
        Some((path, fps)) => Some(GifWriter::create(path, *fps)?),
        None => None,
    };
    for (k, &t) in c.times_s.iter().enumerate() {
        let img = r.frame(t, SETTLE_PASSES)?;
        if let Some(g) = gif.as_mut() {
            g.push(&img)?;
        }
        let path = c.out_dir.join(format!("frame_{k:04}.png"));
        img.save(&path)
            .with_context(|| format!("cannot write {}", path.display()))?;
        written.push(path);
    }
    Ok(written)
}

/// Seeks every physics thread to `t` (clamped to the run) and waits until
/// each has published it.
fn seek_all(sandbox: &mut Sandbox, t: f64) -> Result<()> {
    let (duration_s, dt_s) = (sandbox.scene().duration_s, sandbox.scene().dt_s);
    let t = t.clamp(0.0, duration_s);
    let start = Instant::now();
    // the capture holds the clock: a playing run (a lesson step plays as
    // it opens) would move on past `t` while this waits for it
    sandbox.view.playing = false;
    sandbox.update();
    sandbox.physics.send(SimCommand::Seek(t));
    let half_step = 0.5 * dt_s;
    loop {
        let reached = sandbox.physics.variants.iter().all(|v| {
            let s = v.thread.snapshot();
            // a thread still building the model of its latest program has
            // not published it (its snapshot is of an earlier program)
            let published = v.loaded(&s);
            s.error.is_some() || (published && ((s.t_s - t).abs() <= half_step || s.t_s >= s.end_s))
        });
        if reached {
            sandbox.update();
            return Ok(());
        }
        if start.elapsed() > SEEK_TIMEOUT {
            bail!(
                "the run did not reach t = {t} s within {} s",
                SEEK_TIMEOUT.as_secs()
            );
        }
        std::thread::sleep(Duration::from_millis(2));
    }
}
