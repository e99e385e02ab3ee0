//! How a command fails: an error with the exit code it deserves (2 for
//! input the user can fix, 1 for a failure at run time).

use beamlab::scene::SceneError;
use beamlab::sim::RunError;

/// An error with the exit code it deserves.
pub(crate) struct Failure {
    /// The process exit code: 2 bad input, 1 failure at run time.
    pub(crate) code: u8,
    /// What went wrong.
    pub(crate) error: anyhow::Error,
}

impl<E: Into<anyhow::Error>> From<E> for Failure {
    fn from(e: E) -> Self {
        let error = e.into();
        // a scene's refusal names its overrides by the command line's
        // flag, and a sealed challenge the commands that probe it
        if let Some(s) = error.downcast_ref::<SceneError>()
            && error.chain().count() == 1
        {
            use beamlab::setting::SaidAs;
            let said = match s {
                SceneError::Sealed { path } => format!(
                    "{path}: a beamlab challenge, whose beam is sealed: probe it with `beamlab challenge experiment {path} --kind tap --csv record.csv`, then `beamlab identify record.csv`"
                ),
                _ => s.said_as(&Flags),
            };
            return Self {
                code: 2,
                error: anyhow::Error::new(BadInput(said)),
            };
        }
        let code = if error.downcast_ref::<SceneError>().is_some()
            || error.downcast_ref::<BadInput>().is_some()
            || error
                .downcast_ref::<beamlab::app::capture::BadOption>()
                .is_some()
        {
            2
        } else if let Some(RunError::Model(beamlab::model::ModelError::OutOfRange { .. })) =
            error.downcast_ref::<RunError>()
        {
            2
        } else if let Some(RunError::Shaper(_) | RunError::Motion(_)) =
            error.downcast_ref::<RunError>()
        {
            2
        } else if let Some(beamlab::render::GpuError::TooLarge { .. }) =
            error.downcast_ref::<beamlab::render::GpuError>()
        {
            2
        } else {
            1
        };
        Self { code, error }
    }
}

#[derive(Debug, thiserror::Error)]
#[error("{0}")]
/// Input the user can fix: exit code 2.
pub(crate) struct BadInput(pub(crate) String);

/// The command line's names for the core's settings: each by its flag
/// (`--time COL`), so a refusal that asks for a setting names the flag
/// that gives it.
pub(crate) struct Flags;

impl beamlab::setting::Speaker for Flags {
    fn setting(&self, setting: &str) -> String {
        beamlab::setting::BadSetting::flag(setting)
    }
}

/// A core error the user can fix, with its settings named by their flags:
/// exit 2.
pub(crate) fn refused(e: &dyn beamlab::setting::SaidAs) -> Failure {
    Failure::from(BadInput(e.said_as(&Flags)))
}
