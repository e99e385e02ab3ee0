//! What a live source yields: chunks of samples of one channel with their
//! unit, kind and rate (`Stream`), and word when it waits, loses samples
//! or ends; and how one is opened beside its address (`OpenWith`).

use std::path::PathBuf;
use std::time::Duration;

use super::error::LiveError;
use crate::ident::axis::AxisChoice;

/// How a source is opened, beside its address.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct OpenWith {
    /// The axis or direction streamed, of a device with several.
    pub axis: AxisChoice,
    /// Where to write what comes in, as a record beamlab reads back.
    pub record: Option<PathBuf>,
}

/// A run of samples from a source: one channel, uniform in time.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Chunk {
    /// The first sample's time (s, the source's clock).
    pub t0_s: f64,
    /// The samples, in `Stream::unit`.
    pub values: Vec<f64>,
}

/// What a source says when polled.
#[derive(Debug, Clone, PartialEq)]
pub enum Event {
    /// Samples arrived.
    Samples(Chunk),
    /// Nothing arrived within the wait; the source is still there.
    Waiting,
    /// Something the user should know, in words (a gap and what it lost,
    /// a reconnect, samples the device dropped); streaming goes on.
    Notice(String),
    /// The source has no more (a replayed file's end, a device closed),
    /// in words.
    Ended(String),
}

/// What a stream is: its source in words, the channel it carries, its
/// unit and kind, and its sample rate.
#[derive(Debug, Clone, PartialEq)]
pub struct Stream {
    /// The source, in words ("replay of decay.csv at 1×").
    pub about: String,
    /// The channel streamed ("acc_x, gravity removed").
    pub channel: String,
    /// Its SI unit ("m/s²", "m").
    pub unit: String,
    /// What the channel measures (acceleration, position).
    pub output_kind: crate::ident::analysis::OutputKind,
    /// Samples a second (Hz).
    pub rate_hz: f64,
}

/// A source of samples.
pub trait Source: Send {
    /// What it streams.
    fn stream(&self) -> &Stream;

    /// The samples that arrived, waiting up to `wait` for some.
    fn poll(&mut self, wait: Duration) -> Result<Event, LiveError>;
}
