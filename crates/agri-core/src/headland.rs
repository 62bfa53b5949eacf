//! Headland passes: closed loops flown first along the rim of the sweepable region, each one
//! spray width further in, so that the slivers straight swaths leave along slanted edges are
//! sprayed. Loop k runs at R/2 + kR from the rim (the strip covers [kR, (k+1)R]); swaths then
//! cover the region shrunk by N·R.

use crate::region::offset;
use geo::{Coord, LineString, MultiPolygon};

/// Loops are laid this much further in than R/2 + kR, m: the offset approximates arcs by chords
/// whose sagitta (< 3 mm at R = 5 m) would otherwise put the strip's edge over the rim.
const LOOP_MARGIN_M: f64 = 0.005;

/// The swept region is shrunk this much more than N·R, m, for the same reason.
const SWATH_MARGIN_M: f64 = 0.01;

/// Headland loops (each a closed ring, first point = last) from outermost in, and the region
/// left for swaths.
pub fn headland(sweepable: &MultiPolygon<f64>, width: f64, passes: u32) -> (Vec<LineString<f64>>, MultiPolygon<f64>) {
    let mut loops = Vec::new();
    for k in 0..passes {
        let d = width / 2.0 + k as f64 * width + LOOP_MARGIN_M;
        let inner = offset(sweepable, -d);
        for r in crate::geom::rings(&inner) {
            if r.0.len() >= 4 {
                loops.push(r.clone());
            }
        }
    }
    let swath_region = offset(sweepable, -(passes.max(1) as f64 * width + SWATH_MARGIN_M));
    (loops, swath_region)
}

/// The loop re-started at the midpoint of its edge nearest to `from` (so that the seam lies on a
/// straight stretch and the strip's flat ends meet without a gap), as an open polyline that ends
/// where it starts.
pub fn loop_from(ring: &LineString<f64>, from: Coord<f64>) -> Vec<Coord<f64>> {
    let pts = &ring.0;
    let n = pts.len().saturating_sub(1);
    if n < 2 {
        return pts.clone();
    }
    let mut best = (f64::INFINITY, 0usize);
    for i in 0..n {
        let m = mid(pts[i], pts[i + 1]);
        let d = crate::geom::dist(m, from);
        if d < best.0 {
            best = (d, i);
        }
    }
    let i = best.1;
    let start = mid(pts[i], pts[i + 1]);
    let mut out = Vec::with_capacity(n + 2);
    out.push(start);
    for k in 1..=n {
        out.push(pts[(i + k) % n]);
    }
    out.push(start);
    out.dedup();
    out
}

fn mid(a: Coord<f64>, b: Coord<f64>) -> Coord<f64> {
    Coord { x: 0.5 * (a.x + b.x), y: 0.5 * (a.y + b.y) }
}
