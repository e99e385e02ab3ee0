//! The `beamlab` command line: parses arguments and calls into the library.
//! Exit codes: 0 success, 2 bad input, 1 failure at run time.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::{Context, Result};
use clap::{Args, Parser, Subcommand};

use beamlab::frame::{frame_data, scene_camera, static_mode_shape};
use beamlab::headless::{Headless, save_png};
use beamlab::model::frequencies::natural_modes;
use beamlab::scene::{self, Scene, SceneError};
use beamlab::shaping::{ShaperKind, duration_s, residual_vibration};
use beamlab::sim::run::{RunError, initial_model, run_scene};

/// The built-in default scene (also `scenes/seed-1d-beam.toml`).
const DEFAULT_SCENE: &str = include_str!("../scenes/seed-1d-beam.toml");

#[derive(Parser, Debug)]
#[command(
    name = "beamlab",
    version,
    about = "A flexible cantilever on a moving hub, and the input shapers that stop it ringing"
)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
    /// Scene to open in the sandbox (default: the seed's beam).
    scene: Option<PathBuf>,
    #[command(flatten)]
    overrides: Overrides,
    /// Quit the window after this many frames (smoke tests).
    #[arg(long)]
    exit_after_frames: Option<u64>,
    /// With --exit-after-frames: write the last frame of the window to this PNG.
    #[arg(long)]
    screenshot: Option<PathBuf>,
    /// Window size WxH in pixels.
    #[arg(long, value_parser = parse_size)]
    size: Option<(u32, u32)>,
}

#[derive(Args, Debug, Clone, Default)]
struct Overrides {
    /// Override a scene key: --set beam.modes=10 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE", global = true)]
    set: Vec<String>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run a scene headless; print the summary metrics; optionally write the time series.
    Simulate {
        /// The scene file.
        scene: PathBuf,
        /// Write the time series as CSV.
        #[arg(long)]
        csv: Option<PathBuf>,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Natural frequencies and damping ratios per bending direction.
    Modes {
        /// The scene file.
        scene: PathBuf,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Design a shaper: impulses, duration, V at 0.9/1.0/1.1 × the design frequency.
    Shaper {
        /// zv, zvd, zvdd, zvdn, mzv, ei.
        kind: String,
        /// Design frequency (Hz).
        #[arg(long)]
        freq: f64,
        /// Design damping ratio.
        #[arg(long, default_value_t = 0.0)]
        damping: f64,
        /// Order for zvdn.
        #[arg(long, default_value_t = 2)]
        order: u32,
        /// Print JSON instead of text.
        #[arg(long)]
        json: bool,
    },
    /// Render the scene offscreen to PNG (no window).
    Render {
        /// The scene file.
        scene: PathBuf,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
        /// Image size WxH.
        #[arg(long, value_parser = parse_size, default_value = "960x600")]
        size: (u32, u32),
        /// Simulated time of the frame (s); default: the instant of peak deflection.
        #[arg(long)]
        time: Option<f64>,
        /// Camera preset: iso, front, side, top.
        #[arg(long)]
        camera: Option<String>,
    },
}

fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) = s
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("{s}: expected WxH, e.g. 640x480"))?;
    let w: u32 = w
        .trim()
        .parse()
        .map_err(|_| format!("{s}: width is not a whole number"))?;
    let h: u32 = h
        .trim()
        .parse()
        .map_err(|_| format!("{s}: height is not a whole number"))?;
    if w == 0 || h == 0 {
        return Err(format!("{s}: width and height must be at least 1 pixel"));
    }
    Ok((w, h))
}

/// An error with the exit code it deserves.
struct Failure {
    code: u8,
    error: anyhow::Error,
}

impl<E: Into<anyhow::Error>> From<E> for Failure {
    fn from(e: E) -> Self {
        let error = e.into();
        let code = if error.downcast_ref::<SceneError>().is_some()
            || error.downcast_ref::<BadInput>().is_some()
        {
            2
        } else if let Some(RunError::Model(beamlab::model::ModelError::OutOfRange { .. })) =
            error.downcast_ref::<RunError>()
        {
            2
        } else if let Some(RunError::Shaper(_)) = error.downcast_ref::<RunError>() {
            2
        } else {
            1
        };
        Self { code, error }
    }
}

#[derive(Debug, thiserror::Error)]
#[error("{0}")]
struct BadInput(String);

fn main() -> ExitCode {
    env_logger::Builder::from_env(
        env_logger::Env::default().default_filter_or("warn,beamlab=info"),
    )
    .init();
    let cli = Cli::parse();
    match dispatch(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(f) => {
            eprintln!("error: {:#}", f.error);
            ExitCode::from(f.code)
        }
    }
}

fn load(path: &Path, o: &Overrides) -> Result<Scene, Failure> {
    Ok(scene::load(path, &o.set)?)
}

fn dispatch(cli: Cli) -> Result<(), Failure> {
    let o = cli.overrides.clone();
    match cli.command {
        None => {
            let scene = match &cli.scene {
                Some(p) => load(p, &o)?,
                None => {
                    scene::load_str(DEFAULT_SCENE, "scenes/seed-1d-beam.toml (built in)", &o.set)?
                }
            };
            if cli.screenshot.is_some() && cli.exit_after_frames.is_none() {
                return Err(BadInput("--screenshot needs --exit-after-frames N".into()).into());
            }
            beamlab::app::run(
                scene,
                beamlab::app::AppOptions {
                    exit_after_frames: cli.exit_after_frames,
                    screenshot: cli.screenshot,
                    size: cli.size.unwrap_or((1280, 800)),
                },
            )?;
            Ok(())
        }
        Some(Command::Simulate { scene, csv, json }) => {
            simulate(&load(&scene, &o)?, csv.as_deref(), json)
        }
        Some(Command::Modes { scene, json }) => modes(&load(&scene, &o)?, json),
        Some(Command::Shaper {
            kind,
            freq,
            damping,
            order,
            json,
        }) => shaper(&kind, freq, damping, order, json),
        Some(Command::Render {
            scene,
            out,
            size,
            time,
            camera,
        }) => render(&load(&scene, &o)?, &out, size, time, camera),
    }
}

fn simulate(scene: &Scene, csv: Option<&Path>, json: bool) -> Result<(), Failure> {
    let run = run_scene(scene)?;
    let unshaped = if scene.shaper.kind.is_some() {
        let mut plain = scene.clone();
        plain.shaper.kind = None;
        Some(run_scene(&plain)?.residual_m)
    } else {
        None
    };
    if let Some(path) = csv {
        let mut w = std::io::BufWriter::new(
            std::fs::File::create(path)
                .with_context(|| format!("cannot create {}", path.display()))?,
        );
        writeln!(
            w,
            "t,cmd_x,cmd_y,ref_x,ref_y,hub_x,hub_y,defl_x,defl_y,defl_z,kinetic_j,potential_j,dissipated_j,work_j"
        )?;
        for s in &run.samples {
            writeln!(
                w,
                "{},{},{},{},{},{},{},{},{},{},{},{},{},{}",
                s.t_s,
                s.cmd_m[0],
                s.cmd_m[1],
                s.ref_m[0],
                s.ref_m[1],
                s.hub_m[0],
                s.hub_m[1],
                s.defl_m[0],
                s.defl_m[1],
                s.defl_m[2],
                s.energy_j[0],
                s.energy_j[1],
                s.energy_j[2],
                s.energy_j[3]
            )?;
        }
        w.flush()?;
    }
    let pct = unshaped
        .map(|u| {
            if u > 0.0 {
                100.0 * run.residual_m / u
            } else {
                0.0
            }
        })
        .unwrap_or(100.0);
    let shaper = scene
        .shaper
        .kind
        .map(|k| format!("{k:?}").to_lowercase())
        .unwrap_or_else(|| "none".into());
    if json {
        let v = serde_json::json!({
            "shaper": shaper,
            "residual_m": run.residual_m,
            "residual_pct": pct,
            "settling_s": run.settling_s,
            "delay_s": run.delay_s,
            "peak_m": run.peak_m,
        });
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        println!("{}", scene.name);
        println!("  shaper            {shaper}");
        println!(
            "  residual          {:.4} mm ({pct:.2} % of unshaped)",
            run.residual_m * 1e3
        );
        println!("  peak deflection   {:.4} mm", run.peak_m * 1e3);
        match run.settling_s {
            Some(s) => println!("  settling (5 %)    {s:.3} s"),
            None => println!("  settling (5 %)    not within the run"),
        }
        println!("  shaper delay      {:.4} s", run.delay_s);
        println!(
            "  steps             {} at dt = {} s",
            (scene.duration_s / scene.dt_s).round(),
            scene.dt_s
        );
    }
    Ok(())
}

fn modes(scene: &Scene, json: bool) -> Result<(), Failure> {
    let axes = natural_modes(&scene.params).map_err(RunError::from)?;
    if json {
        let mut obj = serde_json::Map::new();
        for a in &axes {
            let list: Vec<_> = a
                .modes
                .iter()
                .map(|m| serde_json::json!({"mode": m.mode, "freq_hz": m.freq_hz, "damping_ratio": m.damping_ratio}))
                .collect();
            obj.insert(a.axis.to_string(), serde_json::Value::Array(list));
        }
        println!(
            "{}",
            serde_json::to_string_pretty(&serde_json::Value::Object(obj))?
        );
    } else {
        for a in &axes {
            println!("direction {}", a.axis);
            if let Some(f0) = a.rigid_body_hz {
                println!("  rigid body  {f0:.3e} Hz");
            }
            for m in &a.modes {
                println!(
                    "  mode {:2}  {:14.6} Hz   ζ = {:.6}",
                    m.mode, m.freq_hz, m.damping_ratio
                );
            }
        }
    }
    Ok(())
}

fn shaper(kind: &str, freq: f64, damping: f64, order: u32, json: bool) -> Result<(), Failure> {
    let k = ShaperKind::parse(kind, order).ok_or_else(|| {
        BadInput(format!(
            "unknown shaper {kind}: expected one of {}",
            ShaperKind::NAMES
        ))
    })?;
    let imp = k
        .design(freq, damping)
        .map_err(|e| BadInput(e.to_string()))?;
    let v: Vec<f64> = [0.9, 1.0, 1.1]
        .iter()
        .map(|r| residual_vibration(&imp, r * freq, damping))
        .collect();
    if json {
        let out = serde_json::json!({
            "kind": kind, "freq_hz": freq, "damping_ratio": damping,
            "impulses": imp.iter().map(|i| serde_json::json!({"t": i.t_s, "a": i.amplitude})).collect::<Vec<_>>(),
            "duration_s": duration_s(&imp),
            "vibration_at": {"0.9": v[0], "1.0": v[1], "1.1": v[2]},
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!("{kind} at {freq} Hz, ζ = {damping}");
        for i in &imp {
            println!("  t = {:.6} s   A = {:.6}", i.t_s, i.amplitude);
        }
        println!("  duration {:.6} s", duration_s(&imp));
        println!(
            "  V at 0.9 / 1.0 / 1.1 f: {:.4} / {:.4} / {:.4}",
            v[0], v[1], v[2]
        );
    }
    Ok(())
}

fn render(
    scene: &Scene,
    out: &Path,
    size: (u32, u32),
    time: Option<f64>,
    camera: Option<String>,
) -> Result<(), Failure> {
    let mut scene = scene.clone();
    if let Some(c) = camera {
        if beamlab::render::CameraPreset::parse(&c).is_none() {
            return Err(BadInput(format!("--camera {c}: expected iso, front, side or top")).into());
        }
        scene.view.camera = c;
    }
    if let Some(t) = time
        && !(t.is_finite() && (0.0..=scene.duration_s).contains(&t))
    {
        return Err(BadInput(format!(
            "--time {t}: expected a time in [0, {}] s",
            scene.duration_s
        ))
        .into());
    }
    let (centerline, hub) = if let Some(tip) = scene.view.tip_deflection_m {
        (
            static_mode_shape(
                scene.params.beam.length_m,
                tip,
                scene.params.gravity.axis_sign(),
            ),
            [0.0; 2],
        )
    } else {
        let t_frame = match time {
            Some(t) => t,
            None => {
                let run = run_scene(&scene)?;
                run.samples
                    .iter()
                    .max_by(|a, b| {
                        a.defl_m[0]
                            .hypot(a.defl_m[1])
                            .total_cmp(&b.defl_m[0].hypot(b.defl_m[1]))
                    })
                    .map(|s| s.t_s)
                    .unwrap_or(0.0)
            }
        };
        let cmd = beamlab::sim::run::shaped_command(&scene)?;
        use beamlab::motion::Trajectory;
        let mut model = initial_model(&scene, &cmd.sample(0.0)).map_err(RunError::from)?;
        let steps = (t_frame / scene.dt_s).round() as usize;
        for k in 1..=steps {
            let s = cmd.sample(k as f64 * scene.dt_s);
            model
                .step(&beamlab::model::HubInput {
                    pos_m: s.pos_m,
                    vel_m_s: s.vel_m_s,
                    acc_m_s2: s.acc_m_s2,
                    force_n: [0.0; 2],
                })
                .map_err(RunError::from)?;
        }
        let mut c = Vec::new();
        model.centerline_into(&mut c);
        (c, model.outputs().hub_m)
    };
    let mut h = Headless::new(size.0, size.1)?;
    if size.0 > h.gpu.max_texture_side() || size.1 > h.gpu.max_texture_side() {
        return Err(BadInput(format!(
            "--size {}x{}: the adapter allows at most {} pixels a side",
            size.0,
            size.1,
            h.gpu.max_texture_side()
        ))
        .into());
    }
    let frame = frame_data(&scene, &centerline, hub);
    let img = h.render(&frame, &scene_camera(&scene))?;
    let path = save_png(&img, out, "frame_0000.png")
        .with_context(|| format!("cannot write into {}", out.display()))?;
    println!(
        "rendered 1 frame to {} on {}",
        path.display(),
        h.gpu.adapter_summary()
    );
    Ok(())
}
