//! Missions an autopilot accepts (issue 18, the mission-item half): `--autopilot`, `--max-items`
//! (missions cut to the budget, a budget that cannot be met is exit 2), `--path-tolerance`,
//! the fleet's take-off delays and `--start-at` as NAV_DELAY, and `--altitude-frame`.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const NAV_DELAY: u64 = 93;
const NAV_TAKEOFF: u64 = 22;

fn bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_agri-cli"))
}

fn field(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fields").join(name)
}

/// The 4 ha sample field with a hole, and its first vertex (a home every aircraft shares).
fn sample() -> PathBuf {
    field("fiboa_at_withhole_4p0ha.geojson")
}

fn run(args: &[&str]) -> Output {
    Command::new(bin()).args(args).output().unwrap()
}

/// `plan FIELD -o DIR/plan.geojson --mission DIR/m.plan EXTRA...`: its exit code and stderr.
fn plan(f: &Path, dir: &Path, extra: &[&str]) -> (i32, String) {
    let out = dir.join("plan.geojson");
    let m = dir.join("m.plan");
    let mut args = vec!["plan", f.to_str().unwrap(), "-o", out.to_str().unwrap(), "--mission", m.to_str().unwrap()];
    args.extend_from_slice(extra);
    let o = run(&args);
    (o.status.code().unwrap_or(-1), String::from_utf8_lossy(&o.stderr).into_owned())
}

/// Every `.plan` mission file in `dir`, by name.
fn missions(dir: &Path) -> Vec<(String, Value)> {
    let mut v: Vec<(String, Value)> = std::fs::read_dir(dir)
        .unwrap()
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "plan"))
        .map(|p| {
            let text = std::fs::read_to_string(&p).unwrap();
            (p.file_name().unwrap().to_string_lossy().into_owned(), serde_json::from_str(&text).unwrap())
        })
        .collect();
    v.sort_by(|a, b| a.0.cmp(&b.0));
    v
}

fn items(m: &Value) -> &Vec<Value> {
    m["mission"]["items"].as_array().unwrap()
}

#[test]
fn default_budget_fewer_items_than_with_every_waypoint() {
    let d = tempfile::tempdir().unwrap();
    let (code, err) = plan(&sample(), d.path(), &[]);
    assert_eq!(code, 0, "{err}");
    let fewer = items(&missions(d.path())[0].1).len();
    let d0 = tempfile::tempdir().unwrap();
    let (code, err) = plan(&sample(), d0.path(), &["--path-tolerance", "0"]);
    assert_eq!(code, 0, "{err}");
    let all = items(&missions(d0.path())[0].1).len();
    assert!(fewer <= 717 && fewer * 10 < all * 8, "{fewer} items against {all}");
}

#[test]
fn max_items_cuts_into_missions_that_each_fit() {
    let d = tempfile::tempdir().unwrap();
    let (code, err) = plan(&sample(), d.path(), &["--max-items", "200"]);
    assert_eq!(code, 0, "{err}");
    let ms = missions(d.path());
    assert!(ms.len() >= 3, "{} files", ms.len());
    for (name, m) in &ms {
        let it = items(m);
        assert!(it.len() <= 200, "{name}: {} items", it.len());
        // A hold (NAV_DELAY, more than 0 s) or none, then the take-off.
        let j = usize::from(it[0]["command"].as_u64() == Some(NAV_DELAY));
        assert!(j == 0 || it[0]["params"][0].as_f64().unwrap() > 0.0, "{name}");
        assert_eq!(it[j]["command"].as_u64(), Some(NAV_TAKEOFF), "{name}");
    }
    // The plan itself is cut into those sorties.
    let p: Value = serde_json::from_str(&std::fs::read_to_string(d.path().join("plan.geojson")).unwrap()).unwrap();
    let sorties: std::collections::BTreeSet<u64> = p["features"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|f| f["properties"]["kind"] == "waypoint")
        .filter_map(|f| f["properties"]["sortie"].as_u64())
        .collect();
    assert_eq!(sorties.len(), ms.len());
}

#[test]
fn a_budget_too_small_to_meet_is_exit_2() {
    let d = tempfile::tempdir().unwrap();
    let (code, err) = plan(&sample(), d.path(), &["--max-items", "9"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("cannot be met") && err.contains("--max-items"), "{err}");
    let (code, err) = plan(&sample(), d.path(), &["--max-items", "3"]);
    assert_eq!(code, 2, "{err}");
}

#[test]
fn export_refuses_a_mission_over_the_budget() {
    let d = tempfile::tempdir().unwrap();
    let (code, err) = plan(&sample(), d.path(), &[]);
    assert_eq!(code, 0, "{err}");
    let p = d.path().join("plan.geojson");
    let out = d.path().join("e.plan");
    let o = run(&["export", p.to_str().unwrap(), "-o", out.to_str().unwrap(), "--max-items", "100"]);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("more than the budget of 100"));
    let o = run(&["export", p.to_str().unwrap(), "-o", out.to_str().unwrap(), "--autopilot", "generic"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let m: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(m["mission"]["firmwareType"], 0);
}

#[test]
fn px4_profile_needs_a_servo_relay_or_actuator_for_missions_and_writes_firmware_12() {
    let d = tempfile::tempdir().unwrap();
    let (code, err) = plan(&sample(), d.path(), &["--autopilot", "px4"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("DO_SPRAYER"), "{err}");
    let (code, err) = plan(&sample(), d.path(), &["--autopilot", "px4", "--sprayer", "servo"]);
    assert_eq!(code, 0, "{err}");
    for (name, m) in missions(d.path()) {
        assert_eq!(m["mission"]["firmwareType"], 12, "{name}");
        assert!(items(&m).len() <= 500, "{name}");
    }
    let (code, err) =
        plan(&sample(), d.path(), &["--autopilot", "px4", "--sprayer", "relay", "--start-at", "08:00:00"]);
    assert_eq!(code, 2, "PX4 reads no time of day: {err}");
    // Without --mission nothing is written that switches a sprayer: the plan is cut to PX4's
    // budget and written (as agriplan.plan(autopilot="px4") does), the same plan as with a servo.
    let out = d.path().join("only.geojson");
    let o = run(&["plan", sample().to_str().unwrap(), "-o", out.to_str().unwrap(), "--autopilot", "px4"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let servo = d.path().join("servo.geojson");
    let o = run(&[
        "plan",
        sample().to_str().unwrap(),
        "-o",
        servo.to_str().unwrap(),
        "--autopilot",
        "px4",
        "--sprayer",
        "servo",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read(&out).unwrap(), std::fs::read(&servo).unwrap());
}

#[test]
fn fleet_delays_are_each_aircrafts_first_waypoint_time() {
    let d = tempfile::tempdir().unwrap();
    let f = field("fiboa_de_sh_maxholes_0p9ha.geojson");
    let (code, err) = plan(&f, d.path(), &["--vehicles", "3", "--home", "8.35249267,54.9213361"]);
    assert_eq!(code, 0, "{err}");
    let p: Value = serde_json::from_str(&std::fs::read_to_string(d.path().join("plan.geojson")).unwrap()).unwrap();
    let first_t = |v: u64| {
        p["features"]
            .as_array()
            .unwrap()
            .iter()
            .find(|f| f["properties"]["kind"] == "waypoint" && f["properties"]["vehicle"] == v)
            .and_then(|f| f["properties"]["t_s"].as_f64())
            .unwrap()
    };
    let ms = missions(d.path());
    assert_eq!(ms.len(), 3);
    let mut delays = Vec::new();
    for (v, (name, m)) in ms.iter().enumerate() {
        let d0 = &items(m)[0];
        let want = first_t(v as u64);
        if want <= 0.0 {
            // No wait: no NAV_DELAY (ArduPilot reads 0 s as a time of day).
            assert_eq!(d0["command"].as_u64(), Some(NAV_TAKEOFF), "{name}");
            delays.push(want);
            continue;
        }
        assert_eq!(d0["command"].as_u64(), Some(NAV_DELAY), "{name}");
        assert!((d0["params"][0].as_f64().unwrap() - want).abs() < 1e-3, "{name}: {} against {want}", d0["params"][0]);
        delays.push(want);
    }
    assert!(delays.iter().filter(|t| **t > 0.5).count() >= 1, "staggered take-offs: {delays:?}");

    // --start-at: every aircraft waits until the shared UTC start plus its take-off time.
    let d2 = tempfile::tempdir().unwrap();
    let (code, err) =
        plan(&f, d2.path(), &["--vehicles", "3", "--home", "8.35249267,54.9213361", "--start-at", "10:00:00"]);
    assert_eq!(code, 0, "{err}");
    for (v, (name, m)) in missions(d2.path()).iter().enumerate() {
        let p = &items(m)[0]["params"];
        let at = 36_000 + delays[v].round() as u64;
        assert_eq!(p[0].as_f64(), Some(-1.0), "{name}");
        let hms = (p[1].as_f64().unwrap() as u64, p[2].as_f64().unwrap() as u64, p[3].as_f64().unwrap() as u64);
        assert_eq!(hms, (at / 3600, at / 60 % 60, at % 60), "{name}");
    }
}

#[test]
fn terrain_altitude_frame() {
    let d = tempfile::tempdir().unwrap();
    let (code, err) = plan(&sample(), d.path(), &["--altitude-frame", "terrain"]);
    assert_eq!(code, 0, "{err}");
    let (_, m) = &missions(d.path())[0];
    assert_eq!(m["mission"]["globalPlanAltitudeMode"], 4);
    let pos: Vec<&Value> = items(m).iter().filter(|i| i["frame"] != 2).collect();
    assert!(pos.len() > 10 && pos.iter().all(|i| i["frame"] == 10 && i["AltitudeMode"] == 4));
}

#[test]
fn batch_cuts_to_the_budget_on_a_sample_of_public_fields() {
    let d = tempfile::tempdir().unwrap();
    let input = d.path().join("in");
    std::fs::create_dir(&input).unwrap();
    for name in ["fiboa_at_withhole_4p0ha.geojson", "fiboa_de_sh_maxholes_0p9ha.geojson"] {
        std::fs::copy(field(name), input.join(name)).unwrap();
    }
    let out = d.path().join("out");
    let o = run(&["batch", input.to_str().unwrap(), "-o", out.to_str().unwrap(), "--max-items", "250", "--no-check"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // Every plan of the batch exports within the budget.
    for name in ["fiboa_at_withhole_4p0ha", "fiboa_de_sh_maxholes_0p9ha"] {
        let p = out.join(format!("{name}.plan.geojson"));
        let m = d.path().join(format!("{name}.plan"));
        let o = run(&["export", p.to_str().unwrap(), "-o", m.to_str().unwrap(), "--max-items", "250"]);
        assert!(o.status.success(), "{name}: {}", String::from_utf8_lossy(&o.stderr));
    }
}
