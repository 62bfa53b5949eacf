//! Robustness of the CLI: the bad-input corpus (`tests/bad_inputs/expected.json` at the
//! workspace root) through `agri-cli import` and `agri-cli plan`, each case with its stated exit
//! code and message and no output file left on an error, within a time bound (a child that has
//! not finished by then is killed and fails as a hang: no speed test); outputs written
//! atomically (a failed run leaves an existing file as it was); and the same input gives
//! byte-identical output from `plan`, `export` (every mission format) and `render` (SVG, PNG).

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

/// A child still running after this long is killed and fails as a hang.
const TIME_BOUND: Duration = Duration::from_secs(120);

fn cli() -> Command {
    Command::new(env!("CARGO_BIN_EXE_agri-cli"))
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn corpus() -> PathBuf {
    root().join("tests/bad_inputs")
}

/// Runs `cmd` to the end, or kills it after [`TIME_BOUND`].
fn run_bounded(mut cmd: Command) -> Result<Output, String> {
    let mut child =
        cmd.stdin(Stdio::null()).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().map_err(|e| e.to_string())?;
    let start = Instant::now();
    loop {
        match child.try_wait() {
            Ok(Some(_)) => return child.wait_with_output().map_err(|e| e.to_string()),
            Ok(None) if start.elapsed() > TIME_BOUND => {
                let _ = child.kill();
                let _ = child.wait();
                return Err(format!("no answer within {TIME_BOUND:?}: a hang"));
            }
            Ok(None) => std::thread::sleep(Duration::from_millis(20)),
            Err(e) => return Err(e.to_string()),
        }
    }
}

/// The CLI's exit code for an outcome of the manifest.
fn exit_of(expect: &str) -> i32 {
    match expect {
        "plan" => 0,
        "Planning" => 3,
        _ => 2,
    }
}

/// One case through the CLI: `import` first when the case says so, then `plan`. The error is
/// what went wrong, for the report.
fn cli_case(case: &Value, tmp: &Path) -> Result<(), String> {
    let file = case["file"].as_str().ok_or("no file")?;
    let want = case["expect"].as_str().ok_or("no expect")?;
    let msg = case["message"].as_str().unwrap_or("");
    let mut field = corpus().join(file);
    if case["import"].as_bool() == Some(true) {
        let out = tmp.join("imported.geojson");
        let _ = std::fs::remove_file(&out);
        let mut c = cli();
        c.arg("import").arg(&field).arg("-o").arg(&out);
        let o = run_bounded(c)?;
        let err = String::from_utf8_lossy(&o.stderr);
        if want == "Import" {
            if o.status.code() != Some(2) || !err.contains(msg) {
                return Err(format!("import: exit {:?}, expected 2 with {msg:?}: {err}", o.status.code()));
            }
            if out.exists() {
                return Err("import failed but left its output file".into());
            }
            return Ok(());
        }
        if !o.status.success() {
            // The CLI's import checks the field with the core's parser: an invalid field stops here.
            if want == "InvalidField" && o.status.code() == Some(2) && err.contains(msg) && !out.exists() {
                return Ok(());
            }
            return Err(format!("import: exit {:?}: {err}", o.status.code()));
        }
        field = out;
    }
    let out = tmp.join("plan.geojson");
    let _ = std::fs::remove_file(&out);
    let mut c = cli();
    c.arg("plan").arg(&field).arg("-o").arg(&out).arg("--json");
    if let Some(opts) = case["options"].as_object() {
        for (k, v) in opts {
            // One argument `--k=v`, so that a negative value is not taken for an option.
            c.arg(format!("--{k}={}", v.as_str().unwrap_or("")));
        }
    }
    let o = run_bounded(c)?;
    let err = String::from_utf8_lossy(&o.stderr);
    if o.status.code() != Some(exit_of(want)) {
        return Err(format!("plan: exit {:?}, expected {} ({want}): {err}", o.status.code(), exit_of(want)));
    }
    if err.contains("panicked") {
        return Err(format!("plan: a panic: {err}"));
    }
    if want == "plan" {
        let text = std::fs::read_to_string(&out).map_err(|e| format!("plan: no output: {e}"))?;
        let v: Value = serde_json::from_str(&text).map_err(|e| format!("plan: output is not JSON: {e}"))?;
        if v["type"] != "FeatureCollection" {
            return Err("plan: output is not a FeatureCollection".into());
        }
        let summary: Value = serde_json::from_slice(&o.stdout).map_err(|e| format!("plan --json: {e}"))?;
        if summary["coverage_pct"].as_f64().is_none() {
            return Err("plan --json: no coverage_pct".into());
        }
    } else {
        // The message names the problem (NotUtf8: the CLI's own wording).
        let msg = if want == "NotUtf8" { "not UTF-8" } else { msg };
        if !err.contains(msg) || !err.starts_with("agri-cli: error: ") || err.trim_end().lines().count() != 1 {
            return Err(format!("plan: expected one error line containing {msg:?}, got: {err}"));
        }
        if out.exists() {
            return Err("plan failed but left its output file".into());
        }
    }
    Ok(())
}

#[test]
fn every_bad_input_gets_its_exit_code_and_message_from_the_cli() {
    let text = std::fs::read_to_string(corpus().join("expected.json")).unwrap();
    let cases: Value = serde_json::from_str(&text).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let mut failures = Vec::new();
    let cases = cases["cases"].as_array().unwrap();
    assert!(cases.len() >= 40);
    for case in cases {
        if let Err(e) = cli_case(case, tmp.path()) {
            failures.push(format!(
                "{} {}: {e}",
                case["file"],
                case.get("options").map(|o| o.to_string()).unwrap_or_default()
            ));
        }
    }
    assert!(failures.is_empty(), "{} cases failed:\n{}", failures.len(), failures.join("\n"));
}

#[test]
fn a_failed_run_leaves_an_existing_output_as_it_was() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("plan.geojson");
    std::fs::write(&out, "previous plan").unwrap();
    for (file, extra) in [("truncated.geojson", vec![]), ("rect_local.geojson", vec!["--width", "NaN"])] {
        let o = cli().arg("plan").arg(corpus().join(file)).arg("-o").arg(&out).args(&extra).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{file}");
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "previous plan", "{file}");
    }
    // No temporary file is left beside it either.
    let names: Vec<String> =
        std::fs::read_dir(tmp.path()).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().to_string()).collect();
    assert_eq!(names, vec!["plan.geojson".to_string()]);
}

/// Runs the CLI with `args` and gives the bytes of each file of `outs` (relative to `dir`).
fn outputs(dir: &Path, args: &[&str], outs: &[&str]) -> Vec<Vec<u8>> {
    let o = cli().current_dir(dir).args(args).output().unwrap();
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    outs.iter().map(|f| std::fs::read(dir.join(f)).unwrap_or_else(|e| panic!("{f}: {e}"))).collect()
}

#[test]
fn the_same_input_gives_byte_identical_plan_export_and_render() {
    let field = root().join("fields/fiboa_at_withhole_4p0ha.geojson");
    let field = field.to_str().unwrap();
    let mut runs = Vec::new();
    for _ in 0..2 {
        let tmp = tempfile::tempdir().unwrap();
        let d = tmp.path();
        let mut files = outputs(
            d,
            &["plan", field, "-o", "p.geojson", "--home", "15.04883911,48.26900216", "--turn-radius", "3"],
            &["p.geojson"],
        );
        for ext in ["plan", "waypoints", "kml", "csv"] {
            let out = format!("m.{ext}");
            // The generic autopilot's budget holds this mission whole (ArduPilot's would refuse
            // its 3,000 items: the Dubins turns are kept point by point).
            files.extend(outputs(
                d,
                &["export", "p.geojson", "-o", &out, "--field", field, "--autopilot", "generic"],
                &[&out],
            ));
        }
        for ext in ["svg", "png"] {
            let out = format!("r.{ext}");
            files.extend(outputs(d, &["render", field, "p.geojson", "-o", &out], &[&out]));
        }
        // plan --mission and --render in one run give the same bytes as the separate commands.
        files.extend(outputs(
            d,
            &[
                "plan",
                field,
                "-o",
                "q.geojson",
                "--home",
                "15.04883911,48.26900216",
                "--turn-radius",
                "3",
                "--mission",
                "q.plan",
                "--autopilot",
                "generic",
                "--render",
                "q.svg",
            ],
            &["q.geojson", "q.plan", "q.svg"],
        ));
        runs.push(files);
    }
    assert_eq!(runs[0].len(), runs[1].len());
    for (i, (a, b)) in runs[0].iter().zip(&runs[1]).enumerate() {
        assert!(!a.is_empty(), "output {i} is empty");
        assert!(a == b, "output {i} differs between two runs");
    }
    // The plan written with --mission is the plan written alone.
    assert!(runs[0][0] == runs[0][7], "plan -o differs with --mission/--render");
}

/// True when `bytes` is a whole output of `name`: the plan and the mission parse as JSON, the
/// PNG ends with its IEND chunk.
fn whole(name: &str, bytes: &[u8]) -> bool {
    if name.ends_with(".png") {
        bytes.starts_with(b"\x89PNG\r\n\x1a\n") && bytes.ends_with(&[0x49, 0x45, 0x4e, 0x44, 0xae, 0x42, 0x60, 0x82])
    } else {
        serde_json::from_slice::<Value>(bytes).is_ok()
    }
}

/// A run interrupted at any moment (SIGINT or SIGTERM) leaves each output whole or absent, and
/// no temporary file; it exits with 130 (or dies of the signal when that comes before the
/// handler is installed).
#[cfg(unix)]
#[test]
fn an_interrupted_run_leaves_whole_outputs_or_none() {
    let field = root().join("fields/fiboa_ec_lv_maxholes_25p5ha.geojson");
    let outs = ["p.geojson", "p.plan", "p.png"];
    let mut interrupted = 0;
    for (i, ms) in [0u64, 10, 30, 80, 150, 300, 600, 1200].into_iter().enumerate() {
        let tmp = tempfile::tempdir().unwrap();
        let child = cli()
            .current_dir(tmp.path())
            .arg("plan")
            .arg(&field)
            .args(["-o", outs[0], "--mission", outs[1], "--render", outs[2]])
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(ms));
        let sig = if i % 2 == 0 { libc::SIGINT } else { libc::SIGTERM };
        // SAFETY: kill(2) on our own child's pid, which has not been waited for yet.
        unsafe { libc::kill(child.id() as libc::pid_t, sig) };
        let o = child.wait_with_output().unwrap();
        let code = o.status.code();
        assert!(
            matches!(code, Some(0) | Some(130) | None),
            "after {ms} ms: exit {code:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        if code != Some(0) {
            interrupted += 1;
        }
        let mut names: Vec<String> = std::fs::read_dir(tmp.path())
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
            .collect();
        names.sort();
        for n in &names {
            assert!(outs.contains(&n.as_str()), "after {ms} ms: a stray file {n}");
            assert!(whole(n, &std::fs::read(tmp.path().join(n)).unwrap()), "after {ms} ms: {n} is not whole");
        }
        if code == Some(0) {
            assert_eq!(names.len(), outs.len(), "a finished run wrote every output");
        }
    }
    assert!(interrupted > 0, "no run was interrupted");
}
