//! The grid planner's discriminant filter against a library's polygon offset: for random convex
//! cells at random rotations, it keeps exactly the grid points inside the cell inset by R/2.

use agri_core::stages::swath::grid::discriminant_keep;
use geo::{Buffer, ConvexHull, Coord, Distance, Euclidean, LineString, MultiPoint, Point, Polygon};
use geo::{Contains, Rotate};
use proptest::prelude::*;

/// Points this close to the inset's boundary are skipped: both tests are right there up to
/// round-off, and which side a point falls on is float dust.
const BOUNDARY_SLACK_M: f64 = 1e-6;

proptest! {
    #![proptest_config(ProptestConfig { cases: 128, ..ProptestConfig::default() })]

    #[test]
    fn discriminant_keeps_exactly_the_inset(
        pts in prop::collection::vec((-100.0f64..100.0, -100.0f64..100.0), 3..30),
        angle in 0.0f64..360.0,
        r in 1.0f64..20.0,
        div in 1u32..5,
    ) {
        let mp = MultiPoint::from(pts.iter().map(|&(x, y)| Point::new(x, y)).collect::<Vec<_>>());
        let hull: Polygon<f64> = mp.convex_hull().rotate_around_point(angle, Point::new(0.0, 0.0));
        let mut ring: Vec<Coord<f64>> = hull.exterior().0.clone();
        ring.pop();
        prop_assume!(ring.len() >= 3);
        let inset = hull.buffer(-r / 2.0);
        let boundary: Vec<LineString<f64>> = inset.0.iter().map(|p| p.exterior().clone()).collect();
        let g = r / div as f64;
        let mut checked = 0;
        for i in -110..=110 {
            for j in -110..=110 {
                let p = Coord { x: i as f64 * g * 0.5, y: j as f64 * g * 0.5 };
                if p.x.abs() > 110.0 || p.y.abs() > 110.0 {
                    continue;
                }
                let pt = Point::from(p);
                if boundary.iter().any(|b| Euclidean.distance(b, &pt) < BOUNDARY_SLACK_M) {
                    continue;
                }
                let lib = inset.contains(&pt);
                let ours = discriminant_keep(p, &ring, r / 2.0);
                prop_assert_eq!(lib, ours, "point {:?}", p);
                checked += 1;
            }
        }
        prop_assert!(checked > 0);
    }
}
