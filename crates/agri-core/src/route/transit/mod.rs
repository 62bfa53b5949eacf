//! Shortest transits inside the field that keep clear of obstacles. [`FreeSpace`] holds the free
//! space (field − keep-out, local metres) as a constrained Delaunay triangulation and answers the
//! two questions a coverage planner asks all the time: is this straight segment free
//! ([`FreeSpace::segment_is_free`]), and what is the true shortest free path between two points
//! ([`FreeSpace::shortest_path`], Polyanya: exact, with no visibility graph to build). Bends are
//! kept [`BEND_MARGIN_M`] off the corners they pass. How, and the rules for paths and endpoints:
//! docs/algorithm.md (transits).

mod mesh;
mod search;
#[cfg(test)]
mod tests;

use crate::error::Result;
use geo::{Coord, MultiPolygon};
use mesh::{dist, orient, usable, Mesh, NONE};

/// The free space of one field part in its sweep frame: what transits planned after the path
/// (the fleet's, to and from its homes) need.
pub struct PartSpace {
    /// The part's free space, sweep frame.
    pub free: FreeSpace,
    /// The part's sweep frame.
    pub frame: crate::geom::SweepFrame,
}

/// How far off a vertex of W the path passes where it bends around it, m: 2 cm keeps round-off
/// of later stages (projection, mission export) from pushing the path into a keep-out polygon
/// or out of the field, and costs at most 4 cm of length per bend.
pub const BEND_MARGIN_M: f64 = 0.02;

/// An endpoint at most this far outside W is taken as round-off of the caller and the path
/// starts from it directly, m: 1 cm is the checker's tolerance for leaving the field (and a fifth
/// of its tolerance for entering an obstacle), so such a start is never counted as an error.
pub const ENDPOINT_SNAP_M: f64 = 0.01;

/// A snapped endpoint is moved this far into its triangle of W before the search, m: puts it
/// strictly inside W despite the round-off of the projection, without a measurable detour.
pub const SNAP_INSET_M: f64 = 1e-6;

/// The margins tried in turn at the bends, m (the exact path, margin 0, comes last).
const MARGIN_STEPS: [f64; 4] = [BEND_MARGIN_M, BEND_MARGIN_M / 2.0, BEND_MARGIN_M / 4.0, BEND_MARGIN_M / 8.0];

/// A bend whose two legs are closer to parallel than this (|u1 + u2| of the unit legs) is taken
/// as straight and not moved: its bisector is undefined.
const STRAIGHT_BEND: f64 = 1e-12;

/// The free space W = outer − keep_out of a field, ready for transit queries.
pub struct FreeSpace {
    mesh: Mesh,
}

impl std::fmt::Debug for FreeSpace {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let inside = self.mesh.inside.iter().filter(|b| **b).count();
        f.debug_struct("FreeSpace").field("vertices", &self.mesh.pts.len()).field("triangles_in_w", &inside).finish()
    }
}

/// Where a query endpoint enters the search.
struct Anchor {
    /// The search's endpoint: the given point when in W, else its snapped stand-in.
    p: Coord<f64>,
    faces: Vec<u32>,
    vertex: u32,
    /// The given point is more than [`ENDPOINT_SNAP_M`] outside W.
    far: bool,
}

impl FreeSpace {
    /// Builds the free space.
    ///
    /// `outer`: the field's exterior polygons (their holes are treated as keep-out too, so it does
    /// not matter whether the caller also gives them in `keep_out`).
    /// `keep_out`: polygons the path must not enter (obstacles already inflated by the clearance
    /// by the caller); they may overlap each other and the field's boundary.
    ///
    /// Errors: [`crate::AgriError::InvalidField`] for a coordinate that is not finite or beyond
    /// 1e9 m; [`crate::AgriError::Internal`] if the triangulation fails. Degenerate polygons are
    /// dropped; an empty W is fine (nothing is then free or reachable).
    pub fn new(outer: &MultiPolygon<f64>, keep_out: &MultiPolygon<f64>) -> Result<FreeSpace> {
        Ok(FreeSpace { mesh: Mesh::build(outer, keep_out)? })
    }

    /// True if W has no area.
    pub fn is_empty(&self) -> bool {
        self.mesh.is_empty()
    }

    /// True if `p` lies in W or on its boundary.
    pub fn contains(&self, p: Coord<f64>) -> bool {
        self.mesh.contains(p)
    }

    /// The connected component of W that holds `p` (an index into [`Self::component_areas`]),
    /// or None outside W. Two points can be joined by a free path exactly when their components
    /// are the same.
    pub fn component(&self, p: Coord<f64>) -> Option<usize> {
        let l = self.mesh.locate(p);
        l.faces.iter().filter_map(|f| self.mesh.comp.get(*f as usize).copied()).find(|c| *c != NONE).map(|c| c as usize)
    }

    /// Area of each connected component of W, m², by component index.
    pub fn component_areas(&self) -> Vec<f64> {
        let mut areas: Vec<f64> = Vec::new();
        for (f, t) in self.mesh.tri.iter().enumerate() {
            if !self.mesh.inside.get(f).copied().unwrap_or(false) {
                continue;
            }
            let Some(&c) = self.mesh.comp.get(f) else { continue };
            if c == NONE {
                continue;
            }
            let c = c as usize;
            if areas.len() <= c {
                areas.resize(c + 1, 0.0);
            }
            let [a, b, d] = t.map(|i| self.mesh.pts.get(i as usize).copied().unwrap_or_default());
            areas[c] += 0.5 * ((b.x - a.x) * (d.y - a.y) - (b.y - a.y) * (d.x - a.x)).abs();
        }
        areas
    }

    /// True if the straight segment a-b stays inside `outer` and out of `keep_out` (touching the
    /// boundary counts as free). Exact predicates; O(log n + k) for k boundary edges near the
    /// segment's bounding box.
    pub fn segment_is_free(&self, a: Coord<f64>, b: Coord<f64>) -> bool {
        self.mesh.segment_in(a, b)
    }

    /// The shortest path from a to b (both included) inside the free space; `None` if b cannot be
    /// reached from a. A straight segment `[a, b]` when that is free (also when a == b).
    /// See the module documentation for bends and for endpoints outside W.
    pub fn shortest_path(&self, a: Coord<f64>, b: Coord<f64>) -> Option<Vec<Coord<f64>>> {
        if !usable(a) || !usable(b) {
            return None;
        }
        if a == b || self.mesh.segment_in(a, b) {
            return Some(vec![a, b]);
        }
        let sa = self.anchor(a)?;
        let sb = self.anchor(b)?;
        let comp = |f: &u32| self.mesh.comp.get(*f as usize).copied().unwrap_or(NONE);
        if !sa.faces.iter().any(|f| sb.faces.iter().any(|g| comp(f) == comp(g) && comp(f) != NONE)) {
            return None;
        }
        let core = if sa.p == sb.p || self.mesh.segment_in(sa.p, sb.p) {
            vec![sa.p, sb.p]
        } else {
            search::shortest(&self.mesh, sa.p, sa.vertex, &sa.faces, sb.p, &sb.faces)?
        };
        let core = self.with_margin(simplify(core));
        let (first, last) = (*core.first()?, *core.last()?);
        let inner = core.get(1..core.len().saturating_sub(1)).unwrap_or(&[]);
        let mut out = Vec::with_capacity(core.len() + 2);
        out.push(a);
        if sa.far {
            out.push(first);
        }
        out.extend_from_slice(inner);
        if sb.far {
            out.push(last);
        }
        out.push(b);
        out.dedup();
        if out.len() < 2 {
            out.push(b);
        }
        Some(out)
    }

    /// The search endpoint for a query point (see the module documentation).
    fn anchor(&self, x: Coord<f64>) -> Option<Anchor> {
        let loc = self.mesh.locate(x);
        if !loc.faces.is_empty() {
            return Some(Anchor { p: x, faces: loc.faces, vertex: loc.vertex, far: false });
        }
        let (q, face) = self.mesh.nearest_boundary(x)?;
        let far = dist(x, q) > ENDPOINT_SNAP_M;
        let t = self.mesh.tri.get(face as usize)?;
        let c = t.iter().fold(Coord { x: 0.0, y: 0.0 }, |acc, v| {
            let p = self.mesh.pts.get(*v as usize).copied().unwrap_or(q);
            Coord { x: acc.x + p.x / 3.0, y: acc.y + p.y / 3.0 }
        });
        let dc = dist(q, c);
        let p = if dc > 0.0 {
            let step = SNAP_INSET_M.min(0.5 * dc) / dc;
            Coord { x: q.x + (c.x - q.x) * step, y: q.y + (c.y - q.y) * step }
        } else {
            q
        };
        let loc = self.mesh.locate(p);
        if loc.faces.is_empty() {
            return Some(Anchor { p, faces: vec![face], vertex: NONE, far });
        }
        Some(Anchor { p, faces: loc.faces, vertex: loc.vertex, far })
    }

    /// Moves the bends of `core` off their corners by the largest margin of [`MARGIN_STEPS`]
    /// that keeps every segment free; the exact path when none does.
    fn with_margin(&self, core: Vec<Coord<f64>>) -> Vec<Coord<f64>> {
        if core.len() <= 2 {
            return core;
        }
        for m in MARGIN_STEPS {
            let cand = offset_bends(&core, m);
            if cand.windows(2).all(|w| self.mesh.segment_in(w[0], w[1])) {
                return cand;
            }
        }
        core
    }
}

/// Each interior point moved by `m` along the outer bisector of its bend.
fn offset_bends(core: &[Coord<f64>], m: f64) -> Vec<Coord<f64>> {
    let unit = |u: Coord<f64>| {
        let l = u.x.hypot(u.y);
        (l > 0.0).then(|| Coord { x: u.x / l, y: u.y / l })
    };
    let mut out = core.to_vec();
    for (i, w) in core.windows(3).enumerate() {
        let (p, v, n) = (w[0], w[1], w[2]);
        let (Some(u1), Some(u2)) = (unit(p - v), unit(n - v)) else { continue };
        let s = u1 + u2;
        let len = s.x.hypot(s.y);
        if len < STRAIGHT_BEND {
            continue;
        }
        if let Some(slot) = out.get_mut(i + 1) {
            *slot = Coord { x: v.x - s.x * m / len, y: v.y - s.y * m / len };
        }
    }
    out
}

/// Drops repeated points and interior points on the straight line between their neighbours.
fn simplify(path: Vec<Coord<f64>>) -> Vec<Coord<f64>> {
    let mut out: Vec<Coord<f64>> = Vec::with_capacity(path.len());
    for p in path {
        if out.last() == Some(&p) {
            continue;
        }
        while out.len() >= 2 {
            let (a, b) = (out[out.len() - 2], out[out.len() - 1]);
            let between = (a.x - b.x) * (p.x - b.x) + (a.y - b.y) * (p.y - b.y) < 0.0;
            if orient(a, b, p) == 0 && between {
                out.pop();
            } else {
                break;
            }
        }
        out.push(p);
    }
    out
}
