//! The map layers, bottom to top: field fill, cells, no-spray zones, sprayed strips, obstacles
//! with clearance rings, field boundary, turns, transits, spray lines, direction arrows, cell
//! numbers, and the home / start / end markers; sensitive areas with their buffers (under the
//! strips) and the wind arrow (over everything, in the map's top right corner).

use crate::layout::Layout;
use crate::scene::{ObstacleType, Outline, Scene};
use crate::style;
use crate::svg::{num, path_data, Svg};
use agri_core::check::PathLine;
use agri_core::field::SensitiveShape;
use agri_core::SegmentKind;
use geo::{BoundingRect, Coord, InteriorPoint, MultiPolygon, Polygon};

/// Most direction arrows on spray lines: enough to follow the pattern, few enough not to clutter.
const MAX_SPRAY_ARROWS: usize = 40;
/// Most direction arrows on transits.
const MAX_TRANSIT_ARROWS: usize = 16;
/// Arrow half-length, in units.
const ARROW_U: f64 = 7.0;
/// A line gets an arrow only when it is at least this many arrow half-lengths long on the canvas.
const ARROW_MIN_LEN: f64 = 5.0;
/// Cell number font size, in units.
const CELL_FONT_U: f64 = 15.0;
/// Radius drawn for a type A obstacle too small to see, in units.
const SMALL_MARKER_U: f64 = 3.5;
/// Marker size (half-width), in units.
const MARKER_U: f64 = 8.0;
/// Two markers closer than this (units) are moved apart.
const MARKER_GAP_U: f64 = 17.0;

/// Path data of a polygon's rings (closed), for `fill-rule="evenodd"`.
fn polygon_data(lay: &Layout, p: &Polygon<f64>) -> String {
    let mut d = path_data(&lay.pxs(&p.exterior().0), true);
    for r in p.interiors() {
        d.push_str(&path_data(&lay.pxs(&r.0), true));
    }
    d
}

/// The SVG path data of a multipolygon on the canvas.
pub(crate) fn multi_data(lay: &Layout, mp: &MultiPolygon<f64>) -> String {
    mp.0.iter().map(|p| polygon_data(lay, p)).collect()
}

/// The rank of a vehicle among the scene's vehicles (its colour index).
fn vehicle_index(scene: &Scene<'_>, v: u32) -> usize {
    scene.vehicles.binary_search(&v).unwrap_or(0)
}

fn dash_attr(kind: SegmentKind, u: f64) -> String {
    match style::dash_u(kind) {
        Some([a, b]) => format!(r#" stroke-dasharray="{} {}""#, num(a * u), num(b * u)),
        None => String::new(),
    }
}

/// Draws all map layers.
pub fn map(svg: &mut Svg, scene: &Scene<'_>, lay: &Layout) {
    let u = lay.u;
    defs(svg, u);
    // Clip to the map box so nothing spills into the legend.
    svg.raw(&format!(
        r#"<clipPath id="mapclip"><rect x="{}" y="{}" width="{}" height="{}"/></clipPath>"#,
        num(lay.map[0]),
        num(lay.map[1]),
        num(lay.map[2] - lay.map[0]),
        num(lay.map[3] - lay.map[1])
    ));
    svg.open_g(r#"clip-path="url(#mapclip)""#);
    svg.path(
        &multi_data(lay, &scene.boundary),
        &format!(r#"class="field" fill="{}" fill-rule="evenodd" stroke="none""#, style::FIELD_FILL),
    );
    crate::zones::draw(svg, scene, lay);
    cells(svg, scene, lay);
    if !scene.no_spray.is_empty() {
        svg.open_g(&format!(
            r#"class="no-spray" fill="url(#nospray)" fill-rule="evenodd" stroke="{}" stroke-width="{}""#,
            style::NO_SPRAY_STROKE,
            num(1.3 * u)
        ));
        for z in scene.no_spray {
            svg.path(&polygon_data(lay, z), "");
        }
        svg.close_g();
    }
    sensitive(svg, scene, lay);
    strips(svg, scene, lay);
    cell_outlines(svg, scene, lay);
    obstacles(svg, scene, lay);
    svg.path(
        &multi_data(lay, &scene.boundary),
        &format!(
            r#"class="boundary" fill="none" stroke="{}" stroke-width="{}" stroke-linejoin="round""#,
            style::FIELD_STROKE,
            num(2.2 * u)
        ),
    );
    let resolved = lay.swaths_resolved(scene);
    for kind in [SegmentKind::Turn, SegmentKind::Transit, SegmentKind::Spray] {
        // Too dense to tell apart: the strips alone show the coverage and its gaps.
        if resolved || kind == SegmentKind::Transit {
            lines(svg, scene, lay, kind);
        }
    }
    arrows(svg, scene, lay);
    cell_labels(svg, scene, lay);
    markers(svg, scene, lay);
    wind_arrow(svg, scene, lay);
    svg.close_g();
}

/// Sensitive areas: each zone (buffer and drift) tinted with a dashed outline, the area itself
/// filled (a polygon) or drawn as a thick line (a stream).
fn sensitive(svg: &mut Svg, scene: &Scene<'_>, lay: &Layout) {
    if scene.sensitive.is_empty() {
        return;
    }
    let u = lay.u;
    // Zones tinted a little transparent over the field, outlines dashed.
    svg.open_g(&format!(r#"class="buffer" fill-opacity="0.7" fill-rule="evenodd" {}"#, style::buffer_attrs(u)));
    for s in &scene.sensitive {
        svg.path(&multi_data(lay, &s.zone), "");
    }
    svg.close_g();
    svg.open_g(r#"class="sensitive""#);
    for s in &scene.sensitive {
        match &s.shape {
            SensitiveShape::Polygon(p) => {
                svg.path(&path_data(&lay.pxs(&p.exterior().0), true), &style::sensitive_attrs(u))
            }
            SensitiveShape::Line(l) => svg.path(
                &path_data(&lay.pxs(&l.0), false),
                &format!(
                    r#"fill="none" stroke="{}" stroke-width="{}" stroke-linecap="round""#,
                    style::SENSITIVE_STROKE,
                    num(3.0 * u)
                ),
            ),
        }
    }
    svg.close_g();
}

/// Radius of the wind badge, in units.
const WIND_BADGE_U: f64 = 22.0;

/// The wind: an arrow pointing the way it blows, in a badge at the map's top right corner, with
/// its speed and where it blows from.
fn wind_arrow(svg: &mut Svg, scene: &Scene<'_>, lay: &Layout) {
    let Some(w) = scene.wind else { return };
    let u = lay.u;
    let r = WIND_BADGE_U * u;
    let c = Coord { x: lay.map[2] - r - 6.0 * u, y: lay.map[1] + r + 6.0 * u };
    // Downwind on the canvas: east is +x, north is −y.
    let d = w.downwind_unit();
    let (dx, dy) = (d.x, -d.y);
    let tail = Coord { x: c.x - dx * 0.7 * r, y: c.y - dy * 0.7 * r };
    let tip = Coord { x: c.x + dx * 0.7 * r, y: c.y + dy * 0.7 * r };
    let (nx, ny) = (-dy, dx);
    let head = 0.35 * r;
    let back = Coord { x: tip.x - dx * head, y: tip.y - dy * head };
    let left = Coord { x: back.x + nx * head * 0.6, y: back.y + ny * head * 0.6 };
    let right = Coord { x: back.x - nx * head * 0.6, y: back.y - ny * head * 0.6 };
    svg.open_g(r#"class="wind""#);
    svg.circle(
        c,
        r,
        &format!(r#"fill="white" fill-opacity="0.85" stroke="{}" stroke-width="{}""#, style::WIND, num(1.2 * u)),
    );
    svg.path(
        &path_data(&[tail, back], false),
        &format!(r#"fill="none" stroke="{}" stroke-width="{}" stroke-linecap="round""#, style::WIND, num(2.4 * u)),
    );
    svg.path(&path_data(&[tip, left, right], true), &format!(r#"fill="{}" stroke="none""#, style::WIND));
    // Right-aligned under the badge: centred, it would run past the map's edge.
    svg.text(
        c.x + r,
        c.y + r + 12.0 * u,
        10.0 * u,
        &format!(r#"fill="{}" text-anchor="end""#, style::WIND),
        &format!("wind {} m/s from {}°", num(w.speed_mps), num(w.from_deg)),
    );
    svg.close_g();
}

/// Patterns: the no-spray hatch.
fn defs(svg: &mut Svg, u: f64) {
    let s = 7.0 * u;
    svg.raw(&format!(
        r#"<defs><pattern id="nospray" patternUnits="userSpaceOnUse" width="{s}" height="{s}" patternTransform="rotate(45)"><rect width="{s}" height="{s}" fill="{}"/><line x1="0" y1="0" x2="0" y2="{s}" stroke="{}" stroke-width="{}"/></pattern></defs>"#,
        style::NO_SPRAY_FILL,
        style::NO_SPRAY_STROKE,
        num(1.6 * u),
        s = num(s)
    ));
}

fn cells(svg: &mut Svg, scene: &Scene<'_>, lay: &Layout) {
    // With a prescription the zones' rate colours fill the field; the cells keep their outlines.
    if scene.cells.is_empty() || !scene.zones.is_empty() {
        return;
    }
    svg.open_g(&format!(r#"class="cells" fill-rule="evenodd" fill-opacity="{}" stroke="none""#, style::CELL_OPACITY));
    for (i, (_, c)) in scene.cells.iter().enumerate() {
        let fill = style::CELL_FILLS[i % style::CELL_FILLS.len()];
        svg.path(&polygon_data(lay, c), &format!(r#"fill="{fill}""#));
    }
    svg.close_g();
}

/// Cell outlines, drawn over the strips so that the decomposition stays visible.
fn cell_outlines(svg: &mut Svg, scene: &Scene<'_>, lay: &Layout) {
    if scene.cells.is_empty() {
        return;
    }
    svg.open_g(&format!(
        r#"class="cell-outlines" fill="none" stroke="{}" stroke-width="{}" stroke-linejoin="round""#,
        style::CELL_STROKE,
        num(1.4 * lay.u)
    ));
    for (_, c) in scene.cells {
        svg.path(&polygon_data(lay, c), "");
    }
    svg.close_g();
}

/// The sprayed strips: one translucent band per spray line, true width, so overlaps darken.
fn strips(svg: &mut Svg, scene: &Scene<'_>, lay: &Layout) {
    let several = scene.vehicles.len() > 1;
    svg.open_g(&format!(
        r#"class="strips" fill="none" stroke-opacity="{}" stroke-linecap="butt" stroke-linejoin="round""#,
        style::STRIP_OPACITY
    ));
    for l in scene.lines.iter().filter(|l| l.kind == SegmentKind::Spray) {
        let Some(w) = scene.line_width(l) else {
            continue;
        };
        let colour = style::strip_colour(vehicle_index(scene, l.vehicle), several);
        svg.path(
            &path_data(&lay.pxs(&l.line.0), false),
            &format!(r#"stroke="{colour}" stroke-width="{}""#, num(w * lay.scale)),
        );
    }
    svg.close_g();
}

fn outline_data(lay: &Layout, o: &Outline) -> (String, Option<(Coord<f64>, f64)>) {
    match o {
        Outline::Polygons(mp) => (multi_data(lay, mp), None),
        Outline::Circle { centre, radius } => (String::new(), Some((lay.px(*centre), radius * lay.scale))),
    }
}

fn obstacles(svg: &mut Svg, scene: &Scene<'_>, lay: &Layout) {
    let u = lay.u;
    if scene.obstacles.is_empty() {
        return;
    }
    // Clearance rings first, so the obstacles sit on top of them.
    if scene.clearance_m > 0.0 {
        svg.open_g(&format!(
            r#"class="rings" fill="none" stroke="{}" stroke-width="{}" stroke-dasharray="{} {}""#,
            style::RING_STROKE,
            num(0.9 * u),
            num(3.0 * u),
            num(2.0 * u)
        ));
        for o in &scene.obstacles {
            match outline_data(lay, &o.ring) {
                (_, Some((c, r))) => svg.circle(c, r, ""),
                (d, None) => svg.path(&d, ""),
            }
        }
        svg.close_g();
    }
    svg.open_g(r#"class="obstacles""#);
    for o in &scene.obstacles {
        let (fill, stroke) = match o.kind {
            ObstacleType::A => (style::OBST_A_FILL, style::OBST_A_STROKE),
            ObstacleType::B => (style::OBST_B_FILL, style::OBST_B_STROKE),
        };
        let attrs = format!(r#"fill="{fill}" fill-rule="evenodd" stroke="{stroke}" stroke-width="{}""#, num(1.0 * u));
        match outline_data(lay, &o.outline) {
            (_, Some((c, r))) => svg.circle(c, r, &attrs),
            (d, None) => svg.path(&d, &attrs),
        }
        // Too small to see at this scale: a marker of fixed size at its centre.
        if o.radius * lay.scale < SMALL_MARKER_U * u {
            svg.circle(
                lay.px(o.centre),
                SMALL_MARKER_U * u,
                &format!(r#"fill="{fill}" stroke="{}" stroke-width="{}""#, style::BACKGROUND, num(0.8 * u)),
            );
        }
    }
    svg.close_g();
}

fn lines(svg: &mut Svg, scene: &Scene<'_>, lay: &Layout, kind: SegmentKind) {
    let several = scene.vehicles.len() > 1;
    let mine: Vec<&PathLine> = scene.lines.iter().filter(|l| l.kind == kind).collect();
    if mine.is_empty() {
        return;
    }
    let mut w = style::line_width_u(kind) * lay.u;
    if kind == SegmentKind::Spray {
        // Keep the centre line thinner than the band it sits in, so the band still shows.
        if let Some(sw) = scene.width_m {
            w = w.min((0.3 * sw * lay.scale).max(0.35 * lay.u));
        }
    }
    svg.open_g(&format!(
        r#"class="lines-{}" fill="none" stroke-width="{}" stroke-linecap="round" stroke-linejoin="round"{}"#,
        kind.as_str(),
        num(w),
        dash_attr(kind, lay.u)
    ));
    for l in mine {
        let colour = style::line_colour(kind, vehicle_index(scene, l.vehicle), several);
        svg.path(&path_data(&lay.pxs(&l.line.0), false), &format!(r#"stroke="{colour}""#));
    }
    svg.close_g();
}

/// The point at fraction `t` of the length of a pixel polyline and the unit direction there.
fn along(pts: &[Coord<f64>], t: f64) -> Option<(Coord<f64>, Coord<f64>)> {
    let total: f64 = pts.windows(2).map(|w| (w[1].x - w[0].x).hypot(w[1].y - w[0].y)).sum();
    let mut left = total * t.clamp(0.0, 1.0);
    for w in pts.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = (b.x - a.x).hypot(b.y - a.y);
        if len > 0.0 && left <= len {
            let t = left / len;
            let d = Coord { x: (b.x - a.x) / len, y: (b.y - a.y) / len };
            return Some((Coord { x: a.x + t * (b.x - a.x), y: a.y + t * (b.y - a.y) }, d));
        }
        left -= len;
    }
    None
}

fn dist2(a: Coord<f64>, b: Coord<f64>) -> f64 {
    (a.x - b.x).powi(2) + (a.y - b.y).powi(2)
}

fn px_length(pts: &[Coord<f64>]) -> f64 {
    pts.windows(2).map(|w| (w[1].x - w[0].x).hypot(w[1].y - w[0].y)).sum()
}

/// Evenly picks at most `max` of `n` items (their indices), centred in each stride.
pub fn pick_evenly(n: usize, max: usize) -> Vec<usize> {
    if n == 0 || max == 0 {
        return Vec::new();
    }
    let k = n.div_ceil(max);
    (0..n).filter(|i| i % k == k / 2).collect()
}

/// Arrow triangle path at `p` pointing along `d`, half-length `a`.
pub fn arrow_data(p: Coord<f64>, d: Coord<f64>, a: f64) -> String {
    let n = Coord { x: -d.y, y: d.x };
    let tip = Coord { x: p.x + d.x * a, y: p.y + d.y * a };
    let back = Coord { x: p.x - d.x * a, y: p.y - d.y * a };
    let l = Coord { x: back.x + n.x * a * 0.75, y: back.y + n.y * a * 0.75 };
    let r = Coord { x: back.x - n.x * a * 0.75, y: back.y - n.y * a * 0.75 };
    let notch = Coord { x: p.x - d.x * a * 0.4, y: p.y - d.y * a * 0.4 };
    path_data(&[tip, l, notch, r], true)
}

fn arrows(svg: &mut Svg, scene: &Scene<'_>, lay: &Layout) {
    let a = ARROW_U * lay.u;
    let several = scene.vehicles.len() > 1;
    svg.open_g(&format!(
        r#"class="arrows" stroke="{}" stroke-width="{}" stroke-linejoin="round""#,
        style::BACKGROUND,
        num(0.7 * lay.u)
    ));
    for (kind, max) in [(SegmentKind::Spray, MAX_SPRAY_ARROWS), (SegmentKind::Transit, MAX_TRANSIT_ARROWS)] {
        let min_len = if kind == SegmentKind::Spray { ARROW_MIN_LEN } else { 2.0 * ARROW_MIN_LEN } * a;
        let eligible: Vec<(&PathLine, Vec<Coord<f64>>)> = scene
            .lines
            .iter()
            .filter(|l| l.kind == kind)
            .map(|l| (l, lay.pxs(&l.line.0)))
            .filter(|(_, p)| px_length(p) >= min_len)
            .collect();
        // Spray arrows go in pairs of neighbouring lines, one at 40 % and one at 60 % of the
        // length, so that the back-and-forth shows even where the swaths are too close for two
        // arrows side by side; a lone pick would show one direction only.
        let pair = kind == SegmentKind::Spray && eligible.len() > max;
        let picks = pick_evenly(eligible.len(), if pair { max / 2 } else { max });
        for i in picks {
            let Some((l, pts)) = eligible.get(i) else {
                continue;
            };
            let t = if pair { 0.4 } else { 0.5 };
            let Some((p, d)) = along(pts, t) else {
                continue;
            };
            let colour = style::line_colour(kind, vehicle_index(scene, l.vehicle), several);
            svg.path(&arrow_data(p, d, a), &format!(r#"fill="{colour}""#));
            if !pair {
                continue;
            }
            // The neighbour's arrow goes where it is farther from the first one: at 40 % or
            // 60 % of its length, whichever way it runs.
            let Some((l2, pts2)) = eligible.get(i + 1) else {
                continue;
            };
            let best = [0.4, 0.6]
                .iter()
                .filter_map(|&t| along(pts2, t))
                .max_by(|x, y| dist2(x.0, p).total_cmp(&dist2(y.0, p)));
            if let Some((p2, d2)) = best {
                let colour = style::line_colour(kind, vehicle_index(scene, l2.vehicle), several);
                svg.path(&arrow_data(p2, d2, a), &format!(r#"fill="{colour}""#));
            }
        }
    }
    svg.close_g();
}

fn cell_labels(svg: &mut Svg, scene: &Scene<'_>, lay: &Layout) {
    let f = CELL_FONT_U * lay.u;
    svg.open_g(&format!(
        r#"class="cell-labels" fill="{}" text-anchor="middle" font-weight="bold" stroke="{}" stroke-width="{}" stroke-linejoin="round" paint-order="stroke""#,
        style::CELL_TEXT,
        style::BACKGROUND,
        num(0.25 * f)
    ));
    for (idx, c) in scene.cells {
        let label = idx.to_string();
        let Some(r) = c.bounding_rect() else { continue };
        // Only where the number fits inside the cell's box on the canvas.
        let need_w = f * (0.65 * label.len() as f64 + 0.6);
        if r.width() * lay.scale < need_w || r.height() * lay.scale < 1.5 * f {
            continue;
        }
        let Some(p) = c.interior_point() else {
            continue;
        };
        let q = lay.px(p.0);
        svg.text(q.x, q.y + 0.36 * f, f, "", &label);
    }
    svg.close_g();
}

/// A marker to place: its true pixel position, shape and label.
struct Marker {
    at: Coord<f64>,
    fill: &'static str,
    shape: MarkerShape,
    label: String,
}

#[derive(Clone, Copy)]
enum MarkerShape {
    House,
    Circle,
    Square,
}

fn markers(svg: &mut Svg, scene: &Scene<'_>, lay: &Layout) {
    let u = lay.u;
    let several = scene.vehicles.len() > 1;
    let mut list = Vec::new();
    if let Some(h) = scene.home {
        list.push(Marker { at: lay.px(h), fill: style::HOME_FILL, shape: MarkerShape::House, label: "H".into() });
    }
    for e in &scene.ends {
        let suffix = if several { e.vehicle.to_string() } else { String::new() };
        list.push(Marker {
            at: lay.px(e.start),
            fill: style::START_FILL,
            shape: MarkerShape::Circle,
            label: format!("S{suffix}"),
        });
        list.push(Marker {
            at: lay.px(e.end),
            fill: style::END_FILL,
            shape: MarkerShape::Square,
            label: format!("E{suffix}"),
        });
    }
    let gap = MARKER_GAP_U * u;
    let mut placed: Vec<Coord<f64>> = Vec::new();
    svg.open_g(r#"class="markers""#);
    for m in &list {
        // Move a marker off one already drawn at (nearly) the same place, with a leader line.
        let mut at = m.at;
        let mut tries = 0;
        while tries < 8 && placed.iter().any(|p| (p.x - at.x).hypot(p.y - at.y) < gap) {
            at = Coord { x: at.x + gap * 0.8, y: at.y - gap * 0.8 };
            tries += 1;
        }
        if tries > 0 {
            svg.path(
                &path_data(&[m.at, at], false),
                &format!(r#"stroke="{}" stroke-width="{}" fill="none""#, m.fill, num(1.0 * u)),
            );
            svg.circle(m.at, 2.0 * u, &format!(r#"fill="{}""#, m.fill));
        }
        placed.push(at);
        marker(svg, m, at, u);
    }
    svg.close_g();
}

fn marker(svg: &mut Svg, m: &Marker, at: Coord<f64>, u: f64) {
    let s = MARKER_U * u;
    let attrs = format!(r#"fill="{}" stroke="{}" stroke-width="{}""#, m.fill, style::BACKGROUND, num(1.2 * u));
    match m.shape {
        MarkerShape::Circle => svg.circle(at, s, &attrs),
        MarkerShape::Square => svg.rect(at.x - s, at.y - s, 2.0 * s, 2.0 * s, &attrs),
        MarkerShape::House => svg.path(
            &path_data(
                &[
                    Coord { x: at.x, y: at.y - 1.25 * s },
                    Coord { x: at.x + s, y: at.y - 0.3 * s },
                    Coord { x: at.x + s, y: at.y + s },
                    Coord { x: at.x - s, y: at.y + s },
                    Coord { x: at.x - s, y: at.y - 0.3 * s },
                ],
                true,
            ),
            &attrs,
        ),
    }
    let f = if m.label.chars().count() > 1 { 0.95 * s } else { 1.25 * s };
    svg.text(at.x, at.y + 0.36 * f, f, r##"fill="#ffffff" text-anchor="middle" font-weight="bold""##, &m.label);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn picks_at_most_max_evenly() {
        assert_eq!(pick_evenly(5, 10), vec![0, 1, 2, 3, 4]);
        let p = pick_evenly(100, 10);
        assert_eq!(p.len(), 10);
        assert_eq!(p[0], 5);
        assert!(pick_evenly(0, 3).is_empty());
        assert!(pick_evenly(101, 10).len() <= 10);
    }

    #[test]
    fn halfway_of_an_l() {
        let pts = [Coord { x: 0.0, y: 0.0 }, Coord { x: 10.0, y: 0.0 }, Coord { x: 10.0, y: 10.0 }];
        let (p, d) = along(&pts, 0.5).unwrap();
        assert!((p.x - 10.0).abs() < 1e-9 && p.y.abs() < 1e-9);
        assert!((d.x - 1.0).abs() < 1e-9);
        assert!(along(&[Coord { x: 1.0, y: 1.0 }], 0.5).is_none());
    }
}
