//! "Export to firmware…" beside the shaper panel's Apply: the shaper the
//! run uses (the app's export feature hands it over), in a printer firmware's words (`shaping::export`: Klipper, RepRapFirmware,
//! Marlin, or JSON), shown as it will be pasted, copied to the clipboard
//! or saved to a file. A shaper the firmware cannot express shows the
//! refusal, with the nearest it can and what that costs.

use crate::shaping::Impulse;
use crate::shaping::export::{Shaper, Target, export};

use super::action::{Action, ExportAction};

/// The targets, as the menu names them, each with the file "Save to file"
/// offers (so one target's save never overwrites another's).
pub const TARGETS: [(&str, Target, &str); 4] = [
    ("Klipper", Target::Klipper, "shaper.cfg"),
    ("RepRapFirmware", Target::Rrf, "shaper.g"),
    ("Marlin", Target::Marlin, "shaper.gcode"),
    ("JSON", Target::Json, "shaper.json"),
];

/// The export's settings.
#[derive(Debug, Clone, PartialEq)]
pub struct FirmwareExport {
    /// The window is shown.
    pub open: bool,
    /// Index into [`TARGETS`].
    pub target: usize,
    /// The file "Save to file" writes.
    pub path: String,
}

impl Default for FirmwareExport {
    fn default() -> Self {
        Self {
            open: false,
            target: 0,
            path: TARGETS[0].2.into(),
        }
    }
}

/// The shaper to export: its kind's name, design f (Hz) and ζ, impulses.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportInput {
    /// beamlab's name of the kind.
    pub kind: String,
    /// Design frequency (Hz).
    pub freq_hz: f64,
    /// Design damping ratio.
    pub damping_ratio: f64,
    /// The impulses.
    pub impulses: Vec<Impulse>,
}

/// The text of `input` for the target `target` (an index into
/// [`TARGETS`]), or why not.
pub fn export_text(input: &ExportInput, target: usize) -> Result<String, String> {
    let shaper = Shaper {
        kind: &input.kind,
        freq_hz: input.freq_hz,
        damping_ratio: input.damping_ratio,
        impulses: &input.impulses,
    };
    export(TARGETS[target].1, &shaper, "x").map_err(|e| e.to_string())
}

/// The button that opens the window.
pub fn export_button_ui(ui: &mut egui::Ui, out: &mut Vec<Action>) {
    if ui
        .button("Export to firmware…")
        .on_hover_text(
            "The shaper the run uses as Klipper, RepRapFirmware or Marlin settings, or JSON",
        )
        .clicked()
    {
        out.push(Action::Export(ExportAction::Open));
    }
}

/// The window: the targets, the text as it will be pasted, Copy and Save
/// to file; `input` None (no shaper in use) says so.
pub fn export_window_ui(
    ctx: &egui::Context,
    e: &mut FirmwareExport,
    input: Option<&ExportInput>,
    out: &mut Vec<Action>,
) {
    if !e.open {
        return;
    }
    let mut open = true;
    egui::Window::new("Export to firmware")
        .id(egui::Id::unique("beamlab firmware export"))
        // never under the banner over the view, which is drawn over it
        .constrain_to(super::banner_room::below_banner(ctx))
        .open(&mut open)
        .collapsible(false)
        .resizable(false)
        // wide enough for a firmware's longest line (80 columns) unwrapped
        .default_width(660.0)
        .show(ctx, |ui| {
            ui.horizontal(|ui| {
                for (k, (name, _, file)) in TARGETS.iter().enumerate() {
                    if ui.selectable_value(&mut e.target, k, *name).clicked()
                        && TARGETS.iter().any(|t| t.2 == e.path.trim())
                    {
                        // the file follows the target, unless the user named one
                        e.path = (*file).into();
                    }
                }
            });
            if let Some(i) = input {
                ui.weak(format!(
                    "the shaper the run uses: {} at {:.2} Hz, ζ = {:.4}",
                    i.kind, i.freq_hz, i.damping_ratio
                ));
            }
            let text = match input {
                Some(i) => export_text(i, e.target),
                None => Err("no shaper in use: choose one in the Shaper panel".into()),
            };
            match text {
                Ok(text) => {
                    // as it will be pasted, selectable, a line on screen a
                    // line in the file: a console command wrapped would
                    // read as a bare printer.cfg line under a comment
                    egui::Frame::group(ui.style()).show(ui, |ui| {
                        egui::ScrollArea::horizontal().show(ui, |ui| {
                            ui.add(
                                egui::Label::new(egui::RichText::new(&text).monospace())
                                    .selectable(true)
                                    .extend(),
                            );
                        });
                    });
                    ui.horizontal(|ui| {
                        if ui.button("Copy").clicked() {
                            ui.ctx().copy_text(text.clone());
                        }
                        ui.add(
                            egui::TextEdit::singleline(&mut e.path)
                                .desired_width((ui.available_width() - 100.0).max(80.0)),
                        );
                        if ui.button("Save to file").clicked() && !e.path.trim().is_empty() {
                            out.push(Action::Export(ExportAction::Save {
                                path: e.path.trim().into(),
                                text,
                            }));
                        }
                    });
                }
                Err(why) => {
                    ui.colored_label(super::style::WARN_COLOR, why);
                }
            }
        });
    if !open {
        e.open = false;
    }
}
