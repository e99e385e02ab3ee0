//! Live instruments: a source of time-stamped samples named by one address
//! string (`address`), which the command line and the sandbox both take,
//! and the plucks found in what it streams (`pluck`), each identified as
//! it ends. A source yields chunks of samples with their unit and rate,
//! and says in words when it waits, loses samples or ends; it runs off the
//! caller's thread where it waits on a device.
//!
//! The sources: `replay://FILE` (`replay`), any record beamlab reads,
//! played at its own rate; `phyphox://HOST` (`phyphox`), a phone's
//! accelerometer over Wi-Fi; `serial://DEVICE` (`serial`), lines of text
//! from a USB sensor; `klipper://SOCKET` (`klipper`), a printer's
//! accelerometer through its firmware's API. Each device source reads its
//! protocol into stamped rows (`rows`); `sampled` makes them an even
//! stream of the chosen axis (`axes`) and writes them to a record
//! (`record`) where one is asked for.

pub mod address;
pub mod axes;
pub mod error;
pub mod http;
pub mod klipper;
pub mod phyphox;
pub mod pluck;
pub mod record;
pub mod replay;
pub mod rows;
pub mod sampled;
pub mod serial;
pub mod source;

pub use address::Address;
pub use error::LiveError;
pub use source::{Chunk, Event, OpenWith, Source, Stream};

/// Opens the source `address` names (`Address::parse`).
pub fn open(address: &str, with: &OpenWith) -> Result<Box<dyn Source>, LiveError> {
    let a = Address::parse(address)?;
    let device: Box<dyn rows::Rows> = match a.scheme.as_str() {
        "replay" => return Ok(Box::new(replay::Replay::open(&a, with)?)),
        "phyphox" => Box::new(phyphox::Phyphox::open(&a)?),
        "serial" => Box::new(serial::Serial::open(&a)?),
        "klipper" => Box::new(klipper::Klipper::open(&a)?),
        other => {
            return Err(LiveError::Address(format!(
                "{address}: no {other}:// source; the sources are {}",
                address::SCHEMES
            )));
        }
    };
    let recorder = match &with.record {
        Some(path) => Some(record::Recorder::create(path, device.device())?),
        None => None,
    };
    Ok(Box::new(sampled::Sampled::open(
        device, with.axis, recorder,
    )?))
}
