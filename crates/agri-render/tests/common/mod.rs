//! A fixed small field and plan, built by hand in local metres.

#![allow(dead_code)]

use agri_core::check::PathLine;
use agri_core::field::{Field, LocalFrame, Obstacle, ObstacleShape};
use agri_core::io::plan_in::{PlanDoc, PlanWaypoint};
use agri_core::SegmentKind;
use geo::{Coord, LineString, MultiPolygon, Polygon};
use serde_json::json;

pub fn c(x: f64, y: f64) -> Coord<f64> {
    Coord { x, y }
}

pub fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Polygon<f64> {
    Polygon::new(LineString::from(vec![c(x0, y0), c(x1, y0), c(x1, y1), c(x0, y1), c(x0, y0)]), vec![])
}

/// A 100 m × 60 m field with a 20 m × 16 m building (type B), a pole of radius 0.5 m (type A) and
/// a no-spray strip along the north edge.
pub fn field() -> Field {
    Field {
        boundary: MultiPolygon::new(vec![rect(0.0, 0.0, 100.0, 60.0)]),
        obstacles: vec![
            Obstacle { shape: ObstacleShape::Polygon(rect(60.0, 20.0, 80.0, 36.0)), source: "feature 0 ring 1".into() },
            Obstacle {
                shape: ObstacleShape::Circle { centre: c(25.0, 30.0), radius: 0.5 },
                source: "feature 1".into(),
            },
        ],
        no_spray: vec![rect(0.0, 52.0, 40.0, 60.0)],
        sensitive: vec![],
    }
}

fn line(kind: SegmentKind, vehicle: u32, pts: &[(f64, f64)]) -> PathLine {
    PathLine {
        kind,
        vehicle,
        line: LineString::from(pts.iter().map(|&(x, y)| c(x, y)).collect::<Vec<_>>()),
        width_m: if kind == SegmentKind::Spray { Some(5.0) } else { None },
    }
}

/// A plan over [`field`]: two cells of north-south swaths (one deliberately 1 m too close to the
/// previous, so an overlap shows), turns, a transit around the building, take-off from home.
/// `vehicles` 1 or 2: with 2 the second cell is flown by vehicle 1.
pub fn plan(vehicles: u32) -> PlanDoc {
    let mut lines = vec![line(SegmentKind::Transit, 0, &[(-5.0, -5.0), (2.5, 2.5)])];
    let xs = [2.5, 7.5, 12.5, 16.5, 21.5];
    for (i, &x) in xs.iter().enumerate() {
        let (a, b) = if i % 2 == 0 { (2.5, 49.5) } else { (49.5, 2.5) };
        lines.push(line(SegmentKind::Spray, 0, &[(x, a), (x, b)]));
        if let Some(&nx) = xs.get(i + 1) {
            lines.push(line(SegmentKind::Turn, 0, &[(x, b), (nx, b)]));
        }
    }
    let v2 = if vehicles > 1 { 1 } else { 0 };
    lines.push(line(SegmentKind::Transit, v2, &[(21.5, 49.5), (50.0, 45.0), (85.0, 45.0), (87.5, 57.5)]));
    let xs2 = [87.5, 92.5, 97.5];
    for (i, &x) in xs2.iter().enumerate() {
        let (a, b) = if i % 2 == 0 { (57.5, 2.5) } else { (2.5, 57.5) };
        lines.push(line(SegmentKind::Spray, v2, &[(x, a), (x, b)]));
        if let Some(&nx) = xs2.get(i + 1) {
            lines.push(line(SegmentKind::Turn, v2, &[(x, b), (nx, b)]));
        }
    }
    lines.push(line(SegmentKind::Transit, v2, &[(97.5, 2.5), (-5.0, -5.0)]));
    let waypoints = lines
        .iter()
        .enumerate()
        .map(|(i, l)| PlanWaypoint {
            pos: l.line.0[0],
            vehicle: l.vehicle,
            seq: i as u64,
            spray: l.kind == SegmentKind::Spray,
            speed_mps: Some(5.0),
            t_s: Some(i as f64 * 10.0),
        })
        .collect();
    let props = json!({
        "algorithm": "boustrophedon",
        "width_m": 5.0,
        "angles_deg": [0.0],
        "crs": "local",
        "home": [-5.0, -5.0],
        "summary": {
            "field_area_m2": 6000.0, "sprayable_area_m2": 5359.2, "n_cells": 2, "n_swaths": 8,
            "spray_length_m": 375.0, "turn_length_m": 29.0, "transit_length_m": 180.0,
            "path_length_m": 584.0, "est_time_s": 312.5, "coverage_pct": 58.4, "overlap_pct": 0.9,
            "outside_spray_pct": 0.0
        }
    });
    PlanDoc {
        lines,
        waypoints,
        cells: vec![(0, rect(0.0, 0.0, 60.0, 52.0)), (1, rect(80.0, 0.0, 100.0, 60.0))],
        width_m: Some(5.0),
        properties: props.as_object().cloned().unwrap_or_default(),
        line_rates: Vec::new(),
    }
}

pub const FRAME: LocalFrame = LocalFrame::Local;
