//! What a picture shows, in local metres: the field's parts classified for drawing (type A / type
//! B obstacles with their clearance rings), the plan's lines, markers and summary figures.

use crate::RenderOptions;
use agri_core::check::PathLine;
use agri_core::field::{Field, LocalFrame, ObstacleShape, SensitiveShape};
use agri_core::io::plan_in::PlanDoc;
use agri_core::stages::region::{enclosing_circle, offset};
use agri_core::wind::Wind;
use agri_core::SegmentKind;
use agri_core::{AgriError, Result};
use geo::{Area, BooleanOps, BoundingRect, ConvexHull, Coord, Intersects, MultiPolygon, Polygon, Rect};
use serde_json::Value;

/// Smallest extent of the drawn area, m: a single point or a line still gets a square picture.
const MIN_EXTENT_M: f64 = 1.0;

/// Type A (small: flown around, nozzles off) or type B (shapes the decomposition).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ObstacleType {
    /// Smallest enclosing circle radius at most the spray width.
    A,
    /// Anything larger.
    B,
}

/// The outline of an obstacle or of its clearance ring.
#[derive(Debug, Clone, PartialEq)]
pub enum Outline {
    /// Polygons (a grown polygon may have several parts).
    Polygons(MultiPolygon<f64>),
    /// A disc.
    Circle {
        /// Centre, m.
        centre: Coord<f64>,
        /// Radius, m.
        radius: f64,
    },
}

/// An obstacle as drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct ObstacleView {
    /// Type A or B.
    pub kind: ObstacleType,
    /// Its outline.
    pub outline: Outline,
    /// The obstacle grown by the clearance.
    pub ring: Outline,
    /// Centre of its smallest enclosing circle (where a marker goes when it is too small to see).
    pub centre: Coord<f64>,
    /// Radius of its smallest enclosing circle, m.
    pub radius: f64,
}

/// The summary figures shown in the title line.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Figures {
    /// Algorithm name, if the plan says.
    pub algorithm: Option<String>,
    /// Driving direction(s), degrees clockwise from north.
    pub angles_deg: Vec<f64>,
    /// Field area, m² (the plan's summary, else measured on the field).
    pub field_area_m2: f64,
    /// Sprayable area, m², if the plan says.
    pub sprayable_area_m2: Option<f64>,
    /// Coverage, %, if the plan says.
    pub coverage_pct: Option<f64>,
    /// Overlap, %, if the plan says.
    pub overlap_pct: Option<f64>,
    /// Path length, m (the plan's summary, else measured on the lines).
    pub path_length_m: f64,
    /// Estimated time, s, if the plan says.
    pub est_time_s: Option<f64>,
    /// Number of cells (the plan's summary, else the cell features counted).
    pub n_cells: usize,
    /// Number of swaths, if the plan says.
    pub n_swaths: Option<u64>,
}

/// Where a vehicle starts and ends spraying.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleEnds {
    /// The vehicle.
    pub vehicle: u32,
    /// First point of its first spray line (first line when it has no spray line).
    pub start: Coord<f64>,
    /// Last point of its last spray line.
    pub end: Coord<f64>,
}

/// A sensitive area as drawn: its shape and its no-spray zone (grown by its buffer and swept
/// upwind by the drift, [`agri_core::sensitive::zone`]), the zone cut to the picture's
/// neighbourhood of the field.
#[derive(Debug, Clone, PartialEq)]
pub struct SensitiveView {
    /// The area's shape.
    pub shape: SensitiveShape,
    /// Its zone near the field.
    pub zone: MultiPolygon<f64>,
}

/// How far beyond the field's bounding box a sensitive area is still drawn, as a share of the
/// box's larger side (at least [`NEAR_MIN_M`]): an area farther off would shrink the field.
const NEAR_SHARE: f64 = 0.25;
/// The least of that margin, m.
const NEAR_MIN_M: f64 = 30.0;

/// The sensitive areas of `field` near `around` as drawn, under the plan's buffer, wind and drift
/// (its summary's `buffers` and `wind`, else the defaults and no wind), and that wind.
fn sensitive_views(field: &Field, doc: &PlanDoc, around: Option<Rect<f64>>) -> (Vec<SensitiveView>, Option<Wind>) {
    let wind = doc.wind();
    let (Some(b), false) = (around, field.sensitive.is_empty()) else { return (vec![], wind) };
    let (buffer_m, per_mps) = doc.buffer_settings();
    let buffer_m = buffer_m.unwrap_or(agri_core::sensitive::DEFAULT_BUFFER_M);
    let per_mps = per_mps.unwrap_or(agri_core::sensitive::DEFAULT_DRIFT_M_PER_MPS);
    let drift = agri_core::sensitive::drift_of(wind, per_mps);
    let m = (NEAR_SHARE * b.width().max(b.height())).max(NEAR_MIN_M);
    let near = Rect::new(b.min() - Coord { x: m, y: m }, b.max() + Coord { x: m, y: m }).to_polygon();
    let views = field
        .sensitive
        .iter()
        .filter_map(|s| {
            let zone = agri_core::sensitive::zone(s, s.buffer_m.unwrap_or(buffer_m), drift).intersection(&near);
            let shape_near = match &s.shape {
                SensitiveShape::Polygon(p) => p.intersects(&near),
                SensitiveShape::Line(l) => l.intersects(&near),
            };
            (shape_near || !zone.0.is_empty()).then(|| SensitiveView { shape: s.shape.clone(), zone })
        })
        .collect();
    (views, wind)
}

/// Everything a picture shows, in local metres.
#[derive(Debug, Clone)]
pub struct Scene<'a> {
    /// The field's exterior polygons.
    pub boundary: MultiPolygon<f64>,
    /// Obstacles, in field order.
    pub obstacles: Vec<ObstacleView>,
    /// No-spray zones.
    pub no_spray: &'a [Polygon<f64>],
    /// Cells with their index.
    pub cells: &'a [(u32, Polygon<f64>)],
    /// Path lines in file order.
    pub lines: &'a [PathLine],
    /// Spray width used for lines that carry none, and for the type A / B rule.
    pub width_m: Option<f64>,
    /// Clearance drawn around obstacles, m.
    pub clearance_m: f64,
    /// Vehicles that fly, ascending.
    pub vehicles: Vec<u32>,
    /// Take-off and landing point.
    pub home: Option<Coord<f64>>,
    /// Sensitive areas near the field, with their zones.
    pub sensitive: Vec<SensitiveView>,
    /// The wind the plan was made for (its summary's).
    pub wind: Option<Wind>,
    /// Start and end of each vehicle, ascending by vehicle.
    pub ends: Vec<VehicleEnds>,
    /// The area to draw: everything above.
    pub bbox: Rect<f64>,
    /// Title-line figures.
    pub figures: Figures,
    /// The prescription's zones, coloured by rate.
    pub zones: Vec<crate::zones::ZoneView>,
}

impl Scene<'_> {
    /// The spray width of a line: its own, else the plan's.
    pub fn line_width(&self, l: &PathLine) -> Option<f64> {
        l.width_m.filter(|w| w.is_finite() && *w > 0.0).or(self.width_m)
    }
}

/// Classifies an obstacle and grows its clearance ring.
fn obstacle_view(shape: &ObstacleShape, width: Option<f64>, clearance: f64) -> Option<ObstacleView> {
    // Without a width nothing can be called small: every obstacle is drawn as type B.
    let limit = width.unwrap_or(-1.0);
    match shape {
        ObstacleShape::Circle { centre, radius } => {
            let kind = if *radius <= limit { ObstacleType::A } else { ObstacleType::B };
            Some(ObstacleView {
                kind,
                outline: Outline::Circle { centre: *centre, radius: *radius },
                ring: Outline::Circle { centre: *centre, radius: radius + clearance },
                centre: *centre,
                radius: *radius,
            })
        }
        ObstacleShape::Polygon(p) => {
            let p = Polygon::new(p.exterior().clone(), vec![]);
            let hull = p.convex_hull();
            let (c, r) = enclosing_circle(&hull.exterior().0)?;
            let kind = if r <= limit { ObstacleType::A } else { ObstacleType::B };
            let mp = MultiPolygon::new(vec![p]);
            let ring = if clearance > 0.0 { offset(&mp, clearance) } else { mp.clone() };
            Some(ObstacleView {
                kind,
                outline: Outline::Polygons(mp),
                ring: Outline::Polygons(ring),
                centre: c,
                radius: r,
            })
        }
    }
}

fn f64_of(m: &serde_json::Map<String, Value>, k: &str) -> Option<f64> {
    m.get(k).and_then(Value::as_f64).filter(|v| v.is_finite())
}

fn extend(bbox: &mut Option<Rect<f64>>, r: Option<Rect<f64>>) {
    if let Some(r) = r {
        *bbox = Some(match *bbox {
            None => r,
            Some(b) => Rect::new(
                Coord { x: b.min().x.min(r.min().x), y: b.min().y.min(r.min().y) },
                Coord { x: b.max().x.max(r.max().x), y: b.max().y.max(r.max().y) },
            ),
        });
    }
}

fn outline_rect(o: &Outline) -> Option<Rect<f64>> {
    match o {
        Outline::Polygons(mp) => mp.bounding_rect(),
        Outline::Circle { centre, radius } => Some(Rect::new(
            Coord { x: centre.x - radius, y: centre.y - radius },
            Coord { x: centre.x + radius, y: centre.y + radius },
        )),
    }
}

fn line_length(pts: &[Coord<f64>]) -> f64 {
    pts.windows(2).map(|w| (w[1].x - w[0].x).hypot(w[1].y - w[0].y)).sum()
}

/// The home point of a plan: `properties.home`, in the plan's (input) coordinates.
fn home_of(doc: &PlanDoc, frame: &LocalFrame) -> Option<Coord<f64>> {
    let h = doc.properties.get("home")?.as_array()?;
    let x = h.first()?.as_f64()?;
    let y = h.get(1)?.as_f64()?;
    if !(x.is_finite() && y.is_finite()) {
        return None;
    }
    Some(frame.to_local(Coord { x, y }))
}

/// Builds the scene of a field and a plan.
pub fn build<'a>(field: &'a Field, doc: &'a PlanDoc, frame: &LocalFrame, opts: &RenderOptions) -> Result<Scene<'a>> {
    if !(opts.clearance_m.is_finite() && opts.clearance_m >= 0.0) {
        return Err(AgriError::option("clearance", "must be a finite number >= 0"));
    }
    if let Some(w) = opts.width_m {
        if !(w.is_finite() && w > 0.0) {
            return Err(AgriError::option("spray-width", "must be a finite number > 0"));
        }
    }
    let line_w = doc.lines.iter().filter(|l| l.kind == SegmentKind::Spray).find_map(|l| l.width_m);
    let width_m = opts.width_m.or(doc.width_m).or(line_w).filter(|w| w.is_finite() && *w > 0.0);
    let boundary =
        MultiPolygon::new(field.boundary.0.iter().map(|p| Polygon::new(p.exterior().clone(), vec![])).collect());
    let obstacles: Vec<ObstacleView> =
        field.obstacles.iter().filter_map(|o| obstacle_view(&o.shape, width_m, opts.clearance_m)).collect();
    let mut vehicles: Vec<u32> = doc.lines.iter().map(|l| l.vehicle).collect();
    vehicles.sort_unstable();
    vehicles.dedup();
    let mut ends = Vec::new();
    for &v in &vehicles {
        let mine: Vec<&PathLine> = doc.lines.iter().filter(|l| l.vehicle == v && l.line.0.len() >= 2).collect();
        let sprays: Vec<&&PathLine> = mine.iter().filter(|l| l.kind == SegmentKind::Spray).collect();
        let first = sprays.first().map(|l| &l.line).or(mine.first().map(|l| &l.line));
        let last = sprays.last().map(|l| &l.line).or(mine.last().map(|l| &l.line));
        if let (Some(f), Some(l)) = (first.and_then(|f| f.0.first()), last.and_then(|l| l.0.last())) {
            ends.push(VehicleEnds { vehicle: v, start: *f, end: *l });
        }
    }
    let home = home_of(doc, frame);
    let empty = serde_json::Map::new();
    let summary = doc.properties.get("summary").and_then(Value::as_object).unwrap_or(&empty);
    let (sensitive, wind) = sensitive_views(field, doc, boundary.bounding_rect());

    let mut bbox = None;
    extend(&mut bbox, boundary.bounding_rect());
    for s in &sensitive {
        extend(&mut bbox, s.zone.bounding_rect());
    }
    for o in &obstacles {
        extend(&mut bbox, outline_rect(&o.ring));
    }
    for z in &field.no_spray {
        extend(&mut bbox, z.bounding_rect());
    }
    for l in &doc.lines {
        extend(&mut bbox, l.line.bounding_rect());
    }
    if let Some(h) = home {
        extend(&mut bbox, Some(Rect::new(h, h)));
    }
    let Some(b) = bbox else {
        return Err(AgriError::field("nothing to draw: the field has no boundary and the plan no line", "field"));
    };
    if ![b.min().x, b.min().y, b.max().x, b.max().y].iter().all(|v| v.is_finite()) {
        return Err(AgriError::field("coordinates are not finite numbers", "field or plan"));
    }
    let (cx, cy) = ((b.min().x + b.max().x) / 2.0, (b.min().y + b.max().y) / 2.0);
    let hw = (b.width() / 2.0).max(MIN_EXTENT_M / 2.0);
    let hh = (b.height() / 2.0).max(MIN_EXTENT_M / 2.0);
    let bbox = Rect::new(Coord { x: cx - hw, y: cy - hh }, Coord { x: cx + hw, y: cy + hh });

    let measured_len: f64 = doc.lines.iter().map(|l| line_length(&l.line.0)).sum();
    let figures = Figures {
        algorithm: doc.properties.get("algorithm").and_then(Value::as_str).map(str::to_string),
        angles_deg: doc
            .properties
            .get("angles_deg")
            .and_then(Value::as_array)
            .map(|a| a.iter().filter_map(Value::as_f64).collect())
            .unwrap_or_default(),
        field_area_m2: f64_of(summary, "field_area_m2").unwrap_or_else(|| boundary.unsigned_area()),
        sprayable_area_m2: f64_of(summary, "sprayable_area_m2"),
        coverage_pct: f64_of(summary, "coverage_pct"),
        overlap_pct: f64_of(summary, "overlap_pct"),
        path_length_m: f64_of(summary, "path_length_m").unwrap_or(measured_len),
        est_time_s: f64_of(summary, "est_time_s"),
        n_cells: summary.get("n_cells").and_then(Value::as_u64).map(|n| n as usize).unwrap_or(doc.cells.len()),
        n_swaths: summary.get("n_swaths").and_then(Value::as_u64),
    };
    Ok(Scene {
        boundary,
        obstacles,
        no_spray: &field.no_spray,
        cells: &doc.cells,
        lines: &doc.lines,
        width_m,
        clearance_m: opts.clearance_m,
        vehicles,
        home,
        sensitive,
        wind,
        ends,
        bbox,
        figures,
        zones: opts.zones.clone(),
    })
}
