//! Self-intersection of one ring: a Shamos–Hoey sweep, O(n log n), every decision an exact
//! orientation predicate, so field validation stays fast on large rings and never misjudges a
//! near-touch. The ring is given open, without repeated points (the caller reports those first);
//! two consecutive edges may share their common vertex and nothing else. Why the sweep's order
//! stays consistent: docs/formats.md (field input).

use std::cmp::Ordering;
use std::collections::BTreeSet;
use std::ops::Bound;

use geo::{Coord, GeoNum, Kernel, Orientation};

/// `orient2d` with geo's robust kernel for f64: exact sign of the turn p → q → r.
pub(crate) fn orient(p: Coord<f64>, q: Coord<f64>, r: Coord<f64>) -> Orientation {
    <f64 as GeoNum>::Ker::orient2d(p, q, r)
}

/// Lexicographic order of points, x then y (`total_cmp`, so it is total; callers have turned
/// `-0.0` into `0.0`).
pub(crate) fn lex_cmp(a: Coord<f64>, b: Coord<f64>) -> Ordering {
    a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y))
}

/// How two closed segments meet.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Meet {
    /// No common point.
    Apart,
    /// Common points, but no collinear overlap of positive length (a crossing or a touch).
    Point,
    /// Collinear, sharing a piece of positive length.
    Overlap,
}

/// Exact classification of the contact of segments p1p2 and q1q2 (each of positive length).
pub(crate) fn meet(p1: Coord<f64>, p2: Coord<f64>, q1: Coord<f64>, q2: Coord<f64>) -> Meet {
    let o1 = orient(p1, p2, q1);
    let o2 = orient(p1, p2, q2);
    let o3 = orient(q1, q2, p1);
    let o4 = orient(q1, q2, p2);
    let col = Orientation::Collinear;
    if o1 == col && o2 == col && o3 == col && o4 == col {
        let (pa, pb) = sorted(p1, p2);
        let (qa, qb) = sorted(q1, q2);
        let lo = if lex_cmp(pa, qa) == Ordering::Greater { pa } else { qa };
        let hi = if lex_cmp(pb, qb) == Ordering::Less { pb } else { qb };
        return match lex_cmp(lo, hi) {
            Ordering::Less => Meet::Overlap,
            Ordering::Equal => Meet::Point,
            Ordering::Greater => Meet::Apart,
        };
    }
    if (o1 != col && o1 == o2) || (o3 != col && o3 == o4) {
        Meet::Apart
    } else {
        Meet::Point
    }
}

fn sorted(a: Coord<f64>, b: Coord<f64>) -> (Coord<f64>, Coord<f64>) {
    if lex_cmp(a, b) == Ordering::Greater {
        (b, a)
    } else {
        (a, b)
    }
}

/// Outcome of [`find_self_intersection`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Sweep {
    /// The ring is simple.
    Simple,
    /// Edges `.0 < .1` meet where they should not.
    Contact(usize, usize),
    /// The sweep's ordered set lost an edge: cannot happen on rings the module's preconditions
    /// hold for (a bug of ours if it does).
    Inconsistent,
}

/// An edge as the sweep sees it: left end `l` < right end `r` lexicographically.
#[derive(Debug, Clone, Copy)]
struct Seg {
    l: Coord<f64>,
    r: Coord<f64>,
    id: usize,
}

impl Seg {
    /// Position of `self` relative to `t`, where `t` starts no later than `self`.
    fn side_of(&self, t: &Seg) -> Ordering {
        let mut o = orient(t.l, t.r, self.l);
        if o == Orientation::Collinear {
            o = orient(t.l, t.r, self.r);
        }
        match o {
            Orientation::CounterClockwise => Ordering::Greater,
            Orientation::Clockwise => Ordering::Less,
            // Collinear overlap: a contact the neighbour test reports; any fixed order will do.
            Orientation::Collinear => self.id.cmp(&t.id),
        }
    }
}

impl PartialEq for Seg {
    fn eq(&self, other: &Self) -> bool {
        self.id == other.id
    }
}
impl Eq for Seg {}
impl PartialOrd for Seg {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Seg {
    fn cmp(&self, other: &Self) -> Ordering {
        if self.id == other.id {
            Ordering::Equal
        } else if lex_cmp(other.l, self.l) != Ordering::Greater {
            self.side_of(other)
        } else {
            other.side_of(self).reverse()
        }
    }
}

/// True when edges `i` and `j` of an `n`-vertex ring follow each other.
fn consecutive(i: usize, j: usize, n: usize) -> bool {
    (i + 1) % n == j || (j + 1) % n == i
}

/// True when edges `a` and `b` meet in a way a simple ring forbids.
fn forbidden(a: &Seg, b: &Seg, n: usize) -> bool {
    match meet(a.l, a.r, b.l, b.r) {
        Meet::Apart => false,
        Meet::Point => !consecutive(a.id, b.id, n),
        Meet::Overlap => true,
    }
}

fn contact(a: &Seg, b: &Seg) -> Sweep {
    Sweep::Contact(a.id.min(b.id), a.id.max(b.id))
}

/// Finds two edges of an open ring that meet where a simple ring would not, or proves there are
/// none. O(n log n). See the module doc for the preconditions.
pub(crate) fn find_self_intersection(ring: &[Coord<f64>]) -> Sweep {
    let n = ring.len();
    if n < 3 {
        return Sweep::Simple;
    }
    let segs: Vec<Seg> = (0..n)
        .map(|i| {
            let a = ring[i];
            let b = ring[(i + 1) % n];
            let (l, r) = sorted(a, b);
            Seg { l, r, id: i }
        })
        .collect();
    // (point, 0 = removal / 1 = insertion, edge)
    let mut events: Vec<(Coord<f64>, u8, usize)> = Vec::with_capacity(2 * n);
    for s in &segs {
        events.push((s.l, 1, s.id));
        events.push((s.r, 0, s.id));
    }
    events.sort_by(|a, b| lex_cmp(a.0, b.0).then(a.1.cmp(&b.1)).then(a.2.cmp(&b.2)));

    let mut status: BTreeSet<Seg> = BTreeSet::new();
    for &(_, kind, id) in &events {
        let Some(s) = segs.get(id) else {
            return Sweep::Inconsistent;
        };
        let below = status.range(..*s).next_back().copied();
        let above = status.range((Bound::Excluded(*s), Bound::Unbounded)).next().copied();
        if kind == 0 {
            if !status.remove(s) {
                return Sweep::Inconsistent;
            }
            if let (Some(a), Some(b)) = (below, above) {
                if forbidden(&a, &b, n) {
                    return contact(&a, &b);
                }
            }
        } else {
            if !status.insert(*s) {
                return Sweep::Inconsistent;
            }
            for t in [below, above].into_iter().flatten() {
                if forbidden(s, &t, n) {
                    return contact(s, &t);
                }
            }
        }
    }
    Sweep::Simple
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn c(x: f64, y: f64) -> Coord<f64> {
        Coord { x, y }
    }

    fn ring(pts: &[(f64, f64)]) -> Vec<Coord<f64>> {
        pts.iter().map(|&(x, y)| c(x, y)).collect()
    }

    /// O(n^2) reference.
    fn brute(ring: &[Coord<f64>]) -> bool {
        let n = ring.len();
        for i in 0..n {
            for j in (i + 1)..n {
                let m = meet(ring[i], ring[(i + 1) % n], ring[j], ring[(j + 1) % n]);
                let bad = match m {
                    Meet::Apart => false,
                    Meet::Point => !consecutive(i, j, n),
                    Meet::Overlap => true,
                };
                if bad {
                    return true;
                }
            }
        }
        false
    }

    #[test]
    fn square_is_simple() {
        let r = ring(&[(0., 0.), (1., 0.), (1., 1.), (0., 1.)]);
        assert_eq!(find_self_intersection(&r), Sweep::Simple);
    }

    #[test]
    fn bowtie_crosses() {
        let r = ring(&[(0., 0.), (1., 1.), (1., 0.), (0., 1.)]);
        assert_eq!(find_self_intersection(&r), Sweep::Contact(0, 2));
    }

    #[test]
    fn vertex_on_edge_is_a_contact() {
        // Vertex (1, 0) of the notch lies on the bottom edge.
        let r = ring(&[(0., 0.), (2., 0.), (2., 2.), (1., 0.), (0., 2.)]);
        assert!(matches!(find_self_intersection(&r), Sweep::Contact(..)));
    }

    #[test]
    fn spike_back_along_an_edge_is_a_contact() {
        let r = ring(&[(0., 0.), (2., 0.), (1., 0.), (1., 1.)]);
        assert!(matches!(find_self_intersection(&r), Sweep::Contact(..)));
    }

    #[test]
    fn collinear_vertices_are_fine() {
        let r = ring(&[(0., 0.), (1., 0.), (2., 0.), (2., 2.), (0., 2.), (0., 1.)]);
        assert_eq!(find_self_intersection(&r), Sweep::Simple);
    }

    #[test]
    fn vertical_edges_on_one_line() {
        // Comb: two vertical edges on x = 1 that do not touch, and one that does.
        let ok = ring(&[
            (0., 0.),
            (3., 0.),
            (3., 3.),
            (1., 3.),
            (1., 2.),
            (2., 2.),
            (2., 1.),
            (1., 1.),
            (1., 0.5),
            (0., 0.5),
        ]);
        assert!(!brute(&ok));
        assert_eq!(find_self_intersection(&ok), Sweep::Simple);
        let bad = ring(&[
            (0., 0.),
            (3., 0.),
            (3., 3.),
            (1., 3.),
            (1., 1.),
            (2., 1.),
            (2., 2.),
            (1., 2.5),
            (1., 0.5),
            (0., 0.5),
        ]);
        assert!(brute(&bad));
        assert!(matches!(find_self_intersection(&bad), Sweep::Contact(..)));
    }

    /// A star with many spikes: every vertical line crosses thousands of edges (the case that
    /// makes bounding-box filters quadratic); the sweep stays O(n log n).
    #[test]
    fn big_star_is_fast() {
        let n = 100_000;
        let r: Vec<Coord<f64>> = (0..n)
            .map(|i| {
                let a = i as f64 / n as f64 * std::f64::consts::TAU;
                let rad = if i % 2 == 0 { 100.0 } else { 50.0 };
                c(rad * a.cos(), rad * a.sin())
            })
            .collect();
        let t = std::time::Instant::now();
        assert_eq!(find_self_intersection(&r), Sweep::Simple);
        let mut bad = r.clone();
        bad.swap(n / 2, n / 2 + 2);
        assert!(matches!(find_self_intersection(&bad), Sweep::Contact(..)));
        assert!(t.elapsed().as_secs_f64() < 20.0, "took {:?}", t.elapsed());
    }

    fn dedup_open(mut v: Vec<Coord<f64>>) -> Vec<Coord<f64>> {
        v.dedup();
        while v.len() > 1 && v.first() == v.last() {
            v.pop();
        }
        v
    }

    fn has_duplicate_vertex(v: &[Coord<f64>]) -> bool {
        let mut s = v.to_vec();
        s.sort_by(|a, b| lex_cmp(*a, *b));
        s.windows(2).any(|w| w[0] == w[1])
    }

    /// 3 to 9 distinct points of a 5 x 5 grid, in random order.
    fn grid_ring() -> impl Strategy<Value = Vec<(i32, i32)>> {
        let grid: Vec<(i32, i32)> = (0..5).flat_map(|x| (0..5).map(move |y| (x, y))).collect();
        proptest::sample::subsequence(grid, 3..10).prop_shuffle()
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(3000))]
        /// On a small grid (many collinear, vertical and touching configurations) the sweep
        /// agrees with the quadratic reference.
        #[test]
        fn sweep_matches_brute_force(pts in grid_ring()) {
            let v: Vec<Coord<f64>> = pts.iter().map(|&(x, y)| c(x as f64, y as f64)).collect();
            let got = find_self_intersection(&v);
            prop_assert_ne!(got, Sweep::Inconsistent);
            prop_assert_eq!(matches!(got, Sweep::Contact(..)), brute(&v), "{:?}", v);
        }

        /// Grid points in angular order around their centroid: mostly simple rings, with the
        /// touching and collinear cases that ties in angle give.
        #[test]
        fn sweep_matches_brute_force_star(pts in grid_ring()) {
            let n = pts.len() as f64;
            let cx = pts.iter().map(|p| p.0 as f64).sum::<f64>() / n;
            let cy = pts.iter().map(|p| p.1 as f64).sum::<f64>() / n;
            let mut v: Vec<Coord<f64>> = pts.iter().map(|&(x, y)| c(x as f64, y as f64)).collect();
            v.sort_by(|a, b| (a.y - cy).atan2(a.x - cx).total_cmp(&(b.y - cy).atan2(b.x - cx)));
            let got = find_self_intersection(&v);
            prop_assert_ne!(got, Sweep::Inconsistent);
            prop_assert_eq!(matches!(got, Sweep::Contact(..)), brute(&v), "{:?}", v);
        }

        /// Off-grid coordinates (general position plus near-degenerate rounding).
        #[test]
        fn sweep_matches_brute_force_float(pts in proptest::collection::vec((-1.0f64..1.0, -1.0f64..1.0), 3..12)) {
            let v = dedup_open(pts.iter().map(|&(x, y)| c(x, y)).collect());
            prop_assume!(v.len() >= 3 && !has_duplicate_vertex(&v));
            let got = find_self_intersection(&v);
            prop_assert_eq!(matches!(got, Sweep::Contact(..)), brute(&v));
        }
    }
}
