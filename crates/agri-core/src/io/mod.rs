//! Plan files: writing a plan as GeoJSON, and reading any plan that follows the output contract.

pub mod plan_geojson;
pub mod plan_in;
