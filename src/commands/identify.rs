//! `identify`: modes and damping from a measured record or a virtual experiment; a shaper
//! designed from them, a model validated against them, a figure of the fit.

use std::io::Write;

use anyhow::{Context, Result};

use beamlab::scene::Scene;
use beamlab::shaping::ShaperKind;
use beamlab::shaping::design::ShaperOptions;

use super::ident_figures::{FigureStyle, identification_figure, validation_figure};
use super::shaper::shaper_report;
use crate::cli::{FreqAxis, IdentifyArgs, MagnitudeScale, Overrides};
use crate::commands::load;
use crate::failure::{BadInput, Failure};

pub(crate) fn identify_cmd(a: &IdentifyArgs, o: &Overrides) -> Result<(), Failure> {
    use beamlab::ident::analysis::{IdentifyOptions, OutputKind, identify};
    use beamlab::ident::format_rate;
    use beamlab::ident::frf::InputKind;
    use beamlab::motion::Sweep;
    use beamlab::sim::experiment::{Experiment, Sensor, run_experiment};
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
    let (t, input, output, rate, label, warnings) = if is_scene {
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
        (
            rec.t_s,
            Some(rec.hub_m),
            out,
            rec.rate_hz,
            label,
            Vec::new(),
        )
    } else {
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
        };
        let rec = beamlab::ident::record::read_csv(&text, &a.file.display().to_string(), &cols)
            .map_err(|e| bad(e.to_string()))?;
        let out = rec.outputs[0].1.clone();
        (
            rec.t_s,
            rec.input,
            out,
            rec.rate_hz,
            a.file.display().to_string(),
            rec.warnings,
        )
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
    let id =
        identify(&t, input.as_deref(), &output, rate, &opts).map_err(|e| bad(e.to_string()))?;
    let poor = id.poor_reason();
    let shaper_json = match &a.design {
        None => None,
        Some(kind) => {
            let m = &id.modes[0];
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
    let validation = match (&a.validate, &input) {
        (None, _) => None,
        (Some(_), None) => {
            return Err(bad(
                "--validate drives the model with the hub column: the record has none (--input none)".into(),
            ));
        }
        (Some(_), Some(_))
            if !matches!(output_kind, OutputKind::Deflection | OutputKind::Absolute) =>
        {
            return Err(bad(format!(
                "--validate compares deflections; the output is {}",
                a.output_kind
            )));
        }
        (Some(scene_path), Some(hub)) => {
            let deflection: Vec<f64> = if output_kind == OutputKind::Absolute {
                output.iter().zip(hub).map(|(y, h)| y - h).collect()
            } else {
                output.clone()
            };
            Some((
                validate(
                    &load(scene_path, o)?,
                    &t,
                    hub,
                    &deflection,
                    rate,
                    a.at.first().copied().unwrap_or(0.01),
                )?,
                deflection,
            ))
        }
    };
    if let Some(p) = &a.plot {
        let figure = match &validation {
            Some(((fit, sim), measured)) => validation_figure(&t, measured, sim, *fit),
            None => identification_figure(
                &id,
                &label,
                output_kind,
                FigureStyle {
                    log_freq: a.freq_axis == FreqAxis::Log,
                    db: a.magnitude == MagnitudeScale::Db,
                },
            ),
        };
        figure.save(p).map_err(|e| bad(format!("--plot: {e}")))?;
    }
    if a.json {
        let mut v = serde_json::json!({
            "samples": t.len(),
            "rate_hz": rate,
            "band_hz": [id.band_hz.0, id.band_hz.1],
            "modes": id.modes,
            "more_modes": id.more_modes,
            "left_out": id.left_out,
            "nrmse": id.nrmse,
            "warnings": warnings,
            "notes": id.notes,
            "poor": poor,
        });
        if let Some(s) = shaper_json {
            v["shaper"] = s;
        }
        if let Some(((fit, _), _)) = &validation {
            v["validation"] = serde_json::json!({ "fit_pct": fit });
        }
        println!("{}", serde_json::to_string_pretty(&v)?);
    } else {
        for w in &warnings {
            eprintln!("warning: {w}");
        }
        println!("identified from {label}");
        println!(
            "  {} samples at {} Hz, band {:.2}–{:.2} Hz",
            t.len(),
            format_rate(rate),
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
        if let Some(p) = &poor {
            println!("  caution: {p}");
        }
        if let Some(s) = shaper_json {
            println!("  shaper {}: {}", s["kind"], s["impulses"]);
        }
        if let Some(((fit, _), _)) = &validation {
            println!("  model validation: fit {fit:.2} % (100 × (1 − NRMSE))");
        }
    }
    Ok(())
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
