//! Separation between aircraft over time, exactly, and the take-off delays that keep it.
//!
//! The model is the checker's ([`crate::check::min_separation`]): an aircraft's position is
//! interpolated linearly between its timed waypoints, and two aircraft are compared while both
//! are airborne (from the later take-off to the earlier landing). Between two consecutive
//! waypoint times of either aircraft both move on straight lines at constant speed, so their
//! distance is smallest at a point found in closed form: the minimum here is exact, not sampled,
//! and no sampling of the same tracks can find a smaller one.

use crate::path::Waypoint;
use geo::Coord;
use std::collections::BTreeMap;

/// Smallest step of the take-off delay search, s.
const MIN_DELAY_STEP_S: f64 = 0.25;
/// Beyond the smallest step, the delay search grows the delay by this share at each try: a long
/// wait costs at most this share more than the shortest one.
const DELAY_GROWTH: f64 = 0.01;
/// Most delays tried for one aircraft before it waits until every earlier one has landed (which
/// always keeps the separation).
const MAX_DELAY_TRIES: usize = 4000;
/// Added to a delay that waits for the others to land, s: the plan's times are written to the
/// millisecond, so a take-off exactly at a landing could overlap it by rounding.
const AFTER_LANDING_S: f64 = 0.01;

/// Waypoints per chunk of a track: the bounding boxes of chunks let a pair of tracks skip the
/// stretches where they are far apart.
const CHUNK: usize = 16;

/// A stretch of a track: waypoints `i0..=i1`, their time span and bounding box.
#[derive(Debug, Clone, Copy)]
struct Chunk {
    i1: usize,
    t0: f64,
    t1: f64,
    lo: Coord<f64>,
    hi: Coord<f64>,
}

/// One aircraft's track: (time from its take-off, position), times non-decreasing.
#[derive(Debug, Clone, Default)]
pub(super) struct Track {
    pts: Vec<(f64, Coord<f64>)>,
    chunks: Vec<Chunk>,
}

impl Track {
    /// The track through `pts` (times non-decreasing).
    pub fn new(pts: Vec<(f64, Coord<f64>)>) -> Track {
        let mut chunks = Vec::with_capacity(pts.len() / CHUNK + 1);
        let mut i0 = 0;
        while i0 + 1 < pts.len() {
            let i1 = (i0 + CHUNK).min(pts.len() - 1);
            let span = &pts[i0..=i1];
            let (mut lo, mut hi) = (span[0].1, span[0].1);
            for (_, p) in span {
                lo = Coord { x: lo.x.min(p.x), y: lo.y.min(p.y) };
                hi = Coord { x: hi.x.max(p.x), y: hi.y.max(p.y) };
            }
            chunks.push(Chunk { i1, t0: span[0].0, t1: span[span.len() - 1].0, lo, hi });
            i0 = i1;
        }
        Track { pts, chunks }
    }

    /// True when the track has no waypoint.
    pub fn is_empty(&self) -> bool {
        self.pts.is_empty()
    }

    /// Time of its first and last waypoints.
    pub fn span(&self) -> Option<(f64, f64)> {
        Some((self.pts.first()?.0, self.pts.last()?.0))
    }
}

/// The track of waypoints (all of one aircraft, in flight order).
pub(super) fn track(wps: &[Waypoint]) -> Track {
    Track::new(wps.iter().map(|w| (w.t_s, w.pos)).collect())
}

/// Position on segment i − 1 → i of `tr` (times shifted by `d`) at time `t`.
fn at(tr: &[(f64, Coord<f64>)], d: f64, i: usize, t: f64) -> Coord<f64> {
    let (Some(&(t1, p1)), Some(&(t0, p0))) = (tr.get(i), i.checked_sub(1).and_then(|j| tr.get(j))) else {
        return tr.get(i).or(tr.last()).map_or(Coord { x: f64::NAN, y: f64::NAN }, |w| w.1);
    };
    let (t0, t1) = (t0 + d, t1 + d);
    if t1 <= t0 {
        return p1;
    }
    let f = ((t - t0) / (t1 - t0)).clamp(0.0, 1.0);
    Coord { x: p0.x + f * (p1.x - p0.x), y: p0.y + f * (p1.y - p0.y) }
}

/// Distance from the origin to the segment p → q.
fn origin_to_segment(p: Coord<f64>, q: Coord<f64>) -> f64 {
    let (dx, dy) = (q.x - p.x, q.y - p.y);
    let l2 = dx * dx + dy * dy;
    let s = if l2 > 0.0 { (-(p.x * dx + p.y * dy) / l2).clamp(0.0, 1.0) } else { 0.0 };
    (p.x + s * dx).hypot(p.y + s * dy)
}

/// Distance between two boxes (0 when they meet).
fn box_gap(a: &Chunk, b: &Chunk) -> f64 {
    let dx = (b.lo.x - a.hi.x).max(a.lo.x - b.hi.x).max(0.0);
    let dy = (b.lo.y - a.hi.y).max(a.lo.y - b.hi.y).max(0.0);
    dx.hypot(dy)
}

/// Exact smallest distance between `a` (times shifted by `da`) and `b` (by `db`) over the time
/// window [lo, hi], which lies inside both tracks' spans.
fn window_min(a: &[(f64, Coord<f64>)], da: f64, b: &[(f64, Coord<f64>)], db: f64, lo: f64, hi: f64) -> f64 {
    let first_after = |tr: &[(f64, Coord<f64>)], d: f64| tr.partition_point(|w| w.0 + d <= lo).max(1);
    let (mut i, mut j) = (first_after(a, da), first_after(b, db));
    let (mut pa, mut pb) = (at(a, da, i, lo), at(b, db, j, lo));
    let mut best = f64::INFINITY;
    loop {
        let ta = a.get(i).map_or(f64::INFINITY, |w| w.0 + da);
        let tb = b.get(j).map_or(f64::INFINITY, |w| w.0 + db);
        let tn = ta.min(tb).min(hi);
        let qa = at(a, da, i, tn);
        let qb = at(b, db, j, tn);
        let r0 = Coord { x: pa.x - pb.x, y: pa.y - pb.y };
        let r1 = Coord { x: qa.x - qb.x, y: qa.y - qb.y };
        best = best.min(origin_to_segment(r0, r1));
        if tn >= hi || (i >= a.len() && j >= b.len()) {
            break;
        }
        if tn == ta {
            i += 1;
        }
        if tn == tb {
            j += 1;
        }
        (pa, pb) = (qa, qb);
    }
    best
}

/// Smallest distance between track `a` taking off at `da` and track `b` taking off at `db`
/// while both are airborne; `None` when they never are at the same time. Exact when it is below
/// `cap`; otherwise some value at least `cap` (stretches whose boxes are `cap` apart are not
/// measured).
pub(super) fn pair_min(a: &Track, da: f64, b: &Track, db: f64, cap: f64) -> Option<f64> {
    let (a0, a1) = a.span()?;
    let (b0, b1) = b.span()?;
    let (lo, hi) = ((a0 + da).max(b0 + db), (a1 + da).min(b1 + db));
    if !(hi > lo) {
        return None;
    }
    let mut best = f64::INFINITY;
    let mut skipped = f64::INFINITY;
    let mut j0 = 0;
    let mut ia0 = 0;
    for ca in &a.chunks {
        let (s0, s1) = ((ca.t0 + da).max(lo), (ca.t1 + da).min(hi));
        let ia = ia0;
        ia0 = ca.i1;
        if s1 < s0 {
            continue;
        }
        while b.chunks.get(j0).is_some_and(|c| c.t1 + db < s0) {
            j0 += 1;
        }
        let mut jb0 = b.chunks.get(..j0).and_then(|c| c.last()).map_or(0, |c| c.i1);
        for cb in b.chunks.iter().skip(j0) {
            let jb = jb0;
            jb0 = cb.i1;
            if cb.t0 + db > s1 {
                break;
            }
            let (w0, w1) = (s0.max(cb.t0 + db), s1.min(cb.t1 + db));
            if w1 < w0 {
                continue;
            }
            let gap = box_gap(ca, cb);
            if gap >= cap.min(best) {
                skipped = skipped.min(gap);
                continue;
            }
            let d = window_min(&a.pts[ia..=ca.i1], da, &b.pts[jb..=cb.i1], db, w0, w1);
            best = best.min(d);
        }
    }
    let m = best.min(skipped);
    m.is_finite().then_some(m)
}

/// Smallest distance between any two aircraft of `wps` (timed waypoints, aircraft by
/// `vehicle`, each in flight order) while both are airborne; `None` when no two ever are.
pub fn min_separation_exact(wps: &[Waypoint]) -> Option<f64> {
    let mut by: BTreeMap<u32, Vec<(f64, Coord<f64>)>> = BTreeMap::new();
    for w in wps {
        if w.t_s.is_finite() && w.pos.x.is_finite() && w.pos.y.is_finite() {
            by.entry(w.vehicle).or_default().push((w.t_s, w.pos));
        }
    }
    let tracks: Vec<Track> = by
        .into_values()
        .map(|mut t| {
            t.sort_by(|p, q| p.0.total_cmp(&q.0));
            Track::new(t)
        })
        .collect();
    let mut best: Option<f64> = None;
    for (k, a) in tracks.iter().enumerate() {
        for b in &tracks[k + 1..] {
            if let Some(d) = pair_min(a, 0.0, b, 0.0, f64::INFINITY) {
                best = Some(best.map_or(d, |x| x.min(d)));
            }
        }
    }
    best
}

/// Take-off delays that keep every pair of aircraft at least `need` apart, and which of its
/// alternative tracks each aircraft flies (`options[v]`: aircraft v's tracks, e.g. its route
/// forwards and backwards; none for an aircraft that does not fly). Aircraft take off in the
/// order `order`, each choosing the track and the earliest delay that keep it clear of those
/// before it. `vmax` bounds how fast a track moves, m/s: a delay changed by δ moves an aircraft
/// by at most `vmax · δ`, which sizes the search's steps. Returns (delay, track index) per
/// aircraft.
pub(super) fn delays(options: &[Vec<Track>], order: &[usize], need: f64, vmax: f64) -> Vec<(f64, usize)> {
    let mut out = vec![(0.0, 0usize); options.len()];
    if !(need > 0.0) {
        return out;
    }
    let mut fixed: Vec<(usize, &Track)> = Vec::new();
    for &v in order {
        let Some(alts) = options.get(v) else { continue };
        let usable: Vec<(usize, &Track)> = alts.iter().enumerate().filter(|(_, t)| !t.is_empty()).collect();
        // A track that needs no delay wins at once; else the one that needs the shortest.
        let mut best: Option<(f64, usize)> =
            usable.iter().find(|(_, t)| closest(&fixed, &out, t, 0.0, need) >= need).map(|&(a, _)| (0.0, a));
        if best.is_none() {
            for &(a, t) in &usable {
                let limit = best.map_or(f64::INFINITY, |b| b.0);
                if let Some(d) = earliest(&fixed, &out, t, need, vmax, limit) {
                    if best.is_none_or(|b| d < b.0) {
                        best = Some((d, a));
                    }
                }
            }
        }
        let Some(b) = best else { continue };
        out[v] = b;
        if let Some(t) = alts.get(b.1) {
            fixed.push((v, t));
        }
    }
    out
}

/// The smallest distance from track `tv` taking off at `dv` to the `fixed` tracks (their
/// delays in `set`), exact below `need`.
fn closest(fixed: &[(usize, &Track)], set: &[(f64, usize)], tv: &Track, dv: f64, need: f64) -> f64 {
    fixed
        .iter()
        .filter_map(|&(j, tj)| pair_min(tj, set.get(j).map_or(0.0, |x| x.0), tv, dv, need))
        .fold(f64::INFINITY, f64::min)
}

/// The earliest take-off delay, below `limit`, of track `tv` that keeps it `need` from the
/// `fixed` tracks (their delays in `set`); `None` when there is none below `limit`.
fn earliest(
    fixed: &[(usize, &Track)],
    set: &[(f64, usize)],
    tv: &Track,
    need: f64,
    vmax: f64,
    limit: f64,
) -> Option<f64> {
    let mut dv = 0.0;
    for _ in 0..MAX_DELAY_TRIES {
        if dv >= limit {
            return None;
        }
        let c = closest(fixed, set, tv, dv, need);
        if c >= need {
            return Some(dv);
        }
        // No delay below (need − c) / vmax later can clear the conflict; beyond that, grow by a
        // share of the delay so that long waits take few tries.
        dv += MIN_DELAY_STEP_S.max((need - c) / vmax.max(1e-3)).max(DELAY_GROWTH * dv);
    }
    // Take off once every earlier aircraft has landed.
    let start = tv.span().map_or(0.0, |s| s.0);
    let delay_of = |j: usize| set.get(j).map_or(0.0, |x| x.0);
    let landed = fixed.iter().filter_map(|&(j, tj)| tj.span().map(|s| s.1 + delay_of(j))).fold(0.0, f64::max);
    let d = (landed - start + AFTER_LANDING_S).max(0.0);
    (d < limit).then_some(d)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tr(pts: &[(f64, f64, f64)]) -> Track {
        Track::new(pts.iter().map(|&(t, x, y)| (t, Coord { x, y })).collect())
    }

    fn pm(a: &Track, da: f64, b: &Track, db: f64) -> Option<f64> {
        pair_min(a, da, b, db, f64::INFINITY)
    }

    #[test]
    fn crossing_tracks_meet_exactly() {
        // A west → east along y = 0, B south → north along x = 50.3: they meet at t = 5.03,
        // between samples of any 0.25 s grid.
        let a = tr(&[(0.0, 0.0, 0.0), (10.0, 100.0, 0.0)]);
        let b = tr(&[(0.0, 50.3, -50.3), (10.0, 50.3, 49.7)]);
        assert!(pm(&a, 0.0, &b, 0.0).unwrap() < 1e-9);
        // B a second later passes 10 m behind A... the exact minimum of |(10t - 50.3, 50.3 - 10(t - 1))|.
        let d = pm(&a, 0.0, &b, 1.0).unwrap();
        let want = (0..=200_000)
            .map(|k| {
                let t = 1.0 + 9.0 * k as f64 / 200_000.0;
                (10.0 * t - 50.3).hypot(-50.3 + 10.0 * (t - 1.0))
            })
            .fold(f64::INFINITY, f64::min);
        assert!((d - want).abs() < 1e-3 && d <= want + 1e-12, "{d} vs {want}");
    }

    #[test]
    fn chunks_change_nothing_but_the_work() {
        // Two long zigzags, the second delayed: the chunked minimum is the plain walk's.
        let zig = |phase: f64, y0: f64| -> Track {
            tr(&(0..300)
                .map(|i| {
                    let t = i as f64 * 1.5;
                    (t, 7.0 * i as f64, y0 + 40.0 * ((i as f64 * 0.37 + phase).sin()))
                })
                .collect::<Vec<_>>())
        };
        let (a, b) = (zig(0.0, 0.0), zig(1.3, 25.0));
        for (da, db) in [(0.0, 0.0), (0.0, 3.7), (11.0, 0.0), (0.0, 250.0)] {
            let (lo, hi) = ((a.pts[0].0 + da).max(b.pts[0].0 + db), (a.pts[299].0 + da).min(b.pts[299].0 + db));
            let plain = window_min(&a.pts, da, &b.pts, db, lo, hi);
            let chunked = pm(&a, da, &b, db).unwrap();
            assert!((plain - chunked).abs() < 1e-9, "{plain} vs {chunked}");
            for cap in [plain * 0.5, plain * 2.0] {
                let c = pair_min(&a, da, &b, db, cap).unwrap();
                assert!(if plain < cap { (c - plain).abs() < 1e-9 } else { c >= cap }, "{c} {plain} {cap}");
            }
        }
    }

    #[test]
    fn only_common_airborne_time_counts() {
        let a = tr(&[(0.0, 0.0, 0.0), (10.0, 100.0, 0.0)]);
        let b = tr(&[(0.0, 0.0, 0.0), (10.0, 0.0, 100.0)]);
        assert_eq!(pm(&a, 0.0, &b, 10.0), None);
        assert_eq!(pm(&a, 0.0, &b, 0.0), Some(0.0));
        // B takes off 2 s after A from A's take-off point: A is 20 m east by then.
        let d = pm(&a, 0.0, &b, 2.0).unwrap();
        assert!((d - 20.0).abs() < 1e-9, "{d}");
    }

    #[test]
    fn delays_keep_the_separation() {
        // Three aircraft leave one home along the same line at 10 m/s.
        let t = tr(&[(0.0, 0.0, 0.0), (10.0, 100.0, 0.0), (20.0, 100.0, 100.0)]);
        let tracks = vec![t.clone(), t.clone(), t];
        let options: Vec<Vec<Track>> = tracks.iter().map(|t| vec![t.clone()]).collect();
        let d: Vec<f64> = delays(&options, &[0, 1, 2], 15.0, 10.0).into_iter().map(|x| x.0).collect();
        assert_eq!(d[0], 0.0);
        for (i, j) in [(0, 1), (0, 2), (1, 2)] {
            let s = pm(&tracks[i], d[i], &tracks[j], d[j]).unwrap_or(f64::INFINITY);
            assert!(s >= 15.0, "{i} {j}: {s} with delays {d:?}");
        }
        assert!(d[1] >= 1.5 && d[1] < 3.0, "{d:?}");
        assert!(d[2] > d[1]);
        assert_eq!(delays(&options, &[0, 1, 2], 0.0, 10.0), vec![(0.0, 0); 3]);
        // An alternative track that needs no wait is chosen.
        let far = Track::new(tracks[0].pts.iter().map(|&(t, p)| (t, Coord { x: p.x + 1000.0, y: p.y })).collect());
        let options = vec![vec![tracks[0].clone()], vec![tracks[0].clone(), far]];
        let d = delays(&options, &[0, 1], 15.0, 10.0);
        assert_eq!(d[1], (0.0, 1), "{d:?}");
    }
}
