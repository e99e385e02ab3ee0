//! What the 3D view's pointer holds between frames: the hub's jog target,
//! the beam whose tip is pulled aside, and where each beam can be taken
//! (its clamp, its tip as drawn, the exaggeration it is drawn at), noted
//! from each picture. The sandbox's `pluck` turns the pointer into pulls.

use glam::Vec3;

use crate::model::TipPull;

/// A beam as the pointer takes it, from the last picture.
#[derive(Debug, Clone, Copy)]
pub struct Grip {
    /// Its clamp, the hub's top centre (world m).
    pub root: Vec3,
    /// Its tip as drawn (world m).
    pub tip: Vec3,
    /// The straight beam's tip height (world m): the pull's plane.
    pub straight_tip_z_m: f32,
    /// The factor its deflection is drawn at.
    pub exaggeration: f32,
}

/// What the pointer holds.
#[derive(Debug, Default)]
pub struct PointerHold {
    /// The jog target picked in the 3D view (m), while the hub is dragged.
    pub jog_m: Option<[f64; 2]>,
    /// The beam whose tip is held, while it is.
    pub pulling: Option<Grip>,
    /// A Ctrl+drag that did not start on a tip (said once a drag).
    pub missed: bool,
    /// The deflection last sent (m).
    pub sent_m: Option<[f64; 2]>,
    /// Every beam's grip, as of the last picture.
    pub grips: Vec<Grip>,
}

impl PointerHold {
    /// Notes the picture's beams: `(root, tip)` in world m, drawn at
    /// `exaggeration`, `length_m` long along `axis_sign` (up 1, down −1).
    pub fn note_beams(
        &mut self,
        beams: impl Iterator<Item = (Vec3, Vec3)>,
        exaggeration: f32,
        length_m: f32,
        axis_sign: f32,
    ) {
        self.grips = beams
            .map(|(root, tip)| Grip {
                root,
                tip,
                straight_tip_z_m: root.z + axis_sign * length_m,
                exaggeration,
            })
            .collect();
    }

    /// Whether a tip is held.
    pub fn pulling(&self) -> bool {
        self.pulling.is_some()
    }
}

/// The pull in words: how far aside and by what load.
pub fn pull_words(p: &TipPull) -> String {
    let d = (p.tip_m[0].hypot(p.tip_m[1])) * 1e3;
    let f = p.force_n[0].hypot(p.force_n[1]);
    format!("pulled {d:.1} mm aside by {f:.3} N at the tip")
}
