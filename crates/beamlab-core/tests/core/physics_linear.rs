//! docs/physics.md §6 tests 1–11 and 13: modal constants, frequencies, buckling,
//! static and step responses, free decay, energy and momentum, dt-independence,
//! 3D symmetry. Every expected number comes from docs/physics.md.

use beamlab_core::model::frequencies::{free_hub_matrices, natural_modes};
use beamlab_core::model::galerkin::Galerkin;
use beamlab_core::model::modal::{
    critical_gravity_factor, critical_tip_mass_kg, generalized_symmetric_eigen,
};
use beamlab_core::model::modes::ClampedFreeMode;
use beamlab_core::model::*;
use beamlab_core::motion::{PiecewiseJerk, Trajectory};

const RHO: f64 = 0.2;
const L: f64 = 0.45;
const EI: f64 = 0.332714;

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

fn params(n: usize) -> ModelParams {
    let mut p = ModelParams::p0_planar();
    p.beam.modes = n;
    p.beam.damping = Damping::Ratio(0.0);
    p
}

fn freqs(p: &ModelParams) -> Vec<f64> {
    natural_modes(p).unwrap()[0]
        .modes
        .iter()
        .map(|m| m.freq_hz)
        .collect()
}

#[test]
fn t01_modal_constants() {
    let table = [
        (1.87510407, 0.734095514),
        (4.69409113, 1.018467319),
        (7.85475744, 0.999224497),
        (10.99554073, 1.000033553),
        (14.13716839, 0.999998550),
        (17.27875953, 1.000000063),
        (20.42035225, 0.999999997),
    ];
    for (r, &(lam, sig)) in table.iter().enumerate() {
        let m = ClampedFreeMode::new(r + 1);
        assert!((m.lambda - lam).abs() < 1e-8, "λ{}", r + 1);
        assert!((m.sigma - sig).abs() < 1e-8, "σ{}", r + 1);
    }
    let g = Galerkin::new(L, RHO, 0.0, Gravity::Off, 30);
    for (r, m) in g.modes.iter().enumerate() {
        let phi2 = g.quad.integrate_table(&g.shapes[r], |s| s.phi * s.phi);
        assert!((phi2 - L).abs() < 1e-10, "∫φ² mode {}", r + 1);
        let tip = m.eval(L, L).phi;
        assert!((tip - m.tip_value()).abs() < 1e-10, "φ(L) mode {}", r + 1);
        let int = g.quad.integrate_table(&g.shapes[r], |s| s.phi);
        assert!(
            (int - 2.0 * m.sigma / m.beta(L)).abs() < 1e-10,
            "∫φ mode {}",
            r + 1
        );
    }
    let kdiag: Vec<f64> = g.modes.iter().map(|m| EI * m.beta(L).powi(4) * L).collect();
    for i in 0..30 {
        assert!(rel(g.mass[(i, i)], RHO * L) < 1e-10);
        assert!(rel(EI * g.stiffness_per_ei[(i, i)], kdiag[i]) < 1e-10);
        for j in 0..30 {
            if i != j {
                assert!(g.mass[(i, j)].abs() < 1e-10 * RHO * L, "M {i},{j}");
                assert!(
                    (EI * g.stiffness_per_ei[(i, j)]).abs() < 1e-10 * kdiag[i].max(kdiag[j]),
                    "K {i},{j}"
                );
            }
        }
    }
    // Σ Γ² sum rule (test 7)
    let sum: f64 = g.modes.iter().map(|m| m.participation().powi(2)).sum();
    assert!((sum - 0.98649).abs() < 1e-5, "ΣΓ² = {sum}");
    // slope integrals Ĝ = L∫φ'φ'
    let gh = [
        (0, 0, 4.64778),
        (0, 1, -7.37988),
        (0, 2, 3.94152),
        (1, 1, 32.41740),
        (1, 2, -22.35244),
        (2, 2, 77.29889),
    ];
    for (i, j, v) in gh {
        assert!((L * g.slope[(i, j)] - v).abs() < 1e-5, "Ĝ{i}{j}");
    }
}

#[test]
fn t02_clamped_frequencies() {
    for n in [3, 10, 30] {
        let f = freqs(&params(n));
        for (got, want) in f.iter().zip([3.564236, 22.336683, 62.543359]) {
            assert!(rel(*got, want) < 1e-6, "n={n}: {got} vs {want}");
        }
    }
}

#[test]
fn t03_free_hub_frequencies() {
    for n in [5, 10] {
        let mut p = params(n);
        p.hub.drive = Drive::Force { servo: None };
        let m = &natural_modes(&p).unwrap()[0];
        assert!(m.rigid_body_hz.unwrap() < 1e-6);
        for (got, want) in m.modes.iter().zip([3.627717, 22.461066, 62.663837]) {
            assert!(
                rel(got.freq_hz, want) < 1e-6,
                "n={n}: {} vs {want}",
                got.freq_hz
            );
        }
        // the condensed M* = M_qq − EEᵀ/J gives the same values
        let g = Galerkin::new(L, RHO, 0.0, Gravity::Off, n);
        let j = 1.5 + RHO * L;
        let mstar = &g.mass - &g.coupling * g.coupling.transpose() / j;
        let (lam, _) = generalized_symmetric_eigen(&g.stiffness(EI), &mstar).unwrap();
        let f1 = lam[0].sqrt() / (2.0 * std::f64::consts::PI);
        assert!(rel(f1, 3.627717) < 1e-6);
        let (mf, kf) = free_hub_matrices(&g, &g.stiffness(EI), 1.5);
        assert_eq!(mf.nrows(), n + 1);
        assert_eq!(kf[(0, 0)], 0.0);
    }
}

#[test]
fn t04_tip_mass() {
    let mut p = params(10);
    p.beam.tip_mass_kg = 0.05;
    assert!(rel(freqs(&p)[0], 1.971294) < 2e-5);
    let mut p20 = p.clone();
    p20.beam.modes = 20;
    assert!(rel(freqs(&p20)[1], 17.01298) < 2e-4);
    p.hub.drive = Drive::Force { servo: None };
    let f = freqs(&p)[0];
    assert!(rel(f, 2.033622) < 2e-5, "free hub tip mass f1 = {f}");
}

#[test]
fn t05_gravity() {
    let cases = [
        (Gravity::Hanging, Drive::Position, [3.68388, 22.44330]),
        (Gravity::Upright, Drive::Position, [3.44036, 22.22953]),
    ];
    for n in [3, 10] {
        for (grav, drive, want) in cases {
            let mut p = params(n);
            p.gravity = grav;
            p.hub.drive = drive;
            let f = freqs(&p);
            assert!(rel(f[0], want[0]) < 2e-5, "{grav:?} n={n} f1 {}", f[0]);
            assert!(rel(f[1], want[1]) < 2e-5, "{grav:?} n={n} f2 {}", f[1]);
        }
        for (grav, want) in [(Gravity::Hanging, 3.74954), (Gravity::Upright, 3.50160)] {
            let mut p = params(n);
            p.gravity = grav;
            p.hub.drive = Drive::Force { servo: None };
            let m = &natural_modes(&p).unwrap()[0];
            assert!(
                m.rigid_body_hz.unwrap() < 1e-6,
                "rigid mode stays at 0 Hz with gravity"
            );
            assert!(
                rel(m.modes[0].freq_hz, want) < 2e-5,
                "free hub {grav:?} n={n}"
            );
        }
    }
}

#[test]
fn t06_buckling() {
    let g = Galerkin::new(L, RHO, 0.0, Gravity::Upright, 10);
    let load = RHO * 9.81 * L.powi(3) / EI;
    assert!((load - 0.53736).abs() < 1e-4);
    let mu = critical_gravity_factor(&g, EI).unwrap();
    assert!(
        rel(mu * load, 7.8374) < 5e-4,
        "critical ρgL³/EI = {}",
        mu * load
    );
    let mt = critical_tip_mass_kg(&g, EI).unwrap();
    assert!(rel(mt, 0.3864) < 1e-3, "critical tip mass {mt}");
    // the model refuses an upright beam past the limit and names the critical value
    let mut p = params(6);
    p.gravity = Gravity::Upright;
    p.beam.tip_mass_kg = 0.39;
    let err = BeamModel::new(&p, 1e-3).unwrap_err();
    assert!(matches!(err, ModelError::Buckled { .. }), "{err}");
    assert!(err.to_string().contains("critical"));
    p.beam.tip_mass_kg = 0.38;
    assert!(BeamModel::new(&p, 1e-3).is_ok());
}

#[test]
fn t07_constant_acceleration_static_deflection() {
    let exact = -RHO * L.powi(4) / (8.0 * EI);
    assert!((exact * 1e3 + 3.081194).abs() < 1e-6);
    for (n, want_err, tol) in [
        (1, 1.34e-2, 0.005e-2),
        (2, -9.1e-4, 0.05e-4),
        (3, 1.6e-4, 0.05e-4),
    ] {
        let g = Galerkin::new(L, RHO, 0.0, Gravity::Off, n);
        let q = g.stiffness(EI).lu().solve(&(-&g.coupling)).unwrap();
        let tip = g.tip.dot(&q);
        let err = (tip - exact) / exact;
        assert!((err - want_err).abs() < tol, "n={n}: err {err}");
    }
    for n in [5, 10, 30] {
        let g = Galerkin::new(L, RHO, 0.0, Gravity::Off, n);
        let q = g.stiffness(EI).lu().solve(&(-&g.coupling)).unwrap();
        assert!(rel(g.tip.dot(&q), exact) < 2e-5, "n={n}");
    }
}

fn run_constant_accel(n: usize, t_end: f64, steps: usize) -> f64 {
    let p = params(n);
    let dt = t_end / steps as f64;
    let mut m = BeamModel::new(&p, dt).unwrap();
    let input = HubInput {
        acc_m_s2: [1.0, 0.0],
        ..Default::default()
    };
    m.reset(0.0, input);
    for _ in 0..steps {
        m.step(&input).unwrap();
    }
    m.outputs().tip_deflection_m[0]
}

#[test]
fn t08_step_response() {
    for (t, want_mm) in [(0.05, -1.750813), (0.140286, -6.232917), (1.0, -5.932639)] {
        let tip = run_constant_accel(10, t, (t / 1e-3).round() as usize);
        assert!(rel(tip * 1e3, want_mm) < 1e-5, "t={t}: {} mm", tip * 1e3);
    }
}

#[test]
fn t09_free_decay() {
    let mut p = params(5);
    p.beam.damping = Damping::Rayleigh {
        alpha_per_s: 0.0,
        beta_s: 6.662971e-4,
    };
    let dt = 1e-3;
    let mut m = BeamModel::new(&p, dt).unwrap();
    m.reset(0.0, HubInput::default());
    m.set_galerkin_state(0, &[0.005], &[]);
    let mut tips = vec![m.outputs().tip_deflection_m[0]];
    for _ in 0..2000 {
        m.step(&HubInput::default()).unwrap();
        tips.push(m.outputs().tip_deflection_m[0]);
    }
    for (t, want_mm) in [(0.5, 1.77366), (1.0, -7.80827), (2.0, 4.99581)] {
        let got = tips[(t / dt).round() as usize] * 1e3;
        assert!(rel(got, want_mm) < 1e-5, "t={t}: {got} mm");
    }
    // successive positive peaks (parabolic interpolation around the sample maxima)
    let mut peaks = Vec::new();
    for k in 1..tips.len() - 1 {
        if tips[k] > tips[k - 1] && tips[k] >= tips[k + 1] && tips[k] > 0.0 {
            let (a, b, c) = (tips[k - 1], tips[k], tips[k + 1]);
            let d = 0.5 * (a - c) / (a - 2.0 * b + c);
            peaks.push(b - 0.25 * (a - c) * d);
        }
    }
    assert!(peaks.len() >= 5);
    for w in peaks.windows(2) {
        assert!(
            (w[0] / w[1] - 1.04799).abs() < 1e-4,
            "peak ratio {}",
            w[0] / w[1]
        );
    }
}

#[test]
fn t10_energy_and_momentum_force_drive() {
    let mut p = params(10);
    p.beam.damping = Damping::Rayleigh {
        alpha_per_s: 0.0,
        beta_s: 6.662971e-4,
    };
    p.hub.drive = Drive::Force { servo: None };
    let dt = 1e-3;
    let mut m = BeamModel::new(&p, dt).unwrap();
    let on = HubInput {
        force_n: [1.0, 0.0],
        ..Default::default()
    };
    let off = HubInput::default();
    m.reset(0.0, on);
    let j = 1.5 + RHO * L;
    let e = m.galerkin.coupling.clone();
    let n = 10;
    let (mut q, mut qd) = (vec![0.0; n], vec![0.0; n]);
    let mut xc_half = 0.0;
    let mut h_half = 0.0;
    for k in 0..3000 {
        let (start, end) = if k < 500 { (on, on) } else { (off, off) };
        m.step_from(&start, &end).unwrap();
        if k == 499 {
            let o = m.outputs();
            m.axes[0].galerkin_state(&mut q, &mut qd);
            let eq: f64 = (0..n).map(|i| e[i] * q[i]).sum();
            xc_half = o.hub_m[0] + eq / j;
            h_half = o.hub_m[0];
        }
    }
    let o = m.outputs();
    assert!(rel(o.hub_m[0], 0.8647865) < 1e-6, "h = {}", o.hub_m[0]);
    assert!(
        rel(o.hub_vel_m_s[0], 0.3137991) < 1e-6,
        "ḣ = {}",
        o.hub_vel_m_s[0]
    );
    assert!(rel(xc_half, 0.0786164) < 1e-6, "X_c(0.5) = {xc_half}");
    assert!(rel(o.work_j, 0.07864494) < 1e-6, "W = {}", o.work_j);
    assert!(rel(o.work_j, h_half) < 1e-12, "W = h(0.5) for a unit force");
    assert!(
        rel(o.dissipated_j, 1.82537e-5) < 1e-3,
        "D = {}",
        o.dissipated_j
    );
    let balance = (o.kinetic_j + o.potential_j + o.dissipated_j - o.work_j).abs() / o.work_j;
    assert!(balance < 1e-6, "energy balance {balance}");
    m.axes[0].galerkin_state(&mut q, &mut qd);
    let momentum = j * o.hub_vel_m_s[0] + (0..n).map(|i| e[i] * qd[i]).sum::<f64>();
    assert!((momentum - 0.5).abs() < 1e-12, "momentum {momentum}");
}

/// The test-12 S-curve: 0.3 m in 1 s, jerk 0.05 s, A = 2 m/s², coast 0.5 s.
pub fn test12_scurve(start_s: f64) -> PiecewiseJerk {
    PiecewiseJerk::symmetric_scurve([0.0, 0.0], [1.0, 0.0], start_s, 0.05, 0.15, 0.5, 2.0)
}

fn tip_series(p: &ModelParams, traj: &dyn Trajectory, dt: f64, t_end: f64) -> Vec<f64> {
    let mut m = BeamModel::new(p, dt).unwrap();
    let input = |t: f64| {
        let k = traj.sample(t);
        HubInput {
            pos_m: k.pos_m,
            vel_m_s: k.vel_m_s,
            acc_m_s2: k.acc_m_s2,
            force_n: [0.0; 2],
        }
    };
    m.reset(0.0, input(0.0));
    let steps = (t_end / dt).round() as usize;
    let mut out = vec![m.outputs().tip_deflection_m[0]];
    for k in 1..=steps {
        m.step(&input(k as f64 * dt)).unwrap();
        out.push(m.outputs().tip_deflection_m[0]);
    }
    out
}

#[test]
fn t11_dt_independence() {
    let mut p = params(10);
    p.beam.damping = Damping::Ratio(0.0074608);
    let traj = test12_scurve(0.0);
    assert!((traj.distance_m() - 0.3).abs() < 1e-12);
    let coarse = tip_series(&p, &traj, 1e-3, 1.5);
    let fine = tip_series(&p, &traj, 1e-4, 1.5);
    let scale = coarse.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    for (k, c) in coarse.iter().enumerate() {
        let f = fine[k * 10];
        assert!(
            (c - f).abs() < 1e-9 * scale,
            "t={}: {c} vs {f}",
            k as f64 * 1e-3
        );
    }
}

#[test]
fn t13_spatial_symmetry() {
    let mut p = params(6);
    p.kind = ModelKind::Spatial;
    p.beam.damping = Damping::Ratio(0.01);
    let dt = 1e-3;
    // motion along X only: b stays exactly zero
    let x_only = PiecewiseJerk::symmetric_scurve([0.0, 0.0], [1.0, 0.0], 0.0, 0.05, 0.05, 0.1, 2.0);
    let diag = PiecewiseJerk::symmetric_scurve(
        [0.0, 0.0],
        [
            std::f64::consts::FRAC_1_SQRT_2,
            std::f64::consts::FRAC_1_SQRT_2,
        ],
        0.0,
        0.05,
        0.05,
        0.1,
        2.0,
    );
    for (traj, expect_equal) in [(&x_only, false), (&diag, true)] {
        let mut m = BeamModel::new(&p, dt).unwrap();
        m.reset(0.0, HubInput::default());
        for k in 1..=800 {
            let s = traj.sample(k as f64 * dt);
            m.step(&HubInput {
                pos_m: s.pos_m,
                vel_m_s: s.vel_m_s,
                acc_m_s2: s.acc_m_s2,
                force_n: [0.0; 2],
            })
            .unwrap();
            let d = m.outputs().tip_deflection_m;
            if expect_equal {
                assert!(
                    (d[0] - d[1]).abs() <= 1e-14 * d[0].abs().max(1e-9),
                    "a ≡ b at 45°"
                );
            } else {
                assert_eq!(d[1], 0.0, "b ≡ 0 without Y motion");
            }
        }
    }
    // unequal rigidities: f_y scales as √(EI_y/EI_x)
    p.beam.ei_y_n_m2 = 4.0 * p.beam.ei_x_n_m2;
    let modes = natural_modes(&p).unwrap();
    for (mx, my) in modes[0].modes.iter().zip(&modes[1].modes) {
        assert!(rel(my.freq_hz / mx.freq_hz, 2.0) < 1e-12);
    }
}

/// A beam left ringing for minutes: every mode state is a normal float or
/// exactly zero, never subnormal (where arithmetic is many times slower and
/// the cost of a run would grow with its length), and the ringing itself is
/// unchanged while it is above any physical size.
#[test]
fn rung_out_modes_become_zero_not_subnormal() {
    let mut p = params(6);
    p.beam.damping = Damping::Ratio(0.2);
    let dt = 1e-3;
    let mut m = BeamModel::new(&p, dt).unwrap();
    m.reset(0.0, HubInput::default());
    m.set_galerkin_state(0, &[0.005, 0.001, 0.0005], &[]);
    let (mut q, mut qd) = (vec![0.0; 6], vec![0.0; 6]);
    let mut early = 0.0;
    for k in 1..=120_000 {
        m.step(&HubInput::default()).unwrap();
        if k == 500 {
            early = m.outputs().tip_deflection_m[0];
        }
        m.axes[0].galerkin_state(&mut q, &mut qd);
        for v in q.iter().chain(&qd) {
            assert!(
                *v == 0.0 || v.abs() >= f64::MIN_POSITIVE,
                "step {k}: a subnormal state {v:e}"
            );
        }
    }
    // ζ = 0.2 at ≥ 3.56 Hz decays e^-4.5 per second: after 120 s every mode
    // is under 1e-150, so exactly zero
    assert!(q.iter().chain(&qd).all(|v| *v == 0.0), "{q:?} {qd:?}");
    // the early ringing is the exact free decay's (same model, no flush yet)
    let mut fresh = BeamModel::new(&p, dt).unwrap();
    fresh.reset(0.0, HubInput::default());
    fresh.set_galerkin_state(0, &[0.005, 0.001, 0.0005], &[]);
    for _ in 0..500 {
        fresh.step(&HubInput::default()).unwrap();
    }
    assert_eq!(fresh.outputs().tip_deflection_m[0], early);
}
