//! The banner over the 3D view: a run that failed, with reset and undo,
//! or a notice. It is laid over the view's top edge, so nothing moves when
//! it comes and goes; news (a file written) is green and fades, a problem
//! (a file not opened) is red and stays until dismissed.

use super::action::Action;
use super::notice::NOTICE_FADE_S;
use super::style::{ERROR_COLOR, OK_COLOR};
use super::view_state::ViewState;

/// The banner over the 3D view (`view`, points), laid over its top edge so
/// that nothing under it moves: a run that failed (with reset and undo),
/// or a notice (a problem until dismissed; news that fades); and, while a
/// file is read past a glance, the sign that it is (`busy`: what, for how
/// long in s).
pub fn banner_ui(
    ctx: &egui::Context,
    view: egui::Rect,
    state: &mut ViewState,
    busy: Option<(String, f32)>,
) {
    if let Some((what, t)) = &busy {
        busy_ui(ctx, view, what, *t);
    }
    let now = ctx.input(|i| i.time);
    if let Some(n) = &mut state.notice
        && !n.problem
    {
        let since = now - *n.shown_s.get_or_insert(now);
        if since >= NOTICE_FADE_S {
            state.notice = None;
        } else {
            ctx.request_repaint();
        }
    }
    if state.error.is_none() && state.notice.is_none() {
        super::banner_room::shown(ctx, None);
        return;
    }
    let shown = egui::Area::new(egui::Id::unique("beamlab banner"))
        .pivot(egui::Align2::CENTER_TOP)
        .fixed_pos(view.center_top() + egui::vec2(0.0, 8.0))
        .order(egui::Order::Foreground)
        .show(ctx, |ui| {
            ui.set_max_width((view.width() - 40.0).max(200.0));
            if let Some(e) = state.error.clone() {
                egui::Frame::popup(ui.style()).show(ui, |ui| {
                    ui.horizontal_wrapped(|ui| {
                        ui.colored_label(ERROR_COLOR, format!("The run stopped: {e}"));
                        if ui.button("Reset the run").clicked() {
                            state.ask(Action::Reset);
                        }
                        if state.can_undo_scene && ui.button("Undo the last change").clicked() {
                            state.ask(Action::UndoScene);
                        }
                    });
                });
            }
            if let Some(n) = state.notice.clone() {
                // news fades over its last second
                let left = n
                    .shown_s
                    .map_or(1.0, |t| (NOTICE_FADE_S - (now - t)).clamp(0.0, 1.0));
                ui.set_opacity(left as f32);
                egui::Frame::popup(ui.style()).show(ui, |ui| {
                    ui.horizontal_wrapped(|ui| {
                        let colour = if n.problem { ERROR_COLOR } else { OK_COLOR };
                        ui.colored_label(colour, &n.text);
                        if ui.button("Dismiss").clicked() {
                            state.notice = None;
                        }
                    });
                });
            }
        });
    super::banner_room::shown(ctx, Some(shown.response.rect));
}

/// The sign that a file is being read (`what`, for `for_s` so far), at the
/// top of the 3D view (`view`): shown once a read takes longer than a
/// glance, so that a slow one is not taken for a frozen window.
pub fn busy_ui(ctx: &egui::Context, view: egui::Rect, what: &str, for_s: f32) {
    egui::Area::new(egui::Id::unique("beamlab busy"))
        .pivot(egui::Align2::CENTER_TOP)
        .fixed_pos(view.center_top() + egui::vec2(0.0, 12.0))
        .show(ctx, |ui| {
            egui::Frame::popup(ui.style()).show(ui, |ui| {
                ui.horizontal(|ui| {
                    ui.add(egui::Spinner::new());
                    ui.label(format!("reading {what}… {for_s:.1} s"));
                });
            });
        });
    ctx.request_repaint_after(std::time::Duration::from_millis(100));
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_busy_sign_names_the_file_and_the_seconds() {
        let mut h = egui_kittest::Harness::new_ui(|ui| {
            let view = ui.max_rect();
            super::busy_ui(ui.ctx(), view, "long.csv", 1.3);
        });
        // a new area is laid out unseen for a frame, then shown
        h.run_steps(2);
        use egui_kittest::kittest::Queryable as _;
        assert!(h.query_by_label("reading long.csv… 1.3 s").is_some());
    }
}
