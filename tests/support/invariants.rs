//! The invariants every returned plan must satisfy, shared by the bad-input corpus test
//! (`tests/bad_inputs.rs`), the regression tests (`tests/regression.rs`) and the fuzz targets
//! (`fuzz/`, which include this file with `#[path]`, so that one definition serves both).
//!
//! A plan is acceptable when the independent checker (`agri_core::check::check`, with its own
//! default tolerances: 5 cm into an obstacle, 1 cm out of the field) finds no obstacle crossed and
//! no path outside the field (but for the legs from and to a home point, which may lie outside
//! it, and the transits between the parts of a MultiPolygon field, which must leave it), the spray stays inside the sprayable region up to float dust, every
//! coordinate is finite, and the waypoints' times never go back.

use agri_core::check::path_lines;
use agri_core::check::{check, CheckOptions};
use agri_core::field::Field;
use agri_core::{Plan, SegmentKind};

/// Spray outside the sprayable region that counts as float dust, as a share of the sprayable
/// area, %: the same bound as the property tests (`tests/properties.rs`).
pub const OUTSIDE_DUST_PCT: f64 = 0.01;

/// Spray outside the sprayable region that counts as float dust in absolute terms, m² per metre
/// of spray line: a strip 1 mm wide along every spray line. It covers tiny fields, where 0.01 %
/// of the area is less than the boolean overlay's rounding along the strips' edges.
pub const OUTSIDE_DUST_M2_PER_M: f64 = 1e-3;

/// Checks `plan` of `field`; the error says which invariant failed.
pub fn plan_invariants(field: &Field, plan: &Plan) -> Result<(), String> {
    for (i, s) in plan.segments.iter().enumerate() {
        if s.points.len() < 2 {
            return Err(format!("segment {i} ({}) has {} points", s.kind.as_str(), s.points.len()));
        }
        if s.points.iter().any(|c| !(c.x.is_finite() && c.y.is_finite())) {
            return Err(format!("segment {i} ({}) has a non-finite point", s.kind.as_str()));
        }
    }
    if !plan.segments.iter().any(|s| s.kind == SegmentKind::Spray) {
        return Err("the plan sprays nothing".into());
    }
    // Times run on per aircraft (each aircraft's clock starts at its take-off delay).
    let mut last_t: std::collections::BTreeMap<u32, f64> = Default::default();
    for (i, w) in plan.waypoints.iter().enumerate() {
        if !(w.pos.x.is_finite() && w.pos.y.is_finite() && w.t_s.is_finite() && w.speed_mps.is_finite()) {
            return Err(format!("waypoint {i} is not finite: {w:?}"));
        }
        let last = last_t.entry(w.vehicle).or_insert(f64::NEG_INFINITY);
        if w.t_s < *last {
            return Err(format!("waypoint {i} (vehicle {}): time goes back from {last} to {}", w.vehicle, w.t_s));
        }
        *last = w.t_s;
    }
    let rep =
        check(field, &path_lines(plan), &CheckOptions::DEFAULT).map_err(|e| format!("the checker failed: {e}"))?;
    // The legs the planner flies outside the free space, where it must leave the field: from and
    // to a home point (which may lie outside the field: each aircraft's first and last transit,
    // and with sorties those of every sortie), and the transits from one part of a MultiPolygon
    // field to another. Every other line, transits inside one part included, must stay in.
    let lines = path_lines(plan);
    let several_parts = field.boundary.0.len() > 1;
    let mut ends: std::collections::BTreeMap<(u32, u32), (usize, usize)> = Default::default();
    for (i, l) in lines.iter().enumerate() {
        let sortie = plan.segments.get(i).map_or(0, |s| s.sortie);
        ends.entry((l.vehicle, sortie)).and_modify(|e| e.1 = i).or_insert((i, i));
    }
    // The part of the field (by index) a point lies in or on; None outside every part.
    let part_of = |c: geo::Coord<f64>| {
        use geo::Intersects;
        field
            .boundary
            .0
            .iter()
            .position(|p| geo::Polygon::new(p.exterior().clone(), vec![]).intersects(&geo::Point::from(c)))
    };
    // A transit from one part to another; a transit inside one part must stay in it.
    let between_parts = |l: &agri_core::check::PathLine| {
        let (Some(&a), Some(&b)) = (l.line.0.first(), l.line.0.last()) else { return false };
        part_of(a) != part_of(b)
    };
    let homes = plan.home.is_some() || plan.summary.vehicles.is_some();
    let home_leg = |i: usize| homes && ends.values().any(|&(a, b)| i == a || i == b);
    let inner: Vec<_> = lines
        .into_iter()
        .enumerate()
        .filter(|(i, l)| {
            let transit = l.kind == SegmentKind::Transit;
            !(transit && ((several_parts && between_parts(l)) || home_leg(*i)))
        })
        .map(|(_, l)| l)
        .collect();
    let mut inner_rep = None;
    let mut inner_check = || -> Result<agri_core::check::CheckReport, String> {
        if inner_rep.is_none() {
            inner_rep =
                Some(check(field, &inner, &CheckOptions::DEFAULT).map_err(|e| format!("the checker failed: {e}"))?);
        }
        Ok(inner_rep.clone().unwrap_or_default())
    };
    if rep.obstacle_crossings > 0 {
        if inner_check()?.obstacle_crossings > 0 {
            return Err(format!("{} obstacle crossings: {:?}", rep.obstacle_crossings, rep.errors));
        }
        return Err(format!(
            "{} obstacle crossings on a leg outside the free space: {:?}",
            rep.obstacle_crossings, rep.errors
        ));
    }
    if rep.outside_field_path_m > 0.0 {
        let outside = inner_check()?.outside_field_path_m;
        if outside > 0.0 {
            return Err(format!("{outside} m of path outside the field: {:?}", rep.errors));
        }
    }
    let outside_m2 = rep.outside_spray_pct / 100.0 * rep.sprayable_area_m2;
    let dust_m2 = OUTSIDE_DUST_M2_PER_M * rep.spray_length_m;
    if rep.outside_spray_pct >= OUTSIDE_DUST_PCT && outside_m2 > dust_m2 {
        return Err(format!(
            "spray outside the sprayable region: {:.4} % ({outside_m2:.4} m², more than {dust_m2:.4} m² of dust)",
            rep.outside_spray_pct
        ));
    }
    Ok(())
}
