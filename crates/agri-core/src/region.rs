//! The regions a plan is built on, in local metres: what may be sprayed, what is swept by
//! swaths, and what the aircraft must keep out of.
//!
//! Each obstacle is treated by what it costs. Flown round as **type A** (the swaths that meet it
//! are split and the aircraft passes it with nozzles off) it leaves unsprayed, in every band of
//! rows it meets, the part of the band beside it: for a disc of radius r, averaged over where the
//! bands fall, 2rR more than its own area (a round pond of radius 4.5 m at R = 5 m: 45 m², up to
//! 56 m²); every obstacle is estimated by its smallest enclosing circle.
//! As **type B** its boundary is part of the cell decomposition and the headland passes ring it,
//! which sprays everything round it that a strip can reach, at the price of cells split round it
//! (more row ends and a transit). The rule ([`is_type_a`]): with headland passes, type A while
//! that loss is at most one square of the spray width, 2rR ≤ R², i.e. r ≤ R/2; without them no
//! ring recovers anything and the paper's rule stays, r ≤ R. Points with a radius (poles, trees)
//! follow the same rule.
//!
//! The limit this approaches: a plan's spray lines keep the clearance c from every obstacle and
//! its strips (width R, flat ends, round joins) stay inside the sprayable region S, so a sprayed
//! point lies in a disc of radius R/2 inside S' = S minus the obstacles grown by max(0, c − R/2),
//! except within R/2 of a line's flat end. The checker's coverage is therefore bounded by the
//! share of S that S' opened by a disc of radius R/2 (shrunk by R/2, grown by R/2) covers, plus
//! the corners flat ends reach (at most (1 − π/4)R²/4 each).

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

/// Splits `field` into its parts and builds each part's regions ([`build_for`]) for spray width
/// `width` and `clearance`, with headland rings round type B obstacles (`rings`) or without.
pub fn parts(field: &Field, width: f64, clearance: f64, rings: bool) -> Result<Vec<Part>> {
    field
        .boundary
        .0
        .iter()
        .map(|poly| {
            let sub = Field {
                boundary: MultiPolygon::new(vec![poly.clone()]),
                obstacles: field.obstacles.clone(),
                no_spray: field.no_spray.clone(),
                // The sensitive areas' zones are among the no-spray zones already (plan.rs).
                sensitive: vec![],
            };
            let regions = match build_for(&sub, width, clearance, rings) {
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

/// Whether an obstacle whose smallest enclosing circle has radius `radius` is type A at spray
/// width `width`: with headland passes (`rings`), when the area flying round it leaves unsprayed,
/// at most [`type_a_loss_m2`], is no more than `width`²; without them, when `radius` ≤ `width`
/// (the paper's rule).
pub fn is_type_a(radius: f64, width: f64, rings: bool) -> bool {
    if rings {
        type_a_loss_m2(radius, width) <= width * width
    } else {
        radius <= width
    }
}

/// The area a type A obstacle of enclosing radius `radius` leaves unsprayed beyond itself at
/// spray width `width`, m², averaged over where the bands of rows fall: for a disc, 2 · `radius`
/// · `width` exactly (each band is blocked over the disc's longest chord in it, and over a
/// random band phase the sum of those chords times `width` exceeds the disc's area by `width`
/// times the chord's rise, 2 · `radius`, on either side of the centre taken together).
pub fn type_a_loss_m2(radius: f64, width: f64) -> f64 {
    2.0 * radius * width
}

/// Builds the regions of `field` for spray width `width` and clearance `clearance`, for a plan
/// with headland passes (obstacles classified by [`is_type_a`] with rings).
pub fn build(field: &Field, width: f64, clearance: f64) -> Result<Regions> {
    build_for(field, width, clearance, true)
}

/// [`build`], for a plan with headland passes (`rings`) or without: without, no ring sprays round
/// a type B obstacle and the obstacles are classified by the paper's rule.
pub fn build_for(field: &Field, width: f64, clearance: f64, rings: bool) -> Result<Regions> {
    let outer = MultiPolygon::new(field.boundary.0.iter().map(crate::geom::exterior_only).collect());
    let mut type_a = Vec::new();
    let mut type_b = Vec::new();
    for o in &field.obstacles {
        match &o.shape {
            ObstacleShape::Circle { centre, radius } => {
                let poly = circle_polygon(*centre, *radius);
                if is_type_a(*radius, width, rings) {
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
                    Some((c, r)) if is_type_a(r, width, rings) => {
                        type_a.push(SmallObstacle { polygon: p, centre: c, radius: r })
                    }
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

    /// The loss [`type_a_loss_m2`] states, against a direct sum: bands of height R at 4,000 phases,
    /// each blocked over the disc's longest chord in it, less the disc.
    #[test]
    fn type_a_loss_of_a_disc_is_its_diameter_times_the_width() {
        let w = 5.0;
        for r in [0.3, 1.0, 2.5, 4.5, 5.0] {
            let phases = 4000;
            let mut sum = 0.0;
            for i in 0..phases {
                let y0 = -r - w * i as f64 / phases as f64;
                let mut k = 0.0;
                while y0 + k * w < r {
                    let (lo, hi) = ((y0 + k * w).max(-r), (y0 + (k + 1.0) * w).min(r));
                    let y = if lo <= 0.0 && hi >= 0.0 { 0.0 } else { lo.abs().min(hi.abs()) };
                    sum += w * 2.0 * (r * r - y * y).max(0.0).sqrt();
                    k += 1.0;
                }
            }
            let mean = sum / phases as f64 - std::f64::consts::PI * r * r;
            let stated = type_a_loss_m2(r, w);
            assert!((mean - stated).abs() < 0.01 * stated, "r {r}: mean {mean}, stated {stated}");
        }
    }

    #[test]
    fn type_a_up_to_half_the_width_with_rings_else_up_to_the_width() {
        assert!(is_type_a(2.5, 5.0, true) && !is_type_a(2.51, 5.0, true));
        assert!(is_type_a(5.0, 5.0, false) && !is_type_a(5.01, 5.0, false));
    }

    #[test]
    fn circle_polygon_contains_disc() {
        let p = circle_polygon(Coord { x: 0.0, y: 0.0 }, 1.0);
        assert!(p.unsigned_area() >= std::f64::consts::PI);
    }
}
