//! Cell polygons: each sweepable cell's share of the swath region (sweep frame), the region cut
//! by the staircase of the cell's row rectangles.
//!
//! When the rows were laid over an exact decomposition, the polygons are built from it directly.
//! In a band, the region is the union of the monotone cells' parts, and each part lies in the
//! covering interval of exactly one row. So a row cell is the union, over the monotone cells M
//! met on its rows, of M between the lowest and the highest of those rows: M's two chains clipped
//! to that y range, a simple polygon found without a boolean operation. Pieces of one row cell
//! meet only along horizontal lines (where a monotone cell ends and the next begins), and are
//! joined by cancelling the horizontal edges they share. Whatever this does not resolve (holes,
//! rings touching at a point, a monotone cell met on rows that are not consecutive) is left to
//! one boolean operation per cell, as is every cell when no decomposition is given.

use crate::decomp::MonotoneCell;
use crate::swath::RowCell;
use geo::{BooleanOps, Coord, LineString, MultiPolygon, Polygon};

/// A point within this distance of the line through its neighbours is dropped, m: the chains
/// of the decomposition have a point at every vertex height of the region, on edges that run
/// straight through it (far below what a plan can show, far above round-off at field scale).
const COLLINEAR_M: f64 = 1e-9;

/// Parts of a monotone cell thinner than this in y that fall in no row are ignored, m: they are
/// round-off where a cell ends on a band boundary (the bands were laid from their bottoms, the
/// rows know their centre lines), not area.
const SLIVER_M: f64 = 1e-9;

/// Each row cell's share of `region` (sweep frame) for spray width `w`, in the order of `cells`;
/// `monotone` is the decomposition of `region` the rows were built on, when they were.
///
/// # Errors
///
/// [`crate::AgriError::Stopped`] when the plan is cancelled or out of time between two cells.
pub fn cell_polygons(
    cells: &[RowCell],
    region: &MultiPolygon<f64>,
    w: f64,
    monotone: Option<&[MonotoneCell]>,
) -> crate::Result<Vec<Polygon<f64>>> {
    let direct = monotone.map(|m| direct_polygons(m, cells, w)).unwrap_or_default();
    let mut out = Vec::new();
    for (i, c) in cells.iter().enumerate() {
        crate::control::checkpoint("cells")?;
        if c.rows.is_empty() {
            continue;
        }
        match direct.get(i) {
            Some(Some(polys)) => out.extend(polys.iter().cloned()),
            _ => out.extend(by_boolean(c, region, w)),
        }
    }
    Ok(out)
}

/// The region cut by the cell's staircase of row rectangles, with one boolean operation.
fn by_boolean(c: &RowCell, region: &MultiPolygon<f64>, w: f64) -> Vec<Polygon<f64>> {
    let mut right: Vec<Coord<f64>> = Vec::new();
    let mut left: Vec<Coord<f64>> = Vec::new();
    for r in &c.rows {
        let (lo, hi) = (r.y - w / 2.0, r.y + w / 2.0);
        right.push(Coord { x: r.x1, y: lo });
        right.push(Coord { x: r.x1, y: hi });
        left.push(Coord { x: r.x0, y: lo });
        left.push(Coord { x: r.x0, y: hi });
    }
    left.reverse();
    right.extend(left);
    right.dedup();
    let stair = Polygon::new(LineString::from(right), vec![]);
    // Clip the region to the staircase's bounding box first (linear time), so that the
    // boolean operation only sees the few edges near the cell.
    let Some(bb) = geo::BoundingRect::bounding_rect(&stair) else { return vec![] };
    let near = crate::geom::clip::clip_to_rect(region, bb);
    near.intersection(&MultiPolygon::new(vec![stair])).0
}

/// A monotone cell's part in one row cell: the cell, the first and last of its rows there (row
/// indices in the row cell) and how many rows met it.
struct Part {
    mono: usize,
    first: usize,
    last: usize,
    count: usize,
}

/// The polygons of each row cell built from the decomposition, or None for a cell left to the
/// boolean operation (and None for all when some part of the region falls in no row).
fn direct_polygons(monotone: &[MonotoneCell], cells: &[RowCell], w: f64) -> Vec<Option<Vec<Polygon<f64>>>> {
    let none = || vec![None; cells.len()];
    if !(w > 0.0 && w.is_finite()) {
        return none();
    }
    // Rows by band, and the height the bands start from.
    let mut by_band: Vec<Vec<(usize, usize)>> = Vec::new();
    let mut y0 = f64::NAN;
    for (ci, c) in cells.iter().enumerate() {
        for (ri, r) in c.rows.iter().enumerate() {
            if by_band.len() <= r.band {
                by_band.resize(r.band + 1, Vec::new());
            }
            by_band[r.band].push((ci, ri));
            if y0.is_nan() {
                y0 = r.y - (r.band as f64 + 0.5) * w;
            }
        }
    }
    if !y0.is_finite() {
        return none();
    }
    let mut parts: Vec<Vec<Part>> = (0..cells.len()).map(|_| Vec::new()).collect();
    for (mi, m) in monotone.iter().enumerate() {
        let (ylo, yhi) = (m.y_min(), m.y_max());
        // `as usize` saturates: a NaN or negative index is 0, a huge one is clamped below.
        let jlo = ((ylo - y0) / w).floor().max(0.0) as usize;
        let jhi = (((yhi - y0) / w).ceil().max(0.0) as usize).min(by_band.len());
        for (j, band) in by_band.iter().enumerate().take(jhi).skip(jlo) {
            let mut met = false;
            for &(ci, ri) in band {
                let r = &cells[ci].rows[ri];
                let Some((a, b)) = m.x_range_in_band(r.y - w / 2.0, r.y + w / 2.0) else { continue };
                let mid = 0.5 * (a + b);
                if r.x0 <= mid && mid <= r.x1 {
                    match parts[ci].last_mut() {
                        Some(p) if p.mono == mi => {
                            p.first = p.first.min(ri);
                            p.last = p.last.max(ri);
                            p.count += 1;
                        }
                        _ => parts[ci].push(Part { mono: mi, first: ri, last: ri, count: 1 }),
                    }
                    met = true;
                    break;
                }
            }
            let bottom = y0 + j as f64 * w;
            if !met && yhi.min(bottom + w) - ylo.max(bottom) > SLIVER_M {
                // A real part of the region that no row took: let the boolean decide.
                return none();
            }
        }
    }
    cells
        .iter()
        .zip(&parts)
        .map(|(c, ps)| {
            let mut rings = Vec::with_capacity(ps.len());
            for p in ps {
                if p.count != p.last - p.first + 1 {
                    return None;
                }
                let m = &monotone[p.mono];
                let ylo = m.y_min().max(c.rows[p.first].y - w / 2.0);
                let yhi = m.y_max().min(c.rows[p.last].y + w / 2.0);
                if yhi > ylo {
                    let mut ring = clipped_ring(m, ylo, yhi)?;
                    // Fewer edges to join; a corner where pieces meet is never collinear (else
                    // the join finds a dangling edge and the boolean takes over).
                    simplify(&mut ring);
                    rings.push(ring);
                }
            }
            let joined = match rings.len() {
                0 => return None,
                1 => rings,
                _ => join(&rings)?,
            };
            let mut polys = Vec::with_capacity(joined.len());
            for mut ring in joined {
                simplify(&mut ring);
                if ring.len() < 3 || signed_area2(&ring) <= 0.0 {
                    return None;
                }
                polys.push(Polygon::new(LineString::from(ring), vec![]));
            }
            Some(polys)
        })
        .collect()
}

/// The monotone cell between `ylo` and `yhi` (within its y range) as a counter-clockwise ring
/// (right chain up, left chain down; not closed), or None for a degenerate one.
fn clipped_ring(m: &MonotoneCell, ylo: f64, yhi: f64) -> Option<Vec<Coord<f64>>> {
    let mut pts = Vec::with_capacity(m.left.len() + m.right.len());
    clip_chain(&m.right, ylo, yhi, &mut pts)?;
    let start = pts.len();
    clip_chain(&m.left, ylo, yhi, &mut pts)?;
    pts[start..].reverse();
    pts.dedup();
    while pts.len() > 1 && pts.first() == pts.last() {
        pts.pop();
    }
    (pts.len() >= 3).then_some(pts)
}

/// The part of a bottom-to-top chain between `ylo` and `yhi` (ylo < yhi, both within its y
/// range), appended to `out`. Where the chain steps sideways at `ylo` the step's upper end is
/// taken, at `yhi` its lower end: those bound the part between them.
fn clip_chain(chain: &[Coord<f64>], ylo: f64, yhi: f64, out: &mut Vec<Coord<f64>>) -> Option<()> {
    let a = chain.partition_point(|c| c.y <= ylo);
    if a == 0 || a >= chain.len() {
        return None;
    }
    let below = chain[a - 1];
    out.push(if below.y == ylo { below } else { Coord { x: interp(below, chain[a], ylo), y: ylo } });
    let mut i = a;
    while i < chain.len() && chain[i].y < yhi {
        out.push(chain[i]);
        i += 1;
    }
    let top = *chain.get(i)?;
    out.push(if top.y == yhi { top } else { Coord { x: interp(chain[i - 1], top, yhi), y: yhi } });
    Some(())
}

/// x at height `y` on the segment a–b (a.y < y < b.y).
fn interp(a: Coord<f64>, b: Coord<f64>, y: f64) -> f64 {
    let t = ((y - a.y) / (b.y - a.y)).clamp(0.0, 1.0);
    a.x + t * (b.x - a.x)
}

/// Twice the signed area of a ring (not closed); positive counter-clockwise.
fn signed_area2(r: &[Coord<f64>]) -> f64 {
    let n = r.len();
    (0..n).map(|i| r[i].x * r[(i + 1) % n].y - r[(i + 1) % n].x * r[i].y).sum()
}

/// A coordinate as an exact key (−0 and +0 alike).
fn key(c: Coord<f64>) -> (u64, u64) {
    ((c.x + 0.0).to_bits(), (c.y + 0.0).to_bits())
}

/// The union of counter-clockwise rings that meet only along horizontal edges, as rings; None
/// when it is not such a union (edges covered twice, a vertex where the boundary branches).
fn join(rings: &[Vec<Coord<f64>>]) -> Option<Vec<Vec<Coord<f64>>>> {
    let mut edges: Vec<(Coord<f64>, Coord<f64>)> = Vec::new();
    // Horizontal edges: (y, from x, to x).
    let mut flat: Vec<(f64, f64, f64)> = Vec::new();
    for r in rings {
        for i in 0..r.len() {
            let (p, q) = (r[i], r[(i + 1) % r.len()]);
            if p.y == q.y {
                flat.push((p.y, p.x, q.x));
            } else {
                edges.push((p, q));
            }
        }
    }
    flat.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut xs: Vec<f64> = Vec::new();
    for line in flat.chunk_by(|a, b| a.0 == b.0) {
        let y = line[0].0;
        xs.clear();
        xs.extend(line.iter().flat_map(|e| [e.1, e.2]));
        xs.sort_by(f64::total_cmp);
        xs.dedup();
        // What is left on the line: where edges running one way outnumber those running back.
        for s in xs.windows(2) {
            let mid = 0.5 * (s[0] + s[1]);
            let net: i32 = line
                .iter()
                .map(|&(_, a, b)| {
                    if a < b && a <= mid && mid <= b {
                        1
                    } else if b < a && b <= mid && mid <= a {
                        -1
                    } else {
                        0
                    }
                })
                .sum();
            let (u, v) = (Coord { x: s[0], y }, Coord { x: s[1], y });
            match net {
                0 => {}
                1 => edges.push((u, v)),
                -1 => edges.push((v, u)),
                _ => return None,
            }
        }
    }
    // Chain the edges into rings: every vertex must start exactly one edge and end one.
    let mut starts: Vec<((u64, u64), usize)> = edges.iter().enumerate().map(|(i, e)| (key(e.0), i)).collect();
    starts.sort_unstable();
    if starts.windows(2).any(|s| s[0].0 == s[1].0) {
        return None;
    }
    let mut used = vec![false; edges.len()];
    let mut out = Vec::new();
    for s in 0..edges.len() {
        if used[s] {
            continue;
        }
        let mut ring = Vec::new();
        let mut e = s;
        loop {
            used[e] = true;
            ring.push(edges[e].0);
            let k = key(edges[e].1);
            let at = starts.binary_search_by(|x| x.0.cmp(&k)).ok()?;
            let next = starts[at].1;
            if next == s {
                break;
            }
            if used[next] {
                return None;
            }
            e = next;
        }
        out.push(ring);
    }
    Some(out)
}

/// Drops repeated points and points within [`COLLINEAR_M`] of the line through their neighbours
/// (the ring is not closed).
fn simplify(pts: &mut Vec<Coord<f64>>) {
    let mut out: Vec<Coord<f64>> = Vec::with_capacity(pts.len());
    for &p in pts.iter() {
        while out.len() >= 2 && collinear(out[out.len() - 2], out[out.len() - 1], p) {
            out.pop();
        }
        if out.last() != Some(&p) {
            out.push(p);
        }
    }
    // Across the ring's seam.
    loop {
        let n = out.len();
        if n < 3 {
            break;
        }
        if out[0] == out[n - 1] || collinear(out[n - 2], out[n - 1], out[0]) {
            out.pop();
        } else if collinear(out[n - 1], out[0], out[1]) {
            out.remove(0);
        } else {
            break;
        }
    }
    *pts = out;
}

/// True when `b` lies within [`COLLINEAR_M`] of the line through `a` and `c` (or a = c).
fn collinear(a: Coord<f64>, b: Coord<f64>, c: Coord<f64>) -> bool {
    let (dx, dy) = (c.x - a.x, c.y - a.y);
    let cross = (b.x - a.x) * dy - (b.y - a.y) * dx;
    // |cross| / |c − a| is the distance of b from the line; squared, to spare a square root.
    cross * cross <= COLLINEAR_M * COLLINEAR_M * (dx * dx + dy * dy)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::decomp::decompose;
    use crate::swath::{build_rows, chain_rows};
    use geo::Area;

    fn poly(pts: &[(f64, f64)], holes: &[&[(f64, f64)]]) -> MultiPolygon<f64> {
        let ring = |p: &[(f64, f64)]| LineString::from(p.iter().map(|&(x, y)| Coord { x, y }).collect::<Vec<_>>());
        MultiPolygon::new(vec![Polygon::new(ring(pts), holes.iter().map(|h| ring(h)).collect())])
    }

    /// The direct polygons agree with the boolean ones: as many, same areas, and every direct
    /// cell is one of the boolean's.
    fn same_as_boolean(region: &MultiPolygon<f64>, w: f64) {
        let mono = decompose(region);
        let cells = chain_rows(build_rows(&mono, w, &[], 0.0));
        let direct = cell_polygons(&cells, region, w, Some(&mono)).unwrap();
        let boolean = cell_polygons(&cells, region, w, None).unwrap();
        assert_eq!(direct.len(), boolean.len());
        for (a, b) in direct.iter().zip(&boolean) {
            let (aa, ab) = (a.unsigned_area(), b.unsigned_area());
            assert!((aa - ab).abs() < 1e-6 * ab.max(1.0), "{aa} vs {ab}");
            let sym = a.xor(b).unsigned_area();
            assert!(sym < 1e-6 * ab.max(1.0), "cells differ by {sym}");
        }
        let total: f64 = direct.iter().map(|p| p.unsigned_area()).sum();
        assert!((total - region.unsigned_area()).abs() < 1e-6 * total.max(1.0));
    }

    #[test]
    fn square_is_one_cell_without_a_boolean() {
        let r = poly(&[(0.0, 0.0), (20.0, 0.0), (20.0, 20.0), (0.0, 20.0), (0.0, 0.0)], &[]);
        let mono = decompose(&r);
        let cells = chain_rows(build_rows(&mono, 5.0, &[], 0.0));
        let direct = direct_polygons(&mono, &cells, 5.0);
        assert_eq!(direct.len(), 1);
        let p = direct[0].as_ref().expect("built directly");
        assert_eq!(p.len(), 1);
        assert_eq!(p[0].exterior().0.len(), 5, "four corners, closed: {:?}", p[0].exterior());
        same_as_boolean(&r, 5.0);
    }

    #[test]
    fn hole_and_slanted_sides_match_the_boolean() {
        let r = poly(
            &[(0.0, 0.0), (40.0, 3.0), (37.0, 41.0), (2.0, 36.0), (0.0, 0.0)],
            &[&[(14.0, 11.0), (25.0, 17.0), (19.0, 26.0), (10.0, 19.0), (14.0, 11.0)]],
        );
        same_as_boolean(&r, 5.0);
        same_as_boolean(&r, 3.0);
    }

    #[test]
    fn u_and_comb_shapes_match_the_boolean() {
        let u = poly(
            &[
                (0.0, 0.0),
                (9.0, 0.0),
                (9.0, 9.0),
                (6.0, 9.0),
                (6.0, 3.0),
                (3.0, 3.0),
                (3.0, 9.0),
                (0.0, 9.0),
                (0.0, 0.0),
            ],
            &[],
        );
        same_as_boolean(&u, 1.0);
        let comb = poly(
            &[
                (0.0, 0.0),
                (30.0, 0.0),
                (30.0, 20.0),
                (25.0, 20.0),
                (22.0, 7.0),
                (18.0, 20.0),
                (12.0, 8.5),
                (8.0, 20.0),
                (0.0, 20.0),
                (0.0, 0.0),
            ],
            &[],
        );
        same_as_boolean(&comb, 2.0);
        same_as_boolean(&comb, 5.0);
    }
}
