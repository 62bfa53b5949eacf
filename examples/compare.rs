//! Prints the README's comparison tables over the public fields (`fields/`):
//! direction cost (time vs eq. 21), headland passes (0, 1, 2), grid (Div 1, 2, 4) against
//! boustrophedon. Run: `cargo run --release --example compare`.

use agri_core::check::{check, CheckOptions};
use agri_core::field::{parse_field_geojson, Field, ParseOptions};
use agri_core::stages::summary::{fill, path_lines};
use agri_core::stages::swath::direction::DirectionCost;
use agri_core::{plan_path, Algorithm, PlanConfig};
use agri_testkit::{public_fields, stem};

struct Row {
    coverage: f64,
    overlap: f64,
    outside: f64,
    path_km: f64,
    turns: usize,
    time_s: f64,
    plan_ms: f64,
    crossings: usize,
}

fn run(field: &Field, cfg: &PlanConfig) -> Option<Row> {
    let mut best_ms = f64::INFINITY;
    let mut p = None;
    for _ in 0..3 {
        let q = plan_path(field, cfg).ok()?;
        best_ms = best_ms.min(q.summary.plan_ms);
        p = Some(q);
    }
    let mut p = p?;
    fill(&mut p, field, cfg).ok()?;
    let rep = check(field, &path_lines(&p), &CheckOptions::DEFAULT).ok()?;
    Some(Row {
        coverage: rep.coverage_pct,
        overlap: rep.overlap_pct,
        outside: rep.outside_spray_pct,
        path_km: p.summary.path_length_m / 1e3,
        turns: rep.n_turns,
        time_s: p.summary.est_time_s,
        plan_ms: best_ms,
        crossings: rep.obstacle_crossings,
    })
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        return f64::NAN;
    }
    v[v.len() / 2]
}

fn main() {
    let fields: Vec<(String, Field)> = public_fields()
        .iter()
        .map(|f| {
            let t = std::fs::read_to_string(f).unwrap();
            (stem(f), parse_field_geojson(&t, &ParseOptions::default()).unwrap().field)
        })
        .collect();
    let n = fields.len();

    println!("## Driving direction cost ({n} fields, width 5 m)\n");
    println!("| cost | total est. time h | fields where it is faster | median plan ms |");
    println!("|---|---|---|---|");
    let mut per: Vec<Vec<f64>> = Vec::new();
    let mut ms: Vec<Vec<f64>> = Vec::new();
    for cost in [DirectionCost::Time, DirectionCost::Eq21] {
        let cfg = PlanConfig::new(5.0).with_direction_cost(cost);
        let rows: Vec<Row> = fields.iter().map(|(_, f)| run(f, &cfg).unwrap()).collect();
        per.push(rows.iter().map(|r| r.time_s).collect());
        ms.push(rows.iter().map(|r| r.plan_ms).collect());
    }
    for (i, name) in ["time (default)", "eq. (21)"].iter().enumerate() {
        let wins = (0..n).filter(|&k| per[i][k] < per[1 - i][k] - 1e-6).count();
        println!("| {name} | {:.1} | {wins} | {:.2} |", per[i].iter().sum::<f64>() / 3600.0, median(ms[i].clone()));
    }

    println!("\n## Headland passes (boustrophedon, width 5 m)\n");
    println!(
        "| passes | median coverage % | worst coverage % | median overlap % | max outside % | total est. time h |"
    );
    println!("|---|---|---|---|---|---|");
    for h in [0u32, 1, 2] {
        let cfg = PlanConfig::new(5.0).with_headland(h);
        let rows: Vec<Row> = fields.iter().filter_map(|(_, f)| run(f, &cfg)).collect();
        let cov: Vec<f64> = rows.iter().map(|r| r.coverage).collect();
        println!(
            "| {h} | {:.3} | {:.3} | {:.2} | {:.3} | {:.1} |",
            median(cov.clone()),
            cov.iter().copied().fold(f64::INFINITY, f64::min),
            median(rows.iter().map(|r| r.overlap).collect()),
            rows.iter().map(|r| r.outside).fold(0.0, f64::max),
            rows.iter().map(|r| r.time_s).sum::<f64>() / 3600.0
        );
    }

    println!("\n## Grid point-based against boustrophedon (medians over {n} fields, width 5 m)\n");
    println!("| planner | coverage % | worst coverage % | overlap % | path km | turns | est. time s | plan ms | obstacle crossings |");
    println!("|---|---|---|---|---|---|---|---|---|");
    let mut configs = vec![("boustrophedon".to_string(), PlanConfig::new(5.0))];
    for div in [1u32, 2, 4] {
        let mut c = PlanConfig::new(5.0);
        c.algorithm = Algorithm::Grid;
        c.div = div;
        configs.push((format!("grid Div = {div}"), c));
    }
    for (name, cfg) in configs {
        let rows: Vec<Row> = fields.iter().filter_map(|(_, f)| run(f, &cfg)).collect();
        println!(
            "| {name} | {:.3} | {:.3} | {:.2} | {:.2} | {:.0} | {:.0} | {:.2} | {} |",
            median(rows.iter().map(|r| r.coverage).collect()),
            rows.iter().map(|r| r.coverage).fold(f64::INFINITY, f64::min),
            median(rows.iter().map(|r| r.overlap).collect()),
            median(rows.iter().map(|r| r.path_km).collect()),
            median(rows.iter().map(|r| r.turns as f64).collect()),
            median(rows.iter().map(|r| r.time_s).collect()),
            median(rows.iter().map(|r| r.plan_ms).collect()),
            rows.iter().map(|r| r.crossings).sum::<usize>()
        );
    }
}
