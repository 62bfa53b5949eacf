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
//!   [`CUT_CLEAR_M`] off the line's vertices, more near bends, and stay out of stretches of a
//!   polyline (headland loops) whose strips would overlap across the cut, and out of closed
//!   loops whose seam overlaps itself; such a line is cut anyway where nothing else fits (a
//!   loop longer than a sortie), and where that saves a sortie (see below). The spray is the
//!   same, but the checker then counts the strip's overlap with itself there, which it counted
//!   once inside the one line, as overlap between two lines;
//! * or **between two spray lines**: the sortie ends where one spray line ends and the next one
//!   starts where the next spray line starts; the turn or transit between them is not flown.
//!
//! The order of the work is kept: the cut only chooses where sorties end and resume. The one
//! exception is refilled along the edge, where rows longer than a tank's spray are also cut in
//! two other orders: folded (three rows at a time, row pieces out of turn, see
//! `route/sortie/fold.rs`) and banded (a run of rows split across into an edge band, middle
//! pieces of a tank each and the other edge band, see `route/sortie/bands.rs`). The best of the
//! three is kept: the fewest sorties, then the shortest mission (with [`Strategy::Fastest`]: the
//! shortest mission); [`line_pieces`] checks that the pieces still tile the uncut lines. Every
//! sortie takes off and lands at the refill point ([`Refill::Point`], or each aircraft's mission
//! start), or, refilled along the field's edge ([`Refill::Edge`]), lands at the edge point
//! nearest where it stops and takes off from there again, a ground crew driving along the edge
//! behind it. Aircraft are cut one by one (a fleet plan's segments carry their `vehicle`; each
//! aircraft keeps its take-off time).
//!
//! # Limits
//!
//! A sortie's volume is its spray length × width × rate and must fit the tank. Its flight time
//! with the plan's time model ([`crate::path::timing`]: every leg at its kind's speed, the
//! flights out and back at the transit speed, the slowing at every bend of
//! [`crate::path::timing::corner_s`], from take-off to landing) must fit
//! endurance × (1 − reserve). The flights out and back are the shortest paths in the free space
//! of the field part they lead to ([`FreeSpace::shortest_path`]: inside the field, the clearance
//! kept from every obstacle; a refill point outside the field is joined to the field's nearest
//! point by a straight line), or the route of a point within [`REPATH_NEAR_M`] moved there (at
//! most 40 m longer).
//!
//! # What is optimised
//!
//! Each aircraft's mission time: the sum of its sorties' flight times plus the refill time on
//! the ground between two sorties. With the work fixed, that is the time of the flights out and
//! back, the stops at the cuts, the turns and transits skipped at cuts between spray lines, and
//! `refill_s` × (sorties − 1), and on the edge the waits for the crew. The candidate cuts are every gap between two spray lines and, from
//! every sortie start, the furthest point the limits allow (where the tank or the battery runs
//! out, found exactly: the cut may fall anywhere in a line). A dynamic programme over the number
//! of sorties chooses among them; after each sortie it keeps the states that are Pareto-best in
//! (work done, time so far + the flight out to the resume point), at most [`BEAM`] of them. It
//! takes the fewest sorties it finds and, among cuts with that many, the shortest mission. So a
//! cut at the end of a row near the refill point, with the tank nearly empty, wins over flying
//! on until the tank is dry and back from the far end, whenever that costs no extra sortie.
//! When that takes more sorties than max(⌈volume / tank⌉, ⌈flight time of the work / flight
//! time allowed⌉), the programme runs again with the furthest cut that splits a strip's overlap
//! with itself (in a closed loop whose seam overlaps, on the inner side of a curve) as a
//! candidate too, and that cut is kept only if it has fewer sorties ([`Strategy::Fastest`]:
//! only if it is faster).
//! The front is a heuristic (a state further along is not always better placed: its resume
//! point may lie far from the refill point), so the greedy cut is made too and kept when it has
//! fewer sorties or, as many, a shorter mission: the optimised cut is never worse than greedy.
//! [`Strategy::Fastest`] drops the first criterion (more sorties when that is faster, e.g. with
//! a short refill); [`Strategy::Greedy`] always flies on until a limit is reached (the baseline).
//!
//! Waypoint times run on across sorties: a sortie takes off `refill_s` after the previous one
//! landed, so the plan's estimated time includes the refills.

use crate::error::{AgriError, Result};
use crate::field::Field;
use crate::geom::dist;
use crate::path::timing::{waypoints, Speeds};
use crate::path::{Plan, Segment, SegmentKind, SortieSummary, Waypoint};
use crate::plan::PlanConfig;
use crate::route::transit::FreeSpace;
use geo::{Coord, MultiPolygon};
use std::collections::BTreeMap;
use work::Work;

mod bands;
mod fold;
mod pieces;
mod rows;
mod search;
mod work;

pub use pieces::line_pieces;

/// A cut inside a spray line keeps this far from the line's vertices, m: the pieces then have no
/// leg shorter than 1 cm (whose heading, computed from nearly equal points, could be anything and
/// cost the time model a corner), and no cut falls on a bend, where splitting the line would drop
/// the round join of its strip. From a bend of angle θ it keeps (w/2)·tan(θ/2) more: that far the
/// strips of the two legs overlap on the inner side, which the checker counts once inside one
/// line but as overlap between two.
pub const CUT_CLEAR_M: f64 = 0.01;

/// Most states the optimiser keeps after each sortie (evenly spaced along the Pareto front when
/// it is longer): a bound on the work per sortie. The public fields' fronts reach 906 states and
/// are kept whole; thinned to 12 or 64 states they made some missions up to 17 % or 7 % longer.
pub const BEAM: usize = 1024;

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
    /// The limits of `cfg` with neither a tank nor a battery limit (infinite): only the
    /// litres per metre and the refill time.
    pub fn unlimited(cfg: &PlanConfig) -> Limits {
        Limits {
            tank_l: f64::INFINITY,
            l_per_m: cfg.width_m * cfg.rate_l_ha / 1e4,
            flight_s: f64::INFINITY,
            refill_s: cfg.refill_s,
        }
    }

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

/// Where an aircraft lands to refill between two sorties.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Refill {
    /// Each aircraft's mission start (its home when the plan has one): every sortie takes off
    /// and lands there.
    Start,
    /// One point, local metres: every sortie of every aircraft takes off and lands there.
    Point(Coord<f64>),
    /// Anywhere on the field's edge: a ground crew drives along the outer boundary of the field
    /// behind each aircraft. A sortie lands at the point of the edge nearest where it stops
    /// spraying ([`RefillSpace::landing`]: on the boundary of the field part, out of every
    /// obstacle's clearance; or at that of a point within [`REPATH_NEAR_M`] whose route it
    /// reuses) and the next one takes off from there; the first takes off from the
    /// edge point nearest the first spray line. While an aircraft flies, its crew drives from
    /// the take-off point to the landing point along the edge (the shorter way round;
    /// [`RefillSpace::crew_drive_m`]) at `crew_speed_mps`; an aircraft that lands first waits
    /// on the ground for it, and the wait is in the waypoint times.
    Edge {
        /// The crew's speed along the edge, m/s.
        crew_speed_mps: f64,
    },
}

impl Refill {
    /// The refill of `cfg`: the edge with `cfg.refill_edge`, else `cfg.refill`, else the start.
    pub fn from_config(cfg: &PlanConfig) -> Refill {
        match (cfg.refill_edge, cfg.refill) {
            (true, _) => Refill::Edge { crew_speed_mps: cfg.crew_speed_mps },
            (false, Some(r)) => Refill::Point(r),
            (false, None) => Refill::Start,
        }
    }
}

/// The field's free space, part by part, for the flights between the refill point and the work,
/// and the part's edge where the aircraft may land ([`Refill::Edge`]).
pub struct RefillSpace {
    parts: Vec<FreeSpace>,
    edges: Vec<Edge>,
    /// The aircraft's turn radius, m (0: it stops and turns), for the turns the rewritten work
    /// orders add ([`RefillSpace::turn`]).
    turn_radius_m: f64,
}

/// The edge of one field part: its exterior ring and the pieces of it out of the obstacles'
/// clearance (where an aircraft may land).
struct Edge {
    /// The exterior ring, closed.
    ring: Vec<Coord<f64>>,
    /// Arc length along the ring before vertex i, m (the last entry is the ring's length).
    arc: Vec<f64>,
    /// The ring's pieces outside the keep-out polygons.
    landable: Vec<Vec<Coord<f64>>>,
}

impl Edge {
    fn new(ring: &geo::LineString<f64>, keep_out: &MultiPolygon<f64>) -> Edge {
        use geo::BooleanOps;
        let ring: Vec<Coord<f64>> = ring.0.clone();
        let mut arc = Vec::with_capacity(ring.len());
        let mut s = 0.0;
        for (i, &c) in ring.iter().enumerate() {
            if i > 0 {
                s += dist(ring[i - 1], c);
            }
            arc.push(s);
        }
        let mls = geo::MultiLineString::new(vec![geo::LineString::new(ring.clone())]);
        let landable = if keep_out.0.is_empty() {
            vec![ring.clone()]
        } else {
            keep_out
                .clip_with_fill_rule(&mls, true, geo::algorithm::bool_ops::FillRule::NonZero)
                .0
                .into_iter()
                .map(|l| l.0)
                .filter(|l| l.len() >= 2)
                .collect()
        };
        Edge { ring, arc, landable }
    }

    /// The point of `pts` (a polyline) nearest `x`, its distance, and the index of its leg.
    fn nearest_on(pts: &[Coord<f64>], x: Coord<f64>) -> Option<(Coord<f64>, f64, usize)> {
        let mut best: Option<(Coord<f64>, f64, usize)> = None;
        for (i, w) in pts.windows(2).enumerate() {
            let q = crate::geom::closest_on_segment(x, w[0], w[1]);
            let d = dist(q, x);
            if best.is_none_or(|b| d < b.1) {
                best = Some((q, d, i));
            }
        }
        best
    }

    /// Arc length along the ring of `x` (a point on it) and its distance from the ring.
    fn arc_of(&self, x: Coord<f64>) -> Option<(f64, f64)> {
        let (q, d, i) = Self::nearest_on(&self.ring, x)?;
        Some((self.arc[i] + dist(self.ring[i], q), d))
    }
}

/// A point this close to a ring counts as on it, m (the clipped pieces' round-off).
const ON_EDGE_M: f64 = 1e-3;

impl RefillSpace {
    /// The free space of every part of `field` as the planner builds it (field part minus the
    /// obstacles grown by the clearance), in local metres.
    pub fn new(field: &Field, cfg: &PlanConfig) -> Result<RefillSpace> {
        let mut parts = Vec::new();
        let mut edges = Vec::new();
        for part in &field.boundary.0 {
            let sub = Field {
                boundary: MultiPolygon::new(vec![part.clone()]),
                obstacles: field.obstacles.clone(),
                no_spray: field.no_spray.clone(),
            };
            match crate::region::build(&sub, cfg.width_m, cfg.clearance_m) {
                Ok(r) => {
                    parts.push(FreeSpace::new(&r.outer, &r.keep_out)?);
                    edges.push(Edge::new(part.exterior(), &r.keep_out));
                }
                // A part with nothing to plan has no work to fly to either.
                Err(AgriError::Planning(_)) => {}
                Err(e) => return Err(e),
            }
        }
        Ok(RefillSpace { parts, edges, turn_radius_m: cfg.turn_radius_m })
    }

    /// A turn from `a`, flying along `u_in` (a unit vector), to `b`, flying on along `u_out`, in
    /// the free space: with a turn radius, the shortest free Dubins path (flown without stops,
    /// as the planner's own turns), else the straight line or, where that is not free, the
    /// shortest path. `None` when none of them is free.
    fn turn(&self, a: Coord<f64>, u_in: Coord<f64>, b: Coord<f64>, u_out: Coord<f64>) -> Option<Vec<Coord<f64>>> {
        use crate::path::turns::{dubins_csc, Pose};
        let all_free = |pts: &[Coord<f64>]| pts.windows(2).all(|w| self.free(w[0], w[1]));
        if self.turn_radius_m > 0.0 && dist(a, b) > crate::geom::SAME_POINT_M {
            let pose = |p: Coord<f64>, u: Coord<f64>| Pose { p, heading: u.y.atan2(u.x) };
            if let Some((_, pts)) =
                dubins_csc(pose(a, u_in), pose(b, u_out), self.turn_radius_m).into_iter().find(|(_, p)| all_free(p))
            {
                return Some(pts);
            }
        }
        let pts = if self.free(a, b) { vec![a, b] } else { self.path(a, b) };
        all_free(&pts).then_some(pts)
    }

    /// Where an aircraft working at `x` lands on the field's edge ([`Refill::Edge`]): the
    /// nearest point of the edge of the field part that holds `x` (of every part when none holds
    /// it) that lies out of every obstacle's clearance. `None` when no such edge point exists
    /// (obstacles cover the whole edge).
    pub fn landing(&self, x: Coord<f64>) -> Option<Coord<f64>> {
        let holding: Vec<usize> = (0..self.parts.len()).filter(|&i| self.parts[i].contains(x)).collect();
        let pool: Vec<usize> = if holding.is_empty() { (0..self.edges.len()).collect() } else { holding };
        let mut best: Option<(Coord<f64>, f64)> = None;
        for e in pool.iter().filter_map(|&i| self.edges.get(i)) {
            for piece in &e.landable {
                if let Some((q, d, _)) = Edge::nearest_on(piece, x) {
                    if best.is_none_or(|b| d < b.1) {
                        best = Some((q, d));
                    }
                }
            }
        }
        best.map(|b| b.0)
    }

    /// How far the ground crew drives from `a` to `b`, m: along the ring, the shorter way round,
    /// when both lie on the edge of one field part; else the straight line (between parts).
    pub fn crew_drive_m(&self, a: Coord<f64>, b: Coord<f64>) -> f64 {
        self.drive_between(a, self.edge_pos(a), b, self.edge_pos(b))
    }

    /// The ring of the part whose edge `c` lies on (to [`ON_EDGE_M`]), and the arc length of
    /// `c` along it.
    fn edge_pos(&self, c: Coord<f64>) -> Option<(usize, f64)> {
        self.edges
            .iter()
            .enumerate()
            .find_map(|(i, e)| e.arc_of(c).filter(|(_, d)| *d <= ON_EDGE_M).map(|(s, _)| (i, s)))
    }

    /// [`Self::crew_drive_m`] with the points' [`Self::edge_pos`] known.
    fn drive_between(&self, a: Coord<f64>, pa: Option<(usize, f64)>, b: Coord<f64>, pb: Option<(usize, f64)>) -> f64 {
        match (pa, pb) {
            (Some((ra, sa)), Some((rb, sb))) if ra == rb => {
                let total = self.edges.get(ra).and_then(|e| e.arc.last()).copied().unwrap_or(0.0);
                let along = (sa - sb).abs();
                along.min(total - along).max(0.0)
            }
            _ => dist(a, b),
        }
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
/// endurance): the [`Strategy::Optimised`] cut of [`cut`], with the refill of
/// [`Refill::from_config`]. With `cfg.refill` the plan's home becomes the refill point (every
/// sortie takes off and lands there); with `cfg.refill_edge` the plan has no home (each sortie
/// takes off where the one before landed).
pub fn cut_plan(plan: &mut Plan, field: &Field, cfg: &PlanConfig) -> Result<()> {
    let Some(limits) = Limits::from_config(cfg) else { return Ok(()) };
    cut_plan_with(plan, field, cfg, &limits)
}

/// [`cut_plan`] with `limits` instead of those of `cfg` (the refill, speeds and turn radius
/// still from `cfg`): the mission item budget ([`crate::mission::budget`]) cuts with a
/// shorter flight time than the battery's.
pub fn cut_plan_with(plan: &mut Plan, field: &Field, cfg: &PlanConfig, limits: &Limits) -> Result<()> {
    let limits = *limits;
    let started = std::time::Instant::now();
    let space = RefillSpace::new(field, cfg)?;
    let speeds = Speeds { spray: cfg.speed_mps, transit: cfg.transit_speed_mps, accel: cfg.accel_mps2 };
    let refill = Refill::from_config(cfg);
    cut(plan, &space, &limits, &speeds, refill, Strategy::Optimised)?;
    match refill {
        Refill::Point(r) => plan.home = Some(r),
        // Every sortie takes off where the one before landed: no one home for the missions.
        Refill::Edge { .. } => plan.home = None,
        Refill::Start => {}
    }
    plan.summary.plan_ms += started.elapsed().as_secs_f64() * 1e3;
    Ok(())
}

/// Cuts every aircraft's path of `plan` into sorties (see the module documentation): replaces
/// its segments and waypoints (each carrying its `sortie`) and fills `summary.sorties`.
/// `refill`: where the sorties land and take off again.
///
/// Errors: [`AgriError::Planning`] when some resume point cannot be reached and left again
/// within the flight time (the refill point is too far for the endurance);
/// [`AgriError::Limit`] beyond [`MAX_SORTIES`] sorties.
pub fn cut(
    plan: &mut Plan,
    space: &RefillSpace,
    limits: &Limits,
    speeds: &Speeds,
    refill: Refill,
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
        let site = match refill {
            Refill::Start => Refill::Point(start),
            other => other,
        };
        let t_start = t0.get(&vehicle).copied().unwrap_or(0.0);
        let Some(work) = Work::new(&segs, speeds, site, plan.width_m) else {
            // Nothing sprayed: one sortie, flown as planned.
            let w = waypoints(&segs, speeds, t_start);
            rows.push(row(vehicle, 0, &segs, &w, limits));
            segments.extend(segs);
            wps.extend(w);
            continue;
        };
        // Refused at once when even full sorties could not do the work in MAX_SORTIES (the
        // search would otherwise run that many layers before it gave up).
        let needed = work.sorties_needed(limits);
        if needed > MAX_SORTIES as f64 {
            return Err(AgriError::Limit(format!(
                "vehicle {vehicle}: the work needs more than {MAX_SORTIES} sorties (at least {:.0}): the tank or the endurance is too small for this field",
                needed.ceil()
            )));
        }
        let mut best = cut_work(&work, space, limits, strategy, vehicle, speeds, t_start)?;
        // Rows longer than a tank's spray, refilled on the edge: the folded and the banded work
        // orders too, each kept when it has fewer sorties or as many and a shorter mission (the
        // fastest cut: when it is faster).
        let others: Vec<Vec<Segment>> = match (refill, strategy) {
            (Refill::Edge { .. }, Strategy::Optimised | Strategy::Fastest) => [
                fold::fold_rows(&segs, space, limits, speeds, plan.width_m),
                bands::band_rows(&segs, space, limits, speeds, plan.width_m),
            ]
            .into_iter()
            .flatten()
            .collect(),
            _ => Vec::new(),
        };
        for f in others.iter().filter_map(|f| Work::new(f, speeds, site, plan.width_m)) {
            if let Ok(other) = cut_work(&f, space, limits, strategy, vehicle, speeds, t_start) {
                if better(strategy, &other, &best) {
                    best = other;
                }
            }
        }
        let (s, w, rs) = best;
        segments.extend(s);
        wps.extend(w);
        rows.extend(rs);
    }
    plan.segments = segments;
    plan.waypoints = wps;
    plan.summary.sorties = Some(rows);
    Ok(())
}

/// Cuts `work` with `strategy` and builds its sorties within `limits`. The sum of times of the
/// cut and the time model's agree to round-off; should they still differ, the cut is made again
/// with the excess kept free.
fn cut_work(
    work: &Work,
    space: &RefillSpace,
    limits: &Limits,
    strategy: Strategy,
    vehicle: u32,
    speeds: &Speeds,
    t_start: f64,
) -> Result<Built> {
    let mut lim = *limits;
    for _ in 0..3 {
        let (s, w, rs) = best_build(work, space, &lim, strategy, vehicle, speeds, t_start, limits)?;
        if rs.iter().any(|x| x.volume_l > limits.tank_l * (1.0 + VOLUME_REL_EPS)) {
            return Err(AgriError::Internal(format!("vehicle {vehicle}: a sortie's volume overruns the tank")));
        }
        let excess = rs.iter().map(|x| x.flight_time_s - limits.flight_s).fold(f64::NEG_INFINITY, f64::max);
        if excess <= 0.0 {
            return Ok((s, w, rs));
        }
        lim.flight_s -= excess + 1e-3;
    }
    Err(AgriError::Internal(format!("vehicle {vehicle}: the sorties' flight times overrun the limit")))
}

/// Cuts `work` with `strategy` and builds its sorties. The optimiser's Pareto front (work done
/// against time) is a heuristic: a state further along the work is not always better placed for
/// the next sorties (its resume point may lie far from the refill point), so it can end with more
/// sorties or a longer mission than flying each sortie until a limit. [`Strategy::Optimised`]
/// therefore also cuts greedily and keeps the better of the two (fewer sorties, then less time);
/// [`Strategy::Fastest`] keeps the quicker of the two.
#[allow(clippy::too_many_arguments)]
fn best_build(
    work: &Work,
    space: &RefillSpace,
    lim: &Limits,
    strategy: Strategy,
    vehicle: u32,
    speeds: &Speeds,
    t_start: f64,
    limits: &Limits,
) -> Result<Built> {
    let built = |s: Strategy, loose: bool| -> Result<_> {
        let cuts = work.plan_cuts(space, lim, s, loose)?;
        Ok(work.build(&cuts, space, vehicle, speeds, t_start, limits))
    };
    let mut mine = built(strategy, false)?;
    if strategy == Strategy::Greedy {
        return Ok(mine);
    }
    // More sorties than the tank or the work's flight time needs: try cuts that split a strip's
    // overlap with itself too, kept only when they save a sortie (the fastest cut: when faster).
    if mine.2.len() > work.sorties_at_least(lim) {
        if let Ok(loose) = built(strategy, true) {
            let saves = match strategy {
                Strategy::Fastest => end_time(&loose) < end_time(&mine),
                _ => loose.2.len() < mine.2.len(),
            };
            if saves {
                mine = loose;
            }
        }
    }
    let Ok(greedy) = built(Strategy::Greedy, false) else { return Ok(mine) };
    Ok(if better(strategy, &greedy, &mine) { greedy } else { mine })
}

/// An aircraft's sorties as built: segments, waypoints, summary rows.
type Built = (Vec<Segment>, Vec<Waypoint>, Vec<SortieSummary>);

/// When the last of `b`'s waypoints is flown, s.
fn end_time(b: &Built) -> f64 {
    b.1.iter().map(|w| w.t_s).fold(f64::NEG_INFINITY, f64::max)
}

/// True when `strategy` prefers `a` to `b`: fewer sorties, then an earlier end; with
/// [`Strategy::Fastest`], an earlier end.
fn better(strategy: Strategy, a: &Built, b: &Built) -> bool {
    match strategy {
        Strategy::Fastest => end_time(a) < end_time(b),
        _ => (a.2.len(), end_time(a)) < (b.2.len(), end_time(b)),
    }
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

/// True when every sortie of `rows` fits `limits` (the volume to a relative 1e-9, round-off of
/// the lengths).
pub fn within_limits(rows: &[SortieSummary], limits: &Limits) -> bool {
    rows.iter().all(|r| r.volume_l <= limits.tank_l * (1.0 + VOLUME_REL_EPS) && r.flight_time_s <= limits.flight_s)
}

#[cfg(test)]
mod tests;
