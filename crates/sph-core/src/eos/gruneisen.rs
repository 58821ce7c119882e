//! LS-DYNA `*EOS_GRUNEISEN` (Mie–Grüneisen with a cubic shock-velocity fit Us = C + S1 up + S2 up²/Us + …):
//!
//! compression (μ > 0):
//! p = ρ₀ C² μ [1 + (1 − γ₀/2) μ − a/2 μ²] / [1 − (S1 − 1) μ − S2 μ²/(μ + 1) − S3 μ³/(μ + 1)²]² + (γ₀ + a μ) E
//!
//! expansion (μ ≤ 0):  p = ρ₀ C² μ + (γ₀ + a μ) E
//!
//! with μ = ρ/ρ₀ − 1 and E = ρ₀ e the internal energy per reference volume.

use super::EosState;

/// Grüneisen parameters with LS-DYNA's names.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gruneisen {
    /// C: intercept of the Us–up curve (bulk sound speed).
    pub c: f64,
    /// S1, S2, S3: slope coefficients of the Us–up curve.
    pub s1: f64,
    /// See `s1`.
    pub s2: f64,
    /// See `s1`.
    pub s3: f64,
    /// γ₀: Grüneisen gamma.
    pub gamma0: f64,
    /// a: first-order volume correction to γ₀.
    pub a: f64,
    /// E0: initial internal energy per unit reference volume.
    pub e0: f64,
}

impl Gruneisen {
    /// p, ∂p/∂ρ, ∂p/∂e.
    #[inline]
    pub fn evaluate(&self, rho: f64, e: f64, rho0: f64) -> EosState {
        let mu = rho / rho0 - 1.0;
        let big_e = rho0 * e;
        let rc2 = rho0 * self.c * self.c;
        let (p, dp_dmu) = if mu > 0.0 {
            let num = rc2 * mu * (1.0 + (1.0 - 0.5 * self.gamma0) * mu - 0.5 * self.a * mu * mu);
            let dnum = rc2 * (1.0 + 2.0 * (1.0 - 0.5 * self.gamma0) * mu - 1.5 * self.a * mu * mu);
            let m1 = mu + 1.0;
            let den = 1.0
                - (self.s1 - 1.0) * mu
                - self.s2 * mu * mu / m1
                - self.s3 * mu * mu * mu / (m1 * m1);
            let dden = -(self.s1 - 1.0)
                - self.s2 * (2.0 * mu * m1 - mu * mu) / (m1 * m1)
                - self.s3 * (3.0 * mu * mu * m1 - 2.0 * mu * mu * mu) / (m1 * m1 * m1);
            let d2 = den * den;
            let p = num / d2 + (self.gamma0 + self.a * mu) * big_e;
            let dp = dnum / d2 - 2.0 * num * dden / (d2 * den) + self.a * big_e;
            (p, dp)
        } else {
            (
                rc2 * mu + (self.gamma0 + self.a * mu) * big_e,
                rc2 + self.a * big_e,
            )
        };
        EosState {
            p,
            dp_drho: dp_dmu / rho0,
            dp_de: (self.gamma0 + self.a * mu) * rho0,
        }
    }
}
