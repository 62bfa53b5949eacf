//! `agri-cli check`: the independent checker on any plan that follows the output contract.

use crate::common::{read_field, read_text};
use agri_core::check::{check, CheckOptions};
use agri_core::io::plan_in::parse_plan_geojson;
use anyhow::Result;
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

/// Options of `check`.
#[derive(Args, Debug)]
pub struct CheckArgs {
    /// Field file (GeoJSON).
    pub field: PathBuf,
    /// Plan file (GeoJSON).
    pub plan: PathBuf,
    /// Spray width to assume for spray lines that carry none, m.
    #[arg(long)]
    pub width: Option<f64>,
    /// Clearance the path must keep from obstacles, m.
    #[arg(long, default_value_t = 0.0)]
    pub clearance: f64,
    /// Print the report as one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// Runs `check`; exit 1 when the plan has errors.
pub fn run(a: CheckArgs) -> Result<ExitCode> {
    let input = read_field(&a.field, None)?;
    let text = read_text(&a.plan)?;
    let doc = parse_plan_geojson(&text, &input.frame)?;
    let mut opts = CheckOptions::DEFAULT;
    opts.width_m = a.width.or(doc.width_m);
    opts.clearance_m = a.clearance;
    let rep = check(&input.field, &doc.lines, &opts)?;
    if a.json {
        println!("{}", serde_json::to_string(&rep)?);
    } else {
        println!(
            "coverage {:.3} %, overlap {:.3} %, outside {:.3} %, path {:.1} m (spray {:.1}, turn {:.1}, transit {:.1}), obstacle crossings {}, outside field {:.2} m",
            rep.coverage_pct,
            rep.overlap_pct,
            rep.outside_spray_pct,
            rep.path_length_m,
            rep.spray_length_m,
            rep.turn_length_m,
            rep.transit_length_m,
            rep.obstacle_crossings,
            rep.outside_field_path_m
        );
        for e in &rep.errors {
            println!("error: {e}");
        }
    }
    Ok(if rep.errors.is_empty() { ExitCode::SUCCESS } else { ExitCode::from(1) })
}
