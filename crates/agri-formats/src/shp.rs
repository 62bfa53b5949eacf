//! ESRI Shapefiles: the `.shp` geometry, the `.dbf` attributes beside it (optional) and the
//! `.prj` coordinate system beside it (optional only when the coordinates are plainly lon/lat).
//!
//! Each Polygon record is a field (its outer rings the parts, inner rings the holes) unless its
//! `role` attribute says `obstacle` or `no_spray`, or the caller names it with `--obstacle` /
//! `--no-spray`. Point records are point obstacles when marked so (`radius_m` attribute or the
//! default radius), otherwise left out with a note; lines are left out. Records are numbered
//! from 1; the name is the first of the attributes `name`, `field_name`, `fieldname`,
//! `feldname`, `bezeichnung`, `label`, `title`.

use crate::model::{check_lonlat, clean_ring, Candidate, Extra, ExtraGeom, Parsed, Poly, Ring, Role};
use crate::prj::{crs_from_prj, to_lonlat, Crs};
use crate::{text_of, ImportError, ImportOptions};
use shapefile::dbase::{FieldValue, Record};
use shapefile::{PolygonRing, Shape};
use std::io::Cursor;

const FORMAT: &str = "Shapefile";

/// Attribute names that hold a record's name, in order of preference (lower case).
pub(crate) const NAME_FIELDS: [&str; 7] =
    ["name", "field_name", "fieldname", "feldname", "bezeichnung", "label", "title"];

/// Most records read: far beyond a farm's fields, it stops runaway inputs.
pub(crate) const MAX_RECORDS: usize = 1_000_000;

/// Size of the .shp main header, bytes.
const SHP_HEADER_BYTES: usize = 100;

/// Checks every record header of the .shp before the shapefile reader sees it: a record must lie
/// within the file, and the parts and points a record declares must fit in its content. The
/// reader allocates what a record declares up front, so a 200-byte file declaring 2³¹ points
/// would take tens of gigabytes (found by fuzzing).
pub(crate) fn check_record_sizes(shp: &[u8]) -> Result<(), ImportError> {
    let be = |at: usize| shp.get(at..at + 4).map(|b| i64::from(i32::from_be_bytes([b[0], b[1], b[2], b[3]])));
    let le = |at: usize| shp.get(at..at + 4).map(|b| i64::from(i32::from_le_bytes([b[0], b[1], b[2], b[3]])));
    let mut at = SHP_HEADER_BYTES;
    let mut n = 0usize;
    while at + 8 <= shp.len() {
        n += 1;
        let bad = |what: String| ImportError::invalid(FORMAT, format!("record {n}: {what}"));
        let words = be(at + 4).unwrap_or(-1);
        let content = at + 8;
        let len = usize::try_from(words.saturating_mul(2))
            .map_err(|_| bad(format!("a negative content length ({words} words)")))?;
        if content + len > shp.len() {
            return Err(bad(format!("{len} bytes of content run past the end of the file ({} bytes)", shp.len())));
        }
        let shape_type = le(content).unwrap_or(0);
        // Polyline, Polygon, MultiPoint, MultiPatch and their Z and M forms: the counts after the
        // bounding box.
        // (parts, points, fixed bytes, bytes per part, bytes per point) of the smallest content.
        let (parts, points, fixed, part_bytes, point_bytes) = match shape_type {
            3 | 5 | 13 | 15 | 23 | 25 => {
                (le(content + 36).unwrap_or(0), le(content + 40).unwrap_or(0), 44i64, 4i64, 16i64)
            }
            8 | 18 | 28 => (0, le(content + 36).unwrap_or(0), 40i64, 0i64, 16i64),
            // MultiPatch: each part has its first point's index and its part type.
            31 => (le(content + 36).unwrap_or(0), le(content + 40).unwrap_or(0), 44i64, 8i64, 16i64),
            _ => (0, 0, 0, 0, 0),
        };
        if parts < 0 || points < 0 || fixed + part_bytes * parts + point_bytes * points > len as i64 {
            return Err(bad(format!("{parts} parts and {points} points do not fit in its {len} bytes")));
        }
        at = content + len;
    }
    Ok(())
}

/// An attribute's value as text, if it has one.
pub(crate) fn value_text(v: &FieldValue) -> Option<String> {
    match v {
        FieldValue::Character(Some(s)) | FieldValue::Memo(s) => Some(s.trim().to_string()).filter(|s| !s.is_empty()),
        FieldValue::Numeric(Some(n)) => Some(n.to_string()),
        FieldValue::Integer(n) => Some(n.to_string()),
        FieldValue::Double(n) => Some(n.to_string()),
        FieldValue::Float(Some(n)) => Some(n.to_string()),
        _ => None,
    }
}

/// An attribute's value as a number, if it is one (numeric text too).
pub(crate) fn value_num(v: &FieldValue) -> Option<f64> {
    match v {
        FieldValue::Numeric(Some(n)) | FieldValue::Double(n) => Some(*n),
        FieldValue::Float(Some(n)) => Some(f64::from(*n)),
        FieldValue::Integer(n) => Some(f64::from(*n)),
        FieldValue::Character(Some(s)) => s.trim().parse().ok(),
        _ => None,
    }
}

/// Geometry of one record: polygons (outer ring with its holes) and points.
#[derive(Default)]
pub(crate) struct RecGeom {
    pub(crate) polys: Vec<(Ring, Vec<Ring>)>,
    points: Vec<[f64; 2]>,
    lines: bool,
}

fn rings_of<P: Copy>(rings: &[PolygonRing<P>], xy: impl Fn(P) -> [f64; 2]) -> Vec<(Ring, Vec<Ring>)> {
    let mut out: Vec<(Ring, Vec<Ring>)> = Vec::new();
    for r in rings {
        let pts: Ring = r.points().iter().map(|p| xy(*p)).collect();
        match r {
            PolygonRing::Outer(_) => out.push((pts, vec![])),
            PolygonRing::Inner(_) => match out.last_mut() {
                Some(last) => last.1.push(pts),
                None => out.push((pts, vec![])), // an inner ring first: take it as outer
            },
        }
    }
    out
}

/// The geometry of one shape.
pub(crate) fn geom_of(shape: Shape) -> RecGeom {
    let mut g = RecGeom::default();
    match shape {
        Shape::Polygon(p) => g.polys = rings_of(p.rings(), |q| [q.x, q.y]),
        Shape::PolygonM(p) => g.polys = rings_of(p.rings(), |q| [q.x, q.y]),
        Shape::PolygonZ(p) => g.polys = rings_of(p.rings(), |q| [q.x, q.y]),
        Shape::Point(p) => g.points.push([p.x, p.y]),
        Shape::PointM(p) => g.points.push([p.x, p.y]),
        Shape::PointZ(p) => g.points.push([p.x, p.y]),
        Shape::Multipoint(m) => g.points.extend(m.points().iter().map(|p| [p.x, p.y])),
        Shape::MultipointM(m) => g.points.extend(m.points().iter().map(|p| [p.x, p.y])),
        Shape::MultipointZ(m) => g.points.extend(m.points().iter().map(|p| [p.x, p.y])),
        Shape::Polyline(_) | Shape::PolylineM(_) | Shape::PolylineZ(_) | Shape::Multipatch(_) => g.lines = true,
        Shape::NullShape => {}
    }
    g
}

/// How coordinates become lon/lat.
pub(crate) enum Mapping {
    /// Already lon/lat (checked).
    AsIs,
    /// Local metres, kept.
    Local,
    /// Reprojected from this proj4 definition.
    Proj(String),
}

/// Maps a ring to lon/lat (`what` names it in errors).
pub(crate) fn map_ring(m: &Mapping, r: &mut Ring, what: &str) -> Result<(), ImportError> {
    match m {
        Mapping::AsIs => check_lonlat(r, what).map_err(|e| ImportError::invalid(FORMAT, e)),
        Mapping::Local => Ok(()),
        Mapping::Proj(def) => to_lonlat(def, r).map_err(|e| ImportError::invalid(FORMAT, format!("{what}: {e}"))),
    }
}

/// How the coordinates of a shapefile with the `.prj` `prj` become lon/lat: as they are (local
/// metres with `local`, or a lon/lat `.prj`, or none), or reprojected; what was assumed goes to
/// `notes`.
pub(crate) fn mapping_of(prj: Option<&[u8]>, local: bool, notes: &mut Vec<String>) -> Result<Mapping, ImportError> {
    if local {
        return Ok(Mapping::Local);
    }
    match prj {
        Some(bytes) => {
            let text = text_of(bytes).ok_or_else(|| ImportError::invalid(FORMAT, "the .prj is not text"))?;
            match crs_from_prj(text) {
                Ok((Crs::LonLat, n)) => {
                    notes.extend(n);
                    Ok(Mapping::AsIs)
                }
                Ok((Crs::Proj(def), n)) => {
                    notes.extend(n);
                    notes.push(format!("reprojected to WGS84 lon/lat from {def}"));
                    Ok(Mapping::Proj(def))
                }
                Err(e) => Err(ImportError::unsupported(FORMAT, format!("the .prj: {e}"))),
            }
        }
        None => {
            notes.push("no .prj beside the .shp: coordinates taken as WGS84 lon/lat".into());
            Ok(Mapping::AsIs)
        }
    }
}

/// Reads a shapefile: `shp` bytes, and `.dbf` / `.prj` through `sibling` (by the same stem).
pub fn read(
    shp: &[u8],
    name: &str,
    sibling: &dyn Fn(&str) -> Option<Vec<u8>>,
    opts: &ImportOptions,
) -> Result<Parsed, ImportError> {
    let file = name.rsplit(['/', '\\']).next().unwrap_or(name);
    let stem = match file.rfind('.') {
        Some(i) => &file[..i],
        None => file,
    };
    read_parts(shp, sibling(&format!("{stem}.dbf")), sibling(&format!("{stem}.prj")), opts)
}

/// Reads a shapefile from its parts.
pub fn read_parts(
    shp: &[u8],
    dbf: Option<Vec<u8>>,
    prj: Option<Vec<u8>>,
    opts: &ImportOptions,
) -> Result<Parsed, ImportError> {
    let mut parsed = Parsed::default();
    check_record_sizes(shp)?;
    let reader = shapefile::ShapeReader::new(Cursor::new(shp))
        .map_err(|e| ImportError::invalid(FORMAT, format!("the .shp cannot be read: {e}")))?;
    let mut reader = reader;
    let mut shapes = Vec::new();
    for (i, s) in reader.iter_shapes().enumerate() {
        if i >= MAX_RECORDS {
            return Err(ImportError::invalid(FORMAT, format!("more than {MAX_RECORDS} records")));
        }
        shapes.push(s.map_err(|e| ImportError::invalid(FORMAT, format!("record {}: {e}", i + 1)))?);
    }
    let mut records: Vec<Record> = Vec::new();
    let mut field_names: Vec<String> = Vec::new();
    match dbf {
        Some(bytes) => {
            let mut r = shapefile::dbase::Reader::new(Cursor::new(bytes))
                .map_err(|e| ImportError::invalid(FORMAT, format!("the .dbf cannot be read: {e}")))?;
            field_names = r.fields().iter().map(|f| f.name().to_string()).collect();
            for (i, rec) in r.iter_records().enumerate() {
                if i >= MAX_RECORDS {
                    break;
                }
                records
                    .push(rec.map_err(|e| ImportError::invalid(FORMAT, format!("the .dbf, record {}: {e}", i + 1)))?);
            }
            if records.len() != shapes.len() {
                parsed.notes.push(format!(
                    "the .dbf has {} records for {} shapes: attributes matched by order",
                    records.len(),
                    shapes.len()
                ));
            }
        }
        None => parsed.notes.push("no .dbf beside the .shp: records have no names or roles".into()),
    }
    let find_field = |wanted: &[&str]| -> Option<String> {
        wanted.iter().find_map(|w| field_names.iter().find(|f| f.trim().eq_ignore_ascii_case(w)).cloned())
    };
    let name_field = find_field(&NAME_FIELDS);
    let role_field = find_field(&["role"]);
    let radius_field = find_field(&["radius_m", "radius"]);
    // The coordinate system.
    if opts.local {
        parsed.local = true;
    }
    let mapping = mapping_of(prj.as_deref(), opts.local, &mut parsed.notes)?;
    let named = |list: &[String], n: &Option<String>, num: usize| {
        list.iter()
            .any(|x| n.as_deref().is_some_and(|n| n.eq_ignore_ascii_case(x.trim())) || x.trim() == num.to_string())
    };
    let mut lines = 0;
    let mut unmarked_points = 0;
    for (i, shape) in shapes.into_iter().enumerate() {
        let num = i + 1;
        let rec = records.get(i);
        let get = |f: &Option<String>| f.as_ref().and_then(|f| rec.and_then(|r| r.get(f)));
        let rname = get(&name_field).and_then(value_text);
        let what = format!("record {num}{}", rname.as_ref().map(|n| format!(" \"{n}\"")).unwrap_or_default());
        let role_attr = get(&role_field).and_then(value_text).map(|s| s.to_lowercase().replace(['-', ' '], "_"));
        let role = if named(&opts.obstacles, &rname, num) {
            Some(Role::Obstacle)
        } else if named(&opts.no_spray, &rname, num) {
            Some(Role::NoSpray)
        } else {
            match role_attr.as_deref() {
                Some("obstacle") => Some(Role::Obstacle),
                Some("no_spray") | Some("nospray") => Some(Role::NoSpray),
                _ => None,
            }
        };
        let radius =
            get(&radius_field).and_then(value_num).filter(|r| r.is_finite() && *r > 0.0).unwrap_or(opts.point_radius_m);
        let g = geom_of(shape);
        if g.lines {
            lines += 1;
        }
        let mut polys = Vec::new();
        for (mut ext, holes) in g.polys {
            let Some(mut e) = clean_ring(&ext).map_err(|e| ImportError::invalid(FORMAT, format!("{what}: {e}")))?
            else {
                continue;
            };
            map_ring(&mapping, &mut e, &what)?;
            ext = e;
            let mut hs = Vec::new();
            for h in holes {
                if let Some(mut h) = clean_ring(&h).map_err(|e| ImportError::invalid(FORMAT, format!("{what}: {e}")))? {
                    map_ring(&mapping, &mut h, &what)?;
                    hs.push(h);
                }
            }
            polys.push(Poly { exterior: ext, holes: hs });
        }
        let mut points = g.points;
        map_ring(&mapping, &mut points, &what)?;
        match role {
            Some(role) => {
                for p in polys {
                    parsed.loose.push(Extra { role, geom: ExtraGeom::Area(p.exterior), source: what.clone() });
                }
                if role == Role::Obstacle {
                    for at in points {
                        parsed.loose.push(Extra {
                            role,
                            geom: ExtraGeom::Point { at, radius_m: radius },
                            source: what.clone(),
                        });
                    }
                }
            }
            None => {
                if !points.is_empty() {
                    unmarked_points += 1;
                }
                if !polys.is_empty() {
                    parsed.candidates.push(Candidate {
                        id: num.to_string(),
                        name: rname,
                        parts: polys,
                        ..Default::default()
                    });
                }
            }
        }
    }
    if lines > 0 {
        parsed.notes.push(format!("{lines} line record(s) are not areas: left out"));
    }
    if unmarked_points > 0 {
        parsed.notes.push(format!(
            "{unmarked_points} point record(s) without role \"obstacle\" left out (mark them with a role attribute or --obstacle NAME)"
        ));
    }
    Ok(parsed)
}

#[cfg(test)]
mod tests {
    use super::check_record_sizes;

    /// A .shp of one record of `shape_type` declaring `parts` and `points` in 44 content bytes.
    fn one_record(shape_type: i32, parts: i32, points: i32) -> Vec<u8> {
        let mut b = vec![0u8; super::SHP_HEADER_BYTES];
        b.extend(1i32.to_be_bytes()); // record number
        b.extend(22i32.to_be_bytes()); // content length in 16-bit words: 44 bytes
        b.extend(shape_type.to_le_bytes());
        b.extend([0u8; 32]); // bounding box
        b.extend(parts.to_le_bytes());
        b.extend(points.to_le_bytes());
        b
    }

    #[test]
    fn declared_counts_beyond_the_record_are_refused_for_every_multi_part_type() {
        for t in [3, 5, 13, 15, 23, 25, 31] {
            assert!(check_record_sizes(&one_record(t, 0, 0)).is_ok(), "type {t}, empty");
            let e = check_record_sizes(&one_record(t, 1, 1_000_000)).unwrap_err().to_string();
            assert!(e.contains("do not fit"), "type {t}: {e}");
            assert!(check_record_sizes(&one_record(t, 1 << 30, 0)).is_err(), "type {t}: parts");
        }
    }
}
