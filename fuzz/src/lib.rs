//! The fuzz harnesses of agri, one function per target, shared by the libFuzzer binaries
//! (`fuzz_targets/*.rs`, run with `cargo fuzz run TARGET`) and by the plain test harness
//! (`tests/replay.rs`, run with `cargo test` in this folder, on the stable compiler), which replays
//! the seed files, every committed crash and a stream of pseudo-random inputs through them.
//!
//! Each harness asserts, by panicking (which libFuzzer reports as a crash):
//! - no panic anywhere in the library on any input;
//! - no [`AgriError::Internal`] (it means a bug of ours);
//! - every plan returned satisfies [`invariants::plan_invariants`]: no obstacle crossed, no path
//!   outside the field, spray inside the sprayable region, finite coordinates, times in order
//!   per aircraft, and with several aircraft the separation kept at every instant.
//!
//! Work is bounded per input by the planner's own limits ([`PlanConfig::max_rows`],
//! [`PlanConfig::max_vertices`]), set lower here so that one execution stays well under a second.

#[path = "../../tests/support/invariants.rs"]
pub mod invariants;

use agri_core::field::{parse_field_geojson, Field, LocalFrame, ParseOptions};
use agri_core::io::plan_in::parse_plan_geojson;
use agri_core::mission::read::{plan_geo_from_geojson, PlanReadOptions};
use agri_core::mission::{build_missions, csv, kml, qgc, wpl, GeoFence, MissionOptions};
use agri_core::AgriError;
use agri_core::{plan, plan_path, Algorithm, PlanConfig};
use arbitrary::Unstructured;
use geo::BoundingRect;
use serde_json::{json, Value};

/// Most swath rows a fuzzed plan may have: enough for every shape the fuzzer makes at a sensible
/// width, few enough that planning and checking stay fast; more is refused as a limit.
pub const FUZZ_MAX_ROWS: usize = 3_000;

/// Most vertices a fuzzed field may have (the real fields have up to 1,304).
pub const FUZZ_MAX_VERTICES: usize = 20_000;

/// Most waypoints a fuzzed plan may have: the grid planner at 1 m over 70 ha makes 700,000 (within
/// the default limit, 38 s an execution under AddressSanitizer), which only slows the fuzzer.
pub const FUZZ_MAX_WAYPOINTS: usize = 50_000;

/// Panics on an internal error: the library calls those its own bugs.
fn no_internal(e: &AgriError, what: &str) {
    if let AgriError::Internal(m) = e {
        panic!("{what}: internal error: {m}");
    }
}

/// Plans `field` with `cfg` and asserts the invariants of whatever plan comes back (with
/// `AGRI_FUZZ_DEBUG` set, prints the field and the options first). It calls `plan_path`, not
/// `plan`: `plan` refuses a plan that its own checker finds crossing an obstacle (a safety net),
/// which would hide the planner's bugs from the fuzzer; a crossing is accepted only where `plan`
/// then refuses the plan.
pub fn plan_and_check(field: &Field, cfg: &PlanConfig) {
    if std::env::var_os("AGRI_FUZZ_DEBUG").is_some() {
        eprintln!("field: {field:?}\nconfig: {cfg:?}");
    }
    match plan_path(field, cfg) {
        Ok(p) => {
            if let Err(m) = invariants::plan_invariants(field, &p) {
                // Known and guarded: the legs outside the free space (from and to a home point,
                // between the parts of a MultiPolygon field) are flown straight and may cross an
                // obstacle; `plan` refuses such a plan (its checker is the safety net), or refuses
                // the options first (too many sorties), or cuts it into sorties that no longer
                // fly that leg (the flights home are dropped). What must never happen is `plan`
                // returning a plan that breaks the invariants.
                let guarded = m.contains("on a leg outside the free space")
                    && match plan(field, cfg) {
                        Err(e) => {
                            no_internal(&e, "plan");
                            true
                        }
                        Ok(q) => invariants::plan_invariants(field, &q).is_ok(),
                    };
                if !guarded {
                    panic!("plan invariant broken: {m}\nconfig: {cfg:?}");
                }
            }
            // Several aircraft keep the separation at every instant (exactly, from the times).
            let sep = agri_core::stages::route::fleet::min_separation_exact(&p.waypoints);
            if cfg.separation_m > 0.0 && sep.is_some_and(|d| d < cfg.separation_m) {
                panic!("aircraft {sep:?} m apart, separation {} m\nconfig: {cfg:?}", cfg.separation_m);
            }
        }
        Err(e) => no_internal(&e, "plan"),
    }
}

/// A configuration scaled to the field: the width is a fiftieth of its larger extent (clamped to
/// the planner's range), so that any field gets a few dozen rows.
pub fn scaled_config(field: &Field) -> PlanConfig {
    let span = field.boundary.bounding_rect().map(|r| r.width().max(r.height())).unwrap_or(100.0);
    let mut cfg = PlanConfig::new((span / 50.0).clamp(1e-3, 1000.0));
    cfg.limits.max_rows = FUZZ_MAX_ROWS;
    cfg.limits.max_vertices = FUZZ_MAX_VERTICES;
    cfg.limits.max_waypoints = FUZZ_MAX_WAYPOINTS;
    cfg
}

/// Target `field_geojson`: any bytes as field GeoJSON text; a field that parses is planned with
/// [`scaled_config`] and its plan checked.
pub fn field_geojson(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    match parse_field_geojson(text, &ParseOptions::default()) {
        Ok(input) => plan_and_check(&input.field, &scaled_config(&input.field)),
        Err(e) => no_internal(&e, "parse_field_geojson"),
    }
}

/// Target `plan_geojson`: any bytes as a plan GeoJSON, read by both plan readers (the checker's
/// `parse_plan_geojson` in a local and a geodetic frame, and the export's
/// `plan_geo_from_geojson`); a plan that reads is turned into missions in every format.
pub fn plan_geojson(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    for frame in [LocalFrame::Local, LocalFrame::Geodetic { origin: [10.0, 50.0] }] {
        if let Err(e) = parse_plan_geojson(text, &frame) {
            no_internal(&e, "parse_plan_geojson");
        }
    }
    match plan_geo_from_geojson(text, &PlanReadOptions { origin: Some([10.0, 50.0]) }) {
        Ok(pg) => {
            let opts = MissionOptions::default();
            let fence = GeoFence::default();
            let _ = kml::to_kml("fuzz", &pg, None, opts.altitude_m);
            match build_missions(&pg, &opts) {
                Ok(ms) => {
                    for m in &ms {
                        let q = qgc::to_qgc_plan(m, &fence, opts.autopilot.mav_autopilot(), opts.vehicle_type);
                        assert!(serde_json::from_str::<Value>(&q).is_ok(), "the .plan written is not JSON");
                        let _ = wpl::to_wpl(m);
                        let _ = csv::to_csv(m);
                    }
                }
                Err(e) => no_internal(&e, "build_missions"),
            }
        }
        Err(e) => no_internal(&e, "plan_geo_from_geojson"),
    }
}

/// Target `formats`: any bytes through `agri_formats` (format detection, then KML/KMZ, ISOXML,
/// Shapefile, WKT), as lon/lat and as local metres; a field imported is read back by the core's
/// GeoJSON reader (it must be valid GeoJSON text) and, when valid, planned and checked.
pub fn formats(data: &[u8]) {
    for local in [false, true] {
        let opts = agri_formats::ImportOptions { local, ..Default::default() };
        let input = agri_formats::Input::new("fuzz-input", data);
        let _ = agri_formats::list_fields(&input, &opts);
        let Ok(imported) = agri_formats::import_field(&input, &opts) else { continue };
        if imported.format == agri_formats::Format::GeoJson {
            continue; // passed through as it is: the field_geojson target covers it
        }
        let text = serde_json::to_string(&imported.geojson).unwrap_or_default();
        match parse_field_geojson(&text, &ParseOptions::default()) {
            Ok(input) => plan_and_check(&input.field, &scaled_config(&input.field)),
            Err(e) => no_internal(&e, "parse_field_geojson of an import"),
        }
    }
}

/// A few special numbers that break naive code.
const SPECIAL: [f64; 8] = [f64::NAN, f64::INFINITY, -1.0, 0.0, 1e-300, 1e300, -0.0, f64::MIN_POSITIVE];

fn pick<T: Copy>(u: &mut Unstructured, xs: &[T]) -> T {
    let i = u.choose_index(xs.len()).unwrap_or(0);
    xs[i]
}

/// A number: mostly `scale` times one of `choices`, sometimes a special one or raw bits.
fn number(u: &mut Unstructured, scale: f64, choices: &[f64]) -> f64 {
    match u.int_in_range(0..=15u8).unwrap_or(0) {
        0 => pick(u, &SPECIAL),
        1 => f64::from_bits(u.arbitrary().unwrap_or(0)),
        _ => scale * pick(u, choices),
    }
}

/// A ring around `(cx, cy)`: a star (radii by angle, always simple before snapping), an
/// axis-aligned rectangle, or raw points; coordinates snapped to the grid `g` so that collinear,
/// repeated and touching vertices are common.
fn ring(u: &mut Unstructured, cx: f64, cy: f64, size: f64, g: f64) -> Vec<[f64; 2]> {
    let snap = |v: f64| if g > 0.0 { (v / g).round() * g } else { v };
    let kind = u.int_in_range(0..=5u8).unwrap_or(0);
    let mut pts = Vec::new();
    match kind {
        0 => {
            let n = u.int_in_range(0..=12usize).unwrap_or(3);
            for _ in 0..n {
                let x: i8 = u.arbitrary().unwrap_or(0);
                let y: i8 = u.arbitrary().unwrap_or(0);
                pts.push([snap(cx + size * f64::from(x) / 128.0), snap(cy + size * f64::from(y) / 128.0)]);
            }
        }
        1 => {
            let w = size * f64::from(u.int_in_range(1..=255u8).unwrap_or(1)) / 255.0;
            let h = size * f64::from(u.int_in_range(1..=255u8).unwrap_or(1)) / 255.0;
            for (dx, dy) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                pts.push([snap(cx + dx * w / 2.0), snap(cy + dy * h / 2.0)]);
            }
        }
        _ => {
            let n = u.int_in_range(3..=40usize).unwrap_or(3);
            let rot = f64::from(u.arbitrary::<u8>().unwrap_or(0)) / 40.0;
            for k in 0..n {
                let r = size * f64::from(u.int_in_range(1..=255u8).unwrap_or(128)) / 255.0;
                let a = rot + std::f64::consts::TAU * k as f64 / n as f64;
                pts.push([snap(cx + r * a.cos()), snap(cy + r * a.sin())]);
            }
        }
    }
    if let Some(&first) = pts.first() {
        pts.push(first);
    }
    pts
}

fn polygon_feature(role: &str, rings: Vec<Vec<[f64; 2]>>) -> Value {
    json!({"type": "Feature", "properties": {"role": role}, "geometry": {"type": "Polygon", "coordinates": rings}})
}

/// Target `plan_field`: a field (local metres) and options made from the bytes: a star,
/// rectangle or raw outline at one of several scales (1 mm to 100 km), snapped to a grid, with
/// holes, circle and polygon obstacles and no-spray zones, sometimes a second part; options
/// with widths from 1 mm to 1 km and beyond, angles, turn radii, clearances, headland passes,
/// both planners, a home point, and special numbers (NaN, infinities, negatives). The field goes
/// through the GeoJSON reader and its validation, as the CLI's does; what is accepted is planned
/// and the plan checked.
pub fn plan_field(data: &[u8]) {
    let mut u = Unstructured::new(data);
    let scale = pick(&mut u, &[1e-3, 0.05, 1.0, 3.0, 20.0, 250.0, 4e3, 1e5]);
    let grid = pick(&mut u, &[0.0, scale / 64.0, scale, scale * 8.0]);
    let size = 100.0 * scale;
    let mut features = Vec::new();
    let parts = if u.ratio(1, 8).unwrap_or(false) { 2 } else { 1 };
    for p in 0..parts {
        let cx = p as f64 * 2.5 * size;
        let mut rings = vec![ring(&mut u, cx, 0.0, size, grid)];
        for _ in 0..u.int_in_range(0..=4u8).unwrap_or(0) {
            let hx = cx + size * f64::from(u.arbitrary::<i8>().unwrap_or(0)) / 160.0;
            let hy = size * f64::from(u.arbitrary::<i8>().unwrap_or(0)) / 160.0;
            let hs = size * f64::from(u.int_in_range(1..=64u8).unwrap_or(8)) / 256.0;
            rings.push(ring(&mut u, hx, hy, hs, grid));
        }
        features.push(polygon_feature("field", rings));
    }
    for _ in 0..u.int_in_range(0..=3u8).unwrap_or(0) {
        let x = size * f64::from(u.arbitrary::<i8>().unwrap_or(0)) / 128.0;
        let y = size * f64::from(u.arbitrary::<i8>().unwrap_or(0)) / 128.0;
        let r = number(&mut u, scale, &[0.01, 0.5, 1.0, 3.0, 10.0, 40.0]);
        features.push(json!({"type": "Feature", "properties": {"role": "obstacle", "radius_m": r},
            "geometry": {"type": "Point", "coordinates": [x, y]}}));
    }
    for role in ["obstacle", "no_spray"] {
        for _ in 0..u.int_in_range(0..=2u8).unwrap_or(0) {
            let x = size * f64::from(u.arbitrary::<i8>().unwrap_or(0)) / 128.0;
            let y = size * f64::from(u.arbitrary::<i8>().unwrap_or(0)) / 128.0;
            let s = size * f64::from(u.int_in_range(1..=96u8).unwrap_or(8)) / 256.0;
            features.push(polygon_feature(role, vec![ring(&mut u, x, y, s, grid)]));
        }
    }
    let doc = json!({"type": "FeatureCollection", "properties": {"crs": "local"}, "features": features});
    let input = match parse_field_geojson(&doc.to_string(), &ParseOptions::default()) {
        Ok(i) => i,
        Err(e) => return no_internal(&e, "parse_field_geojson"),
    };
    let width = number(&mut u, scale, &[0.05, 0.5, 1.0, 2.5, 5.0, 10.0, 30.0, 80.0, 300.0]);
    let mut cfg = PlanConfig::new(width);
    cfg.limits.max_rows = FUZZ_MAX_ROWS;
    cfg.limits.max_vertices = FUZZ_MAX_VERTICES;
    cfg.limits.max_waypoints = FUZZ_MAX_WAYPOINTS;
    cfg.algorithm = if u.ratio(1, 4).unwrap_or(false) { Algorithm::Grid } else { Algorithm::Boustrophedon };
    cfg.div = pick(&mut u, &[1, 2, 2, 3, 0, 65]);
    if u.ratio(1, 3).unwrap_or(false) {
        cfg.angle_deg = Some(number(&mut u, 1.0, &[0.0, 15.0, 45.0, 90.0, 137.5, 180.0, -30.0, 720.0]));
    }
    cfg.headland = pick(&mut u, &[0, 1, 1, 2, 3, 101]);
    cfg.turn_radius_m = number(&mut u, width.abs().min(1e6), &[0.0, 0.0, 0.25, 0.5, 1.0, 3.0]);
    cfg.clearance_m = number(&mut u, scale, &[0.0, 0.1, 1.0, 1.0, 5.0]);
    cfg.speed_mps = number(&mut u, 1.0, &[5.0, 5.0, 1.0, 12.0]);
    if u.ratio(1, 4).unwrap_or(false) {
        let hx = size * f64::from(u.arbitrary::<i8>().unwrap_or(0)) / 64.0;
        let hy = size * f64::from(u.arbitrary::<i8>().unwrap_or(0)) / 64.0;
        cfg.homes = agri_core::Homes::Shared(geo::Coord { x: hx, y: hy });
    }
    // Several aircraft now and then (0 and 65 must be refused).
    cfg.vehicles = pick(&mut u, &[1, 1, 1, 1, 2, 3, 8, 0, 65]);
    cfg.separation_m = number(&mut u, scale, &[10.0, 10.0, 0.0, 1.0, 50.0]);
    // Sorties now and then: a tank, a battery or both, refilled at the start, a point or the edge.
    if u.ratio(1, 4).unwrap_or(false) {
        if u.ratio(2, 3).unwrap_or(false) {
            cfg.tank_l = Some(number(&mut u, 1.0, &[20.0, 5.0, 300.0]));
        }
        if cfg.tank_l.is_none() || u.ratio(1, 2).unwrap_or(false) {
            cfg.endurance_min = Some(number(&mut u, 1.0, &[12.0, 3.0, 0.5, 60.0]));
        }
        cfg.refill_s = number(&mut u, 1.0, &[120.0, 0.0, 30.0]);
        match pick(&mut u, &[0, 0, 1, 2, 2]) {
            1 => {
                let rx = size * f64::from(u.arbitrary::<i8>().unwrap_or(0)) / 64.0;
                let ry = size * f64::from(u.arbitrary::<i8>().unwrap_or(0)) / 64.0;
                cfg.refill = agri_core::Refill::Point(geo::Coord { x: rx, y: ry });
            }
            2 => {
                cfg.refill = agri_core::Refill::Edge { crew_speed_mps: number(&mut u, 1.0, &[3.0, 0.5, 30.0]) };
            }
            _ => {}
        }
    }
    plan_and_check(&input.field, &cfg);
}
