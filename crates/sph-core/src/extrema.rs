//! Running extrema without `f64::max`'s and `f64::min`'s NaN tests of the running value.
//!
//! A running maximum or minimum that starts at a number (or ±∞) never becomes NaN when a NaN is passed
//! over, which both `f64::max` and these do. So one comparison gives max's and min's result.

/// The larger of a running maximum `a`, which is never NaN, and `b` (a NaN `b` is passed over).
#[inline(always)]
pub(crate) fn larger(a: f64, b: f64) -> f64 {
    if b > a {
        b
    } else {
        a
    }
}

/// The smaller of a running minimum `a`, which is never NaN, and `b` (a NaN `b` is passed over).
#[inline(always)]
pub(crate) fn smaller(a: f64, b: f64) -> f64 {
    if b < a {
        b
    } else {
        a
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The same as `f64::max` and `f64::min` for a running value that is a number or ±∞, NaN passed over.
    #[test]
    fn agree_with_max_and_min() {
        let values = [
            -3.5,
            0.0,
            2.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            1e300,
        ];
        for a in [-1.0, 0.5, 7.0, f64::INFINITY, f64::NEG_INFINITY] {
            for &b in &values {
                assert_eq!(larger(a, b), a.max(b), "max({a}, {b})");
                assert_eq!(smaller(a, b), a.min(b), "min({a}, {b})");
            }
        }
    }
}
