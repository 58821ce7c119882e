//! LS-DYNA's particle approximations (`*CONTROL_SPH` IFORM) and the density update.
//!
//! With Aᵢⱼ = ∇ᵢW(xᵢ − xⱼ, hᵢ) (the kernel gradient with particle i's smoothing length), Aⱼᵢ the same with hⱼ,
//! and σ the Cauchy stress, positive in tension (σ = −p I + S), the momentum equations are (Lacombe 2004,
//! "Summary of IFORM variable"; the talk writes them with a leading minus sign and the opposite orientation
//! of A, which is the same thing):
//!
//! ```text
//! IFORM 0 (standard):   dvᵢ/dt = Σⱼ mⱼ ( σᵢ/ρᵢ² Aᵢⱼ + σⱼ/ρⱼ² Aⱼᵢ )
//! IFORM 2 (symmetric):  dvᵢ/dt = Σⱼ mⱼ ( σᵢ/ρᵢ² + σⱼ/ρⱼ² ) ∇ᵢW(xᵢ − xⱼ, hᵢⱼ),  hᵢⱼ = (hᵢ + hⱼ)/2
//! IFORM 5 (fluid):      dvᵢ/dt = Σⱼ mⱼ/(ρᵢρⱼ) ( σᵢ Aᵢⱼ + σⱼ Aⱼᵢ )
//! ```
//!
//! Each reduces to dv/dt = ∇·σ/ρ. Every pair term is antisymmetric in (i, j), so linear momentum is conserved
//! to round-off. Writing the momentum rate as Σⱼ mⱼ (Φᵢ + Φⱼ), the energy and continuity equations used with
//! each form are the ones that make kinetic + internal energy exactly conserved in the semi-discrete system:
//!
//! ```text
//! deᵢ/dt = − Σⱼ mⱼ vᵢⱼ · Φᵢ                    (Φᵢ = σᵢ Aᵢⱼ/ρᵢ², σᵢ ∇W(hᵢⱼ)/ρᵢ², σᵢ Aᵢⱼ/(ρᵢρⱼ))
//! dρᵢ/dt = Σⱼ mⱼ vᵢⱼ · Aᵢⱼ            IFORM 0
//! dρᵢ/dt = Σⱼ mⱼ vᵢⱼ · ∇W(hᵢⱼ)        IFORM 2
//! dρᵢ/dt = ρᵢ Σⱼ (mⱼ/ρⱼ) vᵢⱼ · Aᵢⱼ    IFORM 5 (LS-DYNA's default continuity form)
//! ```
//!
//! so that for a pure pressure deᵢ/dt = (pᵢ/ρᵢ²) dρᵢ/dt, the first law. IFORM 1, 3 and 6 (renormalised) belong
//! to the solid-mechanics work and are refused until then.

use crate::error::{CoreError, Result};

/// The particle approximation of the momentum equation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Iform {
    /// IFORM 0, LS-DYNA's default.
    Standard,
    /// IFORM 2.
    Symmetric,
    /// IFORM 5.
    Fluid,
}

impl Iform {
    /// LS-DYNA's number for this form.
    pub fn number(self) -> i32 {
        match self {
            Iform::Standard => 0,
            Iform::Symmetric => 2,
            Iform::Fluid => 5,
        }
    }
}

impl TryFrom<i32> for Iform {
    type Error = CoreError;
    fn try_from(v: i32) -> Result<Self> {
        match v {
            0 => Ok(Iform::Standard),
            2 => Ok(Iform::Symmetric),
            5 => Ok(Iform::Fluid),
            1 | 3 | 6 => Err(CoreError::NotSupported(format!(
                "IFORM {v} (renormalised formulation; it comes with the solid-mechanics work)"
            ))),
            4 | 7..=16 => Err(CoreError::NotSupported(format!(
                "IFORM {v} (sph implements IFORM 0, 2 and 5)"
            ))),
            _ => Err(CoreError::InvalidParameter {
                what: "IFORM".into(),
                message: format!("{v} is not an LS-DYNA particle approximation"),
            }),
        }
    }
}

/// How density evolves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DensityUpdate {
    /// Integrate the continuity equation (LS-DYNA's default).
    Continuity,
    /// ρᵢ = Σⱼ mⱼ W(xᵢ − xⱼ, hᵢ), self term included.
    Summation,
}
