//! The coordinate system of a shapefile's `.prj` (WKT 1, OGC or ESRI flavour), turned into a
//! proj4 definition for `proj4rs`, which maps the coordinates to WGS84 lon/lat without network
//! or grid files.
//!
//! Handled: geographic CRS (degrees) and projected CRS with the projections farm data uses:
//! Transverse Mercator (UTM, Gauss-Krüger; the exact `etmerc` algorithm), Lambert Conformal Conic
//! (1SP, 2SP, ESRI), Mercator, Oblique and Double Stereographic, Albers, Lambert Azimuthal Equal
//! Area, Swiss Oblique Mercator (`somerc`), Hotine Oblique Mercator. Datums: those that agree
//! with WGS84 to a metre or two (WGS84, ETRS89, NAD83, GDA94/2020, NZGD2000, SIRGAS, ITRF, ...),
//! or any datum with a `TOWGS84` shift in the file. Anything else is refused with a message.

use std::f64::consts::PI;

/// A node of WKT 1: `KEYWORD[value, ...]`.
#[derive(Debug, Clone, PartialEq)]
pub enum Wkt {
    /// A quoted string.
    Str(String),
    /// A number.
    Num(f64),
    /// A bare word (axis names such as `EAST`).
    Word(String),
    /// `KEYWORD[children]`.
    Node(String, Vec<Wkt>),
}

impl Wkt {
    fn key(&self) -> Option<&str> {
        match self {
            Wkt::Node(k, _) => Some(k),
            _ => None,
        }
    }

    fn children(&self) -> &[Wkt] {
        match self {
            Wkt::Node(_, c) => c,
            _ => &[],
        }
    }

    /// The first child node with keyword `k` (case-insensitive).
    pub fn find(&self, k: &str) -> Option<&Wkt> {
        self.children().iter().find(|c| c.key().is_some_and(|x| x.eq_ignore_ascii_case(k)))
    }

    fn name(&self) -> String {
        match self.children().first() {
            Some(Wkt::Str(s)) => s.clone(),
            _ => String::new(),
        }
    }

    fn num(&self, i: usize) -> Option<f64> {
        match self.children().get(i) {
            Some(Wkt::Num(v)) => Some(*v),
            _ => None,
        }
    }
}

/// Parses WKT 1 text.
pub fn parse_wkt1(text: &str) -> Result<Wkt, String> {
    let chars: Vec<char> = text.chars().collect();
    let mut i = 0;
    let node = parse_node(&chars, &mut i, 0)?;
    skip_ws(&chars, &mut i);
    if i < chars.len() {
        return Err(format!("unexpected text after the coordinate system at character {i}"));
    }
    Ok(node)
}

/// Nesting depth accepted: real CRS definitions nest 5 or 6 deep.
const MAX_DEPTH: usize = 32;

fn skip_ws(c: &[char], i: &mut usize) {
    while *i < c.len() && c[*i].is_whitespace() {
        *i += 1;
    }
}

fn parse_value(c: &[char], i: &mut usize, depth: usize) -> Result<Wkt, String> {
    skip_ws(c, i);
    match c.get(*i) {
        Some('"') => {
            *i += 1;
            let mut s = String::new();
            while let Some(&ch) = c.get(*i) {
                *i += 1;
                if ch == '"' {
                    if c.get(*i) == Some(&'"') {
                        s.push('"');
                        *i += 1;
                        continue;
                    }
                    return Ok(Wkt::Str(s));
                }
                s.push(ch);
            }
            Err("unterminated string".into())
        }
        Some(ch) if ch.is_ascii_digit() || *ch == '-' || *ch == '+' || *ch == '.' => {
            let start = *i;
            while c.get(*i).is_some_and(|ch| ch.is_ascii_digit() || matches!(ch, '-' | '+' | '.' | 'e' | 'E')) {
                *i += 1;
            }
            let s: String = c[start..*i].iter().collect();
            s.parse::<f64>().map(Wkt::Num).map_err(|_| format!("{s:?} is not a number"))
        }
        Some(_) => parse_node(c, i, depth),
        None => Err("unexpected end".into()),
    }
}

fn parse_node(c: &[char], i: &mut usize, depth: usize) -> Result<Wkt, String> {
    if depth > MAX_DEPTH {
        return Err("nested too deep".into());
    }
    skip_ws(c, i);
    let start = *i;
    while c.get(*i).is_some_and(|ch| ch.is_alphanumeric() || *ch == '_') {
        *i += 1;
    }
    let key: String = c[start..*i].iter().collect();
    if key.is_empty() {
        return Err(format!("expected a keyword at character {start}"));
    }
    skip_ws(c, i);
    let close = match c.get(*i) {
        Some('[') => ']',
        Some('(') => ')',
        _ => return Ok(Wkt::Word(key)),
    };
    *i += 1;
    let mut kids = Vec::new();
    loop {
        skip_ws(c, i);
        if c.get(*i) == Some(&close) {
            *i += 1;
            break;
        }
        kids.push(parse_value(c, i, depth + 1)?);
        skip_ws(c, i);
        match c.get(*i) {
            Some(',') => *i += 1,
            Some(ch) if *ch == close => {
                *i += 1;
                break;
            }
            _ => return Err(format!("expected ',' or '{close}' at character {}", *i)),
        }
    }
    Ok(Wkt::Node(key, kids))
}

/// Lower case, letters and digits only ("D_ETRS_1989" -> "detrs1989").
fn squash(s: &str) -> String {
    s.chars().filter(|c| c.is_alphanumeric()).flat_map(char::to_lowercase).collect()
}

/// Datums within a metre or two of WGS84 (plate motion since their epoch aside): used as WGS84.
/// Names squashed to lower-case letters and digits, ESRI's `D_` prefix removed.
const WGS84_LIKE: [&str; 27] = [
    "wgs84",
    "wgs1984",
    "worldgeodeticsystem1984",
    "etrs1989",
    "etrs89",
    "europeanterrestrialreferencesystem1989",
    "etrf",
    "nad1983",
    "nad83",
    "northamerican1983",
    "northamericandatum1983",
    "gda1994",
    "gda94",
    "gda2020",
    "geocentricdatumofaustralia",
    "nzgd2000",
    "newzealandgeodeticdatum2000",
    "sirgas",
    "itrf",
    "rgf1993",
    "reseaugeodesiquefrancais1993",
    "cgcs2000",
    "china2000",
    "jgd2000",
    "jgd2011",
    "japanesegeodeticdatum20",
    "hartebeesthoek94",
];

fn datum_is_wgs84_like(name: &str) -> bool {
    let mut s = squash(name);
    if name.trim_start().starts_with("D_") && !s.is_empty() {
        s.remove(0);
    }
    WGS84_LIKE.iter().any(|w| s.starts_with(w))
}

/// Shifts to WGS84 (proj4 `towgs84`, position-vector Helmert from the EPSG dataset) of the
/// common national datums whose `.prj` files usually carry none, by squashed datum name. They
/// are good to about 1 to 2 m, which is the accuracy such a field boundary has anyway.
const KNOWN_SHIFTS: [(&str, &str); 12] = [
    ("ch1903", "674.374,15.056,405.346,0,0,0,0"),
    ("amersfoort", "565.417,50.3319,465.552,-0.398957,0.343988,-1.8774,4.0725"),
    ("osgb1936", "446.448,-125.157,542.06,0.15,0.247,0.842,-20.489"),
    ("deutscheshauptdreiecksnetz", "598.1,73.7,418.2,0.202,0.045,-2.455,6.7"),
    ("dhdn", "598.1,73.7,418.2,0.202,0.045,-2.455,6.7"),
    ("mgi", "577.326,90.129,463.919,5.137,1.474,5.297,2.4232"),
    ("militargeographischeinstitut", "577.326,90.129,463.919,5.137,1.474,5.297,2.4232"),
    ("pulkovo1942", "23.92,-141.27,-80.9,0,0.35,0.82,-0.12"),
    ("european1950", "-87,-98,-121,0,0,0,0"),
    ("europeandatum1950", "-87,-98,-121,0,0,0,0"),
    ("belge1972", "-106.8686,52.2978,-103.7239,0.3366,-0.457,1.8422,-1.2747"),
    ("reseaunationalbelge1972", "-106.8686,52.2978,-103.7239,0.3366,-0.457,1.8422,-1.2747"),
];

fn known_shift(name: &str) -> Option<&'static str> {
    let mut s = squash(name);
    if name.trim_start().starts_with("D_") && !s.is_empty() {
        s.remove(0);
    }
    KNOWN_SHIFTS.iter().find(|(k, _)| s.starts_with(k)).map(|(_, v)| *v)
}

/// What a `.prj` says.
#[derive(Debug, Clone, PartialEq)]
pub enum Crs {
    /// Geographic lon/lat on a WGS84-like datum, in degrees: used as they are.
    LonLat,
    /// Any other CRS: a proj4 definition for proj4rs.
    Proj(String),
}

/// Reads a `.prj` text.
pub fn crs_from_prj(text: &str) -> Result<(Crs, Vec<String>), String> {
    let w = parse_wkt1(text.trim())?;
    let mut notes = Vec::new();
    let key = w.key().unwrap_or("").to_ascii_uppercase();
    let (geog, proj) = match key.as_str() {
        "GEOGCS" => (&w, None),
        "PROJCS" => (w.find("GEOGCS").ok_or("PROJCS without GEOGCS")?, Some(&w)),
        "GEOGCRS" | "PROJCRS" | "GEODCRS" | "BOUNDCRS" | "COMPOUNDCRS" => {
            return Err(format!("{key} is WKT 2; write the .prj as WKT 1 (ESRI or OGC), or export in EPSG:4326"))
        }
        other => return Err(format!("the .prj starts with {other}, not PROJCS or GEOGCS")),
    };
    let datum = geog.find("DATUM").ok_or("GEOGCS without DATUM")?;
    let spheroid = datum.find("SPHEROID").or_else(|| datum.find("ELLIPSOID")).ok_or("DATUM without SPHEROID")?;
    let a = spheroid.num(1).filter(|a| *a > 0.0).ok_or("SPHEROID without a semi-major axis")?;
    let rf = spheroid.num(2).unwrap_or(0.0);
    let towgs: Option<Vec<f64>> = datum
        .find("TOWGS84")
        .map(|t| t.children().iter().filter_map(|c| if let Wkt::Num(v) = c { Some(*v) } else { None }).collect());
    let dname = datum.name();
    let pm_deg = geog.find("PRIMEM").and_then(|p| p.num(1)).unwrap_or(0.0);
    // Angular unit: radians per unit (degree 0.0174532925199433).
    let ang = geog.find("UNIT").and_then(|u| u.num(1)).unwrap_or(PI / 180.0);
    let to_deg = |v: f64| v * ang * 180.0 / PI;
    let datum_part = match &towgs {
        Some(t) if t.iter().any(|v| *v != 0.0) && (t.len() == 3 || t.len() == 7) => {
            format!(" +towgs84={}", t.iter().map(|v| v.to_string()).collect::<Vec<_>>().join(","))
        }
        _ if datum_is_wgs84_like(&dname) => {
            if !squash(&dname).contains("wgs") {
                notes.push(format!("datum {dname} taken as WGS84 (they agree to a metre or two)"));
            }
            " +towgs84=0,0,0".to_string()
        }
        Some(_) => " +towgs84=0,0,0".to_string(),
        None if known_shift(&dname).is_some() => {
            notes.push(format!("datum {dname}: shift to WGS84 from the built-in table of common datums (good to 1-2 m)"));
            format!(" +towgs84={}", known_shift(&dname).unwrap_or("0,0,0"))
        }
        None => {
            return Err(format!(
                "the datum {dname:?} is not WGS84 and the .prj gives no TOWGS84 shift: reproject the shapefile to WGS84 (EPSG:4326) first"
            ))
        }
    };
    let ellps = if rf > 0.0 { format!(" +a={a} +rf={rf}") } else { format!(" +R={a}") };
    let pm = if pm_deg != 0.0 { format!(" +pm={}", to_deg(pm_deg)) } else { String::new() };
    let Some(proj) = proj else {
        if ang <= 0.0 {
            return Err("GEOGCS with a non-positive angular unit".into());
        }
        if (ang - PI / 180.0).abs() < 1e-12 && pm_deg == 0.0 && datum_part == " +towgs84=0,0,0" {
            return Ok((Crs::LonLat, notes));
        }
        return Ok((Crs::Proj(format!("+proj=longlat{ellps}{datum_part}{pm} +no_defs")), notes));
    };
    let method = proj.find("PROJECTION").map(|p| p.name()).ok_or("PROJCS without PROJECTION")?;
    let lin = proj.find("UNIT").and_then(|u| u.num(1)).filter(|v| *v > 0.0).unwrap_or(1.0);
    let param = |names: &[&str]| -> Option<f64> {
        proj.children().iter().find_map(|c| {
            (c.key().is_some_and(|k| k.eq_ignore_ascii_case("PARAMETER"))
                && names.iter().any(|n| squash(&c.name()) == squash(n)))
            .then(|| c.num(1))
            .flatten()
        })
    };
    let fe = param(&["false_easting"]).unwrap_or(0.0) * lin;
    let fn_ = param(&["false_northing"]).unwrap_or(0.0) * lin;
    let lon0 = to_deg(
        param(&["central_meridian", "longitude_of_origin", "longitude_of_center", "longitude_of_centre"])
            .unwrap_or(0.0),
    );
    let lat0 = to_deg(param(&["latitude_of_origin", "latitude_of_center", "latitude_of_centre"]).unwrap_or(0.0));
    let k0 = param(&["scale_factor", "scale_factor_at_projection_centre"]).unwrap_or(1.0);
    let sp1 = param(&["standard_parallel_1"]).map(to_deg);
    let sp2 = param(&["standard_parallel_2"]).map(to_deg);
    let m = squash(&method);
    let common = format!("+lat_0={lat0} +lon_0={lon0} +x_0={fe} +y_0={fn_}");
    let def = if m.contains("transversemercator") || m.contains("gausskruger") {
        format!("+proj=etmerc {common} +k={k0}")
    } else if m.contains("lambertconformalconic") {
        match (sp1, sp2) {
            (Some(a1), Some(a2)) if !m.ends_with("1sp") => format!("+proj=lcc +lat_1={a1} +lat_2={a2} {common}"),
            _ => format!("+proj=lcc +lat_1={lat0} {common} +k_0={k0}"),
        }
    } else if m.starts_with("mercator") {
        match sp1 {
            Some(ts) if m.ends_with("2sp") || (m == "mercator" && ts != 0.0) => {
                format!("+proj=merc +lat_ts={ts} +lon_0={lon0} +x_0={fe} +y_0={fn_}")
            }
            _ => format!("+proj=merc +lon_0={lon0} +k={k0} +x_0={fe} +y_0={fn_}"),
        }
    } else if m.contains("obliquestereographic") || m.contains("doublestereographic") {
        format!("+proj=sterea {common} +k={k0}")
    } else if m.contains("albers") {
        format!("+proj=aea +lat_1={} +lat_2={} {common}", sp1.unwrap_or(lat0), sp2.unwrap_or(lat0))
    } else if m.contains("lambertazimuthalequalarea") {
        format!("+proj=laea {common}")
    } else if m.contains("swissobliquecylindrical")
        || (m.contains("hotine")
            && param(&["azimuth"]).is_some_and(|a| (to_deg(a) - 90.0).abs() < 1e-9)
            && lat0 > 45.0
            && lat0 < 48.0)
    {
        format!("+proj=somerc {common} +k_0={k0}")
    } else if m.contains("hotine") || m.contains("obliquemercator") {
        let alpha = to_deg(param(&["azimuth"]).ok_or("oblique Mercator without azimuth")?);
        let gamma = param(&["rectified_grid_angle"]).map(to_deg).unwrap_or(alpha);
        let lonc = lon0;
        let no_uoff = if m.contains("center") || m.contains("centre") { "" } else { " +no_uoff" };
        format!("+proj=omerc +lat_0={lat0} +lonc={lonc} +alpha={alpha} +gamma={gamma} +k={k0} +x_0={fe} +y_0={fn_}{no_uoff}")
    } else {
        return Err(format!(
            "the projection {method:?} is not handled (Transverse Mercator/UTM, Lambert Conformal Conic, Mercator, Stereographic, Albers, Lambert Azimuthal, Oblique Mercator are): reproject to WGS84 (EPSG:4326)"
        ));
    };
    let units = if (lin - 1.0).abs() > 1e-12 { format!(" +to_meter={lin}") } else { String::new() };
    Ok((Crs::Proj(format!("{def}{ellps}{datum_part}{pm}{units} +no_defs")), notes))
}

/// Maps projected points to WGS84 lon/lat in place.
pub fn to_lonlat(def: &str, pts: &mut [[f64; 2]]) -> Result<(), String> {
    use proj4rs::proj::Proj;
    let src = Proj::from_proj_string(def).map_err(|e| format!("the coordinate system {def:?} is not usable: {e}"))?;
    let dst = Proj::from_proj_string("+proj=longlat +datum=WGS84 +no_defs").map_err(|e| e.to_string())?;
    let src_is_geo = src.is_latlong();
    for p in pts.iter_mut() {
        let mut q = if src_is_geo { (p[0].to_radians(), p[1].to_radians(), 0.0) } else { (p[0], p[1], 0.0) };
        proj4rs::transform::transform(&src, &dst, &mut q)
            .map_err(|e| format!("({}, {}) cannot be mapped to lon/lat: {e}", p[0], p[1]))?;
        let (lon, lat) = (q.0.to_degrees(), q.1.to_degrees());
        if !(lon.is_finite() && lat.is_finite() && (-180.0..=180.0).contains(&lon) && (-90.0..=90.0).contains(&lat)) {
            return Err(format!("({}, {}) maps outside the Earth: is the .prj the right one?", p[0], p[1]));
        }
        *p = [lon, lat];
    }
    Ok(())
}
