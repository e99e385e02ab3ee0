//! The compiled half of the `beamlab` Python package: the core's use cases
//! (`beamlab_core::workflow`) as Python functions that take and give numpy
//! arrays, with the core's own words in their exceptions. Each long call
//! lets go of the interpreter while it computes, so a notebook's other
//! threads run on. The Python half (`python/beamlab/`) re-exports this
//! module and carries its type stubs (`_beamlab.pyi`).

mod convert;
mod identify;
mod printer;
mod scene;
mod shaper;
mod teacher;
mod track;

use pyo3::prelude::*;

pyo3::create_exception!(
    beamlab,
    BeamlabError,
    pyo3::exceptions::PyValueError,
    "A beamlab refusal: a record, a scene or a setting it cannot use, said in the core's words."
);

/// beamlab's numerical core: identify a beam's modes from a record,
/// design and analyse input shapers, simulate scenes, map robustness, fit
/// a printer's resonance test as its firmware does, track a clip, grade a
/// class.
#[pymodule]
fn _beamlab(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("BeamlabError", m.py().get_type::<BeamlabError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    identify::register(m)?;
    shaper::register(m)?;
    scene::register(m)?;
    printer::register(m)?;
    track::register(m)?;
    teacher::register(m)?;
    Ok(())
}
