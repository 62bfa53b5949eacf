//! Rate control of a prescription plan (issue 23): each piece's ground speed at a fixed flow
//! (`--rate-control speed`) or its pump command at a fixed speed (`--rate-control pump`), with
//! the look-ahead `--rate-lead-m`, as the exported missions carry them.
//!
//! The mission tests write the QGroundControl `.plan` and the `QGC WPL 110` text, read them back
//! as a list of MAVLink items, fly them leg by leg (the speed and the pump PWM in force on each
//! leg, the nozzles on or off) and hold every leg to the plan: each spray piece is flown at the
//! speed (or pump PWM) of its rate, and every change is commanded at the zone boundary, a rate
//! increase the look-ahead before it.

use agri_core::field::{Field, LocalFrame};
use agri_core::mission::{
    build_missions, pump_actuator, pump_pwm, qgc, read, wpl, Autopilot, MissionOptions, SprayerControl,
};
use agri_core::prescription::control::{effective_lead_m, fixed_flow_l_min, flow_l_min};
use agri_core::prescription::{parse_prescription_geojson, RateControl};
use agri_core::{plan, Plan, PlanConfig, SegmentKind};
use geo::{Coord, MultiPolygon, Polygon};
use proptest::prelude::*;
use std::sync::Arc;

const ORIGIN: [f64; 2] = [16.0, 48.0];
const CMD_WAYPOINT: u16 = 16;
const CMD_CHANGE_SPEED: u16 = 178;
const CMD_SET_SERVO: u16 = 183;
const CMD_SPRAYER: u16 = 216;
const CMD_SET_ACTUATOR: u16 = 187;
/// Where a mission's waypoint may lie from the plan's point, m: the files keep 1e-9° (0.1 mm)
/// and the path simplification moves nothing on straight rows.
const POS_TOL_M: f64 = 0.02;

/// A field of `w` × `h` m in local metres.
fn rect_field(w: f64, h: f64) -> Field {
    let ring = vec![(0.0, 0.0), (w, 0.0), (w, h), (0.0, h), (0.0, 0.0)];
    Field {
        boundary: MultiPolygon::new(vec![Polygon::new(ring.into(), vec![])]),
        obstacles: vec![],
        no_spray: vec![],
        sensitive: vec![],
    }
}

/// Zones: strips across x, the n-th from `cuts[n-1]` to `cuts[n]` at `rates[n]`, reaching 10 m
/// beyond the field's height `h` either side.
fn strips(cuts: &[f64], rates: &[f64], h: f64) -> String {
    let f: Vec<String> = cuts
        .windows(2)
        .zip(rates)
        .enumerate()
        .map(|(k, (w, r))| {
            let (x0, x1, y0, y1) = (w[0], w[1], -10.0, h + 10.0);
            format!(
                r#"{{"type":"Feature","properties":{{"name":"z{k}","rate_l_ha":{r}}},"geometry":{{"type":"Polygon","coordinates":[[[{x0},{y0}],[{x1},{y0}],[{x1},{y1}],[{x0},{y1}],[{x0},{y0}]]]}}}}"#
            )
        })
        .collect();
    format!(r#"{{"type":"FeatureCollection","features":[{}]}}"#, f.join(","))
}

/// The 120 × 80 m field with three zones: 20 L/ha west of x = 40, 40 to x = 80, 10 east of it;
/// rows run east-west (driving direction 90°), so every row crosses both boundaries.
fn three_zone_config(control: RateControl, lead_m: f64) -> (Field, PlanConfig) {
    let field = rect_field(120.0, 80.0);
    let rx =
        parse_prescription_geojson(&strips(&[-10.0, 40.0, 80.0, 130.0], &[20.0, 40.0, 10.0], 80.0), &LocalFrame::Local)
            .unwrap();
    let mut cfg = PlanConfig::new(5.0).with_angle(90.0);
    cfg.prescription = Some(Arc::new(rx));
    cfg.rate_control = control;
    cfg.rate_lead_m = lead_m;
    if control == RateControl::Pump {
        cfg.pump_max_l_min = Some(8.0);
    }
    (field, cfg)
}

/// The prescribed rate at x (the three zones).
fn rate_at_x(x: f64) -> f64 {
    if x < 40.0 {
        20.0
    } else if x < 80.0 {
        40.0
    } else {
        10.0
    }
}

/// One mission item as read back: command and params 1 to 7.
type Item = (u16, [f64; 7]);

/// The `.plan` text's mission items.
fn items_of_qgc(text: &str) -> Vec<Item> {
    let v: serde_json::Value = serde_json::from_str(text).unwrap();
    v["mission"]["items"]
        .as_array()
        .unwrap()
        .iter()
        .map(|it| {
            let p: Vec<f64> = it["params"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap_or(f64::NAN)).collect();
            (it["command"].as_u64().unwrap() as u16, [p[0], p[1], p[2], p[3], p[4], p[5], p[6]])
        })
        .collect()
}

/// The WPL text's mission items (home, line 0, left out).
fn items_of_wpl(text: &str) -> Vec<Item> {
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some(wpl::WPL_HEADER));
    lines
        .skip(1)
        .map(|l| {
            let f: Vec<&str> = l.split('\t').collect();
            assert_eq!(f.len(), wpl::WPL_FIELDS, "{l}");
            let n = |i: usize| f[i].parse::<f64>().unwrap();
            (f[3].parse().unwrap(), [n(4), n(5), n(6), n(7), n(8), n(9), n(10)])
        })
        .collect()
}

/// A leg of a mission as flown: from `a` to `b` (local metres), at `speed`, the nozzles on or
/// off, with the pump PWM in force (servo sprayer), and whether a speed or pump command was
/// given at `a`.
#[derive(Debug, Clone, Copy)]
struct Leg {
    a: Coord<f64>,
    b: Coord<f64>,
    speed: f64,
    spray: bool,
    pwm: Option<f64>,
    changed: bool,
}

/// Flies `items`: the legs between consecutive waypoints, each with the state the DO items after
/// its first waypoint left.
fn fly(items: &[Item], servo_channel: Option<u16>, pwm_off: f64) -> Vec<Leg> {
    let frame = LocalFrame::Geodetic { origin: ORIGIN };
    let (mut speed, mut spray, mut pwm) = (f64::NAN, false, None);
    let mut at: Option<Coord<f64>> = None;
    let mut changed = false;
    let mut legs: Vec<Leg> = Vec::new();
    for &(cmd, p) in items {
        match cmd {
            CMD_WAYPOINT => {
                let here = frame.to_local(Coord { x: p[5], y: p[4] });
                if let Some(a) = at {
                    legs.push(Leg { a, b: here, speed, spray, pwm, changed });
                }
                at = Some(here);
                changed = false;
            }
            CMD_CHANGE_SPEED => {
                speed = p[1];
                changed = true;
            }
            CMD_SPRAYER => spray = p[0] != 0.0,
            CMD_SET_SERVO if Some(p[0] as u16) == servo_channel => {
                spray = p[1] != pwm_off;
                pwm = spray.then_some(p[1]);
                changed = true;
            }
            // PX4's generic actuator: the one param of 1 to 6 that is set (−1 off), the pump's
            // command in `pwm`.
            CMD_SET_ACTUATOR => {
                let set: Vec<f64> = p[..6].iter().copied().filter(|v| !v.is_nan()).collect();
                assert_eq!(set.len(), 1, "one actuator set, the others NaN: {p:?}");
                spray = set[0] > -1.0;
                pwm = spray.then_some(set[0]);
                changed = true;
            }
            _ => {}
        }
    }
    legs
}

/// Every spray piece of `p` (its middle) lies on a spray leg of `legs`, and that leg's `value`
/// is `expected(rate)`; returns how many pieces were checked.
fn pieces_match(p: &Plan, legs: &[Leg], value: impl Fn(&Leg) -> f64, expected: impl Fn(f64) -> f64) -> usize {
    let mut n = 0;
    for s in p.segments.iter().filter(|s| s.kind == SegmentKind::Spray) {
        let rate = s.rate_l_ha.unwrap();
        for w in s.points.windows(2) {
            let mid = Coord { x: 0.5 * (w[0].x + w[1].x), y: 0.5 * (w[0].y + w[1].y) };
            if agri_core::stages::geom::dist(w[0], w[1]) < 0.5 {
                continue;
            }
            let leg = legs
                .iter()
                .find(|l| seg_dist(mid, l.a, l.b) < POS_TOL_M)
                .unwrap_or_else(|| panic!("no mission leg through the piece at {mid:?}"));
            assert!(leg.spray, "the leg through the piece at {mid:?} does not spray");
            let (got, want) = (value(leg), expected(rate));
            assert!((got - want).abs() <= 1e-3 * want.max(1.0), "piece at {mid:?} ({rate} L/ha): {got} vs {want}");
            n += 1;
        }
    }
    n
}

fn seg_dist(p: Coord<f64>, a: Coord<f64>, b: Coord<f64>) -> f64 {
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let l2 = dx * dx + dy * dy;
    let t = if l2 > 0.0 { (((p.x - a.x) * dx + (p.y - a.y) * dy) / l2).clamp(0.0, 1.0) } else { 0.0 };
    (p.x - a.x - t * dx).hypot(p.y - a.y - t * dy)
}

/// Every rate change commanded within a spray run lies at a zone boundary (x = 40 or 80), or the
/// look-ahead before it when the rate increases: flying east the increase is at 40 (20 → 40),
/// flying west at 80 (10 → 40). Returns the number of changes checked.
fn changes_at_boundaries(legs: &[Leg], lead: f64) -> usize {
    let mut n = 0;
    for w in legs.windows(2) {
        let (prev, l) = (w[0], w[1]);
        if !(prev.spray && l.spray && l.changed) {
            continue;
        }
        let x = l.a.x;
        let east = l.b.x > l.a.x;
        let ok = if east { [40.0 - lead, 80.0] } else { [80.0 + lead, 40.0] };
        assert!(
            ok.iter().any(|c| (x - c).abs() <= POS_TOL_M),
            "a change at x = {x} flying {} is at no boundary (lead {lead}): {ok:?}",
            if east { "east" } else { "west" }
        );
        n += 1;
    }
    n
}

/// The legs of a mission file's text as the checker (`check --mission`) reads them back, with
/// their nozzle state, in local metres.
fn checker_legs(text: &str, name: &str) -> Vec<Leg> {
    let frame = LocalFrame::Geodetic { origin: ORIGIN };
    let m = agri_core::check::mission_in::read_mission(text, name).unwrap();
    m.legs
        .iter()
        .map(|l| Leg {
            a: frame.to_local(Coord { x: l.from[0], y: l.from[1] }),
            b: frame.to_local(Coord { x: l.to[0], y: l.to[1] }),
            speed: 0.0,
            spray: l.spray,
            pwm: None,
            changed: false,
        })
        .collect()
}

fn missions_text(p: &Plan, opts: &MissionOptions) -> Vec<(String, String)> {
    let pg = read::plan_geo_from_plan(p, &LocalFrame::Local, Some(ORIGIN)).unwrap();
    build_missions(&pg, opts)
        .unwrap()
        .iter()
        .map(|m| (qgc::to_qgc_plan(m, &Default::default(), 3, 2), wpl::to_wpl(m)))
        .collect()
}

#[test]
fn speed_control_missions_fly_each_piece_at_the_speed_of_its_rate() {
    let (field, cfg) = three_zone_config(RateControl::Speed, 4.0);
    let p = plan(&field, &cfg).unwrap();
    let flow = fixed_flow_l_min(&cfg).unwrap();
    // The least flow that reaches 40 L/ha at 2 m/s: 40 × 5 m × 2 m/s.
    assert!((flow - flow_l_min(40.0, 5.0, 2.0)).abs() < 1e-12, "{flow}");
    // 10 L/ha would need 8 m/s: flown at 5 and over-dosed, with a warning naming the zone.
    assert!(
        p.summary.warnings.iter().any(|w| w.contains("zone 2 (\"z2\")") && w.contains("over-dosed")),
        "{:?}",
        p.summary.warnings
    );
    let lead = effective_lead_m(&cfg);
    // At least the braking from the fastest piece (10 L/ha, 5 m/s) to the slowest (40 L/ha,
    // 2 m/s) at 2 m/s²: (25 − 4) / 4 = 5.25 m, more than the 4 m given.
    assert!((lead - 5.25).abs() < 1e-12, "{lead}");
    let speed_of = |r: f64| (flow / (r * 1e-4 * 5.0 * 60.0)).clamp(cfg.min_speed_mps, cfg.speed_mps);
    for (qgc_text, wpl_text) in missions_text(&p, &MissionOptions::default()) {
        for items in [items_of_qgc(&qgc_text), items_of_wpl(&wpl_text)] {
            let legs = fly(&items, None, 0.0);
            let n = pieces_match(&p, &legs, |l| l.speed, speed_of);
            assert!(n > 40, "{n} pieces checked");
            // speed × rate × width = flow, within the speeds; the rate too low for 5 m/s above it.
            for l in legs.iter().filter(|l| l.spray) {
                let r = rate_at_x(0.5 * (l.a.x + l.b.x));
                assert!((cfg.min_speed_mps - 1e-9..=cfg.speed_mps + 1e-9).contains(&l.speed), "{l:?}");
                let applied = flow / (1e-4 * 5.0 * 60.0 * l.speed);
                assert!(applied >= r - 1e-6 || lead > 0.0, "{l:?}: {applied} L/ha of {r}");
            }
            assert!(changes_at_boundaries(&legs, lead) > 10);
        }
    }
}

#[test]
fn pump_control_missions_set_the_pump_pwm_of_each_piece() {
    let (field, cfg) = three_zone_config(RateControl::Pump, 3.0);
    let p = plan(&field, &cfg).unwrap();
    assert!(p.summary.warnings.is_empty(), "{:?}", p.summary.warnings);
    let servo = SprayerControl::servo(9, 1900, 1100).unwrap();
    let opts = MissionOptions { sprayer: servo, ..MissionOptions::default() };
    let pwm_of = |r: f64| f64::from(pump_pwm(flow_l_min(r, 5.0, 5.0) / 8.0, 1900, 1100));
    // 40 L/ha over 5 m at 5 m/s is 6 L/min of the pump's 8: 1100 + 0.75 × 800.
    assert_eq!(pwm_of(40.0), 1700.0);
    for (qgc_text, wpl_text) in missions_text(&p, &opts) {
        for items in [items_of_qgc(&qgc_text), items_of_wpl(&wpl_text)] {
            let legs = fly(&items, Some(9), 1100.0);
            let n = pieces_match(&p, &legs, |l| l.pwm.unwrap_or(f64::NAN), pwm_of);
            assert!(n > 40, "{n} pieces checked");
            // One speed throughout the spray legs: the spray speed.
            assert!(legs.iter().filter(|l| l.spray).all(|l| l.speed == 5.0));
            assert!(changes_at_boundaries(&legs, 3.0) > 10);
        }
    }
    // The sprayer library (DO_SPRAYER) cannot take a pump command: refused, naming --sprayer.
    let pg = read::plan_geo_from_plan(&p, &LocalFrame::Local, Some(ORIGIN)).unwrap();
    let e = build_missions(&pg, &MissionOptions::default()).unwrap_err().to_string();
    assert!(e.contains("--sprayer") && e.contains("servo"), "{e}");
}

/// PX4 takes the pump in a mission as `MAV_CMD_DO_SET_ACTUATOR` (its "Peripheral via Actuator
/// Set" outputs; DO_SET_SERVO items are not run by its missions): each piece's actuator value is
/// −1 + 2 × its share of the pump's flow, the other five actuators NaN (unchanged) in the
/// `.plan` (null) and in WPL (`NaN`); the checker reads the spray runs back; ArduPilot refuses it.
#[test]
fn pump_control_missions_for_px4_set_the_actuator_of_each_piece() {
    let (field, cfg) = three_zone_config(RateControl::Pump, 3.0);
    let p = plan(&field, &cfg).unwrap();
    let actuator = SprayerControl::actuator(2).unwrap();
    let opts = MissionOptions { sprayer: actuator, autopilot: Autopilot::Px4, ..MissionOptions::default() };
    let value_of = |r: f64| pump_actuator(flow_l_min(r, 5.0, 5.0) / 8.0);
    // 40 L/ha over 5 m at 5 m/s is 6 L/min of the pump's 8: −1 + 2 × 0.75.
    assert_eq!(value_of(40.0), 0.5);
    for (qgc_text, wpl_text) in missions_text(&p, &opts) {
        assert!(qgc_text.contains("null") && wpl_text.contains("\tNaN\t"));
        for items in [items_of_qgc(&qgc_text), items_of_wpl(&wpl_text)] {
            assert!(items.iter().filter(|(c, _)| *c == CMD_SET_ACTUATOR).all(|(_, p)| p[1].is_finite() && p[6] == 0.0));
            assert!(!items.iter().any(|(c, _)| *c == CMD_SET_SERVO || *c == CMD_SPRAYER));
            let legs = fly(&items, None, 0.0);
            let n = pieces_match(&p, &legs, |l| l.pwm.unwrap_or(f64::NAN), value_of);
            assert!(n > 40, "{n} pieces checked");
            assert!(changes_at_boundaries(&legs, 3.0) > 10);
        }
        for (text, name) in [(qgc_text, "m.plan"), (wpl_text, "m.waypoints")] {
            let legs = checker_legs(&text, name);
            assert!(pieces_match(&p, &legs, |_| 1.0, |_| 1.0) > 40, "{name}");
            assert!(legs.iter().any(|l| !l.spray), "{name}: transits read as nozzles off");
        }
    }
    let pg = read::plan_geo_from_plan(&p, &LocalFrame::Local, Some(ORIGIN)).unwrap();
    let ardupilot = MissionOptions { autopilot: Autopilot::ArduPilot, ..opts };
    let e = build_missions(&pg, &ardupilot).unwrap_err().to_string();
    assert!(e.contains("DO_SET_ACTUATOR") && e.contains("ArduPilot"), "{e}");
}

#[test]
fn rates_out_of_reach_are_refused_naming_the_zone() {
    // Pump: 40 L/ha needs 6 L/min at 5 m/s, more than a 5 L/min pump.
    let (field, mut cfg) = three_zone_config(RateControl::Pump, 0.0);
    cfg.pump_max_l_min = Some(5.0);
    let e = plan(&field, &cfg).unwrap_err().to_string();
    assert!(e.contains("zone 1 (\"z1\")") && e.contains("under-dosed"), "{e}");
    // Speed: a 1 L/min flow reaches 20 L/ha only at 1.67 m/s, below --min-speed 2.
    let (field, mut cfg) = three_zone_config(RateControl::Speed, 0.0);
    cfg.flow_l_min = Some(1.0);
    let e = plan(&field, &cfg).unwrap_err().to_string();
    assert!(e.contains("zone 0 (\"z0\")") && e.contains("--min-speed") && e.contains("1.200 L/min"), "{e}");
    // Without a prescription the rate options are mistakes.
    let mut c = PlanConfig::new(5.0);
    c.rate_control = RateControl::Speed;
    assert!(plan(&field, &c).unwrap_err().to_string().contains("rate-control"));
    let mut c = PlanConfig::new(5.0);
    c.rate_lead_m = 2.0;
    assert!(plan(&field, &c).unwrap_err().to_string().contains("rate-lead-m"));
}

#[test]
fn the_item_budget_holds_with_the_pump_commands() {
    let (field, cfg) = three_zone_config(RateControl::Pump, 3.0);
    let servo = SprayerControl::servo(9, 1900, 1100).unwrap();
    let full = {
        let p = plan(&field, &cfg).unwrap();
        let pg = read::plan_geo_from_plan(&p, &LocalFrame::Local, Some(ORIGIN)).unwrap();
        let opts = MissionOptions {
            sprayer: servo,
            max_items: agri_core::mission::autopilot::MAVLINK_MAX_ITEMS,
            ..Default::default()
        };
        build_missions(&pg, &opts).unwrap()[0].items.len()
    };
    let budget = full / 3;
    let opts = MissionOptions { sprayer: servo, max_items: budget, ..MissionOptions::default() };
    let p =
        agri_core::mission::budget::plan_within_items(&field, &cfg, &opts, &LocalFrame::Local, Some(ORIGIN)).unwrap();
    let pg = read::plan_geo_from_plan(&p, &LocalFrame::Local, Some(ORIGIN)).unwrap();
    let ms = build_missions(&pg, &opts).unwrap();
    assert!(ms.len() >= 3, "{} missions for {full} items at a budget of {budget}", ms.len());
    for m in &ms {
        assert!(m.items.len() <= budget, "{} items", m.items.len());
    }
    // The cut missions still set the pump of every piece.
    let pwm_of = |r: f64| f64::from(pump_pwm(flow_l_min(r, 5.0, 5.0) / 8.0, 1900, 1100));
    let legs: Vec<Leg> = ms
        .iter()
        .flat_map(|m| fly(&items_of_qgc(&qgc::to_qgc_plan(m, &Default::default(), 3, 2)), Some(9), 1100.0))
        .collect();
    assert!(pieces_match(&p, &legs, |l| l.pwm.unwrap_or(f64::NAN), pwm_of) > 40);
}

#[test]
fn without_rate_control_the_plan_has_no_speed_or_pump_changes() {
    let (field, cfg) = three_zone_config(RateControl::None, 0.0);
    let p = plan(&field, &cfg).unwrap();
    assert!(p.waypoints.iter().all(|w| w.pump.is_none() && (w.speed_mps == 5.0 || !w.spray)));
    let gj = agri_core::io::plan_geojson::plan_to_geojson(&p, &LocalFrame::Local).to_string();
    assert!(!gj.contains("\"pump\""));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, ..ProptestConfig::default() })]

    /// Random strip prescriptions under rate control by speed: every spray leg's speed × rate ×
    /// width is the fixed flow (within round-off), or the leg flies at --speed and the rate it
    /// gets is above its own; every speed is within --min-speed and --speed.
    #[test]
    fn speed_times_rate_times_width_is_the_flow(
        cuts in proptest::collection::vec(10.0f64..110.0, 1..4),
        rates in proptest::collection::vec(5.0f64..80.0, 4),
        min_speed in 1.0f64..3.0,
        speed in 4.0f64..8.0,
        lead in 0.0f64..5.0,
    ) {
        let mut cuts = cuts;
        cuts.sort_by(f64::total_cmp);
        cuts.dedup_by(|b, a| *b - *a < 5.0);
        let mut edges = vec![-10.0];
        edges.extend(&cuts);
        edges.push(130.0);
        let field = rect_field(120.0, 60.0);
        let rx = parse_prescription_geojson(&strips(&edges, &rates, 60.0), &LocalFrame::Local).unwrap();
        let mut cfg = PlanConfig::new(5.0);
        cfg.prescription = Some(Arc::new(rx));
        cfg.rate_control = RateControl::Speed;
        (cfg.min_speed_mps, cfg.speed_mps, cfg.rate_lead_m) = (min_speed, speed, lead);
        let p = plan(&field, &cfg).unwrap();
        let flow = fixed_flow_l_min(&cfg).unwrap();
        // The waypoints are the legs of the segments, in order.
        let legs: Vec<_> = p.segments.iter().flat_map(|s| s.points.windows(2).filter(|w| w[0] != w[1]).map(move |_| s)).collect();
        prop_assert_eq!(legs.len() + 1, p.waypoints.len());
        for (s, w) in legs.iter().zip(&p.waypoints) {
            if s.kind != SegmentKind::Spray {
                continue;
            }
            let r = s.rate_l_ha.unwrap();
            let v = w.speed_mps;
            prop_assert!(v >= min_speed - 1e-9 && v <= speed + 1e-9, "{} m/s", v);
            let f = flow_l_min(r, 5.0, v);
            if v < speed - 1e-9 {
                prop_assert!((f - flow).abs() <= 1e-9 * flow, "{} L/ha at {} m/s: {} L/min of {}", r, v, f, flow);
            } else {
                prop_assert!(f <= flow * (1.0 + 1e-9), "{} L/ha at {} m/s: {} L/min of {}", r, v, f, flow);
            }
        }
    }
}

/// The checker reads a pump mission's spray runs back: a servo channel set to more than two PWMs
/// is a pump, off at its lowest PWM and on at every higher one, so a piece at a low rate (PWM
/// 1220, below the on/off switch's 1500) still sprays in `check --mission`.
#[test]
fn the_checker_reads_pump_missions_spray_runs() {
    let (field, cfg) = three_zone_config(RateControl::Pump, 0.0);
    let p = plan(&field, &cfg).unwrap();
    let opts = MissionOptions { sprayer: SprayerControl::servo(9, 1900, 1100).unwrap(), ..MissionOptions::default() };
    for (qgc_text, wpl_text) in missions_text(&p, &opts) {
        for (text, name) in [(qgc_text, "m.plan"), (wpl_text, "m.waypoints")] {
            let legs = checker_legs(&text, name);
            // Every piece (10 L/ha at PWM 1220 among them) on a leg the checker reads as spraying.
            assert!(pieces_match(&p, &legs, |_| 1.0, |_| 1.0) > 40, "{name}");
            assert!(p.segments.iter().any(|s| s.rate_l_ha == Some(10.0)));
        }
    }
}
