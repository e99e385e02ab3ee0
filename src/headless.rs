//! Offscreen frames → PNG / GIF, through the same renderer the window uses.
//!
//! A sequence simulates the scene at its fixed dt (and, for a ghost, the same
//! scene under another shaper), keeps the beam's state at every frame time,
//! fixes the colour scale over the whole sequence so frames are comparable,
//! then renders each frame, writing PNGs on a second thread while the next
//! frame renders, and optionally an animated GIF.

use std::path::{Path, PathBuf};
use std::sync::mpsc;

use glam::Vec3;
use image::ImageEncoder;

use crate::frame::{
    BeamState, ColorBy, PictureExtras, color_values, picture, scene_camera, side_by_side_step,
};
use crate::gif::GifWriter;
use crate::motion::Trajectory;
use crate::render::offscreen::OFFSCREEN_FORMAT;
use crate::render::{Camera, DrawData, FrameData, Gpu, GpuError, Offscreen, OverlayText, Renderer};
use crate::scene::{Scene, ShaperChoice};
use crate::sim::RunError;
use crate::sim::command::{impulses_for, scene_trajectory, shape};
use crate::sim::stepper::Stepper;

/// A headless drawing context: a device, a renderer and a target of one size.
#[derive(Debug)]
pub struct Headless {
    /// The device.
    pub gpu: Gpu,
    /// The renderer (sRGB offscreen format).
    pub renderer: Renderer,
    /// The target.
    pub target: Offscreen,
    /// The last frame's draw data (refilled each frame).
    pub draw: DrawData,
}

impl Headless {
    /// Opens a device and a `width`×`height` target, single-sampled (deterministic mode).
    pub fn new(width: u32, height: u32) -> Result<Self, GpuError> {
        Self::with_samples(width, height, 1)
    }

    /// Opens a device and a target with `samples` per pixel (4: the beautiful mode).
    pub fn with_samples(width: u32, height: u32, samples: u32) -> Result<Self, GpuError> {
        let gpu = Gpu::headless()?;
        let max = gpu.max_texture_side();
        if width == 0 || height == 0 || width > max || height > max {
            return Err(GpuError::TooLarge { width, height, max });
        }
        let renderer = Renderer::with_samples(&gpu.device, OFFSCREEN_FORMAT, samples);
        let target = Offscreen::new(&gpu.device, width, height);
        Ok(Self {
            gpu,
            renderer,
            target,
            draw: DrawData::default(),
        })
    }

    /// Renders one frame and reads it back.
    pub fn render(
        &mut self,
        frame: &FrameData,
        camera: &Camera,
    ) -> Result<image::RgbaImage, GpuError> {
        let size = self.target.size;
        self.renderer.draw_data(&mut self.draw, frame, camera, size);
        self.renderer
            .upload(&self.gpu.device, &self.gpu.queue, &self.draw);
        let mut enc = self
            .gpu
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("headless frame"),
            });
        self.renderer
            .render(&mut enc, &self.target.view, &self.draw, frame.clear_color);
        self.target.copy_to_buffer(&mut enc);
        self.gpu.queue.submit([enc.finish()]);
        let mut img = self.target.read(&self.gpu)?;
        draw_overlay_texts(&mut img, &self.draw.mesh.texts);
        Ok(img)
    }
}

/// Draws the picture's overlay text (legend numbers, grid scale) with egui's
/// font, as the sandbox's painter draws it over the 3D view.
pub fn draw_overlay_texts(img: &mut image::RgbaImage, texts: &[OverlayText]) {
    use crate::plot::text::{draw, width_px};
    let (w, h) = (img.width() as f32, img.height() as f32);
    for t in texts {
        let size = t.size_px(h);
        let tw = width_px(&t.text, f64::from(size)) as f32;
        let (x, y) = t.top_left_px(w, h, tw, size);
        draw(
            img,
            &t.text,
            f64::from(x),
            f64::from(y),
            f64::from(size),
            t.srgb8(),
        );
    }
}

/// Writes an image as PNG at `dir/name`, creating `dir`.
pub fn save_png(img: &image::RgbaImage, dir: &Path, name: &str) -> std::io::Result<PathBuf> {
    std::fs::create_dir_all(dir)?;
    let path = dir.join(name);
    write_png_fast(img, &path)?;
    Ok(path)
}

/// PNG with fast compression: frame sequences are written at video rates.
fn write_png_fast(img: &image::RgbaImage, path: &Path) -> std::io::Result<()> {
    let file = std::io::BufWriter::new(std::fs::File::create(path)?);
    image::codecs::png::PngEncoder::new_with_quality(
        file,
        image::codecs::png::CompressionType::Fast,
        image::codecs::png::FilterType::Sub,
    )
    .write_image(
        img.as_raw(),
        img.width(),
        img.height(),
        image::ExtendedColorType::Rgba8,
    )
    .map_err(std::io::Error::other)
}

/// What a sequence shows.
#[derive(Debug, Clone)]
pub struct SequenceOptions {
    /// First frame time (s).
    pub from_s: f64,
    /// Last frame time (s), included when on the frame grid.
    pub to_s: f64,
    /// Frames per simulated second.
    pub fps: f64,
    /// Beam colouring.
    pub color_by: ColorBy,
    /// A second run drawn translucent: the scene under this shaper choice.
    pub ghost: Option<ShaperChoice>,
    /// The camera's target follows the hub.
    pub follow_hub: bool,
    /// Length of the tip trail (s); 0 for none.
    pub trail_s: f64,
    /// Draw the command and shaped hub paths on the floor.
    pub paths: bool,
    /// A caption written over each frame (top left), in egui's font.
    pub caption: Option<String>,
    /// Write the frame's simulated time (top right).
    pub time_overlay: bool,
}

impl Default for SequenceOptions {
    fn default() -> Self {
        Self {
            from_s: 0.0,
            to_s: f64::INFINITY,
            fps: 30.0,
            color_by: ColorBy::Solid,
            ghost: None,
            follow_hub: false,
            trail_s: 0.6,
            paths: true,
            caption: None,
            time_overlay: false,
        }
    }
}

/// The simulated state of one beam at one frame.
#[derive(Debug, Clone)]
struct BeamAt {
    centerline: Vec<[f64; 3]>,
    hub_m: [f64; 2],
}

/// Everything recorded for a sequence before any frame is drawn.
#[derive(Debug, Clone)]
pub struct Recording {
    /// Frame times (s).
    pub times_s: Vec<f64>,
    main: Vec<BeamAt>,
    ghost: Vec<BeamAt>,
    /// Tip positions in world coordinates at every step (drawn exaggeration applied).
    tips: Vec<Vec3>,
    dt_s: f64,
    command_path: Vec<[f64; 2]>,
    shaped_path: Vec<[f64; 2]>,
    color_full_scale: f64,
}

/// Frame times from `from` to `to` at `fps` (to included within a millionth of a frame).
pub fn frame_times(from_s: f64, to_s: f64, fps: f64) -> Vec<f64> {
    let n = ((to_s - from_s) * fps + 1e-6).floor().max(0.0) as usize;
    (0..=n).map(|i| from_s + i as f64 / fps).collect()
}

/// One run's states at the frame times, and its command and shaped hub paths.
struct RunRecord {
    states: Vec<BeamAt>,
    command_path: Vec<[f64; 2]>,
    shaped_path: Vec<[f64; 2]>,
}

/// Simulates one run, keeping the beam's state at the frame times (and the tip every step).
fn record_run(
    scene: &Scene,
    choice: &ShaperChoice,
    times: &[f64],
    tips: Option<&mut Vec<Vec3>>,
) -> Result<RunRecord, RunError> {
    let cmd = shape(scene_trajectory(scene)?, &impulses_for(scene, choice)?);
    let mut stepper = Stepper::new(scene, cmd)?;
    let dt = scene.dt_s;
    let last = times.last().copied().unwrap_or(0.0);
    let steps = crate::sim::steps_in(last, dt);
    let mut out = Vec::with_capacity(times.len());
    let mut next = 0;
    let mut line = Vec::new();
    let ex = scene.view.exaggeration;
    let mut tips = tips;
    stepper.run(steps, 1, |s, k| -> Result<(), RunError> {
        let model = s.model();
        if let Some(t) = tips.as_deref_mut() {
            let o = model.outputs();
            t.push(Vec3::new(
                (o.hub_m[0] + ex * o.tip_deflection_m[0]) as f32,
                (o.hub_m[1] + ex * o.tip_deflection_m[1]) as f32,
                (scene.params.gravity.axis_sign() * scene.params.beam.length_m
                    + o.tip_deflection_m[2]) as f32,
            ));
        }
        while next < times.len() && crate::sim::steps_in(times[next], dt) == k {
            model.centerline_into(&mut line);
            out.push(BeamAt {
                centerline: line.clone(),
                hub_m: model.outputs().hub_m,
            });
            next += 1;
        }
        Ok(())
    })?;
    let cmd = stepper.command();
    let samples = 400;
    let end = scene.duration_s;
    let path = |f: &dyn Fn(f64) -> [f64; 2]| -> Vec<[f64; 2]> {
        (0..=samples)
            .map(|i| f(end * i as f64 / samples as f64))
            .collect()
    };
    Ok(RunRecord {
        states: out,
        command_path: path(&|t| cmd.inner.sample(t).pos_m),
        shaped_path: path(&|t| cmd.sample(t).pos_m),
    })
}

/// Simulates what a sequence needs.
pub fn record(scene: &Scene, opts: &SequenceOptions) -> Result<Recording, RunError> {
    let to = opts.to_s.min(scene.duration_s);
    let times = frame_times(opts.from_s, to, opts.fps);
    let mut tips = Vec::new();
    let RunRecord {
        states: main,
        command_path,
        shaped_path,
    } = record_run(scene, &scene.shaper, &times, Some(&mut tips))?;
    let ghost = match &opts.ghost {
        Some(c) => record_run(scene, c, &times, None)?.states,
        None => Vec::new(),
    };
    // one colour scale for the whole sequence, so frames compare
    let color_full_scale = main
        .iter()
        .chain(&ghost)
        .flat_map(|b| color_values(scene, opts.color_by, &b.centerline))
        .fold(0.0f64, |m, v| m.max(v.abs()));
    Ok(Recording {
        times_s: times,
        main,
        ghost,
        tips,
        dt_s: scene.dt_s,
        command_path,
        shaped_path,
        color_full_scale,
    })
}

/// The frame data and camera of frame `i` of a recording.
pub fn recorded_frame(
    scene: &Scene,
    rec: &Recording,
    opts: &SequenceOptions,
    i: usize,
) -> (FrameData, Camera) {
    let t = rec.times_s[i];
    let m = &rec.main[i];
    let k = crate::sim::steps_in(t, rec.dt_s);
    let k0 = crate::sim::steps_in((t - opts.trail_s).max(0.0), rec.dt_s);
    let trail: Vec<Vec3> = if opts.trail_s > 0.0 {
        // every 5th step is smooth enough for a trail and keeps it light
        rec.tips[k0.min(k)..=k.min(rec.tips.len() - 1)]
            .iter()
            .step_by(5)
            .copied()
            .collect()
    } else {
        Vec::new()
    };
    let mut extras = PictureExtras {
        color_by: opts.color_by,
        color_full_scale: rec.color_full_scale,
        ghosts: Vec::new(),
        command_path_m: if opts.paths { &rec.command_path } else { &[] },
        shaped_path_m: if opts.paths { &rec.shaped_path } else { &[] },
        trail: &trail,
        tip_marker: true,
        exaggeration: None,
        no_scale: false,
    };
    if let Some(g) = rec.ghost.get(i) {
        extras.ghosts.push((
            BeamState {
                centerline_rel: &g.centerline,
                hub_m: g.hub_m,
            },
            side_by_side_step(scene),
        ));
    }
    let frame = picture(
        scene,
        BeamState {
            centerline_rel: &m.centerline,
            hub_m: m.hub_m,
        },
        &extras,
    );
    let mut camera = scene_camera(scene);
    if opts.follow_hub {
        camera.target.x = m.hub_m[0] as f32;
        camera.target.y = m.hub_m[1] as f32;
    }
    if rec.ghost.get(i).is_some() {
        // frame both lanes
        // (×1.15 for the planar lanes 0.4 L apart, ×1.56 for the spatial 1.5 L)
        let shift = side_by_side_step(scene)[1] as f32;
        camera.target.y += 0.5 * shift;
        camera.distance_m *= 1.0 + 0.375 * shift / scene.params.beam.length_m as f32;
    }
    (frame, camera)
}

/// Why a sequence failed.
#[derive(Debug, thiserror::Error)]
pub enum CaptureError {
    /// The simulation failed.
    #[error(transparent)]
    Run(#[from] RunError),
    /// The GPU failed.
    #[error(transparent)]
    Gpu(#[from] GpuError),
    /// Writing a file failed.
    #[error("{path}: {reason}")]
    Io {
        /// The file.
        path: String,
        /// Why.
        reason: String,
    },
}

/// What a finished sequence did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SequenceStats {
    /// Frames rendered.
    pub frames: usize,
    /// Wall time of rendering and writing (s).
    pub render_s: f64,
}

/// The caption (top left) and the time (top right) over a frame, in crisp
/// anti-aliased text, sized to the frame (3.5 % of its height).
pub fn overlay(img: &mut image::RgbaImage, opts: &SequenceOptions, t_s: f64) {
    use crate::plot::text::{draw, width_px};
    let size = (0.035 * f64::from(img.height())).max(12.0);
    let margin = 0.5 * size;
    let ink = [235, 235, 235];
    if let Some(c) = &opts.caption {
        draw(img, c, margin, margin, size, ink);
    }
    if opts.time_overlay {
        let text = format!("t = {t_s:.3} s");
        let x = f64::from(img.width()) - margin - width_px(&text, size);
        draw(img, &text, x, margin, size, ink);
    }
}

/// Renders a recording: PNGs `frame_0000.png`, ... into `out_dir` (when given),
/// and an animated GIF at `gif` (when given). `progress` is called after each frame.
pub fn render_recording(
    hl: &mut Headless,
    scene: &Scene,
    rec: &Recording,
    opts: &SequenceOptions,
    out_dir: Option<&Path>,
    gif: Option<&Path>,
    progress: &mut dyn FnMut(usize),
) -> Result<SequenceStats, CaptureError> {
    let io = |path: &Path, e: &dyn std::fmt::Display| CaptureError::Io {
        path: path.display().to_string(),
        reason: e.to_string(),
    };
    if let Some(dir) = out_dir {
        std::fs::create_dir_all(dir).map_err(|e| io(dir, &e))?;
    }
    let start = std::time::Instant::now();
    let mut gif_writer = match gif {
        Some(p) => Some(GifWriter::create(p, opts.fps).map_err(|e| io(p, &e.reason))?),
        None => None,
    };
    // PNG encoding runs beside the rendering of the next frame
    let (tx, rx) = mpsc::sync_channel::<(PathBuf, image::RgbaImage)>(2);
    let writer = std::thread::spawn(move || -> Result<(), (PathBuf, String)> {
        for (path, img) in rx {
            write_png_fast(&img, &path).map_err(|e| (path.clone(), e.to_string()))?;
        }
        Ok(())
    });
    let mut result = Ok(());
    for i in 0..rec.times_s.len() {
        let (frame, camera) = recorded_frame(scene, rec, opts, i);
        let mut img = match hl.render(&frame, &camera) {
            Ok(img) => img,
            Err(e) => {
                result = Err(CaptureError::Gpu(e));
                break;
            }
        };
        overlay(&mut img, opts, rec.times_s[i]);
        if let Some(g) = gif_writer.as_mut()
            && let Err(e) = g.push(&img)
        {
            result = Err(io(g.path(), &e.reason));
            break;
        }
        if let Some(dir) = out_dir
            && tx
                .send((dir.join(format!("frame_{i:04}.png")), img))
                .is_err()
        {
            break;
        }
        progress(i + 1);
    }
    drop(tx);
    let written = writer
        .join()
        .unwrap_or_else(|_| Err((PathBuf::new(), "the PNG writer panicked".into())));
    result?;
    written.map_err(|(p, e)| io(&p, &e))?;
    drop(gif_writer);
    Ok(SequenceStats {
        frames: rec.times_s.len(),
        render_s: start.elapsed().as_secs_f64(),
    })
}
