//! Mission files measured against the field: the flown path and the sprayed lines are rebuilt
//! from the NAV and sprayer items of each file alone ([`super::mission_in`]) and checked exactly as
//! a plan is ([`super::check`]: coverage, outside, obstacle crossings), and each file's budget
//! and geofence are checked: items, fence vertices per polygon and in all, points outside the
//! inclusion fence or within its margin, legs that leave it or enter an exclusion.

use super::mission_in::LoadedMission;
use super::{check, CheckOptions, CheckReport, PathLine};
use crate::error::{AgriError, Result};
use crate::field::{Field, LocalFrame};
use crate::mission::fence::{polygon_points, FenceLimits, CIRCLE_POINTS};
use crate::path::SegmentKind;
use geo::{Contains, Coord, Distance, Euclidean, Intersects, Line, LineString, Point, Polygon};

/// A point counts as within the fence margin only when it is closer than the margin less this,
/// m: mission files round lon/lat to 1e-9 degrees (0.1 mm) and `MISSION_ITEM_INT` carries 1e-7
/// degrees (about 1 cm).
const MARGIN_TOL_M: f64 = 0.01;

/// Options of [`check_missions`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MissionCheckOptions {
    /// Spray width, m (mission files do not carry it).
    pub width_m: f64,
    /// Clearance the path must keep from obstacles, m (as `check`'s).
    pub clearance_m: f64,
    /// Distance every point flown to and home must keep inside the inclusion fence, m.
    pub margin_m: f64,
    /// Fence budget.
    pub limits: FenceLimits,
    /// Mission items allowed per file; `None`: counted, not limited.
    pub max_items: Option<usize>,
}

/// One mission file's figures.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct MissionFileReport {
    /// The file's name, as given.
    pub name: String,
    /// Mission items.
    pub items: usize,
    /// Positions flown to (home included when the file gives it).
    pub points: usize,
    /// Vertices of each fence polygon, inclusion polygons first.
    pub fence_polygon_vertices: Vec<usize>,
    /// Inclusion polygons.
    pub inclusion_polygons: usize,
    /// Exclusion polygons.
    pub exclusion_polygons: usize,
    /// Exclusion circles.
    pub exclusion_circles: usize,
    /// Vertices of all fence polygons.
    pub fence_vertices: usize,
    /// Fence points as [`FenceLimits`] counts them.
    pub fence_points: usize,
    /// Smallest distance from a point flown to (or home) to an inclusion fence line, m, inside;
    /// `None` without an inclusion fence.
    pub min_fence_margin_m: Option<f64>,
    /// Points (home included) outside an inclusion polygon.
    pub points_outside_fence: usize,
    /// Points inside but closer than the margin to an inclusion fence line.
    pub points_within_margin: usize,
    /// Legs that leave an inclusion polygon.
    pub legs_outside_fence: usize,
    /// Legs that enter an exclusion polygon or circle.
    pub legs_in_exclusion: usize,
}

/// What [`check_missions`] measured.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct MissionCheckReport {
    /// The plan checker's figures on the rebuilt lines of all files together; its `errors` also
    /// hold every budget and fence breach, one line each naming the file.
    #[serde(flatten)]
    pub check: CheckReport,
    /// Per file.
    pub files: Vec<MissionFileReport>,
    /// Notes that are no breach (a `.plan` without an inclusion fence).
    pub warnings: Vec<String>,
}

/// The rebuilt lines of one mission: runs of legs with the nozzles on are spray lines, the others
/// transit lines.
pub fn mission_lines(m: &LoadedMission, vehicle: u32, width_m: f64, frame: &LocalFrame) -> Vec<PathLine> {
    let local = |p: [f64; 2]| frame.to_local(Coord { x: p[0], y: p[1] });
    let mut out: Vec<PathLine> = Vec::new();
    for leg in &m.legs {
        let kind = if leg.spray { SegmentKind::Spray } else { SegmentKind::Transit };
        match out.last_mut() {
            Some(l) if l.kind == kind && l.line.0.last() == Some(&local(leg.from)) => l.line.0.push(local(leg.to)),
            _ => out.push(PathLine {
                kind,
                vehicle,
                line: LineString::from(vec![local(leg.from), local(leg.to)]),
                width_m: leg.spray.then_some(width_m),
            }),
        }
    }
    out
}

fn ring_local(r: &[[f64; 2]], frame: &LocalFrame) -> Polygon<f64> {
    Polygon::new(
        LineString::from(r.iter().map(|p| frame.to_local(Coord { x: p[0], y: p[1] })).collect::<Vec<_>>()),
        vec![],
    )
}

/// Checks one file's budget and fence; pushes breaches to `errors`.
fn file_report(
    name: &str,
    m: &LoadedMission,
    frame: &LocalFrame,
    opts: &MissionCheckOptions,
    errors: &mut Vec<String>,
    warnings: &mut Vec<String>,
) -> MissionFileReport {
    let mut r =
        MissionFileReport { name: name.to_string(), items: m.items, points: m.points.len(), ..Default::default() };
    if let Some(max) = opts.max_items {
        if m.items > max {
            errors.push(format!("{name}: {} mission items, more than the {max} allowed", m.items));
        }
    }
    let Some(fence) = &m.fence else {
        return r;
    };
    r.inclusion_polygons = fence.inclusion.len();
    r.exclusion_polygons = fence.exclusion.len();
    r.exclusion_circles = fence.exclusion_circles.len() + m.inclusion_circles.len();
    r.fence_polygon_vertices = fence.inclusion.iter().chain(&fence.exclusion).map(Vec::len).collect();
    r.fence_vertices = r.fence_polygon_vertices.iter().sum();
    r.fence_points = r.fence_polygon_vertices.iter().map(|&n| polygon_points(n)).sum::<usize>()
        + CIRCLE_POINTS * r.exclusion_circles;
    for (k, &n) in r.fence_polygon_vertices.iter().enumerate() {
        if n > opts.limits.per_polygon {
            errors.push(format!(
                "{name}: fence polygon {k} has {n} vertices, more than the {} a polygon may have",
                opts.limits.per_polygon
            ));
        }
    }
    if r.fence_points > opts.limits.total {
        errors.push(format!(
            "{name}: the fence needs {} fence points, more than the {} the autopilot stores",
            r.fence_points, opts.limits.total
        ));
    }
    if fence.inclusion.is_empty() {
        warnings.push(format!("{name}: no inclusion fence"));
    }
    let pts: Vec<Coord<f64>> = m.points.iter().map(|p| frame.to_local(Coord { x: p[0], y: p[1] })).collect();
    let legs: Vec<Line<f64>> = m
        .legs
        .iter()
        .map(|l| {
            Line::new(
                frame.to_local(Coord { x: l.from[0], y: l.from[1] }),
                frame.to_local(Coord { x: l.to[0], y: l.to[1] }),
            )
        })
        .collect();
    for ring in &fence.inclusion {
        let poly = ring_local(ring, frame);
        for &p in &pts {
            let pt = Point::from(p);
            if !poly.contains(&pt) {
                r.points_outside_fence += 1;
                continue;
            }
            let d = Euclidean.distance(&pt, poly.exterior());
            r.min_fence_margin_m = Some(r.min_fence_margin_m.map_or(d, |m: f64| m.min(d)));
            if d < opts.margin_m - MARGIN_TOL_M {
                r.points_within_margin += 1;
            }
        }
        r.legs_outside_fence += legs.iter().filter(|l| !poly.contains(*l)).count();
    }
    let excl: Vec<Polygon<f64>> = fence.exclusion.iter().map(|r| ring_local(r, frame)).collect();
    let circles: Vec<(Point<f64>, f64)> = fence
        .exclusion_circles
        .iter()
        .map(|(c, rad)| (Point::from(frame.to_local(Coord { x: c[0], y: c[1] })), *rad))
        .collect();
    r.legs_in_exclusion = legs
        .iter()
        .filter(|l| {
            excl.iter().any(|e| e.intersects(*l)) || circles.iter().any(|(c, rad)| Euclidean.distance(c, *l) < *rad)
        })
        .count();
    if r.points_outside_fence > 0 {
        errors
            .push(format!("{name}: {} points (waypoints or home) outside the inclusion fence", r.points_outside_fence));
    }
    if r.points_within_margin > 0 {
        errors.push(format!(
            "{name}: {} points (waypoints or home) within {} m of the inclusion fence line (closest {:.2} m)",
            r.points_within_margin,
            opts.margin_m,
            r.min_fence_margin_m.unwrap_or(0.0)
        ));
    }
    if r.legs_outside_fence > 0 {
        errors.push(format!("{name}: {} legs leave the inclusion fence", r.legs_outside_fence));
    }
    if r.legs_in_exclusion > 0 {
        errors.push(format!("{name}: {} legs enter an exclusion fence", r.legs_in_exclusion));
    }
    r
}

/// Measures mission files `(name, mission, vehicle)` against `field` (local metres; `frame` maps
/// the files' lon/lat to it): the plan checker on the lines rebuilt from all files together
/// ([`mission_lines`]), and per file the item budget and the fence (see [`MissionFileReport`]).
/// Every breach is one line of `check.errors`.
///
/// # Errors
///
/// As [`check`], and [`AgriError::InvalidOptions`] for a width that is not positive or a margin
/// that is negative.
pub fn check_missions(
    field: &Field,
    frame: &LocalFrame,
    files: &[(String, LoadedMission, u32)],
    opts: &MissionCheckOptions,
) -> Result<MissionCheckReport> {
    if !(opts.width_m.is_finite() && opts.width_m > 0.0) {
        return Err(AgriError::option(
            "width",
            format!("mission files carry no spray width: give a positive --width, got {}", opts.width_m),
        ));
    }
    if !(opts.margin_m.is_finite() && opts.margin_m >= 0.0) {
        return Err(AgriError::option("fence-margin", format!("must be 0 or more metres, got {}", opts.margin_m)));
    }
    let lines: Vec<PathLine> = files.iter().flat_map(|(_, m, v)| mission_lines(m, *v, opts.width_m, frame)).collect();
    let copts = CheckOptions::DEFAULT.with_width(opts.width_m).with_clearance(opts.clearance_m);
    let mut rep = MissionCheckReport { check: check(field, &lines, &copts)?, ..Default::default() };
    let (mut errors, mut warnings) = (Vec::new(), Vec::new());
    for (name, m, _) in files {
        rep.files.push(file_report(name, m, frame, opts, &mut errors, &mut warnings));
    }
    rep.check.errors.extend(errors);
    rep.warnings = warnings;
    Ok(rep)
}
