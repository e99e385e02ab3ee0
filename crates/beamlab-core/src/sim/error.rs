//! Why a run could not be done: the model, the shaper or the motion refused.

use crate::model::ModelError;
use crate::motion::MotionError;
use crate::shaping::ShaperError;

/// Why a run could not be done.
#[derive(Debug, Clone, thiserror::Error)]
pub enum RunError {
    /// The model refused the parameters or diverged.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The shaper could not be designed.
    #[error(transparent)]
    Shaper(#[from] ShaperError),
    /// The motion could not be planned.
    #[error(transparent)]
    Motion(#[from] MotionError),
}
