//! What a file is, told in one place: a record, the printer firmware's
//! spectrum CSV, a video, a folder of frames, a scene, a lesson, a
//! practice challenge or an exam file. By its name where the name says
//! (a video's ending, a folder), else by its first bytes (a TOML file's
//! tables, an exam's first line, the spectrum CSV's header). The command
//! line, the sandbox's chooser and drops, and the workflows all ask here,
//! so a file opens as the same thing wherever it is given. (How a record
//! is compressed or laid out is the record reader's own business:
//! `ident::open` tells its formats apart once it is known to be one.)

use std::io::Read as _;
use std::path::Path;

/// What a file given to beamlab is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputKind {
    /// A measured record: any table `ident::open` reads, an archive.
    Record,
    /// The printer firmware's spectrum CSV (`freq, psd_x, …`).
    Spectrum,
    /// A video file, tracked through ffmpeg.
    Video,
    /// A folder of PNG or JPEG frames, tracked as a clip.
    Frames,
    /// A scene file.
    Scene,
    /// A lesson (`scenes/lessons/*.toml`).
    Lesson,
    /// A practice challenge, whose beam is sealed.
    Challenge,
    /// An exam file: records of a mystery beam.
    Exam,
}

/// The file name endings of the records the reader takes.
pub const RECORD_EXTENSIONS: [&str; 6] = ["csv", "tsv", "txt", "dat", "log", "stdata"];

pub use crate::track::FRAME_EXTENSIONS;
pub use crate::track::open::VIDEO_EXTENSIONS;

/// How many bytes of a file's head tell its kind.
const HEAD_BYTES: u64 = 4096;

/// The file's name ending, lower case ("" for none).
fn extension(path: &Path) -> String {
    path.extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default()
}

/// What the file at `path` is by its name alone (None where its name says
/// nothing beamlab opens): for listing a folder without reading each file.
/// A `.toml` file is a `Scene` here; `kind_of` reads which TOML it is.
pub fn kind_by_name(path: &Path) -> Option<InputKind> {
    let ext = extension(path);
    if VIDEO_EXTENSIONS.contains(&ext.as_str()) {
        Some(InputKind::Video)
    } else if RECORD_EXTENSIONS.contains(&ext.as_str()) {
        Some(InputKind::Record)
    } else if ext == "toml" {
        Some(InputKind::Scene)
    } else {
        None
    }
}

/// What the file at `path` is: by its name where the name says, else by
/// its first bytes. A file that cannot be read is a `Record`, whose reader
/// then says why it cannot be read.
pub fn kind_of(path: &Path) -> InputKind {
    if path.is_dir() {
        return InputKind::Frames;
    }
    let by_name = kind_by_name(path);
    if by_name == Some(InputKind::Video) {
        return InputKind::Video;
    }
    let mut head = Vec::new();
    let _ = std::fs::File::open(path).and_then(|f| f.take(HEAD_BYTES).read_to_end(&mut head));
    kind_of_head(by_name == Some(InputKind::Scene), &head)
}

/// What a file is by its head `head`, `toml` where its name ends `.toml`.
pub fn kind_of_head(toml: bool, head: &[u8]) -> InputKind {
    let text = String::from_utf8_lossy(head);
    if toml {
        return kind_of_toml(&text);
    }
    if crate::ident::bundle::sniff(head) {
        // an exam file under another name is still one
        InputKind::Exam
    } else if crate::ident::spectrum_csv::is_spectrum_csv(&text) {
        InputKind::Spectrum
    } else {
        InputKind::Record
    }
}

/// Which TOML file `text` (its whole text or its head) is.
pub fn kind_of_toml(text: &str) -> InputKind {
    if crate::ident::bundle::sniff(text.as_bytes()) {
        InputKind::Exam
    } else if crate::scene::is_challenge(text) {
        InputKind::Challenge
    } else if text.lines().any(|l| l.trim() == "[[step]]") {
        InputKind::Lesson
    } else {
        InputKind::Scene
    }
}
