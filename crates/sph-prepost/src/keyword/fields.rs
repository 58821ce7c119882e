//! Fields of a keyword card: fixed columns (values may touch: `4000.0002.0000e+11`) or comma-separated free
//! format; numbers in Fortran style (`1.0+4`, `3.5-10`, `1.0D+4`).

/// Splits a card into fields: by commas if it has any, else by the fixed `widths` (each widened to 20 in
/// long format). Trailing fields that lie beyond the end of the line are returned empty.
pub fn split_fields<'a>(text: &'a str, widths: &[usize], long: bool) -> Vec<&'a str> {
    if text.contains(',') {
        let mut v: Vec<&str> = text.split(',').map(|s| s.trim()).collect();
        v.resize(widths.len().max(v.len()), "");
        return v;
    }
    let mut out = Vec::with_capacity(widths.len());
    let mut pos = 0;
    for &w in widths {
        let w = if long { w.max(20) } else { w };
        let start = pos.min(text.len());
        let end = (pos + w).min(text.len());
        // fixed columns are byte columns; a non-ASCII character inside a field keeps the slice valid
        let field = text.get(start..end).unwrap_or("");
        out.push(field.trim());
        pos += w;
    }
    out
}

/// Parses a real number, accepting Fortran exponents without `E` and `D` exponents. Blank gives `None`.
pub fn parse_real(s: &str) -> Result<Option<f64>, String> {
    let t = s.trim();
    if t.is_empty() {
        return Ok(None);
    }
    if let Ok(v) = t.parse::<f64>() {
        if t.eq_ignore_ascii_case("nan") || t.to_ascii_lowercase().contains("inf") {
            return Err(format!("`{t}` is not a finite number"));
        }
        return Ok(Some(v));
    }
    let u = t.replace(['d', 'D'], "e");
    if let Ok(v) = u.parse::<f64>() {
        return Ok(Some(v));
    }
    // mantissa followed directly by a signed exponent: 1.0+4, -2.5-3
    let bytes = u.as_bytes();
    for k in (1..bytes.len()).rev() {
        if (bytes[k] == b'+' || bytes[k] == b'-') && bytes[k - 1] != b'e' && bytes[k - 1] != b'E' {
            let (m, e) = u.split_at(k);
            if m.parse::<f64>().is_ok() && e.parse::<i32>().is_ok() {
                // parse "m" + "e" + "exponent" so the value is correctly rounded
                if let Ok(v) = format!("{m}e{e}").parse::<f64>() {
                    return Ok(Some(v));
                }
            }
            break;
        }
    }
    Err(format!("`{t}` is not a number"))
}

/// Parses an integer field (a real with no fractional part is accepted: `1.0`). Blank gives `None`.
pub fn parse_int(s: &str) -> Result<Option<i64>, String> {
    let t = s.trim();
    if t.is_empty() {
        return Ok(None);
    }
    if let Ok(v) = t.parse::<i64>() {
        return Ok(Some(v));
    }
    match parse_real(t) {
        Ok(Some(v)) if v.fract() == 0.0 && v.abs() < 9.0e15 => Ok(Some(v as i64)),
        _ => Err(format!("`{t}` is not an integer")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fortran_numbers() {
        assert_eq!(parse_real("1.0+4").unwrap(), Some(1.0e4));
        assert_eq!(parse_real("3.5-10").unwrap(), Some(3.5e-10));
        assert_eq!(parse_real("1.0D+4").unwrap(), Some(1.0e4));
        assert_eq!(parse_real("-2.5e3").unwrap(), Some(-2.5e3));
        assert_eq!(parse_real(" 7 ").unwrap(), Some(7.0));
        assert_eq!(parse_real("   ").unwrap(), None);
        assert!(parse_real("abc").is_err());
        assert!(parse_real("1.0x").is_err());
        assert!(parse_real("NaN").is_err());
        assert_eq!(parse_int("12").unwrap(), Some(12));
        assert_eq!(parse_int("1.0").unwrap(), Some(1));
        assert!(parse_int("1.5").is_err());
    }

    #[test]
    fn touching_columns_and_free_format() {
        let card = "         1  4000.0002.0000e+11  0.300000";
        let f = split_fields(card, &[10, 10, 10, 10], false);
        assert_eq!(f, vec!["1", "4000.000", "2.0000e+11", "0.300000"]);
        let f = split_fields("1,2.5, 3", &[10, 10, 10, 10], false);
        assert_eq!(f, vec!["1", "2.5", "3", ""]);
        let f = split_fields("       1       11.00000E20", &[8, 8, 10], false);
        assert_eq!(f, vec!["1", "1", "1.00000E20"]);
    }
}
