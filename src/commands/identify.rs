//! `identify`: modes and damping from a measured record or a virtual experiment; a shaper
//! designed from them, a model validated against them, a figure of the fit.

use std::io::Write;

use anyhow::{Context, Result};

use beamlab::scene::Scene;
use beamlab::shaping::ShaperKind;
use beamlab::shaping::design::ShaperOptions;

use super::shaper::shaper_report;
use crate::{BadInput, Failure, IdentifyArgs, Overrides, load};

pub(crate) fn identify_cmd(a: &IdentifyArgs, o: &Overrides) -> Result<(), Failure> {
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

pub(crate) fn identification_figure(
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
