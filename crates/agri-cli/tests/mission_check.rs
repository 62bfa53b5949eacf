//! `agri-cli check FIELD --mission FILE...` end to end: our own files pass with the plan's
//! coverage; a file whose fence is the field's boundary (home on its line) or over the budget
//! exits 1 naming the breach; a missing width exits 2.

use std::path::{Path, PathBuf};
use std::process::Command;

fn cli() -> Command {
    Command::new(env!("CARGO_BIN_EXE_agri-cli"))
}

fn field(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fields").join(name)
}

const FIELD: &str = "fiboa_at_withhole_4p0ha.geojson";

/// Plans FIELD with its home on the boundary's first vertex, writing `m.plan`; returns the plan
/// summary and the dir.
fn plan_missions(dir: &Path) -> (serde_json::Value, PathBuf) {
    let text = std::fs::read_to_string(field(FIELD)).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let ring = if v["type"] == "FeatureCollection" {
        v["features"][0]["geometry"]["coordinates"][0].clone()
    } else {
        v["geometry"]["coordinates"][0].clone()
    };
    let home = format!("{},{}", ring[0][0], ring[0][1]);
    let out = dir.join("m.plan");
    let o = cli()
        .args(["plan", field(FIELD).to_str().unwrap(), "--width", "5", "--home", &home, "--json", "--mission"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    (serde_json::from_slice(&o.stdout).unwrap(), out)
}

#[test]
fn our_missions_pass_with_the_plans_coverage_and_a_home_on_the_edge() {
    let dir = tempfile::tempdir().unwrap();
    let (summary, m) = plan_missions(dir.path());
    let o = cli()
        .args(["check", field(FIELD).to_str().unwrap(), "--width", "5", "--json", "--mission"])
        .arg(&m)
        .output()
        .unwrap();
    let rep: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(o.status.success(), "{}", rep["errors"]);
    let (a, b) = (rep["coverage_pct"].as_f64().unwrap(), summary["coverage_pct"].as_f64().unwrap());
    assert!((a - b).abs() < 0.05, "mission coverage {a} vs plan {b}");
    let f = &rep["files"][0];
    assert!(f["min_fence_margin_m"].as_f64().unwrap() >= 5.0 - 0.01, "{f}");
    assert!(f["fence_points"].as_u64().unwrap() <= 69);
}

#[test]
fn a_fence_breach_or_budget_breach_exits_1_and_a_missing_width_exits_2() {
    let dir = tempfile::tempdir().unwrap();
    let (_, m) = plan_missions(dir.path());
    // Replace the fence by the field's boundary as it is: home lies on the fence line.
    let mut plan: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&m).unwrap()).unwrap();
    let text = std::fs::read_to_string(field(FIELD)).unwrap();
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let geom =
        if v["type"] == "FeatureCollection" { v["features"][0]["geometry"].clone() } else { v["geometry"].clone() };
    let ring: Vec<serde_json::Value> =
        geom["coordinates"][0].as_array().unwrap().iter().map(|p| serde_json::json!([p[1], p[0]])).collect();
    plan["geoFence"]["polygons"] = serde_json::json!([{"inclusion": true, "polygon": ring, "version": 1}]);
    let bad = dir.path().join("bad.plan");
    std::fs::write(&bad, serde_json::to_string(&plan).unwrap()).unwrap();
    let o =
        cli().args(["check", field(FIELD).to_str().unwrap(), "--width", "5", "--mission"]).arg(&bad).output().unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(1), "{out}");
    assert!(out.contains("within 5 m of the inclusion fence"), "{out}");
    // Budget: our own file against a 10-item and 20-point budget.
    let o = cli()
        .args([
            "check",
            field(FIELD).to_str().unwrap(),
            "--width",
            "5",
            "--max-items",
            "10",
            "--fence-points",
            "20",
            "--mission",
        ])
        .arg(&m)
        .output()
        .unwrap();
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(1), "{out}");
    assert!(out.contains("more than the 10 allowed") && out.contains("more than the 20 the autopilot stores"), "{out}");
    // No width: exit 2.
    let o = cli().args(["check", field(FIELD).to_str().unwrap(), "--mission"]).arg(&m).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--width"));
}
