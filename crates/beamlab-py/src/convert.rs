//! Between Python and the core: the core's JSON reports as dicts and
//! lists, a scene given as a dict as TOML text, arrays borrowed from numpy
//! without a copy where they lie in one block, and the core's refusals as
//! `BeamlabError` in its own words, a setting named by its keyword.

use std::borrow::Cow;
use std::fmt::Display;

use numpy::{AllowTypeChange, PyArrayLike1};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

use beamlab_core::workflow::BadSetting;

use crate::BeamlabError;

/// An array argument: anything numpy reads as a 1-D array of numbers
/// (an array of another dtype, a list), as float64.
pub type ArrayIn<'py> = PyArrayLike1<'py, f64, AllowTypeChange>;

/// The core's refusal `e` as a `BeamlabError`.
pub fn err(e: impl Display) -> PyErr {
    BeamlabError::new_err(e.to_string())
}

/// A setting's keyword in this package, where it differs from the
/// core's name for it.
fn keyword(setting: &str) -> String {
    match setting {
        "scale" => "scale_mm_per_px".into(),
        "hub" => "hub_marker".into(),
        "input" => "hub".into(),
        "input_kind" => "hub_kind".into(),
        "rate" => "rate_hz".into(),
        "freq2" => "freq2_hz".into(),
        "range" => "si_range".into(),
        "scv" => "scv_mm_s".into(),
        "export" => "firmware".into(),
        s => s.into(),
    }
}

/// A refused setting as a `BeamlabError` naming the keyword.
pub fn bad_setting(e: &BadSetting) -> PyErr {
    BeamlabError::new_err(e.said_as(keyword))
}

/// This package's names for the core's settings: each by its keyword
/// (`time=COL`), so a refusal that asks for a setting names the keyword
/// that gives it.
pub struct Keywords;

impl beamlab_core::setting::Speaker for Keywords {
    fn setting(&self, setting: &str) -> String {
        keyword(setting)
    }
    fn ask(&self, ask: &beamlab_core::setting::Ask) -> String {
        format!("{}={}", keyword(ask.setting), ask.value)
    }
}

/// A core error that may ask for a setting, as a `BeamlabError` naming
/// the keyword.
pub fn refused(e: &dyn beamlab_core::setting::SaidAs) -> PyErr {
    BeamlabError::new_err(e.said_as(&Keywords))
}

/// The values of an array argument as one slice: borrowed where numpy
/// holds them in one block, else copied once.
pub fn values<'a>(a: &'a ArrayIn<'_>) -> Cow<'a, [f64]> {
    match a.as_slice() {
        Ok(s) => Cow::Borrowed(s),
        Err(_) => Cow::Owned(a.as_array().iter().copied().collect()),
    }
}

/// A JSON value (a core report) as Python's dicts, lists, numbers,
/// strings and None.
pub fn to_py(py: Python<'_>, v: &serde_json::Value) -> PyResult<Py<PyAny>> {
    use serde_json::Value;
    Ok(match v {
        Value::Null => py.None(),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any().unbind(),
        Value::Number(n) => match (n.as_i64(), n.as_u64()) {
            (Some(i), _) => i.into_pyobject(py)?.into_any().unbind(),
            (None, Some(u)) => u.into_pyobject(py)?.into_any().unbind(),
            _ => PyFloat::new(py, n.as_f64().unwrap_or(f64::NAN))
                .into_any()
                .unbind(),
        },
        Value::String(s) => PyString::new(py, s).into_any().unbind(),
        Value::Array(a) => {
            let items = a
                .iter()
                .map(|x| to_py(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any().unbind()
        }
        Value::Object(o) => {
            let d = PyDict::new(py);
            for (k, x) in o {
                d.set_item(k, to_py(py, x)?)?;
            }
            d.into_any().unbind()
        }
    })
}

/// A Python value (a scene given as a dict) as JSON: dicts with string
/// keys, lists and tuples, strings, booleans, integers and floats. None
/// has no place in a scene file and is refused with where it is.
pub fn from_py(obj: &Bound<'_, PyAny>, at: &str) -> PyResult<serde_json::Value> {
    use serde_json::Value;
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut map = serde_json::Map::new();
        for (k, v) in d.iter() {
            let key: String = k.extract().map_err(|_| {
                err(format!(
                    "{at}: a key {} is not a string",
                    k.repr().map_or_else(|_| "?".into(), |r| r.to_string())
                ))
            })?;
            let inner = if at.is_empty() {
                key.clone()
            } else {
                format!("{at}.{key}")
            };
            map.insert(key, from_py(&v, &inner)?);
        }
        return Ok(Value::Object(map));
    }
    if obj.is_instance_of::<PyList>() || obj.is_instance_of::<PyTuple>() {
        let items = obj
            .try_iter()?
            .enumerate()
            .map(|(i, x)| from_py(&x?, &format!("{at}[{i}]")))
            .collect::<PyResult<Vec<_>>>()?;
        return Ok(Value::Array(items));
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(Value::String(s.extract::<String>()?));
    }
    // a bool is an int to Python: ask for it first
    if let Ok(b) = obj.cast::<PyBool>() {
        return Ok(Value::Bool(b.is_true()));
    }
    if obj.is_instance_of::<PyInt>() {
        let i: i64 = obj.extract()?;
        return Ok(Value::from(i));
    }
    if let Ok(x) = obj.extract::<f64>() {
        return serde_json::Number::from_f64(x)
            .map(Value::Number)
            .ok_or_else(|| err(format!("{at}: {x} is not a finite number")));
    }
    Err(err(format!(
        "{at}: {} is not a value a scene holds (a table, a list, a string, a number or a boolean)",
        obj.repr().map_or_else(|_| "?".into(), |r| r.to_string())
    )))
}
