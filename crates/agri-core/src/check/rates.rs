//! The applied rate against a prescription: every spray line's strip (its width, flat ends)
//! adds its rate to the cells of a square grid whose centres it covers, and each cell's sum is
//! compared with the rate the prescription sets there. The figures per zone and in all: the mean
//! absolute rate error, the share of the area within ±10 % of its rate (in all, and of the area
//! sprayed exactly once, overlap reported apart), and the share sprayed at all.

use crate::error::{AgriError, Result};
use crate::prescription::{OutsideZones, Prescription};
use crate::Field;
use geo::{BoundingRect, Coord, MultiPolygon};

/// Default grid cell, m: a metre, finer than any boom section or nozzle spacing matters for.
pub const DEFAULT_RATE_CELL_M: f64 = 1.0;

/// Most grid cells: 5 × 10⁸ (a field of 50,000 ha at 1 m, 2 GB of counters); beyond it the cell
/// must be coarser.
pub const MAX_RATE_CELLS: f64 = 5e8;

/// A cell is within tolerance when |applied − prescribed| ≤ this share of the prescribed rate.
pub const RATE_TOLERANCE: f64 = 0.10;

/// One spray line as the rate check reads it.
#[derive(Debug, Clone, PartialEq)]
pub struct RateLine {
    /// Its vertices, local metres.
    pub points: Vec<Coord<f64>>,
    /// Its strip's width, m.
    pub width_m: f64,
    /// The rate it applies, litres per hectare.
    pub rate_l_ha: f64,
}

/// The figures of one zone (or of the area outside every zone, or of all).
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ZoneRateReport {
    /// The zone's name, `outside`, or `all`.
    pub name: String,
    /// The prescribed rate, litres per hectare (`all`: the area-weighted mean).
    pub rate_l_ha: f64,
    /// Area of its cells, m² (the zone's part of the field's sprayable area, to the grid).
    pub area_m2: f64,
    /// Mean of |applied − prescribed| over its cells, litres per hectare.
    pub mean_abs_error_l_ha: f64,
    /// Share of its area whose applied rate is within ±10 % of its rate (exactly 0 at rate 0), %.
    pub within_10pct: f64,
    /// The same share over the part sprayed exactly once (by one strip), %; 100 when none is.
    pub within_10pct_sprayed_once: f64,
    /// Share of its area sprayed at all, %.
    pub sprayed_pct: f64,
    /// Share of its area sprayed more than once, %.
    pub overlap_pct: f64,
}

/// The rate check's report.
#[derive(Debug, Clone, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RateReport {
    /// The grid cell, m.
    pub cell_m: f64,
    /// One row per zone in the prescription's order, then `outside` (when the field has area
    /// outside every zone).
    pub zones: Vec<ZoneRateReport>,
    /// Every cell together.
    pub all: ZoneRateReport,
    /// The volume the lines spray, litres: Σ length × width × rate.
    pub planned_l: f64,
    /// The volume the prescription asks for over the sprayable area, litres: Σ area × rate.
    pub prescribed_l: f64,
}

#[derive(Default, Clone)]
struct Acc {
    rate_sum: f64,
    n: u64,
    abs_err: f64,
    within: u64,
    once: u64,
    once_within: u64,
    sprayed: u64,
    overlap: u64,
}

impl Acc {
    fn add(&mut self, prescribed: f64, applied: f64, count: u16) {
        self.n += 1;
        self.rate_sum += prescribed;
        self.abs_err += (applied - prescribed).abs();
        let ok = (applied - prescribed).abs() <= RATE_TOLERANCE * prescribed + 1e-9;
        self.within += u64::from(ok);
        if count == 1 {
            self.once += 1;
            self.once_within += u64::from(ok);
        }
        self.sprayed += u64::from(count > 0);
        self.overlap += u64::from(count > 1);
    }

    fn report(&self, name: &str, rate: Option<f64>, cell_m: f64) -> ZoneRateReport {
        let n = self.n.max(1) as f64;
        let pct = |k: u64, of: u64| if of == 0 { 100.0 } else { 100.0 * k as f64 / of as f64 };
        ZoneRateReport {
            name: name.to_string(),
            rate_l_ha: rate.unwrap_or(self.rate_sum / n),
            area_m2: self.n as f64 * cell_m * cell_m,
            mean_abs_error_l_ha: self.abs_err / n,
            within_10pct: pct(self.within, self.n),
            within_10pct_sprayed_once: pct(self.once_within, self.once),
            sprayed_pct: if self.n == 0 { 0.0 } else { pct(self.sprayed, self.n) },
            overlap_pct: if self.n == 0 { 0.0 } else { pct(self.overlap, self.n) },
        }
    }
}

/// The x-intervals where the horizontal line y crosses into the polygons `mp` (even-odd).
fn row_intervals(mp: &MultiPolygon<f64>, y: f64) -> Vec<(f64, f64)> {
    let mut xs = Vec::new();
    for p in &mp.0 {
        for ring in std::iter::once(p.exterior()).chain(p.interiors()) {
            for e in ring.0.windows(2) {
                let (a, b) = (e[0], e[1]);
                if (a.y <= y) != (b.y <= y) {
                    xs.push(a.x + (y - a.y) / (b.y - a.y) * (b.x - a.x));
                }
            }
        }
    }
    xs.sort_by(f64::total_cmp);
    xs.chunks_exact(2).map(|c| (c[0], c[1])).collect()
}

/// Checks the applied rate of `lines` over the sprayable area of `field` (as given, before the
/// prescription's own no-spray zones) against `rx`, the area outside every zone at
/// `outside_l_ha` or, with [`OutsideZones::Skip`], at 0, on a grid of `cell_m`.
///
/// # Errors
///
/// [`AgriError::InvalidOptions`] for a cell that is not positive or makes more than
/// [`MAX_RATE_CELLS`] cells; the checker's errors on a field it cannot read.
pub fn check_rates(
    field: &Field,
    lines: &[RateLine],
    rx: &Prescription,
    outside: OutsideZones,
    outside_l_ha: f64,
    cell_m: f64,
) -> Result<RateReport> {
    if !(cell_m.is_finite() && cell_m > 0.0) {
        return Err(AgriError::option("cell", format!("must be a positive number of metres, got {cell_m}")));
    }
    let area = super::sprayable_area(field)?;
    let Some(bb) = area.bounding_rect() else { return Ok(RateReport { cell_m, ..Default::default() }) };
    let (nx, ny) = (((bb.max().x - bb.min().x) / cell_m).ceil(), ((bb.max().y - bb.min().y) / cell_m).ceil());
    if nx * ny > MAX_RATE_CELLS {
        return Err(AgriError::option(
            "cell",
            format!("{cell_m} m makes {:.0} cells, more than {MAX_RATE_CELLS:e}: choose a coarser cell", nx * ny),
        ));
    }
    let (nx, ny) = (nx as usize + 1, ny as usize + 1);
    let (x0, y0) = (bb.min().x, bb.min().y);
    let centre = |i: usize, j: usize| Coord { x: x0 + (i as f64 + 0.5) * cell_m, y: y0 + (j as f64 + 0.5) * cell_m };
    let mut applied = vec![0.0f32; nx * ny];
    let mut count = vec![0u16; nx * ny];
    let mut planned_l = 0.0;
    for l in lines {
        let h = l.width_m / 2.0;
        for w in l.points.windows(2) {
            let (a, b) = (w[0], w[1]);
            let len = crate::geom::dist(a, b);
            if len <= 0.0 {
                continue;
            }
            planned_l += len * l.width_m * l.rate_l_ha / 1e4;
            let u = Coord { x: (b.x - a.x) / len, y: (b.y - a.y) / len };
            let (ylo, yhi) = (a.y.min(b.y) - h, a.y.max(b.y) + h);
            let j0 = (((ylo - y0) / cell_m) - 0.5).floor().max(0.0) as usize;
            let j1 = ((((yhi - y0) / cell_m) - 0.5).ceil().max(0.0) as usize).min(ny - 1);
            for j in j0..=j1 {
                let dy = centre(0, j).y - a.y;
                // along = dx·ux + dy·uy in [0, len); across = ux·dy − uy·dx in [−h, h].
                let mut lo = f64::NEG_INFINITY;
                let mut hi = f64::INFINITY;
                let mut slab = |c: f64, k: f64, from: f64, to: f64| {
                    // from ≤ c·dx + k ≤ to
                    if c.abs() < 1e-12 {
                        if k < from || k > to {
                            lo = f64::INFINITY;
                        }
                    } else {
                        let (p, q) = ((from - k) / c, (to - k) / c);
                        lo = lo.max(p.min(q));
                        hi = hi.min(p.max(q));
                    }
                };
                slab(u.x, dy * u.y, 0.0, len - 1e-9);
                slab(-u.y, u.x * dy, -h, h);
                if lo > hi {
                    continue;
                }
                let (xa, xb) = (a.x + lo, a.x + hi);
                let i0 = ((xa - x0) / cell_m - 0.5).ceil().max(0.0) as usize;
                let i1f = ((xb - x0) / cell_m - 0.5).floor();
                if i1f < 0.0 {
                    continue;
                }
                let i1 = (i1f as usize).min(nx - 1);
                for i in i0..=i1 {
                    let k = j * nx + i;
                    applied[k] += l.rate_l_ha as f32;
                    count[k] = count[k].saturating_add(1);
                }
            }
        }
    }
    let n_rows = rx.zones().len() + 1;
    let mut accs = vec![Acc::default(); n_rows];
    let mut all = Acc::default();
    let out_rate = match outside {
        OutsideZones::Rate => outside_l_ha,
        OutsideZones::Skip => 0.0,
    };
    let mut prescribed_l = 0.0;
    for j in 0..ny {
        let y = centre(0, j).y;
        for (xa, xb) in row_intervals(&area, y) {
            let i0 = ((xa - x0) / cell_m - 0.5).ceil().max(0.0) as usize;
            let i1f = ((xb - x0) / cell_m - 0.5).floor();
            if i1f < 0.0 {
                continue;
            }
            for i in i0..=(i1f as usize).min(nx - 1) {
                let c = centre(i, j);
                let z = rx.zone_at(c);
                let (row, rate) = match z {
                    Some(z) => (z, rx.zones()[z].rate_l_ha),
                    None => (n_rows - 1, out_rate),
                };
                let k = j * nx + i;
                let a = f64::from(applied[k]);
                accs[row].add(rate, a, count[k]);
                all.add(rate, a, count[k]);
                prescribed_l += rate * cell_m * cell_m / 1e4;
            }
        }
    }
    let mut zones: Vec<ZoneRateReport> =
        rx.zones().iter().zip(&accs).map(|(z, a)| a.report(&z.name, Some(z.rate_l_ha), cell_m)).collect();
    if accs[n_rows - 1].n > 0 {
        zones.push(accs[n_rows - 1].report("outside", Some(out_rate), cell_m));
    }
    Ok(RateReport { cell_m, zones, all: all.report("all", None, cell_m), planned_l, prescribed_l })
}
