//! The geofence of a mission: the field's parts as inclusion polygons, the type B obstacles as
//! exclusion polygons or circles.
//!
//! Type A obstacles (smallest enclosing circle of radius at most the spray width) are not fenced:
//! the path passes them at the clearance, which is usually closer than an autopilot's fence
//! margin and GPS error allow, so a fence around them would trip on a correct flight. They are
//! still drawn in the KML.

use super::GeoFence;
use crate::error::{AgriError, Result};
use crate::field::{Field, LocalFrame, ObstacleShape};
use crate::region::{circle_polygon, enclosing_circle};
use geo::{ConvexHull, Coord, LineString, Polygon};

fn ring_lonlat(ring: &LineString<f64>, frame: &LocalFrame) -> Vec<[f64; 2]> {
    let mut pts: Vec<[f64; 2]> = ring
        .0
        .iter()
        .map(|&c| {
            let p = frame.to_input(c);
            [p.x, p.y]
        })
        .collect();
    if pts.len() > 1 && pts.first() == pts.last() {
        pts.pop();
    }
    clockwise(pts)
}

/// The ring in clockwise order (x = lon, y = lat), as QGroundControl wants fence polygons.
fn clockwise(mut pts: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    let n = pts.len();
    let mut a2 = 0.0;
    for i in 0..n {
        let p = pts[i];
        let q = pts[(i + 1) % n];
        a2 += p[0] * q[1] - q[0] * p[1];
    }
    if a2 > 0.0 {
        pts.reverse();
    }
    pts
}

/// The geofence of `field` (in local metres, mapped back with `frame`), for spray width
/// `width_m` (which decides type A from type B).
///
/// A field in local metres ([`LocalFrame::Local`]) needs `origin` to be placed on the Earth.
pub fn geofence_from_field(
    field: &Field,
    frame: &LocalFrame,
    origin: Option<[f64; 2]>,
    width_m: f64,
) -> Result<GeoFence> {
    let frame = match (frame, origin) {
        (LocalFrame::Geodetic { .. }, _) => *frame,
        (LocalFrame::Local, Some(o)) => LocalFrame::Geodetic { origin: o },
        (LocalFrame::Local, None) => {
            return Err(AgriError::option(
                "origin",
                "the field is in local metres; a geofence needs lon/lat: give --origin lon,lat",
            ))
        }
    };
    let mut fence = GeoFence::default();
    for p in &field.boundary.0 {
        fence.inclusion.push(ring_lonlat(p.exterior(), &frame));
    }
    for o in &field.obstacles {
        match &o.shape {
            ObstacleShape::Circle { centre, radius } => {
                let outline = circle_polygon(*centre, *radius);
                fence.obstacles.push(ring_lonlat(outline.exterior(), &frame));
                if *radius > width_m {
                    let c = frame.to_input(*centre);
                    fence.exclusion_circles.push(([c.x, c.y], *radius));
                }
            }
            ObstacleShape::Polygon(p) => {
                let ring = ring_lonlat(p.exterior(), &frame);
                fence.obstacles.push(ring.clone());
                let hull: Polygon<f64> = p.convex_hull();
                let pts: Vec<Coord<f64>> = hull.exterior().0.clone();
                match enclosing_circle(&pts) {
                    Some((_, r)) if r <= width_m => {}
                    _ => fence.exclusion.push(ring),
                }
            }
        }
    }
    for z in &field.no_spray {
        fence.no_spray.push(ring_lonlat(z.exterior(), &frame));
    }
    Ok(fence)
}
