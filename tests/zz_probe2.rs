use agri::{public_fields, stem};
use agri_core::field::{parse_field_geojson, ParseOptions};
use agri_core::plan::{plan, PlanConfig};

#[test]
#[ignore]
fn probe() {
    let name = std::env::var("FIELD").unwrap_or("cnh_blt".into());
    let k: u32 = std::env::var("K").ok().and_then(|s| s.parse().ok()).unwrap_or(3);
    for f in public_fields().into_iter().filter(|f| stem(f).contains(&name)) {
        let text = std::fs::read_to_string(&f).unwrap();
        let input = parse_field_geojson(&text, &ParseOptions::default()).unwrap();
        let home = input.field.boundary.0[0].exterior().0[0];
        let mut c1 = PlanConfig::new(5.0); c1.home = Some(home);
        let one = plan(&input.field, &c1).unwrap();
        let mut cfg = PlanConfig::new(5.0).with_vehicles(k); cfg.home = Some(home);
        let p = plan(&input.field, &cfg).unwrap();
        let s = &p.summary;
        println!("{} one {:.0} s; K={k}: makespan {:.0} lb {:.0} ratio {:.3}", stem(&f), one.summary.est_time_s, s.makespan_s.unwrap(), s.makespan_lower_bound_s.unwrap(), s.makespan_ratio.unwrap());
        for v in 0..k {
            let tr: f64 = p.segments.iter().filter(|x| x.vehicle == v && x.kind == agri_core::path::SegmentKind::Transit).map(|x| agri_core::geom::polyline_length(&x.points)).sum();
            let first = p.waypoints.iter().find(|w| w.vehicle == v).map(|w| w.t_s).unwrap_or(0.0);
            println!("  v{v}: start {first:.1} mission {:.0} transit {tr:.0} m", s.vehicles.as_ref().unwrap()[v as usize].mission_time_s);
        }
    }
}
