//! The lessons in scenes/lessons/: every one reads, every step makes a valid
//! scene that simulates, and the numbers the lessons' texts state are the
//! model's (a lesson that says "3.68 Hz" is right about the beam).

use std::path::Path;

use beamlab_core::model::frequencies::natural_modes;
use beamlab_core::scene::lesson::{Lesson, lessons_in};
use beamlab_core::sim::evaluate;

fn lessons() -> Vec<Lesson> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join(concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes"));
    lessons_in(&dir)
        .into_iter()
        .map(|l| l.unwrap_or_else(|e| panic!("{e}")))
        .collect()
}

fn mode1_hz(l: &Lesson, step: usize) -> f64 {
    natural_modes(&l.step_scene(step).unwrap().params).unwrap()[0].modes[0].freq_hz
}

#[test]
fn every_step_of_every_lesson_loads_and_simulates() {
    let all = lessons();
    assert!(all.len() >= 8, "{} lessons", all.len());
    let mut steps = 0;
    for l in &all {
        assert!(!l.title.is_empty());
        for (k, s) in l.steps.iter().enumerate() {
            assert!(
                !s.title.is_empty() && s.text.len() > 40,
                "{}: step {}",
                l.title,
                k + 1
            );
            let scene = l.step_scene(k).unwrap();
            let (run, m) =
                evaluate(&scene).unwrap_or_else(|e| panic!("{} step {}: {e}", l.title, k + 1));
            assert!(run.samples.len() > 100);
            assert!(
                m.residual_m.is_finite() && m.peak_m.is_finite(),
                "{} step {}",
                l.title,
                k + 1
            );
            steps += 1;
        }
    }
    assert!(steps >= 20, "{steps} steps");
}

#[test]
fn what_the_lessons_say_is_what_the_model_does() {
    let all = lessons();
    let by = |prefix: &str| all.iter().find(|l| l.title.starts_with(prefix)).unwrap();
    // 7. gravity: 3.68 Hz hanging, 3.44 Hz upright, 0.43 Hz with 0.3 kg at the tip
    let g = by("7.");
    for (step, hz) in [(0, 3.68), (1, 3.44), (2, 0.43)] {
        let f = mode1_hz(g, step);
        assert!((f - hz).abs() < 0.006, "gravity step {}: {f} Hz", step + 1);
    }
    // and 0.4 kg upright buckles, as step 3 says
    let heavy = beamlab_core::scene::load(
        &g.scene_path(),
        &["model.gravity=upright".into(), "beam.tip_mass=0.4".into()],
    );
    assert!(heavy.unwrap_err().to_string().contains("buckles"));
    // 2. ZV leaves about 2 % of the unshaped residual
    let zv = by("2.");
    let m = evaluate(&zv.step_scene(1).unwrap()).unwrap().1;
    assert!(
        (m.residual_pct - 2.07).abs() < 0.3,
        "ZV {} %",
        m.residual_pct
    );
    // 3. a ZV 10 % off leaves several times the tuned one's; ZVD and EI less than it
    let r = by("3.");
    let pct = |k: usize| evaluate(&r.step_scene(k).unwrap()).unwrap().1.residual_pct;
    let (zv_low, zvd_low, ei_low) = (pct(0), pct(1), pct(2));
    assert!(zv_low > 3.0 * m.residual_pct, "mistuned ZV {zv_low} %");
    assert!(
        zvd_low < zv_low && ei_low < zv_low,
        "{zvd_low} {ei_low} vs {zv_low}"
    );
    // 8. feedback: PD's closed-loop mode 1 at 3.55 Hz, ζ 0.0127; the ZV of
    // step 2 designed there; tip-rate feedback at 10 N·s/m gives ζ 0.0736,
    // the shaper of step 4 is designed at 3.85 Hz; at 20 N·s/m mode 3
    // (62.7 Hz) is unstable
    let fb = by("8.");
    let loop_poles = |k: usize| {
        beamlab_core::model::feedback::closed_loop_poles(&fb.step_scene(k).unwrap().params)
            .unwrap()
            .unwrap()
    };
    let m1 = &loop_poles(0)[0];
    assert!((m1.freq_hz - 3.55).abs() < 0.005 && (m1.damping_ratio - 0.0127).abs() < 5e-5);
    let design = |k: usize| {
        let s = fb.step_scene(k).unwrap();
        beamlab_core::sim::command::design_points(&s, &s.shaper).unwrap()[0][0].freq_hz
    };
    assert!(
        (design(1) - 3.55).abs() < 0.005,
        "step 2 ZV at {} Hz",
        design(1)
    );
    assert!((loop_poles(2)[0].damping_ratio - 0.0736).abs() < 5e-5);
    assert!(
        (design(3) - 3.85).abs() < 0.005,
        "step 4 ZV at {} Hz",
        design(3)
    );
    let spill: Vec<_> = loop_poles(4).into_iter().filter(|p| p.unstable()).collect();
    assert!(spill.len() == 1 && (spill[0].freq_hz - 62.7).abs() < 0.05);
    assert!((spill[0].damping_ratio + 0.0008).abs() < 5e-5);
    // 9. the wrong model: ZV designed at the nominal 3.55 Hz on a beam at
    // 4.08 Hz leaves 21.8 mm (27 %) and never settles; on the right beam
    // 4.3 mm (5.2 %), settling in 0.29 s; LQG on the nominal model settles
    // the stiffer beam in 0.92 s, and with a ZV at 3.55 Hz in 0.26 s (6.6 mm)
    // 10. the mystery beam: ZV at the model's mode 2.07 %; on a beam 10 %
    // stiffer 15.6 %; ZVD there 2.47 %, delayed 0.28 s against ZV's 0.14 s
    let mystery = by("10.");
    let m = |k: usize| evaluate(&mystery.step_scene(k).unwrap()).unwrap().1;
    assert!((m(2).residual_pct - 2.07).abs() < 0.005, "{:?}", m(2));
    let (zv, zvd) = (m(3), m(4));
    assert!((zv.residual_pct - 15.6).abs() < 0.05, "{zv:?}");
    assert!((zvd.residual_pct - 2.47).abs() < 0.005, "{zvd:?}");
    assert!((zvd.delay_s - 0.28).abs() < 0.005 && (zv.delay_s - 0.14).abs() < 0.005);
    let wrong = by("9.");
    let run = |k: usize| evaluate(&wrong.step_scene(k).unwrap()).unwrap().1;
    let true_mode1 = loop_poles_of(&wrong.step_scene(0).unwrap())[0].freq_hz;
    assert!(
        (true_mode1 - 4.08).abs() < 0.005,
        "true mode 1 {true_mode1} Hz"
    );
    let s1 = run(0);
    assert!((s1.residual_m * 1e3 - 21.8).abs() < 0.05 && (s1.residual_pct - 27.0).abs() < 0.5);
    assert!(s1.settling_s.is_none(), "{s1:?}");
    let s2 = run(1);
    assert!((s2.residual_m * 1e3 - 4.3).abs() < 0.05 && (s2.residual_pct - 5.2).abs() < 0.05);
    assert!((s2.settling_s.unwrap() - 0.29).abs() < 0.005, "{s2:?}");
    let s3 = run(2);
    assert!((s3.settling_s.unwrap() - 0.92).abs() < 0.005, "{s3:?}");
    assert!(
        loop_poles_of(&wrong.step_scene(2).unwrap())
            .iter()
            .all(|p| !p.unstable())
    );
    let s4 = run(3);
    assert!((s4.residual_m * 1e3 - 6.6).abs() < 0.05, "{s4:?}");
    assert!((s4.settling_s.unwrap() - 0.26).abs() < 0.005, "{s4:?}");
    // 11. large deflections: the exact tip at 48.4, 134.4 and 270.8 mm; the
    // cubic one at 48.3 and 134.6 mm, leaving its range at 0.269 s in step
    // 3; the linear one at 48.5 and 138.6 mm
    let large = by("11.");
    let peak = |k: usize, extra: &[&str]| {
        let mut set = large.steps[k].set.clone();
        set.extend(extra.iter().map(|e| e.to_string()));
        let s = beamlab_core::scene::load(&large.scene_path(), &set).unwrap();
        evaluate(&s).map(|(_, m)| m.peak_m * 1e3)
    };
    let cubic = ["model.kind=spatial", "model.nonlinear=true"];
    for (k, exact, cub, lin) in [(0, 48.4, 48.3, 48.5), (1, 134.4, 134.6, 138.6)] {
        assert!((peak(k, &[]).unwrap() - exact).abs() < 0.05, "step {k}");
        assert!(
            (peak(k, &cubic).unwrap() - cub).abs() < 0.05,
            "step {k} cubic"
        );
        assert!(
            (peak(k, &["model.kind=planar"]).unwrap() - lin).abs() < 0.05,
            "step {k} linear"
        );
    }
    assert!((peak(2, &[]).unwrap() - 270.8).abs() < 0.05);
    let left = peak(2, &cubic).unwrap_err().to_string();
    assert!(left.contains("left its range at t = 0.2690 s"), "{left}");
    // 5. the strip rings at 3.4 Hz one way and 116 Hz the other
    let s = by("5.");
    let modes = natural_modes(&s.step_scene(0).unwrap().params).unwrap();
    assert!((modes[0].modes[0].freq_hz - 3.42).abs() < 0.01);
    assert!((modes[1].modes[0].freq_hz - 116.0).abs() < 0.5);
}

/// The closed loop's poles of a scene, by frequency.
fn loop_poles_of(scene: &beamlab_core::scene::Scene) -> Vec<beamlab_core::model::feedback::Pole> {
    beamlab_core::model::feedback::closed_loop_poles(&scene.params)
        .unwrap()
        .unwrap()
}

#[test]
fn a_bad_step_is_refused_with_the_lesson_and_the_step() {
    let dir = std::env::temp_dir().join(format!("beamlab-lessons-{}", std::process::id()));
    let lessons = dir.join("lessons");
    std::fs::create_dir_all(&lessons).unwrap();
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/seed-1d-beam.toml"
        )),
        dir.join("seed-1d-beam.toml"),
    )
    .unwrap();
    let p = lessons.join("bad.toml");
    std::fs::write(
        &p,
        "title = \"t\"\nscene = \"seed-1d-beam.toml\"\n[[step]]\ntitle = \"ok\"\ntext = \"fine\"\n[[step]]\ntitle = \"too long\"\ntext = \"a 45 m beam\"\nset = [\"beam.length=45\"]\n",
    )
    .unwrap();
    let e = Lesson::open(&p).unwrap_err().to_string();
    assert!(
        e.contains("bad.toml step 2 (\"too long\")") && e.contains("beam.length = 45"),
        "{e}"
    );
    std::fs::write(
        &p,
        "title = \"t\"\nscene = \"x.toml\"\n[[step]]\ntitel = \"typo\"\n",
    )
    .unwrap();
    let e = Lesson::open(&p).unwrap_err().to_string();
    assert!(e.contains("bad.toml:4:1") && e.contains("titel"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_lessons_are_listed_in_their_numbers_order() {
    let numbers: Vec<u32> = lessons()
        .iter()
        .map(|l| l.title.split('.').next().unwrap().trim().parse().unwrap())
        .collect();
    assert!(numbers.len() >= 11, "{numbers:?}");
    assert!(numbers.windows(2).all(|w| w[0] < w[1]), "{numbers:?}");
    // the order itself, on names a reader would write
    use beamlab_core::scene::library::natural_order;
    let mut names = [
        "lesson-10.toml",
        "lesson-2.toml",
        "a.toml",
        "lesson-1b.toml",
        "lesson-1.toml",
    ]
    .map(std::path::PathBuf::from);
    names.sort_by(|a, b| natural_order(a, b));
    assert_eq!(
        names.map(|p| p.display().to_string()),
        [
            "a.toml",
            "lesson-1.toml",
            "lesson-1b.toml",
            "lesson-2.toml",
            "lesson-10.toml"
        ]
    );
}
