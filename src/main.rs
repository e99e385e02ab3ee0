//! The `beamlab` command line: parses the arguments and hands each subcommand
//! to its file in `commands/` (the window is `beamlab::app`).
//! Exit codes: 0 success, 2 bad input, 1 failure at run time.

use std::path::{Path, PathBuf};
use std::process::ExitCode;

use anyhow::Result;
use clap::{Args, Parser, Subcommand};

use beamlab::scene::{self, Scene, SceneError};
use beamlab::sim::run::RunError;

/// The built-in default scene (also `scenes/seed-paper-shapers.toml`): the seed beam shaped by ZV, with the unshaped run beside it as a ghost.
mod commands;

use commands::identify::identify_cmd;
use commands::render::render;
use commands::run::{compare_cmd, modes, simulate};
use commands::shaper::shaper;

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
    Identify(Box<IdentifyArgs>),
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
    /// CSV: units of the time column when its header does not say (s or ms).
    #[arg(long)]
    time_units: Option<String>,
    /// CSV: the hub column, or "none" for a free decay recorded without one.
    #[arg(long, default_value = "hub_x")]
    input: String,
    /// CSV: the output column.
    #[arg(long, default_value = "defl_x")]
    output: String,
    /// CSV: what the hub column is, position or acceleration.
    #[arg(long, default_value = "position")]
    input_kind: String,
    /// CSV: what the output column is: deflection (relative to the hub), absolute (position), acceleration (absolute, an accelerometer on the beam) or strain (any units).
    #[arg(long, default_value = "deflection")]
    output_kind: String,
    /// CSV: units of the hub and output columns when the headers do not say (m or mm; an accelerometer's m/s2 or g; strain any).
    #[arg(long)]
    units: Option<String>,
    /// CSV: units of the output column alone, overriding --units (m, mm, m/s2 or g).
    #[arg(long)]
    output_units: Option<String>,
    /// Modes to report: the lowest this many that pass the quality test.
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
    /// The figure's frequency axis.
    #[arg(long, value_enum, default_value = "log")]
    freq_axis: FreqAxis,
    /// The figure's FRF magnitude: a ratio on a log axis, or dB.
    #[arg(long, value_enum, default_value = "ratio")]
    magnitude: MagnitudeScale,
    /// CSV: drive this scene's model with the measured hub signal and compare deflections.
    #[arg(long)]
    validate: Option<PathBuf>,
}

/// A figure's frequency axis.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum FreqAxis {
    /// Linear in Hz.
    Linear,
    /// Logarithmic (decades).
    Log,
}

/// How a figure shows a response's magnitude.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
enum MagnitudeScale {
    /// |H| on a logarithmic axis.
    Ratio,
    /// 20 log₁₀ |H| (dB).
    Db,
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

/// Loads a scene with the command line's overrides, and prints its warnings.
fn load(path: &Path, o: &Overrides) -> Result<Scene, Failure> {
    let scene = scene::load(path, &o.set)?;
    for w in beamlab::sim::command::scene_warnings(&scene) {
        eprintln!("warning: {}: {w}", path.display());
    }
    Ok(scene)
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
