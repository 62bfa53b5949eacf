//! Sorties of several aircraft kept apart: after each aircraft's mission has been cut into sorties
//! ([`crate::route::sortie`]), later sorties are held on the ground until they keep the separation
//! from the aircraft before them, in the checker's model ([`crate::check::min_separation`]), an
//! aircraft refilling counted as standing at its refill point. Holds grow by at least
//! [`MIN_HOLD_S`]; after [`MAX_HOLD_TRIES`] the aircraft waits until the others have landed. What
//! is and is not guaranteed: docs/fleet.md (sorties with several aircraft).

use super::schedule::{pair_min, Track};
use crate::path::{Plan, Waypoint};
use geo::Coord;
use std::collections::BTreeMap;

/// Smallest hold added at a conflict, s.
pub const MIN_HOLD_S: f64 = 0.25;

/// Beyond the smallest hold, a hold grows by this share of what the aircraft is already held: a
/// long wait costs at most this share more than the shortest one.
const HOLD_GROWTH: f64 = 0.01;

/// Most holds tried for one aircraft before it waits until the fixed aircraft have landed.
pub const MAX_HOLD_TRIES: usize = 20_000;

/// Added to a wait for the others to land, s: times are written to the millisecond.
const AFTER_LANDING_S: f64 = 0.01;

/// Holds the sorties of `plan`'s aircraft (waypoints carrying `vehicle` and `sortie`, in flight
/// order per aircraft) so that every two keep `need` metres apart (module docs). `vmax`: the
/// fastest speed of the time model, m/s (a hold of δ moves an aircraft by at most `vmax · δ`).
/// Nothing changes when `need` is not positive.
pub fn hold_sorties(plan: &mut Plan, need: f64, vmax: f64) {
    if !(need > 0.0) {
        return;
    }
    let mut by: BTreeMap<u32, Vec<usize>> = BTreeMap::new();
    for (i, w) in plan.waypoints.iter().enumerate() {
        by.entry(w.vehicle).or_default().push(i);
    }
    let mut fixed: Vec<Track> = Vec::new();
    for idx in by.values() {
        let sorties = split(&plan.waypoints, idx);
        let holds = holds(&fixed, &sorties, need, vmax);
        let mut k = 0;
        for (s, h) in sorties.iter().zip(&holds) {
            for _ in s {
                if let Some(w) = idx.get(k).and_then(|&i| plan.waypoints.get_mut(i)) {
                    w.t_s += h;
                }
                k += 1;
            }
        }
        fixed.push(Track::new(idx.iter().filter_map(|&i| plan.waypoints.get(i)).map(|w| (w.t_s, w.pos)).collect()));
    }
}

/// The waypoints `idx` of one aircraft, cut where the sortie changes: (time, position) per sortie.
fn split(wps: &[Waypoint], idx: &[usize]) -> Vec<Vec<(f64, Coord<f64>)>> {
    let mut out: Vec<Vec<(f64, Coord<f64>)>> = Vec::new();
    let mut last: Option<u32> = None;
    for w in idx.iter().filter_map(|&i| wps.get(i)) {
        if last != Some(w.sortie) || out.is_empty() {
            out.push(Vec::new());
        }
        last = Some(w.sortie);
        if let Some(s) = out.last_mut() {
            s.push((w.t_s, w.pos));
        }
    }
    out
}

/// The smallest distance from `t` to the `fixed` tracks, exact below `need`.
fn closest(fixed: &[Track], t: &Track, need: f64) -> f64 {
    fixed.iter().filter_map(|f| pair_min(f, 0.0, t, 0.0, need)).fold(f64::INFINITY, f64::min)
}

/// Sortie `j` held by `h`, with the ground wait before it (from the previous sortie's landing,
/// held by `hp`) when `ground`; only that wait when `!flight`.
fn piece(s: &[Vec<(f64, Coord<f64>)>], j: usize, hp: f64, h: f64, flight: bool) -> Track {
    let mut pts = Vec::new();
    if let Some(&(t, p)) = j.checked_sub(1).and_then(|i| s.get(i)).and_then(|x| x.last()) {
        pts.push((t + hp, p));
    }
    if let Some(x) = s.get(j) {
        if flight {
            pts.extend(x.iter().map(|&(t, p)| (t + h, p)));
        } else if let Some(&(t, p)) = x.first() {
            pts.push((t + h, p));
        }
    }
    Track::new(pts)
}

/// The hold of every sortie of one aircraft (non-decreasing) that keeps it `need` from `fixed`.
fn holds(fixed: &[Track], s: &[Vec<(f64, Coord<f64>)>], need: f64, vmax: f64) -> Vec<f64> {
    let n = s.len();
    let mut h = vec![0.0; n];
    if fixed.is_empty() {
        return h;
    }
    let step = |c: f64, held: f64| MIN_HOLD_S.max((need - c) / vmax.max(1e-3)).max(HOLD_GROWTH * held);
    let mut j = 0;
    let mut tries = 0;
    while j < n {
        let hp = if j > 0 { h[j - 1] } else { 0.0 };
        let c = closest(fixed, &piece(s, j, hp, h[j], true), need);
        if c >= need {
            j += 1;
            continue;
        }
        tries += 1;
        if tries > MAX_HOLD_TRIES {
            return wait_for_landings(fixed, s);
        }
        let g = if j > 0 { closest(fixed, &piece(s, j, hp, h[j], false), need) } else { f64::INFINITY };
        // A conflict on the ground is cleared by landing later: hold the previous sortie.
        let from = if g < need { j - 1 } else { j };
        let d = step(c.min(g), h[from]);
        for x in &mut h[from..] {
            *x += d;
        }
        j = from;
    }
    h
}

/// One hold for all sorties: the aircraft takes off once every fixed aircraft has landed.
fn wait_for_landings(fixed: &[Track], s: &[Vec<(f64, Coord<f64>)>]) -> Vec<f64> {
    let landed = fixed.iter().filter_map(|t| t.span()).map(|x| x.1).fold(0.0, f64::max);
    let start = s.first().and_then(|x| x.first()).map_or(0.0, |x| x.0);
    vec![(landed - start + AFTER_LANDING_S).max(0.0); s.len()]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path::Waypoint;

    fn wp(vehicle: u32, sortie: u32, t: f64, x: f64, y: f64) -> Waypoint {
        Waypoint { pos: Coord { x, y }, spray: false, speed_mps: 10.0, t_s: t, vehicle, sortie, pump: None }
    }

    #[test]
    fn a_landing_at_a_busy_refill_point_waits() {
        // Both aircraft fly two sorties out of the refill point (0, 0): out 100 m and back in
        // 20 s, a 30 s refill, again. Flown at the same times they would meet at the point.
        let mut wps = Vec::new();
        for v in 0..2 {
            let y = 50.0 * f64::from(v);
            for (s, t0) in [(0, 0.0), (1, 50.0)] {
                wps.push(wp(v, s, t0, 0.0, 0.0));
                wps.push(wp(v, s, t0 + 10.0, 100.0, y));
                wps.push(wp(v, s, t0 + 20.0, 0.0, 0.0));
            }
        }
        let mut plan = Plan { waypoints: wps, ..Plan::default() };
        hold_sorties(&mut plan, 10.0, 10.0);
        let d = super::super::min_separation_exact(&plan.waypoints).unwrap();
        assert!(d >= 10.0, "{d}");
        // The first aircraft is not held; the second is, by less than waiting for all landings.
        assert_eq!(plan.waypoints[5].t_s, 70.0);
        let last = plan.waypoints[11].t_s;
        assert!(last > 70.0 && last < 70.0 + 70.0, "{last}");
    }
}
