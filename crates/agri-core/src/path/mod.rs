//! The flown path: segments (spray, turn, transit), waypoints, and the plan they make.

use geo::{Coord, Polygon};

/// What a segment of the path does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum SegmentKind {
    /// Nozzles on: sprays a strip `width_m` wide centred on the line.
    Spray,
    /// Nozzles off: a turn between neighbouring swaths.
    Turn,
    /// Nozzles off: a transit between cells, around obstacles, to and from home.
    Transit,
}

impl SegmentKind {
    /// The name used in the plan GeoJSON (`kind` property).
    pub fn as_str(self) -> &'static str {
        match self {
            SegmentKind::Spray => "spray",
            SegmentKind::Turn => "turn",
            SegmentKind::Transit => "transit",
        }
    }

    /// Parses a `kind` property; `None` for anything else.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "spray" => Some(SegmentKind::Spray),
            "turn" => Some(SegmentKind::Turn),
            "transit" => Some(SegmentKind::Transit),
            _ => None,
        }
    }
}

/// One polyline of the path, in local metres.
#[derive(Debug, Clone, PartialEq)]
pub struct Segment {
    /// What it does.
    pub kind: SegmentKind,
    /// Which aircraft flies it (0-based).
    pub vehicle: u32,
    /// Which sortie (tank and battery) of its aircraft (0-based).
    pub sortie: u32,
    /// Its vertices, at least two.
    pub points: Vec<Coord<f64>>,
    /// The rate a spray line applies, litres per hectare, when the plan follows a prescription
    /// ([`crate::PlanConfig::prescription`]); `None` on every other line and in a plan without
    /// one, where every spray line applies [`crate::PlanConfig::rate_l_ha`].
    pub rate_l_ha: Option<f64>,
}

/// A mission waypoint: the aircraft flies from here to the next waypoint of the same vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct Waypoint {
    /// Position, local metres.
    pub pos: Coord<f64>,
    /// Nozzles on for the leg that starts here.
    pub spray: bool,
    /// Commanded speed on the leg that starts here, m/s.
    pub speed_mps: f64,
    /// Estimated seconds since take-off when the aircraft is here.
    pub t_s: f64,
    /// Which aircraft (0-based).
    pub vehicle: u32,
    /// Which sortie of its aircraft (0-based).
    pub sortie: u32,
    /// The pump command on the leg that starts here, a fraction of the pump's full flow (0 to
    /// 1), under a prescription's rate control by pump ([`crate::prescription::control`]);
    /// `None` everywhere else.
    pub pump: Option<f64>,
}

/// The figures of a plan, as printed by `--json`.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Summary {
    /// Area inside the field's outer boundary, m².
    pub field_area_m2: f64,
    /// Field minus obstacles and no-spray zones, m².
    pub sprayable_area_m2: f64,
    /// Number of decomposition cells.
    pub n_cells: usize,
    /// Number of swaths (straight spray rows, headland passes excluded).
    pub n_swaths: usize,
    /// Length flown with nozzles on, m.
    pub spray_length_m: f64,
    /// Length of turns, m.
    pub turn_length_m: f64,
    /// Length of transits, m.
    pub transit_length_m: f64,
    /// Total path length, m.
    pub path_length_m: f64,
    /// Estimated mission time from take-off to landing, s (the longest aircraft's).
    pub est_time_s: f64,
    /// Time spent planning, ms (file I/O and the checker excluded).
    pub plan_ms: f64,
    /// Share of the sprayable area sprayed, %.
    pub coverage_pct: f64,
    /// Area sprayed more than once, as % of the sprayable area.
    pub overlap_pct: f64,
    /// Area sprayed outside the sprayable area, as % of it.
    pub outside_spray_pct: f64,
    /// One row per aircraft, when there are several.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub vehicles: Option<Vec<VehicleSummary>>,
    /// Time until the last aircraft has landed, s (several aircraft).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub makespan_s: Option<f64>,
    /// Lower bound of the makespan: total work / K plus the shortest unavoidable transit, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub makespan_lower_bound_s: Option<f64>,
    /// Lower bound of the makespan with sorties: the work split evenly, plus the fewest sorties'
    /// refills and flights to and from the pads, s (several aircraft with a tank or a battery;
    /// docs/fleet.md).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub makespan_lower_bound_refills_s: Option<f64>,
    /// makespan_s / makespan_lower_bound_refills_s with sorties, else / makespan_lower_bound_s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub makespan_ratio: Option<f64>,
    /// Why some aircraft stay on the ground (several aircraft, when not all of them fly).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub idle_reason: Option<String>,
    /// Smallest distance between two aircraft at any instant, m (several aircraft).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_separation_m: Option<f64>,
    /// The separation the plan was made to keep, m (several aircraft): `agri-cli check` checks
    /// it by default.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub separation_m: Option<f64>,
    /// The farthest a take-off, landing or refill point may lie from the field, m, when the plan
    /// was made with another limit than the default 5 km (`--max-ground-distance-m`):
    /// `agri-cli check` checks the plan's ground legs against it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_ground_distance_m: Option<f64>,
    /// One row per sortie, when the mission is cut into sorties.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sorties: Option<Vec<SortieSummary>>,
    /// Volume the plan sprays, litres: Σ spray length × width × rate (with a prescription).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub volume_l: Option<f64>,
    /// The prescription's zones and the area outside them: area, rate and volume planned (with a
    /// prescription; [`crate::prescription::zone_rows`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub zones: Option<Vec<crate::prescription::ZoneSummary>>,
    /// The wind the plan was made for and how much of its spray is flown downwind first (with
    /// a wind: `--wind-from`, `--wind-mps`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wind: Option<WindSummary>,
    /// The buffers around the field's sensitive areas and how near the spray comes to each (with
    /// sensitive areas; [`crate::check::buffers`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub buffers: Option<BufferSummary>,
    /// What the field's reader accepted but the user should know, one line each (a hole that
    /// crosses its exterior ring: its part inside the field is excluded), and the planner's (a
    /// fixed `--angle` off crosswind, [`crate::wind`]). The planner gives its own; the CLI and
    /// the Python binding put [`crate::field::FieldInput::warnings`] before them.
    /// Left out of the JSON when empty.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
}

/// The wind of a plan (the summary's `wind`).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WindSummary {
    /// Where it blows from, degrees clockwise from north.
    pub from_deg: f64,
    /// Its speed, m/s.
    pub speed_mps: f64,
    /// Share of the spray length flown with the ground its drift lands on already sprayed (or
    /// not to be sprayed), % ([`crate::downwind::downwind_first_pct`]); `None` without spray.
    pub downwind_first_pct: Option<f64>,
}

/// The sensitive areas' buffers of a plan (the summary's `buffers`).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BufferSummary {
    /// Buffer of areas that carry none, m (`--buffer-m`).
    pub buffer_m: f64,
    /// Drift per m/s of wind, m (`--drift-m-per-mps`).
    pub drift_m_per_mps: f64,
    /// One row per sensitive area: its least distances from the spray and whether its buffer
    /// holds.
    pub areas: Vec<crate::check::buffers::BufferCheck>,
}

/// Figures of one aircraft of a fleet plan.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct VehicleSummary {
    /// Aircraft (0-based).
    pub vehicle: u32,
    /// From take-off to landing, s.
    pub mission_time_s: f64,
    /// Length flown with nozzles on, m.
    pub spray_length_m: f64,
    /// Area it sprays, m².
    pub sprayed_area_m2: f64,
}

/// Figures of one sortie (one tank and battery).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SortieSummary {
    /// Aircraft (0-based).
    pub vehicle: u32,
    /// Sortie of that aircraft (0-based).
    pub sortie: u32,
    /// Volume sprayed, litres.
    pub volume_l: f64,
    /// Flight time from take-off to landing, s.
    pub flight_time_s: f64,
    /// Distance flown, m.
    pub distance_m: f64,
}

/// A complete plan in local metres.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Plan {
    /// Algorithm name (`boustrophedon`, `grid`).
    pub algorithm: String,
    /// Spray width, m.
    pub width_m: f64,
    /// Driving direction(s) chosen, degrees clockwise from north (one per field part).
    pub angles_deg: Vec<f64>,
    /// Path segments in flight order.
    pub segments: Vec<Segment>,
    /// Mission waypoints in flight order.
    pub waypoints: Vec<Waypoint>,
    /// Decomposition cells.
    pub cells: Vec<Polygon<f64>>,
    /// Take-off and landing point, local metres.
    pub home: Option<Coord<f64>>,
    /// Summary figures.
    pub summary: Summary,
}

pub mod builder;
pub mod timing;
pub mod turns;
