//! The field: its model in local metres, the local frame, GeoJSON input and validation.

pub mod frame;
pub mod geojson_in;
pub(crate) mod json_scan;
pub mod model;
pub mod reach;
mod sweep;
pub mod validate;

pub use frame::LocalFrame;
pub use geojson_in::{parse_field_geojson, FieldInput, ParseOptions};
pub use model::{Field, Obstacle, ObstacleShape, Sensitive, SensitiveShape};
pub use validate::validate_field;
