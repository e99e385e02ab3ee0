//! `simulate`, `compare` and `modes`: a scene run headless, its metrics, its natural modes.

use std::io::Write;
use std::path::Path;

use anyhow::{Context, Result};

use beamlab::model::frequencies::natural_modes;
use beamlab::scene::{Scene, ShaperChoice};
use beamlab::sim::RunError;
use beamlab::sim::metrics::{Metrics, compare, evaluate};

use crate::failure::{BadInput, Failure};

pub(crate) fn simulate(scene: &Scene, csv: Option<&Path>, json: bool) -> Result<(), Failure> {
    let (run, m) = evaluate(scene)?;
    let tips = run.samples.iter().map(|s| s.tip_deflection_m);
    if let Some(w) = beamlab::model::range::run_warning(&scene.params, tips) {
        eprintln!("warning: {w}");
    }
    if let Some(path) = csv {
        let mut w = std::io::BufWriter::new(
            std::fs::File::create(path)
                .with_context(|| format!("cannot create {}", path.display()))?,
        );
        beamlab::sim::series::write_csv(&run.samples, &mut w)?;
        w.flush()?;
    }
    if json {
        println!("{}", serde_json::to_string_pretty(&m)?);
    } else {
        println!("{}", scene.name);
        println!("  shaper            {}", m.shaper);
        println!(
            "  residual          {:.4} mm ({:.2} % of unshaped)",
            m.residual_m * 1e3,
            m.residual_pct
        );
        println!("  peak deflection   {:.4} mm", m.peak_m * 1e3);
        match m.settling_s {
            Some(s) => println!("  settling (5 %)    {s:.3} s"),
            None => println!("  settling (5 %)    not within the run"),
        }
        println!("  shaper delay      {:.4} s", m.delay_s);
        println!("  move time         {:.4} s", m.move_time_s);
        println!("  contour error     {:.4} mm", m.contour_error_m * 1e3);
        if matches!(scene.params.hub.drive, beamlab::model::Drive::Force { .. }) {
            println!("  peak hub force    {:.3} N", m.peak_force_n);
            println!("  control effort    {:.4} N²·s", m.effort_n2_s);
            if let Some(max) = scene.params.hub.max_force_n {
                println!("  at the {max} N limit  {:.3} s", m.saturated_s);
            }
        }
        println!(
            "  steps             {} at dt = {} s",
            beamlab::sim::steps_in(scene.duration_s, scene.dt_s),
            scene.dt_s
        );
    }
    Ok(())
}

/// The scene's shaper settings under each kind `--shapers` names.
pub(crate) fn shaper_choices(
    scene: &Scene,
    names: &[String],
) -> Result<Vec<ShaperChoice>, Failure> {
    beamlab::workflow::robustness::shaper_choices(scene, names)
        .map_err(|e| BadInput(e.said_as(beamlab::workflow::BadSetting::flag)).into())
}

pub(crate) fn compare_cmd(scene: &Scene, names: &[String], json: bool) -> Result<(), Failure> {
    let choices = shaper_choices(scene, names)?;
    let rows: Vec<Metrics> = compare(scene, &choices)?;
    if json {
        println!("{}", serde_json::to_string_pretty(&rows)?);
        return Ok(());
    }
    println!("{}", scene.name);
    println!(
        "| shaper | residual (mm) | residual (% of unshaped) | settling 5 % (s) | delay (s) | peak (mm) | contour error (mm) |"
    );
    println!("|---|---:|---:|---:|---:|---:|---:|");
    for r in &rows {
        println!(
            "| {} | {:.3} | {:.2} | {} | {:.4} | {:.3} | {:.3} |",
            r.shaper,
            r.residual_m * 1e3,
            r.residual_pct,
            r.settling_s
                .map(|s| format!("{s:.3}"))
                .unwrap_or_else(|| "—".into()),
            r.delay_s,
            r.peak_m * 1e3,
            r.contour_error_m * 1e3
        );
    }
    Ok(())
}

pub(crate) fn modes(scene: &Scene, json: bool) -> Result<(), Failure> {
    let axes = natural_modes(&scene.params).map_err(RunError::from)?;
    let closed =
        beamlab::model::feedback::closed_loop_poles(&scene.params).map_err(RunError::from)?;
    let margins = beamlab::model::margins::loop_margins(&scene.params).map_err(RunError::from)?;
    if json {
        let mut obj = serde_json::Map::new();
        for a in &axes {
            let list: Vec<_> = a
                .modes
                .iter()
                .map(|m| serde_json::json!({"mode": m.mode, "freq_hz": m.freq_hz, "damping_ratio": m.damping_ratio}))
                .collect();
            obj.insert(a.axis.to_string(), serde_json::Value::Array(list));
        }
        if let Some(poles) = &closed {
            obj.insert("closed_loop".into(), serde_json::to_value(poles)?);
        }
        if let Some(m) = &margins {
            obj.insert("margins".into(), serde_json::to_value(m)?);
        }
        println!(
            "{}",
            serde_json::to_string_pretty(&serde_json::Value::Object(obj))?
        );
    } else {
        for a in &axes {
            println!("direction {}", a.axis);
            if let Some(f0) = a.rigid_body_hz {
                println!("  rigid body  {f0:.3e} Hz");
            }
            for m in &a.modes {
                println!(
                    "  mode {:2}  {:14.6} Hz   ζ = {:.6}",
                    m.mode, m.freq_hz, m.damping_ratio
                );
            }
        }
        if let Some(poles) = &closed {
            println!("closed loop (hub servo and feedback), by frequency");
            for p in poles {
                println!(
                    "  {} {:<7} {:14.6} Hz   ζ = {:+.6}{}",
                    p.axis,
                    p.label,
                    p.freq_hz,
                    p.damping_ratio,
                    if p.unstable() { "   UNSTABLE" } else { "" }
                );
            }
        }
        for m in margins.iter().flatten() {
            let show = |v: Option<f64>, at: Option<f64>, unit: &str| match (v, at) {
                (Some(v), Some(f)) => format!("{v:+.2} {unit} at {f:.3} Hz"),
                _ => "none in 0.01..2000 Hz".into(),
            };
            println!(
                "loop broken at the hub force ({}): gains may grow {}, shrink {}; phase margin {}",
                m.axis,
                show(m.gain_up_db, m.gain_up_at_hz, "dB"),
                show(m.gain_down_db, m.gain_down_at_hz, "dB"),
                show(m.phase_deg, m.phase_at_hz, "°")
            );
        }
    }
    Ok(())
}
