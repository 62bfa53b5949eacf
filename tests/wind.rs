//! The wind (issue #22): with a wind the driving direction is within `--crosswind-tolerance` of
//! crosswind on random fields and winds; a wind above `--max-wind-mps` is refused naming both
//! speeds; a fixed `--angle` off crosswind is flown and warned of; without a wind the wind's
//! options change nothing.

use agri_core::field::{Field, LocalFrame};
use agri_core::io::plan_geojson::plan_to_geojson;
use agri_core::wind::Wind;
use agri_core::{plan, ErrorKind, PlanConfig};
use geo::MultiPolygon;
use proptest::prelude::*;

/// A star-shaped field around the origin: radii in [0.6, 1] of `size` at even angles.
fn star(size: f64, radii: &[f64]) -> Field {
    Field {
        boundary: MultiPolygon::new(vec![agri_testkit::star_polygon(size, radii, (0.6, 0.4))]),
        obstacles: vec![],
        no_spray: vec![],
        sensitive: vec![],
    }
}

fn bytes(field: &Field, cfg: &PlanConfig) -> String {
    let mut p = plan(field, cfg).unwrap();
    p.summary.plan_ms = 0.0;
    plan_to_geojson(&p, &LocalFrame::Local).to_string()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// Every driving direction chosen is within the tolerance of crosswind.
    #[test]
    fn the_direction_is_within_the_tolerance_of_crosswind(
        radii in prop::collection::vec(0.0..1.0f64, 3..24),
        size in 40.0..150.0f64,
        from in 0.0..360.0f64,
        speed in 0.0..4.5f64,
        tol in 0.0..45.0f64,
    ) {
        let field = star(size, &radii);
        let mut cfg = PlanConfig::new(5.0).with_wind(from, speed);
        cfg.crosswind_tolerance_deg = tol;
        let p = plan(&field, &cfg).unwrap();
        let w = Wind { from_deg: from, speed_mps: speed };
        prop_assert!(!p.angles_deg.is_empty());
        for &a in &p.angles_deg {
            let off = w.off_crosswind_deg(a);
            prop_assert!(off <= tol + 1e-6, "direction {a}° is {off}° from crosswind, tolerance {tol}°");
        }
        prop_assert!(p.summary.warnings.is_empty(), "{:?}", p.summary.warnings);
    }
}

/// A convex field of random vertices (their convex hull), `size` across.
fn convex(size: f64, pts: &[(f64, f64)]) -> Field {
    use geo::ConvexHull;
    let mp = geo::MultiPoint::from(pts.iter().map(|&(x, y)| (x * size, y * size)).collect::<Vec<_>>());
    Field {
        boundary: MultiPolygon::new(vec![mp.convex_hull()]),
        obstacles: vec![],
        no_spray: vec![],
        sensitive: vec![],
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    /// Downwind first: on a convex field without headland passes (one cell) every row's drift
    /// lands on ground already sprayed or on none, for any wind; the summary says so (100 %).
    #[test]
    fn a_convex_field_is_flown_wholly_downwind_first(
        pts in prop::collection::vec((0.0..1.0f64, 0.0..1.0f64), 3..12),
        size in 40.0..200.0f64,
        from in 0.0..360.0f64,
        speed in 0.5..4.5f64,
    ) {
        let field = convex(size, &pts);
        let cfg = PlanConfig::new(5.0).with_wind(from, speed).with_headland(0);
        let p = match plan(&field, &cfg) {
            Ok(p) => p,
            // A sliver hull narrower than a swath: nothing to plan.
            Err(e) if e.kind() == ErrorKind::Planning || e.kind() == ErrorKind::InvalidField => return Ok(()),
            Err(e) if e.kind() == ErrorKind::InvalidOption && e.to_string().contains("no strip fits inside it") => return Ok(()),
            Err(e) => return Err(TestCaseError::fail(format!("{e}"))),
        };
        let wind = p.summary.wind.as_ref().expect("a plan with a wind records it");
        prop_assert_eq!((wind.from_deg, wind.speed_mps), (from, speed));
        if let Some(share) = wind.downwind_first_pct {
            prop_assert!(share > 100.0 - 1e-9, "downwind first {share} %");
        }
        // The shortest order is free to fly the rows either way: the measure sees the difference
        // on the fields where it flies them downwind (not asserted: either may happen).
        let mut shortest = cfg.clone();
        shortest.wind_order = agri_core::wind::WindOrder::Shortest;
        prop_assert!(plan(&field, &shortest).is_ok());
    }
}

/// Without a wind, the wind's limit and window change no byte of the plan.
#[test]
fn without_a_wind_its_options_change_nothing() {
    let field = star(80.0, &[0.3, 0.9, 0.1, 0.7, 0.5, 0.2, 1.0, 0.4]);
    let base = bytes(&field, &PlanConfig::default());
    let mut cfg = PlanConfig::default();
    cfg.max_wind_mps = 9.0;
    cfg.crosswind_tolerance_deg = 5.0;
    cfg.wind_order = agri_core::wind::WindOrder::Shortest;
    assert_eq!(bytes(&field, &cfg), base);
    cfg.wind_order = agri_core::wind::WindOrder::Downwind;
    // A wind does change it here: the windless best is not within 5° of crosswind from 0°.
    let windless = plan(&field, &PlanConfig::default()).unwrap().angles_deg;
    let w = Wind { from_deg: 0.0, speed_mps: 2.0 };
    if windless.iter().any(|&a| w.off_crosswind_deg(a) > 5.0) {
        assert_ne!(bytes(&field, &cfg.clone().with_wind(0.0, 2.0)), base);
    }
}

/// A wind within the window leaves the windless direction alone: the window contains it.
#[test]
fn a_window_holding_the_windless_best_keeps_it() {
    let field = star(80.0, &[0.3, 0.9, 0.1, 0.7, 0.5, 0.2, 1.0, 0.4]);
    let windless = plan(&field, &PlanConfig::default()).unwrap().angles_deg[0];
    // The wind from 90° off the windless direction: crosswind is the windless direction itself.
    let p = plan(&field, &PlanConfig::default().with_wind(windless + 90.0, 3.0)).unwrap();
    assert!((p.angles_deg[0] - windless).abs() < 1e-9, "{} vs {windless}", p.angles_deg[0]);
}

/// Above the limit the plan is refused, naming both speeds; the limit is the user's to raise.
#[test]
fn a_wind_above_the_limit_is_refused_naming_both_speeds() {
    let field = star(60.0, &[0.5; 6]);
    let e = plan(&field, &PlanConfig::default().with_wind(200.0, 5.2)).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::InvalidOption);
    let text = e.to_string();
    assert!(text.contains("--wind-mps") && text.contains("5.2 m/s") && text.contains("4.5 m/s"), "{text}");
    let mut raised = PlanConfig::default().with_wind(200.0, 5.2);
    raised.max_wind_mps = 6.0;
    assert!(plan(&field, &raised).is_ok());
}

/// A fixed angle wins over the wind, with a warning when it is not crosswind.
#[test]
fn a_fixed_angle_off_crosswind_is_flown_and_warned_of() {
    let field = star(60.0, &[0.5; 6]);
    let p = plan(&field, &PlanConfig::default().with_wind(0.0, 3.0).with_angle(10.0)).unwrap();
    assert_eq!(p.angles_deg, vec![10.0]);
    assert_eq!(p.summary.warnings.len(), 1, "{:?}", p.summary.warnings);
    assert!(p.summary.warnings[0].contains("from crosswind"), "{:?}", p.summary.warnings);
    let ok = plan(&field, &PlanConfig::default().with_wind(0.0, 3.0).with_angle(80.0)).unwrap();
    assert!(ok.summary.warnings.is_empty());
}
