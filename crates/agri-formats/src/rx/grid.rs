//! An ISOXML task's grid (`GRD`): a raster of cells over lon/lat whose binary file (`GRD@G`
//! `.BIN`, beside TASKDATA.XML or in the same folder of its zip) gives each cell its rate.
//!
//! `GRD@A`/`B` are the south-west corner (north, east in degrees), `C`/`D` a cell's size north
//! and east, `E` the columns, `F` the rows; cells are stored row by row from the south, each row
//! from the west. Type 1 (`GRD@I`=1): one byte per cell, the code of the treatment zone whose
//! rate applies. Type 2: per cell a little-endian 32-bit signed value for each PDV of the
//! treatment zone `GRD@J`, in the PDVs' order; the rate PDV's value is the cell's rate, in that
//! PDV's DDI unit. Cells of one rate become one zone; the grid's rectangle is the prescription's
//! coverage, and a field that reaches beyond it is refused by the planner.

use super::isoxml::{children, rate_pdv, task_label, zone_label, zone_name, Data, FORMAT};
use super::{check_rate, Rx, RxOptions, RxZone};
use crate::model::Poly;
use crate::ImportError;
use roxmltree::Node;
use std::collections::BTreeMap;

/// Most cells read: a 2 km × 2 km field in 1 m cells; beyond it, a runaway header.
pub const MAX_GRID_CELLS: u64 = 4_000_000;

/// Largest cell accepted, degrees (about 100 km): beyond it the header is not a field's grid.
const MAX_CELL_DEG: f64 = 1.0;

/// The grid's header.
struct Header {
    lat0: f64,
    lon0: f64,
    dlat: f64,
    dlon: f64,
    cols: usize,
    rows: usize,
    file: String,
    kind: u32,
}

fn header(g: Node, what: &str) -> Result<Header, ImportError> {
    let bad = |m: String| ImportError::invalid(FORMAT, format!("{what}: {m}"));
    let num = |a: &str| -> Result<f64, ImportError> {
        g.attribute(a)
            .and_then(|v| v.trim().parse::<f64>().ok())
            .filter(|v| v.is_finite())
            .ok_or_else(|| bad(format!("GRD@{a} {:?} is not a finite number", g.attribute(a))))
    };
    let int = |a: &str| -> Result<u64, ImportError> {
        g.attribute(a)
            .and_then(|v| v.trim().parse::<u64>().ok())
            .ok_or_else(|| bad(format!("GRD@{a} {:?} is not a whole number", g.attribute(a))))
    };
    let (lat0, lon0, dlat, dlon) = (num("A")?, num("B")?, num("C")?, num("D")?);
    let (cols, rows, kind) = (int("E")?, int("F")?, int("I")?);
    if !(dlat > 0.0 && dlat <= MAX_CELL_DEG && dlon > 0.0 && dlon <= MAX_CELL_DEG) {
        return Err(bad(format!("cells of {dlat}° × {dlon}°: a cell's size is above 0 and at most {MAX_CELL_DEG}°")));
    }
    if cols == 0 || rows == 0 || cols.saturating_mul(rows) > MAX_GRID_CELLS {
        return Err(bad(format!("{cols} columns × {rows} rows: between 1 and {MAX_GRID_CELLS} cells")));
    }
    let (lat1, lon1) = (lat0 + dlat * rows as f64, lon0 + dlon * cols as f64);
    if !(lat0 >= -90.0 && lat1 <= 90.0 && lon0 >= -180.0 && lon1 <= 180.0) {
        return Err(bad(format!("the grid ({lat0}..{lat1} north, {lon0}..{lon1} east) is not within lon/lat")));
    }
    if kind != 1 && kind != 2 {
        return Err(bad(format!("grid type (GRD@I) {kind}: ISOXML grids are of type 1 or 2")));
    }
    let file =
        g.attribute("G").map(str::trim).filter(|s| !s.is_empty()).ok_or_else(|| bad("no file name (GRD@G)".into()))?;
    Ok(Header {
        lat0,
        lon0,
        dlat,
        dlon,
        cols: cols as usize,
        rows: rows as usize,
        file: file.to_string(),
        kind: kind as u32,
    })
}

/// Reads the grid `g` of `task` into `rx`: its zones (one per rate) and its coverage.
pub(crate) fn read(
    data: &Data,
    task: Node,
    g: Node,
    zones: &BTreeMap<u32, Node>,
    sibling: &dyn Fn(&str) -> Option<Vec<u8>>,
    opts: &RxOptions,
    rx: &mut Rx,
) -> Result<(), ImportError> {
    let tl = task_label(task);
    let gwhat = format!("{tl}, grid");
    let h = header(g, &gwhat)?;
    let gwhat = format!("{tl}, grid {}", h.file);
    let bad = |m: String| ImportError::invalid(FORMAT, format!("{gwhat}: {m}"));
    let bin = format!("{}.BIN", h.file);
    let bytes = sibling(&bin).ok_or_else(|| {
        bad(format!("its file {bin} is not beside TASKDATA.XML: give the whole TASKDATA folder (or its zip)"))
    })?;
    let cells = h.cols * h.rows;
    // The value of each cell: its key (a zone code, or the rate's bits) and rate in L/ha.
    let mut rate_of_code: BTreeMap<u8, (f64, Option<String>, String, String)> = BTreeMap::new();
    let at = |r: usize, c: usize| {
        format!(
            "{gwhat}, cell at row {r}, column {c} (its south-west corner {:.7} N, {:.7} E)",
            h.lat0 + r as f64 * h.dlat,
            h.lon0 + c as f64 * h.dlon
        )
    };
    let mut keys: Vec<u64> = Vec::with_capacity(cells);
    // Per key: rate, the rate as given, name, source.
    let mut info: BTreeMap<u64, (f64, Option<String>, String, String)> = BTreeMap::new();
    if h.kind == 1 {
        if bytes.len() != cells {
            return Err(bad(format!(
                "{bin} has {} bytes; a type-1 grid of {} × {} cells has {cells}",
                bytes.len(),
                h.cols,
                h.rows
            )));
        }
        for r in 0..h.rows {
            for c in 0..h.cols {
                let code = bytes[r * h.cols + c];
                if !rate_of_code.contains_key(&code) {
                    let z = zones.get(&u32::from(code)).ok_or_else(|| {
                        ImportError::invalid(
                            FORMAT,
                            format!(
                                "{}: treatment zone code {code} is not a treatment zone (TZN) of the task",
                                at(r, c)
                            ),
                        )
                    })?;
                    let what = format!("{tl}, {} (in {bin})", zone_label(*z));
                    let pdv = rate_pdv(data, *z, &what, opts)?;
                    let (rate, given) = pdv.convert(pdv.value);
                    check_rate(FORMAT, &what, rate, &given.clone().unwrap_or(format!("{rate} L/ha")))?;
                    rate_of_code.insert(code, (rate, given, zone_name(task, *z), what));
                }
                keys.push(u64::from(code));
                info.entry(u64::from(code)).or_insert_with(|| rate_of_code[&code].clone());
            }
        }
    } else {
        let j = crate::isoxml::attr_u32(g, "J")
            .ok_or_else(|| bad("a type-2 grid names its treatment zone in GRD@J; there is none".into()))?;
        let z = *zones
            .get(&j)
            .ok_or_else(|| bad(format!("GRD@J names treatment zone {j}, which the task does not have")))?;
        let what = format!("{tl}, {} (the values of {bin})", zone_label(z));
        let layers = children(z, "PDV").count().max(1);
        let pdv = rate_pdv(data, z, &what, opts)?;
        let want = cells * 4 * layers;
        if bytes.len() != want {
            return Err(bad(format!(
                "{bin} has {} bytes; a type-2 grid of {} × {} cells with {layers} value(s) each has {want}",
                bytes.len(),
                h.cols,
                h.rows
            )));
        }
        for r in 0..h.rows {
            for c in 0..h.cols {
                let i = ((r * h.cols + c) * layers + pdv.index) * 4;
                let v = i32::from_le_bytes([bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]]);
                let (rate, given) = pdv.convert(i64::from(v));
                check_rate(FORMAT, &at(r, c), rate, &given.clone().unwrap_or(format!("{rate} L/ha")))?;
                // Zero and positive rates: their bits sort as the numbers do.
                let key = (rate + 0.0).to_bits();
                keys.push(key);
                info.entry(key).or_insert_with(|| {
                    let shown = given.clone().unwrap_or(format!("{rate:.2} L/ha"));
                    let id = task.attribute("A").unwrap_or("?").trim();
                    (rate, given, format!("{id} grid {shown}"), format!("{gwhat}, cells at {shown}"))
                });
            }
        }
    }
    // Runs of one key along each row become rectangles; a zone is the union of its key's.
    let mut rects: BTreeMap<u64, Vec<geo::Polygon<f64>>> = BTreeMap::new();
    let lat = |r: usize| h.lat0 + r as f64 * h.dlat;
    let lon = |c: usize| h.lon0 + c as f64 * h.dlon;
    for r in 0..h.rows {
        let mut c = 0;
        while c < h.cols {
            let k = keys[r * h.cols + c];
            let mut e = c + 1;
            while e < h.cols && keys[r * h.cols + e] == k {
                e += 1;
            }
            rects.entry(k).or_default().push(geo::Rect::new((lon(c), lat(r)), (lon(e), lat(r + 1))).to_polygon());
            c = e;
        }
    }
    let n_rates = rects.len();
    for (k, polys) in rects {
        let (rate, given, name, source) = info.remove(&k).unwrap_or_default();
        let area = geo::unary_union(polys.iter());
        let on_grid = |ring: &geo::LineString<f64>| grid_ring(&super::isoxml::open(ring), &h);
        let polys: Vec<Poly> = area
            .0
            .iter()
            .map(|p| Poly { exterior: on_grid(p.exterior()), holes: p.interiors().iter().map(on_grid).collect() })
            .collect();
        rx.zones.push(RxZone { name, source, rate_l_ha: rate, given, polys });
    }
    let full = Poly {
        exterior: vec![[lon(0), lat(0)], [lon(h.cols), lat(0)], [lon(h.cols), lat(h.rows)], [lon(0), lat(h.rows)]],
        holes: vec![],
    };
    rx.coverage = Some((format!("the grid {} of {tl}", h.file), full));
    rx.notes.push(format!(
        "{gwhat}: type {}, {} × {} cells of {:.2e}° × {:.2e}°, {n_rates} rate(s)",
        h.kind, h.cols, h.rows, h.dlat, h.dlon
    ));
    Ok(())
}

/// `ring` (an open ring of the union of grid cells: its edges run along grid lines) with a
/// vertex at every grid node along its edges, each at the node's own coordinates. Two zones
/// that share a boundary then share every vertex of it: the union leaves a vertex of one zone in
/// the middle of the other's edge, and projected to metres (not a linear map) that vertex leaves
/// the straight edge, by millimetres over a few hundred metres, enough for the zones to overlap
/// by square centimetres.
fn grid_ring(ring: &[[f64; 2]], h: &Header) -> Vec<[f64; 2]> {
    let node = |p: [f64; 2]| (((p[0] - h.lon0) / h.dlon).round() as i64, ((p[1] - h.lat0) / h.dlat).round() as i64);
    let at = |(c, r): (i64, i64)| [h.lon0 + c as f64 * h.dlon, h.lat0 + r as f64 * h.dlat];
    let mut out = Vec::with_capacity(ring.len() * 2);
    for (i, &p) in ring.iter().enumerate() {
        let (a, b) = (node(p), node(ring[(i + 1) % ring.len()]));
        out.push(at(a));
        if a.1 == b.1 {
            let step = (b.0 - a.0).signum();
            (1..(b.0 - a.0).abs()).for_each(|k| out.push(at((a.0 + step * k, a.1))));
        } else if a.0 == b.0 {
            let step = (b.1 - a.1).signum();
            (1..(b.1 - a.1).abs()).for_each(|k| out.push(at((a.0, a.1 + step * k))));
        }
    }
    out.dedup();
    out
}
