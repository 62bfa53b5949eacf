//! The regions a plan is built on, in local metres: what may be sprayed, what is swept by
//! swaths, and what the aircraft must keep out of.
//!
//! Obstacles are classified as in the paper: an obstacle whose smallest enclosing circle has a
//! radius of at most the spray width R is **type A** (too small to shape the decomposition: swaths
//! that meet it are split and the aircraft flies around it with nozzles off); any other obstacle
//! is **type B** (its boundary is part of the cell decomposition).

use crate::error::{AgriError, Result};
use crate::field::{Field, ObstacleShape};
use crate::geom::ARC_ANGLE_RAD;
use geo::algorithm::buffer::{BufferStyle, LineJoin};
use geo::{Area, BooleanOps, Buffer, ConvexHull, Coord, LineString, MultiPolygon, Polygon};

/// The planning error of a field part that obstacles and no-spray zones cover wholly: the
/// pipeline says it instead of blaming the spray width when no part has anything to spray.
pub(crate) const NOTHING_SPRAYABLE: &str = "nothing is sprayable: obstacles and no-spray zones cover the field";

/// Vertices of the polygon that stands for a circular obstacle.
const CIRCLE_VERTICES: usize = 32;

/// A small (type A) obstacle.
#[derive(Debug, Clone, PartialEq)]
pub struct SmallObstacle {
    /// Its outline (a circumscribed polygon for a circle obstacle).
    pub polygon: Polygon<f64>,
    /// Centre of its smallest enclosing circle.
    pub centre: Coord<f64>,
    /// Radius of its smallest enclosing circle, m.
    pub radius: f64,
}

/// The regions derived from a field for a given spray width and clearance.
#[derive(Debug, Clone)]
pub struct Regions {
    /// The field's exterior polygons (holes removed: they are obstacles).
    pub outer: MultiPolygon<f64>,
    /// Field minus every obstacle and no-spray zone: what should be sprayed.
    pub sprayable: MultiPolygon<f64>,
    /// Field minus type B obstacles (grown so that spray lines keep the clearance) and no-spray
    /// zones: the region headland passes and swaths are laid out in. Type A obstacles are inside it.
    pub sweepable: MultiPolygon<f64>,
    /// Every obstacle grown by the clearance: the aircraft never enters it.
    pub keep_out: MultiPolygon<f64>,
    /// Type A obstacles.
    pub type_a: Vec<SmallObstacle>,
    /// Type B obstacles, as polygons.
    pub type_b: Vec<Polygon<f64>>,
}

/// One part of the field (one exterior ring of its boundary, with every obstacle and no-spray
/// zone) and its regions, built once and read by every stage that needs them.
pub struct Part {
    /// The part alone, with all the field's obstacles and no-spray zones.
    pub field: Field,
    /// Its regions; `None` where obstacles and no-spray zones cover it wholly.
    pub regions: Option<Regions>,
}

/// Splits `field` into its parts and builds each part's regions ([`build`]) for spray width
/// `width` and `clearance`.
pub fn parts(field: &Field, width: f64, clearance: f64) -> Result<Vec<Part>> {
    field
        .boundary
        .0
        .iter()
        .map(|poly| {
            let sub = Field {
                boundary: MultiPolygon::new(vec![poly.clone()]),
                obstacles: field.obstacles.clone(),
                no_spray: field.no_spray.clone(),
            };
            let regions = match build(&sub, width, clearance) {
                Ok(r) => Some(r),
                Err(AgriError::Planning(m)) if m == NOTHING_SPRAYABLE => None,
                Err(e) => return Err(e),
            };
            Ok(Part { field: sub, regions })
        })
        .collect()
}

/// Round-join offset of a multipolygon by `d` (negative shrinks).
pub fn offset(mp: &MultiPolygon<f64>, d: f64) -> MultiPolygon<f64> {
    if d == 0.0 || mp.0.is_empty() {
        return mp.clone();
    }
    mp.buffer_with_style(BufferStyle::new(d).line_join(LineJoin::Round(ARC_ANGLE_RAD)))
}

/// A polygon circumscribing the circle (centre, radius): contains the true disc.
pub fn circle_polygon(centre: Coord<f64>, radius: f64) -> Polygon<f64> {
    let n = CIRCLE_VERTICES;
    let r = radius / (std::f64::consts::PI / n as f64).cos();
    let pts: Vec<Coord<f64>> = (0..n)
        .map(|i| {
            let a = 2.0 * std::f64::consts::PI * (i as f64 + 0.5) / n as f64;
            Coord { x: centre.x + r * a.cos(), y: centre.y + r * a.sin() }
        })
        .collect();
    Polygon::new(LineString::from(pts), vec![])
}

/// Smallest enclosing circle of a point set (Welzl's algorithm, iterative form), as
/// (centre, radius). Deterministic: points are taken in the order given.
pub fn enclosing_circle(pts: &[Coord<f64>]) -> Option<(Coord<f64>, f64)> {
    let first = *pts.first()?;
    let mut c = first;
    let mut r = 0.0f64;
    // Relative slack so that points on the circle count as inside despite round-off.
    let inside = |c: Coord<f64>, r: f64, p: Coord<f64>| (p.x - c.x).hypot(p.y - c.y) <= r * (1.0 + 1e-12) + 1e-12;
    for i in 0..pts.len() {
        if inside(c, r, pts[i]) {
            continue;
        }
        c = pts[i];
        r = 0.0;
        for j in 0..i {
            if inside(c, r, pts[j]) {
                continue;
            }
            c = Coord { x: (pts[i].x + pts[j].x) / 2.0, y: (pts[i].y + pts[j].y) / 2.0 };
            r = (pts[i].x - c.x).hypot(pts[i].y - c.y);
            for k in 0..j {
                if inside(c, r, pts[k]) {
                    continue;
                }
                if let Some((cc, rr)) = circumcircle(pts[i], pts[j], pts[k]) {
                    c = cc;
                    r = rr;
                }
            }
        }
    }
    Some((c, r))
}

fn circumcircle(a: Coord<f64>, b: Coord<f64>, c: Coord<f64>) -> Option<(Coord<f64>, f64)> {
    let d = 2.0 * (a.x * (b.y - c.y) + b.x * (c.y - a.y) + c.x * (a.y - b.y));
    if d == 0.0 || !d.is_finite() {
        return None;
    }
    let a2 = a.x * a.x + a.y * a.y;
    let b2 = b.x * b.x + b.y * b.y;
    let c2 = c.x * c.x + c.y * c.y;
    let ux = (a2 * (b.y - c.y) + b2 * (c.y - a.y) + c2 * (a.y - b.y)) / d;
    let uy = (a2 * (c.x - b.x) + b2 * (a.x - c.x) + c2 * (b.x - a.x)) / d;
    let centre = Coord { x: ux, y: uy };
    Some((centre, (a.x - ux).hypot(a.y - uy)))
}

/// Builds the regions of `field` for spray width `width` and clearance `clearance`.
pub fn build(field: &Field, width: f64, clearance: f64) -> Result<Regions> {
    let outer = MultiPolygon::new(field.boundary.0.iter().map(crate::geom::exterior_only).collect());
    let mut type_a = Vec::new();
    let mut type_b = Vec::new();
    for o in &field.obstacles {
        match &o.shape {
            ObstacleShape::Circle { centre, radius } => {
                let poly = circle_polygon(*centre, *radius);
                if *radius <= width {
                    type_a.push(SmallObstacle { polygon: poly, centre: *centre, radius: *radius });
                } else {
                    type_b.push(poly);
                }
            }
            ObstacleShape::Polygon(p) => {
                let p = crate::geom::exterior_only(p);
                let hull = p.convex_hull();
                let pts: Vec<Coord<f64>> = hull.exterior().0.clone();
                match enclosing_circle(&pts) {
                    Some((c, r)) if r <= width => type_a.push(SmallObstacle { polygon: p, centre: c, radius: r }),
                    _ => type_b.push(p),
                }
            }
        }
    }
    let all_obst: MultiPolygon<f64> =
        union_all(type_b.iter().chain(type_a.iter().map(|a| &a.polygon)).cloned().collect());
    let no_spray = union_all(field.no_spray.clone());
    let sprayable = outer.difference(&all_obst).difference(&no_spray);
    if sprayable.unsigned_area() <= 0.0 {
        return Err(AgriError::Planning(NOTHING_SPRAYABLE.into()));
    }
    let b_obst = union_all(type_b.clone());
    // Spray lines run R/2 inside the sweepable region; where the clearance exceeds R/2 the type B
    // obstacles are grown by the difference, so spray lines keep the clearance too.
    let b_grown = offset(&b_obst, (clearance - width / 2.0).max(0.0));
    let sweepable = outer.difference(&b_grown).difference(&no_spray);
    let keep_out = offset(&all_obst, clearance);
    Ok(Regions { outer, sprayable, sweepable, keep_out, type_a, type_b })
}

/// Union of polygons (empty input gives an empty multipolygon).
pub fn union_all(polys: Vec<Polygon<f64>>) -> MultiPolygon<f64> {
    if polys.is_empty() {
        return MultiPolygon::new(vec![]);
    }
    geo::unary_union(polys.iter())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn enclosing_circle_of_square_and_triangle() {
        let sq =
            [Coord { x: 0.0, y: 0.0 }, Coord { x: 2.0, y: 0.0 }, Coord { x: 2.0, y: 2.0 }, Coord { x: 0.0, y: 2.0 }];
        let (c, r) = enclosing_circle(&sq).unwrap();
        assert!((c.x - 1.0).abs() < 1e-9 && (c.y - 1.0).abs() < 1e-9);
        assert!((r - 2f64.sqrt()).abs() < 1e-9);
        // Obtuse triangle: the circle has the long side as diameter.
        let tri = [Coord { x: 0.0, y: 0.0 }, Coord { x: 10.0, y: 0.0 }, Coord { x: 5.0, y: 1.0 }];
        let (c, r) = enclosing_circle(&tri).unwrap();
        assert!((c.x - 5.0).abs() < 1e-9 && c.y.abs() < 1e-9 && (r - 5.0).abs() < 1e-9);
    }

    #[test]
    fn circle_polygon_contains_disc() {
        let p = circle_polygon(Coord { x: 0.0, y: 0.0 }, 1.0);
        assert!(p.unsigned_area() >= std::f64::consts::PI);
    }
}
