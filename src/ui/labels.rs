//! Labels in the 3D view that never cover each other: each wants a place
//! just above its anchor (a beam's tip), and one that would overlap a label
//! already placed is stacked above it instead, as when overlaid beams share
//! a tip.

/// Places labels of the given sizes, each centred just above its anchor
/// (screen points), in order; returns their rectangles, none overlapping.
pub fn stack_labels(wanted: &[(egui::Pos2, egui::Vec2)]) -> Vec<egui::Rect> {
    let mut placed: Vec<egui::Rect> = Vec::with_capacity(wanted.len());
    for &(anchor, size) in wanted {
        let mut r =
            egui::Rect::from_center_size(anchor - egui::vec2(0.0, 6.0 + 0.5 * size.y), size);
        // moving up only, past each label it meets: ends after at most all of them
        while let Some(hit) = placed.iter().find(|p| p.expand(1.0).intersects(r)) {
            r = r.translate(egui::vec2(0.0, hit.min.y - r.max.y - 2.0));
        }
        placed.push(r);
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
        let r = stack_labels(&[(tip, size), (tip, size), (tip + egui::vec2(3.0, 1.0), size)]);
        for (i, a) in r.iter().enumerate() {
            for b in &r[i + 1..] {
                assert!(!a.intersects(*b), "{a:?} and {b:?} overlap");
            }
        }
        // the first sits just above its tip, the others above it
        assert!((r[0].max.y - (tip.y - 6.0)).abs() < 1e-3);
        assert!(r[1].max.y <= r[0].min.y && r[2].max.y <= r[1].min.y);
        // labels far apart are not moved
        let apart = stack_labels(&[(tip, size), (tip + egui::vec2(200.0, 0.0), size)]);
        assert_eq!(apart[0].min.y, apart[1].min.y);
    }
}
