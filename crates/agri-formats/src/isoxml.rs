//! ISO 11783-10 (ISOXML) task data, versions 3 and 4: `TASKDATA.XML` and the external files its
//! `XFR` elements name.
//!
//! Each partfield `PFD` (A = id, C = designator, D = area in m²) is a field. Its polygons `PLN`
//! by type (A):
//! - 1 partfield boundary: `LSG` A=1 rings are the field's parts, A=2 rings its holes (also when
//!   they stand in a `PLN` of their own, as several exporters write them; a hole that crosses the
//!   boundary is kept, and the field parser warns of it);
//! - 4 building, 6 obstacle, 12 windbreak: obstacles (tall, never entered);
//! - 3 water surface: a sensitive area (spray keeps the planner's `--buffer-m` and the drift
//!   off it: labels ask for buffers from surface water);
//! - 11 buffer zone: a sensitive area with `buffer_m: 0` (the polygon is the buffer; with a wind
//!   the drift still grows it on the upwind side);
//! - 5 road: a no-spray zone (flown over, never sprayed);
//! - 2 treatment zone, 7 flag, 8 other, 9 mainfield, 10 headland: not needed to spray the field,
//!   left out with a note.
//!
//! Points `PNT` A=5 are point obstacles (ISOXML gives them no size: they get the default radius);
//! line strings `LSG` A=9 (obstacle) outside polygons become obstacles too: a closed one as an
//! area, an open one as a corridor of the point radius around it. Point coordinates: `C` north
//! (latitude), `D` east (longitude). Rings are closed implicitly.

use crate::model::{attach_holes, check_lonlat, clean_ring, Candidate, Extra, ExtraGeom, Parsed, Poly, Ring, Role};
use crate::{parse_xml, text_of, ImportError, ImportOptions};
use roxmltree::Node;

const FORMAT: &str = "ISOXML";

/// Mean Earth radius, m: only for the metre-sized corridor around an open obstacle line, where
/// a sphere's error (< 0.5 %) is far below a metre.
const EARTH_RADIUS_M: f64 = 6_371_008.8;

fn polygon_type_name(t: u32) -> &'static str {
    match t {
        1 => "partfield boundary",
        2 => "treatment zone",
        3 => "water surface",
        4 => "building",
        5 => "road",
        6 => "obstacle",
        7 => "flag",
        8 => "other",
        9 => "mainfield",
        10 => "headland",
        11 => "buffer zone",
        12 => "windbreak",
        _ => "unknown type",
    }
}

pub(crate) fn points(lsg: Node, what: &str) -> Result<Ring, ImportError> {
    let mut out = Vec::new();
    for (i, p) in lsg.children().filter(|c| c.is_element() && c.tag_name().name() == "PNT").enumerate() {
        let lat = p.attribute("C").and_then(|v| v.trim().parse::<f64>().ok());
        let lon = p.attribute("D").and_then(|v| v.trim().parse::<f64>().ok());
        match (lon, lat) {
            (Some(lon), Some(lat)) => out.push([lon, lat]),
            _ => {
                return Err(ImportError::invalid(
                    FORMAT,
                    format!("{what}, point {i}: no numeric C (north) and D (east)"),
                ))
            }
        }
    }
    check_lonlat(&out, what).map_err(|e| ImportError::invalid(FORMAT, e))?;
    Ok(out)
}

pub(crate) fn ring(lsg: Node, what: &str) -> Result<Option<Ring>, ImportError> {
    let pts = points(lsg, what)?;
    clean_ring(&pts).map_err(|e| ImportError::invalid(FORMAT, format!("{what}: {e}")))
}

pub(crate) fn attr_u32(n: Node, a: &str) -> Option<u32> {
    n.attribute(a).and_then(|v| v.trim().parse().ok())
}

/// A corridor of half-width `r` metres around an open line, as a ring in lon/lat.
fn corridor(line: &[[f64; 2]], r: f64) -> Option<Ring> {
    use geo::Buffer;
    let first = line.first()?;
    let (lon0, lat0) = (first[0], first[1]);
    let k = EARTH_RADIUS_M.to_radians();
    let cos = lat0.to_radians().cos().max(1e-6);
    let ls: geo::LineString<f64> =
        line.iter().map(|p| geo::Coord { x: (p[0] - lon0) * k * cos, y: (p[1] - lat0) * k }).collect();
    let mp = ls.buffer(r);
    let poly = mp.0.into_iter().next()?;
    let ring: Ring = poly.exterior().0.iter().map(|c| [lon0 + c.x / (k * cos), lat0 + c.y / k]).collect();
    clean_ring(&ring).ok().flatten()
}

pub(crate) fn read_pfd(pfd: Node, opts: &ImportOptions) -> Result<Candidate, ImportError> {
    let id = pfd.attribute("A").unwrap_or("").trim().to_string();
    let name = pfd.attribute("C").map(|s| s.trim().to_string()).filter(|s| !s.is_empty());
    let mut c = Candidate {
        id: if id.is_empty() { "(no id)".into() } else { id },
        name,
        declared_area_m2: pfd.attribute("D").and_then(|v| v.trim().parse::<f64>().ok()).filter(|a| *a > 0.0),
        ..Default::default()
    };
    let label = c.label();
    let mut holes = Vec::new();
    let mut ignored: std::collections::BTreeMap<String, usize> = Default::default();
    let mut degenerate = 0usize;
    for (k, pln) in pfd.children().filter(|n| n.is_element() && n.tag_name().name() == "PLN").enumerate() {
        let t = attr_u32(pln, "A").unwrap_or(0);
        let pname = pln.attribute("B").map(str::trim).filter(|s| !s.is_empty());
        let what = format!(
            "partfield {label}, polygon {} (type {t}{})",
            k + 1,
            pname.map(|n| format!(" \"{n}\"")).unwrap_or_default()
        );
        let role = match t {
            1 => None,
            4 | 6 | 12 => Some(Role::Obstacle),
            3 => Some(Role::Sensitive),
            11 => Some(Role::BufferZone),
            5 => Some(Role::NoSpray),
            _ => {
                *ignored.entry(format!("{} polygon", polygon_type_name(t))).or_default() += 1;
                continue;
            }
        };
        for (j, lsg) in pln.children().filter(|n| n.is_element() && n.tag_name().name() == "LSG").enumerate() {
            let lt = attr_u32(lsg, "A").unwrap_or(0);
            let lwhat = format!("{what}, line string {} (type {lt})", j + 1);
            match role {
                None => match lt {
                    1 => match ring(lsg, &lwhat)? {
                        Some(r) => c.parts.push(Poly { exterior: r, holes: vec![] }),
                        None => degenerate += 1,
                    },
                    2 => match ring(lsg, &lwhat)? {
                        Some(r) => holes.push(r),
                        None => degenerate += 1,
                    },
                    _ => *ignored.entry(format!("line string of type {lt} in the boundary")).or_default() += 1,
                },
                Some(role) => {
                    if lt == 2 {
                        // A hole in an obstacle or zone: the aircraft never enters the obstacle
                        // anyway; a no-spray zone with a hole is kept whole (safe side).
                        continue;
                    }
                    match ring(lsg, &lwhat)? {
                        Some(r) => c.extras.push(Extra { role, geom: ExtraGeom::Area(r), source: lwhat.clone() }),
                        None => degenerate += 1,
                    }
                }
            }
        }
    }
    let attached = attach_holes(&mut c.parts, holes);
    if !attached.crossing.is_empty() {
        c.notes.push(format!(
            "partfield {label}: {} interior ring(s) cross the boundary: kept as holes, their part inside the field is excluded",
            attached.crossing.len()
        ));
    }
    if !attached.orphans.is_empty() {
        c.notes.push(format!(
            "partfield {label}: {} interior ring(s) lie wholly outside the field: left out (they exclude nothing)",
            attached.orphans.len()
        ));
    }
    for (j, lsg) in pfd.children().filter(|n| n.is_element() && n.tag_name().name() == "LSG").enumerate() {
        let lt = attr_u32(lsg, "A").unwrap_or(0);
        let what = format!("partfield {label}, line string {} (type {lt})", j + 1);
        if lt != 9 {
            *ignored.entry(format!("line string of type {lt}")).or_default() += 1;
            continue;
        }
        let pts = points(lsg, &what)?;
        let closed = pts.len() >= 4 && pts.first() == pts.last();
        if closed {
            match clean_ring(&pts).map_err(|e| ImportError::invalid(FORMAT, format!("{what}: {e}")))? {
                Some(r) => c.extras.push(Extra { role: Role::Obstacle, geom: ExtraGeom::Area(r), source: what }),
                None => degenerate += 1,
            }
        } else if let Some(r) = corridor(&pts, opts.point_radius_m) {
            c.notes.push(format!(
                "{what}: an open obstacle line, kept as a corridor {} m either side",
                opts.point_radius_m
            ));
            c.extras.push(Extra { role: Role::Obstacle, geom: ExtraGeom::Area(r), source: what });
        } else {
            degenerate += 1;
        }
    }
    let mut access = Vec::new();
    for (j, p) in pfd.children().filter(|n| n.is_element() && n.tag_name().name() == "PNT").enumerate() {
        let t = attr_u32(p, "A").unwrap_or(0);
        let pname = p.attribute("B").map(str::trim).filter(|s| !s.is_empty());
        let what = format!(
            "partfield {label}, point {} (type {t}{})",
            j + 1,
            pname.map(|n| format!(" \"{n}\"")).unwrap_or_default()
        );
        let lat = p.attribute("C").and_then(|v| v.trim().parse::<f64>().ok());
        let lon = p.attribute("D").and_then(|v| v.trim().parse::<f64>().ok());
        let (Some(lon), Some(lat)) = (lon, lat) else {
            return Err(ImportError::invalid(FORMAT, format!("{what}: no numeric C (north) and D (east)")));
        };
        check_lonlat(&[[lon, lat]], &what).map_err(|e| ImportError::invalid(FORMAT, e))?;
        match t {
            5 => c.extras.push(Extra {
                role: Role::Obstacle,
                geom: ExtraGeom::Point { at: [lon, lat], radius_m: opts.point_radius_m },
                source: what,
            }),
            3 => access.push(format!("{lon},{lat}")),
            _ => *ignored.entry(format!("point of type {t}")).or_default() += 1,
        }
    }
    let n_points = c.extras.iter().filter(|e| matches!(e.geom, ExtraGeom::Point { .. })).count();
    if n_points > 0 {
        c.notes.push(format!(
            "partfield {label}: {n_points} point obstacle(s) given a radius of {} m (ISOXML points carry no size)",
            opts.point_radius_m
        ));
    }
    if !access.is_empty() {
        c.notes.push(format!("partfield {label}: field access at {} (usable as --home)", access.join(" and ")));
    }
    let ggp = pfd.children().filter(|n| n.is_element() && n.tag_name().name() == "GGP").count();
    if ggp > 0 {
        *ignored.entry("guidance group".into()).or_default() += ggp;
    }
    if degenerate > 0 {
        c.notes.push(format!("partfield {label}: {degenerate} ring(s) with fewer than 3 distinct points left out"));
    }
    if !ignored.is_empty() {
        let list: Vec<String> = ignored.iter().map(|(k, n)| format!("{n} {k}")).collect();
        c.notes.push(format!("partfield {label}: not needed to spray it, left out: {}", list.join(", ")));
    }
    Ok(c)
}

/// Reads `TASKDATA.XML` text; `sibling` gives the external files beside it.
pub fn read(
    text: &str,
    sibling: &dyn Fn(&str) -> Option<Vec<u8>>,
    opts: &ImportOptions,
) -> Result<Parsed, ImportError> {
    let doc = parse_xml(text, FORMAT)?;
    let root = doc.root_element();
    if root.tag_name().name() != "ISO11783_TaskData" {
        return Err(ImportError::invalid(
            FORMAT,
            format!("the root element is <{}>, not <ISO11783_TaskData>", root.tag_name().name()),
        ));
    }
    let mut parsed = Parsed::default();
    let version = root.attribute("VersionMajor").unwrap_or("?");
    let mut candidates = Vec::new();
    for pfd in root.children().filter(|n| n.is_element() && n.tag_name().name() == "PFD") {
        candidates.push(read_pfd(pfd, opts)?);
    }
    let mut missing = Vec::new();
    for xfr in root.children().filter(|n| n.is_element() && n.tag_name().name() == "XFR") {
        let Some(name) = xfr.attribute("A").map(str::trim) else { continue };
        if xfr.attribute("B").map(str::trim).unwrap_or("1") != "1" {
            continue; // not an XML file
        }
        let file = format!("{name}.XML");
        let Some(bytes) = sibling(&file) else {
            missing.push(file);
            continue;
        };
        let Some(xtext) = text_of(&bytes) else {
            return Err(ImportError::invalid(FORMAT, format!("external file {file} is not UTF-8 text")));
        };
        let xdoc =
            parse_xml(xtext, FORMAT).map_err(|e| ImportError::invalid(FORMAT, format!("external file {file}: {e}")))?;
        for pfd in xdoc.root_element().children().filter(|n| n.is_element() && n.tag_name().name() == "PFD") {
            candidates.push(read_pfd(pfd, opts)?);
        }
    }
    if !missing.is_empty() {
        let pfd_missing: Vec<&String> = missing.iter().filter(|m| m.to_ascii_uppercase().starts_with("PFD")).collect();
        if !pfd_missing.is_empty() && candidates.is_empty() {
            return Err(ImportError::invalid(
                FORMAT,
                format!(
                    "the partfields are in the external file(s) {} that are not beside TASKDATA.XML: give the whole TASKDATA folder (or its zip)",
                    pfd_missing.iter().map(|s| s.as_str()).collect::<Vec<_>>().join(", ")
                ),
            ));
        }
        parsed.notes.push(format!("external files not found beside TASKDATA.XML: {}", missing.join(", ")));
    }
    if candidates.is_empty() {
        return Err(ImportError::invalid(
            FORMAT,
            format!("the task data (version {version}) holds no partfield (PFD)"),
        ));
    }
    parsed.candidates = candidates;
    Ok(parsed)
}
