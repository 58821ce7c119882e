//! Equations of state: pressure p(ρ, e) and sound speed c(ρ, e).
//!
//! `e` is the specific internal energy (per unit mass). LS-DYNA's EOS cards use E, the internal energy per
//! unit *reference* volume, so E = ρ₀ e where ρ₀ is the material's reference density; μ = ρ/ρ₀ − 1.
//! The sound speed is the isentropic one, c² = ∂p/∂ρ|ₑ + (p/ρ²) ∂p/∂e|ρ, floored at a tiny positive value.

mod gruneisen;
mod ideal_gas;
mod linear_polynomial;
mod murnaghan;

pub use gruneisen::Gruneisen;
pub use ideal_gas::IdealGas;
pub use linear_polynomial::LinearPolynomial;
pub use murnaghan::Murnaghan;

use crate::error::{CoreError, Result};

/// An equation of state. Static dispatch over a closed set (a `match` per particle, not per pair).
#[derive(Debug, Clone, PartialEq)]
pub enum Eos {
    /// γ-law ideal gas.
    IdealGas(IdealGas),
    /// Murnaghan / Tait, weakly compressible liquids (`*EOS_MURNAGHAN`).
    Murnaghan(Murnaghan),
    /// `*EOS_LINEAR_POLYNOMIAL`.
    LinearPolynomial(LinearPolynomial),
    /// `*EOS_GRUNEISEN` (Mie–Grüneisen with a cubic Us–up shock Hugoniot).
    Gruneisen(Gruneisen),
}

/// Pressure and its partial derivatives at one state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EosState {
    /// Pressure.
    pub p: f64,
    /// ∂p/∂ρ at constant e.
    pub dp_drho: f64,
    /// ∂p/∂e at constant ρ.
    pub dp_de: f64,
}

impl EosState {
    /// Isentropic sound speed, c² = ∂p/∂ρ + p/ρ² ∂p/∂e (floored so that c > 0).
    #[inline]
    pub fn sound_speed(&self, rho: f64) -> f64 {
        self.sound_speed_squared(rho).max(1e-300).sqrt()
    }

    /// c² = ∂p/∂ρ + p/ρ² ∂p/∂e as it is, negative where the state has left the equation's range.
    #[inline]
    pub fn sound_speed_squared(&self, rho: f64) -> f64 {
        // (p/ρ² · 0 adds nothing to a finite c²: no division when p does not depend on e, as in the
        // Murnaghan EOS)
        if self.dp_de == 0.0 {
            self.dp_drho
        } else {
            self.dp_drho + self.p / (rho * rho) * self.dp_de
        }
    }
}

impl Eos {
    /// p, ∂p/∂ρ and ∂p/∂e at density `rho` and specific internal energy `e`; `rho0` is the reference density.
    #[inline(always)]
    pub fn evaluate(&self, rho: f64, e: f64, rho0: f64) -> EosState {
        match self {
            Eos::IdealGas(g) => g.evaluate(rho, e),
            Eos::Murnaghan(m) => m.evaluate(rho, rho0),
            Eos::LinearPolynomial(l) => l.evaluate(rho, e, rho0),
            Eos::Gruneisen(g) => g.evaluate(rho, e, rho0),
        }
    }

    /// The specific internal energy a particle starts with when the case gives none (LS-DYNA's E0 / ρ₀).
    pub fn initial_energy(&self, rho0: f64) -> f64 {
        match self {
            Eos::IdealGas(_) | Eos::Murnaghan(_) => 0.0,
            Eos::LinearPolynomial(l) => l.e0 / rho0,
            Eos::Gruneisen(g) => g.e0 / rho0,
        }
    }

    /// Checks the parameters.
    pub fn validate(&self, what: &str) -> Result<()> {
        let bad = |m: &str| {
            Err(CoreError::InvalidParameter {
                what: what.to_string(),
                message: m.to_string(),
            })
        };
        match self {
            Eos::IdealGas(g) => {
                if !(g.gamma.is_finite() && g.gamma > 1.0) {
                    return bad("ideal gas gamma must be > 1");
                }
            }
            Eos::Murnaghan(m) => {
                if !(m.gamma.is_finite() && m.gamma >= 1.0) {
                    return bad("Murnaghan gamma must be >= 1");
                }
                if !(m.k0.is_finite() && m.k0 > 0.0) {
                    return bad("Murnaghan k0 must be positive");
                }
            }
            Eos::LinearPolynomial(l) => {
                if !l.c.iter().chain([l.e0, l.v0].iter()).all(|v| v.is_finite()) {
                    return bad("linear polynomial coefficients must be finite");
                }
            }
            Eos::Gruneisen(g) => {
                if !(g.c.is_finite() && g.c > 0.0) {
                    return bad("Gruneisen C (bulk sound speed) must be positive");
                }
                if ![g.s1, g.s2, g.s3, g.gamma0, g.a, g.e0]
                    .iter()
                    .all(|v| v.is_finite())
                {
                    return bad("Gruneisen parameters must be finite");
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The analytic ∂p/∂ρ and ∂p/∂e of every EOS agree with finite differences on both branches.
    #[test]
    fn derivatives_match_finite_differences() {
        let rho0 = 1000.0;
        let eoses = [
            Eos::IdealGas(IdealGas { gamma: 1.4 }),
            Eos::Murnaghan(Murnaghan {
                gamma: 7.0,
                k0: 1000.0 * 20.0 * 20.0 / 7.0,
            }),
            Eos::LinearPolynomial(LinearPolynomial {
                c: [1e3, 2.2e9, 9.5e9, 1.4e10, 0.4, 0.5, 0.2],
                e0: 0.0,
                v0: 1.0,
            }),
            Eos::Gruneisen(Gruneisen {
                c: 1480.0,
                s1: 2.56,
                s2: -1.986,
                s3: 0.2268,
                gamma0: 0.4934,
                a: 1.3937,
                e0: 0.0,
            }),
        ];
        for eos in &eoses {
            for &(rho, e) in &[(1050.0, 3.0e3), (950.0, 2.0e3), (1000.0, 0.0)] {
                let s = eos.evaluate(rho, e, rho0);
                let dr = 1e-4;
                let de = 1e-3;
                let fr = (eos.evaluate(rho + dr, e, rho0).p - eos.evaluate(rho - dr, e, rho0).p)
                    / (2.0 * dr);
                let fe = (eos.evaluate(rho, e + de, rho0).p - eos.evaluate(rho, e - de, rho0).p)
                    / (2.0 * de);
                let tol = |x: f64| 1e-5 * (1.0 + x.abs());
                assert!(
                    (fr - s.dp_drho).abs() < tol(fr),
                    "{eos:?} at {rho}: dp/drho {} vs {fr}",
                    s.dp_drho
                );
                assert!(
                    (fe - s.dp_de).abs() < tol(fe),
                    "{eos:?} at {rho}: dp/de {} vs {fe}",
                    s.dp_de
                );
            }
        }
    }

    #[test]
    fn ideal_gas_sound_speed() {
        let g = Eos::IdealGas(IdealGas { gamma: 1.4 });
        let rho = 1.0;
        let e = 2.5; // p = 1
        let s = g.evaluate(rho, e, 1.0);
        assert!((s.p - 1.0).abs() < 1e-15);
        assert!((s.sound_speed(rho) - 1.4f64.sqrt()).abs() < 1e-14);
    }
}
