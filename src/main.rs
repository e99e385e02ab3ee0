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

/// The built-in default scene (also `scenes/seed-paper-shapers.toml`): the seed beam shaped by ZV, with the unshaped run beside it as a ghost.
const DEFAULT_SCENE: &str = include_str!("../scenes/seed-paper-shapers.toml");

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
    /// Anti-aliasing of the window: 4 (MSAA in the 3D view, feathered
    /// panels) or 1 (neither). Default: 4 on a GPU, 1 on a software
    /// rasterizer, where 4 costs a third of the frame rate.
    #[arg(long = "window-msaa", value_parser = clap::builder::PossibleValuesParser::new(["1", "4"]))]
    window_msaa: Option<String>,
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
    /// Identify natural frequencies and damping from a CSV record, or from a virtual experiment on a scene.
    Identify(IdentifyArgs),
}

/// `beamlab identify` arguments.
#[derive(Args, Debug)]
struct IdentifyArgs {
    /// A CSV record, or a scene (with --experiment).
    file: PathBuf,
    /// On a scene: decay, chirp or multisine.
    #[arg(long)]
    experiment: Option<String>,
    /// Chirp sweep: linear or exponential.
    #[arg(long, default_value = "linear")]
    sweep: String,
    /// Experiment: sensor sample rate (Hz).
    #[arg(long, default_value_t = 100.0)]
    rate: f64,
    /// Experiment: noise as a fraction of each channel's RMS.
    #[arg(long, default_value_t = 0.0)]
    noise: f64,
    /// Experiment: measurement point(s), distance from the tip (m), comma-separated; the first is analysed.
    #[arg(long, value_delimiter = ',', default_value = "0.01")]
    at: Vec<f64>,
    /// Experiment: noise seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Experiment: decay length or sweep length (s).
    #[arg(long)]
    duration: Option<f64>,
    /// Experiment: also write the record as CSV (t, hub_x, one column per point).
    #[arg(long)]
    csv: Option<PathBuf>,
    /// CSV: the time column.
    #[arg(long, default_value = "t")]
    time: String,
    /// CSV: the hub column.
    #[arg(long, default_value = "hub_x")]
    input: String,
    /// CSV: the deflection column.
    #[arg(long, default_value = "defl_x")]
    output: String,
    /// CSV: what the hub column is, position or acceleration.
    #[arg(long, default_value = "position")]
    input_kind: String,
    /// CSV: units of the hub and deflection columns when the headers do not say (m or mm).
    #[arg(long)]
    units: Option<String>,
    /// Modes to identify.
    #[arg(long, default_value_t = 2)]
    modes: usize,
    /// Frequency band LO,HI (Hz).
    #[arg(long, value_delimiter = ',')]
    band: Vec<f64>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
    /// Design this shaper from the identified mode 1.
    #[arg(long)]
    design: Option<String>,
    /// Write the decay or FRF figure with the fit (.svg or .png).
    #[arg(long)]
    plot: Option<PathBuf>,
    /// CSV: drive this scene's model with the measured hub signal and compare deflections.
    #[arg(long)]
    validate: Option<PathBuf>,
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
                None => scene::load_str(
                    DEFAULT_SCENE,
                    "scenes/seed-paper-shapers.toml (built in)",
                    &o.set,
                )?,
            };
            if cli.screenshot.is_some() && cli.exit_after_frames.is_none() {
                return Err(BadInput("--screenshot needs --exit-after-frames N".into()).into());
            }
            // the text the window edits and saves: the file (or the built-in
            // scene) with the --set overrides written in
            let mut doc = match &cli.scene {
                Some(p) => scene::edit::SceneDoc::open(p)?.0,
                None => scene::edit::SceneDoc::new(DEFAULT_SCENE, None),
            };
            let edits: Vec<scene::edit::Edit> = o
                .set
                .iter()
                .filter_map(|kv| kv.split_once('='))
                .map(|(k, v)| scene::edit::Edit::set(k.trim(), v.trim()))
                .collect();
            if !edits.is_empty() {
                doc.apply(&edits)
                    .map_err(|e| BadInput(format!("--set {e}")))?;
            }
            beamlab::app::run(
                doc,
                scene,
                beamlab::app::AppOptions {
                    exit_after_frames: cli.exit_after_frames,
                    screenshot: cli.screenshot,
                    size: cli.size.unwrap_or((1280, 800)),
                    msaa: cli.window_msaa.as_deref().and_then(|m| m.parse().ok()),
                    scene_path: Some(
                        cli.scene
                            .clone()
                            .unwrap_or_else(|| "scenes/seed-paper-shapers.toml".into()),
                    ),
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
        Some(Command::Identify(args)) => identify_cmd(&args, &o),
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
        let out = shaper_report(&name, &imp, freq, damping, a.tolerance);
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

/// The `shaper` JSON of interface.md for a designed impulse list.
fn shaper_report(
    kind: &str,
    imp: &[Impulse],
    freq: f64,
    damping: f64,
    vtol: f64,
) -> serde_json::Value {
    let v = |r: f64| residual_vibration(imp, r * freq, damping);
    serde_json::json!({
        "kind": kind, "freq_hz": freq, "damping_ratio": damping,
        "impulses": imp.iter().map(|i| serde_json::json!({"t": i.t_s, "a": i.amplitude})).collect::<Vec<_>>(),
        "duration_s": duration_s(imp),
        "insensitivity": insensitivity(imp, freq, damping, vtol),
        "vibration_at": {"0.9": v(0.9), "1.0": v(1.0), "1.1": v(1.1)},
    })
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

fn identify_cmd(a: &IdentifyArgs, o: &Overrides) -> Result<(), Failure> {
    use beamlab::ident::frf::InputKind;
    use beamlab::motion::Sweep;
    use beamlab::sim::experiment::{Experiment, Sensor, run_experiment};
    use beamlab::sim::identify::{IdentifyOptions, identify};
    let bad = |m: String| Failure::from(BadInput(m));
    let is_scene = a.experiment.is_some() || a.file.extension().is_some_and(|e| e == "toml");
    if a.modes == 0 || a.modes > 6 {
        return Err(bad(format!("--modes {}: expected 1 to 6", a.modes)));
    }
    let band = match a.band.as_slice() {
        [] => None,
        [lo, hi] => Some((*lo, *hi)),
        other => return Err(bad(format!("--band {other:?}: expected LO,HI in Hz"))),
    };
    let input_kind = match a.input_kind.as_str() {
        "position" => InputKind::Position,
        "acceleration" => InputKind::Acceleration,
        k => {
            return Err(bad(format!(
                "--input-kind {k}: expected position or acceleration"
            )));
        }
    };
    let (t, input, output, rate, label) = if is_scene {
        let scene = load(&a.file, o)?;
        let experiment = match a.experiment.as_deref().unwrap_or("decay") {
            "decay" => Experiment::Decay,
            "chirp" => Experiment::Chirp(match a.sweep.as_str() {
                "linear" => Sweep::Linear,
                "exponential" => Sweep::Exponential,
                s => return Err(bad(format!("--sweep {s}: expected linear or exponential"))),
            }),
            "multisine" => Experiment::Multisine,
            e => {
                return Err(bad(format!(
                    "--experiment {e}: expected decay, chirp or multisine"
                )));
            }
        };
        if !(a.rate.is_finite() && a.rate > 0.0 && a.rate <= 1.0 / scene.dt_s) {
            return Err(bad(format!(
                "--rate {}: expected a rate in (0, {}] Hz (one sample per sim.dt at most)",
                a.rate,
                1.0 / scene.dt_s
            )));
        }
        if !(a.noise.is_finite() && (0.0..=1.0).contains(&a.noise)) {
            return Err(bad(format!(
                "--noise {}: expected a fraction in [0, 1]",
                a.noise
            )));
        }
        let l = scene.params.beam.length_m;
        if let Some(z) =
            a.at.iter()
                .find(|z| !(z.is_finite() && **z >= 0.0 && **z < l))
        {
            return Err(bad(format!(
                "--at {z}: expected a distance from the tip in [0, {l}) m"
            )));
        }
        if let Some(d) = a.duration
            && !(d.is_finite() && d > 0.0 && d <= 3600.0)
        {
            return Err(bad(format!("--duration {d}: expected (0, 3600] s")));
        }
        let sensor = Sensor {
            rate_hz: a.rate,
            from_tip_m: a.at.clone(),
            noise: a.noise,
            seed: a.seed,
        };
        let rec = run_experiment(&scene, experiment, &sensor, a.duration)?;
        if let Some(p) = &a.csv {
            let mut w = std::io::BufWriter::new(
                std::fs::File::create(p)
                    .with_context(|| format!("cannot create {}", p.display()))?,
            );
            let names: Vec<&str> = rec.outputs.iter().map(|o| o.0.as_str()).collect();
            writeln!(w, "t,hub_x,{}", names.join(","))?;
            for i in 0..rec.t_s.len() {
                let vals: Vec<String> = rec.outputs.iter().map(|o| o.1[i].to_string()).collect();
                writeln!(w, "{},{},{}", rec.t_s[i], rec.hub_m[i], vals.join(","))?;
            }
            w.flush()?;
        }
        let out = rec.outputs[0].1.clone();
        let label = format!(
            "{} ({} experiment on the simulated beam, {} noise)",
            scene.name,
            a.experiment.as_deref().unwrap_or("decay"),
            a.noise
        );
        (rec.t_s, rec.hub_m, out, rec.rate_hz, label)
    } else {
        let scale = match a.units.as_deref() {
            None | Some("m") => None,
            Some("mm") => Some(1e-3),
            Some(u) => return Err(bad(format!("--units {u}: expected m or mm"))),
        };
        let text = std::fs::read_to_string(&a.file)
            .map_err(|e| bad(format!("{}: cannot read: {e}", a.file.display())))?;
        let rec = beamlab::ident::record::read_csv(
            &text,
            &a.file.display().to_string(),
            &a.time,
            &a.input,
            std::slice::from_ref(&a.output),
            scale,
        )
        .map_err(|e| bad(e.to_string()))?;
        let out = rec.outputs[0].1.clone();
        (
            rec.t_s,
            rec.input,
            out,
            rec.rate_hz,
            a.file.display().to_string(),
        )
    };
    let opts = IdentifyOptions {
        modes: a.modes,
        band_hz: band,
        input_kind,
    };
    let id = identify(&t, &input, &output, rate, &opts).map_err(|e| bad(e.to_string()))?;
    let shaper_json = match &a.design {
        None => None,
        Some(kind) => {
            let m = id
                .modes
                .iter()
                .find(|m| m.mode == 1)
                .ok_or_else(|| bad("no mode 1 identified to design from".into()))?;
            let k = ShaperKind::parse(kind, &ShaperOptions::default()).ok_or_else(|| {
                bad(format!(
                    "--design {kind}: expected one of {}",
                    ShaperKind::NAMES
                ))
            })?;
            let z = if k.undamped_only() {
                0.0
            } else {
                m.damping_ratio
            };
            let imp = k.design(m.freq_hz, z).map_err(|e| bad(e.to_string()))?;
            Some(shaper_report(
                &k.name(),
                &imp,
                m.freq_hz,
                z,
                beamlab::shaping::EI_VTOL,
            ))
        }
    };
    let validation = match &a.validate {
        None => None,
        Some(scene_path) => Some(validate(
            &load(scene_path, o)?,
            &t,
            &input,
            &output,
            rate,
            a.at.first().copied().unwrap_or(0.01),
        )?),
    };
    if let Some(p) = &a.plot {
        identification_figure(&id, &t, &output, &validation, &label)
            .save(p)
            .map_err(|e| bad(format!("--plot: {e}")))?;
    }
    if a.json {
        let mut v = serde_json::json!({ "modes": id.modes });
        if let Some(s) = shaper_json {
            v["shaper"] = s;
        }
        if let Some((fit, _)) = &validation {
            v["validation"] = serde_json::json!({ "fit_pct": fit });
        }
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        println!("identified from {label}");
        println!(
            "  {} samples at {} Hz, band {:.2}–{:.2} Hz",
            t.len(),
            rate,
            id.band_hz.0,
            id.band_hz.1
        );
        for m in &id.modes {
            println!(
                "  mode {}  {:10.5} Hz   ζ = {:.6}   {}",
                m.mode, m.freq_hz, m.damping_ratio, m.method
            );
        }
        if let Some(s) = shaper_json {
            println!("  shaper {}: {}", s["kind"], s["impulses"]);
        }
        if let Some((fit, _)) = &validation {
            println!("  model validation: fit {fit:.2} % (100 × (1 − NRMSE))");
        }
    }
    Ok(())
}

/// Drives the scene's model with the measured hub position and returns the
/// fit (%, see `ident::fit_percent`) and the simulated deflection at `from_tip_m`.
fn validate(
    scene: &Scene,
    t: &[f64],
    hub: &[f64],
    measured: &[f64],
    rate: f64,
    from_tip_m: f64,
) -> Result<(f64, Vec<f64>), Failure> {
    let sim = beamlab::sim::experiment::replay_hub(scene, t[0], rate, hub, from_tip_m)?;
    Ok((beamlab::ident::fit_percent(measured, &sim), sim))
}

fn identification_figure(
    id: &beamlab::sim::identify::Identification,
    t: &[f64],
    measured: &[f64],
    validation: &Option<(f64, Vec<f64>)>,
    label: &str,
) -> beamlab::plot::Figure {
    use beamlab::plot::{Figure, Series};
    if let Some((fit, sim)) = validation {
        let pair = |v: &[f64]| t.iter().copied().zip(v.iter().copied()).collect();
        return Figure {
            title: format!("model validation: fit {fit:.1} %"),
            x_label: "time (s)".into(),
            y_label: "deflection (m)".into(),
            log_y: false,
            series: vec![
                Series {
                    name: "measured".into(),
                    points: pair(measured),
                    color: [40, 90, 200],
                    dots: false,
                },
                Series {
                    name: "simulated".into(),
                    points: pair(sim),
                    color: [200, 60, 40],
                    dots: false,
                },
            ],
        };
    }
    if let Some((frf, modes, c, _)) = &id.frf {
        let (lo, hi) = id.band_hz;
        let pts: Vec<(f64, f64)> = frf
            .freqs_hz
            .iter()
            .zip(&frf.h)
            .filter(|(f, _)| **f >= lo && **f <= hi)
            .map(|(f, h)| (*f, h.norm()))
            .collect();
        let fit: Vec<(f64, f64)> = pts
            .iter()
            .map(|(f, _)| {
                (
                    *f,
                    beamlab::ident::fit::model_at(modes, *c, 2.0 * std::f64::consts::PI * f).norm(),
                )
            })
            .collect();
        return Figure {
            title: format!("frequency response: {label}"),
            x_label: "frequency (Hz)".into(),
            y_label: "|deflection / hub acceleration| (s^2)".into(),
            log_y: true,
            series: vec![
                Series {
                    name: "measured".into(),
                    points: pts,
                    color: [40, 90, 200],
                    dots: false,
                },
                Series {
                    name: "modal fit".into(),
                    points: fit,
                    color: [200, 60, 40],
                    dots: false,
                },
            ],
        };
    }
    let mut series = Vec::new();
    if let Some((t0, x)) = &id.decay_record {
        let rate = if t.len() > 1 {
            1.0 / (t[1] - t[0])
        } else {
            1.0
        };
        series.push(Series {
            name: "measured".into(),
            points: x
                .iter()
                .enumerate()
                .map(|(i, v)| (t0 + i as f64 / rate, *v))
                .collect(),
            color: [40, 90, 200],
            dots: false,
        });
        if let Some(d) = &id.decay {
            series.push(Series {
                name: "peaks".into(),
                points: d.peaks.clone(),
                color: [30, 30, 30],
                dots: true,
            });
            let (a, s, _) = d.envelope;
            let env: Vec<(f64, f64)> = x
                .iter()
                .enumerate()
                .map(|(i, _)| {
                    let tt = t0 + i as f64 / rate;
                    (tt, a * (-s * tt).exp())
                })
                .collect();
            series.push(Series {
                name: "fitted envelope".into(),
                points: env,
                color: [200, 60, 40],
                dots: false,
            });
        }
    }
    Figure {
        title: format!("free decay: {label}"),
        x_label: "time (s)".into(),
        y_label: "deflection (m)".into(),
        log_y: false,
        series,
    }
}
