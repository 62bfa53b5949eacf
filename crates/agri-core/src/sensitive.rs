//! Sensitive areas become no-spray zones: each area is grown by its buffer, then swept upwind by
//! the drift distance, and the part of that inside the field joins the field's no-spray zones,
//! so every later stage (regions, swaths, route, checker) keeps spray off it as it keeps spray
//! off a `no_spray` zone: flown over with the nozzles off, never sprayed.
//!
//! The rule: spray released at a point drifts downwind, up to `--drift-m-per-mps` × the wind
//! speed. Spray released at `p` therefore lands on the segment from `p` to `p + d·downwind`, and
//! it reaches the area grown by its buffer `B` when that segment meets `B`: when `p` lies in the
//! Minkowski sum of `B` with the segment from the origin to `d·upwind` (towards where the wind
//! comes from). That sum is the zone. Without a wind the drift is 0 and the zone is `B`.
//! The model and its defaults: docs/wind.md.

use crate::config::PlanConfig;
use crate::error::{AgriError, Result};
use crate::field::{Field, Sensitive, SensitiveShape};
use crate::geom::ARC_ANGLE_RAD;
use crate::wind::Wind;
use geo::algorithm::buffer::{BufferStyle, LineCap, LineJoin};
use geo::{Area, BooleanOps, BoundingRect, Buffer, Coord, LineString, MultiPolygon, Polygon};
use std::borrow::Cow;

/// Default buffer around a sensitive area, m (`--buffer-m`).
pub const DEFAULT_BUFFER_M: f64 = 10.0;

/// Default drift distance per m/s of wind, m (`--drift-m-per-mps`): 2 m at 1 m/s, 9 m at the
/// default wind limit of 4.5 m/s (docs/wind.md says why).
pub const DEFAULT_DRIFT_M_PER_MPS: f64 = 2.0;

/// Largest buffer accepted, m: 10 km is no buffer a label asks for, and a larger one only slows
/// the overlay.
pub const MAX_BUFFER_M: f64 = 10_000.0;

/// Largest drift per m/s accepted, m: beyond 1 km per m/s the number is no drift model's.
pub const MAX_DRIFT_M_PER_MPS: f64 = 1_000.0;

/// Zone pieces of at most this area (m²) are dropped: the overlay's slivers along the field's
/// edge, as [`crate::field::validate::OVERLAP_AREA_M2`] (a 10 cm square) counts overlaps.
const SLIVER_M2: f64 = crate::field::validate::OVERLAP_AREA_M2;

/// The drift vector of `cfg`'s wind: from a point to where spray released there may land, m.
/// Zero without a wind.
pub fn drift_vector(cfg: &PlanConfig) -> Coord<f64> {
    drift_of(Wind::of(cfg), cfg.drift_m_per_mps)
}

/// The drift vector of `wind` at `m_per_mps` metres per m/s (zero without a wind).
pub fn drift_of(wind: Option<Wind>, m_per_mps: f64) -> Coord<f64> {
    match wind {
        Some(w) => {
            let u = w.downwind_unit();
            let d = m_per_mps * w.speed_mps;
            Coord { x: u.x * d, y: u.y * d }
        }
        None => Coord { x: 0.0, y: 0.0 },
    }
}

/// The no-spray zone of one sensitive area (local metres): its shape grown by `buffer_m` (round
/// joins, circumscribed so that the zone contains the true buffer), then swept by `-drift`.
pub fn zone(s: &Sensitive, buffer_m: f64, drift: Coord<f64>) -> MultiPolygon<f64> {
    // The offset's arcs are chords of ARC_ANGLE_RAD: their vertices lie on the circle and the
    // chords inside it, by the sagitta. Growing by d / cos(a/2) puts the chords outside. A
    // line's round caps too: geo's default cap of 0.2 rad left the chords 5 cm inside the buffer.
    let grown_by = buffer_m / (ARC_ANGLE_RAD / 2.0).cos();
    let style =
        BufferStyle::new(grown_by).line_join(LineJoin::Round(ARC_ANGLE_RAD)).line_cap(LineCap::Round(ARC_ANGLE_RAD));
    let buffered = match &s.shape {
        SensitiveShape::Polygon(p) => {
            let p = crate::geom::exterior_only(p);
            if buffer_m > 0.0 {
                p.buffer_with_style(style)
            } else {
                MultiPolygon::new(vec![p])
            }
        }
        SensitiveShape::Line(l) if buffer_m > 0.0 => l.buffer_with_style(style),
        // A line without a buffer has no area to keep spray off.
        SensitiveShape::Line(_) => MultiPolygon::new(vec![]),
    };
    swept(&buffered, Coord { x: -drift.x, y: -drift.y })
}

/// The Minkowski sum of `mp` with the segment from the origin to `v`: `mp`, `mp + v`, and the
/// parallelogram each ring edge sweeps.
pub fn swept(mp: &MultiPolygon<f64>, v: Coord<f64>) -> MultiPolygon<f64> {
    if mp.0.is_empty() || (v.x == 0.0 && v.y == 0.0) {
        return mp.clone();
    }
    let moved = |c: Coord<f64>| Coord { x: c.x + v.x, y: c.y + v.y };
    let mut pieces: Vec<Polygon<f64>> = mp.0.clone();
    pieces.extend(mp.0.iter().map(|p| geo::MapCoords::map_coords(p, moved)));
    for (a, b) in crate::geom::ring_edges(mp) {
        let e = b - a;
        // An edge along the sweep sweeps no area (its parallelogram is flat).
        if (e.x * v.y - e.y * v.x).abs() <= 1e-12 * (e.x.hypot(e.y) * v.x.hypot(v.y)) {
            continue;
        }
        pieces.push(Polygon::new(LineString::from(vec![a, b, moved(b), moved(a), a]), vec![]));
    }
    // geo's unary_union picks its fill rule from the winding: every piece counter-clockwise.
    use geo::orient::{Direction, Orient};
    crate::region::union_all(pieces.into_iter().map(|p| p.orient(Direction::Default)).collect())
}

/// `field` with the zones of its sensitive areas (under `cfg`'s buffer, wind and drift) added to
/// its no-spray zones, clipped to the field: what the stages plan and the summary checks. The
/// field itself when it has no sensitive area, so a plan without one is unchanged.
///
/// # Errors
///
/// None today; a `Result` for the zone's overlay, should it ever refuse an input.
pub fn planning_field<'a>(field: &'a Field, cfg: &PlanConfig) -> Result<Cow<'a, Field>> {
    if field.sensitive.is_empty() {
        return Ok(Cow::Borrowed(field));
    }
    let outer = MultiPolygon::new(field.boundary.0.iter().map(crate::geom::exterior_only).collect());
    let Some(bounds) = outer.bounding_rect() else { return Ok(Cow::Borrowed(field)) };
    let drift = drift_vector(cfg);
    let mut out = field.clone();
    for s in &field.sensitive {
        let b = s.buffer_m.unwrap_or(cfg.buffer_m);
        // Far from the field, a zone cannot reach it: skip its overlay.
        let reach = b / (ARC_ANGLE_RAD / 2.0).cos() + drift.x.hypot(drift.y) + 1.0;
        let Some(r) = shape_bounds(&s.shape) else { continue };
        if r.min().x - reach > bounds.max().x
            || r.max().x + reach < bounds.min().x
            || r.min().y - reach > bounds.max().y
            || r.max().y + reach < bounds.min().y
        {
            continue;
        }
        let z = zone(s, b, drift).intersection(&outer);
        out.no_spray.extend(z.0.into_iter().filter(|p| p.unsigned_area() > SLIVER_M2));
    }
    Ok(Cow::Owned(out))
}

fn shape_bounds(s: &SensitiveShape) -> Option<geo::Rect<f64>> {
    match s {
        SensitiveShape::Polygon(p) => p.bounding_rect(),
        SensitiveShape::Line(l) => l.bounding_rect(),
    }
}

/// Checks the sensitive-area options of `cfg` (part of [`PlanConfig::validate`]).
pub(crate) fn validate_options(cfg: &PlanConfig) -> Result<()> {
    let b = cfg.buffer_m;
    if !(b.is_finite() && (0.0..=MAX_BUFFER_M).contains(&b)) {
        return Err(AgriError::option("buffer-m", format!("must be 0 to {MAX_BUFFER_M} m, got {b}")));
    }
    let d = cfg.drift_m_per_mps;
    if !(d.is_finite() && (0.0..=MAX_DRIFT_M_PER_MPS).contains(&d)) {
        return Err(AgriError::option(
            "drift-m-per-mps",
            format!("must be 0 to {MAX_DRIFT_M_PER_MPS} m per m/s, got {d}"),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use geo::{Contains, Point};

    fn square(x: f64, y: f64, s: f64) -> Polygon<f64> {
        Polygon::new(LineString::from(vec![(x, y), (x + s, y), (x + s, y + s), (x, y + s), (x, y)]), vec![])
    }

    fn area(shape: SensitiveShape) -> Sensitive {
        Sensitive { shape, buffer_m: None, source: "test".into() }
    }

    #[test]
    fn the_zone_grows_by_the_buffer_and_upwind_by_the_drift() {
        // A 10 m square, buffer 5, wind from the west (blowing east): drift 8 m eastwards, so the
        // zone reaches 8 m further west (upwind), not further east.
        let s = area(SensitiveShape::Polygon(square(0.0, 0.0, 10.0)));
        let z = zone(&s, 5.0, Coord { x: 8.0, y: 0.0 });
        let inside = |x: f64, y: f64| z.contains(&Point::new(x, y));
        assert!(inside(-12.9, 5.0) && !inside(-13.1, 5.0), "west edge at -13");
        assert!(inside(14.9, 5.0) && !inside(15.1, 5.0), "east edge at 15");
        assert!(inside(5.0, 14.9) && !inside(5.0, 15.1), "north edge at 15");
        // The true buffer's corner arc lies inside the zone (chords circumscribed).
        let c = 5.0 * std::f64::consts::FRAC_1_SQRT_2;
        assert!(inside(10.0 + c - 1e-6, 10.0 + c - 1e-6));
    }

    #[test]
    fn a_line_without_a_buffer_has_no_zone_and_with_one_a_band() {
        let line = area(SensitiveShape::Line(LineString::from(vec![(0.0, 0.0), (100.0, 0.0)])));
        assert!(zone(&line, 0.0, Coord { x: 0.0, y: 3.0 }).0.is_empty());
        let z = zone(&line, 4.0, Coord { x: 0.0, y: 0.0 });
        assert!((z.unsigned_area() - (800.0 + std::f64::consts::PI * 16.0)).abs() < 2.0, "{}", z.unsigned_area());
    }

    #[test]
    fn planning_field_adds_clipped_zones_and_leaves_a_field_without_areas_alone() {
        let field = Field {
            boundary: MultiPolygon::new(vec![square(0.0, 0.0, 100.0)]),
            obstacles: vec![],
            no_spray: vec![],
            sensitive: vec![],
        };
        let cfg = PlanConfig::default();
        assert!(matches!(planning_field(&field, &cfg).unwrap(), Cow::Borrowed(_)));
        let mut with = field.clone();
        // A house 5 m outside the west edge: the 10 m buffer reaches 5 m into the field.
        with.sensitive.push(area(SensitiveShape::Polygon(square(-15.0, 40.0, 10.0))));
        // One far away reaches nothing.
        with.sensitive.push(area(SensitiveShape::Polygon(square(-500.0, 40.0, 10.0))));
        let f = planning_field(&with, &cfg).unwrap();
        assert_eq!(f.no_spray.len(), 1);
        let z = &f.no_spray[0];
        assert!(z.contains(&Point::new(4.9, 45.0)) && !z.contains(&Point::new(5.2, 45.0)));
        assert!(z.unsigned_area() > 40.0 && z.unsigned_area() < 5.0 * 30.0);
    }
}
