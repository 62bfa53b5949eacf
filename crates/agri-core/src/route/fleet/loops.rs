//! Cutting a headland loop among the bands by what its strip overlaps.
//!
//! The loop is walked in short stretches; each goes to the band whose rows its strip overlaps
//! most (the row ends that poke into the headland along a slanted edge). A stretch that overlaps
//! no row (along an edge parallel to the rows, or an outer pass) goes to the band on both sides
//! of it along the loop when they agree, else to the band its strip's inner edge lies in. Where
//! the band changes, the cut is placed where the piece before it overlaps the next band's rows,
//! the piece after it the previous band's rows, and the two pieces each other (at a corner of
//! the loop), least.

use super::quad::{bounds, overlap, rect, strip, Quad, QuadGrid};
use crate::geom::{clamp_soft, dist, SweepFrame};
use geo::Coord;
use std::cell::RefCell;
use std::collections::HashMap;

/// Stretches of loop labelled one by one, in spray widths: fine enough to follow the row ends.
const STRETCH_WIDTHS: f64 = 0.25;
/// Overlaps smaller than this are round-off, m².
const AREA_EPS_M2: f64 = 1e-9;
/// Positions tried for a cut between two labelled stretches, before the finer search.
const CUT_SAMPLES: usize = 24;
/// Steps of the finer search around the best sample.
const CUT_REFINE: usize = 24;
/// A cut keeps at least this far from a vertex of the loop, m (a flat end on a straight leg).
const CUT_VERTEX_KEEP_M: f64 = 0.01;
/// A cut may move this many spray widths from where the labels change, to a place that
/// overlaps less (off a corner of the loop).
const CUT_REACH_WIDTHS: f64 = 2.0;
/// Passes of relabelling stretches by the loops they overlap.
const RELABEL_PASSES: usize = 4;
/// Stretches overlapping each other by this share of a stretch's strip or more form one fold.
const FOLD_SHARE: f64 = 0.25;
/// The two pieces at a cut are checked against each other this many widths either side.
const MUTUAL_WIDTHS: f64 = 2.0;
/// The box a cut search reads the rows in is this much larger than its strips, m: far above the
/// round-off between a strip of part of a leg and the strip of the whole leg.
const REACH_MARGIN_M: f64 = 1e-3;

/// A swath row's strip, sweep frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct RowStrip {
    /// Height of its line.
    pub y: f64,
    /// Its x extent.
    pub x0: f64,
    /// Its x extent.
    pub x1: f64,
    /// Its band.
    pub band: usize,
}

impl RowStrip {
    /// The row as bits (equal bits, the same row).
    fn bits(&self) -> [u64; 4] {
        [self.y.to_bits(), self.x0.to_bits(), self.x1.to_bits(), self.band as u64]
    }
}

/// Rows sorted by height, for lookups near a quad.
pub(super) struct Rows {
    rows: Vec<RowStrip>,
    half: f64,
}

impl Rows {
    /// The rows (any order) of spray width `2·half`.
    pub fn new(mut rows: Vec<RowStrip>, half: f64) -> Self {
        rows.sort_by(|a, b| a.y.total_cmp(&b.y));
        Rows { rows, half }
    }

    /// Area quad `q` shares with the rows of each band (added to `acc`, indexed by band), or
    /// only with the rows of band `only`.
    fn shared(&self, q: &Quad, only: Option<usize>, acc: &mut dyn FnMut(usize, f64)) {
        let (lo, hi) = bounds(q);
        let start = self.rows.partition_point(|r| r.y + self.half <= lo.y);
        for r in self.rows.iter().skip(start) {
            if r.y - self.half >= hi.y {
                break;
            }
            if r.x1 <= lo.x || r.x0 >= hi.x || only.is_some_and(|b| b != r.band) {
                continue;
            }
            let a = overlap(q, &rect(r.x0, r.x1, r.y - self.half, r.y + self.half));
            if a > AREA_EPS_M2 {
                acc(r.band, a);
            }
        }
    }

    /// The rows of band `b0` or `b1` whose strips reach into the box `lo`–`hi`, as bits, in the
    /// order [`Self::shared`] meets them: all it can find of those bands for a quad in the box.
    fn near(&self, (lo, hi): (Coord<f64>, Coord<f64>), (b0, b1): (usize, usize)) -> Vec<[u64; 4]> {
        let start = self.rows.partition_point(|r| r.y + self.half < lo.y);
        self.rows
            .iter()
            .skip(start)
            .take_while(|r| r.y - self.half <= hi.y)
            .filter(|r| (r.band == b0 || r.band == b1) && r.x1 >= lo.x && r.x0 <= hi.x)
            .map(RowStrip::bits)
            .collect()
    }
}

/// A loop in the sweep frame with its arc length.
struct Walk {
    pts: Vec<Coord<f64>>,
    /// Arc length at each vertex.
    s: Vec<f64>,
    half: f64,
    /// The loop ends where it starts (its seam).
    closed: bool,
}

impl Walk {
    fn new(pts: Vec<Coord<f64>>, half: f64) -> Self {
        let mut s = Vec::with_capacity(pts.len());
        let mut acc = 0.0;
        s.push(0.0);
        for w in pts.windows(2) {
            acc += dist(w[0], w[1]);
            s.push(acc);
        }
        let closed = pts.len() > 3
            && pts.first().zip(pts.last()).is_some_and(|(a, b)| dist(*a, *b) <= crate::geom::SAME_POINT_M);
        Walk { pts, s, half, closed }
    }

    /// [`Self::quads`] across the seam of a closed loop (arc lengths taken modulo its length).
    fn quads_wrapped(&self, u0: f64, u1: f64) -> Vec<Quad> {
        let t = self.total();
        if !self.closed || t <= 0.0 || u1 - u0 >= t {
            return self.quads(u0, u1);
        }
        if u1 <= 0.0 {
            self.quads(u0 + t, u1 + t)
        } else if u0 >= t {
            self.quads(u0 - t, u1 - t)
        } else if u0 < 0.0 {
            let mut q = self.quads(u0 + t, t);
            q.extend(self.quads(0.0, u1));
            q
        } else if u1 > t {
            let mut q = self.quads(u0, t);
            q.extend(self.quads(0.0, u1 - t));
            q
        } else {
            self.quads(u0, u1)
        }
    }

    fn total(&self) -> f64 {
        self.s.last().copied().unwrap_or(0.0)
    }

    /// (leg, t) of arc length `u`.
    fn at(&self, u: f64) -> (usize, f64) {
        let legs = self.pts.len().saturating_sub(1).max(1);
        let i = self.s.partition_point(|x| *x <= u).saturating_sub(1).min(legs - 1);
        let l = self.s.get(i + 1).copied().unwrap_or(0.0) - self.s[i];
        let t = if l > 0.0 { ((u - self.s[i]) / l).clamp(0.0, 1.0) } else { 0.0 };
        (i, t)
    }

    fn point(&self, i: usize, t: f64) -> Coord<f64> {
        let (a, b) = (self.pts[i], self.pts[(i + 1).min(self.pts.len() - 1)]);
        Coord { x: a.x + t * (b.x - a.x), y: a.y + t * (b.y - a.y) }
    }

    /// The strips of the loop between arc lengths `u0` and `u1`, leg by leg.
    fn quads(&self, u0: f64, u1: f64) -> Vec<Quad> {
        let (u0, u1) = (u0.max(0.0), u1.min(self.total()));
        let mut out = Vec::new();
        if u1 <= u0 {
            return out;
        }
        let (i0, t0) = self.at(u0);
        let (i1, t1) = self.at(u1);
        for i in i0..=i1 {
            let a = if i == i0 { self.point(i, t0) } else { self.pts[i] };
            let b = if i == i1 { self.point(i, t1) } else { self.pts[i + 1] };
            if let Some(q) = strip(a, b, self.half) {
                out.push(q);
            }
        }
        out
    }
}

/// One loop walked in stretches.
struct Stretched {
    /// Its vertices, local metres.
    local: Vec<Coord<f64>>,
    /// Its walk in the sweep frame.
    walk: Walk,
    /// Arc length of a stretch, m.
    step: f64,
    /// Each stretch's strips (one for each leg of the loop it spans), sweep frame.
    strips: Vec<Vec<Quad>>,
}

impl Stretched {
    /// The loop `local` (local metres) of spray width `width`, walked in `frame`.
    fn new(local: &[Coord<f64>], frame: SweepFrame, width: f64) -> Self {
        let walk = Walk::new(local.iter().map(|&c| frame.to_sweep(c)).collect(), 0.5 * width);
        let total = walk.total();
        let n = if total > 0.0 { ((total / (STRETCH_WIDTHS * width)).ceil() as usize).clamp(1, 1 << 22) } else { 0 };
        let step = if n > 0 { total / n as f64 } else { 0.0 };
        let strips = (0..n).map(|k| walk.quads(k as f64 * step, (k + 1) as f64 * step)).collect();
        Stretched { local: local.to_vec(), walk, step, strips }
    }
}

/// Overlapping stretches of loop: (loop, stretch, loop, stretch, area m²).
type Pair = (usize, usize, usize, usize, f64);

/// A stretch of loop that overlaps others: (loop, stretch, and each (loop, stretch, area m²) it
/// overlaps).
type Partners = (usize, usize, Vec<(usize, usize, f64)>);

/// What one [`best_cut`] search reads, as bits: its loop, window, labels' change and bands, and
/// the rows of those bands within its reach (see [`cut_reach`]). Equal keys, equal searches.
#[derive(PartialEq, Eq, Hash)]
struct CutSearch {
    /// The loop.
    lp: usize,
    /// The neighbouring cuts and where the labels change: arc lengths.
    window: [u64; 3],
    /// The bands before and after the cut.
    bands: (usize, usize),
    /// The rows of those bands within reach ([`Rows::near`]).
    rows: Vec<[u64; 4]>,
}

/// The loops to cut, walked in stretches, with the pairs of stretches whose strips overlap and
/// the cut searches made on them. None of it depends on where the bands are cut: it is made once
/// per fleet plan and shared by every set of cuts tried (see [`cut`]), where it was made again
/// for each and each search run again (a new set of cuts moves one cut: most loops change band
/// where they did, between the same rows).
pub(super) struct Stretches {
    /// The loops, in the order given.
    loops: Vec<Stretched>,
    /// Stretches of loop that overlap each other (see [`overlapping_stretches`]).
    pairs: Vec<Pair>,
    /// The same by stretch: each stretch that overlaps others, in loop and stretch order.
    partners: Vec<Partners>,
    /// The folds of two stretches or more (see [`folds`]).
    folds: Vec<Vec<(usize, usize)>>,
    /// Spray width, m.
    width: f64,
    /// The cut searches made so far, with where each put its cut.
    searched: RefCell<HashMap<CutSearch, f64>>,
}

impl Stretches {
    /// The loops `loops` (their vertices in local metres) of spray width `width`, walked in the
    /// sweep frame `frame`.
    pub fn new(loops: &[&[Coord<f64>]], frame: SweepFrame, width: f64) -> Self {
        let loops: Vec<Stretched> = loops.iter().map(|l| Stretched::new(l, frame, width)).collect();
        let pairs = overlapping_stretches(&loops, width);
        let partners = partners(&loops, &pairs);
        let folds = folds(&loops, &pairs, width);
        Stretches { loops, pairs, partners, folds, width, searched: RefCell::new(HashMap::new()) }
    }

    /// Each loop's vertices in the sweep frame, in the order given.
    pub fn sweeps(&self) -> impl Iterator<Item = &[Coord<f64>]> + '_ {
        self.loops.iter().map(|l| &l.walk.pts[..])
    }

    /// How many different cut searches have been run.
    #[cfg(test)]
    fn searches(&self) -> usize {
        self.searched.borrow().len()
    }

    /// [`best_cut`] on loop `li`, run once for what it reads: again, its cut is looked up.
    fn best_cut(&self, li: usize, rows: &Rows, window: (f64, f64), u0: f64, bands: (usize, usize)) -> f64 {
        let Some(l) = self.loops.get(li) else { return u0 };
        let reach = cut_reach(&l.walk, window, u0, self.width);
        let key = CutSearch {
            lp: li,
            window: [window.0.to_bits(), window.1.to_bits(), u0.to_bits()],
            bands,
            rows: reach.map(|r| rows.near(r, bands)).unwrap_or_default(),
        };
        if let Some(&u) = self.searched.try_borrow().ok().as_ref().and_then(|m| m.get(&key)) {
            return u;
        }
        let u = best_cut(&l.walk, rows, window, u0, bands, self.width);
        if let Ok(mut m) = self.searched.try_borrow_mut() {
            m.insert(key, u);
        }
        u
    }
}

/// One loop being labelled: the label of each of its stretches.
struct Labelled {
    labels: Vec<usize>,
    /// Each stretch's overlap with the rows of each band: (band, area).
    row_score: Vec<Vec<(usize, f64)>>,
}

fn add(score: &mut Vec<(usize, f64)>, b: usize, a: f64) {
    match score.iter_mut().find(|e| e.0 == b) {
        Some(e) => e.1 += a,
        None => score.push((b, a)),
    }
}

/// The band with the largest score (ties: the lower band).
fn argmax(score: &[(usize, f64)]) -> Option<usize> {
    let mut best: Option<(usize, f64)> = None;
    for &(b, a) in score {
        if best.is_none_or(|x| a > x.1 || (a == x.1 && b < x.0)) {
            best = Some((b, a));
        }
    }
    best.map(|b| b.0)
}

/// Cuts the loops of `st` (`st`'s loop i with its `fallback[i]`) among the bands: for each loop,
/// its pieces (local metres) in flight order, each with its band. `rows`: every row's strip;
/// `fallback(p, leg)`: the band of a stretch at sweep-frame point `p` on `leg` that overlaps
/// nothing labelled.
pub(super) fn cut(
    st: &Stretches,
    rows: &Rows,
    fallback: &[&dyn Fn(Coord<f64>, usize) -> usize],
) -> Vec<Vec<(Vec<Coord<f64>>, usize)>> {
    let mut ls: Vec<Labelled> = st.loops.iter().zip(fallback).map(|(l, fb)| label_by_rows(l, rows, *fb)).collect();
    relabel_by_loops(&mut ls, st);
    ls.iter().enumerate().map(|(li, lab)| pieces(st, li, &lab.labels, rows)).collect()
}

/// The stretches of one loop labelled by the rows they overlap, the rest filled in.
fn label_by_rows(l: &Stretched, rows: &Rows, fallback: &dyn Fn(Coord<f64>, usize) -> usize) -> Labelled {
    let (walk, step, n) = (&l.walk, l.step, l.strips.len());
    let row_score: Vec<Vec<(usize, f64)>> = l
        .strips
        .iter()
        .map(|strips| {
            let mut score = Vec::new();
            for q in strips {
                rows.shared(q, None, &mut |b, a| add(&mut score, b, a));
            }
            score
        })
        .collect();
    let mut labels: Vec<Option<usize>> = row_score.iter().map(|s| argmax(s)).collect();
    // Unlabelled runs: the label on both sides when they agree, else the fallback.
    let mut k = 0;
    while k < n {
        if labels[k].is_some() {
            k += 1;
            continue;
        }
        let end = (k..n).find(|&j| labels[j].is_some()).unwrap_or(n);
        let before = k.checked_sub(1).and_then(|j| labels[j]);
        let after = labels.get(end).copied().flatten();
        for j in k..end {
            labels[j] = match (before, after) {
                (Some(a), Some(b)) if a == b => Some(a),
                _ => {
                    let (i, t) = walk.at((j as f64 + 0.5) * step);
                    Some(fallback(walk.point(i, t), i))
                }
            };
        }
        k = end;
    }
    Labelled { labels: labels.into_iter().map(|l| l.unwrap_or(0)).collect(), row_score }
}

/// Pairs of stretches of loop whose strips overlap, far enough apart along their loop (not a
/// stretch's own neighbours, whose overlap at a corner the cut takes care of).
fn overlapping_stretches(loops: &[Stretched], width: f64) -> Vec<Pair> {
    // Every stretch's strips, and a grid of their boxes.
    let mut quads: Vec<(usize, usize, Quad)> = Vec::new();
    for (li, l) in loops.iter().enumerate() {
        for (k, strips) in l.strips.iter().enumerate() {
            for q in strips {
                quads.push((li, k, *q));
            }
        }
    }
    let grid = QuadGrid::new(quads.iter().map(|(_, _, q)| q), width);
    let mut pairs: Vec<Pair> = Vec::new();
    for (qi, (li, k, q)) in quads.iter().enumerate() {
        for o in grid.later_neighbours(qi, q) {
            let (lj, kj, ref r) = quads[o];
            if lj == *li && (kj as f64 - *k as f64).abs() * loops[lj].step < 2.0 * width {
                continue;
            }
            let area = overlap(q, r);
            if area > AREA_EPS_M2 {
                pairs.push((*li, *k, lj, kj, area));
            }
        }
    }
    pairs
}

/// Loops that overlap each other (in a narrow gap, around a hole near the rim) vote too: a
/// stretch takes the band it overlaps most, rows and other stretches of loop together (not its
/// own neighbours along the loop, whose overlap at a corner the cut takes care of).
fn relabel_by_loops(ls: &mut [Labelled], st: &Stretches) {
    let pairs = &st.pairs;
    if pairs.is_empty() {
        return;
    }
    // Candidate labellings: as they are; whole folds (stretches overlapping each other strongly)
    // given to the band whose rows they overlap most; each then refined stretch by stretch. The
    // one leaving the least area sprayed by two bands wins.
    let start: Vec<Vec<usize>> = ls.iter().map(|l| l.labels.clone()).collect();
    let folds = fold_labels(ls, st);
    let mut best: Option<(f64, Vec<Vec<usize>>)> = None;
    for init in [start, folds] {
        for refine in [false, true] {
            let mut labels = init.clone();
            if refine {
                refine_labels(ls, &st.partners, &mut labels);
            }
            let e = cross_area(ls, pairs, &labels);
            if best.as_ref().is_none_or(|b| e < b.0 - AREA_EPS_M2) {
                best = Some((e, labels));
            }
        }
    }
    if let Some((_, labels)) = best {
        for (l, lab) in ls.iter_mut().zip(labels) {
            l.labels = lab;
        }
    }
}

/// Overlapping stretch pairs.
type Pairs = [Pair];

/// Area the stretches leave sprayed by two bands with `labels`: their overlap with other bands'
/// rows and with stretches labelled otherwise.
fn cross_area(ls: &[Labelled], pairs: &Pairs, labels: &[Vec<usize>]) -> f64 {
    let mut e = 0.0;
    for (l, lab) in ls.iter().zip(labels) {
        for (score, &b) in l.row_score.iter().zip(lab) {
            e += score.iter().filter(|x| x.0 != b).map(|x| x.1).sum::<f64>();
        }
    }
    for &(li, k, lj, kj, area) in pairs {
        if labels[li][k] != labels[lj][kj] {
            e += area;
        }
    }
    e
}

/// Each stretch that overlaps others (see [`overlapping_stretches`]) with the stretches it
/// overlaps, in loop and stretch order.
fn partners(loops: &[Stretched], pairs: &[Pair]) -> Vec<Partners> {
    let mut by: Vec<Vec<Vec<(usize, usize, f64)>>> = loops.iter().map(|l| vec![Vec::new(); l.strips.len()]).collect();
    for &(li, k, lj, kj, area) in pairs {
        if let Some(p) = by.get_mut(li).and_then(|l| l.get_mut(k)) {
            p.push((lj, kj, area));
        }
        if let Some(p) = by.get_mut(lj).and_then(|l| l.get_mut(kj)) {
            p.push((li, k, area));
        }
    }
    let mut out = Vec::new();
    for (li, l) in by.into_iter().enumerate() {
        for (k, p) in l.into_iter().enumerate() {
            if !p.is_empty() {
                out.push((li, k, p));
            }
        }
    }
    out
}

/// Stretches that overlap each other by a quarter of a stretch or more form folds (the two sides
/// of a notch narrower than the spray, a hole's headland close to the rim's): the folds of two
/// stretches or more, each as its (loop, stretch) in loop and stretch order.
fn folds(loops: &[Stretched], pairs: &[Pair], width: f64) -> Vec<Vec<(usize, usize)>> {
    let base: Vec<usize> = loops
        .iter()
        .scan(0, |acc, l| {
            let b = *acc;
            *acc += l.strips.len();
            Some(b)
        })
        .collect();
    let total: usize = loops.iter().map(|l| l.strips.len()).sum();
    let mut parent: Vec<usize> = (0..total).collect();
    fn find(p: &mut [usize], mut x: usize) -> usize {
        while p[x] != x {
            p[x] = p[p[x]];
            x = p[x];
        }
        x
    }
    for &(li, k, lj, kj, area) in pairs {
        let strong = FOLD_SHARE * width * loops[li].step.min(loops[lj].step);
        if area >= strong {
            let (a, b) = (find(&mut parent, base[li] + k), find(&mut parent, base[lj] + kj));
            if a != b {
                parent[a] = b;
            }
        }
    }
    let mut by_root: std::collections::BTreeMap<usize, Vec<(usize, usize)>> = Default::default();
    for (li, l) in loops.iter().enumerate() {
        for k in 0..l.strips.len() {
            by_root.entry(find(&mut parent, base[li] + k)).or_default().push((li, k));
        }
    }
    by_root.into_values().filter(|f| f.len() > 1).collect()
}

/// Each fold (see [`folds`]) takes the band whose rows it overlaps most; stretches of a fold that
/// overlaps no row keep theirs, and so does a stretch alone (it has the band of its rows).
fn fold_labels(ls: &[Labelled], st: &Stretches) -> Vec<Vec<usize>> {
    let mut out: Vec<Vec<usize>> = ls.iter().map(|l| l.labels.clone()).collect();
    for fold in &st.folds {
        let mut score = Vec::new();
        for &(li, k) in fold {
            for &(b, a) in ls.get(li).and_then(|l| l.row_score.get(k)).into_iter().flatten() {
                add(&mut score, b, a);
            }
        }
        if let Some(b) = argmax(&score) {
            for &(li, k) in fold {
                if let Some(x) = out.get_mut(li).and_then(|o| o.get_mut(k)) {
                    *x = b;
                }
            }
        }
    }
    out
}

/// Stretch by stretch, each to the band it overlaps most (rows and other stretches: `partners`),
/// until nothing changes (a few passes at most).
fn refine_labels(ls: &[Labelled], partners: &[Partners], labels: &mut [Vec<usize>]) {
    for _ in 0..RELABEL_PASSES {
        let mut changed = false;
        for (li, k, others) in partners {
            let mut score = ls.get(*li).and_then(|l| l.row_score.get(*k)).cloned().unwrap_or_default();
            for &(lj, kj, area) in others {
                if let Some(&b) = labels.get(lj).and_then(|l| l.get(kj)) {
                    add(&mut score, b, area);
                }
            }
            if let (Some(b), Some(x)) = (argmax(&score), labels.get_mut(*li).and_then(|l| l.get_mut(*k))) {
                if b != *x {
                    *x = b;
                    changed = true;
                }
            }
        }
        if !changed {
            break;
        }
    }
}

/// The pieces of loop `li` of `st` (local metres) with the labels `labels` of its stretches, each
/// with its band, cut where the overlap is least around each change of label.
fn pieces(st: &Stretches, li: usize, labels: &[usize], rows: &Rows) -> Vec<(Vec<Coord<f64>>, usize)> {
    let Some(l) = st.loops.get(li) else { return Vec::new() };
    let (local, n) = (&l.local[..], labels.len());
    if local.len() < 2 || n == 0 {
        return Vec::new();
    }
    let (walk, step) = (&l.walk, l.step);
    let label = |k: usize| labels.get(k).copied().unwrap_or(0);
    let mut cuts: Vec<(f64, usize)> = Vec::new(); // (arc length, band after the cut)
    let mut lo = 0.0_f64;
    for k in 1..n {
        let (b0, b1) = (label(k - 1), label(k));
        if b0 == b1 {
            continue;
        }
        let next_change = (k + 1..n).find(|&j| label(j) != b1).unwrap_or(n);
        let u0 = k as f64 * step;
        let u = st.best_cut(li, rows, (lo, next_change as f64 * step), u0, (b0, b1));
        cuts.push((u, b1));
        lo = u;
    }
    // A closed loop changing band at its seam (where it starts, possibly at a corner): the change
    // moves to where it overlaps least, and the stretch it crosses takes the other band.
    let mut first_band = label(0);
    if walk.closed && label(0) != label(n - 1) && n > 1 {
        let (b0, b1) = (label(n - 1), label(0));
        let total = walk.total();
        let first_cut = cuts.first().map_or(total, |c| c.0);
        let last_cut = cuts.last().map_or(0.0, |c| c.0);
        // Arc lengths past the seam are negative before it.
        let u = st.best_cut(li, rows, (last_cut - total, first_cut), 0.0, (b0, b1));
        if u > CUT_VERTEX_KEEP_M {
            cuts.insert(0, (u, b1));
            first_band = b0;
        } else if u < -CUT_VERTEX_KEEP_M {
            cuts.push((total + u, b1));
        }
    }
    let mut out: Vec<(Vec<Coord<f64>>, usize)> = Vec::new();
    let mut cur = vec![local[0]];
    let mut band = first_band;
    let mut ci = 0;
    let lerp = |i: usize, t: f64| {
        let (a, b) = (local[i], local[(i + 1).min(local.len() - 1)]);
        Coord { x: a.x + t * (b.x - a.x), y: a.y + t * (b.y - a.y) }
    };
    for i in 0..local.len() - 1 {
        while let Some(&(u, b1)) = cuts.get(ci) {
            let (leg, t) = walk.at(u);
            if leg != i {
                break;
            }
            let len = dist(local[i], local[i + 1]);
            let keep = if len > 2.0 * CUT_VERTEX_KEEP_M { CUT_VERTEX_KEEP_M / len } else { 0.5 };
            let p = lerp(i, clamp_soft(t, keep, 1.0 - keep));
            cur.push(p);
            out.push((std::mem::replace(&mut cur, vec![p]), band));
            band = b1;
            ci += 1;
        }
        cur.push(local[i + 1]);
    }
    out.push((cur, band));
    out.retain(|(p, _)| p.len() >= 2 && crate::geom::polyline_length(p) > 0.0);
    out
}

/// What the strips of the loop pieces (`pieces[i]`: loop i's pieces with their bands, local
/// metres) overlap of other bands' strips (rows, and other pieces), m², attributed to each cut
/// between the two bands (`n_cuts` of them; rows never overlap rows).
pub(super) fn residual(
    pieces: &[Vec<(Vec<Coord<f64>>, usize)>],
    frame: SweepFrame,
    width: f64,
    rows: &Rows,
    n_cuts: usize,
) -> Vec<f64> {
    let mut out = vec![0.0; n_cuts];
    let mut charge = |a: usize, b: usize, area: f64| {
        let (lo, hi) = (a.min(b), a.max(b).min(n_cuts));
        let span = hi.saturating_sub(lo).max(1) as f64;
        for c in out.iter_mut().take(hi).skip(lo) {
            *c += area / span;
        }
    };
    let half = 0.5 * width;
    let mut quads: Vec<(usize, usize, Quad)> = Vec::new(); // (band, piece id, strip)
    let mut id = 0;
    for lp in pieces {
        for (pts, band) in lp {
            let sw: Vec<Coord<f64>> = pts.iter().map(|&c| frame.to_sweep(c)).collect();
            for w in sw.windows(2) {
                if let Some(q) = strip(w[0], w[1], half) {
                    rows.shared(&q, None, &mut |b, area| {
                        if b != *band {
                            charge(b, *band, area);
                        }
                    });
                    quads.push((*band, id, q));
                }
            }
            id += 1;
        }
    }
    let grid = QuadGrid::new(quads.iter().map(|(_, _, q)| q), width);
    for (qi, (band, _, q)) in quads.iter().enumerate() {
        for o in grid.later_neighbours(qi, q).into_iter().filter(|&o| quads[o].0 != *band) {
            let area = overlap(q, &quads[o].2);
            if area > AREA_EPS_M2 {
                charge(*band, quads[o].0, area);
            }
        }
    }
    out
}

/// Where [`best_cut`] may put a cut from band to band between the neighbouring cuts `(a, z)`, the
/// labels changing at `u0`: (`u0` kept within them, lowest, highest).
fn cut_window((a, z): (f64, f64), u0: f64, width: f64) -> (f64, f64, f64) {
    let u0 = clamp_soft(u0, a, z);
    (u0, a.max(u0 - CUT_REACH_WIDTHS * width), z.min(u0 + CUT_REACH_WIDTHS * width))
}

/// The box holding every strip [`best_cut`] weighs for the same arguments, enlarged by
/// [`REACH_MARGIN_M`]; `None` when it weighs none.
fn cut_reach(walk: &Walk, (start, end): (f64, f64), u0: f64, width: f64) -> Option<(Coord<f64>, Coord<f64>)> {
    let (_, a, z) = cut_window((start, end), u0, width);
    if z <= a {
        return None;
    }
    // The pieces it weighs lie between two widths before the lowest place and two after the
    // highest, within the neighbouring cuts.
    let quads = walk.quads_wrapped((a - MUTUAL_WIDTHS * width).max(start), (z + MUTUAL_WIDTHS * width).min(end));
    let mut boxes = quads.iter().map(bounds);
    let first = boxes.next()?;
    let (lo, hi) = boxes.fold(first, |(lo, hi), (l, h)| {
        (Coord { x: lo.x.min(l.x), y: lo.y.min(l.y) }, Coord { x: hi.x.max(h.x), y: hi.y.max(h.y) })
    });
    let m = REACH_MARGIN_M;
    Some((Coord { x: lo.x - m, y: lo.y - m }, Coord { x: hi.x + m, y: hi.y + m }))
}

/// The arc length in [a, z] (between the neighbouring cuts) where a cut from band `b0` to band
/// `b1` overlaps least: the piece before it (up to two widths of it) with `b1`'s rows, the piece
/// after it with `b0`'s rows, and the two with each other. `u0`, where the labels change, unless
/// another place overlaps less; the cut stays within [`CUT_REACH_WIDTHS`] of it.
fn best_cut(walk: &Walk, rows: &Rows, (a, z): (f64, f64), u0: f64, (b0, b1): (usize, usize), width: f64) -> f64 {
    // The pieces either side end at the neighbouring cuts: the search window's ends.
    let (start, end) = (a, z);
    let (u0, a, z) = cut_window((a, z), u0, width);
    if z <= a {
        return u0;
    }
    let cost = |u: f64| -> f64 {
        let before = walk.quads_wrapped((u - MUTUAL_WIDTHS * width).max(start), u);
        let after = walk.quads_wrapped(u, (u + MUTUAL_WIDTHS * width).min(end));
        let mut c = 0.0;
        for q in &before {
            rows.shared(q, Some(b1), &mut |_, x| c += x);
        }
        for q in &after {
            rows.shared(q, Some(b0), &mut |_, x| c += x);
        }
        for p in &before {
            for q in &after {
                c += overlap(p, q);
            }
        }
        c
    };
    let mut best = (cost(u0), u0);
    for k in 0..=CUT_SAMPLES {
        let u = a + (z - a) * k as f64 / CUT_SAMPLES as f64;
        let c = cost(u);
        if c < best.0 - AREA_EPS_M2 {
            best = (c, u);
        }
    }
    let mut span = (z - a) / CUT_SAMPLES as f64;
    for _ in 0..CUT_REFINE {
        span *= 0.5;
        for u in [best.1 - span, best.1 + span] {
            if u > a && u < z {
                let c = cost(u);
                if c < best.0 - AREA_EPS_M2 {
                    best = (c, u);
                }
            }
        }
    }
    best.1
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(x: f64, y: f64) -> Coord<f64> {
        Coord { x, y }
    }

    /// Rows 5 m apart ending on a slanted edge x = 50 + y (45°), band 0 below y = 10 and band 1
    /// above, and the headland along it, its centre line half a width beyond the swath edge.
    fn slanted_side() -> (Vec<RowStrip>, Vec<Coord<f64>>) {
        let half = 2.5;
        let rows: Vec<RowStrip> = (0..4)
            .map(|r| {
                let y = 2.5 + 5.0 * r as f64;
                // The strip's upper corner touches the swath edge x = 50 + y.
                RowStrip { y, x0: 0.0, x1: 50.0 + y + half, band: usize::from(y > 10.0) }
            })
            .collect();
        let off = half * std::f64::consts::SQRT_2;
        (rows, vec![c(50.0 + off, 0.0), c(70.0 + off, 20.0)])
    }

    fn fb(p: Coord<f64>, _: usize) -> usize {
        usize::from(p.y > 10.0)
    }

    #[test]
    fn a_slanted_side_is_cut_between_the_row_ends_it_meets() {
        let frame = SweepFrame::from_bearing(90.0);
        let half = 2.5;
        let (rows, pts) = slanted_side();
        let rows = Rows::new(rows, half);
        let pieces = cut(&Stretches::new(&[&pts[..]], frame, 5.0), &rows, &[&fb]).remove(0);
        assert_eq!(pieces.len(), 2, "{pieces:?}");
        assert_eq!((pieces[0].1, pieces[1].1), (0, 1));
        // No piece overlaps the other band's rows.
        for (p, band) in &pieces {
            let mut wrong = 0.0;
            for w in p.windows(2) {
                if let Some(q) = strip(w[0], w[1], half) {
                    rows.shared(&q, Some(1 - band), &mut |_, a| wrong += a);
                }
            }
            assert!(wrong < 1e-3, "band {band}: {wrong} m² on the other band's rows");
        }
    }

    #[test]
    fn a_cut_search_is_run_once_for_the_rows_it_reads() {
        // The slanted side cut again on the same rows (the next set of cuts of a fleet plan, which
        // leaves this loop's bands alone): no search runs again, and the pieces are the same.
        let frame = SweepFrame::from_bearing(90.0);
        let (strips, pts) = slanted_side();
        let st = Stretches::new(&[&pts[..]], frame, 5.0);
        let first = cut(&st, &Rows::new(strips.clone(), 2.5), &[&fb]);
        let searched = st.searches();
        assert!(searched > 0);
        assert_eq!(cut(&st, &Rows::new(strips.clone(), 2.5), &[&fb]), first);
        assert_eq!(st.searches(), searched);
        // The upper band's rows a metre shorter, within the search's reach: it runs again.
        let shorter: Vec<RowStrip> =
            strips.iter().map(|r| RowStrip { x1: r.x1 - f64::from(r.band as u8), ..*r }).collect();
        cut(&st, &Rows::new(shorter, 2.5), &[&fb]);
        assert_eq!(st.searches(), searched + 1);
    }
}
