//! The C API's work in safe Rust: text in, text out, and a [`Failure`] (the exit code and the
//! one-line message) on an error. The `extern "C"` functions of the crate root only convert
//! pointers and call these; Rust tests call them directly.

use crate::options;
use agri_core::check::{check as run_check, check_separation, CheckOptions};
use agri_core::field::{parse_field_geojson, ParseOptions};
use agri_core::io::plan_geojson::plan_geojson_text;
use agri_core::io::plan_in::parse_plan_geojson;
use agri_core::mission::budget::plan_within_items_with;
use agri_core::mission::read::{plan_geo_from_geojson, PlanReadOptions};
use agri_core::mission::{build_missions, csv, kml, qgc, wpl, GeoFence};
use agri_core::{plan_with, AgriError, Control};

/// Why a call failed: the CLI's exit code and the message it would print, on one line.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Failure {
    /// 2 bad input, 3 cannot be planned (cancelled, out of time), 70 internal.
    pub code: i32,
    /// One line naming the problem.
    pub message: String,
}

impl From<AgriError> for Failure {
    fn from(e: AgriError) -> Self {
        Failure { code: i32::from(e.kind().exit_code()), message: e.to_string().replace('\n', " ") }
    }
}

/// Plans the field in GeoJSON `field` (as `agri-cli plan` reads a file) with the options JSON
/// `options` (the keywords of Python's `agriplan.plan`) under `control`, and returns the plan
/// GeoJSON: the bytes `agri-cli plan -o` writes for the same field and options.
///
/// # Errors
///
/// A [`Failure`] with the CLI's code: 2 for a bad field or option (an unknown key named), 3 for a
/// field that cannot be planned, cancelled or out of its time budget.
pub fn plan(field: &str, options: Option<&str>, control: &Control) -> Result<String, Failure> {
    let opts = options::plan_options(options::with_aircraft(options::object(options)?, &options::is_plan_key)?)?;
    let parse = ParseOptions::default()
        .with_origin(opts.origin)
        .with_max_origin_distance(options::max_ground_distance(&opts.table)?);
    let input = parse_field_geojson(field, &parse)?;
    let cfg = options::plan_config(&opts.table, &input.frame)?;
    let mut p = match options::budget(&opts.budget, &cfg)? {
        // Cut so that every mission fits the item budget, as `agri-cli plan --mission`.
        Some(mo) => plan_within_items_with(&input.field, &cfg, &mo, &input.frame, opts.origin, control)?,
        None => plan_with(&input.field, &cfg, control)?,
    };
    p.summary.warnings.splice(0..0, input.warnings.iter().cloned());
    Ok(plan_geojson_text(&p, &input.frame))
}

/// The mission files of the plan GeoJSON `plan` in `format` ("qgc", "wpl", "csv": one per
/// aircraft and sortie, in aircraft and sortie order; "kml": one map of them all), with the
/// export options JSON `options`: the texts `agri-cli export --format FORMAT` writes (without a
/// field, so without a geofence).
///
/// # Errors
///
/// A [`Failure`]: 2 for a bad plan, format or option.
pub fn export(plan: &str, format: &str, options: Option<&str>) -> Result<Vec<String>, Failure> {
    if !matches!(format, "qgc" | "wpl" | "kml" | "csv") {
        return Err(AgriError::option(
            "format",
            format!("must be \"qgc\", \"wpl\", \"kml\" or \"csv\", got {format:?}"),
        )
        .into());
    }
    let (mo, origin) =
        options::export_options(&options::with_aircraft(options::object(options)?, &options::is_export_key)?)?;
    let pg = plan_geo_from_geojson(plan, &PlanReadOptions { origin })?;
    let fence = GeoFence::default();
    if format == "kml" {
        return Ok(vec![kml::to_kml("plan", &pg, None, mo.altitude_m)]);
    }
    let missions = build_missions(&pg, &mo)?;
    Ok(missions
        .iter()
        .map(|m| match format {
            "qgc" => qgc::to_qgc_plan(m, &fence, mo.autopilot.mav_autopilot(), mo.vehicle_type),
            "wpl" => wpl::to_wpl(m),
            _ => csv::to_csv(m),
        })
        .collect())
}

/// The independent checker's report on the plan GeoJSON `plan` over the field GeoJSON `field`,
/// as `agri-cli check FIELD PLAN --json` prints it, and whether it found no error.
///
/// # Errors
///
/// A [`Failure`]: 2 for a bad field or plan.
pub fn check(field: &str, plan: &str) -> Result<(String, bool), Failure> {
    let input = parse_field_geojson(field, &ParseOptions::default())?;
    let doc = parse_plan_geojson(plan, &input.frame)?;
    let mut opts = CheckOptions::DEFAULT;
    opts.width_m = doc.width_m;
    // The plan's own limit on its ground points, when it was made with another than the default.
    let summary = doc.properties.get("summary");
    if let Some(g) = summary.and_then(|s| s.get("max_ground_distance_m")).and_then(|v| v.as_f64()) {
        opts.max_ground_distance_m = g;
    }
    let mut rep = run_check(&input.field, &doc.lines, &opts)?;
    let own = doc.properties.get("summary").and_then(|s| s.get("separation_m")).and_then(|v| v.as_f64());
    let sep = check_separation(&doc.waypoints, own.unwrap_or(agri_core::config::DEFAULT_SEPARATION_M))?;
    rep.errors.extend(sep.error);
    let ok = rep.errors.is_empty();
    let mut v = serde_json::to_value(&rep).map_err(|e| AgriError::Internal(e.to_string()))?;
    if let Some(m) = v.as_object_mut() {
        m.insert("min_separation_m".into(), serde_json::json!(sep.min_separation_m));
    }
    Ok((v.to_string(), ok))
}
