//! Every real sample in `fields/raw/` imports, or is refused with a message that says why.

mod common;
use agri_formats::{Format, ImportError, ImportOptions};
use common::*;

fn ambiguous(name: &str, n: usize) -> String {
    match import_raw(name, &ImportOptions::default()) {
        Err(e @ ImportError::Ambiguous { .. }) => {
            let ImportError::Ambiguous { fields, .. } = &e else { unreachable!() };
            assert_eq!(fields.len(), n, "{name}: number of fields");
            let msg = e.to_string();
            assert!(msg.contains("--partfield"), "{msg}");
            for f in fields {
                assert!(msg.contains(&f.id), "the message lists {}", f.id);
            }
            msg
        }
        other => panic!("{name}: several fields and no choice must be refused, got {other:?}"),
    }
}

fn area_ha(i: &agri_formats::Imported) -> f64 {
    i.field.area_m2.unwrap() / 1e4
}

#[test]
fn cpp_arena_kml_three_plots_and_a_take_off_point() {
    let msg = ambiguous("cpp-arena__shili_nongtian.kml", 3);
    assert!(msg.contains("地块B"));
    let i = import_raw("cpp-arena__shili_nongtian.kml", &pick("地块B")).unwrap();
    assert_eq!(i.format, Format::Kml);
    check_contract(&i.geojson);
    // 0.004° x 0.003° at 41.8°N.
    assert!((area_ha(&i) - 11.08).abs() < 0.02, "{}", area_ha(&i));
    assert!(
        i.notes.iter().any(|n| n.contains("起飞点") && n.contains("point")),
        "the take-off point is noted: {:?}",
        i.notes
    );
    let by_number = import_raw("cpp-arena__shili_nongtian.kml", &pick("1")).unwrap();
    assert_eq!(by_number.field.name.as_deref(), Some("地块A（凹多边形）"));
    assert_eq!(check_contract(&by_number.geojson)[0].len(), 7, "L-shaped plot: 6 vertices, closed");
}

#[test]
fn isoxml_dotnet_all_fields_moved() {
    ambiguous("isoxml-dotnet__AllFieldsMoved_Or_Simplified_Out__TASKDATA.XML", 2);
    let i =
        import_raw("isoxml-dotnet__AllFieldsMoved_Or_Simplified_Out__TASKDATA.XML", &pick("FieldWithHoles")).unwrap();
    check_contract(&i.geojson);
    assert_eq!(n_holes(&i.geojson), 2);
}

#[test]
fn isoxml_dotnet_plugfest_partfields_obstacles_holes() {
    let name = "isoxml-dotnet__Another-single-ACP__TASKDATA.XML";
    let msg = ambiguous(name, 11);
    assert!(msg.contains("PFD-11") && msg.contains("no boundary"), "{msg}");
    // PFD-1 Germany: boundary, an obstacle polygon (PLN A=6) and two point obstacles (PNT A=5).
    let g = import_raw(name, &pick("Germany")).unwrap();
    let ext = check_contract(&g.geojson);
    same_vertices(&ext[0], &reference_exterior("isoxml_net_plugfest_germany_obstacle_de.geojson"));
    assert_eq!(count_role(&g.geojson, "obstacle"), 3);
    let pts = g.geojson["features"].as_array().unwrap().iter().filter(|f| f["geometry"]["type"] == "Point").count();
    assert_eq!(pts, 2, "two point obstacles");
    assert!(g.notes.iter().any(|n| n.contains("headland") || n.contains("flag")), "{:?}", g.notes);
    // PFD-3: interior rings in PLNs of their own become holes.
    let h = import_raw(name, &pick("PFD-3")).unwrap();
    check_contract(&h.geojson);
    assert_eq!(n_holes(&h.geojson), 3);
    assert!((area_ha(&h) - 25.7152).abs() < 0.01, "{}", area_ha(&h));
    // The name of PFD-3 is also PFD-5's: refused, by name, with the ids.
    match import_raw(name, &pick("25.77ha with holes")) {
        Err(ImportError::NoSuchField { problem, .. }) => {
            assert!(problem.contains("PFD-3") && problem.contains("PFD-5"), "{problem}")
        }
        other => panic!("{other:?}"),
    }
    // PFD-6 NAFTA: two holes, an obstacle area, an open obstacle line (a corridor), a point.
    let n = import_raw(name, &pick("PFD-6")).unwrap();
    check_contract(&n.geojson);
    assert_eq!(n_holes(&n.geojson), 2);
    assert_eq!(count_role(&n.geojson, "obstacle"), 3);
    assert!(n.notes.iter().any(|s| s.contains("corridor")));
    // PFD-7: the 834-vertex boundary.
    let big = import_raw(name, &pick("PFD-7")).unwrap();
    let ext = check_contract(&big.geojson);
    assert_eq!(ext[0].len(), 834, "834 points, the last repeating the first");
    // PFD-11 has no boundary.
    let e = import_raw(name, &pick("PFD-11")).unwrap_err();
    assert!(e.to_string().contains("no boundary"), "{e}");
    // Unknown choice lists the fields.
    let e = import_raw(name, &pick("nowhere")).unwrap_err();
    assert!(matches!(e, ImportError::NoSuchField { .. }) && e.to_string().contains("PFD-7"), "{e}");
}

#[test]
fn isoxml_dotnet_coding_data_edge_cases() {
    let name = "isoxml-dotnet__CodingData_Partfields__TASKDATA.XML";
    ambiguous(name, 13);
    for (id, reference, holes) in [
        ("PFD13", "isoxml_net_edgecase_equator_hole_ec.geojson", 1),
        ("PFD12", "isoxml_net_edgecase_oxted_null_meridian_hole_gb.geojson", 1),
        ("PFD9", "isoxml_net_edgecase_novosibirsk_662ha_ru.geojson", 0),
    ] {
        let i = import_raw(name, &pick(id)).unwrap();
        let ext = check_contract(&i.geojson);
        same_vertices(&ext[0], &reference_exterior(reference));
        assert_eq!(n_holes(&i.geojson), holes, "{id}");
    }
}

#[test]
fn isoxml_dotnet_corrupt_stream_lower_case_task_data() {
    let name = "isoxml-dotnet__CorruptStream_TC_130609_1847__TaskData.xml";
    ambiguous(name, 5);
    for (id, reference) in
        [("Fuchsbau", "isoxml_net_fuchsbau_de.geojson"), ("PFD-3", "isoxml_net_hansenhof_de.geojson")]
    {
        let i = import_raw(name, &pick(id)).unwrap();
        same_vertices(&check_contract(&i.geojson)[0], &reference_exterior(reference));
    }
}

#[test]
fn isoxml_dotnet_external_files_zip() {
    let name = "isoxml-dotnet__ExternalFiles_AFE.zip";
    ambiguous(name, 3);
    let i = import_raw(name, &pick("PFD37")).unwrap();
    assert_eq!(i.format, Format::IsoXmlZip);
    check_contract(&i.geojson);
    assert_eq!(n_holes(&i.geojson), 3);
    let j = import_raw(name, &pick("PFD8")).unwrap();
    check_contract(&j.geojson);
    assert!((area_ha(&j) - 29.8966).abs() < 0.01, "73.67 ac: {}", area_ha(&j));
}

#[test]
fn isoxml_dotnet_multi_fields() {
    let name = "isoxml-dotnet__MultiFields__TASKDATA.XML";
    ambiguous(name, 10);
    let i = import_raw(name, &pick("SquareWithTriangleHole")).unwrap();
    check_contract(&i.geojson);
    assert_eq!(n_holes(&i.geojson), 1);
    for id in ["PFD1", "PFD2", "PFD3", "PFD5", "PFD6", "PFD7", "PFD8", "PFD9", "PFD10"] {
        check_contract(&import_raw(name, &pick(id)).unwrap().geojson);
    }
}

#[test]
fn isoxml_dotnet_broken_time_logs_kiel() {
    let name = "isoxml-dotnet__TimeLogs_BrokenTimeLogs__TASKDATA.XML";
    ambiguous(name, 21);
    for (id, reference) in
        [("PFD-18", "isoxml_net_kiel_pfd18_de.geojson"), ("PFD-22", "isoxml_net_kiel_pfd22_de.geojson")]
    {
        let i = import_raw(name, &pick(id)).unwrap();
        same_vertices(&check_contract(&i.geojson)[0], &reference_exterior(reference));
    }
}

#[test]
fn isoxml_js_zipped_taskdata_with_external_partfields() {
    let name = "isoxml-js__2021-04-09T15_33_26_taskdata.zip";
    let msg = ambiguous(name, 15);
    assert!(msg.contains("(no boundary)"));
    for (id, reference) in [
        ("PFD5", "isoxml_js_agrirouter_adelaide_au.geojson"),
        ("PFD3", "isoxml_js_arezzo_it.geojson"),
        ("PFD2", "isoxml_js_concordia_it.geojson"),
        ("PFD6", "isoxml_js_lauingen_de.geojson"),
        ("PFD8", "isoxml_js_supercarate_it.geojson"),
    ] {
        let i = import_raw(name, &pick(id)).unwrap();
        same_vertices(&check_contract(&i.geojson)[0], &reference_exterior(reference));
    }
    let e = import_raw(name, &pick("PFD-2")).unwrap_err();
    assert!(e.to_string().contains("no boundary"));
}

/// Issue 19: PFD9 has an interior ring (in a PLN of its own) that crosses the boundary. It was
/// dropped with a note, so the area the farm file excludes would have been sprayed; it is kept
/// as a hole, and the field parser warns of it, naming the ring and where it crosses.
#[test]
fn isoxml_js_pfd9_hole_crossing_the_boundary_is_kept_and_warned_of() {
    use agri_core::field::{parse_field_geojson, ParseOptions};
    use geo::Area;
    let odd = import_raw("isoxml-js__2021-04-09T15_33_26_taskdata.zip", &pick("PFD9")).unwrap();
    check_contract(&odd.geojson);
    assert_eq!(n_holes(&odd.geojson), 1, "the crossing ring is kept as a hole");
    assert!(odd.notes.iter().any(|n| n.contains("cross the boundary") && n.contains("kept")), "{:?}", odd.notes);
    let input = parse_field_geojson(&odd.geojson.to_string(), &ParseOptions::default()).unwrap();
    assert_eq!(input.warnings.len(), 1, "{:?}", input.warnings);
    let w = &input.warnings[0];
    assert!(
        w.contains("interior ring") && w.contains("crosses") && w.contains("exterior ring") && w.contains("lon "),
        "{w}"
    );
    // The hole's part inside the field is excluded: about 201 m² (issue 19).
    let hole = input.field.obstacles.iter().find(|o| o.source.contains("ring 1")).expect("the hole as an obstacle");
    let agri_core::field::ObstacleShape::Polygon(h) = &hole.shape else { panic!("a polygon") };
    let inside = geo::BooleanOps::intersection(h, &input.field.boundary.0[0]).unsigned_area();
    assert!((150.0..260.0).contains(&inside), "{inside} m² of the hole inside the field");
}

#[test]
fn isoxml_js_test1() {
    ambiguous("isoxml-js__test1__TASKDATA.XML", 2);
    let i = import_raw("isoxml-js__test1__TASKDATA.XML", &pick("Test Field 1")).unwrap();
    check_contract(&i.geojson);
}

#[test]
fn isoxml_py_single_partfield_exports() {
    for (name, reference) in [
        ("isoxml-py__v3_onesoil_demo__TASKDATA.XML", Some("isoxml_py_onesoil_demo_ua.geojson")),
        ("isoxml-py__v4_cnh_export__TASKDATA.XML", Some("isoxml_py_cnh_blt_at.geojson")),
        ("isoxml-py__v4_farmdoc_field_export__TASKDATA.XML", Some("isoxml_py_farmdoc_lagerfeld_at.geojson")),
        ("isoxml-py__v4_farmdoc_fertilizer_map_1__TASKDATA.XML", None),
        ("isoxml-py__v4_geobird_guidance_v4-4__TASKDATA.XML", None),
    ] {
        let i = import_raw(name, &ImportOptions::default()).unwrap_or_else(|e| panic!("{name}: {e}"));
        let ext = check_contract(&i.geojson);
        if let Some(r) = reference {
            same_vertices(&ext[0], &reference_exterior(r));
        }
    }
    let g = import_raw("isoxml-py__v4_geobird_guidance_v4-4__TASKDATA.XML", &ImportOptions::default()).unwrap();
    assert!(g.notes.iter().any(|n| n.contains("guidance")), "guidance left out, with a note");
}

#[test]
fn isoxml_py_full_task_one_partfield_without_boundary() {
    let i = import_raw("isoxml-py__v4_full_task__TASKDATA.XML", &ImportOptions::default()).unwrap();
    assert_eq!(i.field.id, "PFD2");
    check_contract(&i.geojson);
    assert!(i.notes.iter().any(|n| n.contains("only field with a boundary")));
    assert!(i.notes.iter().any(|n| n.contains("field access")));
    let e = import_raw("isoxml-py__v4_full_task__TASKDATA.XML", &pick("PFD1")).unwrap_err();
    assert!(e.to_string().contains("no boundary"));
}

#[test]
fn isoxml_py_deutz_multi_file_folder() {
    let path = raw("isoxml-py__v4_deutz_export/TASKDATA.XML");
    let i = import_path(&path, &ImportOptions::default()).unwrap();
    same_vertices(&check_contract(&i.geojson)[0], &reference_exterior("isoxml_py_deutz_testfeld_at.geojson"));
    // Without the folder around it, the partfields are missing: refused, saying where they are.
    let bytes = std::fs::read(&path).unwrap();
    let e = agri_formats::import_field(&agri_formats::Input::new("TASKDATA.XML", &bytes), &ImportOptions::default())
        .unwrap_err();
    let m = e.to_string();
    assert!(m.contains("PFD00000.XML") && m.contains("folder"), "{m}");
    // The side files alone are refused with a pointer to TASKDATA.XML.
    let pfd = std::fs::read(raw("isoxml-py__v4_deutz_export/PFD00000.XML")).unwrap();
    let e = agri_formats::import_field(&agri_formats::Input::new("PFD00000.XML", &pfd), &ImportOptions::default())
        .unwrap_err();
    assert!(e.to_string().contains("TASKDATA.XML"), "{e}");
}

#[test]
fn list_shows_every_partfield() {
    let (f, list) = list_path(&raw("isoxml-dotnet__Another-single-ACP__TASKDATA.XML"));
    assert_eq!(f, Format::IsoXml);
    assert_eq!(list.len(), 11);
    assert_eq!(list.iter().filter(|e| e.parts == 0).count(), 1);
    let g = list.iter().find(|e| e.id == "PFD-1").unwrap();
    assert_eq!(g.name.as_deref(), Some("Germany"));
    assert!((g.area_m2.unwrap() / 1e4 - 14.47).abs() < 0.01);
    assert!((g.declared_area_m2.unwrap() / 1e4 - 14.4684).abs() < 1e-3);
}
