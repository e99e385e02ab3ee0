//! A device's stamped rows (`rows`) made the even stream every source
//! yields: its rate measured from its first rows' time stamps (their
//! median step), and the signal read off the device's own clock at that
//! step by straight lines between rows, so jitter and a drifting pace
//! change nothing (the stream's rate is its step, exactly). A gap is
//! bridged and said, with how much was lost; a row out of order is left
//! out and counted; the axis is picked as `axes` picks it; every row is
//! written as it comes where a record was asked for.

use std::collections::VecDeque;
use std::time::{Duration, Instant};

use super::axes::Pick;
use super::error::LiveError;
use super::record::Recorder;
use super::rows::{Delivery, Row, Rows};
use super::source::{Chunk, Event, Source, Stream};
use crate::ident::axis::AxisChoice;

/// Rows read before the rate is measured.
const RATE_ROWS: usize = 64;
/// How long a source may take to deliver them.
pub const FIRST_ROWS_WAIT: Duration = Duration::from_secs(5);
/// A step between rows this many times the rate's is a gap.
const GAP_STEPS: f64 = 5.0;

/// A device read as a stream.
pub struct Sampled {
    rows: Box<dyn Rows>,
    stream: Stream,
    step_s: f64,
    pick: Pick,
    prev: Option<Row>,
    /// The first even sample's time (device clock), and how many were
    /// made: the next one's time is counted, not summed, so ten minutes
    /// at 3.2 kHz do not drift.
    first_t_s: f64,
    made: u64,
    /// What was read while measuring the rate, to hand on first.
    pending: VecDeque<Delivery>,
    recorder: Option<Recorder>,
}

impl Sampled {
    /// Reads `rows` until its rate is known, and streams the channel
    /// `axis` picks; every row goes to `recorder` too.
    pub fn open(
        mut rows: Box<dyn Rows>,
        axis: AxisChoice,
        recorder: Option<Recorder>,
    ) -> Result<Self, LiveError> {
        let device = rows.device().clone();
        let started = Instant::now();
        let mut first: Vec<Row> = Vec::new();
        let mut pending = VecDeque::new();
        while first.len() < RATE_ROWS {
            let left = FIRST_ROWS_WAIT.saturating_sub(started.elapsed());
            if left.is_zero() {
                break;
            }
            match rows.poll_rows(left.min(Duration::from_millis(200)))? {
                Delivery::Rows(r) => {
                    first.extend(&r);
                    pending.push_back(Delivery::Rows(r));
                }
                Delivery::Waiting => {}
                Delivery::Ended(why) => {
                    pending.push_back(Delivery::Ended(why));
                    break;
                }
                n @ Delivery::Notice(_) => pending.push_back(n),
            }
        }
        let mut steps: Vec<f64> = first
            .windows(2)
            .map(|w| w[1].t_s - w[0].t_s)
            .filter(|d| *d > 0.0)
            .collect();
        if steps.len() < 8 {
            return Err(LiveError::Open(format!(
                "{}: {} rows arrived in {:.1} s, too few to measure a rate; is it streaming (a measurement started, the sensor enabled)?",
                device.about,
                first.len(),
                started.elapsed().as_secs_f64()
            )));
        }
        steps.sort_by(f64::total_cmp);
        let step_s = steps[steps.len() / 2];
        let rate_hz = 1.0 / step_s;
        let pick = Pick::new(axis, &device.axes, rate_hz)?;
        Ok(Self {
            stream: Stream {
                about: device.about.clone(),
                channel: pick.describe(),
                unit: device.output_kind.si_unit().into(),
                output_kind: device.output_kind,
                rate_hz,
            },
            rows,
            step_s,
            pick,
            prev: None,
            first_t_s: first[0].t_s,
            made: 0,
            pending,
            recorder,
        })
    }

    /// The record being written, if any.
    pub fn recorder(&self) -> Option<&Recorder> {
        self.recorder.as_ref()
    }

    /// The next even sample's time (device clock).
    fn next_t_s(&self) -> f64 {
        self.first_t_s + self.made as f64 * self.step_s
    }

    /// Rows read off the device clock at the stream's step; what to say.
    fn even(&mut self, rows: &[Row]) -> (Vec<f64>, f64, Vec<String>) {
        let mut values = Vec::with_capacity(rows.len() + 1);
        let t0 = self.next_t_s();
        let mut said = Vec::new();
        let mut out_of_order = 0;
        for &r in rows {
            let Some(p) = self.prev else {
                self.prev = Some(r);
                continue;
            };
            if r.t_s <= p.t_s {
                out_of_order += 1;
                continue;
            }
            let gap = r.t_s - p.t_s;
            if gap > GAP_STEPS * self.step_s {
                said.push(format!(
                    "no samples for {gap:.3} s at t = {:.3} s (about {} lost); the gap is bridged by a straight line",
                    p.t_s,
                    (gap / self.step_s).round() as usize - 1
                ));
            }
            while self.next_t_s() <= r.t_s {
                let u = (self.next_t_s() - p.t_s) / gap;
                let mut v = [0.0; 3];
                for (k, x) in v.iter_mut().enumerate() {
                    *x = p.values[k] + u * (r.values[k] - p.values[k]);
                }
                values.push(self.pick.project(v));
                self.made += 1;
            }
            self.prev = Some(r);
        }
        if out_of_order > 0 {
            said.push(format!(
                "{out_of_order} rows stamped before the one ahead of them were left out"
            ));
        }
        (values, t0, said)
    }
}

impl Source for Sampled {
    fn stream(&self) -> &Stream {
        &self.stream
    }

    fn poll(&mut self, wait: Duration) -> Result<Event, LiveError> {
        let d = match self.pending.pop_front() {
            Some(d) => d,
            None => self.rows.poll_rows(wait)?,
        };
        Ok(match d {
            Delivery::Rows(rows) => {
                if let Some(r) = &mut self.recorder {
                    r.write(&rows)?;
                }
                let (values, t0_s, said) = self.even(&rows);
                for s in said.into_iter().rev() {
                    self.pending.push_front(Delivery::Notice(s));
                }
                if values.is_empty() {
                    Event::Waiting
                } else {
                    Event::Samples(Chunk { t0_s, values })
                }
            }
            Delivery::Waiting => Event::Waiting,
            Delivery::Notice(s) => Event::Notice(s),
            Delivery::Ended(why) => Event::Ended(why),
        })
    }
}
