//! The time model: waypoints with speeds and estimated times.
//!
//! Each leg is flown at its kind's speed (spray legs at the spray speed, turns at the spray speed,
//! transits at the transit speed). Where the heading changes by more than
//! [`STOP_TURN_DEG`] the aircraft stops and turns on the spot (a hovering aircraft's turn of
//! radius 0), which costs the braking and acceleration time beyond flying through:
//! `v_in / (2a) + v_out / (2a)` for an acceleration `a`. Smaller heading changes (polylines that
//! approximate arcs) are flown through.

use super::{Segment, SegmentKind, Waypoint};
use crate::geom::dist;

/// Heading changes above this make the aircraft stop and turn, degrees.
pub const STOP_TURN_DEG: f64 = 10.0;

/// Speeds and acceleration of the time model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Speeds {
    /// Spray speed, m/s.
    pub spray: f64,
    /// Transit speed, m/s.
    pub transit: f64,
    /// Acceleration and braking, m/s².
    pub accel: f64,
}

impl Speeds {
    /// Speed of a leg of this kind.
    pub fn of(&self, kind: SegmentKind) -> f64 {
        match kind {
            SegmentKind::Spray | SegmentKind::Turn => self.spray,
            SegmentKind::Transit => self.transit,
        }
    }
}

/// Waypoints of the segments (every vertex, in order) with estimated times from `t0`.
pub fn waypoints(segments: &[Segment], speeds: &Speeds, t0: f64) -> Vec<Waypoint> {
    let mut legs: Vec<(geo::Coord<f64>, geo::Coord<f64>, SegmentKind, u32)> = Vec::new();
    for s in segments {
        for w in s.points.windows(2) {
            if dist(w[0], w[1]) > 0.0 {
                legs.push((w[0], w[1], s.kind, s.vehicle));
            }
        }
    }
    let mut out = Vec::with_capacity(legs.len() + 1);
    let mut t = t0;
    let mut prev: Option<(f64, f64, f64)> = None; // heading (dx, dy) unit and speed of the last leg
    for &(a, b, kind, vehicle) in &legs {
        let v = speeds.of(kind).max(1e-3);
        let l = dist(a, b);
        let (ux, uy) = ((b.x - a.x) / l, (b.y - a.y) / l);
        // Braking into a stop and accelerating out of it cost v/(2a) each beyond flying through.
        let extra = match prev {
            None => v / (2.0 * speeds.accel),
            Some((px, py, pv)) => {
                let cos = (px * ux + py * uy).clamp(-1.0, 1.0);
                if cos.acos().to_degrees() > STOP_TURN_DEG {
                    pv / (2.0 * speeds.accel) + v / (2.0 * speeds.accel)
                } else {
                    0.0
                }
            }
        };
        out.push(Waypoint { pos: a, spray: kind == SegmentKind::Spray, speed_mps: v, t_s: t, vehicle, sortie: 0 });
        t += l / v + extra;
        prev = Some((ux, uy, v));
    }
    if let (Some(&(_, b, _, vehicle)), Some((_, _, pv))) = (legs.last(), prev) {
        t += pv / (2.0 * speeds.accel);
        out.push(Waypoint { pos: b, spray: false, speed_mps: 0.0, t_s: t, vehicle, sortie: 0 });
    }
    out
}
