//! Stage benchmarks on real public fields: each stage of the boustrophedon pipeline timed alone on
//! a small, a typical, a many-vertex, a many-hole field and the slowest one (width 5 m, default
//! options: one headland pass, direction searched).
//!
//! `cargo bench --bench stages` (add a filter to run one group, e.g. `-- decomposition`). Times
//! are the benchmark thread's CPU time (`common::CpuTime`).
//!
//! Stages, in pipeline order: `regions` (sprayable, sweepable and keep-out regions, with the
//! obstacles' offsets), `headland` (the loops and the inset swath region: polygon offsets),
//! `direction` (the search over every edge direction and whole degree), `decomposition` (exact
//! cell decomposition of the swath region), `swaths` (rows over the cells, chained into sweepable
//! cells), `free_space` (triangulated free space for transits), `route` (headland loops and cells
//! in greedy order, turns, shortest transits by Polyanya), `whole_plan` (`plan_path`, which also
//! builds the cell polygons and the timed waypoints).

mod common;

use agri_core::stages::decomp::decompose;
use agri_core::stages::headland::headland;
use agri_core::stages::region::build as build_regions;
use agri_core::stages::route::transit::FreeSpace;
use agri_core::stages::swath::{build_rows, chain_rows};
use agri_core::{plan_path, PlanConfig};
use common::{direction, first_part, load, prepare, route, CpuTime, Prepared, STAGE_FIELDS};
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::hint::black_box;
use std::time::Duration;

/// The fields with their prepared stage inputs.
fn inputs(cfg: &PlanConfig) -> Vec<(&'static str, agri_core::field::Field, Prepared)> {
    STAGE_FIELDS
        .iter()
        .map(|(label, file)| {
            let f = first_part(&load(file));
            let p = prepare(&f, cfg);
            (*label, f, p)
        })
        .collect()
}

fn stages(c: &mut Criterion<CpuTime>) {
    let cfg = PlanConfig::new(5.0);
    let all = inputs(&cfg);
    let w = cfg.width_m;

    let mut g = c.benchmark_group("regions");
    for (label, f, _) in &all {
        g.bench_with_input(BenchmarkId::from_parameter(label), f, |b, f| {
            b.iter(|| build_regions(black_box(f), w, cfg.clearance_m).unwrap())
        });
    }
    g.finish();

    let mut g = c.benchmark_group("headland");
    for (label, _, p) in &all {
        g.bench_with_input(BenchmarkId::from_parameter(label), p, |b, p| {
            b.iter(|| headland(black_box(&p.regions.sweepable), w, cfg.headland))
        });
    }
    g.finish();

    let mut g = c.benchmark_group("direction");
    for (label, _, p) in &all {
        g.bench_with_input(BenchmarkId::from_parameter(label), p, |b, p| {
            b.iter(|| direction(black_box(&p.search_region), &cfg))
        });
    }
    g.finish();

    let mut g = c.benchmark_group("decomposition");
    for (label, _, p) in &all {
        g.bench_with_input(BenchmarkId::from_parameter(label), p, |b, p| b.iter(|| decompose(black_box(&p.swath_s))));
    }
    g.finish();

    let mut g = c.benchmark_group("swaths");
    for (label, _, p) in &all {
        g.bench_with_input(BenchmarkId::from_parameter(label), p, |b, p| {
            b.iter(|| chain_rows(build_rows(black_box(&p.cells), w, &p.small_s, cfg.clearance_m)))
        });
    }
    g.finish();

    let mut g = c.benchmark_group("free_space");
    for (label, _, p) in &all {
        g.bench_with_input(BenchmarkId::from_parameter(label), p, |b, p| {
            b.iter(|| FreeSpace::new(black_box(&p.outer_s), &p.keep_out_s).unwrap())
        });
    }
    g.finish();

    let mut g = c.benchmark_group("route");
    for (label, _, p) in &all {
        g.bench_with_input(BenchmarkId::from_parameter(label), p, |b, p| b.iter(|| route(black_box(p), &cfg)));
    }
    g.finish();

    let mut g = c.benchmark_group("whole_plan");
    for (label, f, _) in &all {
        g.bench_with_input(BenchmarkId::from_parameter(label), f, |b, f| {
            b.iter(|| plan_path(black_box(f), &cfg).unwrap())
        });
    }
    g.finish();
}

/// Small samples, as the machine is shared and every stage is well under 100 ms; the thread's CPU
/// time, not the wall time, for the same reason.
fn config() -> Criterion<CpuTime> {
    Criterion::default()
        .with_measurement(CpuTime)
        .sample_size(20)
        .warm_up_time(Duration::from_millis(200))
        .measurement_time(Duration::from_millis(700))
        .without_plots()
}

criterion_group! { name = benches; config = config(); targets = stages }
criterion_main!(benches);
