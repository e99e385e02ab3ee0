//! The exact beam on a force-driven hub (docs/exact.md §2): against the
//! linear force-driven model, controller by controller, at small amplitude,
//! and against two conservation laws at large amplitude, where no linear
//! model holds (the tip past half of L): the energy balance of the hub's
//! work, and a free hub's centre of mass, which nothing moves.

use beamlab_core::model::{BeamModel, Damping, Drive, Gravity, ModelKind, ModelParams};

use super::scene;

/// The seed's beam on a force-driven hub with a PD servo and `controller`
/// (scene keys), moving 0.5 mm (the tip swings 0.19 % of L), on `kind` at
/// the step `dt`, 48 links (f1 3e-5 low: a phase of 0.1 % of the swing in
/// the 2 s).
fn run(kind: &str, dt: f64, controller: &[&str]) -> beamlab_core::sim::run::RunResult {
    let mut e = vec![
        "motion.to=[0.0005, 0.0]",
        "hub.drive=\"force\"",
        "hub.servo={ kp = 2000.0, kd = 80.0 }",
        "model.segments=48",
        "sim.duration=2.0",
        "sim.output_dt=0.001",
    ];
    let k = format!("model.kind=\"{kind}\"");
    let d = format!("sim.dt={dt}");
    e.push(&k);
    e.push(&d);
    e.extend_from_slice(controller);
    beamlab_core::sim::run::run_scene(&scene("seed-1d-beam.toml", &e)).unwrap()
}

/// The largest gap between two runs' tips and hubs, over the linear run's
/// swing of the tip and the 0.5 mm move.
fn gap(
    linear: &beamlab_core::sim::run::RunResult,
    exact: &beamlab_core::sim::run::RunResult,
) -> (f64, f64) {
    let swing = linear
        .samples
        .iter()
        .map(|s| s.tip_deflection_m[0].abs())
        .fold(0.0, f64::max);
    let (mut tip, mut hub) = (0.0f64, 0.0f64);
    for (a, b) in linear.samples.iter().zip(&exact.samples) {
        tip = tip.max((a.tip_deflection_m[0] - b.tip_deflection_m[0]).abs());
        hub = hub.max((a.hub_m[0] - b.hub_m[0]).abs());
    }
    (tip / swing, hub / 5e-4)
}

#[test]
fn every_static_controller_drives_it_as_the_sampled_linear_model_at_small_amplitude() {
    // the exact beam samples its controller at each step (or at
    // hub.control_rate) and holds it; `hub.max_force` (a limit never
    // reached) makes the linear model do the same
    for controller in [
        &[][..],
        &["hub.control_rate=250"][..],
        &["hub.controller={ kind = \"pd+srf\", sensor = \"tip\", gain = 10.0 }"][..],
        &["hub.controller={ kind = \"pd+srf\", sensor = \"root\", gain = 0.5 }"][..],
        &["hub.controller={ kind = \"lqr\" }"][..],
    ] {
        let mut c = controller.to_vec();
        c.push("hub.max_force=1e6");
        let (tip, hub) = gap(&run("planar", 1e-3, &c), &run("exact", 1e-3, &c));
        assert!(
            tip < 5e-3 && hub < 1e-3,
            "{controller:?}: the tips part by {tip:e} of the swing, the hubs by {hub:e} of the move"
        );
    }
}

#[test]
fn a_filter_or_an_observer_converges_to_the_continuous_loop_as_the_step_shrinks() {
    // PPF's filter and the Kalman observer run continuously in the linear
    // model; sampled and held at each step here, they part from it by O(dt)
    for controller in [
        "hub.controller={ kind = \"ppf\", gain = 200.0 }",
        "hub.controller={ kind = \"lqr\", observer = \"kalman\" }",
    ] {
        let linear = run("planar", 1e-3, &[controller]);
        let coarse = gap(&linear, &run("exact", 1e-3, &[controller]));
        let fine = gap(&linear, &run("exact", 2.5e-4, &[controller]));
        // a quarter of the step, a quarter of the gap (first order), tip and
        // hub (measured: PPF 1.8 % of the swing at 1 ms, 0.43 % at 0.25 ms;
        // the observer's faster loop 4.1 % and 0.79 %)
        assert!(
            fine.0 < 0.4 * coarse.0 && fine.1 < 0.4 * coarse.1 && fine.0 < 1e-2,
            "{controller}: the tips part by {:e} of the swing at 1 ms, {:e} at 0.25 ms; \
             the hubs by {:e} and {:e} of the move",
            coarse.0,
            fine.0,
            coarse.1,
            fine.1
        );
    }
}

/// The seed's strip, undamped and weightless, as an exact beam on a free
/// hub with `servo` (N/m, N·s/m), 24 links.
fn free(servo: Option<(f64, f64)>) -> ModelParams {
    let mut p = ModelParams::p0_planar();
    p.kind = ModelKind::Exact;
    p.segments = 24;
    p.gravity = Gravity::Off;
    p.beam.damping = Damping::Ratio(0.0);
    p.hub.drive = Drive::Force {
        servo: servo.map(|(kp, kd)| beamlab_core::model::Servo {
            kp_n_per_m: kp,
            kd_n_s_per_m: kd,
            tip_rate_gain_n_s_per_m: 0.0,
            root_rate_gain_n_s_m: 0.0,
            lqr: None,
            ppf: None,
            observer: None,
        }),
    };
    p
}

#[test]
fn a_free_hub_keeps_the_centre_of_mass_still_while_the_beam_swings_past_half_its_length() {
    // released bent to 57 % of L on a hub that nothing pushes: the hub
    // recoils and the beam swings, the centre of mass stays where it was
    // (measured: 7e-8 m while the hub swings 11 mm)
    let p = free(None);
    let mut m = BeamModel::new(&p, 1e-3).unwrap();
    m.set_galerkin_state(0, &[0.14], &[]);
    let tip0 = m.outputs().tip_deflection_m[0];
    assert!(tip0 > 0.5 * 0.45, "released at {tip0} m");
    let (mass_hub, beam) = (
        p.hub.mass_x_kg,
        p.beam.linear_density_kg_m * p.beam.length_m,
    );
    let centre = |m: &BeamModel| {
        let e = m.exact().unwrap();
        let moment = e.first_moment_kg_m()[0];
        let h = m.outputs().hub_m[0];
        ((mass_hub + beam) * h + moment) / (mass_hub + beam)
    };
    let c0 = centre(&m);
    let (mut worst, mut hub_swing) = (0.0f64, 0.0f64);
    for _ in 0..2000 {
        m.step(&Default::default()).unwrap();
        worst = worst.max((centre(&m) - c0).abs());
        hub_swing = hub_swing.max(m.outputs().hub_m[0].abs());
    }
    // the hub recoils by millimetres; its centre of mass stays to a micrometre
    assert!(hub_swing > 1e-3, "the hub moved {hub_swing} m");
    assert!(worst < 1e-6, "the centre of mass moved {worst:e} m");
}

#[test]
fn on_a_servo_its_energy_is_the_hubs_work_at_large_amplitude() {
    // a 150 mm throw in 0.1 s by the servo: the tip swings to half of L;
    // kinetic and potential energy equal the servo's work on the hub
    // (measured: to 4e-7 of the work)
    let p = free(Some((2000.0, 80.0)));
    let dt = 1e-3;
    let mut m = BeamModel::new(&p, dt).unwrap();
    let mv = beamlab_core::motion::Move {
        from_m: [0.0; 2],
        to_m: [0.15, 0.0],
        start_s: 0.0,
        duration_s: 0.1,
        profile: beamlab_core::motion::Profile::Quintic,
    };
    use beamlab_core::motion::Trajectory;
    let (mut worst, mut peak, mut scale) = (0.0f64, 0.0f64, 0.0f64);
    for k in 1..=1500 {
        m.step(&beamlab_core::sim::stepper::to_input(
            mv.sample(k as f64 * dt),
        ))
        .unwrap();
        let o = m.outputs();
        scale = scale.max(o.work_j.abs()).max(o.kinetic_j);
        worst = worst.max((o.kinetic_j + o.potential_j - o.work_j).abs());
        peak = peak.max(o.tip_deflection_m[0].abs());
    }
    assert!(peak > 0.45 * 0.45, "the tip reached {peak} m");
    assert!(
        worst < 1e-6 * scale,
        "energy and work part by {worst:e} J of {scale:e} J"
    );
}
