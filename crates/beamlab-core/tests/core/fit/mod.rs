//! What the feedback tests fit to a simulated response: the matrix-pencil
//! method, written here and sharing nothing with the model's eigen-solve,
//! and the knock response it is fitted to.

#![allow(dead_code)]

use beamlab_core::model::feedback::Pole;
use beamlab_core::scene::edit::{Edit, SceneDoc};
use nalgebra::{Complex, DMatrix};

/// The continuous poles λ = ln z / Δt of a sum of damped sinusoids sampled
/// at `dt_s`, by the matrix pencil method (order `m`).
pub fn pencil_poles(y: &[f64], dt_s: f64, m: usize) -> Vec<Complex<f64>> {
    let n = y.len();
    let l = n / 3;
    let rows = n - l;
    let h = DMatrix::from_fn(rows, l + 1, |i, j| y[i + j]);
    let svd = h.svd(false, true);
    // the right singular vectors of the m largest values (sorted descending)
    let mut order: Vec<usize> = (0..svd.singular_values.len()).collect();
    order.sort_by(|&a, &b| svd.singular_values[b].total_cmp(&svd.singular_values[a]));
    let vt = svd.v_t.unwrap();
    let v = DMatrix::from_fn(l + 1, m, |i, k| vt[(order[k], i)]);
    let v1 = v.rows(0, l).into_owned();
    let v2 = v.rows(1, l).into_owned();
    // least squares by Householder QR: nalgebra 0.34's `pseudo_inverse` (an
    // SVD of this tall, well-conditioned V₁) now and then returns a wrong
    // inverse, shift residuals of 1e-3 instead of 1e-12, and with them
    // poles 5 % off on data that differs in the eleventh digit
    let qr = v1.qr();
    let a = qr
        .r()
        .solve_upper_triangular(&(qr.q().transpose() * v2))
        .unwrap();
    a.complex_eigenvalues()
        .iter()
        .map(|z| z.ln() / dt_s)
        .collect()
}

/// The fitted pole nearest in frequency to `p` has its frequency within 1 %
/// and its damping ratio within 5 % (the tolerances the controllers are held to).
pub fn assert_rings_at(p: &Pole, fitted: &[Complex<f64>], case: &str) {
    let hz = |l: &Complex<f64>| l.norm() / std::f64::consts::TAU;
    let best = fitted
        .iter()
        .filter(|l| l.im > 0.0)
        .min_by(|a, b| {
            (hz(a) - p.freq_hz)
                .abs()
                .total_cmp(&(hz(b) - p.freq_hz).abs())
        })
        .expect("an oscillating fitted pole");
    let (f, z) = (hz(best), -best.re / best.norm());
    assert!(
        ((f - p.freq_hz) / p.freq_hz).abs() < 0.01,
        "{case}, {}: fitted {f} Hz, pole {} Hz",
        p.label,
        p.freq_hz
    );
    assert!(
        ((z - p.damping_ratio) / p.damping_ratio).abs() < 0.05,
        "{case}, {}: fitted ζ {z}, pole ζ {}",
        p.label,
        p.damping_ratio
    );
}

/// The scene at `path` with `edits`, the hub held where it starts, and its
/// tip deflection (m) sampled every step from `from_s`.
pub fn knock_response_of(
    path: &str,
    edits: &[Edit],
    from_s: f64,
) -> (beamlab_core::scene::Scene, Vec<f64>) {
    let (mut doc, _) = SceneDoc::open(std::path::Path::new(path)).unwrap();
    // the knock alone: the hub held where it starts
    let mut all = vec![Edit::remove("motion"), Edit::set("motion.kind", "\"hold\"")];
    all.extend_from_slice(edits);
    let scene = doc.apply(&all).unwrap();
    let run = beamlab_core::sim::run::run_scene(&scene).unwrap();
    let y = run
        .samples
        .iter()
        .filter(|s| s.t_s >= from_s - 1e-9)
        .map(|s| s.tip_deflection_m[0])
        .collect();
    (scene, y)
}
