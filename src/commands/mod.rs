//! The subcommands' work, one file each; `main.rs` parses the command line
//! and dispatches here.

pub(crate) mod challenge;
pub(crate) mod export;
pub(crate) mod ident_figures;
pub(crate) mod identify;
pub(crate) mod live;
pub(crate) mod psd_figures;
pub(crate) mod render;
pub(crate) mod robustness;
pub(crate) mod run;
pub(crate) mod shaper;
pub(crate) mod track;
pub(crate) mod track_figures;
pub(crate) mod tune;
pub(crate) mod tune_live;
pub(crate) mod tune_model;

use std::path::Path;

use beamlab::scene::{self, Scene};

use crate::cli::Overrides;
use crate::failure::Failure;

/// Loads a scene with the command line's overrides, and prints its warnings.
pub(crate) fn load(path: &Path, o: &Overrides) -> Result<Scene, Failure> {
    let scene = scene::load(path, &o.set)?;
    for w in beamlab::sim::Analysis::of(&scene).warnings {
        eprintln!("warning: {}: {w}", path.display());
    }
    Ok(scene)
}
