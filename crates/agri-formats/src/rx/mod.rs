//! Prescription maps from farm software, as the prescription GeoJSON the planner reads
//! (`agri_core::prescription::parse_prescription_geojson`): a FeatureCollection of Polygon and
//! MultiPolygon zones, each with `properties.rate_l_ha` (litres per hectare) and a `name`, in
//! WGS84 lon/lat (or the field's local metres), and for a grid its extent as the collection's
//! `coverage` (the planner refuses a field that the grid does not cover).
//!
//! Read, the format detected from the content as fields are ([`crate::detect_format`]):
//! - GeoJSON, passed through (with [`RxOptions::rate_attribute`], that property becomes
//!   `rate_l_ha`);
//! - an ESRI Shapefile (alone with its `.dbf` and `.prj`, or zipped), one zone per polygon
//!   record, the rate from the attribute [`RxOptions::rate_attribute`] (default `rate_l_ha`) in
//!   litres per hectare ([`shp`]);
//! - an ISO 11783-10 task (`TASKDATA.XML` alone, with its external files, or zipped): its
//!   treatment zones (`TZN` with polygons and process data values) or its grid (`GRD` type 1
//!   or 2 with the binary file beside it), the rate's unit from the DDI ([`isoxml`]).
//!
//! A rate that is not a volume per area is refused naming the zone and the DDI; a mass per area
//! (fertilizer, DDI 6) is converted with the product's density ([`RxOptions::product_density_kg_l`],
//! else the task's product `PDT@H`), refused without one. No file I/O: the caller gives the bytes
//! and the sibling lookup, as for fields.
//!
//! ```
//! use agri_formats::rx::{import_prescription, RxOptions};
//! use agri_formats::Input;
//! let xml = br#"<ISO11783_TaskData VersionMajor="4" VersionMinor="3">
//!  <TSK A="TSK1" B="spray" G="1"><TZN A="1" B="north"><PLN A="2"><LSG A="1">
//!   <PNT A="2" C="50.0" D="10.0"/><PNT A="2" C="50.0" D="10.001"/><PNT A="2" C="50.001" D="10.001"/>
//!  </LSG></PLN><PDV A="0001" B="400000"/></TZN></TSK></ISO11783_TaskData>"#;
//! let rx = import_prescription(&Input::new("TASKDATA.XML", xml), &RxOptions::default()).unwrap();
//! let doc: serde_json::Value = serde_json::from_str(&rx.geojson).unwrap();
//! // DDI 1 is a volume per area in 0.01 mm³/m²: 400000 is 40 L/ha.
//! assert!((doc["features"][0]["properties"]["rate_l_ha"].as_f64().unwrap() - 40.0).abs() < 1e-9);
//! ```

pub mod grid;
pub mod isoxml;
pub mod shp;

use crate::model::{ring_json, Poly};
use crate::{detect_format, text_of, Format, ImportError, Input};
use serde_json::{json, Map, Value};

/// Densest product accepted, kg/L: beyond the densest liquids (mercury is 13.5); a larger value is
/// a unit mistake (g/L or kg/m³ for kg/L).
pub const MAX_DENSITY_KG_L: f64 = 20.0;

/// Largest volume of a thousand seeds or plants accepted, ml: a thousand potato tubers, far
/// beyond any seed a drone spreads; a larger value is a unit mistake.
pub const MAX_ML_PER_1000: f64 = 100_000.0;

/// How a prescription file is read.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct RxOptions {
    /// The attribute that holds the rate, litres per hectare (Shapefile `.dbf` field, GeoJSON
    /// property). Default `rate_l_ha`.
    pub rate_attribute: Option<String>,
    /// The product's density, kg/L: converts a mass per area (ISOXML DDI 6, kg/ha) to litres per
    /// hectare (kg/ha ÷ kg/L). Default: the task's product density (`PDT@H`), else a mass per
    /// area is refused.
    pub product_density_kg_l: Option<f64>,
    /// The volume of a thousand seeds or plants of the product, ml: converts a count per area
    /// (ISOXML DDI 11, seeds/m², a seeding map) to litres per hectare (seeds/m² × ml ÷ 100).
    /// Default: the task's product (`PDT@J`, ml per 1000), else a count per area is refused.
    pub product_ml_per_1000: Option<f64>,
    /// The ISOXML task, by id (`TSK1`) or designator: needed when the task data holds several
    /// tasks with a prescription and [`RxOptions::partfield`] does not choose one.
    pub task: Option<String>,
    /// The partfield of the field planned (`--partfield`), id or designator: chooses the task on
    /// it when the task data holds several.
    pub partfield: Option<String>,
    /// The field is in local metres: a Shapefile without `.prj` is read as metres, not lon/lat.
    pub local: bool,
}

/// A prescription read.
#[derive(Debug, Clone, PartialEq)]
pub struct ImportedRx {
    /// The format read.
    pub format: Format,
    /// The prescription GeoJSON text.
    pub geojson: String,
    /// What was assumed, converted or left out, one line each.
    pub notes: Vec<String>,
}

/// One zone, as the readers produce it.
#[derive(Debug, Clone, PartialEq)]
pub struct RxZone {
    /// Its name (the summary's and the errors').
    pub name: String,
    /// Where it came from: `task TSK1, treatment zone 3`.
    pub source: String,
    /// The rate, litres per hectare.
    pub rate_l_ha: f64,
    /// The rate as the file gives it, when in another unit: `148.15 kg/ha`.
    pub given: Option<String>,
    /// Its area: polygons in lon/lat (or local metres).
    pub polys: Vec<Poly>,
}

/// What a reader found.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Rx {
    /// The zones, in the file's order.
    pub zones: Vec<RxZone>,
    /// A grid's extent: its name and its rectangle (lon/lat).
    pub coverage: Option<(String, Poly)>,
    /// Notes.
    pub notes: Vec<String>,
}

/// Checks a rate of `what` in litres per hectare: finite and not negative.
pub(crate) fn check_rate(format: &str, what: &str, r: f64, given: &str) -> Result<(), ImportError> {
    if !r.is_finite() {
        return Err(ImportError::invalid(format, format!("{what}: the rate is {given}: a rate is a finite number")));
    }
    if r < 0.0 {
        return Err(ImportError::invalid(
            format,
            format!("{what}: the rate is {given}: a rate is zero (not sprayed) or positive"),
        ));
    }
    Ok(())
}

/// Reads a prescription from `input`, the format detected from its content.
///
/// # Errors
///
/// [`ImportError`] naming the zone (or grid cell), the task or the record: a format without
/// rates (KML, WKT), a rate that is missing, negative or not a number, a unit that is not a
/// volume per area (or a mass or count per area without its conversion), an ISOXML file without a task of
/// treatment zones or with several and none chosen, a grid whose binary file is missing or of
/// the wrong size, a bad density or seed volume.
pub fn import_prescription(input: &Input, opts: &RxOptions) -> Result<ImportedRx, ImportError> {
    let in_range = |given: Option<f64>, max: f64, message: &dyn Fn(f64) -> String| match given {
        Some(v) if !(v.is_finite() && v > 0.0 && v <= max) => Err(ImportError::invalid("options", message(v))),
        _ => Ok(()),
    };
    in_range(opts.product_density_kg_l, MAX_DENSITY_KG_L, &|d| {
        format!("--product-density-kg-l must be a density in kg/L above 0 and at most {MAX_DENSITY_KG_L}, got {d}")
    })?;
    in_range(opts.product_ml_per_1000, MAX_ML_PER_1000, &|v| {
        format!(
            "--product-ml-per-1000 must be the volume of a thousand seeds in ml, above 0 and at most {MAX_ML_PER_1000}, got {v}"
        )
    })?;
    let format = match detect_format(input) {
        Ok(f) => f,
        // Text that is none of the formats: read as GeoJSON, whose parser says what is wrong.
        Err(ImportError::UnknownFormat(_)) if text_of(input.bytes).is_some() => Format::GeoJson,
        Err(e) => return Err(e),
    };
    let rx = match format {
        Format::GeoJson => return geojson(input, opts),
        Format::IsoXml => isoxml::read(text_of(input.bytes).unwrap_or(""), input.sibling, opts)?,
        Format::IsoXmlZip => crate::zipped::with_taskdata(input.bytes, |entry, text, sib| {
            let mut rx = isoxml::read(text, sib, opts)?;
            rx.notes.insert(0, format!("read {entry} from the zip"));
            Ok(rx)
        })?,
        Format::Shapefile => {
            let file = input.name.rsplit(['/', '\\']).next().unwrap_or(input.name);
            let stem = file.rfind('.').map_or(file, |i| &file[..i]);
            let dbf = (input.sibling)(&format!("{stem}.dbf"));
            let prj = (input.sibling)(&format!("{stem}.prj"));
            shp::read(input.bytes, dbf, prj, opts)?
        }
        Format::ShapefileZip => {
            let (s, dbf, prj) = crate::zipped::shapefile_parts(input.bytes)?;
            shp::read(&s, dbf, prj, opts)?
        }
        Format::Kml | Format::Kmz | Format::Wkt => {
            return Err(ImportError::unsupported(
                format.as_str(),
                "a prescription needs rates: give GeoJSON zones with rate_l_ha, a Shapefile with --rate-attribute, or an ISOXML task",
            ))
        }
    };
    if rx.zones.is_empty() {
        return Err(ImportError::invalid(format.as_str(), "the prescription has no zones"));
    }
    Ok(ImportedRx { format, geojson: to_geojson(&rx, format).to_string(), notes: rx.notes })
}

/// GeoJSON as it is, or with the rate attribute copied into `rate_l_ha`.
fn geojson(input: &Input, opts: &RxOptions) -> Result<ImportedRx, ImportError> {
    let text = text_of(input.bytes).ok_or_else(|| ImportError::invalid("GeoJSON", "not UTF-8 text"))?;
    let attr = match opts.rate_attribute.as_deref() {
        None | Some("rate_l_ha") => {
            return Ok(ImportedRx { format: Format::GeoJson, geojson: text.to_string(), notes: vec![] })
        }
        Some(a) => a,
    };
    let mut doc: Value =
        serde_json::from_str(text).map_err(|e| ImportError::invalid("GeoJSON", format!("not valid JSON: {e}")))?;
    let features: Vec<&mut Value> = match doc.get("type").and_then(Value::as_str) {
        Some("FeatureCollection") => match doc.get_mut("features").and_then(Value::as_array_mut) {
            Some(a) => a.iter_mut().collect(),
            None => return Err(ImportError::invalid("GeoJSON", "a FeatureCollection needs a features array")),
        },
        _ => vec![&mut doc],
    };
    for (i, f) in features.into_iter().enumerate() {
        let Some(props) = f.get_mut("properties").and_then(Value::as_object_mut) else {
            return Err(ImportError::invalid("GeoJSON", format!("zone {i}: no properties (the rate is in {attr:?})")));
        };
        let rate = match props.get(attr) {
            Some(Value::Number(n)) => json!(n),
            Some(Value::String(s)) if s.trim().parse::<f64>().is_ok() => json!(s.trim().parse::<f64>().unwrap_or(0.0)),
            Some(v) => return Err(ImportError::invalid("GeoJSON", format!("zone {i}: {attr} is {v}, not a number"))),
            None => {
                return Err(ImportError::invalid(
                    "GeoJSON",
                    format!("zone {i}: no property {attr:?} (--rate-attribute)"),
                ))
            }
        };
        props.insert("rate_l_ha".into(), rate);
    }
    Ok(ImportedRx {
        format: Format::GeoJson,
        geojson: doc.to_string(),
        notes: vec![format!("rates read from the property {attr:?} as litres per hectare")],
    })
}

/// A polygon as GeoJSON rings (exterior counter-clockwise, holes clockwise, closed).
fn poly_json(p: &Poly) -> Value {
    let mut rings = vec![ring_json(&p.exterior, true)];
    rings.extend(p.holes.iter().map(|h| ring_json(h, false)));
    Value::Array(rings)
}

/// The prescription GeoJSON of `rx`.
fn to_geojson(rx: &Rx, format: Format) -> Value {
    let features: Vec<Value> = rx
        .zones
        .iter()
        .map(|z| {
            let mut props = Map::new();
            props.insert("name".into(), json!(z.name));
            props.insert("rate_l_ha".into(), json!(z.rate_l_ha));
            props.insert("source".into(), json!(z.source));
            if let Some(g) = &z.given {
                props.insert("given_rate".into(), json!(g));
            }
            let coords: Vec<Value> = z.polys.iter().map(poly_json).collect();
            json!({"type": "Feature", "properties": props,
                   "geometry": {"type": "MultiPolygon", "coordinates": coords}})
        })
        .collect();
    let mut doc = json!({"type": "FeatureCollection",
        "properties": {"source_format": format.as_str(), "import_notes": rx.notes}, "features": features});
    if let Some((name, p)) = &rx.coverage {
        doc["coverage"] = json!({"name": name, "geometry": {"type": "Polygon", "coordinates": poly_json(p)}});
    }
    doc
}
