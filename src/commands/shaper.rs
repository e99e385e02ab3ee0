//! `shaper`: one shaper designed and analysed, as text or the JSON of interface.md.

use anyhow::Result;

use beamlab::shaping::design::ShaperOptions;
use beamlab::shaping::{
    Impulse, ShaperKind, custom, duration_s, insensitivity, residual_vibration, round_to_period,
};

use crate::cli::ShaperArgs;
use crate::failure::{BadInput, Failure};

pub(crate) fn shaper(a: &ShaperArgs) -> Result<(), Failure> {
    let bad = |e: beamlab::shaping::ShaperError| Failure::from(BadInput(e.to_string()));
    let opts = ShaperOptions {
        order: a.order,
        vtol: a.tolerance,
        negative: a.negative,
    };
    if !(a.tolerance.is_finite() && a.tolerance > 0.0 && a.tolerance < 1.0) {
        return Err(BadInput(format!(
            "--tolerance {}: expected a tolerable vibration in (0, 1)",
            a.tolerance
        ))
        .into());
    }
    let kind = if a.kind == "custom" {
        ShaperKind::Custom(custom(&a.times, &a.amplitudes).map_err(bad)?)
    } else {
        if !a.times.is_empty() || !a.amplitudes.is_empty() {
            return Err(
                BadInput("--times and --amplitudes go with the custom shaper only".into()).into(),
            );
        }
        ShaperKind::parse(&a.kind, &opts).ok_or_else(|| {
            BadInput(format!(
                "unknown shaper {}: expected one of {}",
                a.kind,
                ShaperKind::NAMES
            ))
        })?
    };
    let (freq, damping) = (a.freq, a.damping);
    let mut imp: Vec<Impulse> = kind.design(freq, damping).map_err(bad)?;
    if let Some(p) = a.rounding {
        imp = round_to_period(&imp, p).map_err(bad)?;
    }
    let v: Vec<f64> = [0.9, 1.0, 1.1]
        .iter()
        .map(|r| residual_vibration(&imp, r * freq, damping))
        .collect();
    let ins = insensitivity(&imp, freq, damping, a.tolerance);
    let name = kind.name();
    if a.json {
        let out = shaper_report(&name, &imp, freq, damping, a.tolerance);
        println!("{}", serde_json::to_string_pretty(&out)?);
    } else {
        println!("{name} at {freq} Hz, ζ = {damping}");
        for i in &imp {
            println!("  t = {:.6} s   A = {:.6}", i.t_s, i.amplitude);
        }
        println!("  duration        {:.6} s", duration_s(&imp));
        println!(
            "  insensitivity   {:.4} (band where V ≤ {} %)",
            ins,
            100.0 * a.tolerance
        );
        println!(
            "  V at 0.9 / 1.0 / 1.1 f: {:.4} / {:.4} / {:.4}",
            v[0], v[1], v[2]
        );
    }
    Ok(())
}

/// The `shaper` JSON of interface.md for a designed impulse list.
pub(crate) fn shaper_report(
    kind: &str,
    imp: &[Impulse],
    freq: f64,
    damping: f64,
    vtol: f64,
) -> serde_json::Value {
    let v = |r: f64| residual_vibration(imp, r * freq, damping);
    serde_json::json!({
        "kind": kind, "freq_hz": freq, "damping_ratio": damping,
        "impulses": imp.iter().map(|i| serde_json::json!({"t": i.t_s, "a": i.amplitude})).collect::<Vec<_>>(),
        "duration_s": duration_s(imp),
        "insensitivity": insensitivity(imp, freq, damping, vtol),
        "vibration_at": {"0.9": v(0.9), "1.0": v(1.0), "1.1": v(1.1)},
    })
}
