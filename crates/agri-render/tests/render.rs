//! Pictures of a fixed small plan: stable SVG (golden file), well-formed XML, PNG of the asked size.

mod common;

use agri_core::AgriError;
use agri_render::{render_bytes, render_svg, Format, RenderOptions};
use common::{field, plan, FRAME};
use std::path::Path;

const GOLDEN: &str = "tests/golden/small_plan.svg";
/// Two numbers of the SVG count as equal when they differ by less than this (px): the golden
/// file is compared after rounding, so last-digit float differences between platforms pass.
const NUM_TOL: f64 = 0.02;

fn opts(w: u32, h: Option<u32>) -> RenderOptions {
    let mut o = RenderOptions::default();
    o.width_px = w;
    o.height_px = h;
    o.title = Some("small test field".into());
    o
}

/// Splits text into non-number pieces and numbers.
fn tokens(s: &str) -> (Vec<String>, Vec<f64>) {
    let mut text = Vec::new();
    let mut nums = Vec::new();
    let mut cur = String::new();
    let b: Vec<char> = s.chars().collect();
    let mut i = 0;
    while i < b.len() {
        let starts_num = b[i].is_ascii_digit() || (b[i] == '-' && b.get(i + 1).is_some_and(|c| c.is_ascii_digit()));
        if starts_num {
            let mut j = i + 1;
            while j < b.len() && (b[j].is_ascii_digit() || b[j] == '.') {
                j += 1;
            }
            let t: String = b[i..j].iter().collect();
            text.push(std::mem::take(&mut cur));
            nums.push(t.parse().unwrap_or(f64::NAN));
            i = j;
        } else {
            cur.push(b[i]);
            i += 1;
        }
    }
    text.push(cur);
    (text, nums)
}

#[test]
fn golden_svg_is_stable() {
    let svg = render_svg(&field(), &plan(1), &FRAME, &opts(900, None)).unwrap();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(GOLDEN);
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::write(&path, &svg).unwrap();
    }
    let golden = std::fs::read_to_string(&path).expect("golden file (run with UPDATE_GOLDEN=1 to write it)");
    let (t1, n1) = tokens(&svg);
    let (t2, n2) = tokens(&golden);
    assert_eq!(t1, t2, "the SVG's text differs from {GOLDEN} (UPDATE_GOLDEN=1 rewrites it)");
    assert_eq!(n1.len(), n2.len());
    for (i, (a, b)) in n1.iter().zip(&n2).enumerate() {
        assert!((a - b).abs() < NUM_TOL, "number {i}: {a} vs golden {b}");
    }
    // Same input, same bytes.
    assert_eq!(svg, render_svg(&field(), &plan(1), &FRAME, &opts(900, None)).unwrap());
}

#[test]
fn svg_parses_as_xml_and_shows_every_part() {
    let svg = render_svg(&field(), &plan(1), &FRAME, &opts(900, Some(700))).unwrap();
    let doc = roxmltree::Document::parse(&svg).expect("well-formed XML");
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    assert_eq!(root.attribute("width"), Some("900"));
    assert_eq!(root.attribute("height"), Some("700"));
    // One translucent band per spray line, of the true width: 8 spray lines.
    let bands: Vec<_> = doc
        .descendants()
        .filter(|n| n.has_tag_name("g") && n.attribute("class") == Some("strips"))
        .flat_map(|g| g.children().filter(|c| c.has_tag_name("path")))
        .collect();
    assert_eq!(bands.len(), 8);
    let widths: Vec<f64> = bands.iter().filter_map(|b| b.attribute("stroke-width")?.parse().ok()).collect();
    assert_eq!(widths.len(), 8);
    assert!(widths.windows(2).all(|w| (w[0] - w[1]).abs() < 0.02), "bands all of one width: {widths:?}");
    // Title with the summary, legend rows for everything present.
    let texts: Vec<String> =
        doc.descendants().filter(|n| n.has_tag_name("text")).filter_map(|n| n.text().map(str::to_string)).collect();
    let all = texts.join("\n");
    for want in [
        "small test field",
        "coverage 58.40 %",
        "path 584 m",
        "time 5 min 13 s",
        "type A obstacle (r ≤ 5 m)",
        "type B obstacle",
        "clearance ring, 1 m",
        "no-spray zone",
        "home (take-off, landing)",
        "sprayed twice (overlap)",
        "transit (nozzles off)",
    ] {
        assert!(all.contains(want), "missing {want:?} in\n{all}");
    }
    // Cells numbered 0 and 1; markers H, S, E.
    for want in ["0", "1", "H", "S", "E"] {
        assert!(texts.iter().any(|t| t == want), "missing text {want:?}");
    }
    assert!(!all.contains("vehicle 0"), "one vehicle: no vehicle rows");
}

#[test]
fn several_vehicles_get_their_own_colours() {
    let svg = render_svg(&field(), &plan(2), &FRAME, &opts(900, None)).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let all: String = doc.descendants().filter_map(|n| n.text()).collect::<Vec<_>>().join("\n");
    assert!(all.contains("vehicle 0") && all.contains("vehicle 1") && all.contains("2 vehicles"));
    assert!(all.contains("S1") && all.contains("E1"));
    let band_colours: std::collections::BTreeSet<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("g") && n.attribute("class") == Some("strips"))
        .flat_map(|g| g.children().filter_map(|c| c.attribute("stroke")))
        .collect();
    assert_eq!(band_colours.len(), 2, "{band_colours:?}");
}

#[test]
fn png_decodes_to_the_requested_size() {
    let bytes = render_bytes(&field(), &plan(1), &FRAME, Format::Png, &opts(640, Some(480))).unwrap();
    let dec = png::Decoder::new(std::io::Cursor::new(bytes));
    let mut reader = dec.read_info().unwrap();
    let mut buf = vec![0; reader.output_buffer_size().unwrap()];
    let info = reader.next_frame(&mut buf).unwrap();
    assert_eq!((info.width, info.height), (640, 480));
    // Not blank: some pixels are far from white.
    let dark = buf.chunks(info.line_size / info.width as usize).filter(|p| p.iter().take(3).all(|&v| v < 100)).count();
    assert!(dark > 100, "only {dark} dark pixels");
}

#[test]
fn automatic_height_follows_the_field() {
    let svg = render_svg(&field(), &plan(1), &FRAME, &opts(1000, None)).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let h: u32 = doc.root_element().attribute("height").unwrap().parse().unwrap();
    assert!((300..1000).contains(&h), "a 100 x 60 m field on a 1000 px canvas: height {h}");
    let bytes = render_bytes(&field(), &plan(1), &FRAME, Format::Png, &opts(1000, None)).unwrap();
    let info = png::Decoder::new(std::io::Cursor::new(bytes)).read_info().unwrap().info().clone();
    assert_eq!((info.width, info.height), (1000, h));
}

#[test]
fn bad_options_and_empty_input_are_errors() {
    let e = render_svg(&field(), &plan(1), &FRAME, &opts(10, None)).unwrap_err();
    assert!(matches!(e, AgriError::InvalidOptions { .. }), "{e}");
    let mut o = opts(800, None);
    o.clearance_m = f64::NAN;
    assert!(matches!(render_svg(&field(), &plan(1), &FRAME, &o), Err(AgriError::InvalidOptions { .. })));
    let empty = agri_core::field::Field {
        boundary: geo::MultiPolygon::new(vec![]),
        obstacles: vec![],
        no_spray: vec![],
        sensitive: vec![],
    };
    assert!(render_svg(&empty, &Default::default(), &FRAME, &opts(800, None)).is_err());
    assert!(Format::from_path(Path::new("a.PNG")).is_ok_and(|f| f == Format::Png));
    assert!(Format::from_path(Path::new("a.svg")).is_ok_and(|f| f == Format::Svg));
    assert!(Format::from_path(Path::new("a.pdf")).is_err());
}

#[test]
fn a_field_without_a_plan_still_draws() {
    let svg = render_svg(&field(), &Default::default(), &FRAME, &opts(800, None)).unwrap();
    assert!(roxmltree::Document::parse(&svg).is_ok());
    assert!(svg.contains("field 0.60 ha"));
}

#[test]
fn obstacles_are_classified_by_enclosing_circle_against_the_width() {
    use agri_render::scene::{build, ObstacleType, Outline};
    let f = field();
    let p = plan(1);
    let s = build(&f, &p, &FRAME, &opts(800, None)).unwrap();
    let kinds: Vec<ObstacleType> = s.obstacles.iter().map(|o| o.kind).collect();
    assert_eq!(kinds, vec![ObstacleType::B, ObstacleType::A]);
    // The building's ring is 1 m out: 22 m x 18 m plus rounded corners.
    let Outline::Polygons(ring) = &s.obstacles[0].ring else { panic!("polygon ring") };
    let r = geo::BoundingRect::bounding_rect(ring).unwrap();
    assert!((r.width() - 22.0).abs() < 0.01 && (r.height() - 18.0).abs() < 0.01, "{r:?}");
    assert_eq!(s.obstacles[1].ring, Outline::Circle { centre: common::c(25.0, 30.0), radius: 1.5 });
    // With a spray width of 0.4 m the pole (radius 0.5 m) is type B too.
    let mut o = opts(800, None);
    o.width_m = Some(0.4);
    let s = build(&f, &p, &FRAME, &o).unwrap();
    assert!(s.obstacles.iter().all(|o| o.kind == ObstacleType::B));
    assert_eq!(s.home, Some(common::c(-5.0, -5.0)));
    assert_eq!(s.ends.len(), 1);
    assert_eq!(s.ends[0].start, common::c(2.5, 2.5));
    assert_eq!(s.ends[0].end, common::c(97.5, 2.5));
}

/// With `AGRI_RENDER_DUMP=<folder>` the pictures of the small plan are written there to look at.
#[test]
fn dump_pictures_when_asked() {
    let Some(dir) = std::env::var_os("AGRI_RENDER_DUMP") else {
        return;
    };
    let dir = Path::new(&dir);
    for (name, v) in [("small_1v", 1), ("small_2v", 2)] {
        let png = render_bytes(&field(), &plan(v), &FRAME, Format::Png, &opts(1400, None)).unwrap();
        std::fs::write(dir.join(format!("{name}.png")), png).unwrap();
    }
}

/// The groups of one class in the SVG, and their child elements.
fn class_children<'a>(doc: &'a roxmltree::Document<'a>, class: &str) -> Vec<roxmltree::Node<'a, 'a>> {
    doc.descendants()
        .filter(|n| n.has_tag_name("g") && n.attribute("class") == Some(class))
        .flat_map(|g| g.children().filter(|c| c.is_element()))
        .collect()
}

#[test]
fn a_large_field_keeps_arrows_sparse_and_leaves_out_merged_lines() {
    use agri_core::check::PathLine;
    use agri_core::SegmentKind;
    // 3 km x 2 km, 400 swaths 5 m apart: 5 m is about 2 px on a 1600 px canvas.
    let mut f = field();
    f.boundary = geo::MultiPolygon::new(vec![common::rect(0.0, 0.0, 3000.0, 2000.0)]);
    f.obstacles.clear();
    f.no_spray.clear();
    let mut p = plan(1);
    p.cells.clear();
    p.lines = (0..400)
        .flat_map(|i| {
            let x = 2.5 + 5.0 * i as f64;
            let (a, b) = if i % 2 == 0 { (2.5, 1997.5) } else { (1997.5, 2.5) };
            let spray = PathLine {
                kind: SegmentKind::Spray,
                vehicle: 0,
                line: geo::LineString::from(vec![common::c(x, a), common::c(x, b)]),
                width_m: Some(5.0),
            };
            let turn = PathLine {
                kind: SegmentKind::Turn,
                vehicle: 0,
                line: geo::LineString::from(vec![common::c(x, b), common::c(x + 5.0, b)]),
                width_m: None,
            };
            [spray, turn]
        })
        .collect();
    let svg = render_svg(&f, &p, &FRAME, &opts(1600, None)).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    assert_eq!(class_children(&doc, "strips").len(), 400, "every strip is drawn");
    assert!(class_children(&doc, "lines-spray").is_empty() && class_children(&doc, "lines-turn").is_empty());
    let arrows = class_children(&doc, "arrows").len();
    assert!((10..=40).contains(&arrows), "{arrows} arrows");
    assert!(svg.contains("swaths too dense to draw"));
    // At 8000 px the swaths are 13 px apart: lines are drawn and arrows stay few.
    let svg = render_svg(&f, &p, &FRAME, &opts(8000, None)).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    assert_eq!(class_children(&doc, "lines-spray").len(), 400);
    assert_eq!(class_children(&doc, "lines-turn").len(), 400);
    assert!(class_children(&doc, "arrows").len() <= 40);
    assert!(!svg.contains("swaths too dense to draw"));
}

#[test]
fn sensitive_areas_their_buffers_and_the_wind_are_drawn() {
    use agri_core::field::{Sensitive, SensitiveShape};
    let mut f = field();
    // A house 10 m east of the field and a stream along its south edge, 3 m out.
    f.sensitive = vec![
        Sensitive {
            shape: SensitiveShape::Polygon(common::rect(110.0, 25.0, 120.0, 35.0)),
            buffer_m: None,
            source: "house".into(),
        },
        Sensitive {
            shape: SensitiveShape::Line(geo::LineString::from(vec![(-10.0, -3.0), (110.0, -3.0)])),
            buffer_m: Some(4.0),
            source: "stream".into(),
        },
    ];
    let calm = render_svg(&f, &plan(1), &FRAME, &opts(900, None)).unwrap();
    let doc = roxmltree::Document::parse(&calm).expect("well-formed XML");
    assert_eq!(class_children(&doc, "buffer").len(), 2, "one zone per area");
    let shapes = class_children(&doc, "sensitive");
    assert_eq!(shapes.len(), 2);
    assert!(shapes[1].attribute("fill") == Some("none"), "the stream is a line");
    assert!(class_children(&doc, "wind").is_empty(), "no wind in the plan: no arrow");
    let texts: String = doc.descendants().filter_map(|n| n.text()).collect::<Vec<_>>().join("\n");
    assert!(texts.contains("sensitive area") && texts.contains("its buffer (no spray)"), "{texts}");
    // With the plan's wind (from the west at 3 m/s): the arrow, its label, the drift in the legend.
    let mut p = plan(1);
    let mut summary = p.properties.get("summary").and_then(|s| s.as_object()).cloned().unwrap_or_default();
    summary
        .insert("wind".into(), serde_json::json!({"from_deg": 270.0, "speed_mps": 3.0, "downwind_first_pct": 100.0}));
    p.properties.insert("summary".into(), serde_json::Value::Object(summary));
    let windy = render_svg(&f, &p, &FRAME, &opts(900, None)).unwrap();
    let doc = roxmltree::Document::parse(&windy).expect("well-formed XML");
    let wind = class_children(&doc, "wind");
    assert_eq!(wind.len(), 4, "badge, shaft, head, label");
    let texts: String = doc.descendants().filter_map(|n| n.text()).collect::<Vec<_>>().join("\n");
    assert!(texts.contains("wind 3 m/s from 270°") && texts.contains("its buffer and drift (no spray)"), "{texts}");
    // The drift sweeps the house's zone 6 m upwind (west): its picture differs from the calm one.
    let zone = |svg: &str| {
        let d = roxmltree::Document::parse(svg).unwrap();
        class_children(&d, "buffer")[0].attribute("d").unwrap_or_default().to_string()
    };
    assert_ne!(zone(&calm), zone(&windy));
}

#[test]
fn prescription_zones_are_filled_by_rate_with_a_legend_row_each() {
    use agri_render::zones::{ZoneView, RATE_RAMP, RATE_ZERO_FILL};
    use geo::MultiPolygon;
    let zone = |name: &str, rate: f64, x0: f64, x1: f64| ZoneView {
        name: name.into(),
        rate_l_ha: rate,
        area: MultiPolygon::new(vec![common::rect(x0, -5.0, x1, 100.0)]),
    };
    let mut o = opts(900, None);
    o.zones = vec![zone("off", 0.0, 0.0, 20.0), zone("low", 10.0, 20.0, 50.0), zone("high", 40.0, 50.0, 200.0)];
    let svg = render_svg(&field(), &plan(1), &FRAME, &o).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    let paths = class_children(&doc, "rx-zones");
    let fills: Vec<(&str, &str)> =
        paths.iter().map(|p| (p.attribute("data-rate").unwrap(), p.attribute("fill").unwrap())).collect();
    // Rate 0 grey, the lowest positive rate the ramp's first colour, the highest its last.
    assert_eq!(fills, [("0", RATE_ZERO_FILL), ("10", RATE_RAMP[0]), ("40", RATE_RAMP[RATE_RAMP.len() - 1])]);
    let text: Vec<&str> = doc.descendants().filter(|n| n.has_tag_name("text")).filter_map(|n| n.text()).collect();
    for want in ["zone at 0 L/ha (not sprayed)", "zone at 10 L/ha", "zone at 40 L/ha"] {
        assert!(text.contains(&want), "legend row {want:?} missing: {text:?}");
    }
    // The zones are drawn under the strips: the zone group comes first.
    let at = |needle: &str| svg.find(needle).unwrap_or_else(|| panic!("{needle} missing"));
    assert!(at(r#"class="rx-zones""#) < at(r#"class="strips""#), "zones under the strips");
    // Many rates: the legend lists the ramp's bands, not each rate.
    o.zones =
        (0..12).map(|i| zone(&format!("z{i}"), 5.0 + 5.0 * i as f64, 10.0 * i as f64, 10.0 * (i + 1) as f64)).collect();
    let svg = render_svg(&field(), &plan(1), &FRAME, &o).unwrap();
    let doc = roxmltree::Document::parse(&svg).unwrap();
    assert_eq!(class_children(&doc, "rx-zones").len(), 12);
    let bands = doc
        .descendants()
        .filter(|n| n.has_tag_name("text"))
        .filter_map(|n| n.text())
        .filter(|t| t.starts_with("zones at"))
        .count();
    assert!((2..=RATE_RAMP.len()).contains(&bands), "{bands} bands");
    // Without zones there is no zone layer.
    let svg = render_svg(&field(), &plan(1), &FRAME, &opts(900, None)).unwrap();
    assert!(!svg.contains("rx-zones"));
}
