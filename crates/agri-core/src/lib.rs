//! # agri-core: coverage path planning for agricultural spraying drones
//!
//! Give [`plan()`] a [`Field`] (a polygon in local metres, with obstacles and no-spray zones)
//! and a [`PlanConfig`] (spray width, speeds, turn radius, clearance, aircraft, tank and
//! battery); it returns a [`Plan`]: the path in flight order as [`Segment`]s (spray, turn,
//! transit), timed [`Waypoint`]s, the cells, and a [`Summary`] whose coverage figures come from
//! the independent checker ([`check()`]). The planner follows Moon & Shim (KAIST), "Study on
//! Path Planning Algorithms for Unmanned Agricultural Helicopters in Complex Environment".
//!
//! - Input: [`field::parse_field_geojson`] reads GeoJSON (WGS84 or local metres) into a
//!   [`field::FieldInput`]: the field in local metres and the [`field::LocalFrame`] that maps
//!   back. A `Field` built in code gets the same checks as a parsed one.
//! - Output: [`io::plan_geojson::plan_to_geojson`] writes the plan; [`mission`] turns it into
//!   missions for ArduPilot and PX4 (QGroundControl `.plan`, `QGC WPL 110`, KML, CSV).
//! - Errors: every function returns [`Result`]; [`AgriError::kind`] says what to do about one
//!   ([`ErrorKind`]: bad field, bad option, a size limit, a field that cannot be planned, a bug).
//! - No file I/O and no panic on any input: the library is meant to be embedded.
//! - Stopping early: [`PlanConfig::time_budget_s`], and [`plan_with()`] with a [`Control`] (a
//!   [`Cancel`] flag set from another thread, a progress callback) ([`control`]).
//! - [`stages`]: the pipeline's stages one by one, for benchmarks and research (not a stable
//!   interface).
//!
//! ```
//! use agri_core::field::{parse_field_geojson, ParseOptions};
//! use agri_core::{plan, PlanConfig, SegmentKind};
//! let text = r#"{"type":"Feature","properties":{"crs":"local"},"geometry":{"type":"Polygon",
//!   "coordinates":[[[0,0],[100,0],[100,60],[0,60],[0,0]]]}}"#;
//! let input = parse_field_geojson(text, &ParseOptions::default()).unwrap();
//! let cfg = PlanConfig::new(5.0).with_vehicles(2);
//! let p = plan(&input.field, &cfg).unwrap();
//! assert!(p.summary.coverage_pct > 99.0);
//! assert!(p.summary.outside_spray_pct < 0.01);
//! assert!(p.segments.iter().any(|s| s.kind == SegmentKind::Spray && s.vehicle == 1));
//! // A bad option is an error naming it, never a panic.
//! let mut bad = PlanConfig::default();
//! bad.width_m = f64::NAN;
//! let e = plan(&input.field, &bad).unwrap_err();
//! assert_eq!(e.kind(), agri_core::ErrorKind::InvalidOption);
//! assert!(e.to_string().contains("--width"));
//! ```

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod aircraft;
pub mod check;
pub mod config;
pub mod control;
pub mod downwind;
pub mod error;
pub mod field;
pub mod io;
pub mod mission;
pub mod prescription;
pub mod wind;

mod decomp;
mod geom;
mod headland;
mod limits;
mod path;
mod plan;
mod region;
mod route;
pub mod sensitive;
mod single;
mod summary;
mod swath;

pub use check::{check, CheckOptions, CheckReport};
pub use config::{Algorithm, DirectionCost, Homes, PlanConfig, Refill, RouteEffort, SizeLimits};
pub use control::{Cancel, Control};
pub use error::{AgriError, ErrorKind, Result};
pub use field::{Field, Obstacle, ObstacleShape, Sensitive, SensitiveShape};
pub use path::{
    BufferSummary, Plan, Segment, SegmentKind, SortieSummary, Summary, VehicleSummary, Waypoint, WindSummary,
};
pub use plan::{plan, plan_path, plan_with};

/// The pipeline's stages one by one: regions, headland loops, decomposition, swaths and the
/// direction search, routing, the path builder and time model, the fleet and sortie cuts, and
/// the limits. For benchmarks, tests and research on one stage; [`plan()`] runs them in order
/// (see `plan.rs`). Not a stable interface: an embedder plans with [`plan()`].
pub mod stages {
    /// The exact cell decomposition at the paper's dividing points.
    pub mod decomp {
        pub use crate::decomp::*;
    }
    /// Geometry helpers: distances, rings, the sweep frame.
    pub mod geom {
        pub use crate::geom::*;
    }
    /// Headland loops around the rim.
    pub mod headland {
        pub use crate::headland::*;
    }
    /// Size limits on input and output.
    pub mod limits {
        pub use crate::limits::*;
    }
    /// The path: segments, the builder, turns and the time model.
    pub mod path {
        pub use crate::path::*;
    }
    /// Regions: sprayable, sweepable, keep-out; type A and type B obstacles.
    pub mod region {
        pub use crate::region::*;
    }
    /// Routing: cell order, transits, the fleet split, the sortie cut.
    pub mod route {
        pub use crate::route::*;
    }
    /// The single aircraft's path of a field part, stage by stage.
    pub mod single {
        pub use crate::single::*;
    }
    /// The plan's summary from the checker.
    pub mod summary {
        pub use crate::summary::*;
    }
    /// Swath rows, the grid planner and the direction search.
    pub mod swath {
        pub use crate::swath::*;
    }
}
