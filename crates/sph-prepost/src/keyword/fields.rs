//! Fields of a keyword card: fixed columns (values may touch: `4000.0002.0000e+11`) or comma-separated free
//! format; numbers in Fortran style (`1.0+4`, `3.5-10`, `1.0D+4`); `&name` (or `-&name`) refers to a
//! `*PARAMETER`.

use std::collections::HashMap;

use super::cards::{Card, Keyword};
use crate::error::{PrepostError, Result};

/// Numeric `*PARAMETER` values by upper-case name.
pub type Params = HashMap<String, f64>;

/// The fields of one card, with the keyword they belong to and the deck's parameters, for reading values
/// with errors that name the file, the line, the keyword and the field.
#[derive(Debug)]
pub struct CardFields<'a> {
    card: &'a Card,
    keyword: &'a str,
    fields: Vec<&'a str>,
    params: &'a Params,
}

impl<'a> CardFields<'a> {
    /// Splits `card` of `*keyword` by `widths` (see [`split_fields`]).
    pub fn new(
        card: &'a Card,
        keyword: &'a str,
        widths: &[usize],
        long: bool,
        params: &'a Params,
    ) -> Self {
        Self {
            card,
            keyword,
            fields: split_fields(&card.text, widths, long),
            params,
        }
    }

    /// An error at this card.
    pub fn error(&self, message: impl std::fmt::Display) -> PrepostError {
        PrepostError::Parse {
            path: self.card.file.clone(),
            line: self.card.line,
            message: format!("*{}: {message}", self.keyword),
        }
    }

    /// The card.
    pub fn card(&self) -> &'a Card {
        self.card
    }

    /// The trimmed text of field `k` (empty beyond the card's end).
    pub fn text(&self, k: usize) -> &'a str {
        self.fields.get(k).copied().unwrap_or("")
    }

    fn resolved(&self, k: usize, name: &str) -> Result<Option<std::borrow::Cow<'a, str>>> {
        let t = self.text(k);
        let (neg, rest) = match t.strip_prefix('-') {
            Some(r) if r.starts_with('&') => (true, r),
            _ => (false, t),
        };
        if let Some(pname) = rest.strip_prefix('&') {
            let key = pname.trim().to_ascii_uppercase();
            let v = self.params.get(&key).ok_or_else(|| {
                self.error(format!(
                    "field {name}: parameter `&{}` is not defined by a *PARAMETER",
                    pname.trim()
                ))
            })?;
            let v = if neg { -v } else { *v };
            return Ok(Some(std::borrow::Cow::Owned(format!("{v:e}"))));
        }
        Ok((!t.is_empty()).then_some(std::borrow::Cow::Borrowed(t)))
    }

    /// Field `k` (named `name` in errors) as a real; blank gives `None`.
    pub fn real_opt(&self, k: usize, name: &str) -> Result<Option<f64>> {
        match self.resolved(k, name)? {
            None => Ok(None),
            Some(t) => parse_real(&t).map_err(|m| self.error(format!("field {name}: {m}"))),
        }
    }

    /// Field `k` as a real; blank gives `default`.
    pub fn real(&self, k: usize, name: &str, default: f64) -> Result<f64> {
        Ok(self.real_opt(k, name)?.unwrap_or(default))
    }

    /// Field `k` as a real where blank and 0 both mean `default` (LS-DYNA's "EQ.0: default").
    pub fn real_nz(&self, k: usize, name: &str, default: f64) -> Result<f64> {
        Ok(match self.real_opt(k, name)? {
            Some(v) if v != 0.0 => v,
            _ => default,
        })
    }

    /// Field `k` as an integer; blank gives `None`.
    pub fn int_opt(&self, k: usize, name: &str) -> Result<Option<i64>> {
        match self.resolved(k, name)? {
            None => Ok(None),
            Some(t) => parse_int(&t).map_err(|m| self.error(format!("field {name}: {m}"))),
        }
    }

    /// Field `k` as an integer; blank gives `default`.
    pub fn int(&self, k: usize, name: &str, default: i64) -> Result<i64> {
        Ok(self.int_opt(k, name)?.unwrap_or(default))
    }

    /// Field `k` as an id that must be given.
    pub fn id(&self, k: usize, name: &str) -> Result<i64> {
        self.int_opt(k, name)?
            .ok_or_else(|| self.error(format!("field {name} is blank; an id is required")))
    }
}

/// Reads the `*PARAMETER` cards of a deck: pairs of `Tname` (T = R real, I integer, C character; name in
/// the same field) and a value, four pairs to a card. Character parameters are not numbers and are skipped.
pub fn read_parameters(keywords: &[Keyword]) -> Result<Params> {
    let mut params = Params::new();
    for kw in keywords.iter().filter(|k| k.name == "PARAMETER") {
        for card in &kw.cards {
            let f = CardFields::new(card, "PARAMETER", &[10; 8], kw.long, &params);
            let mut found = Vec::new();
            for pair in 0..4 {
                let head = f.text(2 * pair);
                if head.is_empty() {
                    continue;
                }
                let mut chars = head.chars();
                let kind = chars.next().unwrap_or(' ').to_ascii_uppercase();
                let name = chars.as_str().trim().to_ascii_uppercase();
                if !matches!(kind, 'R' | 'I' | 'C') || name.is_empty() {
                    return Err(f.error(format!(
                        "`{head}`: expected a type letter (R, I or C) followed by the parameter name"
                    )));
                }
                if kind == 'C' {
                    continue;
                }
                let value = f
                    .real_opt(2 * pair + 1, &format!("value of {name}"))?
                    .ok_or_else(|| f.error(format!("parameter {name} has no value")))?;
                if kind == 'I' && value.fract() != 0.0 {
                    return Err(f.error(format!("integer parameter {name} = {value}")));
                }
                found.push((name, value));
            }
            params.extend(found);
        }
    }
    Ok(params)
}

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

/// Parses a real number, accepting Fortran exponents without `E` and `D` exponents. Blank gives `None`;
/// NaN, infinities and values beyond the range of f64 (`1e400`) are errors.
pub fn parse_real(s: &str) -> Result<Option<f64>, String> {
    match parse_real_any(s)? {
        Some(v) if !v.is_finite() => Err(format!("`{}` is out of the range of numbers", s.trim())),
        v => Ok(v),
    }
}

fn parse_real_any(s: &str) -> Result<Option<f64>, String> {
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
    Err(not_a(t, "a number"))
}

/// The message for a field that is not `what`, naming a tab when the field holds one: fixed-format
/// fields are read by column, so a tab (one character, shown as several spaces) misplaces them.
fn not_a(t: &str, what: &str) -> String {
    if t.contains('\t') {
        format!(
            "`{}` is not {what}: it holds a tab, and fixed-format fields are read by column (a tab is \
             one character, not the spaces it shows); replace the tabs with spaces, or separate the \
             fields with commas (free format)",
            t.replace('\t', "<TAB>")
        )
    } else {
        format!("`{t}` is not {what}")
    }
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
        _ => Err(not_a(t, "an integer")),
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
        assert!(parse_real("-0.0441e400").is_err());
        assert!(parse_real("1.0+999").is_err());
        assert_eq!(parse_int("12").unwrap(), Some(12));
        assert_eq!(parse_int("1.0").unwrap(), Some(1));
        assert!(parse_int("1.5").is_err());
        let tab = parse_int("1\t8960.0").unwrap_err();
        assert!(tab.contains("1<TAB>8960.0") && tab.contains("tab"), "{tab}");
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

    #[test]
    fn parameters_in_fields() {
        let card = |text: &str| Card {
            file: "deck.k".into(),
            line: 7,
            text: text.into(),
        };
        let kw = super::super::cards::Keyword {
            name: "PARAMETER".into(),
            long: false,
            file: "deck.k".into(),
            line: 6,
            cards: vec![
                card("R tend    1.5e-3    I nout    20"),
                card("Rrho,7.85e-9"),
            ],
        };
        let params = read_parameters(&[kw]).unwrap();
        assert_eq!(params["TEND"], 1.5e-3);
        assert_eq!(params["NOUT"], 20.0);
        assert_eq!(params["RHO"], 7.85e-9);
        let c = card(&format!(
            "{:>10}{:>10}{:>10}{:>10}",
            "&tend", "-&rho", "&nout", "&none"
        ));
        let f = CardFields::new(&c, "X", &[10; 4], false, &params);
        assert_eq!(f.real(0, "A", 0.0).unwrap(), 1.5e-3);
        assert_eq!(f.real(1, "B", 0.0).unwrap(), -7.85e-9);
        assert_eq!(f.int(2, "C", 0).unwrap(), 20);
        let e = f.real(3, "D", 0.0).unwrap_err().to_string();
        assert!(e.contains("deck.k:7") && e.contains("&none"), "{e}");
        let c = card("         1      abc");
        let e = CardFields::new(&c, "MAT_ELASTIC", &[10; 4], false, &params)
            .real(1, "RO", 0.0)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("deck.k:7") && e.contains("RO") && e.contains("abc"),
            "{e}"
        );
    }
}
