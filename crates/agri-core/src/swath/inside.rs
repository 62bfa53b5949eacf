//! Rows without headland passes: in each band, the x ranges where the band's whole column lies
//! inside the sweepable region and clear of every obstacle grown by the clearance. The strip then
//! never leaves the region, and swaths reach as far toward the rim as the slant of the edge lets
//! them (the slivers left along slanted edges are what headland passes are for).

use super::rows::{cut_around_small, Row};
use crate::region::SmallObstacle;
use geo::{Contains, Coord, MultiPolygon, Point};

/// Bands keep this far inside the region's lowest and highest points, m, so that a horizontal
/// edge there does not count as crossing the band.
const BAND_INSET_M: f64 = 1e-6;

/// Rows of `region` (sweep frame) for spray width `width`, kept out of `keep_out`.
pub fn rows_inside(
    region: &MultiPolygon<f64>,
    keep_out: &MultiPolygon<f64>,
    width: f64,
    type_a: &[SmallObstacle],
    clearance: f64,
) -> Vec<Row> {
    let mut edges: Vec<(Coord<f64>, Coord<f64>)> =
        crate::geom::ring_edges(region).chain(crate::geom::ring_edges(keep_out)).collect();
    edges.retain(|(a, b)| a.x.is_finite() && a.y.is_finite() && b.x.is_finite() && b.y.is_finite());
    let (ymin, ymax) = crate::geom::ring_edges(region)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), (a, _)| (lo.min(a.y), hi.max(a.y)));
    if !(ymin.is_finite() && ymax > ymin) || !(width > 0.0) {
        return vec![];
    }
    edges.sort_by(|a, b| a.0.y.min(a.1.y).total_cmp(&b.0.y.min(b.1.y)));
    // Bands lie inside the region's y extent (a band that sticks out of it is blocked along its
    // whole length by the edge it crosses): the first touches the bottom, the last the top, and
    // the ones between are spread evenly, overlapping a little where the height is not a
    // multiple of R.
    let h = ymax - ymin - 2.0 * BAND_INSET_M;
    if h < width {
        return vec![];
    }
    let n = ((h / width) - 1e-9).ceil().max(1.0) as usize;
    let step = if n > 1 { (h - width) / (n - 1) as f64 } else { 0.0 };
    let y0 = ymin + BAND_INSET_M;
    let mut active: Vec<usize> = Vec::new();
    let mut next = 0;
    let mut rows = Vec::new();
    for j in 0..n {
        let (blo, bhi) = (y0 + j as f64 * step, y0 + j as f64 * step + width);
        let y = 0.5 * (blo + bhi);
        while next < edges.len() && edges[next].0.y.min(edges[next].1.y) <= bhi {
            active.push(next);
            next += 1;
        }
        active.retain(|&e| edges[e].0.y.max(edges[e].1.y) >= blo);
        let mut blocked: Vec<(f64, f64)> = active
            .iter()
            .filter_map(|&e| {
                let (a, b) = edges[e];
                super::rows::polygon_x_range_in_band(&[a, b], blo, bhi)
            })
            .collect();
        blocked.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut merged: Vec<(f64, f64)> = Vec::new();
        for r in blocked {
            match merged.last_mut() {
                Some(l) if r.0 <= l.1 => l.1 = l.1.max(r.1),
                _ => merged.push(r),
            }
        }
        for w in merged.windows(2) {
            let (g0, g1) = (w[0].1, w[1].0);
            if g1 - g0 <= super::rows::MIN_PIECE_M {
                continue;
            }
            let mid = Point::new(0.5 * (g0 + g1), y);
            if region.contains(&mid) && !keep_out.contains(&mid) {
                if let Some(row) = cut_around_small(j, y, g0, g1, type_a, blo, bhi, clearance) {
                    rows.push(row);
                }
            }
        }
    }
    rows
}
