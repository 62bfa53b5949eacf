//! Rows in three bands: a work order for sorties refilled along the field's edge, where rows are
//! longer than a tank's spray but short enough for a sortie to fly out to a piece in the middle of
//! one and back. A run of rows is split across into an edge band, middle pieces of just under a
//! tank's spray (a sortie each) and the other edge band, so that no cut lies deeper than a band,
//! which folds ([`super::fold`]) cannot ensure past their fold. The cut is made on every work order
//! and the best kept ([`super::cut`]); the bands' rules: docs/sorties.md (work orders).

use super::rows::{back_and_forth, tank_and_spare, unit, TankPhase};
use super::{Limits, RefillSpace};
use crate::geom::dist;
use crate::path::timing::Speeds;
use crate::path::{Segment, SegmentKind};
use geo::Coord;

/// A stub keeps at least this long, m.
const STUB_MIN_M: f64 = 2.0;

/// A middle piece is this share of a tank's spray: a hair shorter, so that the sortie flying it
/// ends at its end, not a round-off short of it.
const MIDDLE_SHARE: f64 = 1.0 - 1e-9;

/// Rows are banded where the straight flights from the edge to a middle piece's ends (placed
/// evenly) take at most this share of the spare flight time (flight time less a tank's spray
/// time) at the transit speed.
const SPARE_SHARE: f64 = 0.8;

/// Fewest rows in a run worth banding.
const MIN_ROWS: usize = 3;

/// The work order `segs` (one aircraft's path, local metres) with its runs of long rows banded;
/// `None` when no run is.
pub(super) fn band_rows(
    segs: &[Segment],
    space: &RefillSpace,
    lim: &Limits,
    speeds: &Speeds,
    width: f64,
) -> Option<Vec<Segment>> {
    let (tank_m, spare_s) = tank_and_spare(lim, speeds, width)?;
    let middle = tank_m * MIDDLE_SHARE;
    let max_reach = SPARE_SHARE * spare_s * speeds.transit;
    let depth = |p: Coord<f64>| space.landing(p).map_or(0.0, |q| dist(p, q));
    let mut sim = TankPhase::new(tank_m);
    // A row is banded where its middle piece, placed evenly, lies within reach: the flights to
    // its two ends and back fit the spare time's share.
    let reachable = |a: Coord<f64>, b: Coord<f64>| {
        let len = dist(a, b);
        let Some(u) = unit(a, b) else { return false };
        let e = len - middle;
        let at = |d: f64| Coord { x: a.x + u.x * d, y: a.y + u.y * d };
        e >= 2.0 * STUB_MIN_M && depth(at(0.5 * e)) + depth(at(0.5 * e + middle)) <= max_reach
    };
    let mut out: Vec<Segment> = Vec::with_capacity(segs.len() + 16);
    let mut runs = 0usize;
    let mut i = 0;
    while i < segs.len() {
        // A run is banded or, where a new turn is not free, kept as it is; either way it is not
        // looked at again from its second row on.
        let (take, banded) = match Run::at(segs, i, width, &reachable) {
            Some(run) => {
                let n = 2 * run.rows.len() - 1;
                (n, run.pieces(segs, tank_m - sim.used(), tank_m, middle, space))
            }
            None => (1, None),
        };
        runs += usize::from(banded.is_some());
        let (vehicle, sortie) = (segs[i].vehicle, segs[i].sortie);
        let pieces = banded.unwrap_or_else(|| segs[i..(i + take).min(segs.len())].to_vec());
        for p in pieces {
            sim.push(&mut out, Segment { vehicle, sortie, ..p }, &depth);
        }
        i += take;
    }
    (runs > 0).then_some(out)
}

/// A run of back-and-forth rows: `segs[i]`, `segs[i + 2]`, … (straight, `width` apart, each
/// `reachable`: longer than a middle piece by two stubs, its middle piece within reach), joined
/// by the turns `segs[i + 1]`, `segs[i + 3]`, …; an odd number of them, at least [`MIN_ROWS`].
struct Run {
    /// The index of its first row in the path.
    start: usize,
    /// Each row: start, end.
    rows: Vec<(Coord<f64>, Coord<f64>)>,
}

impl Run {
    fn at(segs: &[Segment], i: usize, width: f64, reachable: &dyn Fn(Coord<f64>, Coord<f64>) -> bool) -> Option<Run> {
        let mut rows = back_and_forth(segs, i, width, usize::MAX, reachable);
        if rows.len().is_multiple_of(2) {
            rows.pop();
        }
        (rows.len() >= MIN_ROWS).then_some(Run { start: i, rows })
    }

    /// The banded pieces, the A stubs summing to `left` (what the tank holds on entering the
    /// run) plus whole tanks (`tank_m` of spray each), as near the even split of each row's
    /// excess as that allows; `None` when a stub would be shorter than [`STUB_MIN_M`] or a new
    /// turn is not free.
    fn pieces(
        &self,
        segs: &[Segment],
        left: f64,
        tank_m: f64,
        middle: f64,
        space: &RefillSpace,
    ) -> Option<Vec<Segment>> {
        let n = self.rows.len();
        let excess: Vec<f64> = self.rows.iter().map(|r| dist(r.0, r.1) - middle).collect();
        let (lo, hi) = (n as f64 * STUB_MIN_M, excess.iter().map(|e| e - STUB_MIN_M).sum::<f64>());
        let even = 0.5 * excess.iter().sum::<f64>();
        // The A band's spray: `left` plus k tanks, the k nearest the even split within [lo, hi].
        let k = ((even - left) / tank_m).round();
        let target = [k, k - 1.0, k + 1.0]
            .into_iter()
            .map(|k| left + k.max(0.0) * tank_m)
            .filter(|t| (lo..=hi).contains(t))
            .min_by(|a, b| (a - even).abs().total_cmp(&(b - even).abs()))
            .unwrap_or(even);
        // Each row's A stub: the even split shifted by the same share of its room (half its
        // excess less a stub) either way.
        let shift = target - even;
        let room: f64 = excess.iter().map(|e| 0.5 * e - STUB_MIN_M).sum();
        if !(room > 0.0) {
            return None;
        }
        let f = crate::geom::clamp_soft(shift / room, -1.0, 1.0);
        let a_stub: Vec<f64> = excess.iter().map(|e| 0.5 * e + f * (0.5 * e - STUB_MIN_M)).collect();
        // Each row's direction, and its points at distance d from its A end (odd rows, index 0,
        // 2, …: the start).
        let dir: Vec<Coord<f64>> = self.rows.iter().map(|&(p, q)| unit(p, q)).collect::<Option<_>>()?;
        let a_end = |r: usize| if a_to_b(r) { self.rows[r].0 } else { self.rows[r].1 };
        let b_end = |r: usize| if a_to_b(r) { self.rows[r].1 } else { self.rows[r].0 };
        let at = |r: usize, d: f64| {
            let (from, s) = (a_end(r), if a_to_b(r) { d } else { -d });
            Coord { x: from.x + dir[r].x * s, y: from.y + dir[r].y * s }
        };
        let a_in: Vec<Coord<f64>> = (0..n).map(|r| at(r, a_stub[r])).collect();
        let b_in: Vec<Coord<f64>> = (0..n).map(|r| at(r, a_stub[r] + middle)).collect();
        let spray =
            |a, b| Segment { kind: SegmentKind::Spray, vehicle: 0, sortie: 0, points: vec![a, b], rate_l_ha: None };
        // A turn from row r's piece ending at `a` to row k's piece starting at `b`, each flown in
        // its row's direction.
        let turn = |a: Coord<f64>, r: usize, b: Coord<f64>, k: usize| -> Option<Segment> {
            let points = space.turn(a, dir[r], b, dir[k])?;
            Some(Segment { kind: SegmentKind::Turn, vehicle: 0, sortie: 0, points, rate_l_ha: None })
        };
        // The run's own turns: the one after row r joins its end to row r + 1's start.
        let own_turn = |r: usize| segs.get(self.start + 2 * r + 1).cloned();
        let mut out = Vec::with_capacity(6 * n);
        // 1. The A band, rows 1..N: inward on odd rows, outward on even ones.
        for r in 0..n {
            if a_to_b(r) {
                out.push(spray(a_end(r), a_in[r]));
                if r + 1 < n {
                    out.push(turn(a_in[r], r, a_in[r + 1], r + 1)?);
                }
            } else {
                out.push(spray(a_in[r], a_end(r)));
                out.push(own_turn(r)?);
            }
        }
        // 2. The middle pieces, rows N..1 (row N is odd: it starts where the A band ended).
        for r in (0..n).rev() {
            if a_to_b(r) {
                out.push(spray(a_in[r], b_in[r]));
                if r > 0 {
                    out.push(turn(b_in[r], r, b_in[r - 1], r - 1)?);
                }
            } else {
                out.push(spray(b_in[r], a_in[r]));
                out.push(turn(a_in[r], r, a_in[r - 1], r - 1)?);
            }
        }
        // 3. The B band, rows 1..N: outward on odd rows, inward on even ones.
        for r in 0..n {
            if a_to_b(r) {
                out.push(spray(b_in[r], b_end(r)));
                if r + 1 < n {
                    out.push(own_turn(r)?);
                }
            } else {
                out.push(spray(b_end(r), b_in[r]));
                out.push(turn(b_in[r], r, b_in[r + 1], r + 1)?);
            }
        }
        Some(out)
    }
}

/// True for the rows (by index in a run, from 0) flown from end A to end B: rows 1, 3, … of the
/// run.
fn a_to_b(r: usize) -> bool {
    r.is_multiple_of(2)
}
