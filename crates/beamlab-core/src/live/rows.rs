//! What an instrument delivers before it is a stream: rows of one to three
//! components, each stamped with the device's own clock (a phone's sensor
//! time, a printer's MCU time, a serial logger's column), at whatever pace
//! and jitter the device has. `sampled::Sampled` turns them into the even
//! stream every source yields; a device source only reads its protocol.

use std::time::Duration;

use super::error::LiveError;
use crate::ident::analysis::OutputKind;

/// One reading: its time and its components (SI), as many as the device's
/// axes (the rest 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Row {
    /// The device's time stamp (s).
    pub t_s: f64,
    /// The components, in `Device::axes` order (SI).
    pub values: [f64; 3],
}

/// What a device is, once connected.
#[derive(Debug, Clone, PartialEq)]
pub struct Device {
    /// The source, in words ("phyphox on 192.168.0.42:8080, Acceleration
    /// (without g)").
    pub about: String,
    /// Its axes' letters, one to three ("xyz").
    pub axes: Vec<char>,
    /// What the components measure.
    pub output_kind: OutputKind,
}

/// What a device says when polled.
#[derive(Debug, Clone, PartialEq)]
pub enum Delivery {
    /// Rows arrived, oldest first.
    Rows(Vec<Row>),
    /// Nothing arrived within the wait.
    Waiting,
    /// Something happened that the user should know (a reconnect, samples
    /// the device lost), in words; streaming goes on.
    Notice(String),
    /// The device has no more (closed, disconnected), in words.
    Ended(String),
}

/// A device read through its protocol.
pub trait Rows: Send {
    /// What it is.
    fn device(&self) -> &Device;

    /// The rows that arrived, waiting up to `wait` for some.
    fn poll_rows(&mut self, wait: Duration) -> Result<Delivery, LiveError>;
}
