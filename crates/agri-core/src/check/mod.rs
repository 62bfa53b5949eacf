//! The independent plan checker: rebuilds the sprayed area from the spray lines with polygon
//! boolean operations and measures coverage, overlap, spray outside, obstacle distance and
//! containment. Works on any plan that follows the output contract, not only ours.

use crate::error::Result;
use crate::field::Field;
use crate::path::SegmentKind;
use geo::LineString;

/// One line of a plan to check, local metres.
#[derive(Debug, Clone, PartialEq)]
pub struct PathLine {
    /// Spray, turn or transit.
    pub kind: SegmentKind,
    /// Aircraft (0-based).
    pub vehicle: u32,
    /// The line.
    pub line: LineString<f64>,
    /// Spray width of this line, if it says (spray lines).
    pub width_m: Option<f64>,
}

/// Options of the checker.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct CheckOptions {
    /// Spray width to assume when a spray line carries none. Default: none (then every spray line
    /// must carry its width).
    pub width_m: Option<f64>,
    /// Clearance the path must keep from obstacles, m. Default 0.
    pub clearance_m: f64,
    /// A path counts as crossing an obstacle only where it enters it deeper than this, m: absorbs
    /// projection round-off between two programs. Default 0.05.
    pub tol_obstacle_m: f64,
    /// A path counts as leaving the field only beyond this, m. Default 0.01.
    pub tol_boundary_m: f64,
}

impl CheckOptions {
    /// The defaults.
    pub const DEFAULT: CheckOptions =
        CheckOptions { width_m: None, clearance_m: 0.0, tol_obstacle_m: 0.05, tol_boundary_m: 0.01 };
}

impl Default for CheckOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// What the checker measured.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize)]
pub struct CheckReport {
    /// Field outer area minus obstacles and no-spray zones, m².
    pub sprayable_area_m2: f64,
    /// Sprayed ∩ sprayable over sprayable, %.
    pub coverage_pct: f64,
    /// (Σ strip areas − area of their union) over sprayable, %.
    pub overlap_pct: f64,
    /// Sprayed outside the sprayable area over sprayable, %.
    pub outside_spray_pct: f64,
    /// Lengths by kind, m.
    pub spray_length_m: f64,
    /// Turn length, m.
    pub turn_length_m: f64,
    /// Transit length, m.
    pub transit_length_m: f64,
    /// Total, m.
    pub path_length_m: f64,
    /// Number of spray lines.
    pub n_spray_lines: usize,
    /// Number of turn lines.
    pub n_turns: usize,
    /// Smallest distance from any path line to any obstacle, m (None without obstacles).
    pub min_obstacle_distance_m: Option<f64>,
    /// Number of path lines that enter an obstacle (inflated by the clearance) deeper than the
    /// tolerance.
    pub obstacle_crossings: usize,
    /// Length of path outside the field's outer boundary (beyond the tolerance), m.
    pub outside_field_path_m: f64,
    /// Number of vehicles seen.
    pub vehicles: usize,
    /// Pairwise overlap of different vehicles' sprayed areas over sprayable, %.
    pub inter_vehicle_overlap_pct: Option<f64>,
    /// Errors found: one line each (obstacle crossed, path outside the field, ...). Empty = OK.
    pub errors: Vec<String>,
}

/// Checks `lines` against `field`.
pub fn check(_field: &Field, _lines: &[PathLine], _opts: &CheckOptions) -> Result<CheckReport> {
    Err(crate::error::AgriError::Internal("checker not implemented yet".into()))
}
