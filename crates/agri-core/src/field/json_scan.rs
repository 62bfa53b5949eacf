//! JSON text to a `serde_json::Value`, with clear messages for what JSON cannot hold, and a
//! check of GeoJSON coordinate arrays that names the ring and vertex of a bad position.
//!
//! JSON has no NaN or Infinity, and serde_json refuses them (and numbers too large for f64) as a
//! syntax error. When the text fails to parse, such tokens outside strings are replaced by tagged
//! strings and the text is parsed again: a tag inside coordinates is then reported with its
//! feature, ring and vertex, one in `radius_m` or `origin` where it is read, and one in other
//! properties is harmless (Python's `json` writes NaN for a missing attribute value).

use serde_json::Value;

use crate::error::{AgriError, Result};

/// Prefix of the string that stands for a NaN or infinite number token.
const NONFINITE_TAG: &str = "__agri_nonfinite__:";

/// Parses JSON text, standing non-finite number tokens in for tagged strings.
pub(crate) fn parse_json(text: &str) -> Result<Value> {
    match serde_json::from_str::<Value>(text) {
        Ok(v) => Ok(v),
        Err(e) => {
            if e.is_syntax() {
                if let Some(clean) = tag_nonfinite(text) {
                    if let Ok(v) = serde_json::from_str::<Value>(&clean) {
                        return Ok(v);
                    }
                }
            }
            Err(json_error(&e))
        }
    }
}

fn json_error(e: &serde_json::Error) -> AgriError {
    let msg = e.to_string();
    let msg = msg.rsplit_once(" at line ").map(|(m, _)| m.to_string()).unwrap_or(msg);
    let hint = if msg.contains("out of range") { " (a number too large: infinite)" } else { "" };
    AgriError::field(format!("not JSON: {msg}{hint}"), format!("line {}, column {}", e.line(), e.column()))
}

/// The original token when `v` is a tagged non-finite number.
pub(crate) fn nonfinite_token(v: &Value) -> Option<&str> {
    v.as_str().and_then(|s| s.strip_prefix(NONFINITE_TAG))
}

/// The problem text for a non-finite number token.
pub(crate) fn nonfinite_problem(token: &str) -> String {
    format!("NaN or infinite number `{token}` (JSON has no NaN or Infinity)")
}

fn is_token_byte(b: u8) -> bool {
    b.is_ascii_alphanumeric() || b == b'+' || b == b'-' || b == b'.'
}

fn is_nonfinite(token: &str) -> bool {
    let t = token.trim_start_matches(['+', '-']).to_ascii_lowercase();
    if matches!(t.as_str(), "nan" | "inf" | "infinity") {
        return true;
    }
    let starts_numeric = token.trim_start_matches('-').bytes().next().is_some_and(|b| b.is_ascii_digit());
    starts_numeric && token.parse::<f64>().is_ok_and(|x| !x.is_finite())
}

/// Replaces NaN / Infinity / overflowing number tokens outside strings with tagged strings;
/// `None` when there are none.
fn tag_nonfinite(text: &str) -> Option<String> {
    let bytes = text.as_bytes();
    let mut out = String::with_capacity(text.len() + 64);
    let mut changed = false;
    let mut i = 0;
    let mut copied = 0; // bytes[..copied] are in `out`
    let mut in_string = false;
    while i < bytes.len() {
        let b = bytes[i];
        if in_string {
            if b == b'\\' {
                i += 2;
                continue;
            }
            if b == b'"' {
                in_string = false;
            }
            i += 1;
        } else if b == b'"' {
            in_string = true;
            i += 1;
        } else if is_token_byte(b) {
            let start = i;
            while i < bytes.len() && is_token_byte(bytes[i]) {
                i += 1;
            }
            // Token bytes are ASCII, so these are char boundaries.
            let token = text.get(start..i).unwrap_or("");
            if is_nonfinite(token) {
                out.push_str(text.get(copied..start).unwrap_or(""));
                out.push('"');
                out.push_str(NONFINITE_TAG);
                out.push_str(token);
                out.push('"');
                copied = i;
                changed = true;
            }
        } else {
            i += 1;
        }
    }
    if !changed {
        return None;
    }
    out.push_str(text.get(copied..).unwrap_or(""));
    Some(out)
}

/// Names a ring for messages: `feature 0 (field), polygon 1, interior ring 2`. `polygon` is
/// `Some` for the parts of a MultiPolygon; ring 0 is the exterior, ring k > 0 `interior ring k`.
pub(crate) fn ring_label(base: &str, polygon: Option<usize>, ring: usize) -> String {
    let poly = polygon.map(|p| format!(", polygon {p}")).unwrap_or_default();
    if ring == 0 {
        format!("{base}{poly}, exterior ring")
    } else {
        format!("{base}{poly}, interior ring {ring}")
    }
}

/// Checks the `coordinates` of a Point, Polygon or MultiPolygon geometry object: nested arrays of
/// the right depth, each position holding at least two numbers. `base` names the feature.
pub(crate) fn check_coordinates(geometry: &Value, gtype: &str, base: &str) -> Result<()> {
    let coords = geometry
        .get("coordinates")
        .ok_or_else(|| AgriError::field(format!("{gtype} has no \"coordinates\" member"), base.to_string()))?;
    match gtype {
        "Point" => check_position(coords, &format!("{base}, point")),
        "Polygon" => check_polygon(coords, base, None),
        "MultiPolygon" => {
            let polys = as_array(coords, "coordinates", base)?;
            for (p, poly) in polys.iter().enumerate() {
                check_polygon(poly, base, Some(p))?;
            }
            Ok(())
        }
        "LineString" => check_line(coords, base),
        "MultiLineString" => {
            for (k, line) in as_array(coords, "coordinates", base)?.iter().enumerate() {
                check_line(line, &format!("{base} line {k}"))?;
            }
            Ok(())
        }
        _ => Ok(()),
    }
}

fn check_line(v: &Value, here: &str) -> Result<()> {
    for (i, pos) in as_array(v, "line coordinates", here)?.iter().enumerate() {
        check_position(pos, &format!("{here}, vertex {i}"))?;
    }
    Ok(())
}

fn as_array<'a>(v: &'a Value, what: &str, location: &str) -> Result<&'a Vec<Value>> {
    v.as_array().ok_or_else(|| AgriError::field(format!("{what} must be an array"), location.to_string()))
}

fn check_polygon(v: &Value, base: &str, polygon: Option<usize>) -> Result<()> {
    let here = match polygon {
        Some(p) => format!("{base}, polygon {p}"),
        None => base.to_string(),
    };
    let rings = as_array(v, "polygon coordinates", &here)?;
    if rings.is_empty() {
        return Err(AgriError::field("polygon has no rings", here));
    }
    for (k, ring) in rings.iter().enumerate() {
        let label = ring_label(base, polygon, k);
        let positions = as_array(ring, "ring", &label)?;
        for (i, pos) in positions.iter().enumerate() {
            check_position(pos, &format!("{label}, vertex {i}"))?;
        }
    }
    Ok(())
}

fn check_position(v: &Value, location: &str) -> Result<()> {
    let nums = as_array(v, "position", location)?;
    if nums.len() < 2 {
        return Err(AgriError::field(
            format!("position needs 2 numbers [x, y] (has {})", nums.len()),
            location.to_string(),
        ));
    }
    for n in nums {
        if let Some(tok) = nonfinite_token(n) {
            return Err(AgriError::field(nonfinite_problem(tok), location.to_string()));
        }
        if !n.is_number() {
            return Err(AgriError::field(format!("coordinate is not a number ({n})"), location.to_string()));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tags_nonfinite_tokens_outside_strings_only() {
        let t = r#"{"a": [NaN, -Infinity, 1e999, 2.5, true], "s": "NaN, \"Infinity\""}"#;
        let v = parse_json(t).unwrap();
        let a = v["a"].as_array().unwrap();
        assert_eq!(nonfinite_token(&a[0]), Some("NaN"));
        assert_eq!(nonfinite_token(&a[1]), Some("-Infinity"));
        assert_eq!(nonfinite_token(&a[2]), Some("1e999"));
        assert_eq!(a[3].as_f64(), Some(2.5));
        assert_eq!(v["s"].as_str(), Some("NaN, \"Infinity\""));
    }

    #[test]
    fn other_syntax_errors_keep_their_position() {
        match parse_json("{\n \"a\": [1, 2,, 3]}").unwrap_err() {
            AgriError::InvalidField { problem, location } => {
                assert!(problem.starts_with("not JSON"), "{problem}");
                assert_eq!(location, "line 2, column 13");
            }
            e => panic!("{e:?}"),
        }
    }

    #[test]
    fn ring_labels() {
        assert_eq!(ring_label("feature 0 (field)", None, 0), "feature 0 (field), exterior ring");
        assert_eq!(ring_label("feature 0 (field)", Some(1), 2), "feature 0 (field), polygon 1, interior ring 2");
    }
}
