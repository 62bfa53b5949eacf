use agri::{public_fields, stem};
use agri_core::check::{check, CheckOptions};
use agri_core::field::{parse_field_geojson, ParseOptions};
use agri_core::path::SegmentKind;
use agri_core::plan::{plan, PlanConfig};
use agri_core::summary::path_lines;
use geo::BoundingRect;

#[test]
#[ignore]
fn probe() {
    let name = std::env::var("FIELD").unwrap_or("at_near".into());
    let k: u32 = std::env::var("K").ok().and_then(|s| s.parse().ok()).unwrap_or(3);
    for f in public_fields().into_iter().filter(|f| stem(f).contains(&name)) {
        let text = std::fs::read_to_string(&f).unwrap();
        let input = parse_field_geojson(&text, &ParseOptions::default()).unwrap();
        let mut cfg = PlanConfig::new(5.0).with_vehicles(k); if std::env::var("HOME1").is_ok() { cfg.home = Some(input.field.boundary.0[0].exterior().0[0]); }
        let p = plan(&input.field, &cfg).unwrap();
        let fr = agri_core::geom::SweepFrame::from_bearing(p.angles_deg[0]);
        let lines: Vec<_> = path_lines(&p).into_iter().filter(|l| l.kind == SegmentKind::Spray).collect();
        println!("{} K={k} sprayable {:.0} m2", stem(&f), p.summary.sprayable_area_m2);
        for (i, a) in lines.iter().enumerate() {
            for b in lines.iter().skip(i + 1) {
                if a.vehicle == b.vehicle { continue; }
                let (ra, rb) = (a.line.bounding_rect().unwrap(), b.line.bounding_rect().unwrap());
                if ra.max().x + 6.0 < rb.min().x || rb.max().x + 6.0 < ra.min().x || ra.max().y + 6.0 < rb.min().y || rb.max().y + 6.0 < ra.min().y { continue; }
                let mut x = a.clone(); x.vehicle = 0; let mut y = b.clone(); y.vehicle = 1;
                let r = check(&input.field, &[x, y], &CheckOptions::DEFAULT).unwrap();
                let o = r.inter_vehicle_overlap_pct.unwrap_or(0.0) * r.sprayable_area_m2 / 100.0;
                if o > 0.05 {
                    let d = |l: &agri_core::check::PathLine| { let pts: Vec<_> = l.line.0.iter().map(|&c| fr.to_sweep(c)).collect(); format!("v{} n={} first ({:.1},{:.1}) last ({:.1},{:.1})", l.vehicle, pts.len(), pts[0].x, pts[0].y, pts[pts.len()-1].x, pts[pts.len()-1].y) };
                    println!("  overlap {o:.2} m2: {} | {}", d(a), d(b));
                }
            }
        }
    }
}
