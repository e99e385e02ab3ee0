//! What the window is started with: the command line's options for it.

use std::path::PathBuf;

/// Options of the window.
#[derive(Debug, Clone, Default)]
pub struct AppOptions {
    /// A challenge file to open in challenge mode once the window is up.
    pub challenge: Option<PathBuf>,
    /// Quit after this many frames.
    pub exit_after_frames: Option<u64>,
    /// Write the last frame to this PNG.
    pub screenshot: Option<PathBuf>,
    /// Window size in physical pixels.
    pub size: (u32, u32),
    /// The file the scene came from (for "reset to preset").
    pub scene_path: Option<PathBuf>,
    /// Samples per pixel of the 3D view; `None`: 4 on a GPU, 1 on a CPU rasterizer.
    pub msaa: Option<u32>,
    /// Start in presentation mode (full screen, large readouts).
    pub present: bool,
    /// Record the window to this GIF from the first frame (as Record GIF).
    pub record: Option<PathBuf>,
    /// Open this lesson at its first step.
    pub lesson: Option<PathBuf>,
    /// A user's library folders, listed in the menus beside the shipped scenes.
    pub library: Vec<PathBuf>,
}
