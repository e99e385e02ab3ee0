//! A small file chooser in egui, for "Open a record or video…": the
//! folder's sub-folders, its record files (the kinds `ident::open` reads)
//! and videos (the kinds `track` reads through ffmpeg), a way up, a path
//! field to type or paste a folder or file into, and a folder of frames to
//! track as it is (only where its images are a clip's: numbered alike, of
//! one size). Drawn in the sandbox's own window, so it works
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
    /// How many frames it holds as a clip's (`track::frame_sequence`:
    /// named alike but for their numbers, of one size): a folder to track.
    pub frames: usize,
    /// How many PNG or JPEG images it holds, a clip's or not.
    pub images: usize,
    /// The path field: a folder to go to or a file to open, typed.
    pub path_text: String,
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
            images: 0,
            path_text: dir.display().to_string(),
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
        self.images = 0;
        self.error = None;
        self.path_text = self.dir.display().to_string();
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
                self.images += 1;
            }
        }
        self.folders.sort();
        self.files.sort();
        if self.images >= 2 {
            self.frames = crate::track::frame_sequence(&self.dir).unwrap_or(0);
        }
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
            .fixed_size([380.0, 360.0])
            .anchor(egui::Align2::CENTER_CENTER, [0.0, 0.0])
            .show(ctx, |ui| {
                ui.horizontal(|ui| {
                    let l = ui.label("path");
                    let field = ui
                        .add(egui::TextEdit::singleline(&mut self.path_text).desired_width(240.0))
                        .labelled_by(l.id)
                        .on_hover_text("A folder to go to or a file to open: type or paste it, then Enter");
                    let entered =
                        field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
                    if ui.button("Go").clicked() || entered {
                        let typed = PathBuf::from(self.path_text.trim());
                        if typed.is_dir() {
                            go = Some(typed);
                        } else if typed.is_file() {
                            result = Browsed::Picked(typed);
                        } else {
                            self.error =
                                Some(format!("{}: no such file or folder", typed.display()));
                        }
                    }
                });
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
                        if self.images >= 2 && self.frames < 2 {
                            ui.weak(format!(
                                "{} images here, not a clip's frames (a clip's are named alike but for their numbers, all of one size)",
                                self.images
                            ));
                        }
                        if self.folders.is_empty() && self.files.is_empty() && self.images < 2 {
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
