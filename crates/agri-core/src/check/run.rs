//! The check itself: strips, areas, lengths, obstacle crossings and distances, path outside the
//! field, per-vehicle overlap.

use super::region::{coord_ok, Obstacles, Region, MAX_COORD_M};
use super::strips::{dedup, strip};
use super::{CheckOptions, CheckReport, PathLine};
use crate::error::{AgriError, Result};
use crate::field::{Field, ObstacleShape};
use crate::path::SegmentKind;
use geo::{
    unary_union, Area, BooleanOps, BoundingRect, Distance, Euclidean, Intersects, Length, LineString, MultiLineString,
    MultiPolygon, Point, Rect,
};
use std::collections::{BTreeMap, BTreeSet};

/// A line counts as leaving the field only if its length outside (beyond the boundary tolerance)
/// exceeds this, m: the clip of a line running along the widened boundary can return slivers of
/// float noise (≈1e-9 m at field scale); a micrometre is far above that and far below any real
/// excursion.
const OUTSIDE_NOISE_M: f64 = 1e-6;

/// The checker's stage name, where a plan is stopped in it ([`crate::control`]).
const STAGE: &str = "check";

/// Checks `lines` against `field`, in local metres.
///
/// Figures (all percentages are of the sprayable area A = field parts − obstacles − no-spray):
/// - `coverage_pct` = area(sprayed ∩ sprayable) / A · 100, where sprayed is the union of the
///   strips, each spray line buffered by width / 2 with flat ends and round joins. The width is
///   the line's `width_m`, else `opts.width_m`.
/// - `outside_spray_pct` = area(sprayed − sprayable) / A · 100.
/// - `overlap_pct` = (Σ strip areas − area(sprayed)) / A · 100.
/// - `obstacle_crossings`: lines (any kind) that meet the union of the obstacles inflated by
///   `clearance_m` and then shrunk by `tol_obstacle_m`.
/// - `outside_field_path_m`: length of the lines outside the field's parts widened by
///   `tol_boundary_m`; `ground_legs_outside_m` the part of it on a transit line's first leg where
///   the line starts outside the widened field, and on its last leg where it ends outside: the
///   flights from and to a take-off or landing point off the field, which are not errors.
/// - `min_obstacle_distance_m`: smallest distance from a line to an obstacle (a Circle's exact
///   disc: distance to the centre minus the radius), 0 when a line enters one.
/// - `inter_vehicle_overlap_pct`: with spray lines of several vehicles, Σ over pairs of vehicles
///   of area(sprayed by one ∩ sprayed by the other) / A · 100.
///
/// `errors` gets one line for each line crossing an obstacle (naming the obstacles' sources), each
/// line leaving the field (with the length outside, beyond its legs to and from the ground), each
/// spray line without a usable width, each line with a non-finite or out-of-range coordinate, and
/// an empty sprayable area.
///
/// Degenerate lines are measured, not rejected: repeated consecutive vertices are dropped; a line
/// left with fewer than two vertices is counted by kind but flies and sprays nothing; a line with
/// a non-finite coordinate (or one beyond 10,000 km) is counted, reported in `errors` and
/// otherwise ignored. With A = 0 the percentages are 0 (and `errors` says why).
///
/// # Errors
///
/// [`AgriError::InvalidOptions`] for a width that is not a positive finite number or a negative or
/// non-finite clearance or tolerance; [`AgriError::InvalidField`] for a field with a non-finite
/// coordinate or a circle without a positive radius; [`AgriError::Stopped`] inside a plan that
/// is cancelled or out of time ([`crate::control`]).
pub fn check(field: &Field, lines: &[PathLine], opts: &CheckOptions) -> Result<CheckReport> {
    validate_options(opts)?;
    let region = Region::build(field, opts.clearance_m, opts.tol_obstacle_m, opts.tol_boundary_m)?;
    let area = region.allowed_area;
    let mut r = CheckReport { sprayable_area_m2: area, ..CheckReport::default() };
    let mut vehicles = BTreeSet::new();
    let mut strips: Vec<MultiPolygon<f64>> = Vec::new();
    let mut by_vehicle: BTreeMap<u32, Vec<MultiPolygon<f64>>> = BTreeMap::new();
    let mut strip_sum = 0.0;
    let mut first_width = None;

    for (i, pl) in lines.iter().enumerate() {
        crate::control::checkpoint(STAGE)?;
        vehicles.insert(pl.vehicle);
        match pl.kind {
            SegmentKind::Spray => r.n_spray_lines += 1,
            SegmentKind::Turn => r.n_turns += 1,
            SegmentKind::Transit => {}
        }
        let label = line_label(i, pl);
        if let Some(j) = pl.line.0.iter().position(|c| !coord_ok(*c)) {
            r.errors.push(format!("{label}: vertex {j} is not finite or beyond {MAX_COORD_M} m; line ignored"));
            continue;
        }
        let ls = LineString::new(dedup(&pl.line));
        let len = Euclidean.length(&ls);
        match pl.kind {
            SegmentKind::Spray => r.spray_length_m += len,
            SegmentKind::Turn => r.turn_length_m += len,
            SegmentKind::Transit => r.transit_length_m += len,
        }
        if pl.kind == SegmentKind::Spray {
            match spray_width(pl, opts) {
                Ok(w) => {
                    first_width.get_or_insert(w);
                    let (s, a) = strip(&ls.0, w);
                    strip_sum += a;
                    if !s.0.is_empty() {
                        by_vehicle.entry(pl.vehicle).or_default().push(s.clone());
                        strips.push(s);
                    }
                }
                Err(problem) => r.errors.push(format!("{label}: {problem}")),
            }
        }
        if ls.0.len() < 2 {
            continue; // flies nowhere: nothing to cross, leave or approach
        }
        let Some(bbox) = ls.bounding_rect() else {
            continue;
        };
        if let Some(sources) = crossing(&region.obs, &ls, bbox, opts.clearance_m) {
            r.obstacle_crossings += 1;
            r.errors.push(entering(&label, &sources));
        }
        let out = outside_length(&region, &ls, bbox, len);
        r.outside_field_path_m += out;
        // Only lines that leave the field pay for the tests of their ends.
        let ground = if pl.kind == SegmentKind::Transit && out > OUTSIDE_NOISE_M {
            ground_legs_outside(&region, &ls)
        } else {
            0.0
        };
        r.ground_legs_outside_m += ground;
        if ground > 0.0 {
            if let Some(d) = far_ground_end(&region, &ls, opts.max_ground_distance_m) {
                r.errors.push(format!(
                    "{label} starts or ends {} off the field, farther than the {} a take-off, landing or refill \
                     point may lie from it (--max-ground-distance-m)",
                    crate::field::reach::distance_words(d),
                    crate::field::reach::distance_words(opts.max_ground_distance_m)
                ));
            }
        }
        if out - ground > OUTSIDE_NOISE_M {
            let beyond =
                if ground > 0.0 { format!(" (beyond {ground:.2} m to or from the ground)") } else { String::new() };
            r.errors.push(format!("{label} runs {:.2} m outside the field{beyond}", out - ground));
        }
        r.min_obstacle_distance_m = obstacle_distance(&region, &ls, bbox, r.min_obstacle_distance_m);
    }
    r.path_length_m = r.spray_length_m + r.turn_length_m + r.transit_length_m;
    r.vehicles = vehicles.len();

    crate::control::checkpoint(STAGE)?;
    let sprayed = unary_union(&strips);
    crate::control::checkpoint(STAGE)?;
    let sprayed_area = sprayed.unsigned_area();
    let inside = if sprayed.0.is_empty() || region.allowed.0.is_empty() {
        0.0
    } else {
        sprayed.intersection(&region.allowed).unsigned_area()
    };
    if area > 0.0 {
        let pct = |x: f64| 100.0 * x / area;
        r.coverage_pct = pct(inside);
        // area(sprayed − allowed) = area(sprayed) − area(sprayed ∩ allowed); both differences
        // below can come out a hair negative from float round-off in the overlay, hence the clamps.
        r.outside_spray_pct = pct((sprayed_area - inside).max(0.0));
        r.overlap_pct = pct((strip_sum - sprayed_area).max(0.0));
        if by_vehicle.len() > 1 {
            r.inter_vehicle_overlap_pct = Some(pct(inter_vehicle_overlap(&by_vehicle)));
        }
        let w = opts.width_m.or(first_width);
        r.lower_bound_spray_length_m = w.map(|w| area / w);
    } else {
        r.errors.push("the field has no sprayable area (obstacles and no-spray zones cover it)".into());
    }
    Ok(r)
}

/// Rejects options out of range.
fn validate_options(opts: &CheckOptions) -> Result<()> {
    if let Some(w) = opts.width_m {
        if !w.is_finite() || w <= 0.0 || w > MAX_COORD_M {
            return Err(AgriError::option("width", format!("{w} is not a positive spray width")));
        }
    }
    let g = opts.max_ground_distance_m;
    if !(g.is_finite() && g > 0.0) {
        return Err(AgriError::option("max-ground-distance-m", format!("{g} is not a positive distance")));
    }
    for (name, v) in
        [("clearance", opts.clearance_m), ("tol-obstacle", opts.tol_obstacle_m), ("tol-boundary", opts.tol_boundary_m)]
    {
        if !v.is_finite() || !(0.0..=MAX_COORD_M).contains(&v) {
            return Err(AgriError::option(name, format!("{v} is not a distance ≥ 0")));
        }
    }
    Ok(())
}

/// The spray width of a spray line: its own, else the options'; a message when it has none usable.
fn spray_width(pl: &PathLine, opts: &CheckOptions) -> std::result::Result<f64, String> {
    match pl.width_m.or(opts.width_m) {
        None => Err("no spray width: give the line a width_m or pass a width".into()),
        Some(w) if w.is_finite() && w > 0.0 && w <= MAX_COORD_M => Ok(w),
        Some(w) => Err(format!("spray width {w} is not a positive number; strip ignored")),
    }
}

/// True when two rectangles share a point.
fn rects_meet(a: Rect<f64>, b: Rect<f64>) -> bool {
    a.min().x <= b.max().x && b.min().x <= a.max().x && a.min().y <= b.max().y && b.min().y <= a.max().y
}

/// Distance between two rectangles (0 when they meet): a lower bound of the distance between
/// anything inside them.
fn rect_distance(a: Rect<f64>, b: Rect<f64>) -> f64 {
    let dx = (b.min().x - a.max().x).max(a.min().x - b.max().x).max(0.0);
    let dy = (b.min().y - a.max().y).max(a.min().y - b.max().y).max(0.0);
    dx.hypot(dy)
}

/// When `ls` enters the crossing core of the obstacles, the sources of the obstacles it enters.
/// A line's name in the errors.
fn line_label(i: usize, pl: &PathLine) -> String {
    format!("line {i} ({}, vehicle {})", pl.kind.as_str(), pl.vehicle)
}

/// The error of a line entering obstacles.
fn entering(label: &str, sources: &str) -> String {
    format!("{label} enters obstacle {sources}")
}

/// The errors [`check`] gives for the lines of `lines` that enter an obstacle, in order, and
/// nothing else: only the obstacles are built (not the sprayable area, the widened boundary or
/// the strips), and a field without obstacles is done at once.
///
/// # Errors
///
/// As [`check`]'s, for the options and the obstacles.
pub(crate) fn crossings(field: &Field, lines: &[PathLine], opts: &CheckOptions) -> Result<Vec<String>> {
    validate_options(opts)?;
    let obs = Obstacles::build(field, opts.clearance_m, opts.tol_obstacle_m)?;
    let mut errors = Vec::new();
    if obs.core.is_empty() {
        return Ok(errors);
    }
    for (i, pl) in lines.iter().enumerate() {
        crate::control::checkpoint(STAGE)?;
        if pl.line.0.iter().any(|c| !coord_ok(*c)) {
            continue;
        }
        let ls = LineString::new(dedup(&pl.line));
        if ls.0.len() < 2 {
            continue;
        }
        let Some(bbox) = ls.bounding_rect() else { continue };
        if let Some(sources) = crossing(&obs, &ls, bbox, opts.clearance_m) {
            errors.push(entering(&line_label(i, pl), &sources));
        }
    }
    Ok(errors)
}

fn crossing(obs: &Obstacles, ls: &LineString<f64>, bbox: Rect<f64>, clearance: f64) -> Option<String> {
    let hits =
        |core: &[(geo::Polygon<f64>, Rect<f64>)]| core.iter().any(|(p, pb)| rects_meet(bbox, *pb) && p.intersects(ls));
    if !hits(&obs.core) {
        return None;
    }
    let mut names: Vec<&str> = obs.list.iter().filter(|o| hits(&o.core)).map(|o| o.source.as_str()).collect();
    if names.is_empty() {
        // The union's core can be larger than the obstacles' cores one by one (obstacles that touch
        // or lie within twice the clearance): name those the line comes within the clearance of.
        names = obs.list.iter().filter(|o| distance_to(o, ls) <= clearance).map(|o| o.source.as_str()).collect();
    }
    Some(if names.is_empty() { "(union of obstacles)".into() } else { names.join(", ") })
}

/// Exact distance from `ls` to an obstacle (0 when it enters it).
fn distance_to(o: &super::region::CheckObstacle, ls: &LineString<f64>) -> f64 {
    match &o.shape {
        ObstacleShape::Polygon(p) => Euclidean.distance(ls, p),
        ObstacleShape::Circle { centre, radius } => (Euclidean.distance(ls, &Point(*centre)) - radius).max(0.0),
    }
}

/// The smaller of `best` and the distance from `ls` to each obstacle (obstacles whose bounding box
/// is no closer than `best` are skipped: they cannot improve it).
fn obstacle_distance(region: &Region, ls: &LineString<f64>, bbox: Rect<f64>, best: Option<f64>) -> Option<f64> {
    let mut best = best;
    for o in &region.obs.list {
        if best.is_some_and(|b| rect_distance(bbox, o.bbox) >= b) {
            continue;
        }
        let d = distance_to(o, ls);
        best = Some(best.map_or(d, |m| m.min(d)));
    }
    best
}

/// Length of `ls` (of length `len`) outside the field widened by the boundary tolerance.
fn outside_length(region: &Region, ls: &LineString<f64>, bbox: Rect<f64>, len: f64) -> f64 {
    let Some(fb) = region.field_tol_bbox else {
        return len;
    };
    if !rects_meet(bbox, fb) {
        return len;
    }
    if !region.field_tol_edges.touches(ls) {
        // Wholly inside or wholly outside: one vertex tells (it is off the boundary).
        let inside = ls.0.first().is_some_and(|c| region.field_tol.intersects(c));
        return if inside { 0.0 } else { len };
    }
    let mls = MultiLineString(vec![ls.clone()]);
    let out = region.field_tol.clip(&mls, true);
    Euclidean.length(&out)
}

/// Length outside the widened field of the first leg of `ls` when `ls` starts outside it, plus
/// that of its last leg when it ends outside (a two-point line counted once): the legs from and
/// to a take-off or landing point off the field.
fn ground_legs_outside(region: &Region, ls: &LineString<f64>) -> f64 {
    let pts = &ls.0;
    let n = pts.len();
    if n < 2 {
        return 0.0;
    }
    let off = |c: &geo::Coord<f64>| !region.field_tol.intersects(c);
    let leg = |a: geo::Coord<f64>, b: geo::Coord<f64>| {
        let l = LineString::new(vec![a, b]);
        let len = Euclidean.length(&l);
        l.bounding_rect().map_or(0.0, |bb| outside_length(region, &l, bb, len))
    };
    let (first, last) = (off(&pts[0]), off(&pts[n - 1]));
    let mut s = if first { leg(pts[0], pts[1]) } else { 0.0 };
    if last && !(first && n == 2) {
        s += leg(pts[n - 2], pts[n - 1]);
    }
    s
}

/// The distance from the field of the end of `ls` (start or end, whichever is farther) that lies
/// off it, when it is more than `max_m`.
fn far_ground_end(region: &Region, ls: &LineString<f64>, max_m: f64) -> Option<f64> {
    let ends = [ls.0.first(), ls.0.last()];
    let d = ends
        .into_iter()
        .flatten()
        .filter(|c| !region.field_tol.intersects(*c))
        .map(|c| Euclidean.distance(&Point(*c), &region.field_tol))
        .fold(0.0, f64::max);
    // `!(<=)` also catches NaN.
    (!(d <= max_m)).then_some(d)
}

/// Σ over pairs of vehicles of the area both sprayed, m².
fn inter_vehicle_overlap(by_vehicle: &BTreeMap<u32, Vec<MultiPolygon<f64>>>) -> f64 {
    let unions: Vec<MultiPolygon<f64>> = by_vehicle.values().map(unary_union).collect();
    let mut total = 0.0;
    for (i, a) in unions.iter().enumerate() {
        for b in unions.iter().skip(i + 1) {
            if let (Some(ra), Some(rb)) = (a.bounding_rect(), b.bounding_rect()) {
                if rects_meet(ra, rb) {
                    total += a.intersection(b).unsigned_area();
                }
            }
        }
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;
    use geo::Coord;

    #[test]
    fn rect_distance_is_zero_when_rects_meet() {
        let a = Rect::new(Coord { x: 0.0, y: 0.0 }, Coord { x: 1.0, y: 1.0 });
        let b = Rect::new(Coord { x: 4.0, y: 5.0 }, Coord { x: 6.0, y: 6.0 });
        assert_eq!(rect_distance(a, b), 5.0);
        assert_eq!(rect_distance(a, a), 0.0);
        assert!(rects_meet(a, a) && !rects_meet(a, b));
    }

    /// `crossings` gives exactly the crossing errors of the whole check, in order: over random
    /// transit lines on a field with a hole, a tree and a polygon obstacle, and on one with none.
    #[test]
    fn crossings_are_the_checks_crossing_errors() {
        use crate::field::{Obstacle, ObstacleShape};
        use geo::{polygon, MultiPolygon};
        use proptest::prelude::*;
        let outer = polygon![(x: 0.0, y: 0.0), (x: 200.0, y: 0.0), (x: 200.0, y: 120.0), (x: 0.0, y: 120.0)];
        let hole = LineString::from(vec![(80.0, 40.0), (120.0, 40.0), (120.0, 80.0), (80.0, 80.0), (80.0, 40.0)]);
        let holed = Field {
            boundary: MultiPolygon(vec![geo::Polygon::new(outer.exterior().clone(), vec![hole])]),
            obstacles: vec![
                Obstacle {
                    shape: ObstacleShape::Circle { centre: Coord { x: 40.0, y: 90.0 }, radius: 4.0 },
                    source: "tree".into(),
                },
                Obstacle {
                    shape: ObstacleShape::Polygon(
                        polygon![(x: 150.0, y: 20.0), (x: 170.0, y: 20.0), (x: 160.0, y: 40.0)],
                    ),
                    source: "shed".into(),
                },
            ],
            no_spray: vec![],
            sensitive: vec![],
        };
        let bare =
            Field { boundary: MultiPolygon(vec![outer]), obstacles: vec![], no_spray: vec![], sensitive: vec![] };
        let opts = CheckOptions { width_m: Some(5.0), clearance_m: 0.0, ..CheckOptions::DEFAULT };
        let point = (0.0..200.0f64, 0.0..120.0f64).prop_map(|(x, y)| Coord { x, y });
        let lines = proptest::collection::vec(proptest::collection::vec(point, 1..4), 1..12);
        let mut runner = proptest::test_runner::TestRunner::new(ProptestConfig::with_cases(48));
        let entered = std::cell::Cell::new(0usize);
        runner
            .run(&lines, |ls| {
                let lines: Vec<PathLine> = ls
                    .into_iter()
                    .map(|pts| PathLine {
                        kind: SegmentKind::Transit,
                        vehicle: 0,
                        line: LineString::new(pts),
                        width_m: None,
                    })
                    .collect();
                for field in [&holed, &bare] {
                    let whole: Vec<String> = check(field, &lines, &opts)
                        .unwrap()
                        .errors
                        .into_iter()
                        .filter(|e| e.contains(" enters obstacle "))
                        .collect();
                    let alone = crossings(field, &lines, &opts).unwrap();
                    entered.set(entered.get() + alone.len());
                    prop_assert_eq!(alone, whole);
                }
                Ok(())
            })
            .unwrap();
        assert!(entered.get() > 0, "no random line entered an obstacle: the test tests nothing");
    }
}
