//! Plans every public field (the copies in `fields/`) with width 5 and default options and checks
//! each plan with the independent checker: coverage ≥ 98 % on each (≥ 99.5 % median), spray
//! outside ≤ 0.5 %, no segment crosses an obstacle, and the path stays in the field.
//! Prints the table the README shows (`cargo test --test public_fields -- --nocapture`).

use agri_core::check::path_lines;
use agri_core::check::{check, CheckOptions};
use agri_core::field::{parse_field_geojson, ParseOptions};
use agri_core::{plan, PlanConfig};
use agri_testkit::{public_fields, stem};

#[test]
fn every_public_field_is_covered_and_safe() {
    let files = public_fields();
    assert!(files.len() >= 50, "expected the sample fields in fields/, found {}", files.len());
    let mut cov = Vec::new();
    let mut failures = Vec::new();
    println!("| field | ha | cells | swaths | coverage % | overlap % | outside % | path km | time min | crossings | outside field m |");
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for f in &files {
        let text = std::fs::read_to_string(f).unwrap();
        let input =
            parse_field_geojson(&text, &ParseOptions::default()).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let cfg = PlanConfig::new(5.0);
        let p = plan(&input.field, &cfg).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        // An independent look with the checker's own defaults (clearance 0, 5 cm / 1 cm tolerances).
        let rep = check(&input.field, &path_lines(&p), &CheckOptions::DEFAULT).unwrap();
        let s = &p.summary;
        println!(
            "| {} | {:.1} | {} | {} | {:.2} | {:.2} | {:.3} | {:.2} | {:.1} | {} | {:.2} |",
            stem(f),
            s.sprayable_area_m2 / 1e4,
            s.n_cells,
            s.n_swaths,
            rep.coverage_pct,
            rep.overlap_pct,
            rep.outside_spray_pct,
            s.path_length_m / 1e3,
            s.est_time_s / 60.0,
            rep.obstacle_crossings,
            rep.outside_field_path_m
        );
        cov.push(rep.coverage_pct);
        if rep.coverage_pct < 98.0 {
            failures.push(format!("{}: coverage {:.2} %", stem(f), rep.coverage_pct));
        }
        if rep.outside_spray_pct > 0.5 {
            failures.push(format!("{}: outside {:.3} %", stem(f), rep.outside_spray_pct));
        }
        if rep.obstacle_crossings > 0 {
            failures.push(format!("{}: {} obstacle crossings", stem(f), rep.obstacle_crossings));
        }
        if rep.outside_field_path_m > 0.0 {
            failures.push(format!("{}: {:.2} m of path outside the field", stem(f), rep.outside_field_path_m));
        }
    }
    cov.sort_by(f64::total_cmp);
    let median = cov[cov.len() / 2];
    println!("\nmedian coverage {:.3} %, worst {:.3} %", median, cov[0]);
    assert!(median >= 99.5, "median coverage {median:.3} %");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// The grid point-based planner (Div = 2) on every public field: no segment crosses an obstacle,
/// spray outside ≤ 0.5 %, the path stays in the field, median coverage ≥ 98 %.
#[test]
fn grid_planner_on_every_public_field() {
    let mut cov = Vec::new();
    let mut failures = Vec::new();
    for f in &public_fields() {
        let text = std::fs::read_to_string(f).unwrap();
        let input = parse_field_geojson(&text, &ParseOptions::default()).unwrap();
        let mut cfg = PlanConfig::new(5.0);
        cfg.algorithm = agri_core::Algorithm::Grid;
        cfg.div = 2;
        let p = plan(&input.field, &cfg).unwrap_or_else(|e| panic!("{}: {e}", f.display()));
        let rep = check(&input.field, &path_lines(&p), &CheckOptions::DEFAULT).unwrap();
        println!("{}: grid coverage {:.2} %, overlap {:.2} %", stem(f), rep.coverage_pct, rep.overlap_pct);
        cov.push(rep.coverage_pct);
        if rep.outside_spray_pct > 0.5 || rep.obstacle_crossings > 0 || rep.outside_field_path_m > 0.0 {
            failures.push(format!("{}: {:?}", stem(f), rep.errors));
        }
    }
    cov.sort_by(f64::total_cmp);
    let median = cov[cov.len() / 2];
    assert!(median >= 98.0, "grid median coverage {median:.3} %");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
