//! A newcomer's first hour, held: the plots' lines solid at one sample,
//! the side panel's width fixed, the camera reframed on a longer beam,
//! a chosen shaper kind applied at once, one beam per shaper, looping as
//! the checkbox says, a lesson step's length as the loop's, the sensitivity
//! curve's size, ticks and readout, the tooltips, no text under 11 px.

use beamlab::ui::action::Action;
use beamlab::ui::lesson_card::LessonRequest;
use egui_kittest::Harness;
use egui_kittest::kittest::Queryable as _;

use crate::common::{
    TestApp, drag, frames_until, harness, harness_sized, plotted_residual_m, type_into,
};

/// A window's size, in points.
const WINDOW: egui::Vec2 = egui::vec2(1280.0, 800.0);

/// The pieces a curve drawn in blue falls into in `img` over `x` × `y`:
/// its blue pixels (any tint of blue, however faint an anti-aliased edge:
/// blue over red by 15 levels and over green) counted in 8-connected pieces. A solid curve is one piece
/// (or a few where it crosses other lines); a dotted one, hundreds.
fn blue_pieces(
    img: &image::RgbaImage,
    x: std::ops::Range<u32>,
    y: std::ops::Range<u32>,
) -> (usize, usize) {
    let blue = |c: u32, r: u32| {
        let [red, green, blue, _] = img.get_pixel(c, r).0.map(i32::from);
        blue > red + 15 && blue > green
    };
    let (w, h) = (x.len(), y.len());
    let mut seen = vec![false; w * h];
    let (mut pieces, mut pixels) = (0, 0);
    for start in 0..w * h {
        let (c, r) = (x.start + (start % w) as u32, y.start + (start / w) as u32);
        if seen[start] || !blue(c, r) {
            continue;
        }
        pieces += 1;
        let mut stack = vec![start];
        seen[start] = true;
        while let Some(i) = stack.pop() {
            pixels += 1;
            let (ci, ri) = ((i % w) as i64, (i / w) as i64);
            for (dc, dr) in [
                (-1, -1),
                (0, -1),
                (1, -1),
                (-1, 0),
                (1, 0),
                (-1, 1),
                (0, 1),
                (1, 1),
            ] {
                let (cn, rn) = (ci + dc, ri + dr);
                if cn < 0 || rn < 0 || cn >= w as i64 || rn >= h as i64 {
                    continue;
                }
                let j = rn as usize * w + cn as usize;
                if !seen[j] && blue(x.start + cn as u32, y.start + rn as u32) {
                    seen[j] = true;
                    stack.push(j);
                }
            }
        }
    }
    (pieces, pixels)
}

/// Every text shape of the last frame, nested ones too: (position, font
/// sizes, text).
fn texts(h: &Harness<'static, TestApp>) -> Vec<(egui::Pos2, Vec<f32>, String)> {
    fn walk(s: &egui::Shape, out: &mut Vec<(egui::Pos2, Vec<f32>, String)>) {
        match s {
            egui::Shape::Text(t) => out.push((
                t.pos,
                t.galley
                    .job
                    .sections
                    .iter()
                    .map(|s| s.format.font_id.size)
                    .collect(),
                t.galley.text().to_string(),
            )),
            egui::Shape::Vec(v) => v.iter().for_each(|s| walk(s, out)),
            _ => {}
        }
    }
    let mut out = Vec::new();
    for c in &h.output().shapes {
        walk(&c.shape, &mut out);
    }
    out
}

#[test]
fn plot_curves_are_solid_with_the_windows_tessellation() {
    let mut h = harness_sized("seed-1d-beam.toml", WINDOW);
    h.state_mut().sandbox.view.plots.show_legend = false;
    plotted_residual_m(&mut h, 0.0);
    h.run_steps(3);
    // the tip plot's curve (tip x, the first colour), in the left half of
    // the plots under the 3D view
    let view = h.state().sandbox.view3d.rect;
    let x = (view.left() as u32 + 80)..(view.center().x as u32 - 40);
    let y = (view.bottom() as u32 + 90)..(WINDOW.y as u32 - 30);
    let mut pieces = Vec::new();
    for feathering in [true, false] {
        let mut t = beamlab::app::panel_tessellation();
        t.feathering &= feathering;
        h.ctx.tessellation_options_mut(|o| *o = t);
        h.run_steps(2);
        let img = h.render().expect("the harness renders through wgpu");
        let (n, pixels) = blue_pieces(&img, x.clone(), y.clone());
        assert!(pixels > 400, "the curve is in the plot ({pixels} px)");
        pieces.push(n);
    }
    // in one piece but where the other curves cross it (the tip's z, flat
    // at zero, cuts it at each of its ~18 zero crossings; measured: 19
    // pieces), feathered as the window draws it and unfeathered alike:
    // the curves are lines, not egui_plot's bands, which broke into dots
    // unfeathered (266 pieces, measured when the plots drew bands)
    for (n, how) in pieces.iter().zip(["feathered", "unfeathered"]) {
        assert!(*n <= 24, "the {how} curve is in {n} pieces: {pieces:?}");
    }
}

#[test]
fn the_side_panel_keeps_its_width_as_sections_open() {
    let mut h = harness_sized("seed-paper-shapers.toml", WINDOW);
    h.run_steps(3);
    let left = |h: &Harness<'static, TestApp>| h.state().sandbox.view3d.rect.left();
    let before = left(&h);
    assert!(
        (before - beamlab::ui::SIDE_PANEL_WIDTH).abs() < 12.0,
        "the view starts where the panel ends ({before})"
    );
    for section in [
        "Beam",
        "Hub",
        "Motion",
        "Compare",
        "Identify (experiment, record or video)",
        "Lessons",
    ] {
        h.get_by_label(section).click();
        h.run_steps(3);
        assert_eq!(left(&h), before, "opening {section} moved the view");
    }
}

#[test]
fn a_longer_beam_reframes_the_camera_until_the_user_moves_it() {
    let mut h = harness("seed-1d-beam.toml");
    h.run_steps(3);
    let d0 = h.state().sandbox.camera.distance_m;
    h.get_by_label("Beam").click();
    h.run_steps(3);
    type_into(&mut h, "length", "0.6");
    assert!((h.state().scene().params.beam.length_m - 0.6).abs() < 1e-12);
    let d1 = h.state().sandbox.camera.distance_m;
    assert!(
        (d1 / d0 - 0.6 / 0.45).abs() < 0.05,
        "framed on 0.6 m: {d0} → {d1}"
    );
    // orbit: the user's camera is kept through the next edit
    let c = h.state().sandbox.view3d.rect.center();
    drag(
        &mut h,
        &[c, c + egui::vec2(40.0, 10.0), c + egui::vec2(80.0, 20.0)],
    );
    let moved = h.state().sandbox.camera;
    type_into(&mut h, "length", "0.3");
    assert_eq!(h.state().sandbox.camera, moved);
}

#[test]
fn choosing_a_kind_applies_it_with_undo_and_one_beam_per_shaper() {
    let mut h = harness("seed-paper-shapers.toml");
    h.run_steps(3);
    h.get_by_label("kind").click();
    h.run_steps(2);
    h.get_by_label("zvd").click();
    h.run_steps(3);
    let name = |h: &Harness<'static, TestApp>| h.state().scene().shaper.name();
    assert_eq!(name(&h), "zvd", "chosen is applied");
    assert!(!h.state().sandbox.view.shaper.pending);
    assert!(h.state().sandbox.doc().text().contains("kind = \"zvd\""));
    let labels = |h: &Harness<'static, TestApp>| {
        h.state()
            .sandbox
            .variant_snapshots()
            .into_iter()
            .map(|(l, _)| l)
            .collect::<Vec<_>>()
    };
    assert_eq!(labels(&h), ["zvd", "none"]);
    // key 1: unshaped, shown once (the ghost is the scene's own run now)
    h.key_press(egui::Key::Num1);
    h.run_steps(3);
    assert_eq!(name(&h), "none");
    assert_eq!(labels(&h), ["none"]);
    // and the ghost is back with a shaper
    h.key_press(egui::Key::Num2);
    h.run_steps(3);
    assert_eq!(labels(&h), ["zv", "none"]);
    // a design value waits for Apply, and says so
    h.get_by_label("auto f").click();
    h.run_steps(3);
    assert!(h.state().sandbox.view.shaper.pending);
    assert!(h.query_by_label_contains("edited, not applied").is_some());
    h.get_by_label("Apply to the run").click();
    h.run_steps(3);
    assert!(!h.state().sandbox.view.shaper.pending);
}

#[test]
fn the_run_loops_only_when_asked() {
    let mut h = harness("seed-1d-beam.toml");
    let app = h.state_mut();
    app.sandbox.view.speed = 4.0;
    app.sandbox.view.playing = true;
    frames_until(&mut h, |a| !a.sandbox.view.playing);
    let end = h.state().scene().duration_s;
    let t = h.state().sandbox.snapshot().t_s;
    assert!(t >= end - 0.01, "stopped at the run's end ({t} of {end} s)");
    h.run_steps(20);
    assert!(
        h.state().sandbox.snapshot().t_s >= end - 0.01,
        "and stays there"
    );
    // Play at the end starts over
    h.get_by_label("Play").click();
    frames_until(&mut h, |a| a.sandbox.snapshot().t_s < end - 0.5);
    // looping: past its end the run starts again, and keeps playing
    h.state_mut().sandbox.view.plots.looping = true;
    let mut wrapped = false;
    let mut last = 0.0;
    for _ in 0..2000 {
        h.step();
        let t = h.state().sandbox.snapshot().t_s;
        wrapped |= t + 0.5 < last;
        last = t;
        if wrapped {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    assert!(
        wrapped && h.state().sandbox.view.playing,
        "the loop goes round"
    );
}

#[test]
fn a_lesson_step_sets_the_loop_to_its_own_run() {
    let mut h = harness("seed-1d-beam.toml");
    h.run_steps(2);
    let lesson = crate::common::scene_path("lessons/8-feedforward-against-feedback.toml");
    let view = &mut h.state_mut().sandbox.view;
    view.ask(Action::Lesson(LessonRequest::Open(lesson)));
    h.run_steps(3);
    assert_eq!(h.state().sandbox.view.plots.loop_s, [0.0, 4.0]);
    h.state_mut()
        .sandbox
        .view
        .ask(Action::Lesson(LessonRequest::Go(4)));
    h.run_steps(3);
    assert_eq!(h.state().scene().duration_s, 8.0);
    assert_eq!(
        h.state().sandbox.view.plots.loop_s,
        [0.0, 8.0],
        "step 5 runs 8 s"
    );
    // a span the user picked is theirs (cut to the run where it is longer)
    h.state_mut().sandbox.view.plots.loop_s = [1.0, 6.0];
    h.state_mut()
        .sandbox
        .view
        .ask(Action::Lesson(LessonRequest::Go(0)));
    h.run_steps(3);
    assert_eq!(h.state().sandbox.view.plots.loop_s, [1.0, 4.0]);
}

#[test]
fn the_sensitivity_curve_reads_at_300_px_with_quarter_ticks_and_a_readout() {
    let mut h = harness_sized("seed-paper-shapers.toml", WINDOW);
    h.run_steps(3);
    let rect = h
        .state()
        .sandbox
        .view
        .shaper
        .curve_rect
        .expect("the curve is drawn");
    assert!(rect.width() >= 300.0, "{} px wide", rect.width());
    // its tick labels: every 0.25 of f / f_design
    let labels: Vec<String> = texts(&h)
        .into_iter()
        .filter(|(at, _, _)| rect.expand(30.0).contains(*at))
        .map(|(_, _, t)| t)
        .collect();
    for tick in ["0.25", "0.5", "0.75", "1", "1.25"] {
        assert!(
            labels.iter().any(|t| t == tick),
            "tick {tick} in {labels:?} {rect:?} {:?}",
            texts(&h)
                .iter()
                .filter(|t| t.0.y > 700.0)
                .collect::<Vec<_>>()
        );
    }
    // hover: V at the pointer, read off the curve
    let at = egui::pos2(rect.left() + 0.6 * rect.width(), rect.center().y);
    h.hover_at(at);
    h.run_steps(2);
    let s = &h.state().sandbox.view.shaper;
    let (x, v) = s.hover.expect("a readout under the pointer");
    let expected = beamlab::ui::shaper_panel::v_at(&s.info.curve, x).unwrap();
    assert_eq!(v, expected);
    assert!(
        h.query_by_label_contains(&format!("V = {v:.2} %"))
            .is_some(),
        "the readout shows it"
    );
    // and it can be enlarged
    h.get_by_label("enlarge").click();
    h.run_steps(3);
    assert!(h.query_by_label("Sensitivity curve").is_some());
}

#[test]
fn every_metric_and_kind_has_a_tooltip() {
    for k in beamlab::ui::shaper_panel::kinds() {
        assert!(beamlab::shaping::kind_summary(k).is_some(), "{k}");
    }
    let mut h = harness("seed-paper-shapers.toml");
    h.ctx.all_styles_mut(|s| s.interaction.tooltip_delay = 0.0);
    h.run_steps(3);
    for (label, tip) in beamlab::ui::shaper_panel::FIGURE_TIPS {
        h.get_by_label(label).hover();
        h.run_steps(3);
        assert!(
            h.query_by_label(tip).is_some(),
            "hovering {label} shows its tooltip"
        );
        h.hover_at(egui::pos2(900.0, 200.0));
        h.run_steps(3);
    }
    // the compare table's heads
    h.get_by_label("Compare").click();
    frames_until(&mut h, |a| {
        a.sandbox
            .view
            .compare
            .table
            .as_ref()
            .is_ok_and(|t| !t.is_empty())
    });
    h.run_steps(3);
    for (label, _, tip) in &beamlab::ui::compare_panel::METRIC_TIPS[..5] {
        h.query_all_by_label(label)
            .rfind(|n| n.rect().left() < beamlab::ui::SIDE_PANEL_WIDTH)
            .expect("the head")
            .hover();
        h.run_steps(3);
        assert!(h.query_by_label(tip).is_some(), "{label}");
        h.hover_at(egui::pos2(900.0, 200.0));
        h.run_steps(3);
    }
}

#[test]
fn no_text_is_under_11_px() {
    let mut h = harness_sized("seed-paper-shapers.toml", WINDOW);
    h.run_steps(3);
    let app = h.state_mut();
    let _ = app.sandbox.frame();
    h.run_steps(2);
    let sizes: Vec<(f32, String)> = texts(&h)
        .into_iter()
        .flat_map(|(_, sizes, t)| sizes.into_iter().map(move |s| (s, t.clone())))
        .collect();
    assert!(sizes.len() > 50);
    let small: Vec<_> = sizes
        .iter()
        .filter(|(s, _)| *s < beamlab::ui::SMALLEST_TEXT)
        .collect();
    assert!(small.is_empty(), "{small:?}");
}

#[test]
fn banners_lie_over_the_view_and_news_fades() {
    let mut h = harness_sized("seed-paper-shapers.toml", WINDOW);
    h.run_steps(3);
    let rect = h.state().sandbox.view3d.rect;
    h.state_mut().sandbox.view.notice =
        Some(beamlab::ui::Notice::ok("screenshot written to x.png"));
    h.run_steps(3);
    assert!(h.query_by_label("screenshot written to x.png").is_some());
    assert_eq!(
        h.state().sandbox.view3d.rect,
        rect,
        "nothing under the banner moved"
    );
    // news is gone after its time; a problem stays until dismissed
    h.run_steps((beamlab::ui::NOTICE_FADE_S * 70.0) as usize);
    assert!(h.state().sandbox.view.notice.is_none());
    h.state_mut().sandbox.view.notice = Some(beamlab::ui::Notice::problem("not opened: x.toml"));
    h.run_steps((beamlab::ui::NOTICE_FADE_S * 70.0) as usize);
    assert!(h.query_by_label("not opened: x.toml").is_some());
    h.get_by_label("Dismiss").click();
    h.run_steps(3);
    assert!(h.state().sandbox.view.notice.is_none());
}

#[test]
fn f1_opens_start_here_with_the_lessons_and_the_docs() {
    let mut h = harness_sized("seed-paper-shapers.toml", WINDOW);
    h.run_steps(3);
    h.key_press(egui::Key::F1);
    h.run_steps(3);
    assert!(h.query_by_label("Start here").is_some());
    for (path, _) in beamlab::ui::DOCS {
        assert!(h.query_by_label(path).is_some(), "{path}");
        let on_disk = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
        assert!(on_disk.is_file(), "{path} is in the repository");
    }
    // a lesson opens from the help
    h.get_by_label("2. ZV: two impulses cancel").click();
    h.run_steps(3);
    assert_eq!(
        h.state().sandbox.features.lessons.view.title.as_deref(),
        Some("2. ZV: two impulses cancel")
    );
}

/// The beams' and rails' framing points of the sandbox's picture, on
/// screen (points), and the view.
fn framed_on_screen(h: &mut Harness<'static, TestApp>) -> (Vec<egui::Pos2>, egui::Rect) {
    let app = h.state_mut();
    let frame = app.sandbox.frame();
    let sb = &app.sandbox;
    let view = sb.view3d.rect;
    let scene = sb.scene();
    let points = beamlab::frame::framing_points(
        &frame,
        scene.params.beam.length_m as f32,
        scene.params.gravity.axis_sign() as f32,
    );
    let (w, hh) = (view.width() as u32, view.height() as u32);
    let px = points
        .iter()
        .map(|p| {
            let (x, y) = sb
                .camera
                .project(*p, w, hh)
                .expect("in front of the camera");
            view.min + egui::vec2(x, y)
        })
        .collect();
    (px, view)
}

/// Presentation mode's framing held: the beams and rails (`px`, four
/// points a beam) span half the view's height at least, all in sight, and
/// none of them under `covers` (the readouts, the card, a curve).
fn assert_framed(px: &[egui::Pos2], view: egui::Rect, covers: &[egui::Rect]) {
    let (top, bottom) = px
        .iter()
        .fold((f32::MAX, f32::MIN), |(t, b), p| (t.min(p.y), b.max(p.y)));
    assert!(
        bottom - top >= 0.5 * view.height(),
        "the beams span {:.0} of {:.0} points",
        bottom - top,
        view.height()
    );
    assert!(px.iter().all(|p| view.contains(*p)), "all in sight: {px:?}");
    // the beams stand between these points, the rails run between their ends
    for lane in px.chunks(4).map(egui::Rect::from_points) {
        for c in covers {
            assert!(!lane.intersects(*c), "{lane:?} under {c:?}");
        }
    }
}

#[test]
fn presentation_mode_frames_the_beams_for_the_back_row() {
    let mut h = harness_sized("seed-paper-shapers.toml", egui::vec2(1920.0, 1080.0));
    h.state_mut().sandbox.view.present = true;
    for _ in 0..6 {
        h.run_steps(1);
        let _ = h.state_mut().sandbox.frame();
    }
    let (px, view) = framed_on_screen(&mut h);
    assert_eq!(px.len(), 8, "two beams, each on its rails");
    let readouts = h
        .state()
        .sandbox
        .readout_rect
        .expect("the readouts are drawn");
    assert_framed(&px, view, &[readouts]);
    // each beam named by its shaper, at 3 % of the screen's height
    let labels = h
        .state()
        .sandbox
        .beam_labels()
        .iter()
        .map(|(n, _)| n.clone())
        .collect::<Vec<_>>();
    assert_eq!(labels, ["zv", "none"]);
    h.run_steps(1);
    let content = h.ctx.content_rect().height();
    for name in ["zv", "none"] {
        let sizes: Vec<f32> = texts(&h)
            .into_iter()
            .filter(|(_, _, t)| t == name)
            .flat_map(|(_, s, _)| s)
            .collect();
        assert!(
            sizes.iter().any(|s| *s >= 0.03 * content),
            "{name}: {sizes:?} against {content}"
        );
    }
    // a lesson step that points at the sensitivity curve shows it, and the
    // beams are framed clear of it, the readouts and the card
    let lesson = crate::common::scene_path("lessons/3-robustness-mistuned.toml");
    h.state_mut()
        .sandbox
        .view
        .ask(Action::Lesson(LessonRequest::Open(lesson)));
    for _ in 0..8 {
        h.run_steps(1);
        let _ = h.state_mut().sandbox.frame();
    }
    assert!(
        h.query_by_label("sensitivity of the shaper in use")
            .is_some()
    );
    let (px, view) = framed_on_screen(&mut h);
    let sb = &h.state().sandbox;
    let covers = [
        sb.readout_rect.unwrap(),
        sb.features.lessons.card_rect().expect("the card"),
    ];
    assert_framed(&px, view, &covers);
    // the card's words are sized for the back row too: its text's lines
    // at least PRESENT_CARD_TEXT of the window's height, its title larger
    let step = sb.features.lessons.view.steps[0].clone();
    let content = h.ctx.content_rect().height();
    let body = beamlab::ui::lesson_card::PRESENT_CARD_TEXT;
    for (words, at_least) in [(&step.title, 1.3 * body), (&step.text, body)] {
        let r = h.get_by_label(words).rect();
        assert!(
            r.height() >= at_least * content,
            "{words:?}: {} high against {content}",
            r.height()
        );
    }
}

/// Presses "Run experiment" and returns what it found.
fn run_experiment(h: &mut Harness<'static, TestApp>) -> beamlab::ui::IdentOutcome {
    h.get_by_label("Run experiment").click();
    h.run_steps(3);
    h.state()
        .sandbox
        .features
        .identify
        .state
        .outcome
        .clone()
        .expect("an outcome")
}

#[test]
fn identify_says_what_it_found_and_what_it_set() {
    let mut h = harness("seed-zv-shaped.toml");
    h.run_steps(3);
    h.get_by_label("Identify (experiment, record or video)")
        .click();
    h.run_steps(3);
    // a noise-free decay: no SNR figure that means nothing
    h.state_mut().sandbox.features.identify.state.noise = 0.0;
    h.run_steps(2);
    let o = run_experiment(&mut h);
    assert!(o.error.is_none(), "{:?}", o.error);
    assert!(o.modes[0].snr_db > 120.0, "{}", o.modes[0].snr_db);
    assert!(
        h.query_all_by_label_contains("SNR > 120 dB")
            .next()
            .is_some()
    );
    // a chirp with 1 % noise: the candidates left out in one line, folded
    h.state_mut().sandbox.features.identify.state.noise = 0.01;
    h.get_by_label("chirp 0.5–30 Hz").click();
    h.run_steps(2);
    let o = run_experiment(&mut h);
    assert!(o.left_out.len() >= 2, "{:?}", o.left_out);
    let line = format!("{} candidate(s) left out", o.left_out.len());
    assert!(h.query_by_label(&line).is_some());
    assert!(h.query_by_label(&o.left_out[0]).is_none(), "folded");
    h.get_by_label("Use f1, ζ1 for the shaper").click();
    h.run_steps(3);
    let m1 = &o.modes[0];
    let said = format!(
        "✔ the zv shaper is now designed at {:.4} Hz, ζ = {:.5}",
        m1.freq_hz, m1.damping_ratio
    );
    assert!(h.query_by_label(&said).is_some(), "{said}");
    // and it is what the run uses
    let (f, z) = crate::common::designed_mode(&h);
    assert!((f - m1.freq_hz).abs() < 1e-9);
    assert!((z - m1.damping_ratio).abs() < 1e-12);
}

#[test]
fn explore_docks_beside_the_view_instead_of_covering_it() {
    let mut h = harness_sized("seed-paper-shapers.toml", WINDOW);
    h.run_steps(3);
    let before = h.state().sandbox.view3d.rect;
    h.get_by_label("Explore…").click();
    h.run_steps(3);
    let after = h.state().sandbox.view3d.rect;
    assert!(
        h.query_by_label("Explore: the shaper on another beam")
            .is_some()
    );
    assert_eq!(after.left(), before.left());
    assert!(
        (before.right() - after.right() - beamlab::ui::explore_panel::PANEL_WIDTH).abs() < 20.0,
        "the view gives the panel its width: {before:?} → {after:?}"
    );
    h.get_by_label("Close").click();
    h.run_steps(3);
    assert_eq!(h.state().sandbox.view3d.rect, before);
}

#[test]
fn a_lesson_from_the_menu_plays_and_another_scene_puts_its_card_away() {
    let mut h = harness("seed-1d-beam.toml");
    h.run_steps(2);
    // paused, as after a run ended or the space bar
    h.state_mut().sandbox.view.playing = false;
    let lesson = crate::common::scene_path("lessons/1-why-a-fast-move-rings.toml");
    h.state_mut()
        .sandbox
        .view
        .ask(Action::Lesson(LessonRequest::Open(lesson)));
    h.run_steps(3);
    assert!(h.state().sandbox.view.playing, "the step runs");
    assert!(h.state().sandbox.features.lessons.view.active());
    h.state_mut()
        .sandbox
        .view
        .ask(Action::Open(crate::common::scene_path(
            "seed-zv-shaped.toml",
        )));
    h.run_steps(3);
    assert!(
        !h.state().sandbox.features.lessons.view.active(),
        "the card goes"
    );
    assert!(
        !h.state().sandbox.features.lessons.view.available.is_empty(),
        "the menu keeps its lessons"
    );
}
