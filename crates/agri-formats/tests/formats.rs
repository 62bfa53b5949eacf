//! Shapefile (with projected CRS), WKT, KML/KMZ rules, format detection and wrong-format errors.

mod common;
use agri_formats::{detect_format, import_field, Format, ImportError, ImportOptions, Input};
use common::*;
use serde_json::Value;
use shapefile::dbase::{FieldValue, Record, TableWriterBuilder};
use shapefile::{Point, Polygon, PolygonRing};
use std::io::Write;
use std::path::{Path, PathBuf};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data").join(name)
}

fn tmpdir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("agri-formats-test-{}-{tag}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn pts(v: &Value) -> Vec<[f64; 2]> {
    v.as_array().unwrap().iter().map(|p| [p[0].as_f64().unwrap(), p[1].as_f64().unwrap()]).collect()
}

/// One shapefile record to write: name, role, geometry.
enum Geo {
    Poly(Vec<[f64; 2]>, Vec<Vec<[f64; 2]>>),
    Pt([f64; 2]),
}

fn ring(r: &[[f64; 2]]) -> Vec<Point> {
    let mut v: Vec<Point> = r.iter().map(|p| Point::new(p[0], p[1])).collect();
    v.push(v[0]);
    v
}

/// Writes `stem.shp/.shx/.dbf` (and `.prj` when given) into `dir`.
fn write_shapefile(dir: &Path, stem: &str, recs: &[(&str, &str, Geo)], prj: Option<&str>) -> PathBuf {
    let path = dir.join(format!("{stem}.shp"));
    let table = TableWriterBuilder::new()
        .add_character_field("NAME".try_into().unwrap(), 40)
        .add_character_field("role".try_into().unwrap(), 20)
        .add_numeric_field("radius_m".try_into().unwrap(), 10, 2);
    let polys: Vec<&(&str, &str, Geo)> = recs.iter().filter(|r| matches!(r.2, Geo::Poly(..))).collect();
    let points: Vec<&(&str, &str, Geo)> = recs.iter().filter(|r| matches!(r.2, Geo::Pt(..))).collect();
    assert!(polys.is_empty() || points.is_empty(), "one shape type per file");
    let rec = |name: &str, role: &str| {
        let mut r = Record::default();
        r.insert("NAME".into(), FieldValue::Character(Some(name.into())));
        r.insert("role".into(), FieldValue::Character((!role.is_empty()).then(|| role.into())));
        r.insert("radius_m".into(), FieldValue::Numeric(Some(2.5)));
        r
    };
    {
        let mut w = shapefile::Writer::from_path(&path, table).unwrap();
        for (name, role, g) in recs {
            match g {
                Geo::Poly(ext, holes) => {
                    let mut rings = vec![PolygonRing::Outer(ring(ext))];
                    rings.extend(holes.iter().map(|h| PolygonRing::Inner(ring(h))));
                    w.write_shape_and_record(&Polygon::with_rings(rings), &rec(name, role)).unwrap();
                }
                Geo::Pt(p) => w.write_shape_and_record(&Point::new(p[0], p[1]), &rec(name, role)).unwrap(),
            }
        }
    }
    if let Some(p) = prj {
        std::fs::write(dir.join(format!("{stem}.prj")), p).unwrap();
    }
    path
}

fn case(name: &str) -> Value {
    let all: Value = serde_json::from_str(&std::fs::read_to_string(data("prj_cases.json")).unwrap()).unwrap();
    all[name].clone()
}

fn near_all(got: &[[f64; 2]], want: &[[f64; 2]], tol: f64, what: &str) {
    for w in want {
        let d = got.iter().map(|g| (g[0] - w[0]).abs().max((g[1] - w[1]).abs())).fold(f64::INFINITY, f64::min);
        assert!(d <= tol, "{what}: vertex {w:?} is {d:e} degrees from the nearest imported one (tolerance {tol:e})");
    }
}

/// A shapefile in the CRS of `name`: the field with a hole, an obstacle record; the import maps
/// every vertex to the lon/lat that pyproj (PROJ) gives, within `tol` degrees.
fn projected_case(name: &str, tol: f64) -> agri_formats::Imported {
    let c = case(name);
    let xy = &c["xy"];
    let dir = tmpdir(name);
    let prj = std::fs::read_to_string(data(&format!("{name}.prj"))).unwrap();
    let path = write_shapefile(
        &dir,
        "fields",
        &[
            ("Acker Nord", "", Geo::Poly(pts(&xy["field"]), vec![pts(&xy["hole"])])),
            ("Strommast", "obstacle", Geo::Poly(pts(&xy["obstacle"]), vec![])),
        ],
        Some(&prj),
    );
    let i = import_path(&path, &ImportOptions::default()).unwrap_or_else(|e| panic!("{name}: {e}"));
    assert_eq!(i.format, Format::Shapefile);
    let ext = check_contract(&i.geojson);
    let ll = &c["lonlat"];
    near_all(&ext[0], &pts(&ll["field"]), tol, name);
    let hole = pts(&i.geojson["features"][0]["geometry"]["coordinates"][1]);
    near_all(&hole, &pts(&ll["hole"]), tol, name);
    assert_eq!(count_role(&i.geojson, "obstacle"), 1);
    let ob = pts(&i.geojson["features"][1]["geometry"]["coordinates"][0]);
    near_all(&ob, &pts(&ll["obstacle"]), tol, name);
    assert_eq!(i.geojson["features"][0]["properties"]["name"], "Acker Nord");
    i
}

/// 1e-8 degrees (1 mm): datums that agree with WGS84, where only projection maths differ.
const EXACT: f64 = 1e-8;
/// 5e-5 degrees (a few metres): national datums shifted with a 7-parameter Helmert from the
/// built-in table, against PROJ's own choice of transformation.
const HELMERT: f64 = 5e-5;

#[test]
fn shapefile_utm_etrs89_esri_prj() {
    let i = projected_case("utm32n_etrs89_esri", EXACT);
    assert!(i.notes.iter().any(|n| n.contains("ETRS")), "the datum assumption is noted: {:?}", i.notes);
}

#[test]
fn shapefile_lambert93_ogc_prj() {
    projected_case("lambert93_ogc", EXACT);
}

#[test]
fn shapefile_state_plane_in_us_feet() {
    projected_case("ny_longisland_ftus_esri", 1e-7);
}

#[test]
fn shapefile_swiss_lv95_and_dutch_rd_and_british_grid_with_table_shifts() {
    for name in ["lv95_ogc", "rd_new_ogc", "bng_osgb36_esri"] {
        let i = projected_case(name, HELMERT);
        assert!(i.notes.iter().any(|n| n.contains("built-in table")), "{name}: {:?}", i.notes);
    }
}

#[test]
fn shapefile_refusals_say_why() {
    let dir = tmpdir("refusals");
    let c = case("utm32n_etrs89_esri");
    let field = Geo::Poly(pts(&c["xy"]["field"]), vec![]);
    // NAD27 without a shift.
    let nad27 = r#"GEOGCS["GCS_North_American_1927",DATUM["D_North_American_1927",SPHEROID["Clarke_1866",6378206.4,294.9786982]],PRIMEM["Greenwich",0.0],UNIT["Degree",0.0174532925199433]]"#;
    let p = write_shapefile(
        &dir,
        "nad27",
        &[("a", "", Geo::Poly(vec![[-90.0, 40.0], [-89.99, 40.0], [-89.99, 40.01]], vec![]))],
        Some(nad27),
    );
    let e = import_path(&p, &ImportOptions::default()).unwrap_err();
    assert!(matches!(e, ImportError::Unsupported { .. }) && e.to_string().contains("TOWGS84"), "{e}");
    // A projection not handled.
    let krovak = r#"PROJCS["S-JTSK_Krovak",GEOGCS["GCS_S_JTSK",DATUM["D_S_JTSK",SPHEROID["Bessel_1841",6377397.155,299.1528128],TOWGS84[589,76,480,0,0,0,0]],PRIMEM["Greenwich",0.0],UNIT["Degree",0.0174532925199433]],PROJECTION["Krovak"],PARAMETER["False_Easting",0.0],UNIT["Meter",1.0]]"#;
    let p = write_shapefile(&dir, "krovak", &[("a", "", Geo::Poly(pts(&c["xy"]["field"]), vec![]))], Some(krovak));
    let e = import_path(&p, &ImportOptions::default()).unwrap_err();
    assert!(e.to_string().contains("Krovak") && e.to_string().contains("not handled"), "{e}");
    // Metres and no .prj.
    let p = write_shapefile(&dir, "noprj", &[("a", "", field)], None);
    let e = import_path(&p, &ImportOptions::default()).unwrap_err();
    assert!(e.to_string().contains("not WGS84 lon/lat"), "{e}");
    // ... unless the caller says they are local metres.
    let i = import_path(&p, &ImportOptions { local: true, ..ImportOptions::default() }).unwrap();
    assert_eq!(i.geojson["properties"]["crs"], "local");
    check_contract(&i.geojson);
    // The side files given instead of the .shp.
    let dbf = std::fs::read(dir.join("noprj.dbf")).unwrap();
    let e = import_field(&Input::new("noprj.dbf", &dbf), &ImportOptions::default()).unwrap_err();
    assert!(e.to_string().contains("give the .shp"), "{e}");
    let prj = std::fs::read(data("utm32n_etrs89_esri.prj")).unwrap();
    let e = import_field(&Input::new("x.prj", &prj), &ImportOptions::default()).unwrap_err();
    assert!(e.to_string().contains(".prj") && e.to_string().contains(".shp"), "{e}");
}

#[test]
fn shapefile_lonlat_records_points_and_choice() {
    let dir = tmpdir("lonlat");
    let a = vec![[10.0, 50.0], [10.002, 50.0], [10.002, 50.0015], [10.0, 50.0015]];
    let b = vec![[10.003, 50.0], [10.005, 50.0], [10.005, 50.0015], [10.003, 50.0015]];
    let p =
        write_shapefile(&dir, "two", &[("West", "", Geo::Poly(a, vec![])), ("East", "", Geo::Poly(b, vec![]))], None);
    let e = import_path(&p, &ImportOptions::default()).unwrap_err();
    assert!(matches!(&e, ImportError::Ambiguous { fields, .. } if fields.len() == 2), "{e}");
    let i = import_path(&p, &pick("East")).unwrap();
    assert!(i.notes.iter().any(|n| n.contains("no .prj")), "{:?}", i.notes);
    let ext = check_contract(&i.geojson);
    assert!(ext[0].iter().all(|q| q[0] >= 10.003));
    let i = import_path(&p, &pick("1")).unwrap();
    assert_eq!(i.field.name.as_deref(), Some("West"));
    // Naming a record an obstacle leaves one field.
    let opts = ImportOptions { obstacles: vec!["East".into()], ..ImportOptions::default() };
    let i = import_path(&p, &opts).unwrap();
    assert_eq!(i.field.name.as_deref(), Some("West"));
    assert!(i.notes.iter().any(|n| n.contains("outside the field")), "East does not touch West: {:?}", i.notes);
    // Point records marked as obstacles carry their radius.
    let pp = write_shapefile(&dir, "poles", &[("pole", "obstacle", Geo::Pt([10.001, 50.001]))], None);
    let bytes = std::fs::read(&pp).unwrap();
    let sib = folder_siblings(dir.clone());
    let parsed = agri_formats::shp::read(&bytes, "poles.shp", &sib, &ImportOptions::default()).unwrap();
    assert_eq!(parsed.loose.len(), 1);
    assert!(matches!(parsed.loose[0].geom, agri_formats::model::ExtraGeom::Point { radius_m, .. } if radius_m == 2.5));
}

#[test]
fn zipped_shapefile() {
    let dir = tmpdir("zipshp");
    let c = case("utm32n_etrs89_esri");
    let prj = std::fs::read_to_string(data("utm32n_etrs89_esri.prj")).unwrap();
    write_shapefile(&dir, "Feld", &[("Feld", "", Geo::Poly(pts(&c["xy"]["field"]), vec![]))], Some(&prj));
    let mut buf = std::io::Cursor::new(Vec::new());
    {
        let mut z = zip::ZipWriter::new(&mut buf);
        let o = zip::write::SimpleFileOptions::default();
        for ext in ["shp", "shx", "dbf", "prj"] {
            z.start_file(format!("export/Feld.{ext}"), o).unwrap();
            z.write_all(&std::fs::read(dir.join(format!("Feld.{ext}"))).unwrap()).unwrap();
        }
        z.finish().unwrap();
    }
    let bytes = buf.into_inner();
    let input = Input::new("download.zip", &bytes);
    assert_eq!(detect_format(&input).unwrap(), Format::ShapefileZip);
    let i = import_field(&input, &ImportOptions::default()).unwrap();
    near_all(&check_contract(&i.geojson)[0], &pts(&c["lonlat"]["field"]), EXACT, "zipped");
}

fn wkt(text: &str, opts: &ImportOptions) -> Result<agri_formats::Imported, ImportError> {
    import_field(&Input::new("field.wkt", text.as_bytes()), opts)
}

#[test]
fn wkt_polygons() {
    let i = wkt("POLYGON((10 50, 10.01 50, 10.01 50.01, 10 50.01, 10 50), (10.002 50.002, 10.002 50.004, 10.004 50.004, 10.002 50.002))", &ImportOptions::default()).unwrap();
    assert_eq!(i.format, Format::Wkt);
    check_contract(&i.geojson);
    assert_eq!(n_holes(&i.geojson), 1);
    let i = wkt("SRID=4326;MULTIPOLYGON(((10 50, 10.01 50, 10.01 50.01, 10 50)), ((10.02 50, 10.03 50, 10.03 50.01, 10.02 50)))", &ImportOptions::default()).unwrap();
    assert_eq!(i.geojson["features"][0]["geometry"]["type"], "MultiPolygon");
    check_contract(&i.geojson);
    let gc = "GEOMETRYCOLLECTION(POLYGON((10 50, 10.01 50, 10.01 50.01, 10 50)), POINT(10 50), POLYGON((11 50, 11.01 50, 11.01 50.01, 11 50)))";
    assert!(matches!(wkt(gc, &ImportOptions::default()), Err(ImportError::Ambiguous { .. })));
    let i = wkt(gc, &pick("2")).unwrap();
    assert!(check_contract(&i.geojson)[0].iter().all(|q| q[0] >= 11.0));
    // Metres: refused unless local.
    let m = "POLYGON((0 0, 200 0, 200 100, 0 100, 0 0))";
    assert!(wkt(m, &ImportOptions::default()).unwrap_err().to_string().contains("not WGS84 lon/lat"));
    let i = wkt(m, &ImportOptions { local: true, ..ImportOptions::default() }).unwrap();
    assert_eq!(i.geojson["properties"]["crs"], "local");
    assert!((i.field.area_m2.unwrap() - 20000.0).abs() < 1e-6);
    // Refusals.
    assert!(matches!(
        wkt("SRID=25832;POLYGON((0 0, 1 0, 1 1, 0 0))", &ImportOptions::default()),
        Err(ImportError::Unsupported { .. })
    ));
    assert!(wkt("POINT(10 50)", &ImportOptions::default()).unwrap_err().to_string().contains("not a field"));
    assert!(wkt("POLYGON((10 50, 10.01 50", &ImportOptions::default())
        .unwrap_err()
        .to_string()
        .contains("not valid WKT"));
    let e = wkt("POLYGON((10 50, 10 50, 10.01 50, 10 50))", &ImportOptions::default()).unwrap_err();
    assert!(e.to_string().contains("no field") || e.to_string().contains("no boundary"), "{e}");
}

const KML_HEAD: &str =
    r#"<?xml version="1.0" encoding="UTF-8"?><kml xmlns="http://www.opengis.net/kml/2.2"><Document><name>farm</name>"#;

fn kml_polygon(name: &str, extra: &str, ring: &str) -> String {
    format!("<Placemark><name>{name}</name>{extra}<Polygon><outerBoundaryIs><LinearRing><coordinates>{ring}</coordinates></LinearRing></outerBoundaryIs></Polygon></Placemark>")
}

const FIELD: &str = "10.0,50.0,0 10.004,50.0,0 10.004,50.003,0 10.0,50.003,0 10.0,50.0,0";
const INNER1: &str = "10.001,50.001 10.0015,50.001 10.0015,50.0015 10.001,50.0015";
const INNER2: &str = "10.002,50.001 10.0025,50.001 10.0025,50.0015 10.002,50.0015";
const INNER3: &str = "10.003,50.002 10.0035,50.002 10.0035,50.0025";

#[test]
fn kml_roles_by_clear_rules() {
    let doc = format!(
        "{KML_HEAD}{}{}<Folder><name>Buffer strips</name>{}</Folder>{}<Placemark><name>Pole</name><ExtendedData><Data name=\"role\"><value>obstacle</value></Data><Data name=\"radius_m\"><value>0.8</value></Data></ExtendedData><Point><coordinates>10.003,50.0005</coordinates></Point></Placemark><Placemark><name>Gate</name><Point><coordinates>10.0,50.0</coordinates></Point></Placemark></Document></kml>",
        kml_polygon("Home paddock", "", FIELD),
        kml_polygon("Obstacle: pylon base", "", INNER1),
        kml_polygon("Creek", "", INNER2),
        kml_polygon("Pond", "<ExtendedData><Data name=\"role\"><value>no_spray</value></Data></ExtendedData>", INNER3),
    );
    let i = import_field(&Input::new("farm.kml", doc.as_bytes()), &ImportOptions::default()).unwrap();
    assert_eq!(i.field.name.as_deref(), Some("Home paddock"));
    check_contract(&i.geojson);
    assert_eq!(count_role(&i.geojson, "obstacle"), 2, "the named polygon and the point");
    assert_eq!(count_role(&i.geojson, "no_spray"), 2, "the folder rule and ExtendedData");
    let pole = i.geojson["features"].as_array().unwrap().iter().find(|f| f["geometry"]["type"] == "Point").unwrap();
    assert_eq!(pole["properties"]["radius_m"], 0.8);
    assert!(i.notes.iter().any(|n| n.contains("Gate") && n.contains("point")), "{:?}", i.notes);
}

#[test]
fn kml_suggestive_names_are_flagged_not_guessed() {
    let doc = format!(
        "{KML_HEAD}{}{}</Document></kml>",
        kml_polygon("Paddock 1", "", FIELD),
        kml_polygon("Big tree", "", INNER1)
    );
    let e = import_field(&Input::new("farm.kml", doc.as_bytes()), &ImportOptions::default()).unwrap_err();
    assert!(matches!(&e, ImportError::Ambiguous { fields, .. } if fields.len() == 2), "{e}");
    let tree = import_field(&Input::new("farm.kml", doc.as_bytes()), &pick("Big tree")).unwrap();
    assert!(tree.notes.iter().any(|n| n.contains("--obstacle")), "{:?}", tree.notes);
    let opts = ImportOptions { obstacles: vec!["Big tree".into()], ..ImportOptions::default() };
    let i = import_field(&Input::new("farm.kml", doc.as_bytes()), &opts).unwrap();
    assert_eq!(i.field.name.as_deref(), Some("Paddock 1"));
    assert_eq!(count_role(&i.geojson, "obstacle"), 1);
}

#[test]
fn kml_multigeometry_holes_and_kmz() {
    let multi = format!(
        "{KML_HEAD}<Placemark><name>Split field</name><MultiGeometry><Polygon><outerBoundaryIs><LinearRing><coordinates>{FIELD}</coordinates></LinearRing></outerBoundaryIs><innerBoundaryIs><LinearRing><coordinates>{INNER1}</coordinates></LinearRing></innerBoundaryIs></Polygon><Polygon><outerBoundaryIs><LinearRing><coordinates>10.01,50.0 10.012,50.0 10.012,50.002 10.01,50.0</coordinates></LinearRing></outerBoundaryIs></Polygon></MultiGeometry></Placemark></Document></kml>"
    );
    let i = import_field(&Input::new("x.kml", multi.as_bytes()), &ImportOptions::default()).unwrap();
    assert_eq!(i.geojson["features"][0]["geometry"]["type"], "MultiPolygon");
    assert_eq!(n_holes(&i.geojson), 1);
    check_contract(&i.geojson);
    let mut buf = std::io::Cursor::new(Vec::new());
    {
        let mut z = zip::ZipWriter::new(&mut buf);
        z.start_file("doc.kml", zip::write::SimpleFileOptions::default()).unwrap();
        z.write_all(multi.as_bytes()).unwrap();
        z.finish().unwrap();
    }
    let bytes = buf.into_inner();
    let k = import_field(&Input::new("field.kmz", &bytes), &ImportOptions::default()).unwrap();
    assert_eq!(k.format, Format::Kmz);
    assert_eq!(k.geojson["features"], i.geojson["features"]);
}

#[test]
fn content_not_name_decides() {
    // ISOXML under a .kml name is read as ISOXML.
    let iso = std::fs::read(raw("isoxml-py__v4_farmdoc_field_export__TASKDATA.XML")).unwrap();
    let i = import_field(&Input::new("field.kml", &iso), &ImportOptions::default()).unwrap();
    assert_eq!(i.format, Format::IsoXml);
    // KML under a .shp name is read as KML.
    let kml = std::fs::read(raw("cpp-arena__shili_nongtian.kml")).unwrap();
    assert_eq!(detect_format(&Input::new("field.shp", &kml)).unwrap(), Format::Kml);
    // GeoJSON passes through.
    let gj = std::fs::read(fields("isoxml_net_fuchsbau_de.geojson")).unwrap();
    let i = import_field(&Input::new("f.xml", &gj), &ImportOptions::default()).unwrap();
    assert_eq!(i.format, Format::GeoJson);
}

#[test]
fn wrong_formats_get_clear_errors() {
    let cases: Vec<(&str, Vec<u8>, &str)> = vec![
        ("report.pdf", b"%PDF-1.7 binary\x00\x01".to_vec(), "PDF"),
        ("photo.kml", b"\x89PNG\r\n\x1a\n\x00\x00".to_vec(), "image"),
        ("empty.kml", b"   \n".to_vec(), "empty"),
        ("notes.txt", b"field north of the barn".to_vec(), "none of KML"),
        ("track.gpx", br#"<?xml version="1.0"?><gpx version="1.1"></gpx>"#.to_vec(), "GPX"),
        ("x.xml", br#"<?xml version="1.0"?><svg></svg>"#.to_vec(), "<svg>"),
        ("broken.kml", b"<kml><Document></kml>".to_vec(), "not well-formed"),
        ("field.shp", b"\x01\x02\x03\x04garbage\x00".to_vec(), "not a shapefile"),
        ("u16.kml", b"\xFF\xFE<\x00k\x00".to_vec(), "UTF-16"),
        ("db.gpkg", b"SQLite format 3\x00....".to_vec(), "SQLite"),
    ];
    for (name, bytes, want) in cases {
        let e = import_field(&Input::new(name, &bytes), &ImportOptions::default()).unwrap_err();
        assert!(e.to_string().contains(want), "{name}: {e}");
    }
    let mut buf = std::io::Cursor::new(Vec::new());
    {
        let mut z = zip::ZipWriter::new(&mut buf);
        z.start_file("readme.txt", zip::write::SimpleFileOptions::default()).unwrap();
        z.write_all(b"hello").unwrap();
        z.finish().unwrap();
    }
    let bytes = buf.into_inner();
    let e = import_field(&Input::new("a.zip", &bytes), &ImportOptions::default()).unwrap_err();
    assert!(e.to_string().contains("without TASKDATA.XML") && e.to_string().contains("readme.txt"), "{e}");
    let e = import_field(&Input::new("k.kml", br#"<kml xmlns="http://www.opengis.net/kml/2.2"><Placemark><Polygon><outerBoundaryIs><LinearRing><coordinates>500000,5500000 500100,5500000 500100,5500100</coordinates></LinearRing></outerBoundaryIs></Polygon></Placemark></kml>"#), &ImportOptions::default()).unwrap_err();
    assert!(e.to_string().contains("not WGS84 lon/lat"), "{e}");
    let e = import_field(
        &Input::new("k.kml", br#"<kml><Document><name>none</name></Document></kml>"#),
        &ImportOptions::default(),
    )
    .unwrap_err();
    assert!(e.to_string().contains("no field"), "{e}");
    let opts = ImportOptions { point_radius_m: -1.0, ..ImportOptions::default() };
    assert!(wkt("POLYGON((10 50, 10.01 50, 10.01 50.01, 10 50))", &opts).is_err());
}

/// A minimal ISOXML partfield: the boundary (PLN A=1) and the polygons `plns` (type, ring).
fn isoxml_with(plns: &[(u32, &[(f64, f64)])]) -> String {
    let ring = |pts: &[(f64, f64)]| -> String {
        pts.iter().map(|(lon, lat)| format!("<PNT A=\"2\" C=\"{lat}\" D=\"{lon}\"/>")).collect()
    };
    let boundary = [(10.0, 50.0), (10.004, 50.0), (10.004, 50.003), (10.0, 50.003)];
    let mut body = format!("<PLN A=\"1\"><LSG A=\"1\">{}</LSG></PLN>", ring(&boundary));
    for (t, pts) in plns {
        body.push_str(&format!("<PLN A=\"{t}\" B=\"poly{t}\"><LSG A=\"1\">{}</LSG></PLN>", ring(pts)));
    }
    format!(
        "<?xml version=\"1.0\"?><ISO11783_TaskData VersionMajor=\"4\" VersionMinor=\"2\" DataTransferOrigin=\"1\"><PFD A=\"PFD1\" C=\"Field\" D=\"60000\">{body}</PFD></ISO11783_TaskData>"
    )
}

/// Issue 22: an ISOXML water surface (PLN A=3) is a sensitive area (the planner's buffer and
/// drift), a buffer zone (A=11) a sensitive area with buffer_m 0 (itself the buffer), also when
/// it lies beside the field; a road (A=5) stays a no-spray zone; one far off is left out.
#[test]
fn isoxml_water_and_buffer_zones_are_sensitive_areas() {
    let pond: &[(f64, f64)] = &[(10.001, 50.001), (10.0015, 50.001), (10.0015, 50.0015), (10.001, 50.0015)];
    // A buffer strip just east of the field (outside it) and a road inside.
    let strip: &[(f64, f64)] = &[(10.0041, 50.0), (10.0043, 50.0), (10.0043, 50.003), (10.0041, 50.003)];
    let road: &[(f64, f64)] = &[(10.002, 50.0), (10.0021, 50.0), (10.0021, 50.003), (10.002, 50.003)];
    // 0.1° east: about 7 km off.
    let far: &[(f64, f64)] = &[(10.1, 50.001), (10.1005, 50.001), (10.1005, 50.0015), (10.1, 50.0015)];
    let xml = isoxml_with(&[(3, pond), (11, strip), (5, road), (3, far)]);
    let i = import_field(&Input::new("TASKDATA.XML", xml.as_bytes()), &ImportOptions::default()).unwrap();
    check_contract(&i.geojson);
    assert_eq!(count_role(&i.geojson, "sensitive"), 2, "{}", i.geojson);
    assert_eq!(count_role(&i.geojson, "no_spray"), 1);
    let features = i.geojson["features"].as_array().unwrap();
    let sensitive: Vec<&serde_json::Value> =
        features.iter().filter(|f| f["properties"]["role"] == "sensitive").collect();
    assert!(sensitive[0]["properties"].get("buffer_m").is_none(), "a water surface takes --buffer-m");
    assert_eq!(sensitive[1]["properties"]["buffer_m"], 0.0, "a buffer zone is its own buffer");
    assert!(i.notes.iter().any(|n| n.contains("sensitive") && n.contains("outside the field")), "{:?}", i.notes);
    // The core reads both as sensitive areas.
    let text = i.geojson.to_string();
    let input = agri_core::field::parse_field_geojson(&text, &Default::default()).unwrap();
    assert_eq!(input.field.sensitive.len(), 2);
    assert_eq!(input.field.sensitive[1].buffer_m, Some(0.0));
}

/// Issue 22: a KML placemark whose ExtendedData role, name or folder says "sensitive" is a
/// sensitive area, kept when it lies beside the field; a sensitive LineString (a stream) is a
/// sensitive line, any other line is left out with a note.
#[test]
fn kml_sensitive_placemarks() {
    let beside = "10.0041,50.0,0 10.0045,50.0,0 10.0045,50.001,0 10.0041,50.001,0 10.0041,50.0,0";
    let line = |name: &str, coords: &str| {
        format!(
            "<Placemark><name>{name}</name><LineString><coordinates>{coords}</coordinates></LineString></Placemark>"
        )
    };
    let doc = format!(
        "{KML_HEAD}{}{}{}{}{}</Document></kml>",
        kml_polygon("Home paddock", "", FIELD),
        kml_polygon("Organic neighbour (sensitive)", "", beside),
        kml_polygon("Well", "<ExtendedData><Data name=\"role\"><value>sensitive</value></Data></ExtendedData>", INNER1),
        line("Stream (sensitive)", "9.9995,50.0 9.9995,50.0015 9.9996,50.003"),
        line("Fence", "10.0,50.0 10.004,50.0"),
    );
    let i = import_field(&Input::new("farm.kml", doc.as_bytes()), &ImportOptions::default()).unwrap();
    assert_eq!(i.field.name.as_deref(), Some("Home paddock"));
    check_contract(&i.geojson);
    assert_eq!(count_role(&i.geojson, "sensitive"), 3, "{}", i.geojson);
    let lines: Vec<&Value> =
        i.geojson["features"].as_array().unwrap().iter().filter(|f| f["geometry"]["type"] == "LineString").collect();
    assert_eq!(lines.len(), 1, "the stream, not the fence");
    assert_eq!(lines[0]["properties"]["role"], "sensitive");
    assert!(i.notes.iter().any(|n| n.contains("Fence") && n.contains("lines are not areas")), "{:?}", i.notes);
    // The core reads the stream as a sensitive line.
    let input = agri_core::field::parse_field_geojson(&i.geojson.to_string(), &Default::default()).unwrap();
    assert_eq!(input.field.sensitive.len(), 3);
    assert!(input.field.sensitive.iter().any(|s| matches!(s.shape, agri_core::field::SensitiveShape::Line(_))));
}
