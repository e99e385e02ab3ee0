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
use beamlab::shaping::design::ShaperOptions;
use beamlab::shaping::{
    Impulse, ShaperKind, custom, duration_s, insensitivity, residual_vibration, round_to_period,
};
use beamlab::sim::metrics::{Metrics, compare, evaluate};
use beamlab::sim::run::{RunError, run_scene};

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
    /// Design a shaper: impulses, duration, insensitivity, V at 0.9/1.0/1.1 × the design frequency.
    Shaper(ShaperArgs),
    /// The scene's move under several shapers, one row of metrics each.
    Compare {
        /// The scene file.
        scene: PathBuf,
        /// Comma-separated shaper kinds (none, zv, zvd, zvdd, zvdn, mzv, ei, ei2, ei3, ei-fit, ei2-fit, ei3-fit, umzv, sna).
        #[arg(long, default_value = "none,zv,zvd,zvdd", value_delimiter = ',')]
        shapers: Vec<String>,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// Render the scene offscreen to PNG (no window).
    Render(RenderArgs),
}

/// `beamlab render` arguments.
#[derive(Args, Debug)]
struct RenderArgs {
    /// The scene file.
    scene: PathBuf,
    /// Output folder for frame_0000.png, frame_0001.png, ...
    #[arg(long)]
    out: PathBuf,
    /// Image size WxH.
    #[arg(long, value_parser = parse_size, default_value = "960x600")]
    size: (u32, u32),
    /// Frames per simulated second.
    #[arg(long, default_value_t = 30.0)]
    fps: f64,
    /// First frame time (s).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    from: f64,
    /// Last frame time (s); default: the end of the run.
    #[arg(long, allow_negative_numbers = true)]
    to: Option<f64>,
    /// Render one frame at this time (s) instead of a sequence; "peak" for the instant of peak deflection.
    #[arg(long)]
    time: Option<String>,
    /// Also write the sequence as an animated GIF.
    #[arg(long)]
    gif: Option<PathBuf>,
    /// Camera preset: iso, front, side, top.
    #[arg(long)]
    camera: Option<String>,
    /// Colour the beam by solid, strain or deflection (with a legend).
    #[arg(long, default_value = "solid")]
    color: String,
    /// Draw a second run of the scene under this shaper (e.g. none) as a translucent ghost.
    #[arg(long)]
    ghost: Option<String>,
    /// Samples per pixel: 4 (beautiful, the default) or 1.
    #[arg(long, default_value_t = 4)]
    msaa: u32,
    /// Keep the camera on the hub.
    #[arg(long)]
    follow: bool,
}

/// `beamlab shaper` arguments.
#[derive(Args, Debug)]
struct ShaperArgs {
    /// zv, zvd, zvdd, zvdn, mzv, ei, ei2, ei3, ei-fit, ei2-fit, ei3-fit, umzv, sna, custom.
    kind: String,
    /// Design frequency (Hz); not used by custom.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    freq: f64,
    /// Design damping ratio.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    damping: f64,
    /// Order n for zvdn.
    #[arg(long, default_value_t = 2)]
    order: u32,
    /// Tolerable vibration V_tol of the closed-form EI family, and of the insensitivity band.
    #[arg(long, default_value_t = beamlab::shaping::EI_VTOL)]
    tolerance: f64,
    /// SNA: magnitude of the negative impulse.
    #[arg(long, default_value_t = 0.5)]
    negative: f64,
    /// custom: impulse times (s), comma-separated.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    times: Vec<f64>,
    /// custom: impulse amplitudes, comma-separated, summing to 1.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    amplitudes: Vec<f64>,
    /// Round impulse times to this controller period (s).
    #[arg(long)]
    rounding: Option<f64>,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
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
        } else if let Some(RunError::Shaper(_) | RunError::Motion(_)) =
            error.downcast_ref::<RunError>()
        {
            2
        } else if let Some(beamlab::render::GpuError::TooLarge { .. }) =
            error.downcast_ref::<beamlab::render::GpuError>()
        {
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
        Some(Command::Shaper(args)) => shaper(&args),
        Some(Command::Compare {
            scene,
            shapers,
            json,
        }) => compare_cmd(&load(&scene, &o)?, &shapers, json),
        Some(Command::Render(args)) => render(&load(&args.scene, &o)?, &args),
    }
}

fn simulate(scene: &Scene, csv: Option<&Path>, json: bool) -> Result<(), Failure> {
    let (run, m) = evaluate(scene)?;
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
    if json {
        println!("{}", serde_json::to_string_pretty(&m)?);
    } else {
        println!("{}", scene.name);
        println!("  shaper            {}", m.shaper);
        println!(
            "  residual          {:.4} mm ({:.2} % of unshaped)",
            m.residual_m * 1e3,
            m.residual_pct
        );
        println!("  peak deflection   {:.4} mm", m.peak_m * 1e3);
        match m.settling_s {
            Some(s) => println!("  settling (5 %)    {s:.3} s"),
            None => println!("  settling (5 %)    not within the run"),
        }
        println!("  shaper delay      {:.4} s", m.delay_s);
        println!("  move time         {:.4} s", m.move_time_s);
        println!("  contour error     {:.4} mm", m.contour_error_m * 1e3);
        println!(
            "  steps             {} at dt = {} s",
            (scene.duration_s / scene.dt_s).round(),
            scene.dt_s
        );
    }
    Ok(())
}

fn compare_cmd(scene: &Scene, names: &[String], json: bool) -> Result<(), Failure> {
    let opts = ShaperOptions::default();
    let mut choices = Vec::with_capacity(names.len());
    for n in names {
        let n = n.trim();
        let mut c = scene.shaper.clone();
        c.kind = if n == "none" {
            None
        } else {
            Some(ShaperKind::parse(n, &opts).ok_or_else(|| {
                BadInput(format!(
                    "--shapers: unknown shaper {n}: expected none or one of {} (custom only in a scene)",
                    ShaperKind::NAMES
                ))
            })?)
        };
        choices.push(c);
    }
    if choices.is_empty() {
        return Err(BadInput("--shapers: give at least one shaper".into()).into());
    }
    let rows: Vec<Metrics> = compare(scene, &choices)?;
    if json {
        println!("{}", serde_json::to_string_pretty(&rows)?);
        return Ok(());
    }
    println!("{}", scene.name);
    println!(
        "| shaper | residual (mm) | residual (% of unshaped) | settling 5 % (s) | delay (s) | peak (mm) | contour error (mm) |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|");
    for r in &rows {
        println!(
            "| {} | {:.3} | {:.2} | {} | {:.4} | {:.3} | {:.3} |",
            r.shaper,
            r.residual_m * 1e3,
            r.residual_pct,
            r.settling_s
                .map(|s| format!("{s:.3}"))
                .unwrap_or_else(|| "—".into()),
            r.delay_s,
            r.peak_m * 1e3,
            r.contour_error_m * 1e3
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

fn shaper(a: &ShaperArgs) -> Result<(), Failure> {
    let bad = |e: beamlab::shaping::ShaperError| Failure::from(BadInput(e.to_string()));
    let opts = ShaperOptions {
        order: a.order,
        vtol: a.tolerance,
        negative: a.negative,
    };
    if !(a.tolerance.is_finite() && a.tolerance > 0.0 && a.tolerance < 1.0) {
        return Err(BadInput(format!(
            "--tolerance {}: expected a tolerable vibration in (0, 1)",
            a.tolerance
        ))
        .into());
    }
    let kind = if a.kind == "custom" {
        ShaperKind::Custom(custom(&a.times, &a.amplitudes).map_err(bad)?)
    } else {
        if !a.times.is_empty() || !a.amplitudes.is_empty() {
            return Err(
                BadInput("--times and --amplitudes go with the custom shaper only".into()).into(),
            );
        }
        ShaperKind::parse(&a.kind, &opts).ok_or_else(|| {
            BadInput(format!(
                "unknown shaper {}: expected one of {}",
                a.kind,
                ShaperKind::NAMES
            ))
        })?
    };
    let (freq, damping) = (a.freq, a.damping);
    let mut imp: Vec<Impulse> = kind.design(freq, damping).map_err(bad)?;
    if let Some(p) = a.rounding {
        imp = round_to_period(&imp, p).map_err(bad)?;
    }
    let v: Vec<f64> = [0.9, 1.0, 1.1]
        .iter()
        .map(|r| residual_vibration(&imp, r * freq, damping))
        .collect();
    let ins = insensitivity(&imp, freq, damping, a.tolerance);
    let name = kind.name();
    if a.json {
        let out = serde_json::json!({
            "kind": name, "freq_hz": freq, "damping_ratio": damping,
            "impulses": imp.iter().map(|i| serde_json::json!({"t": i.t_s, "a": i.amplitude})).collect::<Vec<_>>(),
            "duration_s": duration_s(&imp),
            "insensitivity": ins,
            "vibration_at": {"0.9": v[0], "1.0": v[1], "1.1": v[2]},
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!("{name} at {freq} Hz, ζ = {damping}");
        for i in &imp {
            println!("  t = {:.6} s   A = {:.6}", i.t_s, i.amplitude);
        }
        println!("  duration        {:.6} s", duration_s(&imp));
        println!(
            "  insensitivity   {:.4} (band where V ≤ {} %)",
            ins,
            100.0 * a.tolerance
        );
        println!(
            "  V at 0.9 / 1.0 / 1.1 f: {:.4} / {:.4} / {:.4}",
            v[0], v[1], v[2]
        );
    }
    Ok(())
}

fn render(scene: &Scene, a: &RenderArgs) -> Result<(), Failure> {
    use beamlab::frame::ColorBy;
    use beamlab::headless::{SequenceOptions, record, render_recording};
    use std::io::IsTerminal;
    let mut scene = scene.clone();
    if let Some(c) = &a.camera {
        if beamlab::render::CameraPreset::parse(c).is_none() {
            return Err(BadInput(format!("--camera {c}: expected iso, front, side or top")).into());
        }
        scene.view.camera = c.clone();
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
    let dur = scene.duration_s;
    let (from, to) = match &a.time {
        Some(t) if t == "peak" => {
            let run = run_scene(&scene)?;
            let tp = run
                .samples
                .iter()
                .max_by(|p, q| {
                    p.defl_m[0]
                        .hypot(p.defl_m[1])
                        .total_cmp(&q.defl_m[0].hypot(q.defl_m[1]))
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
    // an unwritable output is bad input: say so before any simulating or rendering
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
    let ghost = match &a.ghost {
        None => None,
        Some(name) => {
            let mut c = scene.shaper.clone();
            c.kind = if name == "none" {
                None
            } else {
                Some(
                    ShaperKind::parse(name, &ShaperOptions::default()).ok_or_else(|| {
                        BadInput(format!(
                            "--ghost {name}: expected none or one of {}",
                            ShaperKind::NAMES
                        ))
                    })?,
                )
            };
            Some(c)
        }
    };
    let opts = SequenceOptions {
        from_s: from,
        to_s: to,
        fps: a.fps,
        color_by,
        ghost,
        follow_hub: a.follow,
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
        let img = h.render(&frame, &scene_camera(&scene))?;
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
    let bar = if std::io::stderr().is_terminal() && n > 1 {
        let b = indicatif::ProgressBar::new(n as u64);
        b.set_style(
            indicatif::ProgressStyle::with_template(
                "{bar:40} {pos}/{len} frames  {per_sec}  eta {eta}",
            )
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        Some(b)
    } else {
        None
    };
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
