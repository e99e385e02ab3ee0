//! Robustness maps (`beamlab robustness`, `sim::robustness`) against
//! computations they do not share: the per-mode map against full time
//! simulations of the same true beams, and against `compare` on a scene
//! file written to be the map's true beam.

use std::process::Command;

use beamlab::scene::ShaperChoice;
use beamlab::scene::edit::SceneDoc;
use beamlab::shaping::ShaperKind;
use beamlab::shaping::design::ShaperOptions;
use beamlab::sim::command::impulses_for;
use beamlab::sim::robustness::{
    MapAxis, is_modal, robustness_map, simulated_residuals_pct, true_scene,
};

fn choices(scene: &beamlab::scene::Scene, names: &[&str]) -> Vec<ShaperChoice> {
    names
        .iter()
        .map(|n| {
            let mut c = scene.shaper.clone();
            c.kind = Some(ShaperKind::parse(n, &ShaperOptions::default()).unwrap());
            c
        })
        .collect()
}

/// The map's value at each grid point equals a full time simulation of the
/// same true beam under the same (nominal) impulses, within 1 % of the residual.
fn map_matches_simulation(path: &str, sets: &[&str], x: &str, y: &str, grid: (usize, usize)) {
    let (mut doc, _) = SceneDoc::open(std::path::Path::new(path)).unwrap();
    let edits = beamlab::scene::edit::Edit::from_set_pairs(
        &sets.iter().map(|s| s.to_string()).collect::<Vec<_>>(),
    );
    let nominal = if edits.is_empty() {
        doc.scene().unwrap()
    } else {
        doc.apply(&edits).unwrap()
    };
    assert!(
        is_modal(&nominal),
        "{path}: the per-mode path is the one tested"
    );
    let ch = choices(&nominal, &["zv", "zvd", "ei"]);
    let (xa, ya) = (MapAxis::parse(x).unwrap(), MapAxis::parse(y).unwrap());
    let map = robustness_map(&doc, &nominal, &ch, [&xa, &ya], grid).unwrap();
    assert_eq!(map.method, "modal");
    let impulses: Vec<_> = ch
        .iter()
        .map(|c| impulses_for(&nominal, c).unwrap())
        .collect();
    let mut worst = 0.0f64;
    for (j, yv) in map.y.iter().enumerate() {
        for (i, xv) in map.x.iter().enumerate() {
            let mut truth = true_scene(&doc, &[(&xa.key, *xv), (&ya.key, *yv)]).unwrap();
            // the simulation converged in its step (a quarter of the scene's:
            // the strip's stiff direction rings at 116 Hz, 0.7 rad a 1 ms step),
            // sampled where the scene samples
            truth.dt_s /= 4.0;
            let sim = simulated_residuals_pct(&truth, &impulses).unwrap();
            for (k, m) in map.maps.iter().enumerate() {
                let v = m.residual_pct[j][i];
                let rel = (v - sim[k]).abs() / sim[k];
                worst = worst.max(rel);
                assert!(
                    rel < 0.01,
                    "{path} {} at {}={xv}, {}={yv}: map {v:.4} %, simulated {:.4} %",
                    m.shaper,
                    xa.key,
                    ya.key,
                    sim[k]
                );
            }
        }
    }
    eprintln!(
        "{path}: worst map/simulation difference {:.3} % of the residual",
        100.0 * worst
    );
}

#[test]
fn the_planar_map_equals_time_simulations_at_ten_points() {
    map_matches_simulation(
        "scenes/seed-paper-shapers.toml",
        &[],
        "freq_error:-15%..15%",
        "beam.tip_mass:0..0.02",
        (5, 2),
    );
}

#[test]
fn the_spatial_map_takes_both_directions() {
    // the strip: X and Y ring at very different frequencies, one ZV per axis
    map_matches_simulation(
        "scenes/3d-circle-per-axis.toml",
        &["model.nonlinear=false"],
        "freq_error:-10%..10%",
        "beam.damping.ratio:0.005..0.02",
        (3, 2),
    );
}

/// `compare` (a time simulation, another command) of ZV at the seed beam's
/// nominal design on the seed beam with every frequency × (1 + e), written
/// as EI × (1 + e)²: ZV's residual (% of unshaped).
fn zv_compare_on_beam(e: f64) -> f64 {
    let (_, nominal) =
        SceneDoc::open(std::path::Path::new("scenes/seed-paper-shapers.toml")).unwrap();
    let ch = choices(&nominal, &["zv"]);
    let d = beamlab::sim::command::design_points(&nominal, &ch[0]).unwrap()[0][0];
    let out = Command::new(env!("CARGO_BIN_EXE_beamlab"))
        .args([
            "compare",
            "scenes/seed-paper-shapers.toml",
            "--shapers",
            "none,zv",
            "--json",
            "--set",
            &format!("beam.ei_x={}", 0.332714 * (1.0 + e) * (1.0 + e)),
            "--set",
            &format!("shaper.freq={}", d.freq_hz),
            "--set",
            &format!("shaper.damping={}", d.damping_ratio),
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    rows[1]["residual_pct"].as_f64().unwrap()
}

/// The ZV row at +10 % against `compare` on the seed scene written with the
/// true beam of that point (EI × 1.21: every frequency 10 % up) and ZV set
/// to the nominal design, simulated in time by another command.
#[test]
fn the_zv_row_at_plus_ten_percent_equals_compare_on_that_beam() {
    let bin = env!("CARGO_BIN_EXE_beamlab");
    let out = Command::new(bin)
        .args([
            "robustness",
            "scenes/seed-paper-shapers.toml",
            "--shapers",
            "zv",
            "--x",
            "freq_error:-10%..10%",
            "--y",
            "beam.tip_mass:0..0.01",
            "--grid",
            "3x2",
            "--json",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let map: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(map["x_key"], "freq_error");
    assert_eq!(map["x"].as_array().unwrap().len(), 3);
    let at_plus_10 = map["maps"][0]["residual_pct"][0][2].as_f64().unwrap();
    let compared = zv_compare_on_beam(0.1);
    assert!(
        (at_plus_10 - compared).abs() < 0.01 * compared,
        "map {at_plus_10:.3} %, compare {compared:.3} %"
    );
    // ZV's sensitivity at a 10 % error: well over the 5 % tolerance
    assert!(at_plus_10 > 10.0, "{at_plus_10}");
}

#[test]
fn bad_axes_are_refused_with_what_is_allowed() {
    let bin = env!("CARGO_BIN_EXE_beamlab");
    for (args, says) in [
        (&["--x", "beam.tip_mass"][..], "expected KEY:LO..HI"),
        (&["--x", "beam.tip_mass:0.02..0"][..], "expected LO < HI"),
        (
            &["--x", "beam.tip_mass:-10%..10%"][..],
            "nominal value is 0",
        ),
        (&["--x", "beam.length:0.4..x"][..], "is not a number"),
        (&["--grid", "1x5"][..], "at least 2x2"),
        (
            &["--x", "beam.damping.ratio:0..0.01"][..],
            "both beam.damping.ratio",
        ),
    ] {
        let mut a = vec!["robustness", "scenes/seed-paper-shapers.toml"];
        a.extend_from_slice(args);
        let o = Command::new(bin).args(&a).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
}

/// `recommend` over ±10 % of every frequency: ranked by delay among the
/// shapers within 5 % everywhere; ZV's worst case is where ZV is least
/// robust, the box's ends, and equals `compare` simulating those beams.
#[test]
fn recommend_ranks_by_delay_among_the_robust_and_zv_fails_at_the_box_ends() {
    let bin = env!("CARGO_BIN_EXE_beamlab");
    let out = Command::new(bin)
        .args(["recommend", "scenes/seed-paper-shapers.toml", "--json"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let r: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let ranking = r["ranking"].as_array().unwrap();
    assert!(
        ranking.len() >= 10,
        "every kind is ranked: {}",
        ranking.len()
    );
    let passing: Vec<&serde_json::Value> = ranking.iter().filter(|c| c["passes"] == true).collect();
    assert!(!passing.is_empty());
    for w in passing.windows(2) {
        assert!(
            w[0]["delay_s"].as_f64() <= w[1]["delay_s"].as_f64(),
            "by delay"
        );
    }
    for c in &passing {
        assert!(c["worst_pct"].as_f64().unwrap() <= 5.0);
    }
    assert_eq!(r["fastest"], passing[0]["shaper"]);
    let zv = ranking.iter().find(|c| c["shaper"] == "zv").unwrap();
    assert_eq!(zv["passes"], false, "ZV is not robust to ±10 %");
    let most = r["most_robust"].as_str().unwrap();
    let least_worst = ranking
        .iter()
        .map(|c| c["worst_pct"].as_f64().unwrap())
        .fold(f64::INFINITY, f64::min);
    let m = ranking.iter().find(|c| c["shaper"] == most).unwrap();
    assert_eq!(m["worst_pct"].as_f64().unwrap(), least_worst);
    // ZV's worst case against time simulations of the two end beams
    let ends = zv_compare_on_beam(-0.1).max(zv_compare_on_beam(0.1));
    let worst = zv["worst_pct"].as_f64().unwrap();
    assert!(
        (worst - ends).abs() < 0.01 * ends,
        "ZV's worst {worst:.3} %, simulated at the ends {ends:.3} %"
    );
}

/// `beam.freq_error` in a scene is the map's `freq_error`: the true beam
/// 10 % up with the shaper still designed for the nominal one; `compare`
/// (time simulation) on that scene equals the map's ZV value at +10 %.
#[test]
fn a_scene_s_freq_error_is_the_map_s() {
    let bin = env!("CARGO_BIN_EXE_beamlab");
    let json = |args: &[&str]| -> serde_json::Value {
        let o = Command::new(bin).args(args).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let scene = "scenes/seed-paper-shapers.toml";
    let rows = json(&[
        "compare",
        scene,
        "--shapers",
        "none,zv",
        "--json",
        "--set",
        "beam.freq_error=0.1",
    ]);
    let nominal = json(&["compare", scene, "--shapers", "none,zv", "--json"]);
    let map = json(&[
        "robustness",
        scene,
        "--shapers",
        "zv",
        "--x",
        "freq_error:-10%..10%",
        "--y",
        "beam.tip_mass:0..0.01",
        "--grid",
        "3x2",
        "--json",
    ]);
    let at = map["maps"][0]["residual_pct"][0][2].as_f64().unwrap();
    let compared = rows[1]["residual_pct"].as_f64().unwrap();
    assert!(
        (at - compared).abs() < 0.01 * compared,
        "map {at} %, compare {compared} %"
    );
    // the design is the nominal one: the same delay as the tuned run
    assert_eq!(rows[1]["delay_s"], nominal[1]["delay_s"]);
    // and a mistune outside the allowed range is refused at its key
    let o = Command::new(bin)
        .args(["simulate", scene, "--set", "beam.freq_error=3"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("beam.freq_error"));
}
