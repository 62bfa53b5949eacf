//! Sorties: each aircraft's mission cut where the tank or the battery runs out, with a flight
//! back to the refill point, the refill on the ground, and a flight out to where spraying resumes.
//!
//! # What is cut
//!
//! Each aircraft's path is taken in flight order from the start of its first spray line to the
//! end of its last one: the *work* (the flights from home and back home are dropped). A sortie
//! flies from the refill point to a resume point on the work, follows the work to a cut point,
//! and flies back. A cut falls
//!
//! * **in a spray line**: the sortie ends there with the nozzles on, and the next one resumes at
//!   the same point, in the same direction, nozzles on. The two pieces of the line abut (flat
//!   strip ends on the same point), so nothing is missed and nothing is sprayed twice: the union
//!   of the sorties' spray lines is the uncut plan's, some lines split in two. Such cuts keep
//!   [`CUT_CLEAR_M`] off the line's vertices;
//! * or **between two spray lines**: the sortie ends where one spray line ends and the next one
//!   starts where the next spray line starts; the turn or transit between them is not flown.
//!
//! The order of the work is kept: the cut only chooses where sorties end and resume.
//!
//! # Limits
//!
//! A sortie's volume is its spray length × width × rate and must fit the tank. Its flight time
//! with the plan's time model ([`crate::path::timing`]: every leg at its kind's speed, the
//! flights out and back at the transit speed, a stop wherever the heading turns by more than
//! [`STOP_TURN_DEG`], from take-off to landing) must fit endurance × (1 − reserve). The flights
//! out and back are the shortest paths in the free space of the field part they lead to
//! ([`FreeSpace::shortest_path`]: inside the field, the clearance kept from every obstacle; a
//! refill point outside the field is joined to the field's nearest point by a straight line).
//!
//! # What is optimised
//!
//! Each aircraft's mission time: the sum of its sorties' flight times plus the refill time on
//! the ground between two sorties. With the work fixed, that is the time of the flights out and
//! back, the stops at the cuts, the turns and transits skipped at cuts between spray lines, and
//! `refill_s` × (sorties − 1). The candidate cuts are every gap between two spray lines and, from
//! every sortie start, the furthest point the limits allow (where the tank or the battery runs
//! out, found exactly: the cut may fall anywhere in a line). A dynamic programme over the number
//! of sorties chooses among them; after each sortie it keeps the states that are Pareto-best in
//! (work done, time so far + the flight out to the resume point), at most [`BEAM`] of them. So a
//! cut at the end of a row near the refill point, with the tank nearly empty, wins over flying
//! on until the tank is dry and back from the far end, whenever that saves time overall.
//! [`Strategy::Greedy`] always flies on until a limit is reached (the baseline).
//!
//! Waypoint times run on across sorties: a sortie takes off `refill_s` after the previous one
//! landed, so the plan's estimated time includes the refills.

use crate::error::{AgriError, Result};
use crate::field::Field;
use crate::geom::{dist, SAME_POINT_M};
use crate::path::timing::{waypoints, Speeds, STOP_TURN_DEG};
use crate::path::{Plan, Segment, SegmentKind, SortieSummary, Waypoint};
use crate::plan::PlanConfig;
use crate::route::transit::FreeSpace;
use geo::{Coord, MultiPolygon};
use std::collections::BTreeMap;
use std::rc::Rc;

/// A cut inside a spray line keeps this far from the line's vertices, m: the pieces then have no
/// leg shorter than 1 cm (whose heading, computed from nearly equal points, could flip the time
/// model's stop decision), and no cut falls on a bend, where splitting the line would drop the
/// round join of its strip. From a bend of angle θ it keeps (w/2)·tan(θ/2) more: that far the
/// strips of the two legs overlap on the inner side, which the checker counts once inside one
/// line but as overlap between two.
pub const CUT_CLEAR_M: f64 = 0.01;

/// Most states the optimiser keeps after each sortie. 12 keeps the Pareto front of the public
/// fields whole in most layers; more did not shorten any of their missions measurably.
pub const BEAM: usize = 12;

/// Most sorties per aircraft: a 20 L tank at 20 L/ha would cover 20,000 ha; more means limits
/// so tight that the aircraft barely sprays between refills.
pub const MAX_SORTIES: usize = 20_000;

/// Slack kept below the flight-time limit, s: absorbs the round-off between the cut's sum of
/// times and the time model's, which adds the same terms in another order.
const TIME_EPS_S: f64 = 1e-6;

/// Relative slack of the volume check: the cut point is found from the spray length, the
/// volume measured from the pieces' lengths, which differ by round-off.
const VOLUME_REL_EPS: f64 = 1e-9;

/// Least step of the search back from a point the flight time does not allow, s of work.
const MIN_BACKOFF_S: f64 = 1e-3;

/// Most steps of that search before it gives up on a cut inside the line there.
const MAX_BACKOFF_STEPS: usize = 40;

/// How far along its line, either side, a cut in a polyline spray line is checked for strips
/// that overlap across it, in spray widths: the inner side of a bend or of an arc of radius
/// w/2 (the headland's arcs around reflex corners) reaches no farther.
const LOCAL_WIDTHS: f64 = 4.0;

/// Overlap area between the two pieces of a cut line below which the cut counts as clean, m²:
/// 1 cm², far below what a nozzle resolves, far above the boolean operations' round-off.
const OVERLAP_EPS_M2: f64 = 1e-4;

/// Chord angle of the round joins of the strips in that check, radians (the checker's).
const JOIN_ANGLE_RAD: f64 = std::f64::consts::PI / 32.0;

/// Steps of the bisection for the furthest point of a leg within the time bound.
const BISECTION_STEPS: usize = 60;

/// A route to a point is reused for another point at most this far away, m
/// ([`RefillSpace::repath`]): it is then at most 40 m (5 s at 8 m/s) longer than the shortest
/// path, and only near the rare points where two ways around an obstacle are equally long.
/// Points this close are what the cut asks about most (the steps back from a limit, the
/// neighbouring row ends), and a shortest-path query in a field with a hundred holes costs
/// milliseconds.
pub const REPATH_NEAR_M: f64 = 20.0;

/// How the cut points are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Strategy {
    /// The fewest sorties the optimiser finds, and among cuts with that many the shortest
    /// mission time (see the module documentation).
    #[default]
    Optimised,
    /// The shortest mission time, whatever the number of sorties (it may take more sorties,
    /// each with short flights out and back).
    Fastest,
    /// Every sortie flies on until the tank or the battery allows no more.
    Greedy,
}

/// The vehicle's limits per sortie.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Most volume per sortie, litres (infinite: no tank limit).
    pub tank_l: f64,
    /// Volume sprayed per metre of spray line, litres: width × rate.
    pub l_per_m: f64,
    /// Most flight time per sortie, s: endurance × (1 − reserve) (infinite: no battery limit).
    pub flight_s: f64,
    /// Time on the ground between two sorties, s.
    pub refill_s: f64,
}

impl Limits {
    /// The limits of `cfg`; `None` when it sets neither a tank nor an endurance (no cut).
    pub fn from_config(cfg: &PlanConfig) -> Option<Limits> {
        if cfg.tank_l.is_none() && cfg.endurance_min.is_none() {
            return None;
        }
        Some(Limits {
            tank_l: cfg.tank_l.unwrap_or(f64::INFINITY),
            l_per_m: cfg.width_m * cfg.rate_l_ha / 1e4,
            flight_s: cfg.endurance_min.map_or(f64::INFINITY, |m| m * 60.0 * (1.0 - cfg.reserve)),
            refill_s: cfg.refill_s,
        })
    }
}

/// The field's free space, part by part, for the flights between the refill point and the work.
pub struct RefillSpace {
    parts: Vec<FreeSpace>,
}

impl RefillSpace {
    /// The free space of every part of `field` as the planner builds it (field part minus the
    /// obstacles grown by the clearance), in local metres.
    pub fn new(field: &Field, cfg: &PlanConfig) -> Result<RefillSpace> {
        let mut parts = Vec::new();
        for part in &field.boundary.0 {
            let sub = Field {
                boundary: MultiPolygon::new(vec![part.clone()]),
                obstacles: field.obstacles.clone(),
                no_spray: field.no_spray.clone(),
            };
            match crate::region::build(&sub, cfg.width_m, cfg.clearance_m) {
                Ok(r) => parts.push(FreeSpace::new(&r.outer, &r.keep_out)?),
                // A part with nothing to plan has no work to fly to either.
                Err(AgriError::Planning(_)) => {}
                Err(e) => return Err(e),
            }
        }
        Ok(RefillSpace { parts })
    }

    /// The flight from `from` to `to`: the shortest path in the free space of the part that
    /// holds `to` (of any part, the shortest, when none holds it); a straight line when no part
    /// gives one.
    pub fn path(&self, from: Coord<f64>, to: Coord<f64>) -> Vec<Coord<f64>> {
        if dist(from, to) == 0.0 {
            return vec![from, to];
        }
        let holding: Vec<&FreeSpace> = self.parts.iter().filter(|f| f.contains(to)).collect();
        let pool: Vec<&FreeSpace> = if holding.is_empty() { self.parts.iter().collect() } else { holding };
        let mut best: Option<(f64, Vec<Coord<f64>>)> = None;
        for f in pool {
            if let Some(p) = f.shortest_path(from, to) {
                let l = crate::geom::polyline_length(&p);
                if best.as_ref().is_none_or(|(bl, _)| l < *bl) {
                    best = Some((l, p));
                }
            }
        }
        best.map(|(_, p)| p).unwrap_or_else(|| vec![from, to])
    }

    /// `near` (a path from the refill point) moved to end at `to`: its bends kept and its last
    /// leg moved, then pulled taut from the end (a bend dropped while the straight line past it
    /// stays free). `None` when `to` is more than [`REPATH_NEAR_M`] from `near`'s end or the
    /// moved leg is not free. The result is free and at most twice the distance moved longer
    /// than the shortest path (triangle inequality), and usually that shortest path.
    pub fn repath(&self, near: &[Coord<f64>], to: Coord<f64>) -> Option<Vec<Coord<f64>>> {
        let (&end, head) = near.split_last()?;
        if dist(end, to) > REPATH_NEAR_M || head.is_empty() {
            return None;
        }
        let mut p = head.to_vec();
        if !self.free(*p.last()?, to) {
            return None;
        }
        while p.len() >= 2 && self.free(p[p.len() - 2], to) {
            p.pop();
        }
        p.push(to);
        Some(p)
    }

    /// True when the straight segment a-b lies in the free space of some part.
    fn free(&self, a: Coord<f64>, b: Coord<f64>) -> bool {
        self.parts.iter().any(|f| f.segment_is_free(a, b))
    }
}

/// Cuts `plan` into sorties with the limits of `cfg` (nothing to do without a tank or an
/// endurance): the [`Strategy::Optimised`] cut of [`cut`], the refill point being `cfg.refill`,
/// else each aircraft's mission start (its home when the plan has one). With `cfg.refill` the
/// plan's home becomes the refill point (every sortie takes off and lands there).
pub fn cut_plan(plan: &mut Plan, field: &Field, cfg: &PlanConfig) -> Result<()> {
    let Some(limits) = Limits::from_config(cfg) else { return Ok(()) };
    let started = std::time::Instant::now();
    let space = RefillSpace::new(field, cfg)?;
    let speeds = Speeds { spray: cfg.speed_mps, transit: cfg.transit_speed_mps, accel: cfg.accel_mps2 };
    cut(plan, &space, &limits, &speeds, cfg.refill, Strategy::Optimised)?;
    if cfg.refill.is_some() {
        plan.home = cfg.refill;
    }
    plan.summary.plan_ms += started.elapsed().as_secs_f64() * 1e3;
    Ok(())
}

/// Cuts every aircraft's path of `plan` into sorties (see the module documentation): replaces
/// its segments and waypoints (each carrying its `sortie`) and fills `summary.sorties`.
/// `refill`: the refill point; `None`: each aircraft's mission start.
///
/// Errors: [`AgriError::Planning`] when some resume point cannot be reached and left again
/// within the flight time (the refill point is too far for the endurance);
/// [`AgriError::Limit`] beyond [`MAX_SORTIES`] sorties.
pub fn cut(
    plan: &mut Plan,
    space: &RefillSpace,
    limits: &Limits,
    speeds: &Speeds,
    refill: Option<Coord<f64>>,
    strategy: Strategy,
) -> Result<()> {
    let mut by: BTreeMap<u32, Vec<Segment>> = BTreeMap::new();
    for s in &plan.segments {
        by.entry(s.vehicle).or_default().push(s.clone());
    }
    let mut t0: BTreeMap<u32, f64> = BTreeMap::new();
    for w in &plan.waypoints {
        let t = t0.entry(w.vehicle).or_insert(w.t_s);
        *t = t.min(w.t_s);
    }
    let mut segments = Vec::new();
    let mut wps = Vec::new();
    let mut rows = Vec::new();
    for (vehicle, segs) in by {
        let Some(start) = segs.first().and_then(|s| s.points.first()).copied() else { continue };
        let r = refill.unwrap_or(start);
        let t_start = t0.get(&vehicle).copied().unwrap_or(0.0);
        let Some(work) = Work::new(&segs, speeds, r, plan.width_m) else {
            // Nothing sprayed: one sortie, flown as planned.
            let w = waypoints(&segs, speeds, t_start);
            rows.push(row(vehicle, 0, &segs, &w, limits));
            segments.extend(segs);
            wps.extend(w);
            continue;
        };
        let mut lim = *limits;
        let mut done = None;
        // The sum of times of the cut and the time model's agree to round-off; should a stop
        // decision at a 10° bend still differ, the cut is made again with the excess kept free.
        for _ in 0..3 {
            let cuts = work.plan_cuts(space, &lim, strategy)?;
            let (s, w, rs) = work.build(&cuts, vehicle, speeds, t_start, limits);
            if rs.iter().any(|x| x.volume_l > limits.tank_l * (1.0 + VOLUME_REL_EPS)) {
                return Err(AgriError::Internal(format!("vehicle {vehicle}: a sortie's volume overruns the tank")));
            }
            let excess = rs.iter().map(|x| x.flight_time_s - limits.flight_s).fold(f64::NEG_INFINITY, f64::max);
            if excess <= 0.0 {
                done = Some((s, w, rs));
                break;
            }
            lim.flight_s -= excess + 1e-3;
        }
        let Some((s, w, rs)) = done else {
            return Err(AgriError::Internal(format!("vehicle {vehicle}: the sorties' flight times overrun the limit")));
        };
        segments.extend(s);
        wps.extend(w);
        rows.extend(rs);
    }
    plan.segments = segments;
    plan.waypoints = wps;
    plan.summary.sorties = Some(rows);
    Ok(())
}

/// The summary row of one sortie.
fn row(vehicle: u32, sortie: u32, segs: &[Segment], wps: &[Waypoint], limits: &Limits) -> SortieSummary {
    let len = |k: Option<SegmentKind>| -> f64 {
        segs.iter().filter(|s| k.is_none_or(|k| s.kind == k)).map(|s| crate::geom::polyline_length(&s.points)).sum()
    };
    let (t0, t1) = (wps.first().map_or(0.0, |w| w.t_s), wps.last().map_or(0.0, |w| w.t_s));
    SortieSummary {
        vehicle,
        sortie,
        volume_l: len(Some(SegmentKind::Spray)) * limits.l_per_m,
        flight_time_s: t1 - t0,
        distance_m: len(None),
    }
}

/// One leg of the work: a straight piece of a segment.
#[derive(Debug, Clone, Copy)]
struct Leg {
    a: Coord<f64>,
    b: Coord<f64>,
    len: f64,
    /// Speed of the time model, m/s.
    v: f64,
    /// Unit direction a → b.
    u: Coord<f64>,
    kind: SegmentKind,
    /// Index of its segment in the aircraft's path.
    seg: usize,
}

/// A point of the work: `off` metres into leg `leg`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Pos {
    leg: usize,
    off: f64,
}

/// A gap between two spray lines: where the first ends and the next starts.
#[derive(Debug, Clone, Copy)]
struct Gap {
    end: Pos,
    res: Pos,
}

/// A flight between the refill point and a point: the path from the refill point (flown
/// reversed on the way back), its legs' time at the transit speed plus the stops at its bends
/// (no take-off or landing), and the direction of its last leg.
#[derive(Debug, Clone)]
struct Route {
    pts: Rc<Vec<Coord<f64>>>,
    time: f64,
    last: Coord<f64>,
    /// No leg at all: the point is the refill point.
    empty: bool,
}

impl Route {
    fn new(pts: Vec<Coord<f64>>, v: f64, accel: f64) -> Route {
        let (mut time, mut last, mut empty) = (0.0, Coord { x: 0.0, y: 0.0 }, true);
        for w in pts.windows(2) {
            let l = dist(w[0], w[1]);
            if l > 0.0 {
                let u = Coord { x: (w[1].x - w[0].x) / l, y: (w[1].y - w[0].y) / l };
                if !empty {
                    time += stop(last, v, u, v, accel);
                }
                empty = false;
                time += l / v;
                last = u;
            }
        }
        Route { pts: Rc::new(pts), time, last, empty }
    }

    fn end(&self) -> Option<Coord<f64>> {
        self.pts.last().copied()
    }
}

/// How far a sortie that resumes at a point can go.
#[derive(Debug, Clone)]
struct Reach {
    /// Beyond this the tank or the time bound runs out (end position).
    limit: Pos,
    /// The sortie that finishes the work, when the limits allow it: flight time, way back.
    finish: Option<(f64, Route)>,
    /// The furthest cut inside a spray line within the limits: position, flight time, route.
    mid: Option<(Pos, f64, Route)>,
}

/// A state of the optimiser: a sortie ended at `end` (flying back along `back`), the next one
/// resumes at `res` (flying out along `out`).
#[derive(Debug, Clone)]
struct Node {
    end: Pos,
    res: Pos,
    /// Time so far: flights and refills, s.
    g: f64,
    prev: Option<usize>,
    back: Option<Route>,
    out: Option<Route>,
}

/// One sortie as cut: resume and end positions, the routes out and back.
struct Sortie {
    res: Pos,
    end: Pos,
    out: Route,
    back: Route,
}

/// Routes from the refill point: shortest-path queries, kept as anchors on a grid of
/// [`REPATH_NEAR_M`] cells, and anchors moved to nearby points ([`RefillSpace::repath`]).
struct Router<'a> {
    space: &'a RefillSpace,
    refill: Coord<f64>,
    vt: f64,
    accel: f64,
    anchors: BTreeMap<(i64, i64), Vec<Route>>,
}

/// Most anchors tried for one point before a query (nearest first).
const REPATH_TRIES: usize = 4;

impl Router<'_> {
    fn cell(c: Coord<f64>) -> (i64, i64) {
        // Saturating casts: coordinates are bounded (the free space refuses beyond 1e9 m).
        ((c.x / REPATH_NEAR_M).floor() as i64, (c.y / REPATH_NEAR_M).floor() as i64)
    }

    /// The route to `x`: an anchor within [`REPATH_NEAR_M`] moved there, else a new anchor.
    fn route(&mut self, x: Coord<f64>) -> Route {
        let (cx, cy) = Self::cell(x);
        let mut near: Vec<(f64, &Route)> = Vec::new();
        for dx in -1..=1 {
            for dy in -1..=1 {
                for r in self.anchors.get(&(cx.saturating_add(dx), cy.saturating_add(dy))).into_iter().flatten() {
                    if let Some(d) = r.end().map(|e| dist(e, x)).filter(|d| *d <= REPATH_NEAR_M) {
                        near.push((d, r));
                    }
                }
            }
        }
        near.sort_by(|a, b| a.0.total_cmp(&b.0));
        for (d, r) in near.into_iter().take(REPATH_TRIES) {
            if d == 0.0 {
                return r.clone();
            }
            if let Some(p) = self.space.repath(&r.pts, x) {
                return Route::new(p, self.vt, self.accel);
            }
        }
        let r = Route::new(self.space.path(self.refill, x), self.vt, self.accel);
        self.anchors.entry((cx, cy)).or_default().push(r.clone());
        r
    }
}

/// Time the model adds for a stop between two legs (beyond flying through), s.
fn stop(u1: Coord<f64>, v1: f64, u2: Coord<f64>, v2: f64, accel: f64) -> f64 {
    let cos = (u1.x * u2.x + u1.y * u2.y).clamp(-1.0, 1.0);
    if cos.acos().to_degrees() > STOP_TURN_DEG {
        v1 / (2.0 * accel) + v2 / (2.0 * accel)
    } else {
        0.0
    }
}

/// One aircraft's work, ready for cutting.
struct Work {
    legs: Vec<Leg>,
    /// Flight time before leg i (Σ len / v), n + 1 entries.
    fly: Vec<f64>,
    /// Stop time at the vertices up to the start of leg i (vertex k joins legs k − 1 and k).
    stops: Vec<f64>,
    /// Spray length before leg i, n + 1 entries.
    sprayed: Vec<f64>,
    /// Path length before leg i, n + 1 entries.
    along: Vec<f64>,
    /// Gaps between spray lines, in flight order.
    gaps: Vec<Gap>,
    /// How far a cut keeps from the start and from the end of each leg, m.
    clear: Vec<(f64, f64)>,
    /// First and last leg of each leg's line (segment).
    line_of: Vec<(usize, usize)>,
    /// The leg's line is closed (ends where it starts) and the strips of its two ends overlap
    /// near that seam: any cut in it splits that overlap between two lines.
    closed_bent: Vec<bool>,
    /// Half the spray width, m.
    half_w: f64,
    refill: Coord<f64>,
    /// Transit speed, m/s.
    vt: f64,
    accel: f64,
}

impl Work {
    /// The work of the path `segs` (from its first spray leg to its last); `None` without any.
    fn new(segs: &[Segment], speeds: &Speeds, refill: Coord<f64>, width: f64) -> Option<Work> {
        let mut legs = Vec::new();
        for (si, s) in segs.iter().enumerate() {
            let v = speeds.of(s.kind).max(1e-3);
            for w in s.points.windows(2) {
                let len = dist(w[0], w[1]);
                if len > 0.0 {
                    let u = Coord { x: (w[1].x - w[0].x) / len, y: (w[1].y - w[0].y) / len };
                    legs.push(Leg { a: w[0], b: w[1], len, v, u, kind: s.kind, seg: si });
                }
            }
        }
        let first = legs.iter().position(|l| l.kind == SegmentKind::Spray)?;
        let last = legs.iter().rposition(|l| l.kind == SegmentKind::Spray)?;
        let legs: Vec<Leg> = legs.get(first..=last)?.to_vec();
        let accel = speeds.accel;
        let n = legs.len();
        let (mut fly, mut stops, mut sprayed, mut along) =
            (vec![0.0; n + 1], vec![0.0; n], vec![0.0; n + 1], vec![0.0; n + 1]);
        for (i, l) in legs.iter().enumerate() {
            fly[i + 1] = fly[i] + l.len / l.v;
            sprayed[i + 1] = sprayed[i] + if l.kind == SegmentKind::Spray { l.len } else { 0.0 };
            along[i + 1] = along[i] + l.len;
            if i > 0 {
                let p = &legs[i - 1];
                stops[i] = stops[i - 1] + stop(p.u, p.v, l.u, l.v, accel);
            }
        }
        let spray_legs: Vec<usize> = (0..n).filter(|&i| legs[i].kind == SegmentKind::Spray).collect();
        let gaps = spray_legs
            .windows(2)
            .filter(|w| w[1] != w[0] + 1 || legs[w[1]].seg != legs[w[0]].seg)
            .map(|w| Gap { end: Pos { leg: w[0], off: legs[w[0]].len }, res: Pos { leg: w[1], off: 0.0 } })
            .collect();
        // At a bend of angle θ inside a line the two legs' strips overlap on the inner side over
        // (w/2)·tan(θ/2) along each leg; a cut there would count that as overlap of two lines.
        let bend = |a: &Leg, b: &Leg| {
            if a.seg != b.seg {
                return CUT_CLEAR_M;
            }
            let (cross, dot) = ((a.u.x * b.u.y - a.u.y * b.u.x).abs(), a.u.x * b.u.x + a.u.y * b.u.y);
            let tan_half = if 1.0 + dot > 1e-12 { cross / (1.0 + dot) } else { f64::INFINITY };
            CUT_CLEAR_M + width / 2.0 * tan_half
        };
        let clear = (0..n)
            .map(|i| {
                let before = i.checked_sub(1).map_or(CUT_CLEAR_M, |j| bend(&legs[j], &legs[i]));
                let after = legs.get(i + 1).map_or(CUT_CLEAR_M, |b| bend(&legs[i], b));
                (before, after)
            })
            .collect();
        let mut line_of = vec![(0, 0); n];
        let mut f = 0;
        for i in 0..n {
            if legs.get(i + 1).is_none_or(|b| b.seg != legs[i].seg) {
                for x in line_of.iter_mut().take(i + 1).skip(f) {
                    *x = (f, i);
                }
                f = i + 1;
            }
        }
        let mut w = Work {
            legs,
            fly,
            stops,
            sprayed,
            along,
            gaps,
            clear,
            line_of,
            half_w: width / 2.0,
            refill,
            vt: speeds.transit.max(1e-3),
            accel,
            closed_bent: vec![false; n],
        };
        // A closed line: its two ends' strips overlap near the seam, unless the seam is on a
        // straight stretch; then any cut in the line splits that overlap.
        let reach = LOCAL_WIDTHS * width;
        let mut i = 0;
        while i < n {
            let (f, l) = w.line_of[i];
            if l > f && dist(w.legs[f].a, w.legs[l].b) <= SAME_POINT_M {
                let end = w.points_before(Pos { leg: l, off: w.legs[l].len }, reach);
                let start = w.points_after(Pos { leg: f, off: 0.0 }, reach);
                if Self::strips_overlap(w.half_w, end, start) {
                    w.closed_bent[f..=l].iter_mut().for_each(|b| *b = true);
                }
            }
            i = l + 1;
        }
        Some(w)
    }

    fn finish(&self) -> Pos {
        let leg = self.legs.len() - 1;
        Pos { leg, off: self.legs[leg].len }
    }

    fn point(&self, p: Pos) -> Coord<f64> {
        let l = &self.legs[p.leg];
        if p.off <= 0.0 {
            l.a
        } else if p.off >= l.len {
            l.b
        } else {
            let t = p.off / l.len;
            Coord { x: l.a.x + (l.b.x - l.a.x) * t, y: l.a.y + (l.b.y - l.a.y) * t }
        }
    }

    fn along_at(&self, p: Pos) -> f64 {
        self.along[p.leg] + p.off
    }

    fn fly_at(&self, p: Pos) -> f64 {
        self.fly[p.leg] + p.off / self.legs[p.leg].v
    }

    fn spray_at(&self, p: Pos) -> f64 {
        let l = &self.legs[p.leg];
        self.sprayed[p.leg] + if l.kind == SegmentKind::Spray { p.off } else { 0.0 }
    }

    /// Take-off, flight out along `out` and the stop onto the work at `p`, s.
    fn head(&self, p: Pos, out: &Route) -> f64 {
        let lp = &self.legs[p.leg];
        if out.empty {
            lp.v / (2.0 * self.accel)
        } else {
            self.vt / (2.0 * self.accel) + out.time + stop(out.last, self.vt, lp.u, lp.v, self.accel)
        }
    }

    /// Flight time of the sortie that resumes at `p` (a leg start or inside a leg) and ends at
    /// `q` (inside a leg or at its end), flying out along `out` and back along `back` reversed:
    /// the time model's terms, summed leg by leg and stop by stop.
    fn sortie_time(&self, p: Pos, q: Pos, out: &Route, back: &Route) -> f64 {
        let lq = &self.legs[q.leg];
        let a2 = 2.0 * self.accel;
        let body = self.fly_at(q) - self.fly_at(p) + self.stops[q.leg] - self.stops[p.leg];
        let back_first = Coord { x: -back.last.x, y: -back.last.y };
        let tail = if back.empty {
            lq.v / a2
        } else {
            stop(lq.u, lq.v, back_first, self.vt, self.accel) + back.time + self.vt / a2
        };
        self.head(p, out) + body + tail
    }

    /// The cut point `q` moved back, if needed, into a spray line and clear of its leg's ends
    /// ([`CUT_CLEAR_M`], more at bends); `None` when there is no such point from the start.
    fn clear_of_vertices(&self, mut q: Pos) -> Option<Pos> {
        loop {
            let l = self.legs.get(q.leg)?;
            let (lo, hi) = self.clear.get(q.leg).map(|c| (c.0, l.len - c.1))?;
            if l.kind == SegmentKind::Spray && lo <= hi && q.off >= lo {
                q.off = q.off.min(hi);
                return Some(q);
            }
            let i = q.leg.checked_sub(1)?;
            q = Pos { leg: i, off: self.legs[i].len };
        }
    }

    /// The line's points from `reach` metres before `q` (or its start) to `q`.
    fn points_before(&self, q: Pos, reach: f64) -> Vec<Coord<f64>> {
        let first = self.line_of.get(q.leg).map_or(q.leg, |x| x.0);
        let (mut pts, mut left, mut i, mut at) = (vec![self.point(q)], reach, q.leg, q.off);
        loop {
            if at >= left {
                pts.push(self.point(Pos { leg: i, off: at - left }));
                break;
            }
            left -= at;
            pts.push(self.legs[i].a);
            if i <= first {
                break;
            }
            i -= 1;
            at = self.legs[i].len;
        }
        pts.reverse();
        pts
    }

    /// The line's points from `q` to `reach` metres after it (or its end).
    fn points_after(&self, q: Pos, reach: f64) -> Vec<Coord<f64>> {
        let last = self.line_of.get(q.leg).map_or(q.leg, |x| x.1);
        let (mut pts, mut left, mut i, mut o) = (vec![self.point(q)], reach, q.leg, q.off);
        loop {
            let rest = self.legs[i].len - o;
            if rest >= left {
                pts.push(self.point(Pos { leg: i, off: o + left }));
                break;
            }
            left -= rest;
            pts.push(self.legs[i].b);
            if i >= last {
                break;
            }
            i += 1;
            o = 0.0;
        }
        pts
    }

    /// True when the strips (half width `half_w`) along `a` and `b` overlap by more than
    /// [`OVERLAP_EPS_M2`].
    fn strips_overlap(half_w: f64, a: Vec<Coord<f64>>, b: Vec<Coord<f64>>) -> bool {
        use geo::algorithm::buffer::{BufferStyle, LineCap, LineJoin};
        use geo::{Area, BooleanOps, Buffer, LineString};
        let style = || BufferStyle::new(half_w).line_cap(LineCap::Butt).line_join(LineJoin::Round(JOIN_ANGLE_RAD));
        let a = LineString::new(a).buffer_with_style(style());
        let b = LineString::new(b).buffer_with_style(style());
        a.intersection(&b).unsigned_area() > OVERLAP_EPS_M2
    }

    /// True when cutting the line at `q` makes the strips of its two pieces overlap within
    /// [`LOCAL_WIDTHS`] spray widths of the cut.
    fn cut_overlaps(&self, q: Pos) -> bool {
        let Some(&(f, l)) = self.line_of.get(q.leg) else { return false };
        if f == l {
            return false;
        }
        let reach = LOCAL_WIDTHS * 2.0 * self.half_w;
        Self::strips_overlap(self.half_w, self.points_before(q, reach), self.points_after(q, reach))
    }

    /// `q` moved back along the work by `dt` seconds of flight (not before `p`).
    fn back_by(&self, mut q: Pos, mut dt: f64, p: Pos) -> Pos {
        loop {
            let v = self.legs[q.leg].v;
            let avail = q.off / v;
            if dt < avail {
                q.off -= dt * v;
                break;
            }
            dt -= avail;
            if q.leg == 0 || q.leg <= p.leg {
                return p;
            }
            q = Pos { leg: q.leg - 1, off: self.legs[q.leg - 1].len };
        }
        if self.along_at(q) < self.along_at(p) {
            p
        } else {
            q
        }
    }

    /// How far a sortie that resumes at `p`, flying out along `out`, can go. `strict`: a cut in
    /// a line never splits the overlap of its strips (see [`Work::cut_overlaps`]).
    fn reach(&self, router: &mut Router, lim: &Limits, p: Pos, out: &Route, strict: bool) -> Reach {
        let a2 = 2.0 * self.accel;
        let budget = self.spray_at(p) + lim.tank_l / lim.l_per_m;
        let e = lim.flight_s - TIME_EPS_S;
        let base = self.head(p, out) - self.fly_at(p) - self.stops[p.leg];
        // A lower bound of the flight time of the sortie ending at (i, off): the way back is at
        // least the straight line, with a landing.
        let bound = |i: usize, off: f64| {
            let l = &self.legs[i];
            let q = self.point(Pos { leg: i, off });
            base + self.fly[i] + off / l.v + self.stops[i] + dist(q, self.refill) / self.vt + l.v.min(self.vt) / a2
        };
        let mut limit = self.finish();
        for i in p.leg..self.legs.len() {
            let l = &self.legs[i];
            let o0 = if i == p.leg { p.off } else { 0.0 };
            let spray_end = self.sprayed[i] + if l.kind == SegmentKind::Spray { l.len } else { 0.0 };
            if spray_end <= budget && bound(i, l.len) <= e {
                continue;
            }
            let mut hi = l.len;
            if spray_end > budget {
                hi = (budget - self.sprayed[i]).clamp(o0, l.len);
            }
            if bound(i, hi) > e {
                if bound(i, o0) > e {
                    hi = o0;
                } else {
                    let mut lo = o0;
                    for _ in 0..BISECTION_STEPS {
                        let mid = 0.5 * (lo + hi);
                        if bound(i, mid) <= e {
                            lo = mid;
                        } else {
                            hi = mid;
                        }
                    }
                    hi = lo;
                }
            }
            limit = Pos { leg: i, off: hi };
            break;
        }
        if limit.off <= 0.0 && limit.leg > 0 {
            limit = Pos { leg: limit.leg - 1, off: self.legs[limit.leg - 1].len };
        }
        let mut r = Reach { limit, finish: None, mid: None };
        let mut prev: Option<(f64, f64)> = None; // flight time along the work at the cut, sortie time
        if limit == self.finish() {
            let back = router.route(self.point(limit));
            let t = self.sortie_time(p, limit, out, &back);
            if t <= e {
                r.finish = Some((t, back));
                return r;
            }
            prev = Some((self.fly_at(limit), t));
        }
        // Back from the limit until the exact flight time fits: secant steps on the flight time
        // along the work, at least the deficit itself on the first step.
        let mut q = limit;
        for _ in 0..MAX_BACKOFF_STEPS {
            let Some(c) = self.clear_of_vertices(q) else { break };
            if self.along_at(c) <= self.along_at(p) + SAME_POINT_M {
                break;
            }
            let back = router.route(self.point(c));
            let t = self.sortie_time(p, c, out, &back);
            if t <= e {
                if strict && self.closed_bent[c.leg] {
                    // Before the line, then.
                    q = Pos { leg: self.line_of[c.leg].0, off: 0.0 };
                    prev = None;
                    continue;
                }
                if strict && self.cut_overlaps(c) {
                    q = self.back_by(c, 2.0 * self.half_w / self.legs[c.leg].v, p);
                    prev = None;
                    continue;
                }
                r.mid = Some((c, t, back));
                break;
            }
            let x = self.fly_at(c);
            let deficit = t - e + MIN_BACKOFF_S;
            let mut step = deficit;
            if let Some((x0, t0)) = &prev {
                let slope = (t0 - t) / (x0 - x);
                if x0 > &x && slope.is_finite() && slope > 0.05 {
                    step = (deficit / slope).clamp(deficit, 20.0 * deficit);
                }
            }
            q = self.back_by(c, step.max(MIN_BACKOFF_S), p);
            prev = Some((x, t));
        }
        r
    }

    /// The sorties chosen by `strategy`.
    fn plan_cuts(&self, space: &RefillSpace, lim: &Limits, strategy: Strategy) -> Result<Vec<Sortie>> {
        let mut router = Router { space, refill: self.refill, vt: self.vt, accel: self.accel, anchors: BTreeMap::new() };
        let router = &mut router;
        let start = Pos { leg: 0, off: 0.0 };
        let greedy = strategy == Strategy::Greedy;
        let mut end_rt: Vec<Option<Route>> = vec![None; self.gaps.len()];
        let mut res_rt: Vec<Option<Route>> = vec![None; self.gaps.len()];
        let mut reach_of: BTreeMap<(bool, u64), Reach> = BTreeMap::new();
        let out0 = router.route(self.point(start));
        let mut arena = vec![Node { end: start, res: start, g: 0.0, prev: None, back: None, out: Some(out0) }];
        let mut layer = vec![0usize];
        let mut best: Option<(f64, usize, Route)> = None;
        let e = lim.flight_s - TIME_EPS_S;
        let mut layers = 0;
        while layers < MAX_SORTIES {
            layers += 1;
            // Candidates for the next layer: gaps by index, cuts in lines by position.
            let mut cand: BTreeMap<(u8, u64), Node> = BTreeMap::new();
            let mut relax = |key: (u8, u64), n: Node| {
                if cand.get(&key).is_none_or(|c| n.g < c.g) {
                    cand.insert(key, n);
                }
            };
            for &ni in &layer {
                let node = arena[ni].clone();
                let Some(out) = node.out.as_ref() else { continue };
                let bits = self.along_at(node.res).to_bits();
                let mut reach_at = |router: &mut Router, strict: bool| match reach_of.get(&(strict, bits)) {
                    Some(r) => r.clone(),
                    None => {
                        let r = self.reach(router, lim, node.res, out, strict);
                        reach_of.insert((strict, bits), r.clone());
                        r
                    }
                };
                let mut reach = reach_at(router, true);
                if let Some((t, back)) = &reach.finish {
                    if best.as_ref().is_none_or(|b| node.g + t < b.0) {
                        best = Some((node.g + t, ni, back.clone()));
                    }
                    if greedy {
                        continue;
                    }
                }
                let from = self.along_at(node.res) + SAME_POINT_M;
                let to = self.along_at(reach.limit) + SAME_POINT_M;
                let lo = self.gaps.partition_point(|g| self.along_at(g.end) <= from);
                let hi = self.gaps.partition_point(|g| self.along_at(g.end) <= to);
                if reach.mid.is_none() && reach.finish.is_none() {
                    let gap_fits = (lo..hi).any(|gi| {
                        let gap = self.gaps[gi];
                        let back = end_rt[gi].get_or_insert_with(|| router.route(self.point(gap.end)));
                        self.sortie_time(node.res, gap.end, out, back) <= e
                    });
                    if !gap_fits {
                        // Nothing clean: a cut that splits a strip overlap is better than none.
                        reach = reach_at(router, false);
                    }
                }
                let g_mid = reach.mid.as_ref().map(|(m, t, rt)| {
                    let n = Node { end: *m, res: *m, g: node.g + t + lim.refill_s, prev: Some(ni), back: Some(rt.clone()), out: Some(rt.clone()) };
                    ((1u8, self.along_at(*m).to_bits()), n)
                });
                if greedy {
                    if let Some((k, n)) = g_mid {
                        relax(k, n);
                        continue;
                    }
                }
                for gi in (lo..hi).rev() {
                    let gap = self.gaps[gi];
                    let back = match &end_rt[gi] {
                        Some(r) => r.clone(),
                        None => {
                            let r = router.route(self.point(gap.end));
                            end_rt[gi] = Some(r.clone());
                            r
                        }
                    };
                    let t = self.sortie_time(node.res, gap.end, out, &back);
                    if t <= e {
                        relax((0, gi as u64), Node { end: gap.end, res: gap.res, g: node.g + t + lim.refill_s, prev: Some(ni), back: Some(back), out: None });
                        if greedy {
                            break;
                        }
                    }
                }
                if let Some((k, n)) = g_mid {
                    relax(k, n);
                }
            }
            if cand.is_empty() || (strategy != Strategy::Fastest && best.is_some()) {
                break;
            }
            // The flights out of the gap candidates, then the Pareto front in (work done, time
            // so far + flight out), thinned to BEAM states.
            let mut front: Vec<(f64, f64, Node)> = Vec::with_capacity(cand.len());
            for ((kind, k), mut n) in cand {
                if kind == 0 {
                    let gi = k as usize;
                    let r = match &res_rt[gi] {
                        Some(r) => r.clone(),
                        None => {
                            let r = router.route(self.point(n.res));
                            res_rt[gi] = Some(r.clone());
                            r
                        }
                    };
                    n.out = Some(r);
                }
                let c = n.g + n.out.as_ref().map_or(0.0, |r| r.time);
                front.push((self.along_at(n.res), c, n));
            }
            front.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.total_cmp(&b.1)));
            let mut kept: Vec<Node> = Vec::new();
            let mut cheapest = f64::INFINITY;
            for (_, c, n) in front {
                if c < cheapest {
                    cheapest = c;
                    kept.push(n);
                }
            }
            let beam = if greedy { 1 } else { std::env::var("BEAMX").ok().and_then(|v| v.parse().ok()).unwrap_or(BEAM) };
            if kept.len() > beam {
                let m = kept.len() - 1;
                kept = (0..beam).filter_map(|j| kept.get(j * m / (beam - 1).max(1)).cloned()).collect();
            }
            layer = kept
                .into_iter()
                .map(|n| {
                    arena.push(n);
                    arena.len() - 1
                })
                .collect();
            if let Some(b) = &best {
                if layer.iter().all(|&i| arena[i].g >= b.0) {
                    break;
                }
            }
        }
        let Some((_, last, finish_back)) = best else {
            let stuck = layer.iter().map(|&i| &arena[i]).max_by(|a, b| self.along_at(a.res).total_cmp(&self.along_at(b.res)));
            let p = stuck.map_or(self.point(start), |n| self.point(n.res));
            if layers >= MAX_SORTIES {
                return Err(AgriError::Limit(format!("more than {MAX_SORTIES} sorties: the tank or the endurance is too small for this field")));
            }
            return Err(AgriError::Planning(format!(
                "no sortie can resume at ({:.1}, {:.1}), {:.0} m from the refill point, and fly back within {:.0} s (endurance × (1 − reserve)): move the refill point closer (--refill), or raise --endurance-min or lower --reserve",
                p.x,
                p.y,
                dist(p, self.refill),
                lim.flight_s
            )));
        };
        let sortie = |n: &Node, end: Pos, back: Route| -> Result<Sortie> {
            let out = n.out.clone().ok_or_else(|| AgriError::Internal("a sortie without its flight out".into()))?;
            Ok(Sortie { res: n.res, end, out, back })
        };
        let mut out = vec![sortie(&arena[last], self.finish(), finish_back)?];
        let mut k = last;
        while let Some(j) = arena[k].prev {
            let back = arena[k].back.clone().ok_or_else(|| AgriError::Internal("a sortie without its flight back".into()))?;
            out.push(sortie(&arena[j], arena[k].end, back)?);
            k = j;
        }
        out.reverse();
        Ok(out)
    }

    /// The work's segments from `p` to `q`, the pieces of each original segment.
    fn extract(&self, p: Pos, q: Pos, vehicle: u32, sortie: u32) -> Vec<Segment> {
        let mut out: Vec<Segment> = Vec::new();
        let mut cur_seg = usize::MAX;
        for i in p.leg..=q.leg {
            let l = &self.legs[i];
            let a = if i == p.leg { self.point(p) } else { l.a };
            let b = if i == q.leg { self.point(q) } else { l.b };
            if dist(a, b) <= 0.0 {
                continue;
            }
            match out.last_mut() {
                Some(s) if cur_seg == l.seg => s.points.push(b),
                _ => {
                    out.push(Segment { kind: l.kind, vehicle, sortie, points: vec![a, b] });
                    cur_seg = l.seg;
                }
            }
        }
        out
    }

    /// The sorties' segments, waypoints (from `t_start`, `refill_s` on the ground between two)
    /// and summary rows.
    fn build(
        &self,
        cuts: &[Sortie],
        vehicle: u32,
        speeds: &Speeds,
        t_start: f64,
        limits: &Limits,
    ) -> (Vec<Segment>, Vec<Waypoint>, Vec<SortieSummary>) {
        let (mut segs, mut wps, mut rows) = (Vec::new(), Vec::new(), Vec::new());
        let mut t = t_start;
        for (k, c) in cuts.iter().enumerate() {
            let sortie = u32::try_from(k).unwrap_or(u32::MAX);
            let mut s = Vec::new();
            let transit = |points: Vec<Coord<f64>>| Segment { kind: SegmentKind::Transit, vehicle, sortie, points };
            if !c.out.empty {
                s.push(transit(c.out.pts.to_vec()));
            }
            s.extend(self.extract(c.res, c.end, vehicle, sortie));
            if !c.back.empty {
                let mut back = c.back.pts.to_vec();
                back.reverse();
                s.push(transit(back));
            }
            let mut w = waypoints(&s, speeds, t);
            for x in &mut w {
                x.sortie = sortie;
            }
            rows.push(row(vehicle, sortie, &s, &w, limits));
            t = w.last().map_or(t, |x| x.t_s) + limits.refill_s;
            segs.extend(s);
            wps.extend(w);
        }
        (segs, wps, rows)
    }
}

/// True when every sortie of `rows` fits `limits` (the volume to a relative 1e-9, round-off of
/// the lengths).
pub fn within_limits(rows: &[SortieSummary], limits: &Limits) -> bool {
    rows.iter().all(|r| r.volume_l <= limits.tank_l * (1.0 + VOLUME_REL_EPS) && r.flight_time_s <= limits.flight_s)
}

#[cfg(test)]
#[path = "sortie_tests.rs"]
mod tests;
