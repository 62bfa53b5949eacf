//! Fuzz target `field_geojson`: see `agri_fuzz::field_geojson` for what it feeds and asserts.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| agri_fuzz::field_geojson(data));
