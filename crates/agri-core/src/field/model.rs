//! The field model in local metres: boundary, obstacles, no-spray zones and sensitive areas.

use geo::{Coord, LineString, MultiPolygon, Polygon};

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
    /// Sensitive areas (water, homes, an organic neighbour), inside or outside the field: the
    /// planner keeps spray off them by a buffer, wider upwind by the drift ([`crate::sensitive`]).
    pub sensitive: Vec<Sensitive>,
}

/// The shape of a sensitive area, local metres.
#[derive(Debug, Clone, PartialEq)]
pub enum SensitiveShape {
    /// An area (a pond, a house, a neighbour's field): its exterior ring counts.
    Polygon(Polygon<f64>),
    /// A line (a stream, a hedge): at least two distinct points.
    Line(LineString<f64>),
}

/// An area spray must not reach: nothing is sprayed within `buffer_m` of it, nor upwind of it
/// within the drift distance beyond that ([`crate::sensitive`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Sensitive {
    /// Its shape.
    pub shape: SensitiveShape,
    /// Its own buffer, m (`properties.buffer_m`); `None`: the plan's `--buffer-m`.
    pub buffer_m: Option<f64>,
    /// Where it came from in the input, for messages: e.g. `feature 3 (sensitive)`.
    pub source: String,
}

impl Sensitive {
    /// Its number of vertices (the exterior ring's, or the line's).
    pub fn vertex_count(&self) -> usize {
        match &self.shape {
            SensitiveShape::Polygon(p) => p.exterior().0.len(),
            SensitiveShape::Line(l) => l.0.len(),
        }
    }
}
