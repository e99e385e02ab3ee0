//! `beamlab live SOURCE`: a live source (`live::open`) read until it ends
//! or `--duration` has streamed, each pluck identified as it ends
//! (`live::pluck::Plucks`) and printed, a line or a JSON object each; what
//! the stream is, and how it ended, on standard error.

use std::time::Duration;

use beamlab::live::pluck::{Pluck, Plucks};
use beamlab::live::{Event, open};

use crate::cli_live::LiveArgs;
use crate::failure::{BadInput, Failure};

/// How long one poll waits for samples.
const POLL: Duration = Duration::from_millis(100);

/// `beamlab live`.
pub(crate) fn live_cmd(a: &LiveArgs) -> Result<(), Failure> {
    if let Some(d) = a.duration
        && !(d.is_finite() && d > 0.0)
    {
        return Err(BadInput(format!("--duration {d}: expected seconds above 0")).into());
    }
    let mut source = open(&a.source).map_err(|e| BadInput(e.to_string()))?;
    let stream = source.stream().clone();
    eprintln!(
        "live: {}: {}, in {}, {} samples/s",
        stream.about, stream.channel, stream.unit, stream.rate_hz
    );
    let mut plucks = Plucks::new(&stream);
    let mut streamed_s = 0.0;
    loop {
        match source.poll(POLL).map_err(|e| BadInput(e.to_string()))? {
            Event::Samples(c) => {
                streamed_s += c.values.len() as f64 / stream.rate_hz;
                for p in plucks.push(&c) {
                    print_pluck(&p, a.json)?;
                }
                if a.duration.is_some_and(|d| streamed_s >= d) {
                    eprintln!("live: {streamed_s:.2} s streamed (--duration)");
                    break;
                }
            }
            Event::Waiting => {}
            Event::Ended(why) => {
                eprintln!("live: {why}");
                break;
            }
        }
    }
    if let Some(p) = plucks.finish() {
        print_pluck(&p, a.json)?;
    }
    if plucks.found() == 0 {
        let floor = plucks.floor().map_or("not yet known".into(), |f| {
            format!("{f:.3e} {}", stream.unit)
        });
        eprintln!(
            "live: no pluck: nothing rose out of the quiet over the noise floor ({floor}); a stream that starts ringing has no quiet to start from"
        );
    }
    Ok(())
}

/// One pluck, as a line of words or one JSON object.
fn print_pluck(p: &Pluck, json: bool) -> Result<(), Failure> {
    if json {
        println!("{}", serde_json::to_string(p)?);
    } else {
        println!("{}", p.describe());
    }
    Ok(())
}
