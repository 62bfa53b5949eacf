//! The order of the cells optimised (issue #28): a generalised travelling salesman path over the
//! cells, where each cell is one cluster of four nodes (its entry corners; the exit corner
//! follows from the entry and the cell's row count) and the cost of going from one cell to the
//! next is the true free-space transit from the exit to the entry (straight where that is free,
//! else [`FreeSpace::shortest_path`]). The path starts wherever `start_cost` prices the first
//! entry (the aircraft's position, or the headland loop whose seam is chosen afterwards) and may
//! end with a cost `end_cost` of the last exit (the way home).
//!
//! Up to [`TourOptions::exact_max_cells`] cells the order is exact: dynamic programming over the
//! subsets of cells (Held–Karp with four nodes per cell, O(2ⁿ·(4n)²)). Beyond, an iterated local
//! search: the nearest-first order is the first tour, improved by 2-opt (a run of cells flown in
//! reverse) and Or-opt (a run of one to three cells moved, either way round) restricted to each
//! cell's nearest neighbours, then every cell's corner re-chosen exactly for the order (a
//! dynamic programme along it); restarts perturb the best tour with a double bridge drawn from a
//! fixed-seed generator. Everything is deterministic: the work is counted in move evaluations
//! ([`TourOptions::max_evaluations`]), never timed, so a loaded machine or a debug build plans
//! the same bytes (a clock cap here once made plans change with the machine's load; a caller's
//! time budget stops the plan with an error instead, [`crate::control`]). The result is never worse than nearest-first in this cost (the first tour is kept unless beaten).

use crate::config::RouteEffort;
use crate::geom::dist;
use crate::headland::loop_from;
use crate::route::order::{entry_exit, order_cells, Entry};
use crate::route::transit::FreeSpace;
use crate::swath::RowCell;
use geo::Coord;

/// How hard the optimiser works (what `--route-effort` chooses, see
/// [`crate::config::RouteEffort::tour_options`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TourOptions {
    /// Most cells ordered exactly by dynamic programming over subsets.
    pub exact_max_cells: usize,
    /// Restarts of the local search (double-bridge perturbations of the best tour).
    pub restarts: u32,
    /// Nearest cells each move considers joining.
    pub neighbours: usize,
    /// Work after which the search stops, in move evaluations, a transit computed counting
    /// [`SEARCH_WORK`] (keeps the result deterministic, unlike a clock).
    pub max_evaluations: u64,
}

/// What each effort does: `None` for [`RouteEffort::Fast`] (nearest first, no optimiser).
pub fn tour_options(effort: RouteEffort) -> Option<TourOptions> {
    match effort {
        RouteEffort::Fast => None,
        RouteEffort::Default => {
            Some(TourOptions { exact_max_cells: 8, restarts: 12, neighbours: 8, max_evaluations: 600_000 })
        }
        RouteEffort::Thorough => {
            Some(TourOptions { exact_max_cells: 12, restarts: 200, neighbours: 12, max_evaluations: 8_000_000 })
        }
    }
}

/// A transit computed counts as this many move evaluations in [`TourOptions::max_evaluations`]:
/// about the ratio of their times on the public fields.
pub const SEARCH_WORK: u64 = 1000;

/// Seed of the restarts' generator (any fixed value: the plans depend on it).
const SEED: u64 = 0x2802_2026_0000_0028;

/// Cost of a transit that finds no free path (the cells lie in pieces of the free space no path
/// joins): large, so that such a leg is taken only when no order avoids it, yet finite.
const BLOCKED_M: f64 = 1e9;

/// More cells than this get no cost matrix (8 MB at 256 cells, a corner pair each): they are
/// taken nearest first.
const MAX_MATRIX_CELLS: usize = 256;

/// Most cells the exact solver takes, whatever [`TourOptions::exact_max_cells`] asks: its table
/// holds 2ⁿ·4n costs (16 MB at 16 cells).
const MAX_EXACT_CELLS: usize = 16;

/// The costs of the transits between cell corners, computed when first asked and kept.
struct Costs<'a> {
    free: &'a FreeSpace,
    /// Corner `4·cell + k`: k = 0 bottom-left, 1 bottom-right, 2 top-left, 3 top-right.
    corners: Vec<Coord<f64>>,
    /// Symmetric matrix over the corners, NaN where not yet computed.
    m: Vec<f64>,
    /// Transits computed so far.
    searches: u64,
}

impl<'a> Costs<'a> {
    fn new(free: &'a FreeSpace, cells: &[RowCell]) -> Costs<'a> {
        let mut corners = Vec::with_capacity(4 * cells.len());
        for c in cells {
            for v in 0..4 {
                corners.push(entry_exit(c, variant(0, v)).map(|p| p.0).unwrap_or_default());
            }
        }
        let n = corners.len();
        Costs { free, corners, m: vec![f64::NAN; n * n], searches: 0 }
    }

    /// A lower bound of the transit from corner `a` to corner `b`: the transit when known, else
    /// the straight distance (no free path is shorter).
    fn lb(&self, a: usize, b: usize) -> f64 {
        let c = self.m[a * self.corners.len() + b];
        if c.is_nan() {
            dist(self.corners[a], self.corners[b])
        } else {
            c
        }
    }

    /// Whether the transit from `a` to `b` is known.
    fn known(&self, a: usize, b: usize) -> bool {
        !self.m[a * self.corners.len() + b].is_nan()
    }

    /// The transit from corner `a` to corner `b`, m.
    fn get(&mut self, a: usize, b: usize) -> f64 {
        let n = self.corners.len();
        let c = self.m[a * n + b];
        if !c.is_nan() {
            return c;
        }
        let (p, q) = (self.corners[a], self.corners[b]);
        self.searches += 1;
        let d = if self.free.segment_is_free(p, q) {
            dist(p, q)
        } else {
            self.free
                .shortest_path(p, q)
                .map(|path| path.windows(2).map(|w| dist(w[0], w[1])).sum())
                .unwrap_or(BLOCKED_M)
        };
        self.m[a * n + b] = d;
        self.m[b * n + a] = d;
        d
    }
}

/// Entry `v` (0..4) of `cell`: 0 bottom-left, 1 bottom-right, 2 top-left, 3 top-right.
fn variant(cell: usize, v: usize) -> Entry {
    Entry { cell, from_top: v >= 2, first_leftward: v % 2 == 1 }
}

/// The entry number (0..4) of `e`.
fn variant_of(e: Entry) -> usize {
    usize::from(e.from_top) * 2 + usize::from(e.first_leftward)
}

/// The corner (0..4) a cell of `rows` rows is left at when entered at corner `v`.
fn exit_corner(rows: usize, v: usize) -> usize {
    let top = v < 2; // entered at the bottom: left at the top
    let first_left = v % 2 == 1;
    let last_left = first_left ^ (rows.saturating_sub(1) % 2 == 1);
    // A leftward row ends at its left end.
    usize::from(top) * 2 + usize::from(!last_left)
}

/// The entry that flies the same rows backwards: entered where `v` leaves, left where it enters.
fn reverse_variant(rows: usize, v: usize) -> usize {
    exit_corner(rows, v)
}

/// The optimiser's problem: the cells' corner costs, their row counts and the path's two ends.
struct Tour<'a, 'b> {
    costs: Costs<'a>,
    rows: Vec<usize>,
    start_cost: &'b dyn Fn(Coord<f64>) -> f64,
    end_cost: &'b dyn Fn(Coord<f64>) -> f64,
    /// `start_cost` and `end_cost` of each corner, NaN until asked.
    start_memo: Vec<f64>,
    end_memo: Vec<f64>,
    evaluations: u64,
}

impl Tour<'_, '_> {
    fn entry(&self, c: usize, v: usize) -> usize {
        4 * c + v
    }
    fn exit(&self, c: usize, v: usize) -> usize {
        4 * c + exit_corner(self.rows[c], v)
    }
    /// Leg from node (a, va) to node (b, vb).
    fn leg(&mut self, a: usize, va: usize, b: usize, vb: usize) -> f64 {
        self.evaluations += 1;
        let (x, y) = (self.exit(a, va), self.entry(b, vb));
        self.costs.get(x, y)
    }
    /// A lower bound of the leg (see [`Costs::lb`]).
    fn leg_lb(&mut self, a: usize, va: usize, b: usize, vb: usize) -> f64 {
        self.evaluations += 1;
        let (x, y) = (self.exit(a, va), self.entry(b, vb));
        self.costs.lb(x, y)
    }
    /// Whether the leg's cost is known.
    fn leg_known(&self, a: usize, va: usize, b: usize, vb: usize) -> bool {
        self.costs.known(self.exit(a, va), self.entry(b, vb))
    }
    /// Cost of entering the tour at node (c, v).
    fn first(&mut self, c: usize, v: usize) -> f64 {
        let k = self.entry(c, v);
        if self.start_memo[k].is_nan() {
            self.start_memo[k] = (self.start_cost)(self.costs.corners[k]);
        }
        self.start_memo[k]
    }
    /// Cost of leaving the tour from node (c, v).
    fn last(&mut self, c: usize, v: usize) -> f64 {
        let k = self.exit(c, v);
        if self.end_memo[k].is_nan() {
            self.end_memo[k] = (self.end_cost)(self.costs.corners[k]);
        }
        self.end_memo[k]
    }
    /// The length of the tour `t` (cell, entry) in this cost.
    fn length(&mut self, t: &[(usize, usize)]) -> f64 {
        let Some((&(c0, v0), &(cz, vz))) = t.first().zip(t.last()) else { return 0.0 };
        let mut s = self.first(c0, v0) + self.last(cz, vz);
        for w in t.windows(2) {
            s += self.leg(w[0].0, w[0].1, w[1].0, w[1].1);
        }
        s
    }
}

/// The cells' order after the headland loops (`loops_s` flown in `loop_order`, each closed ring
/// started at the midpoint of one of its edges), from `start` (None: anywhere): the loops before
/// the last are started as nearest-first starts them (nearest the aircraft), and the last one's
/// seam is chosen with the cells, at the edge midpoint m that makes |here − m| + |m − first
/// entry| least, `here` being where the loop before it ends (nothing without a start). Gives the
/// cells' order and that seam (None without loops).
pub fn plan_cells_after_loops(
    free: &FreeSpace,
    loops_s: &[Vec<Coord<f64>>],
    loop_order: &[usize],
    cells: &[RowCell],
    start: Option<Coord<f64>>,
    opts: &TourOptions,
) -> (Vec<Entry>, Option<Coord<f64>>) {
    let ring = |i: usize| geo::LineString::from(loops_s[i].clone());
    let Some((&last, before)) = loop_order.split_last() else {
        let start_cost = |p: Coord<f64>| start.map_or(0.0, |s| dist(s, p));
        return (optimise_cells(cells, free, start, &start_cost, &|_| 0.0, opts), None);
    };
    let mut here = start;
    for &i in before {
        let h = here.or(loops_s[i].first().copied()).unwrap_or_default();
        here = loop_from(&ring(i), h).first().copied().or(here);
    }
    let pts = &loops_s[last];
    let seams: Vec<Coord<f64>> =
        pts.windows(2).map(|w| Coord { x: 0.5 * (w[0].x + w[1].x), y: 0.5 * (w[0].y + w[1].y) }).collect();
    let via = |m: Coord<f64>, p: Coord<f64>| here.map_or(0.0, |h| dist(h, m)) + dist(m, p);
    let best_seam = |p: Coord<f64>| seams.iter().map(|&m| (via(m, p), m)).min_by(|a, b| a.0.total_cmp(&b.0));
    // Nearest-first starts where the last loop ends when started nearest the aircraft.
    let greedy_start = here.or(pts.first().copied()).and_then(|h| loop_from(&ring(last), h).first().copied());
    let start_cost = |p: Coord<f64>| best_seam(p).map_or(0.0, |b| b.0);
    let order = optimise_cells(cells, free, greedy_start, &start_cost, &|_| 0.0, opts);
    let first = order.first().and_then(|e| entry_exit(&cells[e.cell], *e)).map(|x| x.0);
    (order, first.and_then(best_seam).map(|b| b.1))
}

/// The cells (`cells`, sweep frame) in an optimised order, each with its entry corner; transits
/// through `free`. `start`: where nearest-first (the first tour) starts. `start_cost(p)`: the cost of entering the first cell at `p`; `end_cost(p)`:
/// that of leaving the last at `p` (0 for an open end). Cells without rows are left out, as
/// nearest-first leaves them out.
pub fn optimise_cells(
    cells: &[RowCell],
    free: &FreeSpace,
    start: Option<Coord<f64>>,
    start_cost: &dyn Fn(Coord<f64>) -> f64,
    end_cost: &dyn Fn(Coord<f64>) -> f64,
    opts: &TourOptions,
) -> Vec<Entry> {
    let greedy = order_cells(cells, start);
    if greedy.len() <= 1 || cells.len() > MAX_MATRIX_CELLS {
        return greedy;
    }
    let mut tour = Tour {
        costs: Costs::new(free, cells),
        rows: cells.iter().map(|c| c.rows.len()).collect(),
        start_cost,
        end_cost,
        start_memo: vec![f64::NAN; 4 * cells.len()],
        end_memo: vec![f64::NAN; 4 * cells.len()],
        evaluations: 0,
    };
    let ids: Vec<usize> = greedy.iter().map(|e| e.cell).collect();
    let first: Vec<(usize, usize)> = greedy.iter().map(|e| (e.cell, variant_of(*e))).collect();
    let first_len = tour.length(&first);
    let best = if ids.len() <= opts.exact_max_cells.min(MAX_EXACT_CELLS) {
        exact(&mut tour, &ids)
    } else {
        search(&mut tour, first.clone(), opts)
    };
    let best_len = tour.length(&best);
    // Kept only when strictly shorter (by more than round-off): otherwise nearest-first stays.
    let chosen = if best_len < first_len - 1e-6 { best } else { first };
    chosen.into_iter().map(|(c, v)| variant(c, v)).collect()
}

/// The best tour over the cells `ids`, exactly: dynamic programming over subsets on lower bounds
/// of the legs (the transits found so far, the straight distance for the others), the legs of
/// its tour then found, and again until the tour uses found legs only: it is then optimal, as
/// every other tour is at least as long as its lower bound. At most [`EXACT_ROUNDS`] rounds.
fn exact(t: &mut Tour, ids: &[usize]) -> Vec<(usize, usize)> {
    let mut tour = Vec::new();
    for _ in 0..EXACT_ROUNDS {
        tour = exact_on_bounds(t, ids);
        let unknown = tour.windows(2).filter(|w| !t.leg_known(w[0].0, w[0].1, w[1].0, w[1].1)).count();
        if unknown == 0 {
            break;
        }
        t.length(&tour);
    }
    tour
}

/// Rounds of [`exact`] before its last tour is taken as it stands.
const EXACT_ROUNDS: usize = 40;

/// Rounds of [`best_entries`], likewise.
const ENTRY_ROUNDS: usize = 20;

/// One round of [`exact`]: the dynamic programme on the current lower bounds.
fn exact_on_bounds(t: &mut Tour, ids: &[usize]) -> Vec<(usize, usize)> {
    let n = ids.len();
    let nodes = 4 * n;
    let full = (1usize << n) - 1;
    let mut dp = vec![f64::INFINITY; (full + 1) * nodes];
    let mut from = vec![u32::MAX; (full + 1) * nodes];
    for (i, &c) in ids.iter().enumerate() {
        for v in 0..4 {
            dp[(1 << i) * nodes + 4 * i + v] = t.first(c, v);
        }
    }
    // The legs between nodes, once: leg[a][b] for node a = 4i + v.
    let mut leg = vec![0.0; nodes * nodes];
    for a in 0..nodes {
        for b in 0..nodes {
            if a / 4 != b / 4 {
                leg[a * nodes + b] = t.leg_lb(ids[a / 4], a % 4, ids[b / 4], b % 4);
            }
        }
    }
    for mask in 1..=full {
        for a in 0..nodes {
            let here = dp[mask * nodes + a];
            if !here.is_finite() || mask & (1 << (a / 4)) == 0 {
                continue;
            }
            for b in 0..nodes {
                let bit = 1 << (b / 4);
                if mask & bit != 0 {
                    continue;
                }
                let k = (mask | bit) * nodes + b;
                let c = here + leg[a * nodes + b];
                if c < dp[k] {
                    dp[k] = c;
                    from[k] = a as u32;
                }
            }
        }
    }
    let mut end = (f64::INFINITY, 0usize);
    for a in 0..nodes {
        let c = dp[full * nodes + a] + t.last(ids[a / 4], a % 4);
        if c < end.0 {
            end = (c, a);
        }
    }
    let mut out = Vec::with_capacity(n);
    let (mut mask, mut a) = (full, end.1);
    loop {
        out.push((ids[a / 4], a % 4));
        let p = from[mask * nodes + a];
        mask &= !(1 << (a / 4));
        if p == u32::MAX || mask == 0 {
            break;
        }
        a = p as usize;
    }
    out.reverse();
    out
}

/// The best entries for the cells in the order of `t` (a dynamic programme along it, on lower
/// bounds of the legs refined as in [`exact`]).
fn best_entries(t: &mut Tour, tour: &mut [(usize, usize)]) {
    for _ in 0..ENTRY_ROUNDS {
        entries_on_bounds(t, tour);
        let unknown = tour.windows(2).filter(|w| !t.leg_known(w[0].0, w[0].1, w[1].0, w[1].1)).count();
        if unknown == 0 {
            break;
        }
        t.length(tour);
    }
}

/// One round of [`best_entries`].
fn entries_on_bounds(t: &mut Tour, tour: &mut [(usize, usize)]) {
    let n = tour.len();
    if n == 0 {
        return;
    }
    let mut cost = vec![[0.0f64; 4]; n];
    let mut from = vec![[0usize; 4]; n];
    for (v, c) in cost[0].iter_mut().enumerate() {
        *c = t.first(tour[0].0, v);
    }
    for i in 1..n {
        let before = cost[i - 1];
        for v in 0..4 {
            let mut b = (f64::INFINITY, 0);
            for (u, &cu) in before.iter().enumerate() {
                let c = cu + t.leg_lb(tour[i - 1].0, u, tour[i].0, v);
                if c < b.0 {
                    b = (c, u);
                }
            }
            cost[i][v] = b.0;
            from[i][v] = b.1;
        }
    }
    let mut v = (0..4)
        .map(|v| (cost[n - 1][v] + t.last(tour[n - 1].0, v), v))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|x| x.1)
        .unwrap_or(0);
    for i in (0..n).rev() {
        tour[i].1 = v;
        v = from[i][v];
    }
}

/// A small fixed-seed generator for the restarts (SplitMix64).
struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// A number in 0..n (n > 0).
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// Iterated local search from `first`.
fn search(t: &mut Tour, first: Vec<(usize, usize)>, opts: &TourOptions) -> Vec<(usize, usize)> {
    let near = neighbours(t, &first, opts.neighbours);
    // A cancel or a spent time budget (crate::control) ends the search too; the route stage then
    // stops at its next checkpoint. Without a control the checkpoint is always Ok.
    let out_of_time = |t: &Tour| t.evaluations + SEARCH_WORK * t.costs.searches >= opts.max_evaluations || stopped();
    let mut best = first;
    improve(t, &mut best, &near, &out_of_time);
    let mut best_len = t.length(&best);
    let mut rng = SplitMix(SEED);
    for _ in 0..opts.restarts {
        if out_of_time(t) || best.len() < 8 {
            break;
        }
        let mut cand = double_bridge(&best, &mut rng);
        improve(t, &mut cand, &near, &out_of_time);
        let len = t.length(&cand);
        if len < best_len - 1e-9 {
            best = cand;
            best_len = len;
        }
    }
    best
}

/// Each cell's `k` nearest other cells, by the straight distance between their nearest corners.
fn neighbours(t: &Tour, tour: &[(usize, usize)], k: usize) -> Vec<Vec<usize>> {
    let ncells = t.rows.len();
    let mut near = vec![Vec::new(); ncells];
    let corners = &t.costs.corners;
    let gap = |a: usize, b: usize| {
        let mut m = f64::INFINITY;
        for i in 0..4 {
            for j in 0..4 {
                m = m.min(dist(corners[4 * a + i], corners[4 * b + j]));
            }
        }
        m
    };
    for &(a, _) in tour {
        let mut others: Vec<(f64, usize)> = tour.iter().filter(|x| x.0 != a).map(|&(b, _)| (gap(a, b), b)).collect();
        others.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.cmp(&y.1)));
        near[a] = others.into_iter().take(k).map(|x| x.1).collect();
    }
    near
}

/// The double bridge: the tour cut in four runs A B C D and joined A C B D.
fn double_bridge(t: &[(usize, usize)], rng: &mut SplitMix) -> Vec<(usize, usize)> {
    let n = t.len();
    let mut cut = [1 + rng.below(n - 1), 1 + rng.below(n - 1), 1 + rng.below(n - 1)];
    cut.sort_unstable();
    let [a, b, c] = cut;
    let mut out = Vec::with_capacity(n);
    out.extend_from_slice(&t[..a]);
    out.extend_from_slice(&t[b..c]);
    out.extend_from_slice(&t[a..b]);
    out.extend_from_slice(&t[c..]);
    out
}

/// True when a cancel or a spent time budget ([`crate::control`]) asks the plan to stop: the
/// moves then end their pass at once (the route stage stops at its next checkpoint). Always false
/// without a control, so plans do not depend on it.
fn stopped() -> bool {
    crate::control::checkpoint("route").is_err()
}

/// Local search to a local optimum: 2-opt and Or-opt moves until none improves, then the entries
/// re-chosen for the order, and again while that helps.
fn improve(t: &mut Tour, tour: &mut Vec<(usize, usize)>, near: &[Vec<usize>], stop: &dyn Fn(&Tour) -> bool) {
    let mut len = t.length(tour);
    loop {
        while !stop(t) && (two_opt(t, tour, near) || or_opt(t, tour, near)) {}
        best_entries(t, tour);
        let now = t.length(tour);
        if now >= len - 1e-9 || stop(t) {
            break;
        }
        len = now;
    }
}

/// The cost of entering node `x` from position `i - 1` of `tour` (the start when i = 0); its
/// lower bound when `lb`.
fn into(t: &mut Tour, tour: &[(usize, usize)], i: usize, x: (usize, usize), lb: bool) -> f64 {
    if i == 0 {
        t.first(x.0, x.1)
    } else {
        link(t, tour[i - 1], x, lb)
    }
}

/// The cost of leaving node `x` for position `j + 1` of `tour` (the end past the last); its
/// lower bound when `lb`.
fn out_of(t: &mut Tour, tour: &[(usize, usize)], j: usize, x: (usize, usize), lb: bool) -> f64 {
    if j + 1 >= tour.len() {
        t.last(x.0, x.1)
    } else {
        link(t, x, tour[j + 1], lb)
    }
}

/// The leg from node `a` to node `b`, or its lower bound when `lb`.
fn link(t: &mut Tour, a: (usize, usize), b: (usize, usize), lb: bool) -> f64 {
    if lb {
        t.leg_lb(a.0, a.1, b.0, b.1)
    } else {
        t.leg(a.0, a.1, b.0, b.1)
    }
}

/// The first improving 2-opt move applied: a run tour[i..=j] flown backwards, where tour[j] is
/// one of the nearest cells of tour[i - 1] (or i = 0). True if one was applied.
fn two_opt(t: &mut Tour, tour: &mut [(usize, usize)], near: &[Vec<usize>]) -> bool {
    let n = tour.len();
    let mut pos = vec![usize::MAX; t.rows.len()];
    for (k, &(c, _)) in tour.iter().enumerate() {
        pos[c] = k;
    }
    for i in 0..n {
        if stopped() {
            return false;
        }
        let candidates: Vec<usize> =
            if i == 0 { (0..n).collect() } else { near[tour[i - 1].0].iter().map(|&c| pos[c]).collect() };
        for j in candidates {
            if j < i || j == usize::MAX {
                continue;
            }
            let rev = |x: (usize, usize), rows: &[usize]| (x.0, reverse_variant(rows[x.0], x.1));
            let (ri, rj) = (rev(tour[i], &t.rows), rev(tour[j], &t.rows));
            let old = into(t, tour, i, tour[i], false) + out_of(t, tour, j, tour[j], false);
            // The new legs' lower bounds first: most moves fail on them without a transit search.
            if into(t, tour, i, rj, true) + out_of(t, tour, j, ri, true) >= old - 1e-9 {
                continue;
            }
            let new = into(t, tour, i, rj, false) + out_of(t, tour, j, ri, false);
            if new < old - 1e-9 {
                tour[i..=j].reverse();
                for x in &mut tour[i..=j] {
                    *x = rev(*x, &t.rows);
                }
                return true;
            }
        }
    }
    false
}

/// The first improving Or-opt move applied: a run of one to three cells moved next to one of the
/// nearest cells of its first (after it) or before the first cell of the tour, either way round.
/// True if one was applied.
fn or_opt(t: &mut Tour, tour: &mut Vec<(usize, usize)>, near: &[Vec<usize>]) -> bool {
    let n = tour.len();
    let mut pos = vec![usize::MAX; t.rows.len()];
    for (k, &(c, _)) in tour.iter().enumerate() {
        pos[c] = k;
    }
    for len in 1..=3usize.min(n.saturating_sub(1)) {
        for i in 0..=n - len {
            if stopped() {
                return false;
            }
            let j = i + len - 1;
            // The run's two joins, which the move removes (legs of the tour: known).
            let joins = into(t, tour, i, tour[i], false) + out_of(t, tour, j, tour[j], false);
            // Insert after position p (a cell near the run's first cell), or before everything.
            let mut after: Vec<Option<usize>> = near[tour[i].0].iter().map(|&c| Some(pos[c])).collect();
            after.extend(near[tour[j].0].iter().map(|&c| Some(pos[c])));
            after.push(None);
            for p in after {
                if p.is_some_and(|p| p == usize::MAX || (i..=j).contains(&p) || p + 1 == i) || (p.is_none() && i == 0) {
                    continue;
                }
                // The cells around the gap the run goes into.
                let prev = p.map(|p| tour[p]);
                let next = match p {
                    Some(p) if p + 1 < n => Some(tour[p + 1]),
                    Some(_) => None,
                    None => Some(tour[0]),
                };
                // The gap's leg, which the move removes too.
                let gap = ends(t, prev, next, false);
                let run: Vec<(usize, usize)> = tour[i..=j].to_vec();
                let mut options = vec![run.clone()];
                options.push(run.iter().rev().map(|&(c, v)| (c, reverse_variant(t.rows[c], v))).collect());
                if len == 1 {
                    for v in 0..4 {
                        options.push(vec![(run[0].0, v)]);
                    }
                }
                let old = joins + gap;
                for o in options {
                    let (f, l) = (o[0], o[o.len() - 1]);
                    // The legs the move adds: where the run was closed up, and the run's two new
                    // joins (the legs inside the run are the same either way round).
                    let added = |t: &mut Tour, lb: bool| {
                        let close = ends(t, i.checked_sub(1).map(|q| tour[q]), tour.get(j + 1).copied(), lb);
                        close + ends(t, prev, Some(f), lb) + ends(t, Some(l), next, lb)
                    };
                    if added(t, true) >= old - 1e-9 {
                        continue;
                    }
                    let added = added(t, false);
                    if added < old - 1e-9 {
                        let ins = p.map_or(0, |p| p + 1);
                        let mut rest: Vec<(usize, usize)> = Vec::with_capacity(n);
                        for (k, x) in tour.iter().enumerate() {
                            if k == ins {
                                rest.extend_from_slice(&o);
                            }
                            if !(i..=j).contains(&k) {
                                rest.push(*x);
                            }
                        }
                        if ins >= n {
                            rest.extend_from_slice(&o);
                        }
                        *tour = rest;
                        return true;
                    }
                }
            }
        }
    }
    false
}

/// The leg from `a` to `b` where None is the tour's open end: the start cost before the first
/// node, the end cost after the last; its lower bound when `lb`.
fn ends(t: &mut Tour, a: Option<(usize, usize)>, b: Option<(usize, usize)>, lb: bool) -> f64 {
    match (a, b) {
        (Some(a), Some(b)) => link(t, a, b, lb),
        (None, Some(b)) => t.first(b.0, b.1),
        (Some(a), None) => t.last(a.0, a.1),
        (None, None) => 0.0,
    }
}

#[cfg(test)]
mod tests;
