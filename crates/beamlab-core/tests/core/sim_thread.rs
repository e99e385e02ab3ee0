//! The physics thread without a UI: commands in, snapshots out, the same
//! numbers as a headless run, a divergence reported as an error while the
//! thread stays alive, and a clean shutdown (no deadlock).

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use beamlab_core::sim::run::run_scene;
use beamlab_core::sim::thread::{Program, SimCommand, SimThread, Snapshot};

fn scene(path: &str, set: &[&str]) -> beamlab_core::scene::Scene {
    let set: Vec<String> = set.iter().map(|s| s.to_string()).collect();
    beamlab_core::scene::load(std::path::Path::new(path), &set).unwrap()
}

/// Waits until the thread has handled every command sent before this: the
/// thread takes commands in order, so once the speed `marker` sent last
/// shows in a snapshot, the ones before it were handled too.
fn handled(t: &SimThread, marker: f64) -> Arc<Snapshot> {
    assert!(t.send(SimCommand::SetSpeed(marker)));
    wait(t, |s| s.speed == marker)
}

/// Waits (up to 10 s) until the snapshot satisfies `done`.
fn wait(t: &SimThread, done: impl Fn(&Snapshot) -> bool) -> Arc<Snapshot> {
    let start = Instant::now();
    loop {
        let s = t.snapshot();
        if done(&s) {
            return s;
        }
        assert!(
            start.elapsed() < Duration::from_secs(10),
            "timed out; last snapshot t = {} error {:?}",
            s.t_s,
            s.error
        );
        std::thread::sleep(Duration::from_millis(2));
    }
}

#[test]
fn commands_in_snapshots_out() {
    let s = scene(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/seed-zv-shaped.toml"
        ),
        &[],
    );
    let reference = run_scene(&s).unwrap();
    let publishes = Arc::new(AtomicUsize::new(0));
    let p = publishes.clone();
    let t = SimThread::spawn(
        s.clone(),
        Box::new(move || {
            p.fetch_add(1, Ordering::Relaxed);
        }),
    );
    // paused at 0 after the start
    let first = wait(&t, |s| {
        s.history.iter().map(|c| c.len()).sum::<usize>() == 1
    });
    assert!(!first.playing && first.t_s == 0.0 && first.error.is_none());
    // seek simulates to the time; the state is the headless run's, bit for bit
    assert!(t.send(SimCommand::Seek(1.0)));
    let at1 = wait(&t, |s| (s.t_s - 1.0).abs() < 1e-9);
    let r = reference
        .samples
        .iter()
        .find(|x| (x.t_s - 1.0).abs() < 1e-9)
        .unwrap();
    assert_eq!(at1.point.tip_deflection_m, r.tip_deflection_m);
    assert_eq!(at1.point.hub_m, r.hub_m);
    assert_eq!(at1.history_points().count(), 1001);
    assert_eq!(at1.centerline.len(), 65);
    // scrubbing back is served from the history
    assert!(t.send(SimCommand::Seek(0.5)));
    let back = wait(&t, |s| (s.t_s - 0.5).abs() < 1e-9);
    let r = reference
        .samples
        .iter()
        .find(|x| (x.t_s - 0.5).abs() < 1e-9)
        .unwrap();
    assert_eq!(back.point.tip_deflection_m, r.tip_deflection_m);
    assert!((back.computed_s - 1.0).abs() < 1e-9, "nothing recomputed");
    // stepping moves by whole steps
    assert!(t.send(SimCommand::Step(10)));
    wait(&t, |s| (s.t_s - 0.51).abs() < 1e-9);
    // playing moves time forward; pausing stops it
    assert!(t.send(SimCommand::SetSpeed(4.0)));
    assert!(t.send(SimCommand::Play));
    let moving = wait(&t, |s| s.playing && s.t_s > 0.6);
    assert_eq!(moving.speed, 4.0);
    assert!(t.send(SimCommand::Pause));
    let paused = wait(&t, |s| !s.playing);
    std::thread::sleep(Duration::from_millis(50));
    assert_eq!(t.snapshot().t_s, paused.t_s, "paused time does not move");
    // speed is clamped to the playback range
    assert!(t.send(SimCommand::SetSpeed(100.0)));
    wait(&t, |s| s.speed == 4.0);
    // a new scene restarts the run with a new generation
    assert!(t.send(SimCommand::Load(Box::new(Program::of(scene(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/seed-1d-beam.toml"
        ),
        &[]
    ))))));
    let loaded = wait(&t, |s| s.generation == 1);
    assert_eq!(loaded.t_s, 0.0);
    assert!(
        publishes.load(Ordering::Relaxed) >= 8,
        "the repaint hook is called on every publish"
    );
    t.shutdown();
}

#[test]
fn a_divergence_is_an_error_not_a_crash() {
    // a 3 m hub jump in 50 ms drives the cubic model far out of its range,
    // which the error says in those words
    let s = scene(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/3d-round-rod.toml"
        ),
        &["motion.to=[3.0, 0.0]", "motion.duration=0.05"],
    );
    let t = SimThread::spawn(s, Box::new(|| {}));
    assert!(t.send(SimCommand::Seek(2.0)));
    let failed = wait(&t, |s| s.error.is_some());
    let e = failed.error.clone().unwrap();
    assert!(
        e.contains("left its range") && e.contains("model.kind = \"exact\""),
        "{e}"
    );
    assert!(!failed.playing);
    // the thread is alive: a gentler scene runs
    assert!(t.send(SimCommand::Load(Box::new(Program::of(scene(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/3d-round-rod.toml"
        ),
        &[]
    ))))));
    let ok = wait(&t, |s| s.generation == 1 && s.error.is_none());
    assert_eq!(ok.t_s, 0.0);
    t.shutdown();
}

#[test]
fn a_panic_inside_a_run_is_an_error_and_reset_recovers() {
    let t = SimThread::spawn(
        scene(
            concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../scenes/seed-1d-beam.toml"
            ),
            &[],
        ),
        Box::new(|| {}),
    );
    wait(&t, |s| !s.centerline.is_empty());
    assert!(t.send(SimCommand::InjectPanic("a bug in the model".into())));
    assert!(t.send(SimCommand::Step(5)));
    let failed = wait(&t, |s| s.error.is_some());
    let e = failed.error.clone().unwrap();
    assert!(
        e.contains("panicked") && e.contains("a bug in the model"),
        "{e}"
    );
    // play is refused while the error stands (asserted once the thread has
    // handled it, not after a sleep it might outlast)
    assert!(t.send(SimCommand::Play));
    assert!(!handled(&t, 2.0).playing);
    // the thread survived: reset runs the scene again, to the same numbers
    assert!(t.send(SimCommand::Reset));
    assert!(t.send(SimCommand::Seek(1.0)));
    let ok = wait(&t, |s| s.error.is_none() && s.t_s >= 1.0 - 1e-9);
    let headless = run_scene(&scene(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/seed-1d-beam.toml"
        ),
        &[],
    ))
    .unwrap();
    let k = headless
        .samples
        .iter()
        .position(|p| (p.t_s - 1.0).abs() < 1e-9)
        .unwrap();
    assert_eq!(
        ok.point.tip_deflection_m,
        headless.samples[k].tip_deflection_m
    );
    t.shutdown();
}

#[test]
fn shutdown_does_not_deadlock() {
    let (tx, rx) = std::sync::mpsc::channel();
    std::thread::spawn(move || {
        for play in [false, true] {
            let t = SimThread::spawn(
                scene(
                    concat!(
                        env!("CARGO_MANIFEST_DIR"),
                        "/../../scenes/seed-1d-beam.toml"
                    ),
                    &[],
                ),
                Box::new(|| {}),
            );
            if play {
                t.send(SimCommand::Play);
                std::thread::sleep(Duration::from_millis(20));
            }
            t.shutdown();
        }
        // dropping the handle stops the thread too
        let t = SimThread::spawn(
            scene(
                concat!(
                    env!("CARGO_MANIFEST_DIR"),
                    "/../../scenes/seed-1d-beam.toml"
                ),
                &[],
            ),
            Box::new(|| {}),
        );
        drop(t);
        tx.send(()).unwrap();
    });
    rx.recv_timeout(Duration::from_secs(20))
        .expect("shutdown finished");
}

/// A tap at the end of a run (its move done, the run stopped) rings on:
/// the run goes on past the scene's end, the tip swings, and its ringing
/// is at the beam's f1 (zero crossings against the eigenvalue).
#[test]
fn a_tap_at_the_end_of_a_run_rings_on_at_f1() {
    use beamlab_core::sim::thread::TAP_RING_S;
    let s = scene(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/seed-1d-beam.toml"
        ),
        &[],
    );
    let f1 =
        beamlab_core::model::frequencies::natural_modes(&s.params).unwrap()[0].modes[0].freq_hz;
    let end = s.duration_s;
    let t = SimThread::spawn(s.clone(), Box::new(|| {}));
    assert!(t.send(SimCommand::Seek(end)));
    let at_end = wait(&t, |s| (s.t_s - end).abs() < 1e-6);
    assert!(
        (at_end.end_s - end).abs() < 1e-9,
        "the run ends with the scene"
    );
    let b = &s.params.beam;
    assert!(t.send(SimCommand::Tap([
        b.linear_density_kg_m * b.length_m * 0.25,
        0.0
    ])));
    let tapped = wait(&t, |s| s.end_s > end + 1.0);
    assert!(
        (tapped.end_s - (end + TAP_RING_S)).abs() < 1e-6,
        "{}",
        tapped.end_s
    );
    // the tap plays on; held still at 6 s past the end to read the ring
    // from 2 s on, when the higher modes it knocked have died (at the same
    // ζ, mode 2 dies 6 times as fast)
    assert!(t.send(SimCommand::Pause));
    assert!(t.send(SimCommand::Seek(end + 6.0)));
    let rung = wait(&t, |s| (s.t_s - (end + 6.0)).abs() < 1e-6);
    let after: Vec<(f64, f64)> = rung
        .history_points()
        .filter(|p| p.t_s > end + 2.0)
        .map(|p| (p.t_s, p.tip_deflection_m[0]))
        .collect();
    let peak = after.iter().fold(0.0f64, |m, p| m.max(p.1.abs()));
    assert!(peak > 1e-3, "the tip swings: {peak} m");
    // upward zero crossings: their mean period is 1/f1
    let (ts, xs): (Vec<f64>, Vec<f64>) = after.iter().copied().unzip();
    let period = crate::pluck::period_s(&ts, &xs);
    assert!(
        (1.0 / period / f1 - 1.0).abs() < 0.01,
        "rings at {} Hz, f1 {f1} Hz",
        1.0 / period
    );
    t.shutdown();
}

#[test]
fn a_tip_held_aside_stops_the_clock_and_let_go_rings_from_there_at_f1() {
    let s = crate::exact::scene("seed-1d-beam.toml", &["-motion", "motion.kind=\"hold\""]);
    let b = &s.params.beam;
    // the clamped–free beam's closed form, not the model's
    let f1 = 1.875_104_068_7f64.powi(2) / (2.0 * std::f64::consts::PI)
        * (b.ei_x_n_m2 / (b.linear_density_kg_m * b.length_m.powi(4))).sqrt();
    let force_n = 3.0 * b.ei_x_n_m2 * 0.03 / b.length_m.powi(3);
    let t = SimThread::spawn(s.clone(), Box::new(|| {}));
    assert!(t.send(SimCommand::Seek(0.5)));
    // a drag: the tip pulled out in steps, past where the model holds once
    for x in [0.01, 0.02, 10.0, 0.03] {
        assert!(t.send(SimCommand::Pull([x, 0.0])));
    }
    // markers the speed never had before: each waits for what came first
    let held = handled(&t, 2.0);
    let pull = held.pull.expect("held");
    assert!(
        (held.t_s - 0.5).abs() < 1e-9 && !held.playing,
        "held at {} s",
        held.t_s
    );
    assert!((held.point.tip_deflection_m[0] - 0.03).abs() < 1e-9);
    let drawn_tip = held.centerline.last().unwrap()[0];
    assert!((drawn_tip - 0.03).abs() < 1e-6, "drawn at {drawn_tip} m");
    assert!((pull.force_n[0] / force_n - 1.0).abs() < 1e-3, "{pull:?}");
    assert!(held.pull_refused.is_none(), "the last pull was held");
    // past the model's reach: refused in words, the beam stays held
    assert!(t.send(SimCommand::Pull([10.0, 0.0])));
    let refused = handled(&t, 0.5);
    let why = refused.pull_refused.clone().unwrap_or_default();
    assert!(why.contains("cannot be pulled 10.0000 m aside"), "{why}");
    assert!((refused.point.tip_deflection_m[0] - 0.03).abs() < 1e-9);
    // playing while held does not move the clock
    assert!(t.send(SimCommand::Play));
    std::thread::sleep(Duration::from_millis(50));
    let still = handled(&t, 0.25);
    assert_eq!(still.computed_s, held.computed_s);
    assert!(t.send(SimCommand::Release));
    assert!(t.send(SimCommand::Pause));
    assert!(t.send(SimCommand::Seek(3.5)));
    let rung = wait(&t, |s| (s.t_s - 3.5).abs() < 1e-6);
    assert!(rung.pull.is_none());
    let after: Vec<(f64, f64)> = rung
        .history_points()
        .filter(|p| p.t_s >= 0.5)
        .map(|p| (p.t_s, p.tip_deflection_m[0]))
        .collect();
    assert!(
        (after[0].1 - 0.03).abs() < 1e-9,
        "starts at {} m",
        after[0].1
    );
    let (ts, xs): (Vec<f64>, Vec<f64>) = after.iter().copied().unzip();
    let period = crate::pluck::period_s(&ts, &xs);
    assert!(
        (1.0 / period / f1 - 1.0).abs() < 3e-3,
        "rings at {} Hz, f1 {f1} Hz",
        1.0 / period
    );
    t.shutdown();
}
