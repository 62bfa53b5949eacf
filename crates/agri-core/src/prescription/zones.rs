//! The summary's volumes per zone: each zone's sprayable area, its rate and the volume planned
//! inside it, and a row for the area outside every zone.

use super::{OutsideZones, Prescription};
use crate::path::{Segment, SegmentKind};
use geo::{Area, BooleanOps, LineString, MultiLineString, MultiPolygon};

/// One row of the summary's volumes: a zone, or the area outside every zone.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ZoneSummary {
    /// The zone's name, or `outside` for the area outside every zone.
    pub name: String,
    /// The prescribed rate, litres per hectare (0: not sprayed).
    pub rate_l_ha: f64,
    /// The zone's part of the field's sprayable area, m² (obstacles and no-spray zones excluded).
    pub area_m2: f64,
    /// Σ area × rate over that area, litres: what the prescription asks for.
    pub prescribed_l: f64,
    /// Volume the plan sprays inside the zone, litres: each spray line's length inside it × the
    /// spray width × the line's rate.
    pub planned_l: f64,
}

/// Volume of a spray segment, litres: length × width × rate (`base` when it carries none).
pub fn segment_volume_l(s: &Segment, width_m: f64, base_l_ha: f64) -> f64 {
    if s.kind != SegmentKind::Spray {
        return 0.0;
    }
    crate::geom::polyline_length(&s.points) * width_m * s.rate_l_ha.unwrap_or(base_l_ha) / 1e4
}

/// The rows of [`ZoneSummary`]: the zones in order, then `outside` (unless it is skipped). The
/// areas are the zones' parts of `sprayable` (the field's sprayable area before the
/// prescription's own no-spray zones); the planned volume clips each spray line to the zone.
pub fn zone_rows(
    rx: &Prescription,
    outside: OutsideZones,
    base_l_ha: f64,
    sprayable: &MultiPolygon<f64>,
    segments: &[Segment],
    width_m: f64,
) -> Vec<ZoneSummary> {
    let sprays: Vec<&Segment> = segments.iter().filter(|s| s.kind == SegmentKind::Spray).collect();
    let planned_in = |area: &MultiPolygon<f64>| -> f64 {
        sprays
            .iter()
            .map(|s| {
                let mls = MultiLineString::new(vec![LineString::from(s.points.clone())]);
                let inside: f64 = area.clip(&mls, false).0.iter().map(|l| crate::geom::polyline_length(&l.0)).sum();
                inside * width_m * s.rate_l_ha.unwrap_or(base_l_ha) / 1e4
            })
            .sum::<f64>()
            // A float sum starts at -0.0: nothing sprayed reads 0, not -0.
            + 0.0
    };
    let mut rows = Vec::with_capacity(rx.zones.len() + 1);
    for z in &rx.zones {
        let area = sprayable.intersection(&z.area);
        let a = area.unsigned_area();
        rows.push(ZoneSummary {
            name: z.name.clone(),
            rate_l_ha: z.rate_l_ha,
            area_m2: a,
            prescribed_l: a * z.rate_l_ha / 1e4,
            planned_l: if z.rate_l_ha > 0.0 || a > 0.0 { planned_in(&area) } else { 0.0 },
        });
    }
    let all = crate::region::union_all(rx.zones.iter().flat_map(|z| z.area.0.iter().cloned()).collect());
    let rest = sprayable.difference(&all);
    let a = rest.unsigned_area();
    let rate = match outside {
        OutsideZones::Rate => base_l_ha,
        OutsideZones::Skip => 0.0,
    };
    rows.push(ZoneSummary {
        name: "outside".into(),
        rate_l_ha: rate,
        area_m2: a,
        prescribed_l: a * rate / 1e4,
        planned_l: planned_in(&rest),
    });
    rows
}
