//! `shaper`: one shaper designed and analysed, as text or the JSON of docs/formats.md.

use anyhow::Result;

use beamlab::shaping::{Impulse, duration_s, insensitivity, residual_vibration};
use beamlab::workflow::BadSetting;
use beamlab::workflow::shaper::{DesignError, Request, WithinFirmware, design, design_within};

use crate::cli::ShaperArgs;
use crate::failure::{BadInput, Failure};

pub(crate) fn shaper(a: &ShaperArgs) -> Result<(), Failure> {
    let request = Request {
        kind: a.kind.clone(),
        freq_hz: a.freq,
        damping: a.damping,
        order: a.order,
        tolerance: a.tolerance,
        negative: a.negative,
        si_range: a.range.clone(),
        freq2_hz: a.freq2,
        times_s: a.times.clone(),
        amplitudes: a.amplitudes.clone(),
        rounding_s: a.rounding,
        max_impulses: None,
    };
    let refused = |e: DesignError| {
        Failure::from(BadInput(match e {
            DesignError::Setting(s) => s.said_as(flag),
            DesignError::Design(e) => e.to_string(),
        }))
    };
    // with --export, designed within what that firmware runs
    let within = match &a.export {
        Some(t) => design_within(&request, t).map_err(refused)?,
        None => WithinFirmware {
            designed: design(&request).map_err(refused)?,
            limit: None,
        },
    };
    let export = match &a.export {
        Some(t) => Some(super::export::within_text(t, &within, &a.for_axis)?),
        None => None,
    };
    let d = within.designed;
    if let (Some(e), false) = (&export, a.json) {
        print!("{e}");
        return Ok(());
    }
    if a.json {
        let mut out = d.json();
        if let Some(e) = &export {
            out["export"] = serde_json::Value::String(e.clone());
        }
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        let (imp, freq, damping) = (&d.impulses, d.freq_hz, d.damping);
        let v: Vec<f64> = [0.9, 1.0, 1.1]
            .iter()
            .map(|r| residual_vibration(imp, r * freq, damping))
            .collect();
        let ins = insensitivity(imp, freq, damping, a.tolerance);
        println!("{} at {freq} Hz, ζ = {damping}", d.name);
        print_impulses_and_figures(imp, ins, &v, a.tolerance);
        for &(lo, hi, worst) in &d.si_bands {
            println!(
                "  worst V over {lo:.4}..{hi:.4} Hz: {worst:.6} (≤ {})",
                a.tolerance
            );
        }
    }
    Ok(())
}

/// A setting's name as the command line says it: the shaper's kind is
/// the positional argument, every other one its flag.
fn flag(setting: &str) -> String {
    match setting {
        "kind" => "unknown shaper".into(),
        "freq_hz" => "--freq".into(),
        s => BadSetting::flag(s),
    }
}

/// The impulses, the duration, the insensitivity (the band where V stays
/// under `tolerance`) and V at 0.9, 1.0 and 1.1 times the frequency.
fn print_impulses_and_figures(imp: &[Impulse], insensitivity: f64, v: &[f64], tolerance: f64) {
    for i in imp {
        println!("  t = {:.6} s   A = {:.6}", i.t_s, i.amplitude);
    }
    println!("  duration        {:.6} s", duration_s(imp));
    println!(
        "  insensitivity   {:.4} (band where V ≤ {} %)",
        insensitivity,
        100.0 * tolerance
    );
    println!(
        "  V at 0.9 / 1.0 / 1.1 f: {:.4} / {:.4} / {:.4}",
        v[0], v[1], v[2]
    );
}
