//! The work of one aircraft as the cut sees it: its legs, positions along it, the time model's
//! terms summed leg by leg, where a cut may fall, and the sorties' segments and waypoints.

use super::{row, Built, Limits, Refill, RefillSpace, CUT_CLEAR_M, JOIN_ANGLE_RAD, LOCAL_WIDTHS, OVERLAP_EPS_M2};
use crate::geom::{dist, SAME_POINT_M};
use crate::path::timing::{corner_s, waypoints, Speeds};
use crate::path::{Segment, SegmentKind};
use geo::Coord;
use std::rc::Rc;

/// One leg of the work: a straight piece of a segment.
#[derive(Debug, Clone, Copy)]
pub(super) struct Leg {
    pub(super) a: Coord<f64>,
    pub(super) b: Coord<f64>,
    pub(super) len: f64,
    /// Speed of the time model, m/s.
    pub(super) v: f64,
    /// Unit direction a → b.
    pub(super) u: Coord<f64>,
    pub(super) kind: SegmentKind,
    /// Index of its segment in the aircraft's path.
    pub(super) seg: usize,
    /// Its segment's rate ([`Segment::rate_l_ha`]).
    pub(super) rate: Option<f64>,
    /// Volume per metre of spray over the plan's rate: the segment's rate / the base rate (1
    /// without one).
    pub(super) dose: f64,
}

/// A point of the work: `off` metres into leg `leg`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Pos {
    pub(super) leg: usize,
    pub(super) off: f64,
}

/// A gap between two spray lines: where the first ends and the next starts.
#[derive(Debug, Clone, Copy)]
pub(super) struct Gap {
    pub(super) end: Pos,
    pub(super) res: Pos,
}

/// A flight between the refill point and a point: the path from the refill point (flown
/// reversed on the way back), its legs' time at the transit speed plus the slowing at its bends
/// (no take-off or landing), and the direction of its last leg.
#[derive(Debug, Clone)]
pub(super) struct Route {
    pub(super) pts: Rc<Vec<Coord<f64>>>,
    pub(super) time: f64,
    pub(super) last: Coord<f64>,
    /// No leg at all: the point is the refill point.
    pub(super) empty: bool,
    /// With [`Refill::Edge`]: the field ring the route starts on and the arc length of its start
    /// along it (for the crew's drive).
    pub(super) edge: Option<(usize, f64)>,
}

impl Route {
    pub(super) fn new(pts: Vec<Coord<f64>>, v: f64, accel: f64) -> Route {
        let (mut time, mut last, mut empty) = (0.0, Coord { x: 0.0, y: 0.0 }, true);
        for w in pts.windows(2) {
            let l = dist(w[0], w[1]);
            if l > 0.0 {
                let u = Coord { x: (w[1].x - w[0].x) / l, y: (w[1].y - w[0].y) / l };
                if !empty {
                    time += corner_s(last, v, u, v, accel);
                }
                empty = false;
                time += l / v;
                last = u;
            }
        }
        Route { pts: Rc::new(pts), time, last, empty, edge: None }
    }

    pub(super) fn end(&self) -> Option<Coord<f64>> {
        self.pts.last().copied()
    }
}

/// One sortie as cut: resume and end positions, the routes out and back.
pub(super) struct Sortie {
    pub(super) res: Pos,
    pub(super) end: Pos,
    pub(super) out: Route,
    pub(super) back: Route,
}

/// One aircraft's work, ready for cutting.
pub(super) struct Work {
    pub(super) legs: Vec<Leg>,
    /// Flight time before leg i (Σ len / v), n + 1 entries.
    pub(super) fly: Vec<f64>,
    /// Stop time at the vertices up to the start of leg i (vertex k joins legs k − 1 and k).
    pub(super) stops: Vec<f64>,
    /// Spray length before leg i, each leg's length × its dose ([`Leg::dose`]: the metres of
    /// spray at the base rate that hold its volume), n + 1 entries.
    pub(super) sprayed: Vec<f64>,
    /// Path length before leg i, n + 1 entries.
    pub(super) along: Vec<f64>,
    /// Gaps between spray lines, in flight order.
    pub(super) gaps: Vec<Gap>,
    /// How far a cut keeps from the start and from the end of each leg, m.
    pub(super) clear: Vec<(f64, f64)>,
    /// First and last leg of each leg's line (segment).
    pub(super) line_of: Vec<(usize, usize)>,
    /// The leg's line is closed (ends where it starts) and the strips of its two ends overlap
    /// near that seam: any cut in it splits that overlap between two lines.
    pub(super) closed_bent: Vec<bool>,
    /// Half the spray width, m.
    pub(super) half_w: f64,
    /// Where sorties land: a point, or the field's edge (never [`Refill::Start`]).
    pub(super) refill: Refill,
    /// Transit speed, m/s.
    pub(super) vt: f64,
    pub(super) accel: f64,
}

impl Work {
    /// The work of the path `segs` (from its first spray leg to its last); `None` without any.
    /// `base_l_ha` is the rate [`Limits::l_per_m`] counts with: a spray line at another rate
    /// ([`Segment::rate_l_ha`]) counts its length × its rate / `base_l_ha` in [`Work::sprayed`].
    pub(super) fn new(segs: &[Segment], speeds: &Speeds, refill: Refill, width: f64, base_l_ha: f64) -> Option<Work> {
        let mut legs = Vec::new();
        for (si, s) in segs.iter().enumerate() {
            let v = speeds.of_segment(s).max(1e-3);
            let dose = s.rate_l_ha.map_or(1.0, |r| r / base_l_ha);
            for w in s.points.windows(2) {
                let len = dist(w[0], w[1]);
                if len > 0.0 {
                    let u = Coord { x: (w[1].x - w[0].x) / len, y: (w[1].y - w[0].y) / len };
                    legs.push(Leg { a: w[0], b: w[1], len, v, u, kind: s.kind, seg: si, rate: s.rate_l_ha, dose });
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
            sprayed[i + 1] = sprayed[i] + if l.kind == SegmentKind::Spray { l.len * l.dose } else { 0.0 };
            along[i + 1] = along[i] + l.len;
            if i > 0 {
                let p = &legs[i - 1];
                stops[i] = stops[i - 1] + corner_s(p.u, p.v, l.u, l.v, accel);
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

    /// The sorties the work needs at least, unrounded: max(volume / tank, flight time of the
    /// work / flight time allowed).
    pub(super) fn sorties_needed(&self, lim: &Limits) -> f64 {
        let n = self.legs.len();
        let by_volume = self.sprayed[n] * lim.l_per_m / lim.tank_l;
        let by_time = self.fly[n] / lim.flight_s;
        by_volume.max(by_time)
    }

    /// A lower bound of the number of sorties: ⌈[`Self::sorties_needed`]⌉, at least 1.
    pub(super) fn sorties_at_least(&self, lim: &Limits) -> usize {
        // A saturating cast: with a flight time cut down to nothing the bound is huge, or NaN
        // (then 0), and the floor of 1 holds.
        (self.sorties_needed(lim).ceil() as usize).max(1)
    }

    pub(super) fn finish(&self) -> Pos {
        let leg = self.legs.len() - 1;
        Pos { leg, off: self.legs[leg].len }
    }

    pub(super) fn point(&self, p: Pos) -> Coord<f64> {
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

    pub(super) fn along_at(&self, p: Pos) -> f64 {
        self.along[p.leg] + p.off
    }

    pub(super) fn fly_at(&self, p: Pos) -> f64 {
        self.fly[p.leg] + p.off / self.legs[p.leg].v
    }

    pub(super) fn spray_at(&self, p: Pos) -> f64 {
        let l = &self.legs[p.leg];
        self.sprayed[p.leg] + if l.kind == SegmentKind::Spray { p.off * l.dose } else { 0.0 }
    }

    /// Take-off, flight out along `out` and the stop onto the work at `p`, s.
    pub(super) fn head(&self, p: Pos, out: &Route) -> f64 {
        let lp = &self.legs[p.leg];
        if out.empty {
            lp.v / (2.0 * self.accel)
        } else {
            self.vt / (2.0 * self.accel) + out.time + corner_s(out.last, self.vt, lp.u, lp.v, self.accel)
        }
    }

    /// Flight time of the sortie that resumes at `p` (a leg start or inside a leg) and ends at
    /// `q` (inside a leg or at its end), flying out along `out` and back along `back` reversed:
    /// the time model's terms, summed leg by leg and stop by stop.
    pub(super) fn sortie_time(&self, p: Pos, q: Pos, out: &Route, back: &Route) -> f64 {
        let lq = &self.legs[q.leg];
        let a2 = 2.0 * self.accel;
        let body = self.fly_at(q) - self.fly_at(p) + self.stops[q.leg] - self.stops[p.leg];
        let back_first = Coord { x: -back.last.x, y: -back.last.y };
        let tail = if back.empty {
            lq.v / a2
        } else {
            corner_s(lq.u, lq.v, back_first, self.vt, self.accel) + back.time + self.vt / a2
        };
        self.head(p, out) + body + tail
    }

    /// The cut point `q` moved back, if needed, into a spray line and clear of its leg's ends
    /// ([`CUT_CLEAR_M`], more at bends); `None` when there is no such point from the start.
    pub(super) fn clear_of_vertices(&self, mut q: Pos) -> Option<Pos> {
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
    pub(super) fn points_before(&self, q: Pos, reach: f64) -> Vec<Coord<f64>> {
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
    pub(super) fn points_after(&self, q: Pos, reach: f64) -> Vec<Coord<f64>> {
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
    pub(super) fn strips_overlap(half_w: f64, a: Vec<Coord<f64>>, b: Vec<Coord<f64>>) -> bool {
        use geo::algorithm::buffer::{BufferStyle, LineCap, LineJoin};
        use geo::{Area, BooleanOps, Buffer, LineString};
        let style = || BufferStyle::new(half_w).line_cap(LineCap::Butt).line_join(LineJoin::Round(JOIN_ANGLE_RAD));
        let a = LineString::new(a).buffer_with_style(style());
        let b = LineString::new(b).buffer_with_style(style());
        a.intersection(&b).unsigned_area() > OVERLAP_EPS_M2
    }

    /// True when cutting the line at `q` makes the strips of its two pieces overlap within
    /// [`LOCAL_WIDTHS`] spray widths of the cut.
    pub(super) fn cut_overlaps(&self, q: Pos) -> bool {
        let Some(&(f, l)) = self.line_of.get(q.leg) else { return false };
        if f == l {
            return false;
        }
        let reach = LOCAL_WIDTHS * 2.0 * self.half_w;
        Self::strips_overlap(self.half_w, self.points_before(q, reach), self.points_after(q, reach))
    }

    /// `q` moved back along the work by `dt` seconds of flight (not before `p`).
    pub(super) fn back_by(&self, mut q: Pos, mut dt: f64, p: Pos) -> Pos {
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

    /// How long an aircraft that took off along `out` and lands after `flight_s` along `back`
    /// waits on the ground for its crew ([`Refill::Edge`]; 0 otherwise), s.
    pub(super) fn crew_wait(&self, space: &RefillSpace, out: &Route, back: &Route, flight_s: f64) -> f64 {
        let Refill::Edge { crew_speed_mps } = self.refill else { return 0.0 };
        let (Some(&a), Some(&b)) = (out.pts.first(), back.pts.first()) else { return 0.0 };
        (space.drive_between(a, out.edge, b, back.edge) / crew_speed_mps - flight_s).max(0.0)
    }

    /// The work's segments from `p` to `q`, the pieces of each original segment.
    pub(super) fn extract(&self, p: Pos, q: Pos, vehicle: u32, sortie: u32) -> Vec<Segment> {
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
                    out.push(Segment { kind: l.kind, vehicle, sortie, points: vec![a, b], rate_l_ha: l.rate });
                    cur_seg = l.seg;
                }
            }
        }
        out
    }

    /// The sorties' segments, waypoints (from `t_start`, `refill_s` on the ground between two)
    /// and summary rows. With [`Refill::Edge`] the refill starts only once the crew, driving
    /// along the edge from the sortie's take-off point, has reached its landing point.
    pub(super) fn build(
        &self,
        cuts: &[Sortie],
        space: &RefillSpace,
        vehicle: u32,
        speeds: &Speeds,
        t_start: f64,
        limits: &Limits,
    ) -> Built {
        let (mut segs, mut wps, mut rows) = (Vec::new(), Vec::new(), Vec::new());
        let mut t = t_start;
        for (k, c) in cuts.iter().enumerate() {
            let sortie = u32::try_from(k).unwrap_or(u32::MAX);
            let mut s = Vec::new();
            let transit = |points: Vec<Coord<f64>>| Segment {
                kind: SegmentKind::Transit,
                vehicle,
                sortie,
                points,
                rate_l_ha: None,
            };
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
            let (took_off, landed) = (w.first().map_or(t, |x| x.t_s), w.last().map_or(t, |x| x.t_s));
            t = landed + self.crew_wait(space, &c.out, &c.back, landed - took_off) + limits.refill_s;
            segs.extend(s);
            wps.extend(w);
        }
        Built { segments: segs, waypoints: wps, sorties: rows }
    }
}
