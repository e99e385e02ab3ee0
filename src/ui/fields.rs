//! The scene panels' shared state and widgets: `ScenePanel` (the values in
//! use, what is being typed, refusals, the edits asked for) and the field and
//! option widgets the beam, hub, control and motion panels are made of.
//!
//! Every field edits one dotted scene key (the keys of the scene file and of
//! `--set`). A typed value is checked here only for being a number (or a
//! TOML value, for lists); the app applies it as a `scene::edit::Edit`, and
//! the scene loader decides whether it is allowed. A refusal comes back in
//! `errors` under its key and is shown in red under the field, with what the
//! user typed kept in the field; the run goes on with the last valid scene.

use std::collections::BTreeMap;
use std::path::PathBuf;

use super::action::Action;
use crate::scene::edit::Edit;
use crate::scene::schema::{self, Form};

/// One row of the live mode table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeRow {
    /// 1-based mode number.
    pub mode: usize,
    /// 'x' or 'y'.
    pub axis: char,
    /// Natural frequency (Hz).
    pub freq_hz: f64,
    /// Modal damping ratio.
    pub damping_ratio: f64,
}

/// What the beam, hub and motion panels show and ask for.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ScenePanel {
    /// The scene's effective value of each key, as text (set by the app).
    pub values: BTreeMap<String, String>,
    /// What the user typed into a field, kept while it is being typed or was refused.
    pub typed: BTreeMap<String, String>,
    /// Why a value was refused, by key.
    pub errors: BTreeMap<String, String>,
    /// The model's modes.
    pub modes: Vec<ModeRow>,
    /// The closed loop's poles as the controller's gain is swept (set by
    /// the app for a force-driven hub with a servo).
    pub pole_map: Option<PoleMap>,
    /// The path typed into the save / open field.
    pub file_path: String,
    /// Saving onto an existing file other than the scene's own asks first.
    pub confirm_overwrite: Option<PathBuf>,
    /// The user said yes to overwriting this file.
    pub overwrite_ok: Option<PathBuf>,
    /// What the last open or save did.
    pub message: Option<String>,
    /// The scene has edits that are not saved.
    pub modified: bool,
}

/// A root locus: the closed loop's poles as one gain of the controller runs
/// from 0 to twice its value, each pole as (Re λ in 1/s, Im λ/2π in Hz).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PoleMap {
    /// What is swept, with its unit and value now ("tip-rate gain 10 N·s/m").
    pub swept: String,
    /// Every pole of every gain of the sweep (Re λ 1/s, damped frequency Hz).
    pub path: Vec<[f64; 2]>,
    /// The poles at the gain in use.
    pub now: Vec<[f64; 2]>,
}

impl ScenePanel {
    /// New effective values after an edit or a new scene: fields that are
    /// not refused show the scene's value again.
    pub fn refresh(&mut self, values: BTreeMap<String, String>) {
        self.values = values;
        let errors = &self.errors;
        self.typed.retain(|k, _| errors.contains_key(k));
    }

    /// The effective value of a key ("" when the scene has none).
    pub fn value(&self, key: &str) -> &str {
        self.values.get(key).map(String::as_str).unwrap_or("")
    }
}

/// What a field accepts before the scene loader sees it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum FieldKind {
    Number,
    Integer,
    /// A TOML value such as `[0.05, 0.0]`.
    List,
}

/// Checks a typed value's form; `Err` is the inline message.
fn check_form(kind: FieldKind, text: &str) -> Result<(), String> {
    let t = text.trim();
    match kind {
        FieldKind::Number => match t.parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(()),
            _ => Err(format!("{t:?} is not a number")),
        },
        FieldKind::Integer => t
            .parse::<i64>()
            .map(|_| ())
            .map_err(|_| format!("{t:?} is not a whole number")),
        FieldKind::List => format!("v = {t}")
            .parse::<toml::Table>()
            .map(|_| ())
            .map_err(|_| format!("{t:?} is not a list such as [0.05, 0.0]")),
    }
}

pub(crate) const RED: egui::Color32 = egui::Color32::from_rgb(230, 80, 70);

/// What a field of `form` accepts before the loader sees it.
fn field_kind(form: Form) -> FieldKind {
    match form {
        Form::Integer => FieldKind::Integer,
        Form::List | Form::NumberOrPair => FieldKind::List,
        _ => FieldKind::Number,
    }
}

/// The schema's entry for a key a panel shows (every one is in it: a test
/// walks the panels).
fn schema_key(key: &str) -> Option<&'static schema::Key> {
    let k = schema::key(key);
    debug_assert!(
        k.is_some(),
        "{key}: a panel field the scene schema does not know"
    );
    k
}

/// A labelled text field for one scene key, with its unit, its inline
/// error and a hover text (what it is, what it allows, its default): the
/// label, the unit, the form and the text all from the scene schema.
pub(crate) fn field(ui: &mut egui::Ui, p: &mut ScenePanel, out: &mut Vec<Action>, key: &str) {
    let (label, unit) = schema_key(key)
        .map(|k| (k.label(), k.unit))
        .unwrap_or((key.to_string(), ""));
    field_as(ui, p, out, key, &label, unit);
}

/// `field` with the label or unit the context gives (a circle's lap time
/// for `motion.duration`; the gain's unit for this sensor, from
/// `schema::unit_in`).
pub(crate) fn field_as(
    ui: &mut egui::Ui,
    p: &mut ScenePanel,
    out: &mut Vec<Action>,
    key: &str,
    label: &str,
    unit: &str,
) {
    let schema = schema_key(key);
    let kind = schema.map_or(FieldKind::Number, |k| field_kind(k.form));
    let current = p.value(key).to_string();
    ui.horizontal(|ui| {
        let l = ui.add_sized([120.0, 18.0], egui::Label::new(label));
        let buf = p
            .typed
            .entry(key.to_string())
            .or_insert_with(|| current.clone());
        let mut r = ui
            .add(egui::TextEdit::singleline(buf).desired_width(90.0))
            .labelled_by(l.id);
        if let Some(k) = schema {
            r = r.on_hover_text(k.hover());
        }
        ui.label(unit);
        let committed = r.lost_focus();
        let text = buf.clone();
        if committed && text.trim() != current.trim() {
            match check_form(kind, &text) {
                Ok(()) => {
                    p.errors.remove(key);
                    out.push(Action::Edit(vec![Edit::set(key, text.trim())]));
                }
                Err(e) => {
                    p.errors.insert(key.to_string(), e);
                }
            }
        } else if !r.has_focus() && !p.errors.contains_key(key) && text != current {
            // not being typed into: show the scene's value
            p.typed.insert(key.to_string(), current.clone());
        }
    });
    if let Some(e) = p.errors.get(key) {
        ui.colored_label(RED, e);
    }
}

/// A row of the schema's words for a choice key, under its schema label.
pub(crate) fn choice(
    ui: &mut egui::Ui,
    p: &mut ScenePanel,
    out: &mut Vec<Action>,
    key: &str,
    edits: impl Fn(&str) -> Vec<Edit>,
) {
    let k = schema_key(key);
    let label = k.map_or_else(|| key.to_string(), |k| k.label());
    let options = k.and_then(|k| k.choices()).unwrap_or(&[]);
    choice_of(ui, p, out, key, &label, options, edits);
}

/// A row of options for `key`, its label in the fields' label column: the
/// panel's own list (a section or a material, which the file writes as
/// more than one key), or a schema choice under another label.
pub(crate) fn choice_of(
    ui: &mut egui::Ui,
    p: &mut ScenePanel,
    out: &mut Vec<Action>,
    key: &str,
    label: &str,
    options: &[&str],
    edits: impl Fn(&str) -> Vec<Edit>,
) {
    // the options wrap within their own column, right of the label
    ui.horizontal(|ui| {
        ui.add_sized([120.0, 18.0], egui::Label::new(label));
        ui.horizontal_wrapped(|ui| options_ui(ui, p, out, key, options, edits));
    });
    if let Some(e) = p.errors.get(key) {
        ui.colored_label(RED, e);
    }
}

/// The options of `key` as selectable labels; a click on another asks for
/// its edits.
pub(crate) fn options_ui(
    ui: &mut egui::Ui,
    p: &mut ScenePanel,
    out: &mut Vec<Action>,
    key: &str,
    options: &[&str],
    edits: impl Fn(&str) -> Vec<Edit>,
) {
    let current = p.value(key).to_string();
    for o in options {
        if ui.selectable_label(current == *o, *o).clicked() && current != *o {
            p.errors.remove(key);
            out.push(Action::Edit(edits(o)));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn forms_are_checked_before_the_loader() {
        assert!(check_form(FieldKind::Number, "0.5").is_ok());
        assert!(check_form(FieldKind::Number, "1e-3").is_ok());
        assert!(check_form(FieldKind::Number, "abc").is_err());
        assert!(check_form(FieldKind::Number, "NaN").is_err());
        assert!(check_form(FieldKind::Integer, "2.5").is_err());
        assert!(check_form(FieldKind::List, "[0.05, 0]").is_ok());
        assert!(check_form(FieldKind::List, "[0.05,").is_err());
    }

    #[test]
    fn refresh_keeps_refused_text_only() {
        let mut p = ScenePanel::default();
        p.typed.insert("beam.length".into(), "-1".into());
        p.typed.insert("beam.modes".into(), "7".into());
        p.errors.insert("beam.length".into(), "no".into());
        p.refresh(BTreeMap::from([(
            "beam.modes".to_string(),
            "7".to_string(),
        )]));
        assert_eq!(p.typed.len(), 1);
        assert_eq!(p.typed["beam.length"], "-1");
    }
}
