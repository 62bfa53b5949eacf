//! Round ponds just under the old type A size (issue 19, item 5): a pond whose smallest enclosing
//! circle has a radius between R/2 and R was flown round with nozzles off, leaving the rectangle
//! of every row band beside it unsprayed. It is now type B with its own headland ring
//! (`region::is_type_a`), and the plan comes within 0.3 points of the physical limit: the share
//! of the sprayable region that its opening by a disc of radius R/2 covers.

use agri_core::check::path_lines;
use agri_core::check::{check, CheckOptions, CheckReport};
use agri_core::field::{Field, Obstacle, ObstacleShape};
use agri_core::stages::region::{build, build_for, offset};
use agri_core::{plan, PlanConfig};
use geo::{Area, Coord, LineString, MultiPolygon, Polygon};
use proptest::prelude::*;

/// How far below the opening's share the coverage may be, points (the bound).
const MAX_SHORT_OF_OPENING_PCT: f64 = 0.3;

/// Spray outside the sprayable region (into a pond or out of the field) allowed, % of it: float
/// dust of the strips' round joins, as in the other property tests.
const MAX_OUTSIDE_SPRAY_PCT: f64 = 0.01;

/// A closed ring through `pts`.
fn ring(pts: &[Coord<f64>]) -> LineString<f64> {
    let mut v = pts.to_vec();
    v.push(pts[0]);
    LineString::from(v)
}

/// A round pond: a regular `n`-gon inscribed in the circle (centre, radius).
fn pond(c: Coord<f64>, radius: f64, n: usize, source: String) -> Obstacle {
    let pts: Vec<Coord<f64>> = (0..n)
        .map(|i| {
            let a = std::f64::consts::TAU * i as f64 / n as f64;
            Coord { x: c.x + radius * a.cos(), y: c.y + radius * a.sin() }
        })
        .collect();
    Obstacle { shape: ObstacleShape::Polygon(Polygon::new(ring(&pts), vec![])), source }
}

/// The share of the sprayable region a strip of width `w` reaches without spraying outside it,
/// %: its opening by a disc of radius w / 2 (with a clearance of at most w / 2 the spray lines'
/// clearance shrinks nothing more, see `region`'s module docs).
fn opening_pct(field: &Field, w: f64, clearance: f64) -> f64 {
    assert!(clearance <= w / 2.0, "the opening below ignores a clearance over w / 2");
    let regions = build(field, w, clearance).expect("the field has a sprayable region");
    let open = offset(&offset(&regions.sprayable, -w / 2.0), w / 2.0);
    100.0 * open.unsigned_area() / regions.sprayable.unsigned_area()
}

/// Plans `field` with `cfg`, checks the plan with the checker keeping `cfg`'s clearance and
/// asserts what holds on every field: no line enters a pond or its clearance, no strip sprays
/// into a pond or out of the field, the path stays in the field. Returns the checker's report.
fn plan_and_check(field: &Field, cfg: &PlanConfig) -> Result<CheckReport, TestCaseError> {
    let p = plan(field, cfg).map_err(|e| TestCaseError::fail(format!("{e}")))?;
    let opts = CheckOptions::DEFAULT.with_clearance(cfg.clearance_m);
    let rep = check(field, &path_lines(&p), &opts).map_err(|e| TestCaseError::fail(format!("{e}")))?;
    prop_assert_eq!(rep.obstacle_crossings, 0, "{:?}", rep.errors);
    prop_assert!(rep.outside_field_path_m <= 0.0, "{:?}", rep.errors);
    prop_assert!(rep.outside_spray_pct < MAX_OUTSIDE_SPRAY_PCT, "spray outside: {} %", rep.outside_spray_pct);
    Ok(rep)
}

/// A parcel of 70 × 55 m with one round pond of radius 4.5 m (a 32-gon) in it, the shape of the
/// two generated parcels the issue found 1.4 and 1.8 points short of the limit.
fn parcel_with_pond() -> Field {
    let outer =
        [Coord { x: 0.0, y: 0.0 }, Coord { x: 70.0, y: 0.0 }, Coord { x: 70.0, y: 55.0 }, Coord { x: 0.0, y: 55.0 }];
    Field {
        boundary: MultiPolygon::new(vec![Polygon::new(ring(&outer), vec![])]),
        obstacles: vec![pond(Coord { x: 33.0, y: 29.0 }, 4.5, 32, "pond".into())],
        no_spray: vec![],
        sensitive: vec![],
    }
}

/// Issue 19 item 5: at width 5 m a round pond of radius 4.5 m was type A (r ≤ R), and every
/// swath meeting it switched off over the pond's extent: the plan fell about a point short of
/// the opening's share, at every driving direction. It is type B now, ringed by the headland.
#[test]
fn round_pond_just_under_the_type_a_size_leaves_no_patch_unsprayed() {
    let field = parcel_with_pond();
    let regions = build(&field, 5.0, 1.0).unwrap();
    assert_eq!((regions.type_a.len(), regions.type_b.len()), (0, 1), "the pond is type B");
    // Without headland passes nothing would ring it: the paper's rule keeps it type A.
    assert_eq!(build_for(&field, 5.0, 1.0, false).unwrap().type_a.len(), 1);
    let limit = opening_pct(&field, 5.0, 1.0);
    for angle in [None, Some(0.0), Some(30.0), Some(90.0)] {
        let mut cfg = PlanConfig::new(5.0);
        cfg.angle_deg = angle;
        let rep = plan_and_check(&field, &cfg).unwrap();
        assert!(
            rep.coverage_pct >= limit - MAX_SHORT_OF_OPENING_PCT,
            "angle {angle:?}: coverage {:.3} % against a limit of {limit:.3} %",
            rep.coverage_pct
        );
    }
}

/// A random field: a convex polygon of 5 to 8 vertices on an ellipse (semi-axes 45 to 110 m and 40 to 90 m) at
/// evenly spread angles with some jitter, turned; one to four round ponds of radius R/2 to
/// R, as polygons or as points with a radius, kept apart and away from the boundary.
#[derive(Debug, Clone)]
struct Case {
    outer: Vec<Coord<f64>>,
    ponds: Vec<(Coord<f64>, f64, bool)>,
    width: f64,
    angle: Option<f64>,
}

impl Case {
    fn field(&self) -> Field {
        let obstacles = self
            .ponds
            .iter()
            .enumerate()
            .map(|(k, &(c, r, as_point))| {
                let source = format!("pond {k}");
                if as_point {
                    Obstacle { shape: ObstacleShape::Circle { centre: c, radius: r }, source }
                } else {
                    pond(c, r, 24 + 4 * k, source)
                }
            })
            .collect();
        Field {
            boundary: MultiPolygon::new(vec![Polygon::new(ring(&self.outer), vec![])]),
            obstacles,
            no_spray: vec![],
            sensitive: vec![],
        }
    }
}

fn case() -> impl Strategy<Value = Case> {
    let outline = (5usize..9, 45.0f64..110.0, 40.0f64..90.0, 0.0f64..std::f64::consts::PI)
        .prop_flat_map(|(n, a, b, rot)| (prop::collection::vec(-0.15f64..0.15, n), Just((a, b, rot))));
    let ponds = prop::collection::vec((-1.0f64..1.0, -1.0f64..1.0, 0.5f64..=1.0, any::<bool>()), 1..5);
    (outline, ponds, 3.0f64..8.0, prop::option::of(0.0f64..180.0)).prop_map(
        |((jitter, (a, b, rot)), ponds, width, angle)| {
            let n = jitter.len();
            let outer = (0..n)
                .map(|i| {
                    let t = std::f64::consts::TAU * (i as f64 + jitter[i]) / n as f64;
                    let (x, y) = (a * t.cos(), b * t.sin());
                    Coord { x: x * rot.cos() - y * rot.sin(), y: x * rot.sin() + y * rot.cos() }
                })
                .collect();
            // Pond centres inside the ellipse at 0.4 of its size: the polygon's vertices lie on the
            // ellipse at most 2π · 1.3 / 5 apart, so its edges are at least cos(0.13 · 2π) = 0.68
            // of the way out, and a pond (at most 8 m, the semi-axes at least 40 m) stays inside.
            let mut placed: Vec<(Coord<f64>, f64, bool)> = Vec::new();
            for (u, v, share, as_point) in ponds {
                let (x, y) = (0.4 * a * u, 0.4 * b * v * (1.0 - u * u).sqrt());
                let c = Coord { x: x * rot.cos() - y * rot.sin(), y: x * rot.sin() + y * rot.cos() };
                let r = share * width;
                // Ponds apart by more than two widths, so that each has its ring.
                if placed.iter().all(|(q, rq, _)| (q.x - c.x).hypot(q.y - c.y) > r + rq + 2.0 * width) {
                    placed.push((c, r, as_point));
                }
            }
            Case { outer, ponds: placed, width, angle }
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// Random convex fields of about 0.5 to 3 ha with one to four round ponds of radius R/2 to R:
    /// the plan covers within 0.3 points of the opening's share, no line enters a pond or its
    /// clearance, and no strip sprays into one.
    #[test]
    fn ponds_of_radius_half_the_width_to_the_width_are_sprayed_round(c in case()) {
        let field = c.field();
        let mut cfg = PlanConfig::new(c.width);
        cfg.angle_deg = c.angle;
        let limit = opening_pct(&field, c.width, cfg.clearance_m);
        let rep = plan_and_check(&field, &cfg)?;
        prop_assert!(
            rep.coverage_pct >= limit - MAX_SHORT_OF_OPENING_PCT,
            "coverage {:.3} % against a limit of {:.3} %", rep.coverage_pct, limit
        );
    }
}
