//! Identify, as one use case: a record opened (any file `ident::open`
//! reads, a video or folder of frames through the tracker, or arrays
//! handed in by a caller), identified with the options its own columns
//! imply, and reported as the JSON of docs/formats.md. `beamlab identify`,
//! the sandbox's Identify panel and the Python package's `identify` and
//! `identify_file` all go through here, so the three cannot differ.

use std::path::Path;

use super::BadSetting;
use crate::ident::IdentError;
use crate::ident::analysis::{Identification, IdentifyOptions, OutputKind, identify};
use crate::ident::frf::InputKind;
use crate::ident::open::{OpenOptions, Opened, ReadReport, from_table, open_record};
use crate::ident::table::{CellKind, Column, Table};
use crate::track::{Track, TrackError, TrackOptions, track_path};

/// A record to identify from: its times (s), the hub's position or
/// acceleration if it has one, the output, the sample rate (Hz), what it
/// is, and what reading it found (a file's; a virtual experiment has none).
#[derive(Debug, Clone)]
pub struct Measured {
    /// Times (s), uniform.
    pub t_s: Vec<f64>,
    /// The hub column (SI), if any.
    pub input: Option<Vec<f64>>,
    /// The hub column is an acceleration (else a position).
    pub input_is_acceleration: bool,
    /// The output signal (SI).
    pub output: Vec<f64>,
    /// What the output is.
    pub output_kind: OutputKind,
    /// Sample rate (Hz).
    pub rate_hz: f64,
    /// The record's name in reports: the file, and its run in an archive.
    pub label: String,
    /// What reading the record found (None for a virtual experiment).
    pub report: Option<ReadReport>,
    /// The track it came from, for a video or a folder of frames.
    pub track: Option<Box<Track>>,
}

impl Measured {
    /// A record `ident::open` read from the file shown as `file`.
    pub fn of_opened(r: Opened, file: &str) -> Self {
        Self {
            label: match &r.report.run {
                Some(run) => format!("{file} (run \"{run}\")"),
                None => file.to_string(),
            },
            t_s: r.t_s,
            input: r.input,
            input_is_acceleration: r.input_is_acceleration,
            output: r.output,
            output_kind: r.output_kind,
            rate_hz: r.rate_hz,
            report: Some(r.report),
            track: None,
        }
    }
}

impl Measured {
    /// The markers of `track` handed to the reader as a record (with
    /// `opts`), shown as `file`; the track rides along, so its lighting
    /// flicker is reported among the interference lines.
    pub fn of_track(track: Track, opts: &OpenOptions, file: &str) -> Result<Self, IdentError> {
        let opened = crate::track::chain::opened(&track, opts)?;
        let mut m = Measured::of_opened(opened, file);
        m.track = Some(Box::new(track));
        Ok(m)
    }
}

/// Why a file could not be opened as records.
#[derive(Debug, thiserror::Error, Clone, PartialEq)]
pub enum OpenError {
    /// A record file that cannot be read as one.
    #[error(transparent)]
    Record(#[from] IdentError),
    /// A video or folder of frames the tracker cannot follow.
    #[error(transparent)]
    Video(#[from] TrackError),
}

impl crate::setting::SaidAs for OpenError {
    fn said_as(&self, speaker: &dyn crate::setting::Speaker) -> String {
        match self {
            Self::Record(e) => e.said_as(speaker),
            Self::Video(e) => e.said_as(speaker),
        }
    }
}

/// Every record in the file at `path`: its one record, an archive's runs
/// (`opts.run` picks one), or, for a video or a folder of frames, the
/// markers tracked with `video` (`progress` is told frames done and the
/// total where known) and handed to the reader as a record.
pub fn open_file(
    path: &Path,
    opts: &OpenOptions,
    video: &TrackOptions,
    progress: &mut dyn FnMut(usize, Option<usize>),
) -> Result<Vec<Measured>, OpenError> {
    let shown = path.display().to_string();
    use super::input::{InputKind, kind_of};
    if matches!(kind_of(path), InputKind::Video | InputKind::Frames) {
        let track = track_path(path, video, progress)?;
        return Ok(vec![Measured::of_track(track, opts, &shown)?]);
    }
    Ok(open_record(path, opts)?
        .into_iter()
        .map(|r| Measured::of_opened(r, &shown))
        .collect())
}

/// The name a caller's arrays go by in reports and messages.
pub const ARRAYS_FORMAT: &str = "arrays";

/// A record from a caller's arrays: times `t_s` (s, uniform or jittered
/// as a logger's are), the hub's position `hub` if the hub moved, and the
/// output `y`, read through the same steps as a file's columns (`choices`
/// gives their units and kinds; its column names are set here). A NaN is a
/// missed read, as an empty cell is in a file.
pub fn from_arrays(
    t_s: &[f64],
    hub: Option<&[f64]>,
    y: &[f64],
    mut choices: crate::ident::recognise::Choices,
    axis: crate::ident::axis::AxisChoice,
) -> Result<Measured, IdentError> {
    let n = t_s.len();
    if y.len() != n || hub.is_some_and(|h| h.len() != n) {
        return Err(IdentError::Record(format!(
            "the arrays differ in length: t has {n} samples, y {}{}",
            y.len(),
            hub.map(|h| format!(", hub {}", h.len()))
                .unwrap_or_default()
        )));
    }
    let column = |header: &str, v: &[f64]| Column {
        header: header.into(),
        values: v.to_vec(),
        kind: CellKind::Number,
        first_bad: None,
        missed: v.iter().filter(|x| x.is_nan()).count(),
    };
    let mut columns = vec![column("t", t_s)];
    if let Some(h) = hub {
        columns.push(column("hub", h));
    }
    columns.push(column("signal", y));
    let table = Table {
        path: ARRAYS_FORMAT.into(),
        columns,
        lines: (2..n + 2).collect(),
        metadata: Vec::new(),
        header_line: 1,
        separator: ',',
        family: Some(ARRAYS_FORMAT),
        stated_rate: None,
        trailer: Vec::new(),
        notes: Vec::new(),
    };
    choices.time = Some("t".into());
    choices.input = Some(if hub.is_some() { "hub" } else { "none" }.into());
    choices.output = Some("signal".into());
    let opts = OpenOptions {
        choices,
        axis,
        run: None,
        whole: false,
    };
    let mut opened = from_table(&table, None, &opts)?;
    // the report speaks of the caller's arrays, not of a file's columns
    // and the flags that chose them
    let said = |s: &str| {
        s.replace("column \"t\" (as chosen)", "the array t (s)")
            .replace("column \"signal\"", "the array y")
            .replace("\"hub\"", "the array hub")
    };
    let r = &mut opened.report;
    r.time = said(&r.time);
    r.channel = said(&r.channel);
    r.units = said(&r.units);
    r.hub = r.hub.as_deref().map(said);
    Ok(Measured::of_opened(opened, ARRAYS_FORMAT))
}

/// The units a record's hub and output columns may be said to be in.
pub const LENGTH_UNITS: &str = "m, mm, m/s2, mm/s2 or g";

/// The scale to SI of a hub or output column in unit `u` (`LENGTH_UNITS`;
/// `any` is SI as it stands), or None for a unit not known.
pub fn scale_of_unit(u: &str) -> Option<f64> {
    match u {
        "m" | "m/s2" | "m/s^2" | "any" => Some(1.0),
        "mm" | "mm/s2" | "mm/s^2" => Some(1e-3),
        "g" => Some(crate::ident::record::STANDARD_GRAVITY_M_S2),
        _ => None,
    }
}

/// The scale to seconds of a time column in unit `u` (`s` or `ms`).
pub fn scale_of_time_unit(u: &str) -> Option<f64> {
    match u {
        "s" => Some(1.0),
        "ms" => Some(1e-3),
        _ => None,
    }
}

/// The hub column's kind by name: `position` or `acceleration`.
pub fn input_kind_of(name: &str) -> Option<InputKind> {
    match name {
        "position" => Some(InputKind::Position),
        "acceleration" => Some(InputKind::Acceleration),
        _ => None,
    }
}

/// What a caller says of a record's columns, as words: each `None` is
/// "infer it", as a file with no flag is read.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Words {
    /// The time column's name.
    pub time: Option<String>,
    /// The time column's unit: `s` or `ms`.
    pub time_units: Option<String>,
    /// The hub column's name, or `none`.
    pub input: Option<String>,
    /// The output column's name.
    pub output: Option<String>,
    /// The hub column's unit (`LENGTH_UNITS`), and the output's where
    /// `output_units` does not say.
    pub units: Option<String>,
    /// The output columns' unit (`LENGTH_UNITS`).
    pub output_units: Option<String>,
    /// The time column is a sample counter at this rate (Hz).
    pub rate_hz: Option<f64>,
    /// What the output is (`OutputKind::NAMES`).
    pub output_kind: Option<String>,
    /// Which axis or direction of a 3-axis record (`AxisChoice::NAMES`).
    pub axis: Option<String>,
    /// Of an archive, the run to read.
    pub run: Option<String>,
}

impl Words {
    /// The reader's options the words give, each checked.
    pub fn open_options(&self) -> Result<OpenOptions, BadSetting> {
        use crate::ident::axis::AxisChoice;
        let length = |u: &Option<String>, setting: &'static str| {
            u.as_deref()
                .map(|u| {
                    scale_of_unit(u).ok_or_else(|| {
                        BadSetting::new(setting, u, &format!("expected {LENGTH_UNITS}"))
                    })
                })
                .transpose()
        };
        let input_scale = length(&self.units, "units")?;
        let output_scale = length(&self.output_units, "output_units")?.or(input_scale);
        let time_scale = self
            .time_units
            .as_deref()
            .map(|u| {
                scale_of_time_unit(u)
                    .ok_or_else(|| BadSetting::new("time_units", u, "expected s or ms"))
            })
            .transpose()?;
        let axis = match self.axis.as_deref() {
            None => AxisChoice::default(),
            Some(a) => AxisChoice::parse(a).ok_or_else(|| {
                BadSetting::new("axis", a, &format!("expected {}", AxisChoice::NAMES))
            })?,
        };
        if let Some(r) = self.rate_hz
            && !(r.is_finite() && r > 0.0)
        {
            return Err(BadSetting::new("rate", r, "expected a rate in Hz above 0"));
        }
        Ok(OpenOptions {
            choices: crate::ident::recognise::Choices {
                time: self.time.clone(),
                input: self.input.clone(),
                output: self.output.clone(),
                time_scale,
                input_scale,
                output_scale,
                rate_hz: self.rate_hz,
                output_kind: output_kind_of(self.output_kind.as_deref())?,
            },
            axis,
            run: self.run.clone(),
            whole: false,
        })
    }
}

/// The output kind a caller names, checked (None: infer it).
pub fn output_kind_of(name: Option<&str>) -> Result<Option<OutputKind>, BadSetting> {
    name.map(|k| {
        OutputKind::parse(k).ok_or_else(|| {
            BadSetting::new("output_kind", k, &format!("expected {}", OutputKind::NAMES))
        })
    })
    .transpose()
}

/// What an identification is asked for, beyond what the record implies.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// Modes to report: the lowest this many that pass the quality test.
    pub modes: usize,
    /// The band to search (Hz), where not the record's own.
    pub band_hz: Option<(f64, f64)>,
    /// The hub column's kind, where not the record's.
    pub input_kind: Option<InputKind>,
}

impl Default for Settings {
    /// Two modes, the record's band and hub kind: `beamlab identify` with
    /// no flag.
    fn default() -> Self {
        Self {
            modes: 2,
            band_hz: None,
            input_kind: None,
        }
    }
}

/// Most modes an identification reports.
pub const MAX_MODES: usize = 6;

impl Settings {
    /// The settings a caller gives, each checked: modes (1 to
    /// `MAX_MODES`), a band (Hz) from low to high, the hub's kind by name.
    pub fn checked(
        modes: usize,
        band_hz: Option<(f64, f64)>,
        input_kind: Option<&str>,
    ) -> Result<Self, BadSetting> {
        if modes == 0 || modes > MAX_MODES {
            return Err(BadSetting::new(
                "modes",
                modes,
                &format!("expected 1 to {MAX_MODES}"),
            ));
        }
        let input_kind = input_kind
            .map(|k| {
                input_kind_of(k).ok_or_else(|| {
                    BadSetting::new("input_kind", k, "expected position or acceleration")
                })
            })
            .transpose()?;
        Ok(Self {
            modes,
            band_hz,
            input_kind,
        })
    }
}

/// The identification options for a record whose hub column is an
/// acceleration or not and whose output is `output_kind`.
pub fn options_for(
    input_is_acceleration: bool,
    output_kind: OutputKind,
    s: &Settings,
) -> IdentifyOptions {
    IdentifyOptions {
        modes: s.modes,
        band_hz: s.band_hz,
        input_kind: s.input_kind.unwrap_or(if input_is_acceleration {
            InputKind::Acceleration
        } else {
            InputKind::Position
        }),
        output_kind,
    }
}

/// The record identified: its modes, and a video's lighting flicker among
/// the interference lines, as a record's mains hum is.
pub fn identify_measured(m: &Measured, s: &Settings) -> Result<Identification, IdentError> {
    let opts = options_for(m.input_is_acceleration, m.output_kind, s);
    let mut id = identify(&m.t_s, m.input.as_deref(), &m.output, m.rate_hz, &opts)?;
    if let Some(line) = m.track.as_ref().and_then(|t| t.flicker.clone()) {
        id.lines.push(line);
    }
    Ok(id)
}

/// The JSON of one record's identification (docs/formats.md): what was
/// read, and what was found.
pub fn report_json(m: &Measured, id: &Identification) -> serde_json::Value {
    let mut v = serde_json::json!({
        "samples": m.t_s.len(),
        "rate_hz": m.rate_hz,
        "band_hz": [id.band_hz.0, id.band_hz.1],
        "modes": id.modes,
        "more_modes": id.more_modes,
        "left_out": id.left_out,
        "lines": id.lines,
        "nrmse": id.nrmse,
        "warnings": m.report.as_ref().map_or(Vec::new(), |r| r.repairs.clone()),
        "notes": id.notes,
        "poor": id.poor_reason(),
    });
    if let Some(r) = &m.report {
        v["read"] = serde_json::to_value(r).unwrap_or_default();
    }
    if let Some(t) = &m.track {
        v["track"] = t.json();
    }
    v
}
