//! Clipping of polygons to an axis-aligned rectangle (Sutherland–Hodgman, ring by ring).
//!
//! The result may have edges running along the rectangle's sides (where a non-convex ring left
//! and re-entered it); it is meant as the input of a robust boolean operation, which resolves
//! such degeneracies, not as a final polygon.

use geo::{Coord, LineString, MultiPolygon, Polygon, Rect};

fn clip_ring(ring: &[Coord<f64>], rect: Rect<f64>) -> Vec<Coord<f64>> {
    let (lo, hi) = (rect.min(), rect.max());
    let open = match ring {
        [first, .., last] if first == last => &ring[..ring.len() - 1],
        _ => ring,
    };
    // A ring wholly inside or wholly outside the rectangle is what the four passes would give,
    // found with one scan and no allocation: the region cut for one cell is mostly such rings.
    let (mut bl, mut bh) =
        (Coord { x: f64::INFINITY, y: f64::INFINITY }, Coord { x: f64::NEG_INFINITY, y: f64::NEG_INFINITY });
    let mut finite = true;
    for p in open {
        finite &= p.x.is_finite() && p.y.is_finite();
        bl = Coord { x: bl.x.min(p.x), y: bl.y.min(p.y) };
        bh = Coord { x: bh.x.max(p.x), y: bh.y.max(p.y) };
    }
    if finite && (bh.x < lo.x || bl.x > hi.x || bh.y < lo.y || bl.y > hi.y) {
        return Vec::new();
    }
    if finite && bl.x >= lo.x && bh.x <= hi.x && bl.y >= lo.y && bh.y <= hi.y {
        return open.to_vec();
    }
    let mut pts: Vec<Coord<f64>> = open.to_vec();
    // Each side: inside test and intersection with the side's line.
    type Side = (fn(Coord<f64>, Coord<f64>, Coord<f64>) -> bool, u8);
    let sides: [Side; 4] = [
        (|p, lo, _| p.x >= lo.x, 0),
        (|p, _, hi| p.x <= hi.x, 1),
        (|p, lo, _| p.y >= lo.y, 2),
        (|p, _, hi| p.y <= hi.y, 3),
    ];
    for (inside, which) in sides {
        if pts.is_empty() {
            break;
        }
        let mut out = Vec::with_capacity(pts.len() + 4);
        for i in 0..pts.len() {
            let cur = pts[i];
            let prev = pts[(i + pts.len() - 1) % pts.len()];
            let (ci, pi) = (inside(cur, lo, hi), inside(prev, lo, hi));
            if ci != pi {
                out.push(cross(prev, cur, which, lo, hi));
            }
            if ci {
                out.push(cur);
            }
        }
        pts = out;
    }
    pts
}

fn cross(a: Coord<f64>, b: Coord<f64>, which: u8, lo: Coord<f64>, hi: Coord<f64>) -> Coord<f64> {
    let at_x = |x: f64| {
        let t = if b.x == a.x { 0.0 } else { (x - a.x) / (b.x - a.x) };
        Coord { x, y: a.y + t * (b.y - a.y) }
    };
    let at_y = |y: f64| {
        let t = if b.y == a.y { 0.0 } else { (y - a.y) / (b.y - a.y) };
        Coord { x: a.x + t * (b.x - a.x), y }
    };
    match which {
        0 => at_x(lo.x),
        1 => at_x(hi.x),
        2 => at_y(lo.y),
        _ => at_y(hi.y),
    }
}

/// The part of `mp` inside `rect` (up to degenerate edges along the rectangle's sides).
pub fn clip_to_rect(mp: &MultiPolygon<f64>, rect: Rect<f64>) -> MultiPolygon<f64> {
    let mut out = Vec::new();
    for p in &mp.0 {
        let ext = clip_ring(&p.exterior().0, rect);
        if ext.len() < 3 {
            continue;
        }
        let holes: Vec<LineString<f64>> = p
            .interiors()
            .iter()
            .map(|h| clip_ring(&h.0, rect))
            .filter(|h| h.len() >= 3)
            .map(LineString::from)
            .collect();
        out.push(Polygon::new(LineString::from(ext), holes));
    }
    MultiPolygon::new(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use geo::{Area, BooleanOps};

    #[test]
    fn clipped_then_intersected_equals_intersected() {
        // A U shape whose arms leave and re-enter the rectangle.
        let pts = [(0.0, 0.0), (9.0, 0.0), (9.0, 9.0), (6.0, 9.0), (6.0, 3.0), (3.0, 3.0), (3.0, 9.0), (0.0, 9.0)];
        let u = MultiPolygon::new(vec![Polygon::new(
            LineString::from(pts.iter().map(|&(x, y)| Coord { x, y }).collect::<Vec<_>>()),
            vec![],
        )]);
        let r = Rect::new(Coord { x: 1.0, y: 2.0 }, Coord { x: 8.0, y: 7.0 });
        let direct = u.intersection(&MultiPolygon::new(vec![r.to_polygon()])).unsigned_area();
        let clipped = clip_to_rect(&u, r).intersection(&MultiPolygon::new(vec![r.to_polygon()])).unsigned_area();
        assert!((direct - clipped).abs() < 1e-9, "{direct} vs {clipped}");
    }

    #[test]
    fn rings_wholly_inside_or_outside_are_kept_or_dropped_whole() {
        let r = Rect::new(Coord { x: 0.0, y: 0.0 }, Coord { x: 10.0, y: 10.0 });
        let sq = |x0: f64, y0: f64, s: f64| {
            LineString::from(vec![(x0, y0), (x0 + s, y0), (x0 + s, y0 + s), (x0, y0 + s), (x0, y0)])
        };
        // Inside, touching a side from inside: the ring itself, without its closing point.
        let inside = sq(0.0, 2.0, 3.0);
        assert_eq!(clip_ring(&inside.0, r), inside.0[..4].to_vec());
        // Outside, touching a side from outside: gone.
        assert!(clip_ring(&sq(10.5, 2.0, 3.0).0, r).is_empty());
        assert!(clip_ring(&sq(-3.0, -3.0, 2.0).0, r).is_empty());
        // Across a side: cut there.
        let across = clip_ring(&sq(8.0, 2.0, 4.0).0, r);
        assert!(across.iter().all(|p| p.x <= 10.0) && across.iter().any(|p| p.x == 10.0), "{across:?}");
        let poly =
            MultiPolygon::new(vec![Polygon::new(sq(-5.0, -5.0, 30.0), vec![inside.clone(), sq(40.0, 40.0, 1.0)])]);
        let c = clip_to_rect(&poly, r);
        assert_eq!(c.0.len(), 1);
        assert_eq!(c.0[0].interiors().len(), 1, "the hole outside the rectangle is dropped");
        assert!((c.unsigned_area() - (100.0 - 9.0)).abs() < 1e-9);
    }
}
