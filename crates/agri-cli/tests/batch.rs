//! `agri-cli batch` end to end: a folder with good and broken fields, GeoJSON Lines, the order of
//! the result lines whatever the number of workers, the files written, the exit codes.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn cli() -> Command {
    Command::new(env!("CARGO_BIN_EXE_agri-cli"))
}

fn sample(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fields").join(name)
}

fn stdout_lines(o: &Output) -> Vec<String> {
    String::from_utf8_lossy(&o.stdout).lines().map(str::to_string).collect()
}

/// The number after `key ` in a result line.
fn figure(line: &str, key: &str) -> f64 {
    let at = line.find(key).unwrap_or_else(|| panic!("no {key:?} in {line:?}")) + key.len();
    line[at..].trim_start().split([' ', ',']).next().and_then(|s| s.parse().ok()).unwrap_or_else(|| panic!("{line:?}"))
}

/// A local-metres field document.
fn local(coords: &str) -> String {
    format!(
        r#"{{"type":"Feature","properties":{{"crs":"local"}},"geometry":{{"type":"Polygon","coordinates":[{coords}]}}}}"#
    )
}

/// The folder: good fields between broken ones, plus files that are not fields.
fn folder(dir: &Path) {
    std::fs::copy(sample("fiboa_nl_near_0p2ha.geojson"), dir.join("a_good_nl.geojson")).unwrap();
    std::fs::write(dir.join("b_not_json.geojson"), "{ this is not json").unwrap();
    std::fs::write(dir.join("c_bowtie.geojson"), local("[[0,0],[100,100],[100,0],[0,100],[0,0]]")).unwrap();
    std::fs::copy(sample("isoxml_js_arezzo_it.geojson"), dir.join("d_good_arezzo.geojson")).unwrap();
    std::fs::write(dir.join("e_narrow.geojson"), local("[[0,0],[100,0],[100,2],[0,2],[0,0]]")).unwrap();
    std::fs::write(dir.join("f_empty.geojson"), "").unwrap();
    std::fs::write(dir.join("g_binary.geojson"), [0xffu8, 0xfe, 0x00, 0x80]).unwrap();
    // An outer ring of more than the --max-vertices 30 the test passes (the good fields have fewer).
    std::fs::copy(sample("fiboa_at_withhole_4p0ha.geojson"), dir.join("h_many_vertices.geojson")).unwrap();
    std::fs::copy(sample("isoxml_net_kiel_pfd22_de.geojson"), dir.join("i_good_kiel.geojson")).unwrap();
    // Not fields: a plan from an earlier run and a note.
    std::fs::write(dir.join("old.plan.geojson"), "not read").unwrap();
    std::fs::write(dir.join("notes.txt"), "not read").unwrap();
}

#[test]
fn folder_with_broken_fields_gets_a_line_per_field_and_plans_the_good_ones() {
    let tmp = tempfile::tempdir().unwrap();
    let (dir, out) = (tmp.path().join("in"), tmp.path().join("out"));
    std::fs::create_dir(&dir).unwrap();
    folder(&dir);
    let o =
        cli().arg("batch").arg(&dir).arg("-o").arg(&out).args(["--max-vertices", "30", "-j", "2"]).output().unwrap();
    // The worst failure is bad input.
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    // No progress bar and no panic message when standard error is not a terminal.
    assert_eq!(String::from_utf8_lossy(&o.stderr), "");
    let lines = stdout_lines(&o);
    assert_eq!(lines.len(), 10, "{lines:#?}");
    let expect: [(&str, &str, &[&str]); 9] = [
        ("ok", "a_good_nl.geojson", &["ha,", "swaths", "coverage", "path", "planned in"]),
        ("error", "b_not_json.geojson", &["invalid field: not JSON", "line 1", "(exit 2)"]),
        ("error", "c_bowtie.geojson", &["invalid field: self-intersecting ring", "exterior ring", "(exit 2)"]),
        ("ok", "d_good_arezzo.geojson", &["coverage"]),
        ("error", "e_narrow.geojson", &["--width", "no strip fits", "(exit 2)"]),
        ("error", "f_empty.geojson", &["invalid field: not JSON", "(exit 2)"]),
        ("error", "g_binary.geojson", &["not UTF-8", "g_binary.geojson", "(exit 2)"]),
        (
            "error",
            "h_many_vertices.geojson",
            &["limit exceeded", "more than the limit of 30", "--max-vertices", "(exit 2)"],
        ),
        ("ok", "i_good_kiel.geojson", &["coverage"]),
    ];
    for (line, (status, name, parts)) in lines.iter().zip(expect) {
        assert!(line.starts_with(&format!("{status} {name}: ")), "{line:?}");
        for p in parts {
            assert!(line.contains(p), "{p:?} missing in {line:?}");
        }
        if status == "ok" {
            assert!(figure(line, "coverage") >= 98.0, "{line:?}");
            assert!(figure(line, "path") > 0.0 && figure(line, "planned in") > 0.0, "{line:?}");
            assert!(!line.contains('\n') && !line.contains("error"), "{line:?}");
        } else {
            assert_eq!(line.matches("(exit ").count(), 1, "{line:?}");
        }
    }
    let summary = &lines[9];
    assert!(summary.starts_with("summary: 9 fields, 3 ok, 6 failed, in "), "{summary}");
    assert!(summary.contains("fields/s on 2 threads"), "{summary}");

    // One plan per good field and the results file; no temporary file left behind.
    let mut written: Vec<String> =
        std::fs::read_dir(&out).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    written.sort();
    assert_eq!(
        written,
        ["a_good_nl.plan.geojson", "batch.json", "d_good_arezzo.plan.geojson", "i_good_kiel.plan.geojson"]
    );
    for f in ["a_good_nl", "d_good_arezzo", "i_good_kiel"] {
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join(format!("{f}.plan.geojson"))).unwrap()).unwrap();
        assert_eq!(v["type"], "FeatureCollection", "{f}");
        let features = v["features"].as_array().unwrap();
        assert!(features.iter().any(|x| x["properties"]["kind"] == "spray"), "{f}: no spray line");
    }
    let results: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("batch.json")).unwrap()).unwrap();
    assert_eq!(results["n_fields"], 9);
    assert_eq!(results["n_ok"], 3);
    assert_eq!(results["n_failed"], 6);
    let fields = results["fields"].as_array().unwrap();
    for (r, (status, name, _)) in fields.iter().zip(expect) {
        assert_eq!(r["field"], name);
        assert_eq!(r["ok"], status == "ok", "{name}");
        if status == "ok" {
            assert!(r["summary"]["coverage_pct"].as_f64().unwrap() >= 98.0, "{name}");
            assert_eq!(r["output"], format!("{}.plan.geojson", name.trim_end_matches(".geojson")));
        } else {
            assert_eq!(r["exit_code"], 2, "{name}");
            assert!(!r["error"].as_str().unwrap().is_empty(), "{name}");
        }
    }
}

#[test]
fn geojson_lines_are_fields_named_by_line() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let compact = |name: &str| {
        let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(sample(name)).unwrap()).unwrap();
        serde_json::to_string(&v).unwrap()
    };
    let text = format!(
        "{}\n\n{{\"type\":\"Feature\"\n{}\n",
        compact("isoxml_js_arezzo_it.geojson"),
        compact("fiboa_nl_near_0p2ha.geojson")
    );
    let file = tmp.path().join("season.geojsonl");
    std::fs::write(&file, text).unwrap();
    let o = cli().arg("batch").arg(&file).arg("-o").arg(&out).arg("--no-check").output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    let lines = stdout_lines(&o);
    assert_eq!(lines.len(), 4, "{lines:#?}");
    assert!(lines[0].starts_with("ok season.geojsonl:1: "), "{}", lines[0]);
    // --no-check: no coverage figure.
    assert!(!lines[0].contains("coverage"), "{}", lines[0]);
    assert!(lines[1].starts_with("error season.geojsonl:3: line 3: "), "{}", lines[1]);
    assert!(lines[1].ends_with("(exit 2)"), "{}", lines[1]);
    assert!(lines[2].starts_with("ok season.geojsonl:4: "), "{}", lines[2]);
    assert!(lines[3].starts_with("summary: 3 fields, 2 ok, 1 failed"), "{}", lines[3]);
    assert!(out.join("season-0001.plan.geojson").is_file());
    assert!(out.join("season-0004.plan.geojson").is_file());
    assert!(!out.join("season-0003.plan.geojson").exists());
}

#[test]
fn all_good_exits_zero_and_lines_do_not_depend_on_the_workers() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("in");
    std::fs::create_dir(&dir).unwrap();
    for f in [
        "isoxml_js_arezzo_it",
        "isoxml_js_concordia_it",
        "isoxml_net_kiel_pfd22_de",
        "isoxml_py_bh_feld_2023_at",
        "fiboa_nl_near_0p2ha",
    ] {
        std::fs::copy(sample(&format!("{f}.geojson")), dir.join(format!("{f}.geojson"))).unwrap();
    }
    // Timing figures aside, the lines are the same with one worker and with four.
    let strip = |o: &Output| -> Vec<String> {
        stdout_lines(o)
            .iter()
            .filter(|l| !l.starts_with("summary: "))
            .map(|l| l.split(", planned in").next().unwrap_or("").to_string())
            .collect()
    };
    let mut runs = Vec::new();
    for j in ["1", "4"] {
        let out = tmp.path().join(format!("out{j}"));
        let o = cli().arg("batch").arg(&dir).arg("-o").arg(&out).args(["-j", j]).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let last = stdout_lines(&o).pop().unwrap();
        assert!(last.starts_with("summary: 5 fields, 5 ok, 0 failed"), "{last}");
        let threads = if j == "1" { "on 1 thread)".to_string() } else { format!("on {j} threads)") };
        assert!(last.contains(&threads), "{last}");
        runs.push(strip(&o));
        // Same plans either way.
        for f in ["isoxml_js_arezzo_it", "fiboa_nl_near_0p2ha"] {
            runs.push(vec![std::fs::read_to_string(out.join(format!("{f}.plan.geojson"))).unwrap()]);
        }
    }
    assert_eq!(runs[0].len(), 5);
    assert!(runs[0].iter().all(|l| l.starts_with("ok ")), "{:#?}", runs[0]);
    assert_eq!(runs[0..3], runs[3..6]);
}

#[test]
fn bad_input_or_option_stops_before_any_field() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let o = cli().arg("batch").arg(tmp.path().join("missing")).arg("-o").arg(&out).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no such folder or file"));
    assert!(o.stdout.is_empty());
    // An empty folder.
    let empty = tmp.path().join("empty");
    std::fs::create_dir(&empty).unwrap();
    let o = cli().arg("batch").arg(&empty).arg("-o").arg(&out).output().unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no field files"));
    // A bad option fails the whole batch, before anything is written.
    let o = cli()
        .arg("batch")
        .arg(sample("isoxml_js_arezzo_it.geojson"))
        .arg("-o")
        .arg(&out)
        .arg("--width=-1")
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--width"));
    assert!(!out.exists());
}

/// `batch` takes the fleet and sortie options of `plan` (one option set for both commands): each
/// plan written is the one `plan` writes with the same options, byte for byte.
#[test]
fn fleet_and_sortie_options_give_the_plans_plan_gives() {
    let dir = tempfile::tempdir().unwrap();
    let fields = dir.path().join("fields");
    std::fs::create_dir(&fields).unwrap();
    for f in ["isoxml_js_arezzo_it.geojson", "fiboa_at_withhole_4p0ha.geojson"] {
        std::fs::copy(sample(f), fields.join(f)).unwrap();
    }
    let opts = ["--vehicles", "2", "--tank-l", "20", "--endurance-min", "12", "--separation", "12"];
    let out = dir.path().join("out");
    let o = cli().arg("batch").arg(&fields).arg("-o").arg(&out).args(opts).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in ["isoxml_js_arezzo_it", "fiboa_at_withhole_4p0ha"] {
        let single = dir.path().join(format!("{f}.single.geojson"));
        let p = cli()
            .arg("plan")
            .arg(fields.join(format!("{f}.geojson")))
            .arg("-o")
            .arg(&single)
            .args(opts)
            .output()
            .unwrap();
        assert!(p.status.success(), "{}", String::from_utf8_lossy(&p.stderr));
        let batch = std::fs::read(out.join(format!("{f}.plan.geojson"))).unwrap();
        assert!(batch == std::fs::read(&single).unwrap(), "{f}: batch and plan differ");
        let doc: serde_json::Value = serde_json::from_slice(&batch).unwrap();
        let feats = doc["features"].as_array().unwrap();
        assert!(feats.iter().any(|x| x["properties"]["vehicle"] == 1), "{f}: a second aircraft flies");
        assert!(
            feats.iter().any(|x| x["properties"]["sortie"].as_u64().is_some_and(|k| k > 0)),
            "{f}: several sorties"
        );
    }
}

/// GeoJSON Lines are read one line at a time: a line that is not UTF-8 text is that line's
/// error, the lines after it are planned; `--no-sync` writes the same plans, and batch.json
/// holds every line's result, the totals after them.
#[test]
fn a_line_not_text_is_its_own_error_and_no_sync_writes_the_same_plans() {
    let tmp = tempfile::tempdir().unwrap();
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(sample("fiboa_nl_near_0p2ha.geojson")).unwrap()).unwrap();
    let good = serde_json::to_string(&v).unwrap();
    let mut bytes = format!("{good}\r\n").into_bytes();
    bytes.extend_from_slice(&[0xff, 0xfe, b'{', b'\n']);
    bytes.extend_from_slice(format!("\n{good}\n").as_bytes());
    let file = tmp.path().join("lines.ndjson");
    std::fs::write(&file, bytes).unwrap();
    let mut plans = Vec::new();
    for extra in [&[][..], &["--no-sync"][..]] {
        let out = tmp.path().join(format!("out{}", plans.len()));
        let o = cli().arg("batch").arg(&file).arg("-o").arg(&out).args(["-j", "2"]).args(extra).output().unwrap();
        assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
        let lines = stdout_lines(&o);
        assert_eq!(lines.len(), 4, "{lines:#?}");
        assert!(lines[0].starts_with("ok lines.ndjson:1: "), "{}", lines[0]);
        assert!(lines[1].starts_with("error lines.ndjson:2: line 2: "), "{}", lines[1]);
        assert!(lines[1].contains("not UTF-8") && lines[1].ends_with("(exit 2)"), "{}", lines[1]);
        assert!(lines[2].starts_with("ok lines.ndjson:4: "), "{}", lines[2]);
        assert!(lines[3].starts_with("summary: 3 fields, 2 ok, 1 failed"), "{}", lines[3]);
        let results: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("batch.json")).unwrap()).unwrap();
        let fields: Vec<&str> =
            results["fields"].as_array().unwrap().iter().map(|r| r["field"].as_str().unwrap()).collect();
        assert_eq!(fields, ["lines.ndjson:1", "lines.ndjson:2", "lines.ndjson:4"]);
        assert_eq!((results["n_fields"].as_u64(), results["n_ok"].as_u64()), (Some(3), Some(2)));
        plans.push([1, 4].map(|n| std::fs::read(out.join(format!("lines-{n:04}.plan.geojson"))).unwrap()));
    }
    assert!(plans[0] == plans[1], "--no-sync changed the plans");
    assert!(plans[0][0] == plans[0][1], "the same field on two lines gave two plans");
}
