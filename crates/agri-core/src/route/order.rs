//! Order of visits: headland loops and cells, greedily nearest first, with the entry corner of
//! each cell chosen among its four (bottom or top row first, left or right end first).

use crate::geom::dist;
use crate::swath::RowCell;
use geo::Coord;

/// How a cell is entered.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Entry {
    /// Index of the cell.
    pub cell: usize,
    /// Rows are flown top to bottom.
    pub from_top: bool,
    /// The first row is flown right to left.
    pub first_leftward: bool,
}

/// The rows of a cell in flight order, each with its direction (true = leftward).
pub fn row_order(cell: &RowCell, e: Entry) -> Vec<(usize, bool)> {
    let n = cell.rows.len();
    (0..n)
        .map(|k| {
            let i = if e.from_top { n - 1 - k } else { k };
            (i, e.first_leftward ^ (k % 2 == 1))
        })
        .collect()
}

/// Entry and exit points of a cell flown as `e` (sweep frame).
pub fn entry_exit(cell: &RowCell, e: Entry) -> Option<(Coord<f64>, Coord<f64>)> {
    let order = row_order(cell, e);
    let (fi, fl) = *order.first()?;
    let (li, ll) = *order.last()?;
    let f = &cell.rows[fi];
    let l = &cell.rows[li];
    let start = Coord { x: if fl { f.x1 } else { f.x0 }, y: f.y };
    let end = Coord { x: if ll { l.x0 } else { l.x1 }, y: l.y };
    Some((start, end))
}

/// Greedy nearest-first order of the cells from `start`.
pub fn order_cells(cells: &[RowCell], start: Option<Coord<f64>>) -> Vec<Entry> {
    let corners = [(false, false), (false, true), (true, false), (true, true)];
    greedy(cells, start, &corners, |_, _| true, |_| 0.0)
}

/// Greedy order of the cells from `start`: each time the nearest entry (among the `entries`,
/// `(from_top, first_leftward)` pairs, tried in their order) of a cell not yet flown that
/// `free(cell, done)` lets go next; without a position, the least `first(entry point)`.
fn greedy(
    cells: &[RowCell],
    start: Option<Coord<f64>>,
    entries: &[(bool, bool)],
    free: impl Fn(usize, &[bool]) -> bool,
    first: impl Fn(Coord<f64>) -> f64,
) -> Vec<Entry> {
    let mut done = vec![false; cells.len()];
    let mut out = Vec::with_capacity(cells.len());
    let mut pos = start;
    for _ in 0..cells.len() {
        let mut best: Option<(f64, Entry, Coord<f64>)> = None;
        for (ci, c) in cells.iter().enumerate() {
            if done[ci] || !free(ci, &done) {
                continue;
            }
            for &(from_top, first_leftward) in entries {
                let e = Entry { cell: ci, from_top, first_leftward };
                let Some((s, x)) = entry_exit(c, e) else { continue };
                let d = pos.map(|p| dist(p, s)).unwrap_or_else(|| first(s));
                if best.as_ref().is_none_or(|b| d < b.0) {
                    best = Some((d, e, x));
                }
            }
        }
        let Some((_, e, exit)) = best else { break };
        done[e.cell] = true;
        pos = Some(exit);
        out.push(e);
    }
    out
}

/// Greedy nearest-first order of closed loops from `start`, by their nearest vertex.
pub fn order_loops(loops: &[Vec<Coord<f64>>], start: Option<Coord<f64>>) -> Vec<usize> {
    let mut done = vec![false; loops.len()];
    let mut out = Vec::new();
    let mut pos = start;
    for _ in 0..loops.len() {
        let mut best: Option<(f64, usize)> = None;
        for (i, l) in loops.iter().enumerate() {
            if done[i] {
                continue;
            }
            let d = match pos {
                None => 0.0,
                Some(p) => l.iter().map(|&c| dist(c, p)).fold(f64::INFINITY, f64::min),
            };
            if best.is_none_or(|b| d < b.0) {
                best = Some((d, i));
            }
        }
        let Some((_, i)) = best else { break };
        done[i] = true;
        // A loop ends where it starts; its start is chosen near the current position later.
        pos = loops[i].first().copied().or(pos);
        out.push(i);
    }
    out
}

/// The extent of `cell` across the rows (min x0, max x1) and along the upwind axis (the rows'
/// heights projected on `up`, the sign of the upwind direction along the sweep frame's y).
fn extents(cell: &RowCell, up: f64) -> Option<((f64, f64), (f64, f64))> {
    let x = cell.rows.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), r| (lo.min(r.x0), hi.max(r.x1)));
    let u =
        cell.rows.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), r| (lo.min(up * r.y), hi.max(up * r.y)));
    (x.0 <= x.1 && u.0 <= u.1).then_some((x, u))
}

/// Downwind-first order of the cells from `start` (issue #22), the wind blowing along
/// `downwind` (sweep frame). Each cell's rows are flown from its downwind side upwind, so that
/// the spray drifts onto rows already sprayed; and a cell is flown only after every cell that
/// lies wholly downwind of it and overlaps it across the rows (the ground its drift reaches),
/// the nearest such free cell first, left or right end first as is nearer. The rule holds
/// wherever the field's shape allows: the precedence is acyclic (a cell precedes only cells
/// whose downwind edge lies upwind of its own), so every cell is flown. Its cost against the
/// free order is the longer transits, measured in docs/wind.md.
pub fn order_cells_downwind(cells: &[RowCell], start: Option<Coord<f64>>, downwind: Coord<f64>) -> Vec<Entry> {
    // Upwind is +y in the sweep frame when the wind blows towards -y; rows then go bottom to top.
    let up = if downwind.y > 0.0 { -1.0 } else { 1.0 };
    let from_top = up < 0.0;
    let ext: Vec<_> = cells.iter().map(|c| extents(c, up)).collect();
    // before[b]: the cells that must be flown before cell b.
    let eps = 1e-6;
    let before: Vec<Vec<usize>> = (0..cells.len())
        .map(|b| {
            let Some((xb, ub)) = ext[b] else { return vec![] };
            (0..cells.len())
                .filter(|&a| {
                    a != b
                        && ext[a].is_some_and(|(xa, ua)| {
                            ua.1 <= ub.0 + eps && xa.0.max(xb.0) + eps < xa.1.min(xb.1) && ua.0 < ub.0
                        })
                })
                .collect()
        })
        .collect();
    // Without a position, the most downwind cell first.
    let free = |ci: usize, done: &[bool]| before[ci].iter().all(|&a| done[a]);
    greedy(cells, start, &[(from_top, false), (from_top, true)], free, |s| up * s.y)
}
