//! The tip pulled aside and let go (`BeamModel::pull_tip`, a scene's
//! `beam.initial.shape = "tip_load"`), against what beamlab did not make:
//! the cantilever's closed form under a tip load (F = 3EI x / L³ and its
//! shape), the dead-load elastica shot in `exact::references`, and the
//! clamped–free beam's first frequency (1.8751² / 2π · √(EI / ρL⁴)).

use beamlab_core::model::{BeamModel, ModelError, ModelKind, ModelParams};

use crate::exact::references::tip_load_elastica;
use crate::exact::scene;

#[test]
fn a_pull_on_the_linear_model_is_the_cantilevers_static_deflection() {
    let p = ModelParams::p0_planar();
    let (l, ei) = (p.beam.length_m, p.beam.ei_x_n_m2);
    let mut m = BeamModel::new(&p, 1e-3).unwrap();
    for x in [0.02, -0.05, 0.2] {
        let pull = m.pull_tip([x, 0.0]).unwrap();
        let force_n = 3.0 * ei * x / l.powi(3);
        assert!(
            (pull.force_n[0] / force_n - 1.0).abs() < 1e-3,
            "{x} m: {} N against 3EI x / L³ = {force_n} N",
            pull.force_n[0]
        );
        let o = m.outputs();
        assert!(
            (o.tip_deflection_m[0] - x).abs() < 1e-12 * l && pull.tip_m[0] == o.tip_deflection_m[0]
        );
        assert!(o.kinetic_j.abs() < 1e-15, "held at rest: {} J", o.kinetic_j);
        // the shape: w(s) = x s² (3L − s) / 2L³
        let mut line = Vec::new();
        m.centerline_into(&mut line);
        let worst = line.iter().fold(0.0f64, |w, p| {
            let s = p[2];
            let want = x * s * s * (3.0 * l - s) / (2.0 * l.powi(3));
            w.max((p[0] - want).abs())
        });
        assert!(worst < 1e-3 * x.abs(), "{x} m: the shape is {worst} m off");
    }
}

#[test]
fn a_pull_on_the_exact_beam_is_the_elastica_of_a_dead_tip_load() {
    let mut p = ModelParams::p0_planar();
    p.kind = ModelKind::Exact;
    let (l, ei) = (p.beam.length_m, p.beam.ei_x_n_m2);
    let mut m = BeamModel::new(&p, 2e-3).unwrap();
    // the tip at 30 % and 60 % of L, pulled out in stages and back
    for alpha in [1.0, 3.0, 0.3] {
        let (x, z) = tip_load_elastica(alpha);
        let pull = m.pull_tip([x * l, 0.0]).unwrap();
        let got = pull.force_n[0] * l * l / ei;
        let t = m.outputs().tip_deflection_m;
        let shortening = -t[2] / l;
        assert!(
            (got / alpha - 1.0).abs() < 5e-3 && (shortening / (1.0 - z) - 1.0).abs() < 5e-3,
            "α {alpha}: PL²/EI {got:.5}, shortening {shortening:.5} L against the elastica's {:.5} L",
            1.0 - z
        );
        assert!((t[0] - x * l).abs() < 1e-9 && t[1] == 0.0, "tip at {t:?}");
    }
}

#[test]
fn a_pull_past_where_the_model_holds_is_refused_with_its_reach() {
    for (edits, reach_of_l) in [
        (vec!["model.kind=\"planar\""], 0.5),
        (vec!["model.kind=\"spatial\"", "model.nonlinear=true"], 0.35),
        (vec!["model.kind=\"exact\""], 0.8),
    ] {
        let s = scene("seed-1d-beam.toml", &edits);
        let l = s.params.beam.length_m;
        let mut m = BeamModel::on(&s.params, s.galerkin(), s.dt_s).unwrap();
        assert!((m.pull_reach_m() - reach_of_l * l).abs() < 1e-12);
        match m.pull_tip([1.01 * reach_of_l * l, 0.0]) {
            Err(e @ ModelError::PastReach { .. }) => {
                let said = e.to_string();
                assert!(said.contains(&format!("{:.4} m", reach_of_l * l)), "{said}");
            }
            other => panic!("{edits:?}: {other:?}"),
        }
        // inside it the tip goes where it is pulled, and along Y as well
        // where the model has Y
        m.pull_tip([0.9 * reach_of_l * l, 0.0]).unwrap();
        let t = m.outputs().tip_deflection_m;
        assert!(
            (t[0] - 0.9 * reach_of_l * l).abs() < 1e-9,
            "{edits:?}: {t:?}"
        );
        let y = if s.params.kind.has_y() { 0.02 } else { 0.0 };
        let mut m = BeamModel::on(&s.params, s.galerkin(), s.dt_s).unwrap();
        m.pull_tip([0.03, y]).unwrap();
        let t = m.outputs().tip_deflection_m;
        assert!(
            (t[0] - 0.03).abs() < 1e-9 && (t[1] - y).abs() < 1e-9,
            "{edits:?}: {t:?}"
        );
    }
}

/// The mean period (s) between upward zero crossings of `x` sampled at `t`,
/// each placed by a straight line between its samples.
pub(crate) fn period_s(t: &[f64], x: &[f64]) -> f64 {
    let mut ups = Vec::new();
    for k in 1..x.len() {
        if x[k - 1] < 0.0 && x[k] >= 0.0 {
            let f = x[k - 1] / (x[k - 1] - x[k]);
            ups.push(t[k - 1] + f * (t[k] - t[k - 1]));
        }
    }
    assert!(ups.len() >= 5, "{} crossings", ups.len());
    (ups[ups.len() - 1] - ups[0]) / (ups.len() - 1) as f64
}

#[test]
fn a_scenes_pluck_starts_at_the_tip_deflection_and_rings_at_f1() {
    for kind in ["planar", "exact"] {
        let s = scene(
            "seed-1d-beam.toml",
            &[
                "-motion",
                "motion.kind=\"hold\"",
                &format!("model.kind=\"{kind}\""),
                "beam.initial.tip_x=0.03",
                "beam.initial.shape=\"tip_load\"",
            ],
        );
        let b = &s.params.beam;
        let f1_hz = 1.875_104_068_7f64.powi(2) / (2.0 * std::f64::consts::PI)
            * (b.ei_x_n_m2 / (b.linear_density_kg_m * b.length_m.powi(4))).sqrt();
        let run = beamlab_core::sim::run::run_scene(&s).unwrap();
        let first = run.samples[0].tip_deflection_m[0];
        assert!((first - 0.03).abs() < 1e-9, "{kind}: starts at {first} m");
        let (t, x): (Vec<f64>, Vec<f64>) = run
            .samples
            .iter()
            .map(|p| (p.t_s, p.tip_deflection_m[0]))
            .unzip();
        let f = 1.0 / period_s(&t, &x);
        assert!(
            (f / f1_hz - 1.0).abs() < 3e-3,
            "{kind}: rings at {f:.4} Hz, f1 = {f1_hz:.4} Hz"
        );
        // a pluck is not the first mode alone: the tip load's shape holds
        // a little of the second, which the first mode's shape does not
        let mode = scene(
            "seed-1d-beam.toml",
            &[
                "-motion",
                "motion.kind=\"hold\"",
                &format!("model.kind=\"{kind}\""),
                "beam.initial.tip_x=0.03",
            ],
        );
        let ring = beamlab_core::sim::run::run_scene(&mode).unwrap();
        let differs = ring
            .samples
            .iter()
            .zip(&run.samples)
            .fold(0.0f64, |m, (a, b)| {
                m.max((a.tip_deflection_m[0] - b.tip_deflection_m[0]).abs())
            });
        assert!(
            differs > 1e-4,
            "{kind}: the pluck and the mode differ by {differs} m"
        );
    }
}

#[test]
fn an_unknown_initial_shape_is_refused_with_the_allowed_ones() {
    use beamlab_core::scene::edit::{Edit, SceneDoc};
    let path = format!(
        "{}/../../scenes/seed-1d-beam.toml",
        env!("CARGO_MANIFEST_DIR")
    );
    let (mut doc, _) = SceneDoc::open(std::path::Path::new(&path)).unwrap();
    let e = doc
        .apply(&[Edit::set("beam.initial.shape", "\"pluck\"")])
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("beam.initial.shape")
            && e.contains("\"first_mode\"")
            && e.contains("\"tip_load\""),
        "{e}"
    );
}
