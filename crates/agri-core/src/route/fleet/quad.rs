//! Strips as convex quadrilaterals and the area two of them share: what a strip of one band
//! sprays of another band's strips.

use geo::Coord;

/// A convex quadrilateral, counter-clockwise.
pub(super) type Quad = [Coord<f64>; 4];

/// The strip `half` either side of the segment a → b (flat ends), counter-clockwise; `None` for
/// a zero-length segment.
pub(super) fn strip(a: Coord<f64>, b: Coord<f64>, half: f64) -> Option<Quad> {
    let l = (b.x - a.x).hypot(b.y - a.y);
    if l <= 0.0 {
        return None;
    }
    let n = Coord { x: -(b.y - a.y) / l * half, y: (b.x - a.x) / l * half };
    Some([
        Coord { x: a.x - n.x, y: a.y - n.y },
        Coord { x: b.x - n.x, y: b.y - n.y },
        Coord { x: b.x + n.x, y: b.y + n.y },
        Coord { x: a.x + n.x, y: a.y + n.y },
    ])
}

/// The axis-aligned rectangle [x0, x1] × [y0, y1], counter-clockwise.
pub(super) fn rect(x0: f64, x1: f64, y0: f64, y1: f64) -> Quad {
    [Coord { x: x0, y: y0 }, Coord { x: x1, y: y0 }, Coord { x: x1, y: y1 }, Coord { x: x0, y: y1 }]
}

/// Bounding box of a quad: (min, max).
pub(super) fn bounds(q: &Quad) -> (Coord<f64>, Coord<f64>) {
    let mut lo = q[0];
    let mut hi = q[0];
    for p in &q[1..] {
        lo = Coord { x: lo.x.min(p.x), y: lo.y.min(p.y) };
        hi = Coord { x: hi.x.max(p.x), y: hi.y.max(p.y) };
    }
    (lo, hi)
}

fn cross(o: Coord<f64>, a: Coord<f64>, b: Coord<f64>) -> f64 {
    (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x)
}

/// Most vertices a quad clipped by the four sides of another can have, whatever the round-off:
/// a clip by a half-plane keeps the vertices inside and adds one at each of its crossings, at
/// most ⌊n / 2⌋ more than the n there were (4 → 6 → 9 → 13 → 19).
const CLIPPED_MAX: usize = 19;

/// A polygon being clipped, held on the stack (the overlap search clips millions of quads).
struct Clipped {
    pts: [Coord<f64>; CLIPPED_MAX],
    n: usize,
}

impl Clipped {
    const EMPTY: Clipped = Clipped { pts: [Coord { x: 0.0, y: 0.0 }; CLIPPED_MAX], n: 0 };

    fn of(q: &Quad) -> Clipped {
        let mut c = Clipped::EMPTY;
        for &p in q {
            c.push(p);
        }
        c
    }

    /// Adds a vertex (never more than [`CLIPPED_MAX`]: see there).
    fn push(&mut self, p: Coord<f64>) {
        if let Some(slot) = self.pts.get_mut(self.n) {
            *slot = p;
            self.n += 1;
        }
    }

    fn points(&self) -> &[Coord<f64>] {
        self.pts.get(..self.n).unwrap_or(&[])
    }

    /// Writes to `out` the part to the left of the line c0 → c1 (Sutherland–Hodgman); returns
    /// its number of vertices.
    fn clip_into(&self, c0: Coord<f64>, c1: Coord<f64>, out: &mut Clipped) -> usize {
        out.n = 0;
        let input = self.points();
        let Some(&last) = input.last() else { return 0 };
        let mut prev = last;
        for &cur in input {
            let (dp, dc) = (cross(c0, c1, prev), cross(c0, c1, cur));
            if dc >= 0.0 {
                if dp < 0.0 {
                    out.push(intersect(prev, cur, dp, dc));
                }
                out.push(cur);
            } else if dp >= 0.0 {
                out.push(intersect(prev, cur, dp, dc));
            }
            prev = cur;
        }
        out.n
    }
}

/// Area both quads cover (Sutherland–Hodgman clipping of one by the other, both convex).
pub(super) fn overlap(p: &Quad, q: &Quad) -> f64 {
    let (pl, ph) = bounds(p);
    let (ql, qh) = bounds(q);
    if pl.x >= qh.x || ql.x >= ph.x || pl.y >= qh.y || ql.y >= ph.y {
        return 0.0;
    }
    // Clipped back and forth between two buffers: after the four sides of `q`, in `a`.
    let (mut a, mut b) = (Clipped::of(p), Clipped::EMPTY);
    for k in 0..4 {
        let (c0, c1) = (q[k], q[(k + 1) % 4]);
        let n = if k % 2 == 0 { a.clip_into(c0, c1, &mut b) } else { b.clip_into(c0, c1, &mut a) };
        if n < 3 {
            return 0.0;
        }
    }
    let poly = a.points();
    let n = poly.len();
    let twice: f64 = (0..n).map(|i| poly[i].x * poly[(i + 1) % n].y - poly[(i + 1) % n].x * poly[i].y).sum();
    (0.5 * twice).max(0.0)
}

/// Where segment a → b crosses the clip line, given the signed distances `da`, `db` of its ends.
fn intersect(a: Coord<f64>, b: Coord<f64>, da: f64, db: f64) -> Coord<f64> {
    let t = da / (da - db);
    Coord { x: a.x + t * (b.x - a.x), y: a.y + t * (b.y - a.y) }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(x: f64, y: f64) -> Coord<f64> {
        Coord { x, y }
    }

    #[test]
    fn overlaps_of_squares_and_rotated_strips() {
        let a = rect(0.0, 10.0, 0.0, 10.0);
        assert!((overlap(&a, &rect(5.0, 15.0, 5.0, 15.0)) - 25.0).abs() < 1e-9);
        assert_eq!(overlap(&a, &rect(10.0, 20.0, 0.0, 10.0)), 0.0, "touching only");
        // A strip 2 wide along the diagonal of the square: its part inside is 2·√200 minus the
        // two corner triangles outside (each of area 1).
        let s = strip(c(0.0, 0.0), c(10.0, 10.0), 1.0).unwrap();
        let want = 2.0 * 200f64.sqrt() - 2.0;
        assert!((overlap(&s, &a) - want).abs() < 1e-9, "{}", overlap(&s, &a));
        assert!((overlap(&a, &s) - want).abs() < 1e-9);
        assert!(strip(c(1.0, 1.0), c(1.0, 1.0), 1.0).is_none());
    }

    #[test]
    fn the_grid_finds_every_overlapping_pair() {
        // Strips 2 wide, short and up to 300 long in every direction: the pairs the grid offers
        // hold every pair that overlaps, as testing every pair finds them.
        let mut seed = 11u64;
        let mut rnd = || {
            seed = seed.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        let quads: Vec<Quad> = (0..300)
            .filter_map(|i| {
                let a = c(400.0 * rnd(), 400.0 * rnd());
                let (len, dir) = (if i % 10 == 0 { 300.0 } else { 5.0 } * rnd(), std::f64::consts::TAU * rnd());
                strip(a, c(a.x + len * dir.cos(), a.y + len * dir.sin()), 1.0)
            })
            .collect();
        let grid = QuadGrid::new(&quads, 2.0);
        let mut found = 0;
        for (i, p) in quads.iter().enumerate() {
            let near = grid.later_neighbours(i, p);
            assert!(near.windows(2).all(|w| w[0] < w[1]) && near.iter().all(|&j| j > i));
            for (j, q) in quads.iter().enumerate().skip(i + 1) {
                if overlap(p, q) > 0.0 {
                    assert!(near.contains(&j), "{i} and {j} overlap, not offered");
                    found += 1;
                }
            }
        }
        assert!(found > 20, "{found}");
    }
}

/// The quads' bounding boxes on a grid of square cells, to find the quads that may overlap one
/// without testing every pair.
pub(super) struct QuadGrid {
    cell: f64,
    cells: std::collections::BTreeMap<(i64, i64), Vec<usize>>,
}

impl QuadGrid {
    /// The grid of `quads` (indexed in iteration order) with cells `cell` wide at least (and 1 µm),
    /// and as wide as the quads' boxes are long on average: on cells much smaller than its quads
    /// (the strips of whole legs, hundreds of metres long, at a width of a few metres) a grid
    /// holds a long quad in hundreds of cells and finds two long quads once in every cell they
    /// share.
    pub(super) fn new<'a>(quads: impl IntoIterator<Item = &'a Quad>, cell: f64) -> QuadGrid {
        let quads: Vec<&Quad> = quads.into_iter().collect();
        let mean_side = quads
            .iter()
            .map(|q| {
                let (lo, hi) = bounds(q);
                (hi.x - lo.x).max(hi.y - lo.y)
            })
            .sum::<f64>()
            / quads.len().max(1) as f64;
        let mut g = QuadGrid { cell: cell.max(mean_side).max(1e-6), cells: Default::default() };
        for (qi, q) in quads.into_iter().enumerate() {
            let (a, b) = g.cell_range(q);
            for gx in a.0..=b.0 {
                for gy in a.1..=b.1 {
                    g.cells.entry((gx, gy)).or_default().push(qi);
                }
            }
        }
        g
    }

    /// The grid cells of `q`'s bounding box: (lowest, highest).
    fn cell_range(&self, q: &Quad) -> ((i64, i64), (i64, i64)) {
        let key = |p: Coord<f64>| ((p.x / self.cell).floor() as i64, (p.y / self.cell).floor() as i64);
        let (lo, hi) = bounds(q);
        (key(lo), key(hi))
    }

    /// The quads after `qi` whose boxes share a grid cell with `q`'s, ascending, each once.
    pub(super) fn later_neighbours(&self, qi: usize, q: &Quad) -> Vec<usize> {
        let (a, b) = self.cell_range(q);
        let mut seen: Vec<usize> = Vec::new();
        for gx in a.0..=b.0 {
            for gy in a.1..=b.1 {
                seen.extend(self.cells.get(&(gx, gy)).into_iter().flatten().copied().filter(|&o| o > qi));
            }
        }
        seen.sort_unstable();
        seen.dedup();
        seen
    }
}
