//! Tracking markers in a camera's frames, as the seeds' high-speed camera
//! did, from a phone's slow-motion clip or a folder of images.
//!
//! `source` is what frames come from, and `open` opens them (`images`: PNG or JPEG files, timed by their
//! names or `--fps`; `ffmpeg`: a video through the system's ffmpeg, timed
//! by its packets' timestamps and its slow-motion capture rate) and hands
//! them over one at a time from a decoding thread, never all in memory.
//! `options` says what to track and how; `detect` finds the markers in the first frame (or near the points the
//! user clicked); `marker` measures each to a fraction of a pixel
//! in a window around where it is expected; `follow` runs the frames;
//! `result` turns the pixel tracks into a record (the clamp's marker as the
//! hub, its motion subtracted, the tip's path projected on its principal
//! direction, pixels scaled to mm) and writes it as CSV; `flicker` reads the
//! lighting's mains flicker off the frames' brightness; `chain` hands the
//! record to `ident::open`, so `identify VIDEO` is tracking then
//! identification.

pub mod chain;
pub mod detect;
mod ffmpeg;
mod flicker;
pub mod follow;
pub mod frame;
mod images;
pub mod marker;
pub mod open;
pub mod options;
pub mod result;
pub mod source;
mod write;

pub use detect::MarkerSpec;
pub use follow::{track_path, track_source};
pub use frame::{Frame, Roi};
pub use images::{FRAME_EXTENSIONS, frame_sequence};
pub use open::{first_frame, open_source};
pub use options::{HubChoice, Scale, TrackOptions};
pub use result::Track;
pub use source::{FrameSource, SourceInfo};

mod error;
pub use error::TrackError;
