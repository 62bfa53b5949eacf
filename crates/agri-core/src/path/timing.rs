//! The time model: waypoints with speeds and estimated times. Each leg is flown at its kind's
//! speed, and at every vertex the aircraft slows to the corner speed ([`corner_speed`]: rounding
//! the bend within [`CORNER_DEVIATION_M`] of it) at a cost of [`corner_s`]; the estimate errs long.
//! The same model times the waypoints, the sortie cut and the fleet's separation; the formulas:
//! docs/algorithm.md (time model).

use super::{Segment, SegmentKind, Waypoint};
use crate::geom::dist;
use crate::prescription::control::RateRule;
use geo::Coord;

/// How far from a vertex the aircraft may pass where it flies through a bend, m. At 0.05 m the
/// corner speed at a 10° bend is 5.1 m/s with 2 m/s² (the old model's threshold: bends of up to
/// 10° flown through, a stop above).
pub const CORNER_DEVIATION_M: f64 = 0.05;

/// The corner speed at a bend whose legs' unit headings have the dot product `cos_turn`, with
/// acceleration `accel` (m/s²): the speed of the circle that touches both legs and passes
/// [`CORNER_DEVIATION_M`] from the vertex (`v² = a r`, `r = δ h / (1 − h)` with `h` the cosine
/// of half the heading change), m/s. Infinite on a straight, 0 at a reversal.
pub fn corner_speed(cos_turn: f64, accel: f64) -> f64 {
    let c = if cos_turn.is_nan() { -1.0 } else { cos_turn.clamp(-1.0, 1.0) };
    if c >= 1.0 {
        return f64::INFINITY;
    }
    // h = cos(φ/2) and 1 − h = (1 − c) / (2 (1 + h)), without the cancellation at small φ.
    let h = ((1.0 + c) / 2.0).sqrt();
    let r = CORNER_DEVIATION_M * h * 2.0 * (1.0 + h) / (1.0 - c);
    (accel.max(0.0) * r).sqrt()
}

/// Time the model adds at a vertex between a leg of unit heading `u1` flown at `v1` and one of
/// unit heading `u2` flown at `v2` (m/s), beyond flying through at those speeds, s: slowing to
/// the corner speed (no faster than either leg) and speeding up again at `accel`.
pub fn corner_s(u1: Coord<f64>, v1: f64, u2: Coord<f64>, v2: f64, accel: f64) -> f64 {
    let vc = corner_speed(u1.x * u2.x + u1.y * u2.y, accel).min(v1).min(v2).max(0.0);
    // (v − v_c)² / (2 a v) as (v − v_c) · ((v − v_c) / v) / (2a): no overflow at huge speeds.
    let ramp = |v: f64| (v - vc) * ((v - vc) / v) / (2.0 * accel);
    ramp(v1) + ramp(v2)
}

/// Speeds and acceleration of the time model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Speeds {
    /// Spray speed, m/s.
    pub spray: f64,
    /// Transit speed, m/s.
    pub transit: f64,
    /// Acceleration and braking, m/s².
    pub accel: f64,
    /// What a spray piece's rate sets (its speed or its pump command), under a prescription's
    /// rate control; `None`: every spray leg at `spray`.
    pub rate: Option<RateRule>,
}

impl Speeds {
    /// The speeds without rate control.
    pub const fn new(spray: f64, transit: f64, accel: f64) -> Speeds {
        Speeds { spray, transit, accel, rate: None }
    }

    /// The speeds of `cfg`, with its rate control ([`RateRule::of_config`]).
    pub fn of_config(cfg: &crate::PlanConfig) -> Speeds {
        Speeds { rate: RateRule::of_config(cfg), ..Speeds::new(cfg.speed_mps, cfg.transit_speed_mps, cfg.accel_mps2) }
    }

    /// Speed of a leg of this kind.
    pub fn of(&self, kind: SegmentKind) -> f64 {
        match kind {
            SegmentKind::Spray | SegmentKind::Turn => self.spray,
            SegmentKind::Transit => self.transit,
        }
    }

    /// Speed of the legs of `s`: its kind's, or for a spray piece with a rate under rate
    /// control by speed, the speed that applies its rate.
    pub fn of_segment(&self, s: &Segment) -> f64 {
        match (s.kind, self.rate, s.rate_l_ha) {
            (SegmentKind::Spray, Some(rule), Some(r)) => rule.speed(r, self.spray),
            _ => self.of(s.kind),
        }
    }

    /// The pump command of the legs of `s` (a fraction of the full flow) under rate control by
    /// pump; `None` otherwise and on legs with the nozzles off.
    pub fn pump_of_segment(&self, s: &Segment) -> Option<f64> {
        match (s.kind, self.rate, s.rate_l_ha) {
            (SegmentKind::Spray, Some(rule), Some(r)) => rule.pump(r, self.spray),
            _ => None,
        }
    }
}

/// Time of a stop-and-turn between two rows `width_m` apart (turn radius 0), s: the sideways leg
/// at `speed_mps` and its two right-angle corners. The direction search's cost of a turn.
pub fn row_turn_s(width_m: f64, speed_mps: f64, accel: f64) -> f64 {
    let (along, across) = (Coord { x: 1.0, y: 0.0 }, Coord { x: 0.0, y: 1.0 });
    width_m / speed_mps + 2.0 * corner_s(along, speed_mps, across, speed_mps, accel)
}

/// The time model's clock, leg by leg: each leg at its kind's speed, the corner before it
/// ([`corner_s`]), accelerating at take-off and braking at landing. [`waypoints`] runs it, and
/// the fleet's time profile runs it over one aircraft's path.
pub struct Clock {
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
        self.leg_at(a, b, self.speeds.of(kind))
    }

    /// Flies the leg a → b at `v` m/s ([`Speeds::of_segment`]): as [`Clock::leg`].
    pub fn leg_at(&mut self, a: Coord<f64>, b: Coord<f64>, v: f64) -> f64 {
        let l = dist(a, b);
        if l <= 0.0 {
            return 0.0;
        }
        // A floor against a zero or negative speed (none is valid): the time stays finite.
        let v = v.max(1e-3);
        let acc = self.speeds.accel;
        let u = Coord { x: (b.x - a.x) / l, y: (b.y - a.y) / l };
        // Take-off accelerates from rest: v/(2a) beyond flying at v.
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

/// Waypoints of the segments (every vertex, in order) with estimated times from `t0`.
pub fn waypoints(segments: &[Segment], speeds: &Speeds, t0: f64) -> Vec<Waypoint> {
    let mut legs: Vec<(geo::Coord<f64>, geo::Coord<f64>, &Segment)> = Vec::new();
    for s in segments {
        for w in s.points.windows(2) {
            if dist(w[0], w[1]) > 0.0 {
                legs.push((w[0], w[1], s));
            }
        }
    }
    let mut out = Vec::with_capacity(legs.len() + 1);
    let mut t = t0;
    let mut clock = Clock::new(*speeds);
    for &(a, b, s) in &legs {
        let v = speeds.of_segment(s).max(1e-3);
        let spray = s.kind == SegmentKind::Spray;
        let pump = speeds.pump_of_segment(s);
        out.push(Waypoint { pos: a, spray, speed_mps: v, t_s: t, vehicle: s.vehicle, sortie: 0, pump });
        t += clock.leg_at(a, b, v);
    }
    if let Some(&(_, b, s)) = legs.last() {
        t += clock.land();
        out.push(Waypoint { pos: b, spray: false, speed_mps: 0.0, t_s: t, vehicle: s.vehicle, sortie: 0, pump: None });
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn heading(deg: f64) -> Coord<f64> {
        Coord { x: deg.to_radians().cos(), y: deg.to_radians().sin() }
    }

    #[test]
    fn the_corner_speed_falls_from_infinite_on_a_straight_to_zero_at_a_reversal() {
        let speeds: Vec<f64> = (0..=180).map(|d| corner_speed(heading(d as f64).x, 2.0)).collect();
        assert!(speeds[0].is_infinite() && speeds[180] == 0.0);
        assert!(speeds.windows(2).all(|w| w[1] < w[0]), "{speeds:?}");
        // The circle touching both legs passes CORNER_DEVIATION_M from the vertex: its radius r
        // is v²/a, and the vertex lies r / cos(φ/2) from its centre.
        for d in [3.0_f64, 10.0, 30.0, 90.0, 150.0] {
            let r = corner_speed(heading(d).x, 2.0).powi(2) / 2.0;
            let off = r / (d / 2.0).to_radians().cos() - r;
            assert!((off - CORNER_DEVIATION_M).abs() < 1e-9, "{d}° {off}");
        }
        // A 10° bend at 5 m/s and 2 m/s² is flown through at full speed; 11° is not.
        assert!(corner_speed(heading(10.0).x, 2.0) > 5.0 && corner_speed(heading(11.0).x, 2.0) < 5.0);
        assert_eq!(corner_speed(f64::NAN, 2.0), 0.0);
    }

    #[test]
    fn a_corner_at_a_huge_speed_costs_a_finite_time() {
        // Fuzz target plan_field: a spray speed of 6.6e299 m/s squared to infinity.
        let v = 6.606122603714396e299;
        let t = corner_s(heading(0.0), v, heading(90.0), v, 2.0);
        assert!(t.is_finite() && t > 0.0 && (t - v / 2.0).abs() < 1e-6 * t, "{t}");
    }

    #[test]
    fn a_corner_costs_nothing_when_flown_through_and_a_full_stop_at_a_reversal() {
        let (east, north, west) = (heading(0.0), heading(90.0), heading(180.0));
        assert_eq!(corner_s(east, 5.0, heading(5.0), 5.0, 2.0), 0.0);
        assert!((corner_s(east, 5.0, west, 8.0, 2.0) - (5.0 / 4.0 + 8.0 / 4.0)).abs() < 1e-12);
        // A right angle: nearly the full stop (corner speed 0.49 m/s).
        let right = corner_s(east, 5.0, north, 5.0, 2.0);
        assert!(right > 2.0 && right < 2.5, "{right}");
        // Straight on from 5 to 8 m/s: the acceleration beyond a jump in speed.
        let faster = corner_s(east, 5.0, east, 8.0, 2.0);
        assert!((faster - 9.0 / 32.0).abs() < 1e-12, "{faster}");
        // The cost grows with the bend.
        let costs: Vec<f64> = (0..=180).step_by(5).map(|d| corner_s(east, 5.0, heading(d as f64), 5.0, 2.0)).collect();
        assert!(costs.windows(2).all(|w| w[1] >= w[0]), "{costs:?}");
    }

    #[test]
    fn waypoint_times_add_the_corner_costs_to_the_legs_at_their_speeds() {
        use crate::path::{Segment, SegmentKind};
        let speeds = Speeds::new(5.0, 8.0, 2.0);
        let pts = vec![Coord { x: 0.0, y: 0.0 }, Coord { x: 100.0, y: 0.0 }, Coord { x: 100.0, y: 50.0 }];
        let seg = Segment { kind: SegmentKind::Spray, points: pts, vehicle: 0, sortie: 0, rate_l_ha: None };
        let w = waypoints(&[seg], &speeds, 10.0);
        let expect = 10.0 + 150.0 / 5.0 + 5.0 / 4.0 + corner_s(heading(0.0), 5.0, heading(90.0), 5.0, 2.0) + 5.0 / 4.0;
        assert_eq!(w.len(), 3);
        assert!((w[2].t_s - expect).abs() < 1e-9, "{} {expect}", w[2].t_s);
    }

    #[test]
    fn the_clock_keeps_the_time_models_time() {
        let speeds = Speeds::new(5.0, 8.0, 2.0);
        let c = |x: f64, y: f64| Coord { x, y };
        let seg = |kind, pts: Vec<Coord<f64>>| Segment { kind, vehicle: 0, sortie: 0, points: pts, rate_l_ha: None };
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
