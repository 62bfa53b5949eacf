//! The front ends agree: the C API (`agri-capi`, through its safe layer) gives the bytes
//! `agri-cli plan -o` and `agri-cli export` write for the same field and options, and the time
//! budget is the CLI's `--time-budget-s`, exit 3 naming the stage.

use std::path::{Path, PathBuf};
use std::process::Command;

fn fields() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fields")
}

#[test]
fn the_c_api_plans_and_exports_the_clis_bytes() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&str, &[&str], &str); 3] = [
        ("fiboa_at_withhole_4p0ha", &["--width", "5"], r#"{"width": 5}"#),
        ("fiboa_de_sh_maxholes_0p9ha", &["--width", "4", "--vehicles", "2"], r#"{"width": 4, "vehicles": 2}"#),
        (
            "fiboa_at_withhole_4p0ha",
            &["--tank-l", "10", "--refill", "edge", "--headland", "2"],
            r#"{"tank_l": 10, "refill": "edge", "headland": 2}"#,
        ),
    ];
    for (name, flags, json) in cases {
        let field = fields().join(format!("{name}.geojson"));
        let out = dir.path().join("plan.geojson");
        let o = Command::new(env!("CARGO_BIN_EXE_agri-cli"))
            .arg("plan")
            .arg(&field)
            .arg("-o")
            .arg(&out)
            .args(flags)
            .output()
            .unwrap();
        assert!(o.status.success(), "{name} {flags:?}: {}", String::from_utf8_lossy(&o.stderr));
        let cli = std::fs::read_to_string(&out).unwrap();
        let text = std::fs::read_to_string(&field).unwrap();
        let c = agri_capi::api::plan(&text, Some(json), &agri_core::Control::default()).unwrap();
        assert!(c == cli, "{name} {flags:?}: the C API's plan differs from the CLI's");
        let mission = dir.path().join("m.waypoints");
        let o = Command::new(env!("CARGO_BIN_EXE_agri-cli"))
            .arg("export")
            .arg(&out)
            .arg("-o")
            .arg(&mission)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let files = agri_capi::api::export(&c, "wpl", None).unwrap();
        // One file, or one per aircraft and sortie named NAME_v0.EXT, NAME_s0.EXT, ...
        let mut written: Vec<PathBuf> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "waypoints"))
            .collect();
        written.sort_by_key(|p| {
            let s = p.file_stem().unwrap().to_string_lossy().to_string();
            let num = |tag: &str| {
                s.split(tag).nth(1).and_then(|t| t.split('_').next()).and_then(|d| d.parse::<u32>().ok()).unwrap_or(0)
            };
            (num("_v"), num("_s"))
        });
        assert_eq!(files.len(), written.len(), "{name}: {written:?}");
        for (f, p) in files.iter().zip(&written) {
            assert_eq!(*f, std::fs::read_to_string(p).unwrap(), "{name}: {}", p.display());
            std::fs::remove_file(p).unwrap();
        }
    }
}

#[test]
fn a_time_budget_too_short_is_exit_3_naming_the_stage_and_a_bad_one_exit_2() {
    let field = fields().join("isoxml_net_edgecase_novosibirsk_662ha_ru.geojson");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("p.geojson");
    let run = |budget: &str| {
        Command::new(env!("CARGO_BIN_EXE_agri-cli"))
            .arg("plan")
            .arg(&field)
            .arg("-o")
            .arg(&out)
            .args(["--time-budget-s", budget])
            .output()
            .unwrap()
    };
    let o = run("0.001");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(err.starts_with("agri-cli: error: time budget of 0.001 s exceeded at stage "), "{err}");
    assert!(!out.exists());
    let o = run("0");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("invalid option --time-budget-s: must be a positive number of seconds"), "{err}");
    let o = run("600");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}
