//! The sandbox's physics loaded with a new scene and its compare variants,
//! and every panel made to show the scene as it is, from the session's one
//! analysis of it.

use super::super::panels::*;
use super::super::pole_map::pole_map;
use super::super::variants::{variant_programs, variant_rows};
use super::*;

impl Sandbox {
    /// Loads the scene and the compare panel's variants into the physics
    /// threads (each thread is kept and told to load its new program; only a
    /// change in the number of variants starts or stops one).
    pub(super) fn restart(&mut self) {
        let scene = self.session.scene().clone();
        // variant 0 is the scene itself, under whatever shaper and
        // controller it now has
        let c = &mut self.view.compare;
        c.scene_kind = scene.shaper.name();
        c.scene_controller = scene_controller(&scene);
        if c.scene_controller.is_none() {
            // a controller variant needs a servo to switch
            c.extra.iter_mut().for_each(|v| v.controller = None);
        }
        let (programs, table) = self.compare_variants();
        self.physics.side_by_side = self.view.compare.side_by_side;
        self.physics.load(programs);
        self.view.compare.table = table;
    }

    /// The compare panel's variants as programs, labelled (the scene alone
    /// when one cannot be made), and the table: one row per variant (none
    /// for one), or why a variant could not be made.
    pub(super) fn compare_variants(
        &self,
    ) -> (Vec<(String, crate::sim::thread::Program)>, CompareTable) {
        let s = &self.session;
        match variant_programs(s, &self.view.compare.specs()) {
            Err(e) => (vec![(s.scene().shaper.name(), s.program())], Err(e)),
            Ok(v) if v.len() > 1 => {
                let table = variant_rows(s.scene(), &v);
                (v, table)
            }
            Ok(v) => (v, Ok(Vec::new())),
        }
    }

    /// Makes every panel show the scene as it now is: what each shows is
    /// read off the session's analysis, once per change of the scene.
    pub(super) fn sync_panels(&mut self) {
        use crate::motion::MotionSpec;
        let scene = self.session.scene().clone();
        let analysis = self.session.analysis().clone();
        self.view.status = mode_lines(&analysis);
        self.view.warnings = analysis.warnings.iter().map(|w| w.to_string()).collect();
        self.status_base = self.view.status.len();
        let enlarged = self.view.shaper.enlarged;
        self.view.shaper = panel_from_scene(&scene);
        self.view.shaper.enlarged = enlarged;
        self.view.shaper.info = shaper_info(&scene, &analysis, &self.view.shaper);
        self.view
            .scene
            .refresh(scene_values(&scene, self.session.doc()));
        self.view.scene.modes = mode_rows(&analysis);
        self.view.scene.pole_map = pole_map(&scene);
        self.view.scene.modified = self.session.doc().modified;
        match &scene.motion {
            MotionSpec::Path { points_m, .. } => {
                self.view.canvas.show_scene_path("path", points_m.clone())
            }
            MotionSpec::Drawn { points_m, .. } => {
                self.view.canvas.show_scene_path("drawn", points_m.clone())
            }
            _ => {}
        }
        let (planned, shaped) = command_paths(&scene, &analysis);
        self.view.canvas.planned = planned;
        self.view.canvas.shaped = shaped;
        self.view.can_undo_scene = self.session.can_undo();
        self.view.can_redo_scene = self.session.can_redo();
    }
}
