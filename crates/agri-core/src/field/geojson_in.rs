//! Field input: GeoJSON (RFC 7946) text to a validated [`Field`] in local metres, so that every
//! stage after it plans on a checked field in metres. Features are read by `properties.role` (the
//! field, an [`ObstacleShape`], a [`Field::no_spray`] zone). The checks on the text and its numbers
//! come first, then the geometric checks of [`crate::field::validate`] on local metres; every
//! refusal is an [`AgriError::InvalidField`] whose `location` names the feature, polygon, ring and
//! vertex. The roles, the frame's origin and what is refused: docs/formats.md (field input).

use geo::{Coord, MultiPolygon, Orientation};
use geojson::{GeometryValue, JsonObject, Position};
use serde_json::{Map, Value};

use crate::error::{AgriError, Result};
use crate::field::json_scan::{check_coordinates, nonfinite_problem, nonfinite_token, parse_json, ring_label};
use crate::field::sweep::orient;
use crate::field::validate::{check_radius, remove_repeats, validate_rings, FieldRings, Part, Ring, Zone, ZoneKind};
use crate::field::{Field, LocalFrame, Obstacle, ObstacleShape, Sensitive, SensitiveShape};

/// Farthest a vertex may lie from the local frame's origin: the azimuthal equidistant frame's
/// scale error grows as (d / R)² / 6, 4e-5 at 100 km, so beyond that the origin is far from the
/// field by mistake, or the field is too large for one flat frame.
pub const MAX_FRAME_RADIUS_M: f64 = 100_000.0;

/// Largest magnitude of a local-metres coordinate (`properties.crs = "local"`), and of an obstacle's
/// `radius_m`: 10,000 km holds any projected coordinate with its false origin (UTM's southern
/// false northing is 10,000 km) and is the independent checker's own limit (beyond it, its
/// overlay grid loses the centimetre precision the figures need), so a field accepted here is
/// one the checker can measure; larger numbers are not metres.
pub const MAX_LOCAL_COORD_M: f64 = 1e7;

/// Options for reading a field.
#[derive(Debug, Clone, PartialEq)]
pub struct ParseOptions {
    /// Origin `[lon, lat]` of the local frame; overrides `properties.origin`. Ignored when the
    /// file is in local metres.
    pub origin: Option<[f64; 2]>,
    /// Farthest `origin` may lie from the field's outer boundary, m: one farther is refused as
    /// an invalid option `--origin` (a mistake, see [`crate::field::reach`]). Default
    /// [`crate::field::reach::DEFAULT_MAX_GROUND_DISTANCE_M`] (5 km); the plan's
    /// `--max-ground-distance-m` sets it.
    pub max_origin_distance_m: f64,
}

impl Default for ParseOptions {
    fn default() -> Self {
        ParseOptions { origin: None, max_origin_distance_m: crate::field::reach::DEFAULT_MAX_GROUND_DISTANCE_M }
    }
}

impl ParseOptions {
    /// With `origin` ([`ParseOptions::origin`]).
    pub fn with_origin(mut self, origin: Option<[f64; 2]>) -> Self {
        self.origin = origin;
        self
    }

    /// With the farthest distance of the origin from the field, m.
    pub fn with_max_origin_distance(mut self, m: f64) -> Self {
        self.max_origin_distance_m = m;
        self
    }
}

/// A field read from a file: the model in local metres and the frame to go back.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldInput {
    /// The field, local metres.
    pub field: Field,
    /// How input coordinates map to local metres.
    pub frame: LocalFrame,
    /// `properties.name` of the collection, else of the first field feature that has one.
    pub name: Option<String>,
    /// What the parser accepted but the user should know, one line each: a hole that crosses
    /// its exterior ring (its part inside the field is excluded). The CLI prints them and puts
    /// them in the plan summary's `warnings`.
    pub warnings: Vec<String>,
}

/// What a feature is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Role {
    Field,
    Obstacle,
    NoSpray,
    Sensitive,
}

impl Role {
    fn name(self) -> &'static str {
        match self {
            Role::Field => "field",
            Role::Obstacle => "obstacle",
            Role::NoSpray => "no_spray",
            Role::Sensitive => "sensitive",
        }
    }
}

/// The coordinates' frame as the file states it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Crs {
    LonLat,
    Local,
}

/// A geometry as read, input coordinates.
enum Shape {
    /// One polygon (Polygon) or several (MultiPolygon), each a list of rings.
    Polygons { polys: Vec<Vec<Vec<Position>>>, multi: bool },
    /// A Point obstacle.
    Circle { at: [f64; 2], radius: f64 },
    /// A sensitive LineString (one line) or MultiLineString (several).
    Lines { lines: Vec<Vec<Position>>, multi: bool },
}

/// A feature (or the bare geometry) as read.
struct Item {
    /// `feature 3 (obstacle)` or `geometry (field)`.
    base: String,
    role: Role,
    shape: Shape,
    props: JsonObject,
}

/// A ring after the input checks: open, without consecutive repeats, input coordinates.
struct InRing {
    pts: Vec<Coord<f64>>,
    index: Vec<usize>,
    label: String,
}

/// Reads a field from GeoJSON text and validates it (see the module doc).
pub fn parse_field_geojson(text: &str, opts: &ParseOptions) -> Result<FieldInput> {
    // A UTF-8 byte-order mark (as Windows tools write) is not JSON, but RFC 8259 lets a parser
    // ignore it.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let doc = parse_json(text)?;
    let legacy_crs = doc.get("crs").cloned();
    let (coll_props, items) = read_document(doc)?;
    let crs = choose_crs(coll_props.as_ref(), &items)?;
    if crs == Crs::LonLat {
        check_legacy_crs_member(legacy_crs.as_ref())?;
    }
    let name = coll_props
        .as_ref()
        .and_then(|p| p.get("name"))
        .or_else(|| items.iter().filter(|i| i.role == Role::Field).find_map(|i| i.props.get("name")))
        .and_then(Value::as_str)
        .map(str::to_string);

    // Input checks on every ring, in input coordinates.
    let mut rings: Vec<Vec<Vec<InRing>>> = Vec::with_capacity(items.len()); // item, polygon, ring
    for item in &items {
        let mut polys = Vec::new();
        if let Shape::Polygons { polys: ps, multi } = &item.shape {
            for (p, poly) in ps.iter().enumerate() {
                let pi = multi.then_some(p);
                let mut rs = Vec::with_capacity(poly.len());
                for (k, ring) in poly.iter().enumerate() {
                    rs.push(prepare_ring(ring, ring_label(&item.base, pi, k), crs)?);
                }
                polys.push(rs);
            }
        }
        rings.push(polys);
    }

    let frame = match crs {
        Crs::Local => LocalFrame::Local,
        Crs::LonLat => LocalFrame::Geodetic { origin: choose_origin(opts, coll_props.as_ref(), &items, &rings)? },
    };
    if frame.is_geodetic() && opts.origin.is_some() {
        origin_near_vertices(&frame, &items, &rings, opts.max_origin_distance_m)?;
    }

    let mut fr = FieldRings::default();
    let mut field = Field { boundary: MultiPolygon(vec![]), obstacles: vec![], no_spray: vec![], sensitive: vec![] };
    for (item, polys) in items.iter().zip(&rings) {
        let buffer_m = if item.role == Role::Sensitive { read_buffer(&item.props, &item.base)? } else { None };
        match &item.shape {
            Shape::Lines { lines, multi } => {
                for (k, line) in lines.iter().enumerate() {
                    let source = if *multi { format!("{} line {k}", item.base) } else { item.base.clone() };
                    let mut pts = Vec::with_capacity(line.len());
                    for (i, pos) in line.iter().enumerate() {
                        let label = format!("{source}, vertex {i}");
                        let [x, y] = xy(pos)
                            .ok_or_else(|| AgriError::field("position needs 2 numbers [x, y]", label.clone()))?;
                        check_input_coord(x, y, crs).map_err(|p| AgriError::field(p, label.clone()))?;
                        pts.push(to_local(&frame, Coord { x, y }, &label)?);
                    }
                    let line = geo::LineString::from(pts);
                    crate::field::validate::check_line(&line, &source)?;
                    field.sensitive.push(Sensitive { shape: SensitiveShape::Line(line), buffer_m, source });
                }
            }
            Shape::Circle { at, radius } => {
                let label = format!("{}, point", item.base);
                check_input_coord(at[0], at[1], crs).map_err(|p| AgriError::field(p, label.clone()))?;
                let centre = to_local(&frame, Coord { x: at[0], y: at[1] }, &label)?;
                fr.zones.push(Zone::Circle { centre, radius: *radius, label: item.base.clone() });
                field.obstacles.push(Obstacle {
                    shape: ObstacleShape::Circle { centre, radius: *radius },
                    source: item.base.clone(),
                });
            }
            Shape::Polygons { multi, .. } => {
                for (p, poly) in polys.iter().enumerate() {
                    let source = if *multi { format!("{} polygon {p}", item.base) } else { item.base.clone() };
                    let Some(ext_in) = poly.first() else { continue };
                    let exterior = project_ring(&frame, ext_in)?;
                    match item.role {
                        Role::Field => {
                            let mut holes = Vec::with_capacity(poly.len().saturating_sub(1));
                            for (k, h) in poly.iter().enumerate().skip(1) {
                                let hole = project_ring(&frame, h)?;
                                field.obstacles.push(Obstacle {
                                    shape: ObstacleShape::Polygon(hole.polygon_ccw()),
                                    source: format!("{source} ring {k}"),
                                });
                                holes.push(hole);
                            }
                            field.boundary.0.push(exterior.polygon_ccw());
                            fr.parts.push(Part { exterior, holes });
                        }
                        Role::Obstacle => {
                            field
                                .obstacles
                                .push(Obstacle { shape: ObstacleShape::Polygon(exterior.polygon_ccw()), source });
                            fr.zones.push(Zone::Polygon(ZoneKind::Obstacle, exterior));
                        }
                        Role::NoSpray => {
                            field.no_spray.push(exterior.polygon_ccw());
                            fr.zones.push(Zone::Polygon(ZoneKind::NoSpray, exterior));
                        }
                        Role::Sensitive => {
                            // Checked as a ring, but not against the field: it may lie outside.
                            crate::field::validate::check_ring(&exterior)?;
                            let shape = SensitiveShape::Polygon(exterior.polygon_ccw());
                            field.sensitive.push(Sensitive { shape, buffer_m, source });
                        }
                    }
                }
            }
        }
    }
    if frame.is_geodetic() && opts.origin.is_some() {
        // The origin is the frame's (0, 0).
        crate::field::reach::check_ground_point(
            &field,
            "origin",
            Coord { x: 0.0, y: 0.0 },
            opts.max_origin_distance_m,
        )?;
    }
    let warnings = validate_rings(&fr)?.iter().map(|c| c.message(|p| frame.to_input(p), frame.is_geodetic())).collect();
    Ok(FieldInput { field, frame, name, warnings })
}

// ---------------------------------------------------------------------------------------------
// Structure

const TOP: &str = "top level";

/// The collection's properties (if any) and the items, in file order.
fn read_document(doc: Value) -> Result<(Option<JsonObject>, Vec<Item>)> {
    let Value::Object(mut top) = doc else {
        return Err(AgriError::field("not GeoJSON: expected a JSON object", TOP));
    };
    let ty = match top.get("type") {
        Some(Value::String(s)) => s.clone(),
        _ => return Err(AgriError::field("not GeoJSON: no \"type\" member", TOP)),
    };
    match ty.as_str() {
        "FeatureCollection" => {
            let props = object_member(&mut top, "properties", "collection properties")?;
            let features = match top.remove("features") {
                Some(Value::Array(a)) => a,
                _ => return Err(AgriError::field("not GeoJSON: FeatureCollection without a \"features\" array", TOP)),
            };
            if features.is_empty() {
                return Err(AgriError::field("empty FeatureCollection (no features)", TOP));
            }
            let items =
                features.into_iter().enumerate().map(|(i, f)| read_feature(i, f)).collect::<Result<Vec<_>>>()?;
            check_has_field(&items)?;
            Ok((props, items))
        }
        "Feature" => {
            let item = read_feature(0, Value::Object(top))?;
            check_has_field(std::slice::from_ref(&item))?;
            Ok((None, vec![item]))
        }
        "Polygon" | "MultiPolygon" => {
            let base = "geometry (field)".to_string();
            let geometry = Value::Object(top);
            check_coordinates(&geometry, &ty, &base)?;
            let g: geojson::Geometry = serde_json::from_value(geometry)
                .map_err(|e| AgriError::field(format!("not GeoJSON: {e}"), base.clone()))?;
            let shape = polygons(g.value, &base)?;
            Ok((None, vec![Item { base, role: Role::Field, shape, props: Map::new() }]))
        }
        "Point" | "MultiPoint" | "LineString" | "MultiLineString" | "GeometryCollection" => Err(AgriError::field(
            format!("wrong geometry type {ty} for the field (expected Polygon or MultiPolygon)"),
            "geometry (field)",
        )),
        other => Err(AgriError::field(format!("not GeoJSON: unknown type \"{other}\""), TOP)),
    }
}

fn check_has_field(items: &[Item]) -> Result<()> {
    if items.iter().any(|i| i.role == Role::Field) {
        Ok(())
    } else {
        Err(AgriError::field(
            "no field feature (a Polygon or MultiPolygon feature whose properties.role is absent or \"field\")",
            TOP,
        ))
    }
}

/// Removes `key` from `obj`: an object, or absent / null.
fn object_member(obj: &mut Map<String, Value>, key: &str, what: &str) -> Result<Option<JsonObject>> {
    match obj.remove(key) {
        None | Some(Value::Null) => Ok(None),
        Some(Value::Object(m)) => Ok(Some(m)),
        Some(_) => Err(AgriError::field(format!("{what} must be an object"), TOP)),
    }
}

fn read_feature(i: usize, v: Value) -> Result<Item> {
    let here = format!("feature {i}");
    let Some(obj) = v.as_object() else {
        return Err(AgriError::field("not GeoJSON: a feature must be an object", here));
    };
    match obj.get("type").and_then(Value::as_str) {
        Some("Feature") => {}
        Some(t) => return Err(AgriError::field(format!("not GeoJSON: expected a Feature, found type \"{t}\""), here)),
        None => return Err(AgriError::field("not GeoJSON: a feature needs \"type\": \"Feature\"", here)),
    }
    let role = match obj.get("properties") {
        None | Some(Value::Null) => Role::Field,
        Some(Value::Object(p)) => read_role(p, &here)?,
        Some(_) => return Err(AgriError::field("properties must be an object", here)),
    };
    let base = format!("feature {i} ({})", role.name());
    let geometry = match obj.get("geometry") {
        None | Some(Value::Null) => return Err(AgriError::field("feature has no geometry", base)),
        Some(g) => g,
    };
    let gtype = geometry.get("type").and_then(Value::as_str).unwrap_or("(none)").to_string();
    let allowed = match role {
        Role::Obstacle => matches!(gtype.as_str(), "Polygon" | "MultiPolygon" | "Point"),
        Role::Field | Role::NoSpray => matches!(gtype.as_str(), "Polygon" | "MultiPolygon"),
        Role::Sensitive => {
            matches!(gtype.as_str(), "Polygon" | "MultiPolygon" | "LineString" | "MultiLineString")
        }
    };
    if !allowed {
        let expected = match role {
            Role::Obstacle => "Polygon, MultiPolygon or Point",
            Role::Sensitive => "Polygon, MultiPolygon, LineString or MultiLineString",
            Role::Field | Role::NoSpray => "Polygon or MultiPolygon",
        };
        return Err(AgriError::field(
            format!("wrong geometry type {gtype} for role \"{}\" (expected {expected})", role.name()),
            base,
        ));
    }
    check_coordinates(geometry, &gtype, &base)?;
    let feature: geojson::Feature =
        serde_json::from_value(v).map_err(|e| AgriError::field(format!("not GeoJSON: {e}"), base.clone()))?;
    let props = feature.properties.unwrap_or_default();
    let Some(g) = feature.geometry else {
        return Err(AgriError::field("feature has no geometry", base));
    };
    let shape = match g.value {
        GeometryValue::Point { coordinates } => {
            let at = xy(&coordinates)
                .ok_or_else(|| AgriError::field("position needs 2 numbers [x, y]", format!("{base}, point")))?;
            let radius = read_radius(&props, &base)?;
            Shape::Circle { at, radius }
        }
        GeometryValue::LineString { coordinates } => Shape::Lines { lines: vec![coordinates], multi: false },
        GeometryValue::MultiLineString { coordinates } => {
            if coordinates.is_empty() {
                return Err(AgriError::field("MultiLineString has no lines", base));
            }
            Shape::Lines { lines: coordinates, multi: true }
        }
        other => polygons(other, &base)?,
    };
    Ok(Item { base, role, shape, props })
}

fn polygons(g: GeometryValue, base: &str) -> Result<Shape> {
    match g {
        GeometryValue::Polygon { coordinates } => Ok(Shape::Polygons { polys: vec![coordinates], multi: false }),
        GeometryValue::MultiPolygon { coordinates } => {
            if coordinates.is_empty() {
                return Err(AgriError::field("MultiPolygon has no polygons", base.to_string()));
            }
            Ok(Shape::Polygons { polys: coordinates, multi: true })
        }
        other => Err(AgriError::field(
            format!("wrong geometry type {} (expected Polygon or MultiPolygon)", other.type_name()),
            base.to_string(),
        )),
    }
}

fn read_role(props: &JsonObject, here: &str) -> Result<Role> {
    match props.get("role") {
        None | Some(Value::Null) => Ok(Role::Field),
        Some(Value::String(s)) => match s.as_str() {
            "field" => Ok(Role::Field),
            "obstacle" => Ok(Role::Obstacle),
            "no_spray" => Ok(Role::NoSpray),
            "sensitive" => Ok(Role::Sensitive),
            other => Err(AgriError::field(
                format!("unknown role \"{other}\" (expected \"field\", \"obstacle\", \"no_spray\" or \"sensitive\")"),
                format!("{here}, properties.role"),
            )),
        },
        Some(_) => Err(AgriError::field("properties.role must be a string", format!("{here}, properties.role"))),
    }
}

fn read_radius(props: &JsonObject, base: &str) -> Result<f64> {
    let loc = format!("{base}, properties.radius_m");
    let v = match props.get("radius_m") {
        None | Some(Value::Null) => {
            return Err(AgriError::field("a Point obstacle needs properties.radius_m (metres)", loc))
        }
        Some(v) => v,
    };
    if let Some(tok) = nonfinite_token(v) {
        return Err(AgriError::field(format!("radius_m is {}", nonfinite_problem(tok)), loc));
    }
    let r = v.as_f64().ok_or_else(|| AgriError::field(format!("radius_m must be a number (got {v})"), loc.clone()))?;
    check_radius(r, &loc)?;
    Ok(r)
}

/// A sensitive area's `properties.buffer_m`, m: absent (the plan's `--buffer-m`), or 0 to
/// [`crate::sensitive::MAX_BUFFER_M`].
fn read_buffer(props: &JsonObject, base: &str) -> Result<Option<f64>> {
    let loc = format!("{base}, properties.buffer_m");
    let v = match props.get("buffer_m") {
        None | Some(Value::Null) => return Ok(None),
        Some(v) => v,
    };
    if let Some(tok) = nonfinite_token(v) {
        return Err(AgriError::field(format!("buffer_m is {}", nonfinite_problem(tok)), loc));
    }
    let b = v.as_f64().ok_or_else(|| AgriError::field(format!("buffer_m must be a number (got {v})"), loc.clone()))?;
    crate::field::validate::check_buffer(b, &loc)?;
    Ok(Some(b))
}

fn xy(p: &Position) -> Option<[f64; 2]> {
    match p.as_slice() {
        [x, y, ..] => Some([*x, *y]),
        _ => None,
    }
}

// ---------------------------------------------------------------------------------------------
// Frame

fn read_crs(props: &JsonObject, loc: &str) -> Result<Option<Crs>> {
    let v = match props.get("crs") {
        None | Some(Value::Null) => return Ok(None),
        Some(v) => v,
    };
    let Some(s) = v.as_str() else {
        return Err(AgriError::field("properties.crs must be a string", format!("{loc}, properties.crs")));
    };
    let lower = s.to_ascii_lowercase();
    match lower.as_str() {
        "local" => Ok(Some(Crs::Local)),
        "wgs84"
        | "epsg:4326"
        | "crs84"
        | "ogc:crs84"
        | "urn:ogc:def:crs:ogc:1.3:crs84"
        | "urn:ogc:def:crs:epsg::4326" => Ok(Some(Crs::LonLat)),
        _ => Err(AgriError::field(
            format!("unsupported properties.crs \"{s}\" (use \"local\" for metres, or leave it out for WGS84 lon/lat)"),
            format!("{loc}, properties.crs"),
        )),
    }
}

/// The collection's `crs`, else the first field feature's, else lon/lat; every other feature
/// that states one must agree.
fn choose_crs(coll: Option<&JsonObject>, items: &[Item]) -> Result<Crs> {
    let coll_crs = match coll {
        Some(p) => read_crs(p, "collection")?,
        None => None,
    };
    let mut per_item = Vec::with_capacity(items.len());
    for it in items {
        per_item.push(read_crs(&it.props, &it.base)?);
    }
    let first_field = items.iter().zip(&per_item).find_map(|(it, c)| if it.role == Role::Field { *c } else { None });
    let crs = coll_crs.or(first_field).unwrap_or(Crs::LonLat);
    for (it, c) in items.iter().zip(&per_item) {
        if let Some(c) = c {
            if *c != crs {
                return Err(AgriError::field(
                    "conflicting properties.crs (all coordinates of a file are in one frame)",
                    format!("{}, properties.crs", it.base),
                ));
            }
        }
    }
    Ok(crs)
}

/// GeoJSON 2008's `crs` member is gone from RFC 7946, but a file that names another CRS there
/// is not lon/lat: say so rather than report its numbers as out of range.
fn check_legacy_crs_member(member: Option<&Value>) -> Result<()> {
    let Some(v) = member.filter(|v| !v.is_null()) else {
        return Ok(());
    };
    let name = v.pointer("/properties/name").and_then(Value::as_str).unwrap_or("");
    let lower = name.to_ascii_lowercase();
    if lower.contains("crs84") || lower.ends_with(":4326") {
        return Ok(());
    }
    Err(AgriError::field(
        format!(
            "the file's \"crs\" member names {:?}: only WGS84 lon/lat can be read (or local metres \
             with properties.crs = \"local\")",
            if name.is_empty() { "an unnamed CRS" } else { name }
        ),
        "top level, crs",
    ))
}

fn check_lonlat(lon: f64, lat: f64) -> std::result::Result<(), String> {
    if !(lon.is_finite() && lat.is_finite()) {
        return Err("coordinate is NaN or infinite".to_string());
    }
    if lat.abs() > 90.0 {
        if lon.abs() <= 90.0 {
            return Err(format!(
                "lon/lat apparently swapped: latitude {lat} is out of range [-90, 90] while the longitude \
                 {lon} would be a valid latitude (GeoJSON positions are [lon, lat])"
            ));
        }
        return Err(format!("latitude {lat} out of range [-90, 90]"));
    }
    if lon.abs() > 180.0 {
        return Err(format!("longitude {lon} out of range [-180, 180]"));
    }
    Ok(())
}

fn read_origin(v: &Value, loc: &str) -> Result<[f64; 2]> {
    let bad = |p: String| AgriError::field(p, loc.to_string());
    let Some(a) = v.as_array() else {
        return Err(bad("origin must be an array [lon, lat]".into()));
    };
    if a.len() != 2 {
        return Err(bad(format!("origin must be [lon, lat] (has {} elements)", a.len())));
    }
    let mut o = [0.0; 2];
    for (k, n) in a.iter().enumerate() {
        if let Some(tok) = nonfinite_token(n) {
            return Err(bad(nonfinite_problem(tok)));
        }
        o[k] = n.as_f64().ok_or_else(|| bad(format!("origin element is not a number ({n})")))?;
    }
    check_lonlat(o[0], o[1]).map_err(bad)?;
    Ok(o)
}

/// ParseOptions.origin, else properties.origin (collection, then field features), else the
/// centre of the bounding box of the field's exterior vertices.
fn choose_origin(
    opts: &ParseOptions,
    coll: Option<&JsonObject>,
    items: &[Item],
    rings: &[Vec<Vec<InRing>>],
) -> Result<[f64; 2]> {
    if let Some(o) = opts.origin {
        check_lonlat(o[0], o[1]).map_err(|p| AgriError::option("origin", p))?;
        return Ok(o);
    }
    if let Some(v) = coll.and_then(|p| p.get("origin")) {
        return read_origin(v, "collection, properties.origin");
    }
    for it in items.iter().filter(|i| i.role == Role::Field) {
        if let Some(v) = it.props.get("origin") {
            return read_origin(v, &format!("{}, properties.origin", it.base));
        }
    }
    let mut lons = Vec::new();
    let (mut lat_min, mut lat_max) = (f64::INFINITY, f64::NEG_INFINITY);
    for (it, polys) in items.iter().zip(rings) {
        if it.role != Role::Field {
            continue;
        }
        for ext in polys.iter().filter_map(|p| p.first()) {
            for c in &ext.pts {
                lons.push(c.x);
                lat_min = lat_min.min(c.y);
                lat_max = lat_max.max(c.y);
            }
        }
    }
    let lon_min = lons.iter().copied().fold(f64::INFINITY, f64::min);
    let lon_max = lons.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if !(lon_min.is_finite() && lat_min.is_finite()) {
        return Err(AgriError::field("field has no vertices", TOP));
    }
    let mut lon = (lon_min + lon_max) / 2.0;
    if lon_max - lon_min > 180.0 {
        // Across the antimeridian: the box that does not go round the world.
        let shifted = |x: f64| if x < 0.0 { x + 360.0 } else { x };
        let smin = lons.iter().copied().map(shifted).fold(f64::INFINITY, f64::min);
        let smax = lons.iter().copied().map(shifted).fold(f64::NEG_INFINITY, f64::max);
        lon = (smin + smax) / 2.0;
        if lon > 180.0 {
            lon -= 360.0;
        }
    }
    Ok([lon, (lat_min + lat_max) / 2.0])
}

/// Refuses a given origin whose nearest field vertex is farther than `max_m` and than the
/// frame's radius: the field would not project (each vertex would be refused as far from the
/// origin), and the mistake is the origin's. The azimuthal equidistant frame keeps distances
/// from its origin, so a vertex's distance is its local coordinates' length.
fn origin_near_vertices(frame: &LocalFrame, items: &[Item], rings: &[Vec<Vec<InRing>>], max_m: f64) -> Result<()> {
    let mut nearest = f64::INFINITY;
    for (it, polys) in items.iter().zip(rings) {
        if it.role == Role::Field {
            for ext in polys.iter().filter_map(|p| p.first()) {
                for c in &ext.pts {
                    let l = frame.to_local(*c);
                    nearest = nearest.min(l.x.hypot(l.y));
                }
            }
        }
    }
    if nearest > MAX_FRAME_RADIUS_M && nearest > max_m {
        let words = crate::field::reach::distance_words(nearest);
        return Err(crate::field::reach::far_error("origin", &words, max_m));
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// Rings

/// A position's numbers: finite, and lon/lat in range or local metres of a sane size.
fn check_input_coord(x: f64, y: f64, crs: Crs) -> std::result::Result<(), String> {
    match crs {
        Crs::LonLat => check_lonlat(x, y),
        Crs::Local => {
            if !(x.is_finite() && y.is_finite()) {
                Err("coordinate is NaN or infinite".to_string())
            } else if x.abs() > MAX_LOCAL_COORD_M || y.abs() > MAX_LOCAL_COORD_M {
                Err(format!("local coordinate beyond {MAX_LOCAL_COORD_M:e} m: not metres"))
            } else {
                Ok(())
            }
        }
    }
}

/// Input checks on one ring (closed, finite, in range, three distinct vertices), then its
/// vertices open and without consecutive repeats.
fn prepare_ring(positions: &[Position], label: String, crs: Crs) -> Result<InRing> {
    if positions.is_empty() {
        return Err(AgriError::field("empty ring", label));
    }
    let mut pts = Vec::with_capacity(positions.len());
    for (i, p) in positions.iter().enumerate() {
        let at = || format!("{label}, vertex {i}");
        let [x, y] = xy(p).ok_or_else(|| AgriError::field("position needs 2 numbers [x, y]", at()))?;
        check_input_coord(x, y, crs).map_err(|prob| AgriError::field(prob, at()))?;
        pts.push(Coord { x, y });
    }
    let last = pts.len() - 1;
    if pts.first() != pts.last() {
        return Err(AgriError::field(
            "ring not closed (GeoJSON repeats the first position at the end)",
            format!("{label}, vertex {last}"),
        ));
    }
    let mut sorted = pts.clone();
    sorted.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    sorted.dedup();
    if sorted.len() < 3 {
        return Err(AgriError::field(format!("fewer than 3 distinct vertices ({})", sorted.len()), label));
    }
    pts.truncate(last);
    let mut index: Vec<usize> = (0..pts.len()).collect();
    remove_repeats(&mut pts, &mut index);
    // Edges are straight in the input coordinates (RFC 7946 §3.1.1): a ring on one line there
    // has no area, even though the projection of its vertices may bend it (a parallel does).
    if let [p0, p1, ..] = pts[..] {
        if pts.iter().all(|&p| orient(p0, p1, p) == Orientation::Collinear) {
            return Err(AgriError::field("zero-area ring (all vertices on one line)", label));
        }
    }
    Ok(InRing { pts, index, label })
}

/// Input coordinates to local metres (`-0.0` made `0.0`), refusing points far from the origin.
fn to_local(frame: &LocalFrame, c: Coord<f64>, loc: &str) -> Result<Coord<f64>> {
    let l = frame.to_local(c);
    let l = Coord { x: l.x + 0.0, y: l.y + 0.0 };
    if frame.is_geodetic() {
        let d = l.x.hypot(l.y);
        if !d.is_finite() || d > MAX_FRAME_RADIUS_M {
            return Err(AgriError::field(
                format!(
                    "{:.0} km from the local frame's origin (at most {:.0} km): the origin is far from the \
                     field, or the field is too large for one local frame",
                    d / 1000.0,
                    MAX_FRAME_RADIUS_M / 1000.0
                ),
                loc.to_string(),
            ));
        }
    }
    Ok(l)
}

fn project_ring(frame: &LocalFrame, r: &InRing) -> Result<Ring> {
    let mut pts = Vec::with_capacity(r.pts.len());
    for (k, c) in r.pts.iter().enumerate() {
        let i = r.index.get(k).copied().unwrap_or(k);
        pts.push(to_local(frame, *c, &format!("{}, vertex {i}", r.label))?);
    }
    let mut index = r.index.clone();
    remove_repeats(&mut pts, &mut index);
    Ok(Ring { pts, label: r.label.clone(), input_index: index })
}
