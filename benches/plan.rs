//! Plan-time benchmarks on real public fields (copies in `fields/`).
//!
//! `cargo bench --bench plan` — whole plans (with the direction search) of a small, a typical, a
//! many-hole, a many-vertex and the largest field, with and without the checker, the grid
//! planner by Div, and the two largest fields cut into sorties refilled along the edge (20 L
//! tank, 20 L/ha, 12 min). Times are the benchmark thread's CPU time (`common::CpuTime`): the machine is
//! shared.

mod common;

use agri_core::field::{parse_field_geojson, ParseOptions};
use agri_core::stages::route::sortie::cut_plan;
use agri_core::{plan, plan_path, Algorithm, PlanConfig};
use agri_testkit::fields_dir;
use common::CpuTime;
use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use std::hint::black_box;
use std::time::Duration;

/// (label, file): small, typical (near the median size and vertex count), largest.
const FIELDS: &[(&str, &str)] = &[
    ("small_0p2ha", "fiboa_nl_near_0p2ha.geojson"),
    ("typical_10ha", "isoxml_js_arezzo_it.geojson"),
    ("holes_21ha_28holes", "fiboa_cz_maxholes_21p5ha.geojson"),
    ("vertices_117ha_1304v", "isoxml_net_plugfest_nafta_117ha_834v_us.geojson"),
    ("largest_664ha", "isoxml_net_edgecase_novosibirsk_662ha_ru.geojson"),
];

fn load(file: &str) -> agri_core::field::Field {
    let text = std::fs::read_to_string(fields_dir().join(file)).expect("sample field");
    parse_field_geojson(&text, &ParseOptions::default()).expect("valid field").field
}

fn whole_plans(c: &mut Criterion<CpuTime>) {
    let mut g = c.benchmark_group("plan_path");
    for (label, file) in FIELDS {
        let field = load(file);
        let cfg = PlanConfig::new(5.0);
        g.bench_with_input(BenchmarkId::from_parameter(label), &field, |b, f| {
            b.iter(|| plan_path(black_box(f), &cfg).unwrap())
        });
    }
    g.finish();
    let mut g = c.benchmark_group("plan_and_check");
    for (label, file) in FIELDS {
        let field = load(file);
        let cfg = PlanConfig::new(5.0);
        g.bench_with_input(BenchmarkId::from_parameter(label), &field, |b, f| {
            b.iter(|| plan(black_box(f), &cfg).unwrap())
        });
    }
    g.finish();
    let mut g = c.benchmark_group("grid_by_div");
    let field = load("isoxml_js_arezzo_it.geojson");
    for div in [1u32, 2, 4, 8] {
        let mut cfg = PlanConfig::new(5.0);
        cfg.algorithm = Algorithm::Grid;
        cfg.div = div;
        g.bench_with_input(BenchmarkId::from_parameter(div), &field, |b, f| {
            b.iter(|| plan_path(black_box(f), &cfg).unwrap())
        });
    }
    g.finish();
    // Sorties: the cut of three work orders (plain, folded, banded) over 550 to 670 sorties.
    let mut g = c.benchmark_group("plan_path_with_sorties_on_the_edge");
    g.sample_size(10);
    for (label, file) in [
        ("largest_664ha", "isoxml_net_edgecase_novosibirsk_662ha_ru.geojson"),
        ("bg_545ha_14cells", "fiboa_bg_largest_545p4ha.geojson"),
    ] {
        let field = load(file);
        let mut cfg = PlanConfig::new(5.0);
        cfg.tank_l = Some(20.0);
        cfg.endurance_min = Some(12.0);
        cfg.refill = agri_core::Refill::EDGE;
        g.bench_with_input(BenchmarkId::from_parameter(label), &field, |b, f| {
            b.iter(|| {
                let mut p = plan_path(black_box(f), &cfg).unwrap();
                let parts =
                    agri_core::stages::region::parts(f, cfg.width_m, cfg.clearance_m, cfg.headland > 0).unwrap();
                cut_plan(&mut p, &parts, &cfg).unwrap();
                p
            })
        });
    }
    g.finish();
}

/// Small samples (the whole `cargo bench` should take a few minutes on a shared machine), no plots.
fn config() -> Criterion<CpuTime> {
    Criterion::default()
        .with_measurement(CpuTime)
        .sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_millis(1500))
        .without_plots()
}

criterion_group! { name = benches; config = config(); targets = whole_plans }
criterion_main!(benches);
