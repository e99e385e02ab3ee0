//! A figure's parts and its layout: curves, markers and panels, worked
//! out once into rectangles, ticks, legend rows and placed markers that
//! `svg` and `raster` draw alike.

use super::text;
use super::ticks::{Ticks, linear_ticks, log_ticks};

/// One curve.
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Legend name.
    pub name: String,
    /// (x, y) points.
    pub points: Vec<(f64, f64)>,
    /// sRGB colour.
    pub color: [u8; 3],
    /// Dots instead of a line.
    pub dots: bool,
}

/// A vertical line at `x` with a label (a fitted mode: "f1 2.630 Hz, ζ 0.0080").
#[derive(Debug, Clone, PartialEq)]
pub struct Marker {
    /// Where, in the x axis's units.
    pub x: f64,
    /// What it says.
    pub label: String,
}

/// One panel: axes, curves, markers.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// X axis title, with its unit.
    pub x_label: String,
    /// Y axis title, with its unit.
    pub y_label: String,
    /// Logarithmic X axis.
    pub log_x: bool,
    /// Logarithmic Y axis.
    pub log_y: bool,
    /// Curves.
    pub series: Vec<Series>,
    /// Marked x values.
    pub markers: Vec<Marker>,
    /// Height of the plotting area (px).
    pub height_px: f64,
    /// A fixed y tick step (as 90 for a phase in degrees), else round steps.
    pub y_step: Option<f64>,
    /// A fixed y range (axis units) instead of the data's: figures to lay
    /// side by side on one scale (a before and an after). Points above it
    /// are drawn at its top by whoever makes the series.
    pub y_fixed: Option<(f64, f64)>,
}

impl Panel {
    /// A linear panel of the main height with these curves.
    pub fn new(x_label: &str, y_label: &str, series: Vec<Series>) -> Self {
        Self {
            x_label: x_label.into(),
            y_label: y_label.into(),
            log_x: false,
            log_y: false,
            series,
            markers: Vec::new(),
            height_px: MAIN_PANEL_PX,
            y_step: None,
            y_fixed: None,
        }
    }
}

/// A figure: a title over one or more panels.
#[derive(Debug, Clone, PartialEq)]
pub struct Figure {
    /// Title (top left).
    pub title: String,
    /// Panels, top to bottom.
    pub panels: Vec<Panel>,
}

/// The plotting height of a figure's main panel (px).
pub const MAIN_PANEL_PX: f64 = 360.0;
/// The plotting height of a secondary panel (phase, coherence, spectrum).
pub const SIDE_PANEL_PX: f64 = 170.0;

/// Figure width (px).
pub(super) const WIDTH_PX: f64 = 960.0;
/// Band for a one-line title (px).
pub(super) const TITLE_PX: f64 = 36.0;
/// Each further line of the title (px).
pub(super) const TITLE_LINE_PX: f64 = 22.0;
/// Left of the plotting area: room for the y tick labels.
pub(super) const LEFT_PX: f64 = 86.0;
/// Right of the plotting area.
pub(super) const RIGHT_PX: f64 = 24.0;
/// Above a panel's plotting area: its y axis title.
pub(super) const HEADER_PX: f64 = 24.0;
/// Below a panel's plotting area: tick labels, then the x axis title.
pub(super) const FOOTER_PX: f64 = 50.0;
/// Text sizes (px).
pub(super) const TITLE_SIZE: f64 = 17.0;
/// Labels, ticks, legends.
pub(super) const LABEL_SIZE: f64 = 14.0;
/// One legend or marker row (px).
pub(super) const ROW_PX: f64 = 19.0;

/// A value in an axis's units: log10 on a logarithmic axis (None where the
/// value has no logarithm), itself on a linear one.
fn axis_value(v: f64, log: bool) -> Option<f64> {
    if !v.is_finite() {
        None
    } else if log {
        (v > 0.0).then(|| v.log10())
    } else {
        Some(v)
    }
}

/// A marker's label where it is drawn: left edge and row (0 = lowest).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PlacedMarker {
    pub x_px: f64,
    pub label_x_px: f64,
    pub row: usize,
    pub label: String,
}

/// One panel laid out: its plotting rectangle and axes.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct PanelLayout {
    /// Plotting rectangle (px): left, top, right, bottom.
    pub rect: (f64, f64, f64, f64),
    /// Axis ranges in axis units.
    pub x_range: (f64, f64),
    pub y_range: (f64, f64),
    pub x_ticks: Ticks,
    pub y_ticks: Ticks,
    pub log_x: bool,
    pub log_y: bool,
    pub markers: Vec<PlacedMarker>,
}

impl PanelLayout {
    /// Data to pixels; None for a value the axis cannot show (≤ 0 on a log axis).
    pub fn to_px(&self, x: f64, y: f64) -> Option<(f64, f64)> {
        let (ax, ay) = (axis_value(x, self.log_x)?, axis_value(y, self.log_y)?);
        Some(self.axis_to_px(ax, ay))
    }

    /// Axis units to pixels.
    pub fn axis_to_px(&self, ax: f64, ay: f64) -> (f64, f64) {
        let (l, t, r, b) = self.rect;
        (
            l + (ax - self.x_range.0) / (self.x_range.1 - self.x_range.0) * (r - l),
            b - (ay - self.y_range.0) / (self.y_range.1 - self.y_range.0) * (b - t),
        )
    }

    /// The y (px) of marker row `row`'s top edge.
    pub fn marker_row_top(&self, row: usize) -> f64 {
        self.rect.3 - 4.0 - ROW_PX * (row as f64 + 1.0)
    }

    /// The y (px) of legend row `row`'s top edge.
    pub fn legend_row_top(&self, row: usize) -> f64 {
        self.rect.1 + 6.0 + ROW_PX * row as f64
    }
}

/// Extent of finite values; a unit span around a single value.
fn extent(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    });
    if !lo.is_finite() {
        (0.0, 1.0)
    } else if hi - lo <= 1e-12 * lo.abs().max(1e-300) {
        (lo - 0.5 * lo.abs().max(1.0), hi + 0.5 * hi.abs().max(1.0))
    } else {
        (lo, hi)
    }
}

/// Rows for marker labels, lowest first, so that none overlaps another:
/// each label goes right of its line (left where it would leave the panel)
/// in the lowest row with room.
fn place_markers(markers: &[(f64, String)], plot_left: f64, plot_right: f64) -> Vec<PlacedMarker> {
    let mut sorted: Vec<&(f64, String)> = markers.iter().collect();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut row_ends: Vec<f64> = Vec::new();
    sorted
        .into_iter()
        .map(|(x_px, label)| {
            if label.is_empty() {
                // a line without a label takes no row
                return PlacedMarker {
                    x_px: *x_px,
                    label_x_px: *x_px,
                    row: usize::MAX,
                    label: String::new(),
                };
            }
            let w = text::width_px(label, LABEL_SIZE);
            let mut left = x_px + 4.0;
            if left + w > plot_right - 4.0 {
                left = (x_px - 4.0 - w).max(plot_left + 4.0);
            }
            let row = row_ends
                .iter()
                .position(|end| *end + 10.0 <= left)
                .unwrap_or(row_ends.len());
            if row == row_ends.len() {
                row_ends.push(left + w);
            } else {
                row_ends[row] = left + w;
            }
            PlacedMarker {
                x_px: *x_px,
                label_x_px: left,
                row,
                label: label.clone(),
            }
        })
        .collect()
}

/// Lays out one panel whose plotting area starts at `top` px.
fn layout_panel(p: &Panel, top: f64) -> PanelLayout {
    let rect = (LEFT_PX, top, WIDTH_PX - RIGHT_PX, top + p.height_px);
    let points = || p.series.iter().flat_map(|s| s.points.iter());
    let xs = points()
        .filter_map(|(x, _)| axis_value(*x, p.log_x))
        .chain(p.markers.iter().filter_map(|m| axis_value(m.x, p.log_x)));
    let x_range = extent(xs);
    let y_data = p
        .y_fixed
        .unwrap_or_else(|| extent(points().filter_map(|(_, y)| axis_value(*y, p.log_y))));
    let x_px = |ax: f64| rect.0 + (ax - x_range.0) / (x_range.1 - x_range.0) * (rect.2 - rect.0);
    let marks: Vec<(f64, String)> = p
        .markers
        .iter()
        .filter_map(|m| Some((x_px(axis_value(m.x, p.log_x)?), m.label.clone())))
        .collect();
    let markers = place_markers(&marks, rect.0, rect.2);
    // headroom: the legend's rows above the data, the marker rows below it,
    // so neither ever covers a curve
    let named = p.series.iter().filter(|s| !s.name.is_empty()).count();
    let legend_px = if named > 0 {
        ROW_PX * named as f64 + 10.0
    } else {
        0.0
    };
    let marker_rows = markers
        .iter()
        .filter(|m| !m.label.is_empty())
        .map(|m| m.row + 1)
        .max()
        .unwrap_or(0);
    let marker_px = if marker_rows > 0 {
        ROW_PX * marker_rows as f64 + 8.0
    } else {
        0.0
    };
    let data_px = (p.height_px - legend_px - marker_px).max(0.3 * p.height_px);
    let pad = 0.04 * (y_data.1 - y_data.0);
    let per_px = (y_data.1 - y_data.0 + 2.0 * pad) / data_px;
    let y_range = (
        y_data.0 - pad - marker_px * per_px,
        y_data.1 + pad + legend_px * per_px,
    );
    let ticks = |r: (f64, f64), log: bool| {
        if log {
            log_ticks(r.0, r.1)
        } else {
            linear_ticks(r.0, r.1)
        }
    };
    let y_ticks = match p.y_step {
        Some(step) if !p.log_y && step > 0.0 => {
            let (first, last) = (
                (y_range.0 / step).ceil() as i64,
                (y_range.1 / step).floor() as i64,
            );
            (first..=last)
                .map(|k| (k as f64 * step, format!("{}", k as f64 * step)))
                .collect()
        }
        _ => ticks(y_range, p.log_y),
    };
    PanelLayout {
        rect,
        x_ticks: ticks(x_range, p.log_x),
        y_ticks,
        x_range,
        y_range,
        log_x: p.log_x,
        log_y: p.log_y,
        markers,
    }
}

/// The title broken into lines that fit the figure's width: at "; " where
/// it can, else at a space.
pub(crate) fn title_lines(title: &str) -> Vec<String> {
    let room = WIDTH_PX - 24.0;
    let mut lines = Vec::new();
    let mut rest = title.trim().to_string();
    while text::width_px(&rest, TITLE_SIZE) > room {
        let fits = |i: usize| text::width_px(&rest[..i], TITLE_SIZE) <= room;
        let cut = rest
            .match_indices("; ")
            .map(|(i, _)| i + 1)
            .chain(rest.match_indices(' ').map(|(i, _)| i))
            .filter(|&i| i > 0 && fits(i))
            .max_by_key(|&i| (rest[..i].ends_with(';'), i));
        let Some(cut) = cut else { break };
        lines.push(rest[..cut].trim().to_string());
        rest = rest[cut..].trim().to_string();
    }
    lines.push(rest);
    lines
}

/// The whole figure laid out: its size and each panel's layout.
pub(crate) fn layout(f: &Figure) -> ((f64, f64), Vec<PanelLayout>) {
    let mut top = TITLE_PX + TITLE_LINE_PX * (title_lines(&f.title).len() - 1) as f64;
    let panels = f
        .panels
        .iter()
        .map(|p| {
            let l = layout_panel(p, top + HEADER_PX);
            top += HEADER_PX + p.height_px + FOOTER_PX;
            l
        })
        .collect();
    ((WIDTH_PX, top), panels)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_fall_at_round_numbers() {
        let labels = |t: Ticks| t.into_iter().map(|(_, l)| l).collect::<Vec<_>>();
        assert_eq!(labels(linear_ticks(0.269, 47.26)), ["10", "20", "30", "40"]);
        assert_eq!(
            labels(linear_ticks(-0.041, 0.043)),
            ["-0.04", "-0.02", "0", "0.02", "0.04"]
        );
        assert_eq!(
            labels(log_ticks(-6.4, 2.3)),
            [
                "1e-6", "1e-5", "1e-4", "0.001", "0.01", "0.1", "1", "10", "100"
            ]
        );
        // under two decades, 2 and 5 between them
        assert_eq!(
            labels(log_ticks(-3.1, -1.9)),
            ["0.001", "0.002", "0.005", "0.01"]
        );
        assert_eq!(labels(log_ticks(-0.4, 1.2)), ["0.5", "1", "2", "5", "10"]);
    }

    fn marked(xs: &[f64]) -> Panel {
        let mut p = Panel::new(
            "frequency (Hz)",
            "|H| (s²)",
            vec![Series {
                name: "measured".into(),
                points: (1..=400)
                    .map(|i| (0.1 * i as f64, (0.1 * i as f64).sin()))
                    .collect(),
                color: [0, 0, 0],
                dots: false,
            }],
        );
        p.markers = xs
            .iter()
            .map(|x| Marker {
                x: *x,
                label: format!("f {x:.3} Hz, ζ 0.0080"),
            })
            .collect();
        p
    }

    #[test]
    fn marker_labels_never_overlap_and_stay_in_the_panel() {
        let f = Figure {
            title: "t".into(),
            panels: vec![marked(&[2.63, 2.8, 3.0, 16.46, 39.9])],
        };
        let (_, panels) = layout(&f);
        let p = &panels[0];
        let boxes: Vec<(f64, f64, usize)> = p
            .markers
            .iter()
            .map(|m| {
                (
                    m.label_x_px,
                    m.label_x_px + text::width_px(&m.label, LABEL_SIZE),
                    m.row,
                )
            })
            .collect();
        for (i, a) in boxes.iter().enumerate() {
            assert!(
                a.0 >= p.rect.0 && a.1 <= p.rect.2,
                "{a:?} outside {:?}",
                p.rect
            );
            for b in &boxes[i + 1..] {
                assert!(
                    a.2 != b.2 || a.1 <= b.0 || b.1 <= a.0,
                    "{a:?} overlaps {b:?}"
                );
            }
        }
        // three labels near 2.6–3 Hz need three rows
        assert_eq!(boxes.iter().map(|b| b.2).max(), Some(2));
    }

    #[test]
    fn headroom_keeps_legend_and_markers_off_the_data() {
        let f = Figure {
            title: "t".into(),
            panels: vec![marked(&[2.63, 2.8])],
        };
        let (_, panels) = layout(&f);
        let p = &panels[0];
        let legend_bottom = p.legend_row_top(1);
        let marker_top = p.marker_row_top(p.markers.iter().map(|m| m.row).max().unwrap());
        for &(x, y) in &f.panels[0].series[0].points {
            let (_, py) = p.to_px(x, y).unwrap();
            assert!(
                py >= legend_bottom && py <= marker_top,
                "{py} in [{legend_bottom}, {marker_top}]"
            );
        }
    }

    #[test]
    fn a_long_title_wraps_at_its_clauses() {
        let t = "frequency response: f1 3.564 Hz ζ 0.0075, f2 22.34 Hz ζ 0.0075; Seed beam: a 0.5–30 Hz chirp for identification (chirp experiment on the simulated beam, 0.01 noise)";
        let lines = title_lines(t);
        assert_eq!(lines.len(), 2, "{lines:?}");
        assert!(lines[0].ends_with(';'), "{lines:?}");
        assert!(
            lines
                .iter()
                .all(|l| text::width_px(l, TITLE_SIZE) <= WIDTH_PX - 24.0)
        );
        assert_eq!(lines.join(" "), t);
        assert_eq!(title_lines("short"), ["short"]);
    }

    #[test]
    fn a_log_axis_drops_what_has_no_logarithm() {
        let mut p = marked(&[]);
        p.log_x = true;
        p.log_y = true;
        p.series[0].points.push((0.0, 1.0));
        p.series[0].points.push((1.0, -1.0));
        let (_, panels) = layout(&Figure {
            title: "t".into(),
            panels: vec![p],
        });
        let l = &panels[0];
        assert!(l.x_range.0 >= -1.0 - 1e-9 && l.x_range.1 <= 40f64.log10() + 1e-9);
        assert!(l.to_px(0.0, 1.0).is_none() && l.to_px(1.0, -1.0).is_none());
    }
}

#[cfg(test)]
mod frame_tests {
    use super::*;

    #[test]
    fn the_frame_is_unbroken_under_the_tick_labels() {
        let f = Figure {
            title: "t".into(),
            panels: vec![Panel::new(
                "time (s)",
                "deflection (m)",
                vec![Series {
                    name: "a".into(),
                    points: vec![(0.0, -0.05), (12.0, 0.07)],
                    color: [200, 60, 40],
                    dots: false,
                }],
            )],
        };
        let img = f.to_image();
        let (_, panels) = layout(&f);
        let (l, _, r, b) = panels[0].rect;
        let gaps: Vec<u32> = (l as u32..r as u32)
            .filter(|&x| img.get_pixel(x, b as u32).0 == [255, 255, 255])
            .collect();
        assert!(gaps.is_empty(), "white on the frame at x = {gaps:?}");
    }
}
