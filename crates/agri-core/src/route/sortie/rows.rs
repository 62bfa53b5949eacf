//! What the rewritten work orders (`fold`, `bands`) share: how the limits read for them, the
//! cut every tank's worth of spray makes, simulated along an order, and how a back-and-forth of
//! straight rows is recognised in a path.

use super::{Limits, MAX_SORTIES};
use crate::geom::dist;
use crate::path::timing::Speeds;
use crate::path::{Segment, SegmentKind};
use geo::Coord;

/// Rows count as parallel when their directions' dot product is beyond this.
pub(super) const PARALLEL_DOT: f64 = 0.999_999;

/// Relative tolerance of the spacing between neighbouring rows (the spray width).
pub(super) const SPACING_REL: f64 = 1e-3;

/// What a rewritten work order is planned with: the spray a tank holds, m, and the flight time
/// a sortie has beside a tank's spraying, s; `None` without a tank and a battery both, with no
/// spare flight time, or with a width of 0.
pub(super) fn tank_and_spare(lim: &Limits, speeds: &Speeds, width: f64) -> Option<(f64, f64)> {
    if !(lim.tank_l.is_finite() && lim.flight_s.is_finite() && lim.l_per_m > 0.0 && width > 0.0) {
        return None;
    }
    let tank_m = lim.tank_l / lim.l_per_m;
    let spare_s = lim.flight_s - tank_m / speeds.spray.max(1e-3);
    (tank_m.is_finite() && tank_m > 0.0 && spare_s > 0.0).then_some((tank_m, spare_s))
}

/// The cut every tank's worth of spray makes, simulated along the work order.
pub(super) struct TankPhase {
    /// Spray per tank, m.
    tank_m: f64,
    /// Spray since the last cut, m.
    used: f64,
    /// Distance from the last cut to where its sortie lands on the edge, m.
    resumed_at: f64,
}

impl TankPhase {
    /// Before any spray: a full tank of `tank_m` metres of spray.
    pub(super) fn new(tank_m: f64) -> TankPhase {
        TankPhase { tank_m, used: 0.0, resumed_at: 0.0 }
    }

    /// Spray since the last cut, m.
    pub(super) fn used(&self) -> f64 {
        self.used
    }

    /// Distance from the last cut to where its sortie lands on the edge, m.
    pub(super) fn resumed_at(&self) -> f64 {
        self.resumed_at
    }

    /// Appends `s` to `out`, its spray (if it is a spray line) simulated as [`Self::spray`] does.
    pub(super) fn push(&mut self, out: &mut Vec<Segment>, s: Segment, depth: &impl Fn(Coord<f64>) -> f64) {
        if s.kind == SegmentKind::Spray {
            self.spray(&s.points, depth);
        }
        out.push(s);
    }

    /// Sprays along `pts`, cutting wherever the tank runs out; `depth` is a point's distance
    /// to where a sortie ending there lands.
    pub(super) fn spray(&mut self, pts: &[Coord<f64>], depth: &impl Fn(Coord<f64>) -> f64) {
        // A tank this small against a leg would take more steps than there can be sorties (the
        // cut refuses such limits before; this keeps the walk bounded on its own).
        if !(self.tank_m > 0.0) {
            return;
        }
        for w in pts.windows(2) {
            if dist(w[0], w[1]) / self.tank_m > MAX_SORTIES as f64 {
                return;
            }
            let len = dist(w[0], w[1]);
            let mut done = 0.0;
            // Cuts within the leg (a tank's worth may be shorter than the leg).
            while self.used + (len - done) >= self.tank_m * (1.0 - 1e-12) && len > 0.0 {
                done += self.tank_m - self.used;
                let t = (done / len).min(1.0);
                let at = Coord { x: w[0].x + t * (w[1].x - w[0].x), y: w[0].y + t * (w[1].y - w[0].y) };
                self.resumed_at = depth(at);
                self.used = 0.0;
                if done >= len {
                    break;
                }
            }
            self.used += (len - done).max(0.0);
        }
    }
}

/// The rows of the back-and-forth that starts at `segs[i]`, at most `max_rows` of them: rows
/// `segs[i]`, `segs[i + 2]`, … that are straight spray lines (two points) `accept`ed, each
/// antiparallel to the one before (to [`PARALLEL_DOT`]), one more `width` across from the first
/// (to [`SPACING_REL`]) and all on one side of it, each joined to the one before by the turn
/// between them (from its end to the next one's start), all of one aircraft. Empty when
/// `segs[i]` is no such row.
pub(super) fn back_and_forth(
    segs: &[Segment],
    i: usize,
    width: f64,
    max_rows: usize,
    accept: &dyn Fn(Coord<f64>, Coord<f64>) -> bool,
) -> Vec<(Coord<f64>, Coord<f64>)> {
    let Some(vehicle) = segs.get(i).map(|s| s.vehicle) else { return Vec::new() };
    let row = |k: usize| -> Option<(Coord<f64>, Coord<f64>)> {
        let g = segs.get(k)?;
        if g.kind != SegmentKind::Spray || g.vehicle != vehicle {
            return None;
        }
        match g.points.as_slice() {
            [a, b] => accept(*a, *b).then_some((*a, *b)),
            _ => None,
        }
    };
    let Some(first) = row(i) else { return Vec::new() };
    let Some(u) = unit(first.0, first.1) else { return Vec::new() };
    let across = |p: Coord<f64>| (p.x - first.0.x) * -u.y + (p.y - first.0.y) * u.x;
    let mut rows = vec![first];
    while rows.len() < max_rows {
        let k = i + 2 * rows.len();
        let (Some(t), Some(r)) = (segs.get(k - 1), row(k)) else { break };
        let Some(v) = unit(r.0, r.1) else { break };
        let prev = rows[rows.len() - 1];
        let joined = t.kind == SegmentKind::Turn
            && t.vehicle == vehicle
            && t.points.first() == Some(&prev.1)
            && t.points.last() == Some(&r.0);
        let dot = v.x * u.x + v.y * u.y;
        let want = if rows.len().is_multiple_of(2) { 1.0 } else { -1.0 };
        let (o, spacing) = (across(r.0), rows.len() as f64 * width);
        let side_ok = rows.len() == 1 || o.signum() == across(rows[1].0).signum();
        if !(joined && dot * want > PARALLEL_DOT && (o.abs() - spacing).abs() <= SPACING_REL * spacing && side_ok) {
            break;
        }
        rows.push(r);
    }
    rows
}

/// The unit vector from `a` to `b`; `None` when they coincide.
pub(super) fn unit(a: Coord<f64>, b: Coord<f64>) -> Option<Coord<f64>> {
    let l = dist(a, b);
    (l > 0.0).then(|| Coord { x: (b.x - a.x) / l, y: (b.y - a.y) / l })
}
