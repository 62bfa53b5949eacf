//! Buffers around sensitive areas, checked from the spray lines alone: for each sensitive area
//! of the field, the least distance from the sprayed area to it, and the least distance from
//! where that spray may drift to it (the sprayed area swept downwind by the drift distance), and
//! whether its buffer holds: spray drifting no nearer than the buffer (within a tolerance).
//!
//! The sprayed area of a line is the union of its segments' rectangles (half the width either
//! side, flat ends) and discs of half the width at its inner vertices (the round joins), as
//! [`super::check`] builds it. A rectangle swept by the drift vector is the convex hull of it and
//! its translate (a convex shape swept along a segment stays convex); a disc swept is a capsule.
//! So every distance is one of geo's exact Euclidean distances between a polygon or a segment
//! and the area's shape (its exterior ring for a polygon, the line for a stream): no raster, no
//! sampling. The planner's rule (docs/wind.md, [`crate::sensitive`]) is the converse: spray may
//! not start in the area grown by its buffer and swept upwind by the drift.

use super::PathLine;
use crate::error::{AgriError, Result};
use crate::field::{Field, SensitiveShape};
use crate::path::SegmentKind;
use crate::wind::Wind;
use geo::{BoundingRect, ConvexHull, Coord, Distance, Euclidean, Line, LineString, MultiPoint, Point, Polygon, Rect};

/// Default tolerance of the buffer check, m: spray may come this much nearer than the buffer
/// (projection round-off between programs; the obstacle check's tolerance).
pub const DEFAULT_BUFFER_TOL_M: f64 = 0.05;

/// How the buffers are checked: the buffer of areas that carry none, the drift vector (from a
/// point to where spray released there may land, local metres; zero without a wind), and the
/// tolerance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BufferOptions {
    /// Buffer of an area without its own `buffer_m`, m.
    pub buffer_m: f64,
    /// The drift vector, m ([`crate::sensitive::drift_of`]).
    pub drift: Coord<f64>,
    /// Spray may come this much nearer than the buffer, m.
    pub tol_m: f64,
}

impl BufferOptions {
    /// The options of a buffer of `buffer_m`, a drift of `drift_m_per_mps` per m/s of `wind`
    /// (none: no drift) and the default tolerance: what the planner uses and what `check` rebuilds
    /// from a plan's summary.
    ///
    /// # Errors
    ///
    /// [`AgriError::InvalidOption`] for a drift per m/s that is negative or not a number, or a
    /// wind whose direction or speed is not a number (or whose speed is negative); the buffer is
    /// checked by [`check_buffers`].
    pub fn new(buffer_m: f64, drift_m_per_mps: f64, wind: Option<Wind>) -> Result<BufferOptions> {
        if !(drift_m_per_mps.is_finite() && drift_m_per_mps >= 0.0) {
            return Err(AgriError::option("drift-m-per-mps", format!("must be a number ≥ 0, got {drift_m_per_mps}")));
        }
        if let Some(w) = wind {
            if !(w.from_deg.is_finite() && w.speed_mps.is_finite() && w.speed_mps >= 0.0) {
                return Err(AgriError::option(
                    "wind-mps",
                    format!(
                        "the wind must be a direction in degrees and a speed ≥ 0 m/s, got {}° at {} m/s",
                        w.from_deg, w.speed_mps
                    ),
                ));
            }
        }
        let drift = crate::sensitive::drift_of(wind, drift_m_per_mps);
        Ok(BufferOptions { buffer_m, drift, tol_m: DEFAULT_BUFFER_TOL_M })
    }
}

/// What the check found for one sensitive area.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BufferCheck {
    /// The area, as the field names it (e.g. `feature 3 (sensitive)`).
    pub area: String,
    /// Its buffer, m.
    pub buffer_m: f64,
    /// The drift distance, m (0 without a wind).
    pub drift_m: f64,
    /// Least distance from the sprayed area to it, m; `None` when nothing is sprayed.
    pub least_distance_m: Option<f64>,
    /// Least distance from where the spray may drift (the sprayed area swept downwind by the
    /// drift) to it, m; equal to `least_distance_m` without a wind.
    pub least_drift_distance_m: Option<f64>,
    /// The buffer holds: `least_drift_distance_m` is at least the buffer less the tolerance.
    pub holds: bool,
}

impl BufferCheck {
    /// The error line of a buffer that does not hold, `None` when it holds.
    pub fn error(&self) -> Option<String> {
        if self.holds {
            return None;
        }
        let d = self.least_drift_distance_m.unwrap_or(0.0);
        Some(if self.drift_m > 0.0 {
            format!(
                "spray drifts within {d:.2} m of {} (buffer {} m, drift {:.2} m)",
                self.area, self.buffer_m, self.drift_m
            )
        } else {
            format!("spray within {d:.2} m of {} (buffer {} m)", self.area, self.buffer_m)
        })
    }
}

/// A piece of sprayed ground: a convex polygon or a disc (centre segment and radius).
enum Piece {
    Convex(Polygon<f64>),
    Capsule(Line<f64>, f64),
}

impl Piece {
    fn bounds(&self) -> Option<Rect<f64>> {
        match self {
            Piece::Convex(p) => p.bounding_rect(),
            Piece::Capsule(l, r) => {
                let b = l.bounding_rect();
                let d = Coord { x: *r, y: *r };
                Some(Rect::new(b.min() - d, b.max() + d))
            }
        }
    }

    fn distance_to(&self, shape: &Shape) -> f64 {
        let d = match (self, shape) {
            (Piece::Convex(p), Shape::Polygon(a)) => Euclidean.distance(p, a),
            (Piece::Convex(p), Shape::Line(l)) => Euclidean.distance(l, p),
            (Piece::Capsule(c, r), Shape::Polygon(a)) => Euclidean.distance(c, a) - r,
            (Piece::Capsule(c, r), Shape::Line(l)) => Euclidean.distance(c, l) - r,
        };
        d.max(0.0)
    }
}

/// A sensitive area's shape as distances see it.
enum Shape {
    Polygon(Polygon<f64>),
    Line(LineString<f64>),
}

/// The pieces of ground a spray line of `width` sprays, swept by `drift`.
fn pieces(points: &[Coord<f64>], width: f64, drift: Coord<f64>) -> Vec<Piece> {
    let half = width / 2.0;
    let moved = |c: Coord<f64>| c + drift;
    let mut out = Vec::with_capacity(2 * points.len());
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let e = b - a;
        let len = e.x.hypot(e.y);
        if len == 0.0 || !len.is_finite() {
            continue;
        }
        let n = Coord { x: -e.y / len * half, y: e.x / len * half };
        let corners = [a - n, b - n, b + n, a + n];
        let mut all: Vec<Point<f64>> = corners.iter().map(|&c| Point::from(c)).collect();
        if drift != (Coord { x: 0.0, y: 0.0 }) {
            all.extend(corners.iter().map(|&c| Point::from(moved(c))));
        }
        out.push(Piece::Convex(MultiPoint::new(all).convex_hull()));
    }
    // The round joins at the inner vertices.
    if points.len() > 2 {
        for &c in &points[1..points.len() - 1] {
            out.push(Piece::Capsule(Line::new(c, moved(c)), half));
        }
    }
    out
}

/// The distance from the bounding box `a` to the bounding box `b` (0 when they meet).
fn rect_gap(a: &Rect<f64>, b: &Rect<f64>) -> f64 {
    let dx = (b.min().x - a.max().x).max(a.min().x - b.max().x).max(0.0);
    let dy = (b.min().y - a.max().y).max(a.min().y - b.max().y).max(0.0);
    dx.hypot(dy)
}

/// The least distance from `pieces` to `shape` (bounded by `bounds`), `None` without pieces.
fn least(pieces: &[(Piece, Rect<f64>)], shape: &Shape, bounds: &Rect<f64>) -> Option<f64> {
    let mut best: Option<f64> = None;
    for (p, r) in pieces {
        if best.is_some_and(|b| rect_gap(r, bounds) >= b) {
            continue;
        }
        let d = p.distance_to(shape);
        if best.is_none_or(|b| d < b) {
            best = Some(d);
        }
    }
    best
}

/// The buffer check of every sensitive area of `field` against the spray lines of `lines`
/// (local metres), each of its own width or `width_m`. One row per area, in the field's order;
/// none when the field has no sensitive area.
///
/// # Errors
///
/// [`AgriError::InvalidOption`] for a spray line without a width when `width_m` is `None`, or a
/// buffer, drift or tolerance that is not a finite number (a negative buffer or tolerance too).
pub fn check_buffers(
    field: &Field,
    lines: &[PathLine],
    width_m: Option<f64>,
    opts: &BufferOptions,
) -> Result<Vec<BufferCheck>> {
    if field.sensitive.is_empty() {
        return Ok(vec![]);
    }
    let BufferOptions { buffer_m, drift, tol_m } = *opts;
    if !(buffer_m.is_finite() && buffer_m >= 0.0) {
        return Err(AgriError::option("buffer-m", format!("must be a number of metres ≥ 0, got {buffer_m}")));
    }
    if !(drift.x.is_finite() && drift.y.is_finite() && tol_m.is_finite() && tol_m >= 0.0) {
        return Err(AgriError::option("drift-m-per-mps", "the drift and the tolerance must be finite numbers"));
    }
    let zero = Coord { x: 0.0, y: 0.0 };
    let mut sprayed = Vec::new();
    let mut drifted = Vec::new();
    for (i, l) in lines.iter().enumerate() {
        if l.kind != SegmentKind::Spray {
            continue;
        }
        let Some(w) = l.width_m.or(width_m).filter(|w| w.is_finite() && *w > 0.0) else {
            return Err(AgriError::option("width", format!("spray line {i} carries no spray width: give one")));
        };
        let pts = super::strips::dedup(&l.line);
        let with_bounds = |v: Vec<Piece>| v.into_iter().filter_map(|p| p.bounds().map(|r| (p, r))).collect::<Vec<_>>();
        sprayed.extend(with_bounds(pieces(&pts, w, zero)));
        if drift != zero {
            drifted.extend(with_bounds(pieces(&pts, w, drift)));
        }
    }
    let drift_m = drift.x.hypot(drift.y);
    let mut out = Vec::with_capacity(field.sensitive.len());
    for s in &field.sensitive {
        let (shape, bounds) = match &s.shape {
            SensitiveShape::Polygon(p) => {
                let p = crate::geom::exterior_only(p);
                let b = p.bounding_rect();
                (Shape::Polygon(p), b)
            }
            SensitiveShape::Line(l) => (Shape::Line(l.clone()), l.bounding_rect()),
        };
        let Some(bounds) = bounds else { continue };
        let b = s.buffer_m.unwrap_or(buffer_m);
        let near = least(&sprayed, &shape, &bounds);
        let far = if drift == zero { near } else { least(&drifted, &shape, &bounds) };
        let holds = far.is_none_or(|d| d >= b - tol_m);
        out.push(BufferCheck {
            area: s.source.clone(),
            buffer_m: b,
            drift_m,
            least_distance_m: near,
            least_drift_distance_m: far,
            holds,
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::Sensitive;
    use geo::MultiPolygon;

    fn square(x: f64, y: f64, s: f64) -> Polygon<f64> {
        Polygon::new(LineString::from(vec![(x, y), (x + s, y), (x + s, y + s), (x, y + s), (x, y)]), vec![])
    }

    fn field_with(shape: SensitiveShape) -> Field {
        Field {
            boundary: MultiPolygon::new(vec![square(0.0, 0.0, 100.0)]),
            obstacles: vec![],
            no_spray: vec![],
            sensitive: vec![Sensitive { shape, buffer_m: None, source: "feature 1 (sensitive)".into() }],
        }
    }

    fn spray(points: &[(f64, f64)]) -> PathLine {
        PathLine { kind: SegmentKind::Spray, vehicle: 0, line: LineString::from(points.to_vec()), width_m: Some(4.0) }
    }

    const OPTS: BufferOptions = BufferOptions { buffer_m: 10.0, drift: Coord { x: 0.0, y: 0.0 }, tol_m: 0.05 };

    #[test]
    fn the_distance_is_from_the_strips_edge_and_the_buffer_holds_or_not() {
        // A house at x ∈ [-20, -10]; a swath along x = 2 sprays from x = 0: 10 m away.
        let f = field_with(SensitiveShape::Polygon(square(-20.0, 40.0, 10.0)));
        let r = check_buffers(&f, &[spray(&[(2.0, 0.0), (2.0, 100.0)])], None, &OPTS).unwrap();
        assert_eq!(r.len(), 1);
        assert!((r[0].least_distance_m.unwrap() - 10.0).abs() < 1e-9, "{r:?}");
        assert!(r[0].holds && r[0].error().is_none());
        // A swath 1 m nearer breaks the 10 m buffer.
        let r = check_buffers(&f, &[spray(&[(1.0, 0.0), (1.0, 100.0)])], None, &OPTS).unwrap();
        assert!((r[0].least_distance_m.unwrap() - 9.0).abs() < 1e-9);
        assert!(!r[0].holds);
        assert!(r[0].error().unwrap().contains("feature 1 (sensitive)"), "{:?}", r[0].error());
    }

    #[test]
    fn drift_towards_the_area_shortens_the_distance_and_away_does_not() {
        let f = field_with(SensitiveShape::Polygon(square(-20.0, 40.0, 10.0)));
        let line = [spray(&[(20.0, 0.0), (20.0, 100.0)])];
        // Wind blowing west (towards the house), 6 m of drift: 28 m becomes 22 m.
        let west = BufferOptions { drift: Coord { x: -6.0, y: 0.0 }, ..OPTS };
        let r = check_buffers(&f, &line, None, &west).unwrap();
        assert!((r[0].least_distance_m.unwrap() - 28.0).abs() < 1e-9);
        assert!((r[0].least_drift_distance_m.unwrap() - 22.0).abs() < 1e-9, "{r:?}");
        assert!((r[0].drift_m - 6.0).abs() < 1e-12);
        // Blowing east: the drift lands away from the house.
        let east = BufferOptions { drift: Coord { x: 6.0, y: 0.0 }, ..OPTS };
        let r = check_buffers(&f, &line, None, &east).unwrap();
        assert!((r[0].least_drift_distance_m.unwrap() - 28.0).abs() < 1e-9);
        // 25 m of drift westwards reaches within 3 m: broken.
        let strong = BufferOptions { drift: Coord { x: -25.0, y: 0.0 }, ..OPTS };
        assert!(!check_buffers(&f, &line, None, &strong).unwrap()[0].holds);
    }

    #[test]
    fn a_stream_and_a_bent_line_and_an_own_buffer() {
        // A stream along y = -5 (outside the field); a bent spray line whose corner comes nearest.
        let mut f = field_with(SensitiveShape::Line(LineString::from(vec![(0.0, -5.0), (100.0, -5.0)])));
        f.sensitive[0].buffer_m = Some(3.0);
        let r = check_buffers(&f, &[spray(&[(10.0, 50.0), (50.0, 4.0), (90.0, 50.0)])], None, &OPTS).unwrap();
        // The join's disc of radius 2 around (50, 4): 9 − 2 = 7 m.
        assert!((r[0].least_distance_m.unwrap() - 7.0).abs() < 1e-6, "{r:?}");
        assert!(r[0].holds && r[0].buffer_m == 3.0);
    }

    #[test]
    fn nothing_sprayed_holds_and_a_line_without_width_is_refused() {
        let f = field_with(SensitiveShape::Polygon(square(40.0, 40.0, 10.0)));
        let r = check_buffers(&f, &[], None, &OPTS).unwrap();
        assert!(r[0].holds && r[0].least_distance_m.is_none());
        // Spraying over the area: distance 0.
        let r = check_buffers(&f, &[spray(&[(45.0, 0.0), (45.0, 100.0)])], None, &OPTS).unwrap();
        assert_eq!(r[0].least_distance_m, Some(0.0));
        let mut l = spray(&[(45.0, 0.0), (45.0, 100.0)]);
        l.width_m = None;
        assert!(check_buffers(&f, &[l], None, &OPTS).is_err());
        // No sensitive area: no rows.
        let mut none = f.clone();
        none.sensitive.clear();
        assert!(check_buffers(&none, &[], None, &OPTS).unwrap().is_empty());
    }
}
