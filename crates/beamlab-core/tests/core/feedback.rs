//! Feedback on the force-driven hub (docs/control.md): the closed-loop
//! poles against the spec's independent reference numbers, and against the
//! simulated response to a knock at the tip, fitted here by a matrix-pencil
//! method that shares nothing with the eigen-solve.

use beamlab_core::model::feedback::{Pole, closed_loop_poles};
use beamlab_core::model::{Damping, Drive, ModelParams, Servo};
use beamlab_core::scene::edit::{Edit, SceneDoc};
use nalgebra::{Complex, DMatrix};

use crate::fit;
use fit::{assert_rings_at, knock_response_of, pencil_poles};

/// docs/control.md §3: P0, n = 6, ζ = 0.0075, k_p = 2000 N/m, k_d = 80 N·s/m.
fn spec_params(g_v: f64) -> ModelParams {
    let mut p = ModelParams::p0_planar();
    p.beam.modes = 6;
    p.beam.damping = Damping::Ratio(0.0075);
    p.hub.mass_x_kg = 1.5;
    p.hub.drive = Drive::Force {
        servo: Some(Servo {
            kp_n_per_m: 2000.0,
            kd_n_s_per_m: 80.0,
            tip_rate_gain_n_s_per_m: g_v,
            root_rate_gain_n_s_m: 0.0,
            lqr: None,
            ppf: None,
            observer: None,
        }),
    };
    p
}

fn poles(g_v: f64) -> Vec<Pole> {
    closed_loop_poles(&spec_params(g_v)).unwrap().unwrap()
}

#[test]
fn the_reference_poles_of_control_md_3() {
    // (g_v, [(f Hz, ζ); 4]) from the spec's table
    let table: [(f64, [(f64, f64); 4]); 3] = [
        (
            0.0,
            [
                (3.5508, 0.01270),
                (5.7695, 0.71597),
                (22.4517, 0.00959),
                (62.6627, 0.00777),
            ],
        ),
        (
            10.0,
            [
                (3.8464, 0.07361),
                (5.3562, 0.57693),
                (22.3151, 0.02915),
                (62.6960, 0.00350),
            ],
        ),
        (
            20.0,
            [
                (4.3922, 0.38956),
                (4.7048, 0.17528),
                (22.2390, 0.05043),
                (62.7231, -0.00079),
            ],
        ),
    ];
    for (g_v, want) in table {
        let got = poles(g_v);
        for (k, (f, z)) in want.iter().enumerate() {
            let p = &got[k];
            // the table's digits: f to 1e-4 relative, ζ to its last digit
            assert!(
                ((p.freq_hz - f) / f).abs() < 1e-4,
                "g_v {g_v}, pole {}: {} Hz, spec {f} Hz",
                k + 1,
                p.freq_hz
            );
            let z_tol = if z.abs() < 0.01 {
                1e-5
            } else {
                1e-4 * z.abs().max(0.1)
            };
            assert!(
                (p.damping_ratio - z).abs() <= z_tol,
                "g_v {g_v}, pole {}: ζ {}, spec {z}",
                k + 1,
                p.damping_ratio
            );
        }
    }
    // PD alone: pole 2 is the hub's; g_v = 20: mode 3 of the beam is unstable
    assert_eq!(poles(0.0)[1].label, "hub");
    assert_eq!(poles(10.0)[1].label, "hub");
    let unstable: Vec<_> = poles(20.0).into_iter().filter(|p| p.unstable()).collect();
    assert_eq!(unstable.len(), 1);
    assert_eq!(unstable[0].label, "mode 3");
    // tip-rate feedback of the wrong sign: mode 1 is unstable at g_v = −5
    let m1 = &poles(-5.0)[0];
    assert!(
        (m1.damping_ratio + 0.0094).abs() < 5e-5,
        "ζ {}",
        m1.damping_ratio
    );
    // no loop is closed on a position drive
    assert!(
        closed_loop_poles(&ModelParams::p0_planar())
            .unwrap()
            .is_none()
    );
}

/// The scene feedback-srf.toml with `edits`, and its tip deflection (m)
/// sampled every step from `from_s`.
fn knock_response(edits: &[Edit], from_s: f64) -> (beamlab_core::scene::Scene, Vec<f64>) {
    knock_response_of(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/feedback-srf.toml"
        ),
        edits,
        from_s,
    )
}

#[test]
fn the_knock_response_rings_at_the_closed_loop_poles() {
    // PD alone, tip-rate feedback at 10 N·s/m, root strain-rate feedback at 30 N·s
    for (g_v, more) in [
        (
            0.0,
            vec!["hub.controller.kind=\"pd\"", "hub.controller.gain"],
        ),
        (10.0, vec![]),
        (
            30.0,
            vec!["hub.controller.sensor=\"root\"", "hub.controller.gain=30"],
        ),
    ] {
        // knocked at 0.1 s
        let mut sets = vec!["disturbance.at=0.1", "sim.duration=1.7"];
        sets.extend(more);
        let edits: Vec<Edit> = sets
            .iter()
            .map(|s| match s.split_once('=') {
                Some((k, v)) => Edit::set(k, v),
                None => Edit::remove(s),
            })
            .collect();
        let (scene, y) = knock_response(&edits, 0.4);
        let want = closed_loop_poles(&scene.params).unwrap().unwrap();
        // 1.2 s at 1 kHz from 0.4 s (the hub's pole, ζ ≈ 0.6, has died
        // out); the 14 poles of 6 modes and the hub
        let fitted = pencil_poles(&y[..1200], scene.dt_s, 14);
        for p in want
            .iter()
            .filter(|p| p.label != "hub" && p.freq_hz < 100.0)
        {
            assert_rings_at(p, &fitted, &format!("g_v {g_v}"));
        }
    }
}

#[test]
fn tip_rate_feedback_damps_mode_1_tenfold_and_too_much_of_it_spills_over() {
    // g_v = 10: mode 1's ζ from the open loop's 0.0075 to 0.0736 (above)
    let m1 = &poles(10.0)[0];
    assert!(m1.damping_ratio > 9.0 * 0.0075 && !m1.unstable());
    // g_v = 20: after the knock the other modes die and mode 3 (62.7 Hz)
    // grows at −ζω = 0.311 /s, the amplitude in a later window over an
    // earlier one
    let edits = Edit::from_set_pairs(&[
        "disturbance.at=0.1".to_string(),
        "hub.controller.gain=20".to_string(),
        "sim.duration=10.1".to_string(),
    ]);
    let (scene, y) = knock_response(&edits, 0.0);
    let unstable = closed_loop_poles(&scene.params)
        .unwrap()
        .unwrap()
        .into_iter()
        .find(|p| p.unstable())
        .expect("mode 3 is unstable at g_v = 20");
    let rate = -unstable.damping_ratio * std::f64::consts::TAU * unstable.freq_hz;
    let peak = |a: f64, b: f64| -> f64 {
        let (i, j) = ((a / scene.dt_s) as usize, (b / scene.dt_s) as usize);
        y[i..j].iter().fold(0.0f64, |m, v| m.max(v.abs()))
    };
    let (early, late) = (peak(3.0, 3.5), peak(9.5, 10.0));
    assert!(
        late > 5.0 * early,
        "the oscillation grows: {early} → {late} m"
    );
    let measured = (late / early).ln() / 6.5;
    assert!(
        ((measured - rate) / rate).abs() < 0.05,
        "growth {measured} /s against the pole's {rate} /s"
    );
}

#[test]
fn the_scene_refuses_a_controller_without_its_servo_or_a_bad_knock() {
    let (doc, _) = SceneDoc::open(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenes/feedback-srf.toml"
    )))
    .unwrap();
    for (set, says) in [
        ("hub.drive=\"position\"", "hub.servo"),
        (
            "hub.controller.kind=\"lqg\"",
            "\"pd+srf\", \"ppf\" or \"lqr\"",
        ),
        ("hub.controller.sensor=\"hall\"", "\"tip\""),
        ("disturbance.tip_impulse=\"hard\"", "N·s"),
        ("disturbance.at=-1", "≥ 0"),
    ] {
        let e = doc
            .clone()
            .apply(&Edit::from_set_pairs(&[set.to_string()]))
            .unwrap_err()
            .to_string();
        assert!(e.contains(says), "{set}: {e}");
    }
}

#[test]
fn the_energy_books_balance_through_the_move_the_knock_and_the_feedback() {
    // K + V + D = W: the servo's and the tip-rate feedback's work on the hub
    // and the knock's work (P times the tip's mean velocity) are all counted
    for scene_file in [
        concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenes/feedback-pd.toml"),
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/feedback-srf.toml"
        ),
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/feedback-lqr.toml"
        ),
    ] {
        let (mut doc, _) = SceneDoc::open(std::path::Path::new(scene_file)).unwrap();
        // the work is the trapezoid of f·dh over each step: LQR's stiff
        // gains change f within a step, so its books are checked at a
        // quarter of the step (the trapezoid's error falls 16-fold)
        let scene = if scene_file.contains("lqr") {
            doc.apply(&[Edit::set("sim.dt", "0.00025")]).unwrap()
        } else {
            doc.scene().unwrap()
        };
        let run = beamlab_core::sim::run::run_scene(&scene).unwrap();
        let scale = run
            .samples
            .iter()
            .fold(0.0f64, |m, s| m.max(s.energy_j[0] + s.energy_j[1]));
        let worst = run.samples.iter().fold(0.0f64, |m, s| {
            let [k, v, d, w] = s.energy_j;
            m.max((k + v + d - w).abs())
        });
        assert!(
            worst < 1e-3 * scale,
            "{scene_file}: energy error {worst} J of {scale} J"
        );
        // the knock adds its own response (the loop is linear): the same run
        // without it is the same up to 1.5 s, and differs after
        let calm = doc.apply(&[Edit::remove("disturbance")]).unwrap();
        let calm_run = beamlab_core::sim::run::run_scene(&calm).unwrap();
        let diff = |a: f64, b: f64| {
            run.samples
                .iter()
                .zip(&calm_run.samples)
                .filter(|(s, _)| s.t_s >= a && s.t_s < b)
                .fold(0.0f64, |m, (s, c)| {
                    m.max((s.tip_deflection_m[0] - c.tip_deflection_m[0]).abs())
                })
        };
        assert_eq!(diff(0.0, 1.5), 0.0, "{scene_file}: before the knock");
        assert!(
            diff(1.5, 2.0) > 0.01,
            "{scene_file}: the knock rings {} m",
            diff(1.5, 2.0)
        );
    }
}

/// feedback-lqr.toml on the true state (its observer taken out).
fn full_state_lqr() -> beamlab_core::scene::Scene {
    let (mut doc, _) = SceneDoc::open(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenes/feedback-lqr.toml"
    )))
    .unwrap();
    doc.apply(&[
        Edit::set("hub.controller.observer", "\"none\""),
        Edit::remove("hub.controller.sensor"),
    ])
    .unwrap()
}

#[test]
fn lqr_solves_its_riccati_equation_and_rings_at_its_poles() {
    let scene = full_state_lqr();
    let p = &scene.params;
    let Drive::Force { servo: Some(servo) } = p.hub.drive else {
        panic!("a servo");
    };
    let g = beamlab_core::model::galerkin::Galerkin::of(p);
    let (a, b, q, r, design) = beamlab_core::model::feedback::lqr_problem(
        &g,
        &g.stiffness(p.beam.ei_x_n_m2),
        &p.beam.damping,
        p.hub.mass_x_kg,
        servo,
    )
    .unwrap()
    .expect("an LQR design");
    let residual = beamlab_core::model::lqr::riccati_residual(&a, &b, &q, r, &design.riccati);
    assert!(residual < 1e-9, "Riccati residual {residual}");
    // X is symmetric positive definite, and K = R⁻¹BᵀX
    let eig = design.riccati.clone().symmetric_eigen();
    assert!(eig.eigenvalues.iter().all(|l| *l > 0.0));
    let k = design.riccati.transpose() * &b / r;
    assert!((&k - &design.gain).norm() < 1e-12 * k.norm());
    // every closed-loop pole is stable, and the knock rings at them
    let want = closed_loop_poles(p).unwrap().unwrap();
    assert!(want.iter().all(|p| !p.unstable()));
    let edits = vec![
        Edit::set("disturbance.at", "0.1"),
        Edit::set("sim.duration", "1.7"),
        Edit::set("hub.controller.observer", "\"none\""),
        Edit::remove("hub.controller.sensor"),
    ];
    let (_, y) = knock_response_of(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/feedback-lqr.toml"
        ),
        &edits,
        0.4,
    );
    let fitted = pencil_poles(&y[..1200], scene.dt_s, 14);
    for p in want
        .iter()
        .filter(|p| p.label.starts_with("mode") && p.freq_hz < 100.0)
    {
        assert_rings_at(p, &fitted, "LQR");
    }
}

#[test]
fn the_gain_margins_are_where_the_eigenvalues_reach_the_axis() {
    use beamlab_core::model::margins::loop_margins;
    // PD with tip-rate feedback at 10 N·s/m: every gain scaled by a margin
    // puts a closed-loop pole on the imaginary axis, at the margin's frequency
    let m = loop_margins(&spec_params(10.0)).unwrap().unwrap().remove(0);
    for (db, at) in [
        (m.gain_up_db.unwrap(), m.gain_up_at_hz.unwrap()),
        (m.gain_down_db.unwrap(), m.gain_down_at_hz.unwrap()),
    ] {
        let k = 10f64.powf(db / 20.0);
        let mut p = spec_params(10.0 * k);
        if let Drive::Force { servo: Some(s) } = &mut p.hub.drive {
            s.kp_n_per_m *= k;
            s.kd_n_s_per_m *= k;
        }
        let on_axis = closed_loop_poles(&p)
            .unwrap()
            .unwrap()
            .into_iter()
            .min_by(|a, b| a.damping_ratio.abs().total_cmp(&b.damping_ratio.abs()))
            .unwrap();
        assert!(
            on_axis.damping_ratio.abs() < 1e-6 && ((on_axis.freq_hz - at) / at).abs() < 1e-6,
            "gains × {k}: pole {} Hz, ζ {} (margin at {at} Hz)",
            on_axis.freq_hz,
            on_axis.damping_ratio
        );
    }
    // the spec's spillover at 20 N·s/m is 5.7 dB above 10 N·s/m's gains
    assert!(m.gain_up_db.unwrap() > 0.0 && m.gain_up_at_hz.unwrap() > 60.0);
}

#[test]
fn lqr_keeps_kalmans_return_difference_and_its_margins() {
    // full-state LQR: |1 + L(jω)| ≥ 1 at every frequency (Kalman 1964),
    // so its phase margin is at least 60° and its gains may grow without end
    let scene = full_state_lqr();
    let p = &scene.params;
    let g = beamlab_core::model::galerkin::Galerkin::of(p);
    let l = beamlab_core::model::margins::Loop::of(
        &g,
        &g.stiffness(p.beam.ei_x_n_m2),
        p,
        p.hub.mass_x_kg,
    )
    .unwrap()
    .unwrap();
    let worst = (0..=4000)
        .map(|k| 0.01 * 10f64.powf(5.0 * k as f64 / 4000.0))
        .map(|f| (Complex::new(1.0, 0.0) + l.gain_at(f)).norm())
        .fold(f64::INFINITY, f64::min);
    assert!(worst >= 1.0 - 1e-9, "min |1 + L| = {worst}");
    let m = beamlab_core::model::margins::loop_margins(p)
        .unwrap()
        .unwrap()
        .remove(0);
    assert!(
        m.phase_deg.unwrap() >= 60.0,
        "phase margin {:?}",
        m.phase_deg
    );
    assert!(m.gain_up_db.is_none());
    assert!(m.gain_down_db.unwrap() <= -6.0);
}

#[test]
fn the_actuator_limit_holds_at_every_step_and_is_reported() {
    let (doc, _) = SceneDoc::open(std::path::Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenes/feedback-pd.toml"
    )))
    .unwrap();
    let with = |sets: &[&str]| {
        let edits = Edit::from_set_pairs(&sets.iter().map(|s| s.to_string()).collect::<Vec<_>>());
        let scene = doc.clone().apply(&edits).unwrap();
        beamlab_core::sim::evaluate(&scene).unwrap()
    };
    let (_, free) = with(&[]);
    assert!(
        free.peak_force_n > 20.0,
        "the move asks {} N",
        free.peak_force_n
    );
    assert_eq!(free.saturated_s, 0.0);
    // a 5 N actuator: never more, and the time at the limit is counted
    let (run, limited) = with(&["hub.max_force=5"]);
    let worst = run
        .samples
        .iter()
        .fold(0.0f64, |m, s| m.max(s.hub_force_n[0].abs()));
    assert!(worst <= 5.0 + 1e-12, "{worst} N");
    assert!(
        limited.saturated_s > 0.05,
        "{} s at the limit",
        limited.saturated_s
    );
    assert!((limited.peak_force_n - 5.0).abs() < 1e-9);
    // the books balance with the held force too
    let scale = run
        .samples
        .iter()
        .fold(0.0f64, |m, s| m.max(s.energy_j[0] + s.energy_j[1]));
    let err = run.samples.iter().fold(0.0f64, |m, s| {
        let [k, v, d, w] = s.energy_j;
        m.max((k + v + d - w).abs())
    });
    assert!(err < 1e-3 * scale, "energy error {err} J of {scale} J");
    // a limit that never binds: the sampled loop (held over each 1 ms step)
    // is the continuous one, to the hold's half-step delay
    let (_, held) = with(&["hub.max_force=1e6"]);
    assert_eq!(held.saturated_s, 0.0);
    assert!(
        ((held.residual_m - free.residual_m) / free.residual_m).abs() < 0.01,
        "held {} m, continuous {} m",
        held.residual_m,
        free.residual_m
    );
    // the hold's error is first order in the step: halving it halves the
    // largest gap between the held and the continuous hub paths
    let gap = |dt: &str| {
        let (a, _) = with(&["hub.max_force=1e6", &format!("sim.dt={dt}")]);
        let (b, _) = with(&[&format!("sim.dt={dt}")]);
        a.samples
            .iter()
            .zip(&b.samples)
            .fold(0.0f64, |m, (x, y)| m.max((x.hub_m[0] - y.hub_m[0]).abs()))
    };
    let (coarse, fine) = (gap("0.001"), gap("0.0005"));
    assert!(
        (1.7..2.3).contains(&(coarse / fine)),
        "gaps {coarse} m at 1 ms, {fine} m at 0.5 ms"
    );
    // a limit needs a force drive with a servo
    let e = doc
        .clone()
        .apply(&Edit::from_set_pairs(&[
            "hub.drive=\"position\"".into(),
            "hub.max_force=5".into(),
        ]))
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("hub.max_force") || e.contains("hub.servo"),
        "{e}"
    );
}

#[test]
fn a_digital_controller_rings_at_its_zero_order_hold_poles() {
    // PD with tip-rate feedback updated at 100 Hz (every 10 steps of 1 ms)
    // and held: at the update instants the loop is x⁺ = (Φ − Γ Kᵀ) x with
    // Φ = e^{AT}, Γ = ∫₀ᵀ e^{As} ds B, computed here from the plant
    let edits = Edit::from_set_pairs(&[
        "hub.control_rate=100".to_string(),
        "disturbance.at=0.1".to_string(),
        "sim.duration=3".to_string(),
        "sim.output_dt=0.01".to_string(),
    ]);
    // the samples at the update instants from 0.81 s (the fast poles died
    // out: with them the pencil's conditioning, not the loop, sets its error)
    let (scene, y) = knock_response(&edits, 0.805);
    let p = &scene.params;
    let Drive::Force { servo: Some(servo) } = p.hub.drive else {
        panic!("a servo");
    };
    let g = beamlab_core::model::galerkin::Galerkin::of(p);
    let k = g.stiffness(p.beam.ei_x_n_m2);
    use beamlab_core::model::feedback::{first_order, loop_matrices};
    let plant = loop_matrices(&g, &k, &p.beam.damping, p.hub.mass_x_kg, None).unwrap();
    let looped = loop_matrices(&g, &k, &p.beam.damping, p.hub.mass_x_kg, Some(servo)).unwrap();
    let (a, b) = first_order(&plant.mass, &plant.damping, &plant.stiffness).unwrap();
    let n = a.nrows();
    let t = 0.01;
    let mut aug = DMatrix::zeros(n + 1, n + 1);
    aug.view_mut((0, 0), (n, n)).copy_from(&(&a * t));
    aug.view_mut((0, n), (n, 1)).copy_from(&(&b * t));
    let e = aug.exp();
    let phi = e.view((0, 0), (n, n)).into_owned();
    let gamma = e.view((0, n), (n, 1)).into_owned();
    let nf = n / 2;
    let mut gains = DMatrix::zeros(1, n);
    for j in 0..nf {
        gains[(0, j)] = looped.position_gain[j];
        gains[(0, nf + j)] = looped.rate_gain[j];
    }
    let closed = &phi - &gamma * &gains;
    let z_loop = closed.complex_eigenvalues();
    assert!(
        z_loop.iter().all(|z| z.norm() < 1.0),
        "the digital loop is stable"
    );
    // the pencil on the samples finds the slowest of those poles (in z, so
    // the modes above 50 Hz alias harmlessly)
    let fitted: Vec<Complex<f64>> = pencil_poles(&y, t, 14)
        .iter()
        .map(|l| (l * t).exp())
        .collect();
    let mut slow: Vec<Complex<f64>> = z_loop.iter().copied().collect();
    slow.sort_by(|p, q| q.norm().total_cmp(&p.norm()));
    for z in &slow[..4] {
        let nearest = fitted
            .iter()
            .map(|f| (f - z).norm())
            .fold(f64::INFINITY, f64::min);
        assert!(
            nearest < 1e-6,
            "pole z = {z}: nearest fitted {nearest} away"
        );
    }
}
