//! `identify`: modes and damping from a measured record or a virtual experiment; a shaper
//! designed from them, a model validated against them, a figure of the fit.

use std::io::Write;

use anyhow::{Context, Result};

use beamlab::ident::analysis::{Identification, OutputKind};
use beamlab::ident::format_rate;
use beamlab::setting::SaidAs;
use beamlab::sim::experiment::ExperimentRecord;
use beamlab::workflow::BadSetting;
use beamlab::workflow::experiment::{
    ExperimentError, ExperimentSettings, Validation, experiment_of, validate, virtual_record,
};
use beamlab::workflow::identify::{
    Measured, Settings, Words, identify_measured, open_file, output_kind_of, report_json,
};
use beamlab::workflow::resonance::{
    read_resonance_test, swept_band, test_json, test_modes, what_test,
};
use beamlab::workflow::shaper::{DesignError, design, design_within, mode_request};

/// Where `--validate` compares the model with the record without `--at`:
/// this far from the tip (m).
const VALIDATION_FROM_TIP_M: f64 = 0.01;

use super::ident_figures::{FigureStyle, identification_figure, validation_figure};
use crate::cli::{FreqAxis, IdentifyArgs, MagnitudeScale, Overrides};
use crate::commands::load;
use crate::failure::{BadInput, Failure, Flags, refused};

pub(crate) fn identify_cmd(a: &IdentifyArgs, o: &Overrides) -> Result<(), Failure> {
    let bad = |m: String| Failure::from(BadInput(m));
    let band = match a.band.as_slice() {
        [] => None,
        [lo, hi] => Some((*lo, *hi)),
        other => return Err(bad(format!("--band {other:?}: expected LO,HI in Hz"))),
    };
    let settings = Settings::checked(a.modes, band, a.input_kind.as_deref()).map_err(said)?;
    let output_kind = output_kind_of(a.output_kind.as_deref()).map_err(said)?;
    // a scene runs its virtual experiment; an exam file (TOML too) is records
    use beamlab::workflow::input::{InputKind, kind_of};
    let kind = kind_of(&a.file);
    let is_scene = a.experiment.is_some() || kind == InputKind::Scene;
    if !is_scene && kind == InputKind::Spectrum {
        return resonance_test(a, None, None);
    }
    let records = if is_scene {
        vec![from_experiment(a, o, output_kind)?]
    } else {
        from_file(a)?
    };
    if let [m] = records.as_slice()
        && !is_scene
        && let Some(band) = swept_band(m)
    {
        return resonance_test(a, Some(m), Some(band));
    }
    if records.len() > 1 && (a.plot.is_some() || a.validate.is_some() || a.design.is_some()) {
        return Err(bad(format!(
            "{}: the file holds {} runs; --plot, --validate and --design take one: choose it with --run NAME",
            a.file.display(),
            records.len()
        )));
    }
    let mut outcomes = Vec::new();
    for m in &records {
        outcomes.push(match identify_measured(m, &settings) {
            Ok(id) => Ok(run_outcome(a, o, m, id)?),
            Err(e) if records.len() > 1 => Err(e.said_as(&Flags)),
            Err(e) => return Err(refused(&e)),
        });
    }
    if outcomes.iter().all(Result::is_err) {
        return Err(bad(outcomes
            .iter()
            .zip(&records)
            .map(|(e, m)| {
                format!(
                    "{}: {}",
                    m.label,
                    e.as_ref().err().cloned().unwrap_or_default()
                )
            })
            .collect::<Vec<_>>()
            .join("\n")));
    }
    print_outcomes(a.json, &outcomes, &records)
}

/// A resonance test, said as one (not fitted as a free decay, which would
/// explain none of it): what it is, the band it sweeps, its modes as
/// `beamlab tune` finds them, and `--design`'s shaper for the first.
fn resonance_test(
    a: &IdentifyArgs,
    m: Option<&Measured>,
    band_hz: Option<(f64, f64)>,
) -> Result<(), Failure> {
    if a.plot.is_some() || a.validate.is_some() {
        return Err(Failure::from(BadInput(format!(
            "{}: a resonance test; --plot and --validate take a free decay or a record with a hub column (`beamlab tune {} --png FILE` plots the test)",
            a.file.display(),
            a.file.display()
        ))));
    }
    let test = read_resonance_test(&a.file, a.rate).map_err(|e| refused(&e))?;
    let modes = test_modes(&test);
    let shaper = match (&a.design, modes.first()) {
        (Some(kind), Some(m)) => Some(design_json(a, kind, m.freq_hz, m.damping_ratio)?),
        _ => None,
    };
    if a.json {
        let mut v = test_json(&test, band_hz);
        if let Some(r) = m.and_then(|m| m.report.as_ref()) {
            v["read"] = serde_json::to_value(r)?;
        }
        if let Some(s) = shaper {
            v["shaper"] = s;
        }
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    if let Some(m) = m {
        print_read(m);
    }
    println!(
        "{} is {}: its modes, as `beamlab tune` finds them",
        a.file.display(),
        what_test(&test, band_hz)
    );
    if modes.is_empty() {
        println!("  no mode: the spectrum has no peak that falls to half on both sides");
    }
    for (k, m) in modes.iter().enumerate() {
        println!("  {}", m.describe(k + 1));
    }
    if let Some(s) = &shaper {
        print_shaper(s);
    }
    println!(
        "  the firmware's fit and a shaper for the printer: beamlab tune {}",
        a.file.display()
    );
    Ok(())
}

/// Every record's outcome, as JSON (one object, or `runs` for an
/// archive's) or as text.
fn print_outcomes(
    json: bool,
    outcomes: &[Result<Outcome, String>],
    records: &[Measured],
) -> Result<(), Failure> {
    if json {
        let runs: Vec<serde_json::Value> = outcomes
            .iter()
            .zip(records)
            .map(|(out, m)| match out {
                Ok(out) => out.json(m),
                Err(e) => serde_json::json!({
                    "read": m.report,
                    "error": e,
                }),
            })
            .collect();
        let v = if runs.len() == 1 {
            runs.into_iter().next().unwrap_or_default()
        } else {
            serde_json::json!({ "runs": runs })
        };
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        for (out, m) in outcomes.iter().zip(records) {
            match out {
                Ok(out) => print_identification(m, &out.id, out.shaper.as_ref(), out.fit_pct),
                Err(e) => {
                    print_read(m);
                    println!("  not identified: {e}");
                }
            }
        }
    }
    Ok(())
}

/// One record's identification, with what `--design`, `--validate` and
/// `--plot` asked of it.
struct Outcome {
    id: Identification,
    shaper: Option<serde_json::Value>,
    fit_pct: Option<f64>,
}

impl Outcome {
    /// The JSON of one record: what was read, and what was found.
    fn json(&self, m: &Measured) -> serde_json::Value {
        let mut v = report_json(m, &self.id);
        if let Some(s) = &self.shaper {
            v["shaper"] = s.clone();
        }
        if let Some(fit) = self.fit_pct {
            v["validation"] = serde_json::json!({ "fit_pct": fit });
        }
        v
    }
}

/// The shaper, validation and figure `a` asks for, of one identification.
fn run_outcome(
    a: &IdentifyArgs,
    o: &Overrides,
    m: &Measured,
    id: Identification,
) -> Result<Outcome, Failure> {
    let bad = |m: String| Failure::from(BadInput(m));
    let shaper = designed_shaper(a, &id)?;
    let validation = validation(a, o, m)?;
    if let Some(p) = &a.plot {
        let figure = match &validation {
            Some(v) => validation_figure(&m.t_s, &v.measured_m, &v.simulated_m, v.fit_pct),
            None => identification_figure(
                &id,
                &m.label,
                m.output_kind,
                FigureStyle {
                    log_freq: a.freq_axis == FreqAxis::Log,
                    db: a.magnitude == MagnitudeScale::Db,
                },
            ),
        };
        match &m.track {
            Some(track) => super::track_figures::track_figure(track, Some(figure)).save(p),
            None => figure.save(p),
        }
        .map_err(|e| bad(format!("--plot: {e}")))?;
    }
    Ok(Outcome {
        id,
        shaper,
        fit_pct: validation.as_ref().map(|v| v.fit_pct),
    })
}

/// The record of a virtual experiment on the scene (`--experiment`,
/// `--rate`, `--noise`, `--at`, `--duration`), written to `--csv` if asked.
fn from_experiment(
    a: &IdentifyArgs,
    o: &Overrides,
    output_kind: Option<OutputKind>,
) -> Result<Measured, Failure> {
    let scene = load(&a.file, o)?;
    let settings = ExperimentSettings {
        experiment: experiment_of(a.experiment.as_deref().unwrap_or("decay"), &a.sweep)
            .map_err(said)?,
        rate_hz: a.rate,
        from_tip_m: a.at.clone(),
        noise: a.noise,
        seed: a.seed,
        duration_s: a.duration,
    };
    let (mut m, rec) = virtual_record(&scene, &settings).map_err(experiment_failed)?;
    if let Some(p) = &a.csv {
        write_csv(p, &rec)?;
    }
    if let Some(k) = output_kind {
        m.output_kind = k;
    }
    Ok(m)
}

/// A virtual experiment's whole record as `--csv` writes it: t, the hub,
/// then each measuring point.
fn write_csv(p: &std::path::Path, rec: &ExperimentRecord) -> Result<(), Failure> {
    let mut w = std::io::BufWriter::new(
        std::fs::File::create(p).with_context(|| format!("cannot create {}", p.display()))?,
    );
    let names: Vec<&str> = rec.outputs.iter().map(|o| o.0.as_str()).collect();
    writeln!(w, "t,hub_x,{}", names.join(","))?;
    for i in 0..rec.t_s.len() {
        let vals: Vec<String> = rec.outputs.iter().map(|o| o.1[i].to_string()).collect();
        writeln!(w, "{},{},{}", rec.t_s[i], rec.hub_m[i], vals.join(","))?;
    }
    w.flush()?;
    Ok(())
}

/// A virtual experiment or a validation that failed, in the command
/// line's words.
fn experiment_failed(e: ExperimentError) -> Failure {
    match e {
        ExperimentError::Setting(b) => said(b),
        ExperimentError::Run(r) => r.into(),
    }
}

/// A refused setting, named by its flag.
fn said(e: BadSetting) -> Failure {
    Failure::from(BadInput(e.said_as(BadSetting::flag)))
}

/// The records in the file `--file`: its one record, or an archive's runs
/// (`--run` picks one), read as `ident::open` recognises them, with what
/// the flags fix (`--time`, `--input`, `--output`, `--axis`, units, kinds).
fn from_file(a: &IdentifyArgs) -> Result<Vec<Measured>, Failure> {
    let bad = |m: String| Failure::from(BadInput(m));
    let words = Words {
        time: a.time.clone(),
        time_units: a.time_units.clone(),
        input: a.input.clone(),
        output: a.output.clone(),
        units: a.units.clone(),
        output_units: a.output_units.clone(),
        rate_hz: a.rate,
        output_kind: a.output_kind.clone(),
        axis: Some(a.axis.clone()),
        run: a.run.clone(),
    };
    let opts = words
        .open_options()
        .map_err(|e| bad(e.said_as(BadSetting::flag)))?;
    let video = super::track::video_options(&a.video)?;
    let progress = super::track::ProgressBar::new();
    let opened = open_file(&a.file, &opts, &video, &mut |done, total| {
        progress.show(done, total)
    });
    progress.finish();
    opened.map_err(|e| refused(&e))
}

/// `--design`: the shaper of that kind for the first mode identified, as
/// `shaper --json`'s report.
fn designed_shaper(
    a: &IdentifyArgs,
    id: &Identification,
) -> Result<Option<serde_json::Value>, Failure> {
    let Some(kind) = &a.design else {
        return Ok(None);
    };
    let m = &id.modes[0];
    design_json(a, kind, m.freq_hz, m.damping_ratio).map(Some)
}

/// The shaper of `kind` for a mode at `freq_hz` and `damping_ratio`, as
/// `shaper --json`'s report, with `--export`'s text.
fn design_json(
    a: &IdentifyArgs,
    kind: &str,
    freq_hz: f64,
    damping_ratio: f64,
) -> Result<serde_json::Value, Failure> {
    let refused = |e| match e {
        // the kind is the one setting `--design` gives
        DesignError::Setting(b) => Failure::from(BadInput(b.said_as(|_| "--design".into()))),
        e => Failure::from(BadInput(e.to_string())),
    };
    let r = mode_request(kind, freq_hz, damping_ratio).map_err(refused)?;
    // with --export, designed within what that firmware runs
    let Some(t) = &a.export else {
        return Ok(design(&r).map_err(refused)?.json());
    };
    let within = design_within(&r, t).map_err(refused)?;
    let mut report = within.designed.json();
    report["export"] =
        serde_json::Value::String(super::export::within_text(t, &within, &a.for_axis)?);
    Ok(report)
}

/// `--validate SCENE`: the scene's model driven by the record's hub
/// column, against the record, if asked.
fn validation(
    a: &IdentifyArgs,
    o: &Overrides,
    m: &Measured,
) -> Result<Option<Validation>, Failure> {
    let Some(scene_path) = &a.validate else {
        return Ok(None);
    };
    let from_tip_m = a.at.first().copied().unwrap_or(VALIDATION_FROM_TIP_M);
    validate(&load(scene_path, o)?, m, from_tip_m)
        .map(Some)
        .map_err(experiment_failed)
}

/// The identification as text: the record, each mode with every method's
/// estimate, the modes above and left out, the fit, and the shaper and the
/// validation when asked for.
fn print_identification(
    m: &Measured,
    id: &Identification,
    shaper: Option<&serde_json::Value>,
    fit_pct: Option<f64>,
) {
    print_read(m);
    println!("identified from {}", m.label);
    println!(
        "  {} samples at {} Hz, band {:.2}–{:.2} Hz",
        m.t_s.len(),
        format_rate(m.rate_hz),
        id.band_hz.0,
        id.band_hz.1
    );
    for n in &id.notes {
        println!("  {n}");
    }
    for m in &id.modes {
        let quality = match (m.r2, m.coherence) {
            (_, Some(c)) => format!("coherence {c:.3}"),
            (Some(r2), None) => format!("R² {r2:.4}"),
            (None, None) => String::new(),
        };
        println!(
            "  mode {}  {:10.5} Hz   ζ = {:.5}   SNR {:5.1} dB   {quality}   found by {}",
            m.mode,
            m.freq_hz,
            m.damping_ratio,
            m.snr_db,
            m.methods.join(", ")
        );
        for e in m.estimates.iter().skip(1) {
            println!(
                "          {:10.5} Hz   ζ = {:.5}   ({})",
                e.freq_hz, e.damping_ratio, e.method
            );
        }
    }
    if !id.more_modes.is_empty() {
        println!(
            "  {} more mode(s) above, at {} Hz (--modes {} shows them)",
            id.more_modes.len(),
            id.more_modes
                .iter()
                .map(|m| format!("{:.4}", m.freq_hz))
                .collect::<Vec<_>>()
                .join(", "),
            id.modes.len() + id.more_modes.len()
        );
    }
    for l in &id.lines {
        println!("  {}", l.describe());
    }
    for l in &id.left_out {
        println!(
            "  left out: {:.4} Hz ({}): {}",
            l.freq_hz, l.method, l.reason
        );
    }
    println!("  fit NRMSE {:.4}", id.nrmse);
    if let Some(p) = id.poor_reason() {
        println!("  caution: {p}");
    }
    if let Some(s) = shaper {
        print_shaper(s);
    }
    if let Some(fit) = fit_pct {
        println!("  model validation: fit {fit:.2} % (100 × (1 − NRMSE))");
    }
}

/// `--design`'s shaper: its kind and impulses, and `--export`'s text.
fn print_shaper(s: &serde_json::Value) {
    println!("  shaper {}: {}", s["kind"], s["impulses"]);
    if let Some(e) = s["export"].as_str() {
        print!("{e}");
    }
}

/// What reading the record found, as the report's first lines.
fn print_read(m: &Measured) {
    for l in m.track.iter().flat_map(|t| t.lines()) {
        println!("{l}");
    }
    if let Some(r) = &m.report {
        for l in r.lines() {
            println!("{l}");
        }
    }
}
