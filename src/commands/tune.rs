//! `psd` and `tune`: a resonance test's spectra (a raw accelerometer record
//! or the firmware's processed spectrum CSV), and the printer firmware's
//! shaper fit on them, reproduced rule for rule (`shaping::firmware`), with
//! its graph and its settings in a firmware's words (`--export`).

use std::io::Write;
use std::path::Path;

use beamlab::ident::psd::{AxesSpectra, Spectrum, resonances_above};
use beamlab::shaping::firmware::{FitOptions, MAX_FREQ_HZ, Tuned};
use beamlab::workflow::BadSetting;
use beamlab::workflow::resonance::{
    ResonanceTest, axis_name, fit_tests, psd_json, read_resonance_test, tune_json,
};

use super::psd_figures::{psd_figure, tune_figure};
use crate::cli::PsdArgs;
use crate::cli_tune::TuneArgs;
use crate::failure::{BadInput, Failure};

/// Reads the resonance test at `path` (a sample counter timed at
/// `rate_hz` where the file states no rate).
fn read(path: &Path, rate_hz: Option<f64>) -> Result<ResonanceTest, Failure> {
    read_resonance_test(path, rate_hz).map_err(|e| crate::failure::refused(&e))
}

/// The axes `--axis` names: x, y, z, or all (each, and their sum).
fn axes_of(axis: &str) -> Result<Vec<char>, Failure> {
    match axis {
        "x" | "y" | "z" => Ok(vec![axis.chars().next().unwrap_or('x')]),
        "all" => Ok(vec!['x', 'y', 'z', 'a']),
        a => Err(BadInput(format!("--axis {a}: expected x, y, z or all")).into()),
    }
}

/// `beamlab psd`.
pub(crate) fn psd_cmd(a: &PsdArgs) -> Result<(), Failure> {
    let r = read(&a.file, a.rate)?;
    let axes = axes_of(&a.axis)?;
    let shown: Vec<(char, Spectrum)> = axes
        .iter()
        .filter_map(|&c| r.spectra.axis(c).map(|s| (c, s)))
        .collect();
    if shown.is_empty() {
        return Err(BadInput(format!(
            "{}: the record has no {} axis",
            a.file.display(),
            a.axis
        ))
        .into());
    }
    let figure = || psd_figure(&shown, &a.file.display().to_string(), a.max_psd);
    for p in [&a.png, &a.svg].into_iter().flatten() {
        figure()
            .save(p)
            .map_err(|e| BadInput(format!("{}: {e}", p.display())))?;
    }
    if let Some(p) = &a.csv {
        write_csv(p, &r.spectra)?;
    }
    if a.json {
        let v = psd_json(&shown);
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    println!("spectra of {} ({})", a.file.display(), r.source);
    let df = r.spectra.freq_hz.get(1).copied().unwrap_or(0.0);
    println!(
        "  {} bins, {:.4} Hz apart, (mm/s²)²/Hz; Welch: Kaiser β = 6, segments of 0.5 s or more (a power of two), half overlapping",
        r.spectra.freq_hz.len(),
        df
    );
    for w in &r.spectra.repairs {
        println!("  repaired: {w}");
    }
    // an axis's peaks count beside the sum's: a noise-only axis has none
    let floor = r
        .spectra
        .axis('a')
        .map_or(0.0, |a| a.psd.iter().copied().fold(0.0, f64::max) / 20.0);
    for (c, s) in &shown {
        let list: Vec<String> = resonances_above(s, floor)
            .iter()
            .map(|(f, p)| format!("{f:.1} Hz ({p:.3e})"))
            .collect();
        let list = if list.is_empty() {
            vec!["none (no peak stands clear of the spectrum around it and above a twentieth of the strongest)".to_string()]
        } else {
            list
        };
        println!("  {:8} resonances: {}", axis_name(*c), list.join(", "));
    }
    Ok(())
}

/// The spectra as the firmware's CSV writes them (its columns; up to 200 Hz).
fn write_csv(path: &Path, s: &AxesSpectra) -> Result<(), Failure> {
    let mut w = std::io::BufWriter::new(
        std::fs::File::create(path).map_err(|e| BadInput(format!("{}: {e}", path.display())))?,
    );
    writeln!(w, "freq,psd_x,psd_y,psd_z,psd_xyz")?;
    let sum = s.axis('a').map(|a| a.psd).unwrap_or_default();
    let zero = vec![0.0; s.freq_hz.len()];
    let col = |k: usize| s.axes[k].as_ref().unwrap_or(&zero);
    for (i, f) in s.freq_hz.iter().enumerate() {
        if *f >= MAX_FREQ_HZ {
            break;
        }
        writeln!(
            w,
            "{f:.1},{:.3e},{:.3e},{:.3e},{:.3e}",
            col(0)[i],
            col(1)[i],
            col(2)[i],
            sum[i]
        )?;
    }
    w.flush()?;
    Ok(())
}

/// The fit's options from the flags, each checked.
fn fit_options(a: &TuneArgs) -> Result<FitOptions, Failure> {
    FitOptions::checked(
        a.shapers.as_deref(),
        a.max_smoothing,
        a.scv,
        a.damping_ratio,
    )
    .and_then(|o| o.following(Some(&a.firmware), a.max_vibrations))
    .map_err(|e| BadInput(e.said_as(BadSetting::flag)).into())
}

/// `beamlab tune`.
pub(crate) fn tune_cmd(a: &TuneArgs) -> Result<(), Failure> {
    let o = fit_options(a)?;
    // a printer's address: its resonance test run and recorded first
    let live = a.files[0].to_str().filter(|f| f.contains("://"));
    let files = match live {
        Some(source) if a.files.len() == 1 => vec![super::tune_live::capture(a, source)?],
        Some(source) => {
            return Err(BadInput(format!(
                "{source}: a printer's resonance test is run alone, not beside files"
            ))
            .into());
        }
        None => a.files.clone(),
    };
    let tests = files
        .iter()
        .map(|f| read(f, a.rate))
        .collect::<Result<Vec<_>, _>>()?;
    let names: Vec<String> = files.iter().map(|f| f.display().to_string()).collect();
    let fitted: Vec<Spectrum> = tests.iter().map(|t| t.fitted.clone()).collect();
    let tuned =
        fit_tests(&fitted, &o, &names).map_err(|e| Failure::from(BadInput(e.to_string())))?;
    // the graph, the model's choice and the report show the first test
    let r = &tests[0];
    if a.png.is_some() || a.svg.is_some() {
        let figure = tune_figure(&r.spectra, &r.fitted, &tuned, &names.join(", "), a.max_psd);
        for p in [&a.png, &a.svg].into_iter().flatten() {
            figure
                .save(p)
                .map_err(|e| BadInput(format!("{}: {e}", p.display())))?;
        }
    }
    if a.method == crate::cli_tune::TuneMethod::Model {
        if files.len() > 1 {
            return Err(BadInput(format!(
                "{}: --method model reads one resonance test; several of one axis are fitted together by --method firmware",
                names.join(", ")
            ))
            .into());
        }
        return super::tune_model::model_cmd(a, &r.spectra, &r.fitted, &tuned, o.damping_ratio);
    }
    let picked = &tuned.shapers[tuned.recommended];
    let export = match &a.export {
        Some(target) => Some(super::export::firmware_text(
            tuned.firmware,
            target,
            &picked.name,
            picked.freq_hz,
            o.damping_ratio,
            &a.for_axis,
        )?),
        None => None,
    };
    if a.json {
        let mut v = tune_json(&tuned);
        if let Some(e) = &export {
            v["export"] = serde_json::Value::String(e.clone());
        }
        println!("{}", serde_json::to_string_pretty(&v)?);
        return Ok(());
    }
    print_tuned(&names, &tests, &tuned);
    if let Some(e) = export {
        print!("{e}");
    }
    Ok(())
}

/// The fit as the firmware's script says it, line for line.
fn print_tuned(names: &[String], tests: &[ResonanceTest], t: &Tuned) {
    let files: Vec<String> = names
        .iter()
        .zip(tests)
        .map(|(n, r)| format!("{n} ({})", r.source))
        .collect();
    println!(
        "the firmware's fit (the rules of {}) on {}",
        t.firmware.follows(),
        files.join(", ")
    );
    for (n, r) in names.iter().zip(tests) {
        for w in &r.spectra.repairs {
            println!(
                "  repaired{}: {w}",
                if names.len() > 1 {
                    format!(" in {n}")
                } else {
                    String::new()
                }
            );
        }
    }
    for s in &t.shapers {
        println!(
            "Fitted shaper '{}' frequency = {:.1} Hz (vibrations = {:.1}%, smoothing ~= {:.3})",
            s.name,
            s.freq_hz,
            100.0 * s.vibrations,
            s.smoothing
        );
        println!(
            "To avoid too much smoothing with '{}', suggested max_accel <= {:.0} mm/sec^2",
            s.name,
            s.suggested_max_accel()
        );
    }
    let p = &t.shapers[t.recommended];
    println!("Recommended shaper is {} @ {:.1} Hz", p.name, p.freq_hz);
}
