//! What every reader produces: field candidates with their parts, holes, obstacles and no-spray
//! zones in WGS84 lon/lat (or local metres), before they are written as the field GeoJSON.

use crate::error::ImportError;
use geo::{Contains, Coord, GeodesicArea, Intersects, LineString, Point, Polygon, Relate};
use serde_json::{json, Map, Value};

/// A ring of `[x, y]` vertices (lon/lat, or metres for a local field), open or closed.
pub type Ring = Vec<[f64; 2]>;

/// A polygon: exterior ring and holes.
#[derive(Debug, Clone, PartialEq)]
pub struct Poly {
    /// Exterior ring.
    pub exterior: Ring,
    /// Holes (the GeoJSON field parser makes them obstacles).
    pub holes: Vec<Ring>,
}

/// What an extra feature is for the planner.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Role {
    /// A tall thing never to be entered (`role: "obstacle"`).
    Obstacle,
    /// May be flown over, never sprayed (`role: "no_spray"`).
    NoSpray,
    /// Spray must keep the planner's buffer (`--buffer-m`) and the drift off it (`role:
    /// "sensitive"`): a water surface, a placemark named sensitive.
    Sensitive,
    /// A buffer zone drawn as such (ISOXML polygon type 11): itself the buffer, so a sensitive
    /// area with `buffer_m: 0`; the drift still grows it on the upwind side.
    BufferZone,
}

impl Role {
    /// The `role` value of the field GeoJSON contract.
    pub fn as_str(self) -> &'static str {
        match self {
            Role::Obstacle => "obstacle",
            Role::NoSpray => "no_spray",
            Role::Sensitive | Role::BufferZone => "sensitive",
        }
    }

    /// The feature's own `buffer_m`, where the role fixes one.
    pub fn buffer_m(self) -> Option<f64> {
        match self {
            Role::BufferZone => Some(0.0),
            _ => None,
        }
    }

    /// A sensitive area (kept when it lies near the field, not only on it).
    pub fn is_sensitive(self) -> bool {
        matches!(self, Role::Sensitive | Role::BufferZone)
    }
}

/// How far off the field a sensitive area still belongs to it, m: its buffer and drift may reach
/// the field (10 m buffers, tens of metres of drift) with a wide margin.
pub const SENSITIVE_REACH_M: f64 = 1000.0;

/// The geometry of an extra feature.
#[derive(Debug, Clone, PartialEq)]
pub enum ExtraGeom {
    /// An area.
    Area(Ring),
    /// A line (a stream: only a sensitive area is a line).
    Line(Vec<[f64; 2]>),
    /// A point with a radius in metres (a pole, a tree).
    Point {
        /// Position.
        at: [f64; 2],
        /// Radius, m.
        radius_m: f64,
    },
}

/// An obstacle or no-spray zone.
#[derive(Debug, Clone, PartialEq)]
pub struct Extra {
    /// What it is.
    pub role: Role,
    /// Its geometry.
    pub geom: ExtraGeom,
    /// Where it came from in the input (name or element), for notes and the output's `name`.
    pub source: String,
}

/// A field found in the input.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Candidate {
    /// Identifier to pick it with: the ISOXML partfield id, or a 1-based number.
    pub id: String,
    /// Name (ISOXML designator, KML placemark name, shapefile name column).
    pub name: Option<String>,
    /// Other identifiers that also pick it (a KML placemark's `id` attribute).
    pub aliases: Vec<String>,
    /// Its parts (empty: the input names a field but gives no boundary).
    pub parts: Vec<Poly>,
    /// Obstacles and no-spray zones that belong to it.
    pub extras: Vec<Extra>,
    /// Area the input declares, m² (ISOXML `PFD@D`).
    pub declared_area_m2: Option<f64>,
    /// What was left out or assumed, one line each.
    pub notes: Vec<String>,
}

/// A whole input, read.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Parsed {
    /// The fields found.
    pub candidates: Vec<Candidate>,
    /// Obstacles and no-spray zones not tied to a field: given to the chosen field where they
    /// meet it.
    pub loose: Vec<Extra>,
    /// Notes about the whole input.
    pub notes: Vec<String>,
    /// Coordinates are local metres, not lon/lat.
    pub local: bool,
}

/// Shortest distinct-vertex count of a ring.
const MIN_RING_VERTICES: usize = 3;

/// Cleans a ring: refuses non-finite numbers, drops repeated consecutive vertices and the closing
/// vertex. `None` when fewer than 3 distinct vertices remain.
pub fn clean_ring(ring: &[[f64; 2]]) -> Result<Option<Ring>, String> {
    let mut out: Ring = Vec::with_capacity(ring.len());
    for (i, p) in ring.iter().enumerate() {
        if !(p[0].is_finite() && p[1].is_finite()) {
            return Err(format!("vertex {i} is not a finite number"));
        }
        if out.last() != Some(p) {
            out.push(*p);
        }
    }
    while out.len() > 1 && out.first() == out.last() {
        out.pop();
    }
    let mut distinct = out.clone();
    distinct.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
    distinct.dedup();
    Ok((distinct.len() >= MIN_RING_VERTICES).then_some(out))
}

/// Twice the signed area of an open ring (positive: counter-clockwise).
pub fn signed_area2(r: &[[f64; 2]]) -> f64 {
    let n = r.len();
    (0..n).map(|i| r[i][0] * r[(i + 1) % n][1] - r[(i + 1) % n][0] * r[i][1]).sum()
}

/// The open ring, oriented (counter-clockwise if `ccw`) and closed, as GeoJSON positions.
pub(crate) fn ring_json(r: &[[f64; 2]], ccw: bool) -> Value {
    let mut v: Vec<[f64; 2]> = r.to_vec();
    if (signed_area2(&v) > 0.0) != ccw {
        v.reverse();
    }
    if let Some(&f) = v.first() {
        v.push(f);
    }
    Value::Array(v.into_iter().map(|p| json!(p)).collect())
}

/// A geo polygon (lon/lat) of a cleaned ring, counter-clockwise (geodesic area takes a
/// clockwise ring for the rest of the Earth).
pub fn geo_polygon(r: &[[f64; 2]]) -> Polygon<f64> {
    let mut c: Vec<Coord<f64>> = r.iter().map(|p| Coord { x: p[0], y: p[1] }).collect();
    if signed_area2(r) < 0.0 {
        c.reverse();
    }
    if let Some(&f) = c.first() {
        c.push(f);
    }
    Polygon::new(LineString::from(c), vec![])
}

/// Geodesic area of a lon/lat polygon with holes, m².
pub fn area_m2(p: &Poly) -> f64 {
    let outer = geo_polygon(&p.exterior).geodesic_area_unsigned();
    let holes: f64 = p.holes.iter().map(|h| geo_polygon(h).geodesic_area_unsigned()).sum();
    (outer - holes).max(0.0)
}

/// Checks that every vertex is WGS84 lon/lat.
pub fn check_lonlat(r: &[[f64; 2]], what: &str) -> Result<(), String> {
    for (i, p) in r.iter().enumerate() {
        if !((-180.0..=180.0).contains(&p[0]) && (-90.0..=90.0).contains(&p[1])) {
            return Err(format!(
                "{what}, vertex {i}: ({}, {}) is not WGS84 lon/lat (projected coordinates need their CRS, or --local for metres)",
                p[0], p[1]
            ));
        }
    }
    Ok(())
}

/// The line through `pts`.
fn geo_line(pts: &[[f64; 2]]) -> LineString<f64> {
    LineString::from(pts.iter().map(|p| Coord { x: p[0], y: p[1] }).collect::<Vec<_>>())
}

/// True when `e` meets any part of the field (so it belongs to it); a sensitive area when it
/// meets the field's bounding box grown by [`SENSITIVE_REACH_M`] (`local`: the rings are metres,
/// else lon/lat degrees).
pub fn extra_meets(e: &Extra, parts: &[Poly], local: bool) -> bool {
    if e.role.is_sensitive() {
        return near_field(e, parts, local);
    }
    parts.iter().any(|p| {
        let poly = geo_polygon(&p.exterior);
        match &e.geom {
            ExtraGeom::Area(r) => poly.intersects(&geo_polygon(r)),
            ExtraGeom::Line(l) => poly.intersects(&geo_line(l)),
            ExtraGeom::Point { at, .. } => {
                poly.contains(&Point::new(at[0], at[1])) || poly.intersects(&Point::new(at[0], at[1]))
            }
        }
    })
}

/// `e` meets the bounding box of `parts` grown by [`SENSITIVE_REACH_M`].
fn near_field(e: &Extra, parts: &[Poly], local: bool) -> bool {
    let pts = parts.iter().flat_map(|p| p.exterior.iter());
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    for q in pts {
        for k in 0..2 {
            lo[k] = lo[k].min(q[k]);
            hi[k] = hi[k].max(q[k]);
        }
    }
    if !(lo[0].is_finite() && hi[1].is_finite()) {
        return false;
    }
    // Degrees of longitude and latitude in SENSITIVE_REACH_M (a sphere: the margin is generous).
    let (gx, gy) = if local {
        (SENSITIVE_REACH_M, SENSITIVE_REACH_M)
    } else {
        let dlat = SENSITIVE_REACH_M / 111_320.0;
        let lat = lo[1].abs().max(hi[1].abs()).min(89.0).to_radians();
        (dlat / lat.cos(), dlat)
    };
    let b = geo::Rect::new(Coord { x: lo[0] - gx, y: lo[1] - gy }, Coord { x: hi[0] + gx, y: hi[1] + gy }).to_polygon();
    match &e.geom {
        ExtraGeom::Area(r) => b.intersects(&geo_polygon(r)),
        ExtraGeom::Line(l) => b.intersects(&geo_line(l)),
        ExtraGeom::Point { at, .. } => b.intersects(&Point::new(at[0], at[1])),
    }
}

/// Where [`attach_holes`] put the holes.
#[derive(Debug, Default)]
pub struct AttachedHoles {
    /// Indices (in the input order) of the holes that cross their exterior ring: kept as holes
    /// all the same (the field parser warns of them and the planner excludes their part inside
    /// the field), never dropped, as the file excludes that area.
    pub crossing: Vec<usize>,
    /// The holes that meet no exterior: wholly outside the field, they exclude nothing.
    pub orphans: Vec<Ring>,
}

/// Assigns holes to the exterior that contains them, else to the first one they meet (a hole
/// that crosses its exterior ring keeps excluding its part inside the field: the safe side).
pub fn attach_holes(parts: &mut [Poly], holes: Vec<Ring>) -> AttachedHoles {
    let mut out = AttachedHoles::default();
    for (k, h) in holes.into_iter().enumerate() {
        if h.is_empty() {
            continue;
        }
        let hp = geo_polygon(&h);
        if let Some(p) = parts.iter_mut().find(|p| geo_polygon(&p.exterior).contains(&hp)) {
            p.holes.push(h);
        } else if let Some(p) = parts.iter_mut().find(|p| {
            // Interiors that meet: it crosses (only touching from outside, it excludes nothing).
            let m = geo_polygon(&p.exterior).relate(&hp);
            m.is_intersects() && !m.is_touches()
        }) {
            p.holes.push(h);
            out.crossing.push(k);
        } else {
            out.orphans.push(h);
        }
    }
    out
}

/// The field GeoJSON of the chosen candidate: a FeatureCollection with the field feature first,
/// then obstacles, then no-spray zones.
pub fn to_geojson(c: &Candidate, format: &str, notes: &[String], local: bool) -> Result<Value, ImportError> {
    let mut geom_parts = Vec::new();
    for p in &c.parts {
        let mut rings = vec![ring_json(&p.exterior, true)];
        rings.extend(p.holes.iter().map(|h| ring_json(h, false)));
        geom_parts.push(Value::Array(rings));
    }
    let geometry = match geom_parts.len() {
        0 => return Err(ImportError::invalid(format, format!("field {} has no boundary", c.label()))),
        1 => json!({"type": "Polygon", "coordinates": geom_parts.pop()}),
        _ => json!({"type": "MultiPolygon", "coordinates": geom_parts}),
    };
    let mut props = Map::new();
    props.insert("role".into(), json!("field"));
    if let Some(n) = &c.name {
        props.insert("name".into(), json!(n));
    }
    props.insert("id".into(), json!(c.id));
    if let Some(a) = c.declared_area_m2 {
        props.insert("declared_area_m2".into(), json!(a));
    }
    let mut features = vec![json!({"type": "Feature", "properties": props, "geometry": geometry})];
    let mut extras: Vec<&Extra> = c.extras.iter().collect();
    extras.sort_by_key(|e| e.role);
    for e in extras {
        let (geometry, mut props) = match &e.geom {
            ExtraGeom::Area(r) => (json!({"type": "Polygon", "coordinates": [ring_json(r, true)]}), Map::new()),
            ExtraGeom::Line(l) => (json!({"type": "LineString", "coordinates": l}), Map::new()),
            ExtraGeom::Point { at, radius_m } => {
                let mut m = Map::new();
                m.insert("radius_m".into(), json!(radius_m));
                (json!({"type": "Point", "coordinates": at}), m)
            }
        };
        props.insert("role".into(), json!(e.role.as_str()));
        if let Some(b) = e.role.buffer_m() {
            props.insert("buffer_m".into(), json!(b));
        }
        props.insert("name".into(), json!(e.source));
        features.push(json!({"type": "Feature", "properties": props, "geometry": geometry}));
    }
    let mut cprops = Map::new();
    cprops.insert("source_format".into(), json!(format));
    if local {
        cprops.insert("crs".into(), json!("local"));
    }
    let all_notes: Vec<&String> = notes.iter().chain(c.notes.iter()).collect();
    if !all_notes.is_empty() {
        cprops.insert("import_notes".into(), json!(all_notes));
    }
    Ok(json!({"type": "FeatureCollection", "properties": cprops, "features": features}))
}

impl Candidate {
    /// `id "name"` for messages.
    pub fn label(&self) -> String {
        match &self.name {
            Some(n) => format!("{} \"{}\"", self.id, n),
            None => self.id.clone(),
        }
    }
}
