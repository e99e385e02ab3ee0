//! The command line's `live` flags: the source's address, how long to
//! listen, and JSON lines.

use clap::Args;

/// `beamlab live` arguments.
#[derive(Args, Debug)]
pub(crate) struct LiveArgs {
    /// The source's address: replay://FILE[?speed=S] (any record, played
    /// at its own rate; speed 0 plays it at once).
    pub(crate) source: String,
    /// Stop after this many seconds of the stream (a pluck still ringing
    /// then is identified on what arrived, and says so).
    #[arg(long, value_name = "S")]
    pub(crate) duration: Option<f64>,
    /// Print one JSON object per pluck, a line each: its number, start and
    /// end (s), whether it was still ringing, and its modes as `identify
    /// --json` gives them.
    #[arg(long)]
    pub(crate) json: bool,
}
