//! `agri-cli check`: the independent checker on any plan that follows the output contract.

use crate::common::{read_field, read_text};
use agri_core::check::{check, check_separation, CheckOptions};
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
    /// Smallest distance two aircraft must keep at every instant, m, checked from the waypoint
    /// times (0: not checked). Default: the plan's own (`summary.separation_m`, written by
    /// `plan --vehicles`), else 10.
    #[arg(long)]
    pub separation: Option<f64>,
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
    let mut rep = check(&input.field, &doc.lines, &opts)?;
    let own = doc.properties.get("summary").and_then(|s| s.get("separation_m")).and_then(|v| v.as_f64());
    let limit = a.separation.or(own).unwrap_or(agri_core::config::DEFAULT_SEPARATION_M);
    // Separation between aircraft, from the waypoint times (None: never two airborne at once).
    let sep = check_separation(&doc.waypoints, limit)?;
    let separation = sep.min_separation_m;
    rep.errors.extend(sep.error);
    if a.json {
        let mut v = serde_json::to_value(&rep)?;
        if let Some(m) = v.as_object_mut() {
            m.insert("min_separation_m".into(), serde_json::json!(separation));
        }
        println!("{}", serde_json::to_string(&v)?);
    } else {
        println!(
            "coverage {:.3} %, overlap {:.3} %, outside {:.3} %, path {:.1} m (spray {:.1}, turn {:.1}, transit {:.1}), obstacle crossings {}, outside field {:.2} m{}",
            rep.coverage_pct,
            rep.overlap_pct,
            rep.outside_spray_pct,
            rep.path_length_m,
            rep.spray_length_m,
            rep.turn_length_m,
            rep.transit_length_m,
            rep.obstacle_crossings,
            rep.outside_field_path_m,
            if rep.ground_legs_outside_m > 0.0 {
                format!(" ({:.2} m of it to and from take-off and landing points off the field)", rep.ground_legs_outside_m)
            } else {
                String::new()
            }
        );
        if let Some(d) = separation {
            let inter = rep.inter_vehicle_overlap_pct.unwrap_or(0.0);
            println!(
                "{} aircraft: closest {d:.2} m apart (separation {limit} m), sprayed by two {inter:.4} %",
                rep.vehicles
            );
        }
        for e in &rep.errors {
            println!("error: {e}");
        }
    }
    Ok(if rep.errors.is_empty() { ExitCode::SUCCESS } else { ExitCode::from(1) })
}
