//! Reads a plan GeoJSON (ours or anyone's that follows the output contract) into local metres.

use crate::check::PathLine;
use crate::error::Result;
use crate::field::LocalFrame;
use geo::{Coord, Polygon};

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
    /// `width_m` of the collection's properties, if any.
    pub width_m: Option<f64>,
    /// The collection's top-level `properties` (algorithm, summary, ...), as they are.
    pub properties: serde_json::Map<String, serde_json::Value>,
}

/// Parses a plan GeoJSON; coordinates are mapped to local metres with `frame` (the field's).
pub fn parse_plan_geojson(_text: &str, _frame: &LocalFrame) -> Result<PlanDoc> {
    Err(crate::error::AgriError::Internal("not implemented".into()))
}
