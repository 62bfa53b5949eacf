//! Folded rows: a work order for sorties refilled along the field's edge, where rows are longer
//! than what a tank sprays. Three rows at a time are flown folded, row pieces out of turn, so that
//! a sortie that resumed deep in the field (deeper than [`FOLD_DEPTH_SHARE`] of the distance its
//! spare flight time covers) runs out of spray at the edge instead of deep in the next row, where
//! the flights out and back would leave spray in the tank. The cut is made on every work order and
//! the best kept ([`super::cut`]); the fold's steps: docs/sorties.md (work orders).

use super::rows::{back_and_forth, tank_and_spare, unit, TankPhase};
use super::{Limits, RefillSpace};
use crate::geom::dist;
use crate::path::timing::Speeds;
use crate::path::{Segment, SegmentKind};
use geo::Coord;

/// A fold is made where the sortie in progress resumed deeper than this share of the distance
/// its spare flight time covers at the transit speed. On a model field (rows 2.56 km, a 20 L
/// tank at 20 L/ha, 12 min at 20 % reserve) shares from 0.3 to 0.5 cut the tanks left unused
/// from 7.5 to under 1; below 0.2 folds are made where they do not help.
pub const FOLD_DEPTH_SHARE: f64 = 0.4;

/// A fold keeps this far from a row's ends, m, and folds shorter than this are not made.
const FOLD_MARGIN_M: f64 = 1.0;

/// The work order `segs` (one aircraft's path, local metres) with its rows folded where that
/// lets a sortie end at the edge; `None` when no fold is made (no tank and battery both, no spare
/// flight time, no row longer than what is left in the tank).
pub(super) fn fold_rows(
    segs: &[Segment],
    space: &RefillSpace,
    lim: &Limits,
    speeds: &Speeds,
    width: f64,
) -> Option<Vec<Segment>> {
    let (tank_m, spare_s) = tank_and_spare(lim, speeds, width)?;
    let deep = FOLD_DEPTH_SHARE * speeds.transit * spare_s;
    let depth = |p: Coord<f64>| space.landing(p).map_or(0.0, |q| dist(p, q));
    let mut sim = TankPhase::new(tank_m);
    let mut out: Vec<Segment> = Vec::with_capacity(segs.len() + 16);
    let mut folds = 0usize;
    let mut i = 0;
    while i < segs.len() {
        let s = &segs[i];
        // The rows are only looked at where a fold is wanted (Fold::at copies two segments).
        let left = tank_m - sim.used();
        if sim.resumed_at() > deep && left >= 2.0 * FOLD_MARGIN_M {
            if let Some(pieces) = Fold::at(segs, i, width).and_then(|f| f.pieces(left, space)) {
                for p in pieces {
                    sim.push(&mut out, Segment { vehicle: s.vehicle, sortie: s.sortie, ..p }, &depth);
                }
                folds += 1;
                i += 6;
                continue;
            }
        }
        sim.push(&mut out, s.clone(), &depth);
        i += 1;
    }
    (folds > 0).then_some(out)
}

/// Three rows of a back-and-forth, the turns between them and the turn to the fourth row:
/// `segs[i..i + 6]` = row j, turn, row j+1, turn, row j+2, turn; `segs[i + 6]` = row j+3.
struct Fold {
    /// Row j: from X to X̄.
    r0: (Coord<f64>, Coord<f64>),
    /// Row j+1: from X̄ to X.
    r1: (Coord<f64>, Coord<f64>),
    /// The turn from row j+1 to row j+2 at X, kept.
    t1: Segment,
    /// Row j+2: from X to X̄.
    r2: Segment,
    /// Where row j+3 starts.
    next: Coord<f64>,
}

impl Fold {
    /// The rows starting at `segs[i]` when they are a back-and-forth of straight rows `width`
    /// apart ([`back_and_forth`]), each longer than two fold margins, followed by a fourth.
    fn at(segs: &[Segment], i: usize, width: f64) -> Option<Fold> {
        let long = |a: Coord<f64>, b: Coord<f64>| dist(a, b) > 2.0 * FOLD_MARGIN_M;
        let &[r0, r1, r2] = back_and_forth(segs, i, width, 3, &long).as_slice() else { return None };
        // And the turn from row j+2 on to a fourth spray line, of the same aircraft.
        let (t2, next) = (segs.get(i + 5)?, segs.get(i + 6)?);
        let joined = t2.kind == SegmentKind::Turn
            && next.kind == SegmentKind::Spray
            && t2.vehicle == segs[i].vehicle
            && next.vehicle == segs[i].vehicle
            && t2.points.first() == Some(&r2.1)
            && t2.points.last() == next.points.first();
        joined.then_some(Fold { r0, r1, t1: segs[i + 3].clone(), r2: segs[i + 4].clone(), next: *next.points.first()? })
    }

    /// The folded pieces, the fold placed so that the spray from X to it along row j and back
    /// along row j+1 is `left` metres; `None` when the fold falls within [`FOLD_MARGIN_M`] of a
    /// row's end or a new turn is not free.
    fn pieces(&self, left: f64, space: &RefillSpace) -> Option<Vec<Segment>> {
        let (a0, b0) = self.r0;
        let (a1, b1) = self.r1;
        let len0 = dist(a0, b0);
        let u = unit(a0, b0)?;
        // Row j+1's X end lies `lead` before row j's along the rows (ends on a slanted edge).
        let lead = (a0.x - b1.x) * u.x + (a0.y - b1.y) * u.y;
        let m = (left - lead) / 2.0;
        if !(FOLD_MARGIN_M..=len0 - FOLD_MARGIN_M).contains(&m) {
            return None;
        }
        let p0 = Coord { x: a0.x + u.x * m, y: a0.y + u.y * m };
        // The foot of p0 on row j+1, measured from its X end b1 along row j+1's own direction
        // (row j+1 runs X̄ → X; rows within PARALLEL_DOT of parallel need not be exactly so).
        let len1 = dist(a1, b1);
        let u1 = unit(b1, a1)?;
        let t = (p0.x - b1.x) * u1.x + (p0.y - b1.y) * u1.y;
        if !(FOLD_MARGIN_M..=len1 - FOLD_MARGIN_M).contains(&t) {
            return None;
        }
        let p1 = Coord { x: b1.x + u1.x * t, y: b1.y + u1.y * t };
        let spray =
            |a, b| Segment { kind: SegmentKind::Spray, vehicle: 0, sortie: 0, points: vec![a, b], rate_l_ha: None };
        // Every new turn is a U-turn between rows j (along u) and j+1 (against it).
        let back = Coord { x: -u.x, y: -u.y };
        let turn = |a: Coord<f64>, b: Coord<f64>, u_in: Coord<f64>, u_out: Coord<f64>| -> Option<Segment> {
            let points = space.turn(a, u_in, b, u_out)?;
            Some(Segment { kind: SegmentKind::Turn, vehicle: 0, sortie: 0, points, rate_l_ha: None })
        };
        let x_bar2 = *self.r2.points.last()?;
        Some(vec![
            spray(a0, p0),
            turn(p0, p1, u, back)?,
            spray(p1, b1),
            self.t1.clone(),
            self.r2.clone(),
            turn(x_bar2, a1, u, back)?,
            spray(a1, p1),
            turn(p1, p0, back, u)?,
            spray(p0, b0),
            turn(b0, self.next, u, back)?,
        ])
    }
}
