//! # agri-core: coverage path planning for agricultural spraying drones
//!
//! The pipeline follows Moon & Shim (KAIST), "Study on Path Planning Algorithms for Unmanned
//! Agricultural Helicopters in Complex Environment":
//!
//! field (WGS84) → local frame (metres) → validate → regions (sprayable, sweepable, keep-out;
//! type A / type B obstacles) → headland loops → driving direction → exact cell decomposition at
//! dividing points → swath rows → sweepable cells → order → path with turns and transits →
//! waypoints and times → summary from the independent checker.
//!
//! Main types: [`field::Field`] (the field in local metres), [`plan::PlanConfig`] and
//! [`plan::plan`], [`path::Plan`], [`check::check`].
//!
//! ```
//! use agri_core::field::{parse_field_geojson, ParseOptions};
//! use agri_core::plan::{plan, PlanConfig};
//! let text = r#"{"type":"Feature","properties":{"crs":"local"},"geometry":{"type":"Polygon",
//!   "coordinates":[[[0,0],[100,0],[100,60],[0,60],[0,0]]]}}"#;
//! let input = parse_field_geojson(text, &ParseOptions::default()).unwrap();
//! let p = plan(&input.field, &PlanConfig::new(5.0)).unwrap();
//! assert!(p.summary.coverage_pct > 99.0);
//! assert!(p.summary.outside_spray_pct < 0.01);
//! ```

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod check;
pub mod decomp;
pub mod error;
pub mod field;
pub mod geom;
pub mod headland;
pub mod io;
pub mod limits;
pub mod mission;
pub mod path;
pub mod pipeline;
pub mod plan;
pub mod region;
pub mod route;
pub mod summary;
pub mod swath;

pub use error::{AgriError, Result};
pub use plan::{plan, PlanConfig};
