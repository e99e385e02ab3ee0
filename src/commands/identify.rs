//! `identify`: modes and damping from a measured record or a virtual experiment; a shaper
//! designed from them, a model validated against them, a figure of the fit.

use std::io::Write;

use anyhow::{Context, Result};

use beamlab::ident::analysis::{Identification, OutputKind};
use beamlab::ident::format_rate;
use beamlab::motion::Sweep;
use beamlab::scene::Scene;
use beamlab::setting::SaidAs;
use beamlab::shaping::ShaperKind;
use beamlab::shaping::design::ShaperOptions;
use beamlab::sim::experiment::{Experiment, Sensor, run_experiment};
use beamlab::workflow::BadSetting;
use beamlab::workflow::identify::{
    Measured, Settings, Words, identify_measured, open_file, output_kind_of, report_json,
};

/// A virtual experiment's sensor rate when `--rate` does not say (Hz).
const EXPERIMENT_RATE_HZ: f64 = 100.0;

use super::ident_figures::{FigureStyle, identification_figure, validation_figure};
use crate::cli::{FreqAxis, IdentifyArgs, MagnitudeScale, Overrides};
use crate::commands::load;
use crate::failure::{BadInput, Failure, Flags, refused};

pub(crate) fn identify_cmd(a: &IdentifyArgs, o: &Overrides) -> Result<(), Failure> {
    let bad = |m: String| Failure::from(BadInput(m));
    let said = |e: BadSetting| bad(e.said_as(BadSetting::flag));
    let band = match a.band.as_slice() {
        [] => None,
        [lo, hi] => Some((*lo, *hi)),
        other => return Err(bad(format!("--band {other:?}: expected LO,HI in Hz"))),
    };
    let settings = Settings::checked(a.modes, band, a.input_kind.as_deref()).map_err(said)?;
    let output_kind = output_kind_of(a.output_kind.as_deref()).map_err(said)?;
    // a scene runs its virtual experiment; an exam file (TOML too) is records
    use beamlab::workflow::input::{InputKind, kind_of};
    let is_scene = a.experiment.is_some() || kind_of(&a.file) == InputKind::Scene;
    let records = if is_scene {
        vec![from_experiment(a, o, output_kind)?]
    } else {
        from_file(a)?
    };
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
    let validation = validation(a, o, m, m.output_kind)?;
    if let Some(p) = &a.plot {
        let figure = match &validation {
            Some(((fit, sim), measured)) => validation_figure(&m.t_s, measured, sim, *fit),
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
        fit_pct: validation.as_ref().map(|((fit, _), _)| *fit),
    })
}

/// The record of a virtual experiment on the scene (`--experiment`,
/// `--rate`, `--noise`, `--at`, `--duration`), written to `--csv` if asked.
fn from_experiment(
    a: &IdentifyArgs,
    o: &Overrides,
    output_kind: Option<OutputKind>,
) -> Result<Measured, Failure> {
    let bad = |m: String| Failure::from(BadInput(m));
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
    let rate = a.rate.unwrap_or(EXPERIMENT_RATE_HZ);
    if !(rate.is_finite() && rate > 0.0 && rate <= 1.0 / scene.dt_s) {
        return Err(bad(format!(
            "--rate {rate}: expected a rate in (0, {}] Hz (one sample per sim.dt at most)",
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
        rate_hz: rate,
        from_tip_m: a.at.clone(),
        noise: a.noise,
        seed: a.seed,
    };
    let rec = run_experiment(&scene, experiment, &sensor, a.duration)?;
    if let Some(p) = &a.csv {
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
    }
    let output = rec.outputs[0].1.clone();
    let label = format!(
        "{} ({} experiment on the simulated beam, {} noise)",
        scene.name,
        a.experiment.as_deref().unwrap_or("decay"),
        a.noise
    );
    Ok(Measured {
        t_s: rec.t_s,
        input: Some(rec.hub_m),
        input_is_acceleration: false,
        output,
        output_kind: output_kind.unwrap_or_default(),
        rate_hz: rec.rate_hz,
        label,
        report: None,
        track: None,
    })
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
/// `shaper_report`'s JSON.
fn designed_shaper(
    a: &IdentifyArgs,
    id: &Identification,
) -> Result<Option<serde_json::Value>, Failure> {
    let Some(kind) = &a.design else {
        return Ok(None);
    };
    let bad = |m: String| Failure::from(BadInput(m));
    let m = &id.modes[0];
    let k = ShaperKind::parse(kind, &ShaperOptions::default()).ok_or_else(|| {
        bad(format!(
            "--design {kind}: expected one of {}",
            ShaperKind::names()
        ))
    })?;
    let z = k.design_zeta(m.damping_ratio);
    let imp = k.design(m.freq_hz, z).map_err(|e| bad(e.to_string()))?;
    let mut report = beamlab::shaping::report::shaper_json(
        &k.name(),
        &imp,
        m.freq_hz,
        z,
        beamlab::shaping::EI_VTOL,
    );
    if let Some(t) = &a.export {
        let text = super::export::shaper_text(t, &k.name(), m.freq_hz, z, &imp, &a.for_axis)?;
        report["export"] = serde_json::Value::String(text);
    }
    Ok(Some(report))
}

/// `--validate SCENE`: the scene's model driven by the record's hub column,
/// its fit (%) and simulated deflection, and the measured deflection.
type Validation = ((f64, Vec<f64>), Vec<f64>);

/// The validation `--validate` asks for, if it does.
fn validation(
    a: &IdentifyArgs,
    o: &Overrides,
    m: &Measured,
    output_kind: OutputKind,
) -> Result<Option<Validation>, Failure> {
    let bad = |m: String| Failure::from(BadInput(m));
    match (&a.validate, &m.input) {
        (None, _) => Ok(None),
        (Some(_), None) => Err(bad(
            "--validate drives the model with the hub column: the record has none (--input none)"
                .into(),
        )),
        (Some(_), Some(_))
            if !matches!(output_kind, OutputKind::Deflection | OutputKind::Absolute) =>
        {
            Err(bad(format!(
                "--validate compares deflections; the output is {output_kind:?}"
            )))
        }
        (Some(scene_path), Some(hub)) => {
            let deflection: Vec<f64> = if output_kind == OutputKind::Absolute {
                m.output.iter().zip(hub).map(|(y, h)| y - h).collect()
            } else {
                m.output.clone()
            };
            let fit = validate(
                &load(scene_path, o)?,
                &m.t_s,
                hub,
                &deflection,
                m.rate_hz,
                a.at.first().copied().unwrap_or(0.01),
            )?;
            Ok(Some((fit, deflection)))
        }
    }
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
        println!("  shaper {}: {}", s["kind"], s["impulses"]);
        if let Some(e) = s["export"].as_str() {
            print!("{e}");
        }
    }
    if let Some(fit) = fit_pct {
        println!("  model validation: fit {fit:.2} % (100 × (1 − NRMSE))");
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

/// Drives the scene's model with the measured hub position and returns the
/// fit (%, see `ident::fit_percent`) and the simulated deflection at `from_tip_m`.
pub(crate) fn validate(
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
