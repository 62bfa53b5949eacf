//! A prescription from GeoJSON text: a FeatureCollection (or one Feature) of Polygon and
//! MultiPolygon zones, each with a numeric `properties.rate_l_ha`, in the field's coordinates
//! (lon/lat for a WGS84 field, metres for a local one), and optionally the collection's
//! `coverage` (a grid's extent: a field reaching beyond it is refused). Every refusal names the
//! zone.

use super::{Coverage, Prescription, Zone};
use crate::error::{AgriError, Result};
use crate::field::json_scan::{nonfinite_token, parse_json};
use crate::field::LocalFrame;
use geo::{Coord, LineString, MultiPolygon, Polygon};
use serde_json::{Map, Value};

/// Reads a prescription from GeoJSON `text` into local metres with the field's `frame`, and
/// checks it ([`Prescription::new`]).
///
/// Each feature is a zone: a Polygon or MultiPolygon with `properties.rate_l_ha`, a number of
/// litres per hectare (0: not sprayed). Its name is `properties.name`, else the feature's `id`,
/// else `zone N`. A `properties.unit`, when given, must be `L/ha` (or `l/ha`).
///
/// # Errors
///
/// [`AgriError::InvalidOptions`] for `--prescription`, naming the zone: text that is not JSON
/// or not GeoJSON features, a zone without a polygon, a missing or non-numeric rate, a NaN,
/// negative or too large rate, another unit, a coordinate not finite (or lon/lat out of range
/// on a WGS84 field), a ring of fewer than three points, an invalid polygon, or two overlapping
/// zones with different rates.
pub fn parse_prescription_geojson(text: &str, frame: &LocalFrame) -> Result<Prescription> {
    let bad = |problem: String| AgriError::option("prescription", problem);
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let doc = parse_json(text).map_err(|e| bad(e.to_string().replace("invalid field: ", "")))?;
    let features: Vec<Value> = match doc.get("type").and_then(Value::as_str) {
        Some("FeatureCollection") => match doc.get("features") {
            Some(Value::Array(a)) => a.clone(),
            _ => return Err(bad("a FeatureCollection needs a features array".into())),
        },
        Some("Feature") => vec![doc.clone()],
        other => {
            return Err(bad(format!(
                "expected a GeoJSON FeatureCollection or Feature of zones with rate_l_ha, got type {other:?}"
            )))
        }
    };
    if features.is_empty() {
        return Err(bad("the prescription has no zones".into()));
    }
    let zones = features.iter().enumerate().map(|(i, f)| zone(i, f, frame)).collect::<Result<Vec<_>>>()?;
    let rx = Prescription::new(zones)?;
    match doc.get("coverage") {
        None | Some(Value::Null) => Ok(rx),
        Some(c) => Ok(rx.with_coverage(coverage(c, frame)?)),
    }
}

/// The collection's `coverage`: `{"name": ..., "geometry": Polygon or MultiPolygon}`, the area
/// the prescription defines (a grid's extent).
fn coverage(c: &Value, frame: &LocalFrame) -> Result<Coverage> {
    let name = c.get("name").and_then(Value::as_str).unwrap_or("the prescription's coverage").to_string();
    let bad = |why: String| AgriError::option("prescription", format!("coverage ({name}): {why}"));
    let g = c.get("geometry").ok_or_else(|| bad("no geometry".into()))?;
    let polys: Vec<&Value> = match (g.get("type").and_then(Value::as_str), g.get("coordinates")) {
        (Some("Polygon"), Some(p)) => vec![p],
        (Some("MultiPolygon"), Some(Value::Array(ps))) => ps.iter().collect(),
        _ => return Err(bad("the geometry is not a Polygon or MultiPolygon".into())),
    };
    let mut area = Vec::with_capacity(polys.len());
    for (p, poly) in polys.iter().enumerate() {
        let rings = poly.as_array().ok_or_else(|| bad(format!("polygon {p} is not an array of rings")))?;
        let mut out = rings
            .iter()
            .enumerate()
            .map(|(k, r)| read_ring(r, frame).map_err(|why| bad(format!("polygon {p}, ring {k}: {why}"))))
            .collect::<Result<Vec<_>>>()?;
        if out.is_empty() {
            return Err(bad(format!("polygon {p} has no rings")));
        }
        let exterior = out.remove(0);
        area.push(Polygon::new(exterior, out));
    }
    Ok(Coverage { name, area: MultiPolygon::new(area) })
}

/// One feature as a zone.
fn zone(i: usize, f: &Value, frame: &LocalFrame) -> Result<Zone> {
    let empty = Map::new();
    let props = match f.get("properties") {
        Some(Value::Object(m)) => m,
        _ => &empty,
    };
    let name = match (props.get("name"), f.get("id")) {
        (Some(Value::String(s)), _) => s.clone(),
        (_, Some(Value::String(s))) => s.clone(),
        (_, Some(Value::Number(n))) => n.to_string(),
        _ => format!("zone {i}"),
    };
    let label = if name == format!("zone {i}") { name.clone() } else { format!("zone {i} ({name:?})") };
    let bad = |why: String| AgriError::option("prescription", format!("{label}: {why}"));
    if let Some(u) = props.get("unit") {
        let ok = u.as_str().is_some_and(|s| matches!(s.trim(), "L/ha" | "l/ha" | "l ha-1" | "L ha-1"));
        if !ok {
            return Err(bad(format!("unit is {u}: rates are read as litres per hectare (unit \"L/ha\")")));
        }
    }
    let rate = match props.get("rate_l_ha") {
        None | Some(Value::Null) => {
            return Err(bad("no rate_l_ha: every zone needs its rate in litres per hectare".into()))
        }
        Some(v) => match (v.as_f64(), nonfinite_token(v)) {
            (Some(r), _) => r,
            (None, Some(tok)) => return Err(bad(format!("rate_l_ha is {tok}: a rate is a finite number"))),
            (None, None) => return Err(bad(format!("rate_l_ha is {v}, not a number"))),
        },
    };
    let geometry = match f.get("geometry") {
        Some(Value::Object(g)) => g,
        _ => return Err(bad("the zone has no geometry (a Polygon or MultiPolygon)".into())),
    };
    let coords = geometry.get("coordinates").ok_or_else(|| bad("the geometry has no coordinates".into()))?;
    let polys: Vec<&Value> = match geometry.get("type").and_then(Value::as_str) {
        Some("Polygon") => vec![coords],
        Some("MultiPolygon") => {
            coords.as_array().ok_or_else(|| bad("MultiPolygon coordinates are not an array".into()))?.iter().collect()
        }
        other => return Err(bad(format!("a zone is a Polygon or MultiPolygon, not {other:?}"))),
    };
    let mut area = Vec::with_capacity(polys.len());
    for (p, poly) in polys.iter().enumerate() {
        let rings = poly.as_array().ok_or_else(|| bad(format!("polygon {p} is not an array of rings")))?;
        let mut out: Vec<LineString<f64>> = Vec::with_capacity(rings.len());
        for (k, ring) in rings.iter().enumerate() {
            let at = if polys.len() > 1 { format!("polygon {p}, ring {k}") } else { format!("ring {k}") };
            out.push(read_ring(ring, frame).map_err(|why| bad(format!("{at}: {why}")))?);
        }
        if out.is_empty() {
            return Err(bad(format!("polygon {p} has no rings")));
        }
        let exterior = out.remove(0);
        area.push(Polygon::new(exterior, out));
    }
    Ok(Zone { name, label, area: MultiPolygon::new(area), rate_l_ha: rate })
}

/// One ring in local metres, closed; the problem in words.
fn read_ring(ring: &Value, frame: &LocalFrame) -> std::result::Result<LineString<f64>, String> {
    let pts = ring.as_array().ok_or("not an array of positions")?;
    let mut out = Vec::with_capacity(pts.len() + 1);
    for (v, p) in pts.iter().enumerate() {
        let xy = p.as_array().filter(|a| a.len() >= 2).ok_or(format!("vertex {v} is not a position"))?;
        let (x, y) = match (xy[0].as_f64(), xy[1].as_f64()) {
            (Some(x), Some(y)) if x.is_finite() && y.is_finite() => (x, y),
            _ => return Err(format!("vertex {v}: a coordinate is not a finite number")),
        };
        if frame.is_geodetic() && !(x.abs() <= 180.0 && y.abs() <= 90.0) {
            return Err(format!("vertex {v}: ({x}, {y}) is not lon/lat in range (the field is WGS84)"));
        }
        let max = crate::field::geojson_in::MAX_LOCAL_COORD_M;
        let c = frame.to_local(Coord { x, y });
        if !(c.x.abs() <= max && c.y.abs() <= max) {
            return Err(format!("vertex {v}: ({x}, {y}) lies beyond {max:e} m of the field's frame"));
        }
        out.push(c);
    }
    out.dedup();
    if out.first() != out.last() {
        if let Some(&f) = out.first() {
            out.push(f);
        }
    }
    if out.len() < 4 {
        return Err("a ring needs at least three distinct points".into());
    }
    Ok(LineString::new(out))
}
