//! Shared helpers of the agri-formats tests.
#![allow(dead_code)]

use agri_formats::{import_field, list_fields, FieldEntry, Format, ImportError, ImportOptions, Imported, Input};
use geo::{Contains, Coord, Intersects, LineString, Polygon, Within};
use serde_json::Value;
use std::path::{Path, PathBuf};

/// The repository's `fields/raw/` folder.
pub fn raw(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fields/raw").join(name)
}

/// The repository's `fields/` folder.
pub fn fields(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fields").join(name)
}

/// A sibling lookup over a real folder, case-insensitive.
pub fn folder_siblings(dir: PathBuf) -> impl Fn(&str) -> Option<Vec<u8>> {
    move |name: &str| {
        for e in std::fs::read_dir(&dir).ok()?.flatten() {
            if e.file_name().to_string_lossy().eq_ignore_ascii_case(name) {
                return std::fs::read(e.path()).ok();
            }
        }
        None
    }
}

/// Imports a file of `fields/raw/` (with its folder as siblings).
pub fn import_raw(name: &str, opts: &ImportOptions) -> Result<Imported, ImportError> {
    import_path(&raw(name), opts)
}

/// Imports a file by path.
pub fn import_path(path: &Path, opts: &ImportOptions) -> Result<Imported, ImportError> {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let sib = folder_siblings(path.parent().unwrap().to_path_buf());
    let name = path.file_name().unwrap().to_string_lossy().to_string();
    import_field(&Input::with_siblings(&name, &bytes, &sib), opts)
}

/// Lists the fields of a file by path.
pub fn list_path(path: &Path) -> (Format, Vec<FieldEntry>) {
    let bytes = std::fs::read(path).unwrap();
    let sib = folder_siblings(path.parent().unwrap().to_path_buf());
    let name = path.file_name().unwrap().to_string_lossy().to_string();
    list_fields(&Input::with_siblings(&name, &bytes, &sib), &ImportOptions::default()).unwrap()
}

/// Options choosing one field.
pub fn pick(id: &str) -> ImportOptions {
    ImportOptions { partfield: Some(id.into()), ..ImportOptions::default() }
}

fn ring(v: &Value) -> Vec<[f64; 2]> {
    v.as_array().unwrap().iter().map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()]).collect()
}

fn area2(r: &[[f64; 2]]) -> f64 {
    r.windows(2).map(|w| w[0][0] * w[1][1] - w[1][0] * w[0][1]).sum()
}

fn poly(r: &[[f64; 2]]) -> Polygon<f64> {
    Polygon::new(LineString::from(r.iter().map(|p| Coord { x: p[0], y: p[1] }).collect::<Vec<_>>()), vec![])
}

/// Checks the output against the field GeoJSON contract: a FeatureCollection whose first
/// feature is the field (Polygon/MultiPolygon, closed rings of at least 4 positions, exterior
/// counter-clockwise, holes clockwise and inside), then obstacles (Polygon, or Point with a
/// positive radius_m), no-spray and sensitive Polygons, all lon/lat. Returns the field's
/// exterior rings.
pub fn check_contract(v: &Value) -> Vec<Vec<[f64; 2]>> {
    assert_eq!(v["type"], "FeatureCollection");
    let feats = v["features"].as_array().unwrap();
    assert!(!feats.is_empty());
    let f0 = &feats[0];
    assert_eq!(f0["properties"]["role"], "field", "the field feature comes first");
    let polys: Vec<Value> = match f0["geometry"]["type"].as_str().unwrap() {
        "Polygon" => vec![f0["geometry"]["coordinates"].clone()],
        "MultiPolygon" => f0["geometry"]["coordinates"].as_array().unwrap().clone(),
        t => panic!("field geometry {t}"),
    };
    let lonlat = v["properties"]["crs"] != "local";
    let mut exteriors = Vec::new();
    for p in &polys {
        let rings: Vec<Vec<[f64; 2]>> = p.as_array().unwrap().iter().map(ring).collect();
        for (k, r) in rings.iter().enumerate() {
            assert!(r.len() >= 4, "ring has at least 4 positions");
            assert_eq!(r.first(), r.last(), "ring is closed");
            assert!(r.iter().all(|q| q[0].is_finite() && q[1].is_finite()));
            if lonlat {
                assert!(r.iter().all(|q| q[0].abs() <= 180.0 && q[1].abs() <= 90.0), "lon/lat");
            }
            if k == 0 {
                assert!(area2(r) > 0.0, "exterior counter-clockwise");
            } else {
                assert!(area2(r) < 0.0, "hole clockwise");
                // A hole lies inside its exterior, or crosses it: such a ring is kept (its part
                // inside the field excluded) and warned of, never dropped.
                let (outer, hole) = (poly(&rings[0]), poly(r));
                assert!(
                    outer.contains(&hole) || (outer.intersects(&hole) && !outer.is_within(&hole)),
                    "hole inside its exterior, or crossing it"
                );
            }
        }
        exteriors.push(rings[0].clone());
    }
    for f in &feats[1..] {
        let role = f["properties"]["role"].as_str().unwrap();
        assert!(role == "obstacle" || role == "no_spray" || role == "sensitive", "role {role}");
        match f["geometry"]["type"].as_str().unwrap() {
            "Polygon" => {
                let r = ring(&f["geometry"]["coordinates"][0]);
                assert!(r.len() >= 4 && r.first() == r.last());
            }
            "LineString" => {
                assert_eq!(role, "sensitive", "only a sensitive area is a line");
                assert!(f["geometry"]["coordinates"].as_array().unwrap().len() >= 2);
            }
            "Point" => {
                assert_eq!(role, "obstacle");
                assert!(f["properties"]["radius_m"].as_f64().unwrap() > 0.0);
            }
            t => panic!("extra geometry {t}"),
        }
    }
    // The project's own parser takes it, once it exists (it says "not implemented" until then).
    let text = serde_json::to_string(v).unwrap();
    match agri_core::field::parse_field_geojson(&text, &Default::default()) {
        Ok(_) => {}
        Err(agri_core::AgriError::Internal(_)) => {}
        Err(e) => panic!("the field parser refuses the import: {e}"),
    }
    exteriors
}

/// Number of features by role.
pub fn count_role(v: &Value, role: &str) -> usize {
    v["features"].as_array().unwrap().iter().filter(|f| f["properties"]["role"] == role).count()
}

/// Holes of the field.
pub fn n_holes(v: &Value) -> usize {
    let g = &v["features"][0]["geometry"];
    match g["type"].as_str().unwrap() {
        "Polygon" => g["coordinates"].as_array().unwrap().len() - 1,
        _ => g["coordinates"].as_array().unwrap().iter().map(|p| p.as_array().unwrap().len() - 1).sum(),
    }
}

/// The exterior ring of a reference field GeoJSON in `fields/` (a Feature with a Polygon).
pub fn reference_exterior(name: &str) -> Vec<[f64; 2]> {
    let v: Value = serde_json::from_str(&std::fs::read_to_string(fields(name)).unwrap()).unwrap();
    ring(&v["geometry"]["coordinates"][0])
}

/// Every vertex of `want` is a vertex of `got` and the other way round, to 1e-7 degrees.
pub fn same_vertices(got: &[[f64; 2]], want: &[[f64; 2]]) {
    let near = |a: &[f64; 2], b: &[f64; 2]| (a[0] - b[0]).abs() <= 1e-7 && (a[1] - b[1]).abs() <= 1e-7;
    for w in want {
        assert!(got.iter().any(|g| near(g, w)), "reference vertex {w:?} is imported");
    }
    for g in got {
        assert!(want.iter().any(|w| near(g, w)), "imported vertex {g:?} is in the reference");
    }
}
