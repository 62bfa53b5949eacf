//! The pickle state of a `Plan`: a small binary format that keeps every number bit for bit.
//!
//! Layout (little-endian): the magic `AGRIPLAN`, a format version, then the field's GeoJSON
//! text and the settings the plan was made with, then the core plan: algorithm, width, angles,
//! segments, waypoints, cells, home and the summary. The summary travels as JSON whose floats
//! are written as the hexadecimal of their bits, so that it stays exact and takes along any
//! field the core adds to it. Reading checks every length against the bytes left: a truncated or
//! foreign state is an error, never a panic or a huge allocation.

use agri_core::AgriError;
use agri_core::{Plan, Segment, SegmentKind, Summary, Waypoint};
use geo::{Coord, LineString, Polygon};
use serde_json::Value;

/// First bytes of a state.
const MAGIC: &[u8; 8] = b"AGRIPLAN";
/// Format version; bump it when the layout changes.
const VERSION: u32 = 3;
/// Prefix of a float written as its bits inside the summary JSON.
const FLOAT_TAG: &str = "f64:";

/// What a `Plan` object holds besides the core plan.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// The field as GeoJSON text (what was parsed).
    pub field_text: String,
    /// `origin` given to the parser (lon, lat), if any.
    pub origin: Option<[f64; 2]>,
    /// Clearance kept from obstacles, m.
    pub clearance_m: f64,
    /// Spray speed, m/s.
    pub speed_mps: f64,
    /// Transit speed, m/s.
    pub transit_speed_mps: f64,
}

struct W(Vec<u8>);

impl W {
    fn u8(&mut self, v: u8) {
        self.0.push(v);
    }
    fn u32(&mut self, v: u32) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn len(&mut self, n: usize) {
        self.0.extend_from_slice(&(n as u64).to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.0.extend_from_slice(&v.to_bits().to_le_bytes());
    }
    fn str(&mut self, s: &str) {
        self.len(s.len());
        self.0.extend_from_slice(s.as_bytes());
    }
    fn coord(&mut self, c: Coord<f64>) {
        self.f64(c.x);
        self.f64(c.y);
    }
    fn coords(&mut self, cs: &[Coord<f64>]) {
        self.len(cs.len());
        for &c in cs {
            self.coord(c);
        }
    }
    fn opt_pair(&mut self, p: Option<[f64; 2]>) {
        match p {
            Some([x, y]) => {
                self.u8(1);
                self.f64(x);
                self.f64(y);
            }
            None => self.u8(0),
        }
    }
}

struct R<'a> {
    b: &'a [u8],
}

fn corrupt(what: &str) -> AgriError {
    AgriError::field(format!("not a pickled agriplan.Plan ({what})"), "pickle state")
}

impl<'a> R<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], AgriError> {
        if self.b.len() < n {
            return Err(corrupt("truncated"));
        }
        let (h, t) = self.b.split_at(n);
        self.b = t;
        Ok(h)
    }
    fn array<const N: usize>(&mut self) -> Result<[u8; N], AgriError> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }
    fn u8(&mut self) -> Result<u8, AgriError> {
        Ok(self.array::<1>()?[0])
    }
    fn u32(&mut self) -> Result<u32, AgriError> {
        Ok(u32::from_le_bytes(self.array()?))
    }
    /// A count of items each at least `item_bytes` long: checked against what is left.
    fn len(&mut self, item_bytes: usize) -> Result<usize, AgriError> {
        let n = u64::from_le_bytes(self.array()?);
        let n = usize::try_from(n).map_err(|_| corrupt("length"))?;
        if n.checked_mul(item_bytes.max(1)).is_none_or(|total| total > self.b.len()) {
            return Err(corrupt("length"));
        }
        Ok(n)
    }
    fn f64(&mut self) -> Result<f64, AgriError> {
        Ok(f64::from_bits(u64::from_le_bytes(self.array()?)))
    }
    fn str(&mut self) -> Result<String, AgriError> {
        let n = self.len(1)?;
        String::from_utf8(self.take(n)?.to_vec()).map_err(|_| corrupt("text"))
    }
    fn coord(&mut self) -> Result<Coord<f64>, AgriError> {
        Ok(Coord { x: self.f64()?, y: self.f64()? })
    }
    fn coords(&mut self) -> Result<Vec<Coord<f64>>, AgriError> {
        let n = self.len(16)?;
        (0..n).map(|_| self.coord()).collect()
    }
    fn opt_pair(&mut self) -> Result<Option<[f64; 2]>, AgriError> {
        match self.u8()? {
            0 => Ok(None),
            1 => Ok(Some([self.f64()?, self.f64()?])),
            _ => Err(corrupt("option")),
        }
    }
}

fn kind_code(k: SegmentKind) -> u8 {
    match k {
        SegmentKind::Spray => 0,
        SegmentKind::Turn => 1,
        SegmentKind::Transit => 2,
    }
}

fn kind_of(c: u8) -> Result<SegmentKind, AgriError> {
    match c {
        0 => Ok(SegmentKind::Spray),
        1 => Ok(SegmentKind::Turn),
        2 => Ok(SegmentKind::Transit),
        _ => Err(corrupt("segment kind")),
    }
}

/// Floats to tagged strings of their bits (and back), through any JSON value.
fn tag_floats(v: &mut Value) {
    match v {
        Value::Number(n) if n.is_f64() => {
            if let Some(f) = n.as_f64() {
                *v = Value::String(format!("{FLOAT_TAG}{:016x}", f.to_bits()));
            }
        }
        Value::Array(a) => a.iter_mut().for_each(tag_floats),
        Value::Object(m) => m.values_mut().for_each(tag_floats),
        _ => {}
    }
}

fn untag_floats(v: &mut Value) {
    match v {
        Value::String(s) => {
            if let Some(bits) = s.strip_prefix(FLOAT_TAG).and_then(|h| u64::from_str_radix(h, 16).ok()) {
                if let Some(n) = serde_json::Number::from_f64(f64::from_bits(bits)) {
                    *v = Value::Number(n);
                }
            }
        }
        Value::Array(a) => a.iter_mut().for_each(untag_floats),
        Value::Object(m) => m.values_mut().for_each(untag_floats),
        _ => {}
    }
}

/// Encodes a plan and its settings.
pub fn encode(plan: &Plan, s: &Settings) -> Result<Vec<u8>, AgriError> {
    let mut w = W(Vec::with_capacity(1024));
    w.0.extend_from_slice(MAGIC);
    w.u32(VERSION);
    w.str(&s.field_text);
    w.opt_pair(s.origin);
    w.f64(s.clearance_m);
    w.f64(s.speed_mps);
    w.f64(s.transit_speed_mps);
    w.str(&plan.algorithm);
    w.f64(plan.width_m);
    w.len(plan.angles_deg.len());
    plan.angles_deg.iter().for_each(|&a| w.f64(a));
    w.len(plan.segments.len());
    for seg in &plan.segments {
        w.u8(kind_code(seg.kind));
        w.u32(seg.vehicle);
        w.u32(seg.sortie);
        w.coords(&seg.points);
        // Version 2: the prescription's rate of the line (a flag, then the rate).
        w.u8(u8::from(seg.rate_l_ha.is_some()));
        if let Some(r) = seg.rate_l_ha {
            w.f64(r);
        }
    }
    w.len(plan.waypoints.len());
    for p in &plan.waypoints {
        w.coord(p.pos);
        w.u8(u8::from(p.spray));
        w.f64(p.speed_mps);
        w.f64(p.t_s);
        w.u32(p.vehicle);
        w.u32(p.sortie);
        w.u8(u8::from(p.pump.is_some()));
        if let Some(v) = p.pump {
            w.f64(v);
        }
    }
    w.len(plan.cells.len());
    for c in &plan.cells {
        w.len(1 + c.interiors().len());
        for r in std::iter::once(c.exterior()).chain(c.interiors()) {
            w.coords(&r.0);
        }
    }
    w.opt_pair(plan.home.map(|h| [h.x, h.y]));
    let mut summary = serde_json::to_value(&plan.summary).map_err(|e| AgriError::Internal(format!("summary: {e}")))?;
    tag_floats(&mut summary);
    w.str(&summary.to_string());
    Ok(w.0)
}

/// Decodes what [`encode`] wrote.
pub fn decode(bytes: &[u8]) -> Result<(Plan, Settings), AgriError> {
    let mut r = R { b: bytes };
    if r.take(MAGIC.len())? != MAGIC {
        return Err(corrupt("magic"));
    }
    if r.u32()? != VERSION {
        return Err(corrupt("written by another version of agriplan"));
    }
    let s = Settings {
        field_text: r.str()?,
        origin: r.opt_pair()?,
        clearance_m: r.f64()?,
        speed_mps: r.f64()?,
        transit_speed_mps: r.f64()?,
    };
    let mut plan = Plan { algorithm: r.str()?, width_m: r.f64()?, ..Default::default() };
    let n = r.len(8)?;
    plan.angles_deg = (0..n).map(|_| r.f64()).collect::<Result<_, _>>()?;
    let n = r.len(18)?;
    for _ in 0..n {
        let kind = kind_of(r.u8()?)?;
        let (vehicle, sortie) = (r.u32()?, r.u32()?);
        let points = r.coords()?;
        let rate_l_ha = match r.u8()? {
            0 => None,
            1 => Some(r.f64()?),
            _ => return Err(corrupt("segment rate")),
        };
        plan.segments.push(Segment { kind, vehicle, sortie, points, rate_l_ha });
    }
    let n = r.len(42)?;
    for _ in 0..n {
        let pos = r.coord()?;
        let spray = r.u8()? != 0;
        let (speed_mps, t_s) = (r.f64()?, r.f64()?);
        let (vehicle, sortie) = (r.u32()?, r.u32()?);
        let pump = match r.u8()? {
            0 => None,
            1 => Some(r.f64()?),
            _ => return Err(corrupt("waypoint pump")),
        };
        plan.waypoints.push(Waypoint { pos, spray, speed_mps, t_s, vehicle, sortie, pump });
    }
    let n = r.len(8)?;
    for _ in 0..n {
        let k = r.len(8)?;
        let mut rings = Vec::with_capacity(k);
        for _ in 0..k {
            rings.push(LineString::from(r.coords()?));
        }
        let mut it = rings.into_iter();
        let ext = it.next().ok_or_else(|| corrupt("cell"))?;
        plan.cells.push(Polygon::new(ext, it.collect()));
    }
    plan.home = r.opt_pair()?.map(|[x, y]| Coord { x, y });
    let mut summary: Value = serde_json::from_str(&r.str()?).map_err(|_| corrupt("summary"))?;
    untag_floats(&mut summary);
    plan.summary = serde_json::from_value::<Summary>(summary).map_err(|_| corrupt("summary"))?;
    if !r.b.is_empty() {
        return Err(corrupt("trailing bytes"));
    }
    Ok((plan, s))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> (Plan, Settings) {
        let mut p =
            Plan { algorithm: "grid".into(), width_m: 5.0, angles_deg: vec![0.1 + 0.2, -3.5], ..Default::default() };
        p.segments.push(Segment {
            kind: SegmentKind::Turn,
            vehicle: 0,
            sortie: 2,
            points: vec![Coord { x: 1.0 / 3.0, y: 2.0 }, Coord { x: -0.0, y: 1e300 }],
            rate_l_ha: Some(12.5),
        });
        p.waypoints.push(Waypoint {
            pos: Coord { x: 1.0, y: 2.0 },
            spray: true,
            speed_mps: 5.0,
            t_s: 0.7,
            vehicle: 0,
            sortie: 2,
            pump: Some(0.375),
        });
        let ring = LineString::from(vec![(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 0.0)]);
        p.cells.push(Polygon::new(ring.clone(), vec![ring]));
        p.home = Some(Coord { x: 0.5, y: 0.25 });
        p.summary.coverage_pct = 99.123_456_789_012_34;
        p.summary.n_cells = 1;
        let s = Settings {
            field_text: "{\"é\":1}".into(),
            origin: Some([7.1, 50.2]),
            clearance_m: 1.0,
            speed_mps: 5.0,
            transit_speed_mps: 8.0,
        };
        (p, s)
    }

    #[test]
    fn round_trip_is_bit_exact() {
        let (p, s) = sample();
        let b = encode(&p, &s).unwrap();
        let (q, t) = decode(&b).unwrap();
        assert_eq!(q, p);
        assert_eq!(t, s);
        assert_eq!(q.summary.coverage_pct.to_bits(), p.summary.coverage_pct.to_bits());
    }

    #[test]
    fn every_truncation_and_garbage_is_an_error() {
        let (p, s) = sample();
        let b = encode(&p, &s).unwrap();
        for n in 0..b.len() {
            assert!(decode(&b[..n]).is_err(), "prefix of {n} bytes");
        }
        let mut c = b.clone();
        c.push(0);
        assert!(decode(&c).is_err());
        // A huge length is refused without allocating it.
        let mut h = b[..12].to_vec();
        h.extend_from_slice(&u64::MAX.to_le_bytes());
        assert!(decode(&h).is_err());
    }
}
