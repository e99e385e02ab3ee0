//! Presentation mode (F11 or `--present`): the panels give way to the 3D
//! view, and a few large readouts, each at least 4 % of the window's height
//! so the back of a lecture hall can read them: the tip deflection now, the
//! residual vibration as % of the unshaped move's, and the shaper in use
//! with its design frequency. A line of small print names the keys. They
//! sit bottom left, over the floor, where no beam label goes.

/// What the readouts say this frame.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Readouts {
    /// Tip deflection now (m), the larger of the two directions.
    pub tip_deflection_m: f64,
    /// The run's residual vibration as % of the unshaped move's, once known.
    pub residual_pct: Option<f64>,
    /// The shaper in use, as the panel names it ("ZV at 3.564 Hz", "none").
    pub shaper: String,
}

/// The readouts' text height as a fraction of the window's.
pub const READOUT_HEIGHT: f32 = 0.055;

/// The readout lines, in order: (label, value).
pub fn readout_lines(r: &Readouts) -> [(String, String); 3] {
    [
        // rounded first, so a tip at rest reads 0.0, not -0.0
        ("tip".into(), {
            let mm = (r.tip_deflection_m * 1e4).round() / 10.0;
            if mm == 0.0 {
                "0.0 mm".into()
            } else {
                format!("{mm:+.1} mm")
            }
        }),
        (
            "residual".into(),
            r.residual_pct
                .map_or("…".into(), |p| format!("{p:.1} % of unshaped")),
        ),
        ("shaper".into(), r.shaper.clone()),
    ]
}

/// The readouts in the normal window: a small box in the 3D view's bottom
/// right corner (`view`, points), over the floor (the beams stand in the
/// middle, the lesson card is top right), with the same lines
/// presentation mode shows large and the analysis's warnings under them.
pub fn readout_box_ui(ctx: &egui::Context, view: egui::Rect, r: &Readouts, warnings: &[String]) {
    if view.width() < 50.0 {
        return;
    }
    egui::Area::new(egui::Id::unique("beamlab readout box"))
        .pivot(egui::Align2::RIGHT_BOTTOM)
        .fixed_pos(view.right_bottom() + egui::vec2(-10.0, -10.0))
        .interactable(false)
        .show(ctx, |ui| {
            egui::Frame::popup(ui.style()).show(ui, |ui| {
                ui.set_max_width((0.45 * view.width()).max(240.0));
                egui::Grid::new("readout box").show(ui, |ui| {
                    for (label, value) in readout_lines(r) {
                        ui.weak(label);
                        ui.monospace(value);
                        ui.end_row();
                    }
                });
                // the gist of each (the side panel has it whole)
                for w in warnings {
                    let gist = w.split(':').next().unwrap_or(w);
                    ui.colored_label(super::style::WARN_COLOR, format!("⚠ warning: {gist}"));
                }
            });
        });
}

/// The share of the view's height kept free above the beams in
/// presentation mode, for their labels.
pub const LABEL_ROOM: f32 = 0.08;

/// The beams' labels' height in presentation mode, as a share of the
/// screen's: readable from the back row.
pub const LABEL_HEIGHT: f32 = 0.032;

/// Draws the readouts over the 3D view, bottom left, and the analysis's
/// warnings under them; returns where they are (points), so the camera
/// frames the beams beside them.
pub fn present_ui(ctx: &egui::Context, r: &Readouts, warnings: &[String]) -> egui::Rect {
    let h = ctx.content_rect().height();
    let big = egui::FontId::proportional((READOUT_HEIGHT * h).max(18.0));
    let small = egui::FontId::proportional((0.022 * h).max(12.0));
    egui::Area::new(egui::Id::unique("beamlab presentation readouts"))
        // bottom left; the camera frames the beams to their right
        .anchor(egui::Align2::LEFT_BOTTOM, egui::vec2(0.02 * h, -0.07 * h))
        .interactable(false)
        .show(ctx, |ui| {
            egui::Frame::new()
                .fill(egui::Color32::from_black_alpha(140))
                .corner_radius(8.0)
                .inner_margin(0.015 * h)
                .show(ui, |ui| {
                    // a long warning wraps instead of widening the box over the beams
                    ui.set_max_width(0.42 * ctx.content_rect().width());
                    egui::Grid::new("readouts")
                        .spacing([0.02 * h, 0.004 * h])
                        .show(ui, |ui| {
                            for (label, value) in readout_lines(r) {
                                ui.label(
                                    egui::RichText::new(label)
                                        .font(big.clone())
                                        .color(egui::Color32::from_gray(170)),
                                );
                                ui.label(
                                    egui::RichText::new(value)
                                        .font(big.clone())
                                        .color(egui::Color32::WHITE),
                                );
                                ui.end_row();
                            }
                        });
                    for w in warnings {
                        ui.label(
                            egui::RichText::new(format!("⚠ {w}"))
                                .font(small.clone())
                                .color(super::style::WARN_COLOR),
                        );
                    }
                    ui.label(
                        egui::RichText::new(
                            "Space play · R reset · 1–4 none, ZV, ZVD, EI · F11 leave",
                        )
                        .font(small)
                        .color(egui::Color32::from_gray(150)),
                    );
                });
        })
        .response
        .rect
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn readouts_read_as_a_person_writes_them() {
        let r = Readouts {
            tip_deflection_m: -0.00002,
            residual_pct: Some(2.0734),
            shaper: "ZV at 3.564 Hz".into(),
        };
        let l = readout_lines(&r);
        assert_eq!(l[0].1, "0.0 mm");
        assert_eq!(l[1].1, "2.1 % of unshaped");
        let l = readout_lines(&Readouts {
            tip_deflection_m: 0.01234,
            ..Default::default()
        });
        assert_eq!((l[0].1.as_str(), l[1].1.as_str()), ("+12.3 mm", "…"));
    }
}
