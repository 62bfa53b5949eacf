//! The CLI as an operator uses it day after day: aircraft profiles (built-in, a file, the user's
//! folder; overrides; broken ones), pipes from `import` to `plan` to `export` through standard
//! input and output, `--quiet` and `--verbose`, and the generated completions and man page.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_agri-cli"))
}

fn fields() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fields")
}

fn sample() -> PathBuf {
    fields().join("fiboa_at_withhole_4p0ha.geojson")
}

/// Runs agri-cli with `args` and `stdin` as standard input, with no user profile folder.
fn run(args: &[&str], stdin: &[u8], config: &Path) -> Output {
    let mut child = Command::new(bin())
        .args(args)
        .env("XDG_CONFIG_HOME", config)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(stdin).unwrap();
    child.wait_with_output().unwrap()
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// The options of the built-in large multirotor written out, as the profile's file holds them.
const LARGE_TYPED: &[&str] = &[
    "--width",
    "11",
    "--speed",
    "7",
    "--transit-speed",
    "10",
    "--accel",
    "2.5",
    "--turn-radius",
    "0",
    "--clearance",
    "2",
    "--tank-l",
    "40",
    "--rate-l-ha",
    "20",
    "--endurance-min",
    "10",
    "--reserve",
    "0.25",
    "--refill-s",
    "120",
    "--altitude",
    "3.5",
    "--vehicle-type",
    "octo",
    "--sprayer",
    "sprayer",
    "--autopilot",
    "ardupilot",
];

#[test]
fn a_profile_plans_as_its_options_typed_out_and_the_command_line_overrides_it() {
    let dir = tempfile::tempdir().unwrap();
    let f = sample();
    let f = f.to_str().unwrap();
    let (a, b, c) = (dir.path().join("a.geojson"), dir.path().join("b.geojson"), dir.path().join("c.geojson"));
    let (ma, mb) = (dir.path().join("a.plan"), dir.path().join("b.plan"));
    let o = run(
        &["plan", "--aircraft", "large-multirotor", f, "-o", a.to_str().unwrap(), "--mission", ma.to_str().unwrap()],
        b"",
        dir.path(),
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let mut typed = vec!["plan", f, "-o", b.to_str().unwrap(), "--mission", mb.to_str().unwrap()];
    typed.extend_from_slice(LARGE_TYPED);
    let o = run(&typed, b"", dir.path());
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(std::fs::read(&a).unwrap() == std::fs::read(&b).unwrap(), "the profile's plan differs");
    // Missions are one file per sortie here: compare them all.
    let names = |stem: &str| {
        let mut v: Vec<String> = std::fs::read_dir(dir.path())
            .unwrap()
            .filter_map(|e| e.ok()?.file_name().into_string().ok())
            .filter(|n| n.starts_with(stem) && n.ends_with(".plan"))
            .collect();
        v.sort();
        v
    };
    let (fa, fb) = (names("a_s"), names("b_s"));
    assert!(!fa.is_empty() && fa.len() == fb.len(), "{fa:?} {fb:?}");
    for (x, y) in fa.iter().zip(&fb) {
        assert!(
            std::fs::read(dir.path().join(x)).unwrap() == std::fs::read(dir.path().join(y)).unwrap(),
            "{x} differs"
        );
        let doc: serde_json::Value = serde_json::from_slice(&std::fs::read(dir.path().join(x)).unwrap()).unwrap();
        assert_eq!(doc["mission"]["vehicleType"], 14, "octo from the profile");
    }
    // An option on the command line wins over the profile's.
    let o =
        run(&["plan", "--aircraft", "large-multirotor", "--width", "9", f, "-o", c.to_str().unwrap()], b"", dir.path());
    assert!(o.status.success(), "{}", text(&o.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&std::fs::read(&c).unwrap()).unwrap();
    assert_eq!(doc["properties"]["width_m"].as_f64(), Some(9.0));
}

#[test]
fn profiles_from_a_file_and_the_users_folder() {
    let dir = tempfile::tempdir().unwrap();
    let own = dir.path().join("agri").join("aircraft");
    std::fs::create_dir_all(&own).unwrap();
    std::fs::write(own.join("my-quad.toml"), "# my quad\nwidth = 6.0\nheadland = 0\n").unwrap();
    let file = dir.path().join("other.toml");
    std::fs::write(&file, "width = 6.0\nheadland = 0\n").unwrap();
    let f = sample();
    let f = f.to_str().unwrap();
    let mut outs = Vec::new();
    for (i, name) in ["my-quad", file.to_str().unwrap()].iter().enumerate() {
        let out = dir.path().join(format!("{i}.geojson"));
        let o = run(&["plan", "--aircraft", name, f, "-o", out.to_str().unwrap()], b"", dir.path());
        assert!(o.status.success(), "{name}: {}", text(&o.stderr));
        outs.push(std::fs::read(&out).unwrap());
    }
    let typed = dir.path().join("typed.geojson");
    let o = run(&["plan", f, "--width", "6", "--headland", "0", "-o", typed.to_str().unwrap()], b"", dir.path());
    assert!(o.status.success());
    assert!(outs[0] == std::fs::read(&typed).unwrap(), "the user folder's profile plans differently");
    assert!(outs[1] == outs[0], "the file profile plans differently");
    let list = run(&["aircraft", "list"], b"", dir.path());
    let l = text(&list.stdout);
    assert!(l.contains("large-multirotor") && l.contains("helicopter") && l.contains("my-quad"), "{l}");
    let show = run(&["aircraft", "show", "helicopter"], b"", dir.path());
    assert!(show.status.success());
    let t: toml::Table = text(&show.stdout).parse().unwrap();
    assert_eq!(t["width"].as_float(), Some(7.5));
}

#[test]
fn broken_profiles_exit_2_naming_the_key_and_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let f = sample();
    let f = f.to_str().unwrap();
    for (body, needle) in [
        ("wdth = 5\n", "key wdth"),
        ("width = \"wide\"\n", "key width: must be a number"),
        ("sprayer = \"hose\"\n", "key sprayer: must be one of"),
        ("width = \n", "not TOML"),
    ] {
        let p = dir.path().join("broken.toml");
        std::fs::write(&p, body).unwrap();
        let out = dir.path().join("never.geojson");
        let o = run(&["plan", "--aircraft", p.to_str().unwrap(), f, "-o", out.to_str().unwrap()], b"", dir.path());
        let e = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{body}: {e}");
        assert!(e.contains(needle) && e.contains("broken.toml"), "{body}: {e}");
        assert!(!out.exists());
    }
    // A value the option refuses: clap's message, and which flags the profile set.
    std::fs::write(dir.path().join("neg.toml"), "div = -1\n").unwrap();
    let o = run(&["plan", "--aircraft", dir.path().join("neg.toml").to_str().unwrap(), f], b"", dir.path());
    assert_eq!(o.status.code(), Some(2));
    let o = run(&["plan", "--aircraft", "no-such-aircraft", f], b"", dir.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("no such profile"), "{}", text(&o.stderr));
}

#[test]
fn import_plan_export_through_pipes() {
    let dir = tempfile::tempdir().unwrap();
    let kml = fields().join("raw").join("cpp-arena__shili_nongtian.kml");
    let imported = run(&["import", kml.to_str().unwrap(), "--partfield", "1", "-o", "-", "-q"], b"", dir.path());
    assert!(imported.status.success(), "{}", text(&imported.stderr));
    let plan = run(&["plan", "-", "-o", "-", "-q"], &imported.stdout, dir.path());
    assert!(plan.status.success(), "{}", text(&plan.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&plan.stdout).unwrap();
    assert_eq!(doc["type"], "FeatureCollection");
    // The same plan as from the field file.
    let field = dir.path().join("field.geojson");
    std::fs::write(&field, &imported.stdout).unwrap();
    let from_file = run(&["plan", field.to_str().unwrap(), "-q"], b"", dir.path());
    assert!(plan.stdout.trim_ascii_end() == from_file.stdout.trim_ascii_end(), "the plan from stdin differs");
    let mission = run(&["export", "-", "-o", "-", "--format", "qgc", "-q"], &plan.stdout, dir.path());
    assert!(mission.status.success(), "{}", text(&mission.stderr));
    let m: serde_json::Value = serde_json::from_slice(&mission.stdout).unwrap();
    assert_eq!(m["fileType"], "Plan");
    assert!(m["mission"]["items"].as_array().is_some_and(|i| i.len() > 10));
    // `render -o -` writes SVG.
    let svg = run(&["render", field.to_str().unwrap(), "-", "-o", "-"], &plan.stdout, dir.path());
    assert!(svg.status.success(), "{}", text(&svg.stderr));
    assert!(text(&svg.stdout).starts_with("<svg"));
}

#[test]
fn standard_output_twice_and_standard_input_twice_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    let f = sample();
    let f = f.to_str().unwrap();
    let o = run(&["plan", f, "-o", "-", "--json"], b"", dir.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("standard output"), "{}", text(&o.stderr));
    assert!(o.stdout.is_empty());
    let o = run(&["plan", f, "--mission", "-", "--format", "qgc"], b"", dir.path());
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    let o = run(&["check", "-", "-"], b"{}", dir.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("standard input"), "{}", text(&o.stderr));
    // Several missions cannot share standard output.
    let plan = run(&["plan", f, "--vehicles", "2", "-q"], b"", dir.path());
    assert!(plan.status.success());
    let o = run(&["export", "-", "-o", "-", "--format", "qgc"], &plan.stdout, dir.path());
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("2 missions"), "{}", text(&o.stderr));
}

#[test]
fn quiet_prints_nothing_on_success_and_verbose_the_stages() {
    let dir = tempfile::tempdir().unwrap();
    let f = sample();
    let out = dir.path().join("p.geojson");
    let m = dir.path().join("p.plan");
    let args = ["plan", f.to_str().unwrap(), "-o", out.to_str().unwrap(), "--mission", m.to_str().unwrap()];
    let loud = run(&args, b"", dir.path());
    assert!(loud.status.success() && !loud.stderr.is_empty());
    let mut q = args.to_vec();
    q.push("--quiet");
    let quiet = run(&q, b"", dir.path());
    assert!(quiet.status.success());
    assert!(quiet.stdout.is_empty() && quiet.stderr.is_empty(), "{}", text(&quiet.stderr));
    let mut v = args.to_vec();
    v.push("-v");
    let verbose = run(&v, b"", dir.path());
    let e = text(&verbose.stderr);
    assert!(e.contains("read the field") && e.contains("planned:") && e.contains(" ms"), "{e}");
    // Errors still print with --quiet.
    let bad = run(&["plan", "/no/such/field.geojson", "-q"], b"", dir.path());
    assert_eq!(bad.status.code(), Some(2));
    assert!(text(&bad.stderr).contains("error"));
}

#[test]
fn completions_and_the_man_page_are_generated() {
    let dir = tempfile::tempdir().unwrap();
    for (shell, needle) in [("bash", "complete"), ("zsh", "#compdef"), ("fish", "complete -c agri-cli")] {
        let o = run(&["completions", shell], b"", dir.path());
        assert!(o.status.success(), "{shell}");
        let t = text(&o.stdout);
        assert!(t.contains(needle), "{shell}: no {needle:?}");
        assert!(t.contains("aircraft") && t.contains("turn-radius"), "{shell}: the flags");
    }
    let man = run(&["man"], b"", dir.path());
    assert!(man.status.success());
    let t = text(&man.stdout);
    assert!(t.starts_with(".ie") || t.contains(".TH agri-cli"), "{}", &t[..t.len().min(200)]);
    assert!(t.contains(".TH agri-cli 1") && t.contains("plan"));
    // NO_COLOR: the help has no escape codes (and none when not on a terminal anyway).
    let o = Command::new(bin()).args(["plan", "--help"]).env("NO_COLOR", "1").output().unwrap();
    assert!(o.status.success() && !o.stdout.contains(&0x1b));
}
