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
    "beam, hub, motion, shaper, compare, identify, video, resonance, lessons";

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

/// A collapsing section of the side panel, `key` its name for
/// `open_sections` (held) and `open_sections_once` (opened this frame).
pub(super) fn section(
    ui: &egui::Ui,
    title: &str,
    key: &str,
    default_open: bool,
) -> egui::CollapsingHeader {
    let held = ui.ctx().data(|d| {
        d.get_temp::<std::collections::BTreeMap<String, bool>>(sections_id())
            .and_then(|m| m.get(key).copied())
    });
    let once = ui.ctx().data_mut(|d| {
        d.get_temp_mut_or_default::<std::collections::BTreeSet<String>>(once_id())
            .remove(key)
    });
    egui::CollapsingHeader::new(title)
        .default_open(default_open)
        .open(held.or(once.then_some(true)))
}
