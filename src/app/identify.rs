//! The identification panel's work: a virtual experiment on the scene's
//! beam, or a measured record opened from a file, identified by the same
//! `ident` code as `beamlab identify`, and what was found made ready to
//! draw (`IdentOutcome`); an accelerometer record's spectra beside it,
//! for the resonance test's panel (`app::resonance`).

use std::path::Path;

use crate::ident::analysis::{Identification, IdentifyOptions, OutputKind};
use crate::ident::open::OpenOptions;
use crate::scene::Scene;
use crate::setting::SaidAs;
use crate::ui::{IdentExperiment, IdentOutcome, IdentState};
use crate::workflow::identify::{Measured, Settings, identify_measured, open_file};
use crate::workflow::input::{InputKind, kind_of};
use crate::workflow::resonance::swept_band;

use super::resonance::resonance_view;
use crate::ui::resonance_view::ResonanceView;

/// An outcome that is only an error.
fn failed(source: String, e: String) -> IdentOutcome {
    IdentOutcome {
        source,
        error: Some(e),
        ..Default::default()
    }
}

/// What an identification found, as the panel draws it.
fn outcome_of(id: &Identification, y_label: &str, source: String) -> IdentOutcome {
    let mut o = IdentOutcome {
        modes: id.modes.clone(),
        left_out: id
            .left_out
            .iter()
            .map(|l| format!("{:.3} Hz: {}", l.freq_hz, l.reason))
            .collect(),
        lines: id.lines.iter().map(|l| l.describe()).collect(),
        nrmse: id.nrmse,
        poor: id.poor_reason(),
        source,
        ..Default::default()
    };
    if let Some(frf) = &id.frf {
        for (f, measured, fit) in frf.magnitude_points() {
            o.measured.push([f, measured]);
            o.fit.push([f, fit]);
        }
        o.log_y = true;
        o.y_label = "|w / a_hub| (s²)".into();
    } else if let Some(d) = &id.decay {
        let pairs = |v: &[f64]| d.timed(v).into_iter().map(|(t, y)| [t, y]).collect();
        o.measured = pairs(&d.samples);
        o.fit = pairs(&d.fit.fitted);
        o.y_label = y_label.into();
    }
    o
}

/// The identification panel's virtual experiment on the scene's beam, and
/// what was found (the app calls it when the panel asks; tests call it directly).
pub fn run_ident(scene: &Scene, state: &IdentState) -> IdentOutcome {
    use crate::sim::experiment::Experiment;
    use crate::workflow::experiment::{ExperimentSettings, virtual_record};
    let (experiment, name) = match state.experiment {
        IdentExperiment::Decay => (Experiment::Decay, "free decay"),
        IdentExperiment::Chirp => (Experiment::Chirp(crate::motion::Sweep::Linear), "chirp"),
    };
    let source = format!("a virtual experiment ({name}) on this beam");
    let settings = ExperimentSettings {
        experiment,
        noise: state.noise,
        ..Default::default()
    };
    let m = match virtual_record(scene, &settings) {
        Ok((m, _)) => m,
        Err(e) => return failed(source, e.to_string()),
    };
    match identify_measured(&m, &Default::default()) {
        Ok(id) => outcome_of(&id, "w (m)", source),
        Err(e) => failed(source, e.to_string()),
    }
}

/// A record opened from a file, ready for the features that show it.
#[derive(Debug, Clone, Default)]
pub struct RecordOpened {
    /// Its identification, for the Identify panel (a resonance test's:
    /// what was read, and that it is one, with no free-decay fit).
    pub outcome: IdentOutcome,
    /// The archive's runs (one name a run; empty for a text file).
    pub runs: Vec<String>,
    /// Its spectra and the printer firmware's fit, for the resonance
    /// test's panel: an accelerometer record's.
    pub resonance: Option<ResonanceView>,
}

/// The record in the file at `path` (the archive's `run`, else its
/// first), identified with every inference `beamlab identify` makes with
/// no flag; a resonance test (a firmware's spectrum, a sweep) said to be
/// one, with no fit.
pub fn run_record(path: &Path, run: Option<&str>) -> RecordOpened {
    let name = path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    );
    // a resonance test is shown as one, as `beamlab identify FILE` says it
    if kind_of(path) == InputKind::Spectrum {
        return resonance_test(path, name, Vec::new(), None);
    }
    // the same opening as `beamlab identify FILE`: a video is tracked off
    // the UI thread by the video feature, so only records come here
    let opened = match open_file(
        path,
        &OpenOptions::default(),
        &Default::default(),
        &mut |_, _| {},
    ) {
        Ok(o) => o,
        Err(e) => {
            return RecordOpened {
                outcome: failed(name, e.said_as(&super::said::Controls)),
                ..Default::default()
            };
        }
    };
    let run_of = |m: &Measured| m.report.as_ref().and_then(|r| r.run.clone());
    let runs: Vec<String> = opened.iter().filter_map(run_of).collect();
    let r = run
        .and_then(|want| opened.iter().find(|m| run_of(m).as_deref() == Some(want)))
        .unwrap_or(&opened[0]);
    let source = match run_of(r) {
        Some(run) => format!("{name}, run \"{run}\""),
        None => name,
    };
    if runs.is_empty()
        && let Some(band) = swept_band(r)
    {
        let read = r.report.as_ref().map(|r| r.lines()).unwrap_or_default();
        return resonance_test(path, source, read, Some(band));
    }
    let outcome = identified(r, source);
    // an accelerometer's record has spectra to show: a printer firmware's
    // own is a resonance test, and its section opens by itself
    let resonance = (r.output_kind == OutputKind::Acceleration && runs.is_empty())
        .then(|| {
            let printer = r
                .report
                .as_ref()
                .is_some_and(|rep| rep.format.starts_with("printer"));
            resonance_view(path, printer)
        })
        .flatten();
    RecordOpened {
        outcome,
        runs,
        resonance,
    }
}

/// A resonance test (a spectrum CSV, or a raw record sweeping `band`
/// Hz), shown as one: what was read, what it is, and the resonance view
/// open, with no free-decay fit (which would explain none of it).
fn resonance_test(
    path: &Path,
    source: String,
    read: Vec<String>,
    band: Option<(f64, f64)>,
) -> RecordOpened {
    let swept = band.map_or(String::new(), |(lo, hi)| {
        format!(": its shaking sweeps {lo:.0}–{hi:.0} Hz")
    });
    let Some(view) = resonance_view(path, true) else {
        return RecordOpened {
            outcome: failed(
                source,
                "a resonance test whose spectra cannot be read".into(),
            ),
            ..Default::default()
        };
    };
    RecordOpened {
        outcome: IdentOutcome {
            source,
            read,
            resonance_test: Some(format!(
                "A resonance test{swept}, not a free decay: its spectra and the printer firmware's fit are in the resonance test's section below."
            )),
            ..Default::default()
        },
        runs: Vec::new(),
        resonance: Some(view),
    }
}

/// A record identified with every inference `beamlab identify` makes with
/// no flag (the workflow's `identify_measured`), and what reading it
/// found: a tracked clip's track first.
pub fn identified(m: &Measured, source: String) -> IdentOutcome {
    // the panel lists every mode the analysis accepts, not the command
    // line's first two
    let settings = Settings {
        modes: IdentifyOptions::default().modes,
        ..Default::default()
    };
    let units = m.report.as_ref().map_or("", |r| r.units.as_str());
    let y_label = match m.output_kind {
        OutputKind::Acceleration => "a (m/s²)",
        OutputKind::Strain => "strain (as recorded)",
        _ if units.starts_with("px") => "w (px)",
        _ => "w (m)",
    };
    let mut o = match identify_measured(m, &settings) {
        Ok(id) => outcome_of(&id, y_label, source),
        Err(e) => failed(source, e.said_as(&super::said::Controls)),
    };
    let track = m.track.as_ref().map(|t| t.lines()).unwrap_or_default();
    let read = m.report.as_ref().map(|r| r.lines()).unwrap_or_default();
    o.read = track.into_iter().chain(read).collect();
    o
}
