//! A small SVG text writer: deterministic number formatting, escaping, element helpers.
//!
//! Everything is written in canvas pixels (the map transform is applied before writing), so
//! stroke widths and font sizes are pixels too, whatever the field's size.

use geo::Coord;
use std::fmt::Write as _;

/// Decimal places kept for pixel coordinates: 0.01 px is far below what a rasteriser shows.
const PX_DECIMALS: i32 = 2;

/// Formats a number with at most two decimals, trailing zeros removed, `-0` as `0`, and
/// non-finite values as `0`: the same value always gives the same text.
pub fn num(v: f64) -> String {
    if !v.is_finite() {
        return "0".into();
    }
    let k = 10f64.powi(PX_DECIMALS);
    let r = (v * k).round() / k;
    if r == 0.0 {
        return "0".into();
    }
    let mut s = format!("{:.*}", PX_DECIMALS as usize, r);
    if s.contains('.') {
        while s.ends_with('0') {
            s.pop();
        }
        if s.ends_with('.') {
            s.pop();
        }
    }
    s
}

/// Escapes text for XML character data and attribute values.
pub fn esc(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for ch in s.chars() {
        match ch {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            // Control characters are not allowed in XML 1.0: drop them.
            c if (c as u32) < 0x20 && c != '\t' && c != '\n' => {}
            c => out.push(c),
        }
    }
    out
}

/// SVG path data for a polyline (`closed` adds `Z`). Empty for fewer than two points.
pub fn path_data(pts: &[Coord<f64>], closed: bool) -> String {
    let mut d = String::new();
    if pts.len() < 2 {
        return d;
    }
    for (i, p) in pts.iter().enumerate() {
        let _ = write!(d, "{}{} {}", if i == 0 { "M" } else { "L" }, num(p.x), num(p.y));
    }
    if closed {
        d.push('Z');
    }
    d
}

/// An SVG document being written.
#[derive(Debug, Default)]
pub struct Svg {
    out: String,
}

impl Svg {
    /// Starts a document of `w` × `h` pixels.
    pub fn new(w: u32, h: u32) -> Self {
        let mut out = String::new();
        let _ = writeln!(
            out,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="DejaVu Sans, Verdana, Arial, sans-serif">"#
        );
        Svg { out }
    }

    /// Appends raw markup (already escaped), one line.
    pub fn raw(&mut self, s: &str) {
        self.out.push_str(s);
        self.out.push('\n');
    }

    /// Opens a group with the given attributes (already formatted).
    pub fn open_g(&mut self, attrs: &str) {
        if attrs.is_empty() {
            self.raw("<g>");
        } else {
            self.raw(&format!("<g {attrs}>"));
        }
    }

    /// Closes a group.
    pub fn close_g(&mut self) {
        self.raw("</g>");
    }

    /// A `<path>` with data `d` and attributes `attrs`; nothing when `d` is empty.
    pub fn path(&mut self, d: &str, attrs: &str) {
        if d.is_empty() {
            return;
        }
        if attrs.is_empty() {
            self.raw(&format!(r#"<path d="{d}"/>"#));
        } else {
            self.raw(&format!(r#"<path d="{d}" {attrs}/>"#));
        }
    }

    /// A circle.
    pub fn circle(&mut self, c: Coord<f64>, r: f64, attrs: &str) {
        self.raw(&format!(r#"<circle cx="{}" cy="{}" r="{}" {attrs}/>"#, num(c.x), num(c.y), num(r)));
    }

    /// A rectangle.
    pub fn rect(&mut self, x: f64, y: f64, w: f64, h: f64, attrs: &str) {
        self.raw(&format!(
            r#"<rect x="{}" y="{}" width="{}" height="{}" {attrs}/>"#,
            num(x),
            num(y),
            num(w.max(0.0)),
            num(h.max(0.0))
        ));
    }

    /// Text at (x, y) (baseline), escaped here.
    pub fn text(&mut self, x: f64, y: f64, size: f64, attrs: &str, text: &str) {
        self.raw(&format!(
            r#"<text x="{}" y="{}" font-size="{}" {attrs}>{}</text>"#,
            num(x),
            num(y),
            num(size),
            esc(text)
        ));
    }

    /// Closes the document and gives its text.
    pub fn finish(mut self) -> String {
        self.out.push_str("</svg>\n");
        self.out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_short_and_stable() {
        assert_eq!(num(1.0), "1");
        assert_eq!(num(1.5), "1.5");
        assert_eq!(num(1.234567), "1.23");
        assert_eq!(num(-0.001), "0");
        assert_eq!(num(-2.005e3), "-2005");
        assert_eq!(num(f64::NAN), "0");
        assert_eq!(num(100.0), "100");
    }

    #[test]
    fn escapes_markup() {
        assert_eq!(esc("a<b & \"c\"\u{1}"), "a&lt;b &amp; &quot;c&quot;");
    }

    #[test]
    fn path_data_of_short_input_is_empty() {
        assert_eq!(path_data(&[Coord { x: 0.0, y: 0.0 }], false), "");
        assert_eq!(path_data(&[Coord { x: 0.0, y: 0.0 }, Coord { x: 1.0, y: 2.5 }], true), "M0 0L1 2.5Z");
    }
}
