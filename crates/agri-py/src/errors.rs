//! The Python exceptions, and the core's errors mapped onto them.
//!
//! ```text
//! ValueError
//! └── agriplan.AgriError            every error of the library (and our own bugs)
//!     ├── InvalidFieldError         the field (or a plan text) is not acceptable
//!     │   └── InvalidFieldTypeError     ... and not of a type a field can be (also a TypeError)
//!     ├── InvalidOptionError        an option is out of its range
//!     │   └── InvalidOptionTypeError    ... or of the wrong type: a str or a bool where a
//!     │                                 number is meant (also a TypeError)
//!     └── PlanningError             valid input that cannot be planned, a work limit reached, or
//!                                   the time budget spent
//! ```
//!
//! `AgriError` derives from `ValueError`, so that generic `except ValueError` code (as GIS code
//! writes around shapely or pyproj) catches a bad field or option too; the two `...TypeError`
//! classes derive from `TypeError` as well, so `except TypeError` catches a wrong type. The
//! message is the core's (`AgriError`'s `Display`) in Python's spelling ([`python_spelling`]):
//! `invalid option width=: must be a positive number, got -1` where the CLI says `--width`.

use agri_core::AgriError as CoreError;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::sync::PyOnceLock;
use pyo3::types::{PyDict, PyTuple, PyType};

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
    "An option is out of its range; the message names the keyword (`width=`)."
);
pyo3::create_exception!(
    agriplan,
    PlanningError,
    AgriError,
    "The input is valid but cannot be planned (e.g. nothing is sprayable at this width), or a work limit was reached."
);

/// `InvalidFieldTypeError(InvalidFieldError, TypeError)` and
/// `InvalidOptionTypeError(InvalidOptionError, TypeError)`: made at import, with two bases,
/// which `create_exception!` cannot give.
static FIELD_TYPE_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();
static OPTION_TYPE_ERROR: PyOnceLock<Py<PyType>> = PyOnceLock::new();

/// The class `name` deriving from `base` and `TypeError`, of the module `agriplan` (where the
/// package re-exports it, so that its instances pickle): made once, kept in `cell`.
fn type_error_class<'py>(
    py: Python<'py>,
    cell: &'static PyOnceLock<Py<PyType>>,
    name: &str,
    base: Bound<'py, PyType>,
    doc: &str,
) -> PyResult<&'py Bound<'py, PyType>> {
    cell.get_or_try_init(py, || {
        let dict = PyDict::new(py);
        dict.set_item("__module__", "agriplan")?;
        dict.set_item("__doc__", doc)?;
        let bases = PyTuple::new(py, [base, py.get_type::<PyTypeError>()])?;
        let class = py.get_type::<PyType>().call1((name, bases, dict))?;
        Ok(class.cast_into::<PyType>()?.unbind())
    })
    .map(|t| t.bind(py))
}

fn field_type_error(py: Python<'_>) -> PyResult<&Bound<'_, PyType>> {
    let doc = "The field is not of a type agriplan reads (GeoJSON text or a dict, WKT text, a path, a geometry, a \
               GeoDataFrame or a row of one): an InvalidFieldError and a TypeError.";
    type_error_class(py, &FIELD_TYPE_ERROR, "InvalidFieldTypeError", py.get_type::<InvalidFieldError>(), doc)
}

fn option_type_error(py: Python<'_>) -> PyResult<&Bound<'_, PyType>> {
    let doc = "An option of the wrong type (a str or a bool where a number is meant, ...): an InvalidOptionError \
               and a TypeError.";
    type_error_class(py, &OPTION_TYPE_ERROR, "InvalidOptionTypeError", py.get_type::<InvalidOptionError>(), doc)
}

/// An `InvalidOptionTypeError` for the option `name` (as the CLI spells it): `problem` says
/// what was given instead.
pub fn option_type(py: Python<'_>, name: &str, problem: impl Into<String>) -> PyErr {
    let msg = python_spelling(&CoreError::option(name, problem).to_string());
    match option_type_error(py) {
        Ok(class) => PyErr::from_type(class.clone(), msg),
        Err(e) => e,
    }
}

/// The Python keywords that a core message may name as `--flag`: the plan and mission options
/// (their tables give the keyword), and the keywords of `plan()` and the `Plan` methods that are
/// not options of those tables.
fn python_keyword(flag: &str) -> Option<String> {
    use agri_core::config::PLAN_OPTIONS;
    use agri_core::mission::options::MISSION_OPTIONS;
    const OTHER: &[&str] = &["origin", "aircraft", "format", "vehicle", "sortie", "firmware", "height", "title"];
    if let Some(spec) = PLAN_OPTIONS.iter().chain(MISSION_OPTIONS).find(|o| o.name == flag) {
        return spec.python.map(|k| format!("{k}="));
    }
    match flag {
        // The one flag of no value: Python's keyword takes True.
        "local" => Some("local=True".to_string()),
        f if OTHER.contains(&f) => Some(format!("{f}=")),
        _ => None,
    }
}

/// Phrases of the core's messages that name a command line; each with what Python writes for it.
const CLI_PHRASES: &[(&str, &str)] = &[("agri-cli plan --mission FILE", "agriplan.plan(autopilot=..., max_items=...)")];

/// `msg` as a Python user reads it: every `--flag` that is a keyword of `plan()` or a `Plan`
/// method becomes the keyword (`--max-vertices` → `max_vertices=`, `--local` → `local=True`);
/// flags Python has no keyword for (`--partfield`, `--json`) stay as the CLI's.
pub fn python_spelling(msg: &str) -> String {
    let mut text = msg.to_string();
    for (cli, py) in CLI_PHRASES {
        text = text.replace(cli, py);
    }
    let mut out = String::with_capacity(text.len());
    let mut rest = text.as_str();
    while let Some(at) = rest.find("--") {
        let (before, tail) = rest.split_at(at);
        out.push_str(before);
        let after = &tail[2..];
        let len =
            after.find(|c: char| !(c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-')).unwrap_or(after.len());
        let flag = after[..len].trim_end_matches('-');
        // A flag starts a word and begins with a letter (not `---` or `a--b`).
        let starts_word = !before.ends_with(|c: char| c.is_alphanumeric() || c == '-');
        match python_keyword(flag).filter(|_| starts_word && flag.starts_with(|c: char| c.is_ascii_lowercase())) {
            Some(keyword) => {
                out.push_str(&keyword);
                rest = &after[flag.len()..];
            }
            None => {
                out.push_str("--");
                rest = after;
            }
        }
    }
    out.push_str(rest);
    out
}

/// The Python exception for a core error, with the core's message in Python's spelling.
pub fn to_py(e: CoreError) -> PyErr {
    let msg = python_spelling(&e.to_string());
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
    m.add("InvalidFieldTypeError", field_type_error(py)?)?;
    m.add("InvalidOptionTypeError", option_type_error(py)?)?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::python_spelling;

    #[test]
    fn flags_become_keywords_and_the_rest_stays() {
        let cases = [
            (
                "invalid option --width: must be a positive number, got -1",
                "invalid option width=: must be a positive number, got -1",
            ),
            (
                "limit exceeded: 12 vertices, raise it with --max-vertices",
                "limit exceeded: 12 vertices, raise it with max_vertices=",
            ),
            ("give --tank-l or --endurance-min too", "give tank_l= or endurance_min= too"),
            (
                "(projected coordinates need their CRS, or --local for metres)",
                "(projected coordinates need their CRS, or local=True for metres)",
            ),
            ("invalid option --pwm-on: ...", "invalid option pwm_on=: ..."),
            ("invalid option --height: 100000 px", "invalid option height=: 100000 px"),
            ("choose one with --partfield ID or NAME", "choose one with --partfield ID or NAME"),
            ("printed by --json", "printed by --json"),
            ("a -- b, x--width, ---width, --", "a -- b, x--width, ---width, --"),
            (
                "(ardupilot; --max-items): plan with the budget (agri-cli plan --mission FILE) to cut it",
                "(ardupilot; max_items=): plan with the budget (agriplan.plan(autopilot=..., max_items=...)) to cut it",
            ),
        ];
        for (cli, py) in cases {
            assert_eq!(python_spelling(cli), py, "{cli}");
        }
    }

    #[test]
    fn every_option_of_the_tables_is_spelt_as_its_keyword() {
        use agri_core::config::PLAN_OPTIONS;
        use agri_core::mission::options::MISSION_OPTIONS;
        for o in PLAN_OPTIONS.iter().chain(MISSION_OPTIONS) {
            if let Some(k) = o.python {
                assert_eq!(
                    python_spelling(&format!("invalid option --{}: x", o.name)),
                    format!("invalid option {k}=: x")
                );
            }
        }
    }
}
