//! The field side of the checker: the sprayable area, the obstacles with their crossing cores, and
//! the field's outer boundary widened by the boundary tolerance.
//!
//! Everything here is built from the [`Field`] alone, with polygon boolean operations (i_overlay
//! through geo's [`BooleanOps`]); nothing comes from the planner.

use super::strips::orient_all;
use crate::error::{AgriError, Result};
use crate::field::{Field, ObstacleShape};
use geo::algorithm::buffer::{BufferStyle, LineJoin};
use geo::{
    unary_union, Area, BooleanOps, BoundingRect, Buffer, Coord, Intersects, Line, LineString, MultiPolygon, Polygon,
    Rect,
};
use rstar::primitives::{GeomWithData, Rectangle};
use rstar::{RTree, AABB};

/// Vertices of the polygon standing for a Circle obstacle, on the circle. 64 is what shapely's
/// `Point.buffer(r)` makes by default (16 segments a quarter turn), i.e. what the reference checker
/// uses: the areas agree (the 64-gon is 0.16 % smaller than the disc).
pub(crate) const CIRCLE_SEGMENTS: usize = 64;

/// Largest angle, radians, an arc segment of a round join may span: π/32 is shapely's default
/// (16 segments a quarter turn), so clearance inflation and strip joins match the reference.
pub(crate) const ROUND_JOIN_ANGLE: f64 = std::f64::consts::PI / 32.0;

/// Largest coordinate magnitude accepted, local metres (10,000 km). Beyond it the input is not a
/// field in a local frame, and the overlay's integer grid (sized to the data's bounding box)
/// would lose the centimetre precision the figures need.
pub(crate) const MAX_COORD_M: f64 = 1e7;

/// One obstacle as the checker sees it.
#[derive(Debug, Clone)]
pub(crate) struct CheckObstacle {
    /// Where it came from (the field's `source`, or `field part i ring j` for a hole).
    pub source: String,
    /// Its exact shape, for distances.
    pub shape: ObstacleShape,
    /// Its bounding box (of the exact shape).
    pub bbox: Rect<f64>,
    /// The part a path may not enter: the obstacle inflated by the clearance, then shrunk by the
    /// obstacle tolerance. Used to name the obstacles a crossing line enters.
    pub core: Vec<(Polygon<f64>, Rect<f64>)>,
}

/// The field side of the check.
#[derive(Debug, Clone)]
pub(crate) struct Region {
    /// Sprayable area: field − obstacles − no-spray zones.
    pub allowed: MultiPolygon<f64>,
    /// Its area, m².
    pub allowed_area: f64,
    /// The union of the field parts' exterior rings widened by the boundary tolerance (what a path may not leave).
    pub field_tol: MultiPolygon<f64>,
    /// The edges of `field_tol`, to find the lines that cross its boundary.
    pub field_tol_edges: EdgeIndex,
    /// Bounding box of `field_tol` (None when the field is empty).
    pub field_tol_bbox: Option<Rect<f64>>,
    /// The obstacles.
    pub obs: Obstacles,
}

/// The obstacles as the checker sees them: all that the obstacle crossings need, so that a
/// caller after the crossings alone ([`super::run::crossings`]) builds no more of the region.
#[derive(Debug, Clone)]
pub(crate) struct Obstacles {
    /// Their union.
    pub union: MultiPolygon<f64>,
    /// The crossing core of the union, polygon by polygon with bounding boxes: a line entering
    /// it counts as an obstacle crossing (the reference's definition).
    pub core: Vec<(Polygon<f64>, Rect<f64>)>,
    /// The obstacles one by one.
    pub list: Vec<CheckObstacle>,
}

/// Checks that a ring's coordinates are finite and within [`MAX_COORD_M`].
pub(crate) fn check_ring(ring: &LineString<f64>, location: &str) -> Result<()> {
    for (i, c) in ring.0.iter().enumerate() {
        if !coord_ok(*c) {
            return Err(AgriError::field(
                format!("coordinate ({}, {}) is not finite or beyond {MAX_COORD_M} m", c.x, c.y),
                format!("{location}, vertex {i}"),
            ));
        }
    }
    Ok(())
}

/// True for a finite coordinate within [`MAX_COORD_M`].
pub(crate) fn coord_ok(c: Coord<f64>) -> bool {
    c.x.is_finite() && c.y.is_finite() && c.x.abs() <= MAX_COORD_M && c.y.abs() <= MAX_COORD_M
}

/// The polygon standing for a circle: [`CIRCLE_SEGMENTS`] vertices on it, counter-clockwise.
pub(crate) fn circle_polygon(centre: Coord<f64>, radius: f64) -> Polygon<f64> {
    let n = CIRCLE_SEGMENTS;
    let coords: Vec<Coord<f64>> = (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            Coord { x: centre.x + radius * a.cos(), y: centre.y + radius * a.sin() }
        })
        .collect();
    // Polygon::new closes the ring.
    Polygon::new(LineString::new(coords), vec![])
}

/// Buffers `mp` by `d` (positive out, negative in) with round joins; `d == 0` returns it as is.
pub(crate) fn offset(mp: &MultiPolygon<f64>, d: f64) -> MultiPolygon<f64> {
    if d == 0.0 || mp.0.is_empty() {
        return mp.clone();
    }
    let style = BufferStyle::new(d).line_join(LineJoin::Round(ROUND_JOIN_ANGLE));
    orient_all(mp.buffer_with_style(style))
}

/// The crossing core of `mp`: inflated by `clearance`, then shrunk by `tol` (as the reference does).
fn crossing_core(mp: &MultiPolygon<f64>, clearance: f64, tol: f64) -> Vec<(Polygon<f64>, Rect<f64>)> {
    with_bboxes(offset(&offset(mp, clearance), -tol))
}

/// Pairs each polygon with its bounding box (polygons without one are dropped: they are empty).
pub(crate) fn with_bboxes(mp: MultiPolygon<f64>) -> Vec<(Polygon<f64>, Rect<f64>)> {
    mp.0.into_iter().filter_map(|p| p.bounding_rect().map(|r| (p, r))).collect()
}

/// Orients `p` (exterior counter-clockwise, holes clockwise) as a one-polygon MultiPolygon.
fn oriented(p: Polygon<f64>) -> MultiPolygon<f64> {
    orient_all(MultiPolygon(vec![p]))
}

impl Region {
    /// Builds the region of `field` for the given clearance and tolerances (already validated).
    pub(crate) fn build(field: &Field, clearance: f64, tol_obstacle: f64, tol_boundary: f64) -> Result<Self> {
        let mut parts = Vec::new();
        for (i, part) in field.boundary.0.iter().enumerate() {
            check_ring(part.exterior(), &format!("field part {i}, exterior ring"))?;
            parts.push(Polygon::new(part.exterior().clone(), vec![]));
            for (j, ring) in part.interiors().iter().enumerate() {
                check_ring(ring, &format!("field part {i} ring {}", j + 1))?;
            }
        }
        let obs = Obstacles::build(field, clearance, tol_obstacle)?;
        let mut no_spray = Vec::new();
        for (i, p) in field.no_spray.iter().enumerate() {
            check_ring(p.exterior(), &format!("no-spray zone {i}, exterior ring"))?;
            for (j, ring) in p.interiors().iter().enumerate() {
                check_ring(ring, &format!("no-spray zone {i}, ring {}", j + 1))?;
            }
            no_spray.push(oriented(p.clone()));
        }

        let parts: Vec<MultiPolygon<f64>> = parts.into_iter().map(oriented).collect();
        let field_outer = unary_union(&parts);

        let no_spray_union = unary_union(&no_spray);

        let mut allowed = field_outer.clone();
        if !obs.union.0.is_empty() {
            allowed = allowed.difference(&obs.union);
        }
        if !no_spray_union.0.is_empty() {
            allowed = allowed.difference(&no_spray_union);
        }
        let allowed = orient_all(allowed);
        let allowed_area = allowed.unsigned_area();
        let field_tol = offset(&field_outer, tol_boundary);
        let field_tol_bbox = field_tol.bounding_rect();
        let field_tol_edges = EdgeIndex::new(&field_tol);
        Ok(Region { allowed, allowed_area, field_tol, field_tol_edges, field_tol_bbox, obs })
    }
}

impl Obstacles {
    /// The obstacles of `field` (its holes, then its obstacles) for the given clearance and
    /// obstacle tolerance (already validated).
    pub(crate) fn build(field: &Field, clearance: f64, tol_obstacle: f64) -> Result<Self> {
        let mut obstacles = Vec::new();
        for (i, part) in field.boundary.0.iter().enumerate() {
            // The model moves holes to `obstacles`; any left here are obstacles too.
            for (j, ring) in part.interiors().iter().enumerate() {
                let source = format!("field part {i} ring {}", j + 1);
                check_ring(ring, &source)?;
                obstacles.push((source, ObstacleShape::Polygon(Polygon::new(ring.clone(), vec![]))));
            }
        }
        for o in &field.obstacles {
            match &o.shape {
                ObstacleShape::Polygon(p) => {
                    check_ring(p.exterior(), &format!("obstacle {}", o.source))?;
                    // Only the exterior ring counts (see `ObstacleShape::Polygon`).
                    obstacles
                        .push((o.source.clone(), ObstacleShape::Polygon(Polygon::new(p.exterior().clone(), vec![]))));
                }
                ObstacleShape::Circle { centre, radius } => {
                    if !coord_ok(*centre) || !radius.is_finite() || *radius <= 0.0 || *radius > MAX_COORD_M {
                        return Err(AgriError::field(
                            format!(
                                "circle centre ({}, {}) radius {radius}: need a finite centre and a positive radius",
                                centre.x, centre.y
                            ),
                            format!("obstacle {}", o.source),
                        ));
                    }
                    obstacles.push((o.source.clone(), o.shape.clone()));
                }
            }
        }
        let mut checked = Vec::with_capacity(obstacles.len());
        let mut obstacle_polys = Vec::with_capacity(obstacles.len());
        for (source, shape) in obstacles {
            let poly = match &shape {
                ObstacleShape::Polygon(p) => p.clone(),
                ObstacleShape::Circle { centre, radius } => circle_polygon(*centre, *radius),
            };
            let mp = oriented(poly);
            let Some(bbox) = (match &shape {
                ObstacleShape::Polygon(p) => p.bounding_rect(),
                ObstacleShape::Circle { centre, radius } => Some(Rect::new(
                    Coord { x: centre.x - radius, y: centre.y - radius },
                    Coord { x: centre.x + radius, y: centre.y + radius },
                )),
            }) else {
                continue; // an empty ring: nothing to avoid
            };
            let core = crossing_core(&mp, clearance, tol_obstacle);
            checked.push(CheckObstacle { source, shape, bbox, core });
            obstacle_polys.push(mp);
        }
        let union = unary_union(&obstacle_polys);
        let core = crossing_core(&union, clearance, tol_obstacle);
        Ok(Obstacles { union, core, list: checked })
    }
}

/// An R-tree of the edges of a polygon's rings: which lines touch the boundary, in about
/// O(log n) a segment instead of O(n).
#[derive(Debug, Clone)]
pub(crate) struct EdgeIndex {
    /// Each edge with its bounding box.
    tree: RTree<GeomWithData<Rectangle<[f64; 2]>, Line<f64>>>,
}

impl EdgeIndex {
    /// Indexes the edges of every ring of `mp`.
    pub(crate) fn new(mp: &MultiPolygon<f64>) -> Self {
        let edges =
            mp.0.iter()
                .flat_map(|p| std::iter::once(p.exterior()).chain(p.interiors()))
                .flat_map(|ring| ring.lines())
                .map(|l| {
                    let r = Rectangle::from_corners([l.start.x, l.start.y], [l.end.x, l.end.y]);
                    GeomWithData::new(r, l)
                })
                .collect();
        EdgeIndex { tree: RTree::bulk_load(edges) }
    }

    /// True when a segment of `ls` meets (crosses or touches) an edge: decided with geo's robust
    /// segment intersection (orientation predicates).
    pub(crate) fn touches(&self, ls: &LineString<f64>) -> bool {
        ls.lines().any(|seg| {
            let env = AABB::from_corners([seg.start.x, seg.start.y], [seg.end.x, seg.end.y]);
            self.tree.locate_in_envelope_intersecting(&env).any(|e| e.data.intersects(&seg))
        })
    }
}
