//! Colours and line styles. Sizes are multiples of the canvas unit `u` (see [`crate::layout`]),
//! never metres, so a 1 ha and a 577 ha field read the same.

use agri_core::SegmentKind;

/// Page background.
pub const BACKGROUND: &str = "#ffffff";
/// Field fill (under everything).
pub const FIELD_FILL: &str = "#f3efe0";
/// Field boundary stroke.
pub const FIELD_STROKE: &str = "#1e3a1e";
/// Cell outline.
pub const CELL_STROKE: &str = "#3d4450";
/// Cell number text.
pub const CELL_TEXT: &str = "#3c4350";
/// Cell fills, cycled: light, distinct neighbours. Kept pale on purpose: under the green strips a
/// strong fill turns the sprayed area grey or brown, and coverage must read first.
pub const CELL_FILLS: [&str; 6] = ["#dbe9f6", "#fde9c9", "#e4f2d9", "#f3dcef", "#fff6bf", "#d9f1ef"];
/// Opacity of cell fills.
pub const CELL_OPACITY: &str = "0.8";
/// Type B obstacle fill and stroke.
pub const OBST_B_FILL: &str = "#5f6368";
/// Type B obstacle stroke.
pub const OBST_B_STROKE: &str = "#202124";
/// Type A obstacle fill.
pub const OBST_A_FILL: &str = "#a0522d";
/// Type A obstacle stroke.
pub const OBST_A_STROKE: &str = "#4a2408";
/// Clearance ring stroke.
pub const RING_STROKE: &str = "#202124";
/// No-spray zone outline and hatch.
pub const NO_SPRAY_STROKE: &str = "#c62828";
/// No-spray zone tint under the hatch.
pub const NO_SPRAY_FILL: &str = "#fbe3e3";
/// Sensitive area fill and stroke (a house, a pond, a stream).
pub const SENSITIVE_FILL: &str = "#ef6c00";
/// Sensitive area outline, and a stream's line.
pub const SENSITIVE_STROKE: &str = "#8a3b00";
/// Tint of a sensitive area's no-spray zone (its buffer swept by the drift).
pub const BUFFER_FILL: &str = "#ffe0b2";
/// Dashed outline of that zone.
pub const BUFFER_STROKE: &str = "#e65100";
/// The SVG attributes of a sensitive area's fill, canvas unit `u` (map and legend alike).
pub fn sensitive_attrs(u: f64) -> String {
    format!(
        r#"fill="{SENSITIVE_FILL}" fill-opacity="0.75" stroke="{SENSITIVE_STROKE}" stroke-width="{}""#,
        crate::svg::num(1.4 * u)
    )
}
/// The SVG attributes of a sensitive area's zone: tint and dashed outline (map and legend).
pub fn buffer_attrs(u: f64) -> String {
    let n = crate::svg::num;
    format!(
        r#"fill="{BUFFER_FILL}" stroke="{BUFFER_STROKE}" stroke-width="{}" stroke-dasharray="{} {}""#,
        n(1.2 * u),
        n(5.0 * u),
        n(3.0 * u)
    )
}
/// The wind arrow.
pub const WIND: &str = "#0d47a1";
/// Opacity of a sprayed strip: two strips over each other show clearly darker.
pub const STRIP_OPACITY: &str = "0.32";
/// Strip colour with a single vehicle.
pub const STRIP_SINGLE: &str = "#2e9e4f";
/// Home marker.
pub const HOME_FILL: &str = "#111111";
/// Start marker.
pub const START_FILL: &str = "#1b8a3a";
/// End marker.
pub const END_FILL: &str = "#c62828";
/// Text colour.
pub const TEXT: &str = "#1a1a1a";
/// Secondary text colour.
pub const TEXT_DIM: &str = "#4a4f57";

/// Legend colour of the line kinds when colour stands for the vehicle.
pub const LEGEND_NEUTRAL: &str = "#555b66";

/// Colours of vehicles when there are several (a colour-blind-friendly set).
pub const VEHICLE_COLOURS: [&str; 8] =
    ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf"];

/// The colour of a line of `kind` flown by vehicle index `vi` (its rank among the vehicles).
/// With one vehicle the kinds get their own colours; with several each vehicle has one colour
/// and the kinds differ by line style only.
pub fn line_colour(kind: SegmentKind, vi: usize, several: bool) -> &'static str {
    if several {
        return VEHICLE_COLOURS[vi % VEHICLE_COLOURS.len()];
    }
    match kind {
        SegmentKind::Spray => "#1c4f9c",
        SegmentKind::Turn => "#e07b00",
        SegmentKind::Transit => "#8e24aa",
    }
}

/// The strip colour of vehicle index `vi`.
pub fn strip_colour(vi: usize, several: bool) -> &'static str {
    if several {
        VEHICLE_COLOURS[vi % VEHICLE_COLOURS.len()]
    } else {
        STRIP_SINGLE
    }
}

/// Stroke width of a line of `kind`, in units of `u`.
pub fn line_width_u(kind: SegmentKind) -> f64 {
    match kind {
        SegmentKind::Spray => 0.8,
        SegmentKind::Turn => 1.2,
        SegmentKind::Transit => 1.6,
    }
}

/// Dash pattern of a line of `kind`, in units of `u` (`None`: solid).
pub fn dash_u(kind: SegmentKind) -> Option<[f64; 2]> {
    match kind {
        SegmentKind::Spray => None,
        SegmentKind::Turn => Some([2.5, 2.0]),
        SegmentKind::Transit => Some([9.0, 4.0]),
    }
}
