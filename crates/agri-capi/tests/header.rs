//! The checked-in header `include/agri.h` is the one cbindgen generates from the crate now (with
//! `cbindgen.toml`): the test fails when a signature or a doc comment changed and the header was
//! not regenerated. Regenerate it with `AGRI_WRITE_HEADER=1 cargo test -p agri-capi --test header`.

use std::path::Path;

#[test]
fn the_checked_in_header_is_what_cbindgen_generates() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let bindings = cbindgen::generate(dir).expect("cbindgen could not read the crate");
    let mut fresh = Vec::new();
    bindings.write(&mut fresh);
    let fresh = String::from_utf8(fresh).unwrap();
    let path = dir.join("include/agri.h");
    if std::env::var_os("AGRI_WRITE_HEADER").is_some() {
        std::fs::write(&path, &fresh).unwrap();
    }
    let checked_in = std::fs::read_to_string(&path).unwrap_or_default();
    for f in ["agri_plan", "agri_plan_ex", "agri_export", "agri_check", "agri_free", "agri_free_files", "agri_version"]
    {
        assert!(fresh.contains(&format!("{f}(")), "cbindgen left out {f}:\n{fresh}");
    }
    assert!(fresh.contains("typedef volatile int agri_cancel_t;"), "{fresh}");
    assert!(
        checked_in == fresh,
        "{} is stale: regenerate it with AGRI_WRITE_HEADER=1 cargo test -p agri-capi --test header",
        path.display()
    );
}
