//! `grade`: the teacher's side of a class of mystery beams, as `beamlab
//! challenge grade` runs it: every score computed here on the hidden
//! beams of the teacher's folder. A student's side (the exam file, the
//! submission) is the command line's and the sandbox's only.

use std::path::PathBuf;

use pyo3::prelude::*;

use beamlab_core::challenge::grade::{ClassGrades, grade_class, table_csv, table_markdown};

use crate::convert::{err, to_py};

/// A class graded: a row per graded submission, and each refused one.
#[pyclass(frozen, module = "beamlab")]
pub struct Grades {
    grades: ClassGrades,
}

#[pymethods]
impl Grades {
    /// The class's name.
    #[getter]
    fn class_name(&self) -> &str {
        &self.grades.class
    }

    /// How the class is run: exam or practice.
    #[getter]
    fn mode(&self) -> &'static str {
        self.grades.mode.name()
    }

    /// The challenges' level.
    #[getter]
    fn level(&self) -> &'static str {
        self.grades.level
    }

    /// One dict per graded submission: the student, the challenge, the
    /// shaper, its score on the hidden beam (residual %, delay s), the f1
    /// (Hz) and ζ1 designed at beside the true ones, the experiments.
    #[getter]
    fn rows(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        to_py(py, &serde_json::to_value(&self.grades.rows).map_err(err)?)
    }

    /// Each refused submission, with why.
    #[getter]
    fn refused(&self) -> Vec<String> {
        self.grades.refused.clone()
    }

    /// The table as `beamlab challenge grade` prints it (Markdown).
    fn markdown(&self) -> String {
        table_markdown(&self.grades.rows)
    }

    /// The table as `--csv` writes it, every digit kept.
    fn csv(&self) -> String {
        table_csv(&self.grades.rows)
    }

    fn __repr__(&self) -> String {
        format!(
            "Grades(class {}: {} graded, {} refused)",
            self.grades.class,
            self.grades.rows.len(),
            self.grades.refused.len()
        )
    }
}

/// Grades a class's submission files against the teacher's folder
/// (`teacher/`, with its class.toml and answers, as `beamlab challenge
/// new` wrote it). A submission that cannot be graded is listed in
/// `refused` with why; the rest are graded.
#[pyfunction]
fn grade(py: Python<'_>, submissions: Vec<PathBuf>, teacher: PathBuf) -> PyResult<Grades> {
    let grades = py
        .detach(|| grade_class(&submissions, &teacher))
        .map_err(err)?;
    Ok(Grades { grades })
}

/// Adds this file's function and class to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Grades>()?;
    m.add_function(wrap_pyfunction!(grade, m)?)?;
    Ok(())
}
