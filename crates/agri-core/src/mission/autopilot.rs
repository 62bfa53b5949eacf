//! The autopilot a mission is written for: its `MAV_AUTOPILOT` code, what it implements (the
//! sprayer command), and how much it can store (mission items per file, fence vertices), so that
//! every file we write is one the flight controller accepts. One place for these rules: the CLI
//! and the Python binding parse their options into these types and call them.
//!
//! The budgets are the firmwares' own storage figures:
//!
//! * **ArduPilot** keeps missions in `StorageManager::StorageMission` areas, 15 bytes per
//!   command (`AP_MISSION_EEPROM_COMMAND_SIZE`) after a 4-byte version word, so
//!   `num_commands_max = (area − 4) / 15`; on a 16 kB board without SD mission storage
//!   (`BRD_SD_MISSION` 0) the Copter layout gives 718 commands ("On Pixhawk this gives 718
//!   waypoints, 46 rally points and 70 fence points", `libraries/StorageManager/StorageManager.cpp`).
//!   Command 0 is always home, which our files do not count as an item (WPL writes it as line 0,
//!   the `.plan` as `plannedHomePosition`), so 717 items. The fence areas of that layout hold
//!   48 + 256 + 256 = 560 bytes (the 70 fence points of 8 bytes); `AC_PolyFence_loader` writes a
//!   4-byte magic word, per polygon a type byte and a vertex-count byte (`uint8_t`: at most 255
//!   vertices per polygon), 8 bytes per vertex (lat, lon as `int32`), and a 1-byte end marker.
//! * **PX4** keeps missions in its dataman: `DM_KEY_WAYPOINTS_OFFBOARD_0_MAX` items,
//!   `NUM_MISSIONS_SUPPORTED` = 2000 with the SD-card file backend
//!   (`src/modules/navigator/navigation.h`), 500 with the RAM backend (the figure of issue 18;
//!   the build option `CONFIG_NUM_MISSION_ITMES_SUPPORTED` sets it); fence vertices are dataman
//!   items too, `DM_KEY_FENCE_POINTS_MAX` = 64, the first of them holding the fence's statistics
//!   (`mavlink_mission.h`: "fence & safe points use the first item for the stats").
//! * **Generic**: only the protocol's limit, `MISSION_COUNT.count` being a `uint16_t`.

use super::fence::FenceLimits;
use super::SprayerControl;
use crate::error::{AgriError, Result};
use std::fmt;
use std::str::FromStr;

/// `MAV_AUTOPILOT_GENERIC`.
pub const MAV_AUTOPILOT_GENERIC: u8 = 0;
/// `MAV_AUTOPILOT_ARDUPILOTMEGA`: the firmware that implements `MAV_CMD_DO_SPRAYER`.
pub const MAV_AUTOPILOT_ARDUPILOTMEGA: u8 = 3;
/// `MAV_AUTOPILOT_PX4`.
pub const MAV_AUTOPILOT_PX4: u8 = 12;

/// ArduPilot Copter's mission items per file on a board without SD mission storage: 718
/// commands of the 16 kB storage layout, less command 0 (home).
pub const ARDUPILOT_MAX_ITEMS: usize = 717;
/// PX4's mission items with the dataman's RAM backend.
pub const PX4_MAX_ITEMS: usize = 500;
/// PX4's mission items with the dataman on the SD card (`NUM_MISSIONS_SUPPORTED`), for
/// `--max-items` on such a board.
pub const PX4_SD_MAX_ITEMS: usize = 2000;
/// The MAVLink mission protocol's limit: `MISSION_COUNT.count` is a `uint16_t`.
pub const MAVLINK_MAX_ITEMS: usize = u16::MAX as usize;

/// The firmware a mission is written for.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Autopilot {
    /// ArduPilot (Copter): implements `MAV_CMD_DO_SPRAYER`, `NAV_DELAY` with a UTC time.
    #[default]
    ArduPilot,
    /// PX4: no `DO_SPRAYER` (use a servo or a relay), `NAV_DELAY` in seconds only.
    Px4,
    /// Any other MAVLink autopilot: the protocol's limits only.
    Generic,
}

impl Autopilot {
    /// Every profile, in the order the options list them.
    pub const ALL: [Autopilot; 3] = [Autopilot::ArduPilot, Autopilot::Px4, Autopilot::Generic];

    /// The option value: `ardupilot`, `px4` or `generic`.
    pub fn as_str(self) -> &'static str {
        match self {
            Autopilot::ArduPilot => "ardupilot",
            Autopilot::Px4 => "px4",
            Autopilot::Generic => "generic",
        }
    }

    /// `MAV_AUTOPILOT` of the `.plan` file's `firmwareType`.
    pub fn mav_autopilot(self) -> u8 {
        match self {
            Autopilot::ArduPilot => MAV_AUTOPILOT_ARDUPILOTMEGA,
            Autopilot::Px4 => MAV_AUTOPILOT_PX4,
            Autopilot::Generic => MAV_AUTOPILOT_GENERIC,
        }
    }

    /// Mission items per file (home not counted; see the module documentation).
    pub fn max_items(self) -> usize {
        match self {
            Autopilot::ArduPilot => ARDUPILOT_MAX_ITEMS,
            Autopilot::Px4 => PX4_MAX_ITEMS,
            Autopilot::Generic => MAVLINK_MAX_ITEMS,
        }
    }

    /// Fence vertices per polygon and fence points in all ([`FenceLimits`]: the fence storage
    /// rules are in `mission::fence`, beside the writer that keeps to them).
    pub fn fence_budget(self) -> FenceLimits {
        match self {
            Autopilot::ArduPilot => FenceLimits::ARDUPILOT,
            Autopilot::Px4 => FenceLimits::PX4,
            Autopilot::Generic => FenceLimits { per_polygon: MAVLINK_MAX_ITEMS, total: MAVLINK_MAX_ITEMS },
        }
    }

    /// True when `NAV_DELAY` may wait for a time of day (params 2 to 4, UTC). PX4's mission
    /// import reads only param 1 (seconds) of `NAV_DELAY`.
    pub fn delay_until_time(self) -> bool {
        !matches!(self, Autopilot::Px4)
    }

    /// Checks that the autopilot implements `ctl`: PX4 has no `MAV_CMD_DO_SPRAYER`; ArduPilot's
    /// missions have no `MAV_CMD_DO_SET_ACTUATOR` (PX4's generic actuator).
    pub fn check_sprayer(self, ctl: SprayerControl) -> Result<()> {
        match (self, ctl) {
            (Autopilot::Px4, SprayerControl::Sprayer) => Err(AgriError::option(
                "autopilot",
                "PX4 does not implement MAV_CMD_DO_SPRAYER: switch the nozzles with a generic actuator, a servo or a relay (sprayer actuator, servo or relay)",
            )),
            (Autopilot::ArduPilot, SprayerControl::Actuator { .. }) => Err(AgriError::option(
                "autopilot",
                "MAV_CMD_DO_SET_ACTUATOR is PX4's generic actuator, not among ArduPilot's mission commands: switch the nozzles with DO_SPRAYER, a servo or a relay (sprayer sprayer, servo or relay), or give --autopilot px4 or generic",
            )),
            _ => Ok(()),
        }
    }
}

impl fmt::Display for Autopilot {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Autopilot {
    type Err = AgriError;

    fn from_str(s: &str) -> Result<Self> {
        Autopilot::ALL.into_iter().find(|a| a.as_str() == s).ok_or_else(|| {
            AgriError::option("autopilot", format!("must be \"ardupilot\", \"px4\" or \"generic\", got {s:?}"))
        })
    }
}

/// The airframe, as the `.plan` file's `vehicleType` (`MAV_TYPE`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Airframe {
    /// Quadrotor, `MAV_TYPE` 2.
    #[default]
    Quad,
    /// Helicopter, 4.
    Heli,
    /// Hexarotor, 13.
    Hexa,
    /// Octorotor, 14.
    Octo,
}

impl Airframe {
    /// Every airframe, in the order the options list them.
    pub const ALL: [Airframe; 4] = [Airframe::Quad, Airframe::Heli, Airframe::Hexa, Airframe::Octo];

    /// The option value: `quad`, `heli`, `hexa` or `octo`.
    pub fn as_str(self) -> &'static str {
        match self {
            Airframe::Quad => "quad",
            Airframe::Heli => "heli",
            Airframe::Hexa => "hexa",
            Airframe::Octo => "octo",
        }
    }

    /// `MAV_TYPE`.
    pub fn mav_type(self) -> u8 {
        match self {
            Airframe::Quad => 2,
            Airframe::Heli => 4,
            Airframe::Hexa => 13,
            Airframe::Octo => 14,
        }
    }
}

impl FromStr for Airframe {
    type Err = AgriError;

    fn from_str(s: &str) -> Result<Self> {
        Airframe::ALL.into_iter().find(|a| a.as_str() == s).ok_or_else(|| {
            AgriError::option("vehicle-type", format!("must be \"quad\", \"heli\", \"hexa\" or \"octo\", got {s:?}"))
        })
    }
}

impl SprayerControl {
    /// True for the controls that can set a pump's flow (a servo's PWM, an actuator's value),
    /// not only switch it.
    pub fn sets_a_pump(self) -> bool {
        matches!(self, SprayerControl::Servo { .. } | SprayerControl::Actuator { .. })
    }

    /// `DO_SET_ACTUATOR` on actuator set `index`, checked: 1 to 4. Sets 5 and 6 are params 5
    /// and 6, which a mission upload (`MISSION_ITEM_INT`) carries as integers: a pump's value
    /// between −1 and 1 would not survive it.
    pub fn actuator(index: u64) -> Result<SprayerControl> {
        match u8::try_from(index) {
            Ok(i @ 1..=super::ACTUATORS_IN_FLOAT_PARAMS) => Ok(SprayerControl::Actuator { index: i }),
            _ => Err(AgriError::option(
                "actuator",
                format!(
                    "must be 1 to 4 (Peripheral via Actuator Set 1 to 4: sets 5 and 6 travel as integers in MISSION_ITEM_INT), got {index}"
                ),
            )),
        }
    }

    /// `DO_SET_SERVO` on `channel`, checked: the two PWM values must differ (else the nozzles
    /// could never be told apart on and off).
    pub fn servo(channel: u16, pwm_on: u16, pwm_off: u16) -> Result<SprayerControl> {
        if pwm_on == pwm_off {
            return Err(AgriError::option("pwm-on", "--pwm-on and --pwm-off must differ"));
        }
        Ok(SprayerControl::Servo { channel, pwm_on, pwm_off })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn autopilot_names_round_trip_and_unknown_is_an_option_error() {
        for a in Autopilot::ALL {
            assert_eq!(a.as_str().parse::<Autopilot>().ok(), Some(a));
            assert_eq!(a.to_string(), a.as_str());
        }
        let e = "apm".parse::<Autopilot>().unwrap_err().to_string();
        assert!(e.contains("autopilot") && e.contains("apm"), "{e}");
        assert_eq!(Autopilot::default(), Autopilot::ArduPilot);
    }

    #[test]
    fn budgets_follow_the_firmwares_storage() {
        // ArduPilot: (area − 4) / 15 over the Copter areas gives 718 commands, home one of them.
        assert_eq!(Autopilot::ArduPilot.max_items() + 1, 718);
        assert_eq!(Autopilot::Px4.max_items(), 500);
        assert_eq!(Autopilot::Generic.max_items(), 65_535);
        let f = Autopilot::ArduPilot.fence_budget();
        assert_eq!(f.per_polygon, 255);
        // 5 bytes of header and end, 8 a fence point, within the Copter's 560 bytes.
        assert!(5 + 8 * f.total <= 560 && 5 + 8 * (f.total + 1) > 560);
        let p = Autopilot::Px4.fence_budget();
        assert!(p.per_polygon <= p.total && p.total <= 64);
    }

    #[test]
    fn px4_refuses_do_sprayer_and_takes_a_servo() {
        assert!(Autopilot::Px4.check_sprayer(SprayerControl::Sprayer).is_err());
        let servo = SprayerControl::servo(9, 1900, 1100).unwrap();
        assert!(Autopilot::Px4.check_sprayer(servo).is_ok());
        assert!(Autopilot::ArduPilot.check_sprayer(SprayerControl::Sprayer).is_ok());
        assert!(SprayerControl::servo(9, 1500, 1500).is_err());
        let act = SprayerControl::actuator(1).unwrap();
        assert!(Autopilot::Px4.check_sprayer(act).is_ok() && Autopilot::Generic.check_sprayer(act).is_ok());
        assert!(Autopilot::ArduPilot.check_sprayer(act).unwrap_err().to_string().contains("DO_SET_ACTUATOR"));
        assert!(SprayerControl::actuator(0).is_err() && SprayerControl::actuator(5).is_err());
        assert!(act.sets_a_pump() && !SprayerControl::Sprayer.sets_a_pump());
        assert_eq!(Autopilot::Px4.mav_autopilot(), 12);
        assert!(!Autopilot::Px4.delay_until_time() && Autopilot::ArduPilot.delay_until_time());
    }

    #[test]
    fn airframe_codes() {
        let codes: Vec<u8> = Airframe::ALL.iter().map(|a| a.mav_type()).collect();
        assert_eq!(codes, vec![2, 4, 13, 14]);
        for a in Airframe::ALL {
            assert_eq!(a.as_str().parse::<Airframe>().ok(), Some(a));
        }
        assert!("tri".parse::<Airframe>().is_err());
    }
}
