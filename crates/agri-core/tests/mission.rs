//! Mission export: every format is parsed back and checked against the plan it came from.

use agri_core::field::{Field, LocalFrame, Obstacle, ObstacleShape};
use agri_core::io::plan_geojson::plan_to_geojson;
use agri_core::mission::csv::{to_csv, CSV_HEADER};
use agri_core::mission::fence::geofence_from_field;
use agri_core::mission::kml::to_kml;
use agri_core::mission::qgc::to_qgc_plan;
use agri_core::mission::read::{plan_geo_from_geojson, plan_geo_from_plan, PlanReadOptions};
use agri_core::mission::wpl::{to_wpl, WPL_FIELDS, WPL_HEADER};
use agri_core::mission::*;
use agri_core::AgriError;
use agri_core::SegmentKind;
use agri_core::{plan_path, PlanConfig};
use geo::{Coord, LineString, MultiPolygon, Polygon};
use serde_json::Value;

/// 1e-7 degrees: the precision the issue asks of mission coordinates (about 1 cm).
const DEG_TOL: f64 = 1e-7;
const ORIGIN: [f64; 2] = [8.5451, 47.3985];

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Polygon<f64> {
    Polygon::new(LineString::from(vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)]), vec![])
}

/// A 120 m x 70 m field with a large (type B) building and a small (type A) pole.
fn field() -> Field {
    Field {
        boundary: MultiPolygon::new(vec![rect(0.0, 0.0, 120.0, 70.0)]),
        obstacles: vec![
            Obstacle { shape: ObstacleShape::Polygon(rect(50.0, 25.0, 70.0, 45.0)), source: "building".into() },
            Obstacle {
                shape: ObstacleShape::Circle { centre: Coord { x: 100.0, y: 15.0 }, radius: 0.5 },
                source: "pole".into(),
            },
        ],
        no_spray: vec![],
        sensitive: vec![],
    }
}

/// A real plan of `field()` as plan GeoJSON text in lon/lat.
fn plan_text() -> (String, Field) {
    let f = field();
    let cfg = PlanConfig::new(5.0).with_home(Coord { x: -5.0, y: -5.0 });
    let p = plan_path(&f, &cfg).expect("plans");
    let doc = plan_to_geojson(&p, &LocalFrame::Geodetic { origin: ORIGIN });
    (serde_json::to_string(&doc).unwrap(), f)
}

fn plan_geo() -> PlanGeo {
    plan_geo_from_geojson(&plan_text().0, &PlanReadOptions::default()).expect("reads the plan")
}

/// The plan file's own waypoints and lines, read with serde_json (independently of the reader).
fn raw_waypoints(text: &str, vehicle: u64) -> Vec<(f64, f64, bool)> {
    let v: Value = serde_json::from_str(text).unwrap();
    let mut w: Vec<(u64, f64, f64, bool)> = v["features"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|f| f["properties"]["kind"] == "waypoint" && f["properties"]["vehicle"].as_u64() == Some(vehicle))
        .map(|f| {
            let c = &f["geometry"]["coordinates"];
            (
                f["properties"]["seq"].as_u64().unwrap(),
                c[0].as_f64().unwrap(),
                c[1].as_f64().unwrap(),
                f["properties"]["spray"].as_bool().unwrap(),
            )
        })
        .collect();
    w.sort_by_key(|x| x.0);
    w.into_iter().map(|(_, lon, lat, s)| (lon, lat, s)).collect()
}

fn raw_lines(text: &str, kind: &str) -> Vec<Vec<[f64; 2]>> {
    let v: Value = serde_json::from_str(text).unwrap();
    v["features"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|f| f["properties"]["kind"] == kind)
        .map(|f| {
            f["geometry"]["coordinates"]
                .as_array()
                .unwrap()
                .iter()
                .map(|c| [c[0].as_f64().unwrap(), c[1].as_f64().unwrap()])
                .collect()
        })
        .collect()
}

/// A parsed mission item: (command, frame, params, autocontinue).
#[derive(Debug, Clone, Copy)]
struct Item {
    command: u16,
    frame: u8,
    p: [f64; 7],
}

/// Parses `QGC WPL 110` text strictly: header, 12 tab-separated fields, consecutive indices.
fn parse_wpl(text: &str) -> (Vec<Item>, Item) {
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(WPL_HEADER), "first line is exactly the header");
    let mut items = Vec::new();
    for (i, l) in lines.enumerate() {
        let f: Vec<&str> = l.split('\t').collect();
        assert_eq!(f.len(), WPL_FIELDS, "line {i} has {} fields: {l:?}", f.len());
        assert_eq!(f[0].parse::<usize>().unwrap(), i, "index of line {i}");
        assert_eq!(f[1], if i == 0 { "1" } else { "0" }, "current flag of line {i}");
        assert_eq!(f[11], "1", "autocontinue of line {i}");
        let mut p = [0.0; 7];
        for k in 0..7 {
            p[k] = f[4 + k]
                .parse::<f64>()
                .unwrap_or_else(|_| panic!("param {} of line {i} is a number: {:?}", k + 1, f[4 + k]));
            assert!(p[k].is_finite());
        }
        items.push(Item { frame: f[2].parse().unwrap(), command: f[3].parse().unwrap(), p });
    }
    let home = items.remove(0);
    (items, home)
}

/// Parses a `.plan` text, checking every key QGroundControl requires when loading.
fn parse_qgc(text: &str) -> (Vec<Item>, [f64; 2], Value) {
    let v: Value = serde_json::from_str(text).expect("valid JSON");
    assert_eq!(v["fileType"], "Plan");
    assert_eq!(v["version"], 1);
    assert!(v["groundStation"].is_string());
    for k in ["mission", "geoFence", "rallyPoints"] {
        assert!(v[k].is_object(), "top-level {k} object");
    }
    let m = &v["mission"];
    assert_eq!(m["version"], 2);
    for k in ["firmwareType", "vehicleType", "cruiseSpeed", "hoverSpeed", "globalPlanAltitudeMode"] {
        assert!(m[k].is_number(), "mission.{k} is a number");
    }
    let home = m["plannedHomePosition"].as_array().expect("plannedHomePosition array");
    assert_eq!(home.len(), 3, "plannedHomePosition is [lat, lon, alt]");
    let items = m["items"].as_array().expect("items array");
    assert!(!items.is_empty());
    let mut out = Vec::new();
    for (i, it) in items.iter().enumerate() {
        assert_eq!(it["type"], "SimpleItem");
        assert_eq!(it["doJumpId"].as_u64(), Some(i as u64 + 1), "doJumpId numbered from 1");
        assert!(it["autoContinue"].is_boolean());
        let params = it["params"].as_array().expect("params array");
        assert_eq!(params.len(), 7, "params has 7 values");
        let mut p = [0.0; 7];
        for k in 0..7 {
            p[k] = match &params[k] {
                Value::Null => {
                    assert!(k < 4, "only param1..4 may be null (NaN)");
                    f64::NAN
                }
                x => x.as_f64().expect("param is a number"),
            };
        }
        out.push(Item {
            command: it["command"].as_u64().unwrap() as u16,
            frame: it["frame"].as_u64().unwrap() as u8,
            p,
        });
    }
    let g = &v["geoFence"];
    assert_eq!(g["version"], 2);
    assert!(g["circles"].is_array() && g["polygons"].is_array());
    assert_eq!(v["rallyPoints"]["version"], 2);
    assert!(v["rallyPoints"]["points"].is_array());
    (out, [home[1].as_f64().unwrap(), home[0].as_f64().unwrap()], v)
}

/// A leg flown between two NAV_WAYPOINTs: (from, to, nozzles on, commanded speed).
type Leg = ([f64; 2], [f64; 2], bool, f64);

/// Flies the items: the sprayer state and speed in force on each leg between waypoints.
fn legs(items: &[Item], ctl: SprayerControl) -> Vec<Leg> {
    let mut out = Vec::new();
    let mut on = false;
    let mut speed = f64::NAN;
    let mut prev: Option<[f64; 2]> = None;
    for it in items {
        let mi = MissionItem { command: it.command, frame: it.frame, params: it.p, autocontinue: true };
        if let Some(s) = mi.spray_state(ctl) {
            on = s;
        } else if it.command == MAV_CMD_DO_CHANGE_SPEED {
            speed = it.p[1];
        } else if it.command == MAV_CMD_NAV_WAYPOINT {
            let here = [it.p[5], it.p[4]];
            if let Some(a) = prev {
                out.push((a, here, on, speed));
            }
            prev = Some(here);
        }
    }
    out
}

fn close(a: [f64; 2], b: [f64; 2]) -> bool {
    (a[0] - b[0]).abs() <= DEG_TOL && (a[1] - b[1]).abs() <= DEG_TOL
}

/// Every spray line's legs are flown with the nozzles on, every turn and transit leg with them
/// off, and spray legs at the spray speed.
fn check_against_plan(items: &[Item], text: &str, ctl: SprayerControl) {
    let lg = legs(items, ctl);
    let find = |a: [f64; 2], b: [f64; 2]| lg.iter().find(|l| close(l.0, a) && close(l.1, b)).copied();
    let spray = raw_lines(text, "spray");
    assert!(spray.len() >= 10, "the test plan has spray lines ({})", spray.len());
    for (i, line) in spray.iter().enumerate() {
        for w in line.windows(2) {
            let l = find(w[0], w[1]).unwrap_or_else(|| panic!("spray line {i}: leg {:?} -> {:?} is flown", w[0], w[1]));
            assert!(l.2, "spray line {i}: nozzles on along it");
            assert!((l.3 - 5.0).abs() < 1e-6, "spray line {i} at the spray speed, got {}", l.3);
        }
    }
    for kind in ["turn", "transit"] {
        for (i, line) in raw_lines(text, kind).iter().enumerate() {
            for w in line.windows(2) {
                if close(w[0], w[1]) {
                    continue;
                }
                let l = find(w[0], w[1]).unwrap_or_else(|| panic!("{kind} {i}: leg flown"));
                assert!(!l.2, "{kind} {i}: nozzles off");
            }
        }
    }
    for line in raw_lines(text, "transit") {
        for w in line.windows(2) {
            if let Some(l) = find(w[0], w[1]) {
                assert!((l.3 - 8.0).abs() < 1e-6, "transit at the transit speed, got {}", l.3);
            }
        }
    }
    // Switching balances: every "on" is followed by an "off" before the next "on".
    let mut on = false;
    let mut n_on = 0;
    for it in items {
        let mi = MissionItem { command: it.command, frame: it.frame, params: it.p, autocontinue: true };
        match mi.spray_state(ctl) {
            Some(true) => {
                assert!(!on, "no double on");
                on = true;
                n_on += 1;
            }
            Some(false) => {
                assert!(on, "no off without on");
                on = false;
            }
            None => {}
        }
    }
    assert!(!on, "the sprayer ends off");
    assert!(n_on >= 1);
}

fn check_waypoints(items: &[Item], text: &str) {
    let wps = raw_waypoints(text, 0);
    let navs: Vec<&Item> = items.iter().filter(|i| i.command == MAV_CMD_NAV_WAYPOINT).collect();
    assert_eq!(navs.len(), wps.len(), "one NAV_WAYPOINT per plan waypoint");
    for (k, (n, w)) in navs.iter().zip(&wps).enumerate() {
        assert!((n.p[4] - w.1).abs() <= DEG_TOL && (n.p[5] - w.0).abs() <= DEG_TOL, "waypoint {k} coordinates");
        assert_eq!(n.frame, MAV_FRAME_GLOBAL_RELATIVE_ALT, "relative altitude frame");
        assert_eq!(n.p[6], 3.0, "altitude above home");
    }
    // The wait for the take-off time (NAV_DELAY 93) first, when the plan has times.
    let first = items.iter().find(|i| i.command != 93);
    assert_eq!(first.map(|i| i.command), Some(MAV_CMD_NAV_TAKEOFF), "take-off first");
    assert_eq!(items.last().map(|i| i.command), Some(MAV_CMD_NAV_LAND), "landing last");
}

#[test]
fn wpl_round_trip_matches_the_plan() {
    let (text, _) = plan_text();
    let pg = plan_geo_from_geojson(&text, &PlanReadOptions::default()).unwrap();
    let ms = build_missions(&pg, &exact()).unwrap();
    assert_eq!(ms.len(), 1);
    let wpl = to_wpl(&ms[0]);
    let (items, home) = parse_wpl(&wpl);
    assert_eq!((home.frame, home.command), (MAV_FRAME_GLOBAL, MAV_CMD_NAV_WAYPOINT), "line 0 is the home position");
    let h = pg.home.expect("the plan has a home");
    assert!((home.p[4] - h[1]).abs() <= DEG_TOL && (home.p[5] - h[0]).abs() <= DEG_TOL, "home coordinates");
    check_waypoints(&items, &text);
    check_against_plan(&items, &text, SprayerControl::Sprayer);
    let sprayer: Vec<&Item> = items.iter().filter(|i| i.command == MAV_CMD_DO_SPRAYER).collect();
    assert!(sprayer.iter().all(|i| i.p[0] == 1.0 || i.p[0] == 0.0), "DO_SPRAYER param1 is 1 or 0");
    assert_eq!(sprayer.len(), 2 * ms[0].n_spray_on);
}

#[test]
fn qgc_plan_has_every_key_and_matches_the_plan() {
    let (text, f) = plan_text();
    let pg = plan_geo_from_geojson(&text, &PlanReadOptions::default()).unwrap();
    let ms = build_missions(&pg, &exact()).unwrap();
    let fence = geofence_from_field(&f, &LocalFrame::Geodetic { origin: ORIGIN }, None, 5.0).unwrap();
    let plan = to_qgc_plan(&ms[0], &fence, MAV_AUTOPILOT_ARDUPILOTMEGA, 2);
    let (items, home, v) = parse_qgc(&plan);
    let h = pg.home.unwrap();
    assert!(close(home, h), "plannedHomePosition is [lat, lon, alt] of home");
    check_waypoints(&items, &text);
    check_against_plan(&items, &text, SprayerControl::Sprayer);
    // Field as inclusion, the building (type B) as exclusion, the pole (type A) not fenced.
    let polys = v["geoFence"]["polygons"].as_array().unwrap();
    assert_eq!(polys.len(), 2);
    assert_eq!(polys[0]["inclusion"], true);
    assert_eq!(polys[1]["inclusion"], false);
    assert!(v["geoFence"]["circles"].as_array().unwrap().is_empty());
    for p in polys {
        let pts: Vec<[f64; 2]> =
            p["polygon"].as_array().unwrap().iter().map(|c| [c[1].as_f64().unwrap(), c[0].as_f64().unwrap()]).collect();
        assert_eq!(pts.len(), 4, "rectangles, open rings");
        let a2: f64 = (0..4).map(|i| pts[i][0] * pts[(i + 1) % 4][1] - pts[(i + 1) % 4][0] * pts[i][1]).sum();
        assert!(a2 < 0.0, "fence polygons are clockwise");
    }
    // The inclusion polygon is the field: its corners map back to the local rectangle.
    let frame = LocalFrame::Geodetic { origin: ORIGIN };
    let corner = polys[0]["polygon"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| frame.to_local(Coord { x: c[1].as_f64().unwrap(), y: c[0].as_f64().unwrap() }));
    for c in corner {
        assert!(
            (c.x.abs() < 1e-3 || (c.x - 120.0).abs() < 1e-3) && (c.y.abs() < 1e-3 || (c.y - 70.0).abs() < 1e-3),
            "corner {c:?}"
        );
    }
}

#[test]
fn servo_and_relay_options() {
    let (text, _) = plan_text();
    let pg = plan_geo_from_geojson(&text, &PlanReadOptions::default()).unwrap();
    for ctl in
        [SprayerControl::Servo { channel: 9, pwm_on: 1900, pwm_off: 1100 }, SprayerControl::Relay { instance: 2 }]
    {
        let opts = MissionOptions { sprayer: ctl, ..exact() };
        let m = &build_missions(&pg, &opts).unwrap()[0];
        let (items, _) = parse_wpl(&to_wpl(m));
        assert!(!items.iter().any(|i| i.command == MAV_CMD_DO_SPRAYER), "no DO_SPRAYER with {ctl:?}");
        let cmd = match ctl {
            SprayerControl::Servo { .. } => MAV_CMD_DO_SET_SERVO,
            _ => MAV_CMD_DO_SET_RELAY,
        };
        assert_eq!(items.iter().filter(|i| i.command == cmd).count(), 2 * m.n_spray_on);
        check_against_plan(&items, &text, ctl);
    }
}

#[test]
fn return_to_launch_option_ends_with_rtl() {
    let pg = plan_geo();
    let opts = MissionOptions { end: MissionEnd::ReturnToLaunch, ..exact() };
    let m = &build_missions(&pg, &opts).unwrap()[0];
    let (items, _) = parse_wpl(&to_wpl(m));
    assert_eq!(items.last().unwrap().command, MAV_CMD_NAV_RETURN_TO_LAUNCH);
}

#[test]
fn in_memory_plan_gives_the_same_mission_as_its_file() {
    let f = field();
    let cfg = PlanConfig::new(5.0).with_home(Coord { x: -5.0, y: -5.0 });
    let p = plan_path(&f, &cfg).unwrap();
    let frame = LocalFrame::Geodetic { origin: ORIGIN };
    let mem = plan_geo_from_plan(&p, &frame, None).unwrap();
    let file = plan_geo();
    assert_eq!(mem.routes.len(), file.routes.len());
    let (a, b) = (&mem.routes[0].waypoints, &file.routes[0].waypoints);
    assert_eq!(a.len(), b.len());
    for (x, y) in a.iter().zip(b) {
        assert!(close([x.lon, x.lat], [y.lon, y.lat]));
        assert_eq!(x.spray, y.spray);
    }
}

fn two_vehicle_plan() -> String {
    let wp = |v: u32, seq: u32, lon: f64, lat: f64, spray: bool, speed: f64| {
        format!(
            r#"{{"type":"Feature","properties":{{"kind":"waypoint","vehicle":{v},"seq":{seq},"spray":{spray},"speed_mps":{speed},"t_s":{seq}}},"geometry":{{"type":"Point","coordinates":[{lon},{lat}]}}}}"#
        )
    };
    let line = |v: u32, kind: &str, a: [f64; 2], b: [f64; 2]| {
        format!(
            r#"{{"type":"Feature","properties":{{"kind":"{kind}","vehicle":{v}}},"geometry":{{"type":"LineString","coordinates":[[{},{}],[{},{}]]}}}}"#,
            a[0], a[1], b[0], b[1]
        )
    };
    let f = [
        line(0, "spray", [10.0, 50.0], [10.001, 50.0]),
        line(1, "spray", [10.0, 50.001], [10.001, 50.001]),
        // file order differs from seq order: seq wins
        wp(0, 1, 10.001, 50.0, false, 0.0),
        wp(0, 0, 10.0, 50.0, true, 4.0),
        wp(1, 0, 10.0, 50.001, true, 4.0),
        wp(1, 1, 10.001, 50.001, false, 0.0),
    ];
    format!(r#"{{"type":"FeatureCollection","properties":{{"width_m":5}},"features":[{}]}}"#, f.join(","))
}

#[test]
fn one_mission_per_vehicle() {
    let pg = plan_geo_from_geojson(&two_vehicle_plan(), &PlanReadOptions::default()).unwrap();
    let ms = build_missions(&pg, &exact()).unwrap();
    assert_eq!(ms.iter().map(|m| m.vehicle).collect::<Vec<_>>(), vec![0, 1]);
    for (m, lat) in ms.iter().zip([50.0, 50.001]) {
        let (items, home) = parse_wpl(&to_wpl(m));
        assert!((home.p[4] - lat).abs() < DEG_TOL, "home defaults to the vehicle's first waypoint");
        let navs: Vec<&Item> = items.iter().filter(|i| i.command == MAV_CMD_NAV_WAYPOINT).collect();
        assert_eq!(navs.len(), 2);
        assert!((navs[0].p[5] - 10.0).abs() < DEG_TOL && (navs[1].p[5] - 10.001).abs() < DEG_TOL, "seq order");
        let lg = legs(&items, SprayerControl::Sprayer);
        assert_eq!(lg.len(), 1);
        assert!(lg[0].2 && (lg[0].3 - 4.0).abs() < 1e-9, "the plan's own spray speed");
    }
}

#[test]
fn local_plan_needs_an_origin() {
    let text = r#"{"type":"FeatureCollection","properties":{"crs":"local"},"features":[
      {"type":"Feature","properties":{"kind":"spray","vehicle":0},"geometry":{"type":"LineString","coordinates":[[0,0],[100,0]]}}]}"#;
    match plan_geo_from_geojson(text, &PlanReadOptions::default()) {
        Err(AgriError::InvalidOptions { option, problem }) => {
            assert_eq!(option, "origin");
            assert!(problem.contains("local"), "{problem}");
        }
        other => panic!("refused, got {other:?}"),
    }
    let pg = plan_geo_from_geojson(text, &PlanReadOptions { origin: Some(ORIGIN) }).unwrap();
    let w = &pg.routes[0].waypoints;
    assert_eq!(w.len(), 2, "waypoints from the line when the plan has none");
    assert!(close([w[0].lon, w[0].lat], ORIGIN));
    assert!(w[0].spray && !w[1].spray);
    let back = LocalFrame::Geodetic { origin: ORIGIN }.to_local(Coord { x: w[1].lon, y: w[1].lat });
    assert!((back.x - 100.0).abs() < 1e-6 && back.y.abs() < 1e-6);
}

#[test]
fn metres_without_crs_are_refused() {
    let text = r#"{"type":"FeatureCollection","features":[
      {"type":"Feature","properties":{"kind":"spray"},"geometry":{"type":"LineString","coordinates":[[500,300],[600,300]]}}]}"#;
    let e = plan_geo_from_geojson(text, &PlanReadOptions::default()).unwrap_err();
    assert!(e.to_string().contains("not WGS84 lon/lat"), "{e}");
    assert!(plan_geo_from_geojson("[1,2]", &PlanReadOptions::default()).is_err());
    assert!(plan_geo_from_geojson("not json", &PlanReadOptions::default()).is_err());
    let empty = r#"{"type":"FeatureCollection","features":[]}"#;
    let pg = plan_geo_from_geojson(empty, &PlanReadOptions::default()).unwrap();
    assert!(matches!(build_missions(&pg, &exact()), Err(AgriError::Planning(_))));
}

#[test]
fn csv_rows_match_waypoints() {
    let (text, _) = plan_text();
    let pg = plan_geo_from_geojson(&text, &PlanReadOptions::default()).unwrap();
    let m = &build_missions(&pg, &exact()).unwrap()[0];
    let csv = to_csv(m);
    let mut lines = csv.lines();
    assert_eq!(lines.next(), Some(CSV_HEADER));
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let wps = raw_waypoints(&text, 0);
    assert_eq!(rows.len(), wps.len());
    for (r, w) in rows.iter().zip(&wps) {
        assert_eq!(r.len(), 6);
        assert!((r[0].parse::<f64>().unwrap() - w.1).abs() <= DEG_TOL);
        assert!((r[1].parse::<f64>().unwrap() - w.0).abs() <= DEG_TOL);
        if w.2 {
            assert_eq!(r[3], "5", "spray legs at 5 m/s");
        }
        assert_eq!(r[4], if w.2 { "1" } else { "0" });
        assert!(r[5].parse::<f64>().unwrap() >= 0.0);
    }
}

#[test]
fn kml_styles_spray_and_transit_apart() {
    let (text, f) = plan_text();
    let pg = plan_geo_from_geojson(&text, &PlanReadOptions::default()).unwrap();
    let fence = geofence_from_field(&f, &LocalFrame::Geodetic { origin: ORIGIN }, None, 5.0).unwrap();
    let kml = to_kml("test <field> & co", &pg, Some(&fence), 3.0);
    let doc = roxmltree::Document::parse(&kml).expect("well-formed XML");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "kml");
    assert_eq!(root.tag_name().namespace(), Some("http://www.opengis.net/kml/2.2"));
    let style_of = |s: &str| doc.descendants().filter(|n| n.has_tag_name("styleUrl") && n.text() == Some(s)).count();
    assert_eq!(style_of("#spray"), raw_lines(&text, "spray").len());
    assert_eq!(style_of("#transit"), raw_lines(&text, "transit").len());
    assert_eq!(style_of("#turn"), raw_lines(&text, "turn").len());
    assert_eq!(style_of("#field"), 1);
    assert_eq!(style_of("#obstacle"), 2, "both obstacles drawn");
    let name = doc.descendants().find(|n| n.has_tag_name("name")).and_then(|n| n.text());
    assert_eq!(name, Some("test <field> & co"));
    // Spray line coordinates are the plan's, to 1e-7 degrees.
    let first_spray = doc
        .descendants()
        .find(|n| {
            n.has_tag_name("Placemark")
                && n.descendants().any(|c| c.has_tag_name("styleUrl") && c.text() == Some("#spray"))
        })
        .unwrap();
    let coords = first_spray.descendants().find(|n| n.has_tag_name("coordinates")).unwrap().text().unwrap();
    let pts: Vec<[f64; 2]> = coords
        .split_whitespace()
        .map(|t| {
            let v: Vec<f64> = t.split(',').map(|x| x.parse().unwrap()).collect();
            assert_eq!(v.len(), 3, "lon,lat,alt");
            [v[0], v[1]]
        })
        .collect();
    let want = &raw_lines(&text, "spray")[0];
    assert_eq!(pts.len(), want.len());
    assert!(pts.iter().zip(want).all(|(a, b)| close(*a, *b)));
    assert!(pg.lines.iter().any(|l| l.kind == SegmentKind::Spray));
}

#[test]
fn bad_options_are_refused() {
    let pg = plan_geo();
    for opts in [
        MissionOptions { altitude_m: 0.0, ..exact() },
        MissionOptions { altitude_m: f64::NAN, ..exact() },
        MissionOptions { spray_speed_mps: -1.0, ..exact() },
    ] {
        assert!(matches!(build_missions(&pg, &opts), Err(AgriError::InvalidOptions { .. })));
    }
}

/// A plan of waypoints only (no path lines), cut into sorties: KML draws every sortie's route,
/// not the first one alone.
#[test]
fn kml_of_waypoints_only_draws_every_sortie() {
    let wp =
        |lon: f64, lat: f64| GeoWaypoint { lon, lat, spray: false, speed_mps: None, t_s: None, leg: None, pump: None };
    let route = |k: u32, lon: f64| GeoRoute {
        vehicle: 0,
        sortie: Some(k),
        waypoints: vec![wp(lon, 52.0), wp(lon + 0.001, 52.0)],
    };
    let pg = PlanGeo { routes: vec![route(0, 8.0), route(1, 8.01)], lines: vec![], home: None, width_m: Some(5.0) };
    let kml = to_kml("sorties", &pg, None, 3.0);
    let doc = roxmltree::Document::parse(&kml).expect("well-formed XML");
    let names: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("Placemark"))
        .filter_map(|p| p.children().find(|c| c.has_tag_name("name")).and_then(|n| n.text()))
        .collect();
    assert_eq!(names, ["sortie 0 route", "sortie 1 route"]);
}

/// Mission options that keep every waypoint (the simplification has its own tests): these
/// tests compare the files with the plan point by point.
fn exact() -> MissionOptions {
    MissionOptions { path_tolerance_m: 0.0, ..MissionOptions::default() }
}
