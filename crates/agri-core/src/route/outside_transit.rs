//! Transits flown outside the free space, made to keep out of the obstacles: the transit between
//! two parts of a field (a MultiPolygon field: plots on either side of a road, say), which
//! necessarily leaves the field, and the first leg into a part from a home point or from the
//! part before, which goes straight to the part's nearest free point. Such a leg is flown
//! straight wherever that enters no obstacle of the field; where it would enter one (a pond at
//! the edge of a part, a hedge reaching across the gap, a home behind a pole), the transit takes
//! the shortest way round the obstacles instead, in the field's bounding box grown by
//! [`AROUND_M`]: inside the parts or across the gap, keeping the clearance from every obstacle.
//! The planner knows nothing of what lies outside the field but the obstacles given with it,
//! which this route avoids as the straight line did not.

use crate::field::{Field, ObstacleShape};
use crate::geom::{closest_on_segment, dist};
use crate::route::transit::FreeSpace;
use geo::{BoundingRect, Coord, Intersects, Line, MultiPolygon, Polygon, Rect};

/// How far beyond the field (and the two ends) the way round may go, m.
pub const AROUND_M: f64 = 100.0;

/// True when the straight segment a-b touches or enters an obstacle of `field` (its obstacles,
/// and the holes of its parts).
pub fn enters_obstacle(field: &Field, a: Coord<f64>, b: Coord<f64>) -> bool {
    let line = Line::new(a, b);
    let hits_polygon = |p: &Polygon<f64>| line.intersects(p);
    let obstacle = field.obstacles.iter().any(|o| match &o.shape {
        ObstacleShape::Circle { centre, radius } => dist(closest_on_segment(*centre, a, b), *centre) <= *radius,
        ObstacleShape::Polygon(p) => hits_polygon(&Polygon::new(p.exterior().clone(), vec![])),
    });
    obstacle
        || field.boundary.0.iter().flat_map(|p| p.interiors()).any(|r| hits_polygon(&Polygon::new(r.clone(), vec![])))
}

/// The shortest path from `a` to `z` round the obstacles of `field` grown by `clearance`, in the
/// field's bounding box (with `a` and `z`) grown by [`AROUND_M`]: inside the field or out of it.
/// `None` when there is none, or when it would still enter an obstacle.
pub fn around(field: &Field, width: f64, clearance: f64, a: Coord<f64>, z: Coord<f64>) -> Option<Vec<Coord<f64>>> {
    let r = crate::region::build(field, width, clearance).ok()?;
    let bbox = field.boundary.bounding_rect()?;
    let (lo, hi) = (bbox.min(), bbox.max());
    let lo = Coord { x: lo.x.min(a.x).min(z.x) - AROUND_M, y: lo.y.min(a.y).min(z.y) - AROUND_M };
    let hi = Coord { x: hi.x.max(a.x).max(z.x) + AROUND_M, y: hi.y.max(a.y).max(z.y) + AROUND_M };
    let space = FreeSpace::new(&MultiPolygon::new(vec![Rect::new(lo, hi).to_polygon()]), &r.keep_out).ok()?;
    space.shortest_path(a, z).filter(|p| p.windows(2).all(|w| !enters_obstacle(field, w[0], w[1])))
}

/// The transit from `last` (in one part of `field`) to `first` (in another), local metres:
/// `[last, first]` when that straight segment enters no obstacle of `field`, else the way
/// [`around`] the obstacles grown by `clearance`; still `[last, first]` when there is none (the
/// planner's checker then refuses the plan).
pub fn between_parts(
    field: &Field,
    width: f64,
    clearance: f64,
    last: Coord<f64>,
    first: Coord<f64>,
) -> Vec<Coord<f64>> {
    if !enters_obstacle(field, last, first) {
        return vec![last, first];
    }
    around(field, width, clearance, last, first).unwrap_or_else(|| vec![last, first])
}

/// A transit flown partly outside the free space (from a home point, or from the part flown
/// before, into a part: its first leg goes straight to the part's nearest free point), made to
/// keep out of the obstacles: `pts` as they are when no leg enters an obstacle of `field`, else
/// the way [`around`] them between its ends, else `pts` (the checker then refuses the plan).
pub fn keep_out_of_obstacles(field: &Field, width: f64, clearance: f64, pts: Vec<Coord<f64>>) -> Vec<Coord<f64>> {
    if !pts.windows(2).any(|w| enters_obstacle(field, w[0], w[1])) {
        return pts;
    }
    let (Some(&a), Some(&z)) = (pts.first(), pts.last()) else { return pts };
    around(field, width, clearance, a, z).unwrap_or(pts)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::field::{parse_field_geojson, ParseOptions};

    fn field(text: &str) -> Field {
        parse_field_geojson(text, &ParseOptions::default()).unwrap().field
    }

    /// Two plots 30 m apart; an obstacle from far below up to `top`, across the gap.
    fn two_plots(top: f64) -> Field {
        field(&format!(
            r#"{{"type":"FeatureCollection","properties":{{"crs":"local"}},"features":[
              {{"type":"Feature","properties":{{}},"geometry":{{"type":"MultiPolygon","coordinates":[
                [[[0,0],[100,0],[100,100],[0,100],[0,0]]],[[[130,0],[230,0],[230,100],[130,100],[130,0]]]]}}}},
              {{"type":"Feature","properties":{{"role":"obstacle"}},"geometry":{{"type":"Polygon","coordinates":[
                [[100,-1000],[160,-1000],[160,{top}],[100,{top}],[100,-1000]]]}}}}]}}"#
        ))
    }

    #[test]
    fn straight_when_clear_round_the_obstacle_when_not() {
        let f = two_plots(60.0);
        let p = |x, y| Coord { x, y };
        // Clear of the obstacle: straight.
        assert_eq!(between_parts(&f, 5.0, 1.0, p(50.0, 80.0), p(180.0, 80.0)), vec![p(50.0, 80.0), p(180.0, 80.0)]);
        // Through it: round its top end (y 60, plus the clearance), across the gap.
        let (last, first) = (p(50.0, 30.0), p(190.0, 30.0));
        assert!(enters_obstacle(&f, last, first));
        let route = between_parts(&f, 5.0, 1.0, last, first);
        assert_eq!((route[0], route[route.len() - 1]), (last, first));
        assert!(route.len() > 2, "{route:?}");
        assert!(route.windows(2).all(|w| !enters_obstacle(&f, w[0], w[1])), "{route:?}");
        assert!(route.iter().any(|c| c.y >= 61.0 - 1e-6), "{route:?}");
        // The shortest way: over the corners (100, 61) and (160, 61), give or take the margins.
        let len: f64 = route.windows(2).map(|w| dist(w[0], w[1])).sum();
        let best = dist(last, p(99.0, 61.0)) + dist(p(99.0, 61.0), p(161.0, 61.0)) + dist(p(161.0, 61.0), first);
        assert!(len < best + 1.0, "{len} m, about {best} m: {route:?}");
    }

    #[test]
    fn no_way_round_is_the_straight_line() {
        // The obstacle reaches past the box the way round may use.
        let f = two_plots(1000.0);
        let (last, first) = (Coord { x: 50.0, y: 30.0 }, Coord { x: 190.0, y: 30.0 });
        assert_eq!(between_parts(&f, 5.0, 1.0, last, first), vec![last, first]);
    }

    #[test]
    fn a_hole_of_a_part_counts_as_an_obstacle() {
        let f = field(
            r#"{"type":"Feature","properties":{"crs":"local"},"geometry":{"type":"Polygon","coordinates":[
              [[0,0],[100,0],[100,100],[0,100],[0,0]],[[40,40],[60,40],[60,60],[40,60],[40,40]]]}}"#,
        );
        assert!(enters_obstacle(&f, Coord { x: 10.0, y: 50.0 }, Coord { x: 90.0, y: 50.0 }));
        assert!(!enters_obstacle(&f, Coord { x: 10.0, y: 10.0 }, Coord { x: 90.0, y: 10.0 }));
    }
}
