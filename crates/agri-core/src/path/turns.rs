//! Turns of a given radius between two poses: the shortest of the four circle-straight-circle
//! Dubins paths (LSL, RSR, LSR, RSL), sampled as polylines whose heading changes by at most
//! [`ARC_STEP_DEG`] per vertex, so that the time model flies them at the full spray speed (its
//! corner speed at 8° is 6.4 m/s with 2 m/s²; the turn radius is the aircraft's at that speed).

use geo::Coord;
use std::f64::consts::TAU;

/// Arc sampling step, degrees (a bend the time model flies through at the spray speed).
pub const ARC_STEP_DEG: f64 = 8.0;

/// A pose: position and heading (radians, counter-clockwise from +x).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// Position.
    pub p: Coord<f64>,
    /// Heading, radians.
    pub heading: f64,
}

fn left_centre(a: Pose, r: f64) -> Coord<f64> {
    Coord { x: a.p.x - r * a.heading.sin(), y: a.p.y + r * a.heading.cos() }
}

fn right_centre(a: Pose, r: f64) -> Coord<f64> {
    Coord { x: a.p.x + r * a.heading.sin(), y: a.p.y - r * a.heading.cos() }
}

/// Point at heading `phi` on a circle around `c` flown counter-clockwise (`ccw`) or clockwise.
fn on_circle(c: Coord<f64>, r: f64, phi: f64, ccw: bool) -> Coord<f64> {
    let s = if ccw { 1.0 } else { -1.0 };
    Coord { x: c.x + s * r * phi.sin(), y: c.y - s * r * phi.cos() }
}

fn arc_points(c: Coord<f64>, r: f64, from_heading: f64, sweep: f64, ccw: bool, out: &mut Vec<Coord<f64>>) {
    let n = ((sweep.to_degrees() / ARC_STEP_DEG).ceil() as usize).max(1);
    let s = if ccw { 1.0 } else { -1.0 };
    for i in 1..=n {
        let h = from_heading + s * sweep * i as f64 / n as f64;
        out.push(on_circle(c, r, h, ccw));
    }
}

/// Candidate Dubins CSC paths from `a` to `b` with radius `r`, shortest first, as polylines
/// (both end points included).
pub fn dubins_csc(a: Pose, b: Pose, r: f64) -> Vec<(f64, Vec<Coord<f64>>)> {
    let mut out = Vec::new();
    if !(r > 0.0) {
        return out;
    }
    for (ccw1, ccw2) in [(true, true), (false, false), (true, false), (false, true)] {
        let c1 = if ccw1 { left_centre(a, r) } else { right_centre(a, r) };
        let c2 = if ccw2 { left_centre(b, r) } else { right_centre(b, r) };
        let (dx, dy) = (c2.x - c1.x, c2.y - c1.y);
        let d = dx.hypot(dy);
        let psi = dy.atan2(dx);
        let phi = if ccw1 == ccw2 {
            psi
        } else {
            if d < 2.0 * r || d == 0.0 {
                continue;
            }
            let k = (2.0 * r / d).asin();
            if ccw1 {
                psi + k
            } else {
                psi - k
            }
        };
        let sweep1 = if ccw1 { (phi - a.heading).rem_euclid(TAU) } else { (a.heading - phi).rem_euclid(TAU) };
        let sweep2 = if ccw2 { (b.heading - phi).rem_euclid(TAU) } else { (phi - b.heading).rem_euclid(TAU) };
        let t1 = on_circle(c1, r, phi, ccw1);
        let t2 = on_circle(c2, r, phi, ccw2);
        let straight = (t2.x - t1.x).hypot(t2.y - t1.y);
        let len = r * (sweep1 + sweep2) + straight;
        let mut pts = vec![a.p];
        arc_points(c1, r, a.heading, sweep1, ccw1, &mut pts);
        pts.push(t2);
        arc_points(c2, r, phi, sweep2, ccw2, &mut pts);
        if let Some(last) = pts.last_mut() {
            *last = b.p;
        }
        out.push((len, pts));
    }
    out.sort_by(|x, y| x.0.total_cmp(&y.0));
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn u_turn_of_two_radii_is_a_half_circle() {
        // From (0,0) heading +x to (0,10) heading -x with r = 5: a half circle, length 5π.
        let a = Pose { p: Coord { x: 0.0, y: 0.0 }, heading: 0.0 };
        let b = Pose { p: Coord { x: 0.0, y: 10.0 }, heading: std::f64::consts::PI };
        let c = dubins_csc(a, b, 5.0);
        let (len, pts) = &c[0];
        assert!((len - 5.0 * std::f64::consts::PI).abs() < 1e-9, "{len}");
        let poly: f64 = pts.windows(2).map(|w| (w[1].x - w[0].x).hypot(w[1].y - w[0].y)).sum();
        assert!(poly <= *len + 1e-9 && poly > len * 0.99);
        assert!(pts.iter().all(|p| p.x >= -1e-9 && p.x <= 5.0 + 1e-9));
    }
}
