//! Plucks in a stream that the sensor could not follow: a hand pluck of a
//! 2.7 Hz ruler at ζ 0.008 so hard that a phone's sensor, which saturates
//! before its converter, clips its first 3.8 s at 60 % of the first peak,
//! noise on the clipped tops too (the stream's form of the file test in
//! `instruments.rs`), after two quiet seconds; 200 samples/s, gravity on
//! the axis, streamed in chunks of 50 ms as a source hands them on.

use beamlab_core::ident::analysis::OutputKind;
use beamlab_core::live::pluck::Plucks;
use beamlab_core::live::{Chunk, Stream};

const F_HZ: f64 = 2.7;
const ZETA: f64 = 0.008;
const RATE_HZ: f64 = 200.0;
const QUIET_S: f64 = 2.0;

/// The stream's samples: quiet, then the pluck, clipped where `clip`.
fn hard_pluck(clip: bool) -> Vec<f64> {
    let w = 2.0 * std::f64::consts::PI * F_HZ;
    let wd = w * (1.0 - ZETA * ZETA).sqrt();
    let a = 10.0;
    let range = if clip { 0.6 * a } else { 2.0 * a };
    let mut noise = beamlab_testkit::noise::Noise::new(23);
    (0..((QUIET_S + 20.0) * RATE_HZ) as usize)
        .map(|k| {
            let t = k as f64 / RATE_HZ - QUIET_S;
            let ring = if t < 0.0 {
                0.0
            } else {
                a * (-ZETA * w * t).exp() * (wd * t).cos()
            };
            9.81 + ring.clamp(-range, range) + 0.02 * noise.normal()
        })
        .collect()
}

/// The plucks found in `samples`, streamed.
fn plucks_of(samples: &[f64]) -> Vec<beamlab_core::live::pluck::Pluck> {
    let stream = Stream {
        about: "a phone".into(),
        channel: "acc_x".into(),
        unit: "m/s²".into(),
        output_kind: OutputKind::Acceleration,
        rate_hz: RATE_HZ,
    };
    let mut plucks = Plucks::new(&stream);
    let mut found = Vec::new();
    for (k, c) in samples.chunks(10).enumerate() {
        found.extend(plucks.push(&Chunk {
            t0_s: k as f64 * 10.0 / RATE_HZ,
            values: c.to_vec(),
        }));
    }
    found.extend(plucks.finish());
    found
}

#[test]
fn a_pluck_that_saturates_the_sensor_is_identified_on_what_follows_its_clipped_stretch() {
    let found = plucks_of(&hard_pluck(true));
    assert_eq!(found.len(), 1, "{found:?}");
    let p = &found[0];
    let said = p.notes.join("\n");
    assert!(said.contains("piled (noisy, not flat)"), "{said}");
    assert!(p.describe().contains(&said), "{}", p.describe());
    let m = &p.modes;
    assert!(
        (m[0].freq_hz / F_HZ - 1.0).abs() < 0.005 && (m[0].damping_ratio / ZETA - 1.0).abs() < 0.2,
        "{m:?}"
    );
    assert!(
        !m.iter().any(|m| (4.0..12.0).contains(&m.freq_hz)),
        "no mode of the clipping's harmonics: {m:?}"
    );
    // within the sensor's range: nothing left out
    let found = plucks_of(&hard_pluck(false));
    assert!(found[0].notes.is_empty(), "{:?}", found[0].notes);
    assert!(
        (found[0].modes[0].damping_ratio / ZETA - 1.0).abs() < 0.2,
        "{found:?}"
    );
}
