//! `agri-cli render`: a picture (SVG or PNG) of a plan over its field.

use crate::common::{read_field, read_text, write_atomic};
use agri_core::field::FieldInput;
use agri_core::io::plan_in::parse_plan_geojson;
use agri_render::{render_bytes, Format, RenderOptions};
use anyhow::{Context, Result};
use clap::Args;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Options of `render`.
#[derive(Args, Debug)]
pub struct RenderArgs {
    /// Field file (GeoJSON).
    pub field: PathBuf,
    /// Plan file (GeoJSON), ours or any that follows the output contract.
    pub plan: PathBuf,
    /// Output picture: `.svg` or `.png` (written atomically); `-` writes SVG to standard output.
    #[arg(short, long)]
    pub output: PathBuf,
    /// Canvas width, pixels.
    #[arg(long, default_value_t = agri_render::DEFAULT_WIDTH_PX)]
    pub width: u32,
    /// Canvas height, pixels (default: from the field's shape).
    #[arg(long)]
    pub height: Option<u32>,
    /// Clearance ring drawn around obstacles, m.
    #[arg(long, default_value_t = 1.0)]
    pub clearance: f64,
    /// Spray width for spray lines that carry none, m (default: the plan's `width_m`).
    #[arg(long)]
    pub spray_width: Option<f64>,
    /// Title line (default: the field's `properties.name`, else the field file's name).
    #[arg(long)]
    pub title: Option<String>,
    /// A prescription map (GeoJSON, Shapefile, ISOXML task): its zones drawn coloured by rate.
    #[arg(long)]
    pub prescription: Option<PathBuf>,
    /// How the prescription file is read (its rate attribute, product density, ISOXML task).
    #[command(flatten)]
    pub rx_file: crate::rx_args::RxFileArgs,
}

/// Render options with the title taken from the field file's name (`fields/a.geojson` gives `a`).
pub fn default_options(field_path: &Path) -> RenderOptions {
    let mut o = RenderOptions::default();
    o.title = field_path.file_stem().map(|s| s.to_string_lossy().into_owned());
    o
}

/// Draws the plan GeoJSON `plan_text` over the field `input` and writes it atomically to `out`
/// (`.svg` or `.png`, by its extension). For `agri-cli plan --render FILE` as well as `render`.
pub fn render_to_file(input: &FieldInput, plan_text: &str, out: &Path, opts: &RenderOptions) -> Result<()> {
    let format = Format::from_path(out)?;
    let doc = parse_plan_geojson(plan_text, &input.frame).context("the plan")?;
    let bytes = render_bytes(&input.field, &doc, &input.frame, format, opts)?;
    if format == Format::Png && !agri_render::png::fonts_available() {
        crate::info!("agri-cli: warning: no system fonts found, the PNG has no text (install fonts-dejavu-core)");
    }
    write_atomic(out, &bytes)
}

/// Runs `render`.
pub fn run(a: RenderArgs) -> Result<ExitCode> {
    // A wrong extension is reported before any file is read.
    Format::from_path(&a.output)?;
    let input = read_field(&a.field, None)?;
    let text = read_text(&a.plan)?;
    let mut opts = default_options(&a.field);
    if let Some(n) = input.name.as_ref().filter(|n| !n.trim().is_empty()) {
        opts.title = Some(n.clone());
    }
    opts.width_px = a.width;
    opts.height_px = a.height;
    opts.clearance_m = a.clearance;
    opts.width_m = a.spray_width;
    if a.title.is_some() {
        opts.title = a.title;
    }
    a.rx_file.check_used(a.prescription.as_deref())?;
    if let Some(path) = &a.prescription {
        opts.zones = agri_render::zones::views(&a.rx_file.read(path, &input.frame)?);
    }
    render_to_file(&input, &text, &a.output, &opts).with_context(|| a.plan.display().to_string())?;
    Ok(ExitCode::SUCCESS)
}

#[cfg(test)]
mod tests {
    use super::*;
    use agri_core::field::{Field, LocalFrame};
    use agri_core::io::plan_geojson::plan_geojson_text;
    use agri_core::{plan, PlanConfig};
    use geo::{LineString, MultiPolygon, Polygon};

    fn input() -> FieldInput {
        let ring = LineString::from(vec![(0.0, 0.0), (80.0, 0.0), (80.0, 50.0), (0.0, 50.0), (0.0, 0.0)]);
        let field = Field {
            boundary: MultiPolygon::new(vec![Polygon::new(ring, vec![])]),
            obstacles: vec![],
            no_spray: vec![],
            sensitive: vec![],
        };
        FieldInput { field, frame: LocalFrame::Local, name: None, warnings: vec![] }
    }

    #[test]
    fn plan_text_renders_to_svg_and_png_files() {
        let inp = input();
        let p = plan(&inp.field, &PlanConfig::new(5.0)).unwrap();
        let text = plan_geojson_text(&p, &inp.frame);
        let dir = tempfile::tempdir().unwrap();
        let mut opts = default_options(Path::new("fields/rect_0p4ha.geojson"));
        assert_eq!(opts.title.as_deref(), Some("rect_0p4ha"));
        opts.width_px = 700;
        opts.height_px = Some(500);
        let svg = dir.path().join("p.svg");
        render_to_file(&inp, &text, &svg, &opts).unwrap();
        let s = std::fs::read_to_string(&svg).unwrap();
        assert!(s.starts_with("<svg") && s.trim_end().ends_with("</svg>"));
        assert!(s.contains("rect_0p4ha") && s.contains("coverage"));
        let png = dir.path().join("p.png");
        render_to_file(&inp, &text, &png, &opts).unwrap();
        let b = std::fs::read(&png).unwrap();
        assert_eq!(&b[1..4], b"PNG");
        let be = |i: usize| u32::from_be_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
        assert_eq!((be(16), be(20)), (700, 500), "IHDR width and height");
        // No file is left behind on error: a wrong extension is refused.
        let bad = dir.path().join("p.jpg");
        assert!(render_to_file(&inp, &text, &bad, &opts).is_err());
        assert!(!bad.exists());
    }
}
