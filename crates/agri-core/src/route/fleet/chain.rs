//! One aircraft's route through its runs: from home (or its first run), always on to the nearest
//! end of a run not yet flown, flying it forwards or backwards, joined by the shortest transits
//! in the field's free space, and back home.

use super::band::free_path;
use super::own::Run;
use crate::geom::{dist, SAME_POINT_M};
use crate::path::{Segment, SegmentKind};
use crate::pipeline::PartSpace;
use geo::Coord;

/// The route of aircraft `vehicle` through `runs` (in the single aircraft's flight order) from
/// and to `home` (without one: from the start of its first run, ending where its last run ends).
pub(super) fn route(runs: &[&Run], home: Option<Coord<f64>>, spaces: &[PartSpace], vehicle: u32) -> Vec<Segment> {
    let mut out: Vec<Segment> = Vec::new();
    let mut left: Vec<&Run> = runs.to_vec();
    let mut pos = home;
    if pos.is_none() && !left.is_empty() {
        let first = left.remove(0);
        out.extend(first.segments.iter().cloned());
        pos = first.end();
    }
    while let Some(here) = pos {
        // The nearest run end (ties: the earlier run, forwards).
        let mut best: Option<(f64, usize, bool)> = None;
        for (i, r) in left.iter().enumerate() {
            for (rev, p) in [(false, r.start()), (true, r.end())] {
                let Some(p) = p else { continue };
                let d = dist(here, p);
                if best.is_none_or(|b| d < b.0) {
                    best = Some((d, i, rev));
                }
            }
        }
        let Some((_, i, rev)) = best else { break };
        let r = left.remove(i);
        let segs = if rev { r.reversed() } else { r.segments.clone() };
        if let Some(start) = segs.first().and_then(|s| s.points.first().copied()) {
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
        out.push(Segment { kind: SegmentKind::Transit, vehicle: 0, sortie: 0, points: pts });
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(x: f64, y: f64) -> Coord<f64> {
        Coord { x, y }
    }

    fn run(a: Coord<f64>, b: Coord<f64>) -> Run {
        Run { segments: vec![Segment { kind: SegmentKind::Spray, vehicle: 0, sortie: 0, points: vec![a, b] }], band: 0 }
    }

    #[test]
    fn nearest_ends_first_and_home_again() {
        let runs = [run(c(0.0, 0.0), c(10.0, 0.0)), run(c(100.0, 5.0), c(12.0, 5.0))];
        let refs: Vec<&Run> = runs.iter().collect();
        let r = route(&refs, Some(c(-5.0, 0.0)), &[], 3);
        let kinds: Vec<SegmentKind> = r.iter().map(|s| s.kind).collect();
        use SegmentKind::{Spray, Transit};
        assert_eq!(kinds, vec![Transit, Spray, Transit, Spray, Transit]);
        // The second run is flown backwards: its end (12, 5) is nearer (10, 0).
        assert_eq!(r[3].points, vec![c(12.0, 5.0), c(100.0, 5.0)]);
        assert_eq!(r.last().and_then(|s| s.points.last()), Some(&c(-5.0, 0.0)));
        assert!(r.iter().all(|s| s.vehicle == 3));
        // Without a home: from the first run's start, no transit home.
        let r = route(&refs, None, &[], 0);
        assert_eq!(r.first().map(|s| s.kind), Some(Spray));
        assert_eq!(r.len(), 3);
    }
}
