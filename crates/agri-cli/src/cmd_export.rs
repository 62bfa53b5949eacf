//! `agri-cli export`: a plan GeoJSON as mission files for real aircraft (QGroundControl `.plan`,
//! MAVLink `QGC WPL 110` waypoints, KML, CSV), one file per vehicle.
//!
//! Also [`write_missions`], which `agri-cli plan --mission FILE` calls with the plan in memory.

use crate::common::{parse_pair, read_field, read_text, write_atomic, Exit};
use agri_core::config as spec;
use agri_core::field::FieldInput;
use agri_core::mission::fence::{fence_points, geofence_for_plan, FenceOptions, PlanFence, DEFAULT_FENCE_MARGIN_M};
use agri_core::mission::options as ms;
use agri_core::mission::read::{plan_geo_from_geojson, plan_geo_from_plan, PlanReadOptions};
use agri_core::mission::{
    build_missions, csv, kml, parse_start_at, qgc, wpl, Airframe, AltitudeFrame, GeoFence, Mission, MissionEnd,
    MissionOptions, PlanGeo, SprayerControl,
};
use agri_core::Plan;
use anyhow::Result;
use clap::{Args, ValueEnum};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Mission file formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MissionFormat {
    /// QGroundControl `.plan` (JSON).
    Qgc,
    /// MAVLink waypoint file `QGC WPL 110` (`.waypoints`), as Mission Planner reads it.
    Wpl,
    /// KML for Google Earth.
    Kml,
    /// CSV of waypoints: lat, lon, alt, speed, spray, t_s.
    Csv,
}

impl MissionFormat {
    /// The format named by a file's extension: `.plan`, `.waypoints` (or `.txt`), `.kml`, `.csv`.
    pub fn from_path(p: &Path) -> Option<Self> {
        match p.extension()?.to_str()?.to_ascii_lowercase().as_str() {
            "plan" => Some(MissionFormat::Qgc),
            "waypoints" | "txt" => Some(MissionFormat::Wpl),
            "kml" => Some(MissionFormat::Kml),
            "csv" => Some(MissionFormat::Csv),
            _ => None,
        }
    }
}

/// How the spray is switched, on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum SprayerArg {
    /// MAV_CMD_DO_SPRAYER (216), param1 1/0.
    Sprayer,
    /// MAV_CMD_DO_SET_SERVO (183) on --servo-channel with --pwm-on / --pwm-off.
    Servo,
    /// MAV_CMD_DO_SET_RELAY (181) on --relay.
    Relay,
    /// MAV_CMD_DO_SET_ACTUATOR (187) on --actuator (PX4's generic actuator).
    Actuator,
}

/// End of the mission, on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum EndArg {
    /// Land at the last waypoint (home, when the plan has one).
    Land,
    /// Return to launch (a straight line home, not checked against obstacles).
    Rtl,
}

/// Airframe (MAV_TYPE), on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum VehicleArg {
    /// Quadrotor (2).
    Quad,
    /// Helicopter (4).
    Heli,
    /// Hexarotor (13).
    Hexa,
    /// Octorotor (14).
    Octo,
}

/// The altitude frame, on the command line.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum AltitudeFrameArg {
    /// Above home: MAV_FRAME_GLOBAL_RELATIVE_ALT (3).
    Relative,
    /// Above the terrain: MAV_FRAME_GLOBAL_TERRAIN_ALT (10).
    Terrain,
}

/// Mission options shared by `export` and `plan --mission` (no name clashes with `plan`'s).
#[derive(Args, Debug, Clone)]
pub struct MissionArgs {
    /// Flight altitude above home (take-off point), metres.
    #[arg(long = ms::ALTITUDE.name, help = ms::ALTITUDE.help, default_value_t = ms::DEFAULT_ALTITUDE_M,
        allow_negative_numbers = true)]
    pub altitude: f64,
    /// How the mission switches the spray.
    #[arg(long = ms::SPRAYER.name, help = ms::SPRAYER.help, value_enum, default_value = ms::SPRAYER_NAMES[0])]
    pub sprayer: SprayerArg,
    /// Servo output for --sprayer servo.
    #[arg(long = ms::SERVO_CHANNEL.name, help = ms::SERVO_CHANNEL.help, default_value_t = ms::DEFAULT_SERVO_CHANNEL)]
    pub servo_channel: u16,
    /// PWM with the nozzles open, µs (--sprayer servo).
    #[arg(long = ms::PWM_ON.name, help = ms::PWM_ON.help, default_value_t = ms::DEFAULT_PWM_ON)]
    pub pwm_on: u16,
    /// PWM with the nozzles closed, µs (--sprayer servo).
    #[arg(long = ms::PWM_OFF.name, help = ms::PWM_OFF.help, default_value_t = ms::DEFAULT_PWM_OFF)]
    pub pwm_off: u16,
    /// Relay number for --sprayer relay.
    #[arg(long = ms::RELAY.name, help = ms::RELAY.help, default_value_t = ms::DEFAULT_RELAY)]
    pub relay: u16,
    /// Actuator set for --sprayer actuator.
    #[arg(long = ms::ACTUATOR.name, help = ms::ACTUATOR.help, default_value_t = u64::from(ms::DEFAULT_ACTUATOR))]
    pub actuator: u64,
    /// How the mission ends.
    #[arg(long = ms::END.name, help = ms::END.help, value_enum, default_value = ms::END_NAMES[0])]
    pub end: EndArg,
    /// Airframe (the .plan's vehicleType).
    #[arg(long = ms::VEHICLE_TYPE.name, help = ms::VEHICLE_TYPE.help, value_enum, default_value = ms::AIRFRAME_NAMES[0])]
    pub vehicle_type: VehicleArg,
    /// Altitude frame: relative to home or above the terrain.
    #[arg(long = ms::ALTITUDE_FRAME.name, help = ms::ALTITUDE_FRAME.help, value_enum,
        default_value = ms::ALTITUDE_FRAME_NAMES[0])]
    pub altitude_frame: AltitudeFrameArg,
    /// UTC time HH:MM:SS at which the plan's clock starts.
    #[arg(long = ms::START_AT.name, help = ms::START_AT.help, value_name = "HH:MM:SS")]
    pub start_at: Option<String>,
    /// Autopilot profile and mission budgets.
    #[command(flatten)]
    pub budget: crate::plan_opts::BudgetArgs,
    /// Mission format; default from the output file's extension.
    #[arg(long, value_enum)]
    pub format: Option<MissionFormat>,
    /// Distance kept between the inclusion geofence and the field, the path, home and every
    /// refill or landing point, m.
    #[arg(long = ms::FENCE_MARGIN.name, help = ms::FENCE_MARGIN.help, default_value_t = DEFAULT_FENCE_MARGIN_M,
        allow_negative_numbers = true)]
    pub fence_margin: f64,
}

impl MissionArgs {
    /// The mission options, with the speeds used where the plan gives none and the refill time
    /// between sorties (for the holds of later sorties).
    pub fn to_options(&self, spray_speed_mps: f64, transit_speed_mps: f64, refill_s: f64) -> Result<MissionOptions> {
        let sprayer = match self.sprayer {
            SprayerArg::Sprayer => SprayerControl::Sprayer,
            SprayerArg::Servo => SprayerControl::servo(self.servo_channel, self.pwm_on, self.pwm_off)?,
            SprayerArg::Relay => SprayerControl::Relay { instance: self.relay },
            SprayerArg::Actuator => SprayerControl::actuator(self.actuator)?,
        };
        let airframe = match self.vehicle_type {
            VehicleArg::Quad => Airframe::Quad,
            VehicleArg::Heli => Airframe::Heli,
            VehicleArg::Hexa => Airframe::Hexa,
            VehicleArg::Octo => Airframe::Octo,
        };
        let o = MissionOptions {
            altitude_m: self.altitude,
            spray_speed_mps,
            transit_speed_mps,
            sprayer,
            end: match self.end {
                EndArg::Land => MissionEnd::Land,
                EndArg::Rtl => MissionEnd::ReturnToLaunch,
            },
            autopilot: self.budget.autopilot(),
            vehicle_type: airframe.mav_type(),
            max_items: self.budget.max_items(),
            path_tolerance_m: self.budget.path_tolerance,
            altitude_frame: match self.altitude_frame {
                AltitudeFrameArg::Relative => AltitudeFrame::Relative,
                AltitudeFrameArg::Terrain => AltitudeFrame::Terrain,
            },
            start_at_s: self.start_at.as_deref().map(parse_start_at).transpose()?,
            refill_s,
            ..MissionOptions::default()
        };
        o.validate()?;
        Ok(o)
    }
}

/// Options of `export`.
#[derive(Args, Debug)]
pub struct ExportArgs {
    /// Plan GeoJSON (from `agri-cli plan`, or any plan that follows the output contract).
    pub plan: PathBuf,
    /// Output file; with several vehicles, one file each: NAME_v0.EXT, NAME_v1.EXT, ...; with
    /// sorties one file each: NAME_s0.EXT, ... (NAME_v0_s0.EXT with both; KML holds them all in one).
    #[arg(short, long)]
    pub output: PathBuf,
    /// The field GeoJSON the plan was made for: its boundary becomes the geofence's inclusion
    /// polygon and its type B obstacles exclusions (and KML draws them).
    #[arg(long)]
    pub field: Option<PathBuf>,
    /// Origin lon,lat of a plan (and field) in local metres (properties.crs = "local").
    #[arg(long, value_parser = parse_pair, allow_negative_numbers = true)]
    pub origin: Option<[f64; 2]>,
    /// Spray speed where the plan gives none, m/s.
    #[arg(long, default_value_t = spec::DEFAULT_SPEED_MPS)]
    pub speed: f64,
    /// Transit speed where the plan gives none, m/s.
    #[arg(long, default_value_t = spec::DEFAULT_TRANSIT_SPEED_MPS)]
    pub transit_speed: f64,
    /// Clearance the plan keeps from obstacles, m (the plan's `--clearance`): exclusion fences
    /// lie within half of it from their obstacle.
    #[arg(long, default_value_t = spec::DEFAULT_CLEARANCE_M, allow_negative_numbers = true)]
    pub clearance: f64,
    /// Time on the ground between two sorties, s, as the plan was made with: a later sortie's
    /// NAV_DELAY is its hold beyond it.
    #[arg(long, default_value_t = spec::DEFAULT_REFILL_S)]
    pub refill_s: f64,
    /// Mission options.
    #[command(flatten)]
    pub mission: MissionArgs,
}

/// The path of the file of vehicle `v`'s sortie `sortie`: `NAME_v{v}.EXT` when there are several
/// vehicles, `NAME_s{k}.EXT` per sortie, `NAME_v{v}_s{k}.EXT` for both.
fn vehicle_path(out: &Path, v: u32, sortie: Option<u32>, several: bool) -> PathBuf {
    if (!several && sortie.is_none()) || crate::common::is_std(out) {
        return out.to_path_buf();
    }
    let stem = out.file_stem().map(|s| s.to_string_lossy().to_string()).unwrap_or_else(|| "mission".into());
    let mut tag = if several { format!("_v{v}") } else { String::new() };
    if let Some(k) = sortie {
        tag.push_str(&format!("_s{k}"));
    }
    let name = match out.extension() {
        Some(e) => format!("{stem}{tag}.{}", e.to_string_lossy()),
        None => format!("{stem}{tag}"),
    };
    out.with_file_name(name)
}

/// Builds the missions of `pg` and writes them to `out` in `format` (from the extension when
/// `None`); returns the files written.
pub fn write_plan_geo(
    out: &Path,
    format: Option<MissionFormat>,
    pg: &PlanGeo,
    fence: &GeoFence,
    opts: &MissionOptions,
) -> Result<Vec<PathBuf>> {
    let format = match format.or_else(|| MissionFormat::from_path(out)) {
        Some(f) => f,
        None => {
            return Err(Exit {
                code: 2,
                message: format!(
                "{}: cannot tell the mission format from the extension (.plan, .waypoints, .kml, .csv): give --format",
                out.display()
            ),
            }
            .into())
        }
    };
    type Render = fn(&Mission, &GeoFence, &MissionOptions) -> String;
    let render: Render = match format {
        MissionFormat::Qgc => |m, f, o| qgc::to_qgc_plan(m, f, o.autopilot.mav_autopilot(), o.vehicle_type),
        MissionFormat::Wpl => |m, _, _| wpl::to_wpl(m),
        MissionFormat::Csv => |m, _, _| csv::to_csv(m),
        MissionFormat::Kml => {
            // One map for all vehicles.
            let name = out.file_stem().map(|s| s.to_string_lossy().to_string()).unwrap_or_else(|| "plan".into());
            let fence_ref = (!fence.inclusion.is_empty()).then_some(fence);
            write_atomic(out, kml::to_kml(&name, pg, fence_ref, opts.altitude_m).as_bytes())?;
            return Ok(vec![out.to_path_buf()]);
        }
    };
    let missions = build_missions(pg, opts)?;
    if crate::common::is_std(out) && missions.len() > 1 {
        return Err(Exit {
            code: 2,
            message: format!(
                "-: the plan has {} missions (aircraft or sorties), one file each: give a file name, not standard output",
                missions.len()
            ),
        }
        .into());
    }
    let several = missions.iter().any(|m| Some(m.vehicle) != missions.first().map(|f| f.vehicle));
    let mut written = Vec::new();
    for m in &missions {
        let p = vehicle_path(out, m.vehicle, m.route.sortie, several);
        write_atomic(&p, render(m, fence, opts).as_bytes())?;
        let sortie = m.route.sortie.map(|k| format!(" sortie {k}")).unwrap_or_default();
        crate::info!(
            "{}: vehicle {}{sortie}: {} mission items, {} waypoints, {} spray runs",
            p.display(),
            m.vehicle,
            m.items.len(),
            m.route.waypoints.len(),
            m.n_spray_on
        );
        written.push(p);
    }
    Ok(written)
}

/// The plan's geofence ([`geofence_for_plan`]) with `args.fence_margin` and `clearance_m`; prints
/// a line of its size and a warning for each obstacle left out to stderr.
pub fn plan_fence(
    input: &FieldInput,
    origin: Option<[f64; 2]>,
    pg: &PlanGeo,
    args: &MissionArgs,
    width_m: f64,
    clearance_m: f64,
) -> Result<GeoFence> {
    let opts = FenceOptions { margin_m: args.fence_margin, clearance_m, width_m, limits: args.budget.fence_budget() };
    let PlanFence { fence, field_vertices, warnings } =
        geofence_for_plan(&input.field, &input.frame, origin, pg, &opts)?;
    for w in &warnings {
        crate::info!("agri-cli: warning: {w}");
    }
    crate::info!(
        "geofence: inclusion {} vertices (field boundary {field_vertices}), {} exclusion polygons, {} exclusion circles, {} of {} fence points",
        fence.inclusion.iter().map(Vec::len).sum::<usize>(),
        fence.exclusion.len(),
        fence.exclusion_circles.len(),
        fence_points(&fence),
        opts.limits.total
    );
    Ok(fence)
}

/// For `agri-cli plan ... --mission FILE`: writes the missions of a plan in memory.
///
/// `input` is the field as `read_field` gave it (its boundary and type B obstacles make the
/// geofence, see [`plan_fence`]; type A / B by the plan's width; its frame maps the plan to
/// lon/lat), `origin` the `--origin` given (needed only for a field in local metres),
/// `clearance_m` the plan's clearance from obstacles. The format comes from `args.format` or FILE's
/// extension; several vehicles give one file each (`NAME_v0.EXT`, ...), and so do sorties
/// (`NAME_s0.EXT`, `NAME_v0_s0.EXT` with several vehicles). Returns the files written.
pub fn write_missions(
    out: &Path,
    plan: &Plan,
    input: &FieldInput,
    origin: Option<[f64; 2]>,
    args: &MissionArgs,
    spray_speed_mps: f64,
    transit_speed_mps: f64,
    clearance_m: f64,
    refill_s: f64,
) -> Result<Vec<PathBuf>> {
    let opts = args.to_options(spray_speed_mps, transit_speed_mps, refill_s)?;
    let pg = plan_geo_from_plan(plan, &input.frame, origin)?;
    let fence = plan_fence(input, origin, &pg, args, plan.width_m, clearance_m)?;
    write_plan_geo(out, args.format, &pg, &fence, &opts)
}

/// Runs `export`.
pub fn run(a: ExportArgs) -> Result<ExitCode> {
    if let Some(f) = &a.field {
        crate::common::one_stdin(&[&a.plan, f])?;
    }
    let text = read_text(&a.plan)?;
    let pg = plan_geo_from_geojson(&text, &PlanReadOptions { origin: a.origin })
        .map_err(|e| anyhow::Error::new(e).context(format!("{}", a.plan.display())))?;
    let opts = a.mission.to_options(a.speed, a.transit_speed, a.refill_s)?;
    let fence = match &a.field {
        Some(f) => {
            let input = read_field(f, a.origin)?;
            // Without a width in the plan every obstacle is fenced (the safe side).
            plan_fence(&input, a.origin, &pg, &a.mission, pg.width_m.unwrap_or(0.0), a.clearance)?
        }
        None => GeoFence::default(),
    };
    write_plan_geo(&a.output, a.mission.format, &pg, &fence, &opts)?;
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::{Args, Command};

    /// Every mission flag of `export` and `plan --mission` is an option of the core's mission
    /// table, with its name, default, choices and help (`--format` is export's own).
    #[test]
    fn mission_args_match_the_cores_table() {
        let cmd = MissionArgs::augment_args(Command::new("export"));
        let table = agri_core::mission::options::MISSION_OPTIONS;
        crate::plan_opts::tests::assert_args_match_table(
            &cmd,
            "cmd_export.rs MissionArgs",
            "agri_core::mission::options::MISSION_OPTIONS",
            table,
            &["format"],
        );
    }
}
