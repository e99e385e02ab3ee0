//! The window: winit + egui-winit + egui-wgpu around the shared renderer.
//!
//! The physics runs on its own thread (`sim::thread`): the window sends it
//! commands (play, pause, speed, step, seek, reset, a new scene to load) and
//! each frame takes one snapshot of every run, builds the picture from their
//! centerlines and draws it with the same `Renderer` the headless path uses
//! into a texture the size of egui's central panel (`view_texture`); the
//! central panel paints a callback that copies that texture into egui's own
//! pass (`ui::view3d`, `render::Blit`), so egui draws the panels and the
//! picture in one pass. Camera and keyboard input are egui's, read in the
//! sandbox (`ui::view3d`, `keys`). The scene, its analysis and its text are
//! the sandbox's `Session`. A shaped scene also runs unshaped on a second
//! physics thread, drawn as a ghost beside it.
//! `--exit-after-frames N` stops after N frames (smoke tests), optionally
//! writing the last frame, panels included, to a PNG.

use std::path::PathBuf;
use std::sync::Arc;

use anyhow::{Context as _, Result};
use winit::application::ApplicationHandler;
use winit::event::WindowEvent;
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::window::{Window, WindowId};

mod backdrop;
pub mod capture;
pub mod challenge_feature;
pub mod explore;
pub mod export;
mod feature;
pub mod features;
mod frame_rate;
mod identify;
pub mod identify_feature;
mod keys;
pub mod lessons;
mod live;
pub mod live_feature;
mod measured;
mod opening;
mod options;
mod panels;
mod physics;
mod pointer;
mod pole_map;
mod recorder;
mod resonance;
pub mod resonance_feature;
mod said;
pub mod sandbox;
mod session;
mod variants;
pub mod video;
pub mod video_feature;
pub mod view_texture;

pub use identify::{RecordOpened, identified, run_ident, run_record};
pub use opening::BUSY_AFTER;
pub use options::AppOptions;
pub use panels::{
    command_paths, duration_for, mode_rows, panel_choice, panel_from_scene, path_edits,
    points_toml, scene_values, shaper_edits, shaper_info,
};
pub use pole_map::pole_map;
pub use sandbox::Sandbox;
pub use session::Session;
pub use variants::{compare_rows, variant_programs, variant_rows, with_shaper_kind};

use crate::render::{Gpu, Offscreen};
use crate::scene::Scene;
use crate::scene::edit::SceneDoc;
use crate::ui::action::Action;

/// How the window tessellates the panels, whatever the 3D view's samples:
/// feathered. egui's own pass is one sample either way, and without
/// feathering its lines of a pixel or less (the plots' curves) break into
/// dots on a software rasterizer; feathering costs llvmpipe a little of
/// its frame, which the plots are worth.
pub fn panel_tessellation() -> egui::epaint::TessellationOptions {
    egui::epaint::TessellationOptions {
        feathering: true,
        ..Default::default()
    }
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
    // a recording still under way when the window closed is finished, not lost
    if let Some(r) = app.state.take().and_then(|l| l.recorder) {
        match r.finish() {
            Ok((path, n)) => println!("GIF written to {} ({n} frames)", path.display()),
            Err(e) => eprintln!("the GIF was not written: {e}"),
        }
    }
    match app.error {
        Some(e) => Err(e),
        None => Ok(()),
    }
}

struct Live {
    /// Whether the window is full screen (follows presentation mode).
    fullscreen: bool,
    window: Arc<Window>,
    gpu: Gpu,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    /// The 3D view's renderer and the texture the central panel shows.
    view: view_texture::View3dTexture,
    /// The GIF being recorded (Record GIF).
    recorder: Option<recorder::Recorder>,
    egui_ctx: egui::Context,
    egui_state: egui_winit::State,
    egui_renderer: egui_wgpu::Renderer,
    /// Panels, physics and the scene document.
    sandbox: Sandbox,
    /// The panels' colour, which the pass clears to (`backdrop`).
    backdrop: backdrop::Backdrop,
    frames: u64,
    /// The frames since the third (start-up left out), for the closing line.
    timed: frame_rate::RunTime,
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
            .with_window_icon(window_icon())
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
        let config = surface_config(&surface, &gpu, window.inner_size())?;
        surface.configure(&gpu.device, &config);
        // a software rasterizer spends a third of a frame on the 4 samples
        // of MSAA: there, one sample (and no feathering in the panels) keeps
        // the sandbox at 30 frames/s
        let software = gpu.adapter.get_info().device_type == wgpu::DeviceType::Cpu;
        let samples = self.options.msaa.unwrap_or(if software { 1 } else { 4 });
        log::info!("window: {samples} sample(s) per pixel");
        let format = config.format;
        let egui_ctx = egui::Context::default();
        egui_ctx.tessellation_options_mut(|o| *o = panel_tessellation());
        let backdrop = backdrop::Backdrop::take_panel_fill(&egui_ctx, format);
        let egui_state = egui_winit::State::new(
            egui_ctx.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            None,
            Some(gpu.max_texture_side() as usize),
        );
        let mut egui_renderer =
            egui_wgpu::Renderer::new(&gpu.device, format, view_texture::egui_options());
        let view = view_texture::View3dTexture::new(&gpu, &mut egui_renderer, samples, format);
        let doc = self
            .doc
            .take()
            .unwrap_or_else(|| SceneDoc::new(String::new(), None));
        let mut sandbox = Sandbox::new(
            doc,
            self.scene.clone(),
            egui_ctx.clone(),
            self.options.scene_path.clone(),
        );
        sandbox.view.present = self.options.present;
        sandbox.set_library(self.options.library.clone());
        sandbox.view3d.picture = Some(view_texture::View3dTexture::callback());
        self.options.ask_at_start(&mut sandbox, &egui_ctx);
        let recorder = match &self.options.record {
            Some(path) => Some(recorder::Recorder::start(path.clone())?),
            None => None,
        };
        Ok(Live {
            recorder,
            sandbox,
            fullscreen: false,
            window,
            gpu,
            surface,
            config,
            view,
            egui_ctx,
            egui_state,
            egui_renderer,
            backdrop,
            frames: 0,
            timed: Default::default(),
        })
    }
}

/// The window surface's configuration: a plain 8-bit colour format where
/// there is one (egui blends in gamma space, as it prefers: on a software
/// rasterizer, blending on an sRGB target costs half the frame; the scene
/// shader encodes sRGB itself there), vsync, the window's size.
fn surface_config(
    surface: &wgpu::Surface,
    gpu: &Gpu,
    size: winit::dpi::PhysicalSize<u32>,
) -> Result<wgpu::SurfaceConfiguration> {
    let caps = surface.get_capabilities(&gpu.adapter);
    let format = caps
        .formats
        .iter()
        .copied()
        .find(|f| !f.is_srgb())
        .or_else(|| caps.formats.first().copied())
        .context("the surface offers no colour format")?;
    Ok(wgpu::SurfaceConfiguration {
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
        format,
        width: size.width.max(1),
        height: size.height.max(1),
        present_mode: wgpu::PresentMode::AutoVsync,
        desired_maximum_frame_latency: 2,
        alpha_mode: caps.alpha_modes[0],
        view_formats: vec![],
        color_space: Default::default(),
    })
}

impl Live {
    /// Steps the sandbox for this frame and brings the window in line with
    /// it (theme, title, full screen for presentation mode); the picture,
    /// with the camera following the hub when asked.
    fn advance_sandbox(&mut self) -> crate::render::FrameData {
        let theme = if self.sandbox.view.light_theme {
            egui::Theme::Light
        } else {
            egui::Theme::Dark
        };
        if self.egui_ctx.theme() != theme {
            self.egui_ctx.set_theme(theme);
        }
        self.sandbox.update();
        if let Some(t) = self.sandbox.title.take() {
            self.window.set_title(&t);
        }
        // presentation mode is full screen; leaving it restores the window
        if self.sandbox.view.present != self.fullscreen {
            self.fullscreen = self.sandbox.view.present;
            self.window.set_fullscreen(
                self.fullscreen
                    .then_some(winit::window::Fullscreen::Borderless(None)),
            );
        }
        let frame = self.sandbox.frame();
        if self.sandbox.view.follow_hub
            && let Some(b) = frame.beams.first()
        {
            self.sandbox.camera.target.x = b.hub.x;
            self.sandbox.camera.target.y = b.hub.y;
        }
        frame
    }

    /// Draws a frame; with `capture`, also reads it back (panels and
    /// picture, as `render --ui` draws them).
    fn redraw(&mut self, capture: bool) -> Result<Option<image::RgbaImage>> {
        let frame = self.advance_sandbox();
        let raw = self.egui_state.take_egui_input(&self.window);
        let name = self.sandbox.scene().name.clone();
        let sandbox = &mut self.sandbox;
        let mut out = self.egui_ctx.run_ui(raw, |ui| sandbox.ui(ui, &name));
        self.egui_state
            .handle_platform_output(&self.window, out.platform_output);
        let ppp = out.pixels_per_point;
        let jobs = self.egui_ctx.tessellate(out.shapes, ppp);
        let to_free = upload_textures(
            &self.gpu,
            &mut self.egui_renderer,
            std::mem::take(&mut out.textures_delta),
        );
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
                return Ok(None);
            }
        };
        let target = surface_tex.texture.create_view(&Default::default());
        let shot = capture
            .then(|| Offscreen::with_format(&self.gpu.device, size.0, size.1, self.config.format));
        let mut enc = self
            .gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("window frame"),
            });
        // the picture into the central panel's texture, then egui draws the
        // window (the panels and that texture) in one pass
        let view_px = self.sandbox.view3d.size_px(ppp);
        self.view.draw(
            &self.gpu,
            &mut self.egui_renderer,
            &mut enc,
            &frame,
            &self.sandbox.camera,
            view_px,
        );
        let extra = self.egui_renderer.update_buffers(
            &self.gpu.device,
            &self.gpu.queue,
            &mut enc,
            &jobs,
            &screen,
        );
        {
            let clear = self.backdrop.clear(self.egui_ctx.theme());
            let mut pass = backdrop::egui_pass(&mut enc, &target, clear).forget_lifetime();
            self.egui_renderer.render(&mut pass, &jobs, &screen);
        }
        if let Some(shot) = shot.as_ref() {
            // the same window, drawn again into a readable texture
            {
                let clear = self.backdrop.clear(self.egui_ctx.theme());
                let mut pass = backdrop::egui_pass(&mut enc, &shot.view, clear).forget_lifetime();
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
        let img = match shot {
            Some(shot) => Some(shot.read(&self.gpu)?),
            None => None,
        };
        self.frames += 1;
        Ok(img)
    }

    /// Starts or stops the recording when Record GIF was pressed, and tells
    /// the panel how far it is.
    fn record_button(&mut self) {
        if self.sandbox.view.take(|a| *a == Action::Record) {
            self.sandbox.view.notice = Some(match self.recorder.take() {
                Some(r) => {
                    let skipped = r.skipped;
                    match r.finish() {
                        Ok((path, n)) => crate::ui::Notice::ok(format!(
                            "GIF written to {} ({n} frames at up to {} frames/s{})",
                            path.display(),
                            recorder::RECORD_FPS,
                            if skipped > 0 {
                                format!(", {skipped} skipped while the writer was busy")
                            } else {
                                String::new()
                            }
                        )),
                        Err(e) => {
                            crate::ui::Notice::problem(format!("the GIF was not written: {e}"))
                        }
                    }
                }
                None => {
                    let path = free_name("beamlab-recording", "gif");
                    match recorder::Recorder::start(path) {
                        Ok(r) => {
                            self.recorder = Some(r);
                            return self.record_button_count();
                        }
                        Err(e) => crate::ui::Notice::problem(format!("cannot record: {e}")),
                    }
                }
            });
        }
        self.record_button_count();
    }

    fn record_button_count(&mut self) {
        self.sandbox.view.recording_frames = self.recorder.as_ref().map(|r| r.frames);
    }
}

/// The first `STEM-N.EXT` (N = 1, 2, ...) not in the working directory.
fn free_name(stem: &str, ext: &str) -> PathBuf {
    (1..)
        .map(|k| PathBuf::from(format!("{stem}-{k}.{ext}")))
        .find(|p| !p.exists())
        .expect("a free name")
}

/// Uploads egui's new and changed textures; returns those to free once the
/// frame is drawn (the window and the offscreen capture alike).
fn upload_textures(
    gpu: &Gpu,
    r: &mut egui_wgpu::Renderer,
    mut textures: egui::TexturesDelta,
) -> Vec<egui::TextureId> {
    for (id, deltas) in &textures.set {
        for delta in deltas {
            r.update_texture(&gpu.device, &gpu.queue, *id, delta);
        }
    }
    let free = std::mem::take(&mut textures.free).into_iter().collect();
    textures.clear();
    free
}

/// The window icon (assets/icon.png, drawn by assets/make_icon.py).
fn window_icon() -> Option<winit::window::Icon> {
    let img = image::load_from_memory(include_bytes!("../../assets/icon.png"))
        .ok()?
        .to_rgba8();
    let (w, h) = img.dimensions();
    winit::window::Icon::from_rgba(img.into_raw(), w, h).ok()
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
        // all input goes to egui; the sandbox reads the 3D view's from it
        let _ = live.egui_state.on_window_event(&live.window, &event);
        match event {
            // unsaved edits: ask first (the sandbox shows the question)
            WindowEvent::CloseRequested => {
                if live.sandbox.request_close() {
                    event_loop.exit();
                } else {
                    live.window.request_redraw();
                }
            }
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
                // F12: this frame, panels included, to the first free
                // beamlab-screenshot-N.png in the working directory
                let asked = live
                    .sandbox
                    .view
                    .take(|a| *a == Action::Screenshot)
                    .then(|| free_name("beamlab-screenshot", "png"));
                let shot = if last {
                    self.options.screenshot.clone()
                } else {
                    asked.clone()
                };
                let now = std::time::Instant::now();
                let record_due = live.recorder.as_ref().is_some_and(|r| r.due(now));
                let img = match live.redraw(shot.is_some() || record_due) {
                    Ok(img) => img,
                    Err(e) => {
                        self.error = Some(e);
                        event_loop.exit();
                        return;
                    }
                };
                if let (Some(img), Some(path)) = (&img, &shot) {
                    if let Err(e) = img.save(path) {
                        if last {
                            self.error = Some(anyhow::anyhow!(
                                "cannot write the screenshot {}: {e}",
                                path.display()
                            ));
                            event_loop.exit();
                            return;
                        }
                        live.sandbox.view.notice = Some(crate::ui::Notice::problem(format!(
                            "cannot write the screenshot {}: {e}",
                            path.display()
                        )));
                    } else {
                        log::info!("screenshot written to {}", path.display());
                        // said after the frame, so the screenshot does not show it
                        if asked.is_some() {
                            live.sandbox.view.notice = Some(crate::ui::Notice::ok(format!(
                                "screenshot written to {}",
                                path.display()
                            )));
                        }
                    }
                }
                if let (Some(img), true, Some(r)) = (img, record_due, live.recorder.as_mut()) {
                    r.push(img, now);
                }
                live.record_button();
                if live.sandbox.quit {
                    event_loop.exit();
                    return;
                }
                live.timed.frame(live.frames);
                if last {
                    println!(
                        "window: {} frames on {}{}",
                        live.frames,
                        live.gpu.adapter_summary(),
                        live.timed.summary()
                    );
                    event_loop.exit();
                    return;
                }
                live.window.request_redraw();
            }
            _ => {}
        }
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_window_icon_decodes() {
        assert!(super::window_icon().is_some());
    }
}
