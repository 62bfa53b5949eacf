//! The C and C++ examples (`examples/c/plan.c`, `examples/c/mission.cpp`), built with the
//! system's compilers (`$CC`, else `cc`; `$CXX`, else `c++`) under AddressSanitizer (with its
//! leak checker) and UndefinedBehaviorSanitizer against the shared library cargo built for this
//! test, and run on a public field (plan, export, check: the plan's bytes are the Rust API's), a
//! truncated field, bad option JSON, an unknown option and a cancel from another thread; each
//! run's exit code and message are asserted, and any sanitizer report fails the run. GCC's
//! AddressSanitizer runtime (Debian's libasan8) comes with gcc, so nothing is installed for it.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::OnceLock;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The folder holding `libagri_capi.so`, which cargo builds with this test's library.
fn lib_dir() -> PathBuf {
    let exe = std::env::current_exe().unwrap();
    let deps = exe.parent().unwrap();
    for d in [deps, deps.parent().unwrap()] {
        if d.join("libagri_capi.so").exists() {
            return d.to_path_buf();
        }
    }
    panic!("no libagri_capi.so beside {} or in its parent: cargo builds it with the crate", deps.display());
}

/// The two example programs, built once for every test of this file.
struct Built {
    plan: PathBuf,
    mission: PathBuf,
    _dir: tempfile::TempDir,
}

fn compile(compiler: &str, std: &str, src: &Path, out: &Path, extra: &[&str]) {
    let lib = lib_dir();
    let status = Command::new(compiler)
        .args([std, "-Wall", "-Wextra", "-Werror", "-g", "-fsanitize=address,undefined", "-fno-omit-frame-pointer"])
        .arg("-I")
        .arg(repo().join("crates/agri-capi/include"))
        .arg(src)
        .arg("-o")
        .arg(out)
        .arg(format!("-L{}", lib.display()))
        .arg(format!("-Wl,-rpath,{}", lib.display()))
        .arg("-lagri_capi")
        .args(extra)
        .output()
        .unwrap_or_else(|e| panic!("cannot run the compiler {compiler} (set CC / CXX): {e}"));
    assert!(
        status.status.success(),
        "{compiler} {} failed:\n{}",
        src.display(),
        String::from_utf8_lossy(&status.stderr)
    );
}

fn built() -> &'static Built {
    static B: OnceLock<Built> = OnceLock::new();
    B.get_or_init(|| {
        let dir = tempfile::tempdir().unwrap();
        let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
        let cxx = std::env::var("CXX").unwrap_or_else(|_| "c++".into());
        let plan = dir.path().join("plan");
        let mission = dir.path().join("mission");
        compile(&cc, "-std=c11", &repo().join("examples/c/plan.c"), &plan, &["-lpthread"]);
        compile(&cxx, "-std=c++17", &repo().join("examples/c/mission.cpp"), &mission, &[]);
        Built { plan, mission, _dir: dir }
    })
}

/// Runs `exe` with `args` under the sanitizers' settings: any report is a non-zero exit and text
/// on stderr, which [`assert_clean`] refuses. The library is the one this test was built with:
/// cargo's `LD_LIBRARY_PATH` (searched before the programs' RUNPATH) also names `target/debug`,
/// where a `libagri_capi.so` of an earlier build may lie.
fn run(exe: &Path, args: &[&str]) -> Output {
    Command::new(exe)
        .args(args)
        .env("LD_LIBRARY_PATH", lib_dir())
        .env("ASAN_OPTIONS", "detect_leaks=1:abort_on_error=0:exitcode=99")
        .env("UBSAN_OPTIONS", "halt_on_error=1:exitcode=98:print_stacktrace=1")
        .output()
        .unwrap()
}

fn assert_clean(o: &Output) -> String {
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    for bad in ["AddressSanitizer", "LeakSanitizer", "runtime error:"] {
        assert!(!err.contains(bad), "a sanitizer report:\n{err}");
    }
    err
}

const FIELD: &str = "fields/fiboa_at_withhole_4p0ha.geojson";

#[test]
fn plan_c_plans_exports_and_checks_a_public_field_with_the_rust_apis_bytes() {
    let b = built();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("plan.geojson");
    let field = repo().join(FIELD);
    let opts = r#"{"width": 5.0, "headland": 1}"#;
    let o = run(&b.plan, &[field.to_str().unwrap(), opts, out.to_str().unwrap()]);
    let err = assert_clean(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("missions: 1"), "{stdout}");
    let cov: f64 = stdout.lines().find_map(|l| l.strip_prefix("coverage_pct: ")).unwrap().parse().unwrap();
    assert!(cov > 99.0, "{stdout}");
    assert!(err.contains(&format!("agri {}", env!("CARGO_PKG_VERSION"))), "{err}");
    assert!(err.contains("last stage check"), "{err}");
    // The same bytes as the Rust API (and so the CLI, tests of agri-cli) for the same options.
    let text = std::fs::read_to_string(&field).unwrap();
    let rust = agri_capi::api::plan(&text, Some(opts), &agri_core::Control::default()).unwrap();
    assert_eq!(std::fs::read_to_string(&out).unwrap(), rust, "the C API's plan differs from the Rust API's");
    let mission = std::fs::read_to_string(dir.path().join("plan.geojson.0.plan")).unwrap();
    let from_rust = agri_capi::api::export(&rust, "qgc", Some(r#"{"altitude": 3.0}"#)).unwrap();
    assert_eq!(mission, from_rust[0]);
}

#[test]
fn plan_c_returns_the_right_code_and_message_on_bad_input() {
    let b = built();
    let dir = tempfile::tempdir().unwrap();
    let text = std::fs::read_to_string(repo().join(FIELD)).unwrap();
    let truncated = dir.path().join("truncated.geojson");
    std::fs::write(&truncated, &text[..text.len() / 2]).unwrap();
    let good = repo().join(FIELD);
    let out = dir.path().join("p.geojson");
    let cases: [(&Path, &str, i32, &str); 4] = [
        (&truncated, "{}", 2, "error: invalid field: "),
        (&good, "{\"width\": ", 2, "error: invalid option --options: not JSON"),
        (&good, "{\"widht\": 5}", 2, "error: invalid option --options: unknown option \"widht\""),
        (&good, "{\"width\": -5}", 2, "error: invalid option --width: must be a positive number"),
    ];
    for (field, opts, code, msg) in cases {
        let o = run(&b.plan, &[field.to_str().unwrap(), opts, out.to_str().unwrap()]);
        let err = assert_clean(&o);
        assert_eq!(o.status.code(), Some(code), "{opts}: {err}");
        assert!(err.lines().any(|l| l.starts_with(msg)), "{opts}: want {msg:?} in:\n{err}");
        assert!(!out.exists(), "{opts}: a plan was written");
    }
}

/// Issue 25: a home, refill point or origin far from the field is code 2 naming it, as on the
/// CLI; `max_ground_distance_m` raises the limit, and `agri_check` holds the plan to its own.
#[test]
fn a_home_far_from_the_field_is_code_2_in_the_c_api() {
    let text = std::fs::read_to_string(repo().join(FIELD)).unwrap();
    let ctl = agri_core::Control::default();
    for opts in [r#"{"home": [0, 0]}"#, r#"{"origin": [0.5, 0.5]}"#] {
        let e = agri_capi::api::plan(&text, Some(opts), &ctl).unwrap_err();
        assert_eq!(e.code, 2, "{opts}: {e:?}");
        assert!(e.message.contains("km from the field") && e.message.contains("max-ground-distance-m"), "{e:?}");
    }
    let e = agri_capi::api::plan(&text, Some(r#"{"max_ground_distance_m": -1}"#), &ctl).unwrap_err();
    assert!(e.code == 2 && e.message.contains("--max-ground-distance-m"), "{e:?}");
    // The first vertex of the field, moved 7 km south: only with the limit raised.
    let v: serde_json::Value = serde_json::from_str(&text).unwrap();
    let first = |g: &serde_json::Value| -> Option<[f64; 2]> {
        let c = &g["coordinates"];
        let mut p = c;
        while p.get(0).is_some_and(|x| x.is_array()) {
            p = &p[0];
        }
        Some([p[0].as_f64()?, p[1].as_f64()?])
    };
    let geom = if v["type"] == "FeatureCollection" { &v["features"][0]["geometry"] } else { &v["geometry"] };
    let [lon, lat] = first(geom).unwrap();
    let home = format!(r#"{{"home": [{lon}, {}]}}"#, lat - 0.063 - 0.01);
    assert_eq!(agri_capi::api::plan(&text, Some(&home), &ctl).unwrap_err().code, 2);
    let raised = format!(r#"{{"home": [{lon}, {}], "max_ground_distance_m": 20000}}"#, lat - 0.063 - 0.01);
    let plan = agri_capi::api::plan(&text, Some(&raised), &ctl).unwrap();
    let (_, ok) = agri_capi::api::check(&text, &plan).unwrap();
    assert!(ok, "the plan is checked against its own limit");
}

#[test]
fn plan_c_cancelled_from_another_thread_returns_3_naming_the_stage() {
    let b = built();
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("p.geojson");
    let field = repo().join("fields/isoxml_net_edgecase_novosibirsk_662ha_ru.geojson");
    // A cancel at 0 ms (set before the plan is far) and one later, mid-plan.
    for after in ["0", "20"] {
        let o = run(&b.plan, &[field.to_str().unwrap(), "{}", out.to_str().unwrap(), after]);
        let err = assert_clean(&o);
        assert_eq!(o.status.code(), Some(3), "cancel after {after} ms: {err}");
        assert!(err.lines().any(|l| l.starts_with("error: cancelled at stage ")), "{err}");
    }
    // A time budget the plan cannot meet: the same exit code, its own message.
    let o = run(&b.plan, &[field.to_str().unwrap(), r#"{"time_budget_s": 0.001}"#, out.to_str().unwrap()]);
    let err = assert_clean(&o);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(err.lines().any(|l| l.starts_with("error: time budget of 0.001 s exceeded at stage ")), "{err}");
}

#[test]
fn mission_cpp_fills_mavlink_items_and_reports_bad_options() {
    let b = built();
    let field = repo().join(FIELD);
    let o = run(&b.mission, &[field.to_str().unwrap(), r#"{"vehicles": 2}"#]);
    let err = assert_clean(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    let stdout = String::from_utf8_lossy(&o.stdout);
    let lines: Vec<&str> = stdout.lines().filter(|l| l.starts_with("mission ")).collect();
    assert_eq!(lines.len(), 2, "{stdout}");
    // Each mission starts at its home item (NAV_WAYPOINT, 16) and ends landing (NAV_LAND, 21).
    for l in &lines {
        assert!(l.contains("first command 16, last command 21"), "{stdout}");
    }
    let o = run(&b.mission, &[field.to_str().unwrap(), r#"{"algo": "spiral"}"#]);
    let err = assert_clean(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("error: invalid option --algo: must be boustrophedon or grid"), "{err}");
}
