//! Field files of every format `agri-cli import` takes (ISOXML TASKDATA.XML, its folder or zip,
//! KML/KMZ, Shapefile, WKT), read from a path as `agri-cli plan` reads them: the format from the
//! content (agri-formats), the field chosen by `partfield` where the file holds several. The
//! Python package calls [`_field_file_text`] for a path and plans the GeoJSON text it gives.

use crate::errors::to_py;
use agri_core::AgriError;
use agri_formats::{detect_format, import_field, Format, ImportError, ImportOptions, Input};
use pyo3::prelude::*;
use std::path::{Path, PathBuf};

/// The file to read: the path itself, or TASKDATA.XML inside a folder.
fn main_file(p: &Path) -> Result<PathBuf, AgriError> {
    if !p.is_dir() {
        return Ok(p.to_path_buf());
    }
    let rd = std::fs::read_dir(p)
        .map_err(|e| AgriError::field(format!("cannot read the folder: {e}"), p.display().to_string()))?;
    rd.flatten()
        .find(|e| e.file_name().to_string_lossy().eq_ignore_ascii_case("TASKDATA.XML"))
        .map(|e| e.path())
        .ok_or_else(|| AgriError::field("a folder without TASKDATA.XML: give the field file", p.display().to_string()))
}

/// The field GeoJSON text of the file at `path`, or None when it is GeoJSON (or none of the
/// import formats: the core's GeoJSON parser then names what is wrong), which Python reads as
/// it is. An import error is an `InvalidFieldError` naming the file. `local`: the coordinates
/// of a WKT text or a shapefile without a CRS are metres.
pub fn field_file_text(path: &Path, partfield: Option<&str>, local: bool) -> Result<Option<String>, AgriError> {
    let file = main_file(path)?;
    let at = path.display().to_string();
    let bytes = std::fs::read(&file).map_err(|e| AgriError::field(format!("cannot read the file: {e}"), at.clone()))?;
    let name = file.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
    let sibling = agri_formats::sibling_files(&file);
    let input = Input::with_siblings(&name, &bytes, &sibling);
    match detect_format(&input) {
        Ok(Format::GeoJson) | Err(ImportError::UnknownFormat(_)) => {
            if let Some(p) = partfield {
                return Err(AgriError::field(
                    format!("partfield={p:?}: a GeoJSON field file holds one field (partfield chooses in ISOXML, KML or shapefiles)"),
                    at,
                ));
            }
            Ok(None)
        }
        _ => import(&input, partfield, local, &at).map(Some),
    }
}

/// The field GeoJSON text of `text`, the content of a field file given as a string (WKT, as
/// shapely's `.wkt` writes it, or KML or ISOXML), or None when it is none of those (GeoJSON, or
/// the name of a file). `at` names the text in errors (`field`, `obstacles[0]`).
pub fn field_text(text: &str, local: bool, at: &str) -> Result<Option<String>, AgriError> {
    let input = Input::new(at, text.as_bytes());
    match detect_format(&input) {
        Ok(Format::GeoJson) | Err(ImportError::UnknownFormat(_)) => Ok(None),
        _ => import(&input, None, local, at).map(Some),
    }
}

/// The GeoJSON text of the field imported from `input`; an error names `at`.
fn import(input: &Input, partfield: Option<&str>, local: bool, at: &str) -> Result<String, AgriError> {
    let opts = ImportOptions { partfield: partfield.map(str::to_string), local, ..Default::default() };
    let imported = import_field(input, &opts).map_err(|e| AgriError::field(e.to_string(), at))?;
    serde_json::to_string(&imported.geojson).map_err(|e| AgriError::Internal(format!("field GeoJSON: {e}")))
}

/// `agriplan._agriplan._field_file_text(path, partfield=None, local=False)`: see
/// [`field_file_text`].
#[pyfunction]
#[pyo3(signature = (path, partfield = None, local = false))]
pub fn _field_file_text(
    py: Python<'_>,
    path: PathBuf,
    partfield: Option<String>,
    local: bool,
) -> PyResult<Option<String>> {
    py.detach(move || field_file_text(&path, partfield.as_deref(), local)).map_err(to_py)
}

/// `agriplan._agriplan._field_text(text, local=False, at="field")`: see [`field_text`].
#[pyfunction]
#[pyo3(signature = (text, local = false, at = "field"))]
pub fn _field_text(py: Python<'_>, text: String, local: bool, at: &str) -> PyResult<Option<String>> {
    let at = at.to_string();
    py.detach(move || field_text(&text, local, &at)).map_err(to_py)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn raw(name: &str) -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fields/raw").join(name)
    }

    #[test]
    fn taskdata_is_imported_and_geojson_left_to_python() {
        let text = field_file_text(&raw("isoxml-py__v4_cnh_export__TASKDATA.XML"), None, false).unwrap().unwrap();
        let input = agri_core::field::parse_field_geojson(&text, &Default::default()).unwrap();
        assert!(input.field.boundary.0.len() >= 1);
        let geojson = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fields/fiboa_at_withhole_4p0ha.geojson");
        assert_eq!(field_file_text(&geojson, None, false).unwrap(), None);
        assert!(field_file_text(&geojson, Some("1"), false).is_err());
    }

    #[test]
    fn a_file_of_several_fields_is_refused_with_the_list() {
        match field_file_text(&raw("isoxml-js__test1__TASKDATA.XML"), None, false) {
            Err(AgriError::InvalidField { problem, .. }) => assert!(problem.contains("--partfield"), "{problem}"),
            other => panic!("expected InvalidField, got {other:?}"),
        }
        assert!(field_file_text(&raw("isoxml-js__test1__TASKDATA.XML"), Some("Test Field 1"), false)
            .unwrap()
            .is_some());
    }

    #[test]
    fn wkt_text_is_imported_and_other_text_left_to_python() {
        let text = field_text("POLYGON ((5 50, 5.001 50, 5.001 50.001, 5 50))", false, "field").unwrap().unwrap();
        assert!(agri_core::field::parse_field_geojson(&text, &Default::default()).is_ok());
        let local = field_text("POLYGON ((0 0, 100 0, 100 80, 0 0))", true, "field").unwrap().unwrap();
        assert!(local.contains("local"), "{local}");
        assert_eq!(field_text("fields/some.geojson", false, "field").unwrap(), None);
        assert_eq!(field_text("{\"type\": \"Polygon\"}", false, "field").unwrap(), None);
        assert!(matches!(field_text("POLYGON ((0 0, 1 1", false, "field"), Err(AgriError::InvalidField { .. })));
    }
}
