//! # agri-render: pictures of a spray plan
//!
//! Draws a field and a plan (any plan GeoJSON that follows the output contract, read with
//! [`agri_core::io::plan_in::parse_plan_geojson`]) to scale, north up, in local metres: the field
//! boundary, type A and type B obstacles with their clearance ring, no-spray zones, the
//! decomposition cells (light fills, numbered), the sprayed strips as translucent bands of the
//! true spray width (gaps and overlaps show), spray lines, turns and transits with sparse
//! direction-of-flight arrows, home / start / end markers, a prescription's zones coloured by
//! rate ([`zones`]), one colour per vehicle when there are
//! several, a legend, a scale bar, a north arrow and a title line with the summary.
//!
//! The SVG is written by hand with deterministic number formatting; the PNG is the same SVG
//! rasterised by resvg, with the system fonts (DejaVu Sans preferred) for its text.
//!
//! Stages: [`scene`] (what is shown, in metres) → [`layout`] (canvas, map transform) → [`draw`]
//! (map layers) and [`legend`] (title, legend, scale bar) → [`svg`] text → [`png`].

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod draw;
pub mod layout;
pub mod legend;
pub mod png;
pub mod scene;
pub mod style;
pub mod svg;
pub mod zones;

use agri_core::field::{Field, LocalFrame};
use agri_core::io::plan_in::PlanDoc;
use agri_core::{AgriError, Result};
use std::path::Path;

/// Default canvas width, px: a picture that reads well on a laptop screen.
pub const DEFAULT_WIDTH_PX: u32 = 1600;
/// Largest canvas side accepted, px (a PNG of 8192² is 256 MiB of pixels).
pub const MAX_SIDE_PX: u32 = 8192;
/// Smallest canvas side accepted, px: below it the legend cannot be read.
pub const MIN_SIDE_PX: u32 = 200;

/// Output format of a picture.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// SVG text.
    Svg,
    /// PNG image.
    Png,
}

impl Format {
    /// The format named by a file's extension (`.svg` or `.png`, any case).
    pub fn from_path(path: &Path) -> Result<Format> {
        if path.as_os_str() == "-" {
            // Standard output: SVG, which is text.
            return Ok(Format::Svg);
        }
        let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("svg") => Ok(Format::Svg),
            Some("png") => Ok(Format::Png),
            _ => Err(AgriError::option(
                "output",
                format!("{}: the picture's file name must end in .svg or .png", path.display()),
            )),
        }
    }
}

/// Options of a picture.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct RenderOptions {
    /// Canvas width, px.
    pub width_px: u32,
    /// Canvas height, px; `None`: from the field's shape.
    pub height_px: Option<u32>,
    /// Clearance ring drawn around obstacles, m. Default 1.
    pub clearance_m: f64,
    /// Spray width for spray lines that carry none and for the type A / B rule; `None`: the plan's.
    pub width_m: Option<f64>,
    /// First title line (e.g. the field's name); `None`: "Spray plan".
    pub title: Option<String>,
    /// A prescription's zones, coloured by rate ([`zones::views`]). Default none.
    pub zones: Vec<zones::ZoneView>,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            width_px: DEFAULT_WIDTH_PX,
            height_px: None,
            clearance_m: 1.0,
            width_m: None,
            title: None,
            zones: vec![],
        }
    }
}

fn check_side(name: &str, v: u32) -> Result<()> {
    if !(MIN_SIDE_PX..=MAX_SIDE_PX).contains(&v) {
        return Err(AgriError::option(name, format!("{v} px is outside {MIN_SIDE_PX}..={MAX_SIDE_PX}")));
    }
    Ok(())
}

/// Draws `plan` over `field` as SVG text. `frame` is the field's (it maps the plan's `home`).
pub fn render_svg(field: &Field, plan: &PlanDoc, frame: &LocalFrame, opts: &RenderOptions) -> Result<String> {
    check_side("width", opts.width_px)?;
    if let Some(h) = opts.height_px {
        check_side("height", h)?;
    }
    let scene = scene::build(field, plan, frame, opts)?;
    let lay = layout::Layout::new(&scene, opts);
    let mut svg = svg::Svg::new(lay.w_px, lay.h_px);
    svg.rect(0.0, 0.0, lay.w, lay.h, r##"fill="#ffffff""##);
    draw::map(&mut svg, &scene, &lay);
    svg.open_g(r#"class="title""#);
    legend::title(&mut svg, &scene, &lay, opts.title.as_deref());
    svg.close_g();
    svg.open_g(r#"class="legend""#);
    legend::legend(&mut svg, &scene, &lay);
    svg.close_g();
    Ok(svg.finish())
}

/// Draws `plan` over `field` in `format`: SVG text or PNG bytes.
pub fn render_bytes(
    field: &Field,
    plan: &PlanDoc,
    frame: &LocalFrame,
    format: Format,
    opts: &RenderOptions,
) -> Result<Vec<u8>> {
    let svg = render_svg(field, plan, frame, opts)?;
    match format {
        Format::Svg => Ok(svg.into_bytes()),
        Format::Png => png::svg_to_png(&svg),
    }
}
