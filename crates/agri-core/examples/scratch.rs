use agri_core::field::{Field, LocalFrame, Obstacle, ObstacleShape};
use agri_core::plan::{plan_path, PlanConfig};
use geo::{Coord, LineString, MultiPolygon, Polygon};
fn ring(p: &[(f64, f64)]) -> LineString<f64> {
    LineString::from(p.iter().map(|&(x, y)| Coord { x, y }).collect::<Vec<_>>())
}
fn main() {
    let outer = ring(&[(0.0, 0.0), (120.0, 10.0), (140.0, 90.0), (60.0, 70.0), (20.0, 100.0), (0.0, 0.0)]);
    let hole = ring(&[(50.0, 30.0), (70.0, 30.0), (70.0, 45.0), (50.0, 45.0), (50.0, 30.0)]);
    let field = Field {
        boundary: MultiPolygon::new(vec![Polygon::new(outer.clone(), vec![])]),
        obstacles: vec![
            Obstacle { shape: ObstacleShape::Polygon(Polygon::new(hole.clone(), vec![])), source: "hole".into() },
            Obstacle {
                shape: ObstacleShape::Circle { centre: Coord { x: 100.0, y: 40.0 }, radius: 1.0 },
                source: "pole".into(),
            },
        ],
        no_spray: vec![],
    };
    let p = plan_path(&field, &PlanConfig::new(5.0)).unwrap();
    let doc = agri_core::io::plan_geojson::plan_to_geojson(&p, &LocalFrame::Local);
    std::fs::write("/tmp/scratch/plan.geojson", serde_json::to_string(&doc).unwrap()).unwrap();
    let fj = serde_json::json!({"type":"FeatureCollection","properties":{"crs":"local"},"features":[
        {"type":"Feature","properties":{},"geometry":{"type":"Polygon","coordinates":[
            outer.0.iter().map(|c| [c.x,c.y]).collect::<Vec<_>>(), hole.0.iter().map(|c| [c.x,c.y]).collect::<Vec<_>>()]}},
        {"type":"Feature","properties":{"role":"obstacle","radius_m":1.0},"geometry":{"type":"Point","coordinates":[100.0,40.0]}}]});
    std::fs::write("/tmp/scratch/field.geojson", serde_json::to_string(&fj).unwrap()).unwrap();
    eprintln!(
        "segments {} cells {} angle {:?} ms {:.3}",
        p.segments.len(),
        p.cells.len(),
        p.angles_deg,
        p.summary.plan_ms
    );
}
