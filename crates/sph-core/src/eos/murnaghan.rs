//! Murnaghan (Tait) equation for weakly compressible liquids, LS-DYNA `*EOS_MURNAGHAN`:
//!
//! p = K₀ [(ρ/ρ₀)^γ − 1],  c² = γ K₀ / ρ₀ · (ρ/ρ₀)^(γ−1)
//!
//! With K₀ = ρ₀ c₀² / γ this is the Tait equation of weakly compressible SPH (Monaghan 1994), c₀ the
//! reference sound speed (typically 10 × the largest flow speed, so density varies by about 1 %).

use super::EosState;

/// Murnaghan / Tait parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Murnaghan {
    /// Exponent γ (7 for water).
    pub gamma: f64,
    /// Bulk modulus K₀ = ρ₀ c₀² / γ.
    pub k0: f64,
}

impl Murnaghan {
    /// From the reference sound speed c₀ instead of K₀.
    pub fn from_sound_speed(gamma: f64, c0: f64, rho0: f64) -> Self {
        Self {
            gamma,
            k0: rho0 * c0 * c0 / gamma,
        }
    }

    /// p, ∂p/∂ρ, ∂p/∂e (= 0).
    #[inline]
    pub fn evaluate(&self, rho: f64, rho0: f64) -> EosState {
        let ratio = rho / rho0;
        let pg1 = power(ratio, self.gamma - 1.0);
        EosState {
            p: self.k0 * (pg1 * ratio - 1.0),
            dp_drho: self.gamma * self.k0 / rho0 * pg1,
            dp_de: 0.0,
        }
    }
}

/// The largest exponent [`power`] takes by repeated squaring.
const LARGEST_WHOLE_EXPONENT: f64 = 16.0;

/// xᵉ. A whole e from 0 to 16 (γ − 1 = 6 for water) by repeated squaring, in a fixed order: three products
/// for e = 6 instead of a call to `pow`, within e units in the last place of it. Any other e with
/// `powf`. Called twice per particle and step, this was the costliest part of a fluid's EOS.
#[inline]
fn power(x: f64, e: f64) -> f64 {
    // (a round trip through an integer, not `fract`, which is a call to `trunc`)
    if (0.0..=LARGEST_WHOLE_EXPONENT).contains(&e) && f64::from(e as u32) == e {
        let mut n = e as u32;
        let mut base = x;
        let mut result = 1.0;
        loop {
            if n & 1 == 1 {
                result *= base;
            }
            n >>= 1;
            if n == 0 {
                return result;
            }
            base *= base;
        }
    } else {
        x.powf(e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Whole exponents e by squaring agree with `powf` within e units in the last place, over the densities
    /// of weakly compressible flow and far beyond; other exponents are `powf` itself.
    #[test]
    fn whole_powers_match_powf() {
        for e in 0..=16 {
            for k in 0..=200 {
                let x = 0.5 + 0.005 * k as f64;
                let (fast, slow) = (power(x, e as f64), x.powf(e as f64));
                let ulps = (fast - slow).abs() / (slow * f64::EPSILON);
                // each product rounds once, and a squaring doubles the error it inherits
                assert!(ulps <= (e as f64).max(1.0), "{x}^{e}: {fast} vs {slow}");
            }
        }
        assert_eq!(power(1.3, 6.5), 1.3f64.powf(6.5));
        assert_eq!(power(1.3, -2.0), 1.3f64.powf(-2.0));
        assert_eq!(power(1.3, 17.0), 1.3f64.powf(17.0));
        assert_eq!(power(0.0, 0.0), 1.0);
    }

    /// Water's γ = 7 gives the pressure, ∂p/∂ρ and sound speed of the formula to round-off.
    #[test]
    fn tait_water() {
        let eos = Murnaghan::from_sound_speed(7.0, 20.0, 1000.0);
        for rho in [980.0, 1000.0, 1013.7, 1040.0] {
            let s = eos.evaluate(rho, 1000.0);
            let ratio: f64 = rho / 1000.0;
            let p = eos.k0 * (ratio.powf(7.0) - 1.0);
            assert!((s.p - p).abs() <= 1e-12 * eos.k0, "{rho}: {} vs {p}", s.p);
            let c2 = 400.0 * ratio.powf(6.0);
            assert!((s.dp_drho - c2).abs() <= 1e-13 * c2);
            // c = c₀ (ρ/ρ₀)³
            let c = 20.0 * ratio.powf(3.0);
            assert!(
                (s.sound_speed(rho) - c).abs() <= 1e-13 * c,
                "{rho}: c {}",
                s.sound_speed(rho)
            );
        }
    }
}
