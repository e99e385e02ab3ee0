//! The sandbox's physics restarted for a new scene and its compare variants,
//! and every panel made to show the scene as it is.

use crate::scene::Scene;

use super::super::panels::*;
use super::super::physics::Physics;
use super::super::pole_map::pole_map;
use super::super::variants::{variant_rows, variant_scenes};
use super::*;

impl Sandbox {
    /// Starts the physics again for the scene and the compare panel's variants.
    pub(super) fn restart(&mut self, scene: &Scene) {
        // variant 0 is the scene itself, under whatever shaper and
        // controller it now has
        let c = &mut self.view.compare;
        c.scene_kind = scene.shaper.name();
        c.scene_controller = scene_controller(scene);
        if c.scene_controller.is_none() {
            // a controller variant needs a servo to switch
            c.extra.iter_mut().for_each(|v| v.controller = None);
        }
        let (variants, table) = self.compare_variants(scene);
        self.physics = Physics::start(
            variants,
            self.view.compare.side_by_side,
            repaint_with(&self.ctx),
        );
        self.view.compare.table = table;
    }

    /// The compare panel's variants as scenes (the scene alone when one
    /// cannot be made), and the table: one row per variant (none for one),
    /// or why a variant could not be made.
    pub(super) fn compare_variants(&self, scene: &Scene) -> (Vec<(String, Scene)>, CompareTable) {
        match variant_scenes(scene, &self.doc, &self.view.compare.specs()) {
            Err(e) => (vec![(scene.shaper.name(), scene.clone())], Err(e)),
            Ok(v) if v.len() > 1 => {
                let table = variant_rows(scene, &v);
                (v, table)
            }
            Ok(v) => (v, Ok(Vec::new())),
        }
    }

    /// Makes every panel show the scene as it now is.
    pub(super) fn sync_panels(&mut self, scene: &Scene) {
        use crate::motion::MotionSpec;
        self.view.status = mode_lines(scene);
        self.view.status.extend(
            crate::sim::command::scene_warnings(scene)
                .into_iter()
                .map(|w| format!("warning: {w}")),
        );
        self.status_base = self.view.status.len();
        self.view.shaper = panel_from_scene(scene);
        self.view.shaper.info = shaper_info(scene, &self.view.shaper);
        self.view.scene.refresh(scene_values(scene, &self.doc));
        self.view.scene.modes = mode_rows(scene);
        self.view.scene.pole_map = pole_map(scene);
        self.view.scene.modified = self.doc.modified;
        match &scene.motion {
            MotionSpec::Path { points_m, .. } => {
                self.view.canvas.show_scene_path("path", points_m.clone())
            }
            MotionSpec::Drawn { points_m, .. } => {
                self.view.canvas.show_scene_path("drawn", points_m.clone())
            }
            _ => {}
        }
        let (planned, shaped) = command_paths(scene);
        self.view.canvas.planned = planned;
        self.view.canvas.shaped = shaped;
        self.view.can_undo_scene = !self.scene_undo.is_empty();
    }
}
