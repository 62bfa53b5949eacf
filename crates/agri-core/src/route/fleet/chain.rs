//! One aircraft's route through its runs: the order and direction of the runs that make the
//! straight-line transits between them (from home and back home included) shortest, joined by
//! the shortest transits in the field's free space.

use super::assign::Run;
use super::band::free_path;
use crate::geom::{dist, SAME_POINT_M};
use crate::path::{Segment, SegmentKind};
use crate::route::transit::PartSpace;
use geo::Coord;

/// Up to this many runs, every order and direction is tried (6! · 2⁶ = 46,080 tours, pruned);
/// beyond, the nearest end first, improved by reversing stretches of the tour (2-opt).
const EXACT_RUNS: usize = 6;
/// Most passes of 2-opt.
const TWO_OPT_PASSES: usize = 16;

/// A run's ends: (start, end).
type Ends = (Coord<f64>, Coord<f64>);

/// Length of the transits of a tour: `tour[i]` = (run, backwards).
fn tour_cost(ends: &[Ends], tour: &[(usize, bool)], home: Option<Coord<f64>>) -> f64 {
    let mut c = 0.0;
    let mut pos = home;
    for &(r, back) in tour {
        let (a, z) = if back { (ends[r].1, ends[r].0) } else { ends[r] };
        if let Some(p) = pos {
            c += dist(p, a);
        }
        pos = Some(z);
    }
    if let (Some(h), Some(p)) = (home, pos) {
        c += dist(p, h);
    }
    c
}

/// Every order and direction, pruned by the cost so far.
fn exact(ends: &[Ends], home: Option<Coord<f64>>) -> Vec<(usize, bool)> {
    fn go(
        ends: &[Ends],
        home: Option<Coord<f64>>,
        pos: Option<Coord<f64>>,
        cost: f64,
        used: &mut Vec<bool>,
        cur: &mut Vec<(usize, bool)>,
        best: &mut (f64, Vec<(usize, bool)>),
    ) {
        if cost >= best.0 {
            return;
        }
        if cur.len() == ends.len() {
            let back = match (home, pos) {
                (Some(h), Some(p)) => dist(p, h),
                _ => 0.0,
            };
            if cost + back < best.0 {
                *best = (cost + back, cur.clone());
            }
            return;
        }
        for r in 0..ends.len() {
            if used[r] {
                continue;
            }
            for back in [false, true] {
                let (a, z) = if back { (ends[r].1, ends[r].0) } else { ends[r] };
                let step = pos.map_or(0.0, |p| dist(p, a));
                used[r] = true;
                cur.push((r, back));
                go(ends, home, Some(z), cost + step, used, cur, best);
                cur.pop();
                used[r] = false;
            }
        }
    }
    let mut best = (f64::INFINITY, Vec::new());
    go(ends, home, home, 0.0, &mut vec![false; ends.len()], &mut Vec::new(), &mut best);
    best.1
}

/// The nearest end first (from home, or from the first run), then 2-opt.
fn heuristic(ends: &[Ends], home: Option<Coord<f64>>) -> Vec<(usize, bool)> {
    let mut left: Vec<usize> = (0..ends.len()).collect();
    let mut tour: Vec<(usize, bool)> = Vec::new();
    let mut pos = home;
    if pos.is_none() && !left.is_empty() {
        let r = left.remove(0);
        tour.push((r, false));
        pos = Some(ends[r].1);
    }
    while let Some(here) = pos {
        let mut best: Option<(f64, usize, bool)> = None;
        for (i, &r) in left.iter().enumerate() {
            for back in [false, true] {
                let a = if back { ends[r].1 } else { ends[r].0 };
                let d = dist(here, a);
                if best.is_none_or(|b| d < b.0) {
                    best = Some((d, i, back));
                }
            }
        }
        let Some((_, i, back)) = best else { break };
        let r = left.remove(i);
        tour.push((r, back));
        pos = Some(if back { ends[r].0 } else { ends[r].1 });
    }
    // 2-opt: flying a stretch of the tour the other way round.
    let mut cost = tour_cost(ends, &tour, home);
    for _ in 0..TWO_OPT_PASSES {
        let mut improved = false;
        for i in 0..tour.len() {
            for j in i + 1..tour.len() {
                let mut t = tour.clone();
                t[i..=j].reverse();
                for e in &mut t[i..=j] {
                    e.1 = !e.1;
                }
                let c = tour_cost(ends, &t, home);
                if c < cost - 1e-9 {
                    tour = t;
                    cost = c;
                    improved = true;
                }
            }
        }
        if !improved {
            break;
        }
    }
    tour
}

/// The route of aircraft `vehicle` through `runs` from and to `home` (without one: from where
/// its first run starts to where its last ends).
pub(super) fn route(runs: &[&Run], home: Option<Coord<f64>>, spaces: &[PartSpace], vehicle: u32) -> Vec<Segment> {
    let ends: Vec<Ends> = runs.iter().filter_map(|r| Some((r.start()?, r.end()?))).collect();
    let runs: Vec<&Run> = runs.iter().filter(|r| r.start().is_some() && r.end().is_some()).copied().collect();
    let tour = if ends.len() <= EXACT_RUNS { exact(&ends, home) } else { heuristic(&ends, home) };
    let mut out: Vec<Segment> = Vec::new();
    let mut pos = home;
    for (r, back) in tour {
        let Some(run) = runs.get(r) else { continue };
        let segs = if back { run.reversed() } else { run.segments.clone() };
        if let (Some(here), Some(start)) = (pos, segs.first().and_then(|s| s.points.first().copied())) {
            transit(&mut out, spaces, here, start);
        }
        pos = segs.last().and_then(|s| s.points.last().copied()).or(pos);
        out.extend(segs);
    }
    if let (Some(h), Some(end)) = (home, out.last().and_then(|s| s.points.last().copied())) {
        transit(&mut out, spaces, end, h);
    }
    for s in &mut out {
        s.vehicle = vehicle;
    }
    out
}

/// Appends the shortest free transit from `a` to `b` (nothing when they are one point).
fn transit(out: &mut Vec<Segment>, spaces: &[PartSpace], a: Coord<f64>, b: Coord<f64>) {
    if dist(a, b) <= SAME_POINT_M {
        return;
    }
    let mut pts = free_path(spaces, a, b);
    pts.dedup_by(|p, q| dist(*p, *q) <= SAME_POINT_M);
    if pts.len() >= 2 {
        out.push(Segment { kind: SegmentKind::Transit, vehicle: 0, sortie: 0, points: pts, rate_l_ha: None });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(x: f64, y: f64) -> Coord<f64> {
        Coord { x, y }
    }

    fn run(a: Coord<f64>, b: Coord<f64>) -> Run {
        Run {
            segments: vec![Segment {
                kind: SegmentKind::Spray,
                vehicle: 0,
                sortie: 0,
                points: vec![a, b],
                rate_l_ha: None,
            }],
            band: 0,
        }
    }

    #[test]
    fn the_shortest_tour_and_home_again() {
        // Two rows of a band, given in the wrong order: out along the lower, back along the upper.
        let runs = [run(c(50.0, 5.0), c(0.0, 5.0)), run(c(0.0, 0.0), c(50.0, 0.0))];
        let refs: Vec<&Run> = runs.iter().collect();
        let home = c(-5.0, 0.0);
        let r = route(&refs, Some(home), &[], 3);
        use SegmentKind::{Spray, Transit};
        let kinds: Vec<SegmentKind> = r.iter().map(|s| s.kind).collect();
        assert_eq!(kinds, vec![Transit, Spray, Transit, Spray, Transit]);
        // A tour and its reverse cost the same: either way, 5 m out, 5 m across, √50 m back.
        let transit: f64 =
            r.iter().filter(|s| s.kind == Transit).map(|s| crate::geom::polyline_length(&s.points)).sum();
        assert!((transit - (10.0 + 50f64.sqrt())).abs() < 1e-9, "{transit}");
        assert_eq!(r.first().and_then(|s| s.points.first()), Some(&home));
        assert_eq!(r.last().and_then(|s| s.points.last()), Some(&home));
        assert!(r.iter().all(|s| s.vehicle == 3));
        // Without a home: no transit from or to home.
        let r = route(&refs, None, &[], 0);
        assert_eq!(r.iter().map(|s| s.kind).collect::<Vec<_>>(), vec![Spray, Transit, Spray]);
    }

    #[test]
    fn the_heuristic_is_never_better_than_the_exact_tour() {
        // Scattered runs: the exact search is optimal, the heuristic at best as good.
        let mut seed = 7u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 33) as f64 / (1u64 << 31) as f64 * 100.0
        };
        for _ in 0..20 {
            let ends: Vec<Ends> = (0..6).map(|_| (c(rnd(), rnd()), c(rnd(), rnd()))).collect();
            for home in [None, Some(c(rnd(), rnd()))] {
                let e = tour_cost(&ends, &exact(&ends, home), home);
                let h = tour_cost(&ends, &heuristic(&ends, home), home);
                assert!(e <= h + 1e-9, "exact {e} heuristic {h}");
                assert_eq!(exact(&ends, home).len(), 6);
            }
        }
    }
}
