//! Separation between vehicles over time, from the plan's timed waypoints.
//!
//! The model is the reference checker's (`plancheck.py`, `min_separation`): a vehicle's position at
//! time t is interpolated linearly between its waypoints ordered by `t_s` (then `seq`); before its
//! first waypoint and after its last it stays at that waypoint (on the ground at home), so a pair
//! of vehicles is compared only over the time both are airborne, `[max(first t), min(last t))`,
//! sampled every `dt_s` seconds from the start of that window.

use crate::error::AgriError;
use crate::io::plan_in::PlanWaypoint;
use geo::Coord;
use std::collections::BTreeMap;

/// The default sampling step, s (the reference checker's).
pub const DEFAULT_SEPARATION_DT_S: f64 = 0.25;

/// Most samples taken for one pair of vehicles: bounds the work for a tiny `dt_s` or a huge time
/// span. Beyond it the step is widened to `span / MAX_SAMPLES_PER_PAIR`.
pub const MAX_SAMPLES_PER_PAIR: usize = 10_000_000;

/// One vehicle's track: (t, x, y) ordered by time.
type Track = Vec<(f64, Coord<f64>)>;

/// Smallest distance, m, between any two vehicles while both are airborne, sampled every `dt_s`
/// seconds (see the module docs for the model).
///
/// Waypoints without `t_s`, or with a non-finite time or position, are ignored. Returns `None`
/// when fewer than two vehicles have timed waypoints, when no two vehicles are airborne at the
/// same time, or when `dt_s` is not a positive finite number.
///
/// # Examples
///
/// ```
/// use agri_core::check::min_separation;
/// use agri_core::io::plan_in::PlanWaypoint;
/// use geo::coord;
///
/// let wp = |vehicle, x: f64, y: f64, t| PlanWaypoint {
///     pos: coord! {x: x, y: y}, vehicle, seq: 0, spray: false, speed_mps: None, t_s: Some(t),
/// };
/// // Two vehicles 10 m apart flying side by side.
/// let wps = [wp(0, 0.0, 0.0, 0.0), wp(0, 100.0, 0.0, 10.0), wp(1, 0.0, 10.0, 0.0), wp(1, 100.0, 10.0, 10.0)];
/// assert_eq!(min_separation(&wps, 0.25), Some(10.0));
/// ```
pub fn min_separation(waypoints: &[PlanWaypoint], dt_s: f64) -> Option<f64> {
    if !dt_s.is_finite() || dt_s <= 0.0 {
        return None;
    }
    let mut by_vehicle: BTreeMap<u32, Vec<(f64, u64, Coord<f64>)>> = BTreeMap::new();
    for w in waypoints {
        let Some(t) = w.t_s else { continue };
        if !t.is_finite() || !w.pos.x.is_finite() || !w.pos.y.is_finite() {
            continue;
        }
        by_vehicle.entry(w.vehicle).or_default().push((t, w.seq, w.pos));
    }
    if by_vehicle.len() < 2 {
        return None;
    }
    let tracks: Vec<Track> = by_vehicle
        .into_values()
        .map(|mut pts| {
            // Stable sort by (t, seq), as the reference does; total_cmp: the times are finite.
            pts.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            pts.into_iter().map(|(t, _, p)| (t, p)).collect()
        })
        .collect();
    let mut best: Option<f64> = None;
    for (i, a) in tracks.iter().enumerate() {
        for b in tracks.iter().skip(i + 1) {
            if let Some(d) = pair_min(a, b, dt_s) {
                best = Some(best.map_or(d, |m: f64| m.min(d)));
            }
        }
    }
    best
}

/// The separation verdict on a plan's timed waypoints, as `agri-cli check` and the Python
/// binding's `Plan.check()` give it.
#[derive(Debug, Clone, PartialEq)]
pub struct SeparationCheck {
    /// Smallest distance between two aircraft while both are airborne, m ([`min_separation`]
    /// sampled every [`DEFAULT_SEPARATION_DT_S`]); `None`: never two airborne at once.
    pub min_separation_m: Option<f64>,
    /// The separation required, m (0: not checked).
    pub required_m: f64,
    /// The error when two aircraft come closer than required.
    pub error: Option<String>,
}

/// Measures the separation of `waypoints` and compares it with `required_m` (0: not checked).
///
/// # Errors
///
/// [`AgriError::InvalidOptions`] (option `separation`) when `required_m` is negative or not a
/// finite number.
///
/// # Examples
///
/// ```
/// use agri_core::check::check_separation;
/// use agri_core::io::plan_in::PlanWaypoint;
/// use geo::coord;
///
/// let wp = |vehicle, x: f64, y: f64, t| PlanWaypoint {
///     pos: coord! {x: x, y: y}, vehicle, seq: 0, spray: false, speed_mps: None, t_s: Some(t),
/// };
/// let wps = [wp(0, 0.0, 0.0, 0.0), wp(0, 100.0, 0.0, 10.0), wp(1, 0.0, 8.0, 0.0), wp(1, 100.0, 8.0, 10.0)];
/// let c = check_separation(&wps, 10.0)?;
/// assert_eq!(c.min_separation_m, Some(8.0));
/// assert!(c.error.is_some());
/// assert!(check_separation(&wps, 5.0)?.error.is_none());
/// # Ok::<(), agri_core::AgriError>(())
/// ```
pub fn check_separation(waypoints: &[PlanWaypoint], required_m: f64) -> Result<SeparationCheck, AgriError> {
    if !(required_m.is_finite() && required_m >= 0.0) {
        return Err(AgriError::option("separation", format!("must be zero or a positive number, got {required_m}")));
    }
    let min = min_separation(waypoints, DEFAULT_SEPARATION_DT_S);
    let error = min
        .filter(|d| required_m > 0.0 && *d < required_m)
        .map(|d| format!("two aircraft come {d:.2} m close, less than the separation of {required_m} m"));
    Ok(SeparationCheck { min_separation_m: min, required_m, error })
}

/// Smallest sampled distance between two tracks over their common airborne window.
fn pair_min(a: &Track, b: &Track, dt_s: f64) -> Option<f64> {
    let (a0, a1) = (a.first()?.0, a.last()?.0);
    let (b0, b1) = (b.first()?.0, b.last()?.0);
    let (lo, hi) = (a0.max(b0), a1.min(b1));
    if hi <= lo {
        return None;
    }
    let span = hi - lo;
    let dt = dt_s.max(span / MAX_SAMPLES_PER_PAIR as f64);
    let (mut ia, mut ib) = (0usize, 0usize);
    let mut best = f64::INFINITY;
    let mut k: u64 = 0;
    loop {
        // lo + k·dt rather than accumulating dt: no drift over long missions.
        let t = lo + k as f64 * dt;
        if t >= hi || k as usize > MAX_SAMPLES_PER_PAIR {
            break;
        }
        let pa = position(a, &mut ia, t);
        let pb = position(b, &mut ib, t);
        best = best.min((pa.x - pb.x).hypot(pa.y - pb.y));
        k += 1;
    }
    best.is_finite().then_some(best)
}

/// Position on `track` at time `t`, linearly interpolated; clamped to the first / last waypoint.
/// `cursor` is the index of the last waypoint at or before the previous (smaller or equal) `t`,
/// so a walk with increasing times costs O(samples + waypoints).
fn position(track: &Track, cursor: &mut usize, t: f64) -> Coord<f64> {
    while track.get(*cursor + 1).is_some_and(|w| w.0 <= t) {
        *cursor += 1;
    }
    let Some(&(t0, p0)) = track.get(*cursor) else {
        return Coord { x: f64::NAN, y: f64::NAN };
    };
    if t <= t0 {
        return p0;
    }
    match track.get(*cursor + 1) {
        // t0 < t < t1 here, so the division is safe.
        Some(&(t1, p1)) => {
            let f = (t - t0) / (t1 - t0);
            Coord { x: p0.x + f * (p1.x - p0.x), y: p0.y + f * (p1.y - p0.y) }
        }
        None => p0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use geo::coord;

    fn wp(vehicle: u32, seq: u64, x: f64, y: f64, t: Option<f64>) -> PlanWaypoint {
        PlanWaypoint { pos: coord! {x: x, y: y}, vehicle, seq, spray: false, speed_mps: None, t_s: t }
    }

    #[test]
    fn crossing_tracks_meet_at_the_crossing() {
        // A flies west → east along y = 0, B south → north along x = 50, both at 10 m/s from t = 0:
        // at t = 5 both are at (50, 0).
        let wps = [
            wp(0, 0, 0.0, 0.0, Some(0.0)),
            wp(0, 1, 100.0, 0.0, Some(10.0)),
            wp(1, 0, 50.0, -50.0, Some(0.0)),
            wp(1, 1, 50.0, 50.0, Some(10.0)),
        ];
        let d = min_separation(&wps, 0.25).unwrap_or(f64::NAN);
        assert!(d.abs() < 1e-9, "{d}");
    }

    #[test]
    fn only_the_common_airborne_time_counts() {
        // B stands at A's path start before it takes off at t = 100, by which time A has landed
        // far away: the windows do not overlap, so there is no separation to report.
        let wps = [
            wp(0, 0, 0.0, 0.0, Some(0.0)),
            wp(0, 1, 100.0, 0.0, Some(10.0)),
            wp(1, 0, 0.0, 0.0, Some(100.0)),
            wp(1, 1, 0.0, 100.0, Some(110.0)),
        ];
        assert_eq!(min_separation(&wps, 0.25), None);
        // Overlapping windows: A from 0 to 10 along y = 0; B from 5 to 15 hovering at (0, 30)
        // then heading north. At t = 5, A is at (50, 0), B at (0, 30): distance √(2500 + 900).
        let wps = [
            wp(0, 0, 0.0, 0.0, Some(0.0)),
            wp(0, 1, 100.0, 0.0, Some(10.0)),
            wp(1, 0, 0.0, 30.0, Some(5.0)),
            wp(1, 1, 0.0, 130.0, Some(15.0)),
        ];
        let d = min_separation(&wps, 0.25).unwrap_or(f64::NAN);
        assert!((d - 3400f64.sqrt()).abs() < 1e-9, "{d}");
    }

    #[test]
    fn ordering_is_by_time_not_file_order() {
        let wps = [
            wp(0, 1, 100.0, 0.0, Some(10.0)),
            wp(1, 0, 0.0, 10.0, Some(0.0)),
            wp(0, 0, 0.0, 0.0, Some(0.0)),
            wp(1, 1, 100.0, 10.0, Some(10.0)),
        ];
        assert_eq!(min_separation(&wps, 0.5), Some(10.0));
    }

    #[test]
    fn degenerate_inputs_give_none() {
        let two = [wp(0, 0, 0.0, 0.0, Some(0.0)), wp(0, 1, 1.0, 0.0, Some(1.0))];
        assert_eq!(min_separation(&two, 0.25), None, "one vehicle");
        assert_eq!(min_separation(&[], 0.25), None);
        let untimed = [wp(0, 0, 0.0, 0.0, None), wp(1, 0, 1.0, 0.0, None)];
        assert_eq!(min_separation(&untimed, 0.25), None);
        let wps = [
            wp(0, 0, 0.0, 0.0, Some(0.0)),
            wp(0, 1, 1.0, 0.0, Some(1.0)),
            wp(1, 0, 0.0, 1.0, Some(0.0)),
            wp(1, 1, f64::NAN, 1.0, Some(0.5)),
            wp(1, 2, 1.0, 1.0, Some(1.0)),
        ];
        assert_eq!(min_separation(&wps, 0.0), None);
        assert_eq!(min_separation(&wps, f64::NAN), None);
        assert_eq!(min_separation(&wps, -1.0), None);
        // The NaN waypoint is ignored: the tracks stay 1 m apart.
        assert_eq!(min_separation(&wps, 0.1), Some(1.0));
    }

    #[test]
    fn tiny_step_is_bounded() {
        let wps = [
            wp(0, 0, 0.0, 0.0, Some(0.0)),
            wp(0, 1, 1.0, 0.0, Some(1e12)),
            wp(1, 0, 0.0, 2.0, Some(0.0)),
            wp(1, 1, 1.0, 2.0, Some(1e12)),
        ];
        assert_eq!(min_separation(&wps, 1e-9), Some(2.0));
    }
}
