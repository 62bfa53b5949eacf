//! The prescription's zones, coloured by rate: a light-to-dark ramp over the zones' positive
//! rates (rate 0, not sprayed, in grey), drawn over the field fill and under the strips, and a
//! legend row per rate (or per band of rates when there are many).

use crate::layout::Layout;
use crate::scene::Scene;
use crate::svg::{num, Svg};
use geo::MultiPolygon;

/// Fills of the rate ramp, lowest rate first (ColorBrewer YlOrBr: ordered for colour-blind
/// readers, pale enough for the green strips over them to read).
pub const RATE_RAMP: [&str; 6] = ["#ffffd4", "#fee391", "#fec44f", "#fe9929", "#ec7014", "#cc4c02"];
/// Fill of a zone at rate 0 (not sprayed).
pub const RATE_ZERO_FILL: &str = "#d9d9d9";
/// Opacity of a zone's fill.
pub const ZONE_OPACITY: &str = "0.75";
/// Most distinct rates the legend lists one by one; beyond, it lists the ramp's bands.
pub const MAX_RATE_ROWS: usize = 8;

/// A zone as the picture shows it.
#[derive(Debug, Clone, PartialEq)]
pub struct ZoneView {
    /// The zone's name.
    pub name: String,
    /// Its rate, litres per hectare.
    pub rate_l_ha: f64,
    /// Its area, local metres.
    pub area: MultiPolygon<f64>,
}

/// The zones of `rx` for the picture.
pub fn views(rx: &agri_core::prescription::Prescription) -> Vec<ZoneView> {
    rx.zones().iter().map(|z| ZoneView { name: z.name.clone(), rate_l_ha: z.rate_l_ha, area: z.area.clone() }).collect()
}

/// The lowest and highest positive rate.
fn range(zones: &[ZoneView]) -> Option<(f64, f64)> {
    let pos = zones.iter().map(|z| z.rate_l_ha).filter(|r| *r > 0.0);
    pos.fold(None, |acc, r| match acc {
        None => Some((r, r)),
        Some((a, b)) => Some((a.min(r), b.max(r))),
    })
}

/// The ramp's step of `rate` within `(lo, hi)`.
fn step(rate: f64, lo: f64, hi: f64) -> usize {
    let n = RATE_RAMP.len() - 1;
    if hi <= lo {
        return n / 2;
    }
    // Clamped: float round-off can put the highest rate a hair past the ramp's end.
    (((rate - lo) / (hi - lo) * n as f64).round().clamp(0.0, n as f64)) as usize
}

/// The fill of a zone of `rate` among `zones`.
pub fn fill(zones: &[ZoneView], rate: f64) -> &'static str {
    match range(zones) {
        Some((lo, hi)) if rate > 0.0 => RATE_RAMP[step(rate, lo, hi)],
        _ => RATE_ZERO_FILL,
    }
}

/// Draws the zone layer.
pub fn draw(svg: &mut Svg, scene: &Scene<'_>, lay: &Layout) {
    if scene.zones.is_empty() {
        return;
    }
    svg.open_g(&format!(
        r##"class="rx-zones" fill-rule="evenodd" fill-opacity="{ZONE_OPACITY}" stroke="#6b5a3a" stroke-width="{}""##,
        num(0.8 * lay.u)
    ));
    for z in &scene.zones {
        svg.path(
            &crate::draw::multi_data(lay, &z.area),
            &format!(r#"class="rx-zone" fill="{}" data-rate="{}""#, fill(&scene.zones, z.rate_l_ha), num(z.rate_l_ha)),
        );
    }
    svg.close_g();
}

/// The legend's rows: a label and a fill, lowest rate first.
pub fn legend_rows(zones: &[ZoneView]) -> Vec<(String, &'static str)> {
    let mut rates: Vec<f64> = zones.iter().map(|z| z.rate_l_ha).collect();
    rates.sort_by(f64::total_cmp);
    rates.dedup();
    let fmt = |r: f64| format!("{} L/ha", num((r * 100.0).round() / 100.0));
    let mut rows = Vec::new();
    if rates.first() == Some(&0.0) {
        rows.push(("zone at 0 L/ha (not sprayed)".to_string(), RATE_ZERO_FILL));
        rates.remove(0);
    }
    let Some((lo, hi)) = range(zones) else { return rows };
    if rates.len() <= MAX_RATE_ROWS {
        rows.extend(rates.iter().map(|r| (format!("zone at {}", fmt(*r)), fill(zones, *r))));
        return rows;
    }
    let n = RATE_RAMP.len() - 1;
    for (i, c) in RATE_RAMP.iter().enumerate() {
        // The band of rates that round to step i.
        let a = lo + (hi - lo) * ((i as f64 - 0.5).max(0.0) / n as f64);
        let b = lo + (hi - lo) * ((i as f64 + 0.5).min(n as f64) / n as f64);
        if rates.iter().any(|r| step(*r, lo, hi) == i) {
            rows.push((format!("zones at {} to {}", num((a * 100.0).round() / 100.0), fmt(b)), *c));
        }
    }
    rows
}
