//! LS-DYNA `*EOS_LINEAR_POLYNOMIAL`:
//!
//! p = C0 + C1 μ + C2 μ² + C3 μ³ + (C4 + C5 μ + C6 μ²) E,  μ = ρ/ρ₀ − 1,  E = ρ₀ e
//!
//! As LS-DYNA's manual states for this EOS, the terms C2 μ² and C6 μ² are set to zero in tension (μ < 0).

use super::EosState;

/// Coefficients C0…C6, initial internal energy per reference volume E0 and initial relative volume V0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearPolynomial {
    /// C0 … C6.
    pub c: [f64; 7],
    /// Initial internal energy per unit reference volume.
    pub e0: f64,
    /// Initial relative volume (kept for round trips of decks; the initial density is the particle's).
    pub v0: f64,
}

impl LinearPolynomial {
    /// p, ∂p/∂ρ, ∂p/∂e.
    #[inline]
    pub fn evaluate(&self, rho: f64, e: f64, rho0: f64) -> EosState {
        let c = &self.c;
        let mu = rho / rho0 - 1.0;
        let big_e = rho0 * e;
        let (c2, c6) = if mu < 0.0 { (0.0, 0.0) } else { (c[2], c[6]) };
        let p = c[0] + mu * (c[1] + mu * (c2 + mu * c[3])) + (c[4] + mu * (c[5] + mu * c6)) * big_e;
        let dp_dmu = c[1] + mu * (2.0 * c2 + 3.0 * mu * c[3]) + (c[5] + 2.0 * mu * c6) * big_e;
        EosState {
            p,
            dp_drho: dp_dmu / rho0,
            dp_de: (c[4] + mu * (c[5] + mu * c6)) * rho0,
        }
    }
}
