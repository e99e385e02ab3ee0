//! A record file opened as the user has it: a CSV or tab-separated text
//! of any instrument `recognise` knows, or a `.stdata` archive (zstd, told
//! by its first bytes, whatever its name), read into one signal a run with
//! a report of what was read, assumed and repaired.
//!
//! The steps, each saying what it did: `table` reads the text streaming;
//! `recognise` finds the columns; `record::assemble` repairs missed reads,
//! times a counter, orders rows and evens out a jittered clock; `faults`
//! leaves out saturation; `axis` removes gravity and picks the axis or
//! direction; `faults` takes out offset steps; `ringing` keeps the part of
//! a long free decay that rings. An exam file (`bundle`, told by its
//! first line) opens as an archive does: one run a record.

use std::io::{BufReader, Read};
use std::path::Path;

use super::IdentError;
use super::axis::{AxisChoice, choose};
use super::faults::{clipping, offset_steps};
use super::format_rate;
use super::options::OutputKind;
use super::recognise::{Choices, Layout, recognise};
use super::record::assemble;
use super::stdata::{ZSTD_MAGIC, read_stdata};
use super::table::{Table, read_table};

/// The largest record file read (bytes): ten minutes of a 3-axis sensor at
/// 3.2 kHz is about 80 MB; a file of several GB is not one record.
pub const MAX_FILE_BYTES: u64 = 1 << 30;

/// What to read and how (the command line's flags).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct OpenOptions {
    /// The columns and units, where the caller fixes them.
    pub choices: Choices,
    /// Which axis or direction of a 3-axis record.
    pub axis: AxisChoice,
    /// Of an archive, the run to read (all of them without it).
    pub run: Option<String>,
    /// Keep the whole record, its quiet stretches too: no cut to the
    /// stretch that rings (a replay streams all of it).
    pub whole: bool,
}

/// What was read, assumed and repaired, as the report's first lines say it
/// and the JSON carries it.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ReadReport {
    /// The family of file.
    pub format: String,
    /// The run of an archive.
    pub run: Option<String>,
    /// Samples used.
    pub samples: usize,
    /// Sample rate (Hz).
    pub rate_hz: f64,
    /// Duration used (s).
    pub duration_s: f64,
    /// How the time was read.
    pub time: String,
    /// The channel or direction used.
    pub channel: String,
    /// The principal direction's components on the outputs' axes, where
    /// the signal is one.
    pub direction: Option<Vec<f64>>,
    /// The outputs' unit, and where it came from.
    pub units: String,
    /// What the output is.
    pub output_kind: String,
    /// The hub column, if any.
    pub hub: Option<String>,
    /// Gravity and offset removed, if they were.
    pub gravity_removed: Option<String>,
    /// Repairs made, each with its lines or times.
    pub repairs: Vec<String>,
    /// The part of the record used, where not all of it is (the ringing
    /// of a long free decay).
    pub used: Option<String>,
    /// What was inferred, not read.
    pub assumed: Vec<String>,
}

impl ReadReport {
    /// The report's first lines.
    pub fn lines(&self) -> Vec<String> {
        let mut out = vec![format!(
            "read: {}{}, {} samples at {} Hz ({:.3} s)",
            self.format,
            self.run
                .as_ref()
                .map(|r| format!(", run \"{r}\""))
                .unwrap_or_default(),
            self.samples,
            format_rate(self.rate_hz),
            self.duration_s
        )];
        out.push(format!("  time: {}", self.time));
        out.push(format!(
            "  output: {} {}, in {}",
            self.output_kind, self.channel, self.units
        ));
        out.push(format!(
            "  hub: {}",
            self.hub.as_deref().unwrap_or("none (a free decay)")
        ));
        out.extend(self.gravity_removed.iter().map(|g| format!("  {g}")));
        out.extend(self.repairs.iter().map(|r| format!("  repaired: {r}")));
        out.extend(self.used.iter().map(|u| format!("  used: {u}")));
        out.extend(self.assumed.iter().map(|a| format!("  assumed: {a}")));
        out
    }
}

/// One record, ready for `analysis::identify`.
#[derive(Debug, Clone, PartialEq)]
pub struct Opened {
    /// Times (s), uniform.
    pub t_s: Vec<f64>,
    /// The hub column (SI), if any.
    pub input: Option<Vec<f64>>,
    /// The hub column is an acceleration.
    pub input_is_acceleration: bool,
    /// The output signal (SI).
    pub output: Vec<f64>,
    /// Sample rate (Hz).
    pub rate_hz: f64,
    /// What the output is.
    pub output_kind: OutputKind,
    /// What was read.
    pub report: ReadReport,
}

/// The name of an output kind, as the report says it.
fn kind_name(k: OutputKind) -> &'static str {
    match k {
        OutputKind::Deflection => "deflection",
        OutputKind::Absolute => "absolute position",
        OutputKind::Acceleration => "acceleration",
        OutputKind::Strain => "strain",
    }
}

/// Refuses what is no record file before reading it: a folder, a file
/// that cannot be read, one over [`MAX_FILE_BYTES`].
pub fn check_file(path: &Path) -> Result<(), IdentError> {
    let bad = |m: String| IdentError::Record(format!("{}: {m}", path.display()));
    let meta = std::fs::metadata(path).map_err(|e| bad(format!("cannot read: {e}")))?;
    if meta.is_dir() {
        return Err(bad("is a folder, not a record file".into()));
    }
    if meta.len() > MAX_FILE_BYTES {
        return Err(bad(format!(
            "is {:.2} GB; records up to {:.2} GB are read (ten minutes of a 3-axis sensor at 3.2 kHz is about 0.08 GB): cut it into shorter records",
            meta.len() as f64 / 1e9,
            MAX_FILE_BYTES as f64 / 1e9
        )));
    }
    Ok(())
}

/// Opens the record file at `path`: each run (one for a text file; an
/// archive's or an exam file's every record, or the one `opts.run` names).
pub fn open_record(path: &Path, opts: &OpenOptions) -> Result<Vec<Opened>, IdentError> {
    let shown = path.display().to_string();
    let bad = |m: String| IdentError::Record(format!("{shown}: {m}"));
    check_file(path)?;
    let mut file = std::fs::File::open(path).map_err(|e| bad(format!("cannot read: {e}")))?;
    // enough of the head to tell an archive (4 bytes) and an exam file
    let mut magic = Vec::with_capacity(16);
    (&mut file)
        .take(16)
        .read_to_end(&mut magic)
        .map_err(|e| bad(format!("cannot read: {e}")))?;
    let compressed = magic.starts_with(&ZSTD_MAGIC);
    let bundled = super::bundle::sniff(&magic);
    let mut reader = BufReader::with_capacity(1 << 16, std::io::Cursor::new(magic).chain(file));
    if bundled {
        let mut text = String::new();
        reader
            .read_to_string(&mut text)
            .map_err(|e| bad(format!("cannot read: {e}")))?;
        let (_, records) = super::bundle::read(&text, &shown)?;
        let runs = records.into_iter().map(|(r, t)| (r.name, t)).collect();
        let mut opened = open_runs(runs, &shown, opts)?;
        for o in &mut opened {
            o.report.format = "beamlab exam file".into();
        }
        return Ok(opened);
    }
    open_reader(reader, &shown, compressed, opts)
}

/// Opens a record from `reader` (`path` for messages; `compressed`: a
/// `.stdata` archive).
pub fn open_reader<R: Read>(
    reader: BufReader<R>,
    path: &str,
    compressed: bool,
    opts: &OpenOptions,
) -> Result<Vec<Opened>, IdentError> {
    if !compressed {
        let table = read_table(reader, path)?;
        return Ok(vec![from_table(&table, None, opts)?]);
    }
    open_runs(read_stdata(reader, path)?, path, opts)
}

/// Each named run (an archive's, an exam file's), or the one `opts.run`
/// names.
fn open_runs(
    runs: Vec<(String, Table)>,
    path: &str,
    opts: &OpenOptions,
) -> Result<Vec<Opened>, IdentError> {
    let names: Vec<&str> = runs.iter().map(|(n, _)| n.as_str()).collect();
    match &opts.run {
        Some(want) => {
            let (name, table) = runs.iter().find(|(n, _)| n == want).ok_or_else(|| {
                IdentError::Record(format!(
                    "{path}: no run \"{want}\"; the runs are: {}",
                    names.join(", ")
                ))
            })?;
            Ok(vec![from_table(table, Some(name), opts)?])
        }
        None => runs
            .iter()
            .map(|(name, table)| from_table(table, Some(name), opts))
            .collect(),
    }
}

/// One table's record, through every step.
pub fn from_table(
    table: &Table,
    run: Option<&str>,
    opts: &OpenOptions,
) -> Result<Opened, IdentError> {
    let layout: Layout = recognise(table, &opts.choices)?;
    let mut rec = assemble(table, &layout.selection)?;
    let mut repairs = std::mem::take(&mut rec.warnings);
    let mut time = layout.time.clone();
    if let Some(counter) = repairs.iter().position(|w| w.starts_with("time from")) {
        time = repairs.remove(counter);
    }
    let t0 = rec.t_s[0];
    if let Some(clip) = clipping(&rec.outputs, t0, rec.rate_hz, rec.input.is_none()) {
        let (a, b) = (clip.kept.from, clip.kept.to);
        if b - a < 32 {
            return Err(IdentError::Record(format!(
                "{}: {}; fewer than 32 clean samples are left",
                table.path, clip.said
            )));
        }
        rec.t_s = rec.t_s[a..b].to_vec();
        rec.input = rec.input.map(|x| x[a..b].to_vec());
        for (_, y) in &mut rec.outputs {
            *y = y[a..b].to_vec();
        }
        repairs.push(clip.said);
    }
    let acceleration = layout.output_kind == OutputKind::Acceleration;
    let chosen = choose(&rec.outputs, &layout.axes, opts.axis, acceleration)?;
    let mut output = chosen.signal;
    let unit = if acceleration { "m/s²" } else { "m" };
    let mut t_s = rec.t_s;
    let mut used = None;
    if rec.input.is_none() {
        repairs.extend(offset_steps(&mut output, t_s[0], rec.rate_hz, unit));
        if let Some((a, b, said)) =
            super::ringing::ringing(&output, t_s[0], rec.rate_hz).filter(|_| !opts.whole)
        {
            output = output[a..b].to_vec();
            t_s = t_s[a..b].to_vec();
            used = Some(said);
        }
    }
    let headers = table.headers();
    let report = ReadReport {
        format: layout.format.to_string(),
        run: run.map(str::to_string),
        samples: output.len(),
        rate_hz: rec.rate_hz,
        duration_s: output.len() as f64 / rec.rate_hz,
        time,
        channel: chosen.channel,
        direction: chosen.direction,
        units: layout.units.clone(),
        output_kind: kind_name(layout.output_kind).to_string(),
        hub: layout
            .selection
            .input
            .map(|(i, _)| format!("\"{}\"", headers[i])),
        gravity_removed: chosen.removed,
        repairs,
        used,
        assumed: layout.assumed.clone(),
    };
    Ok(Opened {
        t_s,
        input: rec.input,
        input_is_acceleration: layout.input_is_acceleration,
        output,
        rate_hz: rec.rate_hz,
        output_kind: layout.output_kind,
        report,
    })
}
