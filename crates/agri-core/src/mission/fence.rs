//! The geofence of a mission: one inclusion polygon (the field grown by a margin, with the flights
//! to and from take-off and refill points beside it) and exclusions for the type B obstacles, each
//! simplified *outwards only* so that the whole fence fits the autopilot's fence storage and never
//! trips on the planned flight.
//!
//! Type A obstacles (smallest enclosing circle of radius at most the spray width) are not fenced:
//! the path passes them at the clearance, which is usually closer than an autopilot's fence
//! margin and GPS error allow, so a fence around them would trip on a correct flight. They are
//! still drawn in the KML.
//!
//! Simplification is *offset, then simplify, then check*: a polygon `B` that must lie inside the
//! fence is grown by `t` (round joins) and simplified by Douglas–Peucker with tolerance
//! `0.9 t`. Every point that Douglas–Peucker cuts off lies within the tolerance of the grown
//! boundary, which is `t` away from `B`, so the result contains `B` grown by `0.1 t`; it lies
//! inside `B` grown by `1.9 t`. Each candidate is then checked (a simple polygon that contains
//! `B`, and for exclusions one inside the band allowed), and `t` is grown until the vertex budget
//! is met. The proof is tested, not trusted: a candidate that fails the check is never used.

use super::{GeoFence, PlanGeo};
use crate::error::{AgriError, Result};
use crate::field::{Field, LocalFrame, ObstacleShape};
use crate::geom::ARC_ANGLE_RAD;
use crate::region::{circle_polygon, enclosing_circle, offset};
use geo::algorithm::buffer::{BufferStyle, LineCap, LineJoin};
use geo::{
    Area, BooleanOps, BoundingRect, Buffer, Contains, ConvexHull, Coord, Line, LineString, MultiPoint, MultiPolygon,
    Point, Polygon, Simplify, Validation,
};

/// Largest vertex count of one fence polygon in ArduPilot: `AC_PolyFence_loader` stores each
/// polygon's vertex count in one byte (`fence_storage.write_uint8(offset, vertex_count)` in
/// `write_fence`). QGroundControl's own fence importer uses the same figure
/// (`arduPilotMaxPolygonVertices = 255`).
pub const ARDUPILOT_MAX_POLYGON_VERTICES: usize = 255;

/// Bytes of fence storage of ArduCopter on a board without SD fence storage (`BRD_SD_FENCE` 0):
/// `StorageManager`'s copter layout gives the fence areas of 48, 256 and 256 bytes on a 16 KB
/// board ("On Pixhawk this gives 718 waypoints, 46 rally points and 70 fence points").
pub const ARDUPILOT_COPTER_FENCE_BYTES: usize = 48 + 256 + 256;

/// ArduPilot's fence points on that storage: `fence_storage_space_required` charges a 4-byte
/// header and a 1-byte end marker, then per polygon 1 type byte, 1 count byte and 8 bytes a
/// vertex (4 lat, 4 lon), and 13 bytes a circle. One point is 8 bytes: (560 − 5) / 8 = 69.
pub const ARDUPILOT_FENCE_POINTS: usize = (ARDUPILOT_COPTER_FENCE_BYTES - 5) / 8;

/// PX4's fence items: the dataman keeps `DM_KEY_FENCE_POINTS_MAX` = 64 fence items (one per
/// polygon vertex, one per circle; 16 on `MEMORY_CONSTRAINED_SYSTEM` boards).
pub const PX4_FENCE_ITEMS: usize = 64;

/// Default distance between the flown path (and home, refill and landing points) and the
/// inclusion fence line, m: ArduPilot's `FENCE_MARGIN` default (2 m, `AC_FENCE_MARGIN_DEFAULT`)
/// plus a typical uncorrected GPS horizontal error (about 2.5 m) with half a metre to spare, so
/// neither the pre-arm check nor a correct flight along the field's edge trips the fence.
pub const DEFAULT_FENCE_MARGIN_M: f64 = 5.0;

/// Fewest points the inclusion polygon is left when exclusions are chosen: exclusions that would
/// leave it fewer are left out (16 vertices hold a field grown by the margin to within a few
/// metres for any usual field shape).
pub const MIN_INCLUSION_POINTS: usize = 16;

/// Exclusion fences lie within this share of the clearance from their obstacle, so the planned
/// path (which keeps the whole clearance) stays at least the other half away from them.
const EXCLUSION_BAND_SHARE: f64 = 0.5;

/// Douglas–Peucker tolerance over the growth `t` (see the module docs): below 1 so that the
/// simplified polygon still contains the polygon grown by `(1 − 0.9) t`.
const TOL_SHARE: f64 = 0.9;

/// First growth tried for the inclusion polygon, m, and the factor between tries; the last try is
/// at most [`MAX_GROWTH_M`], beyond which the bounding box (4 vertices) is used.
const FIRST_GROWTH_M: f64 = 0.05;
/// Factor between two growths tried.
const GROWTH_STEP: f64 = 1.5;
/// Largest growth tried, m.
const MAX_GROWTH_M: f64 = 2_000.0;

/// Fence budget: vertices per polygon and fence points in all, as the firmware counts storage.
///
/// Same fields as the autopilot profile's `FenceBudget` (the mission-item change): `total` is in
/// *fence points*, where each polygon costs its vertices plus one (ArduPilot's 2 header bytes,
/// rounded up to a point) and each circle costs two (ArduPilot's 13 bytes): a fence within
/// `total` = 69 fits ArduPilot's 560 bytes, within 64 PX4's 64 items.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct FenceLimits {
    /// Vertices per polygon.
    pub per_polygon: usize,
    /// Fence points in all (see the type's docs).
    pub total: usize,
}

impl FenceLimits {
    /// ArduCopter without SD fence storage: 255 vertices a polygon, 69 points.
    pub const ARDUPILOT: FenceLimits =
        FenceLimits { per_polygon: ARDUPILOT_MAX_POLYGON_VERTICES, total: ARDUPILOT_FENCE_POINTS };
    /// PX4: 64 items in all, any polygon.
    pub const PX4: FenceLimits = FenceLimits { per_polygon: PX4_FENCE_ITEMS, total: PX4_FENCE_ITEMS };

    /// The budget of `--fence-max-vertices N` (N per polygon and in all) when given, else
    /// `autopilot`'s ([`Autopilot::fence_budget`](super::Autopilot::fence_budget)).
    pub fn given_or(max_vertices: Option<usize>, autopilot: super::Autopilot) -> FenceLimits {
        match max_vertices {
            Some(n) => FenceLimits { per_polygon: n, total: n },
            None => autopilot.fence_budget(),
        }
    }
}

impl Default for FenceLimits {
    fn default() -> Self {
        Self::ARDUPILOT
    }
}

/// Fence points a polygon of `n` vertices costs (see [`FenceLimits`]).
pub fn polygon_points(n: usize) -> usize {
    n + 1
}

/// Fence points a circle costs (see [`FenceLimits`]).
pub const CIRCLE_POINTS: usize = 2;

/// Fence points of a whole fence (inclusion and exclusion polygons, exclusion circles).
pub fn fence_points(fence: &GeoFence) -> usize {
    fence.inclusion.iter().chain(&fence.exclusion).map(|r| polygon_points(r.len())).sum::<usize>()
        + CIRCLE_POINTS * fence.exclusion_circles.len()
}

/// Options of the fence.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FenceOptions {
    /// Distance kept between the inclusion fence and the field, the path and every take-off,
    /// refill and landing point, m. Default [`DEFAULT_FENCE_MARGIN_M`].
    pub margin_m: f64,
    /// Clearance the plan keeps from obstacles, m: exclusion fences lie within half of it from
    /// their obstacle. Default 1 (the planner's).
    pub clearance_m: f64,
    /// Spray width, m: decides type A (not fenced) from type B.
    pub width_m: f64,
    /// The budget. Default ArduPilot's.
    pub limits: FenceLimits,
}

impl Default for FenceOptions {
    fn default() -> Self {
        FenceOptions {
            margin_m: DEFAULT_FENCE_MARGIN_M,
            clearance_m: 1.0,
            width_m: 0.0,
            limits: FenceLimits::ARDUPILOT,
        }
    }
}

impl FenceOptions {
    /// Checks the ranges: finite margin > 0, clearance and width ≥ 0, a budget that holds an
    /// inclusion polygon (3 vertices a polygon, [`MIN_INCLUSION_POINTS`] + 1 points).
    pub fn validate(&self) -> Result<()> {
        if !(self.margin_m.is_finite() && self.margin_m > 0.0) {
            return Err(AgriError::option(
                "fence-margin",
                format!("must be a positive number of metres, got {}", self.margin_m),
            ));
        }
        for (name, v) in [("clearance", self.clearance_m), ("width", self.width_m)] {
            if !(v.is_finite() && v >= 0.0) {
                return Err(AgriError::option(name, format!("must be 0 or more metres, got {v}")));
            }
        }
        if self.limits.per_polygon < 4 {
            return Err(AgriError::option(
                "fence-max-vertices",
                format!("a fence polygon needs at least 4 vertices here, got {}", self.limits.per_polygon),
            ));
        }
        if self.limits.total < polygon_points(4) {
            return Err(AgriError::option(
                "fence-max-vertices",
                format!(
                    "the fence needs at least {} points for its inclusion polygon, got {}",
                    polygon_points(4),
                    self.limits.total
                ),
            ));
        }
        Ok(())
    }
}

/// A fence built for a plan, with what was left out.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanFence {
    /// The fence (WGS84).
    pub fence: GeoFence,
    /// Vertices of the field's boundary before simplification (all parts), for the summary.
    pub field_vertices: usize,
    /// One line per obstacle left out of the fence (the budget is full, or no polygon within its
    /// band fits a polygon), naming it: the CLI prints them as warnings.
    pub warnings: Vec<String>,
}

fn ring_lonlat(ring: &LineString<f64>, frame: &LocalFrame) -> Vec<[f64; 2]> {
    let mut pts: Vec<[f64; 2]> = ring
        .0
        .iter()
        .map(|&c| {
            let p = frame.to_input(c);
            [p.x, p.y]
        })
        .collect();
    if pts.len() > 1 && pts.first() == pts.last() {
        pts.pop();
    }
    clockwise(pts)
}

/// The ring in clockwise order (x = lon, y = lat), as QGroundControl wants fence polygons.
fn clockwise(mut pts: Vec<[f64; 2]>) -> Vec<[f64; 2]> {
    let n = pts.len();
    let mut a2 = 0.0;
    for i in 0..n {
        let p = pts[i];
        let q = pts[(i + 1) % n];
        a2 += p[0] * q[1] - q[0] * p[1];
    }
    if a2 > 0.0 {
        pts.reverse();
    }
    pts
}

fn resolve_frame(frame: &LocalFrame, origin: Option<[f64; 2]>) -> Result<LocalFrame> {
    match (frame, origin) {
        (LocalFrame::Geodetic { .. }, _) => Ok(*frame),
        (LocalFrame::Local, Some(o)) => Ok(LocalFrame::Geodetic { origin: o }),
        (LocalFrame::Local, None) => Err(AgriError::option(
            "origin",
            "the field is in local metres; a geofence needs lon/lat: give --origin lon,lat",
        )),
    }
}

/// Vertices of a ring without the closing repeat.
fn ring_len(r: &LineString<f64>) -> usize {
    r.0.len().saturating_sub(usize::from(r.0.len() > 1 && r.0.first() == r.0.last()))
}

/// The geofence of `field` as it is (in local metres, mapped back with `frame`), for spray width
/// `width_m` (which decides type A from type B): its parts as inclusion polygons, type B polygon
/// obstacles as exclusion polygons, type B circles as exclusion circles. Not simplified and
/// without a margin: KML draws it; missions use [`geofence_for_plan`].
///
/// A field in local metres ([`LocalFrame::Local`]) needs `origin` to be placed on the Earth.
pub fn geofence_from_field(
    field: &Field,
    frame: &LocalFrame,
    origin: Option<[f64; 2]>,
    width_m: f64,
) -> Result<GeoFence> {
    let frame = resolve_frame(frame, origin)?;
    let mut fence = GeoFence::default();
    for p in &field.boundary.0 {
        fence.inclusion.push(ring_lonlat(p.exterior(), &frame));
    }
    for o in &field.obstacles {
        match &o.shape {
            ObstacleShape::Circle { centre, radius } => {
                let outline = circle_polygon(*centre, *radius);
                fence.obstacles.push(ring_lonlat(outline.exterior(), &frame));
                if *radius > width_m {
                    let c = frame.to_input(*centre);
                    fence.exclusion_circles.push(([c.x, c.y], *radius));
                }
            }
            ObstacleShape::Polygon(p) => {
                let ring = ring_lonlat(p.exterior(), &frame);
                fence.obstacles.push(ring.clone());
                if is_type_b(p, width_m) {
                    fence.exclusion.push(ring);
                }
            }
        }
    }
    for z in &field.no_spray {
        fence.no_spray.push(ring_lonlat(z.exterior(), &frame));
    }
    Ok(fence)
}

fn is_type_b(p: &Polygon<f64>, width_m: f64) -> bool {
    let hull: Polygon<f64> = p.convex_hull();
    !matches!(enclosing_circle(&hull.exterior().0), Some((_, r)) if r <= width_m)
}

/// Joins tried at each growth: mitred corners first (a rectangle stays 4 vertices), clipped where
/// a corner is sharper than 18° (a spike would reach far out); then round ones.
fn joins() -> [LineJoin<f64>; 2] {
    [LineJoin::Miter(0.1 * std::f64::consts::PI), LineJoin::Round(ARC_ANGLE_RAD)]
}

/// The simplified polygon of `base` grown by `t` with `join` (tolerance `TOL_SHARE · t`), if it
/// is a simple polygon that contains `base` (and lies inside `within`, when given). A mitred or
/// clipped corner lies outside the round one, so the module docs' bound holds for either.
fn candidate(
    base: &Polygon<f64>,
    t: f64,
    join: LineJoin<f64>,
    within: Option<&MultiPolygon<f64>>,
) -> Option<Polygon<f64>> {
    let grown = MultiPolygon(vec![base.clone()]).buffer_with_style(BufferStyle::new(t).line_join(join));
    let outer = largest(&grown)?;
    let ring = outer.exterior().simplify(TOL_SHARE * t);
    let p = Polygon::new(ring, vec![]);
    let ok = ring_len(p.exterior()) >= 3 && p.is_valid() && p.contains(base) && within.is_none_or(|w| w.contains(&p));
    ok.then_some(p)
}

/// The part of largest area, holes dropped (dropping a hole only adds area).
fn largest(mp: &MultiPolygon<f64>) -> Option<Polygon<f64>> {
    mp.0.iter()
        .max_by(|a, b| a.unsigned_area().total_cmp(&b.unsigned_area()))
        .map(|p| Polygon::new(p.exterior().clone(), vec![]))
}

/// A polygon of at most `budget` vertices that contains `base`: the smallest growth of the
/// offset-simplify-check sequence that fits, else `base`'s bounding box grown by a millimetre
/// (rounding of the lon/lat conversion is far below it).
pub fn contain_within_budget(base: &Polygon<f64>, budget: usize) -> Polygon<f64> {
    let base = Polygon::new(base.exterior().clone(), vec![]);
    if ring_len(base.exterior()) <= budget && base.is_valid() {
        return base;
    }
    let mut t = FIRST_GROWTH_M;
    while t <= MAX_GROWTH_M {
        for join in joins() {
            if let Some(p) = candidate(&base, t, join, None) {
                if ring_len(p.exterior()) <= budget {
                    return p;
                }
            }
        }
        t *= GROWTH_STEP;
    }
    bbox_polygon(&base, 1e-3)
}

fn bbox_polygon(p: &Polygon<f64>, grow: f64) -> Polygon<f64> {
    match p.bounding_rect() {
        Some(r) => {
            let (a, b) = (r.min(), r.max());
            Polygon::new(
                LineString::from(vec![
                    (a.x - grow, a.y - grow),
                    (b.x + grow, a.y - grow),
                    (b.x + grow, b.y + grow),
                    (a.x - grow, b.y + grow),
                ]),
                vec![],
            )
        }
        None => p.clone(),
    }
}

/// An exclusion polygon for obstacle `o`: contains it, lies within `band` of it, fewest vertices
/// found (largest growth first, then smaller ones), at most `budget`; `None` when none fits.
pub fn exclusion_within_band(o: &Polygon<f64>, band: f64, budget: usize) -> Option<Polygon<f64>> {
    let o = Polygon::new(o.exterior().clone(), vec![]);
    let fits = |p: &Polygon<f64>| ring_len(p.exterior()) <= budget;
    let mut best: Option<Polygon<f64>> = (o.is_valid() && fits(&o)).then(|| o.clone());
    if band > 0.0 {
        let within = offset(&MultiPolygon(vec![o.clone()]), band);
        // The largest growth whose simplified polygon stays inside the band (module docs).
        let mut t = band / (1.0 + TOL_SHARE) * 0.99;
        let mut grown = None;
        for _ in 0..6 {
            for join in joins() {
                if let Some(p) = candidate(&o, t, join, Some(&within)) {
                    if fits(&p)
                        && grown.as_ref().is_none_or(|b: &Polygon<f64>| ring_len(p.exterior()) < ring_len(b.exterior()))
                    {
                        grown = Some(p);
                    }
                }
            }
            t *= 0.5;
        }
        // A grown polygon is preferred to the obstacle itself at equal vertex count: its line
        // stays clear of the obstacle's edge after rounding to lon/lat.
        if let Some(g) = grown {
            if best.as_ref().is_none_or(|b| ring_len(g.exterior()) <= ring_len(b.exterior())) {
                best = Some(g);
            }
        }
    }
    best
}

/// The inclusion region before simplification: the field's parts, the legs of `plan` that leave
/// the field and its home, all grown by `margin`; one polygon (the convex hull when the parts do
/// not join), holes dropped.
fn inclusion_region(field: &Field, plan: &PlanGeo, frame: &LocalFrame, margin: f64) -> Polygon<f64> {
    // Round joins are chords of the true arcs, which cut in by m (1 − cos(θ / 2)): growing by
    // m / cos(θ / 2) puts every chord outside the circle of radius m.
    let margin = margin / (ARC_ANGLE_RAD / 2.0).cos();
    let outer = MultiPolygon(field.boundary.0.iter().map(|p| Polygon::new(p.exterior().clone(), vec![])).collect());
    let mut region = offset(&outer, margin);
    let local = |p: [f64; 2]| frame.to_local(Coord { x: p[0], y: p[1] });
    let mut extra: Vec<Polygon<f64>> = Vec::new();
    for r in &plan.routes {
        let pts: Vec<Coord<f64>> = r.waypoints.iter().map(|w| local([w.lon, w.lat])).collect();
        for w in pts.windows(2) {
            let l = Line::new(w[0], w[1]);
            if !outer.contains(&l) {
                let style = BufferStyle::new(margin)
                    .line_join(LineJoin::Round(ARC_ANGLE_RAD))
                    .line_cap(LineCap::Round(ARC_ANGLE_RAD));
                extra.extend(LineString::from(vec![w[0], w[1]]).buffer_with_style(style).0);
            }
        }
        if let [only] = pts.as_slice() {
            if !outer.contains(&Point::from(*only)) {
                extra.push(circle_polygon(*only, margin));
            }
        }
    }
    if let Some(h) = plan.home {
        let h = local(h);
        if !outer.contains(&Point::from(h)) {
            extra.push(circle_polygon(h, margin));
        }
    }
    if !extra.is_empty() {
        region = region.union(&MultiPolygon(extra));
    }
    if region.0.len() == 1 {
        Polygon::new(region.0[0].exterior().clone(), vec![])
    } else {
        let pts: MultiPoint<f64> =
            region.0.iter().flat_map(|p| p.exterior().0.iter().map(|&c| Point::from(c))).collect();
        pts.convex_hull()
    }
}

/// An obstacle to fence, in local metres.
enum Exclusion {
    Polygon(Polygon<f64>),
    Circle(Coord<f64>, f64),
}

impl Exclusion {
    fn points(&self) -> usize {
        match self {
            Exclusion::Polygon(p) => polygon_points(ring_len(p.exterior())),
            Exclusion::Circle(..) => CIRCLE_POINTS,
        }
    }
}

/// The geofence of a mission flown over `field` on `plan`'s routes, within `opts.limits`.
///
/// - One inclusion polygon that contains the field's parts, every leg of the routes that leaves
///   the field and the home, each with at least `opts.margin_m` to spare, simplified outwards to
///   the vertex budget (module docs). One polygon, because ArduPilot counts a breach when the
///   aircraft is outside *any* of its inclusion polygons (`AC_PolyFence_loader::breached`).
/// - Type B obstacles (see [`geofence_from_field`]): circles as exclusion circles (QGC's
///   `circles`), polygons simplified to lie between the obstacle and half the clearance, so the
///   planned path (which keeps the clearance) never enters one. Where the budget cannot hold them
///   all, the largest are kept (the inclusion polygon keeps at least [`MIN_INCLUSION_POINTS`])
///   and `warnings` names each one left out.
///
/// No-spray zones and obstacle outlines are copied for KML as [`geofence_from_field`] does.
pub fn geofence_for_plan(
    field: &Field,
    frame: &LocalFrame,
    origin: Option<[f64; 2]>,
    plan: &PlanGeo,
    opts: &FenceOptions,
) -> Result<PlanFence> {
    opts.validate()?;
    let frame = resolve_frame(frame, origin)?;
    let mut fence = geofence_from_field(field, &frame, None, opts.width_m)?;
    fence.inclusion.clear();
    fence.exclusion.clear();
    fence.exclusion_circles.clear();
    let field_vertices = field.boundary.0.iter().map(|p| ring_len(p.exterior())).sum();
    let band = EXCLUSION_BAND_SHARE * opts.clearance_m;
    let per = opts.limits.per_polygon;
    let mut warnings = Vec::new();
    // (area, exclusion, source)
    let mut wanted: Vec<(f64, Exclusion, &str)> = Vec::new();
    for o in &field.obstacles {
        match &o.shape {
            ObstacleShape::Circle { centre, radius } if *radius > opts.width_m => {
                wanted.push((std::f64::consts::PI * radius * radius, Exclusion::Circle(*centre, *radius), &o.source));
            }
            ObstacleShape::Polygon(p) if is_type_b(p, opts.width_m) => match exclusion_within_band(p, band, per) {
                Some(e) => wanted.push((p.unsigned_area(), Exclusion::Polygon(e), &o.source)),
                None => warnings.push(format!(
                    "obstacle {} is not fenced: no polygon of at most {per} vertices lies within {band} m of it",
                    o.source
                )),
            },
            _ => {}
        }
    }
    // Largest first; ties in input order (stable sort) for deterministic output.
    wanted.sort_by(|a, b| b.0.total_cmp(&a.0));
    let room = opts.limits.total.saturating_sub(polygon_points(MIN_INCLUSION_POINTS.min(per)));
    let mut used = 0;
    let mut kept = Vec::new();
    for (_, e, source) in wanted {
        if used + e.points() <= room {
            used += e.points();
            kept.push(e);
        } else {
            warnings.push(format!(
                "obstacle {source} is not fenced: the fence budget of {} points is full (the largest obstacles are kept)",
                opts.limits.total
            ));
        }
    }
    let region = inclusion_region(field, plan, &frame, opts.margin_m);
    let budget = per.min(opts.limits.total - used - 1);
    let incl = contain_within_budget(&region, budget);
    fence.inclusion.push(ring_lonlat(incl.exterior(), &frame));
    for e in kept {
        match e {
            Exclusion::Polygon(p) => fence.exclusion.push(ring_lonlat(p.exterior(), &frame)),
            Exclusion::Circle(c, r) => {
                let c = frame.to_input(c);
                fence.exclusion_circles.push(([c.x, c.y], r));
            }
        }
    }
    Ok(PlanFence { fence, field_vertices, warnings })
}
