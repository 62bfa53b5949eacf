//! `plan` and `check` with the wind and sensitive areas (issue 22): the plan's summary records
//! the wind, the downwind-first share and each area's buffer; `check` rebuilds the buffer check
//! from the plan file alone, with the plan's own wind or the one given, and exits 1 on a hand-made
//! plan that sprays into a buffer or whose drift reaches an area.

use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_agri-cli"))
}

/// A 100 × 60 m field (local metres) and a house 5 m east of it.
const FIELD: &str = r#"{"type":"FeatureCollection","properties":{"crs":"local"},"features":[
{"type":"Feature","properties":{},"geometry":{"type":"Polygon","coordinates":[[[0,0],[100,0],[100,60],[0,60],[0,0]]]}},
{"type":"Feature","properties":{"role":"sensitive"},"geometry":{"type":"Polygon","coordinates":[[[105,25],[115,25],[115,35],[105,35],[105,25]]]}}]}"#;

/// A hand-made plan of one north-south swath at `x`, 4 m wide.
fn one_swath(x: f64) -> String {
    format!(
        r#"{{"type":"FeatureCollection","properties":{{"crs":"local","width_m":4}},"features":[
{{"type":"Feature","properties":{{"kind":"spray"}},"geometry":{{"type":"LineString","coordinates":[[{x},0],[{x},60]]}}}}]}}"#
    )
}

fn run(dir: &Path, args: &[&str]) -> (i32, String, String) {
    let o = Command::new(bin()).current_dir(dir).args(args).output().unwrap();
    let s = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    (o.status.code().unwrap_or(-1), s(&o.stdout), s(&o.stderr))
}

#[test]
fn the_plan_records_its_wind_and_buffers_and_check_agrees() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("f.geojson"), FIELD).unwrap();
    // The wind from the west at 3 m/s blows towards the house: 6 m of drift.
    let (code, _, err) =
        run(dir.path(), &["plan", "f.geojson", "-o", "p.geojson", "--wind-from", "270", "--wind-mps", "3", "-q"]);
    assert_eq!(code, 0, "{err}");
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("p.geojson")).unwrap()).unwrap();
    let s = &plan["properties"]["summary"];
    assert_eq!(s["wind"]["from_deg"], 270.0);
    assert_eq!(s["wind"]["speed_mps"], 3.0);
    let share = s["wind"]["downwind_first_pct"].as_f64().unwrap();
    assert!(share > 50.0 && share <= 100.0, "{share}");
    let area = &s["buffers"]["areas"][0];
    assert_eq!(area["holds"], true, "{area}");
    assert!(area["least_drift_distance_m"].as_f64().unwrap() >= 10.0 - 0.05, "{area}");
    assert!((area["drift_m"].as_f64().unwrap() - 6.0).abs() < 1e-9);
    // check reads the plan's own wind: the same figures, exit 0.
    let (code, out, err) = run(dir.path(), &["check", "f.geojson", "p.geojson", "--json"]);
    assert_eq!(code, 0, "{out}{err}");
    let rep: serde_json::Value = serde_json::from_str(&out).unwrap();
    let d = |v: &serde_json::Value| v["least_drift_distance_m"].as_f64().unwrap();
    // The file rounds coordinates to the millimetre or so: the same figure within that.
    assert!((d(&rep["buffers"][0]) - d(area)).abs() < 1e-3, "{} vs {area}", rep["buffers"][0]);
    // A stronger wind given to check breaks the buffer the plan kept for 3 m/s.
    let (code, out, _) =
        run(dir.path(), &["check", "f.geojson", "p.geojson", "--wind-from", "270", "--wind-mps", "4.5"]);
    assert_eq!(code, 1, "{out}");
    assert!(out.contains("BROKEN") && out.contains("error: spray drifts within"), "{out}");
    // Without a wind of its own the plan is checked without drift: the buffer holds.
    let (code, out, _) = run(dir.path(), &["plan", "f.geojson", "-o", "calm.geojson", "-q"]);
    assert_eq!(code, 0, "{out}");
    let calm = std::fs::read_to_string(dir.path().join("calm.geojson")).unwrap();
    assert!(!calm.contains("\"wind\""), "a windless plan records no wind");
    let (code, out, _) = run(dir.path(), &["check", "f.geojson", "calm.geojson"]);
    assert_eq!(code, 0, "{out}");
    assert!(out.contains("buffer 10 m holds"), "{out}");
}

#[test]
fn check_exits_1_on_a_hand_made_plan_that_breaks_a_buffer() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("f.geojson"), FIELD).unwrap();
    // A swath at x = 97 sprays to x = 99: 6 m from the house, inside its 10 m buffer.
    std::fs::write(dir.path().join("near.geojson"), one_swath(97.0)).unwrap();
    let (code, out, err) = run(dir.path(), &["check", "f.geojson", "near.geojson"]);
    assert_eq!(code, 1, "{out}{err}");
    assert!(out.contains("feature 1 (sensitive): spray 6.00 m away; buffer 10 m BROKEN"), "{out}");
    assert!(out.contains("error: spray within 6.00 m of feature 1 (sensitive) (buffer 10 m)"), "{out}");
    // The same swath holds a 5 m buffer, and a swath at x = 50 holds 10 m.
    let (code, out, _) = run(dir.path(), &["check", "f.geojson", "near.geojson", "--buffer-m", "5"]);
    assert_eq!(code, 0, "{out}");
    std::fs::write(dir.path().join("far.geojson"), one_swath(50.0)).unwrap();
    let (code, out, _) = run(dir.path(), &["check", "f.geojson", "far.geojson"]);
    assert_eq!(code, 0, "{out}");
    // ...but not when 48 m of drift (4 m/s from the west at 12 m per m/s) carries it from 53 m
    // to 5 m of the house.
    let (code, out, _) = run(
        dir.path(),
        &["check", "f.geojson", "far.geojson", "--wind-from", "270", "--wind-mps", "4", "--drift-m-per-mps", "12"],
    );
    assert_eq!(code, 1, "{out}");
    assert!(out.contains("spray 53.00 m away, 5.00 m from where it may drift (48.00 m)"), "{out}");
    // Bad options are exit 2, named.
    let (code, _, err) = run(dir.path(), &["check", "f.geojson", "far.geojson", "--buffer-m", "-1"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("--buffer-m"), "{err}");
}

/// `batch --no-check` keeps the wind's warning (a fixed --angle off crosswind) in each plan, as
/// `batch` with the checker does, and its result line the plan's own figures.
#[test]
fn batch_without_the_checker_keeps_the_wind_warning() {
    let dir = tempfile::tempdir().unwrap();
    let fields = dir.path().join("fields");
    std::fs::create_dir(&fields).unwrap();
    std::fs::write(fields.join("f.geojson"), FIELD).unwrap();
    for extra in [&["--no-check"][..], &[][..]] {
        let out = dir.path().join(format!("out{}", extra.len()));
        let mut args =
            vec!["batch", "fields", "-o", out.to_str().unwrap(), "--angle", "0", "--wind-from", "0", "--wind-mps", "2"];
        args.extend_from_slice(extra);
        let (code, o, err) = run(dir.path(), &args);
        assert_eq!(code, 0, "{o}{err}");
        let plan: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("f.plan.geojson")).unwrap()).unwrap();
        let warnings = plan["properties"]["summary"]["warnings"].to_string();
        assert!(warnings.contains("crosswind"), "{extra:?}: {warnings}");
        // The result line's figures are the plan's, with or without the checker (issue 24: they
        // read 0.00 ha, 0 cells, 0.00 km without it).
        let line = o.lines().find(|l| l.starts_with("ok ")).unwrap_or_else(|| panic!("{o}"));
        // (Sprayable 0.59 ha: the house's buffer is not sprayable.)
        let want = if extra.is_empty() { ": 0.59 ha" } else { ": field 0.60 ha" };
        assert!(line.contains(want) && !line.contains(" 0 cells") && !line.contains("path 0.00 km"), "{line}");
        assert_eq!(line.contains("coverage"), extra.is_empty(), "{line}");
    }
}
