//! Waypoints as CSV, for anything else: `lat,lon,alt,speed,spray,t_s`, one row per waypoint in
//! flight order (one file per vehicle).
//!
//! `alt` is metres above home, `speed` the commanded speed of the leg that starts at the
//! waypoint in m/s (0 at the last one), `spray` 1 when the nozzles are on for that leg, `t_s`
//! the estimated seconds since take-off (empty where the plan gives none).

use super::{round_to, Mission, LONLAT_DECIMALS, PARAM_DECIMALS};
use std::fmt::Write;

/// The header line.
pub const CSV_HEADER: &str = "lat,lon,alt,speed,spray,t_s";

/// The mission's waypoints as CSV text (lines end with `\n`).
pub fn to_csv(m: &Mission) -> String {
    let mut s = String::with_capacity(48 * (m.route.waypoints.len() + 1));
    s.push_str(CSV_HEADER);
    s.push('\n');
    let n = m.route.waypoints.len();
    for (i, w) in m.route.waypoints.iter().enumerate() {
        let last = i + 1 == n;
        let speed = if last { 0.0 } else { w.leg_speed(m.spray_speed_mps, m.transit_speed_mps) };
        let t = w.t_s.filter(|t| t.is_finite()).map(|t| format!("{}", round_to(t, 3))).unwrap_or_default();
        let _ = writeln!(
            s,
            "{},{},{},{},{},{}",
            round_to(w.lat, LONLAT_DECIMALS),
            round_to(w.lon, LONLAT_DECIMALS),
            round_to(m.altitude_m, PARAM_DECIMALS),
            round_to(speed, PARAM_DECIMALS),
            u8::from(w.spray && !last),
            t
        );
    }
    s
}
