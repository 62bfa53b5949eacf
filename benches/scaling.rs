//! Scaling: `plan_path` time against the vertex count (10 to 100,000 on the rim of a fixed 28 ha
//! field) and against the hole count (0 to 1,000 holes in a fixed 164 ha field), on generated
//! fields (`common::wavy_field`, `common::holes_field`), width 5 m, default options.
//!
//! `cargo bench --bench scaling` prints a Markdown table per series: the median CPU time of
//! `plan_path` per size (at least [`MIN_RUNS`] runs and [`MIN_TIME`] of runs; a plain loop rather
//! than Criterion, whose ten samples at least would take minutes at the largest sizes), each
//! stage's share (one run), and the growth exponent k of t ∝ n^k fitted by least squares on log-log
//! axes, next to the exponent n log n would show over the same sizes. Under `cargo test --benches`
//! only the smaller sizes run, once.

mod common;

use agri_core::field::Field;
use agri_core::{plan_path, PlanConfig};
use common::{
    bench_mode, fit_exponent, holes_field, median, stage_times, thread_cpu_time, vertex_count, wavy_field, STAGES,
};
use std::hint::black_box;
use std::time::Duration;

/// Vertex counts of the rim.
const VERTICES: &[usize] = &[10, 100, 1_000, 10_000, 100_000];
/// Hole counts.
const HOLES: &[usize] = &[0, 10, 100, 300, 1_000];
/// Fewest timed runs per size.
const MIN_RUNS: usize = 3;
/// Least CPU time spent timing one size.
const MIN_TIME: Duration = Duration::from_millis(400);
/// Sizes at most this big run under `cargo test --benches`.
const SMOKE_MAX: usize = 100;

/// Median CPU time of `plan_path` on `field`, s.
fn time(field: &Field, cfg: &PlanConfig, timed: bool) -> f64 {
    let mut v = Vec::new();
    let mut spent = Duration::ZERO;
    while v.is_empty() || (timed && (v.len() < MIN_RUNS || spent < MIN_TIME)) {
        let t = thread_cpu_time();
        black_box(plan_path(black_box(field), cfg).expect("generated fields plan"));
        let d = thread_cpu_time().saturating_sub(t);
        spent += d;
        v.push(d.as_secs_f64());
    }
    median(&mut v)
}

/// The slope n log n shows on log-log axes between the smallest and largest of `ns`.
fn nlogn_exponent(ns: &[f64]) -> Option<f64> {
    let pts: Vec<(f64, f64)> = ns.iter().filter(|n| **n > 1.0).map(|&n| (n, n * n.ln())).collect();
    fit_exponent(&pts)
}

fn series(name: &str, what: &str, one: &str, sizes: &[usize], make: fn(usize) -> Field, timed: bool) {
    let cfg = PlanConfig::new(5.0);
    println!("\n{name}: plan_path CPU time per size (width 5 m); stages from one run, % of the whole");
    println!("| {what} | field vertices | ms | µs per {one} | {} | rest |", STAGES.join(" | "));
    println!("|---|---|---|---|{}---|", "---|".repeat(STAGES.len()));
    let mut pts = Vec::new();
    for &n in sizes.iter().filter(|&&n| timed || n <= SMOKE_MAX) {
        let field = make(n);
        let t = time(&field, &cfg, timed);
        let (stages, whole) = stage_times(&field, &cfg);
        let share = |x: f64| if whole > 0.0 { format!("{:.0}", 100.0 * x / whole) } else { "-".into() };
        let rest = whole - stages.iter().sum::<f64>();
        let per = if n > 0 { format!("{:.2}", t * 1e6 / n as f64) } else { String::new() };
        let cols: Vec<String> = stages.iter().map(|&x| share(x)).collect();
        println!(
            "| {n} | {} | {:.3} | {per} | {} | {} |",
            vertex_count(&field),
            t * 1e3,
            cols.join(" | "),
            share(rest.max(0.0))
        );
        pts.push((n as f64, t));
    }
    let show = |k: Option<f64>| k.map(|k| format!("{k:.2}")).unwrap_or_else(|| "-".into());
    let ns: Vec<f64> = pts.iter().map(|p| p.0).filter(|&n| n > 0.0).collect();
    let upper: Vec<(f64, f64)> = pts.iter().rev().take(3).copied().collect();
    let upper_ns: Vec<f64> = upper.iter().map(|p| p.0).collect();
    let lo = upper.last().map(|p| p.0).unwrap_or(0.0);
    println!(
        "growth exponent k (t ∝ n^k): {} over every size > 0 (n log n: {}), {} over n ≥ {lo} (n log n: {})",
        show(fit_exponent(&pts)),
        show(nlogn_exponent(&ns)),
        show(fit_exponent(&upper)),
        show(nlogn_exponent(&upper_ns))
    );
}

fn main() {
    let timed = bench_mode();
    series("scaling_vertices", "vertices", "vertex", VERTICES, wavy_field, timed);
    series("scaling_holes", "holes", "hole", HOLES, holes_field, timed);
}
