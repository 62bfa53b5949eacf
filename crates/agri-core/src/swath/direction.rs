//! Choice of the driving direction: with the spray length fixed by the area, the direction sets the
//! number of rows and so of turns. The default cost, [`DirectionCost::Time`], is the estimated
//! mission time from the boundary's length projected across the direction, searched exactly over
//! every edge direction (and every degree); [`DirectionCost::Eq21`] is the paper's eq. (21) over
//! the exact decomposition at each candidate. Why the search is exact: docs/algorithm.md (driving
//! direction).

use crate::decomp::decompose;
use crate::geom::SweepFrame;
use geo::MultiPolygon;

/// Which cost chooses the driving direction.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum DirectionCost {
    /// Estimated mission time (spray plus turns); the default.
    #[default]
    Time,
    /// The paper's eq. (21): Σ over cells of the extents along and across the direction.
    Eq21,
}

/// Relative tolerance under which two costs tie (the lower bearing then wins, for determinism).
const TIE_REL: f64 = 1e-9;

/// Edge direction angles (math angle, radians, folded into [0, π)) with the folded edge vectors.
fn folded_edges(region: &MultiPolygon<f64>) -> Vec<(f64, f64, f64)> {
    let mut out = Vec::new();
    for (a, b) in crate::geom::ring_edges(region) {
        let (mut ex, mut ey) = (b.x - a.x, b.y - a.y);
        if !(ex.is_finite() && ey.is_finite()) || (ex == 0.0 && ey == 0.0) {
            continue;
        }
        let mut ang = ey.atan2(ex);
        if ang < 0.0 {
            ang += std::f64::consts::PI;
            ex = -ex;
            ey = -ey;
        }
        if ang >= std::f64::consts::PI {
            // atan2 gives exactly π for a westward edge: fold it like the others.
            ang -= std::f64::consts::PI;
            ex = -ex;
            ey = -ey;
        }
        out.push((ang, ex, ey));
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// Bearing (degrees clockwise from north, in [0, 180)) of a math angle (radians from east).
fn bearing_of(theta: f64) -> f64 {
    (90.0 - theta.to_degrees()).rem_euclid(180.0)
}

/// Math angle (radians, in [0, π)) of a bearing.
fn theta_of(bearing: f64) -> f64 {
    (90.0 - bearing).rem_euclid(180.0).to_radians()
}

/// Candidate bearings: every edge direction of `region` and every whole degree, sorted.
pub fn candidates(region: &MultiPolygon<f64>) -> Vec<f64> {
    candidates_of(&folded_edges(region))
}

/// The candidates of [`candidates`] and their costs under `cost` (see [`costs`]), with the
/// region's edges sorted by direction once for both.
///
/// # Errors
///
/// [`crate::AgriError::Stopped`] when the plan is cancelled or out of time between two
/// candidates ([`crate::control`]).
pub fn candidates_and_costs(
    region: &MultiPolygon<f64>,
    cost: DirectionCost,
    width: f64,
    turn_s: f64,
    spray_s: f64,
) -> crate::Result<(Vec<f64>, Vec<f64>)> {
    let edges = folded_edges(region);
    let bearings = candidates_of(&edges);
    let c = costs_of(region, &edges, &bearings, cost, width, turn_s, spray_s)?;
    Ok((bearings, c))
}

/// [`candidates_and_costs`] restricted to the bearings within `half_deg` of `centre_deg` (either
/// way along a direction, so modulo 180°): the crosswind window of [`crate::wind`]. The window's
/// centre and ends are candidates too, so it is never empty.
///
/// # Errors
///
/// As [`candidates_and_costs`].
pub fn candidates_and_costs_within(
    region: &MultiPolygon<f64>,
    cost: DirectionCost,
    width: f64,
    turn_s: f64,
    spray_s: f64,
    (centre_deg, half_deg): (f64, f64),
) -> crate::Result<(Vec<f64>, Vec<f64>)> {
    let edges = folded_edges(region);
    let off = |b: f64| {
        let d = (b - centre_deg).rem_euclid(180.0);
        d.min(180.0 - d)
    };
    let mut bearings = candidates_of(&edges);
    bearings.extend([centre_deg, centre_deg - half_deg, centre_deg + half_deg].map(|b| b.rem_euclid(180.0)));
    // The window's ends, computed, may land a rounding's width outside it: 1e-9° keeps them.
    bearings.retain(|&b| off(b) <= half_deg + 1e-9);
    bearings.sort_by(f64::total_cmp);
    bearings.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let c = costs_of(region, &edges, &bearings, cost, width, turn_s, spray_s)?;
    Ok((bearings, c))
}

/// The cost of each of `bearings` over `region` (its `edges` sorted by direction), as
/// [`candidates_and_costs`] computes them.
fn costs_of(
    region: &MultiPolygon<f64>,
    edges: &[(f64, f64, f64)],
    bearings: &[f64],
    cost: DirectionCost,
    width: f64,
    turn_s: f64,
    spray_s: f64,
) -> crate::Result<Vec<f64>> {
    match cost {
        DirectionCost::Time => Ok(time_costs(projected_lengths_of(edges, bearings), width, turn_s, spray_s)),
        DirectionCost::Eq21 => bearings
            .iter()
            .enumerate()
            .map(|(i, &b)| {
                crate::control::progress("direction", i as f64 / bearings.len() as f64)?;
                Ok(eq21_cost(region, b))
            })
            .collect(),
    }
}

fn candidates_of(edges: &[(f64, f64, f64)]) -> Vec<f64> {
    let mut c: Vec<f64> = edges.iter().map(|e| bearing_of(e.0)).collect();
    c.extend((0..180).map(f64::from));
    c.sort_by(f64::total_cmp);
    c.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    c
}

/// Σₑ |e × u| for every bearing in `bearings` (any order): the boundary length projected across
/// each direction, in one sweep over the sorted edge directions.
pub fn projected_lengths(region: &MultiPolygon<f64>, bearings: &[f64]) -> Vec<f64> {
    projected_lengths_of(&folded_edges(region), bearings)
}

/// [`projected_lengths`] over the edges of [`folded_edges`].
fn projected_lengths_of(edges: &[(f64, f64, f64)], bearings: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..bearings.len()).collect();
    let thetas: Vec<f64> = bearings.iter().map(|&b| theta_of(b)).collect();
    order.sort_by(|&i, &j| thetas[i].total_cmp(&thetas[j]));
    // A: edges whose direction is >= θ (cross positive), B: the others.
    let (mut ax, mut ay) = edges.iter().fold((0.0, 0.0), |(x, y), e| (x + e.1, y + e.2));
    let (mut bx, mut by) = (0.0, 0.0);
    let mut k = 0;
    let mut out = vec![0.0; bearings.len()];
    for i in order {
        let t = thetas[i];
        while k < edges.len() && edges[k].0 < t {
            ax -= edges[k].1;
            ay -= edges[k].2;
            bx += edges[k].1;
            by += edges[k].2;
            k += 1;
        }
        let (c, s) = (t.cos(), t.sin());
        // cross(u, e) = c*ey - s*ex; positive for edges in A, negative for B.
        out[i] = (c * (ay - by) - s * (ax - bx)).max(0.0);
    }
    out
}

/// The paper's eq. (21) at `bearing`: Σ over cells of (x extent + y extent) in the sweep frame.
pub fn eq21_cost(region: &MultiPolygon<f64>, bearing: f64) -> f64 {
    let frame = SweepFrame::from_bearing(bearing);
    decompose(&frame.mp_to_sweep(region))
        .iter()
        .map(|c| {
            let (x0, x1) = c.x_extent();
            (x1 - x0) + (c.y_max() - c.y_min())
        })
        .sum()
}

/// Costs of `bearings` under `cost`, with `turn_s` the time of one turn and `spray_s` a constant
/// offset (the spray time) for the time cost.
pub fn costs(
    region: &MultiPolygon<f64>,
    bearings: &[f64],
    cost: DirectionCost,
    width: f64,
    turn_s: f64,
    spray_s: f64,
) -> Vec<f64> {
    match cost {
        DirectionCost::Time => time_costs(projected_lengths(region, bearings), width, turn_s, spray_s),
        DirectionCost::Eq21 => bearings.iter().map(|&b| eq21_cost(region, b)).collect(),
    }
}

/// The time cost of each projected length.
fn time_costs(projected: Vec<f64>, width: f64, turn_s: f64, spray_s: f64) -> Vec<f64> {
    projected.into_iter().map(|p| spray_s + turn_s * p / (2.0 * width)).collect()
}

/// The best bearing of `bearings` for the given costs: lowest cost, ties to the lowest bearing.
pub fn pick(bearings: &[f64], costs: &[f64]) -> Option<(f64, f64)> {
    let mut best: Option<(f64, f64)> = None;
    for (&b, &c) in bearings.iter().zip(costs) {
        if !c.is_finite() {
            continue;
        }
        match best {
            Some((_, bc)) if c >= bc - TIE_REL * bc.abs() => {}
            _ => best = Some((b, c)),
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use geo::{Coord, LineString, Polygon};

    fn rect(w: f64, h: f64) -> MultiPolygon<f64> {
        let pts = vec![(0.0, 0.0), (w, 0.0), (w, h), (0.0, h), (0.0, 0.0)];
        MultiPolygon::new(vec![Polygon::new(
            LineString::from(pts.into_iter().map(|(x, y)| Coord { x, y }).collect::<Vec<_>>()),
            vec![],
        )])
    }

    #[test]
    fn long_rectangle_is_swept_along_its_length() {
        // 100 m east-west by 10 m north-south: drive east-west (bearing 90).
        let r = rect(100.0, 10.0);
        let b = candidates(&r);
        let c = costs(&r, &b, DirectionCost::Time, 5.0, 10.0, 0.0);
        let (best, _) = pick(&b, &c).unwrap();
        assert!((best - 90.0).abs() < 1e-9, "{best}");
        let p = projected_lengths(&r, &[90.0, 0.0]);
        assert!((p[0] - 20.0).abs() < 1e-9 && (p[1] - 200.0).abs() < 1e-9, "{p:?}");
        let c21 = costs(&r, &b, DirectionCost::Eq21, 5.0, 10.0, 0.0);
        let (best21, _) = pick(&b, &c21).unwrap();
        assert!((best21 - 90.0).abs() < 1e-9 || (best21 - 0.0).abs() < 1e-9);
    }

    #[test]
    fn candidates_and_costs_are_the_two_calls() {
        let r = rect(100.0, 10.0);
        for cost in [DirectionCost::Time, DirectionCost::Eq21] {
            let b = candidates(&r);
            let c = costs(&r, &b, cost, 5.0, 10.0, 3.0);
            assert_eq!(candidates_and_costs(&r, cost, 5.0, 10.0, 3.0).unwrap(), (b, c));
        }
    }

    #[test]
    fn the_window_keeps_only_bearings_near_its_centre() {
        // 100 m east-west by 10 m: the best overall is 90, but a window of 20 around 0 gives 20.
        let r = rect(100.0, 10.0);
        let (b, c) = candidates_and_costs_within(&r, DirectionCost::Time, 5.0, 10.0, 0.0, (0.0, 20.0)).unwrap();
        assert!(b.iter().all(|&x| x <= 20.0 + 1e-9 || x >= 160.0 - 1e-9), "{b:?}");
        let (best, _) = pick(&b, &c).unwrap();
        assert!((best - 20.0).abs() < 1e-9 || (best - 160.0).abs() < 1e-9, "{best}");
        // A zero-width window is its centre alone.
        let (b, _) = candidates_and_costs_within(&r, DirectionCost::Time, 5.0, 10.0, 0.0, (33.3, 0.0)).unwrap();
        assert_eq!(b, vec![33.3]);
    }

    #[test]
    fn projected_length_matches_brute_force() {
        let pts = vec![(0.0, 0.0), (40.0, 5.0), (55.0, 30.0), (20.0, 50.0), (-10.0, 20.0), (0.0, 0.0)];
        let r = MultiPolygon::new(vec![Polygon::new(
            LineString::from(pts.into_iter().map(|(x, y)| Coord { x, y }).collect::<Vec<_>>()),
            vec![],
        )]);
        let bs: Vec<f64> = (0..180).map(|d| d as f64 + 0.37).collect();
        let fast = projected_lengths(&r, &bs);
        for (i, &b) in bs.iter().enumerate() {
            let t = theta_of(b);
            let brute: f64 =
                crate::geom::ring_edges(&r).map(|(a, c)| ((c.y - a.y) * t.cos() - (c.x - a.x) * t.sin()).abs()).sum();
            assert!((fast[i] - brute).abs() < 1e-6 * brute.max(1.0), "{b}: {} vs {brute}", fast[i]);
        }
    }
}
