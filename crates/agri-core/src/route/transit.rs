//! Shortest transits inside the field that keep clear of obstacles. (Temporary straight-line
//! stand-in; replaced by the real free-space search.)
use crate::error::Result;
use geo::{Coord, MultiPolygon};

/// The free space of a field.
#[derive(Debug, Clone)]
pub struct FreeSpace {}

impl FreeSpace {
    /// Builds the free space.
    pub fn new(_outer: &MultiPolygon<f64>, _keep_out: &MultiPolygon<f64>) -> Result<FreeSpace> {
        Ok(FreeSpace {})
    }
    /// True if a-b is free.
    pub fn segment_is_free(&self, _a: Coord<f64>, _b: Coord<f64>) -> bool {
        true
    }
    /// Shortest path.
    pub fn shortest_path(&self, a: Coord<f64>, b: Coord<f64>) -> Option<Vec<Coord<f64>>> {
        Some(vec![a, b])
    }
}
