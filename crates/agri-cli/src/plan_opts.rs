//! The planner and vehicle options that `plan` and `batch` share, and the plan configuration
//! they make: one definition, so that the two commands take the same flags with the same
//! defaults and build the same `PlanConfig` from them.

use crate::common::parse_pair;
use agri_core::config::{Algorithm, DirectionCost, Homes, PlanConfig, Refill};
use agri_core::field::LocalFrame;
use agri_core::mission::fence::FenceLimits;
use agri_core::mission::Autopilot;
use agri_core::AgriError;
use clap::{Args, ValueEnum};
use geo::Coord;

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

/// Planner, vehicle, fleet, sortie and limit options.
#[derive(Args, Debug, Clone)]
pub struct PlanOpts {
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
    /// Acceleration and braking, m/s²: the time model's speeding up, slowing down and cornering.
    #[arg(long, default_value_t = 2.0, allow_negative_numbers = true)]
    pub accel: f64,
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
    #[arg(long, default_value_t = agri_core::config::DEFAULT_SEPARATION_M)]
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
    /// Where sorties refill: a point lon,lat (x,y for a local field) where every sortie takes
    /// off and lands, or `edge`: anywhere on the field's edge, a ground crew driving along it
    /// behind the aircraft (each sortie lands at the edge point nearest where it stops and takes
    /// off again from there). Default: --home, else the mission start.
    #[arg(long, value_parser = parse_refill, allow_hyphen_values = true)]
    pub refill: Option<RefillArg>,
    /// Speed of the ground crew along the field's edge with `--refill edge`, m/s: an aircraft
    /// that lands before its crew arrives waits on the ground.
    #[arg(long, default_value_t = agri_core::config::DEFAULT_CREW_SPEED_MPS)]
    pub crew_speed: f64,
    /// Most field vertices accepted.
    #[arg(long, default_value_t = agri_core::config::DEFAULT_MAX_VERTICES)]
    pub max_vertices: usize,
    /// Most swath rows accepted.
    #[arg(long, default_value_t = agri_core::config::DEFAULT_MAX_ROWS)]
    pub max_rows: usize,
    /// Most waypoints accepted.
    #[arg(long, default_value_t = agri_core::config::DEFAULT_MAX_WAYPOINTS)]
    pub max_waypoints: usize,
}

impl PlanOpts {
    /// The configuration without the points (homes, refill point), which need a field's frame:
    /// checked, so that a bad option is refused before any field is read.
    pub fn base_config(&self) -> Result<PlanConfig, AgriError> {
        let mut cfg = PlanConfig::new(self.width);
        cfg.algorithm = match self.algo {
            AlgoArg::Boustrophedon => Algorithm::Boustrophedon,
            AlgoArg::Grid => Algorithm::Grid,
        };
        cfg.div = self.div;
        cfg.speed_mps = self.speed;
        cfg.transit_speed_mps = self.transit_speed;
        cfg.accel_mps2 = self.accel;
        cfg.turn_radius_m = self.turn_radius;
        cfg.clearance_m = self.clearance;
        cfg.angle_deg = self.angle;
        cfg.direction_cost = match self.direction_cost {
            CostArg::Time => DirectionCost::Time,
            CostArg::Eq21 => DirectionCost::Eq21,
        };
        cfg.headland = self.headland;
        cfg.limits.max_vertices = self.max_vertices;
        cfg.limits.max_rows = self.max_rows;
        cfg.limits.max_waypoints = self.max_waypoints;
        (cfg.tank_l, cfg.rate_l_ha, cfg.endurance_min, cfg.reserve, cfg.refill_s) =
            (self.tank_l, self.rate_l_ha, self.endurance_min, self.reserve, self.refill_s);
        if self.refill.is_some() && self.tank_l.is_none() && self.endurance_min.is_none() {
            // The library ignores a refill point without limits; on the command line it is a mistake.
            return Err(AgriError::option("refill", "is used only with sorties: give --tank-l or --endurance-min too"));
        }
        if self.refill == Some(RefillArg::Edge) {
            cfg.refill = Refill::Edge { crew_speed_mps: self.crew_speed };
        } else if !(self.crew_speed.is_finite() && self.crew_speed > 0.0) {
            // Checked without the edge refill too, as before: a bad value is a mistake anyway.
            return Err(AgriError::option("crew-speed", format!("must be a positive number, got {}", self.crew_speed)));
        }
        cfg.vehicles = self.vehicles;
        cfg.separation_m = self.separation;
        cfg.validate()?;
        Ok(cfg)
    }

    /// The whole configuration for a field in `frame`: [`Self::base_config`] with the homes and
    /// the refill point turned into the field's local metres.
    pub fn config(&self, frame: &LocalFrame) -> Result<PlanConfig, AgriError> {
        let mut cfg = self.base_config()?;
        let local = |p: &[f64; 2]| frame.to_local(Coord { x: p[0], y: p[1] });
        if let Some(RefillArg::Point(p)) = &self.refill {
            cfg.refill = Refill::Point(local(p));
        }
        let homes: Vec<Coord<f64>> = self.home.iter().map(local).collect();
        cfg.homes = match homes.as_slice() {
            [] => Homes::None,
            [h] => Homes::Shared(*h),
            _ => Homes::PerAircraft(homes),
        };
        Ok(cfg)
    }
}

/// The value of `--refill`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RefillArg {
    /// A refill point, lon,lat (x,y for a local field).
    Point([f64; 2]),
    /// Anywhere on the field's edge.
    Edge,
}

/// Parses `--refill`: `edge`, or a point as [`parse_pair`] reads it.
pub fn parse_refill(s: &str) -> std::result::Result<RefillArg, String> {
    if s.trim().eq_ignore_ascii_case("edge") {
        return Ok(RefillArg::Edge);
    }
    parse_pair(s).map(RefillArg::Point).map_err(|e| format!("{e}, or edge"))
}

/// The autopilot profile, on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum AutopilotArg {
    /// ArduPilot Copter: 717 mission items (no SD mission storage), fences of 255 vertices per
    /// polygon and 66 in all; implements DO_SPRAYER.
    Ardupilot,
    /// PX4: 500 mission items (dataman in RAM), 63 fence vertices; use --sprayer servo or relay.
    Px4,
    /// Any MAVLink autopilot: the protocol's 65,535 items.
    Generic,
}

/// The autopilot profile and the budgets it sets, each overridable (`plan`, `batch`, `export`).
#[derive(Args, Debug, Clone)]
pub struct BudgetArgs {
    /// Autopilot the missions are for (the .plan's firmwareType; its item and fence budgets).
    /// Default ardupilot.
    #[arg(long, value_enum, alias = "firmware")]
    pub autopilot: Option<AutopilotArg>,
    /// Most mission items per file (default: the autopilot's). A mission over it is cut into
    /// consecutive missions (sorties) when planning; `export` refuses it (exit 2).
    #[arg(long)]
    pub max_items: Option<usize>,
    /// Most fence vertices, per polygon and in all (default: the autopilot's).
    #[arg(long)]
    pub fence_max_vertices: Option<usize>,
    /// Waypoints are dropped where the flown path stays within this of the planned one, m
    /// (spray on/off points, speed changes and legs with the nozzles off are kept exactly).
    #[arg(long, default_value_t = agri_core::mission::simplify::DEFAULT_PATH_TOLERANCE_M)]
    pub path_tolerance: f64,
}

impl BudgetArgs {
    /// The autopilot (ArduPilot when not given).
    pub fn autopilot(&self) -> Autopilot {
        match self.autopilot {
            None | Some(AutopilotArg::Ardupilot) => Autopilot::ArduPilot,
            Some(AutopilotArg::Px4) => Autopilot::Px4,
            Some(AutopilotArg::Generic) => Autopilot::Generic,
        }
    }

    /// Mission items per file: `--max-items`, else the autopilot's.
    pub fn max_items(&self) -> usize {
        self.max_items.unwrap_or_else(|| self.autopilot().max_items())
    }

    /// Fence vertices per polygon and fence points in all: `--fence-max-vertices` for both,
    /// else the autopilot's.
    pub fn fence_budget(&self) -> FenceLimits {
        match self.fence_max_vertices {
            Some(n) => FenceLimits { per_polygon: n, total: n },
            None => self.autopilot().fence_budget(),
        }
    }

    /// True when the budget was asked for on the command line (`--autopilot` or `--max-items`):
    /// `plan` and `batch` then cut their plans to it even without `--mission`.
    pub fn explicit(&self) -> bool {
        self.autopilot.is_some() || self.max_items.is_some()
    }
}
