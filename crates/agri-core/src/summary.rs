//! The plan's summary: lengths from the path, coverage figures from the independent checker.

use crate::check::{check, CheckOptions, PathLine};
use crate::config::PlanConfig;
use crate::error::Result;
use crate::field::Field;
use crate::path::{Plan, SegmentKind, Summary};
use geo::{Area, LineString};

impl Summary {
    /// Records the number of swath rows.
    pub fn n_rows_hint(&mut self, n: usize) {
        self.n_swaths = n;
    }
}

/// The plan's lines as the checker takes them.
pub fn path_lines(plan: &Plan) -> Vec<PathLine> {
    plan.segments
        .iter()
        .map(|s| PathLine {
            kind: s.kind,
            vehicle: s.vehicle,
            line: LineString::from(s.points.clone()),
            width_m: (s.kind == SegmentKind::Spray).then_some(plan.width_m),
        })
        .collect()
}

/// The last safety net: a plan that flies into an obstacle is never returned.
fn refuse_crossings(rep: &crate::check::CheckReport) -> Result<()> {
    if rep.obstacle_crossings == 0 {
        return Ok(());
    }
    let first = rep.errors.iter().find(|e| e.contains("enters obstacle")).or(rep.errors.first());
    Err(crate::error::AgriError::Planning(format!(
        "no obstacle-free path found: {}",
        first.map(String::as_str).unwrap_or("the path crosses an obstacle")
    )))
}

/// The safety net of [`fill`] without the coverage figures: an error when any line of `plan`
/// enters an obstacle. For callers of [`crate::plan::plan_path`] that skip the checker's
/// coverage figures (they are most of its time: the union of the strips) but must still never
/// hand out a plan that flies into an obstacle.
pub fn ensure_no_crossing(plan: &Plan, field: &Field) -> Result<()> {
    // Every line as a transit: no strips are built, the crossing test is the same for all kinds.
    let lines: Vec<PathLine> =
        path_lines(plan).into_iter().map(|l| PathLine { kind: SegmentKind::Transit, width_m: None, ..l }).collect();
    let opts = CheckOptions { width_m: Some(plan.width_m), clearance_m: 0.0, ..CheckOptions::DEFAULT };
    // The crossings alone: the same errors as the whole check's, without its areas.
    match crate::check::crossings(field, &lines, &opts)?.first() {
        None => Ok(()),
        Some(first) => Err(crate::error::AgriError::Planning(format!("no obstacle-free path found: {first}"))),
    }
}

/// Fills the summary of `plan`: lengths, time, cells, and the checker's coverage figures.
pub fn fill(plan: &mut Plan, field: &Field, cfg: &PlanConfig) -> Result<()> {
    let lines = path_lines(plan);
    let opts = CheckOptions {
        width_m: Some(plan.width_m),
        clearance_m: 0.0,
        max_ground_distance_m: cfg.max_ground_distance_m,
        ..CheckOptions::DEFAULT
    };
    // The checker's overlay of every strip has no checkpoint inside: in a controlled plan it runs
    // where a stop does not wait for it ([`crate::control::interruptible`]).
    let owned = field.clone();
    let rep = crate::control::interruptible("check", move || check(&owned, &lines, &opts))??;
    refuse_crossings(&rep)?;
    fill_path(plan, field);
    let s = &mut plan.summary;
    s.sprayable_area_m2 = rep.sprayable_area_m2;
    s.coverage_pct = rep.coverage_pct;
    s.overlap_pct = rep.overlap_pct;
    s.outside_spray_pct = rep.outside_spray_pct;
    // The limit is written only when the plan was made with another than the default, so that
    // `check` holds the plan to its own limit and default plans keep their bytes.
    s.max_ground_distance_m = (cfg.max_ground_distance_m != crate::config::DEFAULT_MAX_GROUND_DISTANCE_M)
        .then_some(cfg.max_ground_distance_m);
    Ok(())
}

/// The summary's wind and buffers: with a wind, the wind and the downwind-first share; with
/// sensitive areas in `field` (the field as given), the buffer check of each from the plan's
/// spray lines. Nothing without either, so such plans keep their bytes.
pub fn fill_wind(plan: &mut Plan, field: &Field, cfg: &PlanConfig) -> Result<()> {
    let wind = crate::wind::Wind::of(cfg);
    plan.summary.wind = wind.map(|w| crate::path::WindSummary {
        from_deg: w.from_deg,
        speed_mps: w.speed_mps,
        downwind_first_pct: crate::downwind::downwind_first_pct(plan, w.downwind_unit()),
    });
    if field.sensitive.is_empty() {
        return Ok(());
    }
    let opts = crate::check::buffers::BufferOptions::new(cfg.buffer_m, cfg.drift_m_per_mps, wind)?;
    let areas = crate::check::buffers::check_buffers(field, &path_lines(plan), Some(plan.width_m), &opts)?;
    plan.summary.buffers =
        Some(crate::path::BufferSummary { buffer_m: cfg.buffer_m, drift_m_per_mps: cfg.drift_m_per_mps, areas });
    Ok(())
}

/// The summary's figures that need no checker: the field's area, the cells, the lengths by
/// kind and the time ([`fill`] adds the checker's; [`crate::plan::plan_path`] gives these alone).
pub fn fill_path(plan: &mut Plan, field: &Field) {
    let len = |k: SegmentKind| -> f64 {
        plan.segments.iter().filter(|x| x.kind == k).map(|x| crate::geom::polyline_length(&x.points)).sum()
    };
    let (spray, turn, transit) = (len(SegmentKind::Spray), len(SegmentKind::Turn), len(SegmentKind::Transit));
    let s = &mut plan.summary;
    s.field_area_m2 = field.boundary.0.iter().map(|p| crate::geom::exterior_only(p).unsigned_area()).sum();
    s.n_cells = plan.cells.len();
    (s.spray_length_m, s.turn_length_m, s.transit_length_m) = (spray, turn, transit);
    s.path_length_m = spray + turn + transit;
    s.est_time_s = plan.waypoints.iter().map(|w| w.t_s).fold(0.0, f64::max);
}

/// The summary's volumes with a prescription (nothing without one): the volume in all and the
/// rows per zone ([`crate::prescription::zone_rows`]), over the sprayable area of `field` (the
/// field as given, before the prescription's own no-spray zones).
pub fn fill_volumes(plan: &mut Plan, field: &Field, cfg: &PlanConfig) -> Result<()> {
    let Some(rx) = &cfg.prescription else { return Ok(()) };
    let sprayable = crate::check::sprayable_area(field)?;
    let vol = plan
        .segments
        .iter()
        .map(|s| crate::prescription::zones::segment_volume_l(s, plan.width_m, cfg.rate_l_ha))
        .sum::<f64>();
    plan.summary.volume_l = Some(vol);
    plan.summary.zones = Some(crate::prescription::zone_rows(
        rx,
        cfg.outside_zones,
        cfg.rate_l_ha,
        &sprayable,
        &plan.segments,
        plan.width_m,
    ));
    Ok(())
}
