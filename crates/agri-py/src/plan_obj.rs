//! The `agriplan.Plan` class: a plan with its field, the summary as attributes, and its outputs
//! (GeoJSON, waypoints, checker report, mission files, pictures).

use crate::args::kw;
use crate::errors::{guard, to_py};
use crate::options::{fence_options, mission_options, sortie_index, vehicle_index, MissionArgs};
use crate::state::{self, Settings};
use agri_core::check::{check, check_separation, CheckOptions};
use agri_core::config::DEFAULT_SEPARATION_M;
use agri_core::field::{parse_field_geojson, FieldInput, LocalFrame, ParseOptions};
use agri_core::io::plan_geojson::{plan_geojson_text, plan_to_geojson};
use agri_core::io::plan_in::{parse_plan_geojson, PlanWaypoint};
use agri_core::mission::fence::geofence_for_plan;
use agri_core::mission::read::plan_geo_from_plan;
use agri_core::mission::{build_missions, csv, kml, qgc, wpl, GeoFence, Mission, MissionOptions};
use agri_core::AgriError;
use agri_core::Plan as CorePlan;
use pyo3::prelude::*;
use pyo3::types::{PyBytes, PyDict, PyList, PyString, PyTuple};
use serde_json::Value;

/// A spray plan over a field, made by `agriplan.plan()`.
///
/// Immutable; compares and hashes by content (the same field planned twice with the same
/// options gives equal plans), pickles, and shows itself in a notebook (`_repr_svg_`).
/// Coordinates are the field's: WGS84 lon/lat, or metres for a field planned with `local=True`.
///
/// Attributes
/// ----------
/// summary : Summary
///     The figures as a dict, as `agri-cli plan --json` prints them; the main ones are
///     attributes too: `coverage_pct`, `overlap_pct`, `outside_spray_pct`, `field_area_m2`,
///     `sprayable_area_m2`, `n_cells`, `n_swaths`, `spray_length_m`, `turn_length_m`,
///     `transit_length_m`, `path_length_m`, `est_time_s`, `plan_ms`.
/// waypoints : numpy.ndarray
///     Shape (n, 6), float64: lon, lat, t_s, spray (1.0 or 0.0), vehicle, sortie.
/// sorties : list of Sortie or None
///     One dict per sortie of a mission cut into sorties (`tank_l`, `endurance_min`, an
///     autopilot's budget): vehicle, sortie, volume_l, flight_time_s, distance_m.
/// vehicles : list of VehicleSummary or None
///     One dict per aircraft of a fleet plan; `makespan_s` and `min_separation_m` with it.
/// n_vehicles : int
///     Number of aircraft.
/// algorithm : str
///     The planner: "boustrophedon" or "grid".
/// width_m : float
///     Spray width, m.
/// angles_deg : list of float
///     Driving direction of each field part, degrees clockwise from north.
/// home, origin : (float, float) or None
///     The take-off and landing point; the local frame's origin (lon, lat).
/// crs : {"lonlat", "local"}
///     The field's coordinates.
/// name : str or None
///     The field's `properties.name`.
/// field_geojson : str
///     The field as planned (obstacles and no-spray zones included), GeoJSON text.
///
/// Methods
/// -------
/// to_geojson()
///     The plan GeoJSON text, byte for byte what `agri-cli plan -o` writes (`__geo_interface__`
///     is the same as a dict).
/// to_geodataframe()
///     A GeoDataFrame, one row per cell, line and waypoint, in EPSG:4326.
/// check(clearance=0.0, separation=None)
///     The independent checker's report (`CheckReport`); `errors` is empty for a good plan.
/// mission(format="qgc", *, vehicle=0, sortie=None, altitude=3.0, ...)
///     One aircraft's (and sortie's) mission file as text: QGroundControl, MAVLink WPL, KML, CSV.
/// missions(format="qgc", *, altitude=3.0, ...)
///     Every mission as (vehicle, sortie, text), the files `agri-cli plan --mission` writes.
/// render(format="svg", *, width=1600, height=None, title=None)
///     A picture of the plan: SVG text or PNG bytes.
///
/// Examples
/// --------
/// >>> import agriplan
/// >>> p = agriplan.plan("fields/fiboa_de_sh_maxholes_0p9ha.geojson", width=5.0, tank_l=5.0)
/// >>> p.summary["coverage_pct"] > 99.0, p.check()["errors"]
/// (True, [])
/// >>> p.waypoints.shape[1]
/// 6
/// >>> [(s["vehicle"], s["sortie"]) for s in p.sorties][:2]
/// [(0, 0), (0, 1)]
/// >>> vehicle, sortie, text = p.missions("qgc")[0]
/// >>> text.startswith("{")
/// True
/// >>> import pickle
/// >>> pickle.loads(pickle.dumps(p)) == p
/// True
#[pyclass(module = "agriplan", name = "Plan", frozen)]
pub struct PyPlan {
    /// The core plan, local metres.
    plan: CorePlan,
    /// The field it was made for, with its frame.
    input: FieldInput,
    /// The input text and options, for pickling and the outputs.
    settings: Settings,
}

/// A JSON value as the Python object `json.loads` would give.
pub fn json_to_py<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match v {
        Value::Null => py.None().into_bound(py),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any(),
        Value::Number(n) => {
            if let Some(i) = n.as_i64() {
                i.into_pyobject(py)?.into_any()
            } else if let Some(u) = n.as_u64() {
                u.into_pyobject(py)?.into_any()
            } else {
                n.as_f64().unwrap_or(f64::NAN).into_pyobject(py)?.into_any()
            }
        }
        Value::String(s) => PyString::new(py, s).into_any(),
        Value::Array(a) => {
            let l = PyList::empty(py);
            for x in a {
                l.append(json_to_py(py, x)?)?;
            }
            l.into_any()
        }
        Value::Object(m) => {
            let d = PyDict::new(py);
            for (k, x) in m {
                d.set_item(k, json_to_py(py, x)?)?;
            }
            d.into_any()
        }
    })
}

/// Columns of `Plan.waypoints`: lon, lat, t_s, spray, vehicle, sortie.
const WAYPOINT_COLUMNS: usize = 6;

impl PyPlan {
    /// A `Plan` of `plan`, made for `input` (parsed from `settings.field_text`).
    pub fn new(plan: CorePlan, input: FieldInput, settings: Settings) -> Self {
        PyPlan { plan, input, settings }
    }

    fn geojson_value(&self) -> Value {
        plan_to_geojson(&self.plan, &self.input.frame)
    }

    fn geojson_text(&self) -> String {
        plan_geojson_text(&self.plan, &self.input.frame)
    }

    fn summary_value(&self) -> Value {
        serde_json::to_value(&self.plan.summary).unwrap_or(Value::Null)
    }

    fn summary_item<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, self.summary_value().get(key).unwrap_or(&Value::Null))
    }

    fn vehicle_count(&self) -> usize {
        let mut v: Vec<u32> = self.plan.segments.iter().map(|s| s.vehicle).collect();
        v.extend(self.plan.waypoints.iter().map(|w| w.vehicle));
        v.sort_unstable();
        v.dedup();
        v.len()
    }

    /// The mission options and geofence, and the missions of every vehicle and sortie in
    /// vehicle and sortie order (`agri-cli plan --mission` builds them the same way); `None`
    /// for KML, which draws the whole plan in one map (its text is the second value).
    fn build(&self, format: &str, opts: &MissionArgs) -> Result<(Built, Option<String>), AgriError> {
        if !matches!(format, "qgc" | "wpl" | "kml" | "csv") {
            return Err(AgriError::option(
                "format",
                format!("must be \"qgc\", \"wpl\", \"kml\" or \"csv\", got {format:?}"),
            ));
        }
        let mo = mission_options(opts, self.settings.speed_mps, self.settings.transit_speed_mps)?;
        let origin = self.settings.origin;
        let pg = plan_geo_from_plan(&self.plan, &self.input.frame, origin)?;
        // The fence fits `fence_max_vertices` (else the autopilot's budget) and keeps
        // `fence_margin`; obstacles left out of it are named on stderr, as the CLI does.
        let fo = fence_options(opts, mo.autopilot, self.settings.clearance_m, self.plan.width_m)?;
        let built = geofence_for_plan(&self.input.field, &self.input.frame, origin, &pg, &fo)?;
        for w in &built.warnings {
            eprintln!("agriplan: warning: {w}");
        }
        let fence = built.fence;
        if format == "kml" {
            let name = self.input.name.clone().unwrap_or_else(|| "plan".to_string());
            let text = kml::to_kml(&name, &pg, (!fence.inclusion.is_empty()).then_some(&fence), mo.altitude_m);
            return Ok((Built { missions: Vec::new(), fence, options: mo }, Some(text)));
        }
        let missions = build_missions(&pg, &mo)?;
        Ok((Built { missions, fence, options: mo }, None))
    }

    /// One mission as text in `format` ("qgc", "wpl" or "csv").
    fn mission_text(format: &str, m: &Mission, b: &Built) -> Result<String, AgriError> {
        match format {
            "qgc" => Ok(qgc::to_qgc_plan(m, &b.fence, b.options.autopilot.mav_autopilot(), b.options.vehicle_type)),
            "wpl" => Ok(wpl::to_wpl(m)),
            "csv" => Ok(csv::to_csv(m)),
            _ => Err(AgriError::option("format", format!("must be \"qgc\", \"wpl\" or \"csv\", got {format:?}"))),
        }
    }

    /// The mission of `vehicle`'s sortie `sortie` (`None`: its only mission).
    fn missions_text(
        &self,
        format: &str,
        vehicle: u32,
        sortie: Option<u32>,
        opts: &MissionArgs,
    ) -> Result<String, AgriError> {
        let (b, kml) = self.build(format, opts)?;
        if let Some(text) = kml {
            return Ok(text);
        }
        let mine: Vec<&Mission> = b.missions.iter().filter(|m| m.vehicle == vehicle).collect();
        if mine.is_empty() {
            return Err(AgriError::option("vehicle", format!("the plan has no vehicle {vehicle}")));
        }
        let m = match sortie {
            None if mine.len() == 1 => mine[0],
            None => {
                return Err(AgriError::option(
                    "sortie",
                    format!(
                        "vehicle {vehicle}'s mission is cut into {} sorties: give sortie=0 to {} (or use missions() for all)",
                        mine.len(),
                        mine.len() - 1
                    ),
                ))
            }
            // A plan not cut into sorties is its vehicles' sortie 0 (as its segments say).
            Some(k) => mine.iter().copied().find(|m| m.route.sortie.unwrap_or(0) == k).ok_or_else(|| {
                AgriError::option("sortie", format!("vehicle {vehicle} has no sortie {k} (it has {})", mine.len()))
            })?,
        };
        Self::mission_text(format, m, &b)
    }

    /// The pickled state: the plan and its settings.
    fn state_bytes(&self) -> Result<Vec<u8>, AgriError> {
        state::encode(&self.plan, &self.settings)
    }

    /// What `==` and `hash` compare: the pickled state with the planning time left out, so that
    /// the same field planned twice with the same options gives equal plans.
    fn content_bytes(&self) -> Result<Vec<u8>, AgriError> {
        let mut plan = self.plan.clone();
        plan.summary.plan_ms = 0.0;
        state::encode(&plan, &self.settings)
    }

    fn render_bytes(
        &self,
        fmt: agri_render::Format,
        width: u32,
        height: Option<u32>,
        title: Option<String>,
    ) -> Result<Vec<u8>, AgriError> {
        let mut o = agri_render::RenderOptions::default();
        o.width_px = width;
        o.height_px = height;
        o.clearance_m = self.settings.clearance_m;
        o.title = title.or_else(|| self.input.name.clone());
        let doc = parse_plan_geojson(&self.geojson_text(), &self.input.frame)?;
        agri_render::render_bytes(&self.input.field, &doc, &self.input.frame, fmt, &o)
    }
}

/// Missions built for one format and one set of mission options.
struct Built {
    /// One per vehicle and sortie, in vehicle and sortie order.
    missions: Vec<Mission>,
    /// The field's geofence.
    fence: GeoFence,
    /// The options they were built with.
    options: MissionOptions,
}

/// Reads the field text of a state back (the same parse as the plan was made from).
/// `max_origin_m`: how far from the field the origin may lie (`max_ground_distance_m`).
pub fn parse_input(text: &str, origin: Option<[f64; 2]>, max_origin_m: f64) -> Result<FieldInput, AgriError> {
    parse_field_geojson(text, &ParseOptions::default().with_origin(origin).with_max_origin_distance(max_origin_m))
}

/// Rebuilds a `Plan` from its pickle state (what `Plan.__reduce__` gives).
#[pyfunction]
pub fn _plan_from_state(py: Python<'_>, state: &[u8]) -> PyResult<PyPlan> {
    let state = state.to_vec();
    py.detach(move || {
        guard(|| {
            let (plan, settings) = state::decode(&state)?;
            // The plan's own limit on its origin's distance (written when not the default).
            let max = plan.summary.max_ground_distance_m.unwrap_or(agri_core::config::DEFAULT_MAX_GROUND_DISTANCE_M);
            let input = parse_input(&settings.field_text, settings.origin, max)?;
            Ok(PyPlan::new(plan, input, settings))
        })
    })
    .map_err(to_py)
}

#[pymethods]
impl PyPlan {
    /// The plan GeoJSON (a FeatureCollection in the field's coordinates), as `agri-cli plan -o`
    /// writes it.
    fn to_geojson(&self, py: Python<'_>) -> String {
        py.detach(|| self.geojson_text())
    }

    /// The plan GeoJSON as a dict (the `__geo_interface__` protocol).
    #[getter]
    fn __geo_interface__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let v = py.detach(|| self.geojson_value());
        json_to_py(py, &v)
    }

    /// The summary as a dict, as `agri-cli plan --json` prints it.
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_py(py, &self.summary_value())
    }

    /// The mission waypoints in flight order, aircraft after aircraft: a float64 array of shape
    /// (n, 6) with columns lon, lat (x, y for a field in local metres), t_s (seconds since
    /// take-off, rising within each aircraft), spray (1.0 where the nozzles are on for the leg
    /// that starts there, else 0.0), vehicle (0-based) and sortie (0-based; 0 for a plan not cut
    /// into sorties).
    #[getter]
    fn waypoints<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let frame = self.input.frame;
        let flat: Vec<u8> = py.detach(|| {
            let mut b = Vec::with_capacity(self.plan.waypoints.len() * 8 * WAYPOINT_COLUMNS);
            for w in &self.plan.waypoints {
                let p = frame.to_input(w.pos);
                let spray = if w.spray { 1.0 } else { 0.0 };
                for v in [p.x, p.y, w.t_s, spray, f64::from(w.vehicle), f64::from(w.sortie)] {
                    b.extend_from_slice(&v.to_ne_bytes());
                }
            }
            b
        });
        let np = py.import("numpy")?;
        let a = np.call_method1("frombuffer", (PyBytes::new(py, &flat), "float64"))?;
        let shape = PyTuple::new(py, [self.plan.waypoints.len(), WAYPOINT_COLUMNS])?;
        a.call_method1("reshape", (shape,))?.call_method0("copy")
    }

    /// Runs the independent checker (as `agri-cli check`) on the plan's lines and waypoints and
    /// returns its report as a dict: coverage_pct, overlap_pct, outside_spray_pct, lengths by
    /// kind, min_obstacle_distance_m, obstacle_crossings, outside_field_path_m (with
    /// ground_legs_outside_m, the part of it flown to and from a home or refill point off the
    /// field, which is no error), vehicles,
    /// min_separation_m (the closest two aircraft come while both are airborne, sampled from the
    /// waypoint times as `agri-cli check` samples them; None unless two fly at once), errors (a
    /// list of strings; empty for a good plan), ...  `clearance` is the distance the path must
    /// keep from obstacles, m (the CLI's default 0); `separation` the distance two aircraft must
    /// keep, m (0: not checked; default: the separation the plan was made with, else 10).
    #[pyo3(signature = (clearance = 0.0, separation = None))]
    fn check<'py>(
        &self,
        py: Python<'py>,
        #[pyo3(from_py_with = kw::clearance)] clearance: f64,
        #[pyo3(from_py_with = kw::check_separation)] separation: Option<f64>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let rep = py
            .detach(|| {
                guard(|| {
                    let lines = agri_core::check::path_lines(&self.plan);
                    let mut o = CheckOptions::DEFAULT.with_width(self.plan.width_m);
                    // The plan is held to its own limit on its ground points.
                    if let Some(g) = self.plan.summary.max_ground_distance_m {
                        o.max_ground_distance_m = g;
                    }
                    o.clearance_m = clearance;
                    let mut r = check(&self.input.field, &lines, &o)?;
                    // The waypoints as the checker reads them from the plan GeoJSON (in flight
                    // order, so the index is each vehicle's `seq`).
                    let wps: Vec<PlanWaypoint> = (self.plan.waypoints.iter().enumerate())
                        .map(|(i, w)| PlanWaypoint {
                            pos: w.pos,
                            vehicle: w.vehicle,
                            seq: i as u64,
                            spray: w.spray,
                            speed_mps: Some(w.speed_mps),
                            t_s: Some(w.t_s),
                        })
                        .collect();
                    let required = separation.or(self.plan.summary.separation_m).unwrap_or(DEFAULT_SEPARATION_M);
                    let sep = check_separation(&wps, required)?;
                    r.errors.extend(sep.error);
                    // The sensitive areas' buffers: the plan measured them from these same lines
                    // under its own buffer, wind and drift (summary.buffers).
                    let buffers = self.plan.summary.buffers.as_ref().map(|b| b.areas.clone()).unwrap_or_default();
                    r.errors.extend(buffers.iter().filter_map(|b| b.error()));
                    let mut v = serde_json::to_value(&r).map_err(|e| AgriError::Internal(e.to_string()))?;
                    if let Some(m) = v.as_object_mut() {
                        m.insert("min_separation_m".into(), serde_json::json!(sep.min_separation_m));
                        if !buffers.is_empty() {
                            let b = serde_json::to_value(&buffers).map_err(|e| AgriError::Internal(e.to_string()))?;
                            m.insert("buffers".into(), b);
                        }
                    }
                    Ok(v)
                })
            })
            .map_err(to_py)?;
        json_to_py(py, &rep)
    }

    /// The mission for one aircraft as text: `format` "qgc" (QGroundControl .plan JSON), "wpl"
    /// (MAVLink QGC WPL 110), "kml" (every vehicle and sortie in one map) or "csv"; `vehicle`
    /// picks the aircraft and `sortie` its sortie when the plan is cut into sorties (None: the
    /// aircraft's only mission, an error when it flies several sorties; 0 is the whole mission
    /// of a plan not cut). The text is that of the file `agri-cli plan --mission` writes for it.
    /// The other options are those of `agri-cli export`. A field in local metres needs `origin`
    /// given to `plan()`.
    #[pyo3(signature = (format = "qgc", *, vehicle = 0, sortie = None, altitude = 3.0, sprayer = "sprayer", servo_channel = 9,
        pwm_on = 1900, pwm_off = 1100, relay = 0, actuator = 1, end = "land", autopilot = None, firmware = None, vehicle_type = "quad",
        max_items = None, fence_max_vertices = None, path_tolerance = 0.05, altitude_frame = "relative", start_at = None,
        fence_margin = 5.0))]
    #[allow(clippy::too_many_arguments)]
    fn mission(
        &self,
        py: Python<'_>,
        format: &str,
        #[pyo3(from_py_with = kw::vehicle)] vehicle: i64,
        #[pyo3(from_py_with = kw::sortie)] sortie: Option<i64>,
        #[pyo3(from_py_with = kw::altitude)] altitude: f64,
        sprayer: &str,
        #[pyo3(from_py_with = kw::servo_channel)] servo_channel: i64,
        #[pyo3(from_py_with = kw::pwm_on)] pwm_on: i64,
        #[pyo3(from_py_with = kw::pwm_off)] pwm_off: i64,
        #[pyo3(from_py_with = kw::relay)] relay: i64,
        #[pyo3(from_py_with = kw::actuator)] actuator: i64,
        end: &str,
        autopilot: Option<&str>,
        firmware: Option<&str>,
        vehicle_type: &str,
        #[pyo3(from_py_with = kw::max_items)] max_items: Option<i64>,
        #[pyo3(from_py_with = kw::fence_max_vertices)] fence_max_vertices: Option<i64>,
        #[pyo3(from_py_with = kw::path_tolerance)] path_tolerance: f64,
        altitude_frame: &str,
        start_at: Option<String>,
        #[pyo3(from_py_with = kw::fence_margin)] fence_margin: f64,
    ) -> PyResult<String> {
        let args = MissionArgs {
            altitude,
            sprayer: sprayer.to_string(),
            servo_channel,
            pwm_on,
            pwm_off,
            relay,
            actuator,
            end: end.to_string(),
            autopilot: autopilot.or(firmware).map(str::to_string),
            vehicle_type: vehicle_type.to_string(),
            max_items,
            fence_max_vertices,
            path_tolerance,
            altitude_frame: altitude_frame.to_string(),
            start_at,
            fence_margin,
        };
        let format = format.to_string();
        py.detach(|| {
            guard(|| {
                let sortie = sortie.map(sortie_index).transpose()?;
                self.missions_text(&format, vehicle_index(vehicle)?, sortie, &args)
            })
        })
        .map_err(to_py)
    }

    /// Every mission of the plan, one per aircraft and sortie in aircraft and sortie order, as
    /// (vehicle, sortie, text) tuples: `sortie` is None for a plan not cut into sorties. The
    /// texts are those of the files `agri-cli plan --mission NAME.EXT` writes (NAME_v0_s1.EXT is
    /// vehicle 0's sortie 1). `format` is "qgc", "wpl" or "csv" (a KML map holds every mission:
    /// `mission("kml")`); the options are `mission()`'s.
    #[pyo3(signature = (format = "qgc", *, altitude = 3.0, sprayer = "sprayer", servo_channel = 9,
        pwm_on = 1900, pwm_off = 1100, relay = 0, actuator = 1, end = "land", autopilot = None, firmware = None, vehicle_type = "quad",
        max_items = None, fence_max_vertices = None, path_tolerance = 0.05, altitude_frame = "relative", start_at = None,
        fence_margin = 5.0))]
    #[allow(clippy::too_many_arguments)]
    fn missions(
        &self,
        py: Python<'_>,
        format: &str,
        #[pyo3(from_py_with = kw::altitude)] altitude: f64,
        sprayer: &str,
        #[pyo3(from_py_with = kw::servo_channel)] servo_channel: i64,
        #[pyo3(from_py_with = kw::pwm_on)] pwm_on: i64,
        #[pyo3(from_py_with = kw::pwm_off)] pwm_off: i64,
        #[pyo3(from_py_with = kw::relay)] relay: i64,
        #[pyo3(from_py_with = kw::actuator)] actuator: i64,
        end: &str,
        autopilot: Option<&str>,
        firmware: Option<&str>,
        vehicle_type: &str,
        #[pyo3(from_py_with = kw::max_items)] max_items: Option<i64>,
        #[pyo3(from_py_with = kw::fence_max_vertices)] fence_max_vertices: Option<i64>,
        #[pyo3(from_py_with = kw::path_tolerance)] path_tolerance: f64,
        altitude_frame: &str,
        start_at: Option<String>,
        #[pyo3(from_py_with = kw::fence_margin)] fence_margin: f64,
    ) -> PyResult<Vec<(u32, Option<u32>, String)>> {
        let args = MissionArgs {
            altitude,
            sprayer: sprayer.to_string(),
            servo_channel,
            pwm_on,
            pwm_off,
            relay,
            actuator,
            end: end.to_string(),
            autopilot: autopilot.or(firmware).map(str::to_string),
            vehicle_type: vehicle_type.to_string(),
            max_items,
            fence_max_vertices,
            path_tolerance,
            altitude_frame: altitude_frame.to_string(),
            start_at,
            fence_margin,
        };
        let format = format.to_string();
        py.detach(|| {
            guard(|| {
                if format == "kml" {
                    return Err(AgriError::option("format", "a KML map holds every mission: use mission(\"kml\")"));
                }
                let (b, _) = self.build(&format, &args)?;
                b.missions
                    .iter()
                    .map(|m| Ok((m.vehicle, m.route.sortie, Self::mission_text(&format, m, &b)?)))
                    .collect()
            })
        })
        .map_err(to_py)
    }

    /// A picture of the plan over its field, as `agri-cli render` draws it: SVG text for
    /// `format="svg"`, PNG bytes for `format="png"`. `width` and `height` are in pixels (height
    /// from the field's shape by default); `title` defaults to the field's `properties.name`.
    #[pyo3(signature = (format = "svg", *, width = agri_render::DEFAULT_WIDTH_PX as i64, height = None, title = None))]
    fn render<'py>(
        &self,
        py: Python<'py>,
        format: &str,
        #[pyo3(from_py_with = kw::px_width)] width: i64,
        #[pyo3(from_py_with = kw::px_height)] height: Option<i64>,
        title: Option<String>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let fmt = match format {
            "svg" => agri_render::Format::Svg,
            "png" => agri_render::Format::Png,
            _ => return Err(crate::errors::option("format", format!("must be \"svg\" or \"png\", got {format:?}"))),
        };
        let px = |name: &str, v: i64| {
            u32::try_from(v).map_err(|_| crate::errors::option(name, format!("{v} px is not a picture size")))
        };
        let (w, h) = (px("width", width)?, height.map(|h| px("height", h)).transpose()?);
        let bytes = py.detach(|| guard(|| self.render_bytes(fmt, w, h, title))).map_err(to_py)?;
        Ok(match fmt {
            agri_render::Format::Svg => PyString::new(py, &String::from_utf8_lossy(&bytes)).into_any(),
            agri_render::Format::Png => PyBytes::new(py, &bytes).into_any(),
        })
    }

    fn __reduce__<'py>(&self, py: Python<'py>) -> PyResult<(Bound<'py, PyAny>, (Bound<'py, PyBytes>,))> {
        let b = py.detach(|| self.state_bytes()).map_err(to_py)?;
        let f = py.import("agriplan._agriplan")?.getattr("_plan_from_state")?;
        Ok((f, (PyBytes::new(py, &b),)))
    }

    fn __repr__(&self) -> String {
        let s = &self.plan.summary;
        let name = self.input.name.as_deref().map(|n| format!("{n:?} ")).unwrap_or_default();
        let vehicles = self.plan.waypoints.iter().map(|w| w.vehicle).max().map_or(1, |v| v + 1);
        let sorties = s.sorties.as_ref().map(|r| format!(", {} sorties", r.len())).unwrap_or_default();
        format!(
            "<agriplan.Plan {name}{:.2} ha, {} width {} m, {vehicles} aircraft{sorties}: {} cells, {} swaths, coverage {:.2} %, path {:.0} m, {:.0} s>",
            s.sprayable_area_m2 / 1e4,
            self.plan.algorithm,
            self.plan.width_m,
            s.n_cells,
            s.n_swaths,
            s.coverage_pct,
            s.path_length_m,
            s.est_time_s
        )
    }

    /// Equal when the two plans are the same plan of the same field with the same settings: the
    /// pickled state byte for byte, but for the time planning took (`plan_ms`).
    fn __eq__(&self, py: Python<'_>, other: &Bound<'_, PyAny>) -> PyResult<bool> {
        let Ok(other) = other.cast::<PyPlan>() else { return Ok(false) };
        let other = other.borrow();
        let other: &PyPlan = &other;
        let (a, b) = py.detach(|| (self.content_bytes(), other.content_bytes()));
        Ok(a.map_err(to_py)? == b.map_err(to_py)?)
    }

    /// A hash of the content `==` compares.
    fn __hash__(&self, py: Python<'_>) -> PyResult<u64> {
        use std::hash::{Hash, Hasher};
        let b = py.detach(|| self.content_bytes()).map_err(to_py)?;
        let mut h = std::collections::hash_map::DefaultHasher::new();
        b.hash(&mut h);
        Ok(h.finish())
    }

    /// The plan as a GeoPandas GeoDataFrame, one row per feature of `__geo_interface__` (the
    /// cells, lines and waypoints) with their properties as columns (kind, vehicle, sortie, seq,
    /// spray, speed_mps, t_s, ...), in EPSG:4326 (no CRS for a field in local metres). Needs
    /// geopandas (an ImportError without it).
    fn to_geodataframe<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let gdf = py.import("geopandas")?.getattr("GeoDataFrame")?;
        let features = self.__geo_interface__(py)?.get_item("features")?;
        let kwargs = PyDict::new(py);
        if !matches!(self.input.frame, LocalFrame::Local) {
            kwargs.set_item("crs", "EPSG:4326")?;
        }
        gdf.call_method("from_features", (features,), Some(&kwargs))
    }

    /// The picture a notebook shows: the plan over its field as SVG.
    fn _repr_svg_(&self, py: Python<'_>) -> PyResult<String> {
        let bytes = py
            .detach(|| guard(|| self.render_bytes(agri_render::Format::Svg, agri_render::DEFAULT_WIDTH_PX, None, None)))
            .map_err(to_py)?;
        Ok(String::from_utf8_lossy(&bytes).into_owned())
    }

    /// The field the plan was made for, as GeoJSON text (obstacles and no-spray zones included).
    #[getter]
    fn field_geojson(&self) -> &str {
        &self.settings.field_text
    }

    /// The field's `properties.name`, if it has one.
    #[getter]
    fn name(&self) -> Option<&str> {
        self.input.name.as_deref()
    }

    /// "lonlat" for a WGS84 field, "local" for one in local metres.
    #[getter]
    fn crs(&self) -> &'static str {
        if self.input.frame.is_geodetic() {
            "lonlat"
        } else {
            "local"
        }
    }

    /// The local frame's origin (lon, lat); None for a field in local metres.
    #[getter]
    fn origin(&self) -> Option<(f64, f64)> {
        match self.input.frame {
            LocalFrame::Geodetic { origin } => Some((origin[0], origin[1])),
            LocalFrame::Local => None,
        }
    }

    /// The planner: "boustrophedon" or "grid".
    #[getter]
    fn algorithm(&self) -> &str {
        &self.plan.algorithm
    }

    /// Spray width, m.
    #[getter]
    fn width_m(&self) -> f64 {
        self.plan.width_m
    }

    /// Driving direction(s), degrees clockwise from north (one per field part).
    #[getter]
    fn angles_deg(&self) -> Vec<f64> {
        self.plan.angles_deg.clone()
    }

    /// Take-off and landing point in the field's coordinates, if the plan has one.
    #[getter]
    fn home(&self) -> Option<(f64, f64)> {
        self.plan.home.map(|h| {
            let p = self.input.frame.to_input(h);
            (p.x, p.y)
        })
    }

    /// Number of aircraft in the plan.
    #[getter]
    fn n_vehicles(&self) -> usize {
        self.vehicle_count()
    }

    /// Area inside the field's outer boundary, m².
    #[getter]
    fn field_area_m2(&self) -> f64 {
        self.plan.summary.field_area_m2
    }
    /// Field minus obstacles and no-spray zones, m².
    #[getter]
    fn sprayable_area_m2(&self) -> f64 {
        self.plan.summary.sprayable_area_m2
    }
    /// Number of decomposition cells.
    #[getter]
    fn n_cells(&self) -> usize {
        self.plan.summary.n_cells
    }
    /// Number of swaths (straight spray rows, headland passes excluded).
    #[getter]
    fn n_swaths(&self) -> usize {
        self.plan.summary.n_swaths
    }
    /// Length flown with nozzles on, m.
    #[getter]
    fn spray_length_m(&self) -> f64 {
        self.plan.summary.spray_length_m
    }
    /// Length of turns, m.
    #[getter]
    fn turn_length_m(&self) -> f64 {
        self.plan.summary.turn_length_m
    }
    /// Length of transits, m.
    #[getter]
    fn transit_length_m(&self) -> f64 {
        self.plan.summary.transit_length_m
    }
    /// Total path length, m.
    #[getter]
    fn path_length_m(&self) -> f64 {
        self.plan.summary.path_length_m
    }
    /// Estimated mission time from take-off to landing, s.
    #[getter]
    fn est_time_s(&self) -> f64 {
        self.plan.summary.est_time_s
    }
    /// Time spent planning, ms (the checker excluded).
    #[getter]
    fn plan_ms(&self) -> f64 {
        self.plan.summary.plan_ms
    }
    /// Share of the sprayable area sprayed, %.
    #[getter]
    fn coverage_pct(&self) -> f64 {
        self.plan.summary.coverage_pct
    }
    /// Area sprayed more than once, % of the sprayable area.
    #[getter]
    fn overlap_pct(&self) -> f64 {
        self.plan.summary.overlap_pct
    }
    /// Area sprayed outside the sprayable area, % of it.
    #[getter]
    fn outside_spray_pct(&self) -> f64 {
        self.plan.summary.outside_spray_pct
    }
    /// Time until the last aircraft has landed, s (several aircraft), else None.
    #[getter]
    fn makespan_s<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.summary_item(py, "makespan_s")
    }
    /// Smallest distance between two aircraft at any instant, m (several aircraft), else None.
    #[getter]
    fn min_separation_m<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.summary_item(py, "min_separation_m")
    }
    /// One dict per aircraft (several aircraft), else None.
    #[getter]
    fn vehicles<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.summary_item(py, "vehicles")
    }
    /// One dict per sortie (a mission cut into sorties), else None.
    #[getter]
    fn sorties<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        self.summary_item(py, "sorties")
    }
}
