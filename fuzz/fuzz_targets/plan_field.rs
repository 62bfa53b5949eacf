//! Fuzz target `plan_field`: see `agri_fuzz::plan_field` for what it feeds and asserts.
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| agri_fuzz::plan_field(data));
