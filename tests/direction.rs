//! The chosen driving direction is no worse, by its cost, than any of 360 sampled directions,
//! for both costs (estimated time, the default, and the paper's eq. 21), on real fields.

use agri_core::field::{parse_field_geojson, ParseOptions};
use agri_core::stages::headland::headland;
use agri_core::stages::region::build;
use agri_core::stages::swath::direction::{costs, DirectionCost};
use agri_core::{plan_path, PlanConfig};
use agri_testkit::{fields_dir, public_fields, stem};

fn check_field(file: &std::path::Path, cost: DirectionCost) {
    let text = std::fs::read_to_string(file).unwrap();
    let field = parse_field_geojson(&text, &ParseOptions::default()).unwrap().field;
    if field.boundary.0.len() != 1 {
        return; // one driving direction per part; the sample fields have one part
    }
    let cfg = PlanConfig::new(5.0).with_direction_cost(cost);
    let p = plan_path(&field, &cfg).unwrap();
    let chosen = p.angles_deg[0];
    let regions = build(&field, cfg.width_m, cfg.clearance_m).unwrap();
    let (_, swath_region) = headland(&regions.sweepable, cfg.width_m, cfg.headland);
    let turn_s = agri_core::stages::path::timing::row_turn_s(cfg.width_m, cfg.speed_mps, cfg.accel_mps2);
    let samples: Vec<f64> = (0..360).map(|d| d as f64).collect();
    let sampled = costs(&swath_region, &samples, cost, cfg.width_m, turn_s, 0.0);
    let mine = costs(&swath_region, &[chosen], cost, cfg.width_m, turn_s, 0.0)[0];
    let best = sampled.iter().copied().fold(f64::INFINITY, f64::min);
    assert!(
        mine <= best * (1.0 + 1e-9) + 1e-9,
        "{}: chosen {chosen:.3} deg costs {mine}, a sampled direction costs {best}",
        stem(file)
    );
}

#[test]
fn time_cost_direction_is_optimal_on_every_public_field() {
    for f in public_fields() {
        check_field(&f, DirectionCost::Time);
    }
}

#[test]
fn eq21_direction_is_optimal_on_sample_fields() {
    // Eq. (21) decomposes the field at every candidate: a handful of varied fields keeps it quick.
    for name in [
        "fiboa_cz_mostconcave_3p1ha.geojson",
        "fiboa_at_withhole_4p0ha.geojson",
        "isoxml_net_kiel_pfd18_de.geojson",
        "f2c_test_2_cell_field1_us.geojson",
        "isoxml_net_plugfest_25ha_3holes_br.geojson",
    ] {
        check_field(&fields_dir().join(name), DirectionCost::Eq21);
    }
}
