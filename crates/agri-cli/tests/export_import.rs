//! `agri-cli export` and `agri-cli import` end to end: exit codes, files written, messages.

use std::path::{Path, PathBuf};
use std::process::Command;

fn cli() -> Command {
    Command::new(env!("CARGO_BIN_EXE_agri-cli"))
}

fn raw(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fields/raw").join(name)
}

const PLAN: &str = r#"{"type":"FeatureCollection","properties":{"width_m":5,"home":[10.0,50.0]},"features":[
{"type":"Feature","properties":{"kind":"transit","vehicle":0},"geometry":{"type":"LineString","coordinates":[[10.0,50.0],[10.0005,50.0005]]}},
{"type":"Feature","properties":{"kind":"spray","vehicle":0,"width_m":5},"geometry":{"type":"LineString","coordinates":[[10.0005,50.0005],[10.0035,50.0005]]}},
{"type":"Feature","properties":{"kind":"spray","vehicle":1,"width_m":5},"geometry":{"type":"LineString","coordinates":[[10.0005,50.002],[10.0035,50.002]]}}]}"#;

#[test]
fn export_writes_one_file_per_vehicle_in_each_format() {
    let dir = tempfile::tempdir().unwrap();
    let plan = dir.path().join("plan.geojson");
    std::fs::write(&plan, PLAN).unwrap();
    for (ext, first) in [("plan", "{"), ("waypoints", "QGC WPL 110"), ("csv", "lat,lon,alt,speed,spray,t_s")] {
        let out = dir.path().join(format!("m.{ext}"));
        let o = cli().arg("export").arg(&plan).arg("-o").arg(&out).output().unwrap();
        assert!(o.status.success(), "{ext}: {}", String::from_utf8_lossy(&o.stderr));
        for v in [0, 1] {
            let text = std::fs::read_to_string(dir.path().join(format!("m_v{v}.{ext}"))).unwrap();
            assert!(text.starts_with(first), "{ext} v{v}");
        }
    }
    let kml = dir.path().join("m.kml");
    assert!(cli().arg("export").arg(&plan).arg("-o").arg(&kml).status().unwrap().success());
    assert!(std::fs::read_to_string(&kml).unwrap().contains("<kml"));
    // Unknown extension, no --format: exit 2, nothing written.
    let bad = dir.path().join("m.xyz");
    let o = cli().arg("export").arg(&plan).arg("-o").arg(&bad).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--format"));
    assert!(!bad.exists());
    // A local plan without an origin: exit 2, naming --origin.
    let local = dir.path().join("local.geojson");
    std::fs::write(&local, PLAN.replace(r#""width_m":5,"home":[10.0,50.0]"#, r#""crs":"local""#)).unwrap();
    let o = cli().arg("export").arg(&local).arg("-o").arg(dir.path().join("l.plan")).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("origin"));
}

#[test]
fn import_lists_refuses_ambiguity_and_writes_the_chosen_field() {
    let dir = tempfile::tempdir().unwrap();
    let file = raw("isoxml-dotnet__MultiFields__TASKDATA.XML");
    let out = dir.path().join("f.geojson");
    let o = cli().arg("import").arg(&file).arg("-o").arg(&out).output().unwrap();
    assert_eq!(o.status.code(), Some(2), "several partfields, no choice");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("PFD10") && err.contains("--partfield"), "{err}");
    assert!(!out.exists());
    let o = cli().arg("import").arg(&file).arg("--list").output().unwrap();
    assert!(o.status.success());
    assert_eq!(String::from_utf8_lossy(&o.stdout).lines().count(), 11, "a header and 10 partfields");
    let o = cli().arg("import").arg(&file).arg("--partfield").arg("UForm").arg("-o").arg(&out).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(v["features"][0]["properties"]["name"], "UForm");
    // A folder holding TASKDATA.XML with its external files.
    let o = cli().arg("import").arg(raw("isoxml-py__v4_deutz_export")).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // Not a field file: exit 2.
    let junk = dir.path().join("junk.kml");
    std::fs::write(&junk, "hello").unwrap();
    let o = cli().arg("import").arg(&junk).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("unknown field format"));
}
