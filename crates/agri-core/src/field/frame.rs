//! The local frame: a tangent plane at an origin (the paper's NED frame), metres east and north.
//!
//! Geodetic input is mapped with the azimuthal equidistant projection at the origin, computed with
//! geo's geodesic (Karney) distance, bearing and destination on the WGS84 ellipsoid: distances and
//! bearings from the origin are exact, and the scale error stays below 1e-7 within a few km.

use geo::{Bearing, Coord, Destination, Distance, Geodesic, Point};

/// How input coordinates map to local metres.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LocalFrame {
    /// Input is WGS84 lon/lat; local metres are an azimuthal equidistant projection at `origin`.
    Geodetic {
        /// `[lon, lat]` of the origin, degrees.
        origin: [f64; 2],
    },
    /// Input already is local metres (`properties.crs = "local"`): used as they are.
    Local,
}

impl LocalFrame {
    /// Input coordinates (lon/lat or local metres) to local metres.
    pub fn to_local(&self, c: Coord<f64>) -> Coord<f64> {
        match *self {
            LocalFrame::Local => c,
            LocalFrame::Geodetic { origin } => {
                let o = Point::new(origin[0], origin[1]);
                let p = Point::new(c.x, c.y);
                let d = Geodesic.distance(o, p);
                if d == 0.0 {
                    return Coord { x: 0.0, y: 0.0 };
                }
                let az = Geodesic.bearing(o, p).to_radians();
                Coord { x: d * az.sin(), y: d * az.cos() }
            }
        }
    }

    /// Local metres back to the input's coordinates.
    pub fn to_input(&self, c: Coord<f64>) -> Coord<f64> {
        match *self {
            LocalFrame::Local => c,
            LocalFrame::Geodetic { origin } => {
                let o = Point::new(origin[0], origin[1]);
                let d = c.x.hypot(c.y);
                if d == 0.0 {
                    return Coord { x: origin[0], y: origin[1] };
                }
                let az = c.x.atan2(c.y).to_degrees();
                let p = Geodesic.destination(o, az, d);
                Coord { x: p.x(), y: p.y() }
            }
        }
    }

    /// True when the input is lon/lat.
    pub fn is_geodetic(&self) -> bool {
        matches!(self, LocalFrame::Geodetic { .. })
    }
}
