//! `agri-cli check`: the independent checker on any plan that follows the output contract, or on
//! mission files (`--mission`: QGroundControl `.plan`, MAVLink WPL) with their budgets and fences.

use crate::common::{parse_pair, read_field, read_text, Exit};
use agri_core::check::mission_in::read_mission;
use agri_core::check::missions::{check_missions, MissionCheckOptions};
use agri_core::check::{check, check_separation, CheckOptions};
use agri_core::field::LocalFrame;
use agri_core::io::plan_in::parse_plan_geojson;
use agri_core::mission::fence::{FenceLimits, DEFAULT_FENCE_MARGIN_M};
use anyhow::Result;
use clap::Args;
use std::path::PathBuf;
use std::process::ExitCode;

/// Options of `check`.
#[derive(Args, Debug)]
pub struct CheckArgs {
    /// Field file (GeoJSON).
    pub field: PathBuf,
    /// Plan file (GeoJSON); not with --mission.
    #[arg(required_unless_present = "mission", conflicts_with = "mission")]
    pub plan: Option<PathBuf>,
    /// Mission files to check instead of a plan (QGroundControl .plan or MAVLink .waypoints),
    /// all together (one per vehicle or sortie): coverage, outside, obstacle crossings from the
    /// NAV and sprayer items, and each file's items and fence. Needs --width.
    #[arg(long, num_args = 1..)]
    pub mission: Vec<PathBuf>,
    /// With --mission: distance every waypoint and home must keep inside the inclusion fence, m.
    #[arg(long, default_value_t = DEFAULT_FENCE_MARGIN_M, allow_negative_numbers = true)]
    pub fence_margin: f64,
    /// With --mission: vertices allowed per fence polygon (ArduPilot stores the count in a byte).
    #[arg(long, default_value_t = FenceLimits::ARDUPILOT.per_polygon)]
    pub fence_max_vertices: usize,
    /// With --mission: fence points allowed in all (a polygon costs its vertices + 1, a circle 2;
    /// 69 fit ArduCopter's 560 bytes of fence storage without SD).
    #[arg(long, default_value_t = FenceLimits::ARDUPILOT.total)]
    pub fence_points: usize,
    /// With --mission: mission items allowed per file (default: counted, not limited).
    #[arg(long)]
    pub max_items: Option<usize>,
    /// With --mission on a field in local metres: lon,lat of its (0, 0).
    #[arg(long, value_parser = parse_pair, allow_negative_numbers = true)]
    pub origin: Option<[f64; 2]>,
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
    /// Farthest a transit line may start or end off the field (a take-off, landing or refill
    /// point), m. Default: the plan's own (`summary.max_ground_distance_m`, written by `plan
    /// --max-ground-distance-m`), else 5000.
    #[arg(long)]
    pub max_ground_distance_m: Option<f64>,
    /// A prescription map (GeoJSON zones with rate_l_ha, a Shapefile, an ISOXML task): rebuild the applied rate from the plan's
    /// spray lines on a grid and report, per zone and in all, the mean absolute rate error and
    /// the share of the area within ±10 % of its rate.
    #[arg(long, conflicts_with = "mission")]
    pub prescription: Option<PathBuf>,
    /// How the prescription file is read (its rate attribute, product density, ISOXML task).
    #[command(flatten)]
    pub rx_file: crate::rx_args::RxFileArgs,
    /// With --prescription: the rate outside every zone, and of spray lines that carry no
    /// rate_l_ha, litres per hectare.
    #[arg(long, default_value_t = agri_core::config::DEFAULT_RATE_L_HA)]
    pub rate_l_ha: f64,
    /// With --prescription: the area outside every zone is prescribed --rate-l-ha (rate) or 0 (skip).
    #[arg(long, default_value = "rate", value_parser = ["rate", "skip"])]
    pub outside_zones: String,
    /// With --prescription: the grid cell, m.
    #[arg(long, default_value_t = agri_core::check::rates::DEFAULT_RATE_CELL_M)]
    pub rate_cell: f64,
    /// Buffer around each sensitive area of the field that carries no `buffer_m` of its own, m.
    /// Default: the plan's own (`summary.buffers.buffer_m`), else 10.
    #[arg(long, conflicts_with = "mission", allow_negative_numbers = true)]
    pub buffer_m: Option<f64>,
    /// Drift per m/s of wind, m. Default: the plan's own (`summary.buffers.drift_m_per_mps`),
    /// else 2.
    #[arg(long, conflicts_with = "mission", allow_negative_numbers = true)]
    pub drift_m_per_mps: Option<f64>,
    /// Where the wind blew from, degrees clockwise from north, for the drift towards sensitive
    /// areas (with --wind-mps). Default: the plan's own (`summary.wind`), else no wind.
    #[arg(long, requires = "wind_mps", allow_negative_numbers = true, conflicts_with = "mission")]
    pub wind_from: Option<f64>,
    /// The wind's speed, m/s (with --wind-from).
    #[arg(long, requires = "wind_from", conflicts_with = "mission", allow_negative_numbers = true)]
    pub wind_mps: Option<f64>,
    /// Print the report as one JSON object.
    #[arg(long)]
    pub json: bool,
}

/// The rate check of `--prescription`, if given.
fn rate_report(
    a: &CheckArgs,
    input: &agri_core::field::FieldInput,
    doc: &agri_core::io::plan_in::PlanDoc,
    width: Option<f64>,
) -> Result<Option<agri_core::check::rates::RateReport>> {
    use agri_core::check::rates::{check_rates, RateLine};
    a.rx_file.check_used(a.prescription.as_deref())?;
    let Some(path) = &a.prescription else { return Ok(None) };
    let rx = a.rx_file.read(path, &input.frame)?;
    let outside: agri_core::config::OutsideZones = a.outside_zones.parse()?;
    if !(a.rate_l_ha.is_finite() && a.rate_l_ha > 0.0) {
        return Err(
            Exit { code: 2, message: format!("--rate-l-ha must be a positive number, got {}", a.rate_l_ha) }.into()
        );
    }
    let mut lines = Vec::new();
    for (i, l) in doc.lines.iter().enumerate() {
        if l.kind != agri_core::SegmentKind::Spray {
            continue;
        }
        let Some(w) = l.width_m.or(width) else {
            return Err(Exit { code: 2, message: "a spray line carries no width: give --width".into() }.into());
        };
        let rate = doc.line_rates.get(i).copied().flatten().unwrap_or(a.rate_l_ha);
        lines.push(RateLine { points: l.line.0.clone(), width_m: w, rate_l_ha: rate });
    }
    Ok(Some(check_rates(&input.field, &lines, &rx, outside, a.rate_l_ha, a.rate_cell)?))
}

/// The buffer check of the field's sensitive areas (none without any): the buffer, drift and
/// wind from the options, else the plan's own summary, else the defaults.
fn buffer_report(
    a: &CheckArgs,
    input: &agri_core::field::FieldInput,
    doc: &agri_core::io::plan_in::PlanDoc,
    width: Option<f64>,
) -> Result<Vec<agri_core::check::buffers::BufferCheck>> {
    use agri_core::check::buffers::{check_buffers, BufferOptions};
    if input.field.sensitive.is_empty() {
        return Ok(vec![]);
    }
    let (own_buffer, own_drift) = doc.buffer_settings();
    let buffer_m = a.buffer_m.or(own_buffer).unwrap_or(agri_core::sensitive::DEFAULT_BUFFER_M);
    let per_mps = a.drift_m_per_mps.or(own_drift).unwrap_or(agri_core::sensitive::DEFAULT_DRIFT_M_PER_MPS);
    let wind = match (a.wind_from, a.wind_mps) {
        (Some(from_deg), Some(speed_mps)) => Some(agri_core::wind::Wind { from_deg, speed_mps }),
        _ => doc.wind(),
    };
    let opts = BufferOptions::new(buffer_m, per_mps, wind)?;
    Ok(check_buffers(&input.field, &doc.lines, width, &opts)?)
}

/// Prints the buffer check's rows.
fn print_buffers(rows: &[agri_core::check::buffers::BufferCheck]) {
    let m = |d: Option<f64>| d.map(|d| format!("{d:.2} m")).unwrap_or_else(|| "nothing sprayed".into());
    for r in rows {
        let drift = if r.drift_m > 0.0 {
            format!(", {} from where it may drift ({:.2} m)", m(r.least_drift_distance_m), r.drift_m)
        } else {
            String::new()
        };
        println!(
            "{}: spray {} away{drift}; buffer {} m {}",
            r.area,
            m(r.least_distance_m),
            r.buffer_m,
            if r.holds { "holds" } else { "BROKEN" }
        );
    }
}

/// Prints the rate check's rows.
fn print_rates(r: &agri_core::check::rates::RateReport) {
    println!(
        "rates on a {} m grid: planned {:.2} L, prescribed {:.2} L over the sprayable area",
        r.cell_m, r.planned_l, r.prescribed_l
    );
    for z in r.zones.iter().chain(std::iter::once(&r.all)) {
        println!(
            "{}: {:.2} L/ha over {:.0} m², mean abs error {:.2} L/ha, within ±10 % {:.2} % (sprayed once {:.2} %), sprayed {:.2} %, overlap {:.2} %",
            z.name, z.rate_l_ha, z.area_m2, z.mean_abs_error_l_ha, z.within_10pct, z.within_10pct_sprayed_once, z.sprayed_pct, z.overlap_pct
        );
    }
}

/// The vehicle a mission file is for, from `_v<N>` in its name (as `export` names them), else 0.
fn vehicle_of(p: &std::path::Path) -> u32 {
    let stem = p.file_stem().map(|s| s.to_string_lossy().to_string()).unwrap_or_default();
    stem.rsplit("_v")
        .next()
        .filter(|_| stem.contains("_v"))
        .map(|t| t.chars().take_while(char::is_ascii_digit).collect::<String>())
        .and_then(|d| d.parse().ok())
        .unwrap_or(0)
}

/// Runs `check --mission`; exit 1 on a budget or safety breach.
fn run_missions(a: &CheckArgs) -> Result<ExitCode> {
    let input = read_field(&a.field, a.origin)?;
    let frame = match (input.frame, a.origin) {
        (LocalFrame::Local, Some(o)) => LocalFrame::Geodetic { origin: o },
        (LocalFrame::Local, None) => {
            return Err(Exit {
                code: 2,
                message: "the field is in local metres; mission files are lon/lat: give --origin lon,lat".into(),
            }
            .into())
        }
        (f, _) => f,
    };
    let Some(width_m) = a.width else {
        return Err(Exit { code: 2, message: "mission files carry no spray width: give --width".into() }.into());
    };
    let mut files = Vec::new();
    for p in &a.mission {
        let name = p.display().to_string();
        let m = read_mission(&read_text(p)?, &name)?;
        files.push((name, m, vehicle_of(p)));
    }
    let opts = MissionCheckOptions {
        width_m,
        clearance_m: a.clearance,
        margin_m: a.fence_margin,
        limits: FenceLimits { per_polygon: a.fence_max_vertices, total: a.fence_points },
        max_items: a.max_items,
    };
    let rep = check_missions(&input.field, &frame, &files, &opts)?;
    for w in &rep.warnings {
        crate::info!("agri-cli: warning: {w}");
    }
    if a.json {
        println!("{}", serde_json::to_string(&rep)?);
    } else {
        let c = &rep.check;
        println!(
            "coverage {:.3} %, overlap {:.3} %, outside {:.3} %, path {:.1} m (spray {:.1}), obstacle crossings {}, outside field {:.2} m",
            c.coverage_pct, c.overlap_pct, c.outside_spray_pct, c.path_length_m, c.spray_length_m, c.obstacle_crossings, c.outside_field_path_m
        );
        for f in &rep.files {
            let margin = f.min_fence_margin_m.map(|d| format!(", closest to the fence {d:.2} m")).unwrap_or_default();
            println!(
                "{}: {} items, fence {} polygons ({:?} vertices, {} in all), {} circles, {} fence points{margin}",
                f.name,
                f.items,
                f.fence_polygon_vertices.len(),
                f.fence_polygon_vertices,
                f.fence_vertices,
                f.exclusion_circles,
                f.fence_points
            );
        }
        for e in &c.errors {
            println!("error: {e}");
        }
    }
    Ok(if rep.check.errors.is_empty() { ExitCode::SUCCESS } else { ExitCode::from(1) })
}

/// Runs `check`; exit 1 when the plan has errors.
pub fn run(a: CheckArgs) -> Result<ExitCode> {
    let Some(plan) = a.plan.as_ref().filter(|_| a.mission.is_empty()) else {
        return run_missions(&a);
    };
    crate::common::one_stdin(&[&a.field, plan])?;
    let input = read_field(&a.field, None)?;
    let text = read_text(plan)?;
    let doc = parse_plan_geojson(&text, &input.frame)?;
    let mut opts = CheckOptions::DEFAULT;
    opts.width_m = a.width.or(doc.width_m);
    opts.clearance_m = a.clearance;
    let own_ground =
        doc.properties.get("summary").and_then(|s| s.get("max_ground_distance_m")).and_then(|v| v.as_f64());
    if let Some(g) = a.max_ground_distance_m.or(own_ground) {
        opts.max_ground_distance_m = g;
    }
    let mut rep = check(&input.field, &doc.lines, &opts)?;
    let rates = rate_report(&a, &input, &doc, opts.width_m)?;
    let buffers = buffer_report(&a, &input, &doc, opts.width_m)?;
    rep.errors.extend(buffers.iter().filter_map(|b| b.error()));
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
            if let Some(r) = &rates {
                m.insert("rates".into(), serde_json::to_value(r)?);
            }
            if !buffers.is_empty() {
                m.insert("buffers".into(), serde_json::to_value(&buffers)?);
            }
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
        if let Some(r) = &rates {
            print_rates(r);
        }
        print_buffers(&buffers);
        for e in &rep.errors {
            println!("error: {e}");
        }
    }
    Ok(if rep.errors.is_empty() { ExitCode::SUCCESS } else { ExitCode::from(1) })
}
