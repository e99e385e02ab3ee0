//! The side panel's collapsing sections by name: a section held open or
//! shut from outside (`render --ui --open`), or opened once (a lesson step
//! opens what its words point into).

/// The id under which `open_sections` keeps its requests in egui's memory.
fn sections_id() -> egui::Id {
    egui::Id::unique("beamlab open sections")
}

/// The side panel's sections, by the names `section` knows them by: beam,
/// hub, motion, shaper, compare, identify, video, resonance, lessons.
pub const SECTION_NAMES: &str =
    "beam, hub, motion, shaper, compare, identify, video, resonance, live, lessons";

/// Holds these sections of the side panel open (true) or shut (false) from
/// now on, whatever their default (`render --ui --open`: a picture of a
/// given panel). Unknown names are returned.
pub fn open_sections(ctx: &egui::Context, sections: &[(String, bool)]) -> Vec<String> {
    let unknown = unknown_sections(sections.iter().map(|(n, _)| n.as_str()));
    let map: std::collections::BTreeMap<String, bool> = sections.iter().cloned().collect();
    ctx.data_mut(|d| d.insert_temp(sections_id(), map));
    unknown
}

/// The id under which `open_sections_once` keeps its requests.
fn once_id() -> egui::Id {
    egui::Id::unique("beamlab sections to open once")
}

/// Opens these sections of the side panel at the next frame, leaving them
/// to the user after (a lesson step opens what its words point into).
/// Unknown names are returned.
pub fn open_sections_once(ctx: &egui::Context, names: &[String]) -> Vec<String> {
    let bad = unknown_sections(names.iter().map(String::as_str));
    ctx.data_mut(|d| {
        d.get_temp_mut_or_default::<std::collections::BTreeSet<String>>(once_id())
            .extend(names.iter().filter(|n| !bad.contains(n)).cloned())
    });
    bad
}

/// The names among `names` that are no section of the side panel
/// (`SECTION_NAMES`).
pub fn unknown_sections<'a>(names: impl Iterator<Item = &'a str>) -> Vec<String> {
    let known: Vec<&str> = SECTION_NAMES.split(", ").collect();
    names
        .filter(|n| !known.contains(n))
        .map(str::to_string)
        .collect()
}

/// The id under which the pass of the last section scrolled to is kept
/// (plus one: 0 is none yet).
fn scrolled_id() -> egui::Id {
    egui::Id::unique("beamlab section scrolled to")
}

/// A side-panel section about to be drawn: its header, and whether it was
/// opened by request this frame (then the panel scrolls to it).
pub(super) struct Section {
    header: egui::CollapsingHeader,
    scroll_to: bool,
}

impl Section {
    /// Draws the section; one opened by request (a lesson's step, a file
    /// opened) is scrolled to the panel's top, so that what the request
    /// points at is in sight, not below the fold.
    pub(super) fn show<R>(
        self,
        ui: &mut egui::Ui,
        add_body: impl FnOnce(&mut egui::Ui) -> R,
    ) -> egui::CollapsingResponse<R> {
        let shown = self.header.show(ui, add_body);
        // the topmost of the sections opened together is the one brought
        // to the top (the first drawn this pass)
        if !self.scroll_to {
            return shown;
        }
        let pass = ui.ctx().cumulative_pass_nr();
        let first = ui.ctx().data_mut(|d| {
            let last = d.get_temp_mut_or_default::<u64>(scrolled_id());
            std::mem::replace(last, pass + 1) != pass + 1
        });
        if first {
            shown.header_response.scroll_to_me(Some(egui::Align::Min));
        }
        shown
    }
}

/// A collapsing section of the side panel, `key` its name for
/// `open_sections` (held) and `open_sections_once` (opened this frame).
pub(super) fn section(ui: &egui::Ui, title: &str, key: &str, default_open: bool) -> Section {
    let held = ui.ctx().data(|d| {
        d.get_temp::<std::collections::BTreeMap<String, bool>>(sections_id())
            .and_then(|m| m.get(key).copied())
    });
    let once = ui.ctx().data_mut(|d| {
        d.get_temp_mut_or_default::<std::collections::BTreeSet<String>>(once_id())
            .remove(key)
    });
    Section {
        header: egui::CollapsingHeader::new(title)
            .default_open(default_open)
            .open(held.or(once.then_some(true))),
        scroll_to: once,
    }
}

/// The id under which `in_sight_once` keeps its labels.
fn in_sight_id() -> egui::Id {
    egui::Id::unique("beamlab labels to bring into sight")
}

/// Brings the controls of these labels into sight at the next frame
/// (scrolled to where they are drawn: a lesson step's quoted labels), each
/// once, within `IN_SIGHT_PASSES` passes; one no control drew by then is
/// forgotten (a label the step quotes off the side panel: a plot's).
pub fn in_sight_once(ctx: &egui::Context, labels: Vec<String>) {
    let pass = ctx.cumulative_pass_nr();
    ctx.data_mut(|d| d.insert_temp(in_sight_id(), (pass, labels)));
}

/// How many passes a request of `in_sight_once` waits for its controls.
const IN_SIGHT_PASSES: u64 = 3;

/// A control that a lesson may name: when its `label` was asked to be
/// brought into sight (`in_sight_once`), the side panel scrolls to it.
pub fn keep_in_sight(ui: &egui::Ui, response: &egui::Response, label: &str) {
    let pass = ui.ctx().cumulative_pass_nr();
    let asked = ui.ctx().data_mut(|d| {
        let (at, labels) = d.get_temp_mut_or_default::<(u64, Vec<String>)>(in_sight_id());
        let had = pass <= *at + IN_SIGHT_PASSES && labels.iter().any(|l| l == label);
        labels.retain(|l| l != label);
        had
    });
    if asked {
        response.scroll_to_me(Some(egui::Align::Center));
    }
}
