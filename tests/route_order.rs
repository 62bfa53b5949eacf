//! The order of the cells (issue #28): every public field planned at each `--route-effort` (width
//! 5, otherwise default options) and checked with the independent checker. Prints, for the
//! fields of 8 cells or more, the transit at `fast` (the loops first, then the nearest cell
//! first: the order before #28)
//! and at `default` and `thorough`, the efficiency (sprayable area ÷ width ÷ path) and the plan
//! time of each effort, then the totals (`scripts/write-results.py route_order` writes them into
//! docs/results.md; run in release for the times).
//!
//! Asserts that the optimised orders keep the plans as safe and as covering as nearest-first
//! (no crossing, no path outside the field, coverage within 0.05 points), that the transits of
//! the fields of 8 cells or more are at `default` at most half those at `fast` in all (issue
//! #28), and that `thorough` is in all no longer than `default`.

use agri_core::check::{check, path_lines, CheckOptions, CheckReport};
use agri_core::field::{parse_field_geojson, ParseOptions};
use agri_core::{plan, plan_path, Field, Plan, PlanConfig, RouteEffort};
use agri_testkit::{public_fields, stem};
use std::time::Instant;

const EFFORTS: [RouteEffort; 3] = [RouteEffort::Fast, RouteEffort::Default, RouteEffort::Thorough];

/// The plan and its check at `effort`, and the least of three plan times (`plan_path`, ms).
fn at(field: &Field, effort: RouteEffort) -> (Plan, CheckReport, f64) {
    let cfg = PlanConfig::new(5.0).with_route_effort(effort);
    let p = plan(field, &cfg).unwrap_or_else(|e| panic!("{effort:?}: {e}"));
    let rep = check(field, &path_lines(&p), &CheckOptions::DEFAULT).unwrap();
    let ms = (0..3)
        .map(|_| {
            let t = Instant::now();
            plan_path(field, &cfg).unwrap();
            t.elapsed().as_secs_f64() * 1e3
        })
        .fold(f64::INFINITY, f64::min);
    (p, rep, ms)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    if v.is_empty() {
        return f64::NAN;
    }
    v[v.len() / 2]
}

#[test]
fn every_public_field_at_each_route_effort() {
    let files = public_fields();
    assert!(files.len() >= 50, "expected the sample fields in fields/, found {}", files.len());
    println!("| field | cells | transit fast m | transit default m | transit thorough m | transit share default % | efficiency fast | efficiency default | efficiency thorough | plan ms fast | plan ms default | plan ms thorough |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|");
    let mut failures = Vec::new();
    let mut totals = [0.0f64; 3];
    let mut shares = Vec::new();
    let mut effs: [Vec<f64>; 3] = Default::default();
    let mut times: [Vec<f64>; 3] = Default::default();
    let mut n_complex = 0;
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let input = parse_field_geojson(&text, &ParseOptions::default()).unwrap();
        let runs: Vec<(Plan, CheckReport, f64)> = EFFORTS.iter().map(|&e| at(&input.field, e)).collect();
        let base = &runs[0].1;
        for (k, ((_, rep, ms), e)) in runs.iter().zip(EFFORTS).enumerate() {
            if rep.obstacle_crossings > 0 || rep.outside_field_path_m > 0.0 {
                failures.push(format!(
                    "{} {e:?}: {} crossings, {:.2} m outside",
                    stem(f),
                    rep.obstacle_crossings,
                    rep.outside_field_path_m
                ));
            }
            if rep.coverage_pct < base.coverage_pct - 0.05 {
                failures.push(format!(
                    "{} {e:?}: coverage {:.3} % against {:.3} % nearest-first",
                    stem(f),
                    rep.coverage_pct,
                    base.coverage_pct
                ));
            }
            times[k].push(*ms);
        }
        let cells = runs[0].0.summary.n_cells;
        if cells < 8 {
            continue;
        }
        n_complex += 1;
        let eff = |r: &CheckReport| r.sprayable_area_m2 / 5.0 / r.path_length_m;
        for (k, (_, rep, _)) in runs.iter().enumerate() {
            totals[k] += rep.transit_length_m;
            effs[k].push(eff(rep));
        }
        let d = &runs[1].1;
        shares.push(100.0 * d.transit_length_m / d.path_length_m);
        println!(
            "| {} | {} | {:.0} | {:.0} | {:.0} | {:.1} | {:.3} | {:.3} | {:.3} | {:.2} | {:.2} | {:.2} |",
            stem(f),
            cells,
            runs[0].1.transit_length_m,
            d.transit_length_m,
            runs[2].1.transit_length_m,
            100.0 * d.transit_length_m / d.path_length_m,
            eff(&runs[0].1),
            eff(d),
            eff(&runs[2].1),
            runs[0].2,
            runs[1].2,
            runs[2].2
        );
    }
    println!();
    println!("| {n_complex} fields of 8 cells or more | fast | default | thorough |");
    println!("|---|---|---|---|");
    println!("| transits in all, km | {:.1} | {:.1} | {:.1} |", totals[0] / 1e3, totals[1] / 1e3, totals[2] / 1e3);
    println!(
        "| median efficiency | {:.3} | {:.3} | {:.3} |",
        median(effs[0].clone()),
        median(effs[1].clone()),
        median(effs[2].clone())
    );
    println!(
        "| median plan time of all {} fields, ms | {:.2} | {:.2} | {:.2} |",
        files.len(),
        median(times[0].clone()),
        median(times[1].clone()),
        median(times[2].clone())
    );
    println!(
        "| slowest plan time, ms | {:.1} | {:.1} | {:.1} |",
        times[0].iter().fold(0.0f64, |a, &b| a.max(b)),
        times[1].iter().fold(0.0f64, |a, &b| a.max(b)),
        times[2].iter().fold(0.0f64, |a, &b| a.max(b))
    );
    println!("\nlargest transit share at default: {:.1} %", shares.iter().fold(0.0f64, |a, &b| a.max(b)));
    assert!(n_complex >= 10, "only {n_complex} fields of 8 cells or more");
    assert!(
        totals[1] <= 0.5 * totals[0],
        "default's transits {:.0} m more than half nearest-first's {:.0} m",
        totals[1],
        totals[0]
    );
    assert!(totals[2] <= totals[1] + 1.0, "thorough's transits {:.0} m above default's {:.0} m", totals[2], totals[1]);
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
