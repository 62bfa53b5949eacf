//! Time per public field: `plan_path` (width 5 m, default options, direction searched), single
//! threaded, on every field of `fields/` (or of the folder in `AGRI_BENCH_FIELDS`), next to
//! Fields2Cover 2.1's in-process plan time on the same public set (1.6 s median, 0.12 s at best,
//! 22 s at worst: a brute-force search over 360 directions, then route and path).
//!
//! `cargo bench --bench fields` prints one Markdown row per field (median of the runs, ms, as the
//! thread's CPU time, and the wall time's median and least) with the checker's coverage, then the
//! median and slowest field. Each field is planned at least
//! [`MIN_RUNS`] times and for at least [`MIN_TIME`]. Under `cargo test --benches` every field
//! is planned once.

mod common;

use agri_core::field::{parse_field_geojson, ParseOptions};
use agri_core::{plan, plan_path, PlanConfig};
use agri_testkit::{geojson_files, public_fields, stem};
use common::{bench_mode, median, thread_cpu_time, vertex_count};
use std::hint::black_box;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Fewest timed runs per field.
const MIN_RUNS: usize = 7;
/// Least time spent timing one field.
const MIN_TIME: Duration = Duration::from_millis(150);
/// Fields2Cover 2.1 on the public fields, s (from the issue): median, best, worst.
const F2C_S: (f64, f64, f64) = (1.6, 0.12, 22.0);

fn files() -> Vec<PathBuf> {
    match std::env::var_os("AGRI_BENCH_FIELDS") {
        Some(dir) => geojson_files(std::path::Path::new(&dir)),
        None => public_fields(),
    }
}

fn main() {
    let timed = bench_mode();
    let cfg = PlanConfig::new(5.0);
    let mut rows: Vec<(String, f64, f64)> = Vec::new();
    println!("| field | vertices | holes | ha | plan_path CPU ms | wall ms (median) | wall ms (least) | coverage % |");
    println!("|---|---|---|---|---|---|---|---|");
    for f in files() {
        let text = std::fs::read_to_string(&f).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let field = match parse_field_geojson(&text, &ParseOptions::default()) {
            Ok(i) => i.field,
            Err(e) => {
                println!("| {} | | | | invalid: {e} | | | |", stem(&f));
                continue;
            }
        };
        // Once untimed (and checked, for the coverage column), then the timed runs.
        let checked = match plan(&field, &cfg) {
            Ok(p) => p,
            Err(e) => {
                println!("| {} | | | | error: {e} | | | |", stem(&f));
                continue;
            }
        };
        let (mut cpu, mut wall) = (Vec::new(), Vec::new());
        let started = Instant::now();
        while timed && (wall.len() < MIN_RUNS || started.elapsed() < MIN_TIME) {
            let (c, t) = (thread_cpu_time(), Instant::now());
            black_box(plan_path(black_box(&field), &cfg).expect("planned once already"));
            wall.push(t.elapsed().as_secs_f64() * 1e3);
            cpu.push(thread_cpu_time().saturating_sub(c).as_secs_f64() * 1e3);
        }
        if wall.is_empty() {
            wall.push(checked.summary.plan_ms);
            cpu.push(checked.summary.plan_ms);
        }
        let least = wall.iter().copied().fold(f64::INFINITY, f64::min);
        let med = median(&mut cpu);
        println!(
            "| {} | {} | {} | {:.1} | {:.2} | {:.2} | {:.2} | {:.2} |",
            stem(&f),
            vertex_count(&field),
            field.obstacles.len(),
            checked.summary.field_area_m2 / 1e4,
            med,
            median(&mut wall),
            least,
            checked.summary.coverage_pct
        );
        rows.push((stem(&f), med, checked.summary.coverage_pct));
    }
    if rows.is_empty() {
        println!("no field planned");
        return;
    }
    let mut ms: Vec<f64> = rows.iter().map(|r| r.1).collect();
    let med = median(&mut ms);
    let slowest = rows.iter().max_by(|a, b| a.1.total_cmp(&b.1)).expect("non-empty");
    let fastest = rows.iter().min_by(|a, b| a.1.total_cmp(&b.1)).expect("non-empty");
    let mut cov: Vec<f64> = rows.iter().map(|r| r.2).collect();
    let med_cov = median(&mut cov);
    println!();
    println!(
        "{} fields, plan_path single-threaded, width 5 m{}",
        rows.len(),
        if timed { "" } else { " (one untimed-mode run each: cargo test)" }
    );
    println!("| | agri (plan_path, CPU time) | Fields2Cover 2.1 | ratio |");
    println!("|---|---|---|---|");
    println!("| median field | {:.2} ms | {:.2} s | {:.0}× |", med, F2C_S.0, F2C_S.0 * 1e3 / med);
    println!(
        "| fastest field | {:.2} ms ({}) | {:.2} s | {:.0}× |",
        fastest.1,
        fastest.0,
        F2C_S.1,
        F2C_S.1 * 1e3 / fastest.1
    );
    println!(
        "| slowest field | {:.2} ms ({}) | {:.0} s | {:.0}× |",
        slowest.1,
        slowest.0,
        F2C_S.2,
        F2C_S.2 * 1e3 / slowest.1
    );
    println!("| median coverage | {:.2} % | | |", med_cov);
}
