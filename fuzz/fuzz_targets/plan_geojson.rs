//! Fuzz target `plan_geojson`: see `agri_fuzz::plan_geojson` for what it feeds and asserts.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| agri_fuzz::plan_geojson(data));
