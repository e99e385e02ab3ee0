//! What is known about a scene apart from time, computed once: the true
//! beam's natural modes and closed-loop poles, the modes its shaper is
//! designed for, the shaper's design points and impulses, and the warnings
//! they raise. The sandbox builds one per valid edit and every panel, the
//! frame builder and the physics threads read it; the commands build one
//! per scene. All of it is computed on the scene's own Galerkin matrices
//! (`Scene::galerkin`), so an analysis builds no model.

use crate::model::feedback::{Pole, closed_loop_poles_on};
use crate::model::frequencies::{AxisModes, natural_modes_on};
use crate::scene::{Scene, ShaperChoice};
use crate::shaping::Impulse;

use super::command::{
    DesignModes, DesignPoint, design_modes, design_modes_of, design_points_on, designed,
    impulses_on, warnings_from,
};
use super::error::RunError;

/// A scene's analysis (see the module's text). Each part is a `Result`:
/// a scene the loader took can still have a shaper that cannot be designed,
/// and the sandbox shows why in its place.
#[derive(Debug, Clone)]
pub struct Analysis {
    /// The true beam's natural modes, per bending direction.
    pub modes: Result<Vec<AxisModes>, RunError>,
    /// The closed loop's poles on a force-driven hub with a servo (None
    /// otherwise), lowest first.
    pub closed_loop: Result<Option<Vec<Pole>>, RunError>,
    /// The modes the shaper is designed for, per axis (the nominal beam's).
    pub design_modes: Result<DesignModes, RunError>,
    /// The scene's shaper's design points, per axis.
    pub design: Result<[Vec<DesignPoint>; 2], RunError>,
    /// The scene's shaper's impulses, per axis (one unit impulse unshaped).
    pub impulses: Result<[Vec<Impulse>; 2], RunError>,
    /// What is legal but probably not meant (`command::warnings_from`).
    pub warnings: Vec<String>,
}

impl Analysis {
    /// The analysis of a scene.
    pub fn of(scene: &Scene) -> Self {
        let g = scene.galerkin();
        let modes = natural_modes_on(&scene.params, &g).map_err(RunError::from);
        let closed_loop = closed_loop_poles_on(&scene.params, &g).map_err(RunError::from);
        // the nominal beam is the true one unless the scene mistunes it
        let nominal = scene.freq_error == 0.0 && scene.design_tip_mass_kg.is_none();
        let design_modes = match (&modes, &closed_loop) {
            (Ok(m), Ok(p)) if nominal => Ok(design_modes_of(m, p.as_deref())),
            _ => design_modes(scene),
        };
        let mut a = Self {
            modes,
            closed_loop,
            design: Ok([Vec::new(), Vec::new()]),
            impulses: Ok([Vec::new(), Vec::new()]),
            design_modes,
            warnings: Vec::new(),
        };
        a.design = a.design_points(&scene.shaper);
        a.impulses = a.impulses_for(scene, &scene.shaper);
        a.warnings = warnings_from(
            scene,
            a.impulses.as_ref().ok(),
            a.closed_loop.as_ref().ok().and_then(|p| p.as_deref()),
            a.modes.as_deref().ok(),
        );
        a
    }

    /// The design points of another shaper choice on the same beam (the
    /// shaper panel's settings before they are applied, a compare variant).
    pub fn design_points(&self, choice: &ShaperChoice) -> Result<[Vec<DesignPoint>; 2], RunError> {
        if !designed(choice) {
            return Ok([Vec::new(), Vec::new()]);
        }
        Ok(design_points_on(
            self.design_modes.as_ref().map_err(Clone::clone)?,
            choice,
        ))
    }

    /// The impulses of another shaper choice on the same beam.
    pub fn impulses_for(
        &self,
        scene: &Scene,
        choice: &ShaperChoice,
    ) -> Result<[Vec<Impulse>; 2], RunError> {
        if !designed(choice) {
            return impulses_on(scene, choice, &Vec::new());
        }
        match &self.design_modes {
            Ok(m) => impulses_on(scene, choice, m),
            Err(e) => Err(e.clone()),
        }
    }

    /// The first natural mode of the first direction, if the model has one.
    pub fn mode1(&self) -> Option<crate::model::frequencies::NaturalMode> {
        self.modes
            .as_ref()
            .ok()?
            .first()
            .and_then(|a| a.modes.first())
            .copied()
    }
}
