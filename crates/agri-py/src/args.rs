//! Keyword arguments that take a number, read for `#[pyo3(from_py_with = kw::NAME)]`.
//!
//! pyo3's own conversion takes a bool for a number (`width=True` would plan at 1 m, a bool being
//! an int) and raises a bare `TypeError` for a str; here either is an `InvalidOptionTypeError`
//! (an `InvalidOptionError` and a `TypeError`) naming the keyword: `invalid option width=: must
//! be a number, not bool (True)`. An integer too large for the core is an `InvalidOptionError`
//! naming it, not an `OverflowError`.

use crate::errors::{option_type, to_py};
use agri_core::AgriError;
use pyo3::exceptions::PyOverflowError;
use pyo3::prelude::*;
use pyo3::types::PyBool;

/// A value read from a keyword argument named `name` (Python's spelling).
pub trait Keyword: Sized {
    /// `o` as this type, or the error naming `name`.
    fn from_keyword(o: &Bound<'_, PyAny>, name: &str) -> PyResult<Self>;
}

/// The option's name as the core's errors spell it (`turn-radius`), from the keyword.
fn option_name(keyword: &str) -> String {
    keyword.replace('_', "-")
}

/// `o`'s type and value in a few words: `bool (True)`, `str ('5')`.
fn what(o: &Bound<'_, PyAny>) -> String {
    let ty = o.get_type().name().map(|n| n.to_string()).unwrap_or_else(|_| "?".into());
    let mut value = o.repr().map(|r| r.to_string()).unwrap_or_default();
    if value.chars().count() > 40 {
        value = value.chars().take(37).collect::<String>() + "...";
    }
    format!("{ty} ({value})")
}

/// A bool, Python's or numpy's: an int to Python, never a number of metres or aircraft.
fn is_bool(o: &Bound<'_, PyAny>) -> bool {
    o.is_instance_of::<PyBool>()
        || o.get_type()
            .fully_qualified_name()
            .is_ok_and(|n| matches!(n.to_string().as_str(), "numpy.bool_" | "numpy.bool"))
}

impl Keyword for f64 {
    fn from_keyword(o: &Bound<'_, PyAny>, name: &str) -> PyResult<Self> {
        if is_bool(o) {
            return Err(option_type(o.py(), &option_name(name), format!("must be a number, not {}", what(o))));
        }
        o.extract::<f64>()
            .map_err(|_| option_type(o.py(), &option_name(name), format!("must be a number, not {}", what(o))))
    }
}

impl Keyword for i64 {
    fn from_keyword(o: &Bound<'_, PyAny>, name: &str) -> PyResult<Self> {
        if is_bool(o) {
            return Err(option_type(o.py(), &option_name(name), format!("must be an integer, not {}", what(o))));
        }
        o.extract::<i64>().map_err(|e| {
            if e.is_instance_of::<PyOverflowError>(o.py()) {
                let value = o.repr().map(|r| r.to_string()).unwrap_or_default();
                to_py(AgriError::option(option_name(name), format!("{value} is out of range")))
            } else {
                option_type(o.py(), &option_name(name), format!("must be an integer, not {}", what(o)))
            }
        })
    }
}

impl<T: Keyword> Keyword for Option<T> {
    fn from_keyword(o: &Bound<'_, PyAny>, name: &str) -> PyResult<Self> {
        if o.is_none() {
            return Ok(None);
        }
        T::from_keyword(o, name).map(Some)
    }
}

/// One reader per keyword, `fn NAME(&Bound<PyAny>) -> PyResult<TYPE>`, for `from_py_with`
/// (which passes no name): `fn_name: TYPE = "keyword"`.
macro_rules! keywords {
    ($($f:ident: $t:ty = $name:literal),* $(,)?) => {
        $(
            #[doc = concat!("`", $name, "=` as `", stringify!($t), "`.")]
            pub fn $f(o: &Bound<'_, PyAny>) -> PyResult<$t> {
                <$t as Keyword>::from_keyword(o, $name)
            }
        )*
    };
}

/// The readers, by keyword.
pub mod kw {
    use super::Keyword;
    use pyo3::prelude::*;

    keywords! {
        // plan_geojson
        width: f64 = "width",
        speed: f64 = "speed",
        transit_speed: f64 = "transit_speed",
        accel: f64 = "accel",
        turn_radius: f64 = "turn_radius",
        clearance: f64 = "clearance",
        angle: Option<f64> = "angle",
        div: i64 = "div",
        headland: i64 = "headland",
        vehicles: i64 = "vehicles",
        max_vertices: i64 = "max_vertices",
        max_rows: i64 = "max_rows",
        max_waypoints: i64 = "max_waypoints",
        separation: f64 = "separation",
        tank_l: Option<f64> = "tank_l",
        rate_l_ha: f64 = "rate_l_ha",
        endurance_min: Option<f64> = "endurance_min",
        reserve: f64 = "reserve",
        refill_s: f64 = "refill_s",
        crew_speed: f64 = "crew_speed",
        max_items: Option<i64> = "max_items",
        fence_max_vertices: Option<i64> = "fence_max_vertices",
        path_tolerance: f64 = "path_tolerance",
        time_budget_s: Option<f64> = "time_budget_s",
        max_ground_distance_m: f64 = "max_ground_distance_m",
        wind_from: Option<f64> = "wind_from",
        wind_mps: Option<f64> = "wind_mps",
        max_wind_mps: f64 = "max_wind_mps",
        crosswind_tolerance: f64 = "crosswind_tolerance",
        buffer_m: f64 = "buffer_m",
        drift_m_per_mps: f64 = "drift_m_per_mps",
        rate_min_piece_m: f64 = "rate_min_piece_m",
        // Plan.mission, Plan.missions
        vehicle: i64 = "vehicle",
        sortie: Option<i64> = "sortie",
        altitude: f64 = "altitude",
        servo_channel: i64 = "servo_channel",
        pwm_on: i64 = "pwm_on",
        pwm_off: i64 = "pwm_off",
        relay: i64 = "relay",
        fence_margin: f64 = "fence_margin",
        // Plan.render (pixels), Plan.check
        px_width: i64 = "width",
        px_height: Option<i64> = "height",
        check_separation: Option<f64> = "separation",
    }
}
