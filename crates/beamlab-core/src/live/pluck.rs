//! Plucks in a stream: an excursion above the noise floor starts one, and
//! it ends when its ringing sinks back to the floor; each is identified as
//! it ends, by the same workflow as a file's free decay
//! (`workflow::identify::identify_measured`). The floor is the stream's own
//! (the median of its quiet blocks' RMS), so no threshold is set by hand.
//! A ruler plucked again while it rings ends the pluck before it (the
//! second one's rise over the ringing's envelope starts it), and each is
//! fitted from its release, its largest excursion. A pluck that drove the
//! sensor past its range is identified on what
//! follows its last saturated stretch (`ident::faults::clipping`, as a
//! file's is), and says so.
//! Memory is bounded: while quiet only the lead-in before a pluck is kept,
//! and a pluck is cut at `MAX_PLUCK_S`.

use std::collections::VecDeque;

use super::source::{Chunk, Stream};
use crate::ident::IdentifiedMode;
use crate::ident::faults::clipping;
use crate::workflow::identify::{Measured, Settings, identify_measured};

/// The blocks the stream is judged in (s).
const BLOCK_S: f64 = 0.02;
/// A block whose largest excursion passes this many times the floor
/// starts a pluck (noise alone peaks at 3 to 4 times its RMS).
const START_OVER_FLOOR: f64 = 12.0;
/// A pluck ends once its envelope (the largest excursion over
/// `ENVELOPE_S`) is back under this many times the floor.
const END_OVER_FLOOR: f64 = 5.0;
/// The envelope's window (s): longer than a period down to 2 Hz.
const ENVELOPE_S: f64 = 0.5;
/// A block whose largest excursion passes this many times the ringing's
/// envelope so far is a new pluck (a ruler plucked again before it rang
/// down: a decay only falls).
const REPLUCK_OVER_ENVELOPE: f64 = 2.0;
/// How much before its start a pluck is kept (s).
const LEAD_IN_S: f64 = 0.1;
/// The longest pluck (s): one still ringing then is identified as it is.
pub const MAX_PLUCK_S: f64 = 60.0;
/// The quiet blocks the floor is the median of (the last ones).
const FLOOR_BLOCKS: usize = 200;
/// Quiet blocks needed before a floor is known, and so a pluck can start.
const FLOOR_AT_LEAST: usize = 10;
/// The floor never falls under this share of the largest excursion seen
/// (a noise-free record's floor is not zero).
const FLOOR_DYNAMIC_RANGE: f64 = 1e-3;

/// A pluck found, and what identifying it gave.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Pluck {
    /// Its number in the stream, from 1.
    pub number: usize,
    /// When it started and ended (s, the stream's clock).
    pub start_s: f64,
    /// When it ended.
    pub end_s: f64,
    /// It was still ringing when the stream ended (or at `MAX_PLUCK_S`):
    /// identified on what arrived.
    pub still_ringing: bool,
    /// Its modes, lowest first (empty where identification failed).
    pub modes: Vec<IdentifiedMode>,
    /// What was done to its samples before identifying them, in words (a
    /// saturated stretch left out).
    pub notes: Vec<String>,
    /// Why it could not be identified.
    pub error: Option<String>,
}

impl Pluck {
    /// The pluck in one line of words.
    pub fn describe(&self) -> String {
        let mut s = format!(
            "pluck {}: {:.3}–{:.3} s",
            self.number, self.start_s, self.end_s
        );
        if self.still_ringing {
            s.push_str(" (still ringing: identified on what arrived)");
        }
        for n in &self.notes {
            s.push_str(&format!(" ({n})"));
        }
        match &self.error {
            Some(e) => s.push_str(&format!(": not identified: {e}")),
            None => {
                for m in &self.modes {
                    s.push_str(&format!(
                        "; mode {} {:.4} Hz ζ {:.5}",
                        m.mode, m.freq_hz, m.damping_ratio
                    ));
                }
            }
        }
        s
    }
}

/// Finds the plucks in a stream, as its chunks arrive.
#[derive(Clone)]
pub struct Plucks {
    stream: Stream,
    block: usize,
    /// Samples kept: the lead-in while quiet, the pluck while ringing.
    kept: VecDeque<f64>,
    /// The first kept sample's index in the stream.
    kept_from: usize,
    /// Samples seen.
    seen: usize,
    /// The first sample's time (s).
    t0_s: Option<f64>,
    /// The block being filled.
    filling: Vec<f64>,
    /// The quiet blocks' RMS, latest last.
    quiet_rms: VecDeque<f64>,
    /// The quiet stream's mean, what an excursion is measured from.
    baseline: f64,
    /// The largest excursion seen.
    largest: f64,
    /// The ringing pluck's first sample (stream index) and its blocks'
    /// largest excursions, latest last.
    ringing: Option<(usize, VecDeque<f64>)>,
    found: usize,
}

impl Plucks {
    /// A finder for `stream`'s plucks.
    pub fn new(stream: &Stream) -> Self {
        Self {
            stream: stream.clone(),
            block: ((BLOCK_S * stream.rate_hz).round() as usize).max(2),
            kept: VecDeque::new(),
            kept_from: 0,
            seen: 0,
            t0_s: None,
            filling: Vec::new(),
            quiet_rms: VecDeque::new(),
            baseline: 0.0,
            largest: 0.0,
            ringing: None,
            found: 0,
        }
    }

    /// Takes a chunk; the plucks that ended in it.
    pub fn push(&mut self, chunk: &Chunk) -> Vec<Pluck> {
        self.t0_s.get_or_insert(chunk.t0_s);
        let mut ended = Vec::new();
        for &v in &chunk.values {
            self.kept.push_back(v);
            self.seen += 1;
            self.filling.push(v);
            if self.filling.len() == self.block {
                let block = std::mem::take(&mut self.filling);
                ended.extend(self.judge(&block));
            }
        }
        ended
    }

    /// The stream ended: a pluck still ringing is identified on what
    /// arrived.
    pub fn finish(&mut self) -> Option<Pluck> {
        let (start, _) = self.ringing.take()?;
        Some(self.identify(start, self.seen, true))
    }

    /// How many plucks were found so far.
    pub fn found(&self) -> usize {
        self.found
    }

    /// The noise floor: the median of the quiet blocks' RMS (None until
    /// enough are seen).
    pub fn floor(&self) -> Option<f64> {
        if self.quiet_rms.len() < FLOOR_AT_LEAST {
            return None;
        }
        let mut v: Vec<f64> = self.quiet_rms.iter().copied().collect();
        v.sort_by(f64::total_cmp);
        Some(v[v.len() / 2].max(FLOOR_DYNAMIC_RANGE * self.largest))
    }

    /// One full block judged: a pluck started, or one ended.
    fn judge(&mut self, block: &[f64]) -> Option<Pluck> {
        let peak = block
            .iter()
            .fold(0.0f64, |m, v| m.max((v - self.baseline).abs()));
        self.largest = self.largest.max(peak);
        let block_end = self.seen;
        let floor = self.floor();
        if let Some((start, peaks)) = &mut self.ringing {
            let before = peaks.iter().fold(0.0f64, |m, p| m.max(*p));
            let block_start = block_end - block.len();
            if peak > REPLUCK_OVER_ENVELOPE * before
                && floor.is_some_and(|f| peak > START_OVER_FLOOR * f)
            {
                // plucked again while it rings: the ringing so far is one
                // pluck, and a new one starts here
                let start = *start;
                let mut p = self.identify(start, block_start, false);
                let lead = (LEAD_IN_S * self.stream.rate_hz) as usize;
                let next = block_start.saturating_sub(lead).max(self.kept_from);
                p.notes.push(format!(
                    "cut short by the next pluck at {:.3} s",
                    self.t0_s.unwrap_or(0.0) + block_start as f64 / self.stream.rate_hz
                ));
                while self.kept_from < next {
                    self.kept.pop_front();
                    self.kept_from += 1;
                }
                self.ringing = Some((next, VecDeque::from([peak])));
                return Some(p);
            }
            peaks.push_back(peak);
            let window = ((ENVELOPE_S / BLOCK_S).round() as usize).max(1);
            while peaks.len() > window {
                peaks.pop_front();
            }
            let envelope = peaks.iter().fold(0.0f64, |m, p| m.max(*p));
            let floor = floor.unwrap_or(0.0);
            let long = (block_end - *start) as f64 >= MAX_PLUCK_S * self.stream.rate_hz;
            if envelope < END_OVER_FLOOR * floor || long {
                let start = *start;
                self.ringing = None;
                let p = self.identify(start, block_end, long);
                self.keep_lead_in();
                return Some(p);
            }
            return None;
        }
        if let Some(floor) = floor
            && peak > START_OVER_FLOOR * floor
        {
            let lead = (LEAD_IN_S * self.stream.rate_hz) as usize;
            let start = (block_end - block.len())
                .saturating_sub(lead)
                .max(self.kept_from);
            self.ringing = Some((start, VecDeque::from([peak])));
            return None;
        }
        // quiet: the baseline and the floor learn from it (the RMS about
        // the baseline, not the block's own mean: a slow swing within a
        // short block is no quiet)
        let mean = block.iter().sum::<f64>() / block.len() as f64;
        let k = self.quiet_rms.len() as f64 + 1.0;
        self.baseline += (mean - self.baseline) / k.min(50.0);
        let b = self.baseline;
        let rms = (block.iter().map(|v| (v - b).powi(2)).sum::<f64>() / block.len() as f64).sqrt();
        self.quiet_rms.push_back(rms);
        if self.quiet_rms.len() > FLOOR_BLOCKS {
            self.quiet_rms.pop_front();
        }
        self.keep_lead_in();
        None
    }

    /// While quiet, only the lead-in is kept.
    fn keep_lead_in(&mut self) {
        let lead = (LEAD_IN_S * self.stream.rate_hz) as usize + self.block;
        while self.kept.len() > lead {
            self.kept.pop_front();
            self.kept_from += 1;
        }
    }

    /// The pluck of samples `start..end` (stream indices), identified.
    fn identify(&mut self, start: usize, end: usize, still_ringing: bool) -> Pluck {
        self.found += 1;
        let rate = self.stream.rate_hz;
        let t0 = self.t0_s.unwrap_or(0.0);
        let from = start.max(self.kept_from) - self.kept_from;
        let to = (end - self.kept_from).min(self.kept.len());
        let mut output: Vec<f64> = self
            .kept
            .range(from..to)
            .map(|v| v - self.baseline)
            .collect();
        let mut t_s: Vec<f64> = (0..output.len())
            .map(|k| t0 + (start + k) as f64 / rate)
            .collect();
        // a hand pluck drives a sensor past its range: what follows the
        // last saturated stretch is used, as a file's is
        let mut notes = Vec::new();
        let channel = [("the stream".to_string(), output.clone())];
        if let Some(c) = clipping(&channel, t_s.first().copied().unwrap_or(t0), rate, true)
            && c.kept.to - c.kept.from >= 32
        {
            output = output[c.kept.from..c.kept.to].to_vec();
            t_s = t_s[c.kept.from..c.kept.to].to_vec();
            notes.push(c.said);
        }
        // the decay is fitted from the release on (its largest excursion,
        // as a file's ringing is): the quiet lead-in and the onset are no
        // free decay
        let release = output
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .map_or(0, |(k, _)| k)
            .min(output.len().saturating_sub(32));
        output.drain(..release);
        t_s.drain(..release);
        let m = Measured {
            t_s,
            input: None,
            input_is_acceleration: false,
            output,
            output_kind: self.stream.output_kind,
            rate_hz: rate,
            label: format!("pluck {}", self.found),
            report: None,
            track: None,
        };
        let (modes, error) = match identify_measured(&m, &Settings::default()) {
            Ok(id) => (id.modes, None),
            Err(e) => (Vec::new(), Some(e.to_string())),
        };
        Pluck {
            number: self.found,
            start_s: t0 + start as f64 / rate,
            end_s: t0 + end as f64 / rate,
            still_ringing,
            modes,
            notes,
            error,
        }
    }
}
