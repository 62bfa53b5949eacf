//! [`MISSION_OPTIONS`]: one description of every mission option (altitude, sprayer, the end of
//! the mission, the airframe, the autopilot's budgets, the fence margin, ...), in the same
//! [`OptionSpec`] form as the plan options' [`PLAN_OPTIONS`](crate::config::PLAN_OPTIONS), so
//! that `agri-cli export` / `plan --mission`, Python's `Plan.mission()` and `plan()`'s budget
//! keywords take their defaults and help from one place. The tests below check the table against
//! [`MissionOptions::default`], [`FenceOptions::default`] and the enums' names; the CLI's and the
//! Python binding's tests check their flags and signatures against the table.

use crate::config::{OptionSpec, OptionValue};

#[cfg(test)]
use super::fence::FenceOptions;
#[cfg(test)]
use super::MissionOptions;

/// Default flight altitude above home (or the terrain), m: a usual spray height for multirotor
/// sprayers.
pub const DEFAULT_ALTITUDE_M: f64 = 3.0;
/// Default servo output of `--sprayer servo`.
pub const DEFAULT_SERVO_CHANNEL: u16 = 9;
/// Default PWM with the nozzles open, µs.
pub const DEFAULT_PWM_ON: u16 = 1900;
/// Default PWM with the nozzles closed, µs.
pub const DEFAULT_PWM_OFF: u16 = 1100;
/// Default relay of `--sprayer relay`.
pub const DEFAULT_RELAY: u16 = 0;
/// Default actuator set of `--sprayer actuator`.
pub const DEFAULT_ACTUATOR: u8 = 1;

/// The words of `--sprayer`: `MAV_CMD_DO_SPRAYER`, `DO_SET_SERVO`, `DO_SET_RELAY` or
/// `DO_SET_ACTUATOR`.
pub const SPRAYER_NAMES: &[&str] = &["sprayer", "servo", "relay", "actuator"];
/// The words of `--end`: land at the last waypoint, or return to launch.
pub const END_NAMES: &[&str] = &["land", "rtl"];
/// The words of `--vehicle-type`, as [`Airframe`](super::Airframe)'s `as_str`.
pub const AIRFRAME_NAMES: &[&str] = &["quad", "heli", "hexa", "octo"];
/// The words of `--autopilot`, as [`Autopilot`](super::Autopilot)'s `as_str`.
pub const AUTOPILOT_NAMES: &[&str] = &["ardupilot", "px4", "generic"];
/// The words of `--altitude-frame`, as [`AltitudeFrame`](super::AltitudeFrame)'s `as_str`.
pub const ALTITUDE_FRAME_NAMES: &[&str] = &["relative", "terrain"];

/// The flight altitude.
pub const ALTITUDE: OptionSpec = OptionSpec {
    name: "altitude",
    cli: true,
    python: Some("altitude"),
    default: OptionValue::Float(DEFAULT_ALTITUDE_M),
    range: "positive, m",
    choices: &[],
    help: "Flight altitude above home (take-off point), metres; MAVLink relative frame 3.",
};
/// How the spray is switched.
pub const SPRAYER: OptionSpec = OptionSpec {
    name: "sprayer",
    cli: true,
    python: Some("sprayer"),
    default: OptionValue::Word("sprayer"),
    range: "sprayer, servo, relay or actuator",
    choices: SPRAYER_NAMES,
    help: "How the mission switches the spray: sprayer (DO_SPRAYER, ArduPilot), servo (DO_SET_SERVO), relay \
           (DO_SET_RELAY) or actuator (DO_SET_ACTUATOR, PX4's generic actuator: also the pump under \
           --rate-control pump).",
};
/// The servo output.
pub const SERVO_CHANNEL: OptionSpec = OptionSpec {
    name: "servo-channel",
    cli: true,
    python: Some("servo_channel"),
    default: OptionValue::Int(DEFAULT_SERVO_CHANNEL as u64),
    range: "0 to 65535",
    choices: &[],
    help: "Servo output for --sprayer servo.",
};
/// The PWM with the nozzles open.
pub const PWM_ON: OptionSpec = OptionSpec {
    name: "pwm-on",
    cli: true,
    python: Some("pwm_on"),
    default: OptionValue::Int(DEFAULT_PWM_ON as u64),
    range: "0 to 65535 µs, not --pwm-off (PX4: 1000 to 2000)",
    choices: &[],
    help: "PWM with the nozzles open, µs (--sprayer servo).",
};
/// The PWM with the nozzles closed.
pub const PWM_OFF: OptionSpec = OptionSpec {
    name: "pwm-off",
    cli: true,
    python: Some("pwm_off"),
    default: OptionValue::Int(DEFAULT_PWM_OFF as u64),
    range: "0 to 65535 µs, not --pwm-on (PX4: 1000 to 2000)",
    choices: &[],
    help: "PWM with the nozzles closed, µs (--sprayer servo).",
};
/// The relay.
pub const RELAY: OptionSpec = OptionSpec {
    name: "relay",
    cli: true,
    python: Some("relay"),
    default: OptionValue::Int(DEFAULT_RELAY as u64),
    range: "0 to 65535",
    choices: &[],
    help: "Relay number for --sprayer relay.",
};
/// The actuator set.
pub const ACTUATOR: OptionSpec = OptionSpec {
    name: "actuator",
    cli: true,
    python: Some("actuator"),
    default: OptionValue::Int(DEFAULT_ACTUATOR as u64),
    range: "1 to 4",
    choices: &[],
    help: "Actuator set for --sprayer actuator: the PX4 output given the function Peripheral via Actuator Set N \
           (-1 off, 1 on; sets 5 and 6 travel as integers in a mission upload).",
};
/// How the mission ends.
pub const END: OptionSpec = OptionSpec {
    name: "end",
    cli: true,
    python: Some("end"),
    default: OptionValue::Word("land"),
    range: "land or rtl",
    choices: END_NAMES,
    help: "How the mission ends: land at the last waypoint, or rtl (return to launch, a straight line not \
           checked against obstacles).",
};
/// The airframe.
pub const VEHICLE_TYPE: OptionSpec = OptionSpec {
    name: "vehicle-type",
    cli: true,
    python: Some("vehicle_type"),
    default: OptionValue::Word("quad"),
    range: "quad, heli, hexa or octo",
    choices: AIRFRAME_NAMES,
    help: "Airframe (the .plan's vehicleType, MAV_TYPE).",
};
/// The altitude frame.
pub const ALTITUDE_FRAME: OptionSpec = OptionSpec {
    name: "altitude-frame",
    cli: true,
    python: Some("altitude_frame"),
    default: OptionValue::Word("relative"),
    range: "relative or terrain",
    choices: ALTITUDE_FRAME_NAMES,
    help: "Altitude frame: relative to home (MAVLink frame 3) or above the terrain (frame 10, for aircraft with \
           terrain data or a rangefinder: the height above the crop on a slope).",
};
/// The UTC start of the plan's clock.
pub const START_AT: OptionSpec = OptionSpec {
    name: "start-at",
    cli: true,
    python: Some("start_at"),
    default: OptionValue::Unset,
    range: "HH:MM:SS, ArduPilot only",
    choices: &[],
    help: "UTC time HH:MM:SS at which the plan's clock starts, shared by every aircraft: each mission's \
           NAV_DELAY waits until then plus its take-off time (default: relative seconds).",
};
/// The autopilot profile.
pub const AUTOPILOT: OptionSpec = OptionSpec {
    name: "autopilot",
    cli: true,
    python: Some("autopilot"),
    default: OptionValue::Unset,
    range: "ardupilot, px4 or generic",
    choices: AUTOPILOT_NAMES,
    help: "Autopilot the missions are for (the .plan's firmwareType; its item and fence budgets). Default \
           ardupilot.",
};
/// The mission item budget.
pub const MAX_ITEMS: OptionSpec = OptionSpec {
    name: "max-items",
    cli: true,
    python: Some("max_items"),
    default: OptionValue::Unset,
    range: "8 to 65535",
    choices: &[],
    help: "Most mission items per file (default: the autopilot's). A mission over it is cut into consecutive \
           missions (sorties) when planning; export refuses it (exit 2).",
};
/// The fence budget.
pub const FENCE_MAX_VERTICES: OptionSpec = OptionSpec {
    name: "fence-max-vertices",
    cli: true,
    python: Some("fence_max_vertices"),
    default: OptionValue::Unset,
    range: "4 to 65535",
    choices: &[],
    help: "Most fence vertices, per polygon and in all (default: the autopilot's).",
};
/// The simplification tolerance.
pub const PATH_TOLERANCE: OptionSpec = OptionSpec {
    name: "path-tolerance",
    cli: true,
    python: Some("path_tolerance"),
    default: OptionValue::Float(super::simplify::DEFAULT_PATH_TOLERANCE_M),
    range: "0 to 0.5 m",
    choices: &[],
    help: "Waypoints are dropped where the flown path stays within this of the planned one, m (spray on/off \
           points, speed changes and legs with the nozzles off are kept exactly).",
};
/// The fence margin.
pub const FENCE_MARGIN: OptionSpec = OptionSpec {
    name: "fence-margin",
    cli: true,
    python: Some("fence_margin"),
    default: OptionValue::Float(super::fence::DEFAULT_FENCE_MARGIN_M),
    range: "positive, m",
    choices: &[],
    help: "Distance kept between the inclusion geofence and the field, the path, home and every refill or \
           landing point, m (ArduPilot's FENCE_MARGIN of 2 m plus GPS error).",
};

/// Every mission option, in the order the CLI's `--help` lists them. The first ones
/// ([`BUDGET_OPTIONS`]) are also options of `plan` and `batch`, which cut plans to the budget.
pub const MISSION_OPTIONS: &[OptionSpec] = &[
    AUTOPILOT,
    MAX_ITEMS,
    FENCE_MAX_VERTICES,
    PATH_TOLERANCE,
    ALTITUDE,
    SPRAYER,
    SERVO_CHANNEL,
    PWM_ON,
    PWM_OFF,
    RELAY,
    ACTUATOR,
    END,
    VEHICLE_TYPE,
    ALTITUDE_FRAME,
    START_AT,
    FENCE_MARGIN,
];

/// The autopilot profile and budgets: mission options that `plan` and `batch` (and Python's
/// `plan()`) take too, to cut the plan so that every mission fits.
pub const BUDGET_OPTIONS: &[OptionSpec] = &[AUTOPILOT, MAX_ITEMS, FENCE_MAX_VERTICES, PATH_TOLERANCE];

/// The mission option named `name` (as the CLI spells it), if there is one.
pub fn mission_option_spec(name: &str) -> Option<&'static OptionSpec> {
    MISSION_OPTIONS.iter().find(|o| o.name == name)
}

#[cfg(test)]
mod tests {
    use super::super::{AltitudeFrame, Autopilot, MissionEnd, SprayerControl};
    use super::*;
    use crate::mission::Airframe;

    fn default_of(spec: &OptionSpec) -> OptionValue {
        spec.default
    }

    #[test]
    fn defaults_are_the_mission_and_fence_defaults() {
        let m = MissionOptions::default();
        let f = FenceOptions::default();
        assert_eq!(default_of(&ALTITUDE), OptionValue::Float(m.altitude_m));
        assert_eq!(default_of(&PATH_TOLERANCE), OptionValue::Float(m.path_tolerance_m));
        assert_eq!(default_of(&FENCE_MARGIN), OptionValue::Float(f.margin_m));
        assert_eq!(m.sprayer, SprayerControl::Sprayer);
        assert_eq!(default_of(&SPRAYER), OptionValue::Word(SPRAYER_NAMES[0]));
        assert_eq!(m.end, MissionEnd::Land);
        assert_eq!(default_of(&END), OptionValue::Word(END_NAMES[0]));
        assert_eq!(default_of(&ALTITUDE_FRAME), OptionValue::Word(m.altitude_frame.as_str()));
        assert_eq!(m.vehicle_type, Airframe::Quad.mav_type());
        assert_eq!(default_of(&VEHICLE_TYPE), OptionValue::Word(Airframe::Quad.as_str()));
        // Not given: ArduPilot and its budgets.
        assert_eq!((m.autopilot, m.max_items), (Autopilot::ArduPilot, Autopilot::ArduPilot.max_items()));
        assert_eq!(f.limits, Autopilot::ArduPilot.fence_budget());
        assert_eq!(m.start_at_s, None);
        for s in [AUTOPILOT, MAX_ITEMS, FENCE_MAX_VERTICES, START_AT] {
            assert_eq!(s.default, OptionValue::Unset, "{}", s.name);
        }
        let servo = SprayerControl::servo(DEFAULT_SERVO_CHANNEL, DEFAULT_PWM_ON, DEFAULT_PWM_OFF).unwrap();
        assert_eq!(servo, SprayerControl::Servo { channel: 9, pwm_on: 1900, pwm_off: 1100 });
    }

    #[test]
    fn word_lists_are_the_enums_names() {
        let autopilots: Vec<&str> = Autopilot::ALL.iter().map(|a| a.as_str()).collect();
        assert_eq!(autopilots, AUTOPILOT_NAMES);
        let airframes: Vec<&str> = Airframe::ALL.iter().map(|a| a.as_str()).collect();
        assert_eq!(airframes, AIRFRAME_NAMES);
        let frames: Vec<&str> = [AltitudeFrame::Relative, AltitudeFrame::Terrain].iter().map(|a| a.as_str()).collect();
        assert_eq!(frames, ALTITUDE_FRAME_NAMES);
        for w in ALTITUDE_FRAME_NAMES {
            assert_eq!(w.parse::<AltitudeFrame>().unwrap().as_str(), *w);
        }
    }

    #[test]
    fn table_is_whole_and_unique() {
        let mut names: Vec<&str> = MISSION_OPTIONS.iter().map(|o| o.name).collect();
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), MISSION_OPTIONS.len());
        for o in MISSION_OPTIONS {
            assert!(!o.help.is_empty() && !o.range.is_empty(), "{}", o.name);
            assert_eq!(o.python.map(|p| p.replace('_', "-")).as_deref(), Some(o.name), "{}", o.name);
            if let OptionValue::Word(w) = o.default {
                assert!(o.choices.contains(&w), "{}", o.name);
            }
            // No name is both a plan and a mission option: the two tables together are one namespace.
            assert!(crate::config::option_spec(o.name).is_none(), "{} is in both tables", o.name);
        }
        for b in BUDGET_OPTIONS {
            assert!(mission_option_spec(b.name).is_some(), "{}", b.name);
        }
    }
}
