//! The sweep frame: local metres rotated so that the driving direction is +x.
//!
//! Swaths are horizontal lines `y = const` in this frame and the sweep advances in +y.

use geo::{Coord, MapCoords, MultiPolygon, Polygon};

/// A rotation between local metres (x east, y north) and the sweep frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SweepFrame {
    cos: f64,
    sin: f64,
    /// The driving direction as a compass bearing, degrees clockwise from north, in [0, 180).
    pub bearing_deg: f64,
}

impl SweepFrame {
    /// The frame whose +x is the compass bearing `bearing_deg` (degrees clockwise from north).
    pub fn from_bearing(bearing_deg: f64) -> Self {
        let b = bearing_deg.rem_euclid(180.0);
        // Math angle of the direction from +x (east), counter-clockwise.
        let gamma = (90.0 - b).to_radians();
        SweepFrame { cos: gamma.cos(), sin: gamma.sin(), bearing_deg: b }
    }

    /// Local metres → sweep frame.
    pub fn to_sweep(&self, c: Coord<f64>) -> Coord<f64> {
        Coord { x: c.x * self.cos + c.y * self.sin, y: -c.x * self.sin + c.y * self.cos }
    }

    /// Sweep frame → local metres.
    pub fn from_sweep(&self, c: Coord<f64>) -> Coord<f64> {
        Coord { x: c.x * self.cos - c.y * self.sin, y: c.x * self.sin + c.y * self.cos }
    }

    /// A multipolygon in local metres mapped into the sweep frame.
    pub fn mp_to_sweep(&self, mp: &MultiPolygon<f64>) -> MultiPolygon<f64> {
        mp.map_coords(|c| self.to_sweep(c))
    }

    /// A polygon in the sweep frame mapped back to local metres.
    pub fn poly_from_sweep(&self, p: &Polygon<f64>) -> Polygon<f64> {
        p.map_coords(|c| self.from_sweep(c))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trip_and_direction() {
        let f = SweepFrame::from_bearing(30.0);
        let c = Coord { x: 3.0, y: -7.0 };
        let back = f.from_sweep(f.to_sweep(c));
        assert!((back.x - c.x).abs() < 1e-12 && (back.y - c.y).abs() < 1e-12);
        // Bearing 90 (east) is the identity.
        let e = SweepFrame::from_bearing(90.0);
        let p = e.to_sweep(Coord { x: 1.0, y: 2.0 });
        assert!((p.x - 1.0).abs() < 1e-12 && (p.y - 2.0).abs() < 1e-12);
        // Bearing 0 (north): a step north is +x in the sweep frame.
        let n = SweepFrame::from_bearing(0.0);
        let q = n.to_sweep(Coord { x: 0.0, y: 1.0 });
        assert!((q.x - 1.0).abs() < 1e-12 && q.y.abs() < 1e-12);
    }
}
