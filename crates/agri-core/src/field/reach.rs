//! How far a point on the ground (a home, a refill point, the local frame's origin) lies from the
//! field, and the rule that refuses one farther than [`DEFAULT_MAX_GROUND_DISTANCE_M`] (or the
//! distance `--max-ground-distance-m` sets): a home at `(0, 0)`, or with its longitude and
//! latitude swapped, is thousands of kilometres away, and a plan flown from it is no plan.

use crate::error::{AgriError, Result};
use crate::field::Field;
use geo::{Coord, Distance, Euclidean, Intersects, Point};

/// Default farthest distance a take-off, landing or refill point (and a given origin of the local
/// frame) may lie from the field's nearest boundary point, m: 5 km is farther than any crew
/// carries a spraying aircraft to its field, and nearer than any mistake of the kind above.
pub const DEFAULT_MAX_GROUND_DISTANCE_M: f64 = 5_000.0;

/// Largest distance `--max-ground-distance-m` takes, m: half the Earth's circumference, beyond
/// which no point on the ground lies.
pub const MAX_GROUND_DISTANCE_LIMIT_M: f64 = 2.0e7;

/// Distance from `p` to the field's outer boundary (its parts' exterior rings), m: 0 inside a
/// part, infinity for a non-finite point or a field without parts.
pub fn distance_to_field(field: &Field, p: Coord<f64>) -> f64 {
    if !(p.x.is_finite() && p.y.is_finite()) {
        return f64::INFINITY;
    }
    let pt = Point::from(p);
    let mut best = f64::INFINITY;
    for part in &field.boundary.0 {
        let outer = crate::geom::exterior_only(part);
        if outer.intersects(&pt) {
            return 0.0;
        }
        let d: f64 = Euclidean.distance(&pt, part.exterior());
        best = best.min(d);
    }
    best
}

/// A distance in words: metres below a kilometre, else kilometres with one decimal.
pub fn distance_words(d: f64) -> String {
    if !d.is_finite() {
        "an unknown distance (not a point on the Earth)".to_string()
    } else if d < 1000.0 {
        format!("{d:.0} m")
    } else {
        format!("{:.1} km", d / 1000.0)
    }
}

/// Refuses `p` (the value of option `option`, local metres) when it lies more than `max_m` from
/// the field: an [`AgriError::InvalidOptions`] naming the option, the distance and the limit.
///
/// # Errors
///
/// As above.
pub fn check_ground_point(field: &Field, option: &str, p: Coord<f64>, max_m: f64) -> Result<()> {
    let d = distance_to_field(field, p);
    // `!(<=)` also refuses NaN.
    if !(d <= max_m) {
        return Err(far_error(option, &distance_words(d), max_m));
    }
    Ok(())
}

/// The error of a point `words` from the field, farther than `max_m`.
pub(crate) fn far_error(option: &str, words: &str, max_m: f64) -> AgriError {
    AgriError::option(
        option,
        format!(
            "the point lies {words} from the field, farther than the {} allowed (lon and lat swapped, or a point \
             of another place?): choose one near the field, or raise the limit with --max-ground-distance-m",
            distance_words(max_m)
        ),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use geo::{polygon, MultiPolygon};

    fn square() -> Field {
        let p = polygon![(x: 0.0, y: 0.0), (x: 100.0, y: 0.0), (x: 100.0, y: 100.0), (x: 0.0, y: 100.0)];
        Field { boundary: MultiPolygon(vec![p]), obstacles: vec![], no_spray: vec![], sensitive: vec![] }
    }

    #[test]
    fn distance_is_zero_inside_and_to_the_nearest_boundary_point_outside() {
        let f = square();
        assert_eq!(distance_to_field(&f, Coord { x: 50.0, y: 50.0 }), 0.0);
        assert_eq!(distance_to_field(&f, Coord { x: 100.0, y: 50.0 }), 0.0);
        assert!((distance_to_field(&f, Coord { x: 130.0, y: 140.0 }) - 50.0).abs() < 1e-9);
        assert!((distance_to_field(&f, Coord { x: -7.0, y: 50.0 }) - 7.0).abs() < 1e-9);
        assert_eq!(distance_to_field(&f, Coord { x: f64::NAN, y: 0.0 }), f64::INFINITY);
    }

    #[test]
    fn a_far_point_is_refused_naming_the_option_the_distance_and_the_limit() {
        let f = square();
        assert!(check_ground_point(&f, "home", Coord { x: 100.0 + 4_999.0, y: 50.0 }, 5_000.0).is_ok());
        let e = check_ground_point(&f, "home", Coord { x: 100.0 + 12_300.0, y: 50.0 }, 5_000.0).unwrap_err();
        assert_eq!(e.kind(), crate::error::ErrorKind::InvalidOption);
        let m = e.to_string();
        assert!(m.starts_with("invalid option --home: the point lies 12.3 km from the field"), "{m}");
        assert!(m.contains("5.0 km allowed") && m.contains("--max-ground-distance-m"), "{m}");
        let e = check_ground_point(&f, "refill", Coord { x: f64::INFINITY, y: 0.0 }, 5_000.0).unwrap_err();
        assert!(e.to_string().starts_with("invalid option --refill"), "{e}");
    }
}
