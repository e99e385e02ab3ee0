//! A step force on the tip (`[disturbance] tip_force`): the beam settles to
//! the cantilever's static deflection F L³ / 3EI (closed form), the
//! force-driven hub to the servo's F / k_p besides, and the energy books
//! balance with the force's work counted.

use beamlab_core::scene::edit::{Edit, SceneDoc};

/// A scene file with `edits`, the hub held still and the beam damped so it
/// settles within the run.
fn settled(path: &str, edits: &[&str]) -> beamlab_core::scene::Scene {
    let (mut doc, _) = SceneDoc::open(std::path::Path::new(path)).unwrap();
    let mut all = vec![
        Edit::remove("motion"),
        Edit::set("motion.kind", "\"hold\""),
        Edit::remove("disturbance"),
        Edit::remove("shaper"),
        Edit::set("beam.damping.ratio", "0.2"),
        Edit::set("sim.duration", "4.0"),
    ];
    all.extend(Edit::from_set_pairs(
        &edits.iter().map(|s| s.to_string()).collect::<Vec<_>>(),
    ));
    doc.apply(&all).unwrap()
}

#[test]
fn the_beam_settles_to_the_cantilevers_static_deflection() {
    let force_n = 0.01;
    for path in [
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/seed-1d-beam.toml"
        ),
        concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/feedback-pd.toml"),
    ] {
        let s = settled(path, &["disturbance.tip_force=0.01", "disturbance.at=0.1"]);
        let b = &s.params.beam;
        let static_m = force_n * b.length_m.powi(3) / (3.0 * b.ei_x_n_m2);
        let run = beamlab_core::sim::run::run_scene(&s).unwrap();
        let last = run.samples.last().unwrap();
        let before = run.samples.iter().find(|p| p.t_s >= 0.099).unwrap();
        assert_eq!(
            before.tip_deflection_m[0], 0.0,
            "{path}: nothing before 0.1 s"
        );
        let w = last.tip_deflection_m[0];
        assert!(
            (w / static_m - 1.0).abs() < 1e-3,
            "{path}: tip {w} m, F L³/3EI = {static_m} m"
        );
        // on the force-driven hub the servo's spring holds the force too
        if let beamlab_core::model::Drive::Force { servo: Some(sv) } = s.params.hub.drive {
            let h = last.hub_m[0];
            let want = force_n / sv.kp_n_per_m;
            assert!(
                (h / want - 1.0).abs() < 1e-3,
                "{path}: hub {h} m, F/kp = {want} m"
            );
        }
        // K + V + D = W, the force's work in W
        let scale = run
            .samples
            .iter()
            .fold(0.0f64, |m, p| m.max(p.energy_j[3].abs()));
        let worst = run.samples.iter().fold(0.0f64, |m, p| {
            let [k, v, d, w] = p.energy_j;
            m.max((k + v + d - w).abs())
        });
        assert!(
            scale > 0.0 && worst < 1e-3 * scale,
            "{path}: {worst} J of {scale} J"
        );
        // and at rest the work is what the springs store: F w / 2 ... plus
        // what the damping took (the force's step rings down)
        let [_, v, d, w_j] = last.energy_j;
        assert!((v + d - w_j).abs() < 1e-3 * w_j, "{path}");
    }
}

#[test]
fn a_disturbance_needs_a_knock_or_a_force() {
    let (doc, _) = SceneDoc::open(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenes/feedback-pd.toml"
    )))
    .unwrap();
    for (edits, says) in [
        (vec![Edit::remove("disturbance.tip_impulse")], "tip_force"),
        (
            vec![Edit::set("disturbance.tip_force", "\"strong\"")],
            "a force in N",
        ),
        (
            vec![Edit::set("disturbance.tip_force", "[1.0, 200.0]")],
            "within ±100",
        ),
    ] {
        let e = doc.clone().apply(&edits).unwrap_err().to_string();
        assert!(e.contains(says), "{edits:?}: {e}");
    }
}
