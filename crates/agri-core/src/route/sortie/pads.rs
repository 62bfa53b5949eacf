//! Refill pads of a fleet: where aircraft that share one refill point land and take off instead,
//! so that no aircraft waits for another's pad. Given the shared point P (`--refill=LON,LAT`,
//! else the shared home), the K pads stand in a line abreast facing the work: square to the line
//! from P to the mean point of the spray lines, centred one spacing behind P (C), so that the
//! flights out, which from a point at the field's corner all pass that corner, pass no standing
//! aircraft; through P and across the driving direction when P lies amid the work (C = P). They
//! stand at least `spacing` apart (twice the separation with its margin, so that two aircraft
//! leaving neighbouring pads at slightly converging headings stay apart), each out of every
//! obstacle's clearance:
//!
//! the candidate places along that line are its centre C, then C ± δ, C ± 2δ, … (δ = spacing / 8, the
//! nearer side first), and a candidate is taken when it is clear and at least `spacing` from
//! every pad taken before. Without obstacles that is a row centred on C: C, C + s, C − s,
//! C + 2s, …. The pads, in order along the line, go to the flying aircraft in the order of
//! their mean spray points along it, so that the flights out of neighbouring pads do not cross.
//! The sortie cut keeps the pads only where they are faster than the shared point itself
//! ([`super::cut_plan_with`]): on a small field that no aircraft refills, they are not.
//! Layout and scheduling: docs/fleet.md (sorties with several aircraft).

use crate::geom::SweepFrame;
use crate::path::{Plan, SegmentKind};
use crate::region::Part;
use geo::{Contains, Coord};
use std::collections::BTreeMap;

/// Candidate places per pad spacing along the line: a pad moved off by an obstacle's
/// clearance lands within an eighth of the spacing of the first free place.
const STEPS_PER_SPACING: f64 = 8.0;

/// Below this distance between the shared point and the mean spray point, m, the work lies all
/// around the point and the pads' line runs across the driving direction instead.
const MIN_AHEAD_M: f64 = 1.0;

/// Farthest a pad is looked for along the line, in pad spacings beyond the K of a plain row: past
/// that (obstacles fill the line) the remaining aircraft share P, kept apart by the holds.
const EXTRA_SPACINGS: f64 = 64.0;

/// Where a fleet's pads come from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum PadLayout {
    /// K pads laid out around one shared point (module docs).
    Around(Coord<f64>),
}

/// True when `p` lies out of every obstacle's clearance of every part (`keep_out`).
fn clear(parts: &[Part], p: Coord<f64>) -> bool {
    let pt = geo::Point::from(p);
    parts.iter().filter_map(|x| x.regions.as_ref()).all(|r| !r.keep_out.contains(&pt))
}

/// `k` pads around `centre` along the unit direction `across`, at least `spacing` apart and out
/// of every obstacle's clearance (module docs), in order along `across`. Fewer than `k` when
/// the line holds no more within its search range.
pub fn layout(parts: &[Part], centre: Coord<f64>, across: Coord<f64>, k: usize, spacing: f64) -> Vec<Coord<f64>> {
    let at = |t: f64| Coord { x: centre.x + t * across.x, y: centre.y + t * across.y };
    if k == 0 {
        return Vec::new();
    }
    if !spacing.is_finite() || spacing <= 0.0 {
        // Nothing to keep apart: every aircraft refills at the point itself.
        return vec![centre; k];
    }
    let step = spacing / STEPS_PER_SPACING;
    let reach = (k as f64 + EXTRA_SPACINGS) * spacing;
    let n_steps = (reach / step).ceil() as i64;
    let mut taken: Vec<f64> = Vec::with_capacity(k);
    // Spacing less a little: candidates are whole steps apart, so round-off must not refuse a
    // place exactly `spacing` from the last one.
    let apart = spacing * (1.0 - 1e-9);
    'search: for i in 0..=n_steps {
        for t in if i == 0 { vec![0.0] } else { vec![i as f64 * step, -(i as f64) * step] } {
            if taken.len() == k {
                break 'search;
            }
            if taken.iter().all(|&u| (u - t).abs() >= apart) && clear(parts, at(t)) {
                taken.push(t);
            }
        }
    }
    taken.sort_by(f64::total_cmp);
    taken.into_iter().map(at).collect()
}

/// The pad of each flying aircraft of `plan` (a fleet's path before the sortie cut): the
/// pads of [`layout`] around `pads`' point in a line abreast facing the work (module docs),
/// given to the aircraft in the order of their mean spray points along the line. Empty for fewer than two flying aircraft; an aircraft for which no pad was found
/// is left out (it refills at the shared point).
pub fn for_fleet(plan: &Plan, parts: &[Part], pads: PadLayout, spacing: f64) -> BTreeMap<u32, Coord<f64>> {
    let PadLayout::Around(centre) = pads;
    // Each flying aircraft's mean spray point, and that of all of them.
    let mut sums: BTreeMap<u32, (Coord<f64>, f64)> = BTreeMap::new();
    for s in plan.segments.iter().filter(|s| s.kind == SegmentKind::Spray) {
        let e = sums.entry(s.vehicle).or_insert((Coord { x: 0.0, y: 0.0 }, 0.0));
        for p in &s.points {
            e.0 = Coord { x: e.0.x + p.x, y: e.0.y + p.y };
            e.1 += 1.0;
        }
    }
    if sums.len() < 2 {
        return BTreeMap::new();
    }
    let means: Vec<(u32, Coord<f64>)> =
        sums.iter().map(|(v, (c, n))| (*v, Coord { x: c.x / n.max(1.0), y: c.y / n.max(1.0) })).collect();
    let all = sums
        .values()
        .fold((Coord { x: 0.0, y: 0.0 }, 0.0), |(a, m), (c, n)| (Coord { x: a.x + c.x, y: a.y + c.y }, m + n));
    let mean = Coord { x: all.0.x / all.1.max(1.0), y: all.0.y / all.1.max(1.0) };
    let (fx, fy) = (mean.x - centre.x, mean.y - centre.y);
    let l = fx.hypot(fy);
    let (across, centre) = if l >= MIN_AHEAD_M {
        // A line abreast facing the work, one spacing behind the point: the flights out of a
        // point at the field's corner all pass that corner, where no aircraft then stands.
        (Coord { x: -fy / l, y: fx / l }, Coord { x: centre.x - spacing * fx / l, y: centre.y - spacing * fy / l })
    } else {
        // The point amid the work: across the driving direction.
        let frame = SweepFrame::from_bearing(plan.angles_deg.first().copied().unwrap_or(0.0));
        let (o, a) = (frame.from_sweep(Coord { x: 0.0, y: 0.0 }), frame.from_sweep(Coord { x: 0.0, y: 1.0 }));
        (Coord { x: a.x - o.x, y: a.y - o.y }, centre)
    };
    let along = |c: Coord<f64>| (c.x - centre.x) * across.x + (c.y - centre.y) * across.y;
    let mut fliers: Vec<(u32, f64)> = means.into_iter().map(|(v, c)| (v, along(c))).collect();
    fliers.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
    // With too few places (obstacles fill the line) those found go to the first aircraft and
    // the rest refill at the shared point itself.
    let placed = layout(parts, centre, across, fliers.len(), spacing);
    fliers.iter().zip(placed).map(|(f, p)| (f.0, p)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::{Field, Obstacle, ObstacleShape};
    use geo::{polygon, MultiPolygon};
    use proptest::prelude::*;

    fn parts_of(obstacles: Vec<Obstacle>, clearance: f64) -> Vec<Part> {
        let f = Field {
            boundary: MultiPolygon::new(vec![
                polygon![(x: 0.0, y: 0.0), (x: 400.0, y: 0.0), (x: 400.0, y: 300.0), (x: 0.0, y: 300.0)],
            ]),
            obstacles,
            no_spray: vec![],
            sensitive: vec![],
        };
        crate::region::parts(&f, 5.0, clearance, true).unwrap()
    }

    fn circle(x: f64, y: f64, r: f64) -> Obstacle {
        Obstacle { shape: ObstacleShape::Circle { centre: Coord { x, y }, radius: r }, source: "test".into() }
    }

    #[test]
    fn without_obstacles_the_pads_are_a_row_centred_on_the_point() {
        let parts = parts_of(vec![], 2.0);
        let pads = layout(&parts, Coord { x: 100.0, y: 50.0 }, Coord { x: 0.0, y: 1.0 }, 3, 10.05);
        let ys: Vec<f64> = pads.iter().map(|p| p.y).collect();
        assert_eq!(pads.len(), 3);
        for (y, want) in ys.iter().zip([39.95, 50.0, 60.05]) {
            assert!((y - want).abs() < 1e-9, "{ys:?}");
        }
        assert!(pads.iter().all(|p| p.x == 100.0));
        assert_eq!(
            layout(&parts, Coord { x: 1.0, y: 2.0 }, Coord { x: 1.0, y: 0.0 }, 2, 0.0),
            vec![Coord { x: 1.0, y: 2.0 }; 2]
        );
    }

    #[test]
    fn a_pad_in_an_obstacles_clearance_moves_along_the_line() {
        // A tree 12 m north of the point, 3 m clearance: the plain row's pad at y + 10 would lie
        // within it.
        let parts = parts_of(vec![circle(100.0, 62.0, 1.0)], 3.0);
        let pads = layout(&parts, Coord { x: 100.0, y: 50.0 }, Coord { x: 0.0, y: 1.0 }, 3, 10.05);
        assert_eq!(pads.len(), 3);
        for p in &pads {
            assert!(clear(&parts, *p), "{pads:?}");
            assert!(crate::geom::dist(*p, Coord { x: 100.0, y: 62.0 }) >= 4.0 - 1e-9, "{pads:?}");
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(24))]

        /// Pads are out of every clearance and at least the spacing apart, whatever the obstacles.
        #[test]
        fn pads_are_clear_and_apart(
            k in 1usize..6,
            spacing in 1.0f64..30.0,
            cx in 20.0f64..380.0,
            cy in 20.0f64..280.0,
            angle in 0.0f64..std::f64::consts::PI,
            trees in proptest::collection::vec((0.0f64..400.0, 0.0f64..300.0, 0.5f64..8.0), 0..6),
        ) {
            let parts = parts_of(trees.iter().map(|&(x, y, r)| circle(x, y, r)).collect(), 2.0);
            let across = Coord { x: angle.cos(), y: angle.sin() };
            let pads = layout(&parts, Coord { x: cx, y: cy }, across, k, spacing);
            prop_assert!(pads.len() <= k);
            for (i, p) in pads.iter().enumerate() {
                prop_assert!(clear(&parts, *p));
                for q in &pads[i + 1..] {
                    prop_assert!(crate::geom::dist(*p, *q) >= spacing * (1.0 - 1e-6), "{pads:?}");
                }
            }
        }
    }
}
