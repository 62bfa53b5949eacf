//! Fewer mission items for the same flight: the waypoints a mission needs, no more.
//!
//! A plan's waypoints are every vertex of its path, and the rounded corners of the headland
//! loops are written point by point: many lie within millimetres of the chord through their
//! neighbours, and consecutive vertices often fall on the same point at MAVLink's resolution
//! (`MISSION_ITEM_INT` carries 1e-7°, about 1 cm). [`simplify_route`] drops them:
//!
//! 1. **Coincident points merged**: consecutive waypoints that round to the same 1e-7° latitude
//!    and longitude are one; the leg that starts there takes the later one's state (the leg
//!    between them has no length).
//! 2. **Runs of one state**: the route is cut into runs of consecutive legs with the same
//!    nozzle state, speed and pump command. Run ends (spray on and off points, speed changes) are kept exactly,
//!    so the mission switches the nozzles and the speed where the plan does.
//! 3. **Spray runs simplified** (Douglas-Peucker, in local metres): an inner vertex is dropped
//!    while the chord that replaces it stays within the tolerance of every dropped vertex, so
//!    the flown line stays within the tolerance of the planned one (the chord of a convex arc is
//!    at most its sagitta from the arc).
//! 4. **Legs with the nozzles off kept exactly**: turns and transits are the legs the planner
//!    routes around obstacles, their bends on the clearance line; a chord there could cut into
//!    the clearance, so they are not simplified. A spray line passes an obstacle at the clearance
//!    plus half the spray width, so a spray chord within the tolerance keeps the clearance
//!    whenever the width is more than twice the tolerance ([`MAX_PATH_TOLERANCE_M`] keeps that
//!    true for any usable width).
//!
//! The default tolerance, [`DEFAULT_PATH_TOLERANCE_M`] = 5 cm, is below what a multirotor's
//! position hold resolves (GNSS RTK holds to a few centimetres, standard GNSS to metres) and a
//! hundredth of a 5 m swath: the sprayed strip moves by at most 5 cm along the headland arcs,
//! which changes coverage by far less than the 0.05 points a mission may differ from its plan.

use super::{GeoWaypoint, SAME_SPEED_MPS};

/// Default `--path-tolerance`, m: see the module documentation.
pub const DEFAULT_PATH_TOLERANCE_M: f64 = 0.05;
/// Largest `--path-tolerance`, m: half a swath of 1 m, so that a spray chord never comes nearer
/// an obstacle than the clearance (see the module documentation).
pub const MAX_PATH_TOLERANCE_M: f64 = 0.5;
/// Resolution of latitude and longitude in `MISSION_ITEM_INT`, degrees.
pub const MAVLINK_DEG_RESOLUTION: f64 = 1e-7;
/// Mean Earth radius, m (the local projection of a route for the tolerance; over a field of a
/// few km the equirectangular projection errs by well under a millimetre per metre).
const EARTH_RADIUS_M: f64 = 6_371_008.8;

/// The point on MAVLink's 1e-7° grid.
fn grid(w: &GeoWaypoint) -> (i64, i64) {
    // Finite and in range (checked by the mission builder before), so the casts do not saturate.
    ((w.lat / MAVLINK_DEG_RESOLUTION).round() as i64, (w.lon / MAVLINK_DEG_RESOLUTION).round() as i64)
}

/// `wps` with consecutive waypoints on the same 1e-7° point merged: the first one's position
/// and time, the last one's leg (its nozzles, speed and kind).
pub fn merge_coincident(wps: &[GeoWaypoint]) -> Vec<GeoWaypoint> {
    let mut out: Vec<GeoWaypoint> = Vec::with_capacity(wps.len());
    for w in wps {
        match out.last_mut() {
            Some(prev) if grid(prev) == grid(w) => {
                prev.spray = w.spray;
                prev.speed_mps = w.speed_mps;
                prev.leg = w.leg;
                prev.pump = w.pump;
            }
            _ => out.push(*w),
        }
    }
    out
}

/// The route of `wps` flown within `tol_m` with fewer waypoints (see the module documentation).
/// `spray_speed` and `transit_speed` give the speed of legs the plan gives none, as the mission
/// builder does. `tol_m` 0 only merges coincident points.
pub fn simplify_route(wps: &[GeoWaypoint], tol_m: f64, spray_speed: f64, transit_speed: f64) -> Vec<GeoWaypoint> {
    let merged = merge_coincident(wps);
    let n = merged.len();
    if n < 3 || !(tol_m > 0.0) {
        return merged;
    }
    let lat0 = merged[0].lat.to_radians();
    let k = EARTH_RADIUS_M * std::f64::consts::PI / 180.0;
    let xy: Vec<[f64; 2]> =
        merged.iter().map(|w| [(w.lon - merged[0].lon) * k * lat0.cos(), (w.lat - merged[0].lat) * k]).collect();
    let state = |w: &GeoWaypoint| (w.spray, w.leg_speed(spray_speed, transit_speed), w.leg, w.pump);
    let same = |a: &GeoWaypoint, b: &GeoWaypoint| {
        let (sa, va, ka, pa) = state(a);
        let (sb, vb, kb, pb) = state(b);
        sa == sb && (va - vb).abs() <= SAME_SPEED_MPS && ka == kb && pa == pb
    };
    let mut keep = vec![true; n];
    let mut start = 0;
    while start + 1 < n {
        // The run of legs start..end (waypoints start..=end) with the state of leg `start`.
        let mut end = start + 1;
        while end + 1 < n && same(&merged[end], &merged[start]) {
            end += 1;
        }
        if merged[start].spray && end - start >= 2 {
            douglas_peucker(&xy[start..=end], tol_m, &mut keep[start..=end]);
        }
        start = end;
    }
    merged.into_iter().zip(keep).filter(|(_, k)| *k).map(|(w, _)| w).collect()
}

/// Distance of `p` from the segment a-b, m.
fn seg_dist(p: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 { (((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2).clamp(0.0, 1.0) } else { 0.0 };
    (p[0] - a[0] - t * dx).hypot(p[1] - a[1] - t * dy)
}

/// Douglas-Peucker over `pts` (ends kept): clears `keep[i]` for every inner vertex within `tol`
/// of the chord that replaces it. Iterative, so a run of any length takes no stack.
fn douglas_peucker(pts: &[[f64; 2]], tol: f64, keep: &mut [bool]) {
    let last = pts.len() - 1;
    let mut stack = vec![(0usize, last)];
    while let Some((i, j)) = stack.pop() {
        if j <= i + 1 {
            continue;
        }
        let (mut far, mut far_d) = (i, -1.0);
        for k in i + 1..j {
            let d = seg_dist(pts[k], pts[i], pts[j]);
            if d > far_d {
                (far, far_d) = (k, d);
            }
        }
        if far_d <= tol {
            keep[i + 1..j].iter_mut().for_each(|k| *k = false);
        } else {
            stack.push((i, far));
            stack.push((far, j));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path::SegmentKind;

    fn wp(lon: f64, lat: f64, spray: bool) -> GeoWaypoint {
        GeoWaypoint { lon, lat, spray, speed_mps: None, t_s: None, leg: None, pump: None }
    }

    /// Metres east of lon 16.0 at lat 48.0, as degrees.
    fn east(m: f64) -> f64 {
        16.0 + m / (EARTH_RADIUS_M * std::f64::consts::PI / 180.0 * 48f64.to_radians().cos())
    }

    fn north(m: f64) -> f64 {
        48.0 + m / (EARTH_RADIUS_M * std::f64::consts::PI / 180.0)
    }

    #[test]
    fn a_straight_spray_line_keeps_its_ends_only() {
        let line: Vec<GeoWaypoint> = (0..=10).map(|i| wp(east(10.0 * f64::from(i)), 48.0, i < 10)).collect();
        let s = simplify_route(&line, 0.05, 5.0, 8.0);
        assert_eq!(s.len(), 2);
        assert_eq!((s[0].lon, s[1].lon), (line[0].lon, line[10].lon));
    }

    #[test]
    fn a_bulge_beyond_the_tolerance_is_kept_and_one_within_dropped() {
        for (bulge, kept) in [(0.049, 2), (0.051, 3)] {
            let line = [wp(east(0.0), 48.0, true), wp(east(10.0), north(bulge), true), wp(east(20.0), 48.0, false)];
            assert_eq!(simplify_route(&line, 0.05, 5.0, 8.0).len(), kept, "bulge {bulge}");
        }
    }

    #[test]
    fn spray_switches_speed_changes_and_transits_are_kept() {
        // Collinear points: spray, spray, transit (off), transit, then spray again at another speed.
        let mut pts: Vec<GeoWaypoint> = (0..8).map(|i| wp(east(5.0 * f64::from(i)), 48.0, false)).collect();
        pts[0].spray = true;
        pts[1].spray = true; // 0-1-2 spray: 1 dropped
        pts[5].spray = true;
        pts[5].speed_mps = Some(3.0);
        pts[6].spray = true;
        pts[6].speed_mps = Some(4.0); // a speed change: kept
        let s = simplify_route(&pts, 0.05, 5.0, 8.0);
        let lons: Vec<f64> = s.iter().map(|w| w.lon).collect();
        let want: Vec<f64> = [0, 2, 3, 4, 5, 6, 7].iter().map(|&i| pts[i].lon).collect();
        assert_eq!(lons, want);
        // Nozzle states of the kept legs are the plan's.
        assert_eq!(s.iter().map(|w| w.spray).collect::<Vec<_>>(), vec![true, false, false, false, true, true, false]);
    }

    #[test]
    fn points_on_the_same_mavlink_point_merge_with_the_later_leg() {
        let a = wp(16.0, 48.0, false);
        let mut b = wp(16.0 + 0.3e-7, 48.0 - 0.2e-7, true);
        b.leg = Some(SegmentKind::Spray);
        let c = wp(16.001, 48.0, false);
        let s = merge_coincident(&[a, b, c]);
        assert_eq!(s.len(), 2);
        assert_eq!((s[0].lon, s[0].spray, s[0].leg), (16.0, true, Some(SegmentKind::Spray)));
        // 2e-7° apart: two points.
        assert_eq!(merge_coincident(&[a, wp(16.0 + 2e-7, 48.0, false)]).len(), 2);
    }

    #[test]
    fn a_headland_arc_is_flown_within_the_tolerance() {
        // A quarter circle of radius 10 m in 200 points: every dropped vertex within 5 cm of the
        // chord kept, far fewer points.
        let r = 10.0;
        let pts: Vec<GeoWaypoint> = (0..=200)
            .map(|i| {
                let a = std::f64::consts::FRAC_PI_2 * f64::from(i) / 200.0;
                wp(east(r * a.cos()), north(r * a.sin()), i < 200)
            })
            .collect();
        let s = simplify_route(&pts, 0.05, 5.0, 8.0);
        assert!(s.len() < 20, "{} points", s.len());
        // Every original vertex lies within the tolerance of the simplified line.
        let k = EARTH_RADIUS_M * std::f64::consts::PI / 180.0;
        let m = |w: &GeoWaypoint| [(w.lon - 16.0) * k * 48f64.to_radians().cos(), (w.lat - 48.0) * k];
        for p in &pts {
            let d = s.windows(2).map(|w| seg_dist(m(p), m(&w[0]), m(&w[1]))).fold(f64::INFINITY, f64::min);
            assert!(d <= 0.05 + 1e-9, "{d}");
        }
    }
}
