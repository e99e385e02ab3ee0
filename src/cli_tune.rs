//! The command line's `tune` flags: the resonance tests (files, or a
//! printer's address whose test is run first), the firmware whose rules
//! the fit follows and its limits, the export, and the graph.

use std::path::PathBuf;

use clap::Args;

/// `beamlab tune` arguments.
#[derive(Args, Debug)]
pub(crate) struct TuneArgs {
    /// A resonance test, as `psd` reads it; several of one axis are
    /// fitted together, as the firmware's script combines them (on
    /// master: each candidate's vibration the worst over them). Or a
    /// printer, klipper://SOCKET[?chip=adxl345&sensor=NAME]: its
    /// TEST_RESONANCES run on --axis and recorded through Klipper's API
    /// socket, then fitted (it moves the printer, so it asks first).
    #[arg(required = true, num_args = 1..)]
    pub(crate) files: Vec<PathBuf>,
    /// Of a printer (klipper://): the axis its resonance test shakes, x or
    /// y.
    #[arg(long, default_value = "x")]
    pub(crate) axis: String,
    /// Of a printer: run the resonance test without asking.
    #[arg(long)]
    pub(crate) yes: bool,
    /// Of a printer: keep the recorded test in this CSV (a record `tune`,
    /// `psd` and `identify` read back).
    #[arg(long, value_name = "FILE")]
    pub(crate) record: Option<PathBuf>,
    /// Whose rules the fit follows: klipper (its git master, which a
    /// printer installed from git runs), klipper@master, or klipper@0.13
    /// (the v0.13.0 release).
    #[arg(long, default_value = "klipper")]
    pub(crate) firmware: String,
    /// The most remaining vibration a pick may leave (%, at least 0.1;
    /// master's -v): a family over it gives way to one under it, whatever
    /// the score.
    #[arg(long)]
    pub(crate) max_vibrations: Option<f64>,
    /// The sample rate (Hz) of a record timed by a sample counter whose
    /// file states none (as `psd --rate`).
    #[arg(long, value_name = "HZ")]
    pub(crate) rate: Option<f64>,
    /// model: beamlab's own choice (the modes identified from the record,
    /// every shaper beamlab makes ranked on the spectrum and the modes'
    /// uncertainty), beside the firmware's; firmware: the firmware's fit
    /// alone, number for number.
    #[arg(long, value_enum, default_value = "model")]
    pub(crate) method: TuneMethod,
    /// The firmware's families to try (comma-separated; zv, mzv, zvd, ei,
    /// 2hump_ei, 3hump_ei) [default: all but zvd, as the firmware].
    #[arg(long, value_delimiter = ',')]
    pub(crate) shapers: Option<Vec<String>>,
    /// Stop raising a family's frequency where its smoothing passes this (at least 0.05).
    #[arg(long)]
    pub(crate) max_smoothing: Option<f64>,
    /// Square-corner velocity (mm/s).
    #[arg(long, default_value_t = 5.0)]
    pub(crate) scv: f64,
    /// The damping ratio the shapers are designed at [default: 0.1].
    #[arg(long)]
    pub(crate) damping_ratio: Option<f64>,
    /// Write the recommended shaper in a firmware's words: klipper, rrf, marlin or json.
    #[arg(long)]
    pub(crate) export: Option<String>,
    /// The printer axis the exported settings are for: x, y or xy.
    #[arg(long, default_value = beamlab::workflow::shaper::DEFAULT_EXPORT_AXIS)]
    pub(crate) for_axis: String,
    /// Draw the spectra and the fitted shapers to this PNG.
    #[arg(long)]
    pub(crate) png: Option<PathBuf>,
    /// Draw them to this SVG.
    #[arg(long)]
    pub(crate) svg: Option<PathBuf>,
    /// The graph's density axis ends here ((mm/s²)²/Hz).
    #[arg(long)]
    pub(crate) max_psd: Option<f64>,
    /// Print JSON: {"recommended": {name, freq_hz}, "shapers": [...]}.
    #[arg(long)]
    pub(crate) json: bool,
}

/// How `tune` chooses.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum TuneMethod {
    /// beamlab's choice on the identified modes, beside the firmware's.
    Model,
    /// The firmware's fit alone (Klipper's rules: `--firmware`).
    Firmware,
}
