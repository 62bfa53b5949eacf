//! Prescription files of every format `agri-cli plan --prescription` takes (GeoJSON, Shapefile,
//! ISOXML TASKDATA.XML, its folder or zip), read from a path or given as GeoJSON text, and
//! converted to the prescription GeoJSON by `agri_formats::rx`. `agriplan.read_prescription`
//! and `plan(prescription=PATH)` call [`_read_prescription`].

use crate::errors::to_py;
use agri_core::AgriError;
use agri_formats::rx::{import_prescription, RxOptions};
use agri_formats::Input;
use pyo3::prelude::*;
use std::path::{Path, PathBuf};

/// The prescription GeoJSON text of the file at `path` (TASKDATA.XML inside a folder), or of
/// the GeoJSON `text`; an error is an `InvalidOptionError` for `prescription` naming the file
/// and the zone.
pub fn read_prescription(path: Option<&Path>, text: Option<&str>, opts: &RxOptions) -> Result<String, AgriError> {
    let bad = |m: String| AgriError::option("prescription", m);
    let imported = match (path, text) {
        (Some(p), None) => {
            let file = if p.is_dir() {
                std::fs::read_dir(p)
                    .map_err(|e| bad(format!("{}: cannot read the folder: {e}", p.display())))?
                    .flatten()
                    .find(|e| e.file_name().to_string_lossy().eq_ignore_ascii_case("TASKDATA.XML"))
                    .map(|e| e.path())
                    .ok_or_else(|| bad(format!("{}: a folder without TASKDATA.XML", p.display())))?
            } else {
                p.to_path_buf()
            };
            let bytes = std::fs::read(&file).map_err(|e| bad(format!("cannot read {}: {e}", p.display())))?;
            let name = file.file_name().map(|n| n.to_string_lossy().to_string()).unwrap_or_default();
            let sibling = agri_formats::sibling_files(&file);
            import_prescription(&Input::with_siblings(&name, &bytes, &sibling), opts)
                .map_err(|e| bad(format!("{}: {e}", p.display())))?
        }
        (None, Some(t)) => import_prescription(&Input::new("prescription.geojson", t.as_bytes()), opts)
            .map_err(|e| bad(e.to_string()))?,
        _ => return Err(bad("give a path or GeoJSON text".into())),
    };
    Ok(imported.geojson)
}

/// `agriplan._agriplan._read_prescription(path=None, text=None, rate_attribute=None,
/// product_density_kg_l=None, product_ml_per_1000=None, task=None, partfield=None, local=False)`:
/// see [`read_prescription`].
#[pyfunction]
#[pyo3(signature = (path = None, text = None, rate_attribute = None, product_density_kg_l = None,
    product_ml_per_1000 = None, task = None, partfield = None, local = false))]
#[allow(clippy::too_many_arguments)]
pub fn _read_prescription(
    py: Python<'_>,
    path: Option<PathBuf>,
    text: Option<String>,
    rate_attribute: Option<String>,
    product_density_kg_l: Option<f64>,
    product_ml_per_1000: Option<f64>,
    task: Option<String>,
    partfield: Option<String>,
    local: bool,
) -> PyResult<String> {
    let opts = RxOptions { rate_attribute, product_density_kg_l, product_ml_per_1000, task, partfield, local };
    py.detach(move || read_prescription(path.as_deref(), text.as_deref(), &opts)).map_err(to_py)
}
