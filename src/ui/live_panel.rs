//! The Live panel: an address to connect to (the last ones kept), the
//! axis, Connect and Disconnect; the stream's status in words (connected,
//! the rate measured, what it lost, how it ended); a scrolling trace of
//! the channel and its running spectrum; each pluck as it is identified,
//! the spread of f1 and ζ1 over the plucks, "Use f1, ζ1 for the shaper",
//! and "Save the record" of what came in. The panel edits `LivePanel`
//! and draws the `LiveView` the app's live feature (`app::live_feature`)
//! keeps from its worker thread.

use super::action::{Action, LiveAction};
use super::plots::ShowOnPanel as _;
use crate::live::pluck::Pluck;

/// The addresses remembered, newest first.
pub const RECENT: usize = 6;

/// What the live worker shows: the stream's state, its trace and
/// spectrum, and its plucks.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LiveView {
    /// The stream in words: connecting, or what it is (source, channel,
    /// unit, rate).
    pub status: String,
    /// What happened to it, latest last (a few kept).
    pub notices: Vec<String>,
    /// How it ended, once it has.
    pub ended: Option<String>,
    /// The channel's unit.
    pub unit: String,
    /// The last seconds of the channel: (t s, value).
    pub trace: Vec<[f64; 2]>,
    /// The spectrum of its last seconds: (f Hz, amplitude in the unit).
    pub spectrum: Vec<[f64; 2]>,
    /// The plucks identified, in order.
    pub plucks: Vec<Pluck>,
    /// Seconds streamed so far.
    pub streamed_s: f64,
}

/// The Live panel's state.
#[derive(Debug, Clone, PartialEq)]
pub struct LivePanel {
    /// The address being typed.
    pub address: String,
    /// The addresses connected to, newest first.
    pub recent: Vec<String>,
    /// The axis: auto, x, y, z or principal.
    pub axis: String,
    /// Where "Save the record" writes.
    pub save_to: String,
    /// The worker's view, while connected and after.
    pub view: Option<LiveView>,
    /// Whether a worker runs.
    pub running: bool,
    /// What the last "Use f1, ζ1" or save said, beside its button.
    pub applied: Option<String>,
}

impl Default for LivePanel {
    fn default() -> Self {
        Self {
            address: "phyphox://192.168.0.42:8080".into(),
            recent: Vec::new(),
            axis: "auto".into(),
            save_to: "live-record.csv".into(),
            view: None,
            running: false,
            applied: None,
        }
    }
}

/// f1 and ζ1 over the plucks identified: each one's mean and spread (its
/// sample standard deviation; 0 of one pluck).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Spread {
    /// f1 (Hz): mean, spread.
    pub f_hz: (f64, f64),
    /// ζ1: mean, spread.
    pub zeta: (f64, f64),
    /// The plucks with a mode 1.
    pub plucks: usize,
}

/// f1's and ζ1's spread over `plucks`; None before one is identified.
pub fn spread(plucks: &[Pluck]) -> Option<Spread> {
    let firsts: Vec<(f64, f64)> = plucks
        .iter()
        .filter_map(|p| p.modes.first().map(|m| (m.freq_hz, m.damping_ratio)))
        .collect();
    let n = firsts.len();
    if n == 0 {
        return None;
    }
    let stat = |v: Vec<f64>| {
        let mean = v.iter().sum::<f64>() / n as f64;
        let sd = if n > 1 {
            (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        } else {
            0.0
        };
        (mean, sd)
    };
    Some(Spread {
        f_hz: stat(firsts.iter().map(|p| p.0).collect()),
        zeta: stat(firsts.iter().map(|p| p.1).collect()),
        plucks: n,
    })
}

/// The Live section of the side panel.
pub fn live_panel_ui(ui: &mut egui::Ui, state: &mut LivePanel, out: &mut Vec<Action>) {
    super::sections::section(ui, "Live (a phone, a sensor, a printer)", "live", false).show(
        ui,
        |ui| {
            connect_ui(ui, state, out);
            if let Some(v) = &state.view {
                status_ui(ui, v, state.running);
                if !v.trace.is_empty() {
                    plots_ui(ui, v);
                }
                plucks_ui(ui, v, state.applied.as_deref(), &state.save_to, out);
                ui.horizontal(|ui| {
                    let label = ui.label("save to");
                    ui.text_edit_singleline(&mut state.save_to)
                        .labelled_by(label.id);
                });
            }
        },
    );
}

/// The address, the axis, Connect or Disconnect.
fn connect_ui(ui: &mut egui::Ui, state: &mut LivePanel, out: &mut Vec<Action>) {
    let label = ui.label("address (phyphox://HOST:PORT, serial:///dev/ttyUSB0?baud=…, klipper:///…/klippy.sock, replay://FILE)");
    ui.add_enabled(
        !state.running,
        egui::TextEdit::singleline(&mut state.address).desired_width(f32::INFINITY),
    )
    .labelled_by(label.id);
    ui.horizontal(|ui| {
        if !state.recent.is_empty() && !state.running {
            egui::ComboBox::from_label("recent")
                .selected_text("choose")
                .show_ui(ui, |ui| {
                    for a in state.recent.clone() {
                        if ui.selectable_label(a == state.address, &a).clicked() {
                            state.address = a;
                        }
                    }
                });
        }
        ui.add_enabled_ui(!state.running, |ui| {
            egui::ComboBox::from_label("axis")
                .selected_text(state.axis.as_str())
                .show_ui(ui, |ui| {
                    for a in ["auto", "x", "y", "z", "principal"] {
                        ui.selectable_value(&mut state.axis, a.to_string(), a);
                    }
                });
        });
        if state.running {
            if ui.button("Disconnect").clicked() {
                out.push(Action::Live(LiveAction::Disconnect));
            }
        } else if ui.button("Connect").clicked() {
            out.push(Action::Live(LiveAction::Connect));
        }
    });
}

/// The stream's state in words.
fn status_ui(ui: &mut egui::Ui, v: &LiveView, running: bool) {
    ui.label(&v.status);
    if running && v.streamed_s > 0.0 {
        ui.label(format!("{:.1} s streamed", v.streamed_s));
    }
    for n in &v.notices {
        ui.colored_label(egui::Color32::from_rgb(200, 120, 0), n);
    }
    match &v.ended {
        // a source that would not open is a problem; one that ended is news
        Some(e) if e.starts_with("not connected") => {
            ui.colored_label(egui::Color32::from_rgb(190, 40, 40), e);
        }
        Some(e) => {
            ui.label(format!("ended: {e}"));
        }
        None => {}
    }
}

/// The trace and the spectrum.
fn plots_ui(ui: &mut egui::Ui, v: &LiveView) {
    let unit = format!("a ({})", v.unit);
    super::plots::side_plot("live trace", 120.0, "t (s)", &unit)
        .allow_drag(false)
        .allow_zoom(false)
        .allow_boxed_zoom(false)
        .show_on_panel(ui, |p| {
            p.line(egui_plot::Line::new("channel", v.trace.clone()))
        });
    if !v.spectrum.is_empty() {
        super::plots::side_plot(
            "live spectrum",
            120.0,
            "f (Hz)",
            &format!("amplitude ({})", v.unit),
        )
        .allow_drag(false)
        .allow_zoom(false)
        .allow_boxed_zoom(false)
        .show_on_panel(ui, |p| {
            p.line(egui_plot::Line::new("spectrum", v.spectrum.clone()))
        });
    }
}

/// The plucks, their spread, and what to do with them.
fn plucks_ui(
    ui: &mut egui::Ui,
    v: &LiveView,
    applied: Option<&str>,
    save_to: &str,
    out: &mut Vec<Action>,
) {
    if v.plucks.is_empty() {
        ui.label("no pluck yet: pluck the beam and let it ring down");
    } else {
        egui::Grid::new("live plucks").striped(true).show(ui, |ui| {
            for h in ["#", "start (s)", "f1 (Hz)", "ζ1", "f2 (Hz)"] {
                ui.strong(h);
            }
            ui.end_row();
            for p in &v.plucks {
                ui.label(p.number.to_string());
                ui.label(format!("{:.2}", p.start_s));
                match p.modes.first() {
                    Some(m) => {
                        ui.label(format!("{:.4}", m.freq_hz));
                        ui.label(format!("{:.5}", m.damping_ratio));
                    }
                    None => {
                        ui.label("—");
                        ui.label("—");
                    }
                }
                ui.label(
                    p.modes
                        .get(1)
                        .map_or("—".into(), |m| format!("{:.3}", m.freq_hz)),
                );
                ui.end_row();
            }
        });
        for p in v
            .plucks
            .iter()
            .filter(|p| p.still_ringing || p.error.is_some() || !p.notes.is_empty())
        {
            ui.small(p.describe());
        }
    }
    if let Some(Spread {
        f_hz: (f, fs),
        zeta: (z, zs),
        plucks: n,
    }) = spread(&v.plucks)
    {
        ui.label(format!(
            "over {n} pluck{}: f1 {f:.4} ± {fs:.4} Hz, ζ1 {z:.5} ± {zs:.5}",
            if n == 1 { "" } else { "s" }
        ));
        if ui
            .button(format!("Use f1 {f:.3} Hz, ζ1 {z:.4} for the shaper"))
            .clicked()
        {
            out.push(Action::Live(LiveAction::Use(f, z)));
        }
    }
    if ui
        .button("Save the record")
        .on_hover_text("what came in, as a CSV that Open… and identify read back")
        .clicked()
    {
        out.push(Action::Live(LiveAction::Save(save_to.into())));
    }
    if let Some(a) = applied {
        ui.label(a);
    }
}
