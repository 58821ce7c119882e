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
        let pg1 = ratio.powf(self.gamma - 1.0);
        EosState {
            p: self.k0 * (pg1 * ratio - 1.0),
            dp_drho: self.gamma * self.k0 / rho0 * pg1,
            dp_de: 0.0,
        }
    }
}
