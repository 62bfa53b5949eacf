//! The wind: where it blows from and how fast, the limit above which spraying is refused, and
//! the crosswind window the driving direction is searched in. The model, its defaults and their
//! sources: docs/wind.md.
//!
//! Directions are meteorological: `from_deg` is the compass bearing the wind blows *from*,
//! degrees clockwise from north (a wind from 270° is a westerly, blowing towards the east).
//!
//! ```
//! use agri_core::wind::Wind;
//! let w = Wind { from_deg: 270.0, speed_mps: 3.0 };
//! assert_eq!(w.crosswind_bearing(), 0.0); // a westerly: fly north-south
//! assert!((w.off_crosswind_deg(10.0) - 10.0).abs() < 1e-12);
//! let d = w.downwind_unit(); // towards the east
//! assert!((d.x - 1.0).abs() < 1e-12 && d.y.abs() < 1e-12);
//! ```

use crate::config::PlanConfig;
use crate::error::{AgriError, Result};
use geo::Coord;

/// Default wind limit, m/s: about 10 mph, the limit many pesticide labels and aerial-application
/// guides set (docs/wind.md).
pub const DEFAULT_MAX_WIND_MPS: f64 = 4.5;

/// Default half-width of the crosswind window, degrees: the driving direction is searched within
/// this of perpendicular to the wind.
pub const DEFAULT_CROSSWIND_TOLERANCE_DEG: f64 = 30.0;

/// Fastest wind accepted as input at all, m/s (hurricane force is about 33 m/s): beyond it the
/// number is a typo, whatever `--max-wind-mps` says.
pub const MAX_WIND_INPUT_MPS: f64 = 100.0;

/// The order of the cells and rows with a wind (`--wind-order`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum WindOrder {
    /// Downwind first: each cell's rows flown from its downwind side upwind, a cell after the
    /// cells downwind of it ([`crate::route::order::order_cells_downwind`]). The default.
    #[default]
    Downwind,
    /// The shortest order, as without a wind (`--route-effort`); only the direction keeps to the
    /// crosswind window.
    Shortest,
}

/// The names of [`WindOrder`]'s values, as `FromStr` reads them.
pub const WIND_ORDER_NAMES: &[&str] = &["downwind", "shortest"];

impl WindOrder {
    /// The name the CLI and the Python keyword take.
    pub fn as_str(self) -> &'static str {
        match self {
            WindOrder::Downwind => "downwind",
            WindOrder::Shortest => "shortest",
        }
    }
}

impl std::str::FromStr for WindOrder {
    type Err = AgriError;
    fn from_str(s: &str) -> Result<Self> {
        match s {
            "downwind" => Ok(WindOrder::Downwind),
            "shortest" => Ok(WindOrder::Shortest),
            other => Err(AgriError::option("wind-order", format!("expected downwind or shortest, got {other:?}"))),
        }
    }
}

/// The wind over the field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wind {
    /// Where it blows from, degrees clockwise from north.
    pub from_deg: f64,
    /// Its speed, m/s.
    pub speed_mps: f64,
}

impl Wind {
    /// The wind of `cfg`, when both its direction and its speed are given.
    pub fn of(cfg: &PlanConfig) -> Option<Wind> {
        match (cfg.wind_from_deg, cfg.wind_mps) {
            (Some(from_deg), Some(speed_mps)) => Some(Wind { from_deg, speed_mps }),
            _ => None,
        }
    }

    /// The driving direction perpendicular to the wind, as a bearing in [0, 180).
    pub fn crosswind_bearing(&self) -> f64 {
        (self.from_deg + 90.0).rem_euclid(180.0)
    }

    /// How far the driving direction `bearing_deg` (either way along it) is from crosswind,
    /// degrees in [0, 90].
    pub fn off_crosswind_deg(&self, bearing_deg: f64) -> f64 {
        let d = (bearing_deg - self.crosswind_bearing()).rem_euclid(180.0);
        d.min(180.0 - d)
    }

    /// The unit vector the wind blows towards (local metres, x east, y north).
    pub fn downwind_unit(&self) -> Coord<f64> {
        // The wind blows from `from_deg` towards `from_deg + 180`; a bearing b is (sin b, cos b).
        let b = self.from_deg.to_radians();
        Coord { x: -b.sin(), y: -b.cos() }
    }
}

/// Checks the wind options of `cfg` (part of [`PlanConfig::validate`]): a direction and a speed
/// together or neither, finite, and the speed at most `--max-wind-mps`.
pub(crate) fn validate(cfg: &PlanConfig) -> Result<()> {
    let t = cfg.crosswind_tolerance_deg;
    if !(t.is_finite() && (0.0..=90.0).contains(&t)) {
        return Err(AgriError::option("crosswind-tolerance", format!("must be 0 to 90 degrees, got {t}")));
    }
    let m = cfg.max_wind_mps;
    if !(m.is_finite() && m > 0.0) {
        return Err(AgriError::option("max-wind-mps", format!("must be a positive number of m/s, got {m}")));
    }
    match (cfg.wind_from_deg, cfg.wind_mps) {
        (None, None) => Ok(()),
        (Some(_), None) => Err(AgriError::option("wind-from", "needs the wind's speed too: give --wind-mps")),
        (None, Some(_)) => Err(AgriError::option("wind-mps", "needs the wind's direction too: give --wind-from")),
        (Some(from), Some(v)) => {
            if !from.is_finite() {
                return Err(AgriError::option("wind-from", format!("must be a finite number of degrees, got {from}")));
            }
            if !(v.is_finite() && (0.0..=MAX_WIND_INPUT_MPS).contains(&v)) {
                return Err(AgriError::option("wind-mps", format!("must be 0 to {MAX_WIND_INPUT_MPS} m/s, got {v}")));
            }
            if v > m {
                return Err(AgriError::option(
                    "wind-mps",
                    format!(
                        "the wind of {v} m/s is above the limit of {m} m/s (--max-wind-mps): spraying is refused; \
                         wait for calmer air, or raise the limit if the product's label allows it"
                    ),
                ));
            }
            Ok(())
        }
    }
}

/// The warnings the wind gives a plan of `cfg`: a fixed `--angle` more than `--crosswind-tolerance` from crosswind. Empty without a wind.
pub(crate) fn warnings(cfg: &PlanConfig) -> Vec<String> {
    let (Some(w), Some(a)) = (Wind::of(cfg), cfg.angle_deg) else { return Vec::new() };
    let off = w.off_crosswind_deg(a);
    if off <= cfg.crosswind_tolerance_deg {
        return Vec::new();
    }
    vec![format!(
        "--angle {a}° is {off:.1}° from crosswind (the wind from {}° asks for {:.1}° ± {}°): flown as given",
        w.from_deg,
        w.crosswind_bearing(),
        cfg.crosswind_tolerance_deg
    )]
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cfg(from: Option<f64>, v: Option<f64>) -> PlanConfig {
        let mut c = PlanConfig::default();
        c.wind_from_deg = from;
        c.wind_mps = v;
        c
    }

    #[test]
    fn downwind_is_opposite_the_bearing_it_blows_from() {
        for (from, dx, dy) in [(0.0, 0.0, -1.0), (90.0, -1.0, 0.0), (180.0, 0.0, 1.0), (270.0, 1.0, 0.0)] {
            let d = Wind { from_deg: from, speed_mps: 1.0 }.downwind_unit();
            assert!((d.x - dx).abs() < 1e-12 && (d.y - dy).abs() < 1e-12, "{from}: {d:?}");
        }
        let w = Wind { from_deg: 10.0, speed_mps: 1.0 };
        assert!((w.crosswind_bearing() - 100.0).abs() < 1e-12);
        assert!((w.off_crosswind_deg(100.0 + 180.0)).abs() < 1e-9);
        assert!((w.off_crosswind_deg(10.0) - 90.0).abs() < 1e-9);
        assert!((w.off_crosswind_deg(95.0) - 5.0).abs() < 1e-9);
    }

    #[test]
    fn the_limit_names_both_speeds() {
        let e = cfg(Some(0.0), Some(6.0)).validate().unwrap_err().to_string();
        assert!(e.starts_with("invalid option --wind-mps:") && e.contains("6 m/s") && e.contains("4.5 m/s"), "{e}");
        let mut c = cfg(Some(0.0), Some(6.0));
        c.max_wind_mps = 7.0;
        assert!(c.validate().is_ok());
        assert!(cfg(Some(0.0), Some(4.5)).validate().is_ok());
    }

    #[test]
    fn half_a_wind_and_bad_numbers_are_refused_by_name() {
        let name = |c: PlanConfig| c.validate().unwrap_err().to_string();
        assert!(name(cfg(Some(0.0), None)).contains("--wind-from"));
        assert!(name(cfg(None, Some(1.0))).contains("--wind-mps"));
        assert!(name(cfg(Some(f64::NAN), Some(1.0))).contains("--wind-from"));
        assert!(name(cfg(Some(0.0), Some(-1.0))).contains("--wind-mps"));
        let mut c = PlanConfig::default();
        c.crosswind_tolerance_deg = 91.0;
        assert!(name(c).contains("--crosswind-tolerance"));
        let mut c = PlanConfig::default();
        c.max_wind_mps = 0.0;
        assert!(name(c).contains("--max-wind-mps"));
    }

    #[test]
    fn a_fixed_angle_off_crosswind_is_warned_of() {
        let mut c = cfg(Some(270.0), Some(3.0)).with_angle(45.0);
        let w = warnings(&c);
        assert_eq!(w.len(), 1);
        assert!(w[0].contains("45.0° from crosswind"), "{w:?}");
        c.angle_deg = Some(170.0);
        assert!(warnings(&c).is_empty());
        assert!(warnings(&PlanConfig::default().with_angle(45.0)).is_empty());
    }
}
