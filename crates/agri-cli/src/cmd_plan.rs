//! `agri-cli plan`: plan a field and write the plan GeoJSON.

use crate::common::{parse_pair, read_field, write_atomic};
use agri_core::io::plan_geojson::plan_to_geojson;
use agri_core::plan::{plan, Algorithm, PlanConfig};
use agri_core::swath::direction::DirectionCost;
use anyhow::Result;
use clap::{Args, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;

/// Planner choice on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum AlgoArg {
    /// Modified boustrophedon over an exact cell decomposition.
    Boustrophedon,
    /// The paper's grid point-based planner with discriminant filtering.
    Grid,
}

/// Direction cost on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum CostArg {
    /// Estimated mission time (spray and turns).
    Time,
    /// The paper's eq. (21): Σ over cells of the extents along and across the direction.
    Eq21,
}

/// Options of `plan`.
#[derive(Args, Debug)]
pub struct PlanArgs {
    /// Field file (GeoJSON).
    pub field: PathBuf,
    /// Planner.
    #[arg(long, value_enum, default_value = "boustrophedon")]
    pub algo: AlgoArg,
    /// Spray width R, metres.
    #[arg(long, default_value_t = 5.0, allow_negative_numbers = true)]
    pub width: f64,
    /// Spray speed, m/s.
    #[arg(long, default_value_t = 5.0, allow_negative_numbers = true)]
    pub speed: f64,
    /// Transit speed (nozzles off), m/s.
    #[arg(long, default_value_t = 8.0, allow_negative_numbers = true)]
    pub transit_speed: f64,
    /// Turn radius, m (0: stop and turn on the spot).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub turn_radius: f64,
    /// Distance kept from obstacles, m.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    pub clearance: f64,
    /// Fixed driving direction, degrees clockwise from north (default: searched).
    #[arg(long, allow_negative_numbers = true)]
    pub angle: Option<f64>,
    /// Cost that chooses the driving direction.
    #[arg(long, value_enum, default_value = "time")]
    pub direction_cost: CostArg,
    /// Grid planner accuracy: grid points are R/Div apart (a larger Div is finer and slower).
    #[arg(long, default_value_t = 2)]
    pub div: u32,
    /// Headland passes flown first around the rim.
    #[arg(long, default_value_t = 1)]
    pub headland: u32,
    /// Take-off and landing point, lon,lat (x,y for a local field): once for a home every aircraft
    /// shares, or once per aircraft (as many times as --vehicles).
    #[arg(long, value_parser = parse_pair, allow_hyphen_values = true)]
    pub home: Vec<[f64; 2]>,
    /// Number of aircraft sharing the field (each flies its own band; take-offs are staggered so
    /// that they keep --separation).
    #[arg(long, default_value_t = 1)]
    pub vehicles: u32,
    /// Smallest distance kept between two aircraft at every instant, m (0: not kept).
    #[arg(long, default_value_t = agri_core::route::fleet::DEFAULT_SEPARATION_M)]
    pub separation: f64,
    /// Tank capacity, litres: cut the mission into sorties that each fit the tank.
    #[arg(long)]
    pub tank_l: Option<f64>,
    /// Application rate, litres per hectare (with --tank-l).
    #[arg(long, default_value_t = 20.0)]
    pub rate_l_ha: f64,
    /// Flight time per battery, minutes: cut the mission into sorties that each fit it.
    #[arg(long)]
    pub endurance_min: Option<f64>,
    /// Share of the endurance kept in the battery at landing, 0 to 1.
    #[arg(long, default_value_t = 0.2)]
    pub reserve: f64,
    /// Time on the ground between two sorties (refill and battery swap), s.
    #[arg(long, default_value_t = 120.0)]
    pub refill_s: f64,
    /// Refill point, lon,lat (x,y for a local field): every sortie takes off and lands there
    /// (default: --home, else the mission start).
    #[arg(long, value_parser = parse_pair, allow_hyphen_values = true)]
    pub refill: Option<[f64; 2]>,
    /// Origin of the local frame, lon,lat (default: the field's properties.origin, or its centre).
    #[arg(long, value_parser = parse_pair, allow_hyphen_values = true)]
    pub origin: Option<[f64; 2]>,
    /// Most field vertices accepted.
    #[arg(long, default_value_t = agri_core::limits::DEFAULT_MAX_VERTICES)]
    pub max_vertices: usize,
    /// Most swath rows accepted.
    #[arg(long, default_value_t = agri_core::limits::DEFAULT_MAX_ROWS)]
    pub max_rows: usize,
    /// Most waypoints accepted.
    #[arg(long, default_value_t = agri_core::limits::DEFAULT_MAX_WAYPOINTS)]
    pub max_waypoints: usize,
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

/// Runs `plan`.
pub fn run(a: PlanArgs) -> Result<ExitCode> {
    if let Some(r) = &a.render {
        // Fail early, before planning, on a picture name we cannot write.
        agri_render::Format::from_path(r)?;
    }
    let input = read_field(&a.field, a.origin)?;
    let mut cfg = PlanConfig::new(a.width);
    cfg.algorithm = match a.algo {
        AlgoArg::Boustrophedon => Algorithm::Boustrophedon,
        AlgoArg::Grid => Algorithm::Grid,
    };
    cfg.div = a.div;
    cfg.speed_mps = a.speed;
    cfg.transit_speed_mps = a.transit_speed;
    cfg.turn_radius_m = a.turn_radius;
    cfg.clearance_m = a.clearance;
    cfg.angle_deg = a.angle;
    cfg.direction_cost = match a.direction_cost {
        CostArg::Time => DirectionCost::Time,
        CostArg::Eq21 => DirectionCost::Eq21,
    };
    cfg.headland = a.headland;
    cfg.max_vertices = a.max_vertices;
    cfg.max_rows = a.max_rows;
    cfg.max_waypoints = a.max_waypoints;
    (cfg.tank_l, cfg.rate_l_ha, cfg.endurance_min, cfg.reserve, cfg.refill_s) =
        (a.tank_l, a.rate_l_ha, a.endurance_min, a.reserve, a.refill_s);
    if a.refill.is_some() && a.tank_l.is_none() && a.endurance_min.is_none() {
        // The library ignores a refill point without limits; on the command line it is a mistake.
        anyhow::bail!(agri_core::AgriError::option("refill", "is used only with sorties: give --tank-l or --endurance-min too"));
    }
    cfg.refill = a.refill.map(|r| input.frame.to_local(geo::Coord { x: r[0], y: r[1] }));
    let homes: Vec<geo::Coord<f64>> = a.home.iter().map(|h| input.frame.to_local(geo::Coord { x: h[0], y: h[1] })).collect();
    match homes.as_slice() {
        [] => {}
        [h] => cfg.home = Some(*h),
        _ => cfg.homes = homes,
    }
    cfg.vehicles = a.vehicles;
    cfg.separation_m = a.separation;
    let p = plan(&input.field, &cfg)?;
    let doc = plan_to_geojson(&p, &input.frame);
    let text = serde_json::to_string(&doc)?;
    if let Some(out) = &a.output {
        write_atomic(out, text.as_bytes())?;
    }
    if let Some(m) = &a.mission {
        crate::cmd_export::write_missions(m, &p, &input, a.origin, &a.mission_opts, a.speed, a.transit_speed)?;
    }
    if let Some(r) = &a.render {
        let mut o = crate::cmd_render::default_options(&a.field);
        if let Some(n) = &input.name {
            o.title = Some(n.clone());
        }
        o.clearance_m = a.clearance;
        crate::cmd_render::render_to_file(&input, &text, r, &o)?;
    }
    let s = &p.summary;
    if a.json {
        println!("{}", serde_json::to_string(s)?);
    } else {
        if a.output.is_none() {
            println!("{text}");
        }
        eprintln!(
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
            let closest = s.min_separation_m.map_or("never airborne together".to_string(), |d| format!("closest {d:.1} m apart"));
            eprintln!("{} aircraft: last lands after {m:.0} s ({r:.3} × the lower bound), {closest}", a.vehicles);
        }
        if let Some(rows) = &s.sorties {
            let most = |f: fn(&agri_core::path::SortieSummary) -> f64| rows.iter().map(f).fold(0.0, f64::max);
            eprintln!(
                "{} sorties: up to {:.2} L and {:.1} min each; {:.0} s with the refills",
                rows.len(),
                most(|r| r.volume_l),
                most(|r| r.flight_time_s) / 60.0,
                s.est_time_s
            );
        }
    }
    Ok(ExitCode::SUCCESS)
}
