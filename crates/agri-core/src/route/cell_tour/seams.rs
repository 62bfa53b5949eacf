//! Where a headland loop is started and ended: the midpoint of one of its edges (so that the
//! seam lies on a straight stretch and the strip's flat ends meet without a gap, as
//! [`crate::headland::loop_from`] starts it). The optimiser takes a few candidates per loop, the
//! midpoints nearest the cells' corners; once the order is fixed every midpoint is tried.

use super::problem::transit_m;
use crate::geom::dist;
use crate::route::transit::FreeSpace;
use geo::Coord;

/// Most true transits priced when one loop's seam is re-chosen for its place in the order
/// (two each): the candidates go in order of their lower bound, so the best is usually among
/// the first few.
const REFINE_TRIALS: usize = 12;

/// The midpoints of the edges of a closed ring (first point = last).
pub(super) fn edge_midpoints(ring: &[Coord<f64>]) -> Vec<Coord<f64>> {
    ring.windows(2).map(|w| Coord { x: 0.5 * (w[0].x + w[1].x), y: 0.5 * (w[0].y + w[1].y) }).collect()
}

/// The index of the midpoint of `mids` nearest to `p` (the first of equals).
fn nearest(mids: &[Coord<f64>], p: Coord<f64>) -> Option<usize> {
    mids.iter().enumerate().map(|(i, &m)| (dist(m, p), i)).min_by(|a, b| a.0.total_cmp(&b.0)).map(|x| x.1)
}

/// At most `k` candidate seams of a loop (`mids`: its edge midpoints), by index: those of
/// `must` first, then the midpoints nearest to the `anchors` that lie within `reach` of the
/// loop's bounding box, spread evenly along the loop when there are more than fit.
pub(super) fn candidates(
    mids: &[Coord<f64>],
    anchors: &[Coord<f64>],
    reach: f64,
    k: usize,
    must: &[usize],
) -> Vec<usize> {
    let (lo, hi) = mids.iter().fold(
        (Coord { x: f64::INFINITY, y: f64::INFINITY }, Coord { x: f64::NEG_INFINITY, y: f64::NEG_INFINITY }),
        |(lo, hi), m| (Coord { x: lo.x.min(m.x), y: lo.y.min(m.y) }, Coord { x: hi.x.max(m.x), y: hi.y.max(m.y) }),
    );
    let near_box =
        |p: &&Coord<f64>| p.x >= lo.x - reach && p.x <= hi.x + reach && p.y >= lo.y - reach && p.y <= hi.y + reach;
    let mut found: Vec<usize> = anchors.iter().filter(near_box).filter_map(|&p| nearest(mids, p)).collect();
    found.sort_unstable();
    found.dedup();
    found.retain(|i| !must.contains(i));
    let mut out: Vec<usize> = must.to_vec();
    out.dedup();
    let room = k.saturating_sub(out.len());
    if found.len() <= room {
        out.extend(found);
    } else if room > 0 {
        // Evenly spaced along the loop (the midpoints are in the ring's order).
        out.extend((0..room).map(|j| found[j * found.len() / room]));
    }
    out
}

/// The seam among `mids` that joins `before` (the exit before the loop; None: the path's start,
/// priced by `start_cost`) and `after` (the entry after it; None: the end, `end_cost`) at the
/// least true transit, starting from `current` (the loop's seam now, kept unless beaten).
pub(super) fn refine(
    free: &FreeSpace,
    mids: &[Coord<f64>],
    before: Option<Coord<f64>>,
    after: Option<Coord<f64>>,
    current: Coord<f64>,
    start_cost: &dyn Fn(Coord<f64>) -> f64,
    end_cost: &dyn Fn(Coord<f64>) -> f64,
) -> Coord<f64> {
    let lb = |m: Coord<f64>| {
        before.map_or_else(|| start_cost(m), |p| dist(p, m)) + after.map_or_else(|| end_cost(m), |q| dist(m, q))
    };
    let cost = |m: Coord<f64>| {
        before.map_or_else(|| start_cost(m), |p| transit_m(free, p, m))
            + after.map_or_else(|| end_cost(m), |q| transit_m(free, m, q))
    };
    let mut best = (cost(current), current);
    let mut order: Vec<(f64, usize)> = mids.iter().enumerate().map(|(i, &m)| (lb(m), i)).collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    for &(l, i) in order.iter().take(REFINE_TRIALS) {
        if l >= best.0 - 1e-9 {
            break;
        }
        let c = cost(mids[i]);
        if c < best.0 - 1e-9 {
            best = (c, mids[i]);
        }
    }
    best.1
}
