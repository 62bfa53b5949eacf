//! Reads a plan into WGS84 routes: from a plan GeoJSON file (ours or anyone's that follows the
//! output contract) or from a [`Plan`] in memory.
//!
//! Waypoints are the plan's `kind: "waypoint"` Points, per `vehicle` (and per `sortie` where the
//! plan carries it: one route each), in `seq` order (file order where `seq` is absent). A plan without waypoint Points gets them from its spray, turn and
//! transit lines: every vertex, in file order, nozzles on along spray lines.

use super::{GeoLine, GeoRoute, GeoWaypoint, PlanGeo};
use crate::error::{AgriError, Result};
use crate::field::LocalFrame;
use crate::path::{Plan, SegmentKind};
use geo::Coord;
use serde_json::{Map, Value};
use std::collections::BTreeMap;

/// Options for reading a plan file.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct PlanReadOptions {
    /// Origin `[lon, lat]` to place a plan in local metres (`properties.crs = "local"`) on the
    /// Earth. Ignored for a lon/lat plan.
    pub origin: Option<[f64; 2]>,
}

fn err(problem: impl Into<String>, location: impl Into<String>) -> AgriError {
    AgriError::field(format!("plan: {}", problem.into()), location)
}

fn pair(v: &Value, loc: &str) -> Result<Coord<f64>> {
    let a = v.as_array().ok_or_else(|| err("a position is not an array", loc))?;
    match (a.first().and_then(Value::as_f64), a.get(1).and_then(Value::as_f64)) {
        (Some(x), Some(y)) if x.is_finite() && y.is_finite() => Ok(Coord { x, y }),
        _ => Err(err("a position is not two finite numbers", loc)),
    }
}

/// Maps input coordinates to lon/lat: as they are, or from local metres through the origin.
struct ToLonLat {
    local: Option<LocalFrame>,
}

impl ToLonLat {
    fn map(&self, c: Coord<f64>, loc: &str) -> Result<[f64; 2]> {
        let p = match &self.local {
            Some(f) => f.to_input(c),
            None => c,
        };
        if !((-180.0..=180.0).contains(&p.x) && (-90.0..=90.0).contains(&p.y)) {
            return Err(err(
                format!("position ({}, {}) is not WGS84 lon/lat (a plan in metres needs properties.crs = \"local\" and an origin)", p.x, p.y),
                loc,
            ));
        }
        Ok([p.x, p.y])
    }
}

fn vehicle_of(props: &Map<String, Value>, loc: &str) -> Result<u32> {
    match props.get("vehicle") {
        None | Some(Value::Null) => Ok(0),
        Some(v) => v
            .as_u64()
            .and_then(|n| u32::try_from(n).ok())
            .ok_or_else(|| err("`vehicle` is not a non-negative integer", loc)),
    }
}

/// Reads a plan GeoJSON FeatureCollection into WGS84 routes and lines.
///
/// A plan whose collection `properties.crs` is `"local"` is in metres: it is refused unless
/// `opts.origin` places it on the Earth.
pub fn plan_geo_from_geojson(text: &str, opts: &PlanReadOptions) -> Result<PlanGeo> {
    let doc: Value = serde_json::from_str(text).map_err(|e| err(format!("not JSON ({e})"), "the plan file"))?;
    let obj = doc.as_object().ok_or_else(|| err("not a JSON object", "the plan file"))?;
    if obj.get("type").and_then(Value::as_str) != Some("FeatureCollection") {
        return Err(err("not a GeoJSON FeatureCollection", "the plan file"));
    }
    let empty = Map::new();
    let props = obj.get("properties").and_then(Value::as_object).unwrap_or(&empty);
    let is_local = props.get("crs").and_then(Value::as_str) == Some("local");
    let map = if is_local {
        match opts.origin {
            Some(o) => ToLonLat { local: Some(LocalFrame::Geodetic { origin: o }) },
            None => {
                return Err(AgriError::option(
                    "origin",
                    "the plan is in local metres (properties.crs = \"local\"); mission files need lon/lat: give --origin lon,lat of the plan's (0, 0)",
                ))
            }
        }
    } else {
        ToLonLat { local: None }
    };
    let features =
        obj.get("features").and_then(Value::as_array).ok_or_else(|| err("no `features` array", "the plan file"))?;
    let mut lines = Vec::new();
    // (vehicle, sortie) -> [(seq or file index, file index, waypoint)]
    type Numbered = Vec<(u64, usize, GeoWaypoint)>;
    let mut wps: BTreeMap<(u32, Option<u32>), Numbered> = BTreeMap::new();
    for (i, f) in features.iter().enumerate() {
        let loc = format!("plan feature {i}");
        let fp = f.get("properties").and_then(Value::as_object).unwrap_or(&empty);
        let Some(kind) = fp.get("kind").and_then(Value::as_str) else { continue };
        let geom = f.get("geometry").unwrap_or(&Value::Null);
        let coords = geom.get("coordinates").unwrap_or(&Value::Null);
        let gtype = geom.get("type").and_then(Value::as_str).unwrap_or("");
        if kind == "waypoint" {
            if gtype != "Point" {
                return Err(err("a waypoint is not a Point", loc));
            }
            let p = map.map(pair(coords, &loc)?, &loc)?;
            let vehicle = vehicle_of(fp, &loc)?;
            let sortie = match fp.get("sortie") {
                None | Some(Value::Null) => None,
                Some(v) => Some(
                    v.as_u64()
                        .and_then(|n| u32::try_from(n).ok())
                        .ok_or_else(|| err("`sortie` is not a non-negative integer", &loc))?,
                ),
            };
            let seq = fp.get("seq").and_then(Value::as_u64).unwrap_or(i as u64);
            let num = |k: &str| fp.get(k).and_then(Value::as_f64).filter(|v| v.is_finite());
            let w = GeoWaypoint {
                lon: p[0],
                lat: p[1],
                spray: fp.get("spray").and_then(Value::as_bool).unwrap_or(false),
                speed_mps: num("speed_mps"),
                t_s: num("t_s"),
                leg: None,
                pump: num("pump").map(|p| p.clamp(0.0, 1.0)),
            };
            wps.entry((vehicle, sortie)).or_default().push((seq, i, w));
        } else if let Some(k) = SegmentKind::parse(kind) {
            if gtype != "LineString" {
                return Err(err(format!("a {kind} line is not a LineString"), loc));
            }
            let arr = coords.as_array().ok_or_else(|| err("a line has no coordinates", &loc))?;
            let pts = arr.iter().map(|c| map.map(pair(c, &loc)?, &loc)).collect::<Result<Vec<_>>>()?;
            if pts.len() < 2 {
                return Err(err("a line has fewer than two positions", loc));
            }
            lines.push(GeoLine { kind: k, vehicle: vehicle_of(fp, &loc)?, coords: pts });
        }
    }
    let mut routes: Vec<GeoRoute> = wps
        .into_iter()
        .map(|((vehicle, sortie), mut v)| {
            v.sort_by_key(|&(seq, idx, _)| (seq, idx));
            GeoRoute { vehicle, sortie, waypoints: v.into_iter().map(|(_, _, w)| w).collect() }
        })
        .collect();
    if routes.is_empty() {
        routes = routes_from_lines(&lines);
    }
    let home = match props.get("home") {
        Some(h) if !h.is_null() => Some(map.map(pair(h, "properties.home")?, "properties.home")?),
        _ => None,
    };
    let width_m = props.get("width_m").and_then(Value::as_f64).filter(|w| w.is_finite() && *w > 0.0);
    Ok(PlanGeo { routes, lines, home, width_m })
}

/// Waypoints from lines, for plans that carry no waypoint Points: every vertex in order, per
/// vehicle; a vertex that repeats the previous one is dropped.
pub fn routes_from_lines(lines: &[GeoLine]) -> Vec<GeoRoute> {
    let mut by: BTreeMap<u32, Vec<GeoWaypoint>> = BTreeMap::new();
    for l in lines {
        let v = by.entry(l.vehicle).or_default();
        for (j, c) in l.coords.iter().enumerate() {
            let is_last = j + 1 == l.coords.len();
            let w = GeoWaypoint {
                lon: c[0],
                lat: c[1],
                spray: l.kind == SegmentKind::Spray && !is_last,
                speed_mps: None,
                t_s: None,
                leg: (!is_last).then_some(l.kind),
                pump: None,
            };
            match v.last_mut() {
                Some(prev) if prev.lon == w.lon && prev.lat == w.lat => {
                    // The line's first vertex is where the previous one ended: the new leg's
                    // state wins.
                    if !is_last {
                        prev.spray = w.spray;
                        prev.leg = w.leg;
                    }
                }
                _ => v.push(w),
            }
        }
    }
    by.into_iter().map(|(vehicle, waypoints)| GeoRoute { vehicle, sortie: None, waypoints }).collect()
}

/// The routes and lines of a plan in memory, mapped to lon/lat with the field's frame.
///
/// A plan in local metres ([`LocalFrame::Local`]) is refused unless `origin` places it.
pub fn plan_geo_from_plan(plan: &Plan, frame: &LocalFrame, origin: Option<[f64; 2]>) -> Result<PlanGeo> {
    let frame =
        match (frame, origin) {
            (LocalFrame::Geodetic { .. }, _) => *frame,
            (LocalFrame::Local, Some(o)) => LocalFrame::Geodetic { origin: o },
            (LocalFrame::Local, None) => return Err(AgriError::option(
                "origin",
                "the field is in local metres; mission files need lon/lat: give --origin lon,lat of the field's (0, 0)",
            )),
        };
    let ll = |c: Coord<f64>| {
        let p = frame.to_input(c);
        [p.x, p.y]
    };
    let sorties = plan.summary.sorties.is_some();
    let mut by: BTreeMap<(u32, Option<u32>), Vec<GeoWaypoint>> = BTreeMap::new();
    for w in &plan.waypoints {
        let p = ll(w.pos);
        by.entry((w.vehicle, sorties.then_some(w.sortie))).or_default().push(GeoWaypoint {
            lon: p[0],
            lat: p[1],
            spray: w.spray,
            speed_mps: (w.speed_mps > 0.0).then_some(w.speed_mps),
            t_s: Some(w.t_s),
            leg: None,
            pump: w.pump,
        });
    }
    let lines: Vec<GeoLine> = plan
        .segments
        .iter()
        .map(|s| GeoLine { kind: s.kind, vehicle: s.vehicle, coords: s.points.iter().map(|&c| ll(c)).collect() })
        .collect();
    let mut routes: Vec<GeoRoute> =
        by.into_iter().map(|((vehicle, sortie), waypoints)| GeoRoute { vehicle, sortie, waypoints }).collect();
    if routes.is_empty() {
        routes = routes_from_lines(&lines);
    }
    Ok(PlanGeo { routes, lines, home: plan.home.map(ll), width_m: Some(plan.width_m).filter(|w| *w > 0.0) })
}
