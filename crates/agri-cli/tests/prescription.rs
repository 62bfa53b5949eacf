//! `plan --prescription` and `check --prescription` (issue 23): rates in the plan GeoJSON, the
//! volumes in the summary, the applied-rate report, and bad prescriptions refused with exit 2
//! naming the zone.

use std::path::PathBuf;
use std::process::Command;

fn bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_agri-cli"))
}

const FIELD: &str = r#"{"type":"Feature","properties":{"crs":"local"},"geometry":{"type":"Polygon",
  "coordinates":[[[0,0],[120,0],[120,80],[0,80],[0,0]]]}}"#;

fn zone(name: &str, rate: &str, x0: f64, x1: f64) -> String {
    format!(
        r#"{{"type":"Feature","properties":{{"name":"{name}","rate_l_ha":{rate}}},"geometry":{{"type":"Polygon","coordinates":[[[{x0},-10],[{x1},-10],[{x1},90],[{x0},90],[{x0},-10]]]}}}}"#
    )
}

fn rx(zones: &[String]) -> String {
    format!(r#"{{"type":"FeatureCollection","features":[{}]}}"#, zones.join(","))
}

/// Runs `plan` on FIELD with the prescription `text`; (exit code, stdout, stderr, plan text).
fn plan(text: &str, extra: &[&str]) -> (i32, String, String, Option<String>) {
    let dir = tempfile::tempdir().unwrap();
    let (f, r, out) = (dir.path().join("f.geojson"), dir.path().join("rx.geojson"), dir.path().join("p.geojson"));
    std::fs::write(&f, FIELD).unwrap();
    std::fs::write(&r, text).unwrap();
    let o = Command::new(bin())
        .arg("plan")
        .arg(&f)
        .arg("--prescription")
        .arg(&r)
        .arg("-o")
        .arg(&out)
        .args(extra)
        .output()
        .unwrap();
    let s = |b: &[u8]| String::from_utf8_lossy(b).into_owned();
    (o.status.code().unwrap_or(-1), s(&o.stdout), s(&o.stderr), std::fs::read_to_string(&out).ok())
}

#[test]
fn plans_and_checks_a_prescription() {
    let text = rx(&[zone("low", "10", 0.0, 40.0), zone("high", "40", 40.0, 80.0), zone("off", "0", 80.0, 100.0)]);
    let (code, stdout, err, p) = plan(&text, &["--json", "--tank-l", "8"]);
    assert_eq!(code, 0, "{err}");
    let summary: serde_json::Value = serde_json::from_str(stdout.trim()).unwrap();
    let zones = summary["zones"].as_array().unwrap();
    let names: Vec<&str> = zones.iter().map(|z| z["name"].as_str().unwrap()).collect();
    assert_eq!(names, ["low", "high", "off", "outside"]);
    assert_eq!(zones[2]["planned_l"].as_f64().unwrap(), 0.0, "{zones:?}");
    let vol = summary["volume_l"].as_f64().unwrap();
    let sorties: f64 = summary["sorties"].as_array().unwrap().iter().map(|s| s["volume_l"].as_f64().unwrap()).sum();
    assert!((vol - sorties).abs() < 1e-6 * vol, "{vol} vs {sorties}");
    let p = p.unwrap();
    let doc: serde_json::Value = serde_json::from_str(&p).unwrap();
    let rates: Vec<f64> = doc["features"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|f| f["properties"]["kind"] == "spray")
        .map(|f| f["properties"]["rate_l_ha"].as_f64().unwrap())
        .collect();
    for want in [10.0, 40.0, 20.0] {
        assert!(rates.contains(&want), "{want} not among {rates:?}");
    }
    assert!(!rates.contains(&0.0));
    // check --prescription on the plan just written.
    let dir = tempfile::tempdir().unwrap();
    let (f, r, pf) = (dir.path().join("f.geojson"), dir.path().join("rx.geojson"), dir.path().join("p.geojson"));
    std::fs::write(&f, FIELD).unwrap();
    std::fs::write(&r, &text).unwrap();
    std::fs::write(&pf, &p).unwrap();
    let o =
        Command::new(bin()).arg("check").arg(&f).arg(&pf).arg("--prescription").arg(&r).arg("--json").output().unwrap();
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let rep: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let rates = &rep["rates"];
    let off = rates["zones"].as_array().unwrap().iter().find(|z| z["name"] == "off").unwrap();
    assert!(off["sprayed_pct"].as_f64().unwrap() <= 1.0, "{off}");
    assert!(rates["all"]["within_10pct_sprayed_once"].as_f64().unwrap() >= 90.0, "{rates}");
    let text_out =
        Command::new(bin()).arg("check").arg(&f).arg(&pf).arg("--prescription").arg(&r).output().unwrap().stdout;
    let text_out = String::from_utf8_lossy(&text_out);
    assert!(text_out.contains("high: 40.00 L/ha over"), "{text_out}");
}

#[test]
fn bad_prescriptions_exit_2_naming_the_zone() {
    for (text, words) in [
        (
            rx(&[zone("a", "10", 0.0, 60.0), zone("b", "20", 50.0, 120.0)]),
            vec!["zone 0 (\"a\")", "zone 1 (\"b\")", "overlap"],
        ),
        (rx(&[zone("neg", "-3", 0.0, 60.0)]), vec!["zone 0 (\"neg\")", "rate_l_ha is -3"]),
        (rx(&[zone("nan", "NaN", 0.0, 60.0)]), vec!["zone 0 (\"nan\")", "NaN"]),
        (rx(&[zone("word", "\"ten\"", 0.0, 60.0)]), vec!["zone 0 (\"word\")", "not a number"]),
        (
            rx(&[zone("x", "10", 0.0, 60.0)]).replace(r#""rate_l_ha":10"#, r#""rate":10"#),
            vec!["zone 0 (\"x\")", "no rate_l_ha"],
        ),
    ] {
        let (code, _, err, p) = plan(&text, &[]);
        assert_eq!(code, 2, "{err}");
        assert!(p.is_none());
        assert!(err.contains("--prescription"), "{err}");
        for w in words {
            assert!(err.contains(w), "{err:?} should name {w:?}");
        }
    }
    // --outside-zones without a prescription is a mistake.
    let dir = tempfile::tempdir().unwrap();
    let f = dir.path().join("f.geojson");
    std::fs::write(&f, FIELD).unwrap();
    let o = Command::new(bin()).arg("plan").arg(&f).args(["--outside-zones", "skip"]).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--outside-zones"));
}

/// `--rate-control speed` and `pump` on the command line: the plan's waypoints carry the
/// pieces' speeds (or pump commands), `export` writes them as DO_CHANGE_SPEED (or the servo's
/// DO_SET_SERVO at each piece's PWM), and rates out of reach exit 2 naming the zone.
#[test]
fn rate_control_from_the_command_line() {
    let text = rx(&[zone("low", "10", -10.0, 40.0), zone("high", "40", 40.0, 130.0)]);
    let dir = tempfile::tempdir().unwrap();
    let export = |plan_text: &str, extra: &[&str]| {
        let (p, m) = (dir.path().join("p.geojson"), dir.path().join("m.waypoints"));
        std::fs::write(&p, plan_text).unwrap();
        let o = Command::new(bin())
            .arg("export")
            .arg(&p)
            .args(["--origin", "16,48", "-o"])
            .arg(&m)
            .args(extra)
            .output()
            .unwrap();
        (o.status.code(), String::from_utf8_lossy(&o.stderr).into_owned(), std::fs::read_to_string(&m).ok())
    };
    // Speed: 40 L/ha over 5 m at --min-speed 2 fixes the flow at 2.4 L/min; 10 L/ha would need
    // 8 m/s, flown at --speed 5.
    let (code, _, err, p) = plan(&text, &["--rate-control", "speed", "--angle", "90"]);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("2.400 L/min") && err.contains("zone 0 (\"low\")"), "{err}");
    let (code, err, wpl) = export(&p.unwrap(), &[]);
    assert_eq!(code, Some(0), "{err}");
    let speeds: Vec<f64> = wpl
        .unwrap()
        .lines()
        .filter(|l| l.split('\t').nth(3) == Some("178"))
        .map(|l| l.split('\t').nth(5).unwrap().parse().unwrap())
        .collect();
    assert!(speeds.contains(&2.0) && speeds.contains(&5.0), "{speeds:?}");
    // Pump: 40 L/ha at 5 m/s is 6 L/min of a 10 L/min pump, PWM 1100 + 0.6 × 800.
    let (code, _, err, p) = plan(&text, &["--rate-control", "pump", "--pump-max-l-min", "10", "--angle", "90"]);
    assert_eq!(code, 0, "{err}");
    let p = p.unwrap();
    let (code, err, _) = export(&p, &[]);
    assert_eq!(code, Some(2), "DO_SPRAYER takes no pump command: {err}");
    assert!(err.contains("--sprayer"), "{err}");
    let (code, err, wpl) = export(&p, &["--sprayer", "servo"]);
    assert_eq!(code, Some(0), "{err}");
    let pwms: Vec<f64> = wpl
        .unwrap()
        .lines()
        .filter(|l| l.split('\t').nth(3) == Some("183"))
        .map(|l| l.split('\t').nth(5).unwrap().parse().unwrap())
        .collect();
    assert!(pwms.contains(&1580.0) && pwms.contains(&1220.0), "{pwms:?}");
    let (code, _, err, _) = plan(&text, &["--rate-control", "pump", "--pump-max-l-min", "5"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("zone 1 (\"high\")") && err.contains("under-dosed"), "{err}");
}
