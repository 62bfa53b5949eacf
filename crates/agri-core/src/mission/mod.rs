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

pub mod csv;
pub mod fence;
pub mod kml;
pub mod qgc;
pub mod read;
pub mod wpl;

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
/// MAVLink command `MAV_CMD_DO_CHANGE_SPEED`.
pub const MAV_CMD_DO_CHANGE_SPEED: u16 = 178;
/// MAVLink command `MAV_CMD_DO_SET_RELAY`.
pub const MAV_CMD_DO_SET_RELAY: u16 = 181;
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

/// `MAV_AUTOPILOT_ARDUPILOTMEGA`: the firmware that implements `MAV_CMD_DO_SPRAYER`.
pub const MAV_AUTOPILOT_ARDUPILOTMEGA: u8 = 3;
/// `MAV_AUTOPILOT_PX4`.
pub const MAV_AUTOPILOT_PX4: u8 = 12;

/// Speed type of `MAV_CMD_DO_CHANGE_SPEED` param 1: ground speed.
const SPEED_TYPE_GROUND: f64 = 1.0;
/// Two leg speeds closer than this are the same commanded speed, m/s (plan files round speeds to
/// 1 mm/s).
const SAME_SPEED_MPS: f64 = 1e-3;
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

/// Options of mission building and serialisation.
#[derive(Debug, Clone, PartialEq)]
pub struct MissionOptions {
    /// Flight altitude above the home position, m (relative frame 3). Default 3 m, a usual spray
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
    /// `MAV_AUTOPILOT` of the `.plan` file. Default ArduPilot (3).
    pub firmware_type: u8,
    /// `MAV_TYPE` of the `.plan` file. Default 2 (quadrotor); 4 helicopter, 13 hexarotor,
    /// 14 octorotor.
    pub vehicle_type: u8,
    /// Acceptance radius of waypoints, m (param 2 of `NAV_WAYPOINT`; 0 lets the autopilot use
    /// its default). Default 0.
    pub accept_radius_m: f64,
}

impl Default for MissionOptions {
    fn default() -> Self {
        MissionOptions {
            altitude_m: 3.0,
            spray_speed_mps: 5.0,
            transit_speed_mps: 8.0,
            sprayer: SprayerControl::Sprayer,
            end: MissionEnd::Land,
            firmware_type: MAV_AUTOPILOT_ARDUPILOTMEGA,
            vehicle_type: 2,
            accept_radius_m: 0.0,
        }
    }
}

impl MissionOptions {
    /// Checks the ranges: finite positive altitude and speeds, non-negative radius.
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
    fn nav(command: u16, lat: f64, lon: f64, alt: f64, p1: f64, p2: f64) -> Self {
        MissionItem {
            command,
            frame: MAV_FRAME_GLOBAL_RELATIVE_ALT,
            params: [p1, p2, 0.0, f64::NAN, lat, lon, alt],
            autocontinue: true,
        }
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
                if p[0] != f64::from(channel) {
                    None
                } else if p[1] == f64::from(pwm_on) {
                    Some(true)
                } else if p[1] == f64::from(pwm_off) {
                    Some(false)
                } else {
                    None
                }
            }
            SprayerControl::Relay { instance } if self.command == MAV_CMD_DO_SET_RELAY => {
                (p[0] == f64::from(instance)).then_some(p[1] != 0.0)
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
    /// The route it was built from (for CSV and checks).
    pub route: GeoRoute,
    /// Flight altitude above home, m.
    pub altitude_m: f64,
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

/// Builds one vehicle's mission from its route.
///
/// Items: `NAV_TAKEOFF` at home to the altitude; `DO_CHANGE_SPEED` to the first leg's speed;
/// then for every waypoint a `NAV_WAYPOINT`, followed (the autopilot runs DO items when it leaves
/// the waypoint) by the sprayer off where a spray leg ends, a speed change where the next leg's
/// speed differs, and the sprayer on where a spray leg starts; finally `NAV_LAND` at the last
/// waypoint or `NAV_RETURN_TO_LAUNCH`.
pub fn build_mission(route: &GeoRoute, home: Option<[f64; 2]>, opts: &MissionOptions) -> Result<Mission> {
    opts.validate()?;
    let wps = &route.waypoints;
    let Some(first) = wps.first() else {
        return Err(AgriError::Planning(format!("vehicle {} has no waypoints to fly", route.vehicle)));
    };
    if wps.len() > MAX_WAYPOINTS {
        return Err(AgriError::Limit(format!(
            "vehicle {} has {} waypoints, more than {MAX_WAYPOINTS}",
            route.vehicle,
            wps.len()
        )));
    }
    let home = home.unwrap_or([first.lon, first.lat]);
    check_lonlat(home[0], home[1], "home")?;
    let alt = opts.altitude_m;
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
    items.push(MissionItem::nav(MAV_CMD_NAV_TAKEOFF, home[1], home[0], alt, 0.0, 0.0));
    let mut speed = leg_speed(first)?;
    items.push(speed_item(speed));
    let mut spraying = false;
    let mut n_on = 0;
    let n = wps.len();
    for (i, w) in wps.iter().enumerate() {
        check_lonlat(w.lon, w.lat, &format!("vehicle {} waypoint {i}", route.vehicle))?;
        items.push(MissionItem::nav(MAV_CMD_NAV_WAYPOINT, w.lat, w.lon, alt, 0.0, opts.accept_radius_m));
        let last = i + 1 == n;
        let leg_spray = w.spray && !last;
        if spraying && !leg_spray {
            items.push(sprayer_item(opts.sprayer, false));
            spraying = false;
        }
        if !last {
            let v = leg_speed(w)?;
            if (v - speed).abs() > SAME_SPEED_MPS {
                items.push(speed_item(v));
                speed = v;
            }
        }
        if !spraying && leg_spray {
            items.push(sprayer_item(opts.sprayer, true));
            spraying = true;
            n_on += 1;
        }
    }
    let end = wps.last().unwrap_or(first);
    match opts.end {
        MissionEnd::Land => items.push(MissionItem::nav(MAV_CMD_NAV_LAND, end.lat, end.lon, 0.0, 0.0, 0.0)),
        MissionEnd::ReturnToLaunch => items.push(MissionItem::action(MAV_CMD_NAV_RETURN_TO_LAUNCH, 0.0, 0.0, 0.0, 0.0)),
    }
    Ok(Mission {
        vehicle: route.vehicle,
        home,
        items,
        route: route.clone(),
        altitude_m: alt,
        spray_speed_mps: opts.spray_speed_mps,
        transit_speed_mps: opts.transit_speed_mps,
        n_spray_on: n_on,
    })
}

/// Builds one mission per route of `plan` (per vehicle, and per sortie when the plan is cut into
/// sorties), in vehicle and sortie order.
pub fn build_missions(plan: &PlanGeo, opts: &MissionOptions) -> Result<Vec<Mission>> {
    if plan.routes.is_empty() {
        return Err(AgriError::Planning("the plan has no waypoints and no path lines: nothing to fly".into()));
    }
    plan.routes.iter().map(|r| build_mission(r, plan.home, opts)).collect()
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
