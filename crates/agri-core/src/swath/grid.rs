//! The paper's grid point-based planner (section 3), as rows for the shared route stage.
//!
//! 1. Set points on a grid spaced R/Div (eqs. 1 to 3), rotated by the driving direction α (eqs.
//!    4 to 5), and shifted so that the grid's centre is the field's vertex mean (eqs. 6 to 7). The
//!    paper's grid spans twice the field's diameter; only the points inside the field's bounding
//!    box can pass the filter, so only those are made.
//! 2. Discriminant filtering (eqs. 8 to 11): a point is kept if, rotated into each edge's frame,
//!    it lies more than a margin inside every edge of a convex cell. The test is only right for
//!    convex cells, so the configuration space (the sweepable region shrunk by R/2, in which a
//!    strip centred on the point stays in the field) is first cut into convex trapezoids by the
//!    exact decomposition, and each point is tested against the trapezoid that holds its row.
//!    Type A obstacles use the opposite test (eqs. 16 to 19) on their convex hull with margin
//!    max(R/2, clearance): a point is dropped when it is within that margin of every edge.
//! 3. Waypoint selection (Table 1). The paper steps to the point at distance R/2 that changes
//!    direction least; read literally that re-sprays (rows R/2 apart) and leaves the step, the
//!    ties and the end of a row open. Choices made here, for full and non-overlapping coverage:
//!    the step along a row is the grid spacing R/Div (the least direction change is to go
//!    straight on), a row ends where the next grid point is filtered out, and the next row is the
//!    grid line R further on (every Div-th grid line; of the Div possible phases, the one that keeps
//!    the most points). Rows are then chained into cells and flown back and forth like the
//!    boustrophedon's, with the same turns and obstacle-free transits. Every kept grid point is a
//!    waypoint; spray lines are the runs of consecutive waypoints with nozzles on.

use super::rows::Row;
use crate::decomp::MonotoneCell;
use crate::region::SmallObstacle;
use geo::{ConvexHull, Coord};

/// Edges shorter than this are left out of a [`Discriminant`], m: [`crate::geom::SAME_POINT_M`]
/// (1 µm), far above the round-off of field coordinates (~1e-12 m) that makes such edges and
/// far below anything a sprayer resolves.
pub const DEGENERATE_EDGE_M: f64 = crate::geom::SAME_POINT_M;

/// The paper's discriminant for one convex, counter-clockwise polygon (eqs. 8 and 9): for each
/// edge i the angle θᵢ, kept as its sine and cosine so that testing a point is a few products.
#[derive(Debug, Clone)]
pub struct Discriminant {
    /// Per edge: its start point and (sin θᵢ, cos θᵢ).
    edges: Vec<(Coord<f64>, f64, f64)>,
}

impl Discriminant {
    /// The discriminant of the convex, counter-clockwise polygon `cell` (an open or closed ring).
    pub fn new(cell: &[Coord<f64>]) -> Self {
        let n = cell.len();
        let mut edges = Vec::with_capacity(n);
        for i in 0..n {
            let a = cell[i];
            let b = cell[(i + 1) % n];
            // An edge shorter than this has a direction that is rounding noise (a corner where
            // two chains meet can be split by an ulp): its angle could come out as 0 or π and
            // turn the whole polygon's test around. Skipping it is safe: the neighbouring edges
            // meet within this length of it, so the polygon they bound differs by less.
            if (b.x - a.x).hypot(b.y - a.y) < DEGENERATE_EDGE_M {
                continue;
            }
            // Eq. (8): the edge's angle to the x axis.
            let theta = (b.y - a.y).atan2(b.x - a.x);
            edges.push((a, theta.sin(), theta.cos()));
        }
        Discriminant { edges }
    }

    /// Each point rotated by −θᵢ into the frame of edge i (eq. 9): its y there is its signed
    /// distance to the left of the edge.
    fn rotated_ys(&self, p: Coord<f64>) -> impl Iterator<Item = f64> + '_ {
        self.edges.iter().map(move |&(a, s, c)| -s * (p.x - a.x) + c * (p.y - a.y))
    }

    /// Eq. (10): kept if the point lies more than `margin` inside every edge.
    pub fn keeps(&self, p: Coord<f64>, margin: f64) -> bool {
        self.edges.len() >= 3 && self.rotated_ys(p).all(|y| y > margin)
    }

    /// Eqs. (16) to (19), the opposite test for an obstacle: true if the point lies within
    /// `margin` outside every edge, i.e. too close to (or inside) the obstacle.
    pub fn near_obstacle(&self, p: Coord<f64>, margin: f64) -> bool {
        self.edges.len() >= 3 && self.rotated_ys(p).all(|y| y > -margin)
    }
}

/// Keeps a point if it lies more than `margin` inside every edge of the convex, counter-clockwise
/// polygon `cell` (closed or open ring): the paper's discriminant (eqs. 8 to 10).
pub fn discriminant_keep(p: Coord<f64>, cell: &[Coord<f64>], margin: f64) -> bool {
    Discriminant::new(cell).keeps(p, margin)
}

/// Drops a point if it lies within `margin` of the convex, counter-clockwise polygon `obst`
/// (eqs. 16 to 19: within the margin outside every edge).
pub fn discriminant_in_obstacle(p: Coord<f64>, obst: &[Coord<f64>], margin: f64) -> bool {
    Discriminant::new(obst).near_obstacle(p, margin)
}

/// The trapezoid of a monotone cell at height y: the edges of its left and right chains that
/// span y, as a convex counter-clockwise quadrilateral.
fn trapezoid_at(cell: &MonotoneCell, y: f64) -> Option<[Coord<f64>; 4]> {
    let edge = |chain: &[Coord<f64>]| -> Option<(Coord<f64>, Coord<f64>)> {
        let i = chain.partition_point(|c| c.y < y);
        if i == 0 || i >= chain.len() {
            // y at the very bottom: take the first edge that has height.
            let j = chain.windows(2).position(|w| w[1].y > w[0].y && w[0].y <= y && y <= w[1].y)?;
            return Some((chain[j], chain[j + 1]));
        }
        Some((chain[i - 1], chain[i]))
    };
    let (l0, l1) = edge(&cell.left)?;
    let (r0, r1) = edge(&cell.right)?;
    // Counter-clockwise: bottom-left, bottom-right, top-right, top-left.
    Some([l0, r0, r1, l1])
}

/// Grid rows: the kept grid points of every Div-th grid line, as rows whose pieces are runs of
/// consecutive kept points. `config` is the configuration space's decomposition (sweep frame);
/// `centre` the field's vertex mean (sweep frame).
pub fn grid_rows(
    config: &[MonotoneCell],
    width: f64,
    div: u32,
    centre: Coord<f64>,
    type_a: &[SmallObstacle],
    clearance: f64,
) -> Vec<Row> {
    let div = div.max(1);
    let g = width / div as f64;
    let (ymin, ymax) =
        config.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), c| (lo.min(c.y_min()), hi.max(c.y_max())));
    if !(ymin.is_finite() && ymax > ymin) {
        return vec![];
    }
    let hulls: Vec<(Discriminant, &SmallObstacle)> = type_a
        .iter()
        .map(|a| {
            let mut h = a.polygon.convex_hull().exterior().0.clone();
            h.pop();
            (Discriminant::new(&h), a)
        })
        .collect();
    let margin_a = (width / 2.0).max(clearance);
    let j_lo = ((ymin - centre.y) / g).ceil() as i64;
    let j_hi = ((ymax - centre.y) / g).floor() as i64;
    let mut best: Option<(f64, Vec<Row>)> = None;
    for phase in 0..div as i64 {
        let mut rows = Vec::new();
        let mut kept_len = 0.0;
        let mut band = 0usize;
        let mut j = j_lo + (phase - j_lo).rem_euclid(div as i64);
        while j <= j_hi {
            let y = centre.y + j as f64 * g;
            let mut line_rows: Vec<Row> = Vec::new();
            for c in config {
                if y <= c.y_min() || y >= c.y_max() {
                    continue;
                }
                let Some(trap) = trapezoid_at(c, y) else { continue };
                let trap = Discriminant::new(&trap);
                let (x_lo, x_hi) = c.x_extent();
                let i_lo = ((x_lo - centre.x) / g).ceil() as i64;
                let i_hi = ((x_hi - centre.x) / g).floor() as i64;
                let mut pieces: Vec<(f64, f64)> = Vec::new();
                let mut run: Option<(f64, f64)> = None;
                for i in i_lo..=i_hi {
                    let p = Coord { x: centre.x + i as f64 * g, y };
                    let inside = trap.keeps(p, 0.0);
                    let blocked = inside
                        && hulls.iter().any(|(h, a)| {
                            (p.x - a.centre.x).abs() <= a.radius + margin_a + width && h.near_obstacle(p, margin_a)
                        });
                    if inside && !blocked {
                        run = Some(match run {
                            None => (p.x, p.x),
                            Some((s, _)) => (s, p.x),
                        });
                    } else if let Some(r) = run.take() {
                        pieces.push(r);
                    }
                }
                if let Some(r) = run {
                    pieces.push(r);
                }
                pieces.retain(|r| r.1 - r.0 >= super::rows::MIN_PIECE_M);
                if let (Some(f), Some(l)) = (pieces.first(), pieces.last()) {
                    kept_len += pieces.iter().map(|r| r.1 - r.0).sum::<f64>();
                    line_rows.push(Row { band, y, x0: f.0, x1: l.1, pieces, step: Some(g) });
                }
            }
            line_rows.sort_by(|a, b| a.x0.total_cmp(&b.x0));
            rows.extend(line_rows);
            band += 1;
            j += div as i64;
        }
        if best.as_ref().is_none_or(|b| kept_len > b.0) {
            best = Some((kept_len, rows));
        }
    }
    best.map(|b| b.1).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn discriminant_of_a_square() {
        let sq = [
            Coord { x: 0.0, y: 0.0 },
            Coord { x: 10.0, y: 0.0 },
            Coord { x: 10.0, y: 10.0 },
            Coord { x: 0.0, y: 10.0 },
        ];
        assert!(discriminant_keep(Coord { x: 5.0, y: 5.0 }, &sq, 2.5));
        assert!(!discriminant_keep(Coord { x: 2.0, y: 5.0 }, &sq, 2.5));
        assert!(discriminant_in_obstacle(Coord { x: -1.0, y: 5.0 }, &sq, 2.5));
        assert!(!discriminant_in_obstacle(Coord { x: -3.0, y: 5.0 }, &sq, 2.5));
    }
}
