//! Prescriptions from farm software (issue 23): every ISOXML sample of `fields/raw/` with a
//! prescription imports and plans, its rates in L/ha as the file says after the unit
//! conversion; the samples that cannot be sprayed are refused saying why; hand-made grids of
//! type 1 and 2 read cell by cell; a Shapefile prescription round-trips.

mod common;
use agri_core::check::rates::{check_rates, RateLine};
use agri_core::field::{parse_field_geojson, FieldInput, ParseOptions};
use agri_core::prescription::{parse_prescription_geojson, OutsideZones, Prescription};
use agri_core::{plan, PlanConfig, SegmentKind};
use agri_formats::rx::{import_prescription, RxOptions};
use agri_formats::{ImportOptions, Input};
use common::*;
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::Arc;

/// Reads the prescription at `path` (its folder as siblings).
fn rx_of(path: &Path, opts: &RxOptions) -> Result<agri_formats::rx::ImportedRx, agri_formats::ImportError> {
    let bytes = std::fs::read(path).unwrap();
    let sib = folder_siblings(path.parent().unwrap().to_path_buf());
    let name = path.file_name().unwrap().to_string_lossy().to_string();
    import_prescription(&Input::with_siblings(&name, &bytes, &sib), opts)
}

fn field_of(path: &Path, partfield: Option<&str>) -> FieldInput {
    let opts = ImportOptions { partfield: partfield.map(str::to_string), ..Default::default() };
    let imp = import_path(path, &opts).unwrap();
    parse_field_geojson(&imp.geojson.to_string(), &ParseOptions::default()).unwrap()
}

/// The rate PDVs of the task `task` of the task data at `files` (TASKDATA.XML and its external
/// files), read here independently of the importer: TZN code → (DDI, value) of the zones with
/// polygons.
fn zone_pdvs(files: &[&Path], task: &str) -> BTreeMap<String, (u16, i64)> {
    let mut out = BTreeMap::new();
    for f in files {
        let text = std::fs::read_to_string(f).unwrap();
        let doc = roxmltree::Document::parse(&text).unwrap();
        for t in doc.descendants().filter(|n| n.has_tag_name("TSK") && n.attribute("A") == Some(task)) {
            for z in t.children().filter(|n| n.has_tag_name("TZN")) {
                if !z.children().any(|n| n.has_tag_name("PLN")) {
                    continue;
                }
                let p = z.children().find(|n| n.has_tag_name("PDV")).unwrap();
                let ddi = u16::from_str_radix(p.attribute("A").unwrap(), 16).unwrap();
                out.insert(z.attribute("A").unwrap().to_string(), (ddi, p.attribute("B").unwrap().parse().unwrap()));
            }
        }
    }
    out
}

/// Plans `input` with `rx` and checks the plan's pieces carry the zones' rates and the applied
/// rate is within the issue's figures; prints them.
fn plan_and_check(label: &str, input: &FieldInput, rx: Prescription) {
    plan_and_check_with(label, input, rx, true);
}

/// [`plan_and_check`], the applied rate's figures checked only with `figures` (a field a few
/// strips wide whose zone boundaries run along the strips sprays half strips at the neighbour's
/// rate: the figures then say little).
fn plan_and_check_with(label: &str, input: &FieldInput, rx: Prescription, figures: bool) {
    let rx = Arc::new(rx);
    let rates: Vec<f64> = rx.zones().iter().map(|z| z.rate_l_ha).collect();
    let mut cfg = PlanConfig::new(5.0);
    cfg.prescription = Some(rx.clone());
    let p = plan(&input.field, &cfg).unwrap();
    let mut lines = Vec::new();
    for s in p.segments.iter().filter(|s| s.kind == SegmentKind::Spray) {
        let r = s.rate_l_ha.expect("a piece of a prescription plan carries its rate");
        // A piece takes its zone's rate, or (merged, shorter than 3 m) the higher neighbour's.
        assert!(rates.iter().any(|z| (z - r).abs() <= 1e-9 * z) || r == cfg.rate_l_ha, "{label}: rate {r} of no zone");
        lines.push(RateLine { points: s.points.clone(), width_m: p.width_m, rate_l_ha: r });
    }
    let rep = check_rates(&input.field, &lines, &rx, OutsideZones::Rate, cfg.rate_l_ha, 1.0).unwrap();
    let dv = 100.0 * (rep.planned_l - rep.prescribed_l) / rep.prescribed_l;
    println!(
        "{label}: {} zones, planned {:.2} L, prescribed {:.2} L ({dv:+.1} %), overlap {:.1} %, within ±10 % {:.1} % (sprayed once {:.2} %)",
        rx.zones().len(),
        rep.planned_l,
        rep.prescribed_l,
        rep.all.overlap_pct,
        rep.all.within_10pct,
        rep.all.within_10pct_sprayed_once
    );
    if !figures {
        return;
    }
    assert!(rep.all.within_10pct_sprayed_once >= 95.0, "{label}: {rep:?}");
    // The planned volume exceeds the prescribed by about the plan's own overlap (sprayed twice).
    assert!(dv.abs() <= rep.all.overlap_pct + 2.0, "{label}: {dv} % with {} % overlap", rep.all.overlap_pct);
}

#[test]
fn isoxml_fertilizer_maps_import_and_plan_with_a_density() {
    let density = 1.3;
    let fm = raw("isoxml-py__v4_farmdoc_fertilizer_map_1__TASKDATA.XML");
    let deutz = raw("isoxml-py__v4_deutz_export/TASKDATA.XML");
    let deutz_tsk = raw("isoxml-py__v4_deutz_export/TSK00000.XML");
    for (label, path, files, task) in [
        ("farmdoc fertilizer map", &fm, vec![fm.as_path()], "TSK1"),
        ("deutz export", &deutz, vec![deutz_tsk.as_path()], "TSK1"),
    ] {
        // Without a density the mass per area is refused, naming the zone, the DDI and the flag.
        let opts = RxOptions { task: Some(task.into()), ..Default::default() };
        let e = rx_of(path, &opts).unwrap_err().to_string();
        assert!(e.contains("treatment zone") && e.contains("DDI 6") && e.contains("--product-density-kg-l"), "{e}");
        let opts = RxOptions { product_density_kg_l: Some(density), ..opts };
        let imported = rx_of(path, &opts).unwrap();
        let input = field_of(path, None);
        let rx = parse_prescription_geojson(&imported.geojson, &input.frame).unwrap();
        let want = zone_pdvs(&files, task);
        assert!(want.len() >= 30, "{label}: {} zones with polygons", want.len());
        let mut seen = 0;
        for z in rx.zones() {
            let code = z.name.strip_prefix(&format!("{task} zone ")).unwrap().split(' ').next().unwrap();
            let Some(&(ddi, v)) = want.get(code) else { continue };
            assert_eq!(ddi, 6, "{label}: a mass per area");
            // mg/m² → kg/ha (× 0.01), ÷ kg/L → L/ha.
            let expect = v as f64 * 0.01 / density;
            assert!((z.rate_l_ha - expect).abs() <= 1e-9 * expect, "{label} {}: {} vs {expect}", z.name, z.rate_l_ha);
            seen += 1;
        }
        assert_eq!(seen, want.len(), "{label}: every zone with polygons is a zone of the prescription");
        plan_and_check(label, &input, rx);
    }
}

#[test]
fn isoxml_volume_per_area_task_plans_at_its_default_zone() {
    // test1: two tasks of DDI 1 (0.01 mm³/m² per unit) on two partfields, only default zones.
    let path = raw("isoxml-js__test1__TASKDATA.XML");
    let e = rx_of(&path, &RxOptions::default()).unwrap_err().to_string();
    assert!(e.contains("TSK1") && e.contains("TSK2") && e.contains("--prescription-task"), "{e}");
    let opts = RxOptions { partfield: Some("PFD2".into()), ..Default::default() };
    let imported = rx_of(&path, &opts).unwrap();
    let input = field_of(&path, Some("PFD2"));
    let rx = parse_prescription_geojson(&imported.geojson, &input.frame).unwrap();
    assert_eq!(rx.zones().len(), 1, "the default zone over the partfield");
    // PDV B=100 of DDI 1: 100 × 0.01 mm³/m² = 1 mm³/m² = 0.01 L/ha.
    assert!((rx.zones()[0].rate_l_ha - 0.01).abs() < 1e-12, "{}", rx.zones()[0].rate_l_ha);
    plan_and_check("test1 PFD2", &input, rx);
}

/// The AFE sample's seeding map (task TSK3 on partfield PFD33, a type-2 grid of DDI 11, seeds
/// per m² at 0.001 per unit): refused without the seeds' volume, naming the zone, the DDI and
/// the flag; with `--product-ml-per-1000` every cell's count becomes litres per hectare, read
/// here from the zip's grid binary independently of the importer, and the map plans.
#[test]
fn isoxml_seeding_map_imports_and_plans_with_the_seed_volume() {
    let afe = raw("isoxml-dotnet__ExternalFiles_AFE.zip");
    let opts = RxOptions { task: Some("TSK3".into()), ..Default::default() };
    let e = rx_of(&afe, &opts).unwrap_err().to_string();
    assert!(
        e.contains("TSK3")
            && e.contains("treatment zone 2")
            && e.contains("DDI 11")
            && e.contains("--product-ml-per-1000"),
        "{e}"
    );
    let bad = RxOptions { product_ml_per_1000: Some(-1.0), ..opts.clone() };
    assert!(rx_of(&afe, &bad).unwrap_err().to_string().contains("--product-ml-per-1000"));
    let ml = 50.0;
    let imported = rx_of(&afe, &RxOptions { product_ml_per_1000: Some(ml), ..opts }).unwrap();
    assert!(imported.notes.iter().any(|n| n.contains("50 ml per 1000")), "{:?}", imported.notes);
    let input = field_of(&afe, Some("PFD33"));
    let rx = parse_prescription_geojson(&imported.geojson, &input.frame).unwrap();
    // The grid's cells, 32-bit little-endian counts, from the zip.
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&afe).unwrap()).unwrap();
    let mut bin = Vec::new();
    std::io::Read::read_to_end(&mut zip.by_name("SingleLayer_TASKDATA/GRD00003.BIN").unwrap(), &mut bin).unwrap();
    let mut want: Vec<f64> =
        bin.chunks_exact(4).map(|c| i32::from_le_bytes([c[0], c[1], c[2], c[3]]) as f64 * 0.001 * ml / 100.0).collect();
    want.sort_by(f64::total_cmp);
    want.dedup();
    let mut got: Vec<f64> = rx.zones().iter().map(|z| z.rate_l_ha).collect();
    got.sort_by(f64::total_cmp);
    got.dedup();
    // Every rate of the prescription is a cell's (zones of cells inside the field only).
    assert!(got.len() >= 5, "{got:?}");
    for r in &got {
        assert!(want.iter().any(|w| (w - r).abs() <= 1e-9 * w.max(1.0)), "rate {r} of no cell: {want:?}");
    }
    // Seeds/m² × ml ÷ 100: the densest cell, 92.858 seeds/m² at 50 ml per 1000, is 46.4 L/ha.
    assert!((want.last().unwrap() - 46.429).abs() < 1e-3, "{want:?}");
    plan_and_check("AFE seeding map TSK3", &input, rx);
}

#[test]
fn isoxml_samples_that_cannot_be_sprayed_are_refused_saying_why() {
    // The grid binaries of the OneSoil sample were not copied.
    let os = raw("isoxml-py__v3_onesoil_demo__TASKDATA.XML");
    let e = rx_of(&os, &RxOptions { task: Some("TSK2".into()), ..Default::default() }).unwrap_err().to_string();
    assert!(e.contains("GRD00002.BIN") && e.contains("not beside"), "{e}");
}

/// A fresh folder under the target directory.
fn tmpdir(tag: &str) -> std::path::PathBuf {
    let d = std::env::temp_dir().join(format!("agri-rx-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A field 100 m × 60 m in local metres.
fn local_field() -> FieldInput {
    let f = r#"{"type":"Feature","properties":{"crs":"local"},"geometry":{"type":"Polygon",
      "coordinates":[[[0,0],[100,0],[100,60],[0,60],[0,0]]]}}"#;
    parse_field_geojson(f, &ParseOptions::default()).unwrap()
}

#[test]
fn shapefile_prescription_round_trips() {
    use shapefile::dbase::{FieldValue, Record, TableWriterBuilder};
    use shapefile::{Point, Polygon, PolygonRing};
    let dir = tmpdir("shp");
    let path = dir.join("rx.shp");
    let zones = [("west", 12.5, 0.0, 50.0), ("east", 40.0, 50.0, 110.0)];
    {
        let table = TableWriterBuilder::new().add_character_field("NAME".try_into().unwrap(), 20).add_numeric_field(
            "DOSE".try_into().unwrap(),
            10,
            2,
        );
        let mut w = shapefile::Writer::from_path(&path, table).unwrap();
        for (name, rate, x0, x1) in zones {
            let ring = vec![
                Point::new(x0, -5.0),
                Point::new(x0, 65.0),
                Point::new(x1, 65.0),
                Point::new(x1, -5.0),
                Point::new(x0, -5.0),
            ];
            let mut r = Record::default();
            r.insert("NAME".into(), FieldValue::Character(Some(name.into())));
            r.insert("DOSE".into(), FieldValue::Numeric(Some(rate)));
            w.write_shape_and_record(&Polygon::with_rings(vec![PolygonRing::Outer(ring)]), &r).unwrap();
        }
    }
    let input = local_field();
    // Without the attribute's name: refused, listing the attributes.
    let e = rx_of(&path, &RxOptions { local: true, ..Default::default() }).unwrap_err().to_string();
    assert!(e.contains("--rate-attribute") && e.contains("DOSE"), "{e}");
    let imported =
        rx_of(&path, &RxOptions { local: true, rate_attribute: Some("dose".into()), ..Default::default() }).unwrap();
    let rx = parse_prescription_geojson(&imported.geojson, &input.frame).unwrap();
    let got: Vec<(&str, f64)> = rx.zones().iter().map(|z| (z.name.as_str(), z.rate_l_ha)).collect();
    assert_eq!(got, zones.iter().map(|z| (z.0, z.1)).collect::<Vec<_>>());
    for (z, want) in rx.zones().iter().zip(zones) {
        use geo::Area;
        assert!((z.area.unsigned_area() - (want.3 - want.2) * 70.0).abs() < 1e-6, "{}", z.name);
    }
    plan_and_check("shapefile", &input, rx);
    // A record without a rate is refused, naming it.
    {
        let table = TableWriterBuilder::new().add_character_field("NAME".try_into().unwrap(), 20).add_numeric_field(
            "DOSE".try_into().unwrap(),
            10,
            2,
        );
        let mut w = shapefile::Writer::from_path(dir.join("bad.shp"), table).unwrap();
        let ring = vec![Point::new(0.0, 0.0), Point::new(0.0, 10.0), Point::new(10.0, 10.0), Point::new(0.0, 0.0)];
        let mut r = Record::default();
        r.insert("NAME".into(), FieldValue::Character(Some("blank".into())));
        r.insert("DOSE".into(), FieldValue::Numeric(None));
        w.write_shape_and_record(&Polygon::with_rings(vec![PolygonRing::Outer(ring)]), &r).unwrap();
    }
    let e = rx_of(
        &dir.join("bad.shp"),
        &RxOptions { local: true, rate_attribute: Some("DOSE".into()), ..Default::default() },
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("record 1 \"blank\"") && e.contains("DOSE"), "{e}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// A TASKDATA.XML of one task over a local-looking lon/lat field at (10 E, 50 N) with a grid of
/// `cols` × `rows` cells of 0.0002° from the south-west corner (10, 50), its zones `tzn`.
fn grid_task(kind: u32, cols: u32, rows: u32, tzn: &str) -> String {
    format!(
        r#"<ISO11783_TaskData VersionMajor="4" VersionMinor="3">
<TSK A="TSK1" B="grid" G="1"><GRD A="50.0" B="10.0" C="0.0002" D="0.0002" E="{cols}" F="{rows}" G="GRD00001" I="{kind}" J="1"/>{tzn}</TSK>
</ISO11783_TaskData>"#
    )
}

/// The field inside the grid (10.0001–10.0007 E, 50.0001–50.0005 N) as field GeoJSON.
fn lonlat_field() -> FieldInput {
    let f = r#"{"type":"Feature","properties":{},"geometry":{"type":"Polygon",
      "coordinates":[[[10.0001,50.0001],[10.0007,50.0001],[10.0007,50.0005],[10.0001,50.0005],[10.0001,50.0001]]]}}"#;
    parse_field_geojson(f, &ParseOptions::default()).unwrap()
}

#[test]
fn grids_of_type_1_and_2_read_cell_by_cell() {
    // Type 2: one PDV of DDI 1 per cell, 4 columns × 3 rows; the cell (r, c) holds 10 + 10 c L/ha.
    let xml = grid_task(2, 4, 3, r#"<TZN A="1"><PDV A="0001" B="0"/></TZN>"#);
    let mut bin = Vec::new();
    for _r in 0..3 {
        for c in 0..4 {
            bin.extend(((10 + 10 * c) * 10_000i32).to_le_bytes());
        }
    }
    let sib = |n: &str| n.eq_ignore_ascii_case("GRD00001.BIN").then(|| bin.clone());
    let rx = import_prescription(&Input::with_siblings("TASKDATA.XML", xml.as_bytes(), &sib), &RxOptions::default())
        .unwrap();
    let input = lonlat_field();
    let p = parse_prescription_geojson(&rx.geojson, &input.frame).unwrap();
    let rates: Vec<f64> = p.zones().iter().map(|z| z.rate_l_ha).collect();
    assert_eq!(rates, [10.0, 20.0, 30.0, 40.0], "a zone per rate, a column each");
    // The cell at column 2 of the middle row, at 10.0005 E: 30 L/ha.
    let at = input.frame.to_local(geo::Coord { x: 10.0005, y: 50.0003 });
    assert_eq!(p.rate_at(at, None), Some(30.0));
    assert!(p.coverage().is_some());
    plan_and_check_with("grid type 2", &input, p, false);

    // Type 1: a byte per cell naming the zone; the south row zone 2 (8 L/ha), the rest zone 3.
    let xml = grid_task(
        1,
        4,
        3,
        r#"<TZN A="2" B="low"><PDV A="0001" B="80000"/></TZN><TZN A="3" B="high"><PDV A="0001" B="240000"/></TZN>"#,
    );
    let bin1: Vec<u8> = (0..12).map(|i| if i < 4 { 2 } else { 3 }).collect();
    let sib = |n: &str| n.eq_ignore_ascii_case("GRD00001.BIN").then(|| bin1.clone());
    let rx = import_prescription(&Input::with_siblings("TASKDATA.XML", xml.as_bytes(), &sib), &RxOptions::default())
        .unwrap();
    let p = parse_prescription_geojson(&rx.geojson, &input.frame).unwrap();
    let south = input.frame.to_local(geo::Coord { x: 10.0003, y: 50.0001 });
    let north = input.frame.to_local(geo::Coord { x: 10.0003, y: 50.0004 });
    assert_eq!((p.rate_at(south, None), p.rate_at(north, None)), (Some(8.0), Some(24.0)));
    assert_eq!(p.zones().iter().map(|z| z.name.as_str()).collect::<Vec<_>>(), ["TSK1 zone 2 low", "TSK1 zone 3 high"]);

    // A grid too small for the field: refused when planned, naming the grid.
    let xml = grid_task(1, 2, 3, r#"<TZN A="3"><PDV A="0001" B="240000"/></TZN>"#);
    let bin2 = vec![3u8; 6];
    let sib = |n: &str| n.eq_ignore_ascii_case("GRD00001.BIN").then(|| bin2.clone());
    let rx = import_prescription(&Input::with_siblings("TASKDATA.XML", xml.as_bytes(), &sib), &RxOptions::default())
        .unwrap();
    let p = parse_prescription_geojson(&rx.geojson, &input.frame).unwrap();
    let mut cfg = PlanConfig::new(5.0);
    cfg.prescription = Some(Arc::new(p));
    let e = plan(&input.field, &cfg).unwrap_err().to_string();
    assert!(e.contains("the grid GRD00001 of task TSK1") && e.contains("does not cover the field"), "{e}");
}
