//! γ-law ideal gas: p = (γ − 1) ρ e, c² = γ p / ρ.

use super::EosState;

/// Ideal gas with ratio of specific heats `gamma`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IdealGas {
    /// Ratio of specific heats γ (> 1).
    pub gamma: f64,
}

impl IdealGas {
    /// p, ∂p/∂ρ, ∂p/∂e.
    #[inline]
    pub fn evaluate(&self, rho: f64, e: f64) -> EosState {
        let g1 = self.gamma - 1.0;
        EosState {
            p: g1 * rho * e,
            dp_drho: g1 * e,
            dp_de: g1 * rho,
        }
    }
}
