//! Controllers with states of their own: positive position
//! feedback's filter and LQR's Kalman observer. Their poles against the
//! simulated knock response (fitted by the matrix pencil of `fit`), the
//! observer's Riccati equation, the separation of its poles, its error's
//! decay against e^{(A − LC)t} computed here, the noise it is fed against
//! the error covariance computed here, and a controller designed on a beam
//! that is not the true one.

use beamlab_core::model::controller::sensors;
use beamlab_core::model::feedback::{LoopMatrices, closed_loop_poles, direction_loop};
use beamlab_core::model::galerkin::Galerkin;
use beamlab_core::model::{BeamModel, BeamSensor, HubInput, ModelParams};
use beamlab_core::scene::Scene;
use beamlab_core::scene::edit::{Edit, SceneDoc};
use nalgebra::{Complex, DMatrix, DVector};

use crate::fit;
use fit::{assert_rings_at, knock_response_of, pencil_poles};

fn scene(path: &str, edits: &[Edit]) -> Scene {
    let (mut doc, _) = SceneDoc::open(std::path::Path::new(path)).unwrap();
    doc.apply(edits).unwrap()
}

/// The x direction's loop and its plant without feedback.
fn x_loop(p: &ModelParams) -> (LoopMatrices, LoopMatrices) {
    direction_loop(p, &Galerkin::of(p), "x").unwrap().unwrap()
}

fn mode(p: &ModelParams, label: &str) -> beamlab_core::model::feedback::Pole {
    closed_loop_poles(p)
        .unwrap()
        .unwrap()
        .into_iter()
        .find(|q| q.label == label)
        .unwrap_or_else(|| panic!("no {label} pole"))
}

#[test]
fn ppf_damps_mode_1_and_the_knock_rings_at_its_poles() {
    let ppf = scene(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/feedback-ppf.toml"
        ),
        &[],
    );
    let pd = scene(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/feedback-ppf.toml"
        ),
        &[
            Edit::set("hub.controller.kind", "\"pd\""),
            Edit::remove("hub.controller.gain"),
            Edit::remove("hub.controller.freq"),
            Edit::remove("hub.controller.damping"),
        ],
    );
    let (z_pd, z_ppf) = (
        mode(&pd.params, "mode 1").damping_ratio,
        mode(&ppf.params, "mode 1").damping_ratio,
    );
    // the scene says 0.0127 under PD, 0.21 under PPF
    assert!((z_pd - 0.0127).abs() < 5e-5, "PD ζ₁ {z_pd}");
    assert!((z_ppf - 0.21).abs() < 0.005, "PPF ζ₁ {z_ppf}");
    // the knock rings at the loop's poles, the filter's among them: 16
    // poles (6 modes, the hub, the filter)
    let edits = [
        Edit::set("disturbance.at", "0.1"),
        Edit::set("sim.duration", "1.7"),
    ];
    let (s, y) = knock_response_of(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/feedback-ppf.toml"
        ),
        &edits,
        0.4,
    );
    let fitted = pencil_poles(&y[..1200], s.dt_s, 16);
    let want = closed_loop_poles(&s.params).unwrap().unwrap();
    let checked: Vec<_> = want
        .iter()
        .filter(|p| p.label != "hub" && p.freq_hz < 100.0)
        .collect();
    assert!(checked.iter().any(|p| p.label == "filter"));
    for p in checked {
        assert_rings_at(p, &fitted, "PPF");
    }
}

#[test]
fn ppf_rolls_off_where_rate_feedback_spills_over() {
    // at twice its gain every higher mode keeps at least the beam's own
    // damping (tip-rate feedback at twice its gain pushes mode 3 unstable:
    // tests/feedback.rs); at four times, mode 1 itself goes unstable
    let at = |g: &str| {
        closed_loop_poles(
            &scene(
                concat!(
                    env!("CARGO_MANIFEST_DIR"),
                    "/../../scenes/feedback-ppf.toml"
                ),
                &[Edit::set("hub.controller.gain", g)],
            )
            .params,
        )
        .unwrap()
        .unwrap()
    };
    for p in at("400")
        .iter()
        .filter(|p| p.label.starts_with("mode") && p.label != "mode 1")
    {
        assert!(
            p.damping_ratio >= 0.0075,
            "{} ζ {}",
            p.label,
            p.damping_ratio
        );
    }
    let unstable: Vec<_> = at("800").into_iter().filter(|p| p.unstable()).collect();
    assert_eq!(unstable.len(), 1, "{unstable:?}");
    assert_eq!(unstable[0].label, "mode 1");
}

/// feedback-lqr.toml's plant, sensors and observer design (x direction).
struct Lqg {
    scene: Scene,
    a: DMatrix<f64>,
    b: DVector<f64>,
    c: DMatrix<f64>,
    looped: LoopMatrices,
}

/// feedback-lqr.toml with `edits`, without its scheduled knock (the tests
/// here step the model themselves).
fn lqg(edits: &[Edit]) -> Lqg {
    let mut all = vec![Edit::remove("disturbance")];
    all.extend_from_slice(edits);
    let scene = scene(
        concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../scenes/feedback-lqr.toml"
        ),
        &all,
    );
    let (looped, plant) = x_loop(&scene.params);
    let (a, b) =
        beamlab_core::model::feedback::first_order(&plant.mass, &plant.damping, &plant.stiffness)
            .unwrap();
    let c = sensors(&Galerkin::of(&scene.params), BeamSensor::Tip);
    Lqg {
        scene,
        a,
        b,
        c,
        looped,
    }
}

#[test]
fn the_kalman_gain_solves_its_riccati_equation_and_its_poles_separate() {
    let s = lqg(&[]);
    let kf = s.looped.kalman.as_ref().expect("an observer");
    let (p, w, v, l) = (&kf.covariance, &kf.process, &kf.measurement, &kf.gain);
    // A P + P Aᵀ − P Cᵀ V⁻¹ C P + W = 0, written out here
    let vinv = v.clone().try_inverse().unwrap();
    let terms = [
        &s.a * p,
        p * s.a.transpose(),
        p * s.c.transpose() * &vinv * &s.c * p,
        w.clone(),
    ];
    let residual = (&terms[0] + &terms[1] - &terms[2] + &terms[3]).norm()
        / terms.iter().map(|t| t.norm()).sum::<f64>();
    assert!(residual < 1e-9, "filter Riccati residual {residual}");
    assert!(
        p.clone()
            .symmetric_eigen()
            .eigenvalues
            .iter()
            .all(|e| *e > 0.0)
    );
    let l_want = p * s.c.transpose() * &vinv;
    assert!((&l_want - l).norm() < 1e-9 * l.norm());
    // the separation principle: the closed loop's poles are the regulator's
    // eig(A − BKᵀ) and the observer's eig(A − LC), each to 1e-6
    let k = &s.looped.lqr.as_ref().unwrap().gain;
    let loop_poles = closed_loop_poles(&s.scene.params).unwrap().unwrap();
    let near = |lam: Complex<f64>, label: Option<&str>| {
        let f = lam.norm() / std::f64::consts::TAU;
        let z = -lam.re / lam.norm();
        loop_poles.iter().any(|q| {
            (q.freq_hz - f).abs() < 1e-6 * f
                && (q.damping_ratio - z).abs() < 1e-6
                && label.is_none_or(|l| q.label == l)
        })
    };
    let regulator = &s.a - &s.b * k.transpose();
    let observer = &s.a - l * &s.c;
    for lam in regulator
        .complex_eigenvalues()
        .iter()
        .filter(|l| l.im >= 0.0)
    {
        assert!(near(*lam, None), "regulator pole {lam}");
    }
    for lam in observer
        .complex_eigenvalues()
        .iter()
        .filter(|l| l.im >= 0.0)
    {
        assert!(near(*lam, Some("observer")), "observer pole {lam}");
    }
}

/// x = [h, q, ḣ, q̇] of the x direction and the observer's estimate of it.
fn state_and_estimate(m: &BeamModel) -> (DVector<f64>, DVector<f64>) {
    let axis = &m.axes[0];
    let n = axis.n();
    let (mut q, mut qd) = (vec![0.0; n], vec![0.0; n]);
    axis.galerkin_state(&mut q, &mut qd);
    let (h, hd) = axis.hub();
    let mut x = DVector::zeros(2 * n + 2);
    x[0] = h;
    x[n + 1] = hd;
    for i in 0..n {
        x[1 + i] = q[i];
        x[n + 2 + i] = qd[i];
    }
    (x, DVector::from_column_slice(&axis.controller_state()))
}

#[test]
fn the_observers_error_decays_at_its_designed_rate() {
    let s = lqg(&[]);
    let l = &s.looped.kalman.as_ref().unwrap().gain;
    let error_dynamics = &s.a - l * &s.c;
    let dt = s.scene.dt_s;
    let mut m = BeamModel::new(&s.scene.params, dt).unwrap();
    let hold = HubInput::default();
    m.reset(0.0, hold);
    // at rest the estimate is exact; the knock is what it does not see
    let (x, xh) = state_and_estimate(&m);
    assert!((&x - &xh).norm() < 1e-15);
    m.apply_tip_impulse([0.02, 0.0]);
    let (x0, xh0) = state_and_estimate(&m);
    let e0 = &x0 - &xh0;
    assert!(e0.norm() > 1e-3);
    let mut hub_error = Vec::new();
    for k in 1..=1500 {
        m.step(&hold).unwrap();
        let (x, xh) = state_and_estimate(&m);
        let e = &x - &xh;
        if k % 100 == 0 {
            // e(t) = e^{(A − LC)t} e(0): the hub force, known to both, drops out
            let want = (&error_dynamics * (k as f64 * dt)).exp() * &e0;
            assert!(
                (&e - &want).norm() < 1e-6 * e0.norm(),
                "t = {} s: |e − e^(A−LC)t e0| = {}",
                k as f64 * dt,
                (&e - &want).norm()
            );
        }
        hub_error.push(e[0]);
    }
    // and fitted, the hub estimate's error decays at the observer's slowest
    // pole (its designed rate), in frequency to 1 % and damping to 5 %
    let fitted = pencil_poles(&hub_error[50..1250], dt, 14);
    let slowest = closed_loop_poles(&s.scene.params)
        .unwrap()
        .unwrap()
        .into_iter()
        .filter(|p| p.label == "observer")
        .min_by(|a, b| (a.freq_hz * a.damping_ratio).total_cmp(&(b.freq_hz * b.damping_ratio)))
        .unwrap();
    assert_rings_at(&slowest, &fitted, "observer error");
}

/// P = Σ Φᵏ Q Φᵏᵀ by doubling: the steady covariance of e_{k+1} = Φ e_k + w_k,
/// cov w = Q.
fn discrete_lyapunov(phi: &DMatrix<f64>, q: &DMatrix<f64>) -> DMatrix<f64> {
    let (mut p, mut f) = (q.clone(), phi.clone());
    for _ in 0..40 {
        p = &p + &f * &p * f.transpose();
        f = &f * &f;
    }
    p
}

#[test]
fn sensor_noise_repeats_by_seed_and_spreads_the_estimate_as_predicted() {
    let noisy = [Edit::set("hub.controller.noise", "true")];
    let s = lqg(&noisy);
    let o = match s.scene.params.hub.drive {
        beamlab_core::model::Drive::Force { servo: Some(sv) } => sv.observer.unwrap(),
        _ => unreachable!(),
    };
    let dt = s.scene.dt_s;
    let run = |params: &ModelParams, steps: usize| {
        let mut m = BeamModel::new(params, dt).unwrap();
        m.reset(0.0, HubInput::default());
        let mut errors = Vec::with_capacity(steps);
        for _ in 0..steps {
            m.step(&HubInput::default()).unwrap();
            let (x, xh) = state_and_estimate(&m);
            errors.push(x - xh);
        }
        errors
    };
    // a seed repeats exactly; another seed differs
    let a = run(&s.scene.params, 200);
    assert_eq!(a, run(&s.scene.params, 200));
    let other = lqg(&[noisy[0].clone(), Edit::set("hub.controller.seed", "7")]);
    assert_ne!(a, run(&other.scene.params, 200));
    // the error obeys e_{k+1} = Φ e_k − Γ ν_k with Φ = e^{(A − LC)dt},
    // Γ = ∫₀^dt e^{(A − LC)s} ds L and ν_k the held noise, of covariance
    // diag(density²)/dt: its steady covariance, against 60 s of the run
    let l = &s.looped.kalman.as_ref().unwrap().gain;
    let f = &s.a - l * &s.c;
    let nx = f.nrows();
    let mut block = DMatrix::zeros(nx + 2, nx + 2);
    block.view_mut((0, 0), (nx, nx)).copy_from(&(&f * dt));
    block.view_mut((0, nx), (nx, 2)).copy_from(&(l * dt));
    let e = block.exp();
    let phi = e.view((0, 0), (nx, nx)).into_owned();
    let gamma = e.view((0, nx), (nx, 2)).into_owned();
    let nu = DMatrix::from_diagonal(&DVector::from_column_slice(&[
        o.hub_noise_m_per_rt_hz.powi(2) / dt,
        o.sensor_noise_per_rt_hz.powi(2) / dt,
    ]));
    let want = discrete_lyapunov(&phi, &(&gamma * nu * gamma.transpose()));
    let errors = run(&s.scene.params, 61_000);
    let tail = &errors[1000..];
    let tip = s.c.row(1).transpose();
    for (what, pick, var) in [
        (
            "hub",
            DVector::from_fn(nx, |i, _| if i == 0 { 1.0 } else { 0.0 }),
            want[(0, 0)],
        ),
        ("tip", tip.clone(), (tip.transpose() * &want * &tip)[(0, 0)]),
    ] {
        let got = tail.iter().map(|e| pick.dot(e).powi(2)).sum::<f64>() / tail.len() as f64;
        assert!(
            (got / var - 1.0).abs() < 0.2,
            "{what} estimate's error variance {got:e}, predicted {var:e}"
        );
    }
}

#[test]
fn a_controller_designed_on_the_nominal_beam_acts_on_the_true_one() {
    // the true beam 15 % stiffer in frequency than the one LQR and its
    // observer are designed on
    let wrong = lqg(&[Edit::set("beam.freq_error", "0.15")]);
    let nominal = x_loop(&wrong.scene.design_params()).0;
    let honest = x_loop(&{
        let mut p = wrong.scene.params.clone();
        p.design_beam = None;
        p
    })
    .0;
    let gain = |l: &LoopMatrices| l.lqr.as_ref().unwrap().gain.clone();
    assert!((gain(&wrong.looped) - gain(&nominal)).norm() < 1e-9 * gain(&nominal).norm());
    assert!((gain(&honest) - gain(&nominal)).norm() > 1e-2 * gain(&nominal).norm());
    let f = |l: &LoopMatrices| l.dynamics.as_ref().unwrap().f.clone();
    assert!((f(&wrong.looped) - f(&nominal)).norm() < 1e-9 * f(&nominal).norm());
    // with the model wrong the observer's poles no longer separate: the loop
    // is not the nominal loop's, yet LQG still holds this beam
    let poles = closed_loop_poles(&wrong.scene.params).unwrap().unwrap();
    assert!(poles.iter().all(|p| !p.unstable()));
    let nominal_poles = closed_loop_poles(&wrong.scene.design_params())
        .unwrap()
        .unwrap();
    let shift = poles
        .iter()
        .zip(&nominal_poles)
        .map(|(a, b)| (a.freq_hz / b.freq_hz - 1.0).abs())
        .fold(0.0, f64::max);
    assert!(shift > 0.05, "largest pole shift {shift}");
}

#[test]
fn lqgs_margins_are_where_the_eigenvalues_reach_the_axis_and_are_smaller_than_lqrs() {
    use beamlab_core::model::margins::loop_margins;
    let s = lqg(&[]);
    let m = loop_margins(&s.scene.params).unwrap().unwrap().remove(0);
    // scale the force the plant receives (not what the observer is told it
    // commanded: the loop is broken at the plant input) by each gain margin:
    // a pole reaches the axis at the margin's frequency
    let d = s.looped.dynamics.as_ref().unwrap();
    for (db, at) in [
        (m.gain_up_db.unwrap(), m.gain_up_at_hz.unwrap()),
        (m.gain_down_db.unwrap(), m.gain_down_at_hz.unwrap()),
    ] {
        let k = 10f64.powf(db / 20.0);
        let nx = s.a.nrows();
        let mut a = DMatrix::zeros(2 * nx, 2 * nx);
        a.view_mut((0, 0), (nx, nx)).copy_from(&s.a);
        a.view_mut((0, nx), (nx, nx))
            .copy_from(&(-(&s.b * d.gain.transpose()) * k));
        a.view_mut((nx, 0), (nx, nx)).copy_from(&d.g);
        a.view_mut((nx, nx), (nx, nx))
            .copy_from(&(&d.f - &d.h * d.gain.transpose()));
        let on_axis = a
            .complex_eigenvalues()
            .iter()
            .copied()
            .min_by(|p, q| p.re.abs().total_cmp(&q.re.abs()))
            .unwrap();
        assert!(
            on_axis.re.abs() < 1e-5 * on_axis.norm(),
            "{db} dB: {on_axis}"
        );
        let f = on_axis.im.abs() / std::f64::consts::TAU;
        assert!(
            (f - at).abs() < 1e-4 * at,
            "{db} dB: pole at {f} Hz, margin at {at} Hz"
        );
    }
    // Doyle (1978): LQR's margins (≥ 60°, gains may grow without end) do not
    // survive the observer
    assert!(m.gain_up_db.is_some());
    let full = loop_margins(
        &scene(
            concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../scenes/feedback-lqr.toml"
            ),
            &[
                Edit::set("hub.controller.observer", "\"none\""),
                Edit::remove("hub.controller.sensor"),
            ],
        )
        .params,
    )
    .unwrap()
    .unwrap()
    .remove(0);
    assert!(m.phase_deg.unwrap() < full.phase_deg.unwrap());
}

#[test]
fn the_scene_refuses_what_the_controllers_do_not_model() {
    for (path, set, says) in [
        (
            concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../scenes/feedback-ppf.toml"
            ),
            "hub.controller.observer=\"kalman\"",
            "kind = \"lqr\"",
        ),
        (
            concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../scenes/feedback-ppf.toml"
            ),
            "hub.controller.sensor=\"root\"",
            "PPF reads the tip",
        ),
        (
            concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../scenes/feedback-ppf.toml"
            ),
            "hub.controller.freq=-3",
            "filter frequency",
        ),
        (
            concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../scenes/feedback-ppf.toml"
            ),
            "hub.max_force=10",
            "not modelled",
        ),
        (
            concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../scenes/feedback-srf.toml"
            ),
            "hub.controller.freq=4",
            "only with kind = \"ppf\"",
        ),
        (
            concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../scenes/feedback-lqr.toml"
            ),
            "hub.controller.observer=\"luenberger\"",
            "\"kalman\"",
        ),
        (
            concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../scenes/feedback-lqr.toml"
            ),
            "hub.controller.hub_noise=0",
            "density > 0",
        ),
        (
            concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../scenes/feedback-lqr.toml"
            ),
            "hub.control_rate=100",
            "not modelled",
        ),
    ] {
        let (doc, _) = SceneDoc::open(std::path::Path::new(path)).unwrap();
        let e = doc
            .clone()
            .apply(&Edit::from_set_pairs(&[set.to_string()]))
            .unwrap_err()
            .to_string();
        assert!(e.contains(says), "{path} {set}: {e}");
        assert!(e.contains("hub."), "{set}: {e} names no key");
    }
}

#[test]
fn the_feedback_scenes_settle_the_knock_as_their_descriptions_say() {
    // after the knock at 1.5 s, the last time |w(L)| exceeds 5 % of its
    // peak since the knock
    for (path, says_s) in [
        (
            concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../scenes/feedback-srf.toml"
            ),
            1.8,
        ),
        (
            concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../scenes/feedback-ppf.toml"
            ),
            1.0,
        ),
        (
            concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../scenes/feedback-lqr.toml"
            ),
            0.7,
        ),
    ] {
        let s = scene(path, &[]);
        let at = s.params.disturbance.unwrap().at_s;
        let run = beamlab_core::sim::run::run_scene(&s).unwrap();
        let after: Vec<_> = run.samples.iter().filter(|p| p.t_s >= at).collect();
        let peak = after
            .iter()
            .map(|p| p.tip_deflection_m[0].abs())
            .fold(0.0, f64::max);
        let last = after
            .iter()
            .rposition(|p| p.tip_deflection_m[0].abs() > 0.05 * peak)
            .unwrap();
        let settles = after[last + 1].t_s - at;
        assert!(s.description.contains(&format!("{says_s:.1} s")), "{path}");
        assert!(
            settles <= says_s + 0.05 && settles > says_s - 0.15,
            "{path}: settles {settles} s after the knock, the scene says {says_s} s"
        );
    }
}
