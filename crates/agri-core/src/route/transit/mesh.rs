//! The free space W as a constrained Delaunay triangulation: construction, point location, the
//! R-tree of W's boundary edges and the exact segment-in-W test.

use crate::error::{AgriError, Result};
use geo::algorithm::bool_ops::{BooleanOps, FillRule};
use geo::kernels::{Kernel, Orientation, RobustKernel};
use geo::orient::{Direction, Orient};
use geo::{Coord, LineString, MultiPolygon, Polygon};
use rstar::{PointDistance, RTree, RTreeObject, AABB};
use spade::handles::{FixedFaceHandle, FixedVertexHandle, PossiblyOuterTag};
use spade::{ConstrainedDelaunayTriangulation, HierarchyHintGenerator, Point2, PositionInTriangulation, Triangulation};
use std::collections::BTreeMap;

/// "No face / no vertex" in the index arrays.
pub(super) const NONE: u32 = u32::MAX;

/// Largest coordinate accepted, m: local metres of a field are far below this; beyond it the
/// triangulation's exact predicates would lose their meaning for our purposes.
const MAX_COORD_M: f64 = 1.0e9;

/// Coordinates smaller than this in magnitude are flushed to zero: spade rejects non-zero values
/// below its `MIN_ALLOWED_VALUE` (about 1e-43), and nothing in a field is that small.
const FLUSH_TINY_M: f64 = 1.0e-30;

type Cdt = ConstrainedDelaunayTriangulation<Point2<f64>, (), (), (), HierarchyHintGenerator<f64>>;

/// Sign of the orientation of `c` relative to the directed line `a -> b` (exact): +1 left,
/// -1 right, 0 on the line.
pub(super) fn orient(a: Coord<f64>, b: Coord<f64>, c: Coord<f64>) -> i8 {
    match RobustKernel::orient2d(a, b, c) {
        Orientation::CounterClockwise => 1,
        Orientation::Clockwise => -1,
        Orientation::Collinear => 0,
    }
}

/// 2-D cross product of `u` and `v`.
pub(super) fn cross(u: Coord<f64>, v: Coord<f64>) -> f64 {
    u.x * v.y - u.y * v.x
}

/// Euclidean distance.
pub(super) fn dist(a: Coord<f64>, b: Coord<f64>) -> f64 {
    (a.x - b.x).hypot(a.y - b.y)
}

/// True when both coordinates are finite and within [`MAX_COORD_M`].
pub(super) fn usable(p: Coord<f64>) -> bool {
    p.x.is_finite() && p.y.is_finite() && p.x.abs() <= MAX_COORD_M && p.y.abs() <= MAX_COORD_M
}

/// An edge of W's boundary, with the triangle of W it bounds.
struct BoundaryEdge {
    p: [f64; 2],
    q: [f64; 2],
    face: u32,
}

impl RTreeObject for BoundaryEdge {
    type Envelope = AABB<[f64; 2]>;
    fn envelope(&self) -> Self::Envelope {
        AABB::from_corners(self.p, self.q)
    }
}

impl BoundaryEdge {
    /// The point of the edge nearest to `x`, exactly an endpoint when the projection falls outside.
    fn closest(&self, x: [f64; 2]) -> [f64; 2] {
        let (dx, dy) = (self.q[0] - self.p[0], self.q[1] - self.p[1]);
        let len2 = dx * dx + dy * dy;
        let t = if len2 > 0.0 { ((x[0] - self.p[0]) * dx + (x[1] - self.p[1]) * dy) / len2 } else { 0.0 };
        if t <= 0.0 || t.is_nan() {
            self.p
        } else if t >= 1.0 {
            self.q
        } else {
            [self.p[0] + t * dx, self.p[1] + t * dy]
        }
    }
}

impl PointDistance for BoundaryEdge {
    fn distance_2(&self, x: &[f64; 2]) -> f64 {
        let c = self.closest(*x);
        (c[0] - x[0]).powi(2) + (c[1] - x[1]).powi(2)
    }
}

/// The triangulated free space.
///
/// Triangles are indexed by spade's face index (0 is spade's outer face and never inside);
/// vertices by spade's vertex index. Triangle `f` has corners `tri[f]` counter-clockwise; its
/// edge `i` runs from `tri[f][i]` to `tri[f][(i + 1) % 3]` and `nbr[f][i]` is the triangle of W
/// across it, or [`NONE`] where W's boundary is.
pub(super) struct Mesh {
    cdt: Cdt,
    /// Vertex positions.
    pub pts: Vec<Coord<f64>>,
    /// Corners of each triangle, counter-clockwise.
    pub tri: Vec<[u32; 3]>,
    /// Neighbour in W across each edge, or NONE.
    pub nbr: Vec<[u32; 3]>,
    /// Whether the triangle belongs to W.
    pub inside: Vec<bool>,
    /// Connected component of W (through shared edges) of each inside triangle.
    pub comp: Vec<u32>,
    edges: RTree<BoundaryEdge>,
}

/// Where a query point sits in the mesh.
pub(super) struct Located {
    /// Triangles of W whose closure holds the point.
    pub faces: Vec<u32>,
    /// The mesh vertex the point is on, or NONE.
    pub vertex: u32,
}

fn check_coords(mp: &MultiPolygon<f64>, what: &str) -> Result<()> {
    for (pi, poly) in mp.0.iter().enumerate() {
        for (ri, ring) in std::iter::once(poly.exterior()).chain(poly.interiors()).enumerate() {
            for (vi, c) in ring.0.iter().enumerate() {
                if !usable(*c) {
                    return Err(AgriError::field(
                        format!("coordinate not finite or beyond {MAX_COORD_M} m"),
                        format!("{what} polygon {pi}, ring {ri}, vertex {vi}"),
                    ));
                }
            }
        }
    }
    Ok(())
}

fn ring_area2(ring: &[Coord<f64>]) -> f64 {
    let n = ring.len();
    (0..n).map(|i| cross(ring[i], ring[(i + 1) % n])).sum()
}

/// The ring's distinct points, without the closing repeat, oriented counter-clockwise when `ccw`.
fn clean_ring(ls: &LineString<f64>, ccw: bool) -> Vec<Coord<f64>> {
    let mut pts: Vec<Coord<f64>> = Vec::with_capacity(ls.0.len());
    for c in &ls.0 {
        let flush = |v: f64| if v.abs() < FLUSH_TINY_M { 0.0 } else { v + 0.0 };
        let c = Coord { x: flush(c.x), y: flush(c.y) };
        if pts.last() != Some(&c) {
            pts.push(c);
        }
    }
    while pts.len() > 1 && pts.first() == pts.last() {
        pts.pop();
    }
    if pts.len() < 3 {
        return Vec::new();
    }
    if (ring_area2(&pts) > 0.0) != ccw {
        pts.reverse();
    }
    pts
}

/// W = union of `outer`'s exteriors minus `keep_out` and `outer`'s holes, nonzero winding (so
/// overlapping keep-out polygons stay keep-out).
fn free_polygons(outer: &MultiPolygon<f64>, keep_out: &MultiPolygon<f64>) -> MultiPolygon<f64> {
    let mut subject = Vec::new();
    let mut clip = Vec::new();
    for p in &outer.0 {
        subject.push(Polygon::new(p.exterior().clone(), vec![]).orient(Direction::Default));
        for h in p.interiors() {
            clip.push(Polygon::new(h.clone(), vec![]).orient(Direction::Default));
        }
    }
    for p in &keep_out.0 {
        clip.push(p.orient(Direction::Default));
    }
    MultiPolygon(subject).difference_with_fill_rule(&MultiPolygon(clip), FillRule::NonZero)
}

impl Mesh {
    /// Builds the mesh of W = outer − keep_out.
    pub(super) fn build(outer: &MultiPolygon<f64>, keep_out: &MultiPolygon<f64>) -> Result<Mesh> {
        check_coords(outer, "outer")?;
        check_coords(keep_out, "keep_out")?;
        let w = free_polygons(outer, keep_out);

        // Distinct vertices (exact) and directed ring edges with W on their left.
        let mut index: BTreeMap<(u64, u64), usize> = BTreeMap::new();
        let mut verts: Vec<Point2<f64>> = Vec::new();
        let mut ring_edges: Vec<[usize; 2]> = Vec::new();
        for poly in &w.0 {
            let rings = std::iter::once((poly.exterior(), true)).chain(poly.interiors().iter().map(|r| (r, false)));
            for (ring, ccw) in rings {
                let pts = clean_ring(ring, ccw);
                let ids: Vec<usize> = pts
                    .iter()
                    .map(|c| {
                        *index.entry((c.x.to_bits(), c.y.to_bits())).or_insert_with(|| {
                            verts.push(Point2::new(c.x, c.y));
                            verts.len() - 1
                        })
                    })
                    .collect();
                for k in 0..ids.len() {
                    let (a, b) = (ids[k], ids[(k + 1) % ids.len()]);
                    if a != b {
                        ring_edges.push([a, b]);
                    }
                }
            }
        }
        let cdt = Self::triangulate(&verts, &ring_edges)?;
        Ok(Self::from_cdt(cdt, &ring_edges))
    }

    /// The CDT of the ring vertices with every ring edge as a constraint; edges that conflict
    /// with others (only possible through round-off) are inserted with splitting.
    fn triangulate(verts: &[Point2<f64>], ring_edges: &[[usize; 2]]) -> Result<Cdt> {
        let internal = |e: spade::InsertionError| AgriError::Internal(format!("triangulation: {e:?}"));
        let mut conflicts = Vec::new();
        let mut cdt =
            Cdt::try_bulk_load_cdt(verts.to_vec(), ring_edges.to_vec(), |e| conflicts.push(e)).map_err(internal)?;
        if cdt.num_vertices() != verts.len() {
            // Spade merged vertices we consider distinct: insert one by one instead.
            cdt = Cdt::new();
            let mut handles = Vec::with_capacity(verts.len());
            for v in verts {
                handles.push(cdt.insert(*v).map_err(internal)?);
            }
            for &[a, b] in ring_edges {
                if let (Some(&ha), Some(&hb)) = (handles.get(a), handles.get(b)) {
                    if ha != hb {
                        cdt.add_constraint_and_split(ha, hb, |p| p);
                    }
                }
            }
            return Ok(cdt);
        }
        for [a, b] in conflicts {
            let (ha, hb) = (FixedVertexHandle::from_index(a), FixedVertexHandle::from_index(b));
            if a != b && a < verts.len() && b < verts.len() {
                cdt.add_constraint_and_split(ha, hb, |p| p);
            }
        }
        Ok(cdt)
    }

    fn from_cdt(cdt: Cdt, ring_edges: &[[usize; 2]]) -> Mesh {
        let nf = cdt.num_all_faces();
        let face_ix = |f: FixedFaceHandle<PossiblyOuterTag>| f.index();

        // Regions: triangles connected through non-constraint edges. A region touching spade's
        // outer face is outside W; otherwise the ring edges (W on their left) vote.
        let mut region = vec![NONE; nf];
        let mut touches_outer: Vec<bool> = Vec::new();
        let mut stack = Vec::new();
        for f in cdt.inner_faces() {
            if region[f.index()] != NONE {
                continue;
            }
            let rid = touches_outer.len() as u32;
            touches_outer.push(false);
            region[f.index()] = rid;
            stack.push(f.fix());
            while let Some(fh) = stack.pop() {
                for e in cdt.face(fh).adjacent_edges() {
                    if e.as_undirected().is_constraint_edge() {
                        continue;
                    }
                    let other = e.rev().face();
                    match other.as_inner() {
                        None => touches_outer[rid as usize] = true,
                        Some(inner) => {
                            if region[inner.index()] == NONE {
                                region[inner.index()] = rid;
                                stack.push(inner.fix());
                            }
                        }
                    }
                }
            }
        }
        let mut votes = vec![0i64; touches_outer.len()];
        for &[a, b] in ring_edges {
            let (ha, hb) = (FixedVertexHandle::from_index(a), FixedVertexHandle::from_index(b));
            if a >= cdt.num_vertices() || b >= cdt.num_vertices() {
                continue;
            }
            if let Some(e) = cdt.get_edge_from_neighbors(ha, hb) {
                if let Some(r) = region.get(face_ix(e.face().fix())).filter(|r| **r != NONE) {
                    votes[*r as usize] += 1;
                }
                if let Some(r) = region.get(face_ix(e.rev().face().fix())).filter(|r| **r != NONE) {
                    votes[*r as usize] -= 1;
                }
            }
        }
        let region_inside: Vec<bool> = votes.iter().zip(&touches_outer).map(|(v, t)| !*t && *v > 0).collect();
        let inside: Vec<bool> =
            region.iter().map(|r| *r != NONE && region_inside.get(*r as usize).copied().unwrap_or(false)).collect();

        let pts: Vec<Coord<f64>> = cdt.vertices().map(|v| Coord { x: v.position().x, y: v.position().y }).collect();
        let mut tri = vec![[NONE; 3]; nf];
        let mut nbr = vec![[NONE; 3]; nf];
        for f in cdt.inner_faces() {
            let fi = f.index();
            let vs = f.vertices();
            let es = f.adjacent_edges();
            for i in 0..3 {
                tri[fi][i] = vs[i].index() as u32;
                let o = face_ix(es[i].rev().face().fix());
                if inside[fi] && inside[o] {
                    nbr[fi][i] = o as u32;
                }
            }
        }

        let mut comp = vec![NONE; nf];
        let mut next = 0u32;
        let mut stack = Vec::new();
        for f0 in 0..nf {
            if !inside[f0] || comp[f0] != NONE {
                continue;
            }
            comp[f0] = next;
            stack.push(f0);
            while let Some(f) = stack.pop() {
                for &n in &nbr[f] {
                    if n != NONE && comp[n as usize] == NONE {
                        comp[n as usize] = next;
                        stack.push(n as usize);
                    }
                }
            }
            next += 1;
        }

        let mut bedges = Vec::new();
        for e in cdt.undirected_edges() {
            let d = e.as_directed();
            let (f1, f2) = (face_ix(d.face().fix()), face_ix(d.rev().face().fix()));
            if inside[f1] != inside[f2] {
                let [p, q] = d.positions();
                let face = if inside[f1] { f1 } else { f2 } as u32;
                bedges.push(BoundaryEdge { p: [p.x, p.y], q: [q.x, q.y], face });
            }
        }
        Mesh { cdt, pts, tri, nbr, inside, comp, edges: RTree::bulk_load(bedges) }
    }

    /// True when W has no area.
    pub(super) fn is_empty(&self) -> bool {
        !self.inside.iter().any(|b| *b)
    }

    /// The triangles of W whose closure holds `p` (empty when `p` is outside W).
    pub(super) fn locate(&self, p: Coord<f64>) -> Located {
        let mut out = Located { faces: Vec::new(), vertex: NONE };
        if !usable(p) || self.is_empty() {
            return out;
        }
        let ins = |f: usize| self.inside.get(f).copied().unwrap_or(false);
        match self.cdt.locate(Point2::new(p.x, p.y)) {
            PositionInTriangulation::OnFace(f) => {
                if ins(f.index()) {
                    out.faces.push(f.index() as u32);
                }
            }
            PositionInTriangulation::OnEdge(e) => {
                let e = self.cdt.directed_edge(e);
                for f in [e.face().fix(), e.rev().face().fix()] {
                    if ins(f.index()) {
                        out.faces.push(f.index() as u32);
                    }
                }
            }
            PositionInTriangulation::OnVertex(v) => {
                out.vertex = v.index() as u32;
                for e in self.cdt.vertex(v).out_edges() {
                    let f = e.face().fix();
                    if ins(f.index()) {
                        out.faces.push(f.index() as u32);
                    }
                }
            }
            _ => {}
        }
        out
    }

    /// True when `p` lies in the closure of W.
    pub(super) fn contains(&self, p: Coord<f64>) -> bool {
        !self.locate(p).faces.is_empty()
    }

    /// The point of W's boundary nearest to `p`, and the triangle of W along that edge.
    pub(super) fn nearest_boundary(&self, p: Coord<f64>) -> Option<(Coord<f64>, u32)> {
        if !usable(p) {
            return None;
        }
        let e = self.edges.nearest_neighbor(&[p.x, p.y])?;
        let c = e.closest([p.x, p.y]);
        Some((Coord { x: c[0], y: c[1] }, e.face))
    }

    /// True if the closed segment a-b lies in the closure of W (exact predicates; the few
    /// parameters of contact points are computed in floating point).
    pub(super) fn segment_in(&self, a: Coord<f64>, b: Coord<f64>) -> bool {
        if !usable(a) || !usable(b) || self.is_empty() {
            return false;
        }
        if a == b {
            return self.contains(a);
        }
        let d = b - a;
        let len2 = d.x * d.x + d.y * d.y;
        let param = |p: Coord<f64>| ((p.x - a.x) * d.x + (p.y - a.y) * d.y) / len2;
        let within = |p: Coord<f64>, s: Coord<f64>, e: Coord<f64>| {
            p.x >= s.x.min(e.x) && p.x <= s.x.max(e.x) && p.y >= s.y.min(e.y) && p.y <= s.y.max(e.y)
        };
        let env = AABB::from_corners([a.x.min(b.x), a.y.min(b.y)], [a.x.max(b.x), a.y.max(b.y)]);
        let mut cuts: Vec<f64> = vec![0.0, 1.0];
        let mut along: Vec<(f64, f64)> = Vec::new();
        for e in self.edges.locate_in_envelope_intersecting(&env) {
            let p = Coord { x: e.p[0], y: e.p[1] };
            let q = Coord { x: e.q[0], y: e.q[1] };
            let (o1, o2) = (orient(a, b, p), orient(a, b, q));
            if o1 * o2 > 0 {
                continue;
            }
            let (o3, o4) = (orient(p, q, a), orient(p, q, b));
            if o1 * o2 < 0 && o3 * o4 < 0 {
                return false; // a proper crossing of W's boundary
            }
            if o1 == 0 && o2 == 0 {
                let (tp, tq) = (param(p), param(q));
                let (lo, hi) = (tp.min(tq).max(0.0), tp.max(tq).min(1.0));
                if lo <= hi {
                    along.push((lo, hi));
                    cuts.push(lo);
                    cuts.push(hi);
                }
                continue;
            }
            if o1 == 0 && within(p, a, b) {
                cuts.push(param(p));
            }
            if o2 == 0 && within(q, a, b) {
                cuts.push(param(q));
            }
        }
        cuts.retain(|t| t.is_finite());
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        for w in cuts.windows(2) {
            let (t0, t1) = (w[0].clamp(0.0, 1.0), w[1].clamp(0.0, 1.0));
            if t1 <= t0 {
                continue;
            }
            if along.iter().any(|&(lo, hi)| lo <= t0 && t1 <= hi) {
                continue; // runs along W's boundary
            }
            let tm = 0.5 * (t0 + t1);
            if !self.contains(Coord { x: a.x + tm * d.x, y: a.y + tm * d.y }) {
                return false;
            }
        }
        true
    }
}
