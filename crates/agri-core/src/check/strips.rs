//! Sprayed strips: each spray line buffered by half the spray width with flat (butt) caps and
//! round joins, as the reference checker's `buffer(w / 2, cap_style="flat")` does.

use super::region::ROUND_JOIN_ANGLE;
use geo::algorithm::buffer::{BufferStyle, LineCap, LineJoin};
use geo::orient::Direction;
use geo::{Area, Buffer, Coord, LineString, MultiPolygon, Orient, Polygon};

/// Orients every polygon of `mp` the same way (exterior counter-clockwise, holes clockwise):
/// geo's `unary_union` needs one consistent winding to pick its fill rule.
pub(crate) fn orient_all(mp: MultiPolygon<f64>) -> MultiPolygon<f64> {
    mp.orient(Direction::Default)
}

/// The vertices of `line` without consecutive repeats (exactly equal coordinates).
pub(crate) fn dedup(line: &LineString<f64>) -> Vec<Coord<f64>> {
    let mut out: Vec<Coord<f64>> = Vec::with_capacity(line.0.len());
    for c in &line.0 {
        if out.last() != Some(c) {
            out.push(*c);
        }
    }
    out
}

/// The strip sprayed along `points` (at least two distinct consecutive vertices) at `width`, with
/// its area. A two-point line gives its rectangle directly; a polyline goes through geo's buffer
/// (butt caps, round joins), whose result is the union of the pieces (no self-overlap counted).
/// Returns an empty MultiPolygon for fewer than two points.
pub(crate) fn strip(points: &[Coord<f64>], width: f64) -> (MultiPolygon<f64>, f64) {
    let half = width / 2.0;
    match points {
        [] | [_] => (MultiPolygon(vec![]), 0.0),
        [a, b] => {
            let (dx, dy) = (b.x - a.x, b.y - a.y);
            let len = dx.hypot(dy);
            if len == 0.0 || !len.is_finite() {
                return (MultiPolygon(vec![]), 0.0);
            }
            // Left normal of a → b, scaled to half the width.
            let n = Coord { x: -dy / len * half, y: dx / len * half };
            let ring = vec![*a - n, *b - n, *b + n, *a + n, *a - n];
            let rect = Polygon::new(LineString::new(ring), vec![]);
            (orient_all(MultiPolygon(vec![rect])), len * width)
        }
        _ => {
            let style = BufferStyle::new(half).line_cap(LineCap::Butt).line_join(LineJoin::Round(ROUND_JOIN_ANGLE));
            let mp = orient_all(LineString::new(points.to_vec()).buffer_with_style(style));
            let area = mp.unsigned_area();
            (mp, area)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use geo::coord;

    #[test]
    fn rectangle_has_length_times_width() {
        let (mp, area) = strip(&[coord! {x: 0.0, y: 0.0}, coord! {x: 3.0, y: 4.0}], 2.0);
        assert!((area - 10.0).abs() < 1e-12);
        assert!((mp.unsigned_area() - 10.0).abs() < 1e-9);
    }

    #[test]
    fn polyline_strip_is_two_rectangles_and_a_round_join() {
        // An L: 10 m east then 10 m north, width 2. Butt caps; the outer corner is a quarter disc
        // of radius 1, the inner corner overlaps once: area = 2·10·2 − 1·1 + π/4 ≈ 39.785.
        let pts = [coord! {x: 0.0, y: 0.0}, coord! {x: 10.0, y: 0.0}, coord! {x: 10.0, y: 10.0}];
        let (_, area) = strip(&pts, 2.0);
        let exact = 40.0 - 1.0 + std::f64::consts::FRAC_PI_4;
        assert!((area - exact).abs() < 0.01, "area {area}, expected {exact}");
    }

    #[test]
    fn degenerate_lines_spray_nothing() {
        assert_eq!(strip(&[], 5.0).1, 0.0);
        assert_eq!(strip(&[coord! {x: 1.0, y: 1.0}], 5.0).1, 0.0);
        let same = [coord! {x: 1.0, y: 1.0}, coord! {x: 1.0, y: 1.0}];
        assert_eq!(strip(&same, 5.0).1, 0.0);
    }

    #[test]
    fn dedup_drops_repeats_only() {
        let ls = LineString::from(vec![(0.0, 0.0), (0.0, 0.0), (1.0, 0.0), (0.0, 0.0)]);
        assert_eq!(dedup(&ls).len(), 3);
    }
}
