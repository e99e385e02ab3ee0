//! `beamlab live SOURCE`: a live source (`live::open`) read until it ends,
//! `--duration` has streamed or Ctrl+C is pressed, each pluck identified
//! as it ends (`live::pluck::Plucks`) and printed, a line or a JSON object
//! each; what the stream is, what happens to it and how it ended, on
//! standard error. A pluck still ringing at the end is identified on what
//! arrived; the record (`--record`) is flushed with every batch, so it is
//! whole however the stream ends.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use beamlab::ident::axis::AxisChoice;
use beamlab::live::pluck::{Pluck, Plucks};
use beamlab::live::{Event, OpenWith, open};

use crate::cli_live::LiveArgs;
use crate::failure::{BadInput, Failure};

/// How long one poll waits for samples (and so how soon Ctrl+C is seen).
const POLL: Duration = Duration::from_millis(100);

/// `beamlab live`.
pub(crate) fn live_cmd(a: &LiveArgs) -> Result<(), Failure> {
    if let Some(d) = a.duration
        && !(d.is_finite() && d > 0.0)
    {
        return Err(BadInput(format!("--duration {d}: expected seconds above 0")).into());
    }
    let axis = AxisChoice::parse(&a.axis)
        .ok_or_else(|| BadInput(format!("--axis {}: expected {}", a.axis, AxisChoice::NAMES)))?;
    let stop = Arc::new(AtomicBool::new(false));
    let on_stop = stop.clone();
    // a second Ctrl+C while ending still ends the program: the handler is
    // only a request, and the loop checks it every poll
    ctrlc::set_handler(move || on_stop.store(true, Ordering::SeqCst))
        .map_err(|e| BadInput(format!("cannot watch for Ctrl+C: {e}")))?;
    let with = OpenWith {
        axis,
        record: a.record.clone(),
    };
    let mut source = open(&a.source, &with).map_err(|e| BadInput(e.to_string()))?;
    let stream = source.stream().clone();
    eprintln!(
        "live: {}: {}, in {}, {} samples/s",
        stream.about,
        stream.channel,
        stream.unit,
        beamlab::ident::format_rate(stream.rate_hz)
    );
    let mut plucks = Plucks::new(&stream);
    let mut streamed_s = 0.0;
    loop {
        if stop.load(Ordering::SeqCst) {
            eprintln!("live: stopped (Ctrl+C) after {streamed_s:.2} s");
            break;
        }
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
            Event::Notice(said) => eprintln!("live: {said}"),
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
    if let Some(path) = &a.record {
        eprintln!("live: recorded to {}", path.display());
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
