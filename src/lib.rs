//! Support for the workspace's top-level tests and benchmarks: where the sample fields are and
//! how to read them.

use std::path::{Path, PathBuf};

/// The folder of sample fields (`fields/`).
pub fn fields_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("fields")
}

/// Every sample field file (`fields/*.geojson`), sorted by name.
pub fn public_fields() -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(fields_dir())
        .map(|rd| {
            rd.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "geojson"))
                .collect()
        })
        .unwrap_or_default();
    v.sort();
    v
}

/// The file stem of a path, for tables.
pub fn stem(p: &Path) -> String {
    p.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default()
}
