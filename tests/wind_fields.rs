//! The wind on the public fields (issue #22): every public field planned at width 5 without a
//! wind and with a 3 m/s wind from each of north, east, south and west. Prints, per wind, the
//! medians and extremes over the fields of the time against the windless plan, the driving
//! direction chosen against the wind (degrees off crosswind), the coverage of what may be
//! sprayed, the share of the spray flown downwind first, and the cost of the downwind-first
//! order: the path against the same wind's shortest order (`--wind-order shortest`); then the
//! figures per field (`scripts/write-results.py wind_fields` writes them into docs/wind.md).
//!
//! Asserts that every wind's plans are as safe as the windless ones (no checker error), that
//! every direction is within the default 30° of crosswind, that coverage stays within a point of
//! the windless plan's on every field, and that the downwind-first rule flies more of the spray
//! downwind first than the windless order does (median over the fields, each wind).

use agri_core::field::{parse_field_geojson, ParseOptions};
use agri_core::wind::{Wind, WindOrder};
use agri_core::{plan, plan_path, Field, Plan, PlanConfig};
use agri_testkit::{public_fields, stem};

const WINDS: [(&str, f64); 4] = [("N", 0.0), ("E", 90.0), ("S", 180.0), ("W", 270.0)];
const SPEED_MPS: f64 = 3.0;

/// One plan's figures: time s, coverage %, downwind-first % for `wind`, degrees off crosswind.
struct Run {
    time_s: f64,
    coverage_pct: f64,
    downwind_first_pct: f64,
    off_deg: f64,
}

fn run(field: &Field, cfg: &PlanConfig, wind: Wind) -> (Plan, Run) {
    let p = plan(field, cfg).unwrap_or_else(|e| panic!("{e}"));
    // The planner's own checker: no crossing (plan() refuses one), nothing sprayed outside.
    assert!(p.summary.outside_spray_pct < 0.01, "outside {}", p.summary.outside_spray_pct);
    let off_deg = p.angles_deg.iter().map(|&a| wind.off_crosswind_deg(a)).fold(0.0, f64::max);
    let dwf = agri_core::downwind::downwind_first_pct(&p, wind.downwind_unit()).unwrap_or(100.0);
    let r =
        Run { time_s: p.summary.est_time_s, coverage_pct: p.summary.coverage_pct, downwind_first_pct: dwf, off_deg };
    (p, r)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
}

fn fold(v: &[f64], f: fn(f64, f64) -> f64, init: f64) -> f64 {
    v.iter().copied().fold(init, f)
}

/// One field's figures: its table row, per wind (time ratio, off crosswind, coverage, downwind
/// first, windless downwind first, path against the shortest order's), and what failed.
struct FieldRun {
    row: String,
    per_wind: Vec<[f64; 6]>,
    failures: Vec<String>,
}

fn field_run(f: &std::path::Path) -> FieldRun {
    let text = std::fs::read_to_string(f).unwrap();
    let field = parse_field_geojson(&text, &ParseOptions::default()).unwrap().field;
    let base_cfg = PlanConfig::new(5.0);
    let base = plan(&field, &base_cfg).unwrap_or_else(|e| panic!("{}: {e}", stem(f)));
    let mut cells = vec![format!("{:.0}", base.summary.est_time_s)];
    let (mut per_wind, mut failures) = (Vec::new(), Vec::new());
    for &(name, from) in &WINDS {
        let wind = Wind { from_deg: from, speed_mps: SPEED_MPS };
        let windless_dwf = agri_core::downwind::downwind_first_pct(&base, wind.downwind_unit()).unwrap_or(100.0);
        let cfg = base_cfg.clone().with_wind(from, SPEED_MPS);
        let (p, r) = run(&field, &cfg, wind);
        let mut short_cfg = cfg.clone();
        short_cfg.wind_order = WindOrder::Shortest;
        let shortest = plan_path(&field, &short_cfg).unwrap_or_else(|e| panic!("{}: {e}", stem(f)));
        // plan_path fills the path figures too (summary::fill_path).
        let cost = p.summary.path_length_m / shortest.summary.path_length_m;
        let ratio = r.time_s / base.summary.est_time_s;
        if r.off_deg > 30.0 + 1e-6 {
            failures.push(format!("{} from {name}: {:.1}° off crosswind", stem(f), r.off_deg));
        }
        if r.coverage_pct < base.summary.coverage_pct - 1.0 {
            failures.push(format!(
                "{} from {name}: coverage {:.3} % against {:.3} % windless",
                stem(f),
                r.coverage_pct,
                base.summary.coverage_pct
            ));
        }
        cells.push(format!(
            "{ratio:.3} · {:.0}° · {:.2} % · {:.1} % · {cost:.3}",
            r.off_deg, r.coverage_pct, r.downwind_first_pct
        ));
        per_wind.push([ratio, r.off_deg, r.coverage_pct, r.downwind_first_pct, windless_dwf, cost]);
    }
    FieldRun { row: format!("| {} | {} |", stem(f), cells.join(" | ")), per_wind, failures }
}

#[test]
fn every_public_field_in_four_winds() {
    let files = public_fields();
    assert!(files.len() >= 50, "expected the sample fields in fields/, found {}", files.len());
    // The fields on two threads (the machine's two cores), each taking the next field.
    let runs = agri_testkit::map_on_threads(&files, 2, |f| field_run(f));
    let mut rows = Vec::new();
    let mut per_wind: Vec<[Vec<f64>; 6]> = (0..WINDS.len()).map(|_| Default::default()).collect();
    let mut failures = Vec::new();
    for r in runs {
        rows.push(r.row);
        failures.extend(r.failures);
        for (k, figures) in r.per_wind.iter().enumerate() {
            for (j, v) in figures.iter().enumerate() {
                per_wind[k][j].push(*v);
            }
        }
    }
    println!(
        "A {SPEED_MPS} m/s wind from each of four directions, width 5, on the {} public fields; the time is the plan's estimate against the windless plan's, the direction the largest angle between a part's driving direction and crosswind, the coverage that of what may be sprayed, the downwind-first share the spray flown with the ground its drift lands on already sprayed (the windless plan's share for the same wind beside it), the order's cost the path against the same wind's shortest order.",
        files.len()
    );
    println!("| wind from | time ratio median | time ratio max | off crosswind max ° | coverage median % | coverage min % | downwind first median % | downwind first min % | windless downwind first median % | path against shortest order median | max |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for (k, &(name, from)) in WINDS.iter().enumerate() {
        let w = &per_wind[k];
        println!(
            "| {name} ({from:.0}°) | {:.3} | {:.3} | {:.1} | {:.3} | {:.3} | {:.1} | {:.1} | {:.1} | {:.3} | {:.3} |",
            median(w[0].clone()),
            fold(&w[0], f64::max, 0.0),
            fold(&w[1], f64::max, 0.0),
            median(w[2].clone()),
            fold(&w[2], f64::min, 100.0),
            median(w[3].clone()),
            fold(&w[3], f64::min, 100.0),
            median(w[4].clone()),
            median(w[5].clone()),
            fold(&w[5], f64::max, 0.0),
        );
        if median(w[3].clone()) <= median(w[4].clone()) {
            failures.push(format!(
                "from {name}: downwind first median {:.1} % is no more than the windless order's {:.1} %",
                median(w[3].clone()),
                median(w[4].clone())
            ));
        }
    }
    println!(
        "Per field: time ratio · degrees off crosswind · coverage · downwind first · path against the shortest order."
    );
    println!("| field | windless time s | from N | from E | from S | from W |");
    println!("|---|---|---|---|---|---|");
    for r in &rows {
        println!("{r}");
    }
    assert!(failures.is_empty(), "{failures:#?}");
}
