//! [`PlanConfig`] and [`plan()`]: the one entry point the CLI and the Python binding use.

use crate::error::{AgriError, Result};
use crate::field::Field;
use crate::path::Plan;
use crate::swath::direction::DirectionCost;
use geo::Coord;

/// Which planner.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Algorithm {
    /// The paper's modified boustrophedon planner over an exact cell decomposition.
    #[default]
    Boustrophedon,
    /// The paper's grid point-based planner with discriminant filtering.
    Grid,
}

impl Algorithm {
    /// Its name, as the CLI spells it.
    pub fn as_str(self) -> &'static str {
        match self {
            Algorithm::Boustrophedon => "boustrophedon",
            Algorithm::Grid => "grid",
        }
    }
}

/// Options of a plan. Every field documents its default; build with `PlanConfig::new(width)`
/// and the `with_*` methods.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct PlanConfig {
    /// The planner. Default: boustrophedon.
    pub algorithm: Algorithm,
    /// Spray width R, m. No default: it must be given (the CLI's default is 5).
    pub width_m: f64,
    /// Spray speed, m/s. Default 5.
    pub speed_mps: f64,
    /// Transit speed (nozzles off), m/s. Default 8.
    pub transit_speed_mps: f64,
    /// Acceleration and braking, m/s², for the time model. Default 2.
    pub accel_mps2: f64,
    /// Turn radius, m: 0 means stop and turn on the spot, as a hovering aircraft can. Default 0.
    pub turn_radius_m: f64,
    /// Distance kept from obstacles, m. Default 1.
    pub clearance_m: f64,
    /// Fixed driving direction, degrees clockwise from north; `None` searches. Default None.
    pub angle_deg: Option<f64>,
    /// Cost that chooses the driving direction. Default: estimated time.
    pub direction_cost: DirectionCost,
    /// Headland passes flown first around the rim. Default 1.
    pub headland: u32,
    /// Take-off and landing point, local metres, shared by every aircraft; `None`: the mission's
    /// first point. Default None.
    pub home: Option<Coord<f64>>,
    /// Number of aircraft sharing the field (see [`crate::route::fleet`]). Default 1.
    pub vehicles: u32,
    /// One take-off and landing point per aircraft, local metres, instead of the shared `home`:
    /// empty, or exactly `vehicles` points. Default empty.
    pub homes: Vec<Coord<f64>>,
    /// Smallest distance kept between two aircraft at every instant, m (0: not kept). Default
    /// [`crate::route::fleet::DEFAULT_SEPARATION_M`] (10 m).
    pub separation_m: f64,
    /// The grid planner's accuracy Div: grid points are R/Div apart. Default 2.
    pub div: u32,
    /// Most field vertices accepted (all rings). Default 200,000 (see [`crate::limits`]).
    pub max_vertices: usize,
    /// Most swath rows accepted. Default 50,000 (see [`crate::limits`]).
    pub max_rows: usize,
    /// Most waypoints accepted. Default 1,000,000 (see [`crate::limits`]).
    pub max_waypoints: usize,
    /// Tank capacity, litres; `None`: no tank limit. With it or `endurance_min` the mission is
    /// cut into sorties ([`crate::route::sortie`]). Default None.
    pub tank_l: Option<f64>,
    /// Application rate, litres per hectare: a sortie sprays spray length × width × rate. Default 20.
    pub rate_l_ha: f64,
    /// Flight time per battery, minutes; `None`: no battery limit. Default None.
    pub endurance_min: Option<f64>,
    /// Share of the endurance kept in the battery at landing, 0 to 1: a sortie flies at most
    /// endurance × (1 − reserve). Default 0.2.
    pub reserve: f64,
    /// Time on the ground between two sorties (refill and battery swap), s. Default 120.
    pub refill_s: f64,
    /// Refill point, local metres: every sortie takes off and lands there; `None`: `home`, else
    /// each aircraft's mission start. Default None.
    pub refill: Option<Coord<f64>>,
    /// Refill along the field's edge: a ground crew follows each aircraft along the outer
    /// boundary of the field, and every sortie lands at the point of the edge nearest where it
    /// stops spraying and takes off again from there ([`crate::route::sortie::Refill::Edge`]).
    /// Excludes `refill`. Default false.
    pub refill_edge: bool,
    /// Speed of that ground crew along the edge, m/s: an aircraft that lands before its crew
    /// arrives waits on the ground. Default 3 (about 11 km/h on a field track).
    pub crew_speed_mps: f64,
}

impl PlanConfig {
    /// The defaults, for spray width `width_m`.
    pub fn new(width_m: f64) -> Self {
        PlanConfig {
            algorithm: Algorithm::Boustrophedon,
            width_m,
            speed_mps: 5.0,
            transit_speed_mps: 8.0,
            accel_mps2: 2.0,
            turn_radius_m: 0.0,
            clearance_m: 1.0,
            angle_deg: None,
            direction_cost: DirectionCost::Time,
            headland: 1,
            home: None,
            vehicles: 1,
            homes: Vec::new(),
            separation_m: crate::route::fleet::DEFAULT_SEPARATION_M,
            div: 2,
            max_vertices: crate::limits::DEFAULT_MAX_VERTICES,
            max_rows: crate::limits::DEFAULT_MAX_ROWS,
            max_waypoints: crate::limits::DEFAULT_MAX_WAYPOINTS,
            tank_l: None,
            rate_l_ha: 20.0,
            endurance_min: None,
            reserve: 0.2,
            refill_s: 120.0,
            refill: None,
            refill_edge: false,
            crew_speed_mps: DEFAULT_CREW_SPEED_MPS,
        }
    }

    /// With a fixed driving direction (degrees clockwise from north).
    pub fn with_angle(mut self, deg: f64) -> Self {
        self.angle_deg = Some(deg);
        self
    }

    /// With `n` headland passes.
    pub fn with_headland(mut self, n: u32) -> Self {
        self.headland = n;
        self
    }

    /// With a clearance from obstacles, m.
    pub fn with_clearance(mut self, c: f64) -> Self {
        self.clearance_m = c;
        self
    }

    /// With a direction cost.
    pub fn with_direction_cost(mut self, c: DirectionCost) -> Self {
        self.direction_cost = c;
        self
    }

    /// With a home point (local metres).
    pub fn with_home(mut self, h: Coord<f64>) -> Self {
        self.home = Some(h);
        self
    }

    /// With `k` aircraft.
    pub fn with_vehicles(mut self, k: u32) -> Self {
        self.vehicles = k;
        self
    }

    /// Checks every option's range; the error names the option.
    pub fn validate(&self) -> Result<()> {
        let positive = |name: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(())
            } else {
                Err(AgriError::option(name, format!("must be a positive number, got {v}")))
            }
        };
        positive("width", self.width_m)?;
        // Widths beyond a kilometre are no sprayer's; below a millimetre, no nozzle's.
        if self.width_m > 1000.0 || self.width_m < 1e-3 {
            return Err(AgriError::option("width", format!("{} m is outside 0.001 to 1000 m", self.width_m)));
        }
        positive("speed", self.speed_mps)?;
        positive("transit-speed", self.transit_speed_mps)?;
        positive("accel", self.accel_mps2)?;
        // Below a hundredth of a m/s² every corner takes minutes; above 100 m/s² (10 g) no
        // spraying aircraft accelerates.
        if !(0.01..=100.0).contains(&self.accel_mps2) {
            return Err(AgriError::option("accel", format!("{} m/s² is outside 0.01 to 100 m/s²", self.accel_mps2)));
        }
        let non_negative = |name: &str, v: f64| {
            if v.is_finite() && v >= 0.0 {
                Ok(())
            } else {
                Err(AgriError::option(name, format!("must be zero or a positive number, got {v}")))
            }
        };
        non_negative("turn-radius", self.turn_radius_m)?;
        non_negative("clearance", self.clearance_m)?;
        // Beyond the largest coordinate a distance is no field's, and offsetting by it leaves the
        // polygon overlay's range (which panics inside geo's buffer).
        let max = crate::field::geojson_in::MAX_LOCAL_COORD_M;
        for (name, v) in [("turn-radius", self.turn_radius_m), ("clearance", self.clearance_m)] {
            if v > max {
                return Err(AgriError::option(name, format!("{v} m is more than {max:e} m")));
            }
        }
        if let Some(a) = self.angle_deg {
            if !a.is_finite() {
                return Err(AgriError::option("angle", format!("must be a finite number, got {a}")));
            }
        }
        if self.headland > 100 {
            return Err(AgriError::option("headland", format!("{} passes is more than 100", self.headland)));
        }
        if let Some(h) = self.home {
            if !(h.x.is_finite() && h.y.is_finite()) {
                return Err(AgriError::option("home", "must be finite coordinates"));
            }
        }
        let max_k = crate::route::fleet::MAX_VEHICLES;
        if self.vehicles == 0 || self.vehicles > max_k {
            return Err(AgriError::option("vehicles", format!("must be 1 to {max_k}, got {}", self.vehicles)));
        }
        if !self.homes.is_empty() {
            if self.home.is_some() {
                return Err(AgriError::option("home", "give one shared home or one per aircraft, not both"));
            }
            if self.homes.len() != self.vehicles as usize {
                return Err(AgriError::option(
                    "home",
                    format!(
                        "{} homes for {} aircraft: give one shared home or one per aircraft",
                        self.homes.len(),
                        self.vehicles
                    ),
                ));
            }
            if self.homes.iter().any(|h| !(h.x.is_finite() && h.y.is_finite())) {
                return Err(AgriError::option("home", "must be finite coordinates"));
            }
        }
        non_negative("separation", self.separation_m)?;
        self.tank_l.map_or(Ok(()), |v| positive("tank-l", v))?;
        positive("rate-l-ha", self.rate_l_ha)?;
        self.endurance_min.map_or(Ok(()), |v| positive("endurance-min", v))?;
        if !(self.reserve.is_finite() && (0.0..1.0).contains(&self.reserve)) {
            return Err(AgriError::option(
                "reserve",
                format!("must be a fraction from 0 to below 1, got {}", self.reserve),
            ));
        }
        non_negative("refill-s", self.refill_s)?;
        if self.refill_s > MAX_REFILL_S {
            return Err(AgriError::option(
                "refill-s",
                format!("must be at most {MAX_REFILL_S} s (a day), got {}", self.refill_s),
            ));
        }
        if self.refill.is_some_and(|r| !(r.x.is_finite() && r.y.is_finite())) {
            return Err(AgriError::option("refill", "must be finite coordinates"));
        }
        if self.refill_edge && self.refill.is_some() {
            return Err(AgriError::option("refill", "give a refill point or the field's edge, not both"));
        }
        positive("crew-speed", self.crew_speed_mps)?;
        Ok(())
    }
}

/// Default speed of the ground crew that follows an aircraft along the field's edge, m/s.
pub const DEFAULT_CREW_SPEED_MPS: f64 = 3.0;

/// Longest time on the ground between two sorties, s: a day. Beyond it the mission time's sums
/// lose their meaning (and at 1e308 they overflow to infinity).
pub const MAX_REFILL_S: f64 = 86_400.0;

/// Plans `field` (local metres) with `cfg`, cuts it into sorties when `cfg` sets a tank or an
/// endurance ([`crate::route::sortie`]), and fills the summary with the checker's figures.
pub fn plan(field: &Field, cfg: &PlanConfig) -> Result<Plan> {
    let mut p = plan_path(field, cfg)?;
    crate::route::sortie::cut_plan(&mut p, field, cfg)?;
    crate::route::fleet::after_sorties(&mut p, cfg);
    crate::summary::fill(&mut p, field, cfg)?;
    crate::route::fleet::fill_areas(&mut p)?;
    Ok(p)
}

/// Plans `field` without running the checker (the summary's coverage figures stay 0).
pub fn plan_path(field: &Field, cfg: &PlanConfig) -> Result<Plan> {
    cfg.validate()?;
    let nv: usize = crate::geom::rings(&field.boundary).map(|r| r.0.len()).sum::<usize>()
        + field.no_spray.iter().map(|p| p.exterior().0.len()).sum::<usize>();
    if nv > cfg.max_vertices {
        return Err(AgriError::Limit(format!(
            "the field has {nv} vertices, more than the limit of {} (raise it with --max-vertices)",
            cfg.max_vertices
        )));
    }
    if cfg.div == 0 || cfg.div > 64 {
        return Err(AgriError::option("div", format!("must be 1 to 64, got {}", cfg.div)));
    }
    ground_points_clear(field, cfg)?;
    crate::route::fleet::plan_fleet(field, cfg)
}

/// How far into an obstacle's clearance a take-off or refill point may lie, m: the checker's
/// tolerance for a line meeting an obstacle ([`crate::check::CheckOptions::DEFAULT`]).
const GROUND_POINT_TOL_M: f64 = 0.05;

/// Refuses a home (`--home`, one per aircraft or shared) or refill point (`--refill`) inside an
/// obstacle or within `--clearance` of it: every flight from it would enter the obstacle, which
/// the planner's safety net would refuse with a message about a path line instead of the point.
fn ground_points_clear(field: &Field, cfg: &PlanConfig) -> Result<()> {
    use crate::field::ObstacleShape;
    use geo::{Contains, Distance, Euclidean, Point};
    let points = cfg
        .home
        .iter()
        .map(|&h| ("home", h))
        .chain(cfg.homes.iter().map(|&h| ("home", h)))
        .chain(cfg.refill.iter().map(|&r| ("refill", r)));
    for (option, q) in points {
        let p = Point::from(q);
        for o in &field.obstacles {
            // Signed distance from the obstacle's outline (its exterior ring), negative inside.
            let d = match &o.shape {
                ObstacleShape::Circle { centre, radius } => crate::geom::dist(q, *centre) - radius,
                ObstacleShape::Polygon(poly) => {
                    let d: f64 = Euclidean.distance(&p, poly.exterior());
                    if crate::geom::exterior_only(poly).contains(&p) {
                        -d
                    } else {
                        d
                    }
                }
            };
            if d < cfg.clearance_m - GROUND_POINT_TOL_M {
                let where_ = if d < 0.0 {
                    "inside".to_string()
                } else {
                    format!("{d:.2} m from (the clearance is {} m)", cfg.clearance_m)
                };
                return Err(AgriError::option(
                    option,
                    format!("the point lies {where_} obstacle {}: choose one clear of every obstacle", o.source),
                ));
            }
        }
    }
    Ok(())
}
