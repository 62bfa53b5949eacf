//! Swath rows in the sweep frame, and their grouping into sweepable cells.
//!
//! The swept region is tiled by horizontal bands of height R (the spray width), centred on the
//! region's y extent. In each band, every monotone cell contributes the x range of its part inside
//! the band; overlapping ranges are joined. Such a *covering interval* sprays every point of the
//! region in the band. Because the swept region is the sprayable region shrunk by R (headland
//! passes cover the rim), a band column that meets it lies wholly in the sprayable region: the
//! strip never leaves it, and the line keeps R/2 from its boundary.
//!
//! Rows of consecutive bands that overlap one-to-one are chained into one cell: a cell is a
//! maximal run that can be swept back and forth, i.e. the monotone cells of the exact
//! decomposition merged wherever the merged cell can still be swept at the swath's resolution.

use crate::decomp::MonotoneCell;
use crate::region::SmallObstacle;
use geo::Coord;

/// Spray pieces shorter than this are dropped, m: a nozzle cannot switch faster than the
/// aircraft covers a few centimetres, and a sliver this short sprays nothing useful.
pub const MIN_PIECE_M: f64 = 0.05;

/// One swath row: a straight line at height `y` of the sweep frame from `x0` to `x1`, sprayed on
/// the `pieces` (type A obstacles cut it).
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// Band index (0 at the bottom).
    pub band: usize,
    /// Centre line height.
    pub y: f64,
    /// Start of the covering interval.
    pub x0: f64,
    /// End of the covering interval.
    pub x1: f64,
    /// Sprayed sub-intervals, in increasing x.
    pub pieces: Vec<(f64, f64)>,
    /// Grid spacing when the row is made of grid points (the grid planner): every grid point of
    /// a piece is a waypoint. None for straight boustrophedon rows.
    pub step: Option<f64>,
}

/// A sweepable cell: rows of consecutive bands, bottom to top.
#[derive(Debug, Clone, PartialEq)]
pub struct RowCell {
    /// Its rows, bottom to top.
    pub rows: Vec<Row>,
}

/// Builds the rows of `cells` (sweep frame) for spray width `width`, cut around type A obstacles
/// (in the sweep frame). `clearance` is the distance the aircraft keeps from obstacles.
pub fn build_rows(cells: &[MonotoneCell], width: f64, type_a: &[SmallObstacle], clearance: f64) -> Vec<Row> {
    let (ymin, ymax) =
        cells.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), c| (lo.min(c.y_min()), hi.max(c.y_max())));
    if !(ymin.is_finite() && ymax.is_finite()) || ymax <= ymin || !(width > 0.0) {
        return vec![];
    }
    // Where the bands start changes how far rows overshoot the region at cell tops and bottoms,
    // which is sprayed twice (on the headland). Try a few phases, keep the least spray length.
    let h = ymax - ymin;
    let centred = 0.5 * ((h / width).ceil().max(1.0) * width - h);
    // (level: d in steps of R / (2 BAND_PHASES), total row length, rows); level 0 is centred.
    let mut tilings: Vec<(usize, f64, Vec<(usize, f64, f64, f64)>)> = Vec::new();
    // Where each tiling's bands start, and how many there are.
    let mut starts: Vec<(f64, usize)> = Vec::new();
    // Phases are offsets from the centred tiling, in pairs ±d, so that the set is the same when
    // the sweep frame is turned half a turn (the centred tiling is symmetric about the middle).
    for k in 0..=2 * BAND_PHASES {
        let level = (k + 1) / 2;
        let d = width * level as f64 / (2 * BAND_PHASES) as f64;
        let shift = centred + if k % 2 == 1 { d } else { -d };
        let y0 = ymin - shift.rem_euclid(width);
        let n = (((ymax - y0) / width).ceil().max(1.0)) as usize;
        // ±R/2 is one tiling: when its two phases start the bands at the very same height, the
        // ranges are those already found.
        let same = tilings.iter().zip(&starts).find(|(_, s)| **s == (y0, n)).map(|(t, _)| t.2.clone());
        starts.push((y0, n));
        let ranges = same.unwrap_or_else(|| band_ranges(cells, width, y0, n));
        let total: f64 = ranges.iter().map(|r| r.2 - r.1).sum();
        tilings.push((level, total, ranges));
    }
    let chosen = choose_phase(tilings);
    let Some(ranges) = chosen else { return vec![] };
    ranges
        .into_iter()
        .filter_map(|(j, x0, x1, blo)| {
            cut_around_small(j, blo + 0.5 * width, x0, x1, type_a, blo, blo + width, clearance)
        })
        .collect()
}

/// The rows of the phase to fly, from the tilings of `build_rows` (level 0, the centred one,
/// first). Shifted phases within [`PHASE_MIN_GAIN_M`] of the least length are candidates; the
/// smallest shift with one candidate is taken (or with two, at ±R/2: one tiling), and replaces
/// the centred phase only if it saves the gain. Every step is unchanged by turning the field
/// half a turn, which swaps +d and −d: a chain of replacements depended on the phases' order,
/// and a pair ±d of equal length has no choice between them that survives the turn (the
/// centred phase, or a larger shift, is taken instead).
fn choose_phase(tilings: Vec<(usize, f64, Vec<(usize, f64, f64, f64)>)>) -> Option<Vec<(usize, f64, f64, f64)>> {
    let mut tilings = tilings.into_iter();
    let (_, centred_total, centred) = tilings.next()?;
    let shifted: Vec<_> = tilings.collect();
    let least = shifted.iter().map(|t| t.1).fold(f64::INFINITY, f64::min);
    let candidate = |t: &(usize, f64, Vec<(usize, f64, f64, f64)>)| t.1 <= least + PHASE_MIN_GAIN_M;
    let pick = (1..=BAND_PHASES).find_map(|level| {
        let mut at = shifted.iter().filter(|t| t.0 == level && candidate(t));
        match (at.next(), at.next()) {
            (Some(t), None) => Some(t),
            (Some(t), Some(_)) if level == BAND_PHASES => Some(t), // ±R/2: the same tiling
            _ => None,
        }
    });
    match pick {
        Some(t) if t.1 < centred_total - PHASE_MIN_GAIN_M => Some(t.2.clone()),
        _ => Some(centred),
    }
}

/// The best shifted phase replaces the centred one only if it saves this much row length, m:
/// near-ties then keep the centred phase, so round-off (e.g. from rotating the field) cannot flip
/// the choice.
const PHASE_MIN_GAIN_M: f64 = 0.5;

/// Pairs of band phases (±d) tried besides the centred one, d up to R/2.
const BAND_PHASES: usize = 2;

/// Covering intervals (band, x0, x1, band bottom) of the bands of height `width` from `y0`.
fn band_ranges(cells: &[MonotoneCell], width: f64, y0: f64, n: usize) -> Vec<(usize, f64, f64, f64)> {
    let mut per_band: Vec<Vec<(f64, f64)>> = vec![Vec::new(); n];
    for c in cells {
        let jlo = (((c.y_min() - y0) / width).floor().max(0.0) as usize).min(n - 1);
        let jhi = (((c.y_max() - y0) / width).ceil().max(0.0) as usize).min(n);
        for (j, band) in per_band.iter_mut().enumerate().take(jhi).skip(jlo) {
            let blo = y0 + j as f64 * width;
            if let Some(r) = c.x_range_in_band(blo, blo + width) {
                band.push(r);
            }
        }
    }
    let mut out = Vec::new();
    for (j, mut ranges) in per_band.into_iter().enumerate() {
        ranges.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        let mut merged: Vec<(f64, f64)> = Vec::new();
        for r in ranges {
            match merged.last_mut() {
                Some(last) if r.0 <= last.1 => last.1 = last.1.max(r.1),
                _ => merged.push(r),
            }
        }
        let blo = y0 + j as f64 * width;
        out.extend(merged.into_iter().map(|(x0, x1)| (j, x0, x1, blo)));
    }
    out
}

/// The row of band `band` at height `y` over [x0, x1], with its spray pieces cut around the type
/// A obstacles. A row left with no piece is kept (it still belongs to its cell's area) and is
/// skipped in flight; None only for an empty interval.
#[allow(clippy::too_many_arguments)]
pub fn cut_around_small(
    band: usize,
    y: f64,
    x0: f64,
    x1: f64,
    type_a: &[SmallObstacle],
    blo: f64,
    bhi: f64,
    clearance: f64,
) -> Option<Row> {
    let blocked = blocked_by_small(type_a, blo, bhi, y, clearance);
    let pieces = subtract(x0, x1, &blocked);
    (x1 > x0).then_some(Row { band, y, x0, x1, pieces, step: None })
}

/// x ranges of the row at `y` (band `blo..bhi`) where the spray would cover a type A obstacle
/// or the aircraft would come closer than the clearance to it.
fn blocked_by_small(type_a: &[SmallObstacle], blo: f64, bhi: f64, y: f64, clearance: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for a in type_a {
        // The strip covers the obstacle where the band's column meets its outline.
        if let Some(r) = polygon_x_range_in_band(&a.polygon.exterior().0, blo, bhi) {
            out.push(r);
        }
        // The aircraft keeps the clearance from the enclosing circle.
        let rr = a.radius + clearance;
        let dy = (y - a.centre.y).abs();
        if dy < rr {
            let dx = (rr * rr - dy * dy).sqrt();
            out.push((a.centre.x - dx, a.centre.x + dx));
        }
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    out
}

/// x range of the part of a closed ring between y = blo and y = bhi (hull of the clipped ring).
pub fn polygon_x_range_in_band(ring: &[Coord<f64>], blo: f64, bhi: f64) -> Option<(f64, f64)> {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for w in ring.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (ya, yb) = (a.y.min(b.y), a.y.max(b.y));
        if yb < blo || ya > bhi {
            continue;
        }
        // Clip the edge to the band and take its x extent.
        let clip = |y: f64| -> f64 {
            if b.y == a.y {
                a.x
            } else {
                a.x + (b.x - a.x) * ((y - a.y) / (b.y - a.y)).clamp(0.0, 1.0)
            }
        };
        let (t0, t1) = (ya.max(blo), yb.min(bhi));
        for x in [clip(t0), clip(t1)] {
            lo = lo.min(x);
            hi = hi.max(x);
        }
        if b.y == a.y {
            lo = lo.min(a.x.min(b.x));
            hi = hi.max(a.x.max(b.x));
        }
    }
    (lo <= hi).then_some((lo, hi))
}

/// [x0, x1] minus the sorted `blocked` ranges, keeping pieces of at least MIN_PIECE_M.
fn subtract(x0: f64, x1: f64, blocked: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    let mut start = x0;
    for &(b0, b1) in blocked {
        if b1 <= start || b0 >= x1 {
            continue;
        }
        if b0 > start {
            out.push((start, b0));
        }
        start = start.max(b1);
    }
    if start < x1 {
        out.push((start, x1));
    }
    out.retain(|p| p.1 - p.0 >= MIN_PIECE_M);
    out
}

/// Groups rows into sweepable cells: a row joins the cell of the row below when each is the
/// other's only overlapping neighbour.
pub fn chain_rows(rows: Vec<Row>) -> Vec<RowCell> {
    let n = rows.len();
    // Rows are sorted by band then x; find each band's slice.
    let mut band_start: Vec<usize> = Vec::new();
    let nbands = rows.last().map(|r| r.band + 1).unwrap_or(0);
    let mut idx = 0;
    for b in 0..=nbands {
        while idx < n && rows[idx].band < b {
            idx += 1;
        }
        band_start.push(idx);
    }
    let slice = |b: usize| band_start[b]..band_start[b + 1];
    let overlaps = |a: &Row, b: &Row| a.x1.min(b.x1) - a.x0.max(b.x0) > 0.0;
    let mut up: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut down: Vec<Vec<usize>> = vec![Vec::new(); n];
    for b in 0..nbands.saturating_sub(1) {
        for i in slice(b) {
            for j in slice(b + 1) {
                if overlaps(&rows[i], &rows[j]) {
                    up[i].push(j);
                    down[j].push(i);
                }
            }
        }
    }
    let mut cell_of = vec![usize::MAX; n];
    let mut cells: Vec<Vec<usize>> = Vec::new();
    for i in 0..n {
        let joined = match down[i].as_slice() {
            [d] if up[*d].len() == 1 => Some(cell_of[*d]),
            _ => None,
        };
        let c = joined.unwrap_or_else(|| {
            cells.push(Vec::new());
            cells.len() - 1
        });
        cell_of[i] = c;
        cells[c].push(i);
    }
    let mut rows: Vec<Option<Row>> = rows.into_iter().map(Some).collect();
    cells.into_iter().map(|ids| RowCell { rows: ids.into_iter().filter_map(|i| rows[i].take()).collect() }).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::decomp::decompose;
    use geo::{LineString, MultiPolygon, Polygon};

    fn square(s: f64) -> MultiPolygon<f64> {
        let pts = vec![(0.0, 0.0), (s, 0.0), (s, s), (0.0, s), (0.0, 0.0)];
        MultiPolygon::new(vec![Polygon::new(
            LineString::from(pts.into_iter().map(|(x, y)| Coord { x, y }).collect::<Vec<_>>()),
            vec![],
        )])
    }

    #[test]
    fn square_rows_tile_it() {
        let cells = decompose(&square(20.0));
        let rows = build_rows(&cells, 5.0, &[], 0.0);
        assert_eq!(rows.len(), 4);
        assert!((rows[0].y - 2.5).abs() < 1e-9);
        assert!(rows.iter().all(|r| r.x0 == 0.0 && r.x1 == 20.0));
        let rc = chain_rows(rows);
        assert_eq!(rc.len(), 1);
    }

    #[test]
    fn small_obstacle_cuts_the_row() {
        let cells = decompose(&square(20.0));
        let a = SmallObstacle {
            polygon: crate::region::circle_polygon(Coord { x: 10.0, y: 2.5 }, 1.0),
            centre: Coord { x: 10.0, y: 2.5 },
            radius: 1.0,
        };
        let rows = build_rows(&cells, 5.0, &[a], 0.5);
        assert_eq!(rows[0].pieces.len(), 2);
        assert!(rows[0].pieces[0].1 < 9.0 && rows[0].pieces[1].0 > 11.0);
        assert_eq!(rows[1].pieces.len(), 1);
    }
}
