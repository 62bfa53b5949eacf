use super::*;
use crate::field::LocalFrame;
use geo::polygon;

fn fc(features: &str) -> String {
    format!(r#"{{"type":"FeatureCollection","features":[{features}]}}"#)
}

fn square(name: &str, rate: &str, x0: f64, x1: f64) -> String {
    format!(
        r#"{{"type":"Feature","properties":{{"name":"{name}","rate_l_ha":{rate}}},"geometry":{{"type":"Polygon","coordinates":[[[{x0},0],[{x1},0],[{x1},60],[{x0},60],[{x0},0]]]}}}}"#
    )
}

fn err(text: &str) -> String {
    parse_prescription_geojson(text, &LocalFrame::Local).unwrap_err().to_string()
}

#[test]
fn bad_prescriptions_are_refused_naming_the_zone() {
    let e = err(&fc(&square("a", "-1", 0.0, 50.0)));
    assert!(e.starts_with("invalid option --prescription: zone 0 (\"a\"): rate_l_ha is -1"), "{e}");
    let e = err(&fc(&square("a", "NaN", 0.0, 50.0)));
    assert!(e.contains("zone 0 (\"a\"): rate_l_ha is NaN"), "{e}");
    let e = err(&fc(&square("a", "\"12\"", 0.0, 50.0)));
    assert!(e.contains("zone 0 (\"a\"): rate_l_ha is \"12\", not a number"), "{e}");
    let no_rate = r#"{"type":"Feature","properties":{"name":"b"},"geometry":{"type":"Polygon","coordinates":[[[0,0],[1,0],[1,1],[0,0]]]}}"#;
    let e = err(&fc(no_rate));
    assert!(e.contains("zone 0 (\"b\"): no rate_l_ha"), "{e}");
    let e = err(&fc(&format!("{},{}", square("a", "10", 0.0, 50.0), square("b", "20", 40.0, 100.0))));
    assert!(e.contains("zone 0 (\"a\") (10 L/ha) and zone 1 (\"b\") (20 L/ha) overlap by 600.00 m²"), "{e}");
    let e = err(&fc(&square("a", "20000", 0.0, 50.0)));
    assert!(e.contains("more than 10000 L/ha"), "{e}");
    let bow = r#"{"type":"Feature","properties":{"rate_l_ha":3},"geometry":{"type":"Polygon","coordinates":[[[0,0],[10,10],[10,0],[0,10],[0,0]]]}}"#;
    let e = err(&fc(bow));
    assert!(e.contains("zone 0: the polygon is not valid"), "{e}");
    let unit = r#"{"type":"Feature","properties":{"rate_l_ha":3,"unit":"kg/ha"},"geometry":{"type":"Polygon","coordinates":[[[0,0],[10,10],[10,0],[0,0]]]}}"#;
    assert!(err(&fc(unit)).contains("unit is \"kg/ha\""));
    assert!(err("[1,2]").contains("expected a GeoJSON FeatureCollection"));
    assert!(err("{").contains("not JSON"));
    assert!(err(&fc("")).contains("no zones"));
    let point = r#"{"type":"Feature","properties":{"rate_l_ha":3},"geometry":{"type":"Point","coordinates":[0,0]}}"#;
    assert!(err(&fc(point)).contains("a zone is a Polygon or MultiPolygon"));
}

#[test]
fn overlapping_zones_of_one_rate_and_touching_zones_are_accepted() {
    let rx = parse_prescription_geojson(
        &fc(&format!(
            "{},{},{}",
            square("a", "10", 0.0, 50.0),
            square("b", "10", 40.0, 60.0),
            square("c", "0", 60.0, 100.0)
        )),
        &LocalFrame::Local,
    )
    .unwrap();
    assert_eq!(rx.zones().len(), 3);
    assert_eq!(rx.rate_at(geo::Coord { x: 45.0, y: 5.0 }, None), Some(10.0));
    assert_eq!(rx.rate_at(geo::Coord { x: 80.0, y: 5.0 }, Some(7.0)), Some(0.0));
    assert_eq!(rx.rate_at(geo::Coord { x: 120.0, y: 5.0 }, Some(7.0)), Some(7.0));
}

#[test]
fn a_wgs84_prescription_lands_in_the_fields_frame() {
    let frame = LocalFrame::Geodetic { origin: [10.0, 50.0] };
    let text = fc(
        r#"{"type":"Feature","id":7,"properties":{"rate_l_ha":15},"geometry":{"type":"Polygon","coordinates":[[[10,50],[10.001,50],[10.001,50.001],[10,50.001],[10,50]]]}}"#,
    );
    let rx = parse_prescription_geojson(&text, &frame).unwrap();
    assert_eq!(rx.zones()[0].name, "7");
    let a = rx.zones()[0].area.unsigned_area();
    // 0.001° × 0.001° at 50° N: about 71.7 m × 111.2 m.
    assert!((a - 71.7 * 111.2).abs() < 60.0, "{a}");
    let out = fc(
        r#"{"type":"Feature","properties":{"rate_l_ha":15},"geometry":{"type":"Polygon","coordinates":[[[10,50],[200,50],[10,51],[10,50]]]}}"#,
    );
    assert!(parse_prescription_geojson(&out, &frame).unwrap_err().to_string().contains("not lon/lat in range"));
}

fn rx_of(zones: &[(&str, f64, f64, f64)]) -> Prescription {
    let fs: Vec<String> = zones.iter().map(|(n, r, a, b)| square(n, &r.to_string(), *a, *b)).collect();
    parse_prescription_geojson(&fc(&fs.join(",")), &LocalFrame::Local).unwrap()
}

#[test]
fn a_line_is_cut_at_each_boundary_and_short_pieces_take_the_higher_rate() {
    let rx = rx_of(&[("a", 10.0, 20.0, 50.0), ("b", 30.0, 50.0, 52.0), ("c", 0.0, 70.0, 90.0)]);
    let line = [geo::Coord { x: 0.0, y: 5.0 }, geo::Coord { x: 100.0, y: 5.0 }];
    let ps = split::pieces(&line, &rx, Some(20.0), 0.0);
    let got: Vec<(f64, f64, f64)> = ps.iter().map(|p| (p.s0, p.s1, p.rate)).collect();
    assert_eq!(
        got,
        vec![
            (0.0, 20.0, 20.0),
            (20.0, 50.0, 10.0),
            (50.0, 52.0, 30.0),
            (52.0, 70.0, 20.0),
            (70.0, 90.0, 0.0),
            (90.0, 100.0, 20.0)
        ]
    );
    // With a 3 m minimum the 2 m piece at 30 L/ha grows by the metre it lacks into its
    // neighbour of the higher rate (20, not 10): 30 from 50 to 53 m, not over all of the
    // neighbour (which would over-dose 18 m of it by half).
    let ps = split::pieces(&line, &rx, Some(20.0), 3.0);
    let got: Vec<(f64, f64, f64)> = ps.iter().map(|p| (p.s0, p.s1, p.rate)).collect();
    assert_eq!(
        got,
        vec![
            (0.0, 20.0, 20.0),
            (20.0, 50.0, 10.0),
            (50.0, 53.0, 30.0),
            (53.0, 70.0, 20.0),
            (70.0, 90.0, 0.0),
            (90.0, 100.0, 20.0)
        ]
    );
    // A short piece at a lower rate than its neighbour takes the neighbour's rate.
    let rx2 = rx_of(&[("low", 5.0, 40.0, 42.0)]);
    let ps = split::pieces(&line, &rx2, Some(20.0), 3.0);
    assert_eq!(ps, vec![split::Piece { s0: 0.0, s1: 100.0, rate: 20.0 }]);
    // Pieces tile the line, no point gets less than its own rate, and the over-dose stays
    // within the minimum of each of the five boundaries.
    for min in [0.0, 3.0, 25.0] {
        let ps = split::pieces(&line, &rx, Some(20.0), min);
        assert_eq!(ps.first().unwrap().s0, 0.0);
        assert_eq!(ps.last().unwrap().s1, 100.0);
        assert!(ps.windows(2).all(|w| w[0].s1 == w[1].s0));
        for p in &ps {
            for k in 1..20 {
                let x = p.s0 + (p.s1 - p.s0) * k as f64 / 20.0;
                let own = rx.rate_at(geo::Coord { x, y: 5.0 }, Some(20.0)).unwrap();
                assert!(p.rate >= own, "{min}: {p:?} at {x} under-doses {own}");
            }
        }
        let over: f64 = (0..1000)
            .map(|k| 0.05 + 0.1 * k as f64)
            .filter(|&x| {
                let own = rx.rate_at(geo::Coord { x, y: 5.0 }, Some(20.0)).unwrap();
                ps.iter().any(|p| p.s0 <= x && x < p.s1 && p.rate > own)
            })
            .count() as f64
            * 0.1;
        assert!(over <= 5.0 * min + 1e-9, "{min}: {over} m over-dosed");
    }
}

#[test]
fn rate_0_zones_and_skipped_outside_become_no_spray_zones() {
    let field = crate::Field {
        boundary: geo::MultiPolygon::new(vec![
            polygon![(x: 0.0, y: 0.0), (x: 100.0, y: 0.0), (x: 100.0, y: 60.0), (x: 0.0, y: 60.0)],
        ]),
        obstacles: vec![],
        no_spray: vec![],
        sensitive: vec![],
    };
    let mut cfg = crate::PlanConfig::default();
    assert!(matches!(planning_field(&field, &cfg).unwrap(), std::borrow::Cow::Borrowed(_)));
    cfg.prescription = Some(std::sync::Arc::new(rx_of(&[("a", 10.0, 0.0, 30.0), ("z", 0.0, 60.0, 130.0)])));
    let f = planning_field(&field, &cfg).unwrap();
    assert_eq!(f.no_spray.len(), 1);
    assert!((f.no_spray[0].unsigned_area() - 40.0 * 60.0).abs() < 1e-6);
    cfg.outside_zones = OutsideZones::Skip;
    let f = planning_field(&field, &cfg).unwrap();
    let off: f64 = f.no_spray.iter().map(|p| p.unsigned_area()).sum();
    assert!((off - 70.0 * 60.0).abs() < 1e-6, "{off}");
    cfg.prescription = Some(std::sync::Arc::new(rx_of(&[("z", 0.0, 0.0, 100.0)])));
    assert!(planning_field(&field, &cfg).unwrap_err().to_string().contains("nothing of the field to spray"));
}
