//! Labels in the 3D view that never cover each other: each wants a place
//! just above its anchor (a beam's tip), and one that would overlap a label
//! already placed is stacked above it instead, as when overlaid beams share
//! a tip.

/// Places labels of the given sizes, each centred just above its anchor
/// (screen points), in order, inside `area` (the 3D view): where there is
/// no room above (a tall beam's tip at the view's top edge), below it;
/// returns their rectangles, none overlapping.
pub fn stack_labels(wanted: &[(egui::Pos2, egui::Vec2)], area: egui::Rect) -> Vec<egui::Rect> {
    let mut placed: Vec<egui::Rect> = Vec::with_capacity(wanted.len());
    let gap = |size: egui::Vec2| egui::vec2(0.0, 6.0 + 0.5 * size.y);
    for &(anchor, size) in wanted {
        let mut r = egui::Rect::from_center_size(anchor - gap(size), size);
        // moving up only, past each label it meets: ends after at most all of them
        while let Some(hit) = placed.iter().find(|p| p.expand(1.0).intersects(r)) {
            r = r.translate(egui::vec2(0.0, hit.min.y - r.max.y - 2.0));
        }
        if r.min.y < area.min.y {
            // no room above: below the anchor, moving down past the others
            r = egui::Rect::from_center_size(anchor + gap(size), size);
            while let Some(hit) = placed.iter().find(|p| p.expand(1.0).intersects(r)) {
                r = r.translate(egui::vec2(0.0, hit.max.y - r.min.y + 2.0));
            }
        }
        // inside the area, whatever the anchor (a tip off the view's edge)
        let dx = (area.min.x - r.min.x).max(0.0) + (area.max.x - r.max.x).min(0.0);
        let dy = (area.min.y - r.min.y).max(0.0);
        placed.push(r.translate(egui::vec2(dx, dy)));
    }
    placed
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_at_one_tip_stack_and_apart_stay_put() {
        let size = egui::vec2(40.0, 16.0);
        let tip = egui::pos2(300.0, 200.0);
        let view = egui::Rect::from_min_size(egui::Pos2::ZERO, egui::vec2(800.0, 600.0));
        let r = stack_labels(
            &[(tip, size), (tip, size), (tip + egui::vec2(3.0, 1.0), size)],
            view,
        );
        for (i, a) in r.iter().enumerate() {
            for b in &r[i + 1..] {
                assert!(!a.intersects(*b), "{a:?} and {b:?} overlap");
            }
        }
        // the first sits just above its tip, the others above it
        assert!((r[0].max.y - (tip.y - 6.0)).abs() < 1e-3);
        assert!(r[1].max.y <= r[0].min.y && r[2].max.y <= r[1].min.y);
        // labels far apart are not moved
        let apart = stack_labels(&[(tip, size), (tip + egui::vec2(200.0, 0.0), size)], view);
        assert_eq!(apart[0].min.y, apart[1].min.y);
    }

    #[test]
    fn a_label_with_no_room_above_its_tip_goes_below_it_and_stays_in_the_view() {
        let size = egui::vec2(90.0, 16.0);
        let view = egui::Rect::from_min_size(egui::pos2(400.0, 0.0), egui::vec2(800.0, 500.0));
        // two tips near the view's top, one at its left edge
        let tips = [
            egui::pos2(600.0, 8.0),
            egui::pos2(600.0, 8.0),
            egui::pos2(405.0, 300.0),
        ];
        let r = stack_labels(&tips.map(|t| (t, size)), view);
        for (i, a) in r.iter().enumerate() {
            assert!(view.contains_rect(*a), "{a:?} is cut by the view's edge");
            for b in &r[i + 1..] {
                assert!(!a.intersects(*b), "{a:?} and {b:?} overlap");
            }
        }
        assert!(r[0].min.y > tips[0].y, "below its tip");
        assert!(r[1].min.y >= r[0].max.y, "the next below it");
    }
}
