//! The Identify panel on measured records: a file dropped on the window,
//! one chosen with "Open a record…", one typed; what was read and repaired
//! shown; the fit drawn; f₁, ζ₁ handed to the shaper. The records are the
//! synthetic instrument fixtures (assets/records/instruments/, from an
//! independent generator), with their truth in manifest.json.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;

use crate::common::{Dropped, TestApp, harness};

/// A fixture's path.
fn fixture(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("assets/records/instruments")
        .join(name)
}

/// A fixture's true (f Hz, ζ), from the generator's manifest.
fn truth(name: &str, run: Option<&str>) -> (f64, f64) {
    let text = std::fs::read_to_string(fixture("manifest.json")).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let r = v["records"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| r["file"] == name && run.is_none_or(|run| r["run"] == run))
        .unwrap();
    (
        r["freq_hz"].as_f64().unwrap(),
        r["damping_ratio"].as_f64().unwrap(),
    )
}

/// The panel's outcome now.
fn outcome(h: &Harness<'static, TestApp>) -> beamlab::ui::IdentOutcome {
    h.state()
        .sandbox
        .features
        .identify
        .state
        .outcome
        .clone()
        .expect("an outcome")
}

/// The resonance test's view of the record opened.
fn resonance(h: &Harness<'static, TestApp>) -> beamlab::ui::resonance_view::ResonanceView {
    h.state()
        .sandbox
        .features
        .resonance
        .panel
        .view
        .clone()
        .expect("a resonance view")
}

/// f and ζ within the tests' tolerances (0.5 %, 20 %).
fn close(found: (f64, f64), truth: (f64, f64)) -> bool {
    (found.0 / truth.0 - 1.0).abs() < 0.005 && (found.1 / truth.1 - 1.0).abs() < 0.2
}

#[test]
fn a_dropped_record_is_read_identified_and_used_for_the_shaper() {
    let mut h = harness("seed-zv-shaped.toml");
    h.run_steps(2);
    let name = "klipper-adxl345-dump.csv";
    h.input_mut()
        .dropped_files
        .push(Arc::new(Dropped(fixture(name))));
    crate::common::opened(&mut h);
    let o = outcome(&h);
    assert!(o.error.is_none(), "{:?}", o.error);
    assert_eq!(o.source, name);
    let m = &o.modes[0];
    assert!(close((m.freq_hz, m.damping_ratio), truth(name, None)));
    // the panel opened by itself, says what was read, and draws the record
    assert!(h.query_by_label("what was read (0 repairs)").is_some());
    assert!(
        h.query_by_label_contains("read: printer firmware accelerometer dump")
            .is_some()
    );
    assert!(h.query_by_label(&format!("from {name}")).is_some());
    assert!(o.measured.len() > 100 && o.fit.len() == o.measured.len());
    assert_eq!(o.y_label, "a (m/s²)");
    h.get_by_label("Use f1, ζ1 for the shaper").click();
    h.run_steps(3);
    // the shaper in use is designed at the record's mode 1
    let (f, z) = crate::common::designed_mode(&h);
    assert!((f - m.freq_hz).abs() < 1e-9);
    assert!((z - m.damping_ratio).abs() < 1e-12);
}

/// RepRapFirmware's M956 capture opens in the window with no flag: its
/// rate from the trailer, its values in g, its mode found.
#[test]
fn a_reprapfirmware_capture_opens_in_the_window() {
    let mut h = harness("seed-zv-shaped.toml");
    h.run_steps(2);
    let name = "rrf-m956.csv";
    open_in_identify(&mut h, name, None);
    let o = outcome(&h);
    assert!(o.error.is_none(), "{:?}", o.error);
    let m = &o.modes[0];
    assert!(
        close((m.freq_hz, m.damping_ratio), truth(name, None)),
        "{m:?}"
    );
    assert!(
        h.query_by_label_contains(
            "read: RepRapFirmware accelerometer file (M956), 4032 samples at 1344 Hz"
        )
        .is_some()
    );
    assert!(
        h.query_by_label_contains("RepRapFirmware's trailer \"Rate 1344, overflows 0\"")
            .is_some()
    );
}

/// A sandbox with the Identify panel's chooser open.
fn with_the_chooser_open() -> Harness<'static, TestApp> {
    let mut h = harness("seed-zv-shaped.toml");
    h.run_steps(2);
    h.get_by_label("Identify (experiment, record or video)")
        .click();
    h.run_steps(2);
    h.get_by_label("Open a record or video…").click();
    h.run_steps(2);
    h
}

#[test]
fn open_a_record_browses_to_a_file_and_a_repair_is_shown() {
    let mut h = with_the_chooser_open();
    // the chooser starts in the working folder (the repository's, here)
    for folder in ["assets/", "records/", "instruments/"] {
        h.get_by_label(folder).click();
        h.run_steps(2);
    }
    let name = "fault-saturation.csv";
    h.get_by_label(name).click();
    crate::common::opened(&mut h);
    let o = outcome(&h);
    assert!(o.error.is_none(), "{:?}", o.error);
    let m = &o.modes[0];
    assert!(close((m.freq_hz, m.damping_ratio), truth(name, None)));
    assert!(h.query_by_label("what was read (1 repair)").is_some());
    assert!(h.query_by_label_contains("repaired: saturation").is_some());
    assert!(
        h.query_by_label("Open a record or video").is_none(),
        "the chooser closed"
    );
}

/// The chooser's path field: a folder typed (with Enter) is gone to, a
/// file typed is opened, and a path that is neither is said so.
#[test]
fn the_choosers_path_field_goes_to_a_folder_and_opens_a_file() {
    use crate::common::type_into;
    let mut h = with_the_chooser_open();
    let folder = fixture("fault-saturation.csv")
        .parent()
        .unwrap()
        .to_path_buf();
    type_into(&mut h, "path", &folder.display().to_string());
    let b = h
        .state()
        .sandbox
        .features
        .identify
        .state
        .browser
        .clone()
        .unwrap();
    assert_eq!(b.dir, folder);
    assert!(
        b.files.iter().any(|f| f == "fault-saturation.csv"),
        "{:?}",
        b.files
    );
    type_into(&mut h, "path", "/no/such/place");
    assert!(
        h.query_by_label_contains("no such file or folder")
            .is_some()
    );
    type_into(
        &mut h,
        "path",
        &fixture("fault-saturation.csv").display().to_string(),
    );
    crate::common::opened(&mut h);
    let o = outcome(&h);
    assert!(o.error.is_none(), "{:?}", o.error);
    assert!(close(
        (o.modes[0].freq_hz, o.modes[0].damping_ratio),
        truth("fault-saturation.csv", None)
    ));
}

#[test]
fn an_archive_offers_its_runs_and_a_bad_file_is_said_not_panicked() {
    let mut h = harness("seed-zv-shaped.toml");
    h.run_steps(2);
    let path = fixture("shaketune-runs.stdata");
    h.state_mut()
        .sandbox
        .view
        .ask(beamlab::ui::action::Action::OpenMeasured {
            path: path.clone(),
            run: Some("tap_y".into()),
        });
    crate::common::opened(&mut h);
    let o = outcome(&h);
    assert_eq!(o.source, "shaketune-runs.stdata, run \"tap_y\"");
    let m = &o.modes[0];
    assert!(close(
        (m.freq_hz, m.damping_ratio),
        truth("shaketune-runs.stdata", Some("tap_y"))
    ));
    assert_eq!(
        h.state().sandbox.features.identify.state.runs,
        ["tap_x", "tap_y"]
    );
    assert!(h.query_by_label("run of the archive").is_some());
    // a file that is no record: the reason in the panel
    let bad = std::env::temp_dir().join(format!("beamlab-ui-bad-{}.csv", std::process::id()));
    std::fs::write(&bad, "name,comment\nbeam,long\n").unwrap();
    h.input_mut()
        .dropped_files
        .push(Arc::new(Dropped(bad.clone())));
    crate::common::opened(&mut h);
    let o = outcome(&h);
    let e = o.error.expect("an error");
    assert!(e.contains("no column holds numbers"), "{e}");
    assert!(
        h.query_by_label_contains("no column holds numbers")
            .is_some()
    );
    std::fs::remove_file(&bad).unwrap();
}

/// The banner over the view (a problem, kept until dismissed) never hides
/// the export window's title and close button: the window is held below it.
#[test]
fn the_export_window_stays_below_the_banner() {
    let mut h = harness("seed-zv-shaped.toml");
    h.run_steps(3);
    let words =
        "a problem that stays until it is dismissed, long enough to be read across the view";
    h.state_mut().sandbox.view.notice = Some(beamlab::ui::Notice::problem(words));
    h.run_steps(2);
    h.get_by_label("Export to firmware…").click();
    h.run_steps(4);
    let banner = h.get_by_label_contains("a problem that stays").rect();
    let title = h.get_by_label("Export to firmware").rect();
    assert!(
        title.min.y > banner.max.y,
        "the window's title at {title:?}, the banner's text at {banner:?}"
    );
}

/// The shaper in use, in a firmware's words: shown, copied, saved; the
/// text is `shaping::export`'s for the shaper the run uses.
#[test]
fn the_shaper_panel_exports_the_shaper_in_use_to_a_firmware() {
    let mut h = harness("seed-zv-shaped.toml");
    h.run_steps(3);
    h.get_by_label("Export to firmware…").click();
    // a frame for the sandbox to take the request, one for the window's
    // sizing pass, one to show it
    h.run_steps(3);
    let text_for = |h: &Harness<'static, TestApp>| {
        let e = &h.state().sandbox.features.export;
        let input = e.input().expect("a shaper in use");
        beamlab::ui::firmware_export::export_text(input, e.state.target).unwrap()
    };
    let text = text_for(&h);
    let (f, z) = h.state().sandbox.view.shaper.info.design[0].points[0];
    assert!(text.contains("shaper_type_x: zv"), "{text}");
    assert!(
        text.contains(&format!(
            "shaper_freq_x: {}",
            f.to_string().chars().take(6).collect::<String>()
        )),
        "{text} vs {f}"
    );
    // a line of the file is a line on screen, however long: the label is
    // as many rows high as the text has lines
    let shown = h.get_by_label_contains("SET_INPUT_SHAPER SHAPER_TYPE_X=zv");
    let rows = text.lines().count() as f32;
    let row_pt = h.ctx.global_style().text_styles[&egui::TextStyle::Monospace].size * 1.5;
    let height = shown.rect().height();
    assert!(
        height <= rows * row_pt,
        "{height} pt for {rows} lines: wrapped ({text})"
    );
    // RepRapFirmware has no zv family: the custom list, read back here
    h.get_by_label("RepRapFirmware").click();
    h.run_steps(2);
    // its own file, so it does not overwrite the Klipper one
    assert_eq!(h.state().sandbox.features.export.state.path, "shaper.g");
    // the teaching beam's 3.56 Hz is under the lowest F it takes (5.72 Hz):
    // said, and the timing left to T
    let text = text_for(&h);
    assert!(
        text.starts_with("; no F or S: RepRapFirmware takes F from 5.72 Hz"),
        "{text}"
    );
    let m593 = text.lines().find(|l| l.starts_with("M593")).unwrap();
    assert!(
        m593.starts_with("M593 P\"custom\" H") && !m593.contains(" F"),
        "{m593}"
    );
    let h_value: f64 = m593.split_whitespace().nth(2).unwrap()[1..]
        .parse()
        .unwrap();
    let first = h.state().sandbox.view.shaper.info.impulses[0].1;
    assert!(
        (h_value - first).abs() < 1e-9,
        "{h_value} vs {first} (ζ {z})"
    );
    h.get_by_label("Copy").click();
    h.run_steps(1);
    let copied = h
        .output()
        .platform_output
        .commands
        .iter()
        .any(|c| matches!(c, egui::OutputCommand::CopyText(t) if *t == text));
    assert!(copied, "copied to the clipboard");
    let path = std::env::temp_dir().join(format!("beamlab-export-{}.g", std::process::id()));
    h.state_mut().sandbox.features.export.state.path = path.display().to_string();
    h.run_steps(1);
    h.get_by_label("Save to file").click();
    h.run_steps(3);
    assert_eq!(std::fs::read_to_string(&path).unwrap(), text);
    std::fs::remove_file(&path).unwrap();
}

/// Opens the instrument record `name` (an archive's `run`) in the Identify
/// panel, as its chooser does, and lets it be read and identified.
fn open_in_identify(h: &mut Harness<'static, TestApp>, name: &str, run: Option<&str>) {
    h.state_mut()
        .sandbox
        .view
        .ask(beamlab::ui::action::Action::OpenMeasured {
            path: fixture(name),
            run: run.map(str::to_string),
        });
    crate::common::opened(h);
}

/// What Identify found belongs to the beam it was found on: opening
/// another scene clears it, and the "now designed at" line with it.
#[test]
fn another_scene_opened_leaves_no_identification_of_the_last() {
    let mut h = harness("seed-zv-shaped.toml");
    h.run_steps(2);
    open_in_identify(&mut h, "shaketune-runs.stdata", Some("tap_x"));
    let m = outcome(&h).modes[0].clone();
    h.state_mut()
        .sandbox
        .view
        .ask(beamlab::ui::action::Action::Identify(
            beamlab::ui::action::IdentifyAction::Use(m.freq_hz, m.damping_ratio),
        ));
    h.run_steps(2);
    assert!(h.state().sandbox.features.identify.state.applied.is_some());
    let scene = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/seed-1d-beam.toml");
    h.state_mut()
        .sandbox
        .view
        .ask(beamlab::ui::action::Action::Open(scene));
    h.run_steps(3);
    let s = &h.state().sandbox.features.identify.state;
    assert!(s.outcome.is_none() && s.applied.is_none() && s.runs.is_empty());
    assert!(h.query_by_label_contains("is now designed at").is_none());
    assert!(h.query_by_label_contains("shaketune-runs").is_none());
}

/// A printer's resonance test, opened in the window: the firmware's
/// recommendation is one click from the run's shaper, and the export then
/// writes the printer's frequency and damping, not the sandbox beam's.
#[test]
fn a_resonance_tests_recommendation_becomes_the_shaper_the_export_writes() {
    let mut h = harness("seed-zv-shaped.toml");
    h.run_steps(2);
    open_in_identify(&mut h, "klipper-adxl345-dump.csv", None);
    let r = resonance(&h);
    let (kind, f, z) = r.recommended.clone().expect("a recommendation");
    // the firmware's own fit of this file (docs/guide/printers.md; its
    // master's script says mzv at 42.6 Hz, v0.13.0's zv at 41.4 Hz)
    assert_eq!(
        (kind.as_str(), format!("{f:.1}"), z),
        ("mzv", "42.6".into(), 0.1)
    );
    h.get_by_label(&format!("Use {kind} at {f:.1} Hz, ζ {z} for the shaper"))
        .click();
    h.run_steps(4);
    let s = &h.state().scene().shaper;
    assert_eq!(s.name(), "mzv");
    let input = h
        .state()
        .sandbox
        .features
        .export
        .input()
        .expect("a shaper in use")
        .clone();
    // the design goes through the scene's text and back: to the last bits
    assert!(
        (input.freq_hz - f).abs() < 1e-12 * f,
        "{} vs {f}",
        input.freq_hz
    );
    assert_eq!(input.damping_ratio, z);
}

/// A printer's raw resonance test (a sweep, from the closed-form generator
/// in `common`) opens as one: no free-decay fit and no "Use f1, ζ1"
/// above it, the resonance view open with its recommendation in sight.
#[test]
fn a_swept_printer_dump_opens_as_a_resonance_test_not_a_failed_fit() {
    let path = crate::common::temp_file("ui-records", "swept.csv");
    std::fs::write(&path, crate::common::swept_printer_dump(42.0, 0.08)).unwrap();
    let mut h = harness("seed-zv-shaped.toml");
    h.run_steps(2);
    h.state_mut()
        .sandbox
        .view
        .ask(beamlab::ui::action::Action::OpenMeasured { path, run: None });
    crate::common::opened(&mut h);
    let o = outcome(&h);
    let words = o
        .resonance_test
        .clone()
        .expect("said to be a resonance test");
    assert!(words.contains("sweeps"), "{words}");
    assert!(o.modes.is_empty() && o.measured.is_empty(), "no decay fit");
    assert!(h.query_by_label_contains("Use f1").is_none());
    assert!(h.query_by_label_contains("fit NRMSE").is_none());
    let (kind, f, _) = resonance(&h).recommended.expect("a recommendation");
    assert!((f - 42.0).abs() < 0.1 * 42.0, "{kind} at {f} Hz");
    // the view is open by itself: its button is there to click
    h.get_by_label_contains(&format!("Use {kind} at {f:.1} Hz"));
}
