//! MAVLink waypoint files, `QGC WPL 110`, as ArduPilot's Mission Planner and QGroundControl read
//! them.
//!
//! Line 1 is the header `QGC WPL 110`. Each further line is one item with 12 tab-separated
//! fields: index, current (1 on the first line only), frame, command, param1..param4,
//! param5 (latitude), param6 (longitude), param7 (altitude), autocontinue. Item 0 is the home
//! position (frame 0, command 16, altitude above mean sea level: written 0, the autopilot replaces
//! it with its own home); the mission proper starts at index 1.
//!
//! NaN parameters (an unchanged yaw) are written as 0, which ArduPilot reads as "no change" for
//! these commands; QGroundControl's loader needs exactly 12 fields, Mission Planner needs numbers.
//! `MAV_CMD_DO_SET_ACTUATOR` is the exception: there 0 would move the five other actuators to
//! their middle, so its NaN ("unchanged") is written `NaN`, which QGroundControl's, Mission
//! Planner's and pymavlink's number parsers read as NaN.

use super::{
    round_to, Mission, LONLAT_DECIMALS, MAV_CMD_DO_SET_ACTUATOR, MAV_CMD_NAV_WAYPOINT, MAV_FRAME_GLOBAL, PARAM_DECIMALS,
};
use std::fmt::Write;

/// The header line of the format.
pub const WPL_HEADER: &str = "QGC WPL 110";
/// Number of tab-separated fields of an item line.
pub const WPL_FIELDS: usize = 12;

fn fmt_num(v: f64, decimals: i32) -> String {
    let v = if v.is_finite() { round_to(v, decimals) } else { 0.0 };
    format!("{v}")
}

/// The mission as `QGC WPL 110` text (lines end with `\n`).
pub fn to_wpl(m: &Mission) -> String {
    let mut s = String::with_capacity(64 * (m.items.len() + 2));
    s.push_str(WPL_HEADER);
    s.push('\n');
    let home = [0.0, 0.0, 0.0, 0.0, m.home[1], m.home[0], 0.0];
    let rows = std::iter::once((MAV_FRAME_GLOBAL, MAV_CMD_NAV_WAYPOINT, home, true))
        .chain(m.items.iter().map(|it| (it.frame, it.command, it.params, it.autocontinue)));
    for (i, (frame, command, params, auto)) in rows.enumerate() {
        let current = u8::from(i == 0);
        let _ = write!(s, "{i}\t{current}\t{frame}\t{command}");
        for (k, p) in params.iter().enumerate() {
            let d = if k == 4 || k == 5 { LONLAT_DECIMALS } else { PARAM_DECIMALS };
            s.push('\t');
            if command == MAV_CMD_DO_SET_ACTUATOR && p.is_nan() {
                s.push_str("NaN");
            } else {
                s.push_str(&fmt_num(*p, d));
            }
        }
        let _ = writeln!(s, "\t{}", u8::from(auto));
    }
    s
}
