//! The exact order: dynamic programming over the subsets of clusters (Held–Karp over their
//! nodes), and the exact choice of every cluster's node for a given order.

use super::problem::{El, Tour};

/// Rounds of [`exact`] before its last tour is taken as it stands.
const EXACT_ROUNDS: usize = 40;

/// Rounds of [`best_nodes`], likewise.
const NODE_ROUNDS: usize = 20;

/// Most entries of the exact solver's table (2ⁿ subsets × the nodes): 12 MB with its
/// back-pointers. Larger problems go to the local search whatever the options ask.
pub(super) const MAX_TABLE: usize = 1 << 20;

/// Whether the exact solver takes the clusters `ids` of `t` (within [`MAX_TABLE`]).
pub(super) fn fits(t: &Tour, ids: &[usize]) -> bool {
    let nodes: usize = ids.iter().map(|&c| t.n_nodes(c)).sum();
    ids.len() < usize::BITS as usize - 1 && (1usize << ids.len()).saturating_mul(nodes) <= MAX_TABLE
}

/// The best tour over the clusters `ids`, exactly: dynamic programming over subsets on lower
/// bounds of the legs (the transits found so far, the straight distance for the others), the
/// legs of its tour then found, and again until the tour uses found legs only: it is then
/// optimal, as every other tour is at least as long as its lower bound. At most
/// [`EXACT_ROUNDS`] rounds.
pub(super) fn exact(t: &mut Tour, ids: &[usize]) -> Vec<El> {
    let mut tour = Vec::new();
    for _ in 0..EXACT_ROUNDS {
        tour = exact_on_bounds(t, ids);
        if t.unknown_legs(&tour) == 0 {
            break;
        }
        t.length(&tour);
    }
    tour
}

/// One round of [`exact`]: the dynamic programme on the current lower bounds.
fn exact_on_bounds(t: &mut Tour, ids: &[usize]) -> Vec<El> {
    let n = ids.len();
    // The nodes of all clusters in one list: (position in ids, node).
    let flat: Vec<(usize, usize)> =
        ids.iter().enumerate().flat_map(|(i, &c)| (0..t.n_nodes(c)).map(move |v| (i, v))).collect();
    let nodes = flat.len();
    let el = |a: usize| (ids[flat[a].0], flat[a].1);
    let full = (1usize << n) - 1;
    let mut dp = vec![f64::INFINITY; (full + 1) * nodes];
    let mut from = vec![u32::MAX; (full + 1) * nodes];
    for a in 0..nodes {
        dp[(1 << flat[a].0) * nodes + a] = t.first(el(a));
    }
    // The legs between nodes, once: leg[a][b].
    let mut leg = vec![0.0; nodes * nodes];
    for a in 0..nodes {
        for b in 0..nodes {
            if flat[a].0 != flat[b].0 {
                leg[a * nodes + b] = t.leg_lb(el(a), el(b));
            }
        }
    }
    for mask in 1..=full {
        for a in 0..nodes {
            let here = dp[mask * nodes + a];
            if !here.is_finite() || mask & (1 << flat[a].0) == 0 {
                continue;
            }
            for b in 0..nodes {
                let bit = 1 << flat[b].0;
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
        let c = dp[full * nodes + a] + t.last(el(a));
        if c < end.0 {
            end = (c, a);
        }
    }
    let mut out = Vec::with_capacity(n);
    let (mut mask, mut a) = (full, end.1);
    loop {
        out.push(el(a));
        let p = from[mask * nodes + a];
        mask &= !(1 << flat[a].0);
        if p == u32::MAX || mask == 0 {
            break;
        }
        a = p as usize;
    }
    out.reverse();
    out
}

/// The best node of every cluster for the order of `tour` (a dynamic programme along it, on
/// lower bounds of the legs refined as in [`exact`]).
pub(super) fn best_nodes(t: &mut Tour, tour: &mut [El]) {
    for _ in 0..NODE_ROUNDS {
        nodes_on_bounds(t, tour);
        if t.unknown_legs(tour) == 0 {
            break;
        }
        t.length(tour);
    }
}

/// One round of [`best_nodes`].
fn nodes_on_bounds(t: &mut Tour, tour: &mut [El]) {
    let n = tour.len();
    if n == 0 {
        return;
    }
    // cost[i][v]: the least cost of the tour up to position i flown at node v; from: the node
    // before it.
    let mut cost: Vec<Vec<f64>> = Vec::with_capacity(n);
    let mut from: Vec<Vec<usize>> = Vec::with_capacity(n);
    let c0 = tour[0].0;
    cost.push((0..t.n_nodes(c0)).map(|v| t.first((c0, v))).collect());
    from.push(vec![0; t.n_nodes(c0)]);
    for i in 1..n {
        let (a, b) = (tour[i - 1].0, tour[i].0);
        let mut ci = Vec::with_capacity(t.n_nodes(b));
        let mut fi = Vec::with_capacity(t.n_nodes(b));
        for v in 0..t.n_nodes(b) {
            let mut best = (f64::INFINITY, 0);
            for (u, &cu) in cost[i - 1].iter().enumerate() {
                let c = cu + t.leg_lb((a, u), (b, v));
                if c < best.0 {
                    best = (c, u);
                }
            }
            ci.push(best.0);
            fi.push(best.1);
        }
        cost.push(ci);
        from.push(fi);
    }
    let z = tour[n - 1].0;
    let mut v = (0..t.n_nodes(z))
        .map(|v| (cost[n - 1][v] + t.last((z, v)), v))
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|x| x.1)
        .unwrap_or(0);
    for i in (0..n).rev() {
        tour[i].1 = v;
        v = from[i][v];
    }
}
