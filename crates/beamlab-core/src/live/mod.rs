//! Live instruments: a source of time-stamped samples named by one address
//! string (`address`), which the command line and the sandbox both take,
//! and the plucks found in what it streams (`pluck`), each identified as
//! it ends. A source yields chunks of samples with their unit and rate,
//! and says when it stalls or ends; it runs off the caller's thread where
//! it waits on a device. The sources so far: `replay://FILE` (`replay`),
//! any record beamlab reads, played at its own rate.

pub mod address;
pub mod error;
pub mod pluck;
pub mod replay;
pub mod source;

pub use address::Address;
pub use error::LiveError;
pub use source::{Chunk, Event, Source, Stream};

/// Opens the source `address` names (`Address::parse`).
pub fn open(address: &str) -> Result<Box<dyn Source>, LiveError> {
    let a = Address::parse(address)?;
    match a.scheme.as_str() {
        "replay" => Ok(Box::new(replay::Replay::open(&a)?)),
        other => Err(LiveError::Address(format!(
            "{address}: no {other}:// source yet; the sources are {}",
            address::SCHEMES
        ))),
    }
}
