//! KML (OGC KML 2.2, and the 2.0/2.1 and Google `gx:` dialects: elements are matched by local
//! name, whatever their namespace).
//!
//! Every Placemark with a Polygon (or a MultiGeometry of them) is a field, unless a clear rule
//! makes it an obstacle or a no-spray zone:
//! 1. the caller names it (`--obstacle NAME`, `--no-spray NAME`);
//! 2. its ExtendedData has `role` = `obstacle` / `no_spray` / `sensitive` / `field`;
//! 3. its name, the name of a Folder it is in, or its style id contains "obstacle" (or German
//!    "Hindernis", Chinese "障碍") — an obstacle; "sensitive" (German "sensibel") — a sensitive
//!    area, kept the planner's buffer and drift off (also when it lies near the field, not on
//!    it); "no spray", "no-spray", "nospray", "buffer" — a no-spray zone.
//!
//! Names that only suggest an obstacle (tree, pole, pylon, building, pond, ...) are not taken on
//! a guess: a note names the placemark and the flag that would make it one. Point placemarks
//! become point obstacles (with `radius_m` from ExtendedData, or the default radius) under the
//! same rules, and are otherwise left out with a note; so are lines, but for a sensitive
//! placemark's LineStrings (a stream), which are sensitive lines.

use crate::model::{clean_ring, Candidate, Extra, ExtraGeom, Parsed, Poly, Ring, Role};
use crate::{parse_xml, ImportError, ImportOptions};
use roxmltree::Node;

const FORMAT: &str = "KML";

/// Words that make a placemark an obstacle (rule 3), lower case.
const OBSTACLE_WORDS: [&str; 3] = ["obstacle", "hindernis", "障碍"];
/// Words that make a placemark a sensitive area (rule 3), lower case.
const SENSITIVE_WORDS: [&str; 2] = ["sensitive", "sensibel"];
/// Words that make a placemark a no-spray zone (rule 3), lower case.
const NO_SPRAY_WORDS: [&str; 5] = ["no spray", "no-spray", "nospray", "no_spray", "buffer"];
/// Words that suggest, without deciding, that a placemark is not a field.
const SUGGEST_WORDS: [&str; 14] = [
    "tree", "pole", "pylon", "mast", "tower", "building", "house", "shed", "barn", "pond", "dam", "water", "trough",
    "power",
];

fn child<'a, 'i>(n: Node<'a, 'i>, name: &str) -> Option<Node<'a, 'i>> {
    n.children().find(|c| c.is_element() && c.tag_name().name() == name)
}

fn child_text(n: Node, name: &str) -> Option<String> {
    child(n, name).and_then(|c| c.text()).map(|t| t.trim().to_string()).filter(|t| !t.is_empty())
}

/// Parses a KML `coordinates` text: tuples `x,y[,z]` separated by white space (white space after
/// a comma is tolerated).
pub fn parse_coordinates(text: &str) -> Result<Ring, String> {
    let mut joined = String::with_capacity(text.len());
    let mut after_comma = false;
    for ch in text.chars() {
        if ch.is_whitespace() && after_comma {
            continue;
        }
        after_comma = ch == ',';
        joined.push(ch);
    }
    let mut out = Vec::new();
    for (i, tok) in joined.split_whitespace().enumerate() {
        let mut it = tok.split(',');
        let x = it.next().and_then(|v| v.parse::<f64>().ok());
        let y = it.next().and_then(|v| v.parse::<f64>().ok());
        match (x, y) {
            (Some(x), Some(y)) => out.push([x, y]),
            _ => return Err(format!("coordinate tuple {i} ({tok:?}) is not lon,lat[,alt]")),
        }
    }
    Ok(out)
}

fn ring_of(lr: Node, what: &str) -> Result<Option<Ring>, ImportError> {
    let text = child(lr, "coordinates").and_then(|c| c.text()).unwrap_or("");
    let pts = parse_coordinates(text).map_err(|e| ImportError::invalid(FORMAT, format!("{what}: {e}")))?;
    let r = clean_ring(&pts).map_err(|e| ImportError::invalid(FORMAT, format!("{what}: {e}")))?;
    if let Some(r) = &r {
        crate::model::check_lonlat(r, what).map_err(|e| ImportError::invalid(FORMAT, e))?;
    }
    Ok(r)
}

/// Geometry found in a placemark.
#[derive(Default)]
struct Geoms {
    polys: Vec<Poly>,
    points: Vec<[f64; 2]>,
    /// LineStrings of at least two distinct points (Tracks are counted in `lines` only).
    line_strings: Vec<Vec<[f64; 2]>>,
    lines: usize,
    degenerate: usize,
}

fn collect_geoms(n: Node, what: &str, g: &mut Geoms) -> Result<(), ImportError> {
    for c in n.children().filter(|c| c.is_element()) {
        match c.tag_name().name() {
            "Polygon" => {
                let outer = child(c, "outerBoundaryIs").and_then(|o| child(o, "LinearRing"));
                let Some(outer) = outer else {
                    g.degenerate += 1;
                    continue;
                };
                match ring_of(outer, what)? {
                    Some(ext) => {
                        let mut holes = Vec::new();
                        for ib in c.children().filter(|x| x.is_element() && x.tag_name().name() == "innerBoundaryIs") {
                            for lr in ib.children().filter(|x| x.is_element() && x.tag_name().name() == "LinearRing") {
                                match ring_of(lr, what)? {
                                    Some(h) => holes.push(h),
                                    None => g.degenerate += 1,
                                }
                            }
                        }
                        g.polys.push(Poly { exterior: ext, holes });
                    }
                    None => g.degenerate += 1,
                }
            }
            "LinearRing" => match ring_of(c, what)? {
                Some(ext) => g.polys.push(Poly { exterior: ext, holes: vec![] }),
                None => g.degenerate += 1,
            },
            "Point" => {
                let text = child(c, "coordinates").and_then(|x| x.text()).unwrap_or("");
                let pts = parse_coordinates(text).map_err(|e| ImportError::invalid(FORMAT, format!("{what}: {e}")))?;
                if let Some(p) = pts.first() {
                    crate::model::check_lonlat(&[*p], what).map_err(|e| ImportError::invalid(FORMAT, e))?;
                    g.points.push(*p);
                }
            }
            "LineString" => {
                let text = child(c, "coordinates").and_then(|x| x.text()).unwrap_or("");
                let mut pts =
                    parse_coordinates(text).map_err(|e| ImportError::invalid(FORMAT, format!("{what}: {e}")))?;
                pts.dedup();
                crate::model::check_lonlat(&pts, what).map_err(|e| ImportError::invalid(FORMAT, e))?;
                g.lines += 1;
                if pts.len() >= 2 {
                    g.line_strings.push(pts);
                }
            }
            "Track" | "MultiTrack" => g.lines += 1,
            "MultiGeometry" => collect_geoms(c, what, g)?,
            _ => {}
        }
    }
    Ok(())
}

/// ExtendedData values by name (`Data name=..><value>` and `SimpleData name=..`), lower-case
/// names.
fn extended(pm: Node) -> Vec<(String, String)> {
    let mut out = Vec::new();
    if let Some(ed) = child(pm, "ExtendedData") {
        for d in ed.descendants().filter(|d| d.is_element()) {
            let name = d.attribute("name").map(|s| s.trim().to_lowercase());
            let Some(name) = name else { continue };
            let value = match d.tag_name().name() {
                "Data" => child_text(d, "value"),
                "SimpleData" => d.text().map(|t| t.trim().to_string()),
                _ => None,
            };
            if let Some(v) = value {
                out.push((name, v));
            }
        }
    }
    out
}

fn has_word(hay: &str, words: &[&str]) -> bool {
    let h = hay.to_lowercase();
    words.iter().any(|w| h.contains(w))
}

fn role_from_text(s: &str) -> Option<Option<Role>> {
    match s.trim().to_lowercase().replace(['-', ' '], "_").as_str() {
        "obstacle" => Some(Some(Role::Obstacle)),
        "no_spray" | "nospray" => Some(Some(Role::NoSpray)),
        "sensitive" => Some(Some(Role::Sensitive)),
        "field" => Some(None),
        _ => None,
    }
}

/// Reads KML text.
pub fn read(text: &str, opts: &ImportOptions) -> Result<Parsed, ImportError> {
    let doc = parse_xml(text, FORMAT)?;
    let root = doc.root_element();
    if root.tag_name().name() != "kml" {
        return Err(ImportError::invalid(
            FORMAT,
            format!("the root element is <{}>, not <kml>", root.tag_name().name()),
        ));
    }
    let mut parsed = Parsed::default();
    let named = |list: &[String], name: &Option<String>, id: Option<&str>| {
        list.iter().any(|x| {
            let x = x.trim();
            name.as_deref().is_some_and(|n| n.trim().eq_ignore_ascii_case(x)) || id == Some(x)
        })
    };
    let mut n_polys = 0usize;
    for (k, pm) in root.descendants().filter(|n| n.is_element() && n.tag_name().name() == "Placemark").enumerate() {
        let name = child_text(pm, "name");
        let id = pm.attribute("id");
        let what = format!("placemark {}{}", k + 1, name.as_ref().map(|n| format!(" \"{n}\"")).unwrap_or_default());
        let mut g = Geoms::default();
        collect_geoms(pm, &what, &mut g)?;
        let ext = extended(pm);
        let folders: Vec<String> = pm
            .ancestors()
            .filter(|a| a.is_element() && matches!(a.tag_name().name(), "Folder" | "Document"))
            .filter_map(|a| child_text(a, "name"))
            .collect();
        let style = child_text(pm, "styleUrl").unwrap_or_default();
        let label = name.clone().unwrap_or_default();
        // The rules, in order.
        let role: Option<Role> = if named(&opts.obstacles, &name, id) {
            Some(Role::Obstacle)
        } else if named(&opts.no_spray, &name, id) {
            Some(Role::NoSpray)
        } else if let Some(r) = ext.iter().find(|(n, _)| n == "role").and_then(|(_, v)| role_from_text(v)) {
            r
        } else {
            let texts: Vec<&str> = std::iter::once(label.as_str())
                .chain(folders.iter().map(String::as_str))
                .chain([style.as_str()])
                .collect();
            if texts.iter().any(|t| has_word(t, &OBSTACLE_WORDS)) {
                Some(Role::Obstacle)
            } else if texts.iter().any(|t| has_word(t, &SENSITIVE_WORDS)) {
                Some(Role::Sensitive)
            } else if texts.iter().any(|t| has_word(t, &NO_SPRAY_WORDS)) {
                Some(Role::NoSpray)
            } else {
                None
            }
        };
        let radius = ext
            .iter()
            .find(|(n, _)| n == "radius_m" || n == "radius")
            .and_then(|(_, v)| v.parse::<f64>().ok())
            .filter(|r| r.is_finite() && *r > 0.0)
            .unwrap_or(opts.point_radius_m);
        if g.degenerate > 0 {
            parsed.notes.push(format!("{what}: {} ring(s) with fewer than 3 distinct vertices left out", g.degenerate));
        }
        // Lines are sensitive areas' (a stream) only; any other line is no area.
        if g.lines > 0 && role != Some(Role::Sensitive) {
            parsed.notes.push(format!("{what}: lines are not areas: left out"));
        }
        if role == Some(Role::Sensitive) {
            for l in std::mem::take(&mut g.line_strings) {
                parsed.loose.push(Extra { role: Role::Sensitive, geom: ExtraGeom::Line(l), source: what.clone() });
            }
        }
        match role {
            Some(role) => {
                for p in g.polys {
                    parsed.loose.push(Extra { role, geom: ExtraGeom::Area(p.exterior), source: what.clone() });
                }
                for at in g.points {
                    if role == Role::Obstacle {
                        parsed.loose.push(Extra {
                            role,
                            geom: ExtraGeom::Point { at, radius_m: radius },
                            source: what.clone(),
                        });
                    } else {
                        let kind = if role == Role::NoSpray { "no-spray" } else { "sensitive" };
                        parsed.notes.push(format!("{what}: a {kind} point has no area: left out"));
                    }
                }
            }
            None => {
                if !g.points.is_empty() {
                    let hint = if has_word(&label, &SUGGEST_WORDS) {
                        " (to make it a point obstacle: --obstacle NAME)"
                    } else {
                        ""
                    };
                    parsed.notes.push(format!("{what}: a point is not a field: left out{hint}"));
                }
                if !g.polys.is_empty() {
                    n_polys += 1;
                    let mut c = Candidate {
                        id: n_polys.to_string(),
                        name: name.clone(),
                        aliases: id.map(|s| vec![s.to_string()]).unwrap_or_default(),
                        parts: g.polys,
                        ..Default::default()
                    };
                    if has_word(&label, &SUGGEST_WORDS) {
                        c.notes.push(format!(
                            "{what} is taken as a field; if it is an obstacle or a no-spray zone, say so with --obstacle or --no-spray {label:?}"
                        ));
                    }
                    parsed.candidates.push(c);
                }
            }
        }
    }
    Ok(parsed)
}
