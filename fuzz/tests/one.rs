//! Runs one input through one harness: `AGRI_FUZZ_ONE=TARGET:FILE cargo test --test one`.
#[test]
fn one() {
    let Ok(spec) = std::env::var("AGRI_FUZZ_ONE") else { return };
    let (t, f) = spec.split_once(':').expect("TARGET:FILE");
    let data = std::fs::read(f).expect("the input");
    match t {
        "field_geojson" => agri_fuzz::field_geojson(&data),
        "plan_geojson" => agri_fuzz::plan_geojson(&data),
        "formats" => agri_fuzz::formats(&data),
        "plan_field" => agri_fuzz::plan_field(&data),
        other => panic!("no target {other}"),
    }
}
