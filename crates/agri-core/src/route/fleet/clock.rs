//! The time model's clock leg by leg, as [`crate::path::timing::waypoints`] runs it: each leg at
//! its kind's speed, slowing to the corner speed and speeding up again at every vertex
//! ([`corner_s`]), accelerating at take-off and braking at landing.

use crate::geom::dist;
use crate::path::timing::{corner_s, Speeds};
use crate::path::SegmentKind;
use geo::Coord;

/// The clock.
pub(super) struct Clock {
    speeds: Speeds,
    /// Unit heading and speed of the last leg flown.
    prev: Option<(Coord<f64>, f64)>,
}

impl Clock {
    /// A clock at rest.
    pub fn new(speeds: Speeds) -> Self {
        Clock { speeds, prev: None }
    }

    /// Flies the leg a → b of `kind`: its time with the corner (or take-off) before it, s.
    /// Zero-length legs cost nothing.
    pub fn leg(&mut self, a: Coord<f64>, b: Coord<f64>, kind: SegmentKind) -> f64 {
        let l = dist(a, b);
        if l <= 0.0 {
            return 0.0;
        }
        let v = self.speeds.of(kind).max(1e-3);
        let acc = self.speeds.accel;
        let u = Coord { x: (b.x - a.x) / l, y: (b.y - a.y) / l };
        let extra = match self.prev {
            None => v / (2.0 * acc),
            Some((pu, pv)) => corner_s(pu, pv, u, v, acc),
        };
        self.prev = Some((u, v));
        extra + l / v
    }

    /// Braking to a stop after the last leg, s.
    pub fn land(&self) -> f64 {
        self.prev.map_or(0.0, |(_, v)| v / (2.0 * self.speeds.accel))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::path::timing::waypoints;
    use crate::path::Segment;

    #[test]
    fn the_clock_keeps_the_time_models_time() {
        let speeds = Speeds { spray: 5.0, transit: 8.0, accel: 2.0 };
        let c = |x: f64, y: f64| Coord { x, y };
        let seg = |kind, pts: Vec<Coord<f64>>| Segment { kind, vehicle: 0, sortie: 0, points: pts };
        let segs = vec![
            seg(SegmentKind::Transit, vec![c(-30.0, -10.0), c(0.0, 0.0)]),
            seg(SegmentKind::Spray, vec![c(0.0, 0.0), c(100.0, 0.0), c(100.0, 0.5)]),
            seg(SegmentKind::Turn, vec![c(100.0, 0.5), c(100.0, 5.0)]),
            seg(SegmentKind::Spray, vec![c(100.0, 5.0), c(0.0, 5.0)]),
        ];
        let mut clock = Clock::new(speeds);
        let mut t = 0.0;
        for s in &segs {
            for w in s.points.windows(2) {
                t += clock.leg(w[0], w[1], s.kind);
            }
        }
        t += clock.land();
        let wps = waypoints(&segs, &speeds, 0.0);
        let end = wps.last().map_or(f64::NAN, |w| w.t_s);
        assert!((t - end).abs() < 1e-9, "{t} vs {end}");
    }
}
