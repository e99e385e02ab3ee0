//! `identify`: modes and damping from a measured record or a virtual experiment; a shaper
//! designed from them, a model validated against them, a figure of the fit.

use std::io::Write;

use anyhow::{Context, Result};

use beamlab::ident::analysis::{Identification, IdentifyOptions, OutputKind, identify};
use beamlab::ident::format_rate;
use beamlab::ident::frf::InputKind;
use beamlab::motion::Sweep;
use beamlab::scene::Scene;
use beamlab::shaping::ShaperKind;
use beamlab::shaping::design::ShaperOptions;
use beamlab::sim::experiment::{Experiment, Sensor, run_experiment};

/// A virtual experiment's sensor rate when `--rate` does not say (Hz).
const EXPERIMENT_RATE_HZ: f64 = 100.0;

use super::ident_figures::{FigureStyle, identification_figure, validation_figure};
use super::shaper::shaper_report;
use crate::cli::{FreqAxis, IdentifyArgs, MagnitudeScale, Overrides};
use crate::commands::load;
use crate::failure::{BadInput, Failure};

pub(crate) fn identify_cmd(a: &IdentifyArgs, o: &Overrides) -> Result<(), Failure> {
    let bad = |m: String| Failure::from(BadInput(m));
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
    let is_scene = a.experiment.is_some() || a.file.extension().is_some_and(|e| e == "toml");
    let m = if is_scene {
        from_experiment(a, o)?
    } else {
        from_csv(a)?
    };
    let output_kind = OutputKind::parse(&a.output_kind).ok_or_else(|| {
        bad(format!(
            "--output-kind {}: expected {}",
            a.output_kind,
            OutputKind::NAMES
        ))
    })?;
    let opts = IdentifyOptions {
        modes: a.modes,
        band_hz: band,
        input_kind,
        output_kind,
    };
    let id = identify(&m.t_s, m.input.as_deref(), &m.output, m.rate_hz, &opts)
        .map_err(|e| bad(e.to_string()))?;
    let shaper_json = designed_shaper(a, &id)?;
    let validation = validation(a, o, &m, output_kind)?;
    if let Some(p) = &a.plot {
        let figure = match &validation {
            Some(((fit, sim), measured)) => validation_figure(&m.t_s, measured, sim, *fit),
            None => identification_figure(
                &id,
                &m.label,
                output_kind,
                FigureStyle {
                    log_freq: a.freq_axis == FreqAxis::Log,
                    db: a.magnitude == MagnitudeScale::Db,
                },
            ),
        };
        figure.save(p).map_err(|e| bad(format!("--plot: {e}")))?;
    }
    let fit_pct = validation.as_ref().map(|((fit, _), _)| *fit);
    if a.json {
        let mut v = serde_json::json!({
            "samples": m.t_s.len(),
            "rate_hz": m.rate_hz,
            "band_hz": [id.band_hz.0, id.band_hz.1],
            "modes": id.modes,
            "more_modes": id.more_modes,
            "left_out": id.left_out,
            "nrmse": id.nrmse,
            "warnings": m.warnings,
            "notes": id.notes,
            "poor": id.poor_reason(),
        });
        if let Some(s) = shaper_json {
            v["shaper"] = s;
        }
        if let Some(fit) = fit_pct {
            v["validation"] = serde_json::json!({ "fit_pct": fit });
        }
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        print_identification(&m, &id, shaper_json.as_ref(), fit_pct);
    }
    Ok(())
}

/// A record to identify from: its times (s), the hub's position if it has
/// one, the output, the sample rate (Hz), what it is, and what reading it
/// warned of.
struct Measured {
    t_s: Vec<f64>,
    input: Option<Vec<f64>>,
    output: Vec<f64>,
    rate_hz: f64,
    label: String,
    warnings: Vec<String>,
}

/// The record of a virtual experiment on the scene (`--experiment`,
/// `--rate`, `--noise`, `--at`, `--duration`), written to `--csv` if asked.
fn from_experiment(a: &IdentifyArgs, o: &Overrides) -> Result<Measured, Failure> {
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
        output,
        rate_hz: rec.rate_hz,
        label,
        warnings: Vec::new(),
    })
}

/// The record in the CSV file `--file` (columns `--time`, `--input`,
/// `--output`, in `--time-units`, `--units` and `--output-units`).
fn from_csv(a: &IdentifyArgs) -> Result<Measured, Failure> {
    let bad = |m: String| Failure::from(BadInput(m));
    let length = |u: &str, what: &str| -> Result<f64, Failure> {
        match u {
            "m" | "m/s2" | "m/s^2" | "any" => Ok(1.0),
            "mm" => Ok(1e-3),
            "g" => Ok(beamlab::ident::record::STANDARD_GRAVITY_M_S2),
            u => Err(bad(format!("{what} {u}: expected m, mm, m/s2 or g"))),
        }
    };
    let input_scale = a
        .units
        .as_deref()
        .map(|u| length(u, "--units"))
        .transpose()?;
    let output_scale = match a.output_units.as_deref() {
        Some(u) => Some(length(u, "--output-units")?),
        None => input_scale,
    };
    let time_scale = match a.time_units.as_deref() {
        None | Some("s") => None,
        Some("ms") => Some(1e-3),
        Some(u) => return Err(bad(format!("--time-units {u}: expected s or ms"))),
    };
    let text = std::fs::read_to_string(&a.file)
        .map_err(|e| bad(format!("{}: cannot read: {e}", a.file.display())))?;
    let cols = beamlab::ident::record::CsvColumns {
        time: a.time.clone(),
        input: (a.input != "none").then(|| a.input.clone()),
        outputs: vec![a.output.clone()],
        time_scale,
        input_scale,
        output_scale,
        rate_hz: match a.rate {
            Some(r) if !(r.is_finite() && r > 0.0) => {
                return Err(bad(format!("--rate {r}: expected a rate in Hz above 0")));
            }
            r => r,
        },
    };
    let rec = beamlab::ident::record::read_csv(&text, &a.file.display().to_string(), &cols)
        .map_err(|e| bad(e.to_string()))?;
    let output = rec.outputs[0].1.clone();
    Ok(Measured {
        t_s: rec.t_s,
        input: rec.input,
        output,
        rate_hz: rec.rate_hz,
        label: a.file.display().to_string(),
        warnings: rec.warnings,
    })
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
    let z = if k.undamped_only() {
        0.0
    } else {
        m.damping_ratio
    };
    let imp = k.design(m.freq_hz, z).map_err(|e| bad(e.to_string()))?;
    Ok(Some(shaper_report(
        &k.name(),
        &imp,
        m.freq_hz,
        z,
        beamlab::shaping::EI_VTOL,
    )))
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
                "--validate compares deflections; the output is {}",
                a.output_kind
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
    for w in &m.warnings {
        eprintln!("warning: {w}");
    }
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
    }
    if let Some(fit) = fit_pct {
        println!("  model validation: fit {fit:.2} % (100 × (1 − NRMSE))");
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
