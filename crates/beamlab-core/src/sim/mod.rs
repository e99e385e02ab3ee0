//! Runs of a scene: the (shaped) command (`command`), the one loop that steps
//! the model at the scene's fixed dt (`stepper`), a run's samples (`run`), and the metrics a run
//! produces (`metrics`). The physics thread of the sandbox builds on the same
//! functions.

pub mod analysis;
pub mod command;
pub mod error;
pub mod experiment;
pub mod jog;
pub mod metrics;
pub mod robustness;
pub mod run;
pub mod series;
pub mod stepper;
pub mod thread;

pub use analysis::Analysis;
pub use command::{scene_trajectory, shaped_command, shaper_impulses};
pub use error::RunError;
pub use metrics::{Metrics, compare, compare_scenes, evaluate};
pub use run::{RunResult, Sample, run_scene, run_with};
pub use stepper::{Stepper, initial_model, steps_in};
