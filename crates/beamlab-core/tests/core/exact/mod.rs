//! The geometrically exact beam (`model.kind = "exact"`, docs/exact.md)
//! against what beamlab did not make: the Galerkin model's modes and the
//! closed-form twist in the small-amplitude limit, the elastica of a tip
//! load to 80 % of L, a chain of rigid links for the period against
//! amplitude, the heavy column's buckled shape, and energy conservation.

mod hub;
pub(crate) mod references;

use beamlab_core::model::{
    BeamModel, Damping, Gravity, HubInput, ModelKind, ModelParams, TipForce,
};
use references::{Strip, chain_period, heavy_column, mode1_slope, tip_load_elastica};

/// The seed's strip as an exact beam, undamped, with `links` links.
fn exact(links: usize) -> ModelParams {
    let mut p = ModelParams::p0_planar();
    p.kind = ModelKind::Exact;
    p.segments = links;
    p.beam.damping = Damping::Ratio(0.0);
    p
}

/// Steps `model` with the hub still for `steps` steps.
fn settle(model: &mut BeamModel, steps: usize) {
    for _ in 0..steps {
        model.step(&HubInput::default()).unwrap();
    }
}

#[test]
fn small_amplitudes_give_the_galerkin_models_modes_and_the_closed_form_twist() {
    let mut p = exact(400);
    p.beam.ei_y_n_m2 = 2.0 * p.beam.ei_x_n_m2;
    let m = BeamModel::new(&p, 1e-3).unwrap();
    let exact_hz = m.exact().unwrap().linear_frequencies_hz().unwrap();
    // the Galerkin model's, per direction (its own eigen-solve), and the
    // twist's (2i − 1)π/2L √(GJ/ρI_p)
    let mut expected = Vec::new();
    let mut spatial = p.clone();
    spatial.kind = ModelKind::Spatial;
    let linear = BeamModel::new(&spatial, 1e-3).unwrap();
    for axis in &linear.axes {
        if let beamlab_core::model::linear_axis::Core::Modal(c) = &axis.core {
            expected.extend(
                c.omega_rad_s
                    .iter()
                    .map(|w| w / (2.0 * std::f64::consts::PI)),
            );
        }
    }
    let b = &p.beam;
    for i in 1..=3 {
        let k = (2 * i - 1) as f64 * std::f64::consts::PI / (2.0 * b.length_m);
        expected.push(
            k * (b.torsion_gj_n_m2 / b.twist_inertia_kg_m).sqrt() / (2.0 * std::f64::consts::PI),
        );
    }
    expected.sort_by(f64::total_cmp);
    assert_eq!(exact_hz.len(), expected.len());
    // the three lowest of each family to 1e-4
    for (f, e) in exact_hz.iter().zip(&expected).filter(|(_, e)| **e < 200.0) {
        assert!((f / e - 1.0).abs() < 1e-4, "{f} Hz against {e} Hz");
    }
}

/// A small free vibration of `p` at `dt`, from the first mode's shape: its
/// frequency by the tip's downward zero crossings over `steps` steps, the
/// worst relative change of its energy, and the Galerkin model's f1.
fn ring(p: &ModelParams, dt: f64, steps: usize) -> (f64, f64, f64) {
    let mut m = BeamModel::new(p, dt).unwrap();
    m.set_galerkin_state(0, &[0.0005], &[]);
    let e0 = m.outputs().kinetic_j + m.outputs().potential_j;
    let (mut prev, mut crossings, mut worst) = (m.outputs().tip_deflection_m[0], vec![], 0.0f64);
    for k in 0..steps {
        m.step(&HubInput::default()).unwrap();
        let o = m.outputs();
        let x = o.tip_deflection_m[0];
        if prev > 0.0 && x <= 0.0 {
            crossings.push((k as f64 + prev / (prev - x)) * dt);
        }
        prev = x;
        worst = worst.max(((o.kinetic_j + o.potential_j) / e0 - 1.0).abs());
    }
    let n = crossings.len() - 1;
    let f = n as f64 / (crossings[n] - crossings[0]);
    let galerkin = beamlab_core::model::frequencies::natural_modes(&ModelParams {
        kind: ModelKind::Planar,
        ..p.clone()
    })
    .unwrap()[0]
        .modes[0]
        .freq_hz;
    (f, worst, galerkin)
}

#[test]
fn a_small_free_vibration_has_the_galerkin_frequency_and_keeps_its_energy() {
    let (f, worst, galerkin) = ring(&exact(24), 1e-3, 6000);
    assert!(
        (f / galerkin - 1.0).abs() < 5e-4,
        "{f} Hz against {galerkin} Hz"
    );
    assert!(worst < 1e-9, "energy moved by {worst:e}");
}

#[test]
fn at_the_benchmarks_discretisation_f1_is_within_a_tenth_of_a_percent() {
    // benches/exact.rs: 10 links, 6 modes, dt = 1 ms and 2 ms. The links
    // lower f1 by 7.4e-4 (docs/exact.md §3), the midpoint rule by
    // (ω₁dt)²/12 more: 4e-5 at 1 ms, 1.7e-4 at 2 ms
    for dt in [1e-3, 2e-3] {
        let (f, _, galerkin) = ring(&exact(10), dt, (12.0 / dt) as usize);
        let w_dt = 2.0 * std::f64::consts::PI * galerkin * dt;
        let expected = -7.41e-4 - w_dt * w_dt / 12.0;
        let err = f / galerkin - 1.0;
        assert!(err.abs() < 1e-3, "dt = {dt} s: f1 off by {err:e}");
        assert!(
            (err - expected).abs() < 3e-5,
            "dt = {dt} s: f1 off by {err:e}, where links and step predict {expected:e}"
        );
    }
}

/// The tip (across, along the axis) over L of the exact beam at rest under
/// a dead tip load at α = PL²/EI, `modes` modes and `links` links.
fn static_tip(alpha: f64, modes: usize, links: usize, axis: usize) -> (f64, f64) {
    let mut p = exact(links);
    p.beam.modes = modes;
    p.beam.damping = Damping::Ratio(0.7);
    let b = &p.beam;
    let ei = [b.ei_x_n_m2, b.ei_y_n_m2][axis];
    let mut force = [0.0; 2];
    force[axis] = alpha * ei / b.length_m.powi(2);
    p.tip_force = Some(TipForce {
        force_n: force,
        from_s: 0.0,
    });
    let l = b.length_m;
    let mut m = BeamModel::new(&p, 2e-3).unwrap();
    settle(&mut m, 2500);
    let t = m.outputs().tip_deflection_m;
    (t[axis] / l, 1.0 + t[2] / l)
}

#[test]
fn a_dead_tip_load_bends_it_as_the_elastica_to_80_percent_of_its_length() {
    // α = 0.3, 1, 3, 10: the tip at 10 %, 30 %, 60 % and 81 % of L
    for alpha in [0.3, 1.0, 3.0, 10.0] {
        let (x, z) = tip_load_elastica(alpha);
        for axis in [0, 1] {
            let (mx, mz) = static_tip(alpha, 6, 24, axis);
            let across = mx / x - 1.0;
            let shortening = (1.0 - mz) / (1.0 - z) - 1.0;
            assert!(
                across.abs() < 5e-3 && shortening.abs() < 5e-3,
                "α {alpha}, axis {axis}: tip {mx:.5} L across and {mz:.5} L along, the elastica's \
                 {x:.5} L and {z:.5} L ({across:+.2e}, shortening {shortening:+.2e})"
            );
        }
    }
    // the classic tabulated value checks the shooting: 0.3017 L at α = 1
    assert!((tip_load_elastica(1.0).0 - 0.3017).abs() < 1e-4);
}

/// The mode-1 slope field θ = c φ₁′(s) whose tip sits `fraction` of L
/// across (∫ sin θ ds = fraction · L), and c.
fn mode1_field(fraction: f64, l: f64) -> f64 {
    let tip = |c: f64| {
        let n = 2000;
        (0..n)
            .map(|i| (c * mode1_slope((i as f64 + 0.5) * l / n as f64, l)).sin() * l / n as f64)
            .sum::<f64>()
            / l
    };
    let (mut lo, mut hi) = (0.0, 1.0 / mode1_slope(l, l) * 2.0);
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if tip(mid) < fraction {
            lo = mid
        } else {
            hi = mid
        }
    }
    0.5 * (lo + hi)
}

/// The exact beam's mean period (s) over `cycles` cycles, released from
/// rest in the field θ = c φ₁′(s).
fn exact_period(p: &ModelParams, c: f64, dt: f64, cycles: usize) -> f64 {
    let l = p.beam.length_m;
    let lib = beamlab_core::model::modes::ClampedFreeMode::new(1)
        .eval(l, l)
        .d1;
    let mut m = BeamModel::new(p, dt).unwrap();
    m.set_galerkin_state(0, &[c * mode1_slope(l, l) / lib], &[]);
    let (mut prev, mut crossings, mut k) = (m.outputs().tip_deflection_m[0], vec![], 0);
    while crossings.len() < cycles + 1 {
        m.step(&HubInput::default()).unwrap();
        k += 1;
        let x = m.outputs().tip_deflection_m[0];
        if prev > 0.0 && x <= 0.0 {
            crossings.push((k as f64 - 1.0 + prev / (prev - x)) * dt);
        }
        prev = x;
    }
    (crossings[cycles] - crossings[0]) / cycles as f64
}

#[test]
fn its_period_against_amplitude_is_the_rigid_link_chains_to_half_its_length() {
    let p = exact(24);
    let b = &p.beam;
    let l = b.length_m;
    let mut shifts = Vec::new();
    for fraction in [0.01, 0.1, 0.3, 0.5] {
        let c = mode1_field(fraction, l);
        let th = |s: f64| c * mode1_slope(s, l);
        let strip = Strip {
            length_m: l,
            rho_kg_m: b.linear_density_kg_m,
            ei_n_m2: b.ei_x_n_m2,
            tip_mass_kg: b.tip_mass_kg,
        };
        let chain = |n: usize, dt: f64| chain_period(n, strip, th, dt, 2);
        // second order in the links: Richardson on 16 and 32
        let reference = (4.0 * chain(32, 8e-5) - chain(16, 3e-4)) / 3.0;
        let period = exact_period(&p, c, 1e-3, 2);
        assert!(
            (period / reference - 1.0).abs() < 5e-4,
            "tip at {fraction} L: period {period:.6} s, the chain's {reference:.6} s"
        );
        shifts.push((period, reference));
    }
    // the shift with amplitude, from the smallest: the chain's within 5 %
    let (p0, r0) = shifts[0];
    for (i, (p, r)) in shifts.iter().enumerate().skip(2) {
        let (ds, dr) = (p / p0 - 1.0, r / r0 - 1.0);
        assert!(
            (ds / dr - 1.0).abs() < 0.05,
            "amplitude {i}: shift {ds:+.3e} against {dr:+.3e}"
        );
    }
}

/// Total energy over `seconds` of free motion from the given coordinates
/// and rates: (the largest relative excursion, the drift: the change of the
/// mean over the last second from the mean over the first, relative).
fn energy_drift(
    p: &ModelParams,
    dt: f64,
    seconds: f64,
    q: [&[f64]; 2],
    v: [&[f64]; 2],
) -> (f64, f64) {
    let mut m = BeamModel::new(p, dt).unwrap();
    m.set_galerkin_state(0, q[0], v[0]);
    m.set_galerkin_state(1, q[1], v[1]);
    let energy = |m: &BeamModel| m.outputs().kinetic_j + m.outputs().potential_j;
    let e0 = energy(&m);
    let steps = (seconds / dt).round() as usize;
    let window = (1.0 / dt).round() as usize;
    let (mut first, mut last, mut worst) = (0.0, 0.0, 0.0f64);
    for k in 0..steps {
        m.step(&HubInput::default()).unwrap();
        let e = energy(&m);
        worst = worst.max((e / e0 - 1.0).abs());
        if k < window {
            first += e / window as f64;
        }
        if k >= steps - window {
            last += e / window as f64;
        }
    }
    (worst, (last - first) / e0)
}

#[test]
fn without_damping_its_energy_does_not_drift_in_10_seconds() {
    let p = exact(24);
    // planar, the tip swinging through 42 % of L, at the sandbox's step
    let (worst, drift) = energy_drift(&p, 1e-3, 10.0, [&[0.1], &[]], [&[], &[]]);
    assert!(
        drift.abs() < 1e-6 && worst < 1e-6,
        "planar: drift {drift:e}, excursion {worst:e}"
    );
    // whirling in 3D (the tip at 39 % of L), twist excited, EI_y = 2 EI_x:
    // the twist's 237 Hz wants dt ≤ 0.5 ms for no drift (at 1 ms, ω·dt = 1.5
    // for it and the mean energy moves by 1e-5 in 10 s)
    let mut q = p.clone();
    q.beam.ei_y_n_m2 *= 2.0;
    let (worst, drift) = energy_drift(&q, 5e-4, 10.0, [&[0.08, 0.01], &[]], [&[], &[0.8, 0.1]]);
    assert!(
        drift.abs() < 1e-6,
        "whirl: drift {drift:e} (excursion {worst:e})"
    );
    // an isotropic rod whirling at the sandbox's step
    let (_, drift) = energy_drift(&p, 1e-3, 10.0, [&[0.08, 0.01], &[]], [&[], &[0.8, 0.1]]);
    assert!(drift.abs() < 1e-6, "isotropic whirl: drift {drift:e}");
}

#[test]
fn an_upright_beam_past_its_critical_length_settles_to_the_heavy_elasticas_shape() {
    // the strip's critical length under its own weight is 1.10 m (ρgL³/EI = 7.837)
    for length in [1.2, 1.3] {
        let mut p = exact(48);
        p.beam.length_m = length;
        p.beam.modes = 10;
        p.beam.damping = Damping::Ratio(0.3);
        p.gravity = Gravity::Upright;
        let (x, z) = heavy_column(p.beam.self_weight_parameter());
        let mut m = BeamModel::new(&p, 2e-3).unwrap();
        // a nudge off the straight, unstable, equilibrium
        m.set_galerkin_state(0, &[0.001 * length], &[]);
        settle(&mut m, 10000);
        let t = m.outputs().tip_deflection_m;
        let (mx, mz) = (t[0] / length, 1.0 + t[2] / length);
        assert!(
            (mx / x - 1.0).abs() < 3e-3 && (mz - z).abs() < 3e-3,
            "L = {length} m: tip at ({mx:.5}, {mz:.5}) L, the heavy elastica's ({x:.5}, {z:.5}) L"
        );
    }
}

/// The scene at `path` (under scenes/) with `edits` (key=value, or -key to
/// remove one).
pub(crate) fn scene(path: &str, edits: &[&str]) -> beamlab_core::scene::Scene {
    use beamlab_core::scene::edit::{Edit, SceneDoc};
    let path = format!("{}/../../scenes/{path}", env!("CARGO_MANIFEST_DIR"));
    let (mut doc, _) = SceneDoc::open(std::path::Path::new(&path)).unwrap();
    let (removed, set): (Vec<&str>, Vec<&str>) = edits.iter().partition(|e| e.starts_with('-'));
    let mut all: Vec<Edit> = removed.iter().map(|k| Edit::remove(&k[1..])).collect();
    all.extend(Edit::from_set_pairs(
        &set.iter().map(|s| s.to_string()).collect::<Vec<_>>(),
    ));
    doc.apply(&all).unwrap()
}

#[test]
fn on_a_moving_hub_at_small_amplitude_it_rings_and_decays_as_the_linear_model() {
    // the seed's move cut to 0.5 mm (the tip swings 0.7 mm, 0.15 % of L),
    // a circle of the round rod and a diagonal move of a strip (EI_y ≠ EI_x,
    // shaped per axis): the exact beam's tip
    // against the linear model's, sample by sample, on 96 links (24 put f1
    // 1.7e-4 low, a phase that grows to 1 % of the swing in 3 s)
    for (path, edits) in [
        ("seed-1d-beam.toml", vec!["motion.to=[0.0005, 0.0]"]),
        (
            "3d-circle-per-axis.toml",
            vec!["motion.radius=0.0004", "model.nonlinear=false"],
        ),
        (
            "3d-rect-strip.toml",
            vec!["motion.to=[0.0004, 0.0003]", "model.nonlinear=false"],
        ),
    ] {
        let run = |kind: &str| {
            let mut e = edits.clone();
            let k = format!("model.kind=\"{kind}\"");
            e.push(&k);
            e.push("model.segments=96");
            beamlab_core::sim::metrics::evaluate(&scene(path, &e)).unwrap()
        };
        let (linear, lm) = run(if path.starts_with("3d") {
            "spatial"
        } else {
            "planar"
        });
        let (exact, em) = run("exact");
        let peak = linear
            .samples
            .iter()
            .map(|s| s.tip_deflection_m[0].hypot(s.tip_deflection_m[1]))
            .fold(0.0, f64::max);
        let worst = linear
            .samples
            .iter()
            .zip(&exact.samples)
            .map(|(a, b)| {
                (a.tip_deflection_m[0] - b.tip_deflection_m[0])
                    .hypot(a.tip_deflection_m[1] - b.tip_deflection_m[1])
            })
            .fold(0.0, f64::max);
        assert!(
            worst < 5e-3 * peak,
            "{path}: the tips part by {worst:e} m of a {peak:e} m swing"
        );
        // the same residual (the swing left after the move), to 0.5 % of the swing
        let (a, b) = (lm.residual_m, em.residual_m);
        assert!(
            (b - a).abs() < 5e-3 * peak,
            "{path}: residual {b:e} m against {a:e} m"
        );
    }
}

#[test]
fn its_implicit_step_follows_an_explicit_rk4_integration_of_the_same_chain() {
    // a whirl (bending both ways, twist excited) and a planar swing at 40 % of
    // L; RK4 at 20 µs (under its stability limit, set by the twist) against
    // the midpoint rule at the sandbox's 1 ms, over half a second
    let mut p = exact(12);
    p.beam.ei_y_n_m2 *= 2.0;
    p.beam.damping = Damping::Ratio(0.01);
    for (q, v) in [([0.08, 0.01], [0.0, 0.8]), ([0.1, 0.0], [0.0, 0.0])] {
        let mut implicit = BeamModel::new(&p, 1e-3).unwrap();
        implicit.set_galerkin_state(0, &[q[0]], &[]);
        implicit.set_galerkin_state(1, &[q[1]], &[v[1]]);
        let mut reference = implicit.exact().unwrap().clone();
        let mut worst = 0.0f64;
        for _ in 0..500 {
            implicit.step(&HubInput::default()).unwrap();
            for _ in 0..50 {
                reference.step_explicit(2e-5, [0.0; 2], [0.0; 2]).unwrap();
            }
            let (a, b) = (
                implicit.exact().unwrap().tip_deflection_m(),
                reference.tip_deflection_m(),
            );
            worst = worst.max((0..3).map(|i| (a[i] - b[i]).abs()).fold(0.0, f64::max));
        }
        let l = p.beam.length_m;
        assert!(worst < 5e-4 * l, "the two integrations part by {worst:e} m");
    }
}

/// The tip across the axis over L at rest under a dead tip load at α on
/// the 4 mm round rod, gravity off, on `model` edits.
fn rod_static(alpha: f64, model: &[&str]) -> f64 {
    let base = scene("3d-round-rod.toml", &[]);
    let b = &base.params.beam;
    let force = alpha * b.ei_x_n_m2 / b.length_m.powi(2);
    let f = format!("disturbance.tip_force=[{force}, 0]");
    let mut edits = vec![
        "model.gravity=\"off\"",
        "beam.damping.ratio=0.6",
        "-motion",
        "motion.kind=\"hold\"",
        "sim.duration=3.0",
        "disturbance.at=0.01",
        &f,
    ];
    edits.extend_from_slice(model);
    let run = beamlab_core::sim::run::run_scene(&scene("3d-round-rod.toml", &edits)).unwrap();
    run.samples.last().unwrap().tip_deflection_m[0] / b.length_m
}

#[test]
fn the_cubic_models_range_is_where_its_error_against_the_exact_beam_passes_2_percent() {
    use beamlab_core::model::range::CUBIC_RANGE_OF_L;
    let cubic = ["model.kind=\"spatial\"", "model.nonlinear=true"];
    let exact = ["model.kind=\"exact\"", "model.nonlinear=false"];
    // the cubic static tip against the exact one, α from 1.0 to 1.4
    let points: Vec<(f64, f64)> = [1.0, 1.1, 1.2, 1.3, 1.4]
        .iter()
        .map(|&a| {
            let e = rod_static(a, &exact);
            (e, rod_static(a, &cubic) / e - 1.0)
        })
        .collect();
    // the error grows with the deflection, and crosses 2 % where the range says
    assert!(points.windows(2).all(|w| w[1].1 > w[0].1), "{points:?}");
    let i = points
        .iter()
        .position(|p| p.1 > 0.02)
        .expect("the error passes 2 %");
    let ((x0, e0), (x1, e1)) = (points[i - 1], points[i]);
    let crossing = x0 + (0.02 - e0) / (e1 - e0) * (x1 - x0);
    assert!(
        (crossing - CUBIC_RANGE_OF_L).abs() < 0.01,
        "the error passes 2 % at {crossing:.4} L; the range says {CUBIC_RANGE_OF_L} L ({points:?})"
    );
}

#[test]
fn what_the_exact_beam_cannot_resolve_is_refused_with_what_to_change() {
    // a 300 mm throw on 4 links (4 modes): more than the links resolve
    let s = scene(
        "large-whip.toml",
        &["motion.to=[0.3, 0.0]", "model.segments=4", "beam.modes=4"],
    );
    let e = beamlab_core::sim::run::run_scene(&s)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("4 links") && e.contains("raise model.segments") && !e.contains("NaN"),
        "{e}"
    );
    // the scene's own refusals name the key and what is allowed
    let refused = |edits: &[&str]| {
        let path = format!(
            "{}/../../scenes/large-whip.toml",
            env!("CARGO_MANIFEST_DIR")
        );
        let set: Vec<String> = edits.iter().map(|e| e.to_string()).collect();
        beamlab_core::scene::load(std::path::Path::new(&path), &set)
            .unwrap_err()
            .to_string()
    };
    let e = refused(&["model.segments=2"]);
    assert!(e.contains("model.segments") && e.contains("4..=400"), "{e}");
    let e = refused(&["model.segments=5"]);
    assert!(
        e.contains("model.segments") && e.contains("at least beam.modes (6)"),
        "{e}"
    );
    let e = refused(&["model.nonlinear=true"]);
    assert!(e.contains("model.nonlinear") && e.contains("exact"), "{e}");
    let e = refused(&["beam.gj=-1.0"]);
    assert!(e.contains("beam.gj"), "{e}");
}

/// A scene's `beam.initial.tip_x` is where the tip starts, on every model:
/// on the exact beam too, whose coordinates are its slope's (read as the
/// linear amplitude, a half-length bend's tip stood 6 % short).
#[test]
fn an_initial_tip_deflection_is_where_the_tip_starts_on_every_model() {
    use beamlab_core::motion::Kinematics;
    use beamlab_core::sim::stepper::initial_model;
    for model in [
        "model.kind=exact",
        "model.kind=planar",
        "model.nonlinear=true",
    ] {
        for tip_m in [0.225, -0.1, 0.004] {
            let kind = if model.ends_with("true") {
                "model.kind=spatial"
            } else {
                model
            };
            let initial = format!("beam.initial.tip_x={tip_m}");
            let s = scene("large-whip.toml", &[kind, model, &initial]);
            let m = initial_model(&s, &Kinematics::default()).unwrap();
            let [x, y, _] = m.outputs().tip_deflection_m;
            assert!(
                (x - tip_m).abs() < 1e-8 && y.abs() < 1e-12,
                "{model}: the tip at ({x}, {y}) m for {tip_m} m"
            );
        }
    }
}
