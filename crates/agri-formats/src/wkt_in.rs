//! Well-known text (OGC Simple Features; EWKT's `SRID=4326;` prefix accepted): a POLYGON or
//! MULTIPOLYGON is the field (interior rings its holes); in a GEOMETRYCOLLECTION every polygon
//! is a field candidate, numbered from 1. Coordinates are lon/lat, or local metres with
//! [`ImportOptions::local`](crate::ImportOptions::local).

use crate::model::{check_lonlat, clean_ring, Candidate, Parsed, Poly, Ring};
use crate::{ImportError, ImportOptions};
use geo::{Geometry, LineString};
use wkt::TryFromWkt;

const FORMAT: &str = "WKT";

/// Deepest parenthesis nesting read. A field needs at most 4 levels (a GEOMETRYCOLLECTION of
/// MULTIPOLYGONs); the WKT parser recurses once per level, so a text nested thousands deep would
/// overflow the stack (a crash, not an error) before it could be refused.
const MAX_NESTING: usize = 16;

/// The deepest parenthesis nesting of `text`.
fn nesting(text: &str) -> usize {
    let (mut depth, mut max) = (0usize, 0usize);
    for b in text.bytes() {
        match b {
            b'(' => {
                depth += 1;
                max = max.max(depth);
            }
            b')' => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    max
}

fn ring(ls: &LineString<f64>, what: &str, local: bool) -> Result<Option<Ring>, ImportError> {
    let pts: Ring = ls.0.iter().map(|c| [c.x, c.y]).collect();
    let r = clean_ring(&pts).map_err(|e| ImportError::invalid(FORMAT, format!("{what}: {e}")))?;
    if let (Some(r), false) = (&r, local) {
        check_lonlat(r, what).map_err(|e| ImportError::invalid(FORMAT, e))?;
    }
    Ok(r)
}

fn poly(p: &geo::Polygon<f64>, what: &str, local: bool, notes: &mut Vec<String>) -> Result<Option<Poly>, ImportError> {
    let Some(ext) = ring(p.exterior(), what, local)? else {
        notes.push(format!("{what}: fewer than 3 distinct vertices: left out"));
        return Ok(None);
    };
    let mut holes = Vec::new();
    for (k, h) in p.interiors().iter().enumerate() {
        match ring(h, &format!("{what}, interior ring {}", k + 1), local)? {
            Some(h) => holes.push(h),
            None => notes.push(format!("{what}: interior ring {} has fewer than 3 distinct vertices: left out", k + 1)),
        }
    }
    Ok(Some(Poly { exterior: ext, holes }))
}

/// Reads WKT text.
pub fn read(text: &str, opts: &ImportOptions) -> Result<Parsed, ImportError> {
    let mut t = text.trim();
    let mut parsed = Parsed { local: opts.local, ..Default::default() };
    if t.get(..5).is_some_and(|p| p.eq_ignore_ascii_case("SRID=")) {
        let (srid, rest) = t.split_once(';').ok_or_else(|| ImportError::invalid(FORMAT, "SRID= without ';'"))?;
        let code = srid.get(5..).unwrap_or("").trim();
        if code != "4326" && !opts.local {
            return Err(ImportError::unsupported(
                FORMAT,
                format!("SRID={code}: only 4326 (WGS84 lon/lat) is read; reproject, or give --local for coordinates in metres"),
            ));
        }
        t = rest.trim();
    }
    if nesting(t) > MAX_NESTING {
        return Err(ImportError::invalid(
            FORMAT,
            format!("parentheses nested {} deep, more than the {MAX_NESTING} a field can need", nesting(t)),
        ));
    }
    let g = Geometry::<f64>::try_from_wkt_str(t)
        .map_err(|e| ImportError::invalid(FORMAT, format!("not valid WKT: {e}")))?;
    let local = opts.local;
    let mut notes = Vec::new();
    match &g {
        Geometry::Polygon(p) => {
            if let Some(p) = poly(p, "the polygon", local, &mut notes)? {
                parsed.candidates.push(Candidate { id: "1".into(), parts: vec![p], ..Default::default() });
            }
        }
        Geometry::MultiPolygon(mp) => {
            let mut parts = Vec::new();
            for (i, p) in mp.0.iter().enumerate() {
                if let Some(p) = poly(p, &format!("polygon {}", i + 1), local, &mut notes)? {
                    parts.push(p);
                }
            }
            parsed.candidates.push(Candidate { id: "1".into(), parts, ..Default::default() });
        }
        Geometry::GeometryCollection(gc) => {
            let mut n = 0;
            for (i, g) in gc.0.iter().enumerate() {
                let what = format!("geometry {}", i + 1);
                let parts = match g {
                    Geometry::Polygon(p) => poly(p, &what, local, &mut notes)?.into_iter().collect(),
                    Geometry::MultiPolygon(mp) => {
                        let mut v = Vec::new();
                        for p in &mp.0 {
                            v.extend(poly(p, &what, local, &mut notes)?);
                        }
                        v
                    }
                    _ => {
                        notes.push(format!("{what} is not a polygon: left out"));
                        continue;
                    }
                };
                n += 1;
                parsed.candidates.push(Candidate { id: n.to_string(), parts, ..Default::default() });
            }
        }
        other => {
            return Err(ImportError::invalid(
                FORMAT,
                format!("a {} is not a field: a field is a POLYGON or MULTIPOLYGON", geometry_name(other)),
            ))
        }
    }
    parsed.notes = notes;
    Ok(parsed)
}

fn geometry_name(g: &Geometry<f64>) -> &'static str {
    match g {
        Geometry::Point(_) => "POINT",
        Geometry::MultiPoint(_) => "MULTIPOINT",
        Geometry::LineString(_) | Geometry::Line(_) => "LINESTRING",
        Geometry::MultiLineString(_) => "MULTILINESTRING",
        _ => "geometry of this type",
    }
}
