//! A Shapefile prescription: one zone per Polygon record, its rate in litres per hectare from
//! the `.dbf` attribute [`RxOptions::rate_attribute`] (default `rate_l_ha`), its name from the
//! name attribute the field import reads (else `record N`). The `.prj` maps the coordinates to
//! lon/lat as for fields; without one they are lon/lat, or the field's metres when it is local.

use super::{check_rate, Rx, RxOptions, RxZone};
use crate::model::{clean_ring, Poly};
use crate::shp::{check_record_sizes, geom_of, map_ring, mapping_of, value_num, value_text, MAX_RECORDS, NAME_FIELDS};
use crate::ImportError;
use shapefile::dbase::FieldValue;
use std::io::Cursor;

const FORMAT: &str = "Shapefile";

/// Reads the zones of a shapefile from its `.shp`, `.dbf` and `.prj` bytes.
pub fn read(shp: &[u8], dbf: Option<Vec<u8>>, prj: Option<Vec<u8>>, opts: &RxOptions) -> Result<Rx, ImportError> {
    let mut rx = Rx::default();
    check_record_sizes(shp)?;
    let mut reader = shapefile::ShapeReader::new(Cursor::new(shp))
        .map_err(|e| ImportError::invalid(FORMAT, format!("the .shp cannot be read: {e}")))?;
    let mut shapes = Vec::new();
    for (i, s) in reader.iter_shapes().enumerate() {
        if i >= MAX_RECORDS {
            return Err(ImportError::invalid(FORMAT, format!("more than {MAX_RECORDS} records")));
        }
        shapes.push(s.map_err(|e| ImportError::invalid(FORMAT, format!("record {}: {e}", i + 1)))?);
    }
    let Some(dbf) = dbf else {
        return Err(ImportError::invalid(FORMAT, "no .dbf beside the .shp: the rates are in its attributes"));
    };
    let mut r = shapefile::dbase::Reader::new(Cursor::new(dbf))
        .map_err(|e| ImportError::invalid(FORMAT, format!("the .dbf cannot be read: {e}")))?;
    let fields: Vec<String> = r.fields().iter().map(|f| f.name().to_string()).collect();
    let mut records = Vec::new();
    for (i, rec) in r.iter_records().enumerate().take(MAX_RECORDS) {
        records.push(rec.map_err(|e| ImportError::invalid(FORMAT, format!("the .dbf, record {}: {e}", i + 1)))?);
    }
    let want = opts.rate_attribute.as_deref().unwrap_or("rate_l_ha");
    let Some(rate_field) = fields.iter().find(|f| f.trim().eq_ignore_ascii_case(want)).cloned() else {
        return Err(ImportError::invalid(
            FORMAT,
            format!(
                "the .dbf has no attribute {want:?} for the rate (its attributes: {}): name the one with the rate in litres per hectare with --rate-attribute NAME",
                fields.join(", ")
            ),
        ));
    };
    let name_field = NAME_FIELDS.iter().find_map(|w| fields.iter().find(|f| f.trim().eq_ignore_ascii_case(w)).cloned());
    let mapping = mapping_of(prj.as_deref(), opts.local && prj.is_none(), &mut rx.notes)?;
    let mut skipped = 0;
    for (i, shape) in shapes.into_iter().enumerate() {
        let num = i + 1;
        let rec = records.get(i);
        let rname = name_field.as_ref().and_then(|f| rec.and_then(|r| r.get(f))).and_then(value_text);
        let what = format!("record {num}{}", rname.as_ref().map(|n| format!(" \"{n}\"")).unwrap_or_default());
        let g = geom_of(shape);
        let mut polys = Vec::new();
        for (ext, holes) in g.polys {
            let clean =
                |r: &[[f64; 2]]| clean_ring(r).map_err(|e| ImportError::invalid(FORMAT, format!("{what}: {e}")));
            let Some(mut e) = clean(&ext)? else { continue };
            map_ring(&mapping, &mut e, &what)?;
            let mut hs = Vec::new();
            for h in holes {
                if let Some(mut h) = clean(&h)? {
                    map_ring(&mapping, &mut h, &what)?;
                    hs.push(h);
                }
            }
            polys.push(Poly { exterior: e, holes: hs });
        }
        if polys.is_empty() {
            skipped += 1;
            continue;
        }
        let value = rec.and_then(|r| r.get(&rate_field));
        let rate = match value {
            Some(FieldValue::Numeric(None)) | Some(FieldValue::Float(None)) | None => {
                return Err(ImportError::invalid(FORMAT, format!("{what}: no value of {rate_field} (the rate, L/ha)")))
            }
            Some(v) => value_num(v).ok_or_else(|| {
                ImportError::invalid(
                    FORMAT,
                    format!(
                        "{what}: {rate_field} is {:?}, not a number (the rate, L/ha)",
                        value_text(v).unwrap_or_default()
                    ),
                )
            })?,
        };
        check_rate(FORMAT, &what, rate, &format!("{rate} ({rate_field})"))?;
        let name = rname.unwrap_or(format!("record {num}"));
        rx.zones.push(RxZone { name, source: what, rate_l_ha: rate, given: None, polys });
    }
    if skipped > 0 {
        rx.notes.push(format!("{skipped} record(s) without a polygon left out"));
    }
    rx.notes.push(format!("rates read from the attribute {rate_field} as litres per hectare"));
    Ok(rx)
}
