//! Builds the flown path piece by piece: spray polylines joined by turns and transits that stay
//! in the free space.

use super::{Segment, SegmentKind};
use crate::geom::{dist, SAME_POINT_M};
use crate::region::SmallObstacle;
use crate::route::transit::FreeSpace;
use geo::Coord;

/// Accumulates the segments of one vehicle's path.
pub struct PathBuilder<'a> {
    free: &'a FreeSpace,
    vehicle: u32,
    /// Segments so far, in flight order.
    pub segments: Vec<Segment>,
    /// Connections that found no path in the free space and were flown straight.
    pub blocked_connections: usize,
    /// Turns of the given radius that did not fit in the free space (flown as stop-and-turn).
    pub tight_turns: usize,
}

impl<'a> PathBuilder<'a> {
    /// A new, empty path for `vehicle`.
    pub fn new(free: &'a FreeSpace, vehicle: u32) -> Self {
        PathBuilder { free, vehicle, segments: Vec::new(), blocked_connections: 0, tight_turns: 0 }
    }

    /// Where the path ends now.
    pub fn position(&self) -> Option<Coord<f64>> {
        self.segments.last().and_then(|s| s.points.last().copied())
    }

    /// Flies from the current position to `to` with nozzles off: straight where that is free,
    /// otherwise the shortest free path.
    pub fn connect(&mut self, to: Coord<f64>, kind: SegmentKind) {
        let Some(from) = self.position() else { return };
        if dist(from, to) <= SAME_POINT_M {
            return;
        }
        let pts = if self.free.segment_is_free(from, to) {
            vec![from, to]
        } else if let Some(p) = self.free.shortest_path(from, to) {
            p
        } else {
            self.blocked_connections += 1;
            vec![from, to]
        };
        self.push(kind, pts);
    }

    /// Turns from the current position (heading `h_in`, radians) to `to` (heading `h_out`) on
    /// arcs of `radius`: the shortest Dubins path that stays in the free space. With radius 0,
    /// or when no such path is free (the field is too tight for the radius), the aircraft stops
    /// and flies the shortest free polyline instead.
    pub fn turn(&mut self, to: Coord<f64>, h_in: f64, h_out: f64, radius: f64) {
        let Some(from) = self.position() else { return };
        if radius > 0.0 && dist(from, to) > SAME_POINT_M {
            let a = super::turns::Pose { p: from, heading: h_in };
            let b = super::turns::Pose { p: to, heading: h_out };
            for (_, pts) in super::turns::dubins_csc(a, b, radius) {
                if pts.windows(2).all(|w| self.free.segment_is_free(w[0], w[1])) {
                    self.push(SegmentKind::Turn, pts);
                    return;
                }
            }
            self.tight_turns += 1;
        }
        self.connect(to, SegmentKind::Turn);
    }

    /// Sprays along `pts`, connecting to its start first (as a transit) when needed.
    pub fn spray(&mut self, pts: Vec<Coord<f64>>, connect_kind: SegmentKind) {
        if pts.len() < 2 {
            return;
        }
        if self.position().is_some() {
            self.connect(pts[0], connect_kind);
        }
        self.push(SegmentKind::Spray, pts);
    }

    /// Starts the path at `p` (nothing flown yet).
    pub fn start_at(&mut self, p: Coord<f64>) {
        if self.segments.is_empty() {
            // A zero-length marker is not a segment; remember the start as a degenerate transit
            // only if another segment follows (see `position`).
            self.segments.push(Segment {
                kind: SegmentKind::Transit,
                vehicle: self.vehicle,
                sortie: 0,
                points: vec![p],
                rate_l_ha: None,
            });
        }
    }

    fn push(&mut self, kind: SegmentKind, mut pts: Vec<Coord<f64>>) {
        pts.dedup_by(|a, b| dist(*a, *b) <= SAME_POINT_M);
        if pts.len() < 2 {
            return;
        }
        // Replace a start marker.
        if let Some(last) = self.segments.last() {
            if last.points.len() < 2 {
                self.segments.pop();
            }
        }
        // Join with the previous segment of the same kind when it ends where this one starts.
        if let Some(last) = self.segments.last_mut() {
            if last.kind == kind && kind != SegmentKind::Spray && last.points.last() == pts.first() {
                last.points.extend(pts.into_iter().skip(1));
                return;
            }
        }
        self.segments.push(Segment { kind, vehicle: self.vehicle, sortie: 0, points: pts, rate_l_ha: None });
    }

    /// The finished segments (start markers dropped).
    pub fn finish(mut self) -> (Vec<Segment>, usize) {
        self.segments.retain(|s| s.points.len() >= 2);
        (self.segments, self.blocked_connections)
    }
}

/// Splits a polyline into the pieces that may be sprayed: away from every type A obstacle by
/// `keep` (R/2, or the clearance if larger) measured from its enclosing circle.
pub fn clip_polyline(pts: &[Coord<f64>], small: &[SmallObstacle], keep: f64) -> Vec<Vec<Coord<f64>>> {
    if small.is_empty() {
        return vec![pts.to_vec()];
    }
    let mut out: Vec<Vec<Coord<f64>>> = Vec::new();
    let mut cur: Vec<Coord<f64>> = Vec::new();
    for w in pts.windows(2) {
        let (a, b) = (w[0], w[1]);
        // Parameter intervals of the segment inside any disc, merged.
        let mut cuts: Vec<(f64, f64)> =
            small.iter().filter_map(|o| segment_disc(a, b, o.centre, o.radius + keep)).collect();
        cuts.sort_by(|x, y| x.0.total_cmp(&y.0));
        let mut t = 0.0;
        for (t0, t1) in cuts {
            if t1 <= t {
                continue;
            }
            if t0 > t {
                if cur.is_empty() {
                    cur.push(lerp(a, b, t));
                }
                cur.push(lerp(a, b, t0));
                out.push(std::mem::take(&mut cur));
            } else if !cur.is_empty() {
                cur.push(lerp(a, b, t));
                out.push(std::mem::take(&mut cur));
            }
            t = t1;
        }
        if t < 1.0 {
            if cur.is_empty() {
                cur.push(lerp(a, b, t));
            }
            cur.push(b);
        }
    }
    if cur.len() >= 2 {
        out.push(cur);
    }
    out.retain(|p| p.len() >= 2 && crate::geom::polyline_length(p) >= crate::swath::rows::MIN_PIECE_M);
    out
}

fn lerp(a: Coord<f64>, b: Coord<f64>, t: f64) -> Coord<f64> {
    Coord { x: a.x + t * (b.x - a.x), y: a.y + t * (b.y - a.y) }
}

/// Parameters (t0, t1) ⊂ [0, 1] of segment a-b inside the disc (c, r), if any.
fn segment_disc(a: Coord<f64>, b: Coord<f64>, c: Coord<f64>, r: f64) -> Option<(f64, f64)> {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let (fx, fy) = (a.x - c.x, a.y - c.y);
    let qa = dx * dx + dy * dy;
    if qa == 0.0 {
        return None;
    }
    let qb = 2.0 * (fx * dx + fy * dy);
    let qc = fx * fx + fy * fy - r * r;
    let disc = qb * qb - 4.0 * qa * qc;
    if disc <= 0.0 {
        return None;
    }
    let s = disc.sqrt();
    let t0 = ((-qb - s) / (2.0 * qa)).max(0.0);
    let t1 = ((-qb + s) / (2.0 * qa)).min(1.0);
    (t1 > t0).then_some((t0, t1))
}
