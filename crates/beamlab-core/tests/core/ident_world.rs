//! Identification on records beamlab did not make. An independent generator
//! (written here, calling nothing in src/model or src/sim) builds measured-
//! style records: a sum of damped modes with chosen f, ζ and amplitudes,
//! released from rest or driven by a hub move, a chirp or a multisine
//! (each mode's equation q̈ + 2ζωq̇ + ω²q = −Γ a_hub integrated by RK4 at a
//! fine step), then spoiled as real records are: Gaussian noise on both
//! channels, a sensor offset and drift, camera jitter on the timestamps,
//! an accelerometer instead of a displacement sensor, an absolute position.
//!
//! For each record: every mode's f within 0.5 % and ζ within 20 % at 1 %
//! noise, exactly the right number of modes, none twice.

use beamlab_core::ident::analysis::{IdentifyOptions, OutputKind, identify};
use beamlab_core::ident::frf::InputKind;

use std::f64::consts::PI;

/// A mode of the made-up beam: natural frequency, damping ratio, and either
/// its initial amplitude (free decay) or its participation Γ (hub motion).
#[derive(Clone, Copy, Debug)]
pub(crate) struct TrueMode {
    pub(crate) f_hz: f64,
    pub(crate) zeta: f64,
    pub(crate) gain: f64,
}

/// Seeded normal samples: Box–Muller on a 64-bit LCG.
pub(crate) struct Noise(pub(crate) u64);

impl Noise {
    pub(crate) fn uniform(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    }
    pub(crate) fn normal(&mut self) -> f64 {
        (-2.0 * self.uniform().ln()).sqrt() * (2.0 * PI * self.uniform()).cos()
    }
}

pub(crate) fn rms(v: &[f64]) -> f64 {
    (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
}

/// The hub: position, velocity, acceleration at t.
pub(crate) type Hub = dyn Fn(f64) -> (f64, f64, f64);

/// A 0 → `d` quintic move over `tm` seconds.
pub(crate) fn quintic(d: f64, tm: f64) -> impl Fn(f64) -> (f64, f64, f64) {
    move |t| {
        let s = (t / tm).clamp(0.0, 1.0);
        let p = d * (10.0 * s.powi(3) - 15.0 * s.powi(4) + 6.0 * s.powi(5));
        if t <= 0.0 || t >= tm {
            return (p, 0.0, 0.0);
        }
        let v = d / tm * (30.0 * s * s - 60.0 * s.powi(3) + 30.0 * s.powi(4));
        let a = d / (tm * tm) * (60.0 * s - 180.0 * s * s + 120.0 * s.powi(3));
        (p, v, a)
    }
}

/// A generated record.
pub(crate) struct Rec {
    pub(crate) t: Vec<f64>,
    pub(crate) hub: Vec<f64>,
    /// Deflection of the measured point relative to the hub.
    pub(crate) defl: Vec<f64>,
    /// Its absolute acceleration.
    pub(crate) acc: Vec<f64>,
}

/// RK4 steps per sample: ω h ≤ 0.05 for the fastest mode (the method's
/// error per period is then ~1e-9).
pub(crate) fn substeps(modes: &[TrueMode], rate: f64) -> usize {
    let wmax = modes.iter().map(|m| 2.0 * PI * m.f_hz).fold(0.0, f64::max);
    ((wmax / rate / 0.05).ceil() as usize).max(1)
}

/// Samples the made-up beam at `rate` for `duration` s. Each mode starts at
/// q = gain (free decay) when `hub` is None, else at rest driven by the hub.
pub(crate) fn generate(modes: &[TrueMode], hub: Option<&Hub>, rate: f64, duration: f64) -> Rec {
    let n = (duration * rate).round() as usize;
    let sub = substeps(modes, rate);
    let h = 1.0 / (rate * sub as f64);
    let mut state: Vec<(f64, f64)> = modes
        .iter()
        .map(|m| {
            if hub.is_none() {
                (m.gain, 0.0)
            } else {
                (0.0, 0.0)
            }
        })
        .collect();
    let acc_of = |t: f64| hub.map_or(0.0, |h| h(t).2);
    let mut rec = Rec {
        t: Vec::with_capacity(n),
        hub: Vec::with_capacity(n),
        defl: Vec::with_capacity(n),
        acc: Vec::with_capacity(n),
    };
    for i in 0..n {
        let t = i as f64 / rate;
        let a_hub = acc_of(t);
        rec.t.push(t);
        rec.hub.push(hub.map_or(0.0, |h| h(t).0));
        let mut y = 0.0;
        let mut ydd = 0.0;
        for (m, (q, qd)) in modes.iter().zip(&state) {
            let w = 2.0 * PI * m.f_hz;
            let force = if hub.is_some() { -m.gain * a_hub } else { 0.0 };
            y += q;
            ydd += force - 2.0 * m.zeta * w * qd - w * w * q;
        }
        rec.defl.push(y);
        rec.acc.push(a_hub + ydd);
        // RK4 over one sample period, in `sub` steps
        for s in 0..sub {
            let ts = t + s as f64 * h;
            for (m, st) in modes.iter().zip(state.iter_mut()) {
                let w = 2.0 * PI * m.f_hz;
                let g = if hub.is_some() { m.gain } else { 0.0 };
                let f = |tt: f64, q: f64, qd: f64| -> (f64, f64) {
                    (qd, -g * acc_of(tt) - 2.0 * m.zeta * w * qd - w * w * q)
                };
                let (q, qd) = *st;
                let k1 = f(ts, q, qd);
                let k2 = f(ts + 0.5 * h, q + 0.5 * h * k1.0, qd + 0.5 * h * k1.1);
                let k3 = f(ts + 0.5 * h, q + 0.5 * h * k2.0, qd + 0.5 * h * k2.1);
                let k4 = f(ts + h, q + h * k3.0, qd + h * k3.1);
                *st = (
                    q + h / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0),
                    qd + h / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1),
                );
            }
        }
    }
    rec
}

/// Adds noise of `level` × the channel's RMS to a channel.
pub(crate) fn noisy(v: &[f64], level: f64, seed: u64) -> Vec<f64> {
    let mut g = Noise(seed);
    let s = level * rms(v);
    v.iter().map(|x| x + s * g.normal()).collect()
}

/// Asserts the identified modes against the truth: count, order, no
/// duplicates, f within `tol_f` and ζ within `tol_z` (relative).
pub(crate) fn check(
    what: &str,
    found: &beamlab_core::ident::analysis::Identification,
    truth: &[TrueMode],
    tol_f: f64,
    tol_z: f64,
) {
    let all: Vec<_> = found.modes.iter().chain(&found.more_modes).collect();
    let summary: Vec<String> = all
        .iter()
        .map(|m| {
            format!(
                "{:.4} Hz ζ {:.5} SNR {:.0} dB [{}]",
                m.freq_hz,
                m.damping_ratio,
                m.snr_db,
                m.methods.join(",")
            )
        })
        .collect();
    eprintln!("{what}: {summary:?}; left out {:?}", found.left_out);
    assert_eq!(
        all.len(),
        truth.len(),
        "{what}: found {summary:?}, expected {truth:?}"
    );
    for (i, (m, t)) in all.iter().zip(truth).enumerate() {
        assert_eq!(m.mode, i + 1, "{what}: mode numbers in order");
        assert!(
            (m.freq_hz / t.f_hz - 1.0).abs() < tol_f,
            "{what}: mode {} at {} Hz, truth {} Hz",
            i + 1,
            m.freq_hz,
            t.f_hz
        );
        assert!(
            (m.damping_ratio / t.zeta - 1.0).abs() < tol_z,
            "{what}: mode {} ζ {}, truth {}",
            i + 1,
            m.damping_ratio,
            t.zeta
        );
        assert!(m.snr_db >= 20.0, "{what}: a reported mode passed the test");
    }
}

/// The generator's deflection twice differentiated (central differences):
/// what an accelerometer on the beam reads of its free decay (m/s²).
pub(crate) fn acceleration(defl: &[f64], rate: f64) -> Vec<f64> {
    defl.windows(3)
        .map(|d| (d[0] - 2.0 * d[1] + d[2]) * rate * rate)
        .collect()
}

/// Identifies a record read from a file (no hub column, its first output
/// as `kind`) and checks it against `truth`: f within 0.5 %, ζ within 20 %.
pub(crate) fn check_record(
    what: &str,
    r: &beamlab_core::ident::record::Record,
    kind: OutputKind,
    truth: &[TrueMode],
) {
    let id = identify(
        &r.t_s,
        None,
        &r.outputs[0].1,
        r.rate_hz,
        &opts(InputKind::Position, kind),
    )
    .unwrap();
    check(what, &id, truth, 0.005, 0.2);
}

pub(crate) fn opts(input_kind: InputKind, output_kind: OutputKind) -> IdentifyOptions {
    IdentifyOptions {
        modes: 8,
        band_hz: None,
        input_kind,
        output_kind,
    }
}

/// The first two modes of a made-up strip: the tip's participation in the
/// hub's acceleration (a uniform cantilever's 1.566 and −0.867).
pub(crate) fn strip() -> Vec<TrueMode> {
    vec![
        TrueMode {
            f_hz: 2.63,
            zeta: 0.008,
            gain: 1.566,
        },
        TrueMode {
            f_hz: 16.46,
            zeta: 0.012,
            gain: -0.867,
        },
    ]
}

#[test]
fn move_then_decay_at_50_100_and_1000_hz() {
    let modes = strip();
    let hub = quintic(0.03, 0.08);
    for rate in [50.0, 100.0, 1000.0] {
        let rec = generate(&modes, Some(&hub), rate, 12.0);
        for (noise, tol_f, tol_z) in [(0.005, 0.005, 0.2), (0.01, 0.005, 0.2), (0.05, 0.01, 0.35)] {
            let seed = (rate as u64) * 100 + (noise * 1000.0) as u64;
            let hub_m = noisy(&rec.hub, noise, seed);
            let defl = noisy(&rec.defl, noise, seed + 1);
            let id = identify(
                &rec.t,
                Some(&hub_m),
                &defl,
                rate,
                &opts(InputKind::Position, OutputKind::Deflection),
            )
            .unwrap_or_else(|e| panic!("{rate} Hz, noise {noise}: {e}"));
            check(
                &format!("move then decay, {rate} Hz, noise {noise}"),
                &id,
                &modes,
                tol_f,
                tol_z,
            );
            // the 80 ms move is seen to end within 20 ms (at 5 % noise the
            // hub's noise band swallows the end of the move)
            if noise <= 0.01 {
                assert!(
                    id.hub_stops_s.is_some_and(|t| (0.06..0.1).contains(&t)),
                    "{rate} Hz: hub stops at {:?}",
                    id.hub_stops_s
                );
            }
        }
    }
}

#[test]
fn move_then_decay_cut_short_still_identifies_mode_1() {
    // the first 6 s of the seed-style record: the decay is still ringing at the end
    let modes = vec![TrueMode {
        f_hz: 5.07,
        zeta: 0.0075,
        gain: 0.01,
    }];
    let hub = quintic(0.03, 0.1);
    let rec = generate(&modes, Some(&hub), 100.0, 6.0);
    let id = identify(
        &rec.t,
        Some(&noisy(&rec.hub, 0.01, 5)),
        &noisy(&rec.defl, 0.01, 6),
        100.0,
        &opts(InputKind::Position, OutputKind::Deflection),
    )
    .unwrap();
    check("6 s of move then decay", &id, &modes, 0.005, 0.2);
}

#[test]
fn hub_at_rest_decays_with_one_to_three_modes() {
    let rate = 100.0;
    // the third above 0.4 × Nyquist (20 Hz): at 0.76 × Nyquist
    let all = [
        TrueMode {
            f_hz: 4.1,
            zeta: 0.009,
            gain: 0.02,
        },
        TrueMode {
            f_hz: 25.0,
            zeta: 0.015,
            gain: 0.004,
        },
        TrueMode {
            f_hz: 38.0,
            zeta: 0.01,
            gain: 0.002,
        },
    ];
    let sets: Vec<&[TrueMode]> = vec![&all[..1], &all[..2], &all[..]];
    for modes in &sets {
        let rec = generate(modes, None, rate, 15.0);
        let y = noisy(&rec.defl, 0.01, modes.len() as u64);
        let id = identify(
            &rec.t,
            None,
            &y,
            rate,
            &opts(InputKind::Position, OutputKind::Deflection),
        )
        .unwrap();
        check(
            &format!("{} mode decay", modes.len()),
            &id,
            modes,
            0.005,
            0.2,
        );
        // the decrement confirms mode 1
        assert!(id.modes[0].methods.contains(&"log-decrement"));
    }
}

#[test]
fn decay_with_offset_and_drift() {
    let modes = strip();
    let rec = generate(&modes, None, 200.0, 12.0);
    let y: Vec<f64> = noisy(&rec.defl, 0.01, 9)
        .iter()
        .zip(&rec.t)
        .map(|(v, t)| v + 0.004 + 0.0008 * t)
        .collect();
    // a hub column that only holds its offset: at rest
    let hub = vec![0.12; y.len()];
    let id = identify(
        &rec.t,
        Some(&hub),
        &y,
        200.0,
        &opts(InputKind::Position, OutputKind::Deflection),
    )
    .unwrap();
    check("decay with offset and drift", &id, &modes, 0.005, 0.2);
}

#[test]
fn chirp_then_hold() {
    let modes = strip();
    let rate = 100.0;
    // linear chirp 0.5–30 Hz over 40 s with a quintic taper, then 15 s at rest
    let chirp = |t: f64| -> (f64, f64, f64) {
        let (t1, f0, f1, amp) = (40.0, 0.5, 30.0, 0.002);
        if !(0.0..t1).contains(&t) {
            return (0.0, 0.0, 0.0);
        }
        let k = (f1 - f0) / t1;
        let phase = 2.0 * PI * (f0 * t + 0.5 * k * t * t);
        let s = (t / 2.0).min((t1 - t) / 2.0).min(1.0);
        let taper = 10.0 * s.powi(3) - 15.0 * s.powi(4) + 6.0 * s.powi(5);
        let w = 2.0 * PI * (f0 + k * t);
        // acceleration of the carrier; the taper's own derivatives are small
        (
            amp * taper * phase.sin(),
            0.0,
            -amp * taper * w * w * phase.sin(),
        )
    };
    let rec = generate(&modes, Some(&chirp), rate, 55.0);
    let hub: Vec<f64> = rec.t.iter().map(|&t| chirp(t).2).collect();
    let id = identify(
        &rec.t,
        Some(&noisy(&hub, 0.01, 11)),
        &noisy(&rec.defl, 0.01, 12),
        rate,
        &opts(InputKind::Acceleration, OutputKind::Deflection),
    )
    .unwrap();
    check("chirp then hold", &id, &modes, 0.005, 0.2);
    assert!(id.modes[0].methods.contains(&"modal-fit"));
    // --modes 1 is the fundamental
    let one = identify(
        &rec.t,
        Some(&hub),
        &rec.defl,
        rate,
        &IdentifyOptions {
            modes: 1,
            input_kind: InputKind::Acceleration,
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(one.modes.len(), 1);
    assert!(
        (one.modes[0].freq_hz / 2.63 - 1.0).abs() < 0.005,
        "{:?}",
        one.modes
    );
}

/// A multisine that runs to the record's end: the record neither starts in
/// steady state nor ends at rest, so its response carries the ringing the
/// record cut off beside every mode (once read as a broad mode at 2.78 Hz).
#[test]
fn multisine_to_the_end() {
    let modes = strip();
    let rate = 100.0;
    // multisine 0.5–20 Hz every 0.02 Hz (finer than mode 1's half-power
    // width), Schroeder phases, each line's amplitude rising with its
    // frequency (as an experimenter weights it to reach mode 2, 40 dB
    // weaker per unit acceleration), to the record's end; tabulated on the
    // RK4 half-step grid by rotating each line's phasor
    // five whole periods of the 50 s multisine, as an experimenter records it
    let duration = 250.0;
    let half_step = 0.5 / (rate * substeps(&modes, rate) as f64);
    let lines: Vec<(f64, f64)> = (25..=1000)
        .map(|k| (0.02 * k as f64, -PI * (k * (k - 1)) as f64 / 976.0))
        .collect();
    let steps = (duration / half_step).ceil() as usize + 4;
    let mut table = vec![0.0; steps];
    for &(f, p) in &lines {
        let (mut c, mut s) = (p.cos(), p.sin());
        let (dc, ds) = (
            (2.0 * PI * f * half_step).cos(),
            (2.0 * PI * f * half_step).sin(),
        );
        for v in table.iter_mut() {
            *v += f * c;
            let nc = c * dc - s * ds;
            s = c * ds + s * dc;
            c = nc;
        }
    }
    let amp = 0.5 / (lines.len() as f64).sqrt();
    let ms = move |t: f64| -> (f64, f64, f64) {
        let i = ((t / half_step).round() as usize).min(steps - 1);
        (0.0, 0.0, amp * (t / 1.0).min(1.0) * table[i])
    };
    let rec = generate(&modes, Some(&ms), rate, duration);
    let hub: Vec<f64> = rec.t.iter().map(|&t| ms(t).2).collect();
    let id = identify(
        &rec.t,
        Some(&noisy(&hub, 0.01, 13)),
        &noisy(&rec.defl, 0.01, 14),
        rate,
        &opts(InputKind::Acceleration, OutputKind::Deflection),
    )
    .unwrap();
    assert!(
        id.frf.as_ref().is_some_and(|f| f.averaged),
        "Welch for a persistent input"
    );
    check("multisine", &id, &modes, 0.005, 0.2);
}

#[test]
fn white_noise_and_a_constant_are_refused() {
    let mut g = Noise(21);
    let t: Vec<f64> = (0..4000).map(|i| i as f64 / 100.0).collect();
    let y: Vec<f64> = t.iter().map(|_| 0.001 * g.normal()).collect();
    let hub: Vec<f64> = t.iter().map(|_| 0.001 * g.normal()).collect();
    for input in [None, Some(hub.as_slice())] {
        let e = identify(&t, input, &y, 100.0, &IdentifyOptions::default()).unwrap_err();
        assert!(e.to_string().starts_with("no oscillation found"), "{e}");
    }
    let c = vec![0.25; t.len()];
    let e = identify(&t, None, &c, 100.0, &IdentifyOptions::default()).unwrap_err();
    assert!(e.to_string().contains("no oscillation found"), "{e}");
    assert!(e.to_string().contains("constant"), "{e}");
}

#[test]
fn accelerometer_and_absolute_outputs() {
    let modes = strip();
    let hub = quintic(0.03, 0.08);
    let rate = 200.0;
    let rec = generate(&modes, Some(&hub), rate, 12.0);
    // an accelerometer on the beam: absolute acceleration, in m/s²
    let acc = noisy(&rec.acc, 0.01, 31);
    let id = identify(
        &rec.t,
        Some(&noisy(&rec.hub, 0.01, 32)),
        &acc,
        rate,
        &opts(InputKind::Position, OutputKind::Acceleration),
    )
    .unwrap();
    check("accelerometer", &id, &modes, 0.005, 0.2);
    // a camera on the tip: its absolute position
    let abs: Vec<f64> = rec.defl.iter().zip(&rec.hub).map(|(d, h)| d + h).collect();
    let id = identify(
        &rec.t,
        Some(&rec.hub),
        &noisy(&abs, 0.01, 33),
        rate,
        &opts(InputKind::Position, OutputKind::Absolute),
    )
    .unwrap();
    check("absolute", &id, &modes, 0.005, 0.2);
}
