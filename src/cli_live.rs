//! The command line's `live` flags: the source's address, the axis, a
//! record of what came in, how long to listen, and JSON lines.

use std::path::PathBuf;

use clap::Args;

/// `beamlab live` arguments.
#[derive(Args, Debug)]
pub(crate) struct LiveArgs {
    /// The source's address: phyphox://HOST[:PORT] (a phone running
    /// phyphox with remote access on), serial://DEVICE[?baud=B&rate=HZ]
    /// (lines of numbers from a USB sensor),
    /// klipper://SOCKET[?chip=adxl345&sensor=NAME] (a printer's
    /// accelerometer through Klipper's API socket), or
    /// replay://FILE[?speed=S] (any record, played at its own rate; speed 0
    /// plays it at once).
    pub(crate) source: String,
    /// Of a 3-axis sensor, the axis streamed (x, y, z), the principal
    /// direction, or auto: the axis that rings most, or the principal
    /// direction where no axis holds most of it, judged as the stream goes.
    #[arg(long, default_value = "auto")]
    pub(crate) axis: String,
    /// Write what comes in to this CSV as it comes (the device's own rows
    /// and time stamps), a record that `identify` and `replay://` read
    /// back; kept whole when the stream is ended by Ctrl+C.
    #[arg(long, value_name = "FILE")]
    pub(crate) record: Option<PathBuf>,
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
