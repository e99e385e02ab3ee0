//! `render`: a scene's run drawn offscreen to PNG frames and an optional GIF.

use anyhow::{Context, Result};

use beamlab::frame::{frame_data, scene_camera, static_mode_shape};
use beamlab::headless::{Headless, save_png};
use beamlab::scene::{Scene, ShaperChoice};

use beamlab::shaping::ShaperKind;
use beamlab::shaping::design::ShaperOptions;
use beamlab::sim::run::run_scene;

use crate::cli::{Overrides, RenderArgs};
use crate::failure::{BadInput, Failure};

pub(crate) fn render(scene: &Scene, a: &RenderArgs, o: &Overrides) -> Result<(), Failure> {
    use beamlab::headless::{SequenceOptions, record, render_recording};
    let (scene, color_by) = checked(scene, a)?;
    let (from, to) = time_span(&scene, a)?;
    check_writable(a)?;
    if a.ui {
        return ui_capture(&scene, a, o, from, to);
    }
    let ghost = ghost_shaper(&scene, a)?;
    let opts = SequenceOptions {
        from_s: from,
        to_s: to,
        fps: a.fps,
        color_by,
        ghost,
        follow_hub: a.follow,
        caption: a.caption.clone(),
        time_overlay: a.time_overlay,
        ..Default::default()
    };
    let mut h = Headless::with_samples(a.size.0, a.size.1, a.msaa)?;
    let rec = if let Some(tip) = scene.view.tip_deflection_m {
        // a still picture of a static mode shape
        let c = static_mode_shape(
            scene.params.beam.length_m,
            tip,
            scene.params.gravity.axis_sign(),
        );
        let frame = frame_data(&scene, &c, [0.0; 2]);
        let mut img = h.render(&frame, &scene_camera(&scene))?;
        beamlab::headless::overlay(&mut img, &opts, 0.0);
        let path = save_png(&img, &a.out, "frame_0000.png")
            .with_context(|| format!("cannot write into {}", a.out.display()))?;
        println!(
            "rendered 1 frame to {} on {}",
            path.display(),
            h.gpu.adapter_summary()
        );
        return Ok(());
    } else {
        record(&scene, &opts)?
    };
    let n = rec.times_s.len();
    let bar = progress_bar(n);
    let stats = render_recording(
        &mut h,
        &scene,
        &rec,
        &opts,
        Some(&a.out),
        a.gif.as_deref(),
        &mut |i| {
            if let Some(b) = &bar {
                b.set_position(i as u64);
            }
        },
    )?;
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    println!(
        "rendered {} frame{} ({}x{}) in {:.2} s, {:.1} frames/s, to {}{} on {}",
        stats.frames,
        if stats.frames == 1 { "" } else { "s" },
        a.size.0,
        a.size.1,
        stats.render_s,
        stats.frames as f64 / stats.render_s.max(1e-9),
        a.out.display(),
        a.gif
            .as_ref()
            .map(|g| format!(" and {}", g.display()))
            .unwrap_or_default(),
        h.gpu.adapter_summary()
    );
    Ok(())
}

/// The scene with `--camera` applied and the colouring asked for, once the
/// picture's options are checked (`--color`, `--fps`, `--msaa`).
fn checked(scene: &Scene, a: &RenderArgs) -> Result<(Scene, beamlab::frame::ColorBy), Failure> {
    use beamlab::frame::ColorBy;
    let mut scene = scene.clone();
    if let Some(c) = &a.camera {
        use beamlab::scene::CameraPreset;
        scene.view.camera = CameraPreset::parse(c).ok_or_else(|| {
            BadInput(format!(
                "--camera {c}: expected {}",
                CameraPreset::NAMES.join(", ")
            ))
        })?;
    }
    let color_by = ColorBy::parse(&a.color).ok_or_else(|| {
        BadInput(format!(
            "--color {}: expected solid, strain or deflection",
            a.color
        ))
    })?;
    if !(a.fps.is_finite() && a.fps > 0.0 && a.fps <= 1000.0) {
        return Err(BadInput(format!(
            "--fps {}: expected a rate in (0, 1000] frames/s",
            a.fps
        ))
        .into());
    }
    if ![1, 4].contains(&a.msaa) {
        return Err(BadInput(format!("--msaa {}: expected 1 or 4", a.msaa)).into());
    }
    Ok((scene, color_by))
}

/// The times to render from and to (s): `--time` (one time, or "peak",
/// the tip's largest deflection), else `--from` and `--to`, all within the
/// run.
fn time_span(scene: &Scene, a: &RenderArgs) -> Result<(f64, f64), Failure> {
    let dur = scene.duration_s;
    let (from, to) = match &a.time {
        Some(t) if t == "peak" => {
            let run = run_scene(scene)?;
            let tp = run
                .samples
                .iter()
                .max_by(|p, q| {
                    p.tip_deflection_m[0]
                        .hypot(p.tip_deflection_m[1])
                        .total_cmp(&q.tip_deflection_m[0].hypot(q.tip_deflection_m[1]))
                })
                .map(|s| s.t_s)
                .unwrap_or(0.0);
            (tp, tp)
        }
        Some(t) => {
            let t: f64 = t
                .parse()
                .map_err(|_| BadInput(format!("--time {t}: expected a time in s or \"peak\"")))?;
            if !(t.is_finite() && (0.0..=dur).contains(&t)) {
                return Err(
                    BadInput(format!("--time {t}: expected a time in [0, {dur}] s")).into(),
                );
            }
            (t, t)
        }
        None => (a.from, a.to.unwrap_or(dur)),
    };
    if !(from.is_finite() && from >= 0.0 && from <= dur) {
        return Err(BadInput(format!("--from {from}: expected a time in [0, {dur}] s")).into());
    }
    if !(to.is_finite() && to <= dur) {
        return Err(BadInput(format!(
            "--to {to}: expected a time in [0, {dur}] s (sim.duration)"
        ))
        .into());
    }
    if from > to {
        return Err(BadInput(format!(
            "--from {from} is after --to {to}: expected from ≤ to"
        ))
        .into());
    }
    Ok((from, to))
}

/// An unwritable output is bad input: say so before any simulating or
/// rendering.
fn check_writable(a: &RenderArgs) -> Result<(), Failure> {
    std::fs::create_dir_all(&a.out)
        .and_then(|_| {
            let probe = a.out.join(".beamlab-write-test");
            std::fs::write(&probe, b"")?;
            std::fs::remove_file(probe)
        })
        .map_err(|e| {
            BadInput(format!(
                "--out {}: cannot write there: {e}",
                a.out.display()
            ))
        })?;
    if let Some(g) = &a.gif {
        std::fs::File::create(g)
            .map_err(|e| BadInput(format!("--gif {}: cannot write it: {e}", g.display())))?;
    }
    Ok(())
}

/// `--ghost`: the scene's shaper choice with that kind (none: unshaped),
/// drawn as a ghost beside the scene's own.
fn ghost_shaper(scene: &Scene, a: &RenderArgs) -> Result<Option<ShaperChoice>, Failure> {
    let Some(name) = &a.ghost else {
        return Ok(None);
    };
    let mut c = scene.shaper.clone();
    c.kind = if name == "none" {
        None
    } else {
        Some(
            ShaperKind::parse(name, &ShaperOptions::default()).ok_or_else(|| {
                BadInput(format!(
                    "--ghost {name}: expected none or one of {}",
                    ShaperKind::names()
                ))
            })?,
        )
    };
    Ok(Some(c))
}

/// A progress bar over `frames` frames on a terminal, none otherwise.
fn progress_bar(frames: usize) -> Option<indicatif::ProgressBar> {
    use std::io::IsTerminal;
    if std::io::stderr().is_terminal() && frames > 1 {
        let b = indicatif::ProgressBar::new(frames as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} frames  {per_sec}  eta {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Some(b)
    } else {
        None
    }
}

/// The scene `render` draws: the one given, or with `--ui --lesson` and no
/// scene, the lesson's base scene; a lesson file given as the scene is the
/// lesson (`a.lesson` is set to it). With a lesson, also the step's edits
/// (`--set` pairs): the step's own scene is what `--time` is checked
/// against. A missing scene is refused with what to give instead.
pub(crate) fn scene_to_render(
    a: &mut RenderArgs,
) -> Result<(std::path::PathBuf, Vec<String>), Failure> {
    use beamlab::scene::lesson::Lesson;
    // a lesson by its number or name, as well as by its path
    a.lesson = a
        .lesson
        .as_deref()
        .map(beamlab::scene::library::lesson_named);
    if let Some(given) = a.scene.clone() {
        if a.lesson.is_none()
            && let Ok(lesson) = Lesson::open(&given)
        {
            if !a.ui {
                return Err(BadInput(format!(
                    "{} is a lesson: draw one of its steps with --ui (--step K)",
                    given.display()
                ))
                .into());
            }
            a.lesson = Some(given);
            a.scene = Some(lesson.scene_path());
        }
    } else if let Some(path) = &a.lesson {
        a.scene = Some(Lesson::open(path)?.scene_path());
    }
    if a.step.is_some() && a.lesson.is_none() {
        return Err(BadInput("--step: a step of which lesson? give --lesson FILE".into()).into());
    }
    let scene = a.scene.clone().ok_or_else(|| {
        BadInput(
            "render needs a SCENE file (or --ui --lesson FILE, whose lesson names its scene)"
                .into(),
        )
    })?;
    let step_set = match &a.lesson {
        Some(path) => {
            let lesson = Lesson::open(path)?;
            let k = a.step.unwrap_or(1);
            lesson
                .steps
                .get(k.wrapping_sub(1))
                .map(|s| s.set.clone())
                .ok_or_else(|| {
                    BadInput(format!(
                        "--step {k}: {} has steps 1 to {}",
                        path.display(),
                        lesson.steps.len()
                    ))
                })?
        }
        None => Vec::new(),
    };
    Ok((scene, step_set))
}

/// `render --ui`: the whole sandbox at each frame time, through the same
/// sandbox and renderers as the window (see `beamlab::app::capture`).
fn ui_capture(
    scene: &Scene,
    a: &RenderArgs,
    o: &Overrides,
    from: f64,
    to: f64,
) -> Result<(), Failure> {
    use beamlab::scene::edit::{Edit, SceneDoc};
    let step = a.step.unwrap_or(1);
    if let Some(path) = &a.lesson {
        let lesson = beamlab::scene::lesson::Lesson::open(path)?;
        let n = lesson.steps.len();
        if step == 0 || step > n {
            return Err(BadInput(format!(
                "--step {step}: {} has steps 1 to {n}",
                path.display()
            ))
            .into());
        }
    }
    let scene_path = a.scene.clone().expect("scene_to_render gave a scene");
    let (mut doc, _) = SceneDoc::open(&scene_path)?;
    let edits: Vec<Edit> = Edit::from_set_pairs(&o.set);
    if !edits.is_empty() {
        doc.apply(&edits)
            .map_err(|e| BadInput(format!("--set {e}")))?;
    }
    let times_s = if to > from {
        beamlab::headless::frame_times(from, to, a.fps)
    } else {
        vec![from]
    };
    let start = std::time::Instant::now();
    let written = beamlab::app::capture::render_ui(
        doc,
        scene.clone(),
        &beamlab::app::capture::UiCapture {
            size: a.size,
            times_s,
            out_dir: a.out.clone(),
            lesson: a.lesson.clone().map(|l| (l, step - 1)),
            present: a.present,
            scene_path: Some(scene_path),
            gif: a.gif.clone().map(|g| (g, a.fps)),
            open: a
                .open
                .iter()
                .map(|n| match n.trim().strip_prefix('-') {
                    Some(shut) => (shut.to_string(), false),
                    None => (n.trim().to_string(), true),
                })
                .collect(),
            compare: a.compare.iter().map(|k| k.trim().to_string()).collect(),
            identify: a.identify.clone().map(|e| (e, a.identify_noise)),
        },
    )?;
    let secs = start.elapsed().as_secs_f64();
    println!(
        "rendered {} sandbox frame(s) ({}x{}) in {secs:.2} s, {:.1} frames/s, to {}{}",
        written.len(),
        a.size.0,
        a.size.1,
        written.len() as f64 / secs.max(1e-9),
        a.out.display(),
        a.gif
            .as_ref()
            .map(|g| format!(" and {}", g.display()))
            .unwrap_or_default(),
    );
    Ok(())
}
