//! The firmware export, as one unit (`app::feature`): its window's state,
//! and the shaper it exports, which is the one the run uses (the scene's
//! shaper as its analysis designed it), never an edit not yet applied.

use super::feature::{Acts, Feature, Host, Place, Request};
use crate::ui::action::{Action, ExportAction};
use crate::ui::firmware_export::{ExportInput, FirmwareExport, export_window_ui};

/// The export feature: the window's settings, and the shaper in use.
#[derive(Default)]
pub struct Export {
    /// The window's settings: shown, the target, the file to save to.
    pub state: FirmwareExport,
    /// The shaper the run uses (None without one).
    input: Option<ExportInput>,
    /// The analysis `input` was read from: it is read again only when the
    /// session makes a new one (an edit), not every frame.
    read_from: Option<std::sync::Arc<crate::sim::Analysis>>,
}

impl Export {
    /// The shaper the window exports: the run's (None without one).
    pub fn input(&self) -> Option<&ExportInput> {
        self.input.as_ref()
    }
}

/// The shaper the run uses, as the export takes it: its kind, the first
/// design point of its first axis and its impulses (None for no shaper,
/// or one that could not be designed).
fn shaper_in_use(host: &Host) -> Option<ExportInput> {
    let kind = host.scene.shaper.name();
    if kind == "none" {
        return None;
    }
    let design = host.analysis.design.as_ref().ok()?;
    let impulses = host.analysis.impulses.as_ref().ok()?;
    let point = design[0].first()?;
    Some(ExportInput {
        kind,
        freq_hz: point.freq_hz,
        damping_ratio: point.damping_ratio,
        impulses: impulses[0].clone(),
    })
}

impl Acts for Export {
    type Action = ExportAction;

    fn act(&mut self, action: ExportAction, _: &Host) -> Vec<Request> {
        match action {
            ExportAction::Open => {
                self.state.open = true;
                Vec::new()
            }
            ExportAction::Save { path, text } => vec![Request::WriteText { path, text }],
        }
    }
}

impl Feature for Export {
    fn place(&self) -> Place {
        Place::Window
    }

    fn update(&mut self, host: &Host, _: bool) -> Vec<Request> {
        if !self
            .read_from
            .as_ref()
            .is_some_and(|a| std::sync::Arc::ptr_eq(a, host.analysis))
        {
            self.input = shaper_in_use(host);
            self.read_from = Some(host.analysis.clone());
        }
        Vec::new()
    }

    fn ui(&mut self, ui: &mut egui::Ui, out: &mut Vec<Action>) {
        export_window_ui(ui.ctx(), &mut self.state, self.input.as_ref(), out);
    }

    fn refused(&mut self, why: String) -> Option<String> {
        Some(why)
    }
}
