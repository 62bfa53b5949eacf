//! Mission files read back for the checker: QGroundControl `.plan` JSON and MAVLink
//! `QGC WPL 110` text, from the text alone, into the flown legs (with the nozzle state of each),
//! the home, the item count and the geofence. Independent of how our writer made them: any file
//! of simple items loads.

use crate::error::{AgriError, Result};
use crate::mission::GeoFence;
use serde_json::Value;

/// `MAV_CMD_NAV_WAYPOINT`, `NAV_LOITER_*` and `NAV_SPLINE_WAYPOINT`: items the aircraft flies to.
const FLY_TO: [u16; 5] = [16, 17, 18, 19, 82];
/// `MAV_CMD_NAV_TAKEOFF`: climbs where it is (or flies to its position, when it has one).
const TAKEOFF: u16 = 22;
/// `MAV_CMD_NAV_LAND`: lands at its position (where it is, when it has none).
const LAND: u16 = 21;
/// `MAV_CMD_NAV_RETURN_TO_LAUNCH`: flies straight home.
const RTL: u16 = 20;
/// `MAV_CMD_DO_SPRAYER`: param 1 = 1 on, 0 off.
const DO_SPRAYER: u16 = 216;
/// `MAV_CMD_DO_SET_RELAY`: param 2 = 1 on, 0 off.
const DO_SET_RELAY: u16 = 181;
/// `MAV_CMD_DO_SET_SERVO`: param 2 the PWM.
const DO_SET_SERVO: u16 = 183;
/// `MAV_CMD_DO_SET_ACTUATOR`: params 1 to 6 the actuator sets' values, −1 to 1, NaN unchanged.
const DO_SET_ACTUATOR: u16 = 187;
/// A servo PWM at or above this opens the nozzles, µs: the middle of the usual 1000–2000 µs
/// range (our writer's defaults are 1900 on, 1100 off). A channel set to more than two PWMs in a
/// file is a pump driven per piece (rate control by pump): its lowest PWM is off and every
/// higher one on ([`pump_offs`]).
const SERVO_ON_PWM: f64 = 1500.0;

/// The servo channels of `rows` set to more than two distinct PWMs, each with its lowest PWM:
/// pumps whose PWM follows each piece's rate, switched off at that lowest PWM (our writer's
/// `--pwm-off`, which ends every spray run). A channel of one or two PWMs is an on/off switch,
/// read with [`SERVO_ON_PWM`] as before.
fn pump_offs(rows: &[(u16, [f64; 7])]) -> std::collections::BTreeMap<u64, f64> {
    let mut by: std::collections::BTreeMap<u64, Vec<f64>> = Default::default();
    for (c, p) in rows {
        if *c == DO_SET_SERVO && p[0].is_finite() && p[0] >= 0.0 && p[1].is_finite() {
            let v = by.entry(p[0] as u64).or_default();
            if !v.contains(&p[1]) {
                v.push(p[1]);
            }
        }
    }
    by.into_iter()
        .filter(|(_, v)| v.len() > 2)
        .map(|(ch, v)| (ch, v.into_iter().fold(f64::INFINITY, f64::min)))
        .collect()
}

/// One flown leg, `[lon, lat]` ends, with the nozzles on or off along it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Leg {
    /// Start `[lon, lat]`.
    pub from: [f64; 2],
    /// End `[lon, lat]`.
    pub to: [f64; 2],
    /// Nozzles on along the leg.
    pub spray: bool,
}

/// A mission file read back.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct LoadedMission {
    /// Mission items (the WPL home line not counted, as autopilots store it apart).
    pub items: usize,
    /// Home `[lon, lat]` (QGC `plannedHomePosition`, WPL line 0), if the file gives one.
    pub home: Option<[f64; 2]>,
    /// Every position the aircraft flies to, in order, home first when known.
    pub points: Vec<[f64; 2]>,
    /// The legs between consecutive points.
    pub legs: Vec<Leg>,
    /// The geofence (`None`: the format has none, as WPL).
    pub fence: Option<GeoFence>,
    /// Inclusion circles of the geofence, centre `[lon, lat]` and radius m (our fences have none).
    pub inclusion_circles: Vec<([f64; 2], f64)>,
}

fn err(name: &str, problem: impl Into<String>) -> AgriError {
    AgriError::field(format!("mission: {}", problem.into()), name.to_string())
}

/// Builds the legs from the items, each `(command, params)`.
struct Flight {
    m: LoadedMission,
    spray: bool,
    /// Pump channels and their off PWM ([`pump_offs`]).
    pumps: std::collections::BTreeMap<u64, f64>,
}

impl Flight {
    fn new(items: usize, home: Option<[f64; 2]>, fence: Option<GeoFence>) -> Self {
        let mut m = LoadedMission { items, home, fence, ..LoadedMission::default() };
        m.points.extend(home);
        Flight { m, spray: false, pumps: Default::default() }
    }

    fn go(&mut self, p: [f64; 2]) {
        if let Some(&q) = self.m.points.last() {
            if q != p {
                self.m.legs.push(Leg { from: q, to: p, spray: self.spray });
            }
        }
        self.m.points.push(p);
    }

    fn item(&mut self, command: u16, params: &[f64; 7], name: &str, i: usize) -> Result<()> {
        let (lat, lon) = (params[4], params[5]);
        let has_pos = lat.is_finite() && lon.is_finite() && !(lat == 0.0 && lon == 0.0);
        if has_pos && !((-90.0..=90.0).contains(&lat) && (-180.0..=180.0).contains(&lon)) {
            return Err(err(name, format!("item {i}: ({lat}, {lon}) is not a latitude and longitude")));
        }
        match command {
            c if FLY_TO.contains(&c) => {
                if !has_pos {
                    return Err(err(name, format!("item {i}: command {c} has no position")));
                }
                self.go([lon, lat]);
            }
            TAKEOFF | LAND if has_pos => self.go([lon, lat]),
            RTL => {
                if let Some(h) = self.m.home {
                    self.go(h);
                }
            }
            DO_SPRAYER => self.spray = params[0] != 0.0,
            DO_SET_RELAY => self.spray = params[1] != 0.0,
            DO_SET_SERVO => {
                let pump = (params[0].is_finite() && params[0] >= 0.0).then(|| self.pumps.get(&(params[0] as u64)));
                self.spray = match pump.flatten() {
                    Some(&off) => params[1] > off,
                    None => params[1] >= SERVO_ON_PWM,
                }
            }
            // The first actuator the item sets is the sprayer's (our writer sets one, the others
            // NaN): −1 is off, above it on (a pump's command).
            DO_SET_ACTUATOR => {
                if let Some(v) = params[..6].iter().find(|v| v.is_finite()) {
                    self.spray = *v > -1.0;
                }
            }
            _ => {}
        }
        Ok(())
    }
}

fn num(v: Option<&Value>) -> f64 {
    v.and_then(Value::as_f64).unwrap_or(f64::NAN)
}

fn latlon(v: &Value, name: &str, what: &str) -> Result<[f64; 2]> {
    let a = v.as_array().ok_or_else(|| err(name, format!("{what} is not [lat, lon]")))?;
    let (lat, lon) = (num(a.first()), num(a.get(1)));
    if !(lat.is_finite() && lon.is_finite() && (-90.0..=90.0).contains(&lat) && (-180.0..=180.0).contains(&lon)) {
        return Err(err(name, format!("{what} is not a latitude and longitude")));
    }
    Ok([lon, lat])
}

type Circles = Vec<([f64; 2], f64)>;

fn read_fence(gf: &Value, name: &str) -> Result<(GeoFence, Circles)> {
    let mut fence = GeoFence::default();
    let mut inclusion_circles = Vec::new();
    for (k, p) in gf.get("polygons").and_then(Value::as_array).into_iter().flatten().enumerate() {
        let what = format!("geoFence polygon {k}");
        let verts =
            p.get("polygon").and_then(Value::as_array).ok_or_else(|| err(name, format!("{what} has no `polygon`")))?;
        let ring = verts.iter().map(|v| latlon(v, name, &what)).collect::<Result<Vec<_>>>()?;
        if ring.len() < 3 {
            return Err(err(name, format!("{what} has fewer than 3 vertices")));
        }
        if p.get("inclusion").and_then(Value::as_bool).unwrap_or(true) {
            fence.inclusion.push(ring);
        } else {
            fence.exclusion.push(ring);
        }
    }
    for (k, c) in gf.get("circles").and_then(Value::as_array).into_iter().flatten().enumerate() {
        let what = format!("geoFence circle {k}");
        let circle = c.get("circle").ok_or_else(|| err(name, format!("{what} has no `circle`")))?;
        let centre = latlon(circle.get("center").unwrap_or(&Value::Null), name, &what)?;
        let r = num(circle.get("radius"));
        if !(r.is_finite() && r > 0.0) {
            return Err(err(name, format!("{what} has no positive radius")));
        }
        if c.get("inclusion").and_then(Value::as_bool).unwrap_or(false) {
            inclusion_circles.push((centre, r));
        } else {
            fence.exclusion_circles.push((centre, r));
        }
    }
    Ok((fence, inclusion_circles))
}

/// Reads a QGroundControl `.plan` text (`name` for messages).
pub fn read_qgc(text: &str, name: &str) -> Result<LoadedMission> {
    let doc: Value = serde_json::from_str(text).map_err(|e| err(name, format!("not JSON ({e})")))?;
    let mission = doc.get("mission").ok_or_else(|| err(name, "no `mission` object (not a QGroundControl plan)"))?;
    let items = mission.get("items").and_then(Value::as_array).ok_or_else(|| err(name, "no `mission.items` array"))?;
    let home = match mission.get("plannedHomePosition") {
        Some(h) if !h.is_null() => Some(latlon(h, name, "plannedHomePosition")?),
        _ => None,
    };
    let (fence, circles) = match doc.get("geoFence") {
        Some(g) => read_fence(g, name)?,
        None => (GeoFence::default(), Vec::new()),
    };
    let mut f = Flight::new(items.len(), home, Some(fence));
    f.m.inclusion_circles = circles;
    let mut rows = Vec::with_capacity(items.len());
    for (i, it) in items.iter().enumerate() {
        if it.get("type").and_then(Value::as_str) != Some("SimpleItem") {
            return Err(err(name, format!("item {i} is not a SimpleItem (complex items are not supported)")));
        }
        let command = it
            .get("command")
            .and_then(Value::as_u64)
            .and_then(|c| u16::try_from(c).ok())
            .ok_or_else(|| err(name, format!("item {i} has no command")))?;
        let ps =
            it.get("params").and_then(Value::as_array).ok_or_else(|| err(name, format!("item {i} has no params")))?;
        let mut params = [f64::NAN; 7];
        for (k, p) in ps.iter().take(7).enumerate() {
            params[k] = num(Some(p));
        }
        rows.push((command, params));
    }
    f.pumps = pump_offs(&rows);
    for (i, (command, params)) in rows.iter().enumerate() {
        f.item(*command, params, name, i)?;
    }
    Ok(f.m)
}

/// Reads a MAVLink `QGC WPL 110` text (`name` for messages): line 0 is home.
pub fn read_wpl(text: &str, name: &str) -> Result<LoadedMission> {
    let mut lines = text.lines().filter(|l| !l.trim().is_empty());
    match lines.next() {
        Some(h) if h.trim().starts_with("QGC WPL") => {}
        _ => return Err(err(name, "the first line is not `QGC WPL 110`")),
    }
    let mut rows = Vec::new();
    for (n, l) in lines.enumerate() {
        let cols: Vec<&str> = l.split_whitespace().collect();
        if cols.len() < 12 {
            return Err(err(name, format!("line {}: {} columns, 12 expected", n + 2, cols.len())));
        }
        let parse = |k: usize| {
            cols[k].parse::<f64>().map_err(|_| err(name, format!("line {}: column {} is not a number", n + 2, k + 1)))
        };
        let command = cols[3].parse::<u16>().map_err(|_| err(name, format!("line {}: bad command", n + 2)))?;
        let mut params = [0.0; 7];
        for (k, p) in params.iter_mut().enumerate() {
            *p = parse(4 + k)?;
        }
        rows.push((command, params));
    }
    let Some(((_, h), rest)) = rows.split_first() else {
        return Err(err(name, "no home line"));
    };
    let home = (h[4] != 0.0 || h[5] != 0.0).then_some([h[5], h[4]]);
    let mut f = Flight::new(rest.len(), home, None);
    f.pumps = pump_offs(rest);
    for (i, (c, p)) in rest.iter().enumerate() {
        f.item(*c, p, name, i + 1)?;
    }
    Ok(f.m)
}

/// Reads a mission file's text: `.plan` JSON (text starting with `{`) or WPL.
pub fn read_mission(text: &str, name: &str) -> Result<LoadedMission> {
    if text.trim_start().starts_with('{') {
        read_qgc(text, name)
    } else {
        read_wpl(text, name)
    }
}
