//! The Explore panel: what each shaper, designed for the nominal beam,
//! leaves when the true beam is another one, as a map over the true beam's
//! frequency error (x, %) and tip mass (y, kg), with the tolerance contour,
//! the design point ringed and the true beam of the run crossed, and the
//! recommendation over the map's box. Clicking the map asks for that true
//! beam; the app computes the maps and applies the pick (no computation here).

use super::action::{Action, ExploreAction};
use crate::plot::heatmap::{CAP_PCT, colour, contour_segments};
use crate::plot::round_ticks;
use crate::sim::robustness::Recommendation;

/// Grid points along the frequency error.
pub const GRID_X: usize = 41;
/// Grid points along the tip mass.
pub const GRID_Y: usize = 31;

/// The maps of every candidate shaper over one box.
#[derive(Debug, Clone, PartialEq)]
pub struct ExploreMaps {
    /// Frequency errors of the grid (fractions).
    pub x: Vec<f64>,
    /// Tip masses of the grid (kg).
    pub y: Vec<f64>,
    /// The nominal beam: (frequency error 0, the designed-for tip mass).
    pub design: [f64; 2],
    /// (shaper kind, residual % of unshaped, one row per y value).
    pub maps: Vec<(String, Vec<Vec<f64>>)>,
    /// The ranking over the box.
    pub recommendation: Recommendation,
}

/// The window's state.
#[derive(Debug, Clone, PartialEq)]
pub struct ExplorePanel {
    /// The window is shown.
    pub open: bool,
    /// The shaper kind whose map is shown.
    pub shaper: String,
    /// The frequency error spans ± this (%).
    pub freq_span_pct: f64,
    /// The tip mass spans 0 to this (kg).
    pub tip_mass_max_kg: f64,
    /// The box was set for the scene (or by the user): not reset on opening.
    pub box_set: bool,
    /// The residual a shaper must stay under (% of unshaped).
    pub tolerance_pct: f64,
    /// Grid points (x, y).
    pub grid: (usize, usize),
    /// The maps, once computed.
    pub maps: Option<ExploreMaps>,
    /// A computation is under way.
    pub busy: bool,
    /// Why the maps could not be computed.
    pub error: Option<String>,
    /// The run's true beam now: (frequency error, tip mass kg).
    pub truth: [f64; 2],
    /// Where the map's plot area was drawn last (screen points), and the box
    /// it shows: ([x lo, x hi] as fractions, [y lo, y hi] kg).
    pub plot_at: Option<(egui::Rect, [f64; 2], [f64; 2])>,
}

impl Default for ExplorePanel {
    fn default() -> Self {
        Self {
            open: false,
            shaper: "zv".into(),
            freq_span_pct: 20.0,
            tip_mass_max_kg: 0.05,
            box_set: false,
            tolerance_pct: 5.0,
            grid: (GRID_X, GRID_Y),
            maps: None,
            busy: false,
            error: None,
            truth: [0.0, 0.0],
            plot_at: None,
        }
    }
}

/// The plot's size and margins (points).
const PLOT: egui::Vec2 = egui::vec2(340.0, 230.0);
const LEFT: f32 = 56.0;
const BOTTOM: f32 = 40.0;
const TOP: f32 = 8.0;
const BAR: f32 = 14.0;
const BAR_ROOM: f32 = 56.0;

/// The Explore panel (shown while `open`).
pub fn explore_ui(root: &mut egui::Ui, p: &mut ExplorePanel, out: &mut Vec<Action>) {
    if !p.open {
        return;
    }
    // docked right of the 3D view, above the plots: the view shrinks
    // beside it instead of being covered
    egui::Panel::right("explore")
        .resizable(false)
        .exact_size(PANEL_WIDTH)
        .show(root, |ui| {
            ui.horizontal(|ui| {
                ui.heading("Explore: the shaper on another beam");
            });
            if ui.button("Close").clicked() {
                p.open = false;
            }
            egui::ScrollArea::vertical()
                .auto_shrink([false, false])
                .show(ui, |ui| contents_ui(ui, p, out));
        });
}

/// The docked Explore panel's width (points): its map and colour bar.
pub const PANEL_WIDTH: f32 = PLOT.x + LEFT + BAR_ROOM + 30.0;

fn contents_ui(ui: &mut egui::Ui, p: &mut ExplorePanel, out: &mut Vec<Action>) {
    ui.label(
        "Each shaper is designed for the nominal beam (ringed); the colour is what it \
         leaves on the true beam, % of the unshaped move's. Click to run that beam.",
    );
    let before = (p.freq_span_pct, p.tip_mass_max_kg, p.tolerance_pct);
    ui.horizontal(|ui| {
        ui.label("frequency error ±");
        ui.add(
            egui::DragValue::new(&mut p.freq_span_pct)
                .range(1.0..=50.0)
                .speed(0.5)
                .suffix(" %"),
        );
        ui.label("tip mass 0 to");
        ui.add(
            egui::DragValue::new(&mut p.tip_mass_max_kg)
                .range(1e-3..=10.0)
                .speed(0.002)
                .max_decimals(3)
                .suffix(" kg"),
        );
        ui.label("tolerance");
        ui.add(
            egui::DragValue::new(&mut p.tolerance_pct)
                .range(0.5..=50.0)
                .speed(0.1)
                .suffix(" %"),
        );
    });
    // a new box is computed again by itself: the maps are keyed by it
    if before != (p.freq_span_pct, p.tip_mass_max_kg, p.tolerance_pct) {
        p.box_set = true;
    }
    if let Some(e) = &p.error {
        ui.colored_label(egui::Color32::from_rgb(230, 80, 70), e);
    }
    let Some(maps) = &p.maps else {
        ui.horizontal(|ui| {
            ui.spinner();
            ui.label("computing the maps…");
        });
        return;
    };
    ui.horizontal(|ui| {
        ui.label("map of");
        egui::ComboBox::from_id_salt("explore shaper")
            .selected_text(p.shaper.clone())
            .show_ui(ui, |ui| {
                for (name, _) in &maps.maps {
                    ui.selectable_value(&mut p.shaper, name.clone(), name);
                }
            });
        if p.busy {
            ui.spinner();
            ui.label("updating…");
        }
    });
    let Some((_, z)) = maps.maps.iter().find(|(n, _)| *n == p.shaper) else {
        ui.label(format!(
            "{}: no map (it cannot be designed for this beam)",
            p.shaper
        ));
        return;
    };
    let (pick, plot) = map_ui(ui, maps, z, p.tolerance_pct, p.truth);
    out.extend(pick.map(|at| Action::Explore(ExploreAction::Pick(at))));
    p.plot_at = Some((
        plot,
        [maps.x[0], maps.x[maps.x.len() - 1]],
        [maps.y[0], maps.y[maps.y.len() - 1]],
    ));
    recommendation_ui(ui, p, out);
}

/// The map with its axes, contour, marks and colour bar; the point clicked,
/// and the plot area's rectangle.
fn map_ui(
    ui: &mut egui::Ui,
    maps: &ExploreMaps,
    z: &[Vec<f64>],
    tolerance_pct: f64,
    truth: [f64; 2],
) -> (Option<[f64; 2]>, egui::Rect) {
    let size = PLOT + egui::vec2(LEFT + BAR_ROOM, TOP + BOTTOM);
    let (outer, response) = ui.allocate_exact_size(size, egui::Sense::click());
    let plot = egui::Rect::from_min_size(outer.min + egui::vec2(LEFT, TOP), PLOT);
    let painter = ui.painter_at(outer);
    let (x0, x1) = (maps.x[0], maps.x[maps.x.len() - 1]);
    let (y0, y1) = (maps.y[0], maps.y[maps.y.len() - 1]);
    let to_screen = |x: f64, y: f64| {
        egui::pos2(
            plot.left() + ((x - x0) / (x1 - x0)) as f32 * plot.width(),
            plot.bottom() - ((y - y0) / (y1 - y0)) as f32 * plot.height(),
        )
    };
    let from_screen = |p: egui::Pos2| {
        (
            x0 + ((p.x - plot.left()) / plot.width()) as f64 * (x1 - x0),
            y0 + ((plot.bottom() - p.y) / plot.height()) as f64 * (y1 - y0),
        )
    };
    paint_cells(&painter, maps, z, &to_screen);
    // the tolerance contour, from grid coordinates
    let at_grid = |gi: f64, gj: f64| {
        let lerp = |v: &[f64], g: f64| {
            let k = (g.floor() as usize).min(v.len() - 2);
            v[k] + (g - k as f64) * (v[k + 1] - v[k])
        };
        to_screen(lerp(&maps.x, gi), lerp(&maps.y, gj))
    };
    let white = egui::Stroke::new(2.0, egui::Color32::WHITE);
    for (a, b) in contour_segments(z, tolerance_pct) {
        painter.line_segment([at_grid(a.0, a.1), at_grid(b.0, b.1)], white);
    }
    // the design point ringed, the run's true beam crossed
    let d = to_screen(maps.design[0], maps.design[1]);
    painter.circle_stroke(d, 7.0, egui::Stroke::new(2.5, egui::Color32::BLACK));
    painter.circle_stroke(d, 7.0, egui::Stroke::new(1.2, egui::Color32::WHITE));
    let t = to_screen(truth[0], truth[1]);
    if plot.expand(1.0).contains(t) {
        let red = egui::Stroke::new(2.5, egui::Color32::from_rgb(230, 60, 60));
        painter.line_segment([t - egui::vec2(6.0, 6.0), t + egui::vec2(6.0, 6.0)], red);
        painter.line_segment([t + egui::vec2(-6.0, 6.0), t + egui::vec2(6.0, -6.0)], red);
    }
    axes_ui(
        &painter,
        plot,
        [x0, x1],
        [y0, y1],
        ui.visuals().text_color(),
    );
    colour_bar(&painter, plot, ui.visuals().text_color());
    // the value under the pointer, and the pick
    let mut picked = None;
    let nearest = |v: &[f64], q: f64| {
        (0..v.len())
            .min_by(|&a, &b| (v[a] - q).abs().total_cmp(&(v[b] - q).abs()))
            .unwrap_or(0)
    };
    let hover = response.hover_pos().filter(|p| plot.contains(*p));
    let readout = match hover {
        Some(pos) => {
            let (x, y) = from_screen(pos);
            let (i, j) = (nearest(&maps.x, x), nearest(&maps.y, y));
            if response.clicked() {
                picked = Some([x.clamp(x0, x1), y.clamp(y0, y1)]);
            }
            format!(
                "frequency error {:+.1} %, tip mass {:.4} kg: residual {:.2} % of unshaped",
                100.0 * maps.x[i],
                maps.y[j],
                z[j][i]
            )
        }
        None => {
            let (i, j) = (nearest(&maps.x, truth[0]), nearest(&maps.y, truth[1]));
            format!(
                "run (×): frequency error {:+.1} %, tip mass {:.4} kg: residual {:.2} % (nearest grid point)",
                100.0 * truth[0],
                truth[1],
                z[j][i]
            )
        }
    };
    ui.monospace(readout);
    (picked, plot)
}

/// The residual's cells, each centred on its grid point and clipped to the
/// box, coloured on the map's scale.
fn paint_cells(
    painter: &egui::Painter,
    maps: &ExploreMaps,
    z: &[Vec<f64>],
    to_screen: &dyn Fn(f64, f64) -> egui::Pos2,
) {
    let edges = |v: &[f64]| -> Vec<f64> {
        let mut e = vec![v[0]];
        e.extend(v.windows(2).map(|w| 0.5 * (w[0] + w[1])));
        e.push(v[v.len() - 1]);
        e
    };
    let (ex, ey) = (edges(&maps.x), edges(&maps.y));
    for (j, row) in z.iter().enumerate() {
        for (i, v) in row.iter().enumerate() {
            let [r, g, b] = colour(v / CAP_PCT);
            let cell =
                egui::Rect::from_two_pos(to_screen(ex[i], ey[j]), to_screen(ex[i + 1], ey[j + 1]));
            painter.rect_filled(cell.expand(0.3), 0.0, egui::Color32::from_rgb(r, g, b));
        }
    }
}

/// Round ticks and the axis titles with units.
fn axes_ui(
    painter: &egui::Painter,
    plot: egui::Rect,
    xr: [f64; 2],
    yr: [f64; 2],
    ink: egui::Color32,
) {
    let font = egui::FontId::proportional(12.0);
    let stroke = egui::Stroke::new(1.0, ink);
    painter.rect_stroke(plot, 0.0, stroke, egui::StrokeKind::Outside);
    for (v, label) in round_ticks(100.0 * xr[0], 100.0 * xr[1], 6.0) {
        let sx = plot.left() + ((v / 100.0 - xr[0]) / (xr[1] - xr[0])) as f32 * plot.width();
        painter.line_segment(
            [
                egui::pos2(sx, plot.bottom()),
                egui::pos2(sx, plot.bottom() + 4.0),
            ],
            stroke,
        );
        painter.text(
            egui::pos2(sx, plot.bottom() + 6.0),
            egui::Align2::CENTER_TOP,
            label,
            font.clone(),
            ink,
        );
    }
    for (v, label) in round_ticks(yr[0], yr[1], 5.0) {
        let sy = plot.bottom() - ((v - yr[0]) / (yr[1] - yr[0])) as f32 * plot.height();
        painter.line_segment(
            [
                egui::pos2(plot.left() - 4.0, sy),
                egui::pos2(plot.left(), sy),
            ],
            stroke,
        );
        painter.text(
            egui::pos2(plot.left() - 6.0, sy),
            egui::Align2::RIGHT_CENTER,
            label,
            font.clone(),
            ink,
        );
    }
    painter.text(
        egui::pos2(plot.center().x, plot.bottom() + 22.0),
        egui::Align2::CENTER_TOP,
        "true beam's frequency error (%)",
        font.clone(),
        ink,
    );
    painter.add(
        egui::epaint::TextShape::new(
            egui::pos2(plot.left() - 52.0, plot.center().y + 40.0),
            painter.layout_no_wrap("tip mass (kg)".into(), font, ink),
            ink,
        )
        .with_angle(-std::f32::consts::FRAC_PI_2),
    );
}

/// The colour bar right of the plot, 0 to `CAP_PCT` %.
fn colour_bar(painter: &egui::Painter, plot: egui::Rect, ink: egui::Color32) {
    let bar = egui::Rect::from_min_size(
        egui::pos2(plot.right() + 10.0, plot.top()),
        egui::vec2(BAR, plot.height()),
    );
    let steps = 50;
    for k in 0..steps {
        let u = (k as f64 + 0.5) / steps as f64;
        let [r, g, b] = colour(u);
        let y_top = bar.bottom() - (k + 1) as f32 / steps as f32 * bar.height();
        let cell = egui::Rect::from_min_max(
            egui::pos2(bar.left(), y_top),
            egui::pos2(bar.right(), y_top + bar.height() / steps as f32 + 0.5),
        );
        painter.rect_filled(cell, 0.0, egui::Color32::from_rgb(r, g, b));
    }
    let font = egui::FontId::proportional(11.0);
    for (v, label) in round_ticks(0.0, CAP_PCT, 5.0) {
        let sy = bar.bottom() - (v / CAP_PCT) as f32 * bar.height();
        let label = if v >= CAP_PCT {
            format!("≥{label}")
        } else {
            label
        };
        painter.text(
            egui::pos2(bar.right() + 4.0, sy),
            egui::Align2::LEFT_CENTER,
            format!("{label} %"),
            font.clone(),
            ink,
        );
    }
}

/// The fastest and the most robust shaper over the box, each with buttons
/// to map it and to run it.
fn recommendation_ui(ui: &mut egui::Ui, p: &mut ExplorePanel, out: &mut Vec<Action>) {
    let Some(maps) = &p.maps else {
        return;
    };
    let r = &maps.recommendation;
    ui.label(format!(
        "Over this box, within {} % everywhere:",
        r.tolerance_pct
    ));
    let find = |name: &Option<String>| {
        name.as_ref()
            .and_then(|n| r.ranking.iter().find(|c| &c.shaper == n))
            .cloned()
    };
    let mut show = None;
    let mut run = None;
    if r.fastest.is_none() {
        ui.colored_label(
            super::style::WARN_COLOR,
            "No shaper stays under the tolerance everywhere in this box \
             (raise the tolerance or narrow the box); the one that comes closest:",
        );
    }
    egui::Grid::new("explore recommendation")
        .num_columns(4)
        .show(ui, |ui| {
            for (what, c) in [
                ("fastest", find(&r.fastest)),
                ("most robust", find(&r.most_robust)),
            ] {
                let Some(c) = c else {
                    continue;
                };
                ui.label(what);
                ui.monospace(format!(
                    "{:<7} delay {:.3} s, worst {:.2} %",
                    c.shaper, c.delay_s, c.worst_pct
                ));
                if ui.small_button("map").clicked() {
                    show = Some(c.shaper.clone());
                }
                if ui.small_button("run it").clicked() {
                    run = Some(c.shaper.clone());
                }
                ui.end_row();
            }
        });
    if let Some(s) = show {
        p.shaper = s;
    }
    out.extend(run.map(|kind| Action::Explore(ExploreAction::Use(kind))));
    ui.horizontal(|ui| {
        if ui.button("back to the design beam").clicked() {
            out.push(Action::Explore(ExploreAction::Pick(maps.design)));
        }
    });
}
