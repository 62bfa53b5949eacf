//! Fields per second of `agri-cli batch` on the public fields (`fields/`) and on [`PARCELS`]
//! generated typical parcels (GeoJSON Lines, `agri_testkit::typical_parcel_geojson`), with the
//! release binary: `cargo bench -p agri-cli --bench batch`.
//!
//! Runs the public fields with 1 worker and with one per core, with and without the checker, and
//! the parcels on two workers with and without the checker and with and without `--no-sync`,
//! each [`RUNS`] times, and prints a Markdown table of the best run (the machine is shared: the
//! best is the least disturbed): its wall time and fields per second, and the CPU time the batch
//! process used (user + system, from `getrusage`), whose fields per CPU-second do not depend on
//! what else the machine runs. Under `cargo test --benches` one run of one configuration.

use std::path::Path;
use std::process::Command;
use std::time::Instant;

/// Runs per configuration.
const RUNS: usize = 3;
/// Generated parcels in the GeoJSON Lines input.
const PARCELS: u64 = 2_000;

/// User + system CPU time of the finished child processes so far, s.
fn children_cpu_s() -> f64 {
    // SAFETY: getrusage writes one rusage through a valid pointer to a zeroed local.
    let mut ru: libc::rusage = unsafe { std::mem::zeroed() };
    if unsafe { libc::getrusage(libc::RUSAGE_CHILDREN, &mut ru) } != 0 {
        return 0.0;
    }
    let tv = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    tv(ru.ru_utime) + tv(ru.ru_stime)
}

fn main() {
    let timed = std::env::args().any(|a| a == "--bench");
    let fields = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fields");
    let cores = std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1);
    let out = std::env::temp_dir().join(format!("agri-batch-bench-{}", std::process::id()));
    let parcels = std::env::temp_dir().join(format!("agri-batch-bench-{}.geojsonl", std::process::id()));
    let lines: Vec<String> = (0..PARCELS).map(|s| agri_testkit::typical_parcel_geojson(s, [5.0, 52.0])).collect();
    std::fs::write(&parcels, lines.join("\n") + "\n").expect("the parcels are written");
    println!("| input | workers | checker | fsync | fields | ok | best wall s | fields/s | CPU s | fields per CPU-s |");
    println!("|---|---|---|---|---|---|---|---|---|---|");
    let mut configs = vec![(1usize, true), (cores, true), (1, false), (cores, false)];
    configs.dedup();
    let mut configs: Vec<(&Path, usize, bool, bool)> =
        configs.into_iter().map(|(j, c)| (fields.as_path(), j, c, true)).collect();
    for (check, sync) in [(true, true), (false, true), (true, false), (false, false)] {
        configs.push((parcels.as_path(), 2, check, sync));
    }
    if !timed {
        configs.truncate(1);
    }
    for (input, jobs, check, sync) in configs {
        let mut best: Option<(f64, f64, String)> = None;
        for run in 0..if timed { RUNS } else { 1 } {
            // A fresh folder each run: files replaced in place cost the file system otherwise.
            let out = out.join(format!("{jobs}-{check}-{sync}-{run}"));
            let mut cmd = Command::new(env!("CARGO_BIN_EXE_agri-cli"));
            cmd.arg("batch").arg(input).arg("-o").arg(&out).args(["-j", &jobs.to_string()]);
            if !check {
                cmd.arg("--no-check");
            }
            if !sync {
                cmd.arg("--no-sync");
            }
            let (t, c) = (Instant::now(), children_cpu_s());
            let o = cmd.output().expect("agri-cli runs");
            let (wall, cpu) = (t.elapsed().as_secs_f64(), children_cpu_s() - c);
            let _ = std::fs::remove_dir_all(&out);
            let text = String::from_utf8_lossy(&o.stdout).into_owned();
            let summary = text.lines().last().unwrap_or("").to_string();
            assert!(summary.starts_with("summary: "), "no summary line: {text}");
            if best.as_ref().is_none_or(|b| wall < b.0) {
                best = Some((wall, cpu, summary));
            }
        }
        let Some((wall, cpu, summary)) = best else { continue };
        // "summary: N fields, K ok, M failed, ..."
        let words: Vec<&str> = summary.split_whitespace().collect();
        let n: f64 = words.get(1).and_then(|w| w.parse().ok()).unwrap_or(0.0);
        let ok = words.get(3).copied().unwrap_or("?");
        let name = if input == fields.as_path() { "public fields" } else { "typical parcels" };
        println!(
            "| {name} | {jobs} | {} | {} | {n} | {ok} | {wall:.2} | {:.0} | {cpu:.2} | {:.0} |",
            if check { "yes" } else { "no (--no-check)" },
            if sync { "each plan" } else { "no (--no-sync)" },
            n / wall,
            if cpu > 0.0 { n / cpu } else { 0.0 }
        );
    }
    let _ = std::fs::remove_dir_all(&out);
    let _ = std::fs::remove_file(&parcels);
}
