//! The time budget and the cancel flag ([`agri_core::control`]) on the largest public fields: the
//! planner's checkpoints are never more than [`MAX_LATENCY_MS`] of CPU time apart, so a cancel
//! set from another thread stops the plan within that wherever it falls (the plan is also
//! cancelled at [`CANCEL_POINTS`] times spread over its length, and the wall-clock time from the
//! flag to the plan's return is measured), a time budget stops it naming the stage, progress
//! reaches the callback stage by stage, and a plan under a control that never stops it is the
//! plan without one, byte for byte.
//!
//! The latency figure in docs/onboard.md is measured by
//! `cargo test --release -p agri-tests --test cancel -- --nocapture --test-threads 1`.

use agri_core::control::{Cancel, Control, Stop};
use agri_core::field::{parse_field_geojson, FieldInput, ParseOptions};
use agri_core::io::plan_geojson::plan_to_geojson;
use agri_core::{plan, plan_with, AgriError, PlanConfig};
use agri_testkit::fields_dir;
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

/// The fields: the largest by area, the one with the most vertices, the one with the most holes.
const FIELDS: &[&str] = &[
    "isoxml_net_edgecase_novosibirsk_662ha_ru",
    "isoxml_net_plugfest_nafta_117ha_834v_us",
    "fiboa_bg_maxholes_195p2ha",
];

/// The bound on the time from the flag to the plan's return, ms, in an optimised build.
/// A debug build (opt-level 1, debug assertions) runs the stages between two checkpoints several
/// times slower, and the test machine is shared: the bound is then [`DEBUG_SLOWDOWN`] times it.
const MAX_LATENCY_MS: f64 = 10.0;
/// See [`MAX_LATENCY_MS`].
const DEBUG_SLOWDOWN: f64 = 10.0;

/// Cancels per field, spread evenly over the plan's length (fewer in a debug build, where each
/// plan takes seconds).
const CANCEL_POINTS: usize = if cfg!(debug_assertions) { 6 } else { 24 };

fn field(name: &str) -> FieldInput {
    let text = std::fs::read_to_string(fields_dir().join(format!("{name}.geojson"))).unwrap();
    parse_field_geojson(&text, &ParseOptions::default()).unwrap()
}

/// Plans `input` with a cancel set from another thread after `after`; the time from the flag to
/// the return, and the result.
fn cancel_after(input: &FieldInput, after: Duration) -> (Option<Duration>, Result<agri_core::Plan, AgriError>) {
    let cancel = Cancel::new();
    let set_at: Arc<Mutex<Option<Instant>>> = Arc::new(Mutex::new(None));
    let (c2, s2) = (cancel.clone(), set_at.clone());
    let t = std::thread::spawn(move || {
        std::thread::sleep(after);
        *s2.lock().unwrap() = Some(Instant::now());
        c2.cancel();
    });
    let r = plan_with(&input.field, &PlanConfig::default(), &Control::new().with_cancel(cancel));
    let returned = Instant::now();
    t.join().unwrap();
    let set = *set_at.lock().unwrap();
    (set.map(|s| returned.saturating_duration_since(s)), r)
}

/// The wall-clock time from the flag to the return also holds the machine's scheduling: the
/// canceller's wake-up and the planning thread's, on a machine shared with other builds. The
/// checkpoints' own spacing, in CPU time, is held to the bound itself below
/// (`the_checkpoints_are_never_more_than_the_bound_apart`); the wall clock to this many times it.
const WALL_SLACK: f64 = 5.0;

#[test]
fn a_cancel_from_another_thread_stops_the_largest_fields_within_the_bound() {
    let bound_ms = WALL_SLACK * if cfg!(debug_assertions) { MAX_LATENCY_MS * DEBUG_SLOWDOWN } else { MAX_LATENCY_MS };
    let mut worst = (0.0f64, String::new());
    let mut by_stage: std::collections::BTreeMap<&'static str, f64> = std::collections::BTreeMap::new();
    for name in FIELDS {
        let input = field(name);
        let t0 = Instant::now();
        plan(&input.field, &PlanConfig::default()).unwrap();
        let full = t0.elapsed();
        let mut stopped = 0;
        for k in 0..CANCEL_POINTS {
            let after = full.mul_f64(k as f64 / CANCEL_POINTS as f64);
            let (latency, r) = cancel_after(&input, after);
            match r {
                Err(AgriError::Stopped(Stop::Cancelled { stage })) => {
                    stopped += 1;
                    let ms = latency.map_or(0.0, |d| d.as_secs_f64() * 1e3);
                    let e = by_stage.entry(stage).or_insert(0.0);
                    *e = e.max(ms);
                    if ms > worst.0 {
                        worst =
                            (ms, format!("{name}, cancelled at {:.1} ms in stage {stage}", after.as_secs_f64() * 1e3));
                    }
                }
                // The plan may finish first when the flag comes near its end (the machine is shared).
                Ok(_) => {}
                Err(e) => panic!("{name}: cancelled after {after:?}: {e}"),
            }
        }
        println!("{name}: plan {:.1} ms, {stopped} of {CANCEL_POINTS} cancels stopped it", full.as_secs_f64() * 1e3);
        assert!(stopped >= CANCEL_POINTS / 2, "{name}: only {stopped} of {CANCEL_POINTS} cancels stopped the plan");
    }
    println!("longest time from the flag to the return by stage, ms: {by_stage:?}");
    println!("longest time from the flag to the return: {:.2} ms ({})", worst.0, worst.1);
    assert!(worst.0 <= bound_ms, "a cancel took {:.2} ms, more than {bound_ms} ms: {}", worst.0, worst.1);
}

/// This thread's CPU time, s: the spacing of the checkpoints without the time the shared machine
/// gives other processes.
fn thread_cpu_s() -> f64 {
    let mut ts = libc::timespec { tv_sec: 0, tv_nsec: 0 };
    // SAFETY: clock_gettime writes the timespec it is given.
    unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut ts) };
    ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
}

/// The longest CPU time between two checkpoints of a plan of each field (the cancel test calls
/// the control's test at every checkpoint and records when): what bounds the time a cancel
/// takes, apart from the machine's scheduling. With the stage that ended the longest gap.
#[test]
fn the_checkpoints_are_never_more_than_the_bound_apart() {
    let bound_ms = if cfg!(debug_assertions) { MAX_LATENCY_MS * DEBUG_SLOWDOWN } else { MAX_LATENCY_MS };
    for name in FIELDS {
        let input = field(name);
        let gaps: Arc<Mutex<(f64, f64, String, usize)>> = Arc::new(Mutex::new((thread_cpu_s(), 0.0, String::new(), 0)));
        let g2 = gaps.clone();
        let ctl = Control::new().with_cancel_if(move |stage| {
            let now = thread_cpu_s();
            let mut g = g2.lock().unwrap();
            let gap = now - g.0;
            if gap > g.1 {
                g.1 = gap;
                g.2 = stage.to_string();
            }
            g.0 = now;
            g.3 += 1;
            false
        });
        plan_with(&input.field, &PlanConfig::default(), &ctl).unwrap();
        let (_, worst, stage, n) = gaps.lock().unwrap().clone();
        println!("{name}: {n} checkpoints, at most {:.2} ms of CPU apart (ending at stage {stage})", worst * 1e3);
        assert!(worst * 1e3 <= bound_ms, "{name}: checkpoints {:.2} ms apart before stage {stage}", worst * 1e3);
    }
}

#[test]
fn a_time_budget_stops_the_plan_naming_the_budget_and_the_stage() {
    let input = field(FIELDS[0]);
    let cfg = PlanConfig::default().with_time_budget(0.002);
    let t0 = Instant::now();
    let e = plan(&input.field, &cfg).unwrap_err();
    let took = t0.elapsed();
    let msg = e.to_string();
    assert!(msg.starts_with("time budget of 0.002 s exceeded at stage "), "{msg}");
    assert_eq!(e.kind().exit_code(), 3);
    let bound = if cfg!(debug_assertions) { MAX_LATENCY_MS * DEBUG_SLOWDOWN } else { MAX_LATENCY_MS };
    assert!(took.as_secs_f64() * 1e3 <= 2.0 + bound, "stopped after {took:?}");
    // A budget the plan fits in changes nothing.
    let roomy = plan(&input.field, &PlanConfig::default().with_time_budget(3600.0)).unwrap();
    let free = plan(&input.field, &PlanConfig::default()).unwrap();
    assert_eq!(plan_to_geojson(&roomy, &input.frame).to_string(), plan_to_geojson(&free, &input.frame).to_string());
}

#[test]
fn progress_reaches_the_callback_stage_by_stage_and_changes_no_byte_of_the_plan() {
    for name in FIELDS {
        let input = field(name);
        let seen: Arc<Mutex<Vec<(String, f64)>>> = Arc::new(Mutex::new(Vec::new()));
        let s2 = seen.clone();
        let never = Cancel::new();
        let ctl = Control::new().with_cancel(never).with_progress(move |s, f| s2.lock().unwrap().push((s.into(), f)));
        let with = plan_with(&input.field, &PlanConfig::default(), &ctl).unwrap();
        let without = plan(&input.field, &PlanConfig::default()).unwrap();
        assert_eq!(
            plan_to_geojson(&with, &input.frame).to_string(),
            plan_to_geojson(&without, &input.frame).to_string(),
            "{name}: the control changed the plan"
        );
        let seen = seen.lock().unwrap();
        assert!(seen.iter().all(|(_, f)| (0.0..=1.0).contains(f)), "{name}: {seen:?}");
        let stages: Vec<&str> = seen.iter().map(|(s, _)| s.as_str()).collect();
        for want in ["validate", "regions", "parts", "route", "sorties", "check"] {
            assert!(stages.contains(&want), "{name}: no progress for stage {want}: {stages:?}");
        }
        assert_eq!(seen.last().map(|(s, f)| (s.as_str(), *f)), Some(("check", 1.0)), "{name}");
    }
}
