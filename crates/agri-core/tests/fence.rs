//! Geofences that fit the autopilot's budget and never trip: margin around the field, the home and
//! the path; outward-only simplification; exclusions between obstacle and clearance; the budget's
//! warnings; and the mission checker on files with and without breaches.

use agri_core::check::mission_in::read_mission;
use agri_core::check::missions::{check_missions, MissionCheckOptions};
use agri_core::field::{Field, LocalFrame, Obstacle, ObstacleShape};
use agri_core::mission::fence::{
    contain_within_budget, exclusion_within_band, fence_points, geofence_for_plan, FenceLimits, FenceOptions,
    PlanFence, ARDUPILOT_MAX_POLYGON_VERTICES,
};
use agri_core::mission::qgc::to_qgc_plan;
use agri_core::mission::read::plan_geo_from_plan;
use agri_core::mission::{build_missions, MissionOptions, PlanGeo, MAV_AUTOPILOT_ARDUPILOTMEGA};
use agri_core::stages::region::offset;
use agri_core::{plan, plan_path, PlanConfig};
use geo::{Contains, Coord, Distance, Euclidean, Intersects, Line, LineString, MultiPolygon, Point, Polygon};

const ORIGIN: [f64; 2] = [8.5451, 47.3985];
const FRAME: LocalFrame = LocalFrame::Geodetic { origin: ORIGIN };

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Polygon<f64> {
    Polygon::new(LineString::from(vec![(x0, y0), (x1, y0), (x1, y1), (x0, y1), (x0, y0)]), vec![])
}

fn local_ring(r: &[[f64; 2]]) -> Polygon<f64> {
    Polygon::new(
        LineString::from(r.iter().map(|p| FRAME.to_local(Coord { x: p[0], y: p[1] })).collect::<Vec<_>>()),
        vec![],
    )
}

/// A wavy field of `n` vertices: a 200 m circle-ish with a 6 m ripple (every vertex matters to
/// its shape, so no vertex is redundant).
fn wavy(n: usize) -> Polygon<f64> {
    let pts: Vec<Coord<f64>> = (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            let r = 200.0 + 6.0 * (7.0 * a).sin() + if i % 2 == 0 { 1.5 } else { 0.0 };
            Coord { x: r * a.cos(), y: r * a.sin() }
        })
        .collect();
    Polygon::new(LineString::from(pts), vec![])
}

fn plan_geo(f: &Field, cfg: &PlanConfig) -> PlanGeo {
    let p = plan_path(f, cfg).expect("plans");
    plan_geo_from_plan(&p, &FRAME, None).expect("lon/lat")
}

fn fence_for(f: &Field, pg: &PlanGeo, opts: &FenceOptions) -> PlanFence {
    geofence_for_plan(f, &FRAME, None, pg, opts).expect("fence")
}

/// Distance from `p` (local) to the inclusion ring's line, and whether it is inside.
fn margin_of(p: Coord<f64>, ring: &Polygon<f64>) -> (bool, f64) {
    (ring.contains(&Point::from(p)), Euclidean.distance(&Point::from(p), ring.exterior()))
}

#[test]
fn home_on_the_field_edge_is_inside_the_fence_with_the_margin() {
    let f = Field {
        boundary: MultiPolygon::new(vec![rect(0.0, 0.0, 100.0, 60.0)]),
        obstacles: vec![],
        no_spray: vec![],
        sensitive: vec![],
    };
    // Home on the south edge, and one on the corner, where a fence along the edge puts it on the line.
    for home in [Coord { x: 40.0, y: 0.0 }, Coord { x: 100.0, y: 60.0 }] {
        let pg = plan_geo(&f, &PlanConfig::new(5.0).with_home(home));
        let opts = FenceOptions { width_m: 5.0, ..FenceOptions::default() };
        let pf = fence_for(&f, &pg, &opts);
        assert_eq!(pf.fence.inclusion.len(), 1, "one inclusion polygon");
        let incl = local_ring(&pf.fence.inclusion[0]);
        let (inside, d) = margin_of(home, &incl);
        assert!(inside && d >= opts.margin_m - 0.01, "home {home:?}: inside {inside}, {d} m from the fence line");
        for r in &pg.routes {
            for w in &r.waypoints {
                let (inside, d) = margin_of(FRAME.to_local(Coord { x: w.lon, y: w.lat }), &incl);
                assert!(inside && d >= opts.margin_m - 0.01, "waypoint {d} m from the fence line");
            }
        }
        // The same with the plain field boundary as fence: home is on the line (what trips today).
        let d0 = Euclidean.distance(&Point::from(home), f.boundary.0[0].exterior());
        assert!(d0 < 1e-9);
    }
}

#[test]
fn home_beside_the_field_and_the_flight_to_it_are_inside_the_fence() {
    let f = Field {
        boundary: MultiPolygon::new(vec![rect(0.0, 0.0, 100.0, 60.0)]),
        obstacles: vec![],
        no_spray: vec![],
        sensitive: vec![],
    };
    let home = Coord { x: -60.0, y: -40.0 };
    let pg = plan_geo(&f, &PlanConfig::new(5.0).with_home(home));
    let opts = FenceOptions { width_m: 5.0, ..FenceOptions::default() };
    let pf = fence_for(&f, &pg, &opts);
    let incl = local_ring(&pf.fence.inclusion[0]);
    let (inside, d) = margin_of(home, &incl);
    assert!(inside && d >= opts.margin_m - 0.01, "home off the field: inside {inside}, {d} m");
    for r in &pg.routes {
        let pts: Vec<Coord<f64>> = r.waypoints.iter().map(|w| FRAME.to_local(Coord { x: w.lon, y: w.lat })).collect();
        for w in pts.windows(2) {
            assert!(incl.contains(&Line::new(w[0], w[1])), "leg {w:?} leaves the fence");
        }
    }
}

#[test]
fn a_field_of_more_than_255_vertices_gets_a_fence_within_budget_that_contains_it_grown() {
    let poly = wavy(600);
    let f = Field {
        boundary: MultiPolygon::new(vec![poly.clone()]),
        obstacles: vec![],
        no_spray: vec![],
        sensitive: vec![],
    };
    let pg = plan_geo(&f, &PlanConfig::new(10.0));
    for limits in [FenceLimits::ARDUPILOT, FenceLimits::PX4, FenceLimits { per_polygon: 12, total: 20 }] {
        let opts = FenceOptions { width_m: 10.0, limits, ..FenceOptions::default() };
        let pf = fence_for(&f, &pg, &opts);
        assert_eq!(pf.field_vertices, 600);
        let n = pf.fence.inclusion[0].len();
        assert!(n <= limits.per_polygon && fence_points(&pf.fence) <= limits.total, "{n} vertices for {limits:?}");
        assert!(n < ARDUPILOT_MAX_POLYGON_VERTICES);
        // Containment: the fence holds the field grown by the margin (less the chord error of
        // the round offset used here to test, 0.2 % of it).
        let incl = local_ring(&pf.fence.inclusion[0]);
        let grown = offset(&f.boundary, opts.margin_m * 0.998);
        assert!(incl.contains(&grown.0[0]), "{limits:?}: the fence does not contain the grown field");
        // Not far beyond it either: the fence follows the field within a few margins.
        let loose = offset(&f.boundary, opts.margin_m * 4.0);
        assert!(loose.contains(&incl), "{limits:?}: the fence is more than 4 margins beyond the field");
    }
}

#[test]
fn outward_simplification_contains_its_polygon_for_every_budget() {
    // Concave and convex shapes, budgets from tight to loose.
    let star: Vec<Coord<f64>> = (0..300)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / 300.0;
            let r = if i % 2 == 0 { 120.0 } else { 80.0 } + 10.0 * (3.0 * a).cos();
            Coord { x: r * a.cos(), y: r * a.sin() }
        })
        .collect();
    for base in [wavy(400), Polygon::new(LineString::from(star), vec![])] {
        for budget in [4, 8, 30, 100, 255] {
            let p = contain_within_budget(&base, budget);
            assert!(p.exterior().0.len() - 1 <= budget, "budget {budget}: {} vertices", p.exterior().0.len() - 1);
            assert!(p.contains(&base), "budget {budget}: the simplified polygon does not contain the base");
        }
    }
}

#[test]
fn exclusions_lie_between_the_obstacle_and_its_clearance_and_no_leg_enters_one() {
    // A building with many vertices (a 40-gon) and a square shed, both type B at width 5.
    let building: Vec<Coord<f64>> = (0..40)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / 40.0;
            Coord { x: 60.0 + 12.0 * a.cos(), y: 40.0 + 9.0 * a.sin() }
        })
        .collect();
    let building = Polygon::new(LineString::from(building), vec![]);
    let shed = rect(120.0, 20.0, 135.0, 32.0);
    let f = Field {
        boundary: MultiPolygon::new(vec![rect(0.0, 0.0, 180.0, 90.0)]),
        obstacles: vec![
            Obstacle { shape: ObstacleShape::Polygon(building.clone()), source: "building".into() },
            Obstacle { shape: ObstacleShape::Polygon(shed.clone()), source: "shed".into() },
            Obstacle {
                shape: ObstacleShape::Circle { centre: Coord { x: 30.0, y: 70.0 }, radius: 7.0 },
                source: "pond".into(),
            },
        ],
        no_spray: vec![],
        sensitive: vec![],
    };
    let clearance = 2.0;
    let pg = plan_geo(&f, &PlanConfig::new(5.0).with_clearance(clearance).with_home(Coord { x: 0.0, y: 0.0 }));
    let opts = FenceOptions { width_m: 5.0, clearance_m: clearance, ..FenceOptions::default() };
    let pf = fence_for(&f, &pg, &opts);
    assert!(pf.warnings.is_empty(), "{:?}", pf.warnings);
    assert_eq!(pf.fence.exclusion.len(), 2);
    assert_eq!(pf.fence.exclusion_circles.len(), 1, "the pond is an exclusion circle");
    let excl: Vec<Polygon<f64>> = pf.fence.exclusion.iter().map(|r| local_ring(r)).collect();
    for (o, e) in [(&building, &excl[0]), (&shed, &excl[1])] {
        assert!(e.contains(o), "the exclusion holds its obstacle");
        assert!(
            offset(&MultiPolygon::new(vec![o.clone()]), clearance / 2.0 + 0.01).contains(e),
            "within half the clearance"
        );
    }
    assert!(excl[0].exterior().0.len() - 1 < 40, "the 40-gon is simplified: {}", excl[0].exterior().0.len() - 1);
    let (c, r) = pf.fence.exclusion_circles[0];
    let c = Point::from(FRAME.to_local(Coord { x: c[0], y: c[1] }));
    for route in &pg.routes {
        let pts: Vec<Coord<f64>> =
            route.waypoints.iter().map(|w| FRAME.to_local(Coord { x: w.lon, y: w.lat })).collect();
        for w in pts.windows(2) {
            let l = Line::new(w[0], w[1]);
            assert!(excl.iter().all(|e| !e.intersects(&l)), "leg {l:?} enters an exclusion");
            assert!(Euclidean.distance(&c, &l) > r, "leg {l:?} enters the pond's circle");
        }
    }
    // The band itself: a 40-gon within half a metre needs fewer vertices than it has.
    let e = exclusion_within_band(&building, 0.5, 255).expect("fits");
    assert!(e.contains(&building) && e.exterior().0.len() - 1 < 40);
    // No band (clearance 0): the obstacle as it is.
    assert_eq!(exclusion_within_band(&shed, 0.0, 255).unwrap().exterior().0.len(), 5);
}

#[test]
fn a_full_budget_keeps_the_largest_exclusions_and_names_the_others() {
    let obstacles: Vec<Obstacle> = (0..8)
        .map(|i| {
            let s = 8.0 + i as f64; // sizes 8..15 m: the largest is the last
            let x = 20.0 + 25.0 * i as f64;
            Obstacle { shape: ObstacleShape::Polygon(rect(x, 30.0, x + s, 30.0 + s)), source: format!("barn {i}") }
        })
        .collect();
    let f = Field {
        boundary: MultiPolygon::new(vec![rect(0.0, 0.0, 240.0, 80.0)]),
        obstacles,
        no_spray: vec![],
        sensitive: vec![],
    };
    let pg = plan_geo(&f, &PlanConfig::new(5.0));
    // 40 points: the inclusion keeps 17, each square costs 5: four squares fit (20), four do not.
    let opts =
        FenceOptions { width_m: 5.0, limits: FenceLimits { per_polygon: 255, total: 40 }, ..FenceOptions::default() };
    let pf = fence_for(&f, &pg, &opts);
    assert!(fence_points(&pf.fence) <= 40);
    assert_eq!(pf.fence.exclusion.len(), 4, "{:?}", pf.warnings);
    assert_eq!(pf.warnings.len(), 4, "{:?}", pf.warnings);
    for i in 0..4 {
        assert!(
            pf.warnings.iter().any(|w| w.contains(&format!("barn {i} "))),
            "barn {i} (small) is named: {:?}",
            pf.warnings
        );
    }
    let excl: Vec<Polygon<f64>> = pf.fence.exclusion.iter().map(|r| local_ring(r)).collect();
    for i in 4..8 {
        let Obstacle { shape: ObstacleShape::Polygon(o), .. } = &f.obstacles[i] else { unreachable!() };
        assert!(excl.iter().any(|e| e.contains(o)), "barn {i} (large) is fenced");
    }
}

fn qgc_files(_f: &Field, pg: &PlanGeo, fence: &agri_core::mission::GeoFence) -> Vec<(String, String)> {
    let ms = build_missions(pg, &MissionOptions::default()).unwrap();
    ms.iter()
        .enumerate()
        .map(|(i, m)| (format!("m{i}.plan"), to_qgc_plan(m, fence, MAV_AUTOPILOT_ARDUPILOTMEGA, 2)))
        .collect()
}

fn mission_opts() -> MissionCheckOptions {
    MissionCheckOptions {
        width_m: 5.0,
        clearance_m: 1.0,
        margin_m: 5.0,
        limits: FenceLimits::ARDUPILOT,
        max_items: None,
    }
}

#[test]
fn mission_check_rebuilds_the_plan_coverage_and_finds_no_breach_in_our_files() {
    let f = Field {
        boundary: MultiPolygon::new(vec![rect(0.0, 0.0, 120.0, 70.0)]),
        obstacles: vec![Obstacle {
            shape: ObstacleShape::Polygon(rect(50.0, 25.0, 70.0, 45.0)),
            source: "building".into(),
        }],
        no_spray: vec![],
        sensitive: vec![],
    };
    let cfg = PlanConfig::new(5.0).with_home(Coord { x: 0.0, y: 30.0 });
    let p = plan(&f, &cfg).unwrap();
    let pg = plan_geo_from_plan(&p, &FRAME, None).unwrap();
    let pf = fence_for(&f, &pg, &FenceOptions { width_m: 5.0, ..FenceOptions::default() });
    let files: Vec<_> = qgc_files(&f, &pg, &pf.fence)
        .into_iter()
        .map(|(n, t)| {
            let m = read_mission(&t, &n).unwrap();
            (n, m, 0)
        })
        .collect();
    let rep = check_missions(&f, &FRAME, &files, &mission_opts()).unwrap();
    assert!(rep.check.errors.is_empty(), "{:?}", rep.check.errors);
    assert!(
        (rep.check.coverage_pct - p.summary.coverage_pct).abs() < 0.05,
        "{} vs {}",
        rep.check.coverage_pct,
        p.summary.coverage_pct
    );
    assert_eq!(rep.check.obstacle_crossings, 0);
    let fr = &rep.files[0];
    assert_eq!((fr.inclusion_polygons, fr.exclusion_polygons), (1, 1));
    assert!(fr.min_fence_margin_m.unwrap() >= 5.0 - 0.01);
}

#[test]
fn mission_check_reports_each_breach() {
    let f = Field {
        boundary: MultiPolygon::new(vec![rect(0.0, 0.0, 120.0, 70.0)]),
        obstacles: vec![Obstacle {
            shape: ObstacleShape::Polygon(rect(50.0, 25.0, 70.0, 45.0)),
            source: "building".into(),
        }],
        no_spray: vec![],
        sensitive: vec![],
    };
    let pg = plan_geo(&f, &PlanConfig::new(5.0).with_home(Coord { x: 0.0, y: 30.0 }));
    // The fence as it was before: the field's boundary, home on its line; an exclusion grown past
    // the clearance (the path cuts it).
    let mut fence = agri_core::mission::fence::geofence_from_field(&f, &FRAME, None, 5.0).unwrap();
    let big = rect(45.0, 20.0, 75.0, 50.0);
    fence.exclusion = vec![big.exterior().0[..4]
        .iter()
        .map(|c| {
            let p = FRAME.to_input(*c);
            [p.x, p.y]
        })
        .collect()];
    let (n, t) = qgc_files(&f, &pg, &fence).remove(0);
    let m = read_mission(&t, &n).unwrap();
    let mut o = mission_opts();
    o.max_items = Some(10);
    o.limits = FenceLimits { per_polygon: 3, total: 69 };
    let rep = check_missions(&f, &FRAME, &[(n, m, 0)], &o).unwrap();
    let e = rep.check.errors.join("\n");
    for want in [
        "mission items, more than the 10",
        "vertices, more than the 3",
        "within 5 m of the inclusion fence",
        "enter an exclusion",
    ] {
        assert!(e.contains(want), "no {want:?} in\n{e}");
    }
}

#[test]
fn wpl_files_load_and_rebuild_the_same_spray() {
    let f = Field {
        boundary: MultiPolygon::new(vec![rect(0.0, 0.0, 80.0, 50.0)]),
        obstacles: vec![],
        no_spray: vec![],
        sensitive: vec![],
    };
    let p = plan(&f, &PlanConfig::new(5.0)).unwrap();
    let pg = plan_geo_from_plan(&p, &FRAME, None).unwrap();
    let ms = build_missions(&pg, &MissionOptions::default()).unwrap();
    let text = agri_core::mission::wpl::to_wpl(&ms[0]);
    let m = read_mission(&text, "m.waypoints").unwrap();
    assert!(m.fence.is_none());
    assert_eq!(m.items, ms[0].items.len());
    let rep = check_missions(&f, &FRAME, &[("m.waypoints".into(), m, 0)], &mission_opts()).unwrap();
    assert!(rep.check.errors.is_empty(), "{:?}", rep.check.errors);
    assert!((rep.check.coverage_pct - p.summary.coverage_pct).abs() < 0.05);
}
