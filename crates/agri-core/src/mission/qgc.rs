//! QGroundControl `.plan` files (JSON, plan file version 1, mission version 2).
//!
//! Layout, as QGroundControl writes and requires it when loading:
//! - top level: `fileType: "Plan"`, `version: 1`, `groundStation`, and the objects `mission`,
//!   `geoFence` and `rallyPoints` (all three are required by its loader);
//! - `mission`: `version: 2`, `firmwareType` (MAV_AUTOPILOT), `vehicleType` (MAV_TYPE),
//!   `cruiseSpeed`, `hoverSpeed`, `globalPlanAltitudeMode` (QGroundControl's `AltMode`: 1
//!   relative to home, 4 terrain frame),
//!   `plannedHomePosition` `[lat, lon, alt]`, `items`;
//! - each item a `SimpleItem`: `type`, `command`, `frame`, `params` (7 values: param1..4, lat,
//!   lon, alt; NaN written as null, as QGroundControl does), `autoContinue`, `doJumpId`
//!   (numbered from 1); items with a position also `AltitudeMode` (as the mission's),
//!   `Altitude` (param 7) and `AMSLAltAboveTerrain` (null: not computed), as QGroundControl's
//!   `SimpleMissionItem::save` writes them;
//! - `geoFence`: `version: 2`, `polygons` (each `{inclusion, polygon: [[lat, lon], ...],
//!   version: 1}`, clockwise), `circles` (each `{circle: {center: [lat, lon], radius}, inclusion,
//!   version: 1}`);
//! - `rallyPoints`: `version: 2`, `points`.
//!
//! Note the order of coordinates: QGroundControl writes latitude first everywhere.

use super::{round_to, GeoFence, Mission, LONLAT_DECIMALS, MAV_FRAME_MISSION, PARAM_DECIMALS};
use serde_json::{json, Value};

fn num(v: f64, decimals: i32) -> Value {
    if v.is_finite() {
        json!(round_to(v, decimals))
    } else {
        Value::Null
    }
}

fn latlon(p: [f64; 2]) -> Value {
    json!([round_to(p[1], LONLAT_DECIMALS), round_to(p[0], LONLAT_DECIMALS)])
}

/// The geoFence object of a plan.
pub fn geofence_json(fence: &GeoFence) -> Value {
    let mut polygons = Vec::new();
    for (ring, inclusion) in fence.inclusion.iter().map(|r| (r, true)).chain(fence.exclusion.iter().map(|r| (r, false)))
    {
        polygons.push(json!({
            "inclusion": inclusion,
            "polygon": ring.iter().map(|&p| latlon(p)).collect::<Vec<_>>(),
            "version": 1,
        }));
    }
    let circles: Vec<Value> = fence
        .exclusion_circles
        .iter()
        .map(|&(c, r)| json!({"circle": {"center": latlon(c), "radius": round_to(r, 3)}, "inclusion": false, "version": 1}))
        .collect();
    json!({"circles": circles, "polygons": polygons, "version": 2})
}

/// The mission as a QGroundControl `.plan` value.
pub fn to_qgc_value(m: &Mission, fence: &GeoFence, firmware_type: u8, vehicle_type: u8) -> Value {
    let items: Vec<Value> = m
        .items
        .iter()
        .enumerate()
        .map(|(i, it)| {
            let params: Vec<Value> = it
                .params
                .iter()
                .enumerate()
                .map(|(k, &p)| num(p, if k == 4 || k == 5 { LONLAT_DECIMALS } else { PARAM_DECIMALS }))
                .collect();
            let mut v = json!({
                "autoContinue": it.autocontinue,
                "command": it.command,
                "doJumpId": i + 1,
                "frame": it.frame,
                "params": params,
                "type": "SimpleItem",
            });
            if it.frame != MAV_FRAME_MISSION {
                if let Some(o) = v.as_object_mut() {
                    o.insert("AMSLAltAboveTerrain".into(), Value::Null);
                    o.insert("Altitude".into(), num(it.params[6], PARAM_DECIMALS));
                    o.insert("AltitudeMode".into(), json!(m.altitude_frame.qgc_mode()));
                }
            }
            v
        })
        .collect();
    json!({
        "fileType": "Plan",
        "geoFence": geofence_json(fence),
        "groundStation": "QGroundControl",
        "mission": {
            "cruiseSpeed": round_to(m.transit_speed_mps, PARAM_DECIMALS),
            "firmwareType": firmware_type,
            "globalPlanAltitudeMode": m.altitude_frame.qgc_mode(),
            "hoverSpeed": round_to(m.spray_speed_mps, PARAM_DECIMALS),
            "items": items,
            "plannedHomePosition": [round_to(m.home[1], LONLAT_DECIMALS), round_to(m.home[0], LONLAT_DECIMALS), 0],
            "vehicleType": vehicle_type,
            "version": 2,
        },
        "rallyPoints": {"points": [], "version": 2},
        "version": 1,
    })
}

/// The mission as QGroundControl `.plan` text (pretty-printed JSON, as QGroundControl saves).
pub fn to_qgc_plan(m: &Mission, fence: &GeoFence, firmware_type: u8, vehicle_type: u8) -> String {
    let v = to_qgc_value(m, fence, firmware_type, vehicle_type);
    let mut s = serde_json::to_string_pretty(&v).unwrap_or_else(|_| v.to_string());
    s.push('\n');
    s
}
