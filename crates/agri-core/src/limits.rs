//! Work limits: what keeps planning bounded in time and memory on any input, so that a pathological
//! field or option is refused in milliseconds with a message naming the option that raises the
//! limit ([`DEFAULT_MAX_VERTICES`], [`DEFAULT_MAX_ROWS`], [`DEFAULT_MAX_WAYPOINTS`]), instead of
//! running for minutes or exhausting memory. The counts are estimated before the work and checked
//! again once made; each limit's reason: docs/robustness.md (bounded work).

use crate::error::{AgriError, Result};
use geo::{Area, BoundingRect, MultiPolygon};

/// Most field vertices accepted by default (all rings, no-spray zones included).
pub const DEFAULT_MAX_VERTICES: usize = 200_000;

/// Most swath rows accepted by default.
pub const DEFAULT_MAX_ROWS: usize = 50_000;

/// Most waypoints accepted by default: the mission export's limit.
pub const DEFAULT_MAX_WAYPOINTS: usize = crate::mission::MAX_WAYPOINTS;

/// Refuses before any row is made when `region` (sweep frame: rows are horizontal) needs more
/// than `max_rows` bands of height `width`.
pub fn check_rows_estimate(region: &MultiPolygon<f64>, width: f64, max_rows: usize) -> Result<()> {
    let Some(bb) = region.bounding_rect() else { return Ok(()) };
    let bands = bb.height() / width;
    // `!(<=)` also refuses NaN, from an extent that overflowed.
    if !(bands <= max_rows as f64) {
        return Err(AgriError::Limit(format!(
            "a spray width of {width} m gives about {bands:.0} swath rows across the field, more than the limit of {max_rows} (raise it with --max-rows, or widen the spray)"
        )));
    }
    Ok(())
}

/// Refuses before the grid is made when the grid planner's waypoints over `region` (its area
/// over the row spacing `width` times the grid spacing `width / div`) would be more than
/// `max_waypoints`.
pub fn check_grid_estimate(region: &MultiPolygon<f64>, width: f64, div: u32, max_waypoints: usize) -> Result<()> {
    let points = region.unsigned_area() / (width * width / f64::from(div.max(1)));
    if !(points <= max_waypoints as f64) {
        return Err(AgriError::Limit(format!(
            "the grid planner would make about {points:.0} waypoints (grid points {} m apart), more than the limit of {max_waypoints} (raise it with --max-waypoints, or widen the spray, or lower --div)",
            width / f64::from(div.max(1))
        )));
    }
    Ok(())
}

/// Refuses a plan whose path has more than `max` waypoints.
pub fn check_waypoints(n: usize, max: usize) -> Result<()> {
    if n > max {
        return Err(AgriError::Limit(format!(
            "the plan has {n} waypoints, more than the limit of {max} (raise it with --max-waypoints, or widen the spray)"
        )));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use geo::polygon;

    fn square(s: f64) -> MultiPolygon<f64> {
        MultiPolygon::new(vec![polygon![(x: 0.0, y: 0.0), (x: s, y: 0.0), (x: s, y: s), (x: 0.0, y: s)]])
    }

    #[test]
    fn rows_are_estimated_from_the_extent_across_the_rows() {
        assert!(check_rows_estimate(&square(100.0), 1.0, 100).is_ok());
        let e = check_rows_estimate(&square(100.0), 0.5, 100).unwrap_err().to_string();
        assert!(e.contains("--max-rows") && e.contains("200"), "{e}");
        assert!(check_rows_estimate(&square(1e300 * 1e10), 1.0, 100).is_err(), "an infinite extent is refused");
    }

    #[test]
    fn grid_waypoints_are_estimated_from_the_area() {
        // 100 × 100 m at width 1 and div 2: 10,000 / 0.5 = 20,000 points.
        assert!(check_grid_estimate(&square(100.0), 1.0, 2, 20_000).is_ok());
        let e = check_grid_estimate(&square(100.0), 1.0, 2, 19_999).unwrap_err().to_string();
        assert!(e.contains("--max-waypoints"), "{e}");
        assert!(check_waypoints(10, 10).is_ok() && check_waypoints(11, 10).is_err());
    }
}
