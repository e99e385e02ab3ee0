//! The Hub panel's root locus: the closed loop's poles as the controller's
//! gain (PPF's, the sensor's rate gain, the servo's kd, or LQR's 1/r) runs
//! from 0 to twice the one in use.

use crate::scene::Scene;

use super::panels::num;

/// Gains of the sweep a pole map draws, from 0 to twice the one in use.
const SWEEP_POINTS: usize = 25;
/// Poles above this are left off the map: the beam's high modes barely move.
const POLE_MAP_MAX_HZ: f64 = 100.0;

/// The root locus of a force-driven hub's loop: the tip-rate (or root
/// strain-rate) gain swept for `pd+srf`, the servo's kd for `pd`, the force
/// weight's inverse for `lqr`; each pole as (Re λ in 1/s, its damped
/// frequency Im λ/2π in Hz). None without a servo.
pub fn pole_map(scene: &Scene) -> Option<crate::ui::PoleMap> {
    use crate::model::Drive;
    use crate::model::feedback::closed_loop_poles_on;
    let Drive::Force { servo: Some(servo) } = scene.params.hub.drive else {
        return None;
    };
    let (swept, scaled): (String, Box<dyn Fn(f64) -> crate::model::Servo>) =
        if let Some(w) = servo.lqr {
            (
                format!(
                    "force weight's inverse 1/r = {} N²",
                    num(1.0 / w.force_per_n2)
                ),
                Box::new(move |k: f64| {
                    let mut s = servo;
                    s.lqr = Some(crate::model::LqrWeights {
                        force_per_n2: w.force_per_n2 / k.max(1e-3),
                        ..w
                    });
                    s
                }),
            )
        } else if let Some(f) = servo.ppf {
            (
                format!("PPF gain {} N/m", num(f.gain_n_per_m)),
                Box::new(move |k: f64| {
                    let mut s = servo;
                    s.ppf = Some(crate::model::Ppf {
                        gain_n_per_m: f.gain_n_per_m * k,
                        ..f
                    });
                    s
                }),
            )
        } else if servo.tip_rate_gain_n_s_per_m != 0.0 || servo.root_rate_gain_n_s_m != 0.0 {
            let what = if servo.root_rate_gain_n_s_m != 0.0 {
                "root strain-rate gain".to_string()
            } else {
                format!("tip-rate gain {} N·s/m", num(servo.tip_rate_gain_n_s_per_m))
            };
            (
                what,
                Box::new(move |k: f64| {
                    let mut s = servo;
                    s.tip_rate_gain_n_s_per_m *= k;
                    s.root_rate_gain_n_s_m *= k;
                    s
                }),
            )
        } else {
            (
                format!("servo kd {} N·s/m", num(servo.kd_n_s_per_m)),
                Box::new(move |k: f64| {
                    let mut s = servo;
                    s.kd_n_s_per_m *= k;
                    s
                }),
            )
        };
    // the gains change, the beam does not: its matrices once, for every point
    let g = scene.galerkin();
    let points = |k: f64| -> Vec<[f64; 2]> {
        let mut p = scene.params.clone();
        p.hub.drive = Drive::Force {
            servo: Some(scaled(k)),
        };
        closed_loop_poles_on(&p, &g)
            .ok()
            .flatten()
            .unwrap_or_default()
            .iter()
            .filter(|q| q.freq_hz <= POLE_MAP_MAX_HZ)
            .map(|q| {
                let z = q.damping_ratio;
                [
                    -z * std::f64::consts::TAU * q.freq_hz,
                    q.freq_hz * (1.0 - z * z).max(0.0).sqrt(),
                ]
            })
            .collect()
    };
    let path = (0..SWEEP_POINTS)
        .flat_map(|i| points(2.0 * i as f64 / (SWEEP_POINTS - 1) as f64))
        .collect();
    Some(crate::ui::PoleMap {
        swept,
        path,
        now: points(1.0),
    })
}
