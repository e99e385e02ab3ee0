//! The command line's arguments, as clap parses them: the global options,
//! the subcommands and their flags. Only types here; `main.rs` dispatches
//! and `commands/` does the work.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

#[derive(Parser, Debug)]
#[command(
    name = "beamlab",
    version,
    about = "A flexible cantilever on a moving hub, and the input shapers that stop it ringing"
)]
pub(crate) struct Cli {
    #[command(subcommand)]
    pub(crate) command: Option<Command>,
    /// Scene to open in the sandbox (default: the seed's beam).
    pub(crate) scene: Option<PathBuf>,
    #[command(flatten)]
    pub(crate) overrides: Overrides,
    /// Quit the window after this many frames (smoke tests).
    #[arg(long)]
    pub(crate) exit_after_frames: Option<u64>,
    /// With --exit-after-frames: write the last frame of the window to this PNG.
    #[arg(long)]
    pub(crate) screenshot: Option<PathBuf>,
    /// Open in presentation mode: full screen, panels hidden, large readouts (F11 toggles).
    #[arg(long)]
    pub(crate) present: bool,
    /// Record the window to this GIF from the first frame, as the Record GIF
    /// button does (stop with the button, or it ends when the window closes).
    #[arg(long, value_name = "FILE")]
    pub(crate) record: Option<PathBuf>,
    /// Open this lesson (a file in scenes/lessons/, shipped or your own; a shipped one also by its number, 3, or its name, 3-robustness-mistuned) at its first step.
    #[arg(long)]
    pub(crate) lesson: Option<PathBuf>,
    /// A folder of your own scenes (and lessons in its lessons/), listed
    /// in the menus beside the shipped ones (repeatable).
    #[arg(long, value_name = "DIR")]
    pub(crate) library: Vec<PathBuf>,
    /// Connect the Live panel to this source once the window is up (an
    /// address as `live` takes it: phyphox://HOST, serial://DEVICE,
    /// klipper://SOCKET, replay://FILE).
    #[arg(long = "live", value_name = "ADDRESS")]
    pub(crate) live_source: Option<String>,
    /// Window size WxH in pixels.
    #[arg(long, value_parser = parse_size)]
    pub(crate) size: Option<(u32, u32)>,
    /// Anti-aliasing of the window's 3D view: 4 samples (MSAA) or 1; the
    /// panels are feathered either way. Default: 4 on a GPU, 1 on a
    /// software rasterizer, where 4 costs a third of the frame rate.
    #[arg(long = "window-msaa", value_parser = clap::builder::PossibleValuesParser::new(["1", "4"]))]
    pub(crate) window_msaa: Option<String>,
}

#[derive(Args, Debug, Clone, Default)]
pub(crate) struct Overrides {
    /// Override a scene key: --set beam.modes=10 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE", global = true)]
    pub(crate) set: Vec<String>,
}

#[derive(Subcommand, Debug)]
pub(crate) enum Command {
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
    /// Robustness maps: each shaper's residual, designed for the scene's
    /// beam, over a grid of the true beam's parameters.
    Robustness(Box<RobustnessArgs>),
    /// Recommends a shaper: every kind ranked by its delay among those that
    /// keep the residual under the tolerance over the whole uncertainty box.
    Recommend(Box<RecommendArgs>),
    /// Render the scene offscreen to PNG (no window).
    Render(Box<RenderArgs>),
    /// Identify natural frequencies and damping from a record, a video of the beam, or a virtual experiment on a scene.
    Identify(Box<IdentifyArgs>),
    /// A resonance test's power spectral density per axis, as the printer
    /// firmware computes it (Welch, Kaiser β = 6, 0.5 s segments).
    Psd(Box<PsdArgs>),
    /// Fit shapers to a resonance test as the printer firmware does
    /// (Klipper's master, or its v0.13.0 release), and recommend one.
    Tune(Box<crate::cli_tune::TuneArgs>),
    /// Identify each pluck of a live source as it ends, a line (or JSON object) each.
    Live(Box<crate::cli_live::LiveArgs>),
    /// Track markers in a phone's slow-motion clip or a folder of frames:
    /// each marker's path to a fraction of a pixel, the clamp's motion
    /// subtracted, the tip's deflection in mm.
    Track(Box<crate::cli_track::TrackArgs>),
    /// Mystery beams: a teacher's class of challenges with hidden values,
    /// a student's experiments and submission, the teacher's grading.
    Challenge(Box<crate::cli_challenge::ChallengeArgs>),
    /// Every scene key: what it allows, its default, where it belongs, what it does.
    Keys {
        /// Print the reference as Markdown (docs/guide/scene-reference.md).
        #[arg(long)]
        markdown: bool,
    },
    /// The command-line reference as Markdown, made from these very
    /// arguments (docs/guide/cli-reference.md).
    #[command(hide = true)]
    CliReference,
}

/// The command-line reference as Markdown: every command's long help, as
/// `beamlab help COMMAND` prints it, so the page cannot say other than the
/// program does (a test compares it with docs/guide/cli-reference.md).
pub(crate) fn markdown_reference() -> String {
    use clap::CommandFactory;
    let mut top = Cli::command().term_width(100);
    top.build();
    let mut out = String::from(
        "# Command reference\n\n\
         Every command and option, as `beamlab help COMMAND` prints them. \
         This page is made by `beamlab cli-reference > docs/guide/cli-reference.md` \
         and a test keeps it current. Scene keys are in [scene-reference.md](scene-reference.md); \
         what `--json` and `--csv` write is in [../formats.md](../formats.md).\n",
    );
    let mut section = |title: String, cmd: &mut clap::Command| {
        let help = cmd.render_long_help().to_string();
        out.push_str(&format!(
            "\n## {title}\n\n```text\n{}\n```\n",
            help.trim_end()
        ));
    };
    section("beamlab".into(), &mut top.clone());
    for sub in top.get_subcommands_mut() {
        if sub.is_hide_set() || sub.get_name() == "help" {
            continue;
        }
        let title = format!("beamlab {}", sub.get_name());
        let name = sub.get_name().to_string();
        section(title, sub);
        // a command's own commands (challenge new, …) each their section
        for inner in sub.get_subcommands_mut() {
            if inner.get_name() != "help" {
                section(format!("beamlab {name} {}", inner.get_name()), inner);
            }
        }
    }
    out
}

/// `beamlab robustness` arguments.
#[derive(Args, Debug)]
pub(crate) struct RobustnessArgs {
    /// The scene file (its beam is the nominal one the shapers are designed for).
    pub(crate) scene: PathBuf,
    /// Comma-separated shaper kinds (as `compare`).
    #[arg(long, default_value = beamlab::workflow::robustness::DEFAULT_SHAPERS, value_delimiter = ',')]
    pub(crate) shapers: Vec<String>,
    /// The x axis: KEY:LO..HI, any numeric scene key or freq_error (every
    /// frequency × (1 + e)); a % makes the bounds relative to the nominal value.
    #[arg(long, default_value = beamlab::workflow::robustness::DEFAULT_X)]
    pub(crate) x: String,
    /// The y axis, as --x.
    #[arg(long, default_value = beamlab::workflow::robustness::DEFAULT_Y)]
    pub(crate) y: String,
    /// Grid points NXxNY.
    #[arg(long, value_parser = parse_size, default_value = "41x21")]
    pub(crate) grid: (u32, u32),
    /// Write one heatmap per shaper to this PNG.
    #[arg(long)]
    pub(crate) png: Option<PathBuf>,
    /// Write the maps as CSV (shaper, x, y, residual %).
    #[arg(long)]
    pub(crate) csv: Option<PathBuf>,
    /// Print the maps as JSON.
    #[arg(long)]
    pub(crate) json: bool,
}

/// `beamlab recommend` arguments.
#[derive(Args, Debug)]
pub(crate) struct RecommendArgs {
    /// The scene file (its beam is the nominal one the shapers are designed for).
    pub(crate) scene: PathBuf,
    /// The residual a shaper must stay under everywhere in the box (% of the
    /// unshaped move's; "5" or "5%").
    #[arg(long, default_value = "5%")]
    pub(crate) tolerance: String,
    /// What is uncertain: KEY:LO..HI as for robustness (one or two; default every frequency ±10 %).
    #[arg(long)]
    pub(crate) uncertainty: Vec<String>,
    /// Leave out shapers longer than this (s).
    #[arg(long)]
    pub(crate) max_delay: Option<f64>,
    /// Points per uncertainty axis.
    #[arg(long, default_value_t = beamlab::workflow::robustness::DEFAULT_POINTS)]
    pub(crate) points: u32,
    /// Write the fastest shaper within the tolerance in a firmware's
    /// words: klipper, rrf, marlin or json.
    #[arg(long)]
    pub(crate) export: Option<String>,
    /// The printer axis the exported settings are for: x, y or xy.
    #[arg(long, default_value = beamlab::workflow::shaper::DEFAULT_EXPORT_AXIS)]
    pub(crate) for_axis: String,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub(crate) json: bool,
}

/// `beamlab psd` arguments.
#[derive(Args, Debug)]
pub(crate) struct PsdArgs {
    /// A resonance test: a raw accelerometer record (a firmware dump, or
    /// any record `identify` reads) or the firmware's spectrum CSV
    /// (freq,psd_x,psd_y,psd_z,psd_xyz).
    pub(crate) file: PathBuf,
    /// The axis: x, y, z, or all (each and their sum).
    #[arg(long, default_value = "all")]
    pub(crate) axis: String,
    /// The sample rate (Hz) of a record timed by a sample counter whose
    /// file states none (a RepRapFirmware capture that broke off before
    /// its "Rate" trailer).
    #[arg(long, value_name = "HZ")]
    pub(crate) rate: Option<f64>,
    /// Draw the spectra to this PNG.
    #[arg(long)]
    pub(crate) png: Option<PathBuf>,
    /// Draw the spectra to this SVG.
    #[arg(long)]
    pub(crate) svg: Option<PathBuf>,
    /// Write the spectra as the firmware's CSV (freq,psd_x,psd_y,psd_z,psd_xyz).
    #[arg(long)]
    pub(crate) csv: Option<PathBuf>,
    /// The graph's density axis ends here ((mm/s²)²/Hz): a before and an after on one scale.
    #[arg(long)]
    pub(crate) max_psd: Option<f64>,
    /// Print JSON (each axis's bins, densities and peaks).
    #[arg(long)]
    pub(crate) json: bool,
}

/// `beamlab identify` arguments.
#[derive(Args, Debug)]
pub(crate) struct IdentifyArgs {
    /// A record (CSV or tab-separated text from a logger, a phone app or a
    /// printer firmware, or a .stdata archive), a video or a folder of
    /// frames (tracked first, as `track` does), or a scene (with
    /// --experiment).
    pub(crate) file: PathBuf,
    /// On a scene: decay, chirp or multisine.
    #[arg(long)]
    pub(crate) experiment: Option<String>,
    /// Chirp sweep: linear or exponential.
    #[arg(long, default_value = "linear")]
    pub(crate) sweep: String,
    /// Experiment: the sensor's sample rate (Hz) [default: 100]. CSV: the
    /// time column is a sample counter at this rate; without it, a counter
    /// is read at the rate a `#` line of the file names.
    #[arg(long, value_name = "HZ")]
    pub(crate) rate: Option<f64>,
    /// Experiment: noise as a fraction of each channel's RMS.
    #[arg(long, default_value_t = 0.0)]
    pub(crate) noise: f64,
    /// Experiment: measurement point(s), distance from the tip (m), comma-separated; the first is analysed.
    #[arg(long, value_delimiter = ',', default_value = "0.01")]
    pub(crate) at: Vec<f64>,
    /// Experiment: noise seed.
    #[arg(long, default_value_t = 1)]
    pub(crate) seed: u64,
    /// Experiment: decay length or sweep length (s).
    #[arg(long)]
    pub(crate) duration: Option<f64>,
    /// Experiment: also write the record as CSV (t, hub_x, one column per point).
    #[arg(long)]
    pub(crate) csv: Option<PathBuf>,
    /// Record: the time column [default: recognised from the headers: a
    /// time by name or unit, date-time stamps, epoch ms, or a sample
    /// counter].
    #[arg(long)]
    pub(crate) time: Option<String>,
    /// Record: units of the time column when its header does not say (s or ms).
    #[arg(long)]
    pub(crate) time_units: Option<String>,
    /// Record: the hub column, or "none" for a free decay recorded without
    /// one [default: a column named hub…, base…, stage…, if there is one].
    #[arg(long)]
    pub(crate) input: Option<String>,
    /// Record: the output column [default: the accelerometer's axes, else a deflection column].
    #[arg(long)]
    pub(crate) output: Option<String>,
    /// Record: of a 3-axis accelerometer, the axis to use, or the principal
    /// direction of the oscillation; auto takes the axis with the most
    /// oscillating energy, or the principal direction where it holds
    /// clearly more.
    #[arg(long, default_value = "auto")]
    pub(crate) axis: String,
    /// Record: of a .stdata archive, the run to identify [default: every run].
    #[arg(long)]
    pub(crate) run: Option<String>,
    /// Record: what the hub column is, position or acceleration [default:
    /// acceleration where its header's unit is one, else position].
    #[arg(long)]
    pub(crate) input_kind: Option<String>,
    /// Record: what the output column is: deflection (relative to the hub), absolute (position), acceleration (absolute, an accelerometer on the beam) or strain (any units) [default: acceleration for an accelerometer's columns, else deflection].
    #[arg(long)]
    pub(crate) output_kind: Option<String>,
    /// Record: units of the hub and output columns when the headers do not say (m or mm; an accelerometer's m/s2, mm/s2 or g; strain any).
    #[arg(long)]
    pub(crate) units: Option<String>,
    /// Record: units of the output column alone, overriding --units (m, mm, m/s2, mm/s2 or g).
    #[arg(long)]
    pub(crate) output_units: Option<String>,
    /// Modes to report: the lowest this many that pass the quality test.
    #[arg(long, default_value_t = 2)]
    pub(crate) modes: usize,
    /// Frequency band LO,HI (Hz).
    #[arg(long, value_delimiter = ',')]
    pub(crate) band: Vec<f64>,
    /// Print JSON.
    #[arg(long)]
    pub(crate) json: bool,
    /// Design this shaper from the identified mode 1.
    #[arg(long)]
    pub(crate) design: Option<String>,
    /// With --design: the shaper in a firmware's words too (klipper, rrf,
    /// marlin or json).
    #[arg(long, requires = "design")]
    pub(crate) export: Option<String>,
    /// The printer axis the exported settings are for: x, y or xy.
    #[arg(long, default_value = beamlab::workflow::shaper::DEFAULT_EXPORT_AXIS)]
    pub(crate) for_axis: String,
    /// Write the decay or FRF figure with the fit (.svg or .png).
    #[arg(long)]
    pub(crate) plot: Option<PathBuf>,
    /// The figure's frequency axis.
    #[arg(long, value_enum, default_value = "log")]
    pub(crate) freq_axis: FreqAxis,
    /// The figure's FRF magnitude: a ratio on a log axis, or dB.
    #[arg(long, value_enum, default_value = "ratio")]
    pub(crate) magnitude: MagnitudeScale,
    /// CSV: drive this scene's model with the measured hub signal and compare deflections.
    #[arg(long)]
    pub(crate) validate: Option<PathBuf>,
    /// A video or a folder of frames: how to track it first.
    #[command(flatten)]
    pub(crate) video: crate::cli_track::VideoArgs,
}

/// A figure's frequency axis.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum FreqAxis {
    /// Linear in Hz.
    Linear,
    /// Logarithmic (decades).
    Log,
}

/// How a figure shows a response's magnitude.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum MagnitudeScale {
    /// |H| on a logarithmic axis.
    Ratio,
    /// 20 log₁₀ |H| (dB).
    Db,
}

/// `beamlab render` arguments.
#[derive(Args, Debug)]
pub(crate) struct RenderArgs {
    /// The scene file; with --ui, a lesson file is taken as --lesson (and
    /// --ui --lesson needs no scene: the lesson names its own).
    pub(crate) scene: Option<PathBuf>,
    /// Output folder for frame_0000.png, frame_0001.png, ...
    #[arg(long)]
    pub(crate) out: PathBuf,
    /// Image size WxH.
    #[arg(long, value_parser = parse_size, default_value = "1280x720")]
    pub(crate) size: (u32, u32),
    /// Frames per simulated second.
    #[arg(long, default_value_t = 30.0)]
    pub(crate) fps: f64,
    /// First frame time (s).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub(crate) from: f64,
    /// Last frame time (s); default: the end of the run.
    #[arg(long, allow_negative_numbers = true)]
    pub(crate) to: Option<f64>,
    /// Render one frame at this time (s) instead of a sequence; "peak" for the instant of peak deflection.
    #[arg(long)]
    pub(crate) time: Option<String>,
    /// Also write the sequence as an animated GIF.
    #[arg(long)]
    pub(crate) gif: Option<PathBuf>,
    /// Camera preset: iso, front, side, top.
    #[arg(long)]
    pub(crate) camera: Option<String>,
    /// Colour the beam by solid, strain or deflection (with a legend).
    #[arg(long, default_value = "solid")]
    pub(crate) color: String,
    /// Draw a second run of the scene under this shaper (e.g. none) as a translucent ghost.
    #[arg(long)]
    pub(crate) ghost: Option<String>,
    /// Samples per pixel: 4 (beautiful, the default) or 1.
    #[arg(long, default_value_t = 4)]
    pub(crate) msaa: u32,
    /// Keep the camera on the hub.
    #[arg(long)]
    pub(crate) follow: bool,
    /// A caption written over each frame (top left).
    #[arg(long)]
    pub(crate) caption: Option<String>,
    /// Write each frame's simulated time over it (top right).
    #[arg(long)]
    pub(crate) time_overlay: bool,
    /// Render the whole sandbox (panels, plots and 3D view), not the 3D view alone.
    #[arg(long)]
    pub(crate) ui: bool,
    /// With --ui: open this lesson (a file in scenes/lessons/, or a shipped one's number or name).
    #[arg(long, requires = "ui")]
    pub(crate) lesson: Option<PathBuf>,
    /// With --lesson (or a lesson given as the scene): the step to show, from 1 [default: 1].
    #[arg(long, requires = "ui")]
    pub(crate) step: Option<usize>,
    /// With --ui: presentation mode (panels hidden, large readouts).
    #[arg(long, requires = "ui")]
    pub(crate) present: bool,
    /// With --ui: side-panel sections to open (beam, hub, motion, shaper,
    /// compare, identify, video, resonance, lessons; "-name" shuts one),
    /// "canvas" for the path canvas and "explore" for the Explore panel
    /// (its maps computed before the frame), comma-separated.
    #[arg(long, requires = "ui", value_delimiter = ',', value_name = "SECTIONS")]
    pub(crate) open: Vec<String>,
    /// With --ui: the compare panel's other variants, up to three shaper
    /// kinds beside the scene's own (e.g. none,zvd,ei), comma-separated.
    #[arg(long, requires = "ui", value_delimiter = ',', value_name = "KINDS")]
    pub(crate) compare: Vec<String>,
    /// With --ui: run the Identify panel's virtual experiment first, as its
    /// button does: "decay" or "chirp", at this sensor noise (fraction of RMS).
    #[arg(long, requires = "ui", value_name = "EXPERIMENT")]
    pub(crate) identify: Option<String>,
    /// With --identify: the sensor noise as a fraction of the signal's RMS.
    #[arg(long, requires = "identify", default_value_t = 0.0)]
    pub(crate) identify_noise: f64,
}

/// `beamlab shaper` arguments.
#[derive(Args, Debug)]
pub(crate) struct ShaperArgs {
    /// zv, zvd, zvdd, zvdn, mzv, ei, ei2, ei3, ei-fit, ei2-fit, ei3-fit, si, umzv, sna, custom.
    pub(crate) kind: String,
    /// Design frequency (Hz); not used by custom.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub(crate) freq: f64,
    /// Design damping ratio.
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub(crate) damping: f64,
    /// Order n for zvdn.
    #[arg(long, default_value_t = 2)]
    pub(crate) order: u32,
    /// Tolerable vibration V_tol of the closed-form EI family, and of the insensitivity band.
    #[arg(long, default_value_t = beamlab::shaping::EI_VTOL)]
    pub(crate) tolerance: f64,
    /// SNA: magnitude of the negative impulse.
    #[arg(long, default_value_t = 0.5)]
    pub(crate) negative: f64,
    /// SI: the frequency range LO,HI as multiples of --freq, over which V
    /// stays ≤ --tolerance.
    #[arg(long, value_delimiter = ',', default_value = "0.8,1.2")]
    pub(crate) range: Vec<f64>,
    /// SI: a second mode's frequency (Hz), covered by the same shaper over
    /// the same range multiples (one design, not a convolution).
    #[arg(long)]
    pub(crate) freq2: Option<f64>,
    /// custom: impulse times (s), comma-separated.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub(crate) times: Vec<f64>,
    /// custom: impulse amplitudes, comma-separated, summing to 1.
    #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
    pub(crate) amplitudes: Vec<f64>,
    /// Round impulse times to this controller period (s).
    #[arg(long)]
    pub(crate) rounding: Option<f64>,
    /// Print JSON instead of text.
    #[arg(long)]
    pub(crate) json: bool,
    /// Print the shaper in a firmware's words instead: klipper, rrf,
    /// marlin or json (with --json, as the report's "export").
    #[arg(long)]
    pub(crate) export: Option<String>,
    /// The printer axis the exported settings are for: x, y or xy.
    #[arg(long, default_value = beamlab::workflow::shaper::DEFAULT_EXPORT_AXIS)]
    pub(crate) for_axis: String,
}

pub(crate) fn parse_size(s: &str) -> Result<(u32, u32), String> {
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
