//! What the workspace's top-level tests (`tests/`), benchmarks (`benches/`) and examples share:
//! where the sample fields are (`fields/`) and how to list them. A crate of its own so that the
//! root `Cargo.toml` stays a virtual workspace.

use std::path::{Path, PathBuf};

/// The repository's root folder.
pub fn repo_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The folder of sample fields (`fields/`).
pub fn fields_dir() -> PathBuf {
    repo_root().join("fields")
}

/// Every sample field file (`fields/*.geojson`), sorted by name.
pub fn public_fields() -> Vec<PathBuf> {
    geojson_files(&fields_dir())
}

/// Every `*.geojson` file in `dir`, sorted by name (none when `dir` cannot be read).
pub fn geojson_files(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sample_fields_are_found() {
        let fields = public_fields();
        assert!(fields.len() >= 50, "{} sample fields in {}", fields.len(), fields_dir().display());
        assert!(fields.windows(2).all(|w| w[0] < w[1]));
        assert_eq!(stem(Path::new("fields/a_b.geojson")), "a_b");
    }

    /// tests/Cargo.toml lists its targets by hand (the package lives in `tests/`, where cargo
    /// would look for them in `tests/tests/`): every `tests/*.rs`, `benches/*.rs` and
    /// `examples/*.rs` file must be listed, or it would silently never run.
    #[test]
    fn every_workspace_test_bench_and_example_is_a_target() {
        let manifest = std::fs::read_to_string(repo_root().join("tests/Cargo.toml")).unwrap();
        for (dir, prefix) in [("tests", ""), ("benches", "../benches/"), ("examples", "../examples/")] {
            let mut n = 0;
            for e in std::fs::read_dir(repo_root().join(dir)).unwrap() {
                let p = e.unwrap().path();
                if p.extension().is_some_and(|x| x == "rs") {
                    let file = p.file_name().unwrap().to_string_lossy().into_owned();
                    let entry = format!("path = \"{prefix}{file}\"");
                    assert!(manifest.contains(&entry), "{dir}/{file} is not a target of tests/Cargo.toml ({entry})");
                    n += 1;
                }
            }
            assert!(n > 0, "no .rs file in {dir}/");
        }
    }
}
