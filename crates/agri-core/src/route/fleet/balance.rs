//! Where to cut the bands: rounds that move the cuts by what each band's mission cost beyond the
//! time profile's estimate, then a local search that moves one cut by one row at a time while
//! the makespan (routes, take-off delays and all) comes down.

use super::assign::{self, Run};
use super::band::{cuts, Profile};
use super::{chain, schedule};
use crate::geom::SweepFrame;
use crate::path::timing::{waypoints, Speeds};
use crate::path::Segment;
use crate::route::transit::PartSpace;
use geo::Coord;

/// Rounds of moving the cuts by the bands' overheads.
const ROUNDS: usize = 4;
/// The rounds stop when the missions differ by less than this share of the makespan (or when a
/// round brings no gain).
const BALANCED: f64 = 0.005;
/// Passes of the local search over the cuts.
const LOCAL_PASSES: usize = 1;
/// Moves of a cut the local search tries, in rows.
const LOCAL_STEPS: [f64; 4] = [-0.5, -0.25, 0.25, 0.5];
/// Rows a cut may move to leave less area sprayed by two bands.
const CUT_SHIFT_ROWS: usize = 3;

/// The fleet plan of one set of cuts.
pub(super) struct Candidate {
    /// Each aircraft's route (by aircraft), in the direction it flies it.
    pub routes: Vec<Vec<Segment>>,
    /// Each aircraft's take-off delay, s.
    pub delays: Vec<f64>,
    /// When the last aircraft lands, s.
    pub makespan: f64,
    /// When each aircraft lands, s (0 for one that does not fly).
    finish: Vec<f64>,
    /// The cuts: (index into the candidate heights, share of the row above it going below).
    idx: Vec<(usize, f64)>,
    /// The largest area a cut leaves sprayed by both its bands, m².
    pub residual: f64,
}

/// The route flown backwards.
pub(super) fn reversed(route: &[Segment]) -> Vec<Segment> {
    route.iter().rev().map(|s| Segment { points: s.points.iter().rev().copied().collect(), ..s.clone() }).collect()
}

/// Everything the search needs.
pub(super) struct Context<'a> {
    /// The single aircraft's path.
    pub segments: &'a [Segment],
    /// The sweep frame of the bands.
    pub frame: SweepFrame,
    /// Spray width, m.
    pub width: f64,
    /// The time model.
    pub speeds: Speeds,
    /// The field's free spaces.
    pub spaces: &'a [PartSpace],
    /// The single aircraft's time profile across the driving direction.
    pub profile: &'a Profile,
    /// Heights where a cut may go.
    pub heights: &'a [f64],
    /// The field's height extent.
    pub span: (f64, f64),
    /// Each aircraft's home.
    pub homes: &'a [Option<Coord<f64>>],
    /// The aircraft flying the bands, bottom band first.
    pub fliers: &'a [usize],
    /// The loops of `segments`, prepared for every set of cuts.
    pub loops: &'a assign::Loops,
    /// Separation to keep (with its margin), m; 0: none.
    pub need: f64,
    /// Fastest speed of the time model, m/s.
    pub vmax: f64,
    /// Area a cut may leave sprayed by both its bands, m².
    pub budget: f64,
}

impl Context<'_> {
    /// The runs and per-cut residual areas of the cuts `idx`.
    fn runs(&self, idx: &[(usize, f64)]) -> (Vec<Run>, Vec<f64>) {
        let cuts: Vec<assign::Cut> = idx
            .iter()
            .filter_map(|&(i, f)| {
                let y = *self.heights.get(i)?;
                Some(assign::Cut { y, x: assign::share_x(self.segments, self.frame, self.width, y, f) })
            })
            .collect();
        assign::runs(self.segments, self.frame, self.width, &cuts, self.loops)
    }

    /// Height of a cut (its line; the shared row above it counts by its share).
    fn height(&self, c: (usize, f64)) -> f64 {
        let y = self.heights.get(c.0).copied().unwrap_or(self.span.1);
        let next = self.heights.get(c.0 + 1).copied().unwrap_or(self.span.1);
        y + c.1 * (next - y)
    }

    /// The fleet plan of the cuts `idx`, with its runs already made.
    fn plan(&self, idx: Vec<(usize, f64)>, runs: &[Run], residual: &[f64]) -> Candidate {
        let k = self.homes.len();
        let mut routes: Vec<Vec<Segment>> = vec![Vec::new(); k];
        for (b, &v) in self.fliers.iter().enumerate() {
            let mine: Vec<&Run> = runs.iter().filter(|r| r.band == b).collect();
            routes[v] = chain::route(&mine, self.homes[v], self.spaces, v as u32);
        }
        let options: Vec<Vec<schedule::Track>> = routes
            .iter()
            .map(|r| {
                if r.is_empty() {
                    Vec::new()
                } else {
                    let fwd = schedule::track(&waypoints(r, &self.speeds, 0.0));
                    vec![fwd, schedule::track(&waypoints(&reversed(r), &self.speeds, 0.0))]
                }
            })
            .collect();
        let chosen = schedule::delays(&options, self.fliers, self.need, self.vmax);
        let finish: Vec<f64> = (0..k)
            .map(|v| {
                let (d, a) = chosen[v];
                options[v].get(a).and_then(|t| t.span()).map_or(0.0, |s| d + s.1)
            })
            .collect();
        let makespan = finish.iter().copied().fold(0.0, f64::max);
        let routes =
            routes.into_iter().zip(&chosen).map(|(r, &(_, a))| if a == 1 { reversed(&r) } else { r }).collect();
        let residual = residual.iter().copied().fold(0.0, f64::max);
        Candidate { routes, delays: chosen.iter().map(|c| c.0).collect(), makespan, finish, idx, residual }
    }

    /// `idx` with every cut that leaves more than the budget moved by up to [`CUT_SHIFT_ROWS`]
    /// rows (cuts kept in order) to where that area is least; its runs and residuals.
    fn clean(&self, mut idx: Vec<(usize, f64)>) -> (Vec<(usize, f64)>, Vec<Run>, Vec<f64>) {
        let (mut runs, mut res) = self.runs(&idx);
        for c in 0..idx.len() {
            if res.get(c).is_none_or(|r| *r <= self.budget) {
                continue;
            }
            let lo = if c == 0 { 0 } else { idx[c - 1].0 + 1 };
            let hi = idx.get(c + 1).map_or(self.heights.len(), |n| n.0);
            let base = idx[c].0;
            let mut best: Option<(f64, Vec<(usize, f64)>, Vec<Run>, Vec<f64>)> = None;
            'search: for d in 1..=CUT_SHIFT_ROWS {
                for cand in [base.checked_sub(d), Some(base + d)].into_iter().flatten() {
                    if cand < lo || cand >= hi {
                        continue;
                    }
                    let mut trial = idx.clone();
                    trial[c] = (cand, 0.0);
                    let (r, rr) = self.runs(&trial);
                    let here = rr.get(c).copied().unwrap_or(f64::INFINITY);
                    if here < best.as_ref().map_or(res[c], |b| b.0) {
                        let done = here <= self.budget;
                        best = Some((here, trial, r, rr));
                        if done {
                            break 'search;
                        }
                    }
                }
            }
            if let Some((_, trial, r, rr)) = best {
                idx = trial;
                runs = r;
                res = rr;
            }
        }
        (idx, runs, res)
    }

    /// The best fleet plan found: rounds that move the cuts by the bands' overheads, then a
    /// local search one row at a time. `None` only without any cut plan at all.
    pub fn best(&self) -> Option<Candidate> {
        let kb = self.fliers.len();
        let (ylo, yhi) = self.span;
        let mut over = vec![0.0; kb];
        let mut best: Option<Candidate> = None;
        for _ in 0..ROUNDS {
            let (idx, runs, res) = self.clean(cuts(self.profile, self.heights, yhi, &over));
            let cand = self.plan(idx, &runs, &res);
            let flying: Vec<f64> =
                self.fliers.iter().filter(|&&v| !cand.routes[v].is_empty()).map(|&v| cand.finish[v]).collect();
            let spread =
                flying.iter().copied().fold(0.0, f64::max) - flying.iter().copied().fold(f64::INFINITY, f64::min);
            for (b, &v) in self.fliers.iter().enumerate() {
                let lower = if b == 0 { ylo } else { cand.idx.get(b - 1).map_or(yhi, |&c| self.height(c)) };
                let upper = cand.idx.get(b).map_or(yhi, |&c| self.height(c));
                over[b] = cand.finish[v] - (self.profile.at(upper) - self.profile.at(lower));
            }
            let balanced = spread <= BALANCED * cand.makespan;
            let improved = best.as_ref().is_none_or(|b| cand.makespan < b.makespan);
            if improved {
                best = Some(cand);
            }
            if balanced || !improved {
                break;
            }
        }
        let mut best = best?;
        // Local search: one cut by a share of a row, while the makespan comes down (and the area
        // sprayed by two bands stays within what the cut had).
        for _ in 0..LOCAL_PASSES {
            let mut improved = false;
            for c in 0..best.idx.len() {
                for step in LOCAL_STEPS {
                    let (j, f) = best.idx[c];
                    let pos = j as f64 + f + step;
                    let (nj, nf) = (pos.floor(), pos - pos.floor());
                    if nj < 0.0 || nj as usize >= self.heights.len() {
                        continue;
                    }
                    let cand = (nj as usize, nf);
                    let below_ok = c == 0 || best.idx[c - 1].0 < cand.0;
                    let above_ok = best.idx.get(c + 1).is_none_or(|n| cand.0 < n.0);
                    if !below_ok || !above_ok {
                        continue;
                    }
                    let mut trial = best.idx.clone();
                    trial[c] = cand;
                    let (runs, res) = self.runs(&trial);
                    let worst = res.iter().copied().fold(0.0, f64::max);
                    if worst > self.budget.max(best.residual) {
                        continue;
                    }
                    let plan = self.plan(trial, &runs, &res);
                    if plan.makespan < best.makespan * (1.0 - 1e-9) {
                        best = plan;
                        improved = true;
                    }
                }
            }
            if !improved {
                break;
            }
        }
        Some(best)
    }
}
