//! `ascent._ascent`: the native half of the `ascent` Python package, a thin
//! layer over the public API of `ascent-core` (python/ascent/ is the other
//! half: the objects a user holds, the NumPy and pandas views).
//!
//! What crosses to Python:
//! - a summary (flight, budget, tune, payload) as the JSON text of the
//!   binary's document (same field names; serde_json writes shortest
//!   round-trip digits, so Python's `json.loads` gets every f64 back bit for
//!   bit), which the Python half parses;
//! - the telemetry and a batch's rows column by column: a NumPy `float64`
//!   array per numeric column, a list of `str` per text column.
//!
//! Every call that flies or estimates releases the GIL (`Python::detach`).
//! Errors: [`LoadError`] (a vehicle or dispersions file: file, line,
//! column, field and value as attributes) and [`AscentError`] (anything
//! else the core refuses), both `ValueError`s.
//!
//! A new call is one more function (here `studies.rs`: options in, a
//! summary JSON out, as `optimize`), registered below and wrapped in
//! python/ascent/__init__.py.

mod batch;
mod flight;
mod studies;
mod vehicle;

use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

create_exception!(_ascent, AscentError, PyValueError, "What ascent refuses: a bad option, a flight that fails.");
create_exception!(_ascent, LoadError, AscentError, "A vehicle or dispersions file that does not load.");

/// An [`AscentError`] with `e`'s message.
pub(crate) fn refused(e: impl std::fmt::Display) -> PyErr {
    AscentError::new_err(e.to_string())
}

/// A [`LoadError`] worded as the binary words it (`SOURCE: line L, column
/// C: …`), with `file`, `line`, `column`, `field` and `value` attributes
/// (`None` when unknown).
pub(crate) fn load_error(py: Python<'_>, source: &str, e: &ascent_core::LoadError) -> PyErr {
    let err = LoadError::new_err(format!("{source}: {e}"));
    let value = err.value(py);
    let set = || -> PyResult<()> {
        value.setattr("file", source)?;
        value.setattr("line", e.line)?;
        value.setattr("column", e.column)?;
        value.setattr("field", e.field.clone())?;
        value.setattr("value", e.value.clone())?;
        value.setattr("reason", e.message.clone())
    };
    match set() {
        Ok(()) => err,
        Err(other) => other,
    }
}

#[pymodule]
fn _ascent(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("AscentError", py.get_type::<AscentError>())?;
    m.add("LoadError", py.get_type::<LoadError>())?;
    m.add_class::<vehicle::Vehicle>()?;
    m.add_function(wrap_pyfunction!(vehicle::loads, m)?)?;
    m.add_function(wrap_pyfunction!(flight::simulate, m)?)?;
    m.add_function(wrap_pyfunction!(studies::budget, m)?)?;
    m.add_function(wrap_pyfunction!(studies::tune, m)?)?;
    m.add_function(wrap_pyfunction!(studies::payload, m)?)?;
    m.add_function(wrap_pyfunction!(studies::optimize, m)?)?;
    m.add_function(wrap_pyfunction!(batch::sweep, m)?)?;
    m.add_function(wrap_pyfunction!(batch::montecarlo, m)?)?;
    m.add("ZMAP_TOML", ascent_core::ZMAP_TOML)?;
    m.add("COLUMNS", ascent_core::COLUMNS.to_vec())?;
    m.add("CAMPAIGN_NUMBERS", batch::NUMBER_COLUMNS.to_vec())?;
    Ok(())
}
