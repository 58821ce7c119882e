//! Numbers for people: six significant digits at most, no trailing zeros, plain notation where it is
//! short (`981.25`, `0.002`) and scientific where it is not (`1.6e-7`), with the unit when one is known.

/// `x` to six significant digits, without trailing zeros.
pub fn number(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let exponent = x.abs().log10().floor() as i32;
    if (-3..6).contains(&exponent) {
        let decimals = (5 - exponent).max(0) as usize;
        trim(&format!("{x:.decimals$}"))
    } else {
        let text = format!("{x:.5e}");
        match text.split_once('e') {
            Some((mantissa, exp)) => format!("{}e{exp}", trim(mantissa)),
            None => text,
        }
    }
}

fn trim(text: &str) -> String {
    if text.contains('.') {
        text.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        text.to_string()
    }
}

/// `x` with its unit, if known (`981.25 kg`), else the number alone.
pub fn quantity(x: f64, unit: Option<&str>) -> String {
    match unit {
        Some(u) if !u.is_empty() => format!("{} {u}", number(x)),
        _ => number(x),
    }
}

/// A time: `1.5 s` in a known unit system, `1.5` otherwise.
pub fn time(t: f64, unit: Option<&str>) -> String {
    quantity(t, unit)
}

/// A point's first `dim` coordinates: `(0.25, 1.5)`.
pub fn point(x: &[f64; 3], dim: usize) -> String {
    let c: Vec<String> = x.iter().take(dim.clamp(1, 3)).map(|&c| number(c)).collect();
    format!("({})", c.join(", "))
}

/// A count with thousands separated (`1 234 567`), exact for any size.
pub fn count(n: u128) -> String {
    let digits = n.to_string();
    let mut out = String::new();
    for (k, c) in digits.chars().enumerate() {
        if k > 0 && (digits.len() - k).is_multiple_of(3) {
            out.push(' ');
        }
        out.push(c);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_as_people_write_them() {
        assert_eq!(number(9.812500000000176e2), "981.25");
        assert_eq!(number(1.5), "1.5");
        assert_eq!(number(0.002), "0.002");
        assert_eq!(number(-0.25), "-0.25");
        assert_eq!(number(1.6e-7), "1.6e-7");
        assert_eq!(number(5.894e12), "5.894e12");
        assert_eq!(number(123456.0), "123456");
        assert_eq!(number(1234567.0), "1.23457e6");
        assert_eq!(number(99999.96), "100000");
        assert_eq!(number(0.0), "0");
        assert_eq!(quantity(981.25, Some("kg")), "981.25 kg");
        assert_eq!(time(1.5, None), "1.5");
        assert_eq!(count(1_000_000_000_000_000), "1 000 000 000 000 000");
        assert_eq!(count(999), "999");
        assert_eq!(point(&[1.5879, 0.25, 0.0], 2), "(1.5879, 0.25)");
    }
}
