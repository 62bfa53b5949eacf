//! Missions cut to the item budget: where an aircraft's mission (or a sortie's) still has more
//! items than the autopilot stores, the plan is cut into consecutive missions with the sortie
//! machinery ([`crate::route::sortie`]): each lands at the refill point, the next file is
//! uploaded, and it resumes where the last stopped, nozzles on, so nothing is missed or sprayed
//! twice.
//!
//! The item count is one more limit beside the tank and the battery. The sortie cutter measures
//! volume and flight time; the item count of a sortie is known only once its mission is built
//! (after [`super::simplify`]), so [`plan_within_items`] counts with the mission builder itself
//! ([`super::count_items`], the count the files get) and searches the flight time per sortie
//! that makes every mission fit: the longest time (fewest sorties) at which every file is within
//! the budget, by bisection between 0 and the longest aircraft's flight. Items grow with the
//! work flown, so a shorter sortie has no more items, but not exactly in proportion: the cut is
//! within the budget, not always the one with the fewest sorties.

use super::read::plan_geo_from_plan;
use super::{count_items, MissionOptions, PlanGeo};
use crate::config::PlanConfig;
use crate::control::Control;
use crate::error::{AgriError, Result};
use crate::field::{Field, LocalFrame};
use crate::path::Plan;
use crate::route::sortie::{cut_plan_with, Limits};

/// Bisection steps of the flight time per sortie: the time found is within 1/256 of the
/// longest aircraft's flight of the best, at a cut each step.
const STEPS: usize = 8;

/// The most items of any mission of `pg`, with the route that has them.
fn worst(pg: &PlanGeo, opts: &MissionOptions) -> Result<(usize, u32, Option<u32>)> {
    let mut w = (0, 0, None);
    for r in &pg.routes {
        let n = count_items(r, pg.home, opts)?;
        if n > w.0 {
            w = (n, r.vehicle, r.sortie);
        }
    }
    Ok(w)
}

/// Plans `field` with `cfg` ([`crate::plan::plan`]) so that every mission fits
/// `opts.max_items` (see the module documentation). Plans are mapped to lon/lat with the field's
/// `frame` as the missions will be written ([`super::read::plan_geo_from_plan`]); a field in
/// local metres without an `origin` is placed at (0, 0): the count needs lon/lat only for
/// MAVLink's 1e-7° grid.
///
/// Errors: those of planning; [`AgriError::Limit`] when no cut fits the budget (a budget below
/// the fixed items of a mission with the flights out and back, or one that a stretch of the work
/// between two possible cuts exceeds).
pub fn plan_within_items(
    field: &Field,
    cfg: &PlanConfig,
    opts: &MissionOptions,
    frame: &LocalFrame,
    origin: Option<[f64; 2]>,
) -> Result<Plan> {
    plan_within_items_with(field, cfg, opts, frame, origin, &Control::default())
}

/// [`plan_within_items`] under `control` (a cancel flag, a progress callback), as
/// [`crate::plan_with()`]: the time budget `cfg.time_budget_s` and the flag hold for the whole
/// search, every plan and cut it makes.
///
/// # Errors
///
/// As [`plan_within_items`], and [`AgriError::Stopped`] when cancelled or out of time.
pub fn plan_within_items_with(
    field: &Field,
    cfg: &PlanConfig,
    opts: &MissionOptions,
    frame: &LocalFrame,
    origin: Option<[f64; 2]>,
    control: &Control,
) -> Result<Plan> {
    cfg.validate_time_budget()?;
    crate::control::run(control, cfg.time_budget_s, || within_items(field, cfg, opts, frame, origin))
}

/// [`plan_within_items`] under the control already set.
fn within_items(
    field: &Field,
    cfg: &PlanConfig,
    opts: &MissionOptions,
    frame: &LocalFrame,
    origin: Option<[f64; 2]>,
) -> Result<Plan> {
    opts.validate()?;
    let to_geo = |p: &Plan| plan_geo_from_plan(p, frame, origin.or(Some([0.0, 0.0])));
    let p = crate::plan::plan(field, cfg)?;
    let (n, v, k) = worst(&to_geo(&p)?, opts)?;
    if n <= opts.max_items {
        return Ok(p);
    }
    let (uncut, parts) = crate::plan::path_and_parts(field, cfg)?;
    let base = Limits::from_config(cfg).unwrap_or_else(|| Limits::unlimited(cfg));
    let span = {
        let mut by: std::collections::BTreeMap<u32, (f64, f64)> = std::collections::BTreeMap::new();
        for w in &uncut.waypoints {
            let e = by.entry(w.vehicle).or_insert((w.t_s, w.t_s));
            *e = (e.0.min(w.t_s), e.1.max(w.t_s));
        }
        by.values().map(|(a, b)| b - a).fold(0.0, f64::max)
    };
    let (mut lo, mut hi) = (0.0, base.flight_s.min(span));
    let mut best: Option<Plan> = None;
    for step in 0..STEPS {
        crate::control::progress(crate::plan::SORTIES, step as f64 / STEPS as f64)?;
        let mid = 0.5 * (lo + hi);
        let mut q = uncut.clone();
        let limits = Limits { flight_s: mid, ..base };
        match cut_plan_with(&mut q, &parts, cfg, &limits) {
            Ok(()) if worst(&to_geo(&q)?, opts)?.0 <= opts.max_items => {
                lo = mid;
                best = Some(q);
            }
            Ok(()) => hi = mid,
            // Too short to reach the work and come back: longer sorties.
            Err(AgriError::Planning(_) | AgriError::Limit(_)) => lo = mid,
            Err(e) => return Err(e),
        }
    }
    let Some(mut q) = best else {
        let sortie = k.map(|k| format!(" sortie {k}")).unwrap_or_default();
        return Err(AgriError::Limit(format!(
            "the mission item budget of {} ({}; --max-items) cannot be met: vehicle {v}{sortie} needs {n} items, and no cut into sorties brings every mission within it (a budget below the fixed items of a sortie with its flights out and back)",
            opts.max_items, opts.autopilot
        )));
    };
    crate::plan::finish(&mut q, field, cfg)?;
    Ok(q)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::{check, CheckOptions, PathLine};
    use crate::field::{parse_field_geojson, FieldInput, ParseOptions};
    use crate::mission::read::plan_geo_from_plan;
    use crate::mission::{build_missions, Mission, SprayerControl, MAV_CMD_NAV_DELAY, MAV_CMD_NAV_WAYPOINT};
    use crate::path::SegmentKind;
    use geo::{Coord, LineString};

    const FIELD: &str = include_str!("../../../../fields/fiboa_at_withhole_4p0ha.geojson");

    fn field() -> FieldInput {
        parse_field_geojson(FIELD, &ParseOptions::default()).unwrap()
    }

    /// The spray lines flown by `missions`, rebuilt from their items alone (the nozzles on from a
    /// sprayer-on item to the next sprayer-off item, along the NAV_WAYPOINTs between), in the
    /// field's local metres.
    fn spray_lines(missions: &[Mission], input: &FieldInput) -> Vec<PathLine> {
        let mut out = Vec::new();
        for m in missions {
            let (mut on, mut line): (bool, Vec<Coord<f64>>) = (false, Vec::new());
            let mut last: Option<Coord<f64>> = None;
            for it in &m.items {
                if it.command == MAV_CMD_NAV_WAYPOINT {
                    let p = input.frame.to_local(Coord { x: it.params[5], y: it.params[4] });
                    if on {
                        line.push(p);
                    }
                    last = Some(p);
                } else if let Some(s) = it.spray_state(SprayerControl::Sprayer) {
                    if s && !on {
                        line = last.into_iter().collect();
                    } else if !s && on && line.len() >= 2 {
                        out.push(PathLine {
                            kind: SegmentKind::Spray,
                            vehicle: m.vehicle,
                            line: LineString::from(std::mem::take(&mut line)),
                            width_m: Some(5.0),
                        });
                    }
                    on = s;
                }
            }
        }
        out
    }

    #[test]
    fn sample_field_missions_have_fewer_items_and_spray_as_the_plan() {
        let input = field();
        let cfg = PlanConfig::new(5.0);
        let p = crate::plan::plan(&input.field, &cfg).unwrap();
        let pg = plan_geo_from_plan(&p, &input.frame, None).unwrap();
        let exact = MissionOptions { path_tolerance_m: 0.0, ..MissionOptions::default() };
        let all = build_missions(&pg, &exact).unwrap();
        let fewer = build_missions(&pg, &MissionOptions::default()).unwrap();
        let (n_all, n_fewer) = (all[0].items.len(), fewer[0].items.len());
        assert!(n_fewer * 10 < n_all * 8, "{n_fewer} items against {n_all}: not a fifth fewer");
        assert!(n_fewer <= MissionOptions::default().max_items);
        let r = check(&input.field, &spray_lines(&fewer, &input), &CheckOptions::default()).unwrap();
        assert!(
            (r.coverage_pct - p.summary.coverage_pct).abs() <= 0.05,
            "{} vs {}",
            r.coverage_pct,
            p.summary.coverage_pct
        );
        assert!(r.outside_spray_pct <= p.summary.outside_spray_pct + 0.01, "{}", r.outside_spray_pct);
    }

    #[test]
    fn a_small_budget_cuts_the_mission_into_sorties_that_fit_and_spray_it_all() {
        let input = field();
        let cfg = PlanConfig::new(5.0);
        let opts = MissionOptions { max_items: 200, ..MissionOptions::default() };
        let p = plan_within_items(&input.field, &cfg, &opts, &input.frame, None).unwrap();
        let ms = build_missions(&plan_geo_from_plan(&p, &input.frame, None).unwrap(), &opts).unwrap();
        assert!(ms.len() >= 3, "{} missions", ms.len());
        assert!(ms.iter().all(|m| m.items.len() <= 200));
        let whole = crate::plan::plan(&input.field, &cfg).unwrap();
        let r = check(&input.field, &spray_lines(&ms, &input), &CheckOptions::default()).unwrap();
        assert!((r.coverage_pct - whole.summary.coverage_pct).abs() <= 0.05, "{}", r.coverage_pct);
        assert!(r.outside_spray_pct <= whole.summary.outside_spray_pct + 0.01);
        // Nothing sprayed twice beyond the uncut plan's overlap (cuts abut).
        assert!(
            r.overlap_pct <= whole.summary.overlap_pct + 0.05,
            "{} vs {}",
            r.overlap_pct,
            whole.summary.overlap_pct
        );
    }

    #[test]
    fn a_budget_below_a_sorties_fixed_items_is_a_limit_error() {
        let input = field();
        let opts = MissionOptions { max_items: 9, ..MissionOptions::default() };
        let e = plan_within_items(&input.field, &PlanConfig::new(5.0), &opts, &input.frame, None).unwrap_err();
        assert!(matches!(e, AgriError::Limit(_)), "{e}");
        assert!(e.to_string().contains("cannot be met"), "{e}");
    }

    #[test]
    fn fleet_missions_wait_their_take_off_time() {
        let input = field();
        let mut cfg = PlanConfig::new(5.0);
        // A home the three share: their take-offs are staggered to keep the separation.
        cfg.homes = crate::plan::plan(&input.field, &cfg)
            .unwrap()
            .waypoints
            .first()
            .map_or(crate::config::Homes::None, |w| crate::config::Homes::Shared(w.pos));
        cfg.vehicles = 3;
        let p = crate::plan::plan(&input.field, &cfg).unwrap();
        let pg = plan_geo_from_plan(&p, &input.frame, None).unwrap();
        for start in [None, Some(3600 * 9 + 59 * 60 + 30)] {
            let opts = MissionOptions { start_at_s: start, ..MissionOptions::default() };
            let ms = build_missions(&pg, &opts).unwrap();
            assert_eq!(ms.len(), 3);
            let mut delays = Vec::new();
            for (m, r) in ms.iter().zip(&pg.routes) {
                let d = m.items[0];
                let t = r.waypoints[0].t_s.unwrap();
                if start.is_none() && t <= 0.0 {
                    // No wait: no NAV_DELAY (ArduPilot would read 0 s as a time of day).
                    assert_eq!(d.command, crate::mission::MAV_CMD_NAV_TAKEOFF);
                    delays.push(t);
                    continue;
                }
                assert_eq!(d.command, MAV_CMD_NAV_DELAY);
                match start {
                    None => assert!((d.params[0] - t).abs() < 1e-9 && d.params[1] == -1.0),
                    Some(s) => {
                        let at = (f64::from(s) + t).round() as u32 % 86_400;
                        assert_eq!(d.params[0], -1.0);
                        let hms = (d.params[1] as u32, d.params[2] as u32, d.params[3] as u32);
                        assert_eq!(hms, (at / 3600, at / 60 % 60, at % 60));
                    }
                }
                delays.push(t);
            }
            assert!(delays.iter().any(|t| *t > 1.0), "the take-offs are staggered: {delays:?}");
        }
    }
}
