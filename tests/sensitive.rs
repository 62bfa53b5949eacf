//! Sensitive areas (issue #22): for random fields, sensitive areas (polygons and lines, inside,
//! across or outside the field), buffers and winds, no spray strip comes within the buffer of an
//! area, nor within the buffer of the area swept upwind by the drift (spray released there drifts
//! onto it); a hand-checked field where the zone grows on the upwind side only; the GeoJSON role.

use agri_core::field::{parse_field_geojson, Field, ParseOptions, Sensitive, SensitiveShape};
use agri_core::{plan, ErrorKind, Plan, PlanConfig, SegmentKind};
use geo::{Coord, Distance, Euclidean, LineString, MultiPolygon, Polygon};
use proptest::prelude::*;

/// How near a strip may come to the buffer's edge, m: the overlay's arcs and the checker's
/// tolerance for a line meeting an obstacle are both within it.
const TOL_M: f64 = 0.05;

fn square(cx: f64, cy: f64, s: f64) -> Polygon<f64> {
    let h = s / 2.0;
    Polygon::new(
        LineString::from(vec![
            (cx - h, cy - h),
            (cx + h, cy - h),
            (cx + h, cy + h),
            (cx - h, cy + h),
            (cx - h, cy - h),
        ]),
        vec![],
    )
}

fn star(size: f64, radii: &[f64]) -> MultiPolygon<f64> {
    MultiPolygon::new(vec![agri_testkit::star_polygon(size, radii, (0.6, 0.4))])
}

/// Every spray strip of `p` as flat-ended rectangles (one per piece of a spray line, as the
/// checker builds them) with the joins' centres.
fn strips(p: &Plan) -> (Vec<Polygon<f64>>, Vec<Coord<f64>>) {
    let half = p.width_m / 2.0;
    let (mut rects, mut joins) = (Vec::new(), Vec::new());
    for s in p.segments.iter().filter(|s| s.kind == SegmentKind::Spray) {
        for w in s.points.windows(2) {
            let (a, b) = (w[0], w[1]);
            let len = (b.x - a.x).hypot(b.y - a.y);
            if len == 0.0 {
                continue;
            }
            let n = Coord { x: -(b.y - a.y) / len * half, y: (b.x - a.x) / len * half };
            rects.push(Polygon::new(LineString::from(vec![a - n, b - n, b + n, a + n, a - n]), vec![]));
        }
        joins.extend(s.points.iter().skip(1).take(s.points.len().saturating_sub(2)));
    }
    (rects, joins)
}

/// The area swept upwind by the drift: where spray released drifts onto the area itself.
fn swept_area(s: &SensitiveShape, cfg: &PlanConfig) -> MultiPolygon<f64> {
    let d = agri_core::sensitive::drift_vector(cfg);
    let up = Coord { x: -d.x, y: -d.y };
    match s {
        SensitiveShape::Polygon(p) => agri_core::sensitive::swept(&MultiPolygon::new(vec![p.clone()]), up),
        SensitiveShape::Line(l) => {
            // A line swept is the union of the parallelograms of its pieces (or the line itself).
            // geo's union takes its fill rule from the winding: every piece counter-clockwise
            // (unoriented, the union of a bent line's pieces once lost most of the sweep).
            use geo::orient::{Direction, Orient};
            let pieces: Vec<Polygon<f64>> =
                l.0.windows(2)
                    .map(|w| {
                        Polygon::new(LineString::from(vec![w[0], w[1], w[1] + up, w[0] + up, w[0]]), vec![])
                            .orient(Direction::Default)
                    })
                    .collect();
            geo::unary_union(pieces.iter())
        }
    }
}

/// The least distance from any strip of `p` to the area `s` swept by the drift, and to `s` itself.
fn least_distances(p: &Plan, s: &SensitiveShape, cfg: &PlanConfig) -> f64 {
    let zone = swept_area(s, cfg);
    let line_dist = |g: &Polygon<f64>| -> f64 {
        let direct: f64 = match s {
            SensitiveShape::Polygon(q) => Euclidean.distance(g, q),
            SensitiveShape::Line(l) => Euclidean.distance(g, l),
        };
        if zone.0.is_empty() {
            direct
        } else {
            direct.min(Euclidean.distance(g, &zone))
        }
    };
    let (rects, joins) = strips(p);
    let mut least = f64::INFINITY;
    for r in &rects {
        least = least.min(line_dist(r));
    }
    for j in joins {
        let disc_edge = line_dist(&square(j.x, j.y, 1e-9)) - p.width_m / 2.0;
        least = least.min(disc_edge);
    }
    least
}

fn field_with(boundary: MultiPolygon<f64>, sensitive: Vec<Sensitive>) -> Field {
    Field { boundary, obstacles: vec![], no_spray: vec![], sensitive }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 32, ..ProptestConfig::default() })]

    /// No strip comes within the buffer of the area, nor of the area swept upwind by the drift.
    #[test]
    fn no_strip_within_the_buffer_and_the_drift(
        radii in prop::collection::vec(0.0..1.0f64, 3..16),
        size in 50.0..120.0f64,
        (ax, ay) in (-1.4..1.4f64, -1.4..1.4f64),
        side in 3.0..30.0f64,
        is_line in any::<bool>(),
        buffer in 0.0..15.0f64,
        wind in prop::option::of((0.0..360.0f64, 0.0..4.5f64)),
        headland in 0u32..2,
    ) {
        let (cx, cy) = (ax * size, ay * size);
        let shape = if is_line {
            SensitiveShape::Line(LineString::from(vec![(cx - side, cy), (cx, cy + side / 2.0), (cx + side, cy)]))
        } else {
            SensitiveShape::Polygon(square(cx, cy, side))
        };
        let field = field_with(
            star(size, &radii),
            vec![Sensitive { shape: shape.clone(), buffer_m: Some(buffer), source: "area".into() }],
        );
        let mut cfg = PlanConfig::new(5.0).with_headland(headland);
        if let Some((from, v)) = wind {
            cfg = cfg.with_wind(from, v);
        }
        let p = match plan(&field, &cfg) {
            Ok(p) => p,
            // The zone may cover the whole field: nothing left to spray.
            Err(e) if e.kind() == ErrorKind::Planning => return Ok(()),
            Err(e) => return Err(TestCaseError::fail(format!("{e}"))),
        };
        let least = least_distances(&p, &shape, &cfg);
        prop_assert!(
            least >= buffer - TOL_M,
            "a strip comes {least} m from the area (swept by the drift), the buffer is {buffer} m"
        );
        // The plan's own buffer check (agri_core::check::buffers: the strips swept downwind,
        // against the area) finds the same least distance as this test's (the area swept upwind,
        // against the strips), and the buffer holding.
        let b = &p.summary.buffers.as_ref().expect("a field with a sensitive area has buffers").areas[0];
        prop_assert!(b.holds, "{b:?}");
        match b.least_drift_distance_m {
            Some(d) => prop_assert!((d - least.max(0.0)).abs() <= 1e-6 * (1.0 + d), "{d} vs {least}"),
            None => prop_assert!(least.is_infinite(), "nothing sprayed, yet a strip {least} m away"),
        }
        // The spray kept out of the zone is counted as outside the sprayable area, and there is none.
        prop_assert!(p.summary.outside_spray_pct < 0.01, "outside {}", p.summary.outside_spray_pct);
    }
}

/// The largest x of the strips that reach into the band 25 ≤ y ≤ 35 (the house's).
fn max_strip_x(p: &Plan) -> f64 {
    let (rects, _) = strips(p);
    let in_band = |r: &&Polygon<f64>| {
        let ys = r.exterior().0.iter().map(|c| c.y);
        let (lo, hi) = ys.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), y| (a.min(y), b.max(y)));
        lo < 35.0 && hi > 25.0
    };
    rects.iter().filter(in_band).flat_map(|r| r.exterior().0.clone()).map(|c| c.x).fold(f64::NEG_INFINITY, f64::max)
}

/// A house 5 m east of a 100 × 60 m field, buffer 10 m, drift 2 m per m/s. Level with the house,
/// with the wind from the west at 3 m/s (blowing towards the house) spray stops 10 + 6 m short of
/// it (x = 89); with the wind from the east (blowing away) 10 m short (x = 95); without a
/// sensitive area it reaches the edge.
#[test]
fn the_zone_grows_on_the_side_the_wind_blows_towards_the_area() {
    let field = field_with(
        MultiPolygon::new(vec![Polygon::new(
            LineString::from(vec![(0.0, 0.0), (100.0, 0.0), (100.0, 60.0), (0.0, 60.0), (0.0, 0.0)]),
            vec![],
        )]),
        vec![Sensitive {
            shape: SensitiveShape::Polygon(square(110.0, 30.0, 10.0)),
            buffer_m: None,
            source: "house".into(),
        }],
    );
    let towards = plan(&field, &PlanConfig::default().with_wind(270.0, 3.0)).unwrap();
    let away = plan(&field, &PlanConfig::default().with_wind(90.0, 3.0)).unwrap();
    let (xt, xa) = (max_strip_x(&towards), max_strip_x(&away));
    assert!(xt <= 89.0 + TOL_M && xt > 89.0 - 5.0, "wind towards the house: spray to x = {xt}");
    assert!(xa <= 95.0 + TOL_M && xa > 95.0 - 5.0, "wind away from the house: spray to x = {xa}");
    let none = plan(&field_with(field.boundary.clone(), vec![]), &PlanConfig::default().with_wind(270.0, 3.0)).unwrap();
    assert!(max_strip_x(&none) > 99.0);
    // The zone is flown over with the nozzles off, not an obstacle: the sprayable area shrinks by
    // the zone (16 m of the 60 m high strip east of x = 84 or so), the field's does not.
    assert!(towards.summary.sprayable_area_m2 < away.summary.sprayable_area_m2);
    assert_eq!(towards.summary.field_area_m2, none.summary.field_area_m2);
}

const FIELD: &str = r#"{"type":"Feature","properties":{"crs":"local"},"geometry":{"type":"Polygon",
  "coordinates":[[[0,0],[100,0],[100,60],[0,60],[0,0]]]}}"#;

fn collection(extra: &str) -> String {
    format!(r#"{{"type":"FeatureCollection","properties":{{"crs":"local"}},"features":[{FIELD},{extra}]}}"#)
}

/// The GeoJSON role: a stream outside the field as a LineString with its own buffer, read; a bad
/// buffer named by feature; a Point refused with the geometries it may be.
#[test]
fn sensitive_features_are_read_and_their_mistakes_named() {
    let stream = r#"{"type":"Feature","properties":{"role":"sensitive","buffer_m":7},
      "geometry":{"type":"LineString","coordinates":[[-20,-50],[-20,150]]}}"#;
    let input = parse_field_geojson(&collection(stream), &ParseOptions::default()).unwrap();
    assert_eq!(input.field.sensitive.len(), 1);
    let s = &input.field.sensitive[0];
    assert_eq!(s.buffer_m, Some(7.0));
    assert!(matches!(&s.shape, SensitiveShape::Line(l) if l.0.len() == 2));
    assert_eq!(s.source, "feature 1 (sensitive)");
    // 20 m away with a 7 m buffer: the plan is the plan without it.
    let with = plan(&input.field, &PlanConfig::default()).unwrap();
    let without = plan(&field_with(input.field.boundary.clone(), vec![]), &PlanConfig::default()).unwrap();
    assert_eq!(with.segments, without.segments);

    let bad = r#"{"type":"Feature","properties":{"role":"sensitive","buffer_m":-3},
      "geometry":{"type":"Polygon","coordinates":[[[10,10],[20,10],[20,20],[10,10]]]}}"#;
    let e = parse_field_geojson(&collection(bad), &ParseOptions::default()).unwrap_err().to_string();
    assert!(e.contains("buffer_m") && e.contains("feature 1 (sensitive), properties.buffer_m"), "{e}");
    let point =
        r#"{"type":"Feature","properties":{"role":"sensitive"},"geometry":{"type":"Point","coordinates":[5,5]}}"#;
    let e = parse_field_geojson(&collection(point), &ParseOptions::default()).unwrap_err().to_string();
    assert!(e.contains("LineString"), "{e}");
    let one_point = r#"{"type":"Feature","properties":{"role":"sensitive"},
      "geometry":{"type":"LineString","coordinates":[[5,5],[5,5]]}}"#;
    let e = parse_field_geojson(&collection(one_point), &ParseOptions::default()).unwrap_err().to_string();
    assert!(e.contains("2 distinct points") && e.contains("feature 1 (sensitive)"), "{e}");
}

/// A field built in code gets the same checks: a NaN in a sensitive line is an invalid field
/// naming it, never a panic.
#[test]
fn a_hand_built_sensitive_area_is_validated() {
    let line = LineString::from(vec![(0.0, 0.0), (f64::NAN, 1.0)]);
    let field = field_with(
        MultiPolygon::new(vec![square(0.0, 0.0, 50.0)]),
        vec![Sensitive { shape: SensitiveShape::Line(line), buffer_m: None, source: "stream".into() }],
    );
    let e = plan(&field, &PlanConfig::default()).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::InvalidField);
    assert!(e.to_string().contains("stream, vertex 1"), "{e}");
}
