//! The CLI on good and bad input: exit codes, one-line messages that name the problem and where
//! it is, and no output file left behind on an error.

use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_agri-cli"))
}

fn fields() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fields")
}

/// A GeoJSON Feature with one Polygon given as rings of lon/lat pairs, around (8.03, 52.36).
fn polygon(rings: &[&[(f64, f64)]]) -> String {
    let rs: Vec<String> = rings
        .iter()
        .map(|r| {
            let pts: Vec<String> =
                r.iter().map(|(x, y)| format!("[{},{}]", 8.03 + x * 1e-5, 52.36 + y * 1e-5)).collect();
            format!("[{}]", pts.join(","))
        })
        .collect();
    format!(
        r#"{{"type":"Feature","properties":{{}},"geometry":{{"type":"Polygon","coordinates":[{}]}}}}"#,
        rs.join(",")
    )
}

const SQUARE: &[(f64, f64)] = &[(0.0, 0.0), (1000.0, 0.0), (1000.0, 1000.0), (0.0, 1000.0), (0.0, 0.0)];

/// Runs `plan` on `text` (written to a file) with extra args; returns (exit code, stderr, output
/// file exists).
fn plan_text(text: &str, extra: &[&str]) -> (i32, String, bool) {
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("field.geojson");
    std::fs::write(&f, text).unwrap();
    let out = dir.path().join("plan.geojson");
    let o = Command::new(bin()).arg("plan").arg(&f).arg("-o").arg(&out).args(extra).output().unwrap();
    let leftovers = std::fs::read_dir(dir.path()).unwrap().count() > 1;
    (o.status.code().unwrap_or(-1), String::from_utf8_lossy(&o.stderr).into_owned(), out.exists() || leftovers)
}

fn assert_refused(text: &str, extra: &[&str], words: &[&str]) {
    let (code, err, out) = plan_text(text, extra);
    assert_eq!(code, 2, "exit code for {words:?}: {err}");
    assert!(!out, "an output file was left for {words:?}");
    assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
    for w in words {
        assert!(err.to_lowercase().contains(&w.to_lowercase()), "{err:?} should mention {w:?}");
    }
}

#[test]
fn plans_a_sample_field() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("plan.geojson");
    let o = Command::new(bin())
        .args(["plan", "--algo", "boustrophedon", "--width", "5"])
        .arg(fields().join("fiboa_at_withhole_4p0ha.geojson"))
        .arg("-o")
        .arg(&out)
        .arg("--json")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    for k in [
        "field_area_m2",
        "sprayable_area_m2",
        "n_cells",
        "n_swaths",
        "spray_length_m",
        "turn_length_m",
        "transit_length_m",
        "path_length_m",
        "est_time_s",
        "plan_ms",
        "coverage_pct",
        "overlap_pct",
        "outside_spray_pct",
    ] {
        assert!(s.get(k).is_some_and(|v| v.is_number()), "summary lacks {k}");
    }
    assert!(s["coverage_pct"].as_f64().unwrap() > 98.0);
    let plan: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    let feats = plan["features"].as_array().unwrap();
    let kinds: std::collections::BTreeSet<&str> =
        feats.iter().filter_map(|f| f["properties"]["kind"].as_str()).collect();
    for k in ["spray", "turn", "transit", "waypoint", "cell"] {
        assert!(kinds.contains(k), "no {k} feature");
    }
    for f in feats {
        let p = &f["properties"];
        assert!(p["vehicle"].is_u64() || p["kind"] == "cell", "{p}");
        if p["kind"] == "spray" {
            assert_eq!(p["width_m"].as_f64(), Some(5.0));
        }
        if p["kind"] == "waypoint" {
            assert!(p["t_s"].is_number() && p["speed_mps"].is_number() && p["spray"].is_boolean());
        }
    }
    // The checker agrees and finds nothing wrong.
    let c = Command::new(bin())
        .arg("check")
        .arg(fields().join("fiboa_at_withhole_4p0ha.geojson"))
        .arg(&out)
        .arg("--json")
        .output()
        .unwrap();
    assert!(c.status.success(), "{}", String::from_utf8_lossy(&c.stdout));
    let r: serde_json::Value = serde_json::from_slice(&c.stdout).unwrap();
    assert_eq!(r["obstacle_crossings"], 0);
    // The file's coordinates are rounded to 1e-9 degrees (0.1 mm): the figures agree closely.
    assert!((r["coverage_pct"].as_f64().unwrap() - s["coverage_pct"].as_f64().unwrap()).abs() < 0.01);
}

#[test]
fn a_slower_accel_lengthens_the_time_not_the_path() {
    // The same plan (a fixed direction) with the default 2 m/s² and with 0.5 m/s²: the corners,
    // take-off and landing take longer, the path is the same.
    let dir = tempfile::tempdir().unwrap();
    let summary = |extra: &[&str]| -> serde_json::Value {
        let o = Command::new(bin())
            .arg("plan")
            .arg(fields().join("fiboa_at_withhole_4p0ha.geojson"))
            .args(["--angle", "30", "--json", "-o"])
            .arg(dir.path().join("plan.geojson"))
            .args(extra)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        serde_json::from_slice(&o.stdout).unwrap()
    };
    let (base, slow) = (summary(&[]), summary(&["--accel", "0.5"]));
    assert!(slow["est_time_s"].as_f64().unwrap() > base["est_time_s"].as_f64().unwrap() + 60.0);
    assert_eq!(slow["path_length_m"], base["path_length_m"]);
}

#[test]
fn a_home_beside_the_field_is_no_error_for_check() {
    // A home about 100 m south-west of the field: the flights to and from it leave the field, and
    // check reports them as such, with exit 0; its JSON has the same length in both figures.
    let dir = tempfile::tempdir().unwrap();
    let (field, out) = (fields().join("fiboa_at_withhole_4p0ha.geojson"), dir.path().join("plan.geojson"));
    let o =
        Command::new(bin()).arg("plan").arg(&field).arg("--home=15.0460,48.2672").arg("-o").arg(&out).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let c = Command::new(bin()).arg("check").arg(&field).arg(&out).output().unwrap();
    let text = String::from_utf8_lossy(&c.stdout);
    assert!(c.status.success(), "{text}");
    assert!(
        text.contains("of it to and from take-off and landing points off the field") && !text.contains("error"),
        "{text}"
    );
    let c = Command::new(bin()).arg("check").arg(&field).arg(&out).arg("--json").output().unwrap();
    let r: serde_json::Value = serde_json::from_slice(&c.stdout).unwrap();
    let (all, ground) = (r["outside_field_path_m"].as_f64().unwrap(), r["ground_legs_outside_m"].as_f64().unwrap());
    assert!(all > 150.0 && (all - ground).abs() < 1e-6, "{r}");
}

/// Issue 25: a home at (0, 0), or one with lon and lat swapped, was planned as a transit of
/// thousands of kilometres and `check` said nothing. The core refuses a home, refill point or
/// given origin farther than 5 km (`--max-ground-distance-m`) from the field, and `check` flags a
/// plan whose ground legs start or end that far off.
#[test]
fn a_home_far_from_the_field_is_refused_and_check_flags_far_ground_legs() {
    let field = polygon(&[SQUARE]);
    assert_refused(
        &field,
        &["--home=0,0"],
        &["--home", "km from the field", "5.0 km allowed", "--max-ground-distance-m"],
    );
    assert_refused(&field, &["--home=52.36,8.03"], &["--home", "km from the field"]);
    assert_refused(&field, &["--refill=8.2,52.36", "--tank-l", "10"], &["--refill", "km from the field"]);
    assert_refused(&field, &["--origin=8.03,52.5"], &["--origin", "km from the field"]);
    assert_refused(&field, &["--max-ground-distance-m", "0"], &["--max-ground-distance-m", "positive"]);
    // 2 km south of the field plans; 7 km plans only with the limit raised, and then `check`
    // holds the plan to its own limit, and to 5 km when told.
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("field.geojson");
    std::fs::write(&f, &field).unwrap();
    let (code, err, _) = plan_text(&field, &["--home=8.035,52.342"]);
    assert_eq!(code, 0, "{err}");
    assert_refused(&field, &["--home=8.035,52.297"], &["--home", "7.0 km from the field"]);
    let out = dir.path().join("plan.geojson");
    let o = Command::new(bin())
        .arg("plan")
        .arg(&f)
        .args(["--home=8.035,52.297", "--max-ground-distance-m", "8000", "-o"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let c = Command::new(bin()).arg("check").arg(&f).arg(&out).output().unwrap();
    assert!(c.status.success(), "{}", String::from_utf8_lossy(&c.stdout));
    let c =
        Command::new(bin()).arg("check").arg(&f).arg(&out).args(["--max-ground-distance-m", "5000"]).output().unwrap();
    let text = String::from_utf8_lossy(&c.stdout);
    assert_eq!(c.status.code(), Some(1), "{text}");
    assert!(text.contains("off the field, farther than the 5.0 km") && text.contains("7.0 km"), "{text}");
}

#[test]
fn same_input_same_bytes() {
    let run = || {
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("p.geojson");
        let o = Command::new(bin())
            .arg("plan")
            .arg(fields().join("fiboa_cz_mostconcave_3p1ha.geojson"))
            .arg("-o")
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success());
        std::fs::read(&out).unwrap()
    };
    assert!(run() == run(), "two runs wrote different bytes");
}

#[test]
fn unclosed_ring() {
    let ring: &[(f64, f64)] = &[(0.0, 0.0), (1000.0, 0.0), (1000.0, 1000.0), (0.0, 1000.0)];
    assert_refused(&polygon(&[ring]), &[], &["not closed", "feature 0", "ring"]);
}

#[test]
fn self_intersecting_ring() {
    let bow: &[(f64, f64)] = &[(0.0, 0.0), (1000.0, 1000.0), (1000.0, 0.0), (0.0, 1000.0), (0.0, 0.0)];
    assert_refused(&polygon(&[bow]), &[], &["self-intersect", "feature 0", "vertex"]);
}

#[test]
fn too_few_vertices() {
    let r: &[(f64, f64)] = &[(0.0, 0.0), (1000.0, 0.0), (0.0, 0.0)];
    assert_refused(&polygon(&[r]), &[], &["3 distinct", "feature 0"]);
}

#[test]
fn nan_coordinate() {
    let text = r#"{"type":"Feature","properties":{},"geometry":{"type":"Polygon","coordinates":[[[8.03,52.36],[NaN,52.36],[8.04,52.37],[8.03,52.36]]]}}"#;
    assert_refused(text, &[], &["nan", "vertex 1"]);
}

#[test]
fn latitude_out_of_range_and_swapped() {
    let text = r#"{"type":"Feature","properties":{},"geometry":{"type":"Polygon","coordinates":[[[52.36,98.03],[52.37,98.03],[52.37,98.04],[52.36,98.03]]]}}"#;
    assert_refused(text, &[], &["swapped", "vertex 0"]);
    let text = r#"{"type":"Feature","properties":{},"geometry":{"type":"Polygon","coordinates":[[[108.03,152.36],[108.04,152.36],[108.04,152.37],[108.03,152.36]]]}}"#;
    assert_refused(text, &[], &["latitude", "vertex 0"]);
}

#[test]
fn hole_outside_the_field() {
    let hole: &[(f64, f64)] =
        &[(2000.0, 2000.0), (2100.0, 2000.0), (2100.0, 2100.0), (2000.0, 2100.0), (2000.0, 2000.0)];
    assert_refused(&polygon(&[SQUARE, hole]), &[], &["outside", "ring 1"]);
}

#[test]
fn home_or_refill_point_inside_an_obstacle() {
    // A square (about 680 × 1110 m) with a hole at the middle: a take-off or refill point inside
    // the hole or within the clearance (1 m) of it is refused naming the option and the obstacle;
    // 27 m off it plans. (polygon() places unit u at 8.03 + u·1e-5 °E, 52.36 + u·1e-5 °N.)
    let hole: &[(f64, f64)] = &[(400.0, 400.0), (600.0, 400.0), (600.0, 600.0), (400.0, 600.0), (400.0, 400.0)];
    let field = polygon(&[SQUARE, hole]);
    assert_refused(&field, &["--home=8.035,52.365"], &["--home", "inside obstacle", "ring 1"]);
    // 0.5 m west of the hole's west side (1e-5 ° of longitude is 0.68 m at 52.36 °N).
    let near = format!("--home={:.9},52.365", 8.034 - 0.5 / 0.68 * 1e-5);
    assert_refused(&field, &[near.as_str()], &["--home", "m from", "ring 1"]);
    assert_refused(&field, &["--refill=8.035,52.365", "--tank-l", "10"], &["--refill", "inside obstacle", "ring 1"]);
    let (code, err, out) = plan_text(&field, &["--home=8.0336,52.365"]);
    assert!(code == 0 && out, "{err}");
}

#[test]
fn overlapping_holes() {
    let a: &[(f64, f64)] = &[(100.0, 100.0), (400.0, 100.0), (400.0, 400.0), (100.0, 400.0), (100.0, 100.0)];
    let b: &[(f64, f64)] = &[(300.0, 300.0), (600.0, 300.0), (600.0, 600.0), (300.0, 600.0), (300.0, 300.0)];
    assert_refused(&polygon(&[SQUARE, a, b]), &[], &["overlap", "ring"]);
}

#[test]
fn empty_collection_and_no_field() {
    assert_refused(r#"{"type":"FeatureCollection","features":[]}"#, &[], &["empty"]);
    let only_obstacle = r#"{"type":"FeatureCollection","features":[{"type":"Feature","properties":{"role":"obstacle","radius_m":2},"geometry":{"type":"Point","coordinates":[8.03,52.36]}}]}"#;
    assert_refused(only_obstacle, &[], &["no field"]);
}

#[test]
fn bad_spray_widths() {
    let f = polygon(&[SQUARE]);
    assert_refused(&f, &["--width", "0"], &["--width", "positive"]);
    assert_refused(&f, &["--width", "-3"], &["--width"]);
    assert_refused(&f, &["--width", "NaN"], &["--width"]);
    // A strip 30 m wide fits in no part of a field 20 m across.
    let narrow: &[(f64, f64)] = &[(0.0, 0.0), (2000.0, 0.0), (2000.0, 20.0), (0.0, 20.0), (0.0, 0.0)];
    assert_refused(&polygon(&[narrow]), &["--width", "30"], &["--width", "wider than the field"]);
}

#[test]
fn wrong_file_format() {
    assert_refused("this is not json", &[], &["json"]);
    assert_refused("<kml></kml>", &[], &["json"]);
    assert_refused(r#"{"type":"Topology","objects":{}}"#, &[], &["geojson"]);
}

#[test]
fn missing_file() {
    let o = Command::new(bin()).args(["plan", "/nonexistent/field.geojson"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("/nonexistent/field.geojson"));
}

/// Sorties from the CLI: `--tank-l` and `--endurance-min` cut the plan, the summary lists each
/// sortie within the limits, `--mission` writes one QGroundControl file per sortie named
/// `NAME_sK.plan` that parses and holds mission items; `--refill` without any limit, and a
/// refill time of more than a day, are refused as bad options.
#[test]
fn sorties_from_the_cli_write_one_mission_per_sortie() {
    let dir = tempfile::tempdir().unwrap();
    let field = fields().join("isoxml_js_arezzo_it.geojson");
    let o = Command::new(bin())
        .current_dir(dir.path())
        .arg("plan")
        .arg(&field)
        .args(["--json", "--tank-l", "20", "--endurance-min", "12", "-o", "p.geojson", "--mission", "m.plan"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let sorties = summary["sorties"].as_array().expect("the summary lists the sorties");
    assert!(sorties.len() >= 10, "10 ha at 1 ha a tank: {} sorties", sorties.len());
    for (k, s) in sorties.iter().enumerate() {
        assert_eq!(s["sortie"].as_u64(), Some(k as u64));
        assert!(s["volume_l"].as_f64().unwrap() <= 20.0 + 1e-6, "{s}");
        assert!(s["flight_time_s"].as_f64().unwrap() <= 12.0 * 60.0 * 0.8 + 1e-6, "{s}");
        let text = std::fs::read_to_string(dir.path().join(format!("m_s{k}.plan"))).unwrap();
        let mission: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(mission["fileType"], "Plan");
        assert!(mission["mission"]["items"].as_array().is_some_and(|i| i.len() > 2), "m_s{k}.plan");
    }
    assert!(!dir.path().join("m.plan").exists() && !dir.path().join(format!("m_s{}.plan", sorties.len())).exists());
    // Every feature of the plan carries its sortie.
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("p.geojson")).unwrap()).unwrap();
    assert!(plan["features"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|f| f["properties"]["kind"] != "cell")
        .all(|f| f["properties"]["sortie"].is_u64()));
    let square = polygon(&[SQUARE]);
    assert_refused(&square, &["--refill", "8.03,52.36"], &["refill", "--tank-l"]);
    assert_refused(&square, &["--tank-l", "20", "--refill-s", "1e9"], &["refill-s"]);
}

/// `--refill edge`: every sortie's mission takes off where the one before landed (the first
/// item, `NAV_TAKEOFF`, at the last one's `NAV_LAND`), no two sorties take off at one point
/// (the crew moves along the edge), the plan passes `check`; a bad value of `--refill` or of
/// `--crew-speed`, and the edge with a refill point's limits missing, are refused.
#[test]
fn sorties_refilled_along_the_edge_take_off_where_the_last_landed() {
    let dir = tempfile::tempdir().unwrap();
    let field = fields().join("isoxml_net_hansenhof_de.geojson");
    let o = Command::new(bin())
        .current_dir(dir.path())
        .arg("plan")
        .arg(&field)
        .args([
            "--json",
            "--tank-l",
            "20",
            "--endurance-min",
            "12",
            "--refill",
            "edge",
            "-o",
            "p.geojson",
            "--mission",
            "m.plan",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let summary: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let n = summary["sorties"].as_array().expect("the summary lists the sorties").len();
    assert!(n >= 8, "8.5 ha at 1 ha a tank: {n} sorties");
    const NAV_TAKEOFF: u64 = 22;
    const NAV_LAND: u64 = 21;
    let point = |item: &serde_json::Value| [item["params"][4].as_f64().unwrap(), item["params"][5].as_f64().unwrap()];
    let (mut landed, mut take_offs): (Option<[f64; 2]>, Vec<[f64; 2]>) = (None, Vec::new());
    for k in 0..n {
        let text = std::fs::read_to_string(dir.path().join(format!("m_s{k}.plan"))).unwrap();
        let mission: serde_json::Value = serde_json::from_str(&text).unwrap();
        let items = mission["mission"]["items"].as_array().unwrap();
        // The sortie's hold (NAV_DELAY 93, when it waits) first, then the take-off.
        let j = usize::from(items[0]["command"].as_u64() == Some(93));
        let (first, last) = (&items[j], &items[items.len() - 1]);
        assert_eq!(first["command"].as_u64(), Some(NAV_TAKEOFF), "m_s{k}.plan");
        assert_eq!(last["command"].as_u64(), Some(NAV_LAND), "m_s{k}.plan");
        if let Some(l) = landed {
            let d = ((point(first)[0] - l[0]).hypot(point(first)[1] - l[1])) * 111_000.0;
            assert!(d < 0.01, "m_s{k}.plan takes off {d:.3} m from where m_s{}.plan landed", k - 1);
        }
        landed = Some(point(last));
        take_offs.push(point(first));
    }
    take_offs.sort_by(|a, b| a.partial_cmp(b).unwrap());
    take_offs.dedup();
    assert!(take_offs.len() > n / 2, "{} take-off points for {n} sorties", take_offs.len());
    let c = Command::new(bin()).current_dir(dir.path()).arg("check").arg(&field).arg("p.geojson").output().unwrap();
    assert!(c.status.success(), "{}", String::from_utf8_lossy(&c.stderr));
    let square = polygon(&[SQUARE]);
    assert_refused(&square, &["--refill", "edge"], &["refill", "--tank-l"]);
    let (code, err, out) = plan_text(&square, &["--tank-l", "20", "--refill", "kerb"]);
    assert!(code == 2 && !out && err.contains("--refill") && err.contains("edge"), "{code}: {err}");
    assert_refused(&square, &["--tank-l", "20", "--refill", "edge", "--crew-speed", "0"], &["crew-speed", "positive"]);
}
