//! The bad-input corpus (`tests/bad_inputs/`, cases in `tests/bad_inputs/expected.json`): every
//! case gets its stated error (kind and a piece of its message) or, where it says `plan`, a plan
//! that satisfies the invariants (`tests/support/invariants.rs`): never a panic, and within
//! [`TIME_BOUND`] (each case runs in its own thread; one that has not answered by then fails as
//! a hang: this is no speed test).
//!
//! Also here: the cases too big to commit, generated in the test (10⁶ vertices, 10⁵ rows).
//! The same cases go through the CLI in `crates/agri-cli/tests/robust.rs`.

#[path = "support/invariants.rs"]
mod invariants;

use agri_core::field::{parse_field_geojson, ParseOptions};
use agri_core::AgriError;
use agri_core::{plan, Algorithm, PlanConfig};
use serde_json::Value;
use std::path::PathBuf;
use std::sync::mpsc;
use std::time::Duration;

/// A case that has not answered after this long is taken as hung. Generous: the tests run
/// unoptimised-ish on a shared machine; a hang runs for ever.
const TIME_BOUND: Duration = Duration::from_secs(120);

fn dir() -> PathBuf {
    agri_testkit::repo_root().join("tests/bad_inputs")
}

/// The kind of a core error, as the manifest spells it.
fn kind(e: &AgriError) -> &'static str {
    match e {
        AgriError::InvalidField { .. } => "InvalidField",
        AgriError::InvalidOptions { .. } => "InvalidOptions",
        AgriError::Planning(_) => "Planning",
        AgriError::Limit(_) => "Limit",
        AgriError::Internal(_) => "Internal",
        _ => "other",
    }
}

/// Applies the manifest's options (CLI spellings, values as text) to `cfg`.
fn apply(cfg: &mut PlanConfig, options: &serde_json::Map<String, Value>) -> Result<(), String> {
    for (k, v) in options {
        let s = v.as_str().ok_or_else(|| format!("option {k}: give the value as text"))?;
        let num = || s.parse::<f64>().map_err(|_| format!("option {k}: {s:?} is not a number"));
        let int = || s.parse::<u64>().map_err(|_| format!("option {k}: {s:?} is not an integer"));
        match k.as_str() {
            "width" => cfg.width_m = num()?,
            "angle" => cfg.angle_deg = Some(num()?),
            "speed" => cfg.speed_mps = num()?,
            "transit-speed" => cfg.transit_speed_mps = num()?,
            "accel" => cfg.accel_mps2 = num()?,
            "turn-radius" => cfg.turn_radius_m = num()?,
            "clearance" => cfg.clearance_m = num()?,
            "headland" => cfg.headland = int()? as u32,
            "div" => cfg.div = int()? as u32,
            "max-rows" => cfg.limits.max_rows = int()? as usize,
            "max-vertices" => cfg.limits.max_vertices = int()? as usize,
            "algo" => cfg.algorithm = if s == "grid" { Algorithm::Grid } else { Algorithm::Boustrophedon },
            other => return Err(format!("unknown option {other}")),
        }
    }
    Ok(())
}

/// What one case gave: `plan`, or the error's kind and text.
fn outcome(case: &Value) -> Result<(String, String), String> {
    let file = case["file"].as_str().ok_or("a case without a file")?;
    let bytes = std::fs::read(dir().join(file)).map_err(|e| format!("{file}: {e}"))?;
    let text = if case["import"].as_bool() == Some(true) {
        let input = agri_formats::Input::new(file, &bytes);
        match agri_formats::import_field(&input, &agri_formats::ImportOptions::default()) {
            Ok(imp) => serde_json::to_string(&imp.geojson).map_err(|e| e.to_string())?,
            Err(e) => return Ok(("Import".into(), e.to_string())),
        }
    } else {
        match String::from_utf8(bytes) {
            Ok(t) => t,
            Err(_) => return Ok(("NotUtf8".into(), "the file is not UTF-8 text".into())),
        }
    };
    let input = match parse_field_geojson(&text, &ParseOptions::default()) {
        Ok(i) => i,
        Err(e) => return Ok((kind(&e).into(), e.to_string())),
    };
    let mut cfg = PlanConfig::new(5.0);
    if let Some(o) = case["options"].as_object() {
        apply(&mut cfg, o)?;
    }
    match plan(&input.field, &cfg) {
        Ok(p) => {
            invariants::plan_invariants(&input.field, &p)?;
            Ok(("plan".into(), String::new()))
        }
        Err(e) => Ok((kind(&e).into(), e.to_string())),
    }
}

/// Runs `f` in a thread; `Err` when it panics or does not answer within [`TIME_BOUND`].
fn bounded<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> Result<T, String> {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(f));
        let _ = tx.send(r);
    });
    match rx.recv_timeout(TIME_BOUND) {
        Ok(Ok(v)) => Ok(v),
        Ok(Err(p)) => {
            let msg = p.downcast_ref::<String>().cloned().or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()));
            Err(format!("panicked: {msg:?}"))
        }
        Err(_) => Err(format!("no answer within {TIME_BOUND:?}: a hang")),
    }
}

fn manifest() -> Vec<Value> {
    let text = std::fs::read_to_string(dir().join("expected.json")).expect("tests/bad_inputs/expected.json");
    let v: Value = serde_json::from_str(&text).expect("expected.json is JSON");
    v["cases"].as_array().cloned().expect("expected.json has cases")
}

#[test]
fn the_corpus_has_at_least_40_files_and_every_file_has_a_case() {
    let cases = manifest();
    let named: std::collections::BTreeSet<String> =
        cases.iter().filter_map(|c| c["file"].as_str().map(String::from)).collect();
    let mut files = Vec::new();
    for e in std::fs::read_dir(dir()).unwrap() {
        let name = e.unwrap().file_name().to_string_lossy().to_string();
        if name != "expected.json" {
            files.push(name);
        }
    }
    files.sort();
    assert!(files.len() >= 40, "only {} bad inputs", files.len());
    let missing: Vec<&String> = files.iter().filter(|f| !named.contains(*f)).collect();
    assert!(missing.is_empty(), "files without a case in expected.json: {missing:?}");
    let absent: Vec<&String> = named.iter().filter(|f| !files.contains(f)).collect();
    assert!(absent.is_empty(), "cases naming no file: {absent:?}");
}

#[test]
fn every_bad_input_gets_its_stated_outcome() {
    let mut failures = Vec::new();
    let cases = manifest();
    for case in cases {
        let label = format!(
            "{} {}",
            case["file"].as_str().unwrap_or("?"),
            case.get("options").map(|o| o.to_string()).unwrap_or_default()
        );
        let want = case["expect"].as_str().unwrap_or("?").to_string();
        let msg = case["message"].as_str().unwrap_or("").to_string();
        let c = case.clone();
        // Shown with --nocapture: which case a crash of the whole process (a stack overflow) hit.
        eprintln!("case {label}");
        match bounded(move || outcome(&c)) {
            Err(e) => failures.push(format!("{label}: {e}")),
            Ok(Err(e)) => failures.push(format!("{label}: {e}")),
            Ok(Ok((got, text))) => {
                if got != want || !text.contains(&msg) {
                    failures.push(format!("{label}: expected {want} containing {msg:?}, got {got}: {text}"));
                }
            }
        }
    }
    assert!(failures.is_empty(), "{} cases failed:\n{}", failures.len(), failures.join("\n"));
}

/// A local field whose ring is a regular `n`-gon of radius `r` metres.
fn ngon_geojson(n: usize, r: f64) -> String {
    let mut s = String::with_capacity(n * 40);
    s.push_str(r#"{"type":"Feature","properties":{"crs":"local"},"geometry":{"type":"Polygon","coordinates":[["#);
    for k in 0..=n {
        let a = std::f64::consts::TAU * (k % n) as f64 / n as f64;
        if k > 0 {
            s.push(',');
        }
        s.push_str(&format!("[{:.6},{:.6}]", r * a.cos(), r * a.sin()));
    }
    s.push_str("]]}}");
    s
}

#[test]
fn a_million_vertices_are_refused_by_the_vertex_limit_naming_its_option() {
    let r = bounded(|| {
        let text = ngon_geojson(1_000_000, 1000.0);
        let input = parse_field_geojson(&text, &ParseOptions::default()).map_err(|e| e.to_string())?;
        match plan(&input.field, &PlanConfig::new(5.0)) {
            Err(AgriError::Limit(m)) => Ok(m),
            Err(e) => Err(format!("not a limit: {e}")),
            Ok(_) => Err("planned a million vertices under the default limit".into()),
        }
    });
    let m = r.expect("bounded").expect("limit");
    assert!(m.contains("--max-vertices") && m.contains("100000"), "{m}");
}
