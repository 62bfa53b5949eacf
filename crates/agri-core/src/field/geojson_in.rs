//! Field input: GeoJSON (RFC 7946).
use crate::error::Result;
use crate::field::{Field, LocalFrame};

/// Options for reading a field.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ParseOptions {
    /// Origin `[lon, lat]` of the local frame; overrides `properties.origin`.
    pub origin: Option<[f64; 2]>,
}

/// A field read from a file: the model in local metres and the frame to go back.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldInput {
    /// The field, local metres.
    pub field: Field,
    /// How input coordinates map to local metres.
    pub frame: LocalFrame,
}

/// Reads a field from GeoJSON text.
pub fn parse_field_geojson(_text: &str, _opts: &ParseOptions) -> Result<FieldInput> {
    Err(crate::error::AgriError::Internal("not implemented".into()))
}
