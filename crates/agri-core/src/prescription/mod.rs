//! Variable-rate spraying from a prescription map: zones of the field, each with its own rate
//! (litres per hectare). A [`Prescription`] is read from GeoJSON polygons with a `rate_l_ha`
//! property ([`parse_prescription_geojson`]) into the field's local metres, and checked on
//! construction ([`Prescription::new`]): every rate finite, zero or positive and at most
//! [`MAX_RATE_L_HA`], every zone a valid polygon, no two overlapping zones with different rates.
//! A prescription may say the area it defines ([`Coverage`], a grid's extent): a field reaching
//! beyond it is refused when planned. Other formats (Shapefile, ISOXML) are converted to this
//! GeoJSON by `agri_formats::rx`.
//!
//! How a plan applies it ([`crate::PlanConfig::prescription`]; docs/prescriptions.md):
//! - Zones at rate 0, and with [`OutsideZones::Skip`] the area outside every zone, join the
//!   field's no-spray zones for planning ([`planning_field`]): the rows keep their strips out of
//!   them and the aircraft flies over them with the nozzles off.
//! - Every spray line is split where it crosses a zone boundary ([`split`]); each piece carries its
//!   rate ([`crate::Segment::rate_l_ha`]); pieces shorter than
//!   [`crate::PlanConfig::rate_min_piece_m`] are merged with the neighbour of the higher rate, so
//!   that nothing is under-dosed.
//! - How the aircraft applies the rates ([`control`]): the ground speed per piece at a fixed
//!   flow, or the pump per piece at a fixed speed, with rate increases commanded a look-ahead
//!   before the boundary ([`crate::PlanConfig::rate_lead_m`]).
//! - The sortie cut counts each piece's own volume, and the summary gives the volume in all and
//!   per zone ([`zone_rows`]).
//!
//! ```
//! use agri_core::field::{parse_field_geojson, LocalFrame, ParseOptions};
//! use agri_core::prescription::parse_prescription_geojson;
//! use agri_core::{plan, PlanConfig, SegmentKind};
//! use std::sync::Arc;
//! let field = r#"{"type":"Feature","properties":{"crs":"local"},"geometry":{"type":"Polygon",
//!   "coordinates":[[[0,0],[100,0],[100,60],[0,60],[0,0]]]}}"#;
//! let rx = r#"{"type":"FeatureCollection","features":[
//!   {"type":"Feature","properties":{"name":"east","rate_l_ha":40},"geometry":{"type":"Polygon",
//!    "coordinates":[[[50,0],[100,0],[100,60],[50,60],[50,0]]]}}]}"#;
//! let input = parse_field_geojson(field, &ParseOptions::default()).unwrap();
//! let mut cfg = PlanConfig::new(5.0);
//! cfg.prescription = Some(Arc::new(parse_prescription_geojson(rx, &LocalFrame::Local).unwrap()));
//! let p = plan(&input.field, &cfg).unwrap();
//! let rates: Vec<f64> = p.segments.iter().filter(|s| s.kind == SegmentKind::Spray).filter_map(|s| s.rate_l_ha).collect();
//! assert!(rates.contains(&40.0) && rates.contains(&20.0)); // the zone's rate, and --rate-l-ha outside it
//! let zones = p.summary.zones.as_ref().unwrap();
//! assert_eq!(zones[0].name, "east");
//! // A negative rate is refused, naming the zone.
//! let bad = rx.replace("40", "-4");
//! let e = parse_prescription_geojson(&bad, &LocalFrame::Local).unwrap_err();
//! assert!(e.to_string().contains("zone 0 (\"east\")"), "{e}");
//! ```

use crate::error::{AgriError, Result};
use geo::{Area, BooleanOps, BoundingRect, Contains, MultiPolygon, Point, Rect};

pub mod control;
mod parse;
pub mod split;
pub mod zones;

pub use control::{RateControl, RATE_CONTROL_NAMES};
pub use parse::parse_prescription_geojson;
pub use zones::{zone_rows, ZoneSummary};

/// Highest rate accepted, litres per hectare: a litre per square metre. Beyond it a prescription
/// floods rather than sprays, or its unit is not litres per hectare.
pub const MAX_RATE_L_HA: f64 = 10_000.0;

/// Overlap between two zones of different rates beyond which the prescription is refused, m²:
/// a square centimetre, far above the boolean operations' round-off on shared edges and far
/// below anything a sprayer resolves.
pub const OVERLAP_EPS_M2: f64 = 1e-4;

/// Smallest zone polygon kept, m²: pieces of zones clipped to the field smaller than this are
/// round-off of shared edges.
const SLIVER_M2: f64 = 1e-3;

/// One zone of a prescription: an area with one rate.
#[derive(Debug, Clone, PartialEq)]
pub struct Zone {
    /// Its name as errors and the summary give it: `properties.name`, else the feature's `id`,
    /// else `zone N` (N its feature index).
    pub name: String,
    /// Where in the prescription it came from: `zone 3 ("north")`.
    pub label: String,
    /// Its area, local metres.
    pub area: MultiPolygon<f64>,
    /// The prescribed rate, litres per hectare (0: not sprayed).
    pub rate_l_ha: f64,
}

/// What happens to the area outside every zone.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub enum OutsideZones {
    /// Sprayed at [`crate::PlanConfig::rate_l_ha`]. The default.
    #[default]
    Rate,
    /// Not sprayed (flown over with the nozzles off, like a rate-0 zone).
    Skip,
}

/// The names of [`OutsideZones`]' values, as `FromStr` reads them.
pub const OUTSIDE_ZONES_NAMES: &[&str] = &["rate", "skip"];

impl OutsideZones {
    /// The name the CLI and the Python keyword take.
    pub fn as_str(self) -> &'static str {
        match self {
            OutsideZones::Rate => "rate",
            OutsideZones::Skip => "skip",
        }
    }
}

impl std::str::FromStr for OutsideZones {
    type Err = AgriError;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "rate" => Ok(OutsideZones::Rate),
            "skip" => Ok(OutsideZones::Skip),
            other => Err(AgriError::option("outside-zones", format!("expected rate or skip, got {other:?}"))),
        }
    }
}

/// Part of a field outside a prescription's [`Coverage`] beyond which it is refused, m²: a square
/// metre, far above the boolean operations' round-off where the field's edge runs along the
/// grid's and below any area a grid cell (metres wide at least) prescribes.
pub const UNCOVERED_EPS_M2: f64 = 1.0;

/// The area a prescription defines, when it says (an ISOXML grid's rectangle): the field must lie
/// within it.
#[derive(Debug, Clone, PartialEq)]
pub struct Coverage {
    /// What it is, for the error: `the grid GRD00001 of task TSK1`.
    pub name: String,
    /// Its area, local metres.
    pub area: MultiPolygon<f64>,
}

/// A checked prescription map in local metres (see the module documentation).
#[derive(Debug, Clone, PartialEq)]
pub struct Prescription {
    zones: Vec<Zone>,
    boxes: Vec<Option<Rect<f64>>>,
    coverage: Option<Coverage>,
}

impl Prescription {
    /// The prescription of `zones`, checked: each rate finite, at least 0 and at most
    /// [`MAX_RATE_L_HA`], each area a valid, non-empty polygon, and no two zones of different
    /// rates overlapping by more than [`OVERLAP_EPS_M2`].
    ///
    /// # Errors
    ///
    /// [`AgriError::InvalidOptions`] for `--prescription`, naming the zone (or both zones).
    pub fn new(zones: Vec<Zone>) -> Result<Prescription> {
        use geo::Validation;
        let bad = |z: &Zone, why: String| AgriError::option("prescription", format!("{}: {why}", z.label));
        for z in &zones {
            let r = z.rate_l_ha;
            if !r.is_finite() {
                return Err(bad(z, format!("rate_l_ha is {r}: a rate is a finite number of litres per hectare")));
            }
            if r < 0.0 {
                return Err(bad(z, format!("rate_l_ha is {r}: a rate is zero (not sprayed) or positive")));
            }
            if r > MAX_RATE_L_HA {
                return Err(bad(
                    z,
                    format!("rate_l_ha is {r}, more than {MAX_RATE_L_HA} L/ha (a litre per m²): is the unit litres per hectare?"),
                ));
            }
            if let Err(e) = z.area.check_validation() {
                return Err(bad(z, format!("the polygon is not valid: {e}")));
            }
            if z.area.unsigned_area() <= 0.0 {
                return Err(bad(z, "the polygon has no area".into()));
            }
        }
        let boxes: Vec<Option<Rect<f64>>> = zones.iter().map(|z| z.area.bounding_rect()).collect();
        for i in 0..zones.len() {
            for j in i + 1..zones.len() {
                let (a, b) = (&zones[i], &zones[j]);
                if a.rate_l_ha == b.rate_l_ha || !boxes_meet(boxes[i], boxes[j]) {
                    continue;
                }
                let common = a.area.intersection(&b.area).unsigned_area();
                if common > OVERLAP_EPS_M2 {
                    return Err(AgriError::option(
                        "prescription",
                        format!(
                            "{} ({} L/ha) and {} ({} L/ha) overlap by {common:.2} m² with different rates: a point has one rate",
                            a.label, a.rate_l_ha, b.label, b.rate_l_ha
                        ),
                    ));
                }
            }
        }
        Ok(Prescription { zones, boxes, coverage: None })
    }

    /// The prescription with the area it defines: planning refuses a field that reaches beyond
    /// it by more than [`UNCOVERED_EPS_M2`].
    pub fn with_coverage(mut self, coverage: Coverage) -> Prescription {
        self.coverage = Some(coverage);
        self
    }

    /// The area the prescription defines, if it says.
    pub fn coverage(&self) -> Option<&Coverage> {
        self.coverage.as_ref()
    }

    /// The zones, in the order given.
    pub fn zones(&self) -> &[Zone] {
        &self.zones
    }

    /// The zone containing `p` (its interior; a point on a boundary belongs to neither side), if
    /// any: the first in order.
    pub fn zone_at(&self, p: geo::Coord<f64>) -> Option<usize> {
        let pt = Point::from(p);
        (0..self.zones.len()).find(|&i| self.boxes[i].is_some_and(|b| in_box(b, p)) && self.zones[i].area.contains(&pt))
    }

    /// The rate at `p`: its zone's, else `outside` (the area outside every zone).
    pub fn rate_at(&self, p: geo::Coord<f64>, outside: Option<f64>) -> Option<f64> {
        self.zone_at(p).map(|i| self.zones[i].rate_l_ha).or(outside)
    }

    /// The union of the zones of positive rate.
    pub fn sprayed_union(&self) -> MultiPolygon<f64> {
        crate::region::union_all(
            self.zones.iter().filter(|z| z.rate_l_ha > 0.0).flat_map(|z| z.area.0.iter().cloned()).collect(),
        )
    }
}

fn boxes_meet(a: Option<Rect<f64>>, b: Option<Rect<f64>>) -> bool {
    match (a, b) {
        (Some(a), Some(b)) => {
            a.min().x <= b.max().x && b.min().x <= a.max().x && a.min().y <= b.max().y && b.min().y <= a.max().y
        }
        _ => false,
    }
}

fn in_box(b: Rect<f64>, p: geo::Coord<f64>) -> bool {
    p.x >= b.min().x && p.x <= b.max().x && p.y >= b.min().y && p.y <= b.max().y
}

/// The field `cfg` plans on: `field` itself without a prescription; with one, its no-spray zones
/// joined by the zones of rate 0 and, with [`OutsideZones::Skip`], the area outside every zone
/// (each clipped to the field's outer boundary, slivers under a square millimetre dropped).
///
/// # Errors
///
/// [`AgriError::Planning`] when the prescription leaves nothing of the field to spray.
pub fn planning_field<'a>(
    field: &'a crate::Field,
    cfg: &crate::PlanConfig,
) -> Result<std::borrow::Cow<'a, crate::Field>> {
    let Some(rx) = &cfg.prescription else { return Ok(std::borrow::Cow::Borrowed(field)) };
    let outer = crate::region::union_all(field.boundary.0.iter().map(crate::geom::exterior_only).collect());
    if let Some(c) = &rx.coverage {
        let out = outer.difference(&c.area);
        let a = out.unsigned_area();
        if a > UNCOVERED_EPS_M2 {
            use geo::Centroid;
            let at =
                out.0.iter().max_by(|p, q| p.unsigned_area().total_cmp(&q.unsigned_area())).and_then(|p| p.centroid());
            let at = at
                .map_or(String::new(), |p| format!(", around ({:.1}, {:.1}) m from the field's origin", p.x(), p.y()));
            return Err(AgriError::option(
                "prescription",
                format!("{} does not cover the field: {a:.1} m² of the field lies outside it{at}", c.name),
            ));
        }
    }
    let mut off: Vec<geo::Polygon<f64>> =
        rx.zones.iter().filter(|z| z.rate_l_ha == 0.0).flat_map(|z| outer.intersection(&z.area).0).collect();
    if cfg.outside_zones == OutsideZones::Skip {
        let all = crate::region::union_all(rx.zones.iter().flat_map(|z| z.area.0.iter().cloned()).collect());
        off.extend(outer.difference(&all).0);
    }
    let mut out = field.clone();
    out.no_spray.extend(off.into_iter().filter(|p| p.unsigned_area() > SLIVER_M2));
    let left = outer.difference(&crate::region::union_all(out.no_spray.clone())).unsigned_area();
    if left <= SLIVER_M2 {
        return Err(AgriError::Planning(
            "the prescription leaves nothing of the field to spray (every zone at rate 0, or --outside-zones skip with no zone of a positive rate inside the field)".into(),
        ));
    }
    Ok(std::borrow::Cow::Owned(out))
}

#[cfg(test)]
mod tests;
