//! Trajectories: rest-to-rest boundary conditions, limits never exceeded,
//! position / velocity / acceleration consistent by finite differences, the
//! shortest times the limits allow, paths through their points, and the
//! errors for impossible requests.

use beamlab_core::motion::*;

const H: f64 = 1e-5;

fn speed(k: &Kinematics) -> f64 {
    k.vel_m_s[0].hypot(k.vel_m_s[1])
}
fn accel(k: &Kinematics) -> f64 {
    k.acc_m_s2[0].hypot(k.acc_m_s2[1])
}

/// Samples every `dt` from before the start to after the end.
fn times(tr: &dyn Trajectory, dt: f64) -> Vec<f64> {
    let end = tr.end_time_s() + 0.2;
    (0..((end + 0.2) / dt) as usize)
        .map(|i| -0.2 + i as f64 * dt)
        .collect()
}

/// Central differences of position match velocity, and of velocity match
/// acceleration, to 1e-6 of the peak values (away from acceleration jumps).
fn assert_consistent(name: &str, tr: &dyn Trajectory) {
    let ts = times(tr, 1e-3);
    let vmax = ts
        .iter()
        .map(|&t| speed(&tr.sample(t)))
        .fold(0.0, f64::max)
        .max(1e-12);
    let amax = ts
        .iter()
        .map(|&t| accel(&tr.sample(t)))
        .fold(0.0, f64::max)
        .max(1e-12);
    let bps = tr.breakpoints_s();
    for &t in &ts {
        if bps.iter().any(|b| (b - t).abs() < 2.0 * H) {
            continue;
        }
        let (p, m, c) = (tr.sample(t + H), tr.sample(t - H), tr.sample(t));
        for i in 0..2 {
            let v_fd = (p.pos_m[i] - m.pos_m[i]) / (2.0 * H);
            let a_fd = (p.vel_m_s[i] - m.vel_m_s[i]) / (2.0 * H);
            assert!(
                (v_fd - c.vel_m_s[i]).abs() <= 1e-6 * vmax,
                "{name}: t={t} axis {i}: velocity {} vs finite difference {v_fd}",
                c.vel_m_s[i]
            );
            assert!(
                (a_fd - c.acc_m_s2[i]).abs() <= 1e-6 * amax,
                "{name}: t={t} axis {i}: acceleration {} vs finite difference {a_fd}",
                c.acc_m_s2[i]
            );
        }
    }
}

/// At rest at `from` before the start and at `to` after the end.
fn assert_rest_to_rest(name: &str, tr: &dyn Trajectory, from: [f64; 2], to: [f64; 2]) {
    for (t, at) in [
        (-0.1, from),
        (0.0, from),
        (tr.end_time_s() + 1e-9, to),
        (tr.end_time_s() + 5.0, to),
    ] {
        let k = tr.sample(t);
        assert!(
            speed(&k) < 1e-9 && accel(&k) < 1e-6,
            "{name}: not at rest at t={t}: {k:?}"
        );
        assert!(
            (k.pos_m[0] - at[0]).abs() < 1e-9 && (k.pos_m[1] - at[1]).abs() < 1e-9,
            "{name}: at t={t} {:?} vs {at:?}",
            k.pos_m
        );
    }
}

/// |v|, |a| (and the finite-difference jerk) never above the limits by more than 1e-9 relative.
fn assert_within(name: &str, tr: &dyn Trajectory, l: Limits) {
    let dt = 1e-4;
    let ts = times(tr, dt);
    let mut prev: Option<Kinematics> = None;
    let bps = tr.breakpoints_s();
    for &t in &ts {
        let k = tr.sample(t);
        if let Some(v) = l.velocity {
            assert!(
                speed(&k) <= v * (1.0 + 1e-9),
                "{name}: |v| {} > {v} at t={t}",
                speed(&k)
            );
        }
        if let Some(a) = l.acceleration {
            assert!(
                accel(&k) <= a * (1.0 + 1e-9),
                "{name}: |a| {} > {a} at t={t}",
                accel(&k)
            );
        }
        if let (Some(j), Some(p)) = (l.jerk, prev)
            && !bps.iter().any(|b| *b > t - dt && *b < t)
        {
            let jerk = (k.acc_m_s2[0] - p.acc_m_s2[0]).hypot(k.acc_m_s2[1] - p.acc_m_s2[1]) / dt;
            assert!(
                jerk <= j * (1.0 + 1e-6),
                "{name}: jerk {jerk} > {j} at t={t}"
            );
        }
        prev = Some(k);
    }
}

fn limits(v: f64, a: f64, j: Option<f64>) -> Limits {
    Limits {
        velocity: Some(v),
        acceleration: Some(a),
        jerk: j,
    }
}

#[test]
fn moves_of_every_profile() {
    let (from, to) = ([0.01, -0.02], [0.06, 0.01]);
    let l = limits(0.5, 5.0, Some(100.0));
    for profile in [
        MoveProfile::Quintic,
        MoveProfile::Cycloidal,
        MoveProfile::Trapezoid,
        MoveProfile::Scurve,
    ] {
        // by duration alone, by the limits alone, and both
        let by_time = plan_move(from, to, 0.1, Some(0.2), profile, Limits::default()).unwrap();
        let lim = if profile == MoveProfile::Trapezoid {
            Limits { jerk: None, ..l }
        } else {
            l
        };
        let by_limits = plan_move(from, to, 0.1, None, profile, lim).unwrap();
        let both = plan_move(
            from,
            to,
            0.1,
            Some(by_limits.end_time_s() - 0.1 + 0.05),
            profile,
            lim,
        )
        .unwrap();
        for (how, tr) in [
            ("duration", &by_time),
            ("limits", &by_limits),
            ("both", &both),
        ] {
            let name = format!("{} by {how}", profile.name());
            assert_rest_to_rest(&name, tr.as_ref(), from, to);
            assert_consistent(&name, tr.as_ref());
            if how != "duration" {
                assert_within(&name, tr.as_ref(), lim);
            }
        }
        assert!(
            (by_time.end_time_s() - 0.3).abs() < 1e-12,
            "{}",
            profile.name()
        );
        assert!((both.end_time_s() - by_limits.end_time_s() - 0.05).abs() < 1e-9);
    }
}

/// A move of `d` along X from rest at t = 0, planned as `profile` under `limits`.
fn along_x(
    d: f64,
    duration_s: Option<f64>,
    profile: MoveProfile,
    limits: Limits,
) -> Result<Box<dyn beamlab_core::motion::Trajectory>, beamlab_core::motion::MotionError> {
    plan_move([0.0; 2], [d, 0.0], 0.0, duration_s, profile, limits)
}

#[test]
fn shortest_times_under_limits() {
    let d = 0.1;
    let v_only = Limits {
        velocity: Some(0.5),
        ..Default::default()
    };
    // trapezoid reaching v: T = v/a + D/v
    let t = along_x(d, None, MoveProfile::Trapezoid, limits(0.5, 5.0, None)).unwrap();
    assert!(
        (t.end_time_s() - (0.5 / 5.0 + d / 0.5)).abs() < 1e-12,
        "{}",
        t.end_time_s()
    );
    // trapezoid not reaching v: T = 2 √(D/a)
    let t = along_x(d, None, MoveProfile::Trapezoid, limits(5.0, 5.0, None)).unwrap();
    assert!((t.end_time_s() - 2.0 * (d / 5.0f64).sqrt()).abs() < 1e-9);
    // S-curve with all three limits active: 2(a/j + v/a) + (D − v(a/j + v/a))/v = 0.35 s
    let s = along_x(d, None, MoveProfile::Scurve, limits(0.5, 5.0, Some(100.0))).unwrap();
    assert!((s.end_time_s() - 0.35).abs() < 1e-12, "{}", s.end_time_s());
    // quintic: peak velocity 1.875 D/T binds
    let q = along_x(d, None, MoveProfile::Quintic, v_only).unwrap();
    assert!((q.end_time_s() - 1.875 * d / 0.5).abs() < 1e-12);
    // too short a duration: the error names the shortest
    let e = along_x(
        d,
        Some(0.3),
        MoveProfile::Scurve,
        limits(0.5, 5.0, Some(100.0)),
    )
    .unwrap_err();
    assert_eq!(e.field, beamlab_core::motion::MotionField::Duration);
    assert!(e.allowed.contains("0.350000"), "{e}");
    let e = along_x(d, Some(0.1), MoveProfile::Quintic, v_only).unwrap_err();
    assert!(e.allowed.contains("0.375000"), "{e}");
}

#[test]
fn impossible_moves_are_errors() {
    let e = plan_move(
        [0.0; 2],
        [0.0; 2],
        0.0,
        Some(0.1),
        MoveProfile::Quintic,
        Limits::default(),
    )
    .unwrap_err();
    assert_eq!(e.field, beamlab_core::motion::MotionField::To);
    let e = plan_move(
        [0.0; 2],
        [0.1, 0.0],
        0.0,
        None,
        MoveProfile::Scurve,
        Limits {
            velocity: Some(1.0),
            ..Default::default()
        },
    )
    .unwrap_err();
    assert_eq!(e.field, beamlab_core::motion::MotionField::MaxAcceleration);
    assert!(check_limit(beamlab_core::motion::MotionField::MaxVelocity, Some(0.0)).is_err());
    assert!(check_limit(beamlab_core::motion::MotionField::MaxVelocity, Some(-1.0)).is_err());
    assert!(
        check_limit(
            beamlab_core::motion::MotionField::MaxVelocity,
            Some(f64::NAN)
        )
        .is_err()
    );
    let l = limits(0.5, 5.0, None);
    for pts in [vec![[0.0, 0.0]], vec![[0.0, 0.0], [0.0, 0.0]], vec![]] {
        let e = Path::through(&pts, 0.0, l, Corner::Stop).unwrap_err();
        assert_eq!(e.field, beamlab_core::motion::MotionField::Points);
        assert!(Path::drawn(&pts, 0.0, l).is_err());
    }
    assert_eq!(
        Path::through(
            &[[0.0, 0.0], [1.0, 0.0]],
            0.0,
            Limits::default(),
            Corner::Stop
        )
        .unwrap_err()
        .field,
        beamlab_core::motion::MotionField::MaxVelocity
    );
    assert!(Path::through(&[[0.0, 0.0], [1.0, 0.0]], 0.0, l, Corner::Blend(-0.1)).is_err());
}

fn distance_to_samples(p: [f64; 2], tr: &dyn Trajectory) -> f64 {
    times(tr, 2e-4)
        .iter()
        .map(|&t| {
            let q = tr.sample(t).pos_m;
            (p[0] - q[0]).hypot(p[1] - q[1])
        })
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn paths_stop_or_blend_at_corners() {
    let pts = [
        [0.0, 0.0],
        [0.1, 0.0],
        [0.1, 0.05],
        [0.0, 0.08],
        [0.0, 0.08],
        [0.05, 0.08],
    ];
    let l = limits(0.4, 4.0, None);
    let stop = Path::through(&pts, 0.2, l, Corner::Stop).unwrap();
    assert_rest_to_rest("path stop", &stop, pts[0], pts[5]);
    assert_consistent("path stop", &stop);
    assert_within("path stop", &stop, l);
    for p in pts {
        assert!(
            distance_to_samples(p, &stop) < 1e-6,
            "stop path misses {p:?}"
        );
    }
    let lj = limits(0.4, 4.0, Some(80.0));
    let scurves = Path::through(&pts, 0.2, lj, Corner::Stop).unwrap();
    assert_within("path stop with jerk", &scurves, lj);
    let blend = Path::through(&pts, 0.2, l, Corner::Blend(0.01)).unwrap();
    assert_rest_to_rest("path blend", &blend, pts[0], pts[5]);
    assert_consistent("path blend", &blend);
    assert_within("path blend", &blend, l);
    assert!(blend.end_time_s() < stop.end_time_s(), "blending is faster");
    // a right-angle corner blended with radius r passes r(√2 − 1) from the waypoint
    let d = distance_to_samples(pts[1], &blend);
    assert!(
        (d - 0.01 * (2f64.sqrt() - 1.0)).abs() < 1e-4,
        "corner distance {d}"
    );
    // a blended path is shorter than the polyline
    assert!(blend.length_m() < stop.length_m());
}

#[test]
fn drawn_path_follows_the_drawing() {
    // a hand-drawn arc: uneven spacing, repeated points
    let mut pts = Vec::new();
    for i in 0..300 {
        let u = (i as f64 / 299.0).powf(1.3);
        let th = 2.5 * u;
        pts.push([0.06 * th.cos(), 0.04 * th.sin()]);
        if i % 17 == 0 {
            pts.push(*pts.last().unwrap());
        }
    }
    let l = limits(0.3, 3.0, None);
    let tr = Path::drawn(&pts, 0.1, l).unwrap();
    assert_rest_to_rest("drawn", &tr, pts[0], *pts.last().unwrap());
    assert_consistent("drawn", &tr);
    assert_within("drawn", &tr, l);
    // stated tolerance: within 0.1 mm of every drawn point
    let worst = pts
        .iter()
        .step_by(5)
        .map(|p| distance_to_samples(*p, &tr))
        .fold(0.0, f64::max);
    assert!(worst < 1e-4, "drawn path misses a point by {worst} m");
}

#[test]
fn circle_and_figure_eight() {
    let c = Curve::new(
        [0.01, 0.02],
        CurveShape::Circle { radius_m: 0.05 },
        1.0,
        2.0,
        0.1,
    )
    .unwrap();
    let start = [0.06, 0.02];
    assert_rest_to_rest("circle", &c, start, start);
    assert_consistent("circle", &c);
    for t in times(&c, 1e-3) {
        let p = c.sample(t).pos_m;
        assert!(((p[0] - 0.01).hypot(p[1] - 0.02) - 0.05).abs() < 1e-12);
    }
    // at full pace the speed is 2πr per lap time
    let mid = c.sample(0.1 + 1.0);
    assert!((speed(&mid) - 2.0 * std::f64::consts::PI * 0.05).abs() < 1e-9);
    let f = Curve::new(
        [0.0, 0.0],
        CurveShape::Figure8 {
            size_m: [0.1, 0.04],
        },
        2.0,
        1.0,
        0.0,
    )
    .unwrap();
    assert_rest_to_rest("figure8", &f, [0.0, 0.0], [0.0, 0.0]);
    assert_consistent("figure8", &f);
    let ts = times(&f, 1e-3);
    let max_x = ts
        .iter()
        .map(|&t| f.sample(t).pos_m[0].abs())
        .fold(0.0, f64::max);
    let max_y = ts
        .iter()
        .map(|&t| f.sample(t).pos_m[1].abs())
        .fold(0.0, f64::max);
    assert!(
        (max_x - 0.05).abs() < 1e-6 && (max_y - 0.02).abs() < 1e-6,
        "{max_x} {max_y}"
    );
    assert!(
        Curve::new(
            [0.0; 2],
            CurveShape::Circle { radius_m: 0.0 },
            1.0,
            1.0,
            0.0
        )
        .is_err()
    );
    assert!(
        Curve::new(
            [0.0; 2],
            CurveShape::Circle { radius_m: 0.1 },
            1.0,
            0.0,
            0.0
        )
        .is_err()
    );
}

#[test]
fn excitation_signals() {
    for sweep in [Sweep::Linear, Sweep::Exponential] {
        let ch = Excitation::new(
            [0.0, 0.0],
            0,
            0.002,
            0.5,
            10.0,
            Signal::Chirp {
                f0_hz: 0.5,
                f1_hz: 30.0,
                sweep,
            },
        )
        .unwrap();
        assert_rest_to_rest("chirp", &ch, [0.0; 2], [0.0; 2]);
        assert_consistent("chirp", &ch);
        let ts = times(&ch, 1e-4);
        assert!(
            ts.iter()
                .all(|&t| ch.sample(t).pos_m[0].abs() <= 0.002 + 1e-15
                    && ch.sample(t).pos_m[1] == 0.0)
        );
        // zero crossings ≈ 2 ∫ f dt over the untapered middle
        let crossings = ts
            .windows(2)
            .filter(|w| {
                (w[0] > 1.6 && w[1] < 9.4)
                    && ch.sample(w[0]).pos_m[0].signum() != ch.sample(w[1]).pos_m[0].signum()
            })
            .count() as f64;
        let integral = match sweep {
            Sweep::Linear => {
                let f = |t: f64| 0.5 * t + 29.5 * t * t / 20.0;
                f(8.9) - f(1.1)
            }
            Sweep::Exponential => {
                let k = 60f64.ln();
                let f = |t: f64| 0.5 * 10.0 * ((k * t / 10.0).exp() - 1.0) / k;
                f(8.9) - f(1.1)
            }
        };
        assert!(
            (crossings - 2.0 * integral).abs() <= 2.0,
            "{sweep:?}: {crossings} crossings vs {}",
            2.0 * integral
        );
    }
    let ms = Excitation::new(
        [0.01, 0.0],
        1,
        0.003,
        0.0,
        8.0,
        Signal::Multisine {
            freqs_hz: vec![1.0, 3.5, 22.0],
        },
    )
    .unwrap();
    assert_rest_to_rest("multisine", &ms, [0.01, 0.0], [0.01, 0.0]);
    assert_consistent("multisine", &ms);
    // refused: zero amplitude, no frequencies, an exponential sweep from 0 Hz
    let refused = |amplitude_m: f64, signal: Signal| {
        Excitation::new([0.0; 2], 0, amplitude_m, 0.0, 1.0, signal).is_err()
    };
    assert!(refused(
        0.0,
        Signal::Multisine {
            freqs_hz: vec![1.0]
        }
    ));
    assert!(refused(0.001, Signal::Multisine { freqs_hz: vec![] }));
    assert!(refused(
        0.001,
        Signal::Chirp {
            f0_hz: 0.0,
            f1_hz: 10.0,
            sweep: Sweep::Exponential
        }
    ));
}

#[test]
fn shaping_a_path_keeps_it_exact() {
    let pts = [[0.0, 0.0], [0.1, 0.0], [0.1, 0.05]];
    let path: Box<dyn Trajectory> =
        Box::new(Path::through(&pts, 0.1, limits(0.4, 4.0, None), Corner::Blend(0.01)).unwrap());
    let shaped = Shaped {
        inner: path,
        impulses: [
            vec![(0.5, 0.0), (0.5, 0.14)],
            vec![(0.25, 0.0), (0.5, 0.004), (0.25, 0.008)],
        ],
    };
    assert_rest_to_rest("shaped path", &shaped, pts[0], pts[2]);
    assert_consistent("shaped path", &shaped);
}
