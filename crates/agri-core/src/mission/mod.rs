//! Missions for real aircraft: a plan turned into MAVLink mission items, one mission per vehicle,
//! and written as QGroundControl `.plan` JSON, MAVLink `QGC WPL 110` text, KML and CSV.
//!
//! The stages:
//! 1. [`read::plan_geo_from_geojson`] (a plan GeoJSON file) or [`read::plan_geo_from_plan`] (a
//!    plan in memory) give a [`PlanGeo`]: per vehicle (and per sortie, when the plan is cut into
//!    sorties), the waypoints in flight order in WGS84 lon/lat, and the path lines by kind.
//! 2. [`fence::geofence_from_field`] gives the [`GeoFence`]: the field as inclusion polygon(s),
//!    type B obstacles as exclusions.
//! 3. [`build_missions`] turns each vehicle's route into [`MissionItem`]s: take-off, every
//!    waypoint (`MAV_CMD_NAV_WAYPOINT`), the sprayer switched on where a spray leg starts and off
//!    where it ends, speed changes between spray and transit, and the landing (or return).
//! 4. [`qgc::to_qgc_plan`], [`wpl::to_wpl`], [`kml::to_kml`], [`csv::to_csv`] serialise.
//!
//! All functions are pure: no file I/O; the CLI writes the strings.

pub mod autopilot;
pub mod budget;
pub mod csv;
pub mod fence;
pub mod kml;
pub mod options;
pub mod qgc;
pub mod read;
pub mod simplify;
pub mod wpl;

pub use autopilot::{Airframe, Autopilot, MAV_AUTOPILOT_ARDUPILOTMEGA, MAV_AUTOPILOT_PX4};

use crate::error::{AgriError, Result};
use crate::path::SegmentKind;

/// MAVLink command `MAV_CMD_NAV_WAYPOINT`.
pub const MAV_CMD_NAV_WAYPOINT: u16 = 16;
/// MAVLink command `MAV_CMD_NAV_RETURN_TO_LAUNCH`.
pub const MAV_CMD_NAV_RETURN_TO_LAUNCH: u16 = 20;
/// MAVLink command `MAV_CMD_NAV_LAND`.
pub const MAV_CMD_NAV_LAND: u16 = 21;
/// MAVLink command `MAV_CMD_NAV_TAKEOFF`.
pub const MAV_CMD_NAV_TAKEOFF: u16 = 22;
/// MAVLink command `MAV_CMD_NAV_DELAY`: wait param 1 seconds (or, param 1 = −1, until the UTC
/// time of day params 2 to 4) before the next navigation command.
///
/// ArduPilot Copter runs it in AUTO (`ModeAuto::nav_delay`): placed before the take-off, an
/// aircraft armed in AUTO waits on the ground, and with a time of day it waits until that UTC
/// time (from GPS). PX4's navigator accepts it as a hold of param 1 seconds
/// (`NAV_CMD_DELAY`, its `time_inside`); its mission import reads no time of day, so
/// `--start-at` is refused for PX4.
pub const MAV_CMD_NAV_DELAY: u16 = 93;
/// MAVLink command `MAV_CMD_DO_CHANGE_SPEED`.
pub const MAV_CMD_DO_CHANGE_SPEED: u16 = 178;
/// MAVLink command `MAV_CMD_DO_SET_RELAY`.
pub const MAV_CMD_DO_SET_RELAY: u16 = 181;
/// MAVLink command `MAV_CMD_DO_SET_ACTUATOR`: params 1 to 6 the values of PX4's "Peripheral via
/// Actuator Set 1 to 6" outputs, −1 to 1, NaN for no change; param 7 the set's index (0).
pub const MAV_CMD_DO_SET_ACTUATOR: u16 = 187;
/// Number of actuators one `MAV_CMD_DO_SET_ACTUATOR` sets.
pub const ACTUATORS_PER_COMMAND: u8 = 6;
/// The actuators of `MAV_CMD_DO_SET_ACTUATOR` in float params (1 to 4): params 5 and 6 are
/// `x`/`y`, integers in `MISSION_ITEM_INT`, the message autopilots upload missions with.
pub const ACTUATORS_IN_FLOAT_PARAMS: u8 = 4;
/// MAVLink command `MAV_CMD_DO_SET_SERVO`.
pub const MAV_CMD_DO_SET_SERVO: u16 = 183;
/// MAVLink command `MAV_CMD_DO_SPRAYER`.
pub const MAV_CMD_DO_SPRAYER: u16 = 216;

/// `MAV_FRAME_GLOBAL`: lat/lon, altitude above mean sea level (the WPL home line).
pub const MAV_FRAME_GLOBAL: u8 = 0;
/// `MAV_FRAME_MISSION`: the item has no position (DO commands, RTL).
pub const MAV_FRAME_MISSION: u8 = 2;
/// `MAV_FRAME_GLOBAL_RELATIVE_ALT`: lat/lon, altitude above the home position.
pub const MAV_FRAME_GLOBAL_RELATIVE_ALT: u8 = 3;

/// `MAV_FRAME_GLOBAL_TERRAIN_ALT`: lat/lon, altitude above the terrain (the autopilot's terrain
/// data or rangefinder).
pub const MAV_FRAME_GLOBAL_TERRAIN_ALT: u8 = 10;

/// Speed type of `MAV_CMD_DO_CHANGE_SPEED` param 1: ground speed.
const SPEED_TYPE_GROUND: f64 = 1.0;
/// Two leg speeds closer than this are the same commanded speed, m/s (plan files round speeds to
/// 1 mm/s).
pub(crate) const SAME_SPEED_MPS: f64 = 1e-3;
/// Largest number of waypoints accepted per vehicle: far beyond any autopilot's mission storage,
/// it only stops runaway inputs.
pub const MAX_WAYPOINTS: usize = 1_000_000;

/// How the mission switches the spray on and off.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SprayerControl {
    /// `MAV_CMD_DO_SPRAYER` (216), param 1 = 1 on, 0 off (ArduPilot's sprayer library).
    Sprayer,
    /// `MAV_CMD_DO_SET_SERVO` (183): servo output `channel` set to `pwm_on` / `pwm_off`.
    Servo {
        /// Servo output number (param 1).
        channel: u16,
        /// PWM with the nozzles open, µs (param 2).
        pwm_on: u16,
        /// PWM with the nozzles closed, µs (param 2).
        pwm_off: u16,
    },
    /// `MAV_CMD_DO_SET_RELAY` (181): relay `instance` set to 1 (on) or 0 (off).
    Relay {
        /// Relay number (param 1).
        instance: u16,
    },
    /// `MAV_CMD_DO_SET_ACTUATOR` (187), PX4's generic actuator in missions: actuator `index`
    /// (1 to 4: the output given the function "Peripheral via Actuator Set `index`") set to 1
    /// (on, or under rate control by pump the pump's command, −1 + 2 × the share of full flow)
    /// or −1 (off); the other five actuators NaN, unchanged.
    Actuator {
        /// Actuator set, 1 to 6 (the param it is written to).
        index: u8,
    },
}

/// How the mission ends after the last waypoint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MissionEnd {
    /// `MAV_CMD_NAV_LAND` at the last waypoint (which is home when the plan was made with a home:
    /// the plan's own transit back stays inside the field and clear of obstacles).
    Land,
    /// `MAV_CMD_NAV_RETURN_TO_LAUNCH`: the autopilot flies straight home and lands; that straight
    /// line is not checked against obstacles.
    ReturnToLaunch,
}

/// The altitude frame of the mission's positions.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum AltitudeFrame {
    /// Above the home position: `MAV_FRAME_GLOBAL_RELATIVE_ALT` (3), QGroundControl's
    /// `AltitudeModeRelative` (1).
    #[default]
    Relative,
    /// Above the terrain, from the autopilot's terrain data or rangefinder:
    /// `MAV_FRAME_GLOBAL_TERRAIN_ALT` (10), QGroundControl's `AltitudeModeTerrainFrame` (4). On
    /// a sloping field this keeps the height above the crop.
    Terrain,
}

impl AltitudeFrame {
    /// The option value: `relative` or `terrain`.
    pub fn as_str(self) -> &'static str {
        match self {
            AltitudeFrame::Relative => "relative",
            AltitudeFrame::Terrain => "terrain",
        }
    }

    /// `MAV_FRAME` of the items with a position.
    pub fn mav_frame(self) -> u8 {
        match self {
            AltitudeFrame::Relative => MAV_FRAME_GLOBAL_RELATIVE_ALT,
            AltitudeFrame::Terrain => MAV_FRAME_GLOBAL_TERRAIN_ALT,
        }
    }

    /// QGroundControl's `AltitudeMode` of an item and `globalPlanAltitudeMode` of the mission
    /// (its `QGroundControlQmlGlobal::AltMode`: 0 mixed, 1 relative, 2 absolute, 3 calculated
    /// above terrain, 4 terrain frame).
    pub fn qgc_mode(self) -> u8 {
        match self {
            AltitudeFrame::Relative => 1,
            AltitudeFrame::Terrain => 4,
        }
    }
}

impl std::str::FromStr for AltitudeFrame {
    type Err = AgriError;

    fn from_str(s: &str) -> Result<Self> {
        match s {
            "relative" => Ok(AltitudeFrame::Relative),
            "terrain" => Ok(AltitudeFrame::Terrain),
            _ => Err(AgriError::option("altitude-frame", format!("must be \"relative\" or \"terrain\", got {s:?}"))),
        }
    }
}

/// Seconds of the UTC day of `HH:MM:SS` (`--start-at`).
pub fn parse_start_at(s: &str) -> Result<u32> {
    let bad = || AgriError::option("start-at", format!("must be a UTC time HH:MM:SS, got {s:?}"));
    let parts: Vec<&str> = s.trim().split(':').collect();
    let [h, m, sec] = parts.as_slice() else { return Err(bad()) };
    let num = |t: &str, hi: u32| t.parse::<u32>().ok().filter(|v| *v < hi && t.len() <= 2);
    match (num(h, 24), num(m, 60), num(sec, 60)) {
        (Some(h), Some(m), Some(sec)) => Ok(h * 3600 + m * 60 + sec),
        _ => Err(bad()),
    }
}

/// Options of mission building and serialisation.
#[derive(Debug, Clone, PartialEq)]
pub struct MissionOptions {
    /// Flight altitude above the home position (or the terrain), m. Default 3 m, a usual spray
    /// height for multirotor sprayers.
    pub altitude_m: f64,
    /// Spray speed used where the plan gives none, m/s. Default 5.
    pub spray_speed_mps: f64,
    /// Transit speed used where the plan gives none, m/s. Default 8.
    pub transit_speed_mps: f64,
    /// How the spray is switched. Default [`SprayerControl::Sprayer`].
    pub sprayer: SprayerControl,
    /// How the mission ends. Default [`MissionEnd::Land`].
    pub end: MissionEnd,
    /// The firmware: the `.plan` file's `firmwareType`, what it implements. Default ArduPilot.
    pub autopilot: Autopilot,
    /// `MAV_TYPE` of the `.plan` file ([`Airframe::mav_type`]). Default 2 (quadrotor).
    pub vehicle_type: u8,
    /// Acceptance radius of waypoints, m (param 2 of `NAV_WAYPOINT`; 0 lets the autopilot use
    /// its default). Default 0.
    pub accept_radius_m: f64,
    /// Most mission items per file. Default [`Autopilot::max_items`] of ArduPilot (717).
    pub max_items: usize,
    /// The flown path keeps within this of the planned one where waypoints are dropped, m
    /// ([`simplify`]). Default [`simplify::DEFAULT_PATH_TOLERANCE_M`] (0.05); 0 keeps every
    /// waypoint (coincident ones still merge).
    pub path_tolerance_m: f64,
    /// Altitude frame. Default [`AltitudeFrame::Relative`].
    pub altitude_frame: AltitudeFrame,
    /// UTC start of the plan's clock, seconds of the day (`--start-at`): every mission's
    /// `NAV_DELAY` waits until start + its first waypoint's time. Default `None`: relative
    /// delays.
    pub start_at_s: Option<u32>,
    /// Time on the ground between two sorties, s: a later sortie's relative `NAV_DELAY` is its
    /// hold beyond it. Default 120 (the planner's).
    pub refill_s: f64,
}

impl Default for MissionOptions {
    fn default() -> Self {
        MissionOptions {
            altitude_m: options::DEFAULT_ALTITUDE_M,
            spray_speed_mps: crate::config::DEFAULT_SPEED_MPS,
            transit_speed_mps: crate::config::DEFAULT_TRANSIT_SPEED_MPS,
            sprayer: SprayerControl::Sprayer,
            end: MissionEnd::Land,
            autopilot: Autopilot::ArduPilot,
            vehicle_type: Airframe::Quad.mav_type(),
            accept_radius_m: 0.0,
            max_items: Autopilot::ArduPilot.max_items(),
            path_tolerance_m: simplify::DEFAULT_PATH_TOLERANCE_M,
            altitude_frame: AltitudeFrame::Relative,
            start_at_s: None,
            refill_s: crate::config::DEFAULT_REFILL_S,
        }
    }
}

/// Fewest `max_items` accepted: take-off, delay, a speed, a waypoint, spray on and off, a
/// waypoint and the landing.
pub const MIN_ITEMS: usize = 8;

impl MissionOptions {
    /// Checks the ranges: finite positive altitude and speeds, non-negative radius, a
    /// tolerance within [`simplify::MAX_PATH_TOLERANCE_M`], an item budget from [`MIN_ITEMS`]
    /// to the protocol's limit, a sprayer and a start time the autopilot implements.
    pub fn validate(&self) -> Result<()> {
        if !(self.altitude_m.is_finite() && self.altitude_m > 0.0) {
            return Err(AgriError::option(
                "altitude",
                format!("must be a positive number of metres, got {}", self.altitude_m),
            ));
        }
        for (name, v) in [("speed", self.spray_speed_mps), ("transit-speed", self.transit_speed_mps)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(AgriError::option(name, format!("must be a positive speed in m/s, got {v}")));
            }
        }
        if !(self.accept_radius_m.is_finite() && self.accept_radius_m >= 0.0) {
            return Err(AgriError::option(
                "accept-radius",
                format!("must be 0 or more metres, got {}", self.accept_radius_m),
            ));
        }
        if !(self.path_tolerance_m.is_finite()
            && (0.0..=simplify::MAX_PATH_TOLERANCE_M).contains(&self.path_tolerance_m))
        {
            return Err(AgriError::option(
                "path-tolerance",
                format!("must be 0 to {} m, got {}", simplify::MAX_PATH_TOLERANCE_M, self.path_tolerance_m),
            ));
        }
        if !(MIN_ITEMS..=autopilot::MAVLINK_MAX_ITEMS).contains(&self.max_items) {
            return Err(AgriError::Limit(format!(
                "--max-items {} cannot be met: a mission needs at least {MIN_ITEMS} items (take-off, delay, speed, waypoints, spray on and off, landing), and MAVLink carries at most {}",
                self.max_items,
                autopilot::MAVLINK_MAX_ITEMS
            )));
        }
        if !(self.refill_s.is_finite() && self.refill_s >= 0.0) {
            return Err(AgriError::option("refill-s", format!("must be 0 or more seconds, got {}", self.refill_s)));
        }
        self.autopilot.check_sprayer(self.sprayer)?;
        if self.start_at_s.is_some() && !self.autopilot.delay_until_time() {
            return Err(AgriError::option(
                "start-at",
                "PX4 reads only the seconds of NAV_DELAY, not a time of day: leave --start-at out (relative delays)",
            ));
        }
        Ok(())
    }
}

/// A waypoint of a route, WGS84.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeoWaypoint {
    /// Longitude, degrees.
    pub lon: f64,
    /// Latitude, degrees.
    pub lat: f64,
    /// Nozzles on for the leg that starts here.
    pub spray: bool,
    /// Speed of the leg that starts here, m/s, if the plan says.
    pub speed_mps: Option<f64>,
    /// Estimated seconds since take-off, if the plan says.
    pub t_s: Option<f64>,
    /// Kind of the leg that starts here, when known (waypoints made from lines): decides the
    /// speed where the plan gives none (turns at the spray speed, as the planner's time model).
    pub leg: Option<SegmentKind>,
    /// The pump command of the leg that starts here, a fraction of the full flow, when the plan
    /// controls the rate by the pump ([`crate::Waypoint::pump`]): written as the sprayer
    /// servo's PWM between `pwm_off` and `pwm_on` ([`pump_pwm`]).
    pub pump: Option<f64>,
}

impl GeoWaypoint {
    /// Speed of the leg that starts here: the plan's, or the default for its kind.
    pub fn leg_speed(&self, spray_speed: f64, transit_speed: f64) -> f64 {
        match self.speed_mps.filter(|v| *v > 0.0) {
            Some(v) => v,
            None => match self.leg {
                Some(SegmentKind::Spray | SegmentKind::Turn) => spray_speed,
                Some(SegmentKind::Transit) => transit_speed,
                None if self.spray => spray_speed,
                None => transit_speed,
            },
        }
    }
}

/// One vehicle's waypoints in flight order (one sortie's, when the plan is cut into sorties).
#[derive(Debug, Clone, PartialEq)]
pub struct GeoRoute {
    /// Vehicle (0-based).
    pub vehicle: u32,
    /// Sortie of the vehicle (0-based), when the plan is cut into sorties: each sortie is its
    /// own mission, from take-off at the refill point to landing there.
    pub sortie: Option<u32>,
    /// Waypoints in flight order.
    pub waypoints: Vec<GeoWaypoint>,
}

/// A path line of the plan, WGS84 `[lon, lat]` vertices.
#[derive(Debug, Clone, PartialEq)]
pub struct GeoLine {
    /// Spray, turn or transit.
    pub kind: SegmentKind,
    /// Vehicle (0-based).
    pub vehicle: u32,
    /// Vertices `[lon, lat]`.
    pub coords: Vec<[f64; 2]>,
}

/// A plan in WGS84, as missions need it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct PlanGeo {
    /// Routes, one per vehicle, by vehicle number.
    pub routes: Vec<GeoRoute>,
    /// Spray, turn and transit lines in plan order.
    pub lines: Vec<GeoLine>,
    /// Take-off and landing point `[lon, lat]`, if the plan has one.
    pub home: Option<[f64; 2]>,
    /// Spray width, m, if the plan says.
    pub width_m: Option<f64>,
}

/// A geofence, WGS84 `[lon, lat]` rings (open: the first vertex is not repeated).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct GeoFence {
    /// Inclusion polygons (the field's parts), clockwise.
    pub inclusion: Vec<Vec<[f64; 2]>>,
    /// Exclusion polygons (type B obstacles), clockwise.
    pub exclusion: Vec<Vec<[f64; 2]>>,
    /// Exclusion circles (type B circular obstacles): centre `[lon, lat]` and radius in metres.
    pub exclusion_circles: Vec<([f64; 2], f64)>,
    /// No-spray zones (shown in KML only; the aircraft may fly over them).
    pub no_spray: Vec<Vec<[f64; 2]>>,
    /// Every obstacle outline, type A included (shown in KML only).
    pub obstacles: Vec<Vec<[f64; 2]>>,
}

/// One MAVLink mission item (`MISSION_ITEM_INT` content).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MissionItem {
    /// `MAV_CMD`.
    pub command: u16,
    /// `MAV_FRAME`.
    pub frame: u8,
    /// param1..param4, x (latitude), y (longitude), z (altitude). NaN in param 4 (yaw) means
    /// "unchanged".
    pub params: [f64; 7],
    /// Continue to the next item when done.
    pub autocontinue: bool,
}

impl MissionItem {
    fn nav(command: u16, frame: u8, lat: f64, lon: f64, alt: f64, p1: f64, p2: f64) -> Self {
        MissionItem { command, frame, params: [p1, p2, 0.0, f64::NAN, lat, lon, alt], autocontinue: true }
    }

    /// `NAV_DELAY`: `seconds` (−1 with a time of day), or until `until` seconds of the UTC day
    /// (params 2 to 4: hour, minute, second).
    fn nav_delay(seconds: f64, until: Option<f64>) -> Self {
        let (h, m, s) = match until {
            Some(t) => {
                let t = t.round() as u32 % 86_400;
                (f64::from(t / 3600), f64::from(t / 60 % 60), f64::from(t % 60))
            }
            // −1: "not used" for the time-of-day fields.
            None => (-1.0, -1.0, -1.0),
        };
        MissionItem::action(MAV_CMD_NAV_DELAY, seconds, h, m, s)
    }

    fn action(command: u16, p1: f64, p2: f64, p3: f64, p4: f64) -> Self {
        MissionItem { command, frame: MAV_FRAME_MISSION, params: [p1, p2, p3, p4, 0.0, 0.0, 0.0], autocontinue: true }
    }

    /// True for a command that switches the spray on.
    pub fn is_spray_on(&self, ctl: SprayerControl) -> bool {
        self.spray_state(ctl) == Some(true)
    }

    /// True for a command that switches the spray off.
    pub fn is_spray_off(&self, ctl: SprayerControl) -> bool {
        self.spray_state(ctl) == Some(false)
    }

    /// `Some(on)` when this item switches the spray (per `ctl`), `None` otherwise.
    pub fn spray_state(&self, ctl: SprayerControl) -> Option<bool> {
        let p = self.params;
        match ctl {
            SprayerControl::Sprayer if self.command == MAV_CMD_DO_SPRAYER => Some(p[0] != 0.0),
            SprayerControl::Servo { channel, pwm_on, pwm_off } if self.command == MAV_CMD_DO_SET_SERVO => {
                let (on, off) = (f64::from(pwm_on), f64::from(pwm_off));
                if p[0] != f64::from(channel) {
                    None
                } else if p[1] == off {
                    Some(false)
                } else if (p[1] - off) * (on - off) > 0.0 && (p[1] - off).abs() <= (on - off).abs() {
                    // `pwm_on`, or a pump command between off and on (rate control by pump).
                    Some(true)
                } else {
                    None
                }
            }
            SprayerControl::Relay { instance } if self.command == MAV_CMD_DO_SET_RELAY => {
                (p[0] == f64::from(instance)).then_some(p[1] != 0.0)
            }
            SprayerControl::Actuator { index } if self.command == MAV_CMD_DO_SET_ACTUATOR => {
                // NaN (no change) reads as no switch; −1 off, above it on (a pump command).
                let v = p.get(usize::from(index).wrapping_sub(1)).copied().unwrap_or(f64::NAN);
                (v.is_finite() && (-1.0..=1.0).contains(&v)).then_some(v > -1.0)
            }
            _ => None,
        }
    }
}

/// One vehicle's mission.
#[derive(Debug, Clone, PartialEq)]
pub struct Mission {
    /// Vehicle (0-based).
    pub vehicle: u32,
    /// Home `[lon, lat]`: the plan's home, or the route's first waypoint.
    pub home: [f64; 2],
    /// Items in order (the home position is not an item; WPL writes it as line 0).
    pub items: Vec<MissionItem>,
    /// The route it flies: the plan's, simplified ([`simplify`]; for CSV and checks).
    pub route: GeoRoute,
    /// Flight altitude above home (or the terrain), m.
    pub altitude_m: f64,
    /// The altitude frame of the positions.
    pub altitude_frame: AltitudeFrame,
    /// Spray speed of the `.plan` header (`hoverSpeed`), m/s.
    pub spray_speed_mps: f64,
    /// Transit speed of the `.plan` header (`cruiseSpeed`), m/s.
    pub transit_speed_mps: f64,
    /// Number of spray legs switched on.
    pub n_spray_on: usize,
}

fn sprayer_item(ctl: SprayerControl, on: bool) -> MissionItem {
    match ctl {
        SprayerControl::Sprayer => MissionItem::action(MAV_CMD_DO_SPRAYER, if on { 1.0 } else { 0.0 }, 0.0, 0.0, 0.0),
        SprayerControl::Servo { channel, pwm_on, pwm_off } => MissionItem::action(
            MAV_CMD_DO_SET_SERVO,
            f64::from(channel),
            f64::from(if on { pwm_on } else { pwm_off }),
            0.0,
            0.0,
        ),
        SprayerControl::Relay { instance } => {
            MissionItem::action(MAV_CMD_DO_SET_RELAY, f64::from(instance), if on { 1.0 } else { 0.0 }, 0.0, 0.0)
        }
        SprayerControl::Actuator { index } => actuator_item(index, if on { 1.0 } else { -1.0 }),
    }
}

/// `MAV_CMD_DO_SET_ACTUATOR` with actuator `index` (1 to 6) at `value` and the other five NaN
/// (unchanged), param 7 (the actuator set's index) 0.
fn actuator_item(index: u8, value: f64) -> MissionItem {
    let mut params = [f64::NAN, f64::NAN, f64::NAN, f64::NAN, f64::NAN, f64::NAN, 0.0];
    if let Some(p) = params.get_mut(usize::from(index).wrapping_sub(1)).filter(|_| index <= ACTUATORS_PER_COMMAND) {
        *p = value;
    }
    MissionItem { command: MAV_CMD_DO_SET_ACTUATOR, frame: MAV_FRAME_MISSION, params, autocontinue: true }
}

/// The actuator value of a pump command `pump` (a share of the full flow) on an output that runs
/// from −1 (stopped) to 1 (full flow), rounded to 1e-4; a pump that runs is at least 1e-4 above
/// −1, so that it never reads as switched off.
pub fn pump_actuator(pump: f64) -> f64 {
    let v = ((-1.0 + 2.0 * pump.clamp(0.0, 1.0)) * 1e4).round() / 1e4;
    if pump > 0.0 && v <= -1.0 {
        -1.0 + 1e-4
    } else {
        v
    }
}

/// The PWM of a pump command `pump` (a fraction of the full flow) on a servo whose PWM runs from
/// `pwm_off` (stopped) to `pwm_on` (full flow), rounded to the microsecond; a pump that runs is
/// at least a microsecond from `pwm_off`, so that it never reads as switched off.
pub fn pump_pwm(pump: f64, pwm_on: u16, pwm_off: u16) -> u16 {
    let (on, off) = (f64::from(pwm_on), f64::from(pwm_off));
    let v = (off + pump.clamp(0.0, 1.0) * (on - off)).round();
    // Within the two u16 values, so the cast does not saturate.
    let v = if pump > 0.0 && v == off { off + (on - off).signum() } else { v };
    v as u16
}

/// The sprayer item switching on at the pump command `pump` (rate control by pump: the servo's
/// PWM for that flow) or, without one, at `pwm_on`.
fn pump_item(ctl: SprayerControl, pump: Option<f64>) -> MissionItem {
    match (ctl, pump) {
        (SprayerControl::Servo { channel, pwm_on, pwm_off }, Some(p)) => MissionItem::action(
            MAV_CMD_DO_SET_SERVO,
            f64::from(channel),
            f64::from(pump_pwm(p, pwm_on, pwm_off)),
            0.0,
            0.0,
        ),
        (SprayerControl::Actuator { index }, Some(p)) => actuator_item(index, pump_actuator(p)),
        _ => sprayer_item(ctl, true),
    }
}

fn speed_item(v: f64) -> MissionItem {
    // param 3 throttle -1: no change; param 4 0: absolute speed.
    MissionItem::action(MAV_CMD_DO_CHANGE_SPEED, SPEED_TYPE_GROUND, v, -1.0, 0.0)
}

fn check_lonlat(lon: f64, lat: f64, what: &str) -> Result<()> {
    if !(lon.is_finite() && lat.is_finite() && (-180.0..=180.0).contains(&lon) && (-90.0..=90.0).contains(&lat)) {
        return Err(AgriError::field(format!("coordinates ({lon}, {lat}) are not WGS84 lon/lat"), what.to_string()));
    }
    Ok(())
}

/// Builds one vehicle's mission from its route, waiting `delay` before the take-off.
///
/// The route is first [`simplify::simplify_route`]d with `opts.path_tolerance_m`. Items:
/// `NAV_DELAY` (when `delay` is given: [`Delay::Seconds`] in param 1 when more than 0, or
/// [`Delay::Until`] a UTC time of day); `NAV_TAKEOFF` at home to the altitude; `DO_CHANGE_SPEED` to the first leg's
/// speed; then for every waypoint a `NAV_WAYPOINT`, followed (the autopilot runs DO items when
/// it leaves the waypoint) by the sprayer off where a spray leg ends, a speed change where the
/// next leg's speed differs (a piece's own speed under rate control by speed), and the sprayer
/// on where a spray leg starts (under rate control by pump, at the piece's pump PWM), or the
/// pump's new PWM where a piece of another pump command starts within a spray run; finally `NAV_LAND` at
/// the last waypoint or `NAV_RETURN_TO_LAUNCH`. The item budget is not checked here
/// ([`build_missions`] checks it).
pub fn build_mission_with_delay(
    route: &GeoRoute,
    home: Option<[f64; 2]>,
    opts: &MissionOptions,
    delay: Option<Delay>,
) -> Result<Mission> {
    opts.validate()?;
    let Some(first) = route.waypoints.first() else {
        return Err(AgriError::Planning(format!("vehicle {} has no waypoints to fly", route.vehicle)));
    };
    if route.waypoints.len() > MAX_WAYPOINTS {
        return Err(AgriError::Limit(format!(
            "vehicle {} has {} waypoints, more than {MAX_WAYPOINTS}",
            route.vehicle,
            route.waypoints.len()
        )));
    }
    for (i, w) in route.waypoints.iter().enumerate() {
        check_lonlat(w.lon, w.lat, &format!("vehicle {} waypoint {i}", route.vehicle))?;
    }
    if route.waypoints.iter().any(|w| w.pump.is_some()) && !opts.sprayer.sets_a_pump() {
        return Err(AgriError::option(
            "sprayer",
            "the plan sets the pump per piece (--rate-control pump), which needs --sprayer servo (ArduPilot: the pump's PWM on a servo output, SERVOn_FUNCTION 0; its sprayer library sets the pump from the ground speed itself, and DO_SPRAYER and relays only switch) or --sprayer actuator (PX4)",
        ));
    }
    let home = home.unwrap_or([first.lon, first.lat]);
    check_lonlat(home[0], home[1], "home")?;
    let flown = GeoRoute {
        waypoints: simplify::simplify_route(
            &route.waypoints,
            opts.path_tolerance_m,
            opts.spray_speed_mps,
            opts.transit_speed_mps,
        ),
        ..route.clone()
    };
    let wps = &flown.waypoints;
    let first = wps[0];
    let alt = opts.altitude_m;
    let frame = opts.altitude_frame.mav_frame();
    let leg_speed = |w: &GeoWaypoint| -> Result<f64> {
        let v = w.leg_speed(opts.spray_speed_mps, opts.transit_speed_mps);
        if !v.is_finite() {
            return Err(AgriError::field(
                format!("speed {v} is not finite"),
                format!("vehicle {} waypoint", route.vehicle),
            ));
        }
        Ok(v)
    };
    let mut items = Vec::with_capacity(wps.len() + 8);
    match delay {
        // ArduPilot reads a NAV_DELAY of 0 s (or less) as a time of day (`do_nav_delay`:
        // `seconds > 0` is relative), here "−1:−1:−1": no wait is written as no item.
        Some(Delay::Seconds(s)) if s > 0.0 => items.push(MissionItem::nav_delay(s, None)),
        Some(Delay::Seconds(_)) => {}
        Some(Delay::Until(t)) => items.push(MissionItem::nav_delay(-1.0, Some(t))),
        None => {}
    }
    items.push(MissionItem::nav(MAV_CMD_NAV_TAKEOFF, frame, home[1], home[0], alt, 0.0, 0.0));
    let mut speed = leg_speed(&first)?;
    items.push(speed_item(speed));
    let mut spraying = false;
    let mut pump: Option<f64> = None;
    let mut n_on = 0;
    let n = wps.len();
    for (i, w) in wps.iter().enumerate() {
        items.push(MissionItem::nav(MAV_CMD_NAV_WAYPOINT, frame, w.lat, w.lon, alt, 0.0, opts.accept_radius_m));
        let last = i + 1 == n;
        let leg_spray = w.spray && !last;
        if spraying && !leg_spray {
            items.push(sprayer_item(opts.sprayer, false));
            spraying = false;
            pump = None;
        }
        if !last {
            let v = leg_speed(w)?;
            if (v - speed).abs() > SAME_SPEED_MPS {
                items.push(speed_item(v));
                speed = v;
            }
        }
        if !spraying && leg_spray {
            // Under rate control by pump the switch on is the pump command of the piece.
            items.push(pump_item(opts.sprayer, w.pump));
            spraying = true;
            pump = w.pump;
            n_on += 1;
        } else if spraying && w.pump.is_some() && w.pump != pump {
            // A rate change within a spray run: the pump command of the next piece.
            items.push(pump_item(opts.sprayer, w.pump));
            pump = w.pump;
        }
    }
    let end = wps.last().copied().unwrap_or(first);
    match opts.end {
        MissionEnd::Land => items.push(MissionItem::nav(MAV_CMD_NAV_LAND, frame, end.lat, end.lon, 0.0, 0.0, 0.0)),
        MissionEnd::ReturnToLaunch => items.push(MissionItem::action(MAV_CMD_NAV_RETURN_TO_LAUNCH, 0.0, 0.0, 0.0, 0.0)),
    }
    Ok(Mission {
        vehicle: route.vehicle,
        home,
        items,
        route: flown,
        altitude_m: alt,
        altitude_frame: opts.altitude_frame,
        spray_speed_mps: opts.spray_speed_mps,
        transit_speed_mps: opts.transit_speed_mps,
        n_spray_on: n_on,
    })
}

/// The wait of a mission before its take-off (`MAV_CMD_NAV_DELAY`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Delay {
    /// Seconds after the mission starts (the aircraft is armed in AUTO).
    Seconds(f64),
    /// Until this UTC time of day, seconds since midnight (wrapped to one day).
    Until(f64),
}

/// Builds one vehicle's mission from its route: [`build_mission_with_delay`] with the delay of
/// its first waypoint's time (none when the route carries no times), relative or from
/// `opts.start_at_s`.
pub fn build_mission(route: &GeoRoute, home: Option<[f64; 2]>, opts: &MissionOptions) -> Result<Mission> {
    let t0 = route.waypoints.first().and_then(|w| w.t_s).filter(|t| t.is_finite());
    build_mission_with_delay(route, home, opts, t0.map(|t| delay_at(t, t, opts)))
}

/// The delay of a mission whose take-off is `t_s` on the plan's clock and whose relative wait
/// is `relative_s`.
fn delay_at(t_s: f64, relative_s: f64, opts: &MissionOptions) -> Delay {
    match opts.start_at_s {
        Some(start) => Delay::Until((f64::from(start) + t_s).rem_euclid(86_400.0)),
        None => Delay::Seconds(relative_s.max(0.0)),
    }
}

/// The number of mission items of `route` as [`build_mission`] writes them (after the
/// simplification): the one count of the item budget.
pub fn count_items(route: &GeoRoute, home: Option<[f64; 2]>, opts: &MissionOptions) -> Result<usize> {
    // A plan with pump commands is flown with a servo or actuator sprayer
    // (`build_mission_with_delay` refuses any other); the budget options of `plan` name no
    // sprayer, so the count takes the default servo, whose items are as many as any servo's or
    // actuator's.
    let servo;
    let opts = if route.waypoints.iter().any(|w| w.pump.is_some()) && !opts.sprayer.sets_a_pump() {
        servo = MissionOptions {
            sprayer: SprayerControl::Servo {
                channel: options::DEFAULT_SERVO_CHANNEL,
                pwm_on: options::DEFAULT_PWM_ON,
                pwm_off: options::DEFAULT_PWM_OFF,
            },
            ..opts.clone()
        };
        &servo
    } else {
        opts
    };
    Ok(build_mission(route, home, opts)?.items.len())
}

/// Builds one mission per route of `plan` (per vehicle, and per sortie when the plan is cut into
/// sorties), in vehicle and sortie order.
///
/// Each mission waits before its take-off (`NAV_DELAY`, when the plan carries times): the first
/// sortie of an aircraft its first waypoint's time (the fleet's staggered take-off), a later
/// sortie its hold beyond `opts.refill_s` after the previous sortie landed; with
/// `opts.start_at_s` every one until start + its first waypoint's time (UTC).
///
/// Errors: [`AgriError::Limit`] when a mission has more than `opts.max_items` items (plan with
/// the budget, `plan --mission`, to cut it into missions that fit).
pub fn build_missions(plan: &PlanGeo, opts: &MissionOptions) -> Result<Vec<Mission>> {
    if plan.routes.is_empty() {
        return Err(AgriError::Planning("the plan has no waypoints and no path lines: nothing to fly".into()));
    }
    let mut out: Vec<Mission> = Vec::with_capacity(plan.routes.len());
    for (i, r) in plan.routes.iter().enumerate() {
        let t0 = r.waypoints.first().and_then(|w| w.t_s).filter(|t| t.is_finite());
        let prev_end = i
            .checked_sub(1)
            .and_then(|j| plan.routes.get(j))
            .filter(|p| p.vehicle == r.vehicle && r.sortie.is_some())
            .and_then(|p| p.waypoints.last().and_then(|w| w.t_s))
            .filter(|t| t.is_finite());
        let delay = t0.map(|t| {
            let relative = match prev_end {
                Some(e) => t - e - opts.refill_s,
                None => t,
            };
            delay_at(t, relative, opts)
        });
        let m = build_mission_with_delay(r, plan.home, opts, delay)?;
        if m.items.len() > opts.max_items {
            let sortie = r.sortie.map(|k| format!(" sortie {k}")).unwrap_or_default();
            return Err(AgriError::Limit(format!(
                "vehicle {}{sortie}: {} mission items, more than the budget of {} ({}; --max-items): plan with the budget (agri-cli plan --mission FILE) to cut it into missions that fit",
                r.vehicle,
                m.items.len(),
                opts.max_items,
                opts.autopilot
            )));
        }
        out.push(m);
    }
    Ok(out)
}

/// Rounds `v` to `decimals` places (for stable text output).
pub(crate) fn round_to(v: f64, decimals: i32) -> f64 {
    let k = 10f64.powi(decimals);
    let r = (v * k).round() / k;
    if r == 0.0 {
        0.0 // no "-0"
    } else {
        r
    }
}

/// Decimal places kept for lon/lat in mission files: 1e-9 degrees is about 0.1 mm, well inside
/// the 1e-7 degrees (1 cm) that `MISSION_ITEM_INT` carries.
pub(crate) const LONLAT_DECIMALS: i32 = 9;
/// Decimal places kept for metres, m/s and other parameters.
pub(crate) const PARAM_DECIMALS: i32 = 6;

#[cfg(test)]
mod tests {
    use super::*;

    fn route() -> GeoRoute {
        let w = |lon: f64, spray: bool, t: f64| GeoWaypoint {
            lon,
            lat: 48.0,
            spray,
            speed_mps: None,
            t_s: Some(t),
            leg: None,
            pump: None,
        };
        GeoRoute { vehicle: 0, sortie: None, waypoints: vec![w(16.0, true, 4.0), w(16.001, false, 20.0)] }
    }

    #[test]
    fn terrain_frame_on_every_position_item_and_in_the_qgc_modes() {
        let opts = MissionOptions { altitude_frame: AltitudeFrame::Terrain, ..MissionOptions::default() };
        let m = build_mission(&route(), None, &opts).unwrap();
        let nav: Vec<&MissionItem> = m.items.iter().filter(|i| i.frame != MAV_FRAME_MISSION).collect();
        assert!(nav.len() >= 4 && nav.iter().all(|i| i.frame == MAV_FRAME_GLOBAL_TERRAIN_ALT));
        let v = qgc::to_qgc_value(&m, &GeoFence::default(), opts.autopilot.mav_autopilot(), 2);
        assert_eq!(v["mission"]["globalPlanAltitudeMode"], 4);
        let items = v["mission"]["items"].as_array().unwrap();
        assert!(items.iter().filter(|i| i["frame"] == 10).all(|i| i["AltitudeMode"] == 4));
        assert_eq!(items[1]["Altitude"], 3.0, "the take-off's altitude");
        let rel = build_mission(&route(), None, &MissionOptions::default()).unwrap();
        assert!(rel.items.iter().filter(|i| i.frame != MAV_FRAME_MISSION).all(|i| i.frame == 3));
    }

    #[test]
    fn nav_delay_before_the_take_off_and_start_at_parsing() {
        let m = build_mission(&route(), None, &MissionOptions::default()).unwrap();
        assert_eq!((m.items[0].command, m.items[0].params[0]), (MAV_CMD_NAV_DELAY, 4.0));
        assert_eq!(m.items[1].command, MAV_CMD_NAV_TAKEOFF);
        assert_eq!(parse_start_at("06:05:04").unwrap(), 6 * 3600 + 5 * 60 + 4);
        for bad in ["24:00:00", "6:60:00", "noon", "06:05", "06:05:04:03", "-1:00:00"] {
            assert!(parse_start_at(bad).is_err(), "{bad}");
        }
        let px4 = MissionOptions {
            autopilot: Autopilot::Px4,
            sprayer: SprayerControl::Relay { instance: 0 },
            start_at_s: Some(0),
            ..MissionOptions::default()
        };
        assert!(px4.validate().is_err(), "PX4 reads no time of day");
        let over = MissionOptions { max_items: 5, ..MissionOptions::default() };
        assert!(matches!(over.validate(), Err(AgriError::Limit(_))));
    }

    #[test]
    fn a_mission_over_the_budget_is_refused_by_name() {
        let opts = MissionOptions { max_items: MIN_ITEMS, ..MissionOptions::default() };
        let mut r = route();
        let extra: Vec<GeoWaypoint> = (0..10)
            .map(|i| GeoWaypoint {
                lon: 16.002 + 1e-4 * f64::from(i),
                lat: 48.0 + 1e-4 * f64::from(i % 2),
                ..r.waypoints[1]
            })
            .collect();
        r.waypoints.extend(extra);
        let pg = PlanGeo { routes: vec![r], ..PlanGeo::default() };
        let e = build_missions(&pg, &opts).unwrap_err().to_string();
        assert!(e.contains("more than the budget of 8"), "{e}");
    }
}
