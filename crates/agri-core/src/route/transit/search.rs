//! Polyanya (Cui, Harabor & Grastien, IJCAI 2017) over the triangles of W: an exact any-angle
//! A* whose search nodes are a root (the start or a vertex the path bends at) and an interval of
//! a triangle edge that the root sees, with an admissible heuristic through the interval.
//!
//! Our variant: the "non-observable" successors of a node whose interval ends at a vertex `v`
//! are made by sweeping the fan of triangles around `v` from the continuation of the ray
//! root → v, turning towards the shadow, up to the first boundary edge at `v`. Each swept
//! triangle's edge opposite `v` becomes an interval rooted at `v`, so a root never lies on the
//! line of its interval. If the sweep turns half a circle without meeting the boundary, bending
//! at `v` cannot be part of a shortest path (nothing to bend around) and nothing is made.
//! Root-level pruning keeps, per vertex and turning direction, only the cheapest root.

use super::mesh::{cross, dist, orient, Mesh, NONE};
use geo::Coord;
use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashMap};

/// Expansions after which a search gives up (returns no path): far above what any field needs
/// (a few hundred), it only bounds the work on pathological input.
const MAX_EXPANSIONS: usize = 2_000_000;

/// Relative slack of the "target seen through the interval" test: accepts a target up to 1e-9
/// radians outside the cone, so a target exactly on a cone's boundary ray is not lost to the
/// round-off of projected interval ends. The path then grazes a corner by ~1e-9 × its length.
const CONE_SLACK: f64 = 1e-9;

/// Most triangles a fan sweep visits: a guard against a corrupt mesh, not a real limit.
const MAX_FAN: usize = 100_000;

struct Root {
    p: Coord<f64>,
    parent: u32,
    vertex: u32,
    cw: bool,
    g: f64,
}

#[derive(Clone, Copy)]
struct Node {
    root: u32,
    face: u32,
    edge: u8,
    tl: f64,
    tr: f64,
    is_final: bool,
}

struct Entry {
    f: f64,
    seq: u64,
    node: u32,
}

impl PartialEq for Entry {
    fn eq(&self, o: &Self) -> bool {
        self.cmp(o) == Ordering::Equal
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Entry {
    /// Reversed, for a min-heap on f; ties go to the earlier node (deterministic).
    fn cmp(&self, o: &Self) -> Ordering {
        o.f.total_cmp(&self.f).then_with(|| o.seq.cmp(&self.seq))
    }
}

/// A point of edge P→Q at parameter t, exactly P or Q at the ends.
fn point_at(p: Coord<f64>, q: Coord<f64>, t: f64) -> Coord<f64> {
    if t <= 0.0 {
        p
    } else if t >= 1.0 {
        q
    } else {
        Coord { x: p.x + t * (q.x - p.x), y: p.y + t * (q.y - p.y) }
    }
}

/// Parameter on P→Q where the line through `o` with direction `u` meets it.
fn hit(o: Coord<f64>, u: Coord<f64>, p: Coord<f64>, q: Coord<f64>) -> Option<f64> {
    let den = cross(u, p - q);
    let t = cross(u, p - o) / den;
    (den != 0.0 && t.is_finite()).then_some(t)
}

/// Lower bound of the length root → some point of [l, r] → target.
fn heuristic(root: Coord<f64>, l: Coord<f64>, r: Coord<f64>, t: Coord<f64>) -> f64 {
    let e = r - l;
    let len2 = e.x * e.x + e.y * e.y;
    let mut t2 = t;
    if len2 > 0.0 {
        if cross(e, root - l) * cross(e, t - l) > 0.0 {
            let k = ((t.x - l.x) * e.x + (t.y - l.y) * e.y) / len2;
            let foot = Coord { x: l.x + k * e.x, y: l.y + k * e.y };
            t2 = Coord { x: 2.0 * foot.x - t.x, y: 2.0 * foot.y - t.y };
        }
        if cross(l - root, t2 - root) <= 0.0 && cross(r - root, t2 - root) >= 0.0 {
            return dist(root, t2);
        }
    }
    (dist(root, l) + dist(l, t2)).min(dist(root, r) + dist(r, t2))
}

/// One shortest-path query.
struct Search<'m> {
    mesh: &'m Mesh,
    target: Coord<f64>,
    target_faces: &'m [u32],
    roots: Vec<Root>,
    nodes: Vec<Node>,
    heap: BinaryHeap<Entry>,
    seq: u64,
    best: HashMap<(u32, bool), f64>,
}

/// The shortest path from `s` to `t` through the triangles of W, as `[s, bends.., t]`.
/// `s_faces` / `t_faces` are the triangles holding `s` / `t`; `s_vertex` is the vertex `s` is on
/// (or NONE).
pub(super) fn shortest<'m>(
    mesh: &'m Mesh,
    s: Coord<f64>,
    s_vertex: u32,
    s_faces: &[u32],
    t: Coord<f64>,
    t_faces: &'m [u32],
) -> Option<Vec<Coord<f64>>> {
    let mut q = Search {
        mesh,
        target: t,
        target_faces: t_faces,
        roots: vec![Root { p: s, parent: NONE, vertex: NONE, cw: false, g: 0.0 }],
        nodes: Vec::new(),
        heap: BinaryHeap::new(),
        seq: 0,
        best: HashMap::new(),
    };
    if s_vertex != NONE {
        q.best.insert((s_vertex, true), 0.0);
        q.best.insert((s_vertex, false), 0.0);
    }
    let mut starts: Vec<u32> = s_faces.to_vec();
    starts.sort_unstable();
    starts.dedup();
    for f0 in starts {
        q.start_from(s, f0);
    }
    let mut expansions = 0usize;
    while let Some(Entry { node, .. }) = q.heap.pop() {
        let n = *q.nodes.get(node as usize)?;
        if n.is_final {
            return Some(q.reconstruct(n.root));
        }
        let root = q.roots.get(n.root as usize)?;
        if root.vertex != NONE {
            if let Some(b) = q.best.get(&(root.vertex, root.cw)) {
                if root.g > *b {
                    continue;
                }
            }
        }
        expansions += 1;
        if expansions > MAX_EXPANSIONS {
            return None;
        }
        q.expand(n);
    }
    None
}

impl Search<'_> {
    fn is_target(&self, face: u32) -> bool {
        self.target_faces.contains(&face)
    }

    fn tri(&self, face: u32) -> [u32; 3] {
        self.mesh.tri.get(face as usize).copied().unwrap_or([NONE; 3])
    }

    fn nbr(&self, face: u32, i: usize) -> u32 {
        self.mesh.nbr.get(face as usize).map_or(NONE, |n| n[i % 3])
    }

    fn pt(&self, v: u32) -> Coord<f64> {
        self.mesh.pts.get(v as usize).copied().unwrap_or(Coord { x: f64::NAN, y: f64::NAN })
    }

    fn push(&mut self, f: f64, node: Node) {
        self.nodes.push(node);
        self.seq += 1;
        self.heap.push(Entry { f, seq: self.seq, node: (self.nodes.len() - 1) as u32 });
    }

    fn push_final(&mut self, root: u32, f: f64) {
        self.push(f, Node { root, face: NONE, edge: 0, tl: 0.0, tr: 0.0, is_final: true });
    }

    /// Pushes the node "root sees [tl, tr] of edge from→to of `face`, about to enter `face`".
    fn push_node(&mut self, root: u32, face: u32, from: u32, to: u32, tl: f64, tr: f64) {
        if face == NONE {
            return;
        }
        let t = self.tri(face);
        let Some(edge) = (0..3).find(|&m| t[m] == from && t[(m + 1) % 3] == to) else {
            return;
        };
        let (mut tl, mut tr) = (tl.clamp(0.0, 1.0), tr.clamp(0.0, 1.0));
        if tl.is_nan() || tr.is_nan() {
            return;
        }
        if tl > tr {
            let m = 0.5 * (tl + tr);
            (tl, tr) = (m, m);
        }
        if tl == tr && tl != 0.0 && tl != 1.0 {
            return; // a zero-length interval is only of use at a vertex (to bend there)
        }
        let (p, q) = (self.pt(from), self.pt(to));
        let Some(r) = self.roots.get(root as usize).map(|r| (r.p, r.g)) else { return };
        if orient(p, q, r.0) >= 0 {
            return; // the root must see the edge from outside `face`
        }
        let h = heuristic(r.0, point_at(p, q, tl), point_at(p, q, tr), self.target);
        self.push(r.1 + h, Node { root, face, edge: edge as u8, tl, tr, is_final: false });
    }

    /// Initial nodes: every edge of `f0` seen from `s` inside it.
    fn start_from(&mut self, s: Coord<f64>, f0: u32) {
        if self.is_target(f0) {
            self.push_final(0, dist(s, self.target));
        }
        let t = self.tri(f0);
        for j in 0..3 {
            let (a, b) = (t[j], t[(j + 1) % 3]);
            if orient(self.pt(a), self.pt(b), s) > 0 {
                let n = self.nbr(f0, j);
                self.push_node(0, n, b, a, 0.0, 1.0);
            }
        }
    }

    fn reconstruct(&self, mut root: u32) -> Vec<Coord<f64>> {
        let mut out = vec![self.target];
        while let Some(r) = self.roots.get(root as usize) {
            out.push(r.p);
            root = r.parent;
        }
        out.reverse();
        out
    }

    /// Successors of a node: what the root sees across `face` (observable), and bends at the
    /// interval's ends where they are vertices.
    fn expand(&mut self, n: Node) {
        let t = self.tri(n.face);
        let i = n.edge as usize;
        let (v0, v1, vo) = (t[i], t[(i + 1) % 3], t[(i + 2) % 3]);
        let (p0, p1, o) = (self.pt(v0), self.pt(v1), self.pt(vo));
        let Some((r, g)) = self.roots.get(n.root as usize).map(|r| (r.p, r.g)) else { return };
        let (l, rr) = (point_at(p0, p1, n.tl), point_at(p0, p1, n.tr));
        let target = self.target;
        if self.is_target(n.face) {
            let (dl, dr, dt) = (dist(r, l), dist(r, rr), dist(r, target));
            if cross(l - r, target - r) <= CONE_SLACK * dl * dt && cross(rr - r, target - r) >= -CONE_SLACK * dr * dt {
                self.push_final(n.root, g + dt);
            }
        }
        if n.tl < n.tr {
            let (so_l, so_r) = (orient(r, l, o), orient(r, rr, o));
            let n2 = self.nbr(n.face, i + 2); // across o→p0; there p0→o, t=0 at p0
            let n1 = self.nbr(n.face, i + 1); // across p1→o; there o→p1, t=0 at o
            if so_l < 0 {
                let t0 = if n.tl == 0.0 { 0.0 } else { hit(r, l - r, p0, o).unwrap_or(0.0) };
                let t1 = if so_r >= 0 { 1.0 } else { hit(r, rr - r, p0, o).unwrap_or(1.0) };
                self.push_node(n.root, n2, v0, vo, t0, t1);
            }
            if so_r > 0 {
                let t0 = if so_l <= 0 { 0.0 } else { hit(r, l - r, o, p1).unwrap_or(0.0) };
                let t1 = if n.tr == 1.0 { 1.0 } else { hit(r, rr - r, o, p1).unwrap_or(1.0) };
                self.push_node(n.root, n1, vo, v1, t0, t1);
            }
            // A cone boundary through `o`: a zero-length interval at `o` on the other edge, so
            // that the path may still bend at `o` to that side.
            if so_r == 0 && so_l < 0 {
                self.push_node(n.root, n1, vo, v1, 0.0, 0.0);
            }
            if so_l == 0 && so_r > 0 {
                self.push_node(n.root, n2, v0, vo, 1.0, 1.0);
            }
        }
        if n.tr == 1.0 {
            self.sweep(n.root, v1, n.face, true);
        }
        if n.tl == 0.0 {
            self.sweep(n.root, v0, n.face, false);
        }
    }

    /// Bends at vertex `v` (seen from root `parent`), clockwise (`cw`, around a boundary on the
    /// right) or counter-clockwise, starting from triangle `start` (which has `v` as a corner).
    fn sweep(&mut self, parent: u32, v: u32, start: u32, cw: bool) {
        let Some((r, g_r)) = self.roots.get(parent as usize).map(|r| (r.p, r.g)) else { return };
        let vp = self.pt(v);
        if vp == r {
            return;
        }
        let g_v = g_r + dist(r, vp);
        if let Some(b) = self.best.get(&(v, cw)) {
            if g_v >= *b {
                return;
            }
        }
        self.best.insert((v, cw), g_v);
        let d = vp - r;
        let sign: i8 = if cw { -1 } else { 1 };
        let ahead = |y: Coord<f64>| (y.x - vp.x) * d.x + (y.y - vp.y) * d.y > 0.0;
        // (face to enter, edge from, edge to, tl, tr)
        let mut pending: Vec<(u32, u32, u32, f64, f64)> = Vec::new();
        let mut reaches_target = false;
        let mut past_ray = false;
        let mut face = start;
        let mut done = false;
        for _ in 0..MAX_FAN {
            let t = self.tri(face);
            let Some(k) = (0..3).find(|&k| t[k] == v) else { return };
            let (a1, a2) = (t[(k + 1) % 3], t[(k + 2) % 3]);
            let (y, next_e) = if cw { (a1, k) } else { (a2, (k + 2) % 3) };
            let yp = self.pt(y);
            let sy = sign * orient(r, vp, yp);
            let blocked = self.nbr(face, next_e) == NONE;
            let opposite = self.nbr(face, k + 1); // entered through a2→a1
            if !past_ray {
                if sy < 0 {
                    if blocked {
                        return; // the ray's continuation runs into the boundary
                    }
                    face = self.nbr(face, next_e);
                    continue;
                }
                if sy == 0 && !ahead(yp) {
                    return;
                }
                if sy > 0 {
                    // Only the part of this triangle beyond the ray is in the shadow.
                    let th = hit(vp, d, self.pt(a2), self.pt(a1)).unwrap_or(if cw { 0.0 } else { 1.0 });
                    let (tl, tr) = if cw { (th, 1.0) } else { (0.0, th) };
                    pending.push((opposite, a2, a1, tl, tr));
                }
                reaches_target |= self.is_target(face);
                past_ray = true;
            } else {
                let behind_on_line = sy == 0 && !ahead(yp);
                if sy < 0 || (sy == 0 && !(behind_on_line && blocked)) {
                    return; // half a turn without meeting the boundary: no bend here
                }
                pending.push((opposite, a2, a1, 0.0, 1.0));
                reaches_target |= self.is_target(face);
            }
            if blocked {
                done = true;
                break;
            }
            face = self.nbr(face, next_e);
            if face == start {
                return;
            }
        }
        if !done {
            return;
        }
        let root = self.roots.len() as u32;
        self.roots.push(Root { p: vp, parent, vertex: v, cw, g: g_v });
        if reaches_target {
            self.push_final(root, g_v + dist(vp, self.target));
        }
        for (f, a, b, tl, tr) in pending {
            self.push_node(root, f, a, b, tl, tr);
        }
    }
}
