//! The plan checker on hand-made fields and plans whose figures are computed by hand.

use agri_core::check::{check, min_separation, CheckOptions, CheckReport, PathLine};
use agri_core::field::{Field, LocalFrame, Obstacle, ObstacleShape};
use agri_core::io::plan_in::{parse_plan_geojson, PlanWaypoint};
use agri_core::AgriError;
use agri_core::SegmentKind;
use geo::{coord, Coord, LineString, MultiPolygon, Polygon};
use proptest::prelude::*;

/// Float tolerance on areas and lengths computed through the polygon overlay (its integer grid
/// is far finer than this on a 100 m field).
const EPS: f64 = 1e-6;

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Polygon<f64> {
    Polygon::new(LineString::from(vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)]), vec![])
}

/// The 100 × 100 m square field.
fn square() -> Field {
    Field {
        boundary: MultiPolygon(vec![rect(0.0, 0.0, 100.0, 100.0)]),
        obstacles: vec![],
        no_spray: vec![],
        sensitive: vec![],
    }
}

fn with_obstacle(mut field: Field, shape: ObstacleShape, source: &str) -> Field {
    field.obstacles.push(Obstacle { shape, source: source.into() });
    field
}

fn pl(kind: SegmentKind, vehicle: u32, pts: &[(f64, f64)], width_m: Option<f64>) -> PathLine {
    PathLine { kind, vehicle, line: LineString::from(pts.to_vec()), width_m }
}

fn spray(pts: &[(f64, f64)]) -> PathLine {
    pl(SegmentKind::Spray, 0, pts, Some(5.0))
}

fn transit(pts: &[(f64, f64)]) -> PathLine {
    pl(SegmentKind::Transit, 0, pts, None)
}

/// The 20 north-south swaths of width 5 covering the square exactly, with the 19 straight turns
/// joining them along the top and bottom edges (boustrophedon).
fn boustrophedon() -> Vec<PathLine> {
    let mut lines = Vec::new();
    for k in 0..20 {
        let x = 2.5 + 5.0 * k as f64;
        let (a, b) = if k % 2 == 0 { (0.0, 100.0) } else { (100.0, 0.0) };
        lines.push(spray(&[(x, a), (x, b)]));
        if k < 19 {
            lines.push(pl(SegmentKind::Turn, 0, &[(x, b), (x + 5.0, b)], None));
        }
    }
    lines
}

fn run(field: &Field, lines: &[PathLine]) -> CheckReport {
    check(field, lines, &CheckOptions::default()).unwrap_or_else(|e| panic!("check failed: {e}"))
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol
}

#[test]
fn exact_cover_of_the_square() {
    let r = run(&square(), &boustrophedon());
    assert!(close(r.sprayable_area_m2, 10_000.0, EPS), "{r:?}");
    assert!(close(r.coverage_pct, 100.0, EPS), "{r:?}");
    assert!(close(r.overlap_pct, 0.0, EPS) && close(r.outside_spray_pct, 0.0, EPS), "{r:?}");
    assert!(close(r.spray_length_m, 2000.0, EPS) && close(r.turn_length_m, 95.0, EPS));
    assert!(close(r.path_length_m, 2095.0, EPS) && r.transit_length_m == 0.0);
    assert_eq!((r.n_spray_lines, r.n_turns, r.vehicles), (20, 19, 1));
    assert!(close(r.lower_bound_spray_length_m.unwrap_or(0.0), 2000.0, EPS));
    assert_eq!(r.outside_field_path_m, 0.0, "turns run along the boundary, inside the tolerance");
    assert_eq!((r.obstacle_crossings, r.min_obstacle_distance_m, r.inter_vehicle_overlap_pct), (0, None, None));
    assert!(r.errors.is_empty(), "{:?}", r.errors);
}

#[test]
fn missing_half_the_swaths_is_half_the_coverage() {
    let lines: Vec<PathLine> =
        boustrophedon().into_iter().filter(|l| l.kind == SegmentKind::Spray).step_by(2).collect();
    let r = run(&square(), &lines);
    assert!(close(r.coverage_pct, 50.0, EPS), "{r:?}");
}

#[test]
fn a_swath_sticking_out_sprays_outside_and_leaves_the_field() {
    let mut lines = boustrophedon();
    // The first swath goes on 10 m beyond the top edge: 10 × 5 m² outside, 0.5 % of the field.
    lines[0] = spray(&[(2.5, 0.0), (2.5, 110.0)]);
    let r = run(&square(), &lines);
    assert!(close(r.coverage_pct, 100.0, EPS), "{r:?}");
    assert!(close(r.outside_spray_pct, 0.5, EPS), "{r:?}");
    assert!(close(r.overlap_pct, 0.0, EPS), "{r:?}");
    // 10 m outside, less the 0.01 m boundary tolerance.
    assert!(close(r.outside_field_path_m, 9.99, 1e-4), "{r:?}");
    assert_eq!(r.errors.len(), 1, "{:?}", r.errors);
    assert!(
        r.errors[0].contains("line 0 (spray, vehicle 0)") && r.errors[0].contains("9.99 m outside"),
        "{:?}",
        r.errors
    );
}

#[test]
fn overlapping_swaths_count_as_overlap() {
    // Strips [0, 5] and [2, 7] across the field: 3 × 100 m² sprayed twice, 7 × 100 covered.
    let lines = [spray(&[(2.5, 0.0), (2.5, 100.0)]), spray(&[(4.5, 0.0), (4.5, 100.0)])];
    let r = run(&square(), &lines);
    assert!(close(r.overlap_pct, 3.0, EPS), "{r:?}");
    assert!(close(r.coverage_pct, 7.0, EPS), "{r:?}");
    assert!(close(r.outside_spray_pct, 0.0, EPS), "{r:?}");
}

#[test]
fn polyline_swath_sprays_its_buffer() {
    // An L-shaped swath of width 5 (x = 2.5 north, then y = 97.5 east to x = 50): two strips
    // that overlap on 2.5 × 2.5 at the inner corner, plus the round join at the outer corner, a
    // quarter disc of radius 2.5 centred on (2.5, 97.5), inside the field.
    let line = spray(&[(2.5, 0.0), (2.5, 97.5), (50.0, 97.5)]);
    let r = run(&square(), &[line]);
    let area = 97.5 * 5.0 + 47.5 * 5.0 - 2.5 * 2.5 + std::f64::consts::PI * 2.5 * 2.5 / 4.0;
    assert!(close(r.coverage_pct, area / 100.0, 0.01), "{r:?} vs {}", area / 100.0);
    assert!(close(r.overlap_pct, 0.0, EPS), "a polyline does not overlap itself: {r:?}");
}

#[test]
fn transit_through_a_hole_is_a_crossing() {
    let field = with_obstacle(square(), ObstacleShape::Polygon(rect(40.0, 40.0, 60.0, 60.0)), "feature 1");
    let through = transit(&[(10.0, 50.0), (90.0, 50.0)]);
    let around = transit(&[(10.0, 70.0), (90.0, 70.0)]);
    let r = run(&field, &[through.clone(), around.clone()]);
    assert!(close(r.sprayable_area_m2, 9_600.0, EPS), "{r:?}");
    assert_eq!(r.obstacle_crossings, 1, "{r:?}");
    assert_eq!(r.min_obstacle_distance_m, Some(0.0));
    assert_eq!(r.errors.len(), 1);
    assert!(r.errors[0].contains("line 0 (transit, vehicle 0) enters obstacle feature 1"), "{:?}", r.errors);
    let r = run(&field, &[around]);
    assert_eq!(r.obstacle_crossings, 0);
    assert!(close(r.min_obstacle_distance_m.unwrap_or(-1.0), 10.0, EPS), "{r:?}");
    assert!(r.errors.is_empty());
    assert!(close(r.transit_length_m, 80.0, EPS) && close(r.path_length_m, 80.0, EPS));
}

#[test]
fn obstacle_tolerance_and_clearance() {
    let field = with_obstacle(square(), ObstacleShape::Polygon(rect(40.0, 40.0, 60.0, 60.0)), "feature 1");
    let at = |y: f64| transit(&[(10.0, y), (90.0, y)]);
    // Grazing the edge or entering less than the 0.05 m tolerance is not a crossing.
    for y in [60.0, 59.97, 40.04] {
        assert_eq!(run(&field, &[at(y)]).obstacle_crossings, 0, "y = {y}");
    }
    for y in [59.9, 40.1] {
        assert_eq!(run(&field, &[at(y)]).obstacle_crossings, 1, "y = {y}");
    }
    // A 5 m clearance (less the 0.05 m tolerance): 3 or 4 m off the obstacle is a crossing, 5 or
    // 6 m is not.
    let opts = CheckOptions::default().with_clearance(5.0);
    let n = |y: f64| check(&field, &[at(y)], &opts).map(|r| r.obstacle_crossings).unwrap_or(99);
    assert_eq!((n(63.0), n(66.0), n(36.0), n(35.0)), (1, 0, 1, 0));
    // Without tolerance, grazing the edge counts.
    let opts = CheckOptions::default().with_tol_obstacle(0.0);
    assert_eq!(check(&field, &[at(60.0)], &opts).map(|r| r.obstacle_crossings), Ok(1));
}

#[test]
fn hole_left_in_the_boundary_is_an_obstacle() {
    let mut poly = rect(0.0, 0.0, 100.0, 100.0);
    poly.interiors_push(LineString::from(vec![(40.0, 40.0), (40.0, 60.0), (60.0, 60.0), (60.0, 40.0), (40.0, 40.0)]));
    let field = Field { boundary: MultiPolygon(vec![poly]), obstacles: vec![], no_spray: vec![], sensitive: vec![] };
    let r = run(&field, &[transit(&[(10.0, 50.0), (90.0, 50.0)])]);
    assert!(close(r.sprayable_area_m2, 9_600.0, EPS), "{r:?}");
    assert_eq!(r.obstacle_crossings, 1);
    assert!(r.errors[0].contains("field part 0 ring 1"), "{:?}", r.errors);
}

#[test]
fn flights_from_and_to_a_home_off_the_field_are_measured_but_no_error() {
    // A home 50 m west of the square's south-west corner: the transits from it to the first
    // swath and back from the last swath's end each run 50 m outside, less the 0.01 m tolerance.
    let mut lines = vec![transit(&[(-50.0, 0.0), (0.0, 0.0), (2.5, 0.0)])];
    lines.extend(boustrophedon());
    lines.push(transit(&[(97.5, 0.0), (0.0, 0.0), (-50.0, 0.0)]));
    let r = run(&square(), &lines);
    assert!(close(r.outside_field_path_m, 2.0 * 49.99, 1e-4), "{r:?}");
    assert!(close(r.ground_legs_outside_m, r.outside_field_path_m, 1e-9), "{r:?}");
    assert!(r.errors.is_empty(), "{:?}", r.errors);
    // A transit that leaves the field between two points inside it is an error, beside the legs
    // from the ground (9.99 + 95 + 9.99 m); so is a turn that starts outside (only transits take
    // off and land).
    lines.push(transit(&[(97.5, 0.0), (97.5, -10.0), (2.5, -10.0), (2.5, 0.0)]));
    lines.push(pl(SegmentKind::Turn, 0, &[(-5.0, 50.0), (2.5, 50.0)], None));
    let r = run(&square(), &lines);
    assert!(close(r.ground_legs_outside_m, 2.0 * 49.99, 1e-4), "{r:?}");
    assert!(close(r.outside_field_path_m, 2.0 * 49.99 + 114.98 + 4.99, 1e-3), "{r:?}");
    assert_eq!(r.errors.len(), 2, "{:?}", r.errors);
    assert!(r.errors[0].contains("(transit, vehicle 0) runs 114.98 m outside"), "{:?}", r.errors);
    assert!(r.errors[1].contains("(turn, vehicle 0) runs 4.99 m outside"), "{:?}", r.errors);
}

#[test]
fn turn_leaving_the_field_is_measured() {
    let mut lines = boustrophedon();
    // Replace the last turn by a loop 3 m above the top edge: 3 + 5 + 3 m, less 2 × 0.01 m tolerance.
    let last_turn = lines.iter().rposition(|l| l.kind == SegmentKind::Turn).unwrap_or(0);
    lines[last_turn] = pl(SegmentKind::Turn, 0, &[(92.5, 100.0), (92.5, 103.0), (97.5, 103.0), (97.5, 100.0)], None);
    let r = run(&square(), &lines);
    assert!(close(r.outside_field_path_m, 10.98, 1e-4), "{r:?}");
    assert!(close(r.turn_length_m, 18.0 * 5.0 + 11.0, EPS), "{r:?}");
    assert_eq!(r.errors.len(), 1);
    assert!(
        r.errors[0].contains(&format!("line {last_turn} (turn, vehicle 0) runs 10.98 m outside")),
        "{:?}",
        r.errors
    );
    // A wider boundary tolerance absorbs it.
    let opts = CheckOptions::default().with_tol_boundary(3.5);
    let r = check(&square(), &lines, &opts).unwrap_or_default();
    assert_eq!(r.outside_field_path_m, 0.0);
    assert!(r.errors.is_empty());
}

#[test]
fn circle_obstacles() {
    let pole = ObstacleShape::Circle { centre: coord! {x: 50.0, y: 50.0}, radius: 5.0 };
    let field = with_obstacle(square(), pole, "feature 2");
    let disc = std::f64::consts::PI * 25.0;
    let r = run(&field, &boustrophedon());
    // The circle is a 64-gon on it (as the reference makes it): 0.16 % less than the disc.
    assert!(close(r.sprayable_area_m2, 10_000.0 - disc, 0.15), "{r:?}");
    assert!(close(r.coverage_pct, 100.0, EPS), "{r:?}");
    assert!(close(r.outside_spray_pct, 100.0 * disc / r.sprayable_area_m2, 0.002), "{r:?}");
    // The spray lines x = 47.5 and x = 52.5 pass 2.5 m from the centre: they cross the pole.
    assert_eq!(r.obstacle_crossings, 2, "{r:?}");
    assert!(r.errors.iter().any(|e| e.contains("enters obstacle feature 2")), "{:?}", r.errors);
    assert_eq!(r.min_obstacle_distance_m, Some(0.0));

    let at = |y: f64| transit(&[(0.0, y), (100.0, y)]);
    let r = run(&field, &[at(57.0)]);
    assert_eq!(r.obstacle_crossings, 0);
    // Distance to the centre minus the radius, exactly.
    assert!(close(r.min_obstacle_distance_m.unwrap_or(-1.0), 2.0, 1e-12), "{r:?}");
    assert_eq!(run(&field, &[at(53.0)]).obstacle_crossings, 1);
    let opts = CheckOptions::default().with_clearance(3.0);
    assert_eq!(check(&field, &[at(57.0)], &opts).map(|r| r.obstacle_crossings), Ok(1));
    assert_eq!(check(&field, &[at(58.5)], &opts).map(|r| r.obstacle_crossings), Ok(0));
}

#[test]
fn no_spray_zone_is_outside_spray_not_an_error() {
    let mut field = square();
    field.no_spray.push(rect(0.0, 0.0, 10.0, 10.0));
    let r = run(&field, &boustrophedon());
    assert!(close(r.sprayable_area_m2, 9_900.0, EPS));
    assert!(close(r.coverage_pct, 100.0, EPS));
    assert!(close(r.outside_spray_pct, 100.0 * 100.0 / 9_900.0, EPS), "{r:?}");
    assert!(r.errors.is_empty());
}

#[test]
fn several_vehicles_overlap_between_them() {
    // Vehicle 0 sprays the west half, vehicle 1 the east half and once more the strip x ∈ [45, 50].
    let mut lines = Vec::new();
    for k in 0..20 {
        let x = 2.5 + 5.0 * k as f64;
        lines.push(pl(SegmentKind::Spray, u32::from(k >= 10), &[(x, 0.0), (x, 100.0)], None));
    }
    lines.push(pl(SegmentKind::Spray, 1, &[(47.5, 0.0), (47.5, 100.0)], None));
    let opts = CheckOptions::default().with_width(5.0);
    let r = check(&square(), &lines, &opts).unwrap_or_default();
    assert_eq!(r.vehicles, 2);
    assert!(close(r.inter_vehicle_overlap_pct.unwrap_or(-1.0), 5.0, EPS), "{r:?}");
    assert!(close(r.overlap_pct, 5.0, EPS) && close(r.coverage_pct, 100.0, EPS), "{r:?}");
    // A line's own width wins over the options'.
    lines[0].width_m = Some(1.0);
    let r = check(&square(), &lines, &opts).unwrap_or_default();
    assert!(close(r.coverage_pct, 96.0, EPS), "{r:?}");
}

#[test]
fn missing_or_bad_width_is_reported() {
    let lines = [
        pl(SegmentKind::Spray, 0, &[(2.5, 0.0), (2.5, 100.0)], None),
        pl(SegmentKind::Spray, 0, &[(7.5, 0.0), (7.5, 100.0)], Some(-2.0)),
        spray(&[(12.5, 0.0), (12.5, 100.0)]),
    ];
    let r = run(&square(), &lines);
    assert_eq!(r.errors.len(), 2, "{:?}", r.errors);
    assert!(r.errors[0].starts_with("line 0 (spray, vehicle 0): no spray width"), "{:?}", r.errors);
    assert!(r.errors[1].starts_with("line 1 (spray, vehicle 0): spray width -2"), "{:?}", r.errors);
    assert!(close(r.coverage_pct, 5.0, EPS), "only the third strip counts: {r:?}");
    assert!(close(r.spray_length_m, 300.0, EPS));
    assert_eq!(r.n_spray_lines, 3);
}

#[test]
fn bad_options_and_fields_are_errors() {
    let lines = boustrophedon();
    for opts in [
        CheckOptions::default().with_width(0.0),
        CheckOptions::default().with_width(f64::NAN),
        CheckOptions::default().with_clearance(-1.0),
        CheckOptions::default().with_tol_obstacle(f64::INFINITY),
        CheckOptions::default().with_tol_boundary(f64::NAN),
    ] {
        assert!(matches!(check(&square(), &lines, &opts), Err(AgriError::InvalidOptions { .. })), "{opts:?}");
    }
    let nan_field = Field {
        boundary: MultiPolygon(vec![rect(0.0, 0.0, f64::NAN, 100.0)]),
        obstacles: vec![],
        no_spray: vec![],
        sensitive: vec![],
    };
    assert!(matches!(check(&nan_field, &lines, &CheckOptions::default()), Err(AgriError::InvalidField { .. })));
    let bad_circle =
        with_obstacle(square(), ObstacleShape::Circle { centre: coord! {x: 1.0, y: 1.0}, radius: 0.0 }, "f");
    assert!(matches!(check(&bad_circle, &lines, &CheckOptions::default()), Err(AgriError::InvalidField { .. })));
}

#[test]
fn degenerate_lines_do_not_panic() {
    let nan = pl(SegmentKind::Transit, 3, &[(0.0, 0.0), (f64::NAN, 5.0)], None);
    let lines = vec![
        PathLine { kind: SegmentKind::Spray, vehicle: 0, line: LineString::new(vec![]), width_m: Some(5.0) },
        pl(SegmentKind::Spray, 0, &[(5.0, 5.0)], Some(5.0)),
        pl(SegmentKind::Turn, 0, &[(5.0, 5.0), (5.0, 5.0)], None),
        nan,
        pl(SegmentKind::Transit, 0, &[(1e300, 0.0), (0.0, 0.0)], None),
    ];
    let r = run(&square(), &lines);
    assert_eq!((r.n_spray_lines, r.n_turns, r.vehicles), (2, 1, 2));
    assert_eq!((r.coverage_pct, r.path_length_m, r.outside_field_path_m), (0.0, 0.0, 0.0));
    assert_eq!(r.errors.len(), 2, "{:?}", r.errors);
    assert!(r.errors[0].starts_with("line 3 (transit, vehicle 3): vertex 1"), "{:?}", r.errors);
    // No lines, an empty field.
    let empty = Field { boundary: MultiPolygon(vec![]), obstacles: vec![], no_spray: vec![], sensitive: vec![] };
    let r = run(&empty, &[]);
    assert_eq!((r.sprayable_area_m2, r.coverage_pct), (0.0, 0.0));
    assert_eq!(r.errors.len(), 1, "an empty sprayable area is reported");
    let r = run(&empty, &[transit(&[(0.0, 0.0), (3.0, 4.0)])]);
    assert!(close(r.outside_field_path_m, 5.0, EPS));
    // Degenerate field geometry: a flat boundary, an empty obstacle ring, an empty no-spray zone.
    let flat = Polygon::new(LineString::from(vec![(0.0, 0.0), (10.0, 0.0), (20.0, 0.0)]), vec![]);
    let mut field = with_obstacle(
        Field { boundary: MultiPolygon(vec![flat]), obstacles: vec![], no_spray: vec![], sensitive: vec![] },
        ObstacleShape::Polygon(Polygon::new(LineString::new(vec![]), vec![])),
        "empty",
    );
    field.no_spray.push(Polygon::new(LineString::new(vec![]), vec![]));
    let r = run(&field, &boustrophedon());
    assert_eq!((r.sprayable_area_m2, r.coverage_pct, r.min_obstacle_distance_m), (0.0, 0.0, None));
    assert!(close(r.path_length_m, 2095.0, EPS));
}

#[test]
fn plan_geojson_end_to_end() {
    // Two vehicles, each with one swath, in local metres; widths from the collection.
    let text = r#"{"type": "FeatureCollection", "properties": {"width_m": 50},
      "features": [
        {"type": "Feature", "properties": {"kind": "spray", "vehicle": 0},
         "geometry": {"type": "LineString", "coordinates": [[25, 0], [25, 100]]}},
        {"type": "Feature", "properties": {"kind": "spray", "vehicle": 1},
         "geometry": {"type": "LineString", "coordinates": [[75, 100], [75, 0]]}},
        {"type": "Feature", "properties": {"kind": "waypoint", "vehicle": 0, "t_s": 0},
         "geometry": {"type": "Point", "coordinates": [25, 0]}},
        {"type": "Feature", "properties": {"kind": "waypoint", "vehicle": 0, "t_s": 10},
         "geometry": {"type": "Point", "coordinates": [25, 100]}},
        {"type": "Feature", "properties": {"kind": "waypoint", "vehicle": 1, "t_s": 0},
         "geometry": {"type": "Point", "coordinates": [75, 100]}},
        {"type": "Feature", "properties": {"kind": "waypoint", "vehicle": 1, "t_s": 10},
         "geometry": {"type": "Point", "coordinates": [75, 0]}}
      ]}"#;
    let plan = parse_plan_geojson(text, &LocalFrame::Local).unwrap_or_default();
    let r = run(&square(), &plan.lines);
    assert!(close(r.coverage_pct, 100.0, EPS) && r.errors.is_empty(), "{r:?}");
    assert!(close(r.inter_vehicle_overlap_pct.unwrap_or(-1.0), 0.0, EPS), "strips only touch: {r:?}");
    // Head-on on parallel tracks 50 m apart: they pass each other at t = 5, 50 m apart.
    let d = min_separation(&plan.waypoints, 0.25).unwrap_or(f64::NAN);
    assert!(close(d, 50.0, 1e-9), "{d}");
}

#[test]
fn separation_of_two_simple_tracks() {
    let wp = |vehicle: u32, pos: Coord<f64>, t: f64| PlanWaypoint {
        pos,
        vehicle,
        seq: 0,
        spray: true,
        speed_mps: Some(10.0),
        t_s: Some(t),
    };
    // A flies east along y = 0 at 10 m/s from t = 0 to 10; B flies west along y = 6 over the
    // same time: at t = 5 they are both at x = 50, 6 m apart.
    let wps = [
        wp(0, coord! {x: 0.0, y: 0.0}, 0.0),
        wp(0, coord! {x: 100.0, y: 0.0}, 10.0),
        wp(1, coord! {x: 100.0, y: 6.0}, 0.0),
        wp(1, coord! {x: 0.0, y: 6.0}, 10.0),
    ];
    assert!(close(min_separation(&wps, 0.25).unwrap_or(f64::NAN), 6.0, 1e-9));
    // Sampling at 0.3 s misses t = 5 (nearest samples 4.8 and 5.1): 2 × 10 m/s × 0.1 s apart
    // along x, 6 m across.
    assert!(close(min_separation(&wps, 0.3).unwrap_or(f64::NAN), (4.0f64 + 36.0).sqrt(), 1e-9));
}

#[test]
fn thousands_of_strips_on_a_577_ha_field_are_fast() {
    // 2402.1 × 2402.1 m ≈ 577 ha; 1201 swaths of 2 m, each split in 4 spray lines, and turns.
    let side = 2402.0;
    let field = Field {
        boundary: MultiPolygon(vec![rect(0.0, 0.0, side, side)]),
        obstacles: vec![],
        no_spray: vec![],
        sensitive: vec![],
    };
    let mut lines = Vec::new();
    for k in 0..1201 {
        let x = 1.0 + 2.0 * k as f64;
        for q in 0..4 {
            let (y0, y1) = (side * q as f64 / 4.0, side * (q + 1) as f64 / 4.0);
            lines.push(pl(SegmentKind::Spray, 0, &[(x, y0), (x, y1)], Some(2.0)));
        }
        if k < 1200 {
            lines.push(pl(SegmentKind::Turn, 0, &[(x, side), (x + 2.0, side)], None));
        }
    }
    let start = std::time::Instant::now();
    let r = run(&field, &lines);
    let took = start.elapsed();
    eprintln!("checked {} lines in {took:?}", lines.len());
    assert!(close(r.coverage_pct, 100.0, 1e-6), "{r:?}");
    assert!(close(r.overlap_pct, 0.0, 1e-6), "{r:?}");
    // Generous: a debug build on a shared machine.
    assert!(took.as_secs_f64() < 20.0, "{took:?}");
}

/// A coordinate: mostly in the field's range, sometimes NaN, infinite or any float at all.
fn any_coord() -> impl Strategy<Value = f64> {
    prop_oneof![
        8 => -50.0f64..150.0,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => prop::num::f64::ANY,
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Non-finite and huge coordinates and widths never panic; such lines are reported.
    #[test]
    fn wild_coordinates_do_not_panic(
        raw in prop::collection::vec(
            (0u8..3, prop::collection::vec((any_coord(), any_coord()), 0..5), prop::option::of(any_coord())),
            0..8,
        )
    ) {
        let kinds = [SegmentKind::Spray, SegmentKind::Turn, SegmentKind::Transit];
        let lines: Vec<PathLine> = raw.iter().map(|(k, pts, w)| PathLine {
            kind: kinds[usize::from(*k)], vehicle: 0, line: LineString::from(pts.clone()), width_m: *w,
        }).collect();
        let r = check(&square(), &lines, &CheckOptions::default()).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert!(r.coverage_pct.is_finite() && r.path_length_m.is_finite(), "{:?}", r);
        let bad = lines.iter().filter(|l| l.line.0.iter().any(|c| !c.x.is_finite() || !c.y.is_finite())).count();
        prop_assert!(r.errors.len() >= bad);
    }

    /// Random timed waypoints: no panic, and a separation is never negative.
    #[test]
    fn random_waypoints_separation(
        raw in prop::collection::vec((0u32..3, any_coord(), any_coord(), prop::option::of(any_coord())), 0..20),
        dt in prop_oneof![0.01f64..5.0, Just(0.0), Just(f64::NAN)],
    ) {
        let wps: Vec<PlanWaypoint> = raw.iter().enumerate().map(|(i, (v, x, y, t))| PlanWaypoint {
            pos: coord! {x: *x, y: *y}, vehicle: *v, seq: i as u64, spray: false, speed_mps: None,
            t_s: t.map(|t| t.clamp(-1e3, 1e3)),
        }).collect();
        if let Some(d) = min_separation(&wps, dt) {
            prop_assert!(d >= 0.0);
        }
    }

    /// Any lines, however wild: no panic, and the figures stay in range.
    #[test]
    fn random_lines_give_figures_in_range(
        raw in prop::collection::vec(
            (0u8..3, 0u32..3, prop::collection::vec((-50.0f64..150.0, -50.0f64..150.0), 0..6), prop::option::of(0.1f64..20.0)),
            0..12,
        )
    ) {
        let kinds = [SegmentKind::Spray, SegmentKind::Turn, SegmentKind::Transit];
        let lines: Vec<PathLine> = raw.iter().map(|(k, v, pts, w)| PathLine {
            kind: kinds[usize::from(*k)], vehicle: *v, line: LineString::from(pts.clone()), width_m: *w,
        }).collect();
        let field = with_obstacle(square(), ObstacleShape::Circle { centre: coord! {x: 30.0, y: 30.0}, radius: 4.0 }, "pole");
        let r = check(&field, &lines, &CheckOptions::default()).map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert!(r.coverage_pct >= 0.0 && r.coverage_pct <= 100.0 + 1e-6, "{:?}", r);
        prop_assert!(r.overlap_pct >= 0.0 && r.outside_spray_pct >= 0.0);
        prop_assert!(r.outside_field_path_m <= r.path_length_m + 1e-6);
        prop_assert!(r.obstacle_crossings <= lines.len());
        let total = r.spray_length_m + r.turn_length_m + r.transit_length_m;
        prop_assert!((r.path_length_m - total).abs() < 1e-9);
        if let Some(d) = r.min_obstacle_distance_m { prop_assert!(d >= 0.0); }
    }
}
