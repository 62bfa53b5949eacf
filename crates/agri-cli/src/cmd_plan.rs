//! `agri-cli plan`: plan a field and write the plan GeoJSON.

use crate::common::{is_std, parse_pair, read_field_from, write_atomic, Exit};
use crate::plan_opts::PlanOpts;
use agri_core::io::plan_geojson::plan_geojson_text;
use agri_core::mission::budget::plan_within_items;
use agri_core::plan;
use anyhow::Result;
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

/// Options of `plan`.
#[derive(Args, Debug)]
pub struct PlanArgs {
    /// Field file: GeoJSON, or any file `import` takes (ISOXML TASKDATA.XML, its folder or zip,
    /// KML/KMZ, Shapefile, WKT), the format read from the content.
    pub field: PathBuf,
    /// The field to plan where the file holds several (ISOXML partfield, KML placemark,
    /// shapefile record), by id or name; without it such a file is refused with the list.
    #[arg(long)]
    pub partfield: Option<String>,
    /// Planner, vehicle, fleet, sortie and limit options.
    #[command(flatten)]
    pub opts: PlanOpts,
    /// Origin of the local frame, lon,lat (default: the field's properties.origin, or its centre).
    #[arg(long, value_parser = parse_pair, allow_hyphen_values = true)]
    pub origin: Option<[f64; 2]>,
    /// Output plan GeoJSON (written atomically). Without it and without --json the plan goes to
    /// standard output.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Print the summary as one JSON object on standard output.
    #[arg(long)]
    pub json: bool,
    /// Also write the mission for the aircraft (format from the extension: .plan, .waypoints,
    /// .kml, .csv; one file per vehicle when there are several).
    #[arg(long, value_name = "FILE")]
    pub mission: Option<PathBuf>,
    /// Mission options (with --mission).
    #[command(flatten)]
    pub mission_opts: crate::cmd_export::MissionArgs,
    /// Also render the plan to this picture (.svg or .png).
    #[arg(long, value_name = "FILE")]
    pub render: Option<PathBuf>,
}

/// Milliseconds since `t`.
fn ms(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

/// Refuses two outputs to standard output (`-o -`, the plan printed without `-o`, `--json`,
/// `--mission -`, `--render -`): they would be interleaved in one stream.
fn check_one_stdout(a: &PlanArgs) -> Result<()> {
    let mut to_stdout = Vec::new();
    match &a.output {
        Some(o) if is_std(o) => to_stdout.push("-o -"),
        None if !a.json => to_stdout.push("the plan (no -o)"),
        _ => {}
    }
    if a.json {
        to_stdout.push("--json");
    }
    if a.mission.as_deref().is_some_and(is_std) {
        to_stdout.push("--mission -");
    }
    if a.render.as_deref().is_some_and(is_std) {
        to_stdout.push("--render -");
    }
    if to_stdout.len() > 1 {
        return Err(Exit {
            code: 2,
            message: format!("{} would all go to standard output: give a file to all but one", to_stdout.join(" and ")),
        }
        .into());
    }
    Ok(())
}

/// Runs `plan`.
pub fn run(a: PlanArgs) -> Result<ExitCode> {
    if let Some(r) = &a.render {
        // Fail early, before planning, on a picture name we cannot write.
        agri_render::Format::from_path(r)?;
    }
    // Every option is checked before the field is read: a bad option is refused at once.
    a.opts.base_config()?;
    if a.mission.is_some() {
        a.mission_opts.to_options(a.opts.speed, a.opts.transit_speed, a.opts.refill_s)?;
    }
    check_one_stdout(&a)?;
    let started = Instant::now();
    let (input, notes) = read_field_from(
        &a.field,
        &agri_core::field::ParseOptions::default()
            .with_origin(a.origin)
            .with_max_origin_distance(a.opts.max_ground_distance_m),
        a.partfield.as_deref(),
    )
    .map_err(|e| e.context(format!("{}", a.field.display())))?;
    crate::detail!("read the field {}: {:.1} ms", a.field.display(), ms(started));
    for n in &notes {
        crate::info!("note: {n}");
    }
    let mut opts = a.opts.clone();
    opts.rx_file.partfield = a.partfield.clone();
    let cfg = opts.config(&input.frame)?;
    let mopts = budget_mission_options(&a)?;
    let mut p = if a.mission.is_some() || a.mission_opts.budget.explicit() {
        // Missions within the autopilot's item budget: cut into more sorties where needed.
        plan_within_items(&input.field, &cfg, &mopts, &input.frame, a.origin)?
    } else {
        plan(&input.field, &cfg)?
    };
    crate::detail!(
        "planned: {:.1} ms ({} cells, {} swaths{})",
        ms(started),
        p.summary.n_cells,
        p.summary.n_swaths,
        p.summary.sorties.as_ref().map_or(String::new(), |s| format!(", {} sorties", s.len()))
    );
    for w in input.warnings.iter().chain(&p.summary.warnings) {
        crate::info!("agri-cli: warning: {}: {w}", a.field.display());
    }
    p.summary.warnings.splice(0..0, input.warnings.iter().cloned());
    let text = plan_geojson_text(&p, &input.frame);
    if let Some(out) = &a.output {
        write_atomic(out, text.as_bytes())?;
        crate::detail!("wrote the plan {}: {:.1} ms", out.display(), ms(started));
    }
    if let Some(m) = &a.mission {
        crate::cmd_export::write_missions(
            m,
            &p,
            &input,
            a.origin,
            &a.mission_opts,
            a.opts.speed,
            a.opts.transit_speed,
            a.opts.clearance,
            a.opts.refill_s,
        )?;
    }
    if let Some(r) = &a.render {
        let mut o = crate::cmd_render::default_options(&a.field);
        if let Some(n) = &input.name {
            o.title = Some(n.clone());
        }
        o.clearance_m = a.opts.clearance;
        if let Some(rx) = &cfg.prescription {
            o.zones = agri_render::zones::views(rx);
        }
        crate::cmd_render::render_to_file(&input, &text, r, &o)?;
    }
    let s = &p.summary;
    if a.json {
        println!("{}", serde_json::to_string(s)?);
    } else {
        if a.output.is_none() {
            println!("{text}");
        }
        crate::info!(
            "{}: {:.2} ha sprayable, {} cells, {} swaths, coverage {:.2} %, overlap {:.2} %, outside {:.3} %, path {:.0} m, {:.0} s, planned in {:.2} ms",
            a.field.display(),
            s.sprayable_area_m2 / 1e4,
            s.n_cells,
            s.n_swaths,
            s.coverage_pct,
            s.overlap_pct,
            s.outside_spray_pct,
            s.path_length_m,
            s.est_time_s,
            s.plan_ms
        );
        if let (Some(m), Some(r)) = (s.makespan_s, s.makespan_ratio) {
            let closest =
                s.min_separation_m.map_or("never airborne together".to_string(), |d| format!("closest {d:.1} m apart"));
            crate::info!(
                "{} aircraft: last lands after {m:.0} s ({r:.3} × the lower bound), {closest}",
                a.opts.vehicles
            );
        }
        if let Some(rows) = &s.sorties {
            let most = |f: fn(&agri_core::SortieSummary) -> f64| rows.iter().map(f).fold(0.0, f64::max);
            crate::info!(
                "{} sorties: up to {:.2} L and {:.1} min each; {:.0} s with the refills",
                rows.len(),
                most(|r| r.volume_l),
                most(|r| r.flight_time_s) / 60.0,
                s.est_time_s
            );
        }
        if let (Some(v), Some(zones)) = (s.volume_l, &s.zones) {
            crate::info!("prescription: {v:.2} L planned");
            for z in zones {
                crate::info!(
                    "  {}: {:.2} L/ha over {:.2} ha, {:.2} L prescribed, {:.2} L planned",
                    z.name,
                    z.rate_l_ha,
                    z.area_m2 / 1e4,
                    z.prescribed_l,
                    z.planned_l
                );
            }
        }
    }
    Ok(ExitCode::SUCCESS)
}

/// The mission options the plan is cut to. Without `--mission` no mission is written and only
/// its items are counted, which the sprayer does not change: a PX4 profile with the default
/// DO_SPRAYER (which PX4 lacks) counts with a servo, as `agriplan.plan` and the C API do, instead
/// of refusing a plan that writes no mission.
fn budget_mission_options(a: &PlanArgs) -> Result<agri_core::mission::MissionOptions> {
    let mut m = a.mission_opts.clone();
    if a.mission.is_none()
        && matches!(m.sprayer, crate::cmd_export::SprayerArg::Sprayer)
        && m.budget.autopilot() == agri_core::mission::Autopilot::Px4
    {
        m.sprayer = crate::cmd_export::SprayerArg::Servo;
    }
    Ok(m.to_options(a.opts.speed, a.opts.transit_speed, a.opts.refill_s)?)
}
