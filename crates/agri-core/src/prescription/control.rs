//! How the aircraft applies each piece's rate ([`RateControl`]), and the look-ahead that commands
//! a rate change before the zone boundary ([`lead`]).
//!
//! A sprayer applies `rate = flow / (width × speed)`: with the width fixed, a rate is met either
//! by the ground speed at a fixed pump flow ([`RateControl::Speed`]: each piece's speed is
//! `flow / (rate × width)`, within `--min-speed` and `--speed`) or by the pump at a fixed speed
//! ([`RateControl::Pump`]: each piece's pump command is its flow over the pump's full flow). The
//! speeds go into the plan's waypoints and its time model (sortie cut, flight time), so the
//! mission's `DO_CHANGE_SPEED` items follow them; the pump commands go into the waypoints as a
//! fraction of the full flow ([`crate::Waypoint::pump`]), which the mission writes as the
//! sprayer servo's PWM. docs/prescriptions.md gives the autopilots' side and its sources.
//!
//! No piece is ever under-dosed: a rate that the speeds (or the pump) cannot reach from below is
//! refused ([`check`]: exit 2 naming the zone); one that would need more than `--speed` is flown
//! at `--speed` and over-dosed, with a warning naming the zone ([`warnings`]).

use super::split::Piece;
use super::OutsideZones;
use crate::config::PlanConfig;
use crate::error::{AgriError, Result};

/// Litres per minute of a rate (L/ha) over a width (m) at a speed (m/s): L/ha is 1e-4 L/m², a
/// minute 60 s.
pub fn flow_l_min(rate_l_ha: f64, width_m: f64, speed_mps: f64) -> f64 {
    rate_l_ha * 1e-4 * width_m * speed_mps * 60.0
}

/// Ground speed at which `flow` (L/min) over `width_m` applies `rate_l_ha`, m/s.
pub fn speed_for(rate_l_ha: f64, width_m: f64, flow: f64) -> f64 {
    flow / (rate_l_ha * 1e-4 * width_m * 60.0)
}

/// Speeds within this of a limit are at the limit, m/s: the plan files round speeds to 1 mm/s.
const SPEED_EPS_MPS: f64 = 1e-3;

/// How the aircraft applies a prescription's rates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum RateControl {
    /// The aircraft's own (one speed, one pump setting): the pieces carry their rates in the
    /// plan, and the missions have no rate commands. The default.
    #[default]
    None,
    /// A fixed pump flow and the ground speed per piece (`DO_CHANGE_SPEED`).
    Speed,
    /// A fixed speed and the pump command per piece (the sprayer servo's PWM).
    Pump,
}

/// The names of [`RateControl`]'s values, as `FromStr` reads them.
pub const RATE_CONTROL_NAMES: &[&str] = &["none", "speed", "pump"];

impl RateControl {
    /// The name the CLI and the Python keyword take.
    pub fn as_str(self) -> &'static str {
        match self {
            RateControl::None => "none",
            RateControl::Speed => "speed",
            RateControl::Pump => "pump",
        }
    }
}

impl std::str::FromStr for RateControl {
    type Err = AgriError;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "none" => Ok(RateControl::None),
            "speed" => Ok(RateControl::Speed),
            "pump" => Ok(RateControl::Pump),
            other => Err(AgriError::option("rate-control", format!("expected none, speed or pump, got {other:?}"))),
        }
    }
}

/// What a piece's rate sets on the aircraft (in the time model's [`crate::path::timing::Speeds`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum RateRule {
    /// The speed per rate at a fixed flow.
    Speed {
        /// The pump's fixed flow, L/min.
        flow_l_min: f64,
        /// The spray width, m.
        width_m: f64,
        /// The slowest speed flown, m/s.
        min_mps: f64,
    },
    /// The pump command per rate at the spray speed.
    Pump {
        /// The pump's flow at full command, L/min.
        max_l_min: f64,
        /// The spray width, m.
        width_m: f64,
    },
}

impl RateRule {
    /// The rule of `cfg`: `None` without a prescription or without rate control.
    pub fn of_config(cfg: &PlanConfig) -> Option<RateRule> {
        cfg.prescription.as_ref()?;
        match cfg.rate_control {
            RateControl::None => None,
            RateControl::Speed => Some(RateRule::Speed {
                flow_l_min: fixed_flow_l_min(cfg)?,
                width_m: cfg.width_m,
                min_mps: cfg.min_speed_mps,
            }),
            RateControl::Pump => Some(RateRule::Pump { max_l_min: cfg.pump_max_l_min?, width_m: cfg.width_m }),
        }
    }

    /// The speed of a spray piece at `rate_l_ha`, with `spray_mps` the spray speed (`--speed`).
    pub fn speed(&self, rate_l_ha: f64, spray_mps: f64) -> f64 {
        match *self {
            RateRule::Speed { flow_l_min, width_m, min_mps } if rate_l_ha > 0.0 => {
                // A rate out of reach was refused (`check`) or warned of (`warnings`): the clamp
                // flies it at the nearer limit.
                speed_for(rate_l_ha, width_m, flow_l_min).clamp(min_mps.min(spray_mps), spray_mps)
            }
            _ => spray_mps,
        }
    }

    /// The pump command of a spray piece at `rate_l_ha`, a fraction of the full flow, `None`
    /// under speed control.
    pub fn pump(&self, rate_l_ha: f64, spray_mps: f64) -> Option<f64> {
        match *self {
            // Clamped for round-off only: a flow above the pump's full one was refused.
            RateRule::Pump { max_l_min, width_m } => {
                Some((flow_l_min(rate_l_ha, width_m, spray_mps) / max_l_min).clamp(0.0, 1.0))
            }
            RateRule::Speed { .. } => None,
        }
    }
}

/// The rates the prescription sprays, each with the zone it comes from (`outside` for the area
/// outside every zone, unless skipped), in the prescription's order.
fn sprayed_rates(cfg: &PlanConfig) -> Vec<(f64, String)> {
    let Some(rx) = &cfg.prescription else { return Vec::new() };
    let mut out: Vec<(f64, String)> =
        rx.zones().iter().filter(|z| z.rate_l_ha > 0.0).map(|z| (z.rate_l_ha, z.label.clone())).collect();
    if cfg.outside_zones == OutsideZones::Rate {
        out.push((cfg.rate_l_ha, "the area outside every zone (--rate-l-ha)".into()));
    }
    out
}

/// The pump's fixed flow under speed control, L/min: `--flow-l-min`, else the least flow that
/// reaches every rate at or above `--min-speed` and, where the rates allow, the lowest one at
/// `--speed`: max(lowest rate × width × speed, highest rate × width × min speed). `None` when
/// nothing is sprayed.
pub fn fixed_flow_l_min(cfg: &PlanConfig) -> Option<f64> {
    if let Some(f) = cfg.flow_l_min {
        return Some(f);
    }
    let rates = sprayed_rates(cfg);
    let lo = rates.iter().map(|r| r.0).fold(f64::INFINITY, f64::min);
    let hi = rates.iter().map(|r| r.0).fold(0.0, f64::max);
    (hi > 0.0).then(|| flow_l_min(lo, cfg.width_m, cfg.speed_mps).max(flow_l_min(hi, cfg.width_m, cfg.min_speed_mps)))
}

/// Checks the rate control options against each other (what [`PlanConfig::validate`] calls).
pub fn validate_options(cfg: &PlanConfig) -> Result<()> {
    let positive = |name: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(AgriError::option(name, format!("must be a positive number, got {v}")))
        }
    };
    positive("min-speed", cfg.min_speed_mps)?;
    let lead = cfg.rate_lead_m;
    if !(lead.is_finite() && (0.0..=MAX_RATE_LEAD_M).contains(&lead)) {
        return Err(AgriError::option("rate-lead-m", format!("must be 0 to {MAX_RATE_LEAD_M} m, got {lead}")));
    }
    let rx = cfg.prescription.is_some();
    if !rx && cfg.rate_control != RateControl::None {
        return Err(AgriError::option("rate-control", "is used only with --prescription"));
    }
    if !rx && lead > 0.0 {
        return Err(AgriError::option("rate-lead-m", "is used only with --prescription"));
    }
    if let Some(f) = cfg.flow_l_min {
        positive("flow-l-min", f)?;
        if cfg.rate_control != RateControl::Speed {
            return Err(AgriError::option("flow-l-min", "is used only with --rate-control speed"));
        }
    }
    if let Some(f) = cfg.pump_max_l_min {
        positive("pump-max-l-min", f)?;
        if cfg.rate_control != RateControl::Pump {
            return Err(AgriError::option("pump-max-l-min", "is used only with --rate-control pump"));
        }
    }
    match cfg.rate_control {
        RateControl::Speed if cfg.min_speed_mps > cfg.speed_mps => Err(AgriError::option(
            "min-speed",
            format!("{} m/s is more than --speed {} m/s", cfg.min_speed_mps, cfg.speed_mps),
        )),
        RateControl::Speed if cfg.vehicles > 1 => Err(AgriError::option(
            "rate-control",
            format!(
                "speed with {} aircraft: the fleet's take-offs are scheduled at one spray speed, before the pieces' speeds are known; plan one aircraft, or use --rate-control pump",
                cfg.vehicles
            ),
        )),
        RateControl::Pump if cfg.pump_max_l_min.is_none() => Err(AgriError::option(
            "rate-control",
            "pump needs --pump-max-l-min, the pump's flow at full command (L/min), to turn each rate into a pump command",
        )),
        _ => Ok(()),
    }
}

/// The look-ahead the plan uses, m: `--rate-lead-m`, and under speed control at least the
/// braking from the fastest piece's speed to the slowest's at `--accel`, `(v₁² − v₂²) / (2a)`:
/// a slower piece's speed is commanded early enough that the aircraft has slowed to it at the
/// boundary (the autopilot brakes for a `DO_CHANGE_SPEED` over a distance, not at once).
pub fn effective_lead_m(cfg: &PlanConfig) -> f64 {
    let lead = cfg.rate_lead_m;
    let Some(rule @ RateRule::Speed { .. }) = RateRule::of_config(cfg) else { return lead };
    let rates = sprayed_rates(cfg);
    let lo = rates.iter().map(|r| r.0).fold(f64::INFINITY, f64::min);
    let hi = rates.iter().map(|r| r.0).fold(0.0, f64::max);
    if !(hi > 0.0) {
        return lead;
    }
    let (fast, slow) = (rule.speed(lo, cfg.speed_mps), rule.speed(hi, cfg.speed_mps));
    lead.max((fast * fast - slow * slow).max(0.0) / (2.0 * cfg.accel_mps2))
}

/// Longest `--rate-lead-m`, m: a hundred metres, 20 s at 5 m/s, far beyond any valve or pump.
pub const MAX_RATE_LEAD_M: f64 = 100.0;

/// Refuses a prescription whose rates the rate control cannot reach without under-dosing:
/// under speed control a rate that would need a speed below `--min-speed` at the fixed flow,
/// under pump control one that needs more than the pump's full flow at `--speed`. The error
/// names the zone.
///
/// # Errors
///
/// [`AgriError::InvalidOptions`] naming the zone, the rate and what to change.
pub fn check(cfg: &PlanConfig) -> Result<()> {
    match RateRule::of_config(cfg) {
        Some(RateRule::Speed { flow_l_min: f, width_m, min_mps }) => {
            for (r, zone) in sprayed_rates(cfg) {
                let v = speed_for(r, width_m, f);
                if v < min_mps - SPEED_EPS_MPS {
                    return Err(AgriError::option(
                        "flow-l-min",
                        format!(
                            "{zone} at {r} L/ha needs {v:.2} m/s at the pump's {f} L/min, below --min-speed {min_mps} m/s: it would be under-dosed; give a flow of at least {:.3} L/min or a lower --min-speed",
                            flow_l_min(r, width_m, min_mps)
                        ),
                    ));
                }
            }
            Ok(())
        }
        Some(RateRule::Pump { max_l_min, width_m }) => {
            for (r, zone) in sprayed_rates(cfg) {
                let need = flow_l_min(r, width_m, cfg.speed_mps);
                if need > max_l_min * (1.0 + 1e-9) {
                    return Err(AgriError::option(
                        "pump-max-l-min",
                        format!(
                            "{zone} at {r} L/ha needs {need:.3} L/min at --speed {} m/s, more than the pump's {max_l_min} L/min: it would be under-dosed; fly slower (--speed {:.2} at most)",
                            cfg.speed_mps,
                            speed_for(r, width_m, max_l_min)
                        ),
                    ));
                }
            }
            Ok(())
        }
        None => Ok(()),
    }
}

/// The summary's warnings of the rate control: each zone whose rate would need a speed above
/// `--speed` at the fixed flow, flown at `--speed` and so over-dosed (with the rate it gets),
/// and the fixed flow chosen, so that the pump can be set to it.
pub fn warnings(cfg: &PlanConfig) -> Vec<String> {
    let Some(RateRule::Speed { flow_l_min: f, width_m, .. }) = RateRule::of_config(cfg) else { return Vec::new() };
    let mut out = Vec::new();
    if cfg.flow_l_min.is_none() {
        out.push(format!("rate control by speed: the pump's fixed flow is {f:.3} L/min (--flow-l-min to set it)"));
    }
    for (r, zone) in sprayed_rates(cfg) {
        let v = speed_for(r, width_m, f);
        if v > cfg.speed_mps + SPEED_EPS_MPS {
            let got = r * v / cfg.speed_mps;
            out.push(format!(
                "{zone} at {r} L/ha needs {v:.2} m/s at {f:.3} L/min, above --speed {} m/s: flown at {} m/s it gets {got:.1} L/ha (over-dosed)",
                cfg.speed_mps, cfg.speed_mps
            ));
        }
    }
    out
}

/// The pieces of one spray line with every rate increase moved `lead_m` earlier along the line
/// (a valve, pump or the aircraft's braking takes that long to reach the new rate); a decrease
/// stays at the boundary. So the commanded rate at `s` is the highest rate of the spraying
/// pieces met within `[s, s + lead]`: the end of a lower-rate piece before a higher one gets the
/// higher rate (over-dosed by at most the lead), and the start of a lower-rate piece after a
/// higher one keeps the higher rate until the command there takes effect (a late decrease
/// over-doses the lower zone's first metres; an early one would under-dose the higher zone's
/// last). Pieces with the nozzles off (rate 0) stay as they are: the lead never sprays a rate-0
/// zone, and switching the nozzles on is not a rate change.
pub fn lead(ps: Vec<Piece>, lead_m: f64) -> Vec<Piece> {
    if !(lead_m > 0.0) || ps.len() < 2 {
        return ps;
    }
    let mut out: Vec<Piece> = Vec::with_capacity(ps.len());
    for (i, p) in ps.iter().enumerate() {
        if p.rate <= 0.0 {
            out.push(*p);
            continue;
        }
        // The spraying pieces that follow without a nozzles-off piece between, up to the lead.
        let mut s = p.s0;
        let mut cur = *p;
        for q in ps[i + 1..].iter().take_while(|q| q.rate > 0.0) {
            let start = (q.s0 - lead_m).max(p.s0);
            if start >= p.s1 {
                break;
            }
            if q.rate > cur.rate && start > s {
                // The higher rate from `start` on, within this piece.
                out.push(Piece { s0: s, s1: start, rate: cur.rate });
                s = start;
                cur = Piece { s0: start, s1: p.s1, rate: q.rate };
            } else if q.rate > cur.rate {
                cur.rate = q.rate;
            }
        }
        out.push(Piece { s0: s, s1: p.s1, rate: cur.rate });
    }
    let mut joined: Vec<Piece> = Vec::with_capacity(out.len());
    for p in out.into_iter().filter(|p| p.s1 > p.s0) {
        match joined.last_mut() {
            Some(l) if l.rate == p.rate => l.s1 = p.s1,
            _ => joined.push(p),
        }
    }
    joined
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(s0: f64, s1: f64, rate: f64) -> Piece {
        Piece { s0, s1, rate }
    }

    #[test]
    fn an_increase_moves_back_by_the_lead_and_a_decrease_stays() {
        let ps = vec![p(0.0, 10.0, 20.0), p(10.0, 20.0, 40.0), p(20.0, 30.0, 10.0)];
        let out = lead(ps, 2.0);
        assert_eq!(out, vec![p(0.0, 8.0, 20.0), p(8.0, 20.0, 40.0), p(20.0, 30.0, 10.0)]);
    }

    #[test]
    fn a_lead_longer_than_a_low_piece_takes_it_whole_and_reaches_back() {
        // 20, then 3 m at 10, then 40: with a lead of 5 the 40 starts 5 m before its boundary,
        // inside the 20 piece, and the 10 piece vanishes.
        let ps = vec![p(0.0, 10.0, 20.0), p(10.0, 13.0, 10.0), p(13.0, 30.0, 40.0)];
        let out = lead(ps, 5.0);
        assert_eq!(out, vec![p(0.0, 8.0, 20.0), p(8.0, 30.0, 40.0)]);
    }

    #[test]
    fn nozzles_off_pieces_are_never_sprayed_by_the_lead() {
        let ps = vec![p(0.0, 10.0, 0.0), p(10.0, 20.0, 40.0), p(20.0, 24.0, 0.0), p(24.0, 40.0, 60.0)];
        assert_eq!(lead(ps.clone(), 3.0), ps);
        // Never a lower rate anywhere than without the lead.
        let ps = vec![p(0.0, 7.0, 30.0), p(7.0, 9.0, 50.0), p(9.0, 20.0, 10.0), p(20.0, 21.0, 70.0)];
        let out = lead(ps.clone(), 4.0);
        for k in 0..=210 {
            let s = f64::from(k) * 0.1 + 0.05;
            let at = |v: &[Piece]| v.iter().find(|q| q.s0 <= s && s < q.s1).map_or(0.0, |q| q.rate);
            assert!(at(&out) >= at(&ps), "at {s}: {out:?}");
        }
    }

    #[test]
    fn names_round_trip() {
        for w in RATE_CONTROL_NAMES {
            assert_eq!(w.parse::<RateControl>().unwrap().as_str(), *w);
        }
        assert!("fast".parse::<RateControl>().is_err());
    }
}
