//! The field model in local metres: boundary, obstacles and no-spray zones.

use geo::{Coord, MultiPolygon, Polygon};

/// The shape of an obstacle, in local metres.
#[derive(Debug, Clone, PartialEq)]
pub enum ObstacleShape {
    /// A polygon (a hole of the field, or an `obstacle` Polygon feature). Only its exterior ring
    /// counts; interior rings of an obstacle are ignored (the aircraft never enters it anyway).
    Polygon(Polygon<f64>),
    /// A pole or a single tree: a disc.
    Circle {
        /// Centre, local metres.
        centre: Coord<f64>,
        /// Radius in metres, > 0.
        radius: f64,
    },
}

/// A tall thing the aircraft must never enter (paper rule 4).
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// Its shape.
    pub shape: ObstacleShape,
    /// Where it came from in the input, for messages: e.g. `feature 3` or `feature 0 ring 2`.
    pub source: String,
}

/// A field to be sprayed, in local metres (x east, y north).
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    /// The field's parts: exterior rings only (holes are moved to `obstacles`). A MultiPolygon
    /// field is planned part by part.
    pub boundary: MultiPolygon<f64>,
    /// Obstacles: the field's interior rings and the `obstacle` features.
    pub obstacles: Vec<Obstacle>,
    /// No-spray zones: may be flown over, never sprayed (paper rule 1).
    pub no_spray: Vec<Polygon<f64>>,
}
