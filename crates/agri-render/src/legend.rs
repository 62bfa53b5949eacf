//! The title band (name and summary figures), the legend panel, the scale bar and the north
//! arrow.

use crate::draw::arrow_data;
use crate::layout::{Layout, LEGEND_EXTRA_U, LEGEND_ROW_U};
use crate::scene::{ObstacleType, Scene};
use crate::style;
use crate::svg::{num, path_data, Svg};
use agri_core::SegmentKind;
use geo::Coord;

/// Title font size, in units.
const TITLE_FONT_U: f64 = 19.0;
/// Summary line font size, in units.
const SUMMARY_FONT_U: f64 = 15.0;
/// Legend font size, in units.
const LEGEND_FONT_U: f64 = 13.0;
/// Width of a legend glyph, in units.
const GLYPH_W_U: f64 = 36.0;
/// Average advance of a DejaVu Sans character as a share of the font size: used to shrink a
/// title line that would not fit (the SVG has no font metrics).
const CHAR_ADVANCE: f64 = 0.56;

/// One legend row.
#[derive(Debug, Clone, PartialEq)]
pub enum Entry {
    /// The field's boundary.
    Boundary,
    /// Decomposition cells.
    Cells,
    /// A sprayed strip of this width, m.
    Strip(f64),
    /// Where two strips overlap.
    Overlap,
    /// A line of this kind.
    Line(SegmentKind),
    /// Spray lines and turns left out: the swaths are too dense at this scale (pixels per width).
    TooDense(f64),
    /// Direction-of-flight arrow.
    Arrow,
    /// Type A obstacles (small), with the width that bounds them.
    ObstacleA(f64),
    /// Type B obstacles.
    ObstacleB,
    /// Clearance ring of this many metres.
    Ring(f64),
    /// No-spray zones.
    NoSpray,
    /// Sensitive areas.
    Sensitive,
    /// Their buffers, swept by the drift when there is a wind.
    Buffer(bool),
    /// Home marker.
    Home,
    /// Start marker.
    Start,
    /// End marker.
    End,
    /// A vehicle (its number and colour index).
    Vehicle(u32, usize),
    /// Prescription zones of a rate (or band of rates): the label and the fill.
    Zone(String, &'static str),
}

/// The legend rows for what the scene shows (absent things are left out). `dense`: spray lines
/// and turns are not drawn (see [`crate::layout::MIN_SWATH_PX`]).
pub fn entries(scene: &Scene<'_>, dense: bool) -> Vec<Entry> {
    let mut e = vec![Entry::Boundary];
    if !scene.cells.is_empty() {
        e.push(Entry::Cells);
    }
    let has = |k: SegmentKind| scene.lines.iter().any(|l| l.kind == k);
    if has(SegmentKind::Spray) {
        if let Some(w) = scene.width_m {
            e.push(Entry::Strip(w));
            e.push(Entry::Overlap);
        }
    }
    for k in [SegmentKind::Spray, SegmentKind::Turn, SegmentKind::Transit] {
        if has(k) && !(dense && k != SegmentKind::Transit) {
            e.push(Entry::Line(k));
        }
    }
    if dense && (has(SegmentKind::Spray) || has(SegmentKind::Turn)) {
        e.push(Entry::TooDense(0.0));
    }
    if has(SegmentKind::Spray) || has(SegmentKind::Transit) {
        e.push(Entry::Arrow);
    }
    if scene.obstacles.iter().any(|o| o.kind == ObstacleType::A) {
        e.push(Entry::ObstacleA(scene.width_m.unwrap_or(0.0)));
    }
    if scene.obstacles.iter().any(|o| o.kind == ObstacleType::B) {
        e.push(Entry::ObstacleB);
    }
    if !scene.obstacles.is_empty() && scene.clearance_m > 0.0 {
        e.push(Entry::Ring(scene.clearance_m));
    }
    if !scene.no_spray.is_empty() {
        e.push(Entry::NoSpray);
    }
    if !scene.sensitive.is_empty() {
        e.push(Entry::Sensitive);
        e.push(Entry::Buffer(scene.wind.is_some_and(|w| w.speed_mps > 0.0)));
    }
    for (label, fill) in crate::zones::legend_rows(&scene.zones) {
        e.push(Entry::Zone(label, fill));
    }
    if scene.home.is_some() {
        e.push(Entry::Home);
    }
    if !scene.ends.is_empty() {
        e.push(Entry::Start);
        e.push(Entry::End);
    }
    if scene.vehicles.len() > 1 {
        for (i, v) in scene.vehicles.iter().enumerate() {
            e.push(Entry::Vehicle(*v, i));
        }
    }
    e
}

fn label(e: &Entry) -> String {
    match e {
        Entry::Boundary => "field boundary".into(),
        Entry::Cells => "cell (number)".into(),
        Entry::Strip(w) => format!("sprayed strip, {} m wide", num(*w)),
        Entry::Overlap => "sprayed twice (overlap)".into(),
        Entry::Line(SegmentKind::Spray) => "spray line (nozzles on)".into(),
        Entry::Line(SegmentKind::Turn) => "turn (nozzles off)".into(),
        Entry::Line(SegmentKind::Transit) => "transit (nozzles off)".into(),
        Entry::Arrow => "direction of flight".into(),
        Entry::TooDense(_) => "swaths too dense to draw".into(),
        Entry::ObstacleA(w) => format!("type A obstacle (r ≤ {} m)", num(*w)),
        Entry::ObstacleB => "type B obstacle".into(),
        Entry::Ring(c) => format!("clearance ring, {} m", num(*c)),
        Entry::NoSpray => "no-spray zone".into(),
        Entry::Sensitive => "sensitive area".into(),
        Entry::Buffer(true) => "its buffer and drift (no spray)".into(),
        Entry::Buffer(false) => "its buffer (no spray)".into(),
        Entry::Home => "home (take-off, landing)".into(),
        Entry::Start => "start of spraying".into(),
        Entry::End => "end of spraying".into(),
        Entry::Vehicle(v, _) => format!("vehicle {v}"),
        Entry::Zone(label, _) => label.clone(),
    }
}

/// Draws the glyph of `e` in the box starting at `x`, centred on `y`.
fn glyph(svg: &mut Svg, scene: &Scene<'_>, e: &Entry, x: f64, y: f64, u: f64) {
    let w = GLYPH_W_U * u;
    let several = scene.vehicles.len() > 1;
    // With several vehicles colour means the vehicle: the kinds are shown in a neutral colour.
    let strip_c = if several { style::LEGEND_NEUTRAL } else { style::strip_colour(0, false) };
    let line_c = |k: SegmentKind| {
        if several {
            style::LEGEND_NEUTRAL
        } else {
            style::line_colour(k, 0, false)
        }
    };
    let band = 9.0 * u;
    let seg = |a: f64, b: f64| path_data(&[Coord { x: x + a, y }, Coord { x: x + b, y }], false);
    match e {
        Entry::Boundary => svg.rect(
            x,
            y - 6.0 * u,
            w,
            12.0 * u,
            &format!(
                r#"fill="{}" stroke="{}" stroke-width="{}""#,
                style::FIELD_FILL,
                style::FIELD_STROKE,
                num(2.2 * u)
            ),
        ),
        Entry::Cells => {
            let a = format!(
                r#"fill-opacity="{}" stroke="{}" stroke-width="{}""#,
                style::CELL_OPACITY,
                style::CELL_STROKE,
                num(1.4 * u)
            );
            svg.rect(x, y - 7.0 * u, w / 2.0, 14.0 * u, &format!(r#"fill="{}" {a}"#, style::CELL_FILLS[0]));
            svg.rect(x + w / 2.0, y - 7.0 * u, w / 2.0, 14.0 * u, &format!(r#"fill="{}" {a}"#, style::CELL_FILLS[1]));
            svg.text(
                x + w / 4.0,
                y + 4.0 * u,
                10.0 * u,
                &format!(r#"fill="{}" text-anchor="middle""#, style::CELL_TEXT),
                "0",
            );
            svg.text(
                x + 3.0 * w / 4.0,
                y + 4.0 * u,
                10.0 * u,
                &format!(r#"fill="{}" text-anchor="middle""#, style::CELL_TEXT),
                "1",
            );
        }
        Entry::Strip(_) => svg.rect(
            x,
            y - band / 2.0,
            w,
            band,
            &format!(r#"fill="{}" fill-opacity="{}""#, strip_c, style::STRIP_OPACITY),
        ),
        Entry::Overlap => {
            let a = format!(r#"fill="{}" fill-opacity="{}""#, strip_c, style::STRIP_OPACITY);
            svg.rect(x, y - band / 2.0 - 3.0 * u, w, band, &a);
            svg.rect(x, y - band / 2.0 + 3.0 * u, w, band, &a);
        }
        Entry::Line(k) => {
            let dash = match style::dash_u(*k) {
                Some([a, b]) => format!(r#" stroke-dasharray="{} {}""#, num(a * u), num(b * u)),
                None => String::new(),
            };
            svg.path(
                &seg(0.0, w),
                &format!(
                    r#"fill="none" stroke="{}" stroke-width="{}" stroke-linecap="round"{dash}"#,
                    line_c(*k),
                    num(style::line_width_u(*k) * u * 1.3)
                ),
            );
        }
        Entry::TooDense(_) => {
            for i in 0..5 {
                let yy = y - 6.0 * u + 3.0 * u * i as f64;
                svg.path(
                    &path_data(&[Coord { x, y: yy }, Coord { x: x + w, y: yy }], false),
                    &format!(
                        r#"fill="none" stroke="{}" stroke-opacity="{}" stroke-width="{}""#,
                        strip_c,
                        style::STRIP_OPACITY,
                        num(3.0 * u)
                    ),
                );
            }
        }
        Entry::Arrow => {
            svg.path(
                &seg(0.0, w),
                &format!(r#"fill="none" stroke="{}" stroke-width="{}""#, line_c(SegmentKind::Spray), num(u)),
            );
            svg.path(
                &arrow_data(Coord { x: x + w / 2.0, y }, Coord { x: 1.0, y: 0.0 }, 6.0 * u),
                &format!(
                    r#"fill="{}" stroke="{}" stroke-width="{}""#,
                    line_c(SegmentKind::Spray),
                    style::BACKGROUND,
                    num(0.7 * u)
                ),
            );
        }
        Entry::ObstacleA(_) => svg.circle(
            Coord { x: x + w / 2.0, y },
            5.0 * u,
            &format!(r#"fill="{}" stroke="{}" stroke-width="{}""#, style::OBST_A_FILL, style::OBST_A_STROKE, num(u)),
        ),
        Entry::ObstacleB => svg.rect(
            x + 4.0 * u,
            y - 7.0 * u,
            w - 8.0 * u,
            14.0 * u,
            &format!(r#"fill="{}" stroke="{}" stroke-width="{}""#, style::OBST_B_FILL, style::OBST_B_STROKE, num(u)),
        ),
        Entry::Ring(_) => svg.rect(
            x + 2.0 * u,
            y - 8.0 * u,
            w - 4.0 * u,
            16.0 * u,
            &format!(
                r#"fill="none" stroke="{}" stroke-width="{}" stroke-dasharray="{} {}" rx="{}""#,
                style::RING_STROKE,
                num(0.9 * u),
                num(3.0 * u),
                num(2.0 * u),
                num(5.0 * u)
            ),
        ),
        Entry::Zone(_, fill) => svg.rect(
            x,
            y - 7.0 * u,
            w,
            14.0 * u,
            &format!(
                r##"fill="{fill}" fill-opacity="{}" stroke="#6b5a3a" stroke-width="{}""##,
                crate::zones::ZONE_OPACITY,
                num(0.8 * u)
            ),
        ),
        Entry::NoSpray => svg.rect(
            x,
            y - 7.0 * u,
            w,
            14.0 * u,
            &format!(r#"fill="url(#nospray)" stroke="{}" stroke-width="{}""#, style::NO_SPRAY_STROKE, num(1.3 * u)),
        ),
        Entry::Sensitive => svg.rect(x, y - 7.0 * u, w, 14.0 * u, &style::sensitive_attrs(u)),
        Entry::Buffer(_) => svg.rect(x, y - 7.0 * u, w, 14.0 * u, &style::buffer_attrs(u)),
        Entry::Home | Entry::Start | Entry::End => {
            let (fill, t) = match e {
                Entry::Home => (style::HOME_FILL, "H"),
                Entry::Start => (style::START_FILL, "S"),
                _ => (style::END_FILL, "E"),
            };
            let c = Coord { x: x + w / 2.0, y };
            let s = 8.0 * u;
            let a = format!(r#"fill="{fill}" stroke="{}" stroke-width="{}""#, style::BACKGROUND, num(1.2 * u));
            match e {
                Entry::Start => svg.circle(c, s, &a),
                _ => svg.rect(c.x - s, c.y - s, 2.0 * s, 2.0 * s, &a),
            }
            svg.text(c.x, c.y + 0.45 * s, 1.25 * s, r##"fill="#ffffff" text-anchor="middle" font-weight="bold""##, t);
        }
        Entry::Vehicle(_, i) => svg.rect(
            x,
            y - 5.0 * u,
            w,
            10.0 * u,
            &format!(r#"fill="{}""#, style::VEHICLE_COLOURS[i % style::VEHICLE_COLOURS.len()]),
        ),
    }
}

/// A round scale-bar length (1, 2 or 5 times a power of ten metres) of at most `max_m`.
pub fn nice_length(max_m: f64) -> f64 {
    if !(max_m.is_finite() && max_m > 0.0) {
        return 1.0;
    }
    let p = 10f64.powf(max_m.log10().floor());
    for k in [5.0, 2.0, 1.0] {
        if k * p <= max_m {
            return k * p;
        }
    }
    p
}

/// A distance for a label: metres below 1 km, else km.
pub fn fmt_length(m: f64) -> String {
    if m >= 1000.0 {
        let km = m / 1000.0;
        if km >= 100.0 {
            format!("{km:.0} km")
        } else if km >= 10.0 {
            format!("{km:.1} km")
        } else {
            format!("{km:.2} km")
        }
    } else if m >= 1.0 {
        format!("{m:.0} m")
    } else {
        format!("{m:.2} m")
    }
}

/// A duration for a label: `1 h 05 min`, `12 min 30 s` or `42 s`.
pub fn fmt_time(s: f64) -> String {
    if !(s.is_finite() && s >= 0.0) {
        return "?".into();
    }
    let t = s.round() as u64;
    if t >= 3600 {
        format!("{} h {:02} min", t / 3600, (t % 3600) / 60)
    } else if t >= 60 {
        format!("{} min {:02} s", t / 60, t % 60)
    } else {
        format!("{t} s")
    }
}

/// An area for a label, in hectares.
pub fn fmt_area(m2: f64) -> String {
    let ha = m2 / 1e4;
    if ha >= 100.0 {
        format!("{ha:.1} ha")
    } else {
        format!("{ha:.2} ha")
    }
}

/// The two title lines: the name with the plan's settings, and the summary figures.
pub fn title_lines(scene: &Scene<'_>, title: Option<&str>) -> (String, String) {
    let f = &scene.figures;
    let mut head = title.filter(|t| !t.trim().is_empty()).unwrap_or("Spray plan").trim().to_string();
    let mut bits = Vec::new();
    if let Some(a) = &f.algorithm {
        bits.push(a.clone());
    }
    if let Some(w) = scene.width_m {
        bits.push(format!("spray width {} m", num(w)));
    }
    if !f.angles_deg.is_empty() {
        let a: Vec<String> = f.angles_deg.iter().map(|a| format!("{}°", num((a * 10.0).round() / 10.0))).collect();
        bits.push(format!(
            "{} {} (from north, clockwise)",
            if a.len() > 1 { "directions" } else { "direction" },
            a.join(", ")
        ));
    }
    if scene.vehicles.len() > 1 {
        bits.push(format!("{} vehicles", scene.vehicles.len()));
    }
    if !bits.is_empty() {
        head.push_str(" — ");
        head.push_str(&bits.join(" · "));
    }
    let mut s = vec![format!("field {}", fmt_area(f.field_area_m2))];
    if let Some(a) = f.sprayable_area_m2 {
        s.push(format!("sprayable {}", fmt_area(a)));
    }
    if let Some(c) = f.coverage_pct {
        s.push(format!("coverage {c:.2} %"));
    }
    if let Some(o) = f.overlap_pct {
        s.push(format!("overlap {o:.2} %"));
    }
    s.push(format!("path {}", fmt_length(f.path_length_m)));
    if let Some(t) = f.est_time_s {
        s.push(format!("time {}", fmt_time(t)));
    }
    if f.n_cells > 0 {
        s.push(plural(f.n_cells as u64, "cell"));
    }
    if let Some(n) = f.n_swaths {
        s.push(plural(n, "swath"));
    }
    (head, s.join(" · "))
}

/// `1 cell`, `2 cells`.
fn plural(n: u64, word: &str) -> String {
    if n == 1 {
        format!("1 {word}")
    } else {
        format!("{n} {word}s")
    }
}

/// A font size that fits `text` into `avail` px, at most `base`.
fn fit_font(text: &str, avail: f64, base: f64) -> f64 {
    let n = text.chars().count().max(1) as f64;
    base.min(avail / (CHAR_ADVANCE * n))
}

/// Draws the title band.
pub fn title(svg: &mut Svg, scene: &Scene<'_>, lay: &Layout, title: Option<&str>) {
    let (head, summary) = title_lines(scene, title);
    let [x0, y0, x1, _] = lay.title;
    let avail = x1 - x0;
    let f1 = fit_font(&head, avail, TITLE_FONT_U * lay.u);
    let f2 = fit_font(&summary, avail, SUMMARY_FONT_U * lay.u);
    svg.text(x0, y0 + 1.1 * TITLE_FONT_U * lay.u, f1, &format!(r#"fill="{}" font-weight="bold""#, style::TEXT), &head);
    svg.text(
        x0,
        y0 + (1.25 * TITLE_FONT_U + 1.35 * SUMMARY_FONT_U) * lay.u,
        f2,
        &format!(r#"fill="{}""#, style::TEXT_DIM),
        &summary,
    );
}

/// Draws the legend panel, sized to its rows, with the scale bar and the north arrow at its foot.
pub fn legend(svg: &mut Svg, scene: &Scene<'_>, lay: &Layout) {
    let u = lay.u;
    let [x0, y0, x1, y_max] = lay.legend;
    let dense = !lay.swaths_resolved(scene);
    let mut rows = entries(scene, dense);
    let band_px = scene.width_m.unwrap_or(0.0) * lay.scale;
    for r in rows.iter_mut() {
        if let Entry::TooDense(px) = r {
            *px = band_px;
        }
    }
    let pad = 12.0 * u;
    let f = LEGEND_FONT_U * u;
    let h = (rows.len() as f64 * LEGEND_ROW_U + LEGEND_EXTRA_U) * u;
    let y1 = (y0 + h).min(y_max);
    svg.rect(
        x0,
        y0,
        x1 - x0,
        y1 - y0,
        &format!(r##"fill="#fafafa" stroke="#c8ccd2" stroke-width="{}" rx="{}""##, num(u), num(4.0 * u)),
    );
    svg.text(x0 + pad, y0 + pad + f, 1.1 * f, &format!(r#"fill="{}" font-weight="bold""#, style::TEXT), "Legend");
    let mut y = y0 + pad + 2.6 * f;
    let text_x = x0 + pad + (GLYPH_W_U + 10.0) * u;
    let avail = x1 - pad - text_x;
    for e in &rows {
        glyph(svg, scene, e, x0 + pad, y, u);
        let t = label(e);
        svg.text(text_x, y + 0.36 * f, fit_font(&t, avail, f), &format!(r#"fill="{}""#, style::TEXT), &t);
        y += LEGEND_ROW_U * u;
    }
    // Scale bar below the rows, the north arrow to its right.
    let north_w = 34.0 * u;
    let bar_max = x1 - x0 - 2.0 * pad - north_w;
    let len_m = nice_length(bar_max / lay.scale);
    let len_px = len_m * lay.scale;
    let bx = x0 + pad;
    let bh = 6.0 * u;
    let ta = format!(r#"fill="{}""#, style::TEXT);
    svg.text(bx, y + 0.6 * f, f, &format!(r#"fill="{}""#, style::TEXT_DIM), "scale, north up");
    let by = y + 1.4 * f + bh;
    for i in 0..4 {
        let fill = if i % 2 == 0 { style::TEXT } else { style::BACKGROUND };
        svg.rect(
            bx + len_px * i as f64 / 4.0,
            by - bh,
            len_px / 4.0,
            bh,
            &format!(r#"fill="{fill}" stroke="{}" stroke-width="{}""#, style::TEXT, num(0.8 * u)),
        );
    }
    svg.text(bx, by + 1.2 * f, f, &ta, "0");
    svg.text(bx + len_px, by + 1.2 * f, f, &format!(r#"{ta} text-anchor="end""#), &fmt_length(len_m));
    let nx = x1 - pad - north_w / 2.0;
    let ny = by - 2.0 * u;
    svg.path(
        &path_data(
            &[
                Coord { x: nx, y: ny - 16.0 * u },
                Coord { x: nx + 8.0 * u, y: ny + 10.0 * u },
                Coord { x: nx, y: ny + 5.0 * u },
                Coord { x: nx - 8.0 * u, y: ny + 10.0 * u },
            ],
            true,
        ),
        &format!(r#"fill="{}""#, style::TEXT),
    );
    svg.text(nx, ny - 19.0 * u, 1.1 * f, &format!(r#"{ta} text-anchor="middle" font-weight="bold""#), "N");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nice_lengths() {
        assert_eq!(nice_length(230.0), 200.0);
        assert_eq!(nice_length(99.0), 50.0);
        assert_eq!(nice_length(1.0), 1.0);
        assert_eq!(nice_length(7.5), 5.0);
        assert_eq!(nice_length(0.0), 1.0);
    }

    #[test]
    fn formats() {
        assert_eq!(fmt_time(42.4), "42 s");
        assert_eq!(fmt_time(750.0), "12 min 30 s");
        assert_eq!(fmt_time(3600.0 + 5.0 * 60.0), "1 h 05 min");
        assert_eq!(fmt_length(850.0), "850 m");
        assert_eq!(fmt_length(12_345.0), "12.3 km");
        assert_eq!(fmt_area(40_130.0), "4.01 ha");
        assert_eq!(fmt_area(5_773_000.0), "577.3 ha");
    }
}
