//! KML for Google Earth: the field, its obstacles and no-spray zones, and each vehicle's path with
//! spray, turn and transit lines styled apart (spray thick green, turns thin yellow, transits thin
//! grey), plus the home point.
//!
//! KML 2.2 (OGC 07-147r2): coordinates are `lon,lat[,alt]` tuples separated by spaces; colours
//! are `aabbggrr`. Path lines are drawn at the flight altitude (`relativeToGround`), the field on
//! the ground.

use super::{round_to, GeoFence, PlanGeo, LONLAT_DECIMALS};
use crate::path::SegmentKind;
use std::fmt::Write;

/// The styles: id, line colour, line width, fill colour (`None`: no fill).
const STYLES: [(&str, &str, f64, Option<&str>); 6] = [
    ("field", "ff00c000", 2.0, Some("2000c000")),
    ("obstacle", "ff0000ff", 2.0, Some("800000ff")),
    ("no_spray", "ff00a5ff", 2.0, Some("6000a5ff")),
    ("spray", "ff00ff00", 3.0, None),
    ("turn", "ff00ffff", 1.5, None),
    ("transit", "ffa0a0a0", 1.5, None),
];

/// Escapes text for XML content.
pub fn xml_escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            c if (c as u32) < 0x20 && c != '\n' && c != '\t' => o.push(' '),
            c => o.push(c),
        }
    }
    o
}

fn coords(pts: &[[f64; 2]], alt: Option<f64>, close: bool) -> String {
    let mut s = String::new();
    let mut push = |p: &[f64; 2]| {
        if !s.is_empty() {
            s.push(' ');
        }
        let _ = write!(s, "{},{}", round_to(p[0], LONLAT_DECIMALS), round_to(p[1], LONLAT_DECIMALS));
        if let Some(a) = alt {
            let _ = write!(s, ",{}", round_to(a, 3));
        }
    };
    for p in pts {
        push(p);
    }
    if close {
        if let Some(f) = pts.first() {
            if pts.last() != Some(f) {
                push(f);
            }
        }
    }
    s
}

fn polygon_placemark(out: &mut String, name: &str, style: &str, ring: &[[f64; 2]]) {
    let _ = writeln!(
        out,
        "<Placemark><name>{}</name><styleUrl>#{style}</styleUrl><Polygon><outerBoundaryIs><LinearRing><coordinates>{}</coordinates></LinearRing></outerBoundaryIs></Polygon></Placemark>",
        xml_escape(name),
        coords(ring, None, true)
    );
}

/// The plan (and, when given, the field from `fence`) as a KML document.
pub fn to_kml(name: &str, plan: &PlanGeo, fence: Option<&GeoFence>, altitude_m: f64) -> String {
    let mut s = String::new();
    s.push_str(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<kml xmlns=\"http://www.opengis.net/kml/2.2\">\n<Document>\n",
    );
    let _ = writeln!(s, "<name>{}</name>", xml_escape(name));
    for (id, line, width, fill) in STYLES {
        let _ = write!(s, "<Style id=\"{id}\"><LineStyle><color>{line}</color><width>{width}</width></LineStyle>");
        match fill {
            Some(f) => {
                let _ = write!(s, "<PolyStyle><color>{f}</color></PolyStyle>");
            }
            None => s.push_str("<PolyStyle><fill>0</fill></PolyStyle>"),
        }
        s.push_str("</Style>\n");
    }
    if let Some(f) = fence {
        s.push_str("<Folder><name>Field</name>\n");
        for (i, r) in f.inclusion.iter().enumerate() {
            polygon_placemark(&mut s, &format!("field part {}", i + 1), "field", r);
        }
        for (i, r) in f.obstacles.iter().enumerate() {
            polygon_placemark(&mut s, &format!("obstacle {}", i + 1), "obstacle", r);
        }
        for (i, r) in f.no_spray.iter().enumerate() {
            polygon_placemark(&mut s, &format!("no-spray zone {}", i + 1), "no_spray", r);
        }
        s.push_str("</Folder>\n");
    }
    let mut vehicles: Vec<u32> =
        plan.lines.iter().map(|l| l.vehicle).chain(plan.routes.iter().map(|r| r.vehicle)).collect();
    vehicles.sort_unstable();
    vehicles.dedup();
    for v in vehicles {
        let _ = writeln!(s, "<Folder><name>Vehicle {v}</name>");
        let mut lines: Vec<_> = plan.lines.iter().filter(|l| l.vehicle == v).collect();
        if lines.is_empty() {
            // A plan with waypoints only: draw each of its routes (one per sortie).
            for r in plan.routes.iter().filter(|r| r.vehicle == v) {
                let pts: Vec<[f64; 2]> = r.waypoints.iter().map(|w| [w.lon, w.lat]).collect();
                let name = r.sortie.map_or("route".to_string(), |k| format!("sortie {k} route"));
                let _ = writeln!(
                    s,
                    "<Placemark><name>{name}</name><styleUrl>#transit</styleUrl><LineString><altitudeMode>relativeToGround</altitudeMode><coordinates>{}</coordinates></LineString></Placemark>",
                    coords(&pts, Some(altitude_m), false)
                );
            }
        }
        for (i, l) in lines.drain(..).enumerate() {
            let style = match l.kind {
                SegmentKind::Spray => "spray",
                SegmentKind::Turn => "turn",
                SegmentKind::Transit => "transit",
            };
            let _ = writeln!(
                s,
                "<Placemark><name>{style} {}</name><styleUrl>#{style}</styleUrl><LineString><tessellate>1</tessellate><altitudeMode>relativeToGround</altitudeMode><coordinates>{}</coordinates></LineString></Placemark>",
                i + 1,
                coords(&l.coords, Some(altitude_m), false)
            );
        }
        s.push_str("</Folder>\n");
    }
    if let Some(h) = plan.home {
        let _ = writeln!(
            s,
            "<Placemark><name>home</name><Point><coordinates>{}</coordinates></Point></Placemark>",
            coords(&[h], None, false)
        );
    }
    s.push_str("</Document>\n</kml>\n");
    s
}
