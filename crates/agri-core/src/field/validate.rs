//! Validation of a field in local metres.
//!
//! Every ring must be simple (no crossing, no touching itself, no spike), have at least three
//! distinct vertices and a positive area; collinear vertices are fine. Between rings: a hole must
//! not lie wholly outside its field part, holes must not overlap each other, field parts must not
//! overlap each other (nor lie in another part's hole: holes are obstacles of the whole field),
//! and an obstacle or no-spray zone must not lie wholly outside the field.
//! Partly outside, or touching the boundary, is allowed (the planner clips). A hole that crosses
//! its exterior ring is invalid geometry but never dropped: its part inside the field is
//! excluded like any hole, and a [`HoleCrossing`] warning names it and where it crosses.
//!
//! Topology of single rings is decided exactly (`orient2d`); relations between rings are decided
//! with the tolerances [`OVERLAP_AREA_M2`] and [`TOUCH_DISTANCE_M`], so that the projection's
//! rounding of shared vertices cannot turn touching rings into overlapping or separate ones.

use geo::{Area, BooleanOps, Coord, Distance, Euclidean, LineString, Orientation, Point, Polygon};

use crate::error::{AgriError, Result};
use crate::field::model::{Field, ObstacleShape, SensitiveShape};
use crate::field::sweep::{find_self_intersection, lex_cmp, orient, Sweep};

/// Rings with an area of at most this are refused as zero-area: 1 mm² is far below any real
/// field, hole or zone, and what lies below it is the rounding of (nearly) collinear vertices.
pub const ZERO_AREA_M2: f64 = 1e-6;

/// Overlaps smaller than this count as none, for holes overlapping each other and field parts
/// overlapping each other. 0.01 m² (a 10 cm square) is far above the slivers that the projection's rounding of shared or T-junction
/// vertices leaves (about 1e-7 m² along a 1 km edge) and above the grid snapping of the polygon
/// overlay, yet far below anything a spraying drone can act on.
pub const OVERLAP_AREA_M2: f64 = 1e-2;

/// Rings (or a disc and a ring) closer than this count as touching, so a hole or zone that only
/// touches the field is not wholly outside it: 1 µm is far above the projection's rounding of a
/// shared vertex (about 1e-9 m) and far below any gap that is meant.
pub const TOUCH_DISTANCE_M: f64 = 1e-6;

/// A ring in local metres: open (no closing vertex), no consecutive duplicates.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Ring {
    /// The vertices.
    pub pts: Vec<Coord<f64>>,
    /// Where it comes from, e.g. `feature 0 (field), interior ring 2`.
    pub label: String,
    /// Index in the input ring of each vertex of `pts`, for messages.
    pub input_index: Vec<usize>,
}

impl Ring {
    /// A ring from open vertices whose input indices are their positions.
    #[cfg(test)]
    pub(crate) fn new(pts: Vec<Coord<f64>>, label: String) -> Self {
        let input_index = (0..pts.len()).collect();
        Ring { pts, label, input_index }
    }

    fn at_vertex(&self, i: usize) -> String {
        format!("{}, vertex {}", self.label, self.input_index.get(i).copied().unwrap_or(i))
    }

    fn input_vertex(&self, i: usize) -> usize {
        self.input_index.get(i).copied().unwrap_or(i)
    }

    /// Signed area (positive counter-clockwise), shoelace relative to the first vertex.
    pub(crate) fn signed_area(&self) -> f64 {
        signed_area(&self.pts)
    }

    /// The ring as a polygon without holes, counter-clockwise.
    pub(crate) fn polygon_ccw(&self) -> Polygon<f64> {
        let mut pts = self.pts.clone();
        if self.signed_area() < 0.0 {
            pts.reverse();
        }
        Polygon::new(LineString::from(pts), vec![])
    }

    fn bbox(&self) -> BBox {
        BBox::of(&self.pts)
    }
}

/// Signed area of an open ring (positive counter-clockwise).
pub(crate) fn signed_area(pts: &[Coord<f64>]) -> f64 {
    let Some(&o) = pts.first() else { return 0.0 };
    let n = pts.len();
    let mut twice = 0.0;
    for i in 1..n.saturating_sub(1) {
        let a = pts[i] - o;
        let b = pts[i + 1] - o;
        twice += a.x * b.y - a.y * b.x;
    }
    twice / 2.0
}

/// Removes consecutive repeated vertices of an open ring (including last == first), keeping
/// `index` in step.
pub(crate) fn remove_repeats<T: PartialEq + Copy>(pts: &mut Vec<T>, index: &mut Vec<usize>) {
    let mut out_p: Vec<T> = Vec::with_capacity(pts.len());
    let mut out_i = Vec::with_capacity(pts.len());
    for (k, &p) in pts.iter().enumerate() {
        if out_p.last() != Some(&p) {
            out_p.push(p);
            out_i.push(index.get(k).copied().unwrap_or(k));
        }
    }
    while out_p.len() > 1 && out_p.first() == out_p.last() {
        out_p.pop();
        out_i.pop();
    }
    *pts = out_p;
    *index = out_i;
}

/// One part of the field: its exterior and its holes.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Part {
    /// The outer ring.
    pub exterior: Ring,
    /// The holes (obstacles of the field).
    pub holes: Vec<Ring>,
}

/// What a zone is, for messages.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum ZoneKind {
    /// An obstacle feature.
    Obstacle,
    /// A no-spray zone.
    NoSpray,
}

impl ZoneKind {
    fn name(self) -> &'static str {
        match self {
            ZoneKind::Obstacle => "obstacle",
            ZoneKind::NoSpray => "no-spray zone",
        }
    }
}

/// An obstacle or no-spray zone.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Zone {
    /// A polygon (its exterior).
    Polygon(ZoneKind, Ring),
    /// A disc.
    Circle {
        /// Centre, local metres.
        centre: Coord<f64>,
        /// Radius, metres.
        radius: f64,
        /// Where it comes from.
        label: String,
    },
}

/// Everything to validate.
#[derive(Debug, Clone, PartialEq, Default)]
pub(crate) struct FieldRings {
    /// The field's parts.
    pub parts: Vec<Part>,
    /// Obstacle features and no-spray zones.
    pub zones: Vec<Zone>,
}

/// Validates a [`Field`] built in local metres (for example by a caller that did not read it
/// from GeoJSON): each ring simple with a positive area, boundary parts without holes and not
/// overlapping, obstacles and no-spray zones not wholly outside the field, circles with a finite
/// positive radius. Consecutive repeated vertices are ignored. Errors are
/// [`AgriError::InvalidField`] naming `boundary part k`, the obstacle's `source`, or
/// `no-spray zone k`.
pub fn validate_field(field: &Field) -> Result<()> {
    let mut rings = FieldRings::default();
    for (k, poly) in field.boundary.0.iter().enumerate() {
        let label = format!("boundary part {k}");
        if !poly.interiors().is_empty() {
            return Err(AgriError::field("boundary part has interior rings (holes belong in Field.obstacles)", label));
        }
        rings
            .parts
            .push(Part { exterior: ring_of(&poly.exterior().0, format!("{label}, exterior ring")), holes: vec![] });
    }
    for ob in &field.obstacles {
        match &ob.shape {
            ObstacleShape::Polygon(p) => {
                rings.zones.push(Zone::Polygon(ZoneKind::Obstacle, ring_of(&p.exterior().0, ob.source.clone())))
            }
            ObstacleShape::Circle { centre, radius } => {
                if !(centre.x.is_finite() && centre.y.is_finite()) {
                    return Err(AgriError::field("circle centre is NaN or infinite", ob.source.clone()));
                }
                check_radius(*radius, &ob.source)?;
                rings.zones.push(Zone::Circle { centre: *centre, radius: *radius, label: ob.source.clone() });
            }
        }
    }
    for (k, p) in field.no_spray.iter().enumerate() {
        rings.zones.push(Zone::Polygon(ZoneKind::NoSpray, ring_of(&p.exterior().0, format!("no-spray zone {k}"))));
    }
    // Sensitive areas: each shape on its own (they may lie outside the field).
    for s in &field.sensitive {
        if let Some(b) = s.buffer_m {
            check_buffer(b, &format!("{}, buffer_m", s.source))?;
        }
        match &s.shape {
            SensitiveShape::Polygon(p) => check_ring(&ring_of(&p.exterior().0, s.source.clone()))?,
            SensitiveShape::Line(l) => check_line(l, &s.source)?,
        }
    }
    // A Field built in code has no holes (they are obstacles there): no crossing to warn of.
    validate_rings(&rings).map(|_| ())
}

/// Refuses a sensitive area's buffer that is not finite, or outside 0 to
/// [`crate::sensitive::MAX_BUFFER_M`].
pub(crate) fn check_buffer(b: f64, location: &str) -> Result<()> {
    let max = crate::sensitive::MAX_BUFFER_M;
    if !(b.is_finite() && (0.0..=max).contains(&b)) {
        return Err(AgriError::field(format!("buffer_m must be 0 to {max} m (got {b})"), location));
    }
    Ok(())
}

/// Refuses a sensitive line with a coordinate that is not finite or beyond
/// [`crate::field::geojson_in::MAX_LOCAL_COORD_M`], or with fewer than 2 distinct points.
pub(crate) fn check_line(l: &LineString<f64>, location: &str) -> Result<()> {
    let max = crate::field::geojson_in::MAX_LOCAL_COORD_M;
    if let Some(i) =
        l.0.iter().position(|c| !(c.x.is_finite() && c.y.is_finite() && c.x.abs() <= max && c.y.abs() <= max))
    {
        return Err(AgriError::field(
            format!("coordinate is NaN, infinite or beyond {max:e} m"),
            format!("{location}, vertex {i}"),
        ));
    }
    if l.0.iter().all(|c| *c == l.0[0]) {
        return Err(AgriError::field("a line needs at least 2 distinct points", location));
    }
    Ok(())
}

/// Refuses a radius that is not finite and positive, or beyond the largest coordinate
/// ([`crate::field::geojson_in::MAX_LOCAL_COORD_M`]).
pub(crate) fn check_radius(radius: f64, location: &str) -> Result<()> {
    if !radius.is_finite() {
        return Err(AgriError::field("radius_m is NaN or infinite", location));
    }
    let max = crate::field::geojson_in::MAX_LOCAL_COORD_M;
    if radius > max {
        return Err(AgriError::field(
            format!("radius_m {radius} is more than {max:e} m: not a pole or a tree"),
            location,
        ));
    }
    if radius <= 0.0 {
        return Err(AgriError::field(format!("radius_m must be positive (got {radius})"), location));
    }
    Ok(())
}

fn ring_of(closed: &[Coord<f64>], label: String) -> Ring {
    let mut pts = closed.to_vec();
    let mut index: Vec<usize> = (0..pts.len()).collect();
    remove_repeats(&mut pts, &mut index);
    Ring { pts, label, input_index: index }
}

/// Validates every ring, then the relations between rings; returns the holes that cross their
/// exterior ring (planned, with a warning).
pub(crate) fn validate_rings(f: &FieldRings) -> Result<Vec<HoleCrossing>> {
    if f.parts.is_empty() {
        return Err(AgriError::field("no field part", "field"));
    }
    for part in &f.parts {
        check_ring(&part.exterior)?;
        for h in &part.holes {
            check_ring(h)?;
        }
    }
    for z in &f.zones {
        if let Zone::Polygon(_, r) = z {
            check_ring(r)?;
        }
    }
    check_relations(f)
}

/// Checks one ring (local metres, open, without consecutive duplicates).
pub(crate) fn check_ring(r: &Ring) -> Result<()> {
    let pts = &r.pts;
    if let Some(i) = pts.iter().position(|p| !(p.x.is_finite() && p.y.is_finite())) {
        return Err(AgriError::field("coordinate is NaN or infinite", r.at_vertex(i)));
    }
    let mut order: Vec<usize> = (0..pts.len()).collect();
    order.sort_by(|&a, &b| lex_cmp(pts[a], pts[b]).then(a.cmp(&b)));
    let distinct = 1 + order.windows(2).filter(|w| pts[w[0]] != pts[w[1]]).count();
    if pts.len() < 3 || distinct < 3 {
        let d = if pts.is_empty() { 0 } else { distinct };
        return Err(AgriError::field(format!("fewer than 3 distinct vertices ({d})"), r.label.clone()));
    }
    let (p0, p1) = (pts[0], pts[1]);
    if pts.iter().all(|&p| orient(p0, p1, p) == Orientation::Collinear) {
        return Err(AgriError::field("zero-area ring (all vertices on one line)", r.label.clone()));
    }
    if let Some(w) = order.windows(2).find(|w| pts[w[0]] == pts[w[1]]) {
        let (i, j) = (w[0].min(w[1]), w[0].max(w[1]));
        return Err(AgriError::field(
            format!(
                "ring touches itself: vertex {} is at the same point as vertex {} (split it into \
                 separate polygons)",
                r.input_vertex(j),
                r.input_vertex(i)
            ),
            r.at_vertex(i),
        ));
    }
    let n = pts.len();
    match find_self_intersection(pts) {
        Sweep::Simple => {}
        Sweep::Contact(a, b) => {
            return Err(AgriError::field(
                format!(
                    "self-intersecting ring: edge from vertex {} to {} meets edge from vertex {} to {}",
                    r.input_vertex(a),
                    r.input_vertex((a + 1) % n),
                    r.input_vertex(b),
                    r.input_vertex((b + 1) % n)
                ),
                r.at_vertex(a),
            ))
        }
        Sweep::Inconsistent => {
            return Err(AgriError::Internal(format!("self-intersection sweep inconsistent on {}", r.label)))
        }
    }
    let area = r.signed_area().abs();
    if area <= ZERO_AREA_M2 {
        return Err(AgriError::field(format!("zero-area ring ({area:.3e} m²)"), r.label.clone()));
    }
    Ok(())
}

/// Axis-aligned bounding box.
#[derive(Debug, Clone, Copy)]
struct BBox {
    min: Coord<f64>,
    max: Coord<f64>,
}

impl BBox {
    fn of(pts: &[Coord<f64>]) -> BBox {
        let mut b = BBox {
            min: Coord { x: f64::INFINITY, y: f64::INFINITY },
            max: Coord { x: f64::NEG_INFINITY, y: f64::NEG_INFINITY },
        };
        for p in pts {
            b.min.x = b.min.x.min(p.x);
            b.min.y = b.min.y.min(p.y);
            b.max.x = b.max.x.max(p.x);
            b.max.y = b.max.y.max(p.y);
        }
        b
    }

    fn grown(&self, d: f64) -> BBox {
        BBox {
            min: Coord { x: self.min.x - d, y: self.min.y - d },
            max: Coord { x: self.max.x + d, y: self.max.y + d },
        }
    }

    fn overlaps(&self, o: &BBox) -> bool {
        self.min.x <= o.max.x && o.min.x <= self.max.x && self.min.y <= o.max.y && o.min.y <= self.max.y
    }
}

/// True when two polygons are farther apart than [`TOUCH_DISTANCE_M`].
fn separate(a: &Polygon<f64>, ab: &BBox, b: &Polygon<f64>, bb: &BBox) -> bool {
    if !ab.grown(TOUCH_DISTANCE_M).overlaps(bb) {
        return true;
    }
    let d: f64 = Euclidean.distance(a, b);
    d > TOUCH_DISTANCE_M
}

fn overlap_area(a: &Polygon<f64>, b: &Polygon<f64>) -> f64 {
    a.intersection(b).unsigned_area()
}

/// Pairs (i < j in input order) of boxes that overlap, by a sweep over x.
fn overlapping_pairs(boxes: &[BBox]) -> Vec<(usize, usize)> {
    let mut order: Vec<usize> = (0..boxes.len()).collect();
    order.sort_by(|&a, &b| boxes[a].min.x.total_cmp(&boxes[b].min.x).then(a.cmp(&b)));
    let mut pairs = Vec::new();
    for (k, &i) in order.iter().enumerate() {
        for &j in &order[k + 1..] {
            if boxes[j].min.x > boxes[i].max.x {
                break;
            }
            if boxes[i].overlaps(&boxes[j]) {
                pairs.push((i.min(j), i.max(j)));
            }
        }
    }
    pairs.sort_unstable();
    pairs
}

fn check_relations(f: &FieldRings) -> Result<Vec<HoleCrossing>> {
    let exteriors: Vec<Polygon<f64>> = f.parts.iter().map(|p| p.exterior.polygon_ccw()).collect();
    let ext_boxes: Vec<BBox> = f.parts.iter().map(|p| p.exterior.bbox()).collect();

    // Holes not wholly outside their own part; those partly outside are warned of.
    let mut crossings = Vec::new();
    for (p, part) in f.parts.iter().enumerate() {
        for h in &part.holes {
            let hp = h.polygon_ccw();
            if separate(&hp, &h.bbox(), &exteriors[p], &ext_boxes[p]) {
                return Err(AgriError::field("hole wholly outside the field's exterior ring", h.label.clone()));
            }
            // Outside by more than the overlay's slivers: the hole crosses the exterior ring
            // (touching it from inside leaves nothing outside).
            let outside = hp.unsigned_area() - overlap_area(&hp, &exteriors[p]);
            if outside > OVERLAP_AREA_M2 {
                crossings.push(HoleCrossing {
                    hole: h.label.clone(),
                    exterior: part.exterior.label.clone(),
                    at: first_crossing(h, &part.exterior),
                    outside_m2: outside,
                });
            }
        }
    }

    // Holes apart from each other.
    let holes: Vec<&Ring> = f.parts.iter().flat_map(|p| p.holes.iter()).collect();
    let hole_boxes: Vec<BBox> = holes.iter().map(|h| h.bbox()).collect();
    let hole_polys: Vec<Polygon<f64>> = holes.iter().map(|h| h.polygon_ccw()).collect();
    for (i, j) in overlapping_pairs(&hole_boxes) {
        let a = overlap_area(&hole_polys[i], &hole_polys[j]);
        if a > OVERLAP_AREA_M2 {
            return Err(AgriError::field(
                format!("holes overlap ({a:.3} m² in common with {})", holes[i].label),
                holes[j].label.clone(),
            ));
        }
    }

    // Field parts apart from each other. Exteriors are compared: holes become obstacles of the
    // whole field, so a part inside another part's hole would lie inside an obstacle.
    for (i, j) in overlapping_pairs(&ext_boxes) {
        let a = overlap_area(&exteriors[i], &exteriors[j]);
        if a > OVERLAP_AREA_M2 {
            return Err(AgriError::field(
                format!(
                    "field parts overlap ({a:.3} m² in common with {}; a part inside another \
                     part's hole is refused too, as holes are obstacles)",
                    f.parts[i].exterior.label
                ),
                f.parts[j].exterior.label.clone(),
            ));
        }
    }

    // Zones not wholly outside the field.
    for z in &f.zones {
        match z {
            Zone::Polygon(kind, r) => {
                let (zp, zb) = (r.polygon_ccw(), r.bbox());
                if exteriors.iter().zip(&ext_boxes).all(|(e, eb)| separate(&zp, &zb, e, eb)) {
                    return Err(AgriError::field(format!("{} wholly outside the field", kind.name()), r.label.clone()));
                }
            }
            Zone::Circle { centre, radius, label } => {
                let c = Point::from(*centre);
                let near = exteriors.iter().any(|e| {
                    let d: f64 = Euclidean.distance(&c, e);
                    d <= *radius + TOUCH_DISTANCE_M
                });
                if !near {
                    return Err(AgriError::field("obstacle wholly outside the field", label.clone()));
                }
            }
        }
    }
    Ok(crossings)
}

/// A hole that crosses its part's exterior ring: valid enough to plan (the planner excludes the
/// hole's part inside the field), but the file's geometry is invalid, so the user is told.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct HoleCrossing {
    /// The hole, e.g. `feature 0 (field), interior ring 1`.
    pub hole: String,
    /// The exterior ring it crosses.
    pub exterior: String,
    /// Where: the hole's edge (input vertices i to j), the exterior's edge, and the point
    /// (local metres); None when the rings meet only at vertices.
    pub at: Option<((usize, usize), (usize, usize), Coord<f64>)>,
    /// Area of the hole outside the exterior ring, m².
    pub outside_m2: f64,
}

impl HoleCrossing {
    /// The warning, with the crossing point in the input's coordinates (`to_input`).
    pub(crate) fn message(&self, to_input: impl Fn(Coord<f64>) -> Coord<f64>, lonlat: bool) -> String {
        let place = match self.at {
            Some(((i, j), (k, l), p)) => {
                let q = to_input(p);
                let xy = if lonlat {
                    format!("lon {:.7}, lat {:.7}", q.x, q.y)
                } else {
                    format!("x {:.3}, y {:.3}", q.x, q.y)
                };
                format!(" (its edge from vertex {i} to {j} crosses the exterior's edge from vertex {k} to {l} at {xy})")
            }
            None => String::new(),
        };
        format!(
            "{} crosses {}{place}: {:.1} m² of the hole lie outside the field (a hole must lie within its exterior ring); its part inside the field is excluded",
            self.hole, self.exterior, self.outside_m2
        )
    }
}

/// The first proper crossing of an edge of `a` with an edge of `b` (decided with `orient`), as
/// (a's edge by input vertices, b's edge, the point); None when the rings only touch.
fn first_crossing(a: &Ring, b: &Ring) -> Option<((usize, usize), (usize, usize), Coord<f64>)> {
    let (na, nb) = (a.pts.len(), b.pts.len());
    for i in 0..na {
        let (p0, p1) = (a.pts[i], a.pts[(i + 1) % na]);
        let eb = BBox::of(&[p0, p1]);
        for k in 0..nb {
            let (q0, q1) = (b.pts[k], b.pts[(k + 1) % nb]);
            if !eb.overlaps(&BBox::of(&[q0, q1])) {
                continue;
            }
            let (o1, o2) = (orient(p0, p1, q0), orient(p0, p1, q1));
            let (o3, o4) = (orient(q0, q1, p0), orient(q0, q1, p1));
            let proper = [o1, o2, o3, o4].iter().all(|o| *o != Orientation::Collinear) && o1 != o2 && o3 != o4;
            if !proper {
                continue;
            }
            let (d, e) = (p1 - p0, q1 - q0);
            let den = d.x * e.y - d.y * e.x;
            let t = ((q0.x - p0.x) * e.y - (q0.y - p0.y) * e.x) / den;
            let at = Coord { x: p0.x + t * d.x, y: p0.y + t * d.y };
            return Some((
                (a.input_vertex(i), a.input_vertex((i + 1) % na)),
                (b.input_vertex(k), b.input_vertex((k + 1) % nb)),
                at,
            ));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ring(pts: &[(f64, f64)], label: &str) -> Ring {
        Ring::new(pts.iter().map(|&(x, y)| Coord { x, y }).collect(), label.to_string())
    }

    fn square(x0: f64, y0: f64, s: f64, label: &str) -> Ring {
        ring(&[(x0, y0), (x0 + s, y0), (x0 + s, y0 + s), (x0, y0 + s)], label)
    }

    fn problem(e: AgriError) -> (String, String) {
        match e {
            AgriError::InvalidField { problem, location } => (problem, location),
            other => panic!("expected InvalidField, got {other:?}"),
        }
    }

    #[test]
    fn remove_repeats_keeps_indices() {
        let mut p = vec![1, 1, 2, 3, 3, 1];
        let mut i: Vec<usize> = (0..6).collect();
        remove_repeats(&mut p, &mut i);
        assert_eq!(p, vec![1, 2, 3]);
        assert_eq!(i, vec![0, 2, 3]);
    }

    #[test]
    fn signed_area_of_ccw_square() {
        assert_eq!(square(5.0, 5.0, 2.0, "s").signed_area(), 4.0);
    }

    #[test]
    fn ring_checks() {
        assert!(check_ring(&square(0.0, 0.0, 1.0, "ok")).is_ok());
        let (p, l) = problem(check_ring(&ring(&[(0., 0.), (1., 0.), (2., 0.)], "r")).unwrap_err());
        assert!(p.contains("zero-area"), "{p}");
        assert_eq!(l, "r");
        let (p, l) = problem(check_ring(&ring(&[(0., 0.), (1., 1.), (1., 0.), (0., 1.)], "r")).unwrap_err());
        assert!(p.contains("self-intersecting"), "{p}");
        assert_eq!(l, "r, vertex 0");
        let pinch = ring(&[(0., 0.), (1., 1.), (2., 0.), (2., 2.), (1., 1.), (0., 2.)], "r");
        let (p, l) = problem(check_ring(&pinch).unwrap_err());
        assert!(p.contains("touches itself"), "{p}");
        assert_eq!(l, "r, vertex 1");
        let tiny = ring(&[(0., 0.), (1e-3, 0.), (1e-3, 1e-4)], "t");
        assert!(problem(check_ring(&tiny).unwrap_err()).0.contains("zero-area"));
    }

    #[test]
    fn relations() {
        let ext = square(0.0, 0.0, 100.0, "ext");
        let mk = |holes: Vec<Ring>, zones: Vec<Zone>| FieldRings {
            parts: vec![Part { exterior: ext.clone(), holes }],
            zones,
        };
        assert!(
            validate_rings(&mk(vec![square(10., 10., 5., "h1"), square(15., 10., 5., "h2")], vec![])).is_ok(),
            "touching holes"
        );
        let (p, l) = problem(
            validate_rings(&mk(vec![square(10., 10., 5., "h1"), square(12., 10., 5., "h2")], vec![])).unwrap_err(),
        );
        assert!(p.contains("holes overlap") && p.contains("h1"), "{p}");
        assert_eq!(l, "h2");
        let (p, l) = problem(validate_rings(&mk(vec![square(200., 10., 5., "h")], vec![])).unwrap_err());
        assert!(p.contains("wholly outside"), "{p}");
        assert_eq!(l, "h");
        // Partly outside: planned, with a warning that names the hole and where it crosses.
        let crossing = validate_rings(&mk(vec![square(95., 10., 10., "h")], vec![])).unwrap();
        assert_eq!(crossing.len(), 1);
        assert_eq!((crossing[0].hole.as_str(), crossing[0].exterior.as_str()), ("h", "ext"));
        assert!((crossing[0].outside_m2 - 50.0).abs() < 1e-6, "{:?}", crossing[0]);
        let ((i, j), (k, l), at) = crossing[0].at.unwrap();
        assert_eq!(((i, j), (k, l)), ((0, 1), (1, 2)), "the hole's bottom edge crosses the exterior's right edge");
        assert!((at.x - 100.0).abs() < 1e-9 && (at.y - 10.0).abs() < 1e-9, "{at:?}");
        let m = crossing[0].message(|c| c, false);
        assert!(m.contains("h crosses ext (its edge from vertex 0 to 1") && m.contains("x 100.000, y 10.000"), "{m}");
        // Inside, or touching the exterior from inside: no warning.
        assert!(validate_rings(&mk(vec![square(10., 10., 5., "h")], vec![])).unwrap().is_empty());
        assert!(validate_rings(&mk(vec![square(95., 10., 5., "h")], vec![])).unwrap().is_empty());
        let z = Zone::Polygon(ZoneKind::NoSpray, square(100., 0., 5., "z"));
        assert!(validate_rings(&mk(vec![], vec![z])).is_ok(), "touching from outside");
        let z = Zone::Polygon(ZoneKind::NoSpray, square(100.001, 0., 5., "z"));
        let (p, l) = problem(validate_rings(&mk(vec![], vec![z])).unwrap_err());
        assert!(p.contains("no-spray zone wholly outside"), "{p}");
        assert_eq!(l, "z");
        let c = Zone::Circle { centre: Coord { x: 101.0, y: 50.0 }, radius: 2.0, label: "c".into() };
        assert!(validate_rings(&mk(vec![], vec![c])).is_ok());
        let c = Zone::Circle { centre: Coord { x: 103.0, y: 50.0 }, radius: 2.0, label: "c".into() };
        assert_eq!(problem(validate_rings(&mk(vec![], vec![c])).unwrap_err()).1, "c");
    }

    #[test]
    fn parts_must_not_overlap() {
        let a = Part { exterior: square(0., 0., 100., "a"), holes: vec![square(10., 10., 50., "a hole")] };
        let island = Part { exterior: square(20., 20., 10., "island"), holes: vec![] };
        let (p, l) =
            problem(validate_rings(&FieldRings { parts: vec![a.clone(), island], zones: vec![] }).unwrap_err());
        assert!(p.contains("field parts overlap") && p.contains("hole"), "{p}");
        assert_eq!(l, "island");
        let b = Part { exterior: square(90., 90., 50., "b"), holes: vec![] };
        let (p, l) = problem(validate_rings(&FieldRings { parts: vec![a, b], zones: vec![] }).unwrap_err());
        assert!(p.contains("field parts overlap"), "{p}");
        assert_eq!(l, "b");
    }
}
