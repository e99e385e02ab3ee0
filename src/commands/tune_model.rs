//! `tune --method model`: beamlab's own choice on a resonance test beside
//! the firmware's (`shaping::model_tune`): the modes it identified, the
//! shapers ranked, the firmware's pick measured the same way, and why the
//! two differ where they do.

use beamlab::ident::psd::{AxesSpectra, Spectrum};
use beamlab::shaping::duration_s;
use beamlab::shaping::firmware::{TEST_DAMPING_RATIOS, Tuned, vibrations};
use beamlab::shaping::model_tune::{BOX_VTOL, Candidate, SpectrumMode, box_residual, tune_model};

use crate::cli_tune::TuneArgs;
use crate::failure::{BadInput, Failure};

/// The rows shown of the ranking.
const SHOWN: usize = 8;

/// The firmware's pick measured as beamlab's candidates are.
fn firmware_row(t: &Tuned, z: f64, s: &Spectrum, modes: &[SpectrumMode]) -> Option<Candidate> {
    let p = &t.shapers[t.recommended];
    let (_, imp) = beamlab::shaping::firmware::design(t.firmware, &p.name, p.freq_hz, z)?;
    Some(Candidate {
        name: format!("{} (the firmware's)", p.name),
        freq_hz: p.freq_hz,
        damping_ratio: z,
        vibrations: vibrations(&imp, s, &TEST_DAMPING_RATIOS),
        box_residual: box_residual(&imp, modes),
        smoothing: p.smoothing,
        max_accel: p.max_accel,
        duration_s: duration_s(&imp),
        impulses: imp,
    })
}

/// Why beamlab's choice differs from the firmware's, in words.
fn why(ours: &Candidate, fw: &Candidate, modes: &[SpectrumMode]) -> String {
    let pct = |v: f64| 100.0 * v;
    let reason = if ours.name.contains('⊗') || ours.name.contains("both bands") {
        format!(
            "the two peaks ({}) are covered by one two-mode shaper, where one family covers one",
            modes
                .iter()
                .map(|m| format!("{:.1} Hz", m.freq_hz))
                .collect::<Vec<_>>()
                .join(" and ")
        )
    } else if ours.name == "si" {
        format!(
            "a range shaper over the identification's ±{:.0} % uncertainty in f",
            100.0 * modes[0].freq_uncertainty
        )
    } else if ours.name.contains("the firmware's") {
        "another of the firmware's own fits leaves less over the modes' uncertainty".to_string()
    } else {
        format!(
            "{} is designed at the identified ζ {:.3}",
            ours.name, ours.damping_ratio
        )
    };
    format!(
        "{reason}: its worst residual over the modes' uncertainty is {:.1} % against the firmware pick's {:.1} % (smoothing {:.3} against {:.3})",
        pct(ours.box_residual),
        pct(fw.box_residual),
        ours.smoothing,
        fw.smoothing
    )
}

/// The best-ranked candidate, and with --export the best the firmware
/// can express, its text, and the names passed over.
type Exportable<'a> = (Option<&'a Candidate>, Option<String>, Vec<String>);

/// See [`Exportable`].
fn exportable<'a>(a: &TuneArgs, ranked: &'a [Candidate]) -> Result<Exportable<'a>, Failure> {
    // with --export, the best the firmware can express
    let mut export = None;
    let mut skipped = Vec::new();
    let mut pick = ranked.first();
    if let Some(t) = &a.export {
        pick = None;
        for c in ranked {
            match super::export::shaper_text(
                t,
                &c.name,
                c.freq_hz,
                c.damping_ratio,
                &c.impulses,
                &a.for_axis,
            ) {
                Ok(text) => {
                    export = Some(text);
                    pick = Some(c);
                    break;
                }
                Err(_) => skipped.push(c.name.clone()),
            }
        }
    }
    Ok((pick, export, skipped))
}

/// One row of the table.
fn row(c: &Candidate) -> String {
    format!(
        "  {:<40} {:7.2} {:7.2} {:7.2} {:9.3} {:8.0} {:8.1}",
        c.name,
        c.freq_hz,
        100.0 * c.vibrations,
        100.0 * c.box_residual,
        c.smoothing,
        beamlab::shaping::firmware::suggested_max_accel(c.max_accel),
        1e3 * c.duration_s
    )
}

/// `tune --method model`.
pub(crate) fn model_cmd(
    a: &TuneArgs,
    spectra: &AxesSpectra,
    fitted: &Spectrum,
    fw: &Tuned,
    damping_ratio: f64,
) -> Result<(), Failure> {
    let (modes, ranked) = tune_model(spectra, Some(fw), damping_ratio);
    let (pick, export, skipped) = exportable(a, &ranked)?;
    let (Some(ours), Some(theirs)) = (pick, firmware_row(fw, damping_ratio, fitted, &modes)) else {
        return Err(BadInput(format!(
            "{}: no mode could be identified in the spectrum; `--method firmware` gives the firmware's fit alone",
            a.files[0].display()
        ))
        .into());
    };
    let differs =
        (ours.name != fw.shapers[fw.recommended].name).then(|| why(ours, &theirs, &modes));
    if a.json {
        let mut v = serde_json::json!({
            "method": "model",
            "modes": modes,
            "recommended": ours,
            "candidates": ranked,
            "firmware": { "follows": fw.firmware.follows(), "recommended": theirs, "shapers": fw.shapers },
            "why": differs,
            "passed_over": skipped,
        });
        if let Some(e) = &export {
            v["export"] = serde_json::Value::String(e.clone());
        }
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    println!(
        "beamlab's choice on {}, beside the firmware's",
        a.files[0].display()
    );
    for (k, m) in modes.iter().enumerate() {
        println!("  {}", m.describe(k + 1));
    }
    println!(
        "  {:<40} {:>7} {:>7} {:>7} {:>9} {:>8} {:>8}",
        "shaper", "f (Hz)", "vib %", "box %", "smoothing", "max_acc", "delay ms"
    );
    for c in ranked.iter().take(SHOWN) {
        println!("{}", row(c));
    }
    println!("{}", row(&theirs));
    println!(
        "  vib %: the firmware's remaining vibration on this spectrum; box %: the worst residual over each mode's f ± its uncertainty and ζ × 0.5–1.5 (chosen: the least smoothing with box % ≤ {:.0})",
        100.0 * BOX_VTOL
    );
    if !skipped.is_empty() {
        println!(
            "  passed over, as {} cannot express them: {}",
            a.export.as_deref().unwrap_or(""),
            skipped.join("; ")
        );
    }
    if ours.name.contains("Hz") {
        println!("Recommended: {}", ours.name);
    } else {
        println!("Recommended: {} at {:.2} Hz", ours.name, ours.freq_hz);
    }
    if let Some(w) = differs {
        println!("  it differs from the firmware's pick: {w}");
    }
    if let Some(e) = export {
        print!("{e}");
    }
    Ok(())
}
