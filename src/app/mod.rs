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

use anyhow::{Context as _, Result};
use winit::application::ApplicationHandler;
use winit::event::{ElementState, MouseButton, MouseScrollDelta, WindowEvent};
use winit::event_loop::{ActiveEventLoop, EventLoop};
use winit::window::{Window, WindowId};

pub mod capture;
mod keys;
mod panels;
mod physics;
pub mod sandbox;

pub use panels::{
    command_paths, compare_rows, duration_for, mode_rows, panel_choice, panel_from_scene,
    path_edits, points_toml, run_ident, scene_values, shaper_edits, shaper_info, with_shaper_kind,
};
pub use sandbox::Sandbox;

use crate::render::{Gpu, Offscreen, Renderer};
use crate::scene::Scene;
use crate::scene::edit::SceneDoc;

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
    /// Samples per pixel of the 3D view; `None`: 4 on a GPU, 1 on a CPU rasterizer.
    pub msaa: Option<u32>,
    /// Start in presentation mode (full screen, large readouts).
    pub present: bool,
    /// Open this lesson at its first step.
    pub lesson: Option<PathBuf>,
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
    /// Whether the window is full screen (follows presentation mode).
    fullscreen: bool,
    window: Arc<Window>,
    gpu: Gpu,
    surface: wgpu::Surface<'static>,
    config: wgpu::SurfaceConfiguration,
    renderer: Renderer,
    egui_ctx: egui::Context,
    egui_state: egui_winit::State,
    egui_renderer: egui_wgpu::Renderer,
    /// Panels, physics and the scene document.
    sandbox: Sandbox,
    frames: u64,
    drag: Option<(MouseButton, (f64, f64))>,
    cursor: (f64, f64),
    /// Shift+drag in the 3D view jogs the hub.
    shift_held: bool,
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
        let caps = surface.get_capabilities(&gpu.adapter);
        // egui blends in gamma space on a plain 8-bit surface (what it
        // prefers: on a software rasterizer, blending on an sRGB target costs
        // half the frame); the 3D view draws through an sRGB view of the same
        // texture. The GL backend cannot re-view a surface: there both draw
        // on an sRGB surface.
        let gl = gpu.adapter.get_info().backend == wgpu::Backend::Gl;
        let format = caps
            .formats
            .iter()
            .copied()
            .find(|f| {
                if gl {
                    f.is_srgb()
                } else {
                    !f.is_srgb() && f.add_srgb_suffix() != *f
                }
            })
            .or_else(|| caps.formats.first().copied())
            .context("the surface offers no colour format")?;
        let scene_format = format.add_srgb_suffix();
        let size = window.inner_size();
        let config = wgpu::SurfaceConfiguration {
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            format,
            width: size.width.max(1),
            height: size.height.max(1),
            present_mode: wgpu::PresentMode::AutoVsync,
            desired_maximum_frame_latency: 2,
            alpha_mode: caps.alpha_modes[0],
            view_formats: if scene_format != format {
                vec![scene_format]
            } else {
                vec![]
            },
            color_space: Default::default(),
        };
        surface.configure(&gpu.device, &config);
        // a software rasterizer spends a third of a frame on the 4 samples
        // of MSAA: there, one sample (and no feathering in the panels) keeps
        // the sandbox at 30 frames/s
        let software = gpu.adapter.get_info().device_type == wgpu::DeviceType::Cpu;
        let samples = self.options.msaa.unwrap_or(if software { 1 } else { 4 });
        log::info!("window: {samples} sample(s) per pixel");
        let renderer = Renderer::with_samples(&gpu.device, scene_format, samples);
        let egui_ctx = egui::Context::default();
        // the panels' anti-aliasing follows the 3D view's: egui's feathered
        // edges are a fifth of a software rasterizer's frame
        egui_ctx.tessellation_options_mut(|o| o.feathering = samples > 1);
        let egui_state = egui_winit::State::new(
            egui_ctx.clone(),
            egui::ViewportId::ROOT,
            &window,
            Some(window.scale_factor() as f32),
            None,
            Some(gpu.max_texture_side() as usize),
        );
        let egui_renderer = egui_wgpu::Renderer::new(&gpu.device, format, Default::default());
        let doc = self
            .doc
            .take()
            .unwrap_or_else(|| SceneDoc::new(String::new(), None));
        let mut sandbox = Sandbox::new(
            doc,
            &self.scene,
            egui_ctx.clone(),
            self.options.scene_path.clone(),
        );
        sandbox.view.present = self.options.present;
        sandbox.view.lesson.request = self
            .options
            .lesson
            .clone()
            .map(crate::ui::lesson_card::LessonRequest::Open);
        Ok(Live {
            sandbox,
            fullscreen: false,
            shift_held: false,
            window,
            gpu,
            surface,
            config,
            renderer,
            egui_ctx,
            egui_state,
            egui_renderer,
            frames: 0,
            drag: None,
            cursor: (0.0, 0.0),
        })
    }
}

impl Live {
    fn redraw(&mut self, scene: &mut Scene, screenshot: Option<&PathBuf>) -> Result<()> {
        let theme = if self.sandbox.view.light_theme {
            egui::Theme::Light
        } else {
            egui::Theme::Dark
        };
        if self.egui_ctx.theme() != theme {
            self.egui_ctx.set_theme(theme);
        }
        self.sandbox.update(scene);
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
        let frame = self.sandbox.frame(scene);
        if self.sandbox.view.follow_hub
            && let Some(b) = frame.beams.first()
        {
            self.sandbox.camera.target.x = b.hub.x;
            self.sandbox.camera.target.y = b.hub.y;
        }
        let raw = self.egui_state.take_egui_input(&self.window);
        let name = scene.name.clone();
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
                return Ok(());
            }
        };
        let target = surface_tex.texture.create_view(&Default::default());
        let scene_target = surface_tex
            .texture
            .create_view(&wgpu::TextureViewDescriptor {
                format: Some(self.config.format.add_srgb_suffix()),
                ..Default::default()
            });
        let shot = screenshot
            .map(|_| Offscreen::with_format(&self.gpu.device, size.0, size.1, self.config.format));
        self.renderer.prepare(
            &self.gpu.device,
            &self.gpu.queue,
            &frame,
            &self.sandbox.camera,
            size,
        );
        let mut enc = self
            .gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("window frame"),
            });
        self.renderer
            .render(&mut enc, &scene_target, frame.clear_color);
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
                .render(&mut enc, &shot.srgb_view, frame.clear_color);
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
                let asked = std::mem::take(&mut live.sandbox.view.screenshot_request).then(|| {
                    (1..)
                        .map(|k| PathBuf::from(format!("beamlab-screenshot-{k}.png")))
                        .find(|p| !p.exists())
                        .expect("a free name")
                });
                let shot = if last {
                    self.options.screenshot.as_ref()
                } else {
                    asked.as_ref()
                };
                if let Err(e) = live.redraw(&mut self.scene, shot) {
                    self.error = Some(e);
                    event_loop.exit();
                    return;
                }
                // said after the frame, so the screenshot does not show it
                if let Some(p) = &asked {
                    live.sandbox.view.notice =
                        Some(format!("screenshot written to {}", p.display()));
                }
                if live.sandbox.quit {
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
            WindowEvent::MouseInput { state, button, .. } => {
                if state == ElementState::Pressed && !live.egui_ctx.egui_wants_pointer_input() {
                    live.drag = Some((button, live.cursor));
                } else if state == ElementState::Released {
                    live.drag = None;
                    live.sandbox.view_jog = None;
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
                            live.sandbox.view_jog = live
                                .sandbox
                                .camera
                                .pick_plane_z(p.0 as f32, p.1 as f32, w, h, 0.0)
                                .map(|v| [v.x as f64, v.y as f64]);
                        }
                        MouseButton::Left => live.sandbox.camera.orbit(dx, dy),
                        _ => live.sandbox.camera.pan(dx, dy),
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
                live.sandbox.camera.zoom(steps);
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
