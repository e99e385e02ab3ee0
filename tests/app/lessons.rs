//! The lessons' words against the screen: every label a lesson quotes
//! ('Tap the tip', 'residual') is found in the sandbox, under that label,
//! at the step that quotes it, with only the sections that step opens, and
//! in sight in a 1280×800 window: inside it (the side panel scrolled to
//! what the step opened, not below the fold) and not under the lesson's
//! card; a step that says "press 'X'" gets X pressed, as a student would,
//! before the next step is checked. Every shipped lesson, every step.

use beamlab::scene::lesson::Lesson;
use beamlab::ui::action::Action;
use beamlab::ui::lesson_card::LessonRequest;
use egui_kittest::kittest::{NodeT as _, Queryable as _};

use crate::common::{frames_until, harness_sized};

/// The labels quoted in `text`: between single quotes that open after a
/// space or a bracket and close before a space or punctuation (so the
/// apostrophes of "beam's" and "ZVD's" are not quotes).
fn quoted(text: &str) -> Vec<String> {
    let chars: Vec<char> = text.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let opens = chars[i] == '\''
            && (i == 0 || chars[i - 1].is_whitespace() || "([".contains(chars[i - 1]));
        if opens
            && let Some(len) = chars[i + 1..].iter().enumerate().position(|(k, &c)| {
                c == '\''
                    && chars
                        .get(i + 2 + k)
                        .is_none_or(|n| n.is_whitespace() || ",.;:)?!".contains(*n))
            })
        {
            out.push(chars[i + 1..i + 1 + len].iter().collect());
            i += len + 2;
            continue;
        }
        i += 1;
    }
    out
}

#[test]
fn quotes_are_told_from_apostrophes() {
    assert_eq!(
        quoted("The beam's 'tip deflection' plot; press 'Tap the tip'. ZVD's 'delay'."),
        ["tip deflection", "Tap the tip", "delay"]
    );
    assert_eq!(quoted("('strain') and 'a b', c"), ["strain", "a b"]);
}

/// The labels a step asks the student to press ("press 'X'").
fn pressed(text: &str) -> Vec<String> {
    let lower = text.to_lowercase();
    quoted(text)
        .into_iter()
        .filter(|l| lower.contains(&format!("press '{}'", l.to_lowercase())))
        .collect()
}

#[test]
fn every_label_a_lesson_quotes_is_on_screen_at_its_step() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    let lessons = beamlab::scene::lesson::lessons_in(&dir);
    assert!(lessons.len() >= 9, "the shipped lessons are found");
    let mut checked = 0;
    for lesson in lessons {
        let lesson: Lesson = lesson.expect("every shipped lesson opens");
        // a laptop's window: what a step names must be in sight there
        let mut h = harness_sized("seed-1d-beam.toml", egui::vec2(1280.0, 800.0));
        h.run_steps(2);
        for (k, step) in lesson.steps.iter().enumerate() {
            let request = if k == 0 {
                LessonRequest::Open(lesson.path.clone())
            } else {
                LessonRequest::Go(k)
            };
            h.state_mut().sandbox.view.ask(Action::Lesson(request));
            h.run_steps(3);
            frames_until(&mut h, |a| a.sandbox.runs_current());
            h.run_steps(3);
            let lessons = &h.state().sandbox.features.lessons;
            assert_eq!(lessons.view.error, None, "{}", lesson.title);
            assert_eq!(lessons.view.step, k);
            let words = [
                Some(step.text.as_str()),
                step.question.as_deref(),
                step.watch.as_deref(),
            ];
            for text in words.into_iter().flatten() {
                for label in quoted(text) {
                    // the card itself quotes it: that is not the label
                    let quote = format!("'{label}'");
                    let screen = h.ctx.content_rect();
                    let card = h.state().sandbox.features.lessons.card_rect();
                    let found: Vec<egui::Rect> = h
                        .query_all_by_label_contains(&label)
                        .filter(|n| {
                            !n.accesskit_node()
                                .label()
                                .unwrap_or_default()
                                .contains(&quote)
                        })
                        .map(|n| n.rect())
                        .collect();
                    let where_ = format!(
                        "{} step {} (\"{}\") names '{label}'",
                        lesson.title,
                        k + 1,
                        step.title
                    );
                    assert!(
                        !found.is_empty(),
                        "{where_}, which the screen does not show"
                    );
                    // in sight: inside the window, and not under the card
                    assert!(
                        found
                            .iter()
                            .any(|r| screen.contains_rect(*r)
                                && card.is_none_or(|c| !c.intersects(*r))),
                        "{where_}, shown out of sight at {found:?} (window {screen:?}, card {card:?})"
                    );
                    checked += 1;
                }
                for label in pressed(text) {
                    h.query_all_by_label(&label)
                        .next()
                        .unwrap_or_else(|| panic!("'{label}' to press"))
                        .click();
                    h.run_steps(3);
                }
            }
        }
    }
    assert!(checked >= 30, "the lessons quote their labels ({checked})");
}

#[test]
fn in_a_small_window_the_card_leaves_every_beams_tip_in_sight() {
    // 1024×700: the card, at its least width, would stand over the beams
    // in the view's middle; the camera frames them beside it instead
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes");
    for lesson in beamlab::scene::lesson::lessons_in(&dir) {
        let lesson: Lesson = lesson.expect("every shipped lesson opens");
        let mut h = harness_sized("seed-1d-beam.toml", egui::vec2(1024.0, 700.0));
        h.run_steps(2);
        h.state_mut()
            .sandbox
            .view
            .ask(Action::Lesson(LessonRequest::Open(lesson.path.clone())));
        h.run_steps(3);
        frames_until(&mut h, |a| a.sandbox.runs_current());
        h.run_steps(3);
        // the window's picture of this frame, as it draws it
        let _ = h.state_mut().sandbox.frame();
        let sb = &h.state().sandbox;
        let card = sb.features.lessons.card_rect().expect("the card");
        let view = sb.view3d.rect;
        let tips = sb.tips_on_screen();
        assert!(!tips.is_empty(), "{}", lesson.title);
        for tip in tips {
            assert!(
                view.contains(tip) && !card.expand(8.0).contains(tip),
                "{}: a tip at {tip:?} (view {view:?}, card {card:?})",
                lesson.title
            );
        }
    }
}
