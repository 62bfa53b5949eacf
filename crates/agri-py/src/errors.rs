//! The Python exceptions, and the core's errors mapped onto them.
//!
//! ```text
//! ValueError
//! └── agriplan.AgriError            every error of the library (and our own bugs)
//!     ├── InvalidFieldError         the field (or a plan text) is not acceptable
//!     ├── InvalidOptionError        an option is out of its range
//!     └── PlanningError             valid input that cannot be planned, a work limit reached, or
//!                                   the time budget spent
//! ```
//!
//! `AgriError` derives from `ValueError`, so that generic `except ValueError` code (as GIS code
//! writes around shapely or pyproj) catches a bad field or option too; a wrong type is a
//! `TypeError`. The message is the core's (`AgriError`'s `Display`), e.g. `invalid field: self-intersecting
//! ring at feature 0 (field), exterior ring, vertex 3`.

use agri_core::AgriError as CoreError;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

pyo3::create_exception!(
    agriplan,
    AgriError,
    PyValueError,
    "Base class of every error agriplan raises (an internal error of the library is an AgriError too)."
);
pyo3::create_exception!(
    agriplan,
    InvalidFieldError,
    AgriError,
    "The field is not acceptable: the message names the problem and where it is (feature, ring, vertex)."
);
pyo3::create_exception!(
    agriplan,
    InvalidOptionError,
    AgriError,
    "An option is out of its range; the message names the option as the CLI spells it."
);
pyo3::create_exception!(
    agriplan,
    PlanningError,
    AgriError,
    "The input is valid but cannot be planned (e.g. nothing is sprayable at this width), or a work limit was reached."
);

/// The Python exception for a core error, with the core's message.
pub fn to_py(e: CoreError) -> PyErr {
    let msg = e.to_string();
    match e {
        CoreError::InvalidField { .. } => InvalidFieldError::new_err(msg),
        CoreError::InvalidOptions { .. } => InvalidOptionError::new_err(msg),
        CoreError::Planning(_) | CoreError::Limit(_) | CoreError::Stopped(_) => PlanningError::new_err(msg),
        _ => AgriError::new_err(msg),
    }
}

/// An option error raised by the binding itself (same message shape as the core's).
pub fn option(name: &str, problem: impl Into<String>) -> PyErr {
    to_py(CoreError::option(name, problem))
}

/// Runs `f`, turning a panic (a bug of ours) into an `AgriError` instead of a `PanicException`,
/// which derives from `BaseException` and would escape `except Exception`.
pub fn guard<T>(f: impl FnOnce() -> Result<T, CoreError>) -> Result<T, CoreError> {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(p) => {
            let what = p
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| p.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "a panic".to_string());
            Err(CoreError::Internal(what))
        }
    }
}

/// Registers the exception classes on the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("AgriError", py.get_type::<AgriError>())?;
    m.add("InvalidFieldError", py.get_type::<InvalidFieldError>())?;
    m.add("InvalidOptionError", py.get_type::<InvalidOptionError>())?;
    m.add("PlanningError", py.get_type::<PlanningError>())?;
    Ok(())
}
