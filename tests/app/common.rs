//! The harness the sandbox's UI tests share: a sandbox on a preset scene,
//! paused, in an egui_kittest harness with no window, and the pointer and
//! frame helpers that drive it.
#![allow(dead_code)] // not every helper is used by every module

use std::path::{Path, PathBuf};

use beamlab::app::Sandbox;
use beamlab::scene::Scene;
use beamlab::scene::edit::SceneDoc;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;

/// A file dropped on the window, as the windowing layer hands it over.
#[derive(Debug)]
pub struct Dropped(pub PathBuf);

impl egui::DroppedFile for Dropped {
    fn path(&self) -> &Path {
        &self.0
    }
    fn bytes(&self) -> Result<Vec<u8>, String> {
        std::fs::read(&self.0).map_err(|e| e.to_string())
    }
}

/// What the harness holds: the sandbox (and the scene it shows).
pub struct TestApp {
    pub sandbox: Sandbox,
}

impl TestApp {
    /// The scene the sandbox shows now.
    pub fn scene(&self) -> &Scene {
        self.sandbox.scene()
    }
}

pub fn scene_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes")
        .join(name)
}

/// A harness on a scene file, paused, 1280×1800 points (tall enough that the
/// side panel's sections need no scrolling).
pub fn harness(name: &str) -> Harness<'static, TestApp> {
    harness_sized(name, egui::vec2(1280.0, 1800.0))
}

/// As `harness`, `size` points large (a window's size: the layout tests).
pub fn harness_sized(name: &str, size: egui::Vec2) -> Harness<'static, TestApp> {
    let path = scene_path(name);
    let (doc, scene) = SceneDoc::open(&path).expect("the preset opens");
    let ctx = egui::Context::default();
    let mut sandbox = Sandbox::new(doc, scene, ctx, Some(path));
    sandbox.view.playing = false;
    Harness::builder()
        .with_size(size)
        .with_max_steps(50)
        .build_ui_state(
            |ui, app: &mut TestApp| {
                app.sandbox.update();
                let name = app.scene().name.clone();
                app.sandbox.ui(ui, &name);
            },
            TestApp { sandbox },
        )
}

/// Runs frames until `done` holds (the physics threads work meanwhile), at most ~10 s.
pub fn frames_until(h: &mut Harness<'static, TestApp>, mut done: impl FnMut(&TestApp) -> bool) {
    for _ in 0..2000 {
        h.step();
        if done(h.state()) {
            return;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    panic!("the condition did not hold within 2000 frames");
}

/// Computes the whole run (by scrubbing to its end) and returns max |tip x|
/// after `after_s`, from the plotted samples.
pub fn plotted_residual_m(h: &mut Harness<'static, TestApp>, after_s: f64) -> f64 {
    let end = h.state().scene().duration_s;
    h.state_mut()
        .sandbox
        .view
        .ask(beamlab::ui::action::Action::Seek(end));
    frames_until(h, |a| {
        a.sandbox.view.plots.samples.last().map(|s| s.t_s) >= Some(end - 0.01)
    });
    h.state()
        .sandbox
        .view
        .plots
        .samples
        .iter()
        .filter(|s| s.t_s > after_s)
        .fold(0.0f64, |m, s| m.max(s.tip_deflection_m[0].abs()))
}

/// Sends a left-button drag through `points` (screen points), a frame each.
pub fn drag(h: &mut Harness<'static, TestApp>, points: &[egui::Pos2]) {
    let press = |h: &mut Harness<'static, TestApp>, pos, pressed| {
        h.input_mut().events.push(egui::Event::PointerButton {
            pos,
            button: egui::PointerButton::Primary,
            pressed,
            modifiers: egui::Modifiers::NONE,
        });
    };
    h.input_mut()
        .events
        .push(egui::Event::PointerMoved(points[0]));
    h.step();
    press(h, points[0], true);
    h.step();
    for p in &points[1..] {
        h.input_mut().events.push(egui::Event::PointerMoved(*p));
        h.step();
    }
    press(h, *points.last().unwrap(), false);
    h.step();
}

/// A Ctrl+drag through `points` (screen points), a frame each, held at the
/// last one (not released).
pub fn ctrl_drag(h: &mut Harness<'static, TestApp>, points: &[egui::Pos2]) {
    let ctrl = egui::Modifiers::COMMAND;
    h.input_mut()
        .events
        .push(egui::Event::PointerMoved(points[0]));
    h.input_mut()
        .events
        .push(egui::Event::ModifiersChanged(ctrl));
    h.step();
    h.input_mut().events.push(egui::Event::PointerButton {
        pos: points[0],
        button: egui::PointerButton::Primary,
        pressed: true,
        modifiers: ctrl,
    });
    h.step();
    for p in &points[1..] {
        h.input_mut().events.push(egui::Event::PointerMoved(*p));
        h.step();
    }
}

/// Lets the held button go at `at`, Ctrl with it.
pub fn release_ctrl(h: &mut Harness<'static, TestApp>, at: egui::Pos2) {
    h.input_mut().events.push(egui::Event::PointerButton {
        pos: at,
        button: egui::PointerButton::Primary,
        pressed: false,
        modifiers: egui::Modifiers::COMMAND,
    });
    h.input_mut()
        .events
        .push(egui::Event::ModifiersChanged(egui::Modifiers::NONE));
    h.step();
}

/// Replaces the text of the field labelled `label` and presses Enter.
pub fn type_into(h: &mut Harness<'static, TestApp>, label: &str, text: &str) {
    let field = h.get_by_label(label);
    field.focus();
    h.key_press_modifiers(egui::Modifiers::COMMAND, egui::Key::A);
    h.get_by_label(label).type_text(text);
    h.run_steps(1);
    h.key_press(egui::Key::Enter);
    h.run_steps(3);
}

/// Runs the beamlab binary with `args` and waits for it.
pub fn beamlab(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_beamlab"))
        .args(args)
        .output()
        .unwrap()
}

/// A path in a temporary folder of this test process's own, named by `tag`.
pub fn temp_file(tag: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("beamlab-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

/// A folder of frames filmed once for the tests that use it at the same
/// time, and removed when the last of them lets it go.
pub struct Frames {
    /// The folder of frames.
    pub dir: PathBuf,
}

impl Drop for Frames {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(self.dir.parent().unwrap());
    }
}

/// The frames in `slot`, or, when no test holds them now, filmed afresh
/// by `film` into a folder of their own (`tag`, numbered). Filming a
/// clip takes seconds, and the tests that read one shot only read it: the
/// tests running together share one filming, and the others wait for it.
pub fn shared_frames(
    slot: &'static std::sync::Mutex<std::sync::Weak<Frames>>,
    tag: &str,
    film: impl FnOnce(&Path),
) -> std::sync::Arc<Frames> {
    static FILMINGS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let mut held = slot.lock().unwrap_or_else(|poisoned| poisoned.into_inner());
    if let Some(frames) = held.upgrade() {
        return frames;
    }
    let n = FILMINGS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = temp_file(&format!("{tag}-{n}"), "frames");
    let _ = std::fs::remove_dir_all(&dir);
    film(&dir);
    let frames = std::sync::Arc::new(Frames { dir });
    *held = std::sync::Arc::downgrade(&frames);
    frames
}

/// A printer's raw resonance test along x, in closed form: the toolhead
/// shaken at a(t) = 60 mm/s² per Hz × f(t), f rising 5 → 100 Hz at
/// 5 Hz/s; slow enough that the beam answers each instant as in steady
/// state, with one mode's (`f_hz`, `zeta`) base-excitation
/// transmissibility `(1 + 2iζr) / (1 − r² + 2iζr)`; 1600 samples/s,
/// seeded noise, gravity on z, the firmware's header.
pub fn swept_printer_dump(f_hz: f64, zeta: f64) -> String {
    use std::f64::consts::TAU;
    use std::fmt::Write as _;
    let (rate, f0, hz_per_s) = (1600.0, 5.0, 5.0);
    let n = (19.0 * rate) as usize;
    let mut seed = 11u64;
    let mut noise = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        40.0 * (2.0 * ((seed >> 11) as f64 / (1u64 << 53) as f64) - 1.0)
    };
    let mut out = String::from("#time,accel_x,accel_y,accel_z\n");
    for k in 0..n {
        let t = k as f64 / rate;
        let f = f0 + hz_per_s * t;
        let phase = TAU * (f0 * t + 0.5 * hz_per_s * t * t);
        let r = f / f_hz;
        let (re, im) = (1.0 - r * r, 2.0 * zeta * r);
        // (1 + 2iζr) / (re + i im)
        let d = re * re + im * im;
        let (tr, ti) = (
            (re + 2.0 * zeta * r * im) / d,
            (2.0 * zeta * r * re - im) / d,
        );
        let gain = (tr * tr + ti * ti).sqrt();
        let x = 60.0 * f * gain * (phase + ti.atan2(tr)).sin();
        writeln!(
            out,
            "{:.6},{:.3},{:.3},{:.3}",
            50.0 + t,
            x + noise(),
            0.05 * x + noise(),
            -9806.65 + noise()
        )
        .unwrap();
    }
    out
}

/// The mode (f Hz, ζ) the run's shaper is designed at now: the first
/// design point of what the run uses.
pub fn designed_mode(h: &Harness<'static, TestApp>) -> (f64, f64) {
    let design = h
        .state()
        .sandbox
        .analysis()
        .design_points(&h.state().scene().shaper);
    let p = &design.expect("a design")[0][0];
    (p.freq_hz, p.damping_ratio)
}

/// Lets the frame take a file asked to be opened (dropped, chosen,
/// `Action::OpenMeasured`) and waits while it is read on its thread, as a
/// user watching the busy sign would; then the frames that show it.
pub fn opened(h: &mut Harness<'static, TestApp>) {
    // a frame sees the drop or the click and asks; the next starts the read
    h.run_steps(2);
    h.state_mut().sandbox.finish_opening();
    h.run_steps(3);
}
