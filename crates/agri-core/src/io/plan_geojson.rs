//! Writes a plan as a GeoJSON FeatureCollection in the input's coordinates.
//!
//! Features, in flight order per vehicle: `spray` / `turn` / `transit` LineStrings (with
//! `vehicle`, `seq`, and `width_m` on spray lines), then the `waypoint` Points (with `spray`,
//! `speed_mps`, `t_s`), then the decomposition `cell` Polygons (with `cell`). The collection's
//! `properties` hold the algorithm, width, driving angle(s), origin and the summary. A plan cut
//! into sorties also writes `sortie` on every line and waypoint; a plan that follows a prescription
//! writes `rate_l_ha` (litres per hectare) on every spray line, and under rate control by pump
//! `pump` (the pump command, a fraction of its full flow) on every waypoint of a spray leg.

use crate::field::LocalFrame;
use crate::path::Plan;
use geo::Coord;
use serde_json::{json, Map, Value};

/// Decimal places kept for lon/lat: 1e-9 degrees is about 0.1 mm.
const LONLAT_DECIMALS: i32 = 9;
/// Decimal places kept for local metres: 0.1 mm.
const METRE_DECIMALS: i32 = 4;

fn round(v: f64, decimals: i32) -> f64 {
    let k = 10f64.powi(decimals);
    (v * k).round() / k
}

fn coord_json(frame: &LocalFrame, c: Coord<f64>) -> Value {
    let p = frame.to_input(c);
    let d = if frame.is_geodetic() { LONLAT_DECIMALS } else { METRE_DECIMALS };
    json!([round(p.x, d), round(p.y, d)])
}

/// The plan as a GeoJSON value.
pub fn plan_to_geojson(plan: &Plan, frame: &LocalFrame) -> Value {
    let mut features = Vec::new();
    let mut seq_by_vehicle: std::collections::BTreeMap<u32, u64> = Default::default();
    let sorties = plan.summary.sorties.is_some();
    for s in &plan.segments {
        let seq = seq_by_vehicle.entry(s.vehicle).or_insert(0);
        let mut props = Map::new();
        props.insert("kind".into(), json!(s.kind.as_str()));
        props.insert("vehicle".into(), json!(s.vehicle));
        props.insert("seq".into(), json!(*seq));
        if sorties {
            props.insert("sortie".into(), json!(s.sortie));
        }
        if s.kind == crate::path::SegmentKind::Spray {
            props.insert("width_m".into(), json!(plan.width_m));
        }
        if let Some(r) = s.rate_l_ha {
            props.insert("rate_l_ha".into(), json!(r));
        }
        *seq += 1;
        let coords: Vec<Value> = s.points.iter().map(|&c| coord_json(frame, c)).collect();
        features.push(json!({"type": "Feature", "properties": props,
            "geometry": {"type": "LineString", "coordinates": coords}}));
    }
    let mut wseq: std::collections::BTreeMap<u32, u64> = Default::default();
    for w in &plan.waypoints {
        let seq = wseq.entry(w.vehicle).or_insert(0);
        let mut props = json!({"kind": "waypoint", "vehicle": w.vehicle, "seq": *seq, "spray": w.spray,
            "speed_mps": round(w.speed_mps, 3), "t_s": round(w.t_s, 3)});
        if let (true, Value::Object(m)) = (sorties, &mut props) {
            m.insert("sortie".into(), json!(w.sortie));
        }
        if let (Some(pump), Value::Object(m)) = (w.pump, &mut props) {
            m.insert("pump".into(), json!(round(pump, 6)));
        }
        features.push(json!({"type": "Feature", "properties": props,
            "geometry": {"type": "Point", "coordinates": coord_json(frame, w.pos)}}));
        *seq += 1;
    }
    for (i, c) in plan.cells.iter().enumerate() {
        let rings: Vec<Value> = std::iter::once(c.exterior())
            .chain(c.interiors().iter())
            .map(|r| Value::Array(r.0.iter().map(|&p| coord_json(frame, p)).collect()))
            .collect();
        features.push(json!({"type": "Feature", "properties": {"kind": "cell", "cell": i},
            "geometry": {"type": "Polygon", "coordinates": rings}}));
    }
    let mut props = Map::new();
    props.insert("algorithm".into(), json!(plan.algorithm));
    props.insert("width_m".into(), json!(plan.width_m));
    props.insert("angles_deg".into(), json!(plan.angles_deg.iter().map(|a| round(*a, 6)).collect::<Vec<_>>()));
    match frame {
        LocalFrame::Geodetic { origin } => {
            props.insert("origin".into(), json!(origin));
        }
        LocalFrame::Local => {
            props.insert("crs".into(), json!("local"));
        }
    }
    if let Some(h) = plan.home {
        props.insert("home".into(), coord_json(frame, h));
    }
    let mut summary = serde_json::to_value(&plan.summary).unwrap_or(Value::Null);
    if let Value::Object(m) = &mut summary {
        // plan_ms varies from run to run; it is left out of the file so that the same input
        // gives the same bytes (it is printed by --json).
        m.remove("plan_ms");
        for v in m.values_mut() {
            if let Some(f) = v.as_f64() {
                if v.is_f64() {
                    *v = json!(round(f, 4));
                }
            }
        }
    }
    props.insert("summary".into(), summary);
    json!({"type": "FeatureCollection", "properties": props, "features": features})
}
