//! An ISO 11783-10 task's prescription: its treatment zones (`TZN`: polygons `PLN` and process
//! data values `PDV`) or its grid (`GRD`, [`super::grid`]).
//!
//! - The task: the one task with treatment zones or a grid, else the one chosen by
//!   [`RxOptions::task`] (id `TSK@A` or designator `TSK@B`), else the one on
//!   [`RxOptions::partfield`]; several and no choice are refused with the list.
//! - The rate of a zone is its setpoint PDV: DDI 1 (Setpoint Volume Per Area Application Rate,
//!   0.01 mm³/m² per unit: 1e-4 L/ha) or DDI 6 (Setpoint Mass Per Area Application Rate, mg/m²:
//!   0.01 kg/ha per unit), the mass converted with the product's density (kg/ha ÷ kg/L), or
//!   DDI 11 (Setpoint Count Per Area Application Rate, 0.001 seeds or plants per m² per unit: a
//!   seeding map), the count converted with the volume of a thousand seeds (seeds/m² × 1e4 m²/ha
//!   × ml/1000 ÷ 1e6 ml/L ÷ 1000 = seeds/m² × ml ÷ 100). Any other quantity is refused naming the
//!   zone and the DDI.
//! - Zones with polygons are the prescription's zones, in TZN order. The task's default zone
//!   (`TSK@H`), when it has no polygons and the task no grid, covers the task's partfield
//!   (`TSK@E`) outside the other zones; the position-lost (`TSK@I`) and out-of-field (`TSK@J`)
//!   zones are not areas and are left out.

use super::{check_rate, Rx, RxOptions, RxZone};
use crate::isoxml::{attr_u32, read_pfd, ring};
use crate::model::{attach_holes, geo_polygon, Poly};
use crate::{parse_xml, text_of, ImportError, ImportOptions};
use roxmltree::{Document, Node};
use std::collections::BTreeMap;

pub(crate) const FORMAT: &str = "ISOXML";

/// DDI of the setpoint volume per area application rate, 0.01 mm³/m² per unit.
pub const DDI_VOLUME_PER_AREA: u16 = 1;
/// DDI of the setpoint mass per area application rate, 1 mg/m² per unit.
pub const DDI_MASS_PER_AREA: u16 = 6;
/// Litres per hectare of one unit of DDI 1: 0.01 mm³/m² = 1e-8 L per 1e-4 ha.
pub const L_HA_PER_DDI1_UNIT: f64 = 1e-4;
/// Kilograms per hectare of one unit of DDI 6: 1 mg/m² = 1e-6 kg per 1e-4 ha.
pub const KG_HA_PER_DDI6_UNIT: f64 = 0.01;
/// DDI of the setpoint count per area application rate, 0.001 per m² per unit.
pub const DDI_COUNT_PER_AREA: u16 = 11;
/// Seeds (or plants) per m² of one unit of DDI 11.
pub const PER_M2_PER_DDI11_UNIT: f64 = 0.001;
/// Kilograms per litre of one unit of `PDT@H` (DensityMassPerVolume, mg/L).
const KG_L_PER_PDT_H_UNIT: f64 = 1e-6;

/// The DDI's name and unit in the ISO 11783-11 dictionary, for the application rates an ISOXML
/// prescription carries (others by number).
pub fn ddi_name(ddi: u16) -> String {
    const KIND: [&str; 5] = ["Setpoint", "Actual", "Default", "Minimum", "Maximum"];
    let (quantity, unit) = match ddi {
        1..=5 => ("Volume Per Area", "mm³/m²"),
        6..=10 => ("Mass Per Area", "mg/m²"),
        11..=15 => ("Count Per Area", "1/m²: seeds or plants"),
        16..=20 => ("Spacing", "mm"),
        21..=25 => ("Volume Per Volume", "mm³/m³"),
        26..=30 => ("Mass Per Mass", "mg/kg"),
        31..=35 => ("Volume Per Mass", "mm³/kg"),
        36..=40 => ("Volume Per Time", "mm³/s"),
        41..=45 => ("Mass Per Time", "mg/s"),
        46..=50 => ("Count Per Time", "1/s"),
        _ => return format!("DDI {ddi} (not an application rate per area)"),
    };
    let kind = KIND[usize::from((ddi - 1) % 5)];
    format!("DDI {ddi} ({kind} {quantity} Application Rate, {unit})")
}

/// What the task data holds, across TASKDATA.XML and its external files.
pub(crate) struct Data<'a, 'input> {
    docs: &'a [Document<'input>],
}

impl<'a, 'input> Data<'a, 'input> {
    /// The top-level elements named `tag` of every document.
    pub(crate) fn all(&self, tag: &'static str) -> impl Iterator<Item = Node<'a, 'input>> + 'a {
        self.docs.iter().flat_map(move |d| d.root_element().children().filter(move |n| n.has_tag_name(tag)))
    }

    fn by_id(&self, tag: &'static str, id: &str) -> Option<Node<'a, 'input>> {
        self.all(tag).find(|n| n.attribute("A").map(str::trim) == Some(id))
    }
}

pub(crate) fn children<'a, 'i>(n: Node<'a, 'i>, tag: &'static str) -> impl Iterator<Item = Node<'a, 'i>> {
    n.children().filter(move |c| c.has_tag_name(tag))
}

/// `task TSK1 "name"`.
pub(crate) fn task_label(t: Node) -> String {
    let id = t.attribute("A").unwrap_or("?").trim();
    match t.attribute("B").map(str::trim).filter(|s| !s.is_empty()) {
        Some(b) => format!("task {id} \"{b}\""),
        None => format!("task {id}"),
    }
}

/// `treatment zone 3 "north"`.
pub(crate) fn zone_label(z: Node) -> String {
    let code = z.attribute("A").unwrap_or("?").trim();
    match z.attribute("B").map(str::trim).filter(|s| !s.is_empty()) {
        Some(b) => format!("treatment zone {code} \"{b}\""),
        None => format!("treatment zone {code}"),
    }
}

/// How a zone's rate becomes litres per hectare.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Quantity {
    /// DDI 1.
    Volume,
    /// DDI 6, with the product's density, kg/L.
    Mass { density_kg_l: f64 },
    /// DDI 11, with the volume of a thousand seeds, ml.
    Count { ml_per_1000: f64 },
}

/// A zone's rate PDV: its place among the zone's PDVs (a grid of type 2 has one value per PDV
/// in each cell), its value and how it converts.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct RatePdv {
    pub index: usize,
    pub value: i64,
    pub quantity: Quantity,
}

impl RatePdv {
    /// The rate of a PDV value `v` in L/ha, and in the file's own unit when that is not L/ha.
    pub fn convert(&self, v: i64) -> (f64, Option<String>) {
        match self.quantity {
            Quantity::Volume => (v as f64 * L_HA_PER_DDI1_UNIT, None),
            Quantity::Mass { density_kg_l } => {
                let kg_ha = v as f64 * KG_HA_PER_DDI6_UNIT;
                (kg_ha / density_kg_l, Some(format!("{kg_ha:.2} kg/ha at {density_kg_l} kg/L")))
            }
            Quantity::Count { ml_per_1000 } => {
                let per_m2 = v as f64 * PER_M2_PER_DDI11_UNIT;
                (per_m2 * ml_per_1000 / 100.0, Some(format!("{per_m2:.3} seeds/m² at {ml_per_1000} ml per 1000")))
            }
        }
    }
}

/// How a mass or count per area becomes a volume: the factor (given or the product's), the
/// quantity it makes, the rate in words and what to give when the factor is missing.
type Conversion = (Option<f64>, fn(f64) -> Quantity, String, &'static str);

/// The rate PDV of a zone (`what` names it).
pub(crate) fn rate_pdv(data: &Data, zone: Node, what: &str, opts: &RxOptions) -> Result<RatePdv, ImportError> {
    let bad = |m: String| ImportError::invalid(FORMAT, format!("{what}: {m}"));
    let pdvs: Vec<Node> = children(zone, "PDV").collect();
    let mut rates = Vec::new();
    let mut others = Vec::new();
    for (index, p) in pdvs.iter().enumerate() {
        let ddi = p.attribute("A").and_then(|a| u16::from_str_radix(a.trim(), 16).ok());
        let Some(ddi) = ddi else {
            return Err(bad(format!("PDV {index}: its DDI (A) {:?} is not a hexadecimal number", p.attribute("A"))));
        };
        let value = p.attribute("B").and_then(|b| b.trim().parse::<i64>().ok());
        let Some(value) = value else {
            return Err(bad(format!(
                "PDV {index} ({}): its value (B) {:?} is not an integer",
                ddi_name(ddi),
                p.attribute("B")
            )));
        };
        match ddi {
            DDI_VOLUME_PER_AREA | DDI_MASS_PER_AREA | DDI_COUNT_PER_AREA => rates.push((index, ddi, value, *p)),
            _ => others.push(ddi_name(ddi)),
        }
    }
    let (index, ddi, value, pdv) = match rates.as_slice() {
        [one] => *one,
        [] if others.is_empty() => return Err(bad("no process data value (PDV): the zone has no rate".into())),
        [] => {
            return Err(bad(format!(
                "its rate is {}, not a volume per area (DDI 1, litres per hectare): it cannot be sprayed",
                others.join(", ")
            )))
        }
        many => {
            let list: Vec<String> = many
                .iter()
                .map(|(_, d, v, p)| {
                    product_of(data, *p).map_or(format!("{} = {v}", ddi_name(*d)), |pd| {
                        format!("{} = {v} of \"{}\"", ddi_name(*d), pd.name)
                    })
                })
                .collect();
            return Err(bad(format!("several rates ({}): one product per prescription", list.join("; "))));
        }
    };
    if ddi == DDI_VOLUME_PER_AREA {
        return Ok(RatePdv { index, value, quantity: Quantity::Volume });
    }
    // A mass or a count per area: converted with the product's density or seed volume, given or
    // the task's own, else refused naming the flag.
    let product = product_of(data, pdv);
    let (conversion, quantity, what, ask): Conversion = if ddi == DDI_COUNT_PER_AREA {
        (
            opts.product_ml_per_1000.or(product.as_ref().and_then(|p| p.ml_per_1000)),
            |ml_per_1000| Quantity::Count { ml_per_1000 },
            format!("a count per area, {} = {:.3} seeds/m²", ddi_name(ddi), value as f64 * PER_M2_PER_DDI11_UNIT),
            "the volume of a thousand seeds with --product-ml-per-1000 (litres per hectare = seeds/m² × ml ÷ 100)",
        )
    } else {
        (
            opts.product_density_kg_l.or(product.as_ref().and_then(|p| p.density_kg_l)),
            |density_kg_l| Quantity::Mass { density_kg_l },
            format!("a mass per area, {} = {:.2} kg/ha", ddi_name(ddi), value as f64 * KG_HA_PER_DDI6_UNIT),
            "the product's density with --product-density-kg-l (litres per hectare = kg/ha ÷ kg/L)",
        )
    };
    match conversion {
        Some(c) => Ok(RatePdv { index, value, quantity: quantity(c) }),
        None => Err(bad(format!(
            "its rate is {what}{}, not a volume per area (DDI 1): give {ask}",
            product.map(|p| format!(" of \"{}\"", p.name)).unwrap_or_default()
        ))),
    }
}

/// A product of the task data (`PDT`): what converts its rates to litres.
pub(crate) struct Product {
    /// Its designator (`PDT@B`), else its id.
    pub name: String,
    /// Its density, kg/L (`PDT@H`, mg/L).
    pub density_kg_l: Option<f64>,
    /// The volume of a thousand of its seeds or plants, ml (`PDT@J`, ml per 1000).
    pub ml_per_1000: Option<f64>,
}

/// The product a PDV names (`PDV@C`).
fn product_of(data: &Data, pdv: Node) -> Option<Product> {
    let id = pdv.attribute("C")?.trim();
    let pdt = data.by_id("PDT", id)?;
    let positive = |a: &str| pdt.attribute(a).and_then(|h| h.trim().parse::<f64>().ok()).filter(|h| *h > 0.0);
    Some(Product {
        name: pdt.attribute("B").unwrap_or(id).trim().to_string(),
        density_kg_l: positive("H").map(|h| h * KG_L_PER_PDT_H_UNIT),
        ml_per_1000: positive("J"),
    })
}

/// Polygons of a zone's `PLN`s: `LSG A=1` rings exteriors, `A=2` holes.
fn zone_polys(zone: Node, what: &str) -> Result<Vec<Poly>, ImportError> {
    let mut parts = Vec::new();
    let mut holes = Vec::new();
    for (k, pln) in children(zone, "PLN").enumerate() {
        for (j, lsg) in children(pln, "LSG").enumerate() {
            let lwhat = format!("{what}, polygon {}, line string {}", k + 1, j + 1);
            match (attr_u32(lsg, "A"), ring(lsg, &lwhat)?) {
                (_, None) => {}
                (Some(2), Some(r)) => holes.push(r),
                (_, Some(r)) => parts.push(Poly { exterior: r, holes: vec![] }),
            }
        }
    }
    attach_holes(&mut parts, holes);
    Ok(parts)
}

/// Reads the prescription of a task from `TASKDATA.XML` text and its external files.
pub fn read(text: &str, sibling: &dyn Fn(&str) -> Option<Vec<u8>>, opts: &RxOptions) -> Result<Rx, ImportError> {
    let mut notes = Vec::new();
    let mut texts = vec![text.to_string()];
    {
        let doc = parse_xml(text, FORMAT)?;
        let root = doc.root_element();
        if !root.has_tag_name("ISO11783_TaskData") {
            return Err(ImportError::invalid(
                FORMAT,
                format!("the root element is <{}>, not <ISO11783_TaskData>", root.tag_name().name()),
            ));
        }
        for xfr in children(root, "XFR") {
            let Some(name) = xfr.attribute("A").map(str::trim) else { continue };
            if xfr.attribute("B").map(str::trim).unwrap_or("1") != "1" {
                continue;
            }
            let file = format!("{name}.XML");
            match sibling(&file) {
                Some(bytes) => match text_of(&bytes) {
                    Some(t) => texts.push(t.to_string()),
                    None => {
                        return Err(ImportError::invalid(FORMAT, format!("external file {file} is not UTF-8 text")))
                    }
                },
                None => notes.push(format!("external file {file} not found beside TASKDATA.XML")),
            }
        }
    }
    let docs = texts
        .iter()
        .enumerate()
        .map(|(i, t)| {
            parse_xml(t, FORMAT).map_err(|e| {
                if i == 0 {
                    e
                } else {
                    ImportError::invalid(FORMAT, format!("an external file: {e}"))
                }
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    let data = Data { docs: &docs };
    let task = choose_task(&data, opts)?;
    let tl = task_label(task);
    let zones_by_code: BTreeMap<u32, Node> =
        children(task, "TZN").filter_map(|z| attr_u32(z, "A").map(|c| (c, z))).collect();
    let code_of = |a: &str| attr_u32(task, a);
    let (default, lost, out_of_field) = (code_of("H"), code_of("I"), code_of("J"));
    let mut rx = Rx { notes, ..Default::default() };
    for z in children(task, "TZN") {
        let what = format!("{tl}, {}", zone_label(z));
        let polys = zone_polys(z, &what)?;
        if polys.is_empty() {
            continue;
        }
        let pdv = rate_pdv(&data, z, &what, opts)?;
        let (rate, given) = pdv.convert(pdv.value);
        check_rate(FORMAT, &what, rate, &given.clone().unwrap_or(format!("{rate} L/ha")))?;
        rx.zones.push(RxZone { name: zone_name(task, z), source: what, rate_l_ha: rate, given, polys });
    }
    nest(&mut rx);
    let grid = children(task, "GRD").next();
    if let Some(g) = grid {
        super::grid::read(&data, task, g, &zones_by_code, sibling, opts, &mut rx)?;
    }
    if let Some(z) = default.and_then(|c| zones_by_code.get(&c)).filter(|z| children(**z, "PLN").next().is_none()) {
        if grid.is_none() {
            default_zone(&data, task, *z, opts, &mut rx)?;
        }
    }
    let skipped = [lost, out_of_field].iter().flatten().filter(|c| zones_by_code.contains_key(c)).count();
    if skipped > 0 {
        rx.notes.push(format!("{tl}: the position-lost and out-of-field treatment zones are not areas: left out"));
    }
    if let Some(d) = opts.product_density_kg_l {
        rx.notes.push(format!("masses per area converted to litres per hectare at {d} kg/L (--product-density-kg-l)"));
    }
    if let Some(v) = opts.product_ml_per_1000 {
        rx.notes.push(format!(
            "counts per area converted to litres per hectare at {v} ml per 1000 (--product-ml-per-1000)"
        ));
    }
    rx.notes.insert(0, format!("prescription of {tl}"));
    Ok(rx)
}

/// The name of a zone in the summary: `TSK1 zone 3 "north"`.
pub(crate) fn zone_name(task: Node, z: Node) -> String {
    let id = task.attribute("A").unwrap_or("?").trim();
    let code = z.attribute("A").unwrap_or("?").trim();
    match z.attribute("B").map(str::trim).filter(|s| !s.is_empty()) {
        Some(b) => format!("{id} zone {code} {b}"),
        None => format!("{id} zone {code}"),
    }
}

/// The task's default zone over its partfield outside the other zones.
fn default_zone(data: &Data, task: Node, z: Node, opts: &RxOptions, rx: &mut Rx) -> Result<(), ImportError> {
    use geo::{BooleanOps, MultiPolygon};
    let tl = task_label(task);
    let what = format!("{tl}, {} (the default zone)", zone_label(z));
    let pdv = rate_pdv(data, z, &what, opts)?;
    let (rate, given) = pdv.convert(pdv.value);
    check_rate(FORMAT, &what, rate, &given.clone().unwrap_or(format!("{rate} L/ha")))?;
    let pfd_id = task.attribute("E").map(str::trim).unwrap_or("");
    let pfd = data.by_id("PFD", pfd_id).map(|p| read_pfd(p, &ImportOptions::default())).transpose()?;
    let Some(parts) = pfd.map(|c| c.parts).filter(|p| !p.is_empty()) else {
        rx.notes.push(format!(
            "{what}, {rate:.2} L/ha, applies outside the zones, but the task's partfield {pfd_id:?} has no boundary here: the area outside the zones gets --rate-l-ha"
        ));
        return Ok(());
    };
    let field = MultiPolygon::new(parts.iter().map(to_geo).collect());
    let zones = geo::unary_union(rx.zones.iter().flat_map(|z| z.polys.iter().map(to_geo)).collect::<Vec<_>>().iter());
    let rest = if zones.0.is_empty() { field } else { field.difference(&zones) };
    let polys = from_geo(&rest);
    if polys.is_empty() {
        return Ok(());
    }
    rx.zones.push(RxZone { name: zone_name(task, z), source: what, rate_l_ha: rate, given, polys });
    Ok(())
}

/// A polygon as geo's (lon/lat degrees: the boolean operations are planar, which over a field's
/// extent moves no vertex).
fn to_geo(p: &Poly) -> geo::Polygon<f64> {
    let mut g = geo_polygon(&p.exterior);
    for h in &p.holes {
        g.interiors_push(geo_polygon(h).exterior().clone());
    }
    g
}

/// Smallest polygon kept from a boolean operation, degrees² (about a square centimetre at
/// mid-latitudes): smaller ones are round-off along shared edges.
const SLIVER_DEG2: f64 = 1e-14;

/// geo polygons as [`Poly`]s, slivers left out.
fn from_geo(mp: &geo::MultiPolygon<f64>) -> Vec<Poly> {
    use geo::Area;
    mp.0.iter()
        .filter(|p| p.unsigned_area() > SLIVER_DEG2)
        .map(|p| Poly { exterior: open(p.exterior()), holes: p.interiors().iter().map(open).collect() })
        .collect()
}

/// Nested zones: a zone that lies wholly inside another zone of a different rate is cut out of
/// it, so that the inner zone's rate applies there (farm software such as Farmdok writes a small
/// zone inside a large one without a hole in the large one). Zones that overlap only in part
/// are left as they are, for the planner to refuse.
fn nest(rx: &mut Rx) {
    use geo::{Area, BooleanOps, BoundingRect, MultiPolygon};
    let areas: Vec<MultiPolygon<f64>> =
        rx.zones.iter().map(|z| MultiPolygon::new(z.polys.iter().map(to_geo).collect())).collect();
    let boxes: Vec<Option<geo::Rect<f64>>> = areas.iter().map(|a| a.bounding_rect()).collect();
    let inside = |b: Option<geo::Rect<f64>>, a: Option<geo::Rect<f64>>| match (a, b) {
        (Some(a), Some(b)) => {
            b.min().x >= a.min().x && b.max().x <= a.max().x && b.min().y >= a.min().y && b.max().y <= a.max().y
        }
        _ => false,
    };
    let mut cut = areas.clone();
    let mut changed = vec![false; areas.len()];
    for i in 0..areas.len() {
        for j in 0..areas.len() {
            if i == j || rx.zones[i].rate_l_ha == rx.zones[j].rate_l_ha || !inside(boxes[j], boxes[i]) {
                continue;
            }
            let (ai, aj) = (areas[i].unsigned_area(), areas[j].unsigned_area());
            // Wholly inside (what of j lies outside i is round-off, a millionth of j) and smaller:
            // two equal zones of different rates stay, for the planner to refuse.
            if aj > 0.0 && aj < ai * (1.0 - 1e-6) && areas[j].difference(&areas[i]).unsigned_area() <= 1e-6 * aj {
                cut[i] = cut[i].difference(&areas[j]);
                changed[i] = true;
            }
        }
    }
    for (i, mp) in cut.iter().enumerate() {
        if changed[i] {
            rx.zones[i].polys = from_geo(mp);
            rx.notes.push(format!("{}: the zones inside it are cut out of it (nested zones)", rx.zones[i].source));
        }
    }
    rx.zones.retain(|z| !z.polys.is_empty());
}

/// A closed geo ring as an open ring of positions.
pub(crate) fn open(ls: &geo::LineString<f64>) -> Vec<[f64; 2]> {
    let mut v: Vec<[f64; 2]> = ls.0.iter().map(|c| [c.x, c.y]).collect();
    if v.len() > 1 && v.first() == v.last() {
        v.pop();
    }
    v
}

/// The task whose prescription is read (see the module documentation).
fn choose_task<'a, 'i>(data: &Data<'a, 'i>, opts: &RxOptions) -> Result<Node<'a, 'i>, ImportError> {
    let with_rx: Vec<Node> = data
        .all("TSK")
        .filter(|t| children(*t, "TZN").next().is_some() || children(*t, "GRD").next().is_some())
        .collect();
    let list = || -> String {
        with_rx
            .iter()
            .map(|t| {
                let zones = children(*t, "TZN").count();
                let grid = if children(*t, "GRD").next().is_some() { ", a grid" } else { "" };
                let pfd = t.attribute("E").map(|e| format!(" on partfield {}", e.trim())).unwrap_or_default();
                format!("{}{pfd} ({zones} treatment zones{grid})", task_label(*t))
            })
            .collect::<Vec<_>>()
            .join("; ")
    };
    if let Some(want) = opts.task.as_deref().map(str::trim) {
        let hits: Vec<Node> = with_rx
            .iter()
            .copied()
            .filter(|t| {
                t.attribute("A").map(str::trim) == Some(want)
                    || t.attribute("B").is_some_and(|b| b.trim().eq_ignore_ascii_case(want))
            })
            .collect();
        return match hits.as_slice() {
            [one] => Ok(*one),
            [] => Err(ImportError::invalid(
                FORMAT,
                format!(
                    "--prescription-task {want}: no task with a prescription has that id or designator; the tasks: {}",
                    list()
                ),
            )),
            _ => Err(ImportError::invalid(
                FORMAT,
                format!("--prescription-task {want}: names several tasks ({}): choose by id", list()),
            )),
        };
    }
    match with_rx.as_slice() {
        [] => {
            return Err(ImportError::invalid(
                FORMAT,
                "the task data has no task with treatment zones (TZN) or a grid (GRD): no prescription",
            ))
        }
        [one] => return Ok(*one),
        _ => {}
    }
    if let Some(pf) = opts.partfield.as_deref().map(str::trim) {
        let pfd_named = |id: &str| {
            data.by_id("PFD", id).is_some_and(|p| p.attribute("C").is_some_and(|c| c.trim().eq_ignore_ascii_case(pf)))
        };
        let on: Vec<Node> = with_rx
            .iter()
            .copied()
            .filter(|t| t.attribute("E").map(str::trim).is_some_and(|e| e == pf || pfd_named(e)))
            .collect();
        if let [one] = on.as_slice() {
            return Ok(*one);
        }
    }
    Err(ImportError::invalid(
        FORMAT,
        format!(
            "the task data holds {} tasks with a prescription: {}; choose one with --prescription-task ID",
            with_rx.len(),
            list()
        ),
    ))
}
