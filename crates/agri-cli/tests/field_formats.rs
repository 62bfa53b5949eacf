//! `plan` and `batch` read every field format `import` takes, detected from the content (issue
//! 19): every raw sample in `fields/raw/` is planned or refused with exit 2 and a reason; a
//! file of several fields is refused with the list unless `--partfield` chooses one. A hole
//! that crosses its exterior ring (GeoJSON, or an ISOXML interior ring) is kept, and a warning
//! naming it goes to standard error and into the summary's `warnings`. Options are checked
//! before any file is read.

use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn cli() -> Command {
    Command::new(env!("CARGO_BIN_EXE_agri-cli"))
}

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// `plan FILE --json -o OUT` with `extra` options.
fn plan(file: &Path, out: &Path, extra: &[&str]) -> Output {
    cli().arg("plan").arg(file).arg("-o").arg(out).arg("--json").args(["--width", "10"]).args(extra).output().unwrap()
}

#[test]
fn every_raw_sample_is_planned_or_refused_with_a_reason() {
    let tmp = tempfile::tempdir().unwrap();
    let mut samples: Vec<PathBuf> = std::fs::read_dir(root().join("fields/raw"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| !p.ends_with("SOURCES.md"))
        .collect();
    samples.sort();
    assert!(samples.len() >= 15, "{samples:?}");
    let (mut planned, mut refused) = (0, 0);
    for s in &samples {
        let out = tmp.path().join("plan.geojson");
        let _ = std::fs::remove_file(&out);
        let o = plan(s, &out, &[]);
        let err = stderr(&o);
        assert!(!err.contains("panicked"), "{}: {err}", s.display());
        match o.status.code() {
            Some(0) => {
                let summary: Value = serde_json::from_slice(&o.stdout).unwrap();
                assert!(summary["coverage_pct"].as_f64().unwrap() > 50.0, "{}: {summary}", s.display());
                let doc: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
                assert_eq!(doc["type"], "FeatureCollection");
                planned += 1;
            }
            Some(2) => {
                // One error line that says what is wrong (a reading error names the file too),
                // no output file.
                let line = err.lines().find(|l| l.starts_with("agri-cli: error: ")).unwrap_or_else(|| panic!("{err}"));
                let name = s.file_name().unwrap().to_string_lossy();
                assert!(line.contains(name.as_ref()) || line.contains("invalid option"), "{line}");
                assert!(line.len() > 60, "{line}");
                assert!(!out.exists(), "{}: refused but wrote a plan", s.display());
                refused += 1;
            }
            other => panic!("{}: exit {other:?}: {err}", s.display()),
        }
    }
    // The single-field exports plan straight away (6 of 17 at the time of writing); the files
    // of several fields are refused with their list, waiting for --partfield.
    assert!(planned >= 5 && refused >= 5, "{planned} planned, {refused} refused");
}

#[test]
fn a_file_of_several_fields_is_refused_with_the_list_and_planned_with_partfield() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("plan.geojson");
    let file = root().join("fields/raw/isoxml-js__test1__TASKDATA.XML");
    let o = plan(&file, &out, &[]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--partfield") && err.contains("Test Field 1"), "{err}");
    assert!(!out.exists());
    let o = plan(&file, &out, &["--partfield", "Test Field 1"]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    assert!(out.exists());
    // A GeoJSON file holds one field: --partfield there is a mistake.
    let o = plan(&root().join("fields/fiboa_at_withhole_4p0ha.geojson"), &out, &["--partfield", "1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--partfield"), "{}", stderr(&o));
}

#[test]
fn a_folder_of_farm_files_is_planned_by_batch() {
    let tmp = tempfile::tempdir().unwrap();
    let (dir, outdir) = (tmp.path().join("in"), tmp.path().join("out"));
    std::fs::create_dir(&dir).unwrap();
    let raw = root().join("fields/raw");
    std::fs::copy(raw.join("isoxml-py__v4_cnh_export__TASKDATA.XML"), dir.join("a_cnh_TASKDATA.XML")).unwrap();
    std::fs::copy(raw.join("isoxml-js__test1__TASKDATA.XML"), dir.join("b_two_fields_TASKDATA.XML")).unwrap();
    std::fs::copy(root().join("tests/bad_inputs/kml_ok.kml"), dir.join("c_field.kml")).unwrap();
    std::fs::write(dir.join("notes.txt"), "not read").unwrap();
    let o = cli().arg("batch").arg(&dir).arg("-o").arg(&outdir).args(["--width", "10"]).output().unwrap();
    let lines: Vec<String> = String::from_utf8_lossy(&o.stdout).lines().map(str::to_string).collect();
    assert_eq!(lines.len(), 4, "{lines:#?}");
    assert!(lines[0].starts_with("ok a_cnh_TASKDATA.XML: "), "{}", lines[0]);
    assert!(
        lines[1].starts_with("error b_two_fields_TASKDATA.XML: ") && lines[1].contains("--partfield"),
        "{}",
        lines[1]
    );
    assert!(lines[1].ends_with("(exit 2)"), "{}", lines[1]);
    assert!(lines[2].starts_with("ok c_field.kml: "), "{}", lines[2]);
    assert_eq!(o.status.code(), Some(2));
    assert!(outdir.join("a_cnh_TASKDATA.plan.geojson").exists() && outdir.join("c_field.plan.geojson").exists());
}

/// Issue 19: a GeoJSON hole that crosses the outer ring was planned silently. Its part inside
/// the field is still excluded, and now a warning names the ring and where it crosses.
#[test]
fn a_hole_crossing_the_boundary_is_planned_with_a_warning() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("plan.geojson");
    let file = root().join("tests/bad_inputs/hole_crossing_boundary.geojson");
    let o = plan(&file, &out, &[]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    let warning = err.lines().find(|l| l.starts_with("agri-cli: warning: ")).unwrap_or_else(|| panic!("{err}"));
    assert!(
        warning.contains("interior ring 1") && warning.contains("crosses") && warning.contains("x 100.000"),
        "{warning}"
    );
    assert!(warning.contains("400.0 m²"), "the hole's 20 × 20 m outside the field: {warning}");
    let summary: Value = serde_json::from_slice(&o.stdout).unwrap();
    let warnings = summary["warnings"].as_array().unwrap();
    assert_eq!(warnings.len(), 1);
    assert!(warning.ends_with(warnings[0].as_str().unwrap()), "{warning} vs {warnings:?}");
    // The hole's 400 m² inside the field are not sprayable: 6000 - 400.
    assert!((summary["sprayable_area_m2"].as_f64().unwrap() - 5600.0).abs() < 1.0, "{summary}");
    let doc: Value = serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(doc["properties"]["summary"]["warnings"], summary["warnings"]);
    // A field without such a hole has no warnings.
    let o = plan(&root().join("tests/bad_inputs/hole_ok.geojson"), &out, &[]);
    let summary: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(summary.get("warnings").is_none(), "{summary}");
    assert!(!stderr(&o).contains("warning"), "{}", stderr(&o));
}

/// Issue 19: the ISOXML import dropped an interior ring crossing the boundary (isoxml-js PFD9),
/// so about 201 m² the farm file excludes would have been sprayed. `plan` keeps it and warns.
#[test]
fn an_isoxml_ring_crossing_the_boundary_is_kept_and_warned_of() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("plan.geojson");
    let file = root().join("fields/raw/isoxml-js__2021-04-09T15_33_26_taskdata.zip");
    let o = plan(&file, &out, &["--partfield", "PFD9"]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(0), "{err}");
    assert!(err.contains("agri-cli: warning: ") && err.contains("interior ring") && err.contains("lon "), "{err}");
    let summary: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(summary["warnings"].as_array().map(Vec::len), Some(1), "{summary}");
}

/// Issue 19: `--div 0` passed the early option check and was refused only after the field was
/// read. Every option is checked first: a missing file is not even opened.
#[test]
fn a_bad_option_is_refused_before_the_field_is_read() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("x.geojson");
    let o = cli().arg("plan").args(["--speed", "0", "no-such-file.geojson", "-o"]).arg(&out).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--speed") && !stderr(&o).contains("no-such-file"), "{}", stderr(&o));
    // Mission options too.
    let mission = tmp.path().join("m.plan");
    let o = cli()
        .arg("plan")
        .args(["no-such-file.geojson", "-o"])
        .arg(&out)
        .arg("--mission")
        .arg(&mission)
        .args(["--sprayer", "servo", "--pwm-on", "1500", "--pwm-off", "1500"])
        .output()
        .unwrap();
    assert!(stderr(&o).contains("--pwm-on") && !stderr(&o).contains("no-such-file"), "{}", stderr(&o));
    // The case: `--div 0` is checked by `PlanConfig::validate` (the lead's change in
    // plan.rs), so this part passes once that is merged.
    let o = cli().arg("plan").args(["--div", "0", "no-such-file.geojson", "-o"]).arg(&out).output().unwrap();
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("--div") && !err.contains("no-such-file"), "{err}");
}
