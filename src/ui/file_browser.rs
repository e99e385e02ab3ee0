//! A small file chooser in egui, for "Open a record or video…": the
//! folder's sub-folders, its record files (the kinds `ident::open` reads)
//! and videos (the kinds `track` reads through ffmpeg), a way up, and a
//! folder of frames to track as it is. Drawn in the sandbox's own window, so it works
//! the same under any desktop, in a capture and in tests (a native dialog
//! would need a desktop portal that a lecture-hall PC or CI may lack).

use std::path::{Path, PathBuf};

use crate::workflow::input::{
    FRAME_EXTENSIONS, InputKind, RECORD_EXTENSIONS, VIDEO_EXTENSIONS, kind_by_name,
};

/// The chooser's state: the folder shown and what is in it.
#[derive(Debug, Clone, PartialEq)]
pub struct FileBrowser {
    /// The folder shown.
    pub dir: PathBuf,
    /// Its sub-folders' names, sorted.
    pub folders: Vec<String>,
    /// Its record files' and videos' names, sorted.
    pub files: Vec<String>,
    /// How many frames (PNG, JPEG) it holds: a folder to track.
    pub frames: usize,
    /// Why the folder could not be read, if it could not.
    pub error: Option<String>,
}

/// What the user did with the chooser this frame.
#[derive(Debug, Clone, PartialEq)]
pub enum Browsed {
    /// Nothing yet.
    Open,
    /// A file was chosen.
    Picked(PathBuf),
    /// The chooser was closed.
    Closed,
}

impl FileBrowser {
    /// The chooser on `dir`, read now.
    pub fn new(dir: &Path) -> Self {
        let mut b = Self {
            dir: dir.to_path_buf(),
            folders: Vec::new(),
            files: Vec::new(),
            frames: 0,
            error: None,
        };
        b.read();
        b
    }

    /// Reads the folder's entries (hidden ones left out).
    fn read(&mut self) {
        self.folders.clear();
        self.files.clear();
        self.frames = 0;
        self.error = None;
        let entries = match std::fs::read_dir(&self.dir) {
            Ok(e) => e,
            Err(e) => {
                self.error = Some(format!("{}: {e}", self.dir.display()));
                return;
            }
        };
        for e in entries.flatten() {
            let name = e.file_name().to_string_lossy().into_owned();
            if name.starts_with('.') {
                continue;
            }
            let path = e.path();
            let ext = path
                .extension()
                .and_then(|x| x.to_str())
                .map(str::to_ascii_lowercase)
                .unwrap_or_default();
            if path.is_dir() {
                self.folders.push(name);
            } else if matches!(
                kind_by_name(&path),
                Some(InputKind::Record | InputKind::Video)
            ) {
                self.files.push(name);
            } else if FRAME_EXTENSIONS.contains(&ext.as_str()) {
                self.frames += 1;
            }
        }
        self.folders.sort();
        self.files.sort();
    }

    /// Shows the chooser as a window.
    pub fn ui(&mut self, ctx: &egui::Context) -> Browsed {
        let mut open = true;
        let mut result = Browsed::Open;
        let mut go: Option<PathBuf> = None;
        egui::Window::new("Open a record or video")
            .id(egui::Id::unique("beamlab record browser"))
            .open(&mut open)
            .collapsible(false)
            .resizable(false)
            .fixed_size([360.0, 330.0])
            .anchor(egui::Align2::CENTER_CENTER, [0.0, 0.0])
            .show(ctx, |ui| {
                ui.label(format!("folder: {}", self.dir.display()));
                ui.weak(format!(
                    "records: .{}; videos: .{} (or drop one on the window)",
                    RECORD_EXTENSIONS.join(", ."),
                    VIDEO_EXTENSIONS.join(", .")
                ));
                if let Some(e) = &self.error {
                    ui.colored_label(super::style::ERROR_COLOR, e);
                }
                // a fixed size: the window neither jumps nor shrinks as
                // folders are entered
                egui::ScrollArea::vertical()
                    .max_height(260.0)
                    .min_scrolled_height(260.0)
                    .auto_shrink([false, false])
                    .show(ui, |ui| {
                        if let Some(parent) = self.dir.parent()
                            && ui.button(".. (the folder above)").clicked()
                        {
                            go = Some(parent.to_path_buf());
                        }
                        for f in &self.folders {
                            if ui.button(format!("{f}/")).clicked() {
                                go = Some(self.dir.join(f));
                            }
                        }
                        for f in &self.files {
                            if ui.button(f).clicked() {
                                result = Browsed::Picked(self.dir.join(f));
                            }
                        }
                        if self.frames >= 2
                            && ui
                                .button(format!("Track this folder's {} frames", self.frames))
                                .clicked()
                        {
                            result = Browsed::Picked(self.dir.clone());
                        }
                        if self.folders.is_empty() && self.files.is_empty() && self.frames < 2 {
                            ui.weak("no folders, records or videos here");
                        }
                    });
            });
        if let Some(dir) = go {
            self.dir = dir;
            self.read();
        }
        if !open {
            result = Browsed::Closed;
        }
        result
    }
}
