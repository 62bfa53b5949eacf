use agri::{public_fields, stem};
use agri_core::field::{parse_field_geojson, ParseOptions};
use agri_core::plan::{plan, plan_path, PlanConfig};
use std::time::Instant;

#[test]
#[ignore]
fn probe() {
    let (mut a, mut b, mut c, mut d) = (0.0, 0.0, 0.0, 0.0);
    for f in public_fields().into_iter().filter(|f| ["novosibirsk","ec_lv","nafta_117","bg_maxholes","br_largest","bg_largest"].iter().any(|n| stem(f).contains(n))) {
        let text = std::fs::read_to_string(&f).unwrap();
        let input = parse_field_geojson(&text, &ParseOptions::default()).unwrap();
        let t = Instant::now();
        let _ = plan_path(&input.field, &PlanConfig::new(5.0)).unwrap();
        let t1 = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let _ = plan(&input.field, &PlanConfig::new(5.0)).unwrap();
        let t2 = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let _ = plan_path(&input.field, &PlanConfig::new(5.0).with_vehicles(4)).unwrap();
        let t3 = t.elapsed().as_secs_f64();
        let t = Instant::now();
        let _ = plan(&input.field, &PlanConfig::new(5.0).with_vehicles(4)).unwrap();
        let t4 = t.elapsed().as_secs_f64();
        a += t1; b += t2; c += t3; d += t4;
        println!("{:40} single path {:.3} plan {:.3} | K4 path {:.3} plan {:.3}", stem(&f), t1, t2, t3, t4);
    }
    println!("TOTAL single path {a:.2} plan {b:.2} | K4 path {c:.2} plan {d:.2}");
}
