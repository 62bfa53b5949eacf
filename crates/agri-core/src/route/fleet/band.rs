//! Bands of the field across the driving direction, one per aircraft: where to cut them so that
//! the aircraft land at the same time.
//!
//! In the sweep frame (driving direction +x) a band is the field between two cut heights. The
//! single aircraft's path tells how its flying time is spread over the height (its [`Profile`]);
//! the cuts, chosen among the heights between neighbouring swath rows, are placed so that every
//! band's share of that time plus the band's overhead (transits from and to home, take-off
//! delay, and what its own route costs beyond the profile's estimate) comes out equal.

use crate::geom::{clamp_soft, SweepFrame};
use crate::path::timing::Clock;
use crate::path::timing::Speeds;
use crate::path::{Segment, SegmentKind};
use crate::route::transit::PartSpace;
use geo::Coord;

/// Most bins of the profile: bounds its memory on a huge field with a narrow spray.
const MAX_BINS: usize = 1 << 20;
/// The binary search on the band time stops at this relative precision.
const REL_PRECISION: f64 = 1e-6;
/// Most binary search steps.
const MAX_STEPS: usize = 80;
/// A row is never shared all to the band below (that is the next cut height).
const SHARE_EPS: f64 = 1e-6;

/// How the single aircraft's flying time is spread over the sweep frame's y.
#[derive(Debug, Clone)]
pub(super) struct Profile {
    y0: f64,
    step: f64,
    /// `cum[j]`: time flown below `y0 + j·step`, s.
    cum: Vec<f64>,
}

impl Profile {
    /// The profile of `segments` (one aircraft's path, local metres) from its first spray line
    /// to its last, over [y0, y1] of `frame` in bins of about `step`: each leg's time (with the
    /// corner before it) is spread evenly over the heights it crosses.
    pub fn build(segments: &[Segment], frame: SweepFrame, speeds: Speeds, y0: f64, y1: f64, step: f64) -> Profile {
        let span = (y1 - y0).max(0.0);
        let n = ((span / step.max(1e-9)).ceil() as usize).clamp(1, MAX_BINS);
        let step = (span / n as f64).max(1e-9);
        let mut bins = vec![0.0; n];
        let bin = |y: f64| (((y - y0) / step).floor().max(0.0) as usize).min(n - 1);
        let first = segments.iter().position(|s| s.kind == SegmentKind::Spray);
        let last = segments.iter().rposition(|s| s.kind == SegmentKind::Spray);
        let mut clock = Clock::new(speeds);
        if let (Some(f), Some(l)) = (first, last) {
            for s in segments.iter().take(l + 1).skip(f) {
                for w in s.points.windows(2) {
                    let t = clock.leg(w[0], w[1], s.kind);
                    let (ya, yb) = (frame.to_sweep(w[0]).y, frame.to_sweep(w[1]).y);
                    let (lo, hi) = (clamp_soft(ya.min(yb), y0, y1), clamp_soft(ya.max(yb), y0, y1));
                    if hi - lo <= 1e-9 * step {
                        bins[bin(lo)] += t;
                        continue;
                    }
                    for (j, b) in bins.iter_mut().enumerate().take(bin(hi) + 1).skip(bin(lo)) {
                        let (e0, e1) = (y0 + j as f64 * step, y0 + (j + 1) as f64 * step);
                        let overlap = (hi.min(e1) - lo.max(e0)).max(0.0);
                        *b += t * overlap / (hi - lo);
                    }
                }
            }
        }
        // The landing belongs to the whole path (the take-off is in the first leg): spread evenly.
        let ends = clock.land() / n as f64;
        let mut cum = Vec::with_capacity(n + 1);
        let mut acc = 0.0;
        cum.push(0.0);
        for b in bins {
            acc += b + ends;
            cum.push(acc);
        }
        Profile { y0, step, cum }
    }

    /// Total time, s.
    pub fn total(&self) -> f64 {
        self.cum.last().copied().unwrap_or(0.0)
    }

    /// Time flown below `y`, s (linear inside a bin).
    pub fn at(&self, y: f64) -> f64 {
        let n = self.cum.len() - 1;
        let u = clamp_soft((y - self.y0) / self.step, 0.0, n as f64);
        let j = (u.floor() as usize).min(n.saturating_sub(1));
        let (a, b) = (self.cum[j], self.cum[(j + 1).min(n)]);
        a + (b - a) * (u - j as f64)
    }
}

/// The cuts that make every band's time plus its overhead `over[b]` as equal as possible, one
/// fewer than the bands: each (j, f) is the candidate height `heights[j]` (sorted) with the share
/// `f` (0 to 1) of the row just above it going below too. `top` is the height of the field's top.
pub(super) fn cuts(p: &Profile, heights: &[f64], top: f64, over: &[f64]) -> Vec<(usize, f64)> {
    let k = over.len().max(1);
    if k == 1 || heights.len() + 1 < k {
        return Vec::new();
    }
    // Time below each candidate height, and below the next one (or the top).
    let f: Vec<f64> = heights.iter().map(|&y| p.at(y)).collect();
    let next = |j: usize| f.get(j + 1).copied().unwrap_or_else(|| p.at(top));
    // Time below position (j, s): the height plus the share s of the row above it.
    let below = |j: usize, s: f64| f[j] + s * (next(j) - f[j]);
    let greedy = |t: f64| -> Option<Vec<(usize, f64)>> {
        let mut out = Vec::with_capacity(k - 1);
        let (mut done, mut next_j) = (0.0, 0usize);
        for (b, o) in over.iter().enumerate().take(k - 1) {
            let target = done + (t - o);
            // Candidates left for the bands above: one each.
            let room = heights.len() - (k - 2 - b);
            let j = (next_j + f[next_j..room].partition_point(|x| *x <= target)).saturating_sub(1).max(next_j);
            let span = next(j) - f[j];
            let s = if span > 0.0 && target > f[j] { ((target - f[j]) / span).min(1.0 - SHARE_EPS) } else { 0.0 };
            out.push((j, s));
            done = below(j, s);
            next_j = j + 1;
        }
        let last = over.last().copied().unwrap_or(0.0);
        (last + p.total() - done <= t).then_some(out)
    };
    let omax = over.iter().copied().fold(0.0, f64::max);
    let mut hi = omax + p.total() + 1.0;
    let mut best = greedy(hi).unwrap_or_else(|| (0..k - 1).map(|j| (j, 0.0)).collect());
    let mut lo = 0.0;
    for _ in 0..MAX_STEPS {
        if hi - lo <= REL_PRECISION * hi {
            break;
        }
        let mid = 0.5 * (lo + hi);
        match greedy(mid) {
            Some(c) => {
                hi = mid;
                best = c;
            }
            None => lo = mid,
        }
    }
    best
}

/// The shortest path from `from` to `to` (local metres) in the free space of the field part that
/// holds `to` (else `from`); straight when no part holds either or no path is found, as the
/// single aircraft's transits between field parts.
pub(super) fn free_path(spaces: &[PartSpace], from: Coord<f64>, to: Coord<f64>) -> Vec<Coord<f64>> {
    let part = spaces
        .iter()
        .find(|s| s.free.contains(s.frame.to_sweep(to)))
        .or_else(|| spaces.iter().find(|s| s.free.contains(s.frame.to_sweep(from))));
    let Some(s) = part else { return vec![from, to] };
    match s.free.shortest_path(s.frame.to_sweep(from), s.frame.to_sweep(to)) {
        Some(p) if p.len() >= 2 => {
            let n = p.len();
            // The ends exactly as given (the frame's round trip moves them by round-off).
            p.into_iter()
                .enumerate()
                .map(|(i, c)| {
                    if i == 0 {
                        from
                    } else if i + 1 == n {
                        to
                    } else {
                        s.frame.from_sweep(c)
                    }
                })
                .collect()
        }
        _ => vec![from, to],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profile_spreads_time_over_heights() {
        let speeds = Speeds::new(5.0, 8.0, 2.0);
        let frame = SweepFrame::from_bearing(90.0); // driving east: sweep = local
        let c = |x: f64, y: f64| Coord { x, y };
        let seg = |kind, pts: Vec<Coord<f64>>| Segment { kind, vehicle: 0, sortie: 0, points: pts, rate_l_ha: None };
        // Two rows 10 m apart joined by a turn along y, a transit home that does not count.
        let segs = vec![
            seg(SegmentKind::Spray, vec![c(0.0, 0.0), c(100.0, 0.0)]),
            seg(SegmentKind::Turn, vec![c(100.0, 0.0), c(100.0, 10.0)]),
            seg(SegmentKind::Spray, vec![c(100.0, 10.0), c(0.0, 10.0)]),
            seg(SegmentKind::Transit, vec![c(0.0, 10.0), c(-50.0, 50.0)]),
        ];
        let p = Profile::build(&segs, frame, speeds, 0.0, 10.0, 1.0);
        // Take-off and landing, and the two right-angle corners of the turn.
        let ends = 5.0 / 4.0;
        let corner = crate::path::timing::corner_s(c(1.0, 0.0), 5.0, c(0.0, 1.0), 5.0, 2.0);
        let total = 200.0 / 5.0 + 10.0 / 5.0 + 2.0 * corner + 2.0 * ends;
        assert!((p.total() - total).abs() < 1e-9, "{} vs {total}", p.total());
        // Half the turn lies below y = 5.
        let half = p.at(5.0);
        assert!(half > 20.0 && half < p.total() - 20.0, "{half}");
    }

    #[test]
    fn cuts_balance_time_and_overheads() {
        let speeds = Speeds::new(5.0, 8.0, 2.0);
        let frame = SweepFrame::from_bearing(90.0);
        let c = |x: f64, y: f64| Coord { x, y };
        // Twenty equal rows.
        let segs: Vec<Segment> = (0..20)
            .map(|r| Segment {
                kind: SegmentKind::Spray,
                vehicle: 0,
                sortie: 0,
                points: vec![c(0.0, r as f64 * 5.0), c(100.0, r as f64 * 5.0)],
                rate_l_ha: None,
            })
            .collect();
        let p = Profile::build(&segs, frame, speeds, 0.0, 95.0, 1.25);
        let heights: Vec<f64> = (0..19).map(|r| r as f64 * 5.0 + 2.5).collect();
        let at = |c: &[(usize, f64)]| -> Vec<f64> { c.iter().map(|&(j, s)| j as f64 + s).collect() };
        // Ten rows each: the cut at the tenth height, or a hair into the row above it.
        let c1 = at(&cuts(&p, &heights, 95.0, &[0.0, 0.0]));
        assert!((c1[0] - 9.0).abs() < 0.1, "{c1:?}");
        let c4 = at(&cuts(&p, &heights, 95.0, &[0.0; 4]));
        for (got, want) in c4.iter().zip([4.0, 9.0, 14.0]) {
            assert!((got - want).abs() < 0.1, "{c4:?}");
        }
        // A band with 60 s more overhead (about 3 rows) gets fewer rows: the band below gets
        // half of them, a row and a half.
        let c2 = at(&cuts(&p, &heights, 95.0, &[0.0, 60.0]));
        assert!((c2[0] - 10.5).abs() < 0.1, "{c2:?}");
        // More bands than rows: no cuts.
        assert!(cuts(&p, &heights[..2], 95.0, &[0.0; 4]).is_empty());
    }
}
