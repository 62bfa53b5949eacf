//! The makespan's lower bound with refills (`makespan_lower_bound_refills_s`), for a fleet whose
//! missions are cut into sorties. The work (each aircraft's path from its first spray line to its
//! last, summed over the fleet: W), its volume V and the limits give the fewest sorties the
//! fleet can fly, N = max(⌈V / tank⌉, ⌈W / (F − 2d / v)⌉, K) (F the usable flight time, d the
//! shortest straight flight from an aircraft's pad to its spray lines, v the transit speed).
//! Each sortie flies at least d out and d back, and an aircraft of n sorties refills n − 1
//! times; the last aircraft to land lands no earlier than the mean mission time,
//!
//! (W + N · 2d / v + (N − K) · refill) / K,
//!
//! the least of that mean over every number of sorties and of aircraft flying, so it bounds
//! every split of that work among the K aircraft. It
//! leaves out the take-offs' and landings' slowing, the crew's drive along the edge (d is 0
//! there) and the holds.

use crate::path::{Plan, SegmentKind};
use crate::route::sortie::Limits;
use geo::Coord;
use std::collections::BTreeMap;

/// The bound (module docs) for `plan` (a fleet's path before the sortie cut) flown by `k`
/// aircraft with `limits`, each aircraft refilling at its `sites` entry (none: on the edge,
/// d = 0), at the transit speed `transit_mps`. 0 when nothing is sprayed.
pub fn with_refills(
    plan: &Plan,
    sites: &BTreeMap<u32, Option<Coord<f64>>>,
    k: usize,
    limits: &Limits,
    transit_mps: f64,
) -> f64 {
    let mut work = 0.0;
    let mut spray_m = 0.0;
    let mut by: BTreeMap<u32, Vec<&crate::path::Waypoint>> = BTreeMap::new();
    for w in &plan.waypoints {
        by.entry(w.vehicle).or_default().push(w);
    }
    for wps in by.values() {
        let first = wps.iter().position(|w| w.spray);
        let last = wps.iter().rposition(|w| w.spray);
        if let (Some(a), Some(b)) = (first, last) {
            let end = wps.get(b + 1).or(wps.get(b)).map_or(0.0, |w| w.t_s);
            work += (end - wps[a].t_s).max(0.0);
        }
    }
    let mut d = f64::INFINITY;
    for s in plan.segments.iter().filter(|s| s.kind == SegmentKind::Spray) {
        // Metres at the base rate: a prescription's line counts its own rate.
        spray_m += crate::geom::polyline_length(&s.points) * s.rate_l_ha.map_or(1.0, |r| r / limits.rate_l_ha);
        let site = sites.get(&s.vehicle).copied().flatten();
        let Some(site) = site else {
            d = 0.0;
            continue;
        };
        for w in s.points.windows(2) {
            d = d.min(crate::geom::dist(site, crate::geom::closest_on_segment(site, w[0], w[1])));
        }
    }
    if !work.is_finite() || work <= 0.0 || !d.is_finite() {
        return 0.0;
    }
    bound(work, spray_m * limits.l_per_m, k, d, limits, transit_mps)
}

/// The formula of the module docs: work `w` s, volume `v_l` litres, `k` aircraft, pad distance
/// `d` m.
pub fn bound(w: f64, v_l: f64, k: usize, d: f64, limits: &Limits, transit_mps: f64) -> f64 {
    let trip = if transit_mps > 0.0 { 2.0 * d / transit_mps } else { 0.0 };
    let by_tank = if limits.tank_l.is_finite() && limits.tank_l > 0.0 { (v_l / limits.tank_l).ceil() } else { 1.0 };
    let spare = limits.flight_s - trip;
    // A flight time that does not even cover the trip out and back: the tank's count alone (the
    // cut refuses such a field anyway).
    let by_time = if limits.flight_s.is_finite() && spare > 0.0 { (w / spare).ceil() } else { 1.0 };
    let k = k.max(1) as f64;
    // Fewer sorties than aircraft: the work can still be flown in one sortie each.
    let n = by_tank.max(by_time).max(k);
    (w + n * trip + (n - k) * limits.refill_s) / k
}

#[cfg(test)]
mod tests {
    use super::*;

    fn lim(tank_l: f64, flight_s: f64, refill_s: f64) -> Limits {
        Limits { tank_l, l_per_m: 0.01, rate_l_ha: 20.0, flight_s, refill_s }
    }

    #[test]
    fn the_bound_counts_the_sorties_their_trips_and_refills() {
        // 3,000 s of work, 100 L in a 10 L tank: 10 sorties, each 2 × 80 m at 8 m/s = 20 s of
        // trips; three aircraft, so 7 refills of 120 s beyond one sortie each.
        let b = bound(3000.0, 100.0, 3, 80.0, &lim(10.0, 1e9, 120.0), 8.0);
        assert!((b - (3000.0 + 10.0 * 20.0 + 7.0 * 120.0) / 3.0).abs() < 1e-9, "{b}");
        // The battery binds: 3,000 s in sorties of at most 600 − 20 s: 6 sorties.
        let b = bound(3000.0, 1.0, 2, 80.0, &lim(f64::INFINITY, 600.0, 100.0), 8.0);
        assert!((b - (3000.0 + 6.0 * 20.0 + 4.0 * 100.0) / 2.0).abs() < 1e-9, "{b}");
        // Fewer tanks than aircraft: one sortie each, none refills.
        let b = bound(300.0, 15.0, 4, 10.0, &lim(10.0, 1e9, 120.0), 8.0);
        assert!((b - (75.0 + 2.5)).abs() < 1e-9, "{b}");
        // Without limits the even split of the work alone.
        assert!((bound(900.0, 50.0, 3, 0.0, &lim(f64::INFINITY, f64::INFINITY, 0.0), 8.0) - 300.0).abs() < 1e-9);
    }

    #[test]
    fn more_aircraft_never_raise_the_bound() {
        let l = lim(20.0, 576.0, 120.0);
        let mut last = f64::INFINITY;
        for k in 1..=8 {
            let b = bound(9000.0, 300.0, k, 40.0, &l, 8.0);
            assert!(b <= last + 1e-9, "K = {k}: {b} after {last}");
            last = b;
        }
    }
}
