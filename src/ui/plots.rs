//! The bottom panel: a timeline to scrub the run, and egui_plot plots of the
//! tip deflection (x, y, z) and of the hub (command, shaped command, actual)
//! against time, with one time cursor shared by the plots and the 3D view.

use egui_plot::{Legend, Line, Plot, VLine};

/// One time sample of what the plots show (m, s).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PlotSample {
    /// s
    pub t_s: f64,
    /// Tip deflection x, y, z (m).
    pub tip_m: [f64; 3],
    /// Unshaped command x (m).
    pub cmd_x_m: f64,
    /// Shaped command x (m).
    pub ref_x_m: f64,
    /// Hub x (m).
    pub hub_x_m: f64,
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
}

/// Points of a curve drawn in a plot: buckets of equal count, each reduced
/// to its lowest and highest point in time order, so a curve of any length
/// keeps its envelope (no aliasing of a fast ringing) in about
/// `2 * buckets` points. A software rasterizer pays per line segment.
pub fn envelope(points: &[[f64; 2]], buckets: usize) -> Vec<[f64; 2]> {
    if points.len() <= 2 * buckets.max(1) {
        return points.to_vec();
    }
    let per = points.len().div_ceil(buckets.max(1));
    let mut out = Vec::with_capacity(2 * buckets + 2);
    for chunk in points.chunks(per) {
        let (mut lo, mut hi) = (0, 0);
        for (i, p) in chunk.iter().enumerate() {
            if p[1] < chunk[lo][1] {
                lo = i;
            }
            if p[1] > chunk[hi][1] {
                hi = i;
            }
        }
        let (a, b) = if lo <= hi { (lo, hi) } else { (hi, lo) };
        out.push(chunk[a]);
        if b != a {
            out.push(chunk[b]);
        }
    }
    out
}

/// Buckets per curve: about one per two points of plot width.
const BUCKETS: usize = 120;

/// One plot against time, `width` wide, with a cursor at `t_s`.
fn time_plot(
    ui: &mut egui::Ui,
    width: f32,
    id: &str,
    y_label: &str,
    lines: Vec<(String, Vec<[f64; 2]>)>,
    t_s: f64,
) {
    ui.vertical(|ui| {
        ui.set_width(width);
        Plot::new(id)
            .height(ui.available_height().max(80.0))
            .legend(Legend::default())
            .x_axis_label("t (s)")
            .y_axis_label(y_label)
            .allow_scroll(false)
            .show(ui, |p| {
                for (name, pts) in lines {
                    p.line(Line::new(name, envelope(&pts, BUCKETS)));
                }
                p.vline(VLine::new("now", t_s));
            });
    });
}

/// Draws the panel; returns a time the user scrubbed to, if any.
pub fn plots_ui(root: &mut egui::Ui, data: &mut PlotData) -> Option<f64> {
    let mut scrub = None;
    egui::Panel::bottom("plots")
        .resizable(true)
        .default_size(190.0)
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
            ui.horizontal(|ui| {
                ui.checkbox(&mut data.looping, "loop");
                let top = data.duration_s.max(1e-3);
                let l = ui.label("from");
                ui.add(
                    egui::DragValue::new(&mut data.loop_s[0])
                        .range(0.0..=top)
                        .speed(0.01)
                        .suffix(" s"),
                )
                .labelled_by(l.id);
                let l = ui.label("to");
                ui.add(
                    egui::DragValue::new(&mut data.loop_s[1])
                        .range(0.0..=top)
                        .speed(0.01)
                        .suffix(" s"),
                )
                .labelled_by(l.id);
                if ui.button("from now").clicked() {
                    data.loop_s[0] = data.t_s;
                }
                if ui.button("to now").clicked() {
                    data.loop_s[1] = data.t_s;
                }
            });
            let mm = |f: fn(&PlotSample) -> f64| -> Vec<[f64; 2]> {
                data.samples.iter().map(|s| [s.t_s, 1e3 * f(s)]).collect()
            };
            let half = ((ui.available_width() - 8.0) / 2.0).max(40.0);
            ui.horizontal(|ui| {
                let mut tip = vec![
                    ("tip x".to_string(), mm(|s| s.tip_m[0])),
                    ("tip y".to_string(), mm(|s| s.tip_m[1])),
                    ("tip z".to_string(), mm(|s| s.tip_m[2])),
                ];
                for (name, pts) in &data.variants {
                    let pts = pts.iter().map(|p| [p[0], 1e3 * p[1]]).collect();
                    tip.push((format!("tip x, {name}"), pts));
                }
                time_plot(ui, half, "tip deflection", "tip (mm)", tip, data.t_s);
                let hub = vec![
                    ("command".to_string(), mm(|s| s.cmd_x_m)),
                    ("shaped".to_string(), mm(|s| s.ref_x_m)),
                    ("hub".to_string(), mm(|s| s.hub_x_m)),
                ];
                time_plot(ui, half, "hub", "hub x (mm)", hub, data.t_s);
            });
        });
    scrub
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_envelope_keeps_every_extreme_of_a_fast_ringing() {
        // 20 000 samples of a 30 Hz sine over 20 s: a plain step of 40 would alias it
        let pts: Vec<[f64; 2]> = (0..20_000)
            .map(|i| {
                let t = i as f64 * 1e-3;
                [
                    t,
                    (2.0 * std::f64::consts::PI * 30.0 * t).sin() * (-0.1 * t).exp(),
                ]
            })
            .collect();
        let e = envelope(&pts, 240);
        assert!(e.len() <= 480);
        // every sample lies between envelope points less than a bucket away
        // (84 samples = 84 ms here): no ringing is lost between them; a plain
        // every-84th-sample decimation fails the same check (it aliases)
        let bucket_s = 20_000usize.div_ceil(240) as f64 * 1e-3;
        let outside = |kept: &[[f64; 2]]| {
            pts.iter()
                .filter(|p| {
                    let near = kept.iter().filter(|q| (q[0] - p[0]).abs() <= bucket_s);
                    let (lo, hi) = near.fold((f64::MAX, f64::MIN), |(lo, hi), q| {
                        (lo.min(q[1]), hi.max(q[1]))
                    });
                    p[1] < lo || p[1] > hi
                })
                .count()
        };
        assert_eq!(outside(&e), 0);
        let plain: Vec<[f64; 2]> = pts.iter().step_by(84).cloned().collect();
        assert!(outside(&plain) > 1000, "{}", outside(&plain));
        let true_peak = pts.iter().fold(0.0f64, |m, p| m.max(p[1].abs()));
        assert_eq!(e.iter().fold(0.0f64, |m, p| m.max(p[1].abs())), true_peak);
        // time order kept
        assert!(e.windows(2).all(|w| w[0][0] < w[1][0]));
        // short curves pass through unchanged
        assert_eq!(envelope(&pts[..100], 240), pts[..100].to_vec());
    }
}
