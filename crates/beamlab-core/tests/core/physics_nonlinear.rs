//! docs/physics.md §6 tests 12, 14 and 15: the ZV-shaped S-curve, the static cubic
//! model against the elastica, whirl, the planar backbone, energy drift, and the
//! cubic tensors against an independent field-quadrature energy.

use beamlab_core::model::galerkin::{CubicTensors, Galerkin};
use beamlab_core::model::linear_axis::Core;
use beamlab_core::model::nonlinear::{Coupling, CubicTerms, SubState};
use beamlab_core::model::*;
use beamlab_core::motion::{PiecewiseJerk, Shaped, Trajectory};
use nalgebra::{DMatrix, DVector};

const L: f64 = 0.45;
const RHO: f64 = 0.2;
const EI: f64 = 0.332714;

fn input_from(traj: &dyn Trajectory, t: f64) -> HubInput {
    let k = traj.sample(t);
    HubInput {
        pos_m: k.pos_m,
        vel_m_s: k.vel_m_s,
        acc_m_s2: k.acc_m_s2,
        force_n: [0.0; 2],
    }
}

/// Runs a planar model along `traj`; returns the model and the tip series.
fn run(p: &ModelParams, traj: &dyn Trajectory, dt: f64, t_end: f64) -> (BeamModel, Vec<f64>) {
    let mut m = BeamModel::new(p, dt).unwrap();
    m.reset(0.0, input_from(traj, 0.0));
    let steps = (t_end / dt).round() as usize;
    let mut tips = vec![0.0];
    for k in 1..=steps {
        m.step(&input_from(traj, k as f64 * dt)).unwrap();
        tips.push(m.outputs().tip_deflection_m[0]);
    }
    (m, tips)
}

#[test]
fn t12_zv_shaped_scurve() {
    let zeta: f64 = 0.0074608;
    let f1 = 3.564236;
    let mut p = ModelParams::p0_planar();
    p.beam.modes = 10;
    p.beam.damping = Damping::Ratio(zeta);
    let dt = 1e-4;
    let scurve =
        || PiecewiseJerk::symmetric_scurve([0.0, 0.0], [1.0, 0.0], 0.0, 0.05, 0.15, 0.5, 2.0);
    let (_, tips) = run(&p, &scurve(), dt, 2.0);
    let window = |tips: &[f64], from: f64| {
        let k0 = (from / dt).round() as usize;
        let k1 = ((from + 1.0) / dt).round() as usize;
        tips[k0..=k1].iter().fold(0.0f64, |a, b| a.max(b.abs()))
    };
    let unshaped = window(&tips, 1.0);
    assert!(
        (unshaped * 1e3 - 14.507).abs() < 0.005 * 14.507,
        "unshaped residual {} mm",
        unshaped * 1e3
    );
    // the two ZV impulses, written here from docs/shaping.md §2
    let k = (-zeta * std::f64::consts::PI / (1.0 - zeta * zeta).sqrt()).exp();
    let (a1, a2) = (1.0 / (1.0 + k), k / (1.0 + k));
    let t2 = 0.5 / (f1 * (1.0 - zeta * zeta).sqrt());
    assert!((a1 - 0.505860).abs() < 1e-6 && (t2 - 0.140286).abs() < 1e-6);
    let shaped = Shaped {
        inner: scurve(),
        impulses: [vec![(a1, 0.0), (a2, t2)], vec![(1.0, 0.0)]],
    };
    let (m, tips) = run(&p, &shaped, dt, 1.0 + t2 + 1.0);
    let residual = window(&tips, 1.0 + t2);
    let ratio = residual / unshaped;
    assert!(ratio < 0.01, "ZV residual ratio {ratio}");
    let Core::Modal(c) = &m.axes[0].core else {
        panic!("position drive is modal")
    };
    let (w, z) = (c.omega_rad_s[0], c.zeta[0]);
    let wd = w * (1.0 - z * z).sqrt();
    let amp = c.tip_per_mode[0].abs()
        * (c.eta[0].powi(2) + ((c.eta_dot[0] + z * w * c.eta[0]) / wd).powi(2)).sqrt();
    assert!(amp < 1e-6, "mode-1 residual amplitude {amp} m");
}

fn spatial_nl(n: usize, n_nl: usize) -> ModelParams {
    let mut p = ModelParams::p0_planar();
    p.kind = ModelKind::Spatial;
    p.nonlinear = true;
    p.nonlinear_modes = n_nl;
    p.beam.modes = n;
    p.beam.damping = Damping::Ratio(0.0);
    p
}

/// Static tip deflection and foreshortening under a held hub acceleration, by
/// dynamic relaxation of the damped cubic model.
fn static_cubic(accel: f64) -> (f64, f64) {
    let mut p = spatial_nl(6, 6);
    p.beam.damping = Damping::Ratio(0.9);
    let dt = 1e-3;
    let mut m = BeamModel::new(&p, dt).unwrap();
    m.reset(0.0, HubInput::default());
    let ramp = 0.5;
    for k in 1..=4000 {
        let t = k as f64 * dt;
        let s = (t / ramp).min(1.0);
        let a = accel * s * s * (3.0 - 2.0 * s);
        m.step(&HubInput {
            acc_m_s2: [a, 0.0],
            ..Default::default()
        })
        .unwrap();
    }
    let d = m.outputs().tip_deflection_m;
    (d[0], -d[2])
}

#[test]
fn t14_static_cubic_against_elastica() {
    let (tip, fore) = static_cubic(-14.6047);
    let linear = 45.000e-3;
    assert!(
        ((tip - 44.645e-3) / 44.645e-3).abs() < 2e-4,
        "cubic tip {} mm",
        tip * 1e3
    );
    assert!(
        (tip - 44.649e-3).abs() < 0.002e-3,
        "cubic model value {} mm",
        tip * 1e3
    );
    assert!(
        (fore - 2.530e-3).abs() < 0.01e-3,
        "foreshortening {} mm",
        fore * 1e3
    );
    let (half, _) = static_cubic(-14.6047 / 2.0);
    let corr = half / (linear / 2.0) - 1.0;
    assert!(
        ((corr + 1.987e-3) / 1.987e-3).abs() < 0.02,
        "half-load correction {corr}"
    );
}

#[test]
fn t15a_circular_whirl() {
    let p = spatial_nl(1, 1);
    let dt = 2e-5;
    let mut m = BeamModel::new(&p, dt).unwrap();
    m.reset(0.0, HubInput::default());
    let a0 = 0.05 * L;
    let w1 = (EI * (1.87510407f64 / L).powi(4) / RHO).sqrt();
    let ratio = 1.0040808;
    m.set_galerkin_state(0, &[a0], &[0.0]);
    m.set_galerkin_state(1, &[0.0], &[ratio * w1 * a0]);
    let mut q = [0.0];
    let mut qd = [0.0];
    let mut angle_prev: f64 = 0.0;
    let mut unwrapped = 0.0;
    let steps = 30_000; // ≈ 2 periods
    let mut max_dr: f64 = 0.0;
    for _ in 0..steps {
        m.step(&HubInput::default()).unwrap();
        m.axes[0].galerkin_state(&mut q, &mut qd);
        let a = q[0];
        m.axes[1].galerkin_state(&mut q, &mut qd);
        let b = q[0];
        let r = (a * a + b * b).sqrt();
        max_dr = max_dr.max((r - a0).abs() / a0);
        let ang = b.atan2(a);
        let mut d = ang - angle_prev;
        if d < -std::f64::consts::PI {
            d += 2.0 * std::f64::consts::PI;
        }
        unwrapped += d;
        angle_prev = ang;
    }
    let ww = unwrapped / (steps as f64 * dt);
    assert!(
        ((ww / w1) - ratio).abs() < 1e-6 * ratio,
        "ω_w/ω₁ = {}",
        ww / w1
    );
    assert!(max_dr < 1e-7, "radius drift {max_dr}");
}

#[test]
fn t15b_planar_backbone() {
    let p = spatial_nl(1, 1);
    let dt = 1e-4;
    let mut m = BeamModel::new(&p, dt).unwrap();
    m.reset(0.0, HubInput::default());
    m.set_galerkin_state(0, &[0.05 * L], &[0.0]);
    let w1 = (EI * (1.87510407f64 / L).powi(4) / RHO).sqrt();
    let mut crossings = Vec::new();
    let mut prev = 0.05 * L;
    for k in 1..=60_000 {
        m.step(&HubInput::default()).unwrap();
        let a = m.outputs().tip_deflection_m[0];
        if prev > 0.0 && a <= 0.0 {
            let frac = prev / (prev - a);
            crossings.push((k as f64 - 1.0 + frac) * dt);
        }
        prev = a;
    }
    let periods = (crossings.len() - 1) as f64;
    let w = 2.0 * std::f64::consts::PI * periods / (crossings[crossings.len() - 1] - crossings[0]);
    let shift = w / w1 - 1.0;
    assert!(
        ((shift - 1.954e-4) / 1.954e-4).abs() < 0.01,
        "ω/ω₁ − 1 = {shift}"
    );
}

#[test]
fn t15c_energy_drift_n30() {
    let p = spatial_nl(30, 3);
    let dt = 1e-3;
    let mut m = BeamModel::new(&p, dt).unwrap();
    m.reset(0.0, HubInput::default());
    m.set_galerkin_state(0, &[0.1 * L / 2.0], &[0.0]);
    let e0 = {
        let o = m.outputs();
        o.kinetic_j + o.potential_j
    };
    let mut drift: f64 = 0.0;
    for _ in 0..10_000 {
        m.step(&HubInput::default()).unwrap();
        let o = m.outputs();
        drift = drift.max(((o.kinetic_j + o.potential_j) - e0).abs() / e0);
    }
    assert!(drift < 2e-5, "energy drift {drift}");
}

/// Field-quadrature quartic energies, independent of the tensors: composite
/// Simpson with a running cumulative integral for ẇ.
fn field_quartic(g: &Galerkin, ei: f64, s: &SubState, m: usize) -> (f64, f64) {
    let steps = 20_000;
    let h = g.length_m / steps as f64;
    let mut t4 = 0.0;
    let mut v4 = 0.0;
    let mut wdot = 0.0;
    let mut prev_integrand = 0.0;
    let eval = |z: f64| {
        let (mut u1, mut u2, mut v1, mut v2, mut ud1, mut vd1) = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        for i in 0..m {
            let sh = g.modes[i].eval(z, g.length_m);
            u1 += sh.d1 * s.a[i];
            u2 += sh.d2 * s.a[i];
            v1 += sh.d1 * s.b[i];
            v2 += sh.d2 * s.b[i];
            ud1 += sh.d1 * s.a_dot[i];
            vd1 += sh.d1 * s.b_dot[i];
        }
        let x = u1 * u1 + v1 * v1;
        let bend = 0.5 * ei * (u1 * u2 + v1 * v2).powi(2);
        let grav = 0.125 * g.tension_n(z) * x * x;
        (bend + grav, u1 * ud1 + v1 * vd1)
    };
    let mut wdots = vec![0.0; steps + 1];
    let mut vals = vec![0.0; steps + 1];
    for k in 0..=steps {
        let z = k as f64 * h;
        let (v, integrand) = eval(z);
        vals[k] = v;
        if k > 0 {
            // trapezoid with end correction is enough at this resolution? use Simpson on half steps
            let (_, mid) = eval(z - 0.5 * h);
            wdot -= h / 6.0 * (prev_integrand + 4.0 * mid + integrand);
        }
        wdots[k] = wdot;
        prev_integrand = integrand;
    }
    for k in 0..=steps {
        let w = if k == 0 || k == steps {
            1.0
        } else if k % 2 == 1 {
            4.0
        } else {
            2.0
        };
        v4 += w * vals[k];
        t4 += w * 0.5 * g.linear_density_kg_m * wdots[k] * wdots[k];
    }
    v4 *= h / 3.0;
    t4 *= h / 3.0;
    t4 += 0.5 * g.tip_mass_kg * wdots[steps] * wdots[steps];
    (t4, v4)
}

#[test]
fn t15d_tensors_against_field_energy() {
    let m = 2;
    for grav in [Gravity::Hanging, Gravity::Upright] {
        let g = Galerkin::new(L, RHO, 0.02, grav, m);
        let tensors = CubicTensors::new(&g, m);
        let minv = g.mass.clone().try_inverse().unwrap();
        let flat: Vec<f64> = (0..m * m).map(|k| minv[(k / m, k % m)]).collect();
        let terms = CubicTerms::new(tensors, EI, Coupling::Spatial, &flat, &flat);
        let mut s = SubState::default();
        s.a[0] = 0.02;
        s.a[1] = -0.003;
        s.b[0] = 0.011;
        s.b[1] = 0.002;
        s.a_dot[0] = 0.3;
        s.a_dot[1] = -0.9;
        s.b_dot[0] = -0.5;
        s.b_dot[1] = 0.4;
        let (t_field, v_field) = field_quartic(&g, EI, &s, m);
        let (t_tens, v_tens) = (terms.kinetic4_j(&s), terms.potential4_j(&s));
        assert!(
            ((t_tens - t_field) / t_field).abs() < 1e-9,
            "{grav:?}: T₄ {t_tens} vs {t_field}"
        );
        assert!(
            ((v_tens - v_field) / v_field).abs() < 1e-9,
            "{grav:?}: V₄ {v_tens} vs {v_field}"
        );

        // RK4 with a tiny step on the tensor equations conserves the field energy
        let k = g.stiffness(EI);
        let energy = |s: &SubState| {
            let q =
                DVector::from_iterator(2 * m, (0..m).map(|i| s.a[i]).chain((0..m).map(|i| s.b[i])));
            let qd = DVector::from_iterator(
                2 * m,
                (0..m).map(|i| s.a_dot[i]).chain((0..m).map(|i| s.b_dot[i])),
            );
            let mut mm = DMatrix::zeros(2 * m, 2 * m);
            let mut kk = DMatrix::zeros(2 * m, 2 * m);
            mm.view_mut((0, 0), (m, m)).copy_from(&g.mass);
            mm.view_mut((m, m), (m, m)).copy_from(&g.mass);
            kk.view_mut((0, 0), (m, m)).copy_from(&k);
            kk.view_mut((m, m), (m, m)).copy_from(&k);
            let (t4, v4) = field_quartic(&g, EI, s, m);
            0.5 * qd.dot(&(&mm * &qd)) + 0.5 * q.dot(&(&kk * &q)) + t4 + v4
        };
        let accel = |s: &SubState| {
            let qa = DVector::from_iterator(m, (0..m).map(|i| s.a[i]));
            let qb = DVector::from_iterator(m, (0..m).map(|i| s.b[i]));
            let la = &minv * (-(&k * &qa));
            let lb = &minv * (-(&k * &qb));
            let mut acc_a = [0.0; 6];
            let mut acc_b = [0.0; 6];
            for i in 0..m {
                acc_a[i] = la[i];
                acc_b[i] = lb[i];
            }
            let f = terms.forces(s, &acc_a, &acc_b);
            let fa = DVector::from_iterator(m, (0..m).map(|i| f.a[i]));
            let fb = DVector::from_iterator(m, (0..m).map(|i| f.b[i]));
            (&minv * (-(&k * &qa) - fa), &minv * (-(&k * &qb) - fb))
        };
        let deriv = |s: &SubState| {
            let (aa, ab) = accel(s);
            let mut d = SubState::default();
            for i in 0..m {
                d.a[i] = s.a_dot[i];
                d.b[i] = s.b_dot[i];
                d.a_dot[i] = aa[i];
                d.b_dot[i] = ab[i];
            }
            d
        };
        let add = |s: &SubState, d: &SubState, h: f64| {
            let mut o = *s;
            for i in 0..m {
                o.a[i] += h * d.a[i];
                o.b[i] += h * d.b[i];
                o.a_dot[i] += h * d.a_dot[i];
                o.b_dot[i] += h * d.b_dot[i];
            }
            o
        };
        let e0 = energy(&s);
        let h = 2e-5;
        for _ in 0..5000 {
            let k1 = deriv(&s);
            let k2 = deriv(&add(&s, &k1, 0.5 * h));
            let k3 = deriv(&add(&s, &k2, 0.5 * h));
            let k4 = deriv(&add(&s, &k3, h));
            for i in 0..m {
                s.a[i] += h / 6.0 * (k1.a[i] + 2.0 * k2.a[i] + 2.0 * k3.a[i] + k4.a[i]);
                s.b[i] += h / 6.0 * (k1.b[i] + 2.0 * k2.b[i] + 2.0 * k3.b[i] + k4.b[i]);
                s.a_dot[i] +=
                    h / 6.0 * (k1.a_dot[i] + 2.0 * k2.a_dot[i] + 2.0 * k3.a_dot[i] + k4.a_dot[i]);
                s.b_dot[i] +=
                    h / 6.0 * (k1.b_dot[i] + 2.0 * k2.b_dot[i] + 2.0 * k3.b_dot[i] + k4.b_dot[i]);
            }
        }
        let drift = ((energy(&s) - e0) / e0).abs();
        assert!(drift < 1e-9, "{grav:?}: field-energy drift {drift}");
    }
}
