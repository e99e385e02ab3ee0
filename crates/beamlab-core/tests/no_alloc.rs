//! The step loop allocates nothing: the model's `step` and
//! `outputs`, and sampling a shaped command, counted by an instrumented global
//! allocator over a thousand steps of every model kind. One test in this file,
//! so no other test thread allocates while it counts.

use beamlab_core::model::{BeamModel, Drive, HubInput, ModelKind, ModelParams, Servo};
use beamlab_core::motion::{Move, Profile, Shaped, Trajectory};
use stats_alloc::{INSTRUMENTED_SYSTEM, Region, StatsAlloc};
use std::alloc::System;

#[global_allocator]
static GLOBAL: &StatsAlloc<System> = &INSTRUMENTED_SYSTEM;

#[test]
fn step_loop_does_not_allocate() {
    let mv: Box<dyn Trajectory> = Box::new(Move {
        from_m: [0.0; 2],
        to_m: [0.05, 0.03],
        start_s: 0.05,
        duration_s: 0.2,
        profile: Profile::Quintic,
    });
    let cmd = Shaped {
        inner: mv,
        impulses: [
            vec![(0.5, 0.0), (0.5, 0.14)],
            vec![(0.5, 0.0), (0.5, 0.004)],
        ],
    };
    let mut cases = Vec::new();
    for (kind, n, nonlinear) in [
        (ModelKind::Planar, 6, false),
        (ModelKind::Spatial, 10, false),
        (ModelKind::Spatial, 10, true),
        // planar first, the Y coordinates and twist joining when the
        // diagonal move starts
        (ModelKind::Exact, 6, false),
    ] {
        let mut p = ModelParams::p0_planar();
        p.kind = kind;
        p.beam.modes = n;
        p.nonlinear = nonlinear;
        cases.push((format!("{kind:?} n={n} nonlinear={nonlinear}"), p));
    }
    let mut knocked = ModelParams::p0_planar();
    knocked.kind = ModelKind::Exact;
    knocked.disturbance = Some(beamlab_core::model::TipImpulse {
        impulse_n_s: [0.0, 0.01],
        at_s: 0.02,
    });
    cases.push(("exact, knocked along Y".into(), knocked));
    let mut force = ModelParams::p0_planar();
    force.hub.drive = Drive::Force {
        servo: Some(Servo {
            kp_n_per_m: 2000.0,
            kd_n_s_per_m: 80.0,
            tip_rate_gain_n_s_per_m: 0.0,
            root_rate_gain_n_s_m: 0.0,
            lqr: None,
            ppf: None,
            observer: None,
        }),
    };
    cases.push(("planar force drive with servo".into(), force.clone()));
    // tip-rate feedback, and a knock at the tip during the run
    force.hub.drive = Drive::Force {
        servo: Some(Servo {
            kp_n_per_m: 2000.0,
            kd_n_s_per_m: 80.0,
            tip_rate_gain_n_s_per_m: 10.0,
            root_rate_gain_n_s_m: 0.0,
            lqr: None,
            ppf: None,
            observer: None,
        }),
    };
    force.disturbance = Some(beamlab_core::model::TipImpulse {
        impulse_n_s: [0.01, 0.0],
        at_s: 0.05,
    });
    cases.push(("planar force drive, pd+srf, knocked".into(), force.clone()));
    // PPF's filter, and LQR on a Kalman observer fed noisy sensors: the
    // controllers' own states and the noise step in the same buffers
    if let Drive::Force { servo: Some(s) } = &mut force.hub.drive {
        s.tip_rate_gain_n_s_per_m = 0.0;
        s.ppf = Some(beamlab_core::model::Ppf {
            freq_hz: 4.6,
            damping_ratio: 0.4,
            gain_n_per_m: 200.0,
        });
    }
    cases.push(("planar force drive, ppf, knocked".into(), force.clone()));
    // feedback-lqr.toml's LQR on a Kalman observer, its sensors' noise on
    let lqg = beamlab_core::scene::load(
        std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/feedback-lqr.toml"
        )),
        &["hub.controller.noise=true".to_string()],
    )
    .unwrap();
    cases.push((
        "planar force drive, lqr on a noisy observer".into(),
        lqg.params,
    ));
    // the exact beam on the same force-driven hubs: its hub coordinates and
    // each controller (the PPF filter, the noisy observer) in its buffers
    let force_cases: Vec<_> = cases
        .iter()
        .filter(|(name, _)| name.starts_with("planar force drive"))
        .cloned()
        .collect();
    for (name, mut p) in force_cases {
        p.kind = ModelKind::Exact;
        p.segments = 12;
        cases.push((name.replace("planar", "exact"), p));
    }
    let dt = 1e-3;
    for (name, p) in cases {
        let mut model = BeamModel::new(&p, dt).unwrap();
        let mut sum = 0.0;
        let region = Region::new(GLOBAL);
        for k in 1..=1000 {
            let s = cmd.sample(k as f64 * dt);
            model
                .step(&HubInput {
                    pos_m: s.pos_m,
                    vel_m_s: s.vel_m_s,
                    acc_m_s2: s.acc_m_s2,
                    force_n: [0.0; 2],
                })
                .unwrap();
            let o = model.outputs();
            sum += o.tip_deflection_m[0] + o.kinetic_j;
        }
        let stats = region.change();
        assert!(sum.is_finite() && sum != 0.0, "{name}: the loop ran");
        assert_eq!(
            stats.allocations, 0,
            "{name}: {} allocations in 1000 steps",
            stats.allocations
        );
        assert_eq!(stats.reallocations, 0, "{name}: reallocations");
    }
}
