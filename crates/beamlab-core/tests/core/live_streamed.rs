//! What a live source streamed, read as `beamlab live` reads it (each
//! chunk handed to the pluck finder, each notice kept, a pluck still
//! ringing at the end identified on what arrived), and a source's refusal
//! in words: what the sources' tests (`live_phyphox`, `live_serial`,
//! `live_klipper`) assert on.

use std::time::Duration;

use beamlab_core::live::pluck::{Pluck, Plucks};
use beamlab_core::live::{Event, OpenWith, Source, open};

/// What a source streamed.
pub struct Streamed {
    /// The plucks found, in order.
    pub plucks: Vec<Pluck>,
    /// Its notices, a line each.
    pub said: String,
    /// How it ended, if it did before `most`.
    pub ended: Option<String>,
    /// The samples streamed.
    pub samples: usize,
}

/// Reads `source` until it ends, or `most` samples have arrived.
pub fn read(source: &mut dyn Source, most: Option<usize>) -> Streamed {
    let mut plucks = Plucks::new(source.stream());
    let (mut found, mut notices, mut samples, mut ended) = (Vec::new(), Vec::new(), 0, None);
    while most.is_none_or(|m| samples < m) {
        match source.poll(Duration::from_millis(100)).unwrap() {
            Event::Samples(c) => {
                samples += c.values.len();
                found.extend(plucks.push(&c));
            }
            Event::Notice(n) => notices.push(n),
            Event::Waiting => {}
            Event::Ended(why) => {
                ended = Some(why);
                break;
            }
        }
    }
    found.extend(plucks.finish());
    Streamed {
        plucks: found,
        said: notices.join("\n"),
        ended,
        samples,
    }
}

/// Why the source `address` would not open, in its words.
pub fn refused(address: &str) -> String {
    match open(address, &OpenWith::default()) {
        Ok(_) => panic!("{address} opened"),
        Err(e) => e.to_string(),
    }
}

/// Asserts that `found` are the plucks of the ruler `r` streamed: each
/// found at its release (to within the lead-in and a block), each at its
/// f1 (0.5 %) and ζ1 (20 %).
pub fn assert_the_rulers_plucks(found: &[Pluck], r: &beamlab_testkit::ruler::Streamed) {
    assert_eq!(found.len(), r.plucks.len(), "{found:?}");
    for (p, (at, _)) in found.iter().zip(r.plucks) {
        assert!((at - 0.15..=at + 0.02).contains(&p.start_s), "{p:?}");
        let m = &p.modes[0];
        assert!((m.freq_hz / r.f_hz - 1.0).abs() < 0.005, "{m:?}");
        assert!((m.damping_ratio / r.zeta - 1.0).abs() < 0.2, "{m:?}");
    }
}
