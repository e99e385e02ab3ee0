//! `replay://FILE[?speed=S]`: any record beamlab reads (a phone's, a
//! logger's, a printer's, an archive's first run), read as `beamlab
//! identify` reads it but whole (its quiet stretches too, for the plucks
//! between them), and played at its own rate: in real time at speed 1, S
//! times as fast at S, at once at 0 (for tests and documentation). A demo
//! without hardware, and the sources' common ground for tests.

use std::time::{Duration, Instant};

use super::address::Address;
use super::error::LiveError;
use super::record::Recorder;
use super::rows::{Device, Row};
use super::source::{Chunk, Event, OpenWith, Source, Stream};
use crate::ident::open::OpenOptions;
use crate::workflow::identify::open_file;

/// How much of the record one poll hands over at most (s of record time).
const CHUNK_S: f64 = 0.05;

/// A record played back.
pub struct Replay {
    stream: Stream,
    t0_s: f64,
    values: Vec<f64>,
    next: usize,
    /// × real time; 0: at once.
    speed: f64,
    /// When the first poll was, for the pace of a real-time replay.
    started: Option<Instant>,
    /// What is played, written as it goes, where a record was asked for.
    recorder: Option<Recorder>,
}

impl Replay {
    /// Opens the record `address` names (its target a file), its axis
    /// and record as `with` says.
    pub fn open(address: &Address, with: &OpenWith) -> Result<Self, LiveError> {
        address.only(&["speed"])?;
        let speed = address.number("speed", 1.0, |s| s >= 0.0, "a speed of 0 (at once) or more")?;
        let path = std::path::Path::new(&address.target);
        let opts = OpenOptions {
            whole: true,
            axis: with.axis,
            ..OpenOptions::default()
        };
        let records = open_file(path, &opts, &Default::default(), &mut |_, _| {})
            .map_err(|e| LiveError::Open(format!("{}: {e}", address.text)))?;
        let m = records.into_iter().next().ok_or_else(|| {
            LiveError::Open(format!("{}: the file holds no record", address.text))
        })?;
        let unit = m.output_kind.si_unit();
        let channel = m
            .report
            .as_ref()
            .map_or_else(|| "the record".to_string(), |r| r.channel.clone());
        let pace = if speed == 0.0 {
            "at once".to_string()
        } else {
            format!("at {speed}× its own rate")
        };
        let recorder = match &with.record {
            Some(path) => Some(Recorder::create(
                path,
                &Device {
                    about: String::new(),
                    axes: vec!['x'],
                    output_kind: m.output_kind,
                },
            )?),
            None => None,
        };
        Ok(Self {
            recorder,
            stream: Stream {
                about: format!("a replay of {} {pace}", m.label),
                channel,
                unit: unit.into(),
                output_kind: m.output_kind,
                rate_hz: m.rate_hz,
            },
            t0_s: m.t_s.first().copied().unwrap_or(0.0),
            values: m.output,
            next: 0,
            speed,
            started: None,
        })
    }

    /// Samples of the record due by now (all of them at speed 0).
    fn due(&mut self) -> usize {
        if self.speed == 0.0 {
            return self.values.len();
        }
        let started = *self.started.get_or_insert_with(Instant::now);
        let record_s = started.elapsed().as_secs_f64() * self.speed;
        ((record_s * self.stream.rate_hz) as usize).min(self.values.len())
    }
}

impl Source for Replay {
    fn stream(&self) -> &Stream {
        &self.stream
    }

    fn poll(&mut self, wait: Duration) -> Result<Event, LiveError> {
        if self.next >= self.values.len() {
            return Ok(Event::Ended(format!(
                "{} ended: all {} samples played",
                self.stream.about,
                self.values.len()
            )));
        }
        let rate = self.stream.rate_hz;
        let most = ((CHUNK_S * rate).ceil() as usize).max(1);
        let mut due = self.due();
        if due <= self.next {
            // the next sample's time, or the wait's end, whichever is first
            let next_in_s = (self.next + 1 - due) as f64 / (rate * self.speed);
            std::thread::sleep(wait.min(Duration::from_secs_f64(next_in_s)));
            due = self.due();
            if due <= self.next {
                return Ok(Event::Waiting);
            }
        }
        let end = due.min(self.next + most);
        let chunk = Chunk {
            t0_s: self.t0_s + self.next as f64 / rate,
            values: self.values[self.next..end].to_vec(),
        };
        self.next = end;
        if let Some(r) = &mut self.recorder {
            let rows: Vec<Row> = chunk
                .values
                .iter()
                .enumerate()
                .map(|(k, v)| Row {
                    t_s: chunk.t0_s + k as f64 / rate,
                    values: [*v, 0.0, 0.0],
                })
                .collect();
            r.write(&rows)?;
        }
        Ok(Event::Samples(chunk))
    }
}
