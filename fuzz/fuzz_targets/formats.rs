//! Fuzz target `formats`: see `agri_fuzz::formats` for what it feeds and asserts.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| agri_fuzz::formats(data));
