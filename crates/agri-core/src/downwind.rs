//! The downwind-first share of a plan (issue #22): how much of the spray is flown with the
//! ground its drift lands on already sprayed, so that the aircraft never flies through its own
//! drift.
//!
//! The measure: every spray line is sampled every half swath width; at each sample the ground
//! one swath width downwind (where the neighbouring swath lies and the drift lands first) is
//! looked up among the same aircraft's spray strips. The sample counts as downwind-first when
//! that ground is sprayed by a line flown before this one or by this one, or by none of the
//! aircraft's lines (outside the field, a no-spray zone, another aircraft's share); it does not
//! when a later line sprays it. The share is the counted samples' length over the spray length.
//! A lookup grid of the strips (cells of two swath widths) keeps it linear in the spray length.

use crate::geom::{closest_on_segment, dist};
use crate::path::{Plan, SegmentKind};
use geo::Coord;
use std::collections::HashMap;

/// The share of `plan`'s spray length flown downwind first, %, for the wind blowing towards the
/// unit vector `downwind` (local metres); `None` when the plan sprays nothing.
pub fn downwind_first_pct(plan: &Plan, downwind: Coord<f64>) -> Option<f64> {
    let w = plan.width_m;
    if !(w.is_finite() && w > 0.0) {
        return None;
    }
    let cell = 2.0 * w;
    let key = |c: Coord<f64>| ((c.x / cell).floor() as i64, (c.y / cell).floor() as i64);
    let mut vehicles: Vec<u32> = plan.segments.iter().map(|s| s.vehicle).collect();
    vehicles.sort_unstable();
    vehicles.dedup();
    let (mut ok, mut all) = (0.0, 0.0);
    for v in vehicles {
        // This aircraft's spray pieces in flight order: (line index, a, b).
        let mut pieces: Vec<(usize, Coord<f64>, Coord<f64>)> = Vec::new();
        let lines = plan.segments.iter().filter(|s| s.vehicle == v && s.kind == SegmentKind::Spray);
        for (i, s) in lines.enumerate() {
            pieces.extend(s.points.windows(2).map(|p| (i, p[0], p[1])));
        }
        let mut grid: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
        for (k, &(_, a, b)) in pieces.iter().enumerate() {
            let (lo, hi) =
                (key(Coord { x: a.x.min(b.x), y: a.y.min(b.y) }), key(Coord { x: a.x.max(b.x), y: a.y.max(b.y) }));
            // A degenerate or huge piece is sampled but not indexed beyond a bounded box.
            if (hi.0 - lo.0 + 1).saturating_mul(hi.1 - lo.1 + 1) > 1_000_000 {
                continue;
            }
            for gx in lo.0 - 1..=hi.0 + 1 {
                for gy in lo.1 - 1..=hi.1 + 1 {
                    grid.entry((gx, gy)).or_default().push(k);
                }
            }
        }
        let step = w / 2.0;
        for &(i, a, b) in &pieces {
            let len = dist(a, b);
            if !(len > 0.0 && len.is_finite()) {
                continue;
            }
            let n = (len / step).ceil().max(1.0) as usize;
            let each = len / n as f64;
            for k in 0..n {
                let t = (k as f64 + 0.5) / n as f64;
                let p = Coord { x: a.x + t * (b.x - a.x), y: a.y + t * (b.y - a.y) };
                let q = Coord { x: p.x + downwind.x * w, y: p.y + downwind.y * w };
                // The first line of this aircraft that sprays q (strictly inside its strip).
                let first = grid
                    .get(&key(q))
                    .into_iter()
                    .flatten()
                    .filter(|&&j| {
                        let (_, c, d) = pieces[j];
                        dist(q, closest_on_segment(q, c, d)) < 0.999 * w / 2.0
                    })
                    .map(|&j| pieces[j].0)
                    .min();
                all += each;
                if first.is_none_or(|j| j <= i) {
                    ok += each;
                }
            }
        }
    }
    (all > 0.0).then(|| 100.0 * ok / all)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path::Segment;

    fn plan_of(rows: &[f64]) -> Plan {
        // Rows along x, 5 m apart at the given heights, flown in the given order.
        let segments = rows
            .iter()
            .map(|&y| Segment {
                kind: SegmentKind::Spray,
                vehicle: 0,
                sortie: 0,
                points: vec![Coord { x: 0.0, y }, Coord { x: 100.0, y }],
                rate_l_ha: None,
            })
            .collect();
        Plan { width_m: 5.0, segments, ..Plan::default() }
    }

    #[test]
    fn rows_flown_upwind_are_all_downwind_first_and_downwind_none_but_the_last() {
        // The wind blows towards -y: fly from low y upwards.
        let down = Coord { x: 0.0, y: -1.0 };
        let up = plan_of(&[2.5, 7.5, 12.5, 17.5]);
        assert!((downwind_first_pct(&up, down).unwrap() - 100.0).abs() < 1e-9);
        // Flown the other way: the first three rows' drift lands on rows flown later.
        let against = plan_of(&[17.5, 12.5, 7.5, 2.5]);
        assert!((downwind_first_pct(&against, down).unwrap() - 25.0).abs() < 1e-9);
        // Nothing sprayed: no share.
        assert!(downwind_first_pct(&plan_of(&[]), down).is_none());
    }
}
