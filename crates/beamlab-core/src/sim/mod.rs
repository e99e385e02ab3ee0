//! Runs of a scene: the (shaped) command (`command`), the one loop that steps
//! the model at the scene's fixed dt (`stepper`), a run's samples (`run`), and the metrics a run
//! produces (`metrics`). The physics thread of the sandbox (`thread`) builds
//! on the same functions: the run it holds in `held_run`, what it publishes
//! in `snapshot`.

pub mod analysis;
pub mod command;
pub mod error;
pub mod experiment;
mod held_run;
pub mod jog;
pub mod metrics;
pub mod robustness;
pub mod run;
pub mod series;
pub mod snapshot;
pub mod stepper;
pub mod thread;

pub use analysis::Analysis;
pub use command::{scene_trajectory, shaped_command, shaper_impulses};
pub use error::RunError;
pub use metrics::{Metrics, compare, compare_scenes, evaluate};
pub use run::{RunResult, Sample, run_scene, run_with};
pub use stepper::{Stepper, initial_model, steps_in};
