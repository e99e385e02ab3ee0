//! The use cases, one function each, that the command line, the sandbox
//! and the Python package all call: a record opened and identified
//! (`identify`), a virtual experiment and a model validated against a
//! record (`experiment`), a resonance test read and fitted as the printer firmware
//! fits it (`resonance`), a run's time series by the CSV's column names
//! (`sim::series`), a shaper's report (`shaping::report`). Each returns
//! typed results and errors in the domain's words; the callers only
//! present them, and name their own flag or control where an error asks
//! for one.

pub mod experiment;
pub mod identify;
pub mod input;
pub mod resonance;
pub mod robustness;
pub mod shaper;
pub mod track;

pub use crate::setting::BadSetting;
