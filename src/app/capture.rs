//! The whole sandbox rendered offscreen, with no window and no display
//! (`beamlab render SCENE --ui`): the same `Sandbox`, panels, plots and 3D
//! view the window shows, drawn by the same `Renderer` and egui-wgpu into an
//! `Offscreen` target and written as PNGs. For documentation and tests.
//!
//! Deterministic: playback is paused and each frame's time is reached by
//! seeking every physics thread there (the run is computed up to it), egui
//! gets the frame's time from the frame itself and no animation, and the 3D
//! view uses one sample per pixel.

use std::path::PathBuf;
use std::time::{Duration, Instant};

use anyhow::{Context as _, Result, bail};

use super::sandbox::Sandbox;
use super::view_target::{VIEW_FORMAT, ViewTarget};
use crate::render::{Gpu, Offscreen, Renderer};
use crate::scene::Scene;
use crate::scene::edit::SceneDoc;
use crate::sim::thread::SimCommand;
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
}

/// Longest wait for the physics threads to reach a frame's time.
const SEEK_TIMEOUT: Duration = Duration::from_secs(60);

/// Renders the frames; returns the files written.
pub fn render_ui(doc: SceneDoc, mut scene: Scene, c: &UiCapture) -> Result<Vec<PathBuf>> {
    let (w, h) = c.size;
    let gpu = Gpu::headless()?;
    // egui draws the panels and the 3D view's texture into a plain 8-bit
    // target, as into the window's surface
    let target = Offscreen::with_format(&gpu.device, w, h, wgpu::TextureFormat::Rgba8Unorm);
    let mut renderer = Renderer::with_samples(&gpu.device, VIEW_FORMAT, 1);
    let mut view: Option<ViewTarget> = None;
    let mut egui_renderer = egui_wgpu::Renderer::new(
        &gpu.device,
        wgpu::TextureFormat::Rgba8Unorm,
        Default::default(),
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
    let mut sandbox = Sandbox::new(doc, &scene, ctx.clone(), c.scene_path.clone());
    sandbox.view.playing = false;
    sandbox.view.present = c.present;
    if let Some((path, _)) = &c.lesson {
        sandbox.view.lesson.request = Some(LessonRequest::Open(path.clone()));
        sandbox.update(&mut scene);
        if let Some(e) = &sandbox.view.lesson.error {
            bail!("{e}");
        }
    }
    if let Some((_, step)) = c.lesson {
        let n = sandbox.view.lesson.steps.len();
        if step >= n {
            bail!("--step {}: the lesson has steps 1 to {n}", step + 1);
        }
        sandbox.view.lesson.request = Some(LessonRequest::Go(step));
        sandbox.update(&mut scene);
    }
    std::fs::create_dir_all(&c.out_dir)
        .with_context(|| format!("cannot create {}", c.out_dir.display()))?;
    let max_side = gpu.max_texture_side() as usize;
    let mut written = Vec::new();
    for (k, &t) in c.times_s.iter().enumerate() {
        seek_all(&mut sandbox, &mut scene, t)?;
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
        // egui lays out in its first pass what it paints in later ones, and
        // a new area (a card, the readouts) takes a few passes to settle; the
        // 3D view's texture follows the central panel's size as it settles
        let name = scene.name.clone();
        let mut out = None;
        for pass in 0..6 {
            let px = sandbox.view3d.size_px(zoom);
            sandbox.view3d.texture = Some(ViewTarget::ensure(
                &mut view,
                &gpu,
                &mut egui_renderer,
                px,
                (w, h),
            ));
            // the picture first: it places the beams' labels the panels draw
            let _ = sandbox.frame(&scene);
            if let Some(o) = out.take() {
                let o: egui::FullOutput = o;
                super::upload_textures(&gpu, &mut egui_renderer, o.textures_delta);
            }
            out = Some(ctx.run_ui(raw(pass), |ui| sandbox.ui(ui, &name)));
        }
        let mut out = out.expect("six passes ran");
        let textures = std::mem::take(&mut out.textures_delta);
        let jobs = ctx.tessellate(out.shapes, out.pixels_per_point);
        let to_free = super::upload_textures(&gpu, &mut egui_renderer, textures);
        let screen = egui_wgpu::ScreenDescriptor {
            size_in_pixels: [w, h],
            pixels_per_point: out.pixels_per_point,
        };
        let frame = sandbox.frame(&scene);
        let mut enc = gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("ui capture"),
            });
        let view = view.as_ref().expect("made in the first pass");
        view.draw(&gpu, &mut renderer, &mut enc, &frame, &sandbox.camera);
        let extra = egui_renderer.update_buffers(&gpu.device, &gpu.queue, &mut enc, &jobs, &screen);
        {
            let mut pass =
                super::egui_pass(&mut enc, &target.view, frame.clear_color).forget_lifetime();
            egui_renderer.render(&mut pass, &jobs, &screen);
        }
        target.copy_to_buffer(&mut enc);
        gpu.queue.submit(extra.into_iter().chain([enc.finish()]));
        for id in &to_free {
            egui_renderer.free_texture(id);
        }
        let img = target.read(&gpu)?;
        let path = c.out_dir.join(format!("frame_{k:04}.png"));
        img.save(&path)
            .with_context(|| format!("cannot write {}", path.display()))?;
        written.push(path);
    }
    Ok(written)
}

/// Seeks every physics thread to `t` (clamped to the run) and waits until
/// each has published it.
fn seek_all(sandbox: &mut Sandbox, scene: &mut Scene, t: f64) -> Result<()> {
    let t = t.clamp(0.0, scene.duration_s);
    let start = Instant::now();
    sandbox.update(scene);
    sandbox.physics.send(SimCommand::Seek(t));
    let half_step = 0.5 * scene.dt_s;
    loop {
        let reached = sandbox.physics.variants.iter().all(|v| {
            let s = v.thread.snapshot();
            s.error.is_some() || (s.t_s - t).abs() <= half_step || s.t_s >= s.end_s
        });
        if reached {
            sandbox.update(scene);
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
