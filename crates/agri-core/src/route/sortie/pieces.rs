//! Which pieces of a cut plan's spray make up each spray line of the uncut plan: the invariant
//! that cutting into sorties (and folding rows) changes nothing of what is sprayed.

use crate::geom::dist;
use geo::Coord;
use std::collections::HashMap;

/// A point strictly inside a leg counts as on it within this distance of its foot, m.
const ON_LEG_M: f64 = 1e-9;

/// Two pieces abut when the arc positions of one's end and the next one's start differ by no
/// more than this, m (besides being the same point bit for bit).
const ABUT_M: f64 = 1e-6;

/// Side of the grid cells that index the legs for pieces starting inside one, m.
const GRID_M: f64 = 25.0;

/// The legs (line, leg) whose bounding boxes cover each grid cell.
type LegGrid = HashMap<(i64, i64), Vec<(usize, usize)>>;

/// For each line of `uncut`, the indices into `cut` of the pieces that make it up, in order along
/// the line; `None` unless the pieces tile the lines exactly. Each piece must follow one line:
/// start at one of its vertices or at a point on one of its legs, pass through its next vertices
/// (bit for bit), and end at a vertex or at a point on a leg. The pieces of a line must abut
/// (each starts exactly where the one before ends), the first start at the line's start and the
/// last end at its end; every piece must belong to a line. The pieces may come in any order (a
/// folded work order flies parts of rows out of turn) and in any number per line.
pub fn line_pieces(uncut: &[Vec<Coord<f64>>], cut: &[Vec<Coord<f64>>]) -> Option<Vec<Vec<usize>>> {
    let key = |c: Coord<f64>| (c.x.to_bits(), c.y.to_bits());
    let mut vertex: HashMap<(u64, u64), Vec<(usize, usize)>> = HashMap::new();
    let mut arc: Vec<Vec<f64>> = Vec::with_capacity(uncut.len());
    for (l, line) in uncut.iter().enumerate() {
        if line.len() < 2 {
            return None;
        }
        let mut a = vec![0.0];
        for (k, w) in line.windows(2).enumerate() {
            a.push(a[k] + dist(w[0], w[1]));
        }
        arc.push(a);
        for (k, &c) in line.iter().enumerate() {
            vertex.entry(key(c)).or_default().push((l, k));
        }
    }
    // Where `c` lies strictly inside leg k of line l: the arc position, if it does.
    let inside = |l: usize, k: usize, c: Coord<f64>| -> Option<f64> {
        let (a, b) = (uncut[l][k], uncut[l][k + 1]);
        let len2 = (b.x - a.x).powi(2) + (b.y - a.y).powi(2);
        if len2 == 0.0 {
            return None;
        }
        let t = ((c.x - a.x) * (b.x - a.x) + (c.y - a.y) * (b.y - a.y)) / len2;
        let foot = Coord { x: a.x + t * (b.x - a.x), y: a.y + t * (b.y - a.y) };
        (0.0 < t && t < 1.0 && dist(foot, c) < ON_LEG_M).then(|| arc[l][k] + t * len2.sqrt())
    };
    // Walks piece `p` along line l from vertex k (`at` = None) or from inside leg k.
    let walk = |p: &[Coord<f64>], l: usize, mut k: usize, mut at: Option<f64>| -> Option<(f64, f64)> {
        let line = &uncut[l];
        let start = at.unwrap_or(arc[l][k]);
        for (i, &c) in p.iter().enumerate().skip(1) {
            let last = i + 1 == p.len();
            // At vertex k or inside leg k, the next vertex is k + 1.
            let next_vertex = k + 1;
            if next_vertex < line.len() && c == line[next_vertex] {
                k = next_vertex;
                at = None;
                continue;
            }
            // Otherwise only the piece's last point may stop inside the leg ahead.
            let s = if last && k + 1 < line.len() { inside(l, k, c) } else { None }?;
            if s <= at.unwrap_or(arc[l][k]) {
                return None;
            }
            return Some((start, s));
        }
        let end = arc[l][k];
        (end > start).then_some((start, end))
    };
    // The legs by the grid cells their bounding boxes cover, built on the first piece that
    // starts inside a leg (cuts in lines; a plan without any never builds it).
    let cell = |c: Coord<f64>| ((c.x / GRID_M).floor() as i64, (c.y / GRID_M).floor() as i64);
    let mut grid: Option<LegGrid> = None;
    let build_grid = || {
        let mut g = LegGrid::new();
        for (l, line) in uncut.iter().enumerate() {
            for (k, w) in line.windows(2).enumerate() {
                let (lo, hi) = (
                    cell(Coord { x: w[0].x.min(w[1].x), y: w[0].y.min(w[1].y) }),
                    cell(Coord { x: w[0].x.max(w[1].x), y: w[0].y.max(w[1].y) }),
                );
                // Saturating casts: a leg spanning absurdly many cells is indexed in one.
                let span = (hi.0.saturating_sub(lo.0))
                    .saturating_add(1)
                    .saturating_mul((hi.1.saturating_sub(lo.1)).saturating_add(1));
                if !(1..=1_000_000).contains(&span) {
                    g.entry(lo).or_default().push((l, k));
                    continue;
                }
                for x in lo.0..=hi.0 {
                    for y in lo.1..=hi.1 {
                        g.entry((x, y)).or_default().push((l, k));
                    }
                }
            }
        }
        g
    };
    let mut per_line: Vec<Vec<(f64, f64, usize)>> = vec![Vec::new(); uncut.len()];
    for (pi, p) in cut.iter().enumerate() {
        let first = *p.first()?;
        if p.len() < 2 {
            return None;
        }
        let mut placed = None;
        for &(l, k) in vertex.get(&key(first)).into_iter().flatten() {
            if let Some(r) = walk(p, l, k, None) {
                placed = Some((l, r));
                break;
            }
        }
        if placed.is_none() {
            let g = grid.get_or_insert_with(build_grid);
            for &(l, k) in g.get(&cell(first)).into_iter().flatten() {
                if let Some(s) = inside(l, k, first) {
                    if let Some(r) = walk(p, l, k, Some(s)) {
                        placed = Some((l, r));
                        break;
                    }
                }
            }
        }
        let (l, (s0, s1)) = placed?;
        per_line[l].push((s0, s1, pi));
    }
    let mut out = Vec::with_capacity(uncut.len());
    for (l, mut ps) in per_line.into_iter().enumerate() {
        ps.sort_by(|a, b| a.0.total_cmp(&b.0));
        let line = &uncut[l];
        let (mut at, mut at_s) = (*line.first()?, 0.0);
        for &(s0, s1, pi) in &ps {
            let p = &cut[pi];
            if p.first() != Some(&at) || (s0 - at_s).abs() > ABUT_M {
                return None;
            }
            (at, at_s) = (*p.last()?, s1);
        }
        let total = *arc[l].last()?;
        if ps.is_empty() || Some(&at) != line.last() || (at_s - total).abs() > ABUT_M {
            return None;
        }
        out.push(ps.into_iter().map(|(_, _, pi)| pi).collect());
    }
    Some(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(x: f64, y: f64) -> Coord<f64> {
        Coord { x, y }
    }

    #[test]
    fn pieces_in_any_order_tile_their_lines() {
        let uncut = vec![vec![c(0.0, 0.0), c(10.0, 0.0)], vec![c(0.0, 5.0), c(4.0, 5.0), c(4.0, 9.0)]];
        let cut = vec![
            vec![c(0.0, 5.0), c(4.0, 5.0), c(4.0, 6.5)],
            vec![c(3.0, 0.0), c(10.0, 0.0)],
            vec![c(0.0, 0.0), c(3.0, 0.0)],
            vec![c(4.0, 6.5), c(4.0, 9.0)],
        ];
        assert_eq!(line_pieces(&uncut, &cut), Some(vec![vec![2, 1], vec![0, 3]]));
        // A gap, an overlap, a piece off every line, a reversed piece, a piece missing.
        let gap = vec![cut[0].clone(), vec![c(3.5, 0.0), c(10.0, 0.0)], cut[2].clone(), cut[3].clone()];
        let overlap = vec![cut[0].clone(), vec![c(2.0, 0.0), c(10.0, 0.0)], cut[2].clone(), cut[3].clone()];
        let off = vec![cut[0].clone(), cut[1].clone(), cut[2].clone(), cut[3].clone(), vec![c(0.0, 1.0), c(1.0, 1.0)]];
        let reversed = vec![cut[0].clone(), vec![c(10.0, 0.0), c(3.0, 0.0)], cut[2].clone(), cut[3].clone()];
        for bad in [gap, overlap, off, reversed, cut[..3].to_vec()] {
            assert_eq!(line_pieces(&uncut, &bad), None, "{bad:?}");
        }
    }

    #[test]
    fn a_closed_loop_split_in_three() {
        let sq = vec![c(0.0, 0.0), c(2.0, 0.0), c(2.0, 2.0), c(0.0, 2.0), c(0.0, 0.0)];
        let cut = vec![
            vec![c(1.0, 2.0), c(0.0, 2.0), c(0.0, 0.0)],
            vec![c(0.0, 0.0), c(2.0, 0.0), c(2.0, 1.0)],
            vec![c(2.0, 1.0), c(2.0, 2.0), c(1.0, 2.0)],
        ];
        assert_eq!(line_pieces(std::slice::from_ref(&sq), &cut), Some(vec![vec![1, 2, 0]]));
        // The whole loop twice is an overlap, not a tiling.
        assert_eq!(line_pieces(std::slice::from_ref(&sq), &[sq.clone(), sq.clone()]), None);
        assert_eq!(line_pieces(std::slice::from_ref(&sq), std::slice::from_ref(&sq)), Some(vec![vec![0]]));
    }

    #[test]
    fn a_line_through_one_point_twice_is_not_tiled_by_skipping_the_loop() {
        let line = vec![c(0.0, 0.0), c(1.0, 0.0), c(1.0, 1.0), c(0.0, 1.0), c(1.0, 0.0), c(2.0, 0.0)];
        let skip = vec![vec![c(0.0, 0.0), c(1.0, 0.0)], vec![c(1.0, 0.0), c(2.0, 0.0)]];
        assert_eq!(line_pieces(std::slice::from_ref(&line), &skip), None);
        let whole = vec![line[..5].to_vec(), vec![c(1.0, 0.0), c(2.0, 0.0)]];
        assert_eq!(line_pieces(&[line], &whole), Some(vec![vec![0, 1]]));
    }
}
