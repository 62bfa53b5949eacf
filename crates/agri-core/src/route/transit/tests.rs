use super::*;
use geo::{polygon, Polygon};

fn c(x: f64, y: f64) -> Coord<f64> {
    Coord { x, y }
}

fn rect(x0: f64, y0: f64, x1: f64, y1: f64) -> Polygon<f64> {
    polygon![(x: x0, y: y0), (x: x1, y: y0), (x: x1, y: y1), (x: x0, y: y1)]
}

fn mp(polys: Vec<Polygon<f64>>) -> MultiPolygon<f64> {
    MultiPolygon(polys)
}

fn len(p: &[Coord<f64>]) -> f64 {
    p.windows(2).map(|w| dist(w[0], w[1])).sum()
}

fn all_free(fs: &FreeSpace, p: &[Coord<f64>]) -> bool {
    p.windows(2).all(|w| fs.segment_is_free(w[0], w[1]))
}

fn square_with_block() -> FreeSpace {
    FreeSpace::new(&mp(vec![rect(0.0, 0.0, 100.0, 100.0)]), &mp(vec![rect(40.0, 40.0, 60.0, 60.0)])).unwrap()
}

/// The U: a 100 × 100 square with a slot 20 wide from the top down to y = 30.
fn u_field() -> Polygon<f64> {
    polygon![
        (x: 0.0, y: 0.0), (x: 100.0, y: 0.0), (x: 100.0, y: 100.0), (x: 60.0, y: 100.0),
        (x: 60.0, y: 30.0), (x: 40.0, y: 30.0), (x: 40.0, y: 100.0), (x: 0.0, y: 100.0)
    ]
}

#[test]
fn around_a_square_obstacle_has_the_optimal_length() {
    let fs = square_with_block();
    let p = fs.shortest_path(c(20.0, 50.0), c(80.0, 50.0)).unwrap();
    let opt = 2.0 * 500f64.sqrt() + 20.0;
    assert_eq!(p.len(), 4, "{p:?}");
    assert!(len(&p) >= opt - 1e-9 && len(&p) <= opt + 4.0 * BEND_MARGIN_M, "{} vs {opt}", len(&p));
    assert!(all_free(&fs, &p));
    // The bends sit just off the two corners on one side, outside the obstacle.
    for (q, corner) in p[1..3].iter().zip([c(40.0, 40.0), c(60.0, 40.0)].iter().zip([c(40.0, 60.0), c(60.0, 60.0)])) {
        let d = dist(*q, *corner.0).min(dist(*q, corner.1));
        assert!(d > 0.5 * BEND_MARGIN_M && d < 1.5 * BEND_MARGIN_M, "{q:?}");
    }
}

#[test]
fn straight_when_free_and_a_equal_b() {
    let fs = square_with_block();
    assert_eq!(fs.shortest_path(c(10.0, 10.0), c(90.0, 20.0)), Some(vec![c(10.0, 10.0), c(90.0, 20.0)]));
    // Grazing the obstacle's edge is free.
    assert_eq!(fs.shortest_path(c(10.0, 60.0), c(90.0, 60.0)).map(|p| p.len()), Some(2));
    assert_eq!(fs.shortest_path(c(5.0, 5.0), c(5.0, 5.0)), Some(vec![c(5.0, 5.0), c(5.0, 5.0)]));
}

#[test]
fn u_shaped_field_bends_around_the_inner_corners() {
    let fs = FreeSpace::new(&mp(vec![u_field()]), &mp(vec![])).unwrap();
    let p = fs.shortest_path(c(20.0, 90.0), c(80.0, 90.0)).unwrap();
    let opt = 2.0 * (20f64.powi(2) + 60f64.powi(2)).sqrt() + 20.0;
    assert_eq!(p.len(), 4, "{p:?}");
    assert!((p[1].y - 30.0).abs() < 0.05 && p[1].y < 30.0 && (p[1].x - 40.0).abs() < 0.05, "{p:?}");
    assert!(len(&p) >= opt - 1e-9 && len(&p) <= opt + 4.0 * BEND_MARGIN_M, "{} vs {opt}", len(&p));
    assert!(all_free(&fs, &p));
    // One bend only when the far point is lower.
    let p = fs.shortest_path(c(20.0, 90.0), c(80.0, 10.0)).unwrap();
    assert_eq!(p.len(), 3, "{p:?}");
}

#[test]
fn segment_is_free_cases() {
    let fs = square_with_block();
    assert!(fs.segment_is_free(c(10.0, 10.0), c(90.0, 10.0)));
    assert!(!fs.segment_is_free(c(10.0, 50.0), c(90.0, 50.0)));
    // Along an obstacle edge, through two corners, along the field boundary.
    assert!(fs.segment_is_free(c(30.0, 40.0), c(70.0, 40.0)));
    assert!(fs.segment_is_free(c(20.0, 80.0), c(80.0, 20.0)) == false);
    assert!(fs.segment_is_free(c(30.0, 70.0), c(50.0, 50.0)) == false);
    assert!(fs.segment_is_free(c(30.0, 70.0), c(40.0, 60.0)));
    assert!(fs.segment_is_free(c(0.0, 0.0), c(100.0, 0.0)));
    assert!(fs.segment_is_free(c(20.0, 80.0), c(40.0, 60.0)));
    // Diagonal touching one corner only.
    assert!(fs.segment_is_free(c(30.0, 70.0), c(70.0, 30.0)) == false);
    assert!(fs.segment_is_free(c(20.0, 80.0), c(30.0, 70.0)));
    assert!(fs.segment_is_free(c(30.0, 50.0), c(50.0, 70.0)));
    // Out of the field, into the obstacle, a point.
    assert!(!fs.segment_is_free(c(50.0, 50.0), c(50.0, 50.0)));
    assert!(fs.segment_is_free(c(40.0, 50.0), c(40.0, 50.0)));
    assert!(!fs.segment_is_free(c(10.0, 10.0), c(110.0, 10.0)));
    assert!(!fs.segment_is_free(c(-10.0, 10.0), c(-10.0, 20.0)));
    assert!(!fs.segment_is_free(c(f64::NAN, 10.0), c(10.0, 20.0)));
    // In the U, the segment across the slot leaves the field.
    let u = FreeSpace::new(&mp(vec![u_field()]), &mp(vec![])).unwrap();
    assert!(!u.segment_is_free(c(20.0, 90.0), c(80.0, 90.0)));
    assert!(u.segment_is_free(c(20.0, 90.0), c(40.0, 30.0)));
    assert!(u.segment_is_free(c(40.0, 100.0), c(40.0, 30.0)));
    assert!(u.segment_is_free(c(40.0, 30.0), c(60.0, 30.0)));
}

#[test]
fn endpoints_outside_w() {
    let fs = square_with_block();
    // A few millimetres outside the field: kept as given, no extra point.
    let a = c(-0.003, 50.0);
    let p = fs.shortest_path(a, c(80.0, 50.0)).unwrap();
    assert_eq!(p[0], a);
    assert_eq!(*p.last().unwrap(), c(80.0, 50.0));
    assert_eq!(p.len(), 4, "{p:?}");
    assert!(all_free(&fs, &p[1..]));
    // A home point far outside: straight to the nearest point of W, then on.
    let home = c(-30.0, 50.0);
    let p = fs.shortest_path(home, c(80.0, 50.0)).unwrap();
    assert_eq!(p[0], home);
    assert!(dist(p[1], c(0.0, 50.0)) < 1e-5, "{p:?}");
    assert!(all_free(&fs, &p[1..]));
    // A point inside the obstacle: out to its nearest boundary point first.
    let p = fs.shortest_path(c(45.0, 50.0), c(80.0, 50.0)).unwrap();
    assert!(dist(p[1], c(40.0, 50.0)) < 1e-5, "{p:?}");
    assert!(all_free(&fs, &p[1..]));
    // On the boundary: used as is.
    let p = fs.shortest_path(c(40.0, 50.0), c(60.0, 50.0)).unwrap();
    assert_eq!(p[0], c(40.0, 50.0));
    assert!(all_free(&fs, &p));
    assert!((len(&p) - 40.0).abs() < 0.1, "{p:?}");
}

#[test]
fn unreachable_and_degenerate_inputs() {
    // A wall across the field.
    let fs = FreeSpace::new(&mp(vec![rect(0.0, 0.0, 100.0, 100.0)]), &mp(vec![rect(49.0, -5.0, 51.0, 105.0)])).unwrap();
    assert_eq!(fs.shortest_path(c(10.0, 50.0), c(90.0, 50.0)), None);
    assert!(fs.shortest_path(c(10.0, 50.0), c(10.0, 90.0)).is_some());
    // Empty, degenerate and non-finite input.
    let empty = FreeSpace::new(&mp(vec![]), &mp(vec![])).unwrap();
    assert!(empty.is_empty());
    assert_eq!(empty.shortest_path(c(0.0, 0.0), c(1.0, 1.0)), None);
    assert!(!empty.segment_is_free(c(0.0, 0.0), c(1.0, 1.0)));
    let flat = polygon![(x: 0.0, y: 0.0), (x: 10.0, y: 0.0), (x: 20.0, y: 0.0)];
    let fs = FreeSpace::new(&mp(vec![flat.clone()]), &mp(vec![flat])).unwrap();
    assert!(fs.is_empty());
    let nan = polygon![(x: 0.0, y: 0.0), (x: f64::NAN, y: 0.0), (x: 1.0, y: 1.0)];
    assert!(FreeSpace::new(&mp(vec![nan]), &mp(vec![])).is_err());
    // Keep-out covering everything.
    let fs = FreeSpace::new(&mp(vec![rect(0.0, 0.0, 10.0, 10.0)]), &mp(vec![rect(-1.0, -1.0, 11.0, 11.0)])).unwrap();
    assert!(fs.is_empty());
    assert_eq!(fs.shortest_path(c(1.0, 1.0), c(9.0, 9.0)), None);
}

#[test]
fn overlapping_keep_outs_stay_keep_out() {
    // Under even-odd, the overlap of the two squares would become free.
    let fs = FreeSpace::new(
        &mp(vec![rect(0.0, 0.0, 100.0, 100.0)]),
        &mp(vec![rect(30.0, 30.0, 60.0, 60.0), rect(40.0, 40.0, 70.0, 70.0)]),
    )
    .unwrap();
    assert!(!fs.contains(c(50.0, 50.0)));
    assert!(!fs.segment_is_free(c(45.0, 45.0), c(55.0, 55.0)));
    let p = fs.shortest_path(c(20.0, 50.0), c(80.0, 50.0)).unwrap();
    assert!(all_free(&fs, &p));
}

#[test]
fn holes_of_outer_are_keep_out() {
    let field = Polygon::new(
        rect(0.0, 0.0, 100.0, 100.0).exterior().clone(),
        vec![rect(40.0, 40.0, 60.0, 60.0).exterior().clone()],
    );
    let fs = FreeSpace::new(&mp(vec![field]), &mp(vec![])).unwrap();
    assert!(!fs.segment_is_free(c(20.0, 50.0), c(80.0, 50.0)));
    let p = fs.shortest_path(c(20.0, 50.0), c(80.0, 50.0)).unwrap();
    assert_eq!(p.len(), 4);
}

#[test]
fn narrow_gap_uses_a_smaller_margin() {
    // Two blocks 3 cm apart: a 2 cm margin at both sides of the gap cannot fit.
    let fs = FreeSpace::new(
        &mp(vec![rect(0.0, 0.0, 100.0, 100.0)]),
        &mp(vec![rect(40.0, 0.0, 50.0, 49.0), rect(50.03, 10.0, 60.0, 100.0)]),
    )
    .unwrap();
    let p = fs.shortest_path(c(20.0, 80.0), c(80.0, 20.0)).unwrap();
    assert!(all_free(&fs, &p), "{p:?}");
    assert!(p.len() >= 4, "{p:?}");
}

#[test]
fn deterministic() {
    let build = || {
        FreeSpace::new(
            &mp(vec![u_field()]),
            &mp(vec![rect(10.0, 10.0, 20.0, 20.0), rect(70.0, 40.0, 90.0, 45.0), rect(20.0, 50.0, 25.0, 80.0)]),
        )
        .unwrap()
    };
    let (f1, f2) = (build(), build());
    for (a, b) in [(c(5.0, 5.0), c(95.0, 95.0)), (c(15.0, 95.0), c(85.0, 60.0)), (c(30.0, 15.0), c(5.0, 90.0))] {
        let p1 = f1.shortest_path(a, b);
        assert!(p1.is_some());
        assert_eq!(p1, f1.shortest_path(a, b));
        assert_eq!(p1, f2.shortest_path(a, b));
    }
}
