//! The canvas: title band on top, map on the left, legend panel on the right, and the map
//! transform (local metres to pixels, north up, one scale for x and y).
//!
//! Every size on the canvas is a multiple of the unit `u`, which follows the canvas size (one
//! `u` is one pixel on a 1400 px wide canvas), so strokes and labels read the same at any field
//! size.

use crate::scene::Scene;
use crate::RenderOptions;
use geo::Coord;

/// Canvas width, in px, at which one unit is one pixel.
const UNIT_REF_PX: f64 = 1400.0;
/// Smallest unit, px: keeps hair lines visible on tiny canvases.
const MIN_UNIT_PX: f64 = 0.3;
/// Margin around everything, in units.
const MARGIN_U: f64 = 16.0;
/// Legend panel width, in units.
const LEGEND_W_U: f64 = 285.0;
/// Title band height, in units (two lines).
const TITLE_H_U: f64 = 58.0;
/// Inset of the map inside its box, in units: markers at the field's edge stay on the canvas.
const MAP_INSET_U: f64 = 14.0;
/// Height of one legend row, in units.
pub const LEGEND_ROW_U: f64 = 21.0;
/// Legend height besides its rows (heading, scale bar, north arrow), in units.
pub const LEGEND_EXTRA_U: f64 = 125.0;
/// Below this many pixels per spray width the swaths are too dense to draw one by one: spray
/// centre lines and turns would merge into a solid colour that hides the gaps between strips.
pub const MIN_SWATH_PX: f64 = 4.0;
/// The tallest automatic canvas, as a multiple of its width (a very long thin field).
const MAX_AUTO_ASPECT: f64 = 1.6;

/// Where things go on the canvas.
#[derive(Debug, Clone, PartialEq)]
pub struct Layout {
    /// Canvas width, px.
    pub w_px: u32,
    /// Canvas height, px.
    pub h_px: u32,
    /// Canvas width, px, as a number.
    pub w: f64,
    /// Canvas height, px, as a number.
    pub h: f64,
    /// The unit, px.
    pub u: f64,
    /// Map box: left, top, right, bottom, px.
    pub map: [f64; 4],
    /// Legend box: left, top, right, bottom, px.
    pub legend: [f64; 4],
    /// Title band: left, top, right, bottom, px.
    pub title: [f64; 4],
    /// Pixels per metre.
    pub scale: f64,
    /// Pixel position of the local point (bbox min x, bbox max y).
    origin_px: Coord<f64>,
    /// The local point drawn at `origin_px`.
    origin_m: Coord<f64>,
}

impl Layout {
    /// Lays out the canvas for `scene`.
    pub fn new(scene: &Scene<'_>, opts: &RenderOptions) -> Layout {
        let w = opts.width_px as f64;
        let u = match opts.height_px {
            Some(h) => (w.min(h as f64 * 1.4) / UNIT_REF_PX).max(MIN_UNIT_PX),
            None => (w / UNIT_REF_PX).max(MIN_UNIT_PX),
        };
        let m = MARGIN_U * u;
        let legend_w = LEGEND_W_U * u;
        let title_h = TITLE_H_U * u;
        let inset = MAP_INSET_U * u;
        let rows = crate::legend::entries(scene, false).len() as f64;
        let legend_h = (rows * LEGEND_ROW_U + LEGEND_EXTRA_U) * u;
        let bw = scene.bbox.width();
        let bh = scene.bbox.height();
        let avail_w = (w - legend_w - 3.0 * m - 2.0 * inset).max(1.0);
        let h = match opts.height_px {
            Some(h) => h as f64,
            None => {
                let map_h = (avail_w * bh / bw).clamp(legend_h - 2.0 * inset, MAX_AUTO_ASPECT * w);
                (title_h + m + map_h + 2.0 * inset + m).round().min(crate::MAX_SIDE_PX as f64)
            }
        };
        let avail_h = (h - title_h - 2.0 * m - 2.0 * inset).max(1.0);
        let scale = (avail_w / bw).min(avail_h / bh);
        let map = [m, title_h + m, m + avail_w + 2.0 * inset, h - m];
        // Centre the drawing in the map box.
        let draw_w = bw * scale;
        let draw_h = bh * scale;
        let origin_px =
            Coord { x: map[0] + inset + (avail_w - draw_w) / 2.0, y: map[1] + inset + (avail_h - draw_h) / 2.0 };
        let origin_m = Coord { x: scene.bbox.min().x, y: scene.bbox.max().y };
        let legend = [map[2] + m, title_h + m, w - m, h - m];
        let title = [m, m * 0.5, w - m, title_h];
        Layout { w_px: opts.width_px, h_px: h as u32, w, h, u, map, legend, title, scale, origin_px, origin_m }
    }

    /// True when single swaths can be drawn at this scale (see [`MIN_SWATH_PX`]).
    pub fn swaths_resolved(&self, scene: &Scene<'_>) -> bool {
        scene.width_m.is_none_or(|w| w * self.scale >= MIN_SWATH_PX)
    }

    /// Local metres to canvas pixels (y down).
    pub fn px(&self, c: Coord<f64>) -> Coord<f64> {
        Coord {
            x: self.origin_px.x + (c.x - self.origin_m.x) * self.scale,
            y: self.origin_px.y + (self.origin_m.y - c.y) * self.scale,
        }
    }

    /// Many points to pixels.
    pub fn pxs(&self, pts: &[Coord<f64>]) -> Vec<Coord<f64>> {
        pts.iter().map(|&c| self.px(c)).collect()
    }
}
