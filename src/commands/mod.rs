//! The subcommands' work, one file each; `main.rs` parses the command line
//! and dispatches here.

pub(crate) mod ident_figures;
pub(crate) mod identify;
pub(crate) mod render;
pub(crate) mod run;
pub(crate) mod shaper;
