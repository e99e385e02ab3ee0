//! The bottom panel (drag its top edge to resize): a timeline to scrub the
//! run, and egui_plot plots of the tip deflection (x, y, z) and of the hub
//! (command, shaped command, actual) against time, with one time cursor
//! shared by the plots and the 3D view. The plots' time axes are linked
//! (zoom one, the other follows); each has its legend in a row of its own
//! above the data (so it never covers a curve, and can be hidden), can pop
//! out into a window of its own, and exports what is visible as PNG or SVG
//! (the report figures of `crate::plot`) and its data as CSV.

use std::path::PathBuf;

use super::curve_points::{envelope, visible_part};
use egui_plot::{Line, Plot, VLine};

/// One time sample of what the plots show (m, s).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PlotSample {
    /// s
    pub t_s: f64,
    /// Tip deflection x, y, z (m).
    pub tip_deflection_m: [f64; 3],
    /// Unshaped command x (m).
    pub cmd_x_m: f64,
    /// Shaped command x (m).
    pub ref_x_m: f64,
    /// Hub x (m).
    pub hub_x_m: f64,
    /// The force on the hub along x (N).
    pub hub_force_x_n: f64,
}

/// What the panel shows this frame.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PlotData {
    /// The run so far, decimated for drawing.
    pub samples: Vec<PlotSample>,
    /// The time shown in the 3D view (s).
    pub t_s: f64,
    /// The run's length (s).
    pub duration_s: f64,
    /// The other variants' tip x (s, m), by name, for the compare view.
    pub variants: Vec<(String, Vec<[f64; 2]>)>,
    /// Loop playback over `loop_s` (s).
    pub looping: bool,
    /// The selection played in a loop (s).
    pub loop_s: [f64; 2],
    /// The run's length the loop last followed (s): a loop over all of it
    /// follows the run's length when it changes.
    pub run_s: f64,
    /// Show the legend rows.
    pub show_legend: bool,
    /// The plot shown in a window of its own (its title), if any.
    pub popped: Option<String>,
    /// Where exports are written.
    pub export_dir: PathBuf,
    /// What the last export wrote, or why it failed.
    pub export_note: Option<String>,
    /// The time range each plot showed last frame (s), by title.
    pub visible_s: Vec<(String, [f64; 2])>,
    /// The hub is force-driven: a third plot shows the force on it.
    pub show_force: bool,
}

impl PlotData {
    /// An empty panel: legends shown, exports into the working directory.
    pub fn new() -> Self {
        Self {
            show_legend: true,
            export_dir: PathBuf::from("."),
            ..Default::default()
        }
    }
}

/// The curves' width (points): at egui_plot's 1.5 a steep stretch of a
/// curve crosses pixel columns at under half coverage and reads as dashes
/// on a one-sample surface.
pub const CURVE_WIDTH: f32 = 2.0;

/// The tip deflection plot's title, as lessons quote it.
pub const TIP_PLOT: &str = "tip deflection";

/// The curve colours, in order (distinct on the dark and the light theme).
const COLORS: [egui::Color32; 6] = [
    egui::Color32::from_rgb(90, 150, 240),
    egui::Color32::from_rgb(240, 150, 60),
    egui::Color32::from_rgb(90, 200, 110),
    egui::Color32::from_rgb(230, 80, 80),
    egui::Color32::from_rgb(180, 120, 230),
    egui::Color32::from_rgb(170, 130, 90),
];

/// One plot's content: a title, the y axis's title with its unit, curves.
#[derive(Debug, Clone, PartialEq)]
pub struct TimePlot {
    /// Title (also its id).
    pub title: String,
    /// Y axis title with unit.
    pub y_label: String,
    /// (name, [t s, value]) per curve.
    pub lines: Vec<(String, Vec<[f64; 2]>)>,
}

/// What an export button asks for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Export {
    /// The visible plot as a PNG.
    Png,
    /// The visible plot as an SVG.
    Svg,
    /// The visible data as CSV.
    Csv,
}

impl TimePlot {
    /// The curves cut to the time range `t` (s).
    fn visible(&self, t: [f64; 2]) -> Vec<(String, Vec<[f64; 2]>)> {
        self.lines
            .iter()
            .map(|(n, pts)| {
                let v = pts
                    .iter()
                    .copied()
                    .filter(|p| p[0] >= t[0] && p[0] <= t[1])
                    .collect();
                (n.clone(), v)
            })
            .collect()
    }

    /// The visible data as CSV: one row per sample, `series,t [s],value [unit]`.
    pub fn csv(&self, t: [f64; 2]) -> String {
        let unit = self
            .y_label
            .rsplit_once('(')
            .map_or("", |(_, u)| u.trim_end_matches(')'));
        let mut out = format!("series,t [s],{} [{unit}]\n", self.title);
        for (name, pts) in self.visible(t) {
            // quoted where a spreadsheet would split it ("tip x, none")
            let name = if name.contains([',', '"']) {
                format!("\"{}\"", name.replace('"', "\"\""))
            } else {
                name
            };
            for p in pts {
                out += &format!("{name},{},{}\n", p[0], p[1]);
            }
        }
        out
    }

    /// The visible plot as a report figure (crate::plot).
    pub fn figure(&self, t: [f64; 2]) -> crate::plot::Figure {
        let series = self
            .visible(t)
            .into_iter()
            .enumerate()
            .map(|(i, (name, pts))| {
                let c = COLORS[i % COLORS.len()];
                crate::plot::Series {
                    name,
                    points: pts.iter().map(|p| (p[0], p[1])).collect(),
                    color: [c.r(), c.g(), c.b()],
                    dots: false,
                }
            })
            .collect();
        crate::plot::Figure {
            title: format!("{}, {:.3}–{:.3} s", self.title, t[0], t[1]),
            panels: vec![crate::plot::Panel::new("time (s)", &self.y_label, series)],
        }
    }

    /// Writes the visible plot or data into `dir`; returns the path written.
    pub fn export(
        &self,
        what: Export,
        t: [f64; 2],
        dir: &std::path::Path,
    ) -> std::io::Result<PathBuf> {
        let stem: String = self
            .title
            .chars()
            .map(|c| if c.is_alphanumeric() { c } else { '-' })
            .collect();
        let ext = match what {
            Export::Png => "png",
            Export::Svg => "svg",
            Export::Csv => "csv",
        };
        std::fs::create_dir_all(dir)?;
        // the first free name: nothing a user saved is overwritten
        let path = (1..)
            .map(|k| dir.join(format!("beamlab-{stem}-{k}.{ext}")))
            .find(|p| !p.exists())
            .expect("a free name");
        match what {
            Export::Csv => std::fs::write(&path, self.csv(t))?,
            _ => self.figure(t).save(&path)?,
        }
        Ok(path)
    }
}

/// The fewest buckets a curve is reduced to.
const BUCKETS: usize = 120;

/// Grid steps at 1, 2 or 5 × 10^k, the major one giving about five labelled
/// lines over the visible range (egui_plot's default decades leave a
/// ±70 mm axis with a single label).
pub fn nice_steps(input: egui_plot::GridInput) -> [f64; 3] {
    nice_steps_for(5.0)(input)
}

/// egui_plot's `show`, on the panel's own colour: the plot keeps its frame
/// and grid and leaves out its background fill. On a software rasterizer
/// every pixel egui fills costs the window's frame rate (the plots' fills
/// were about a sixth of the pixels egui drew at 1280×800), and the panel
/// behind them is one flat colour already.
pub trait ShowOnPanel<'a> {
    /// Shows the plot as `show` does, without its background fill.
    fn show_on_panel<R>(
        self,
        ui: &mut egui::Ui,
        build: impl FnOnce(&mut egui_plot::PlotUi<'a>) -> R + 'a,
    ) -> egui_plot::PlotResponse<R>;
}

impl<'a> ShowOnPanel<'a> for egui_plot::Plot<'a> {
    fn show_on_panel<R>(
        self,
        ui: &mut egui::Ui,
        build: impl FnOnce(&mut egui_plot::PlotUi<'a>) -> R + 'a,
    ) -> egui_plot::PlotResponse<R> {
        // egui_plot fills its rectangle with this colour, and the
        // tessellator leaves a transparent fill out
        ui.scope(|ui| {
            ui.visuals_mut().extreme_bg_color = egui::Color32::TRANSPARENT;
            self.show(ui, build)
        })
        .inner
    }
}

/// A plot for the narrow side panel: its height, axis titles with units,
/// three round ticks an axis (their labels keep their room) and no scroll.
pub fn side_plot<'a>(
    id: &'a str,
    height: f32,
    x_label: &str,
    y_label: &str,
) -> egui_plot::Plot<'a> {
    egui_plot::Plot::new(id)
        .height(height)
        .x_axis_label(x_label)
        .y_axis_label(y_label)
        .x_grid_spacer(egui_plot::uniform_grid_spacer(nice_steps_for(3.0)))
        .y_grid_spacer(egui_plot::uniform_grid_spacer(nice_steps_for(3.0)))
        .x_axis_formatter(tick_label)
        .y_axis_formatter(tick_label)
        .allow_scroll(false)
}

/// As `nice_steps`, for about `labels` labelled lines (a narrow plot wants
/// fewer: egui_plot drops the labels of lines packed too close).
pub fn nice_steps_for(labels: f64) -> impl Fn(egui_plot::GridInput) -> [f64; 3] {
    move |input| {
        let span = (input.bounds.1 - input.bounds.0).abs().max(1e-12);
        let step = crate::plot::round_step(span / labels.max(1.0));
        [step / 5.0, step, step * 5.0]
    }
}

/// A tick's label with the digits its step needs (0.5, not egui_plot's
/// "0" for a step of 0.5).
pub fn tick_label(mark: egui_plot::GridMark, _range: &std::ops::RangeInclusive<f64>) -> String {
    crate::plot::tick_label(mark.value, mark.step_size)
}

/// The id group of the linked time axes.
fn time_axis_group() -> egui::Id {
    egui::Id::unique("beamlab plots: time axis")
}

/// One plot against time, `width` wide and `height` high, with a cursor at
/// `t_s`: a header (title, pop out, exports), the legend row, the plot.
/// Returns the time range it shows and the export asked for, if any.
fn time_plot(
    ui: &mut egui::Ui,
    size: egui::Vec2,
    id_suffix: &str,
    plot: &TimePlot,
    data: &mut PlotData,
) -> ([f64; 2], Option<Export>) {
    let mut export = None;
    let mut shown = [0.0, data.duration_s.max(1e-3)];
    ui.vertical(|ui| {
        ui.set_width(size.x);
        let top = ui.cursor().top();
        // wrapped: three plots side by side leave each too narrow for the
        // title and all its buttons on one line
        ui.horizontal_wrapped(|ui| {
            ui.strong(&plot.title);
            let popped = data.popped.as_deref() == Some(plot.title.as_str());
            if id_suffix.is_empty()
                && ui
                    .selectable_label(popped, "pop out")
                    .on_hover_text("show this plot in a window of its own")
                    .clicked()
            {
                data.popped = (!popped).then(|| plot.title.clone());
            }
            for (label, what) in [
                ("PNG", Export::Png),
                ("SVG", Export::Svg),
                ("CSV", Export::Csv),
            ] {
                if ui
                    .small_button(label)
                    .on_hover_text(format!(
                        "export the visible {} as {label}",
                        if what == Export::Csv { "data" } else { "plot" }
                    ))
                    .clicked()
                {
                    export = Some(what);
                }
            }
        });
        if data.show_legend {
            ui.horizontal_wrapped(|ui| {
                for (k, (name, _)) in plot.lines.iter().enumerate() {
                    ui.colored_label(COLORS[k % COLORS.len()], format!("— {name}"));
                }
            });
        }
        // the curve reduced over what the plot showed last frame (and as
        // much again either side, for a drag), a bucket per two points of
        // width: a fast ringing stays a smooth curve, never long zigzags
        let visible = data
            .visible_s
            .iter()
            .find(|(n, _)| *n == plot.title)
            .map(|(_, t)| *t);
        let buckets = ((size.x / 2.0) as usize).max(BUCKETS);
        let r = Plot::new(format!("{}{id_suffix}", plot.title))
            // what is left of `size` under the header and the legend row (a
            // horizontal layout's own available height is one row's)
            .height((size.y - (ui.cursor().top() - top)).max(80.0))
            .x_axis_label("t (s)")
            .y_axis_label(&plot.y_label)
            .x_grid_spacer(egui_plot::uniform_grid_spacer(nice_steps))
            .y_grid_spacer(egui_plot::uniform_grid_spacer(nice_steps))
            .x_axis_formatter(tick_label)
            .y_axis_formatter(tick_label)
            .link_axis(time_axis_group(), [true, false])
            .link_cursor(time_axis_group(), [true, false])
            .allow_scroll(false)
            .show_on_panel(ui, |p| {
                for (k, (name, pts)) in plot.lines.iter().enumerate() {
                    let shown = visible_part(pts, visible);
                    p.line(
                        Line::new(name.clone(), envelope(shown, buckets))
                            .color(COLORS[k % COLORS.len()])
                            .width(CURVE_WIDTH)
                            // the envelope is reduced already; egui_plot's
                            // bands would draw a jump (a pulled tip's)
                            // as a filled wedge back to the curve before
                            .allow_band(false),
                    );
                }
                p.vline(VLine::new("now", data.t_s).color(egui::Color32::GRAY));
            });
        let b = r.transform.bounds();
        shown = [b.min()[0], b.max()[0]];
    });
    (shown, export)
}

/// The plots the panel shows, from the data: the tip, the hub, and the
/// force on a force-driven hub.
fn time_plots(data: &PlotData) -> Vec<TimePlot> {
    let mm = |f: fn(&PlotSample) -> f64| -> Vec<[f64; 2]> {
        data.samples.iter().map(|s| [s.t_s, 1e3 * f(s)]).collect()
    };
    let mut tip = vec![
        ("tip x".to_string(), mm(|s| s.tip_deflection_m[0])),
        ("tip y".to_string(), mm(|s| s.tip_deflection_m[1])),
        ("tip z".to_string(), mm(|s| s.tip_deflection_m[2])),
    ];
    for (name, pts) in &data.variants {
        let pts = pts.iter().map(|p| [p[0], 1e3 * p[1]]).collect();
        tip.push((format!("tip x, {name}"), pts));
    }
    let mut plots = vec![
        TimePlot {
            title: TIP_PLOT.into(),
            y_label: "tip deflection (mm)".into(),
            lines: tip,
        },
        TimePlot {
            title: "hub".into(),
            y_label: "hub x (mm)".into(),
            lines: vec![
                ("command".to_string(), mm(|s| s.cmd_x_m)),
                ("shaped".to_string(), mm(|s| s.ref_x_m)),
                ("hub".to_string(), mm(|s| s.hub_x_m)),
            ],
        },
    ];
    if data.show_force {
        plots.push(TimePlot {
            title: "hub force".into(),
            y_label: "hub force x (N)".into(),
            lines: vec![(
                "force".to_string(),
                data.samples
                    .iter()
                    .map(|s| [s.t_s, s.hub_force_x_n])
                    .collect(),
            )],
        });
    }
    plots
}

/// Carries out an export and notes what it wrote.
fn do_export(data: &mut PlotData, plot: &TimePlot, what: Export, t: [f64; 2]) {
    data.export_note = Some(match plot.export(what, t, &data.export_dir) {
        Ok(p) => format!("wrote {}", p.display()),
        Err(e) => format!("export failed: {e}"),
    });
}

/// The timeline's loop row: loop on or off, and its span (s).
fn loop_row(ui: &mut egui::Ui, data: &mut PlotData) {
    ui.horizontal(|ui| {
        ui.checkbox(&mut data.looping, "loop");
        let top = data.duration_s.max(1e-3);
        for (end, label) in data.loop_s.iter_mut().zip(["from", "to"]) {
            let l = ui.label(label);
            ui.add(
                egui::DragValue::new(end)
                    .range(0.0..=top)
                    .speed(0.01)
                    .suffix(" s"),
            )
            .labelled_by(l.id);
        }
        if ui.button("from now").clicked() {
            data.loop_s[0] = data.t_s;
        }
        if ui.button("to now").clicked() {
            data.loop_s[1] = data.t_s;
        }
    });
}

/// Draws the panel; returns a time the user scrubbed to, if any.
pub fn plots_ui(root: &mut egui::Ui, data: &mut PlotData) -> Option<f64> {
    let mut scrub = None;
    // 300 points by default (plots about 190 high), so a lecture hall can
    // read the curves; the panel's top edge drags to resize
    egui::Panel::bottom("plots")
        .resizable(true)
        .min_size(160.0)
        .default_size(300.0)
        .show(root, |ui| {
            let mut t = data.t_s;
            let slider = egui::Slider::new(&mut t, 0.0..=data.duration_s.max(1e-3))
                .text("time (s)")
                .max_decimals(3);
            let r = ui.add_sized([(ui.available_width() - 80.0).max(60.0), 18.0], slider);
            // only a user's drag, click or typed value scrubs; the slider's own
            // clamping of a running time does not
            if r.changed() && (r.dragged() || r.clicked() || r.has_focus()) {
                scrub = Some(t);
            }
            loop_row(ui, data);
            ui.horizontal(|ui| {
                ui.checkbox(&mut data.show_legend, "legends");
                ui.weak("drag a plot to pan, Ctrl+scroll or drag with the right button to zoom; double-click to reset");
                if let Some(note) = &data.export_note {
                    ui.label(note);
                }
            });
            let plots = time_plots(data);
            // side by side, the row's spacing between them
            // the tip plot, with a curve per variant and the longest legend,
            // gets two fifths when the force plot joins it
            let shares: &[f32] = if plots.len() == 3 {
                &[0.4, 0.3, 0.3]
            } else {
                &[0.5, 0.5]
            };
            let gap = ui.spacing().item_spacing.x;
            let free = ui.available_width() - gap * (plots.len() as f32 - 1.0);
            // the plots' row fills the panel to the pixel: with its spacing
            // it ends at the bottom, so the panel neither grows nor shrinks
            // from frame to frame (a resizable panel fits what it holds)
            let height = (ui.available_height() - ui.spacing().item_spacing.y).max(120.0);
            let mut asked = Vec::new();
            ui.horizontal(|ui| {
                for (plot, share) in plots.iter().zip(shares) {
                    let width = (free * share).max(40.0);
                    let (t, export) = time_plot(ui, egui::vec2(width, height), "", plot, data);
                    data.visible_s.retain(|(n, _)| n != &plot.title);
                    data.visible_s.push((plot.title.clone(), t));
                    if let Some(e) = export {
                        asked.push((plot.clone(), e, t));
                    }
                }
            });
            // the popped-out plot, larger, in its own window
            if let Some(title) = data.popped.clone()
                && let Some(plot) = plots.iter().find(|p| p.title == title)
            {
                let mut open = true;
                egui::Window::new(format!("{title} (window)"))
                    .open(&mut open)
                    .resizable(true)
                    .default_size([820.0, 460.0])
                    .show(ui.ctx(), |ui| {
                        let size = ui.available_size().max(egui::vec2(300.0, 200.0));
                        let (t, export) = time_plot(ui, size, " (window)", plot, data);
                        if let Some(e) = export {
                            asked.push((plot.clone(), e, t));
                        }
                    });
                if !open {
                    data.popped = None;
                }
            }
            for (plot, what, t) in asked {
                do_export(data, &plot, what, t);
            }
            // whatever is left (nothing, or the popped-out window's share)
            ui.allocate_space(egui::vec2(ui.available_width(), ui.available_height().max(0.0)));
        });
    scrub
}
