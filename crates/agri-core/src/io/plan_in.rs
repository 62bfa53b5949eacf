//! Reads a plan GeoJSON (ours or anyone's that follows the output contract) into local metres.
//!
//! The contract: a FeatureCollection (or a single Feature) whose features carry `properties.kind`:
//! - `spray`, `turn`, `transit`: a LineString, or a MultiLineString (one [`PathLine`] per part),
//!   with optional `vehicle` (integer ≥ 0, default 0) and `width_m` (default: the collection's
//!   `properties.width_m`);
//! - `waypoint`: a Point with optional `vehicle`, `seq`, `spray`, `speed_mps`, `t_s`;
//! - `cell`: a Polygon with an optional `cell` index.
//!
//! Features of other kinds, or without a `kind`, are ignored. Anything malformed in a feature that
//! counts (a wrong geometry type, a bad coordinate, a property of the wrong type) is an
//! [`AgriError::InvalidField`] located at `plan feature N` (N counted from 0 in file order).

use crate::check::PathLine;
use crate::error::{AgriError, Result};
use crate::field::LocalFrame;
use crate::path::SegmentKind;
use geo::{Coord, LineString, Polygon};
use serde_json::{Map, Value};

/// A `kind: "waypoint"` Point of a plan.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanWaypoint {
    /// Position, local metres.
    pub pos: Coord<f64>,
    /// Aircraft (0-based); 0 when absent.
    pub vehicle: u32,
    /// Flight order within the vehicle; file order when absent.
    pub seq: u64,
    /// Nozzles on for the leg that starts here; false when absent.
    pub spray: bool,
    /// Speed on the leg that starts here, m/s.
    pub speed_mps: Option<f64>,
    /// Estimated seconds since take-off.
    pub t_s: Option<f64>,
}

/// A plan read from GeoJSON, in local metres.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PlanDoc {
    /// Spray, turn and transit lines in file order (other kinds ignored).
    pub lines: Vec<PathLine>,
    /// Waypoints in file order.
    pub waypoints: Vec<PlanWaypoint>,
    /// `kind: "cell"` polygons with their `cell` index (file order when absent).
    pub cells: Vec<(u32, Polygon<f64>)>,
    /// The `rate_l_ha` of each line of `lines` (same index), litres per hectare: a
    /// prescription's rate ([`crate::Segment::rate_l_ha`]); `None` where the line has none.
    pub line_rates: Vec<Option<f64>>,
    /// `width_m` of the collection's properties, if any.
    pub width_m: Option<f64>,
    /// The collection's top-level `properties` (algorithm, summary, ...), as they are.
    pub properties: serde_json::Map<String, serde_json::Value>,
}

impl PlanDoc {
    /// A number of the summary's object `group` (`summary.wind.speed_mps`), if the plan says.
    fn summary_number(&self, group: &str, key: &str) -> Option<f64> {
        let v = self.properties.get("summary")?.get(group)?.get(key)?.as_f64();
        v.filter(|v| v.is_finite())
    }

    /// The wind the plan was made for (`summary.wind`), if it records one.
    pub fn wind(&self) -> Option<crate::wind::Wind> {
        let from_deg = self.summary_number("wind", "from_deg")?;
        Some(crate::wind::Wind { from_deg, speed_mps: self.summary_number("wind", "speed_mps")? })
    }

    /// The buffer and the drift per m/s the plan was made with (`summary.buffers`), each where it
    /// records it.
    pub fn buffer_settings(&self) -> (Option<f64>, Option<f64>) {
        (self.summary_number("buffers", "buffer_m"), self.summary_number("buffers", "drift_m_per_mps"))
    }
}

/// Parses a plan GeoJSON; coordinates are mapped to local metres with `frame` (the field's).
///
/// A line's `width_m` is its own, else the collection's `properties.width_m`. A waypoint's `seq`
/// defaults to its index among the waypoints in file order, a cell's index to its index among
/// the cells. Positions may carry a third (altitude) value, which is dropped. With a geodetic
/// frame, coordinates must be lon/lat in range.
///
/// # Errors
///
/// [`AgriError::InvalidField`] when the text is not JSON, not a FeatureCollection or Feature
/// (location `plan`), or when a feature that counts is malformed (location `plan feature N`):
/// a line with fewer than two positions, a polygon ring with fewer than three, a coordinate that
/// is not a pair of finite numbers, a property of the wrong type (`vehicle` and `cell` must be
/// integers in 0..2³², `seq` a non-negative integer, `spray` a boolean, the others numbers; `null`
/// counts as absent).
///
/// # Examples
///
/// ```
/// use agri_core::field::LocalFrame;
/// use agri_core::io::plan_in::parse_plan_geojson;
///
/// let text = r#"{"type": "FeatureCollection", "properties": {"width_m": 5},
///   "features": [{"type": "Feature", "properties": {"kind": "spray", "vehicle": 1},
///                 "geometry": {"type": "LineString", "coordinates": [[0, 0], [0, 100]]}}]}"#;
/// let plan = parse_plan_geojson(text, &LocalFrame::Local)?;
/// assert_eq!(plan.lines.len(), 1);
/// assert_eq!((plan.lines[0].vehicle, plan.lines[0].width_m), (1, Some(5.0)));
/// # Ok::<(), agri_core::AgriError>(())
/// ```
pub fn parse_plan_geojson(text: &str, frame: &LocalFrame) -> Result<PlanDoc> {
    let doc: Value = serde_json::from_str(text).map_err(|e| AgriError::field(format!("not JSON: {e}"), "plan"))?;
    let mut plan = PlanDoc::default();
    let features: Vec<&Value> = match doc.get("type").and_then(Value::as_str) {
        Some("FeatureCollection") => {
            if let Some(props) = doc.get("properties") {
                match props {
                    Value::Object(m) => plan.properties = m.clone(),
                    Value::Null => {}
                    _ => return Err(AgriError::field("properties is not an object", "plan")),
                }
            }
            plan.width_m =
                opt_number(&plan.properties, "width_m").map_err(|p| AgriError::field(p, "plan properties"))?;
            match doc.get("features") {
                Some(Value::Array(a)) => a.iter().collect(),
                _ => return Err(AgriError::field("a FeatureCollection needs a features array", "plan")),
            }
        }
        Some("Feature") => vec![&doc],
        _ => return Err(AgriError::field("not a GeoJSON FeatureCollection or Feature", "plan")),
    };
    for (n, f) in features.into_iter().enumerate() {
        feature(&mut plan, f, frame).map_err(|problem| AgriError::field(problem, format!("plan feature {n}")))?;
    }
    Ok(plan)
}

/// What a feature of interest is.
enum Kind {
    /// A path line.
    Path(SegmentKind),
    /// A waypoint.
    Waypoint,
    /// A decomposition cell.
    Cell,
}

/// Reads one feature into `plan`; the problem in words when it is malformed.
fn feature(plan: &mut PlanDoc, f: &Value, frame: &LocalFrame) -> std::result::Result<(), String> {
    let Value::Object(f) = f else {
        return Err("a feature must be an object".into());
    };
    let empty = Map::new();
    let props = match f.get("properties") {
        Some(Value::Object(m)) => m,
        None | Some(Value::Null) => &empty,
        Some(_) => return Err("properties is not an object".into()),
    };
    let kind = match props.get("kind").and_then(Value::as_str) {
        Some("waypoint") => Kind::Waypoint,
        Some("cell") => Kind::Cell,
        Some(s) => match SegmentKind::parse(s) {
            Some(k) => Kind::Path(k),
            None => return Ok(()), // another kind: not ours to read
        },
        None => return Ok(()),
    };
    let geometry = match f.get("geometry") {
        Some(Value::Object(g)) => g,
        _ => return Err("the feature has no geometry object".into()),
    };
    let gtype = geometry.get("type").and_then(Value::as_str).unwrap_or("");
    let coords = geometry.get("coordinates").ok_or("the geometry has no coordinates")?;
    match kind {
        Kind::Path(kind) => {
            let vehicle = opt_u32(props, "vehicle")?.unwrap_or(0);
            let width_m = opt_number(props, "width_m")?.or(plan.width_m);
            let parts = match gtype {
                "LineString" => vec![line(coords, frame)?],
                "MultiLineString" => array(coords, "MultiLineString coordinates")?
                    .iter()
                    .enumerate()
                    .map(|(i, c)| line(c, frame).map_err(|p| format!("part {i}: {p}")))
                    .collect::<std::result::Result<_, _>>()?,
                other => {
                    return Err(format!(
                        "a {} line needs a LineString or MultiLineString, not {other:?}",
                        kind.as_str()
                    ))
                }
            };
            let rate = opt_number(props, "rate_l_ha")?;
            plan.line_rates.extend(std::iter::repeat_n(rate, parts.len()));
            plan.lines.extend(parts.into_iter().map(|line| PathLine { kind, vehicle, line, width_m }));
        }
        Kind::Waypoint => {
            if gtype != "Point" {
                return Err(format!("a waypoint needs a Point, not {gtype:?}"));
            }
            let seq = match props.get("seq") {
                None | Some(Value::Null) => plan.waypoints.len() as u64,
                Some(v) => v.as_u64().ok_or("seq is not a non-negative integer")?,
            };
            let spray = match props.get("spray") {
                None | Some(Value::Null) => false,
                Some(v) => v.as_bool().ok_or("spray is not a boolean")?,
            };
            plan.waypoints.push(PlanWaypoint {
                pos: position(coords, frame)?,
                vehicle: opt_u32(props, "vehicle")?.unwrap_or(0),
                seq,
                spray,
                speed_mps: opt_number(props, "speed_mps")?,
                t_s: opt_number(props, "t_s")?,
            });
        }
        Kind::Cell => {
            if gtype != "Polygon" {
                return Err(format!("a cell needs a Polygon, not {gtype:?}"));
            }
            let index = opt_u32(props, "cell")?.unwrap_or(plan.cells.len() as u32);
            plan.cells.push((index, polygon(coords, frame)?));
        }
    }
    Ok(())
}

/// `v` as an array, or a message naming `what`.
fn array<'a>(v: &'a Value, what: &str) -> std::result::Result<&'a Vec<Value>, String> {
    v.as_array().ok_or_else(|| format!("{what} is not an array"))
}

/// A position mapped to local metres.
fn position(v: &Value, frame: &LocalFrame) -> std::result::Result<Coord<f64>, String> {
    let a = array(v, "a position")?;
    let (Some(x), Some(y)) = (a.first().and_then(Value::as_f64), a.get(1).and_then(Value::as_f64)) else {
        return Err(format!("position {v} is not [x, y]"));
    };
    if !x.is_finite() || !y.is_finite() {
        return Err(format!("position [{x}, {y}] is not finite"));
    }
    if frame.is_geodetic() && (x.abs() > 180.0 || y.abs() > 90.0) {
        return Err(format!("position [{x}, {y}] is not lon/lat"));
    }
    let c = frame.to_local(Coord { x, y });
    if !c.x.is_finite() || !c.y.is_finite() {
        return Err(format!("position [{x}, {y}] does not map to local metres"));
    }
    Ok(c)
}

/// A list of positions mapped to local metres.
fn positions(v: &Value, frame: &LocalFrame) -> std::result::Result<Vec<Coord<f64>>, String> {
    array(v, "coordinates")?
        .iter()
        .enumerate()
        .map(|(i, p)| position(p, frame).map_err(|e| format!("vertex {i}: {e}")))
        .collect()
}

/// A LineString's coordinates: at least two positions (RFC 7946).
fn line(v: &Value, frame: &LocalFrame) -> std::result::Result<LineString<f64>, String> {
    let pts = positions(v, frame)?;
    if pts.len() < 2 {
        return Err(format!("a LineString needs at least 2 positions, it has {}", pts.len()));
    }
    Ok(LineString::new(pts))
}

/// A Polygon's coordinates: rings of at least three positions (closed here when they are not).
fn polygon(v: &Value, frame: &LocalFrame) -> std::result::Result<Polygon<f64>, String> {
    let mut rings = Vec::new();
    for (i, r) in array(v, "Polygon coordinates")?.iter().enumerate() {
        let pts = positions(r, frame).map_err(|e| format!("ring {i}: {e}"))?;
        if pts.len() < 3 {
            return Err(format!("ring {i} needs at least 3 positions, it has {}", pts.len()));
        }
        rings.push(LineString::new(pts));
    }
    let mut rings = rings.into_iter();
    let exterior = rings.next().ok_or("a Polygon needs an exterior ring")?;
    Ok(Polygon::new(exterior, rings.collect()))
}

/// An optional number property (`null` counts as absent).
fn opt_number(props: &Map<String, Value>, key: &str) -> std::result::Result<Option<f64>, String> {
    match props.get(key) {
        None | Some(Value::Null) => Ok(None),
        Some(v) => v.as_f64().filter(|x| x.is_finite()).map(Some).ok_or_else(|| format!("{key} {v} is not a number")),
    }
}

/// An optional integer property in `0..2³²` (`null` counts as absent).
fn opt_u32(props: &Map<String, Value>, key: &str) -> std::result::Result<Option<u32>, String> {
    match props.get(key) {
        None | Some(Value::Null) => Ok(None),
        Some(v) => v
            .as_u64()
            .and_then(|n| u32::try_from(n).ok())
            .map(Some)
            .ok_or_else(|| format!("{key} {v} is not an integer in 0..2^32")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn fc(features: &str) -> String {
        format!(
            r#"{{"type": "FeatureCollection", "properties": {{"width_m": 4, "algorithm": "x"}}, "features": [{features}]}}"#
        )
    }

    fn err_location(text: &str) -> String {
        match parse_plan_geojson(text, &LocalFrame::Local) {
            Err(AgriError::InvalidField { location, .. }) => location,
            other => format!("unexpected {other:?}"),
        }
    }

    #[test]
    fn reads_lines_waypoints_and_cells() {
        let text = fc(r#"
            {"type": "Feature", "properties": {"kind": "spray", "width_m": 6},
             "geometry": {"type": "LineString", "coordinates": [[0, 0], [0, 10, 3]]}},
            {"type": "Feature", "properties": {"kind": "transit", "vehicle": 2},
             "geometry": {"type": "MultiLineString", "coordinates": [[[0, 0], [1, 0]], [[2, 0], [3, 0], [3, 1]]]}},
            {"type": "Feature", "properties": {"kind": "headland"},
             "geometry": {"type": "LineString", "coordinates": [[0, 0], [1, 1]]}},
            {"type": "Feature", "properties": null, "geometry": null},
            {"type": "Feature", "properties": {"kind": "waypoint", "vehicle": 1, "seq": 7, "spray": true, "speed_mps": 5, "t_s": 12.5},
             "geometry": {"type": "Point", "coordinates": [5, 6]}},
            {"type": "Feature", "properties": {"kind": "waypoint"},
             "geometry": {"type": "Point", "coordinates": [1, 2]}},
            {"type": "Feature", "properties": {"kind": "cell", "cell": 3},
             "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1], [0, 0]]]}},
            {"type": "Feature", "properties": {"kind": "cell"},
             "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [1, 0], [1, 1]]]}}
        "#);
        let plan = parse_plan_geojson(&text, &LocalFrame::Local).unwrap_or_default();
        assert_eq!(plan.width_m, Some(4.0));
        assert_eq!(plan.properties.get("algorithm").and_then(Value::as_str), Some("x"));
        assert_eq!(plan.lines.len(), 3);
        let l0 = &plan.lines[0];
        assert_eq!((l0.kind, l0.vehicle, l0.width_m), (SegmentKind::Spray, 0, Some(6.0)));
        assert_eq!(l0.line.0[1], Coord { x: 0.0, y: 10.0 });
        let l2 = &plan.lines[2];
        assert_eq!((l2.kind, l2.vehicle, l2.width_m, l2.line.0.len()), (SegmentKind::Transit, 2, Some(4.0), 3));
        assert_eq!(plan.waypoints.len(), 2);
        let w = &plan.waypoints[0];
        assert_eq!((w.vehicle, w.seq, w.spray, w.speed_mps, w.t_s), (1, 7, true, Some(5.0), Some(12.5)));
        let w = &plan.waypoints[1];
        assert_eq!((w.vehicle, w.seq, w.spray, w.speed_mps, w.t_s), (0, 1, false, None, None));
        assert_eq!(w.pos, Coord { x: 1.0, y: 2.0 });
        assert_eq!(plan.cells.len(), 2);
        assert_eq!((plan.cells[0].0, plan.cells[1].0), (3, 1));
        // The open ring was closed.
        assert_eq!(plan.cells[1].1.exterior().0.len(), 4);
    }

    #[test]
    fn single_feature_and_geodetic_frame() {
        let text = r#"{"type": "Feature", "properties": {"kind": "turn"},
            "geometry": {"type": "LineString", "coordinates": [[10, 50], [10.001, 50]]}}"#;
        let frame = LocalFrame::Geodetic { origin: [10.0, 50.0] };
        let plan = parse_plan_geojson(text, &frame).unwrap_or_default();
        assert_eq!(plan.lines.len(), 1);
        let end = plan.lines[0].line.0[1];
        // 0.001° of longitude at 50° N is about 71.7 m east.
        assert!((end.x - 71.7).abs() < 0.1 && end.y.abs() < 0.01, "{end:?}");
        assert_eq!(plan.lines[0].width_m, None);
    }

    #[test]
    fn malformed_features_are_located() {
        let spray = |geom: &str, props: &str| {
            fc(&format!(
                r#"{{"type": "Feature", "properties": {{"kind": "x"}}, "geometry": null}},
                {{"type": "Feature", "properties": {{"kind": "spray"{props}}}, "geometry": {geom}}}"#
            ))
        };
        let ls = r#"{"type": "LineString", "coordinates": [[0, 0], [1, 1]]}"#;
        for bad in [
            spray(r#"{"type": "Point", "coordinates": [0, 0]}"#, ""),
            spray(r#"{"type": "LineString", "coordinates": [[0, 0]]}"#, ""),
            spray(r#"{"type": "LineString", "coordinates": [[0, "a"], [1, 1]]}"#, ""),
            spray(r#"{"type": "LineString", "coordinates": [[0], [1, 1]]}"#, ""),
            spray(r#"{"type": "LineString"}"#, ""),
            spray("null", ""),
            spray(ls, r#", "vehicle": -1"#),
            spray(ls, r#", "vehicle": 1.5"#),
            spray(ls, r#", "vehicle": 5000000000"#),
            spray(ls, r#", "width_m": "5""#),
        ] {
            assert_eq!(err_location(&bad), "plan feature 1", "{bad}");
        }
        let wp = fc(r#"{"type": "Feature", "properties": {"kind": "waypoint", "seq": -3},
            "geometry": {"type": "Point", "coordinates": [0, 0]}}"#);
        assert_eq!(err_location(&wp), "plan feature 0");
        let wp = fc(r#"{"type": "Feature", "properties": {"kind": "waypoint", "spray": 1},
            "geometry": {"type": "Point", "coordinates": [0, 0]}}"#);
        assert_eq!(err_location(&wp), "plan feature 0");
        let cell = fc(r#"{"type": "Feature", "properties": {"kind": "cell"},
            "geometry": {"type": "Polygon", "coordinates": [[[0, 0], [1, 0]]]}}"#);
        assert_eq!(err_location(&cell), "plan feature 0");
        for bad in ["", "[1, 2]", r#"{"type": "Point", "coordinates": [0, 0]}"#, r#"{"type": "FeatureCollection"}"#] {
            assert_eq!(err_location(bad), "plan", "{bad}");
        }
        let geo = r#"{"type": "Feature", "properties": {"kind": "turn"},
            "geometry": {"type": "LineString", "coordinates": [[200, 0], [0, 0]]}}"#;
        let frame = LocalFrame::Geodetic { origin: [0.0, 0.0] };
        assert!(matches!(parse_plan_geojson(geo, &frame), Err(AgriError::InvalidField { .. })));
    }
}
