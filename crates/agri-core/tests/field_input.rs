//! Field input from GeoJSON: every refusal names its problem and location; real fields parse.

use agri_core::field::{parse_field_geojson, validate_field, LocalFrame, ObstacleShape, ParseOptions};
use agri_core::AgriError;
use geo::{Area, Coord};
use serde_json::{json, Value};

// ---------------------------------------------------------------------------------------------
// Helpers

/// A closed counter-clockwise rectangle `[lon, lat]` (or metres).
fn rect(x0: f64, y0: f64, w: f64, h: f64) -> Vec<[f64; 2]> {
    vec![[x0, y0], [x0 + w, y0], [x0 + w, y0 + h], [x0, y0 + h], [x0, y0]]
}

/// The test field: about 700 m x 550 m near 10° E, 50° N.
const LON: f64 = 10.0;
const LAT: f64 = 50.0;
fn field_ring() -> Vec<[f64; 2]> {
    rect(LON, LAT, 0.01, 0.005)
}

fn feature(role: Option<&str>, geometry: Value) -> Value {
    let props = match role {
        Some(r) => json!({ "role": r }),
        None => json!({}),
    };
    json!({ "type": "Feature", "properties": props, "geometry": geometry })
}

fn polygon(rings: &[Vec<[f64; 2]>]) -> Value {
    json!({ "type": "Polygon", "coordinates": rings })
}

fn collection(features: Vec<Value>) -> String {
    json!({ "type": "FeatureCollection", "features": features }).to_string()
}

fn parse(text: &str) -> agri_core::Result<agri_core::field::FieldInput> {
    parse_field_geojson(text, &ParseOptions::default())
}

/// Asserts an `InvalidField` and returns (problem, location).
#[track_caller]
fn refused(text: &str) -> (String, String) {
    match parse(text) {
        Err(AgriError::InvalidField { problem, location }) => (problem, location),
        other => panic!("expected InvalidField, got {other:?}\nfor {text}"),
    }
}

#[track_caller]
fn assert_refused(text: &str, problem_has: &str, location: &str) {
    let (p, l) = refused(text);
    assert!(p.contains(problem_has), "problem {p:?} lacks {problem_has:?}");
    assert_eq!(l, location, "location (problem was {p:?})");
}

fn with_field(extra: Vec<Value>) -> String {
    let mut f = vec![feature(None, polygon(&[field_ring()]))];
    f.extend(extra);
    collection(f)
}

// ---------------------------------------------------------------------------------------------
// Refusals, one per case

#[test]
fn not_json() {
    let (p, l) = refused("{\"type\": \"Feature\",\n  oops }");
    assert!(p.starts_with("not JSON"), "{p}");
    assert_eq!(l, "line 2, column 3");
    assert!(refused("").0.starts_with("not JSON"));
}

#[test]
fn not_geojson() {
    assert_refused("[1, 2]", "not GeoJSON", "top level");
    assert_refused(r#"{"features": []}"#, "not GeoJSON", "top level");
    assert_refused(r#"{"type": "Fature"}"#, "unknown type", "top level");
    assert_refused(r#"{"type": "FeatureCollection"}"#, "features", "top level");
    let f = json!({"type": "Feature", "properties": {}, "geometry": {"type": "Polygon"}});
    assert_refused(&collection(vec![f]), "no \"coordinates\"", "feature 0 (field)");
    let f = json!({"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": [[1, 2]]}});
    assert_refused(&collection(vec![f]), "position must be an array", "feature 0 (field), exterior ring, vertex 0");
    let f =
        json!({"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": [[[1, 2], [1]]]}});
    assert_refused(&collection(vec![f]), "2 numbers", "feature 0 (field), exterior ring, vertex 1");
    let f = json!({"type": "Feature", "properties": {}, "geometry": {"type": "Polygon", "coordinates": [[[1, 2], ["x", 3]]]}});
    assert_refused(&collection(vec![f]), "not a number", "feature 0 (field), exterior ring, vertex 1");
    let f = json!({"type": "Thing", "properties": {}, "geometry": null});
    assert_refused(&collection(vec![with_feature_ok(), f]), "expected a Feature", "feature 1");
    let f = json!({"type": "Feature", "properties": {}, "geometry": null});
    assert_refused(&collection(vec![f]), "no geometry", "feature 0 (field)");
}

fn with_feature_ok() -> Value {
    feature(None, polygon(&[field_ring()]))
}

#[test]
fn wrong_geometry_type_for_role() {
    let line = json!({"type": "LineString", "coordinates": [[LON, LAT], [LON + 0.01, LAT]]});
    assert_refused(
        &collection(vec![feature(None, line.clone())]),
        "wrong geometry type LineString for role \"field\"",
        "feature 0 (field)",
    );
    let pt = json!({"type": "Point", "coordinates": [LON, LAT]});
    assert_refused(
        &with_field(vec![feature(Some("no_spray"), pt.clone())]),
        "wrong geometry type Point",
        "feature 1 (no_spray)",
    );
    assert_refused(
        &collection(vec![feature(Some("field"), pt.clone())]),
        "wrong geometry type Point",
        "feature 0 (field)",
    );
    assert_refused(
        &with_field(vec![feature(Some("obstacle"), line)]),
        "wrong geometry type LineString",
        "feature 1 (obstacle)",
    );
    assert_refused(&pt.to_string(), "wrong geometry type Point for the field", "geometry (field)");
    let gc = json!({"type": "GeometryCollection", "geometries": []});
    assert_refused(&gc.to_string(), "wrong geometry type GeometryCollection", "geometry (field)");
}

#[test]
fn unknown_role() {
    let mut f = feature(None, polygon(&[rect(LON + 0.001, LAT + 0.001, 0.001, 0.001)]));
    f["properties"]["role"] = json!("no-spray");
    assert_refused(&with_field(vec![f]), "unknown role \"no-spray\"", "feature 1, properties.role");
}

#[test]
fn unclosed_ring() {
    let mut r = field_ring();
    r.pop();
    assert_refused(&polygon(&[r]).to_string(), "not closed", "geometry (field), exterior ring, vertex 3");
}

#[test]
fn fewer_than_three_distinct_vertices() {
    let a = [LON, LAT];
    let b = [LON + 0.01, LAT];
    let r = vec![a, b, b, a, b, a];
    assert_refused(&polygon(&[r]).to_string(), "fewer than 3 distinct vertices (2)", "geometry (field), exterior ring");
    let h = vec![[LON + 0.002, LAT + 0.001], [LON + 0.002, LAT + 0.001], [LON + 0.002, LAT + 0.001]];
    assert_refused(
        &polygon(&[field_ring(), h]).to_string(),
        "fewer than 3 distinct",
        "geometry (field), interior ring 1",
    );
}

#[test]
fn nan_and_infinite_numbers() {
    let text = polygon(&[field_ring()]).to_string();
    // Vertex 2 is [10.01, 50.005]; write its latitude as NaN.
    let nan = text.replacen("50.005", "NaN", 1);
    assert_ne!(nan, text);
    assert_refused(&nan, "NaN or infinite number `NaN`", "geometry (field), exterior ring, vertex 2");
    let inf = text.replacen("50.005", "-Infinity", 1);
    assert_refused(&inf, "`-Infinity`", "geometry (field), exterior ring, vertex 2");
    let big = text.replacen("50.005", "1e999", 1);
    assert_refused(&big, "`1e999`", "geometry (field), exterior ring, vertex 2");
    // In a property that nothing reads, NaN is harmless.
    let mut f = feature(None, polygon(&[field_ring()]));
    f["properties"]["area_ha"] = json!("@@");
    let text = collection(vec![f]).replace("\"@@\"", "NaN");
    assert!(parse(&text).is_ok(), "{text}");
}

#[test]
fn lon_lat_out_of_range_or_swapped() {
    let mut r = field_ring();
    r[1] = [190.0, LAT];
    assert_refused(
        &polygon(&[r]).to_string(),
        "longitude 190 out of range",
        "geometry (field), exterior ring, vertex 1",
    );
    let mut r = field_ring();
    r[2] = [100.0, 95.0];
    assert_refused(&polygon(&[r]).to_string(), "latitude 95 out of range", "geometry (field), exterior ring, vertex 2");
    // A field near 120° E, 30° N written [lat, lon].
    let swapped: Vec<[f64; 2]> = rect(120.0, 30.0, 0.01, 0.01).iter().map(|p| [p[1], p[0]]).collect();
    assert_refused(
        &polygon(&[swapped]).to_string(),
        "lon/lat apparently swapped",
        "geometry (field), exterior ring, vertex 0",
    );
}

#[test]
fn self_intersecting_ring() {
    let bowtie = vec![[LON, LAT], [LON + 0.01, LAT + 0.01], [LON + 0.01, LAT], [LON, LAT + 0.01], [LON, LAT]];
    let (p, l) = refused(&polygon(&[bowtie]).to_string());
    assert!(p.contains("self-intersecting") && p.contains("vertex 0 to 1") && p.contains("vertex 2 to 3"), "{p}");
    assert_eq!(l, "geometry (field), exterior ring, vertex 0");
    // In a hole of a MultiPolygon's second polygon.
    let hole = vec![
        [LON + 0.002, LAT + 0.001],
        [LON + 0.004, LAT + 0.003],
        [LON + 0.004, LAT + 0.001],
        [LON + 0.002, LAT + 0.003],
        [LON + 0.002, LAT + 0.001],
    ];
    let mp =
        json!({"type": "MultiPolygon", "coordinates": [[rect(LON - 0.02, LAT, 0.01, 0.01)], [field_ring(), hole]]});
    let (p, l) = refused(&collection(vec![feature(None, mp)]));
    assert!(p.contains("self-intersecting"), "{p}");
    assert_eq!(l, "feature 0 (field), polygon 1, interior ring 1, vertex 0");
}

#[test]
fn ring_touching_itself_at_a_vertex() {
    // Two squares joined at one corner, as one ring.
    let (x, y, d) = (LON, LAT, 0.002);
    let r = vec![
        [x, y],
        [x + d, y],
        [x + d, y + d],
        [x + 2. * d, y + d],
        [x + 2. * d, y + 2. * d],
        [x + d, y + 2. * d],
        [x + d, y + d],
        [x, y + d],
        [x, y],
    ];
    let (p, l) = refused(&polygon(&[r]).to_string());
    assert!(p.contains("touches itself") && p.contains("vertex 6") && p.contains("vertex 2"), "{p}");
    assert_eq!(l, "geometry (field), exterior ring, vertex 2");
}

#[test]
fn zero_area_ring() {
    let line = vec![[LON, LAT], [LON + 0.01, LAT], [LON + 0.02, LAT], [LON, LAT]];
    assert_refused(&polygon(&[line]).to_string(), "zero-area", "geometry (field), exterior ring");
    // A real sliver: 1 km long, 1e-9 m high (area 5e-7 m²): decided in metres.
    let sliver = vec![[0.0, 0.0], [1000.0, 0.0], [500.0, 1e-9], [0.0, 0.0]];
    let mut f = feature(None, polygon(&[sliver]));
    f["properties"]["crs"] = json!("local");
    assert_refused(&collection(vec![f]), "zero-area", "feature 0 (field), exterior ring");
}

#[test]
fn hole_wholly_outside_the_field() {
    let hole = rect(LON + 0.02, LAT, 0.001, 0.001);
    assert_refused(
        &polygon(&[field_ring(), hole]).to_string(),
        "hole wholly outside",
        "geometry (field), interior ring 1",
    );
}

#[test]
fn obstacle_or_no_spray_wholly_outside_the_field() {
    let far = polygon(&[rect(LON + 0.02, LAT, 0.001, 0.001)]);
    assert_refused(
        &with_field(vec![feature(Some("obstacle"), far.clone())]),
        "obstacle wholly outside",
        "feature 1 (obstacle), exterior ring",
    );
    assert_refused(
        &with_field(vec![feature(Some("no_spray"), far)]),
        "no-spray zone wholly outside",
        "feature 1 (no_spray), exterior ring",
    );
    let mut pole = feature(Some("obstacle"), json!({"type": "Point", "coordinates": [LON + 0.02, LAT]}));
    pole["properties"]["radius_m"] = json!(5.0);
    assert_refused(&with_field(vec![pole]), "obstacle wholly outside", "feature 1 (obstacle)");
}

#[test]
fn holes_overlapping_each_other() {
    let h1 = rect(LON + 0.002, LAT + 0.001, 0.002, 0.002);
    let h2 = rect(LON + 0.003, LAT + 0.001, 0.002, 0.002);
    let (p, l) = refused(&polygon(&[field_ring(), h1, h2]).to_string());
    assert!(p.contains("holes overlap") && p.contains("interior ring 1"), "{p}");
    assert_eq!(l, "geometry (field), interior ring 2");
}

#[test]
fn empty_collection() {
    assert_refused(&collection(vec![]), "empty FeatureCollection", "top level");
}

#[test]
fn no_field_feature() {
    let z = feature(Some("no_spray"), polygon(&[field_ring()]));
    assert_refused(&collection(vec![z]), "no field feature", "top level");
}

#[test]
fn point_obstacle_radius() {
    let pt = json!({"type": "Point", "coordinates": [LON + 0.005, LAT + 0.002]});
    let loc = "feature 1 (obstacle), properties.radius_m";
    let pole = feature(Some("obstacle"), pt.clone());
    assert_refused(&with_field(vec![pole.clone()]), "needs properties.radius_m", loc);
    for (r, msg) in
        [(json!(0.0), "must be positive"), (json!(-2), "must be positive"), (json!("3"), "must be a number")]
    {
        let mut p = pole.clone();
        p["properties"]["radius_m"] = r;
        assert_refused(&with_field(vec![p]), msg, loc);
    }
    let mut p = pole;
    p["properties"]["radius_m"] = json!("@@");
    let text = with_field(vec![p]).replace("\"@@\"", "Infinity");
    assert_refused(&text, "radius_m is NaN or infinite", loc);
}

// ---------------------------------------------------------------------------------------------
// Frame and options

#[test]
fn conflicting_or_unknown_crs() {
    let mut f = feature(None, polygon(&[rect(0.0, 0.0, 100.0, 100.0)]));
    f["properties"]["crs"] = json!("local");
    let mut z = feature(Some("no_spray"), polygon(&[rect(10.0, 10.0, 5.0, 5.0)]));
    z["properties"]["crs"] = json!("EPSG:4326");
    assert_refused(
        &collection(vec![f.clone(), z]),
        "conflicting properties.crs",
        "feature 1 (no_spray), properties.crs",
    );
    f["properties"]["crs"] = json!("EPSG:32632");
    assert_refused(&collection(vec![f]), "unsupported properties.crs", "feature 0 (field), properties.crs");
    let legacy = json!({"type": "FeatureCollection", "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:EPSG::32632"}}, "features": [with_feature_ok()]});
    assert_refused(&legacy.to_string(), "EPSG::32632", "top level, crs");
    let legacy = json!({"type": "FeatureCollection", "crs": {"type": "name", "properties": {"name": "urn:ogc:def:crs:OGC:1.3:CRS84"}}, "features": [with_feature_ok()]});
    assert!(parse(&legacy.to_string()).is_ok());
}

#[test]
fn origin_choice() {
    // Default: the centre of the bounding box of the field's vertices.
    let fi = parse(&with_field(vec![])).unwrap();
    match fi.frame {
        LocalFrame::Geodetic { origin } => {
            assert!(
                (origin[0] - (LON + 0.005)).abs() < 1e-12 && (origin[1] - (LAT + 0.0025)).abs() < 1e-12,
                "{origin:?}"
            )
        }
        f => panic!("{f:?}"),
    }
    // properties.origin on the collection, then ParseOptions.origin over it.
    let mut c: Value = serde_json::from_str(&with_field(vec![])).unwrap();
    c["properties"] = json!({"origin": [LON, LAT], "name": "Nordfeld"});
    let text = c.to_string();
    let fi = parse(&text).unwrap();
    assert_eq!(fi.frame, LocalFrame::Geodetic { origin: [LON, LAT] });
    assert_eq!(fi.name.as_deref(), Some("Nordfeld"));
    let first = fi.field.boundary.0[0].exterior().0.iter().copied().fold(f64::INFINITY, |m, c| m.min(c.x.hypot(c.y)));
    assert!(first < 1e-6, "the origin is a vertex: {first}");
    let opts = ParseOptions::default().with_origin(Some([LON + 0.01, LAT]));
    assert_eq!(parse_field_geojson(&text, &opts).unwrap().frame, LocalFrame::Geodetic { origin: [LON + 0.01, LAT] });
    // Bad origins.
    match parse_field_geojson(&text, &ParseOptions::default().with_origin(Some([f64::NAN, 0.0]))) {
        Err(AgriError::InvalidOptions { option, .. }) => assert_eq!(option, "origin"),
        other => panic!("{other:?}"),
    }
    c["properties"] = json!({"origin": [LAT, 120.0]});
    assert_refused(&c.to_string(), "apparently swapped", "collection, properties.origin");
    // An origin 300 km away: the field would not be in a flat frame any more, and the origin is
    // the mistake (issue 25: it is refused as the option, naming the distance).
    let opts = ParseOptions::default().with_origin(Some([LON + 4.0, LAT]));
    match parse_field_geojson(&with_field(vec![]), &opts) {
        Err(AgriError::InvalidOptions { option, problem }) => {
            assert_eq!(option, "origin");
            assert!(problem.contains("km from the field") && problem.contains("5.0 km allowed"), "{problem}");
        }
        other => panic!("{other:?}"),
    }
    // Raised past the frame's radius, the vertices are refused as before.
    let opts = opts.with_max_origin_distance(1e6);
    match parse_field_geojson(&with_field(vec![]), &opts) {
        Err(AgriError::InvalidField { problem, location }) => {
            assert!(problem.contains("km from the local frame's origin"), "{problem}");
            assert_eq!(location, "feature 0 (field), exterior ring, vertex 0");
        }
        other => panic!("{other:?}"),
    }
    // 10 km off: refused at the default, accepted with the limit raised.
    let ten_km = ParseOptions::default().with_origin(Some([LON, LAT + 0.1]));
    match parse_field_geojson(&with_field(vec![]), &ten_km) {
        Err(AgriError::InvalidOptions { option, problem }) => {
            assert_eq!(option, "origin");
            assert!(problem.contains(" km from the field"), "{problem}");
        }
        other => panic!("{other:?}"),
    }
    assert!(parse_field_geojson(&with_field(vec![]), &ten_km.with_max_origin_distance(20_000.0)).is_ok());
}

#[test]
fn local_crs_is_used_as_is() {
    let ext = vec![[0.5, 0.25], [120.0, 0.25], [120.0, 80.0], [60.0, 100.0], [0.5, 80.0], [0.5, 0.25]];
    let hole = vec![[10.0, 10.0], [10.0, 20.0], [20.0, 20.0], [20.0, 10.0], [10.0, 10.0]];
    let mut f = feature(None, polygon(&[ext.clone(), hole.clone()]));
    f["properties"]["crs"] = json!("local");
    let fi = parse(&collection(vec![f])).unwrap();
    assert_eq!(fi.frame, LocalFrame::Local);
    let got: Vec<[f64; 2]> = fi.field.boundary.0[0].exterior().0.iter().map(|c| [c.x, c.y]).collect();
    assert_eq!(got, ext, "counter-clockwise input keeps its order and values");
    // Also on the collection; ParseOptions.origin is then ignored.
    let c = json!({"type": "FeatureCollection", "properties": {"crs": "local"}, "features": [feature(None, polygon(&[ext.clone(), hole.clone()]))]});
    let fi = parse_field_geojson(&c.to_string(), &ParseOptions::default().with_origin(Some([LON, LAT]))).unwrap();
    assert_eq!(fi.frame, LocalFrame::Local);
    // The clockwise hole comes out counter-clockwise, same vertices.
    let ObstacleShape::Polygon(h) = &fi.field.obstacles[0].shape else { panic!() };
    assert!(h.signed_area() > 0.0);
    assert_eq!(h.unsigned_area(), 100.0);
    assert_eq!(fi.field.obstacles[0].source, "feature 0 (field) ring 1");
}

#[test]
fn metres_not_degrees_decide() {
    // A 0.5 m x 0.5 m hole: 0.25 m², about 3e-11 square degrees. Accepted: area tests are in m².
    let d = 0.5 / 111_320.0;
    let hole = rect(LON + 0.003, LAT + 0.002, d / LAT.to_radians().cos(), d);
    let fi = parse(&polygon(&[field_ring(), hole]).to_string()).unwrap();
    let ObstacleShape::Polygon(h) = &fi.field.obstacles[0].shape else { panic!() };
    assert!((h.unsigned_area() - 0.25).abs() < 0.01, "{}", h.unsigned_area());
    // The field's area in m² matches the geodesic area (0.01° x 0.005° at 50° N ≈ 39.9 ha).
    let a = fi.field.boundary.unsigned_area();
    assert!((a - 398_700.0).abs() < 2_000.0, "{a}");
}

// ---------------------------------------------------------------------------------------------
// Shapes

#[test]
fn point_obstacles() {
    let at = [LON + 0.005, LAT + 0.002];
    let mut pole = feature(Some("obstacle"), json!({"type": "Point", "coordinates": at}));
    pole["properties"]["radius_m"] = json!(1.5);
    let fi = parse(&with_field(vec![pole])).unwrap();
    assert_eq!(fi.field.obstacles.len(), 1);
    let ob = &fi.field.obstacles[0];
    assert_eq!(ob.source, "feature 1 (obstacle)");
    match ob.shape {
        ObstacleShape::Circle { centre, radius } => {
            assert_eq!(radius, 1.5);
            let want = fi.frame.to_local(Coord { x: at[0], y: at[1] });
            assert!((centre.x - want.x).abs() < 1e-9 && (centre.y - want.y).abs() < 1e-9);
            let back = fi.frame.to_input(centre);
            assert!((back.x - at[0]).abs() < 1e-9 && (back.y - at[1]).abs() < 1e-9);
        }
        ref s => panic!("{s:?}"),
    }
    // Its position is checked like a ring's.
    let mut pole = feature(Some("obstacle"), json!({"type": "Point", "coordinates": [LAT, 100.0]}));
    pole["properties"]["radius_m"] = json!(1.0);
    assert_refused(&with_field(vec![pole]), "apparently swapped", "feature 1 (obstacle), point");
    // A pole just outside the field whose disc reaches in is kept (the planner clips).
    let mut pole = feature(Some("obstacle"), json!({"type": "Point", "coordinates": [LON - 0.00001, LAT + 0.002]}));
    pole["properties"]["radius_m"] = json!(2.0);
    assert!(parse(&with_field(vec![pole])).is_ok());
}

#[test]
fn multipolygon_fields_and_several_field_features() {
    let hole = rect(LON + 0.002, LAT + 0.001, 0.001, 0.001);
    let mp =
        json!({"type": "MultiPolygon", "coordinates": [[rect(LON - 0.02, LAT, 0.01, 0.01)], [field_ring(), hole]]});
    let fi = parse(&collection(vec![feature(None, mp.clone())])).unwrap();
    assert_eq!(fi.field.boundary.0.len(), 2);
    assert_eq!(fi.field.obstacles.len(), 1);
    assert_eq!(fi.field.obstacles[0].source, "feature 0 (field) polygon 1 ring 1");
    assert!(fi.field.boundary.0.iter().all(|p| p.interiors().is_empty() && p.signed_area() > 0.0));
    // Bare MultiPolygon.
    assert_eq!(parse(&mp.to_string()).unwrap().field.boundary.0.len(), 2);
    // Two field features, one of them "field" explicitly.
    let two = collection(vec![
        feature(None, polygon(&[field_ring()])),
        feature(Some("field"), polygon(&[rect(LON + 0.02, LAT, 0.01, 0.01)])),
    ]);
    assert_eq!(parse(&two).unwrap().field.boundary.0.len(), 2);
    // Adjacent parts sharing an edge are fine; overlapping parts are not.
    let adj = collection(vec![
        feature(None, polygon(&[field_ring()])),
        feature(None, polygon(&[rect(LON + 0.01, LAT, 0.01, 0.005)])),
    ]);
    assert!(parse(&adj).is_ok());
    let over = collection(vec![
        feature(None, polygon(&[field_ring()])),
        feature(None, polygon(&[rect(LON + 0.005, LAT, 0.01, 0.005)])),
    ]);
    assert_refused(&over, "field parts overlap", "feature 1 (field), exterior ring");
    // An empty MultiPolygon.
    let empty = json!({"type": "MultiPolygon", "coordinates": []});
    assert_refused(&collection(vec![feature(None, empty)]), "no polygons", "feature 0 (field)");
}

#[test]
fn zones_holes_and_allowed_contacts() {
    let ob = feature(
        Some("obstacle"),
        polygon(&[rect(LON + 0.001, LAT + 0.001, 0.001, 0.001), rect(LON + 0.0012, LAT + 0.0012, 0.0002, 0.0002)]),
    );
    // No-spray zone partly outside, and one touching the boundary from outside.
    let ns = feature(Some("no_spray"), polygon(&[rect(LON + 0.009, LAT + 0.001, 0.005, 0.001)]));
    let ns2 = feature(Some("no_spray"), polygon(&[rect(LON - 0.001, LAT + 0.001, 0.001, 0.001)]));
    let fi = parse(&with_field(vec![ob, ns, ns2])).unwrap();
    assert_eq!(fi.field.obstacles.len(), 1, "the obstacle's own hole is ignored");
    assert_eq!(fi.field.obstacles[0].source, "feature 1 (obstacle)");
    assert_eq!(fi.field.no_spray.len(), 2);
    // Holes touching the exterior, partly outside, touching each other, collinear vertices.
    let h1 = rect(LON, LAT + 0.001, 0.001, 0.001);
    let h2 = rect(LON + 0.001, LAT + 0.001, 0.001, 0.001);
    let h3 = rect(LON + 0.009, LAT + 0.004, 0.002, 0.002);
    let ext = vec![
        [LON, LAT],
        [LON + 0.005, LAT],
        [LON + 0.01, LAT],
        [LON + 0.01, LAT + 0.005],
        [LON, LAT + 0.005],
        [LON, LAT],
    ];
    let fi = parse(&polygon(&[ext, h1, h2, h3]).to_string()).unwrap();
    assert_eq!(fi.field.obstacles.len(), 3);
    assert_eq!(fi.field.boundary.0[0].exterior().0.len(), 6, "collinear vertex kept");
}

#[test]
fn repeated_vertices_removed_and_clockwise_rings_turned() {
    let cw: Vec<[f64; 2]> = field_ring().into_iter().rev().collect();
    let mut r = vec![cw[0], cw[0]];
    r.extend_from_slice(&cw[1..3]);
    r.push(cw[2]);
    r.extend_from_slice(&cw[3..]);
    r.push(cw[0]);
    let fi = parse(&polygon(&[r]).to_string()).unwrap();
    let ext = fi.field.boundary.0[0].exterior();
    assert_eq!(ext.0.len(), 5, "4 vertices and the closing one");
    assert!(fi.field.boundary.0[0].signed_area() > 0.0);
    validate_field(&fi.field).unwrap();
}

#[test]
fn validate_field_on_a_model() {
    let fi = parse(&polygon(&[field_ring(), rect(LON + 0.002, LAT + 0.001, 0.001, 0.001)]).to_string()).unwrap();
    validate_field(&fi.field).unwrap();
    let mut bad = fi.field.clone();
    bad.obstacles[0].shape = ObstacleShape::Circle { centre: Coord { x: 1e6, y: 0.0 }, radius: 1.0 };
    match validate_field(&bad) {
        Err(AgriError::InvalidField { problem, location }) => {
            assert!(problem.contains("wholly outside"), "{problem}");
            assert_eq!(location, "geometry (field) ring 1");
        }
        other => panic!("{other:?}"),
    }
}

// ---------------------------------------------------------------------------------------------
// Real fields and size

fn fields_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fields")
}

fn real_fields() -> Vec<(String, String)> {
    let mut v: Vec<(String, String)> = std::fs::read_dir(fields_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "geojson"))
        .map(|p| (p.file_stem().unwrap().to_string_lossy().into_owned(), std::fs::read_to_string(&p).unwrap()))
        .collect();
    v.sort();
    v
}

#[test]
fn all_real_fields_parse_and_validate() {
    let index: Value =
        serde_json::from_str(&std::fs::read_to_string(fields_dir().join("index.json")).unwrap()).unwrap();
    let fields = real_fields();
    assert_eq!(fields.len(), 55);
    let mut failures = Vec::new();
    for (name, text) in &fields {
        let fi = match parse(text) {
            Ok(fi) => fi,
            Err(e) => {
                failures.push(format!("{name}: {e}"));
                continue;
            }
        };
        validate_field(&fi.field).unwrap();
        let meta = index.as_array().unwrap().iter().find(|m| m["name"] == name.as_str()).unwrap();
        assert_eq!(fi.name.as_deref(), Some(name.as_str()));
        assert_eq!(fi.field.obstacles.len() as u64, meta["n_holes"].as_u64().unwrap(), "{name}");
        let verts: usize = fi.field.boundary.0.iter().map(|p| p.exterior().0.len() - 1).sum::<usize>()
            + fi.field
                .obstacles
                .iter()
                .map(|o| match &o.shape {
                    ObstacleShape::Polygon(p) => p.exterior().0.len() - 1,
                    ObstacleShape::Circle { .. } => 0,
                })
                .sum::<usize>();
        assert_eq!(verts as u64, meta["n_vertices"].as_u64().unwrap(), "{name}");
        let holes: f64 = fi
            .field
            .obstacles
            .iter()
            .map(|o| match &o.shape {
                ObstacleShape::Polygon(p) => p.unsigned_area(),
                ObstacleShape::Circle { .. } => 0.0,
            })
            .sum();
        let ha = (fi.field.boundary.unsigned_area() - holes) / 1e4;
        let want = meta["area_ha"].as_f64().unwrap();
        assert!((ha - want).abs() <= 1e-3 * want + 1e-3, "{name}: {ha} ha, index says {want}");
    }
    assert!(failures.is_empty(), "{} real fields refused:\n{}", failures.len(), failures.join("\n"));
}

#[test]
fn round_trip_to_local_and_back() {
    for (name, text) in real_fields() {
        let fi = parse(&text).unwrap();
        let v: Value = serde_json::from_str(&text).unwrap();
        let mut worst: f64 = 0.0;
        for ring in v["geometry"]["coordinates"].as_array().unwrap() {
            for p in ring.as_array().unwrap() {
                let c = Coord { x: p[0].as_f64().unwrap(), y: p[1].as_f64().unwrap() };
                let b = fi.frame.to_input(fi.frame.to_local(c));
                worst = worst.max((b.x - c.x).abs()).max((b.y - c.y).abs());
            }
        }
        assert!(worst < 1e-9, "{name}: {worst:e} deg");
    }
}

/// A star-shaped field of 100,000 vertices (every vertical line crosses thousands of its edges)
/// with a hole, in lon/lat: parsed, projected and validated quickly.
#[test]
fn hundred_thousand_vertices() {
    let n = 100_000;
    let (r_deg, c) = (0.01, [LON, LAT]);
    let k = 1.0 / LAT.to_radians().cos();
    let mut ring: Vec<[f64; 2]> = (0..n)
        .map(|i| {
            let a = i as f64 / n as f64 * std::f64::consts::TAU;
            let r = if i % 2 == 0 { r_deg } else { r_deg * 0.6 };
            [c[0] + r * a.cos() * k, c[1] + r * a.sin()]
        })
        .collect();
    ring.push(ring[0]);
    let hole = rect(LON - 0.001, LAT - 0.001, 0.002, 0.002);
    let text = polygon(&[ring.clone(), hole]).to_string();
    let t = std::time::Instant::now();
    let fi = parse(&text).unwrap();
    assert_eq!(fi.field.boundary.0[0].exterior().0.len(), n + 1);
    // The same with two vertices swapped: a crossing near the end is found.
    let mut bad = ring;
    bad.swap(n - 10, n - 8);
    let (p, _) = refused(&polygon(&[bad]).to_string());
    assert!(p.contains("self-intersecting"), "{p}");
    let s = t.elapsed().as_secs_f64();
    assert!(s < 30.0, "took {s} s");
    eprintln!("100k vertices twice: {s:.2} s");
}

// ---------------------------------------------------------------------------------------------
// No panic on any input

mod fuzz {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(400))]

        /// Damaged text: a slice of a valid file replaced by JSON-ish junk.
        #[test]
        fn damaged_text_never_panics(start in 0usize..400, len in 0usize..12, junk in "[\\[\\]{}\",:0-9eE.+-NaIfy ]{0,12}") {
            let text = with_field(vec![feature(Some("no_spray"), polygon(&[rect(LON + 0.001, LAT + 0.001, 0.002, 0.001)]))]);
            let s = start.min(text.len());
            let e = (s + len).min(text.len());
            let damaged = format!("{}{}{}", &text[..s], junk, &text[e..]);
            let _ = parse(&damaged);
        }

        /// Random rings (lon/lat and local): refused or valid, never a panic, and what is
        /// accepted passes `validate_field`.
        #[test]
        fn random_rings_are_refused_or_valid(pts in proptest::collection::vec((0u8..6, 0u8..6), 1..9), local in any::<bool>()) {
            let scale = if local { 10.0 } else { 0.001 };
            let (x0, y0) = if local { (0.0, 0.0) } else { (LON, LAT) };
            let mut ring: Vec<[f64; 2]> = pts.iter().map(|&(x, y)| [x0 + x as f64 * scale, y0 + y as f64 * scale]).collect();
            ring.push(ring[0]);
            let mut f = feature(None, polygon(&[ring]));
            if local {
                f["properties"]["crs"] = json!("local");
            }
            match parse(&collection(vec![f])) {
                Ok(fi) => {
                    prop_assert!(validate_field(&fi.field).is_ok());
                    prop_assert!(fi.field.boundary.0[0].signed_area() > 0.0);
                }
                Err(e) => prop_assert!(matches!(e, AgriError::InvalidField { .. }), "{e:?}"),
            }
        }
    }
}
