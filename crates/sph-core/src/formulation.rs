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
//! so that for a pure pressure deᵢ/dt = (pᵢ/ρᵢ²) dρᵢ/dt, the first law.
//!
//! IFORM 1, 3 and 6 are the renormalised versions of 0, 2 and 5 (Randles & Libersky 1996; Bonet & Lok 1999):
//! every kernel gradient seen from particle i is replaced by ∇̃ᵢW = Cᵢ ∇W with Cᵢ = Bᵢᵀ,
//! Bᵢ = [Σⱼ (mⱼ/ρⱼ) (xⱼ − xᵢ) ⊗ ∇ᵢWᵢⱼ]⁻¹, so that the SPH gradient of any linear field is exact. Particle j's
//! term uses its own Cⱼ, so every pair term stays antisymmetric and momentum and energy are conserved as
//! for the plain forms. Where Bᵢ is near-singular (det Mᵢ < [`RENORMALISATION_MIN_DET`], Mᵢ the matrix
//! inverted; Mᵢ = I for a full regular neighbourhood: free surfaces, few neighbours) the particle falls back
//! to the plain gradient (Cᵢ = I); the simulation counts these fallbacks.

use crate::error::{CoreError, Result};
use crate::types::Tensor;

/// The particle approximation of the momentum equation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Iform {
    /// IFORM 0, LS-DYNA's default.
    Standard,
    /// IFORM 2.
    Symmetric,
    /// IFORM 5.
    Fluid,
    /// IFORM 1: IFORM 0 with renormalised gradients.
    StandardRenormalised,
    /// IFORM 3: IFORM 2 with renormalised gradients.
    SymmetricRenormalised,
    /// IFORM 6: IFORM 5 with renormalised gradients.
    FluidRenormalised,
}

/// The smallest det Mᵢ for which the renormalisation is applied (see the module documentation).
pub const RENORMALISATION_MIN_DET: f64 = 0.1;

/// The renormalisation Cᵢ = Mᵢ⁻ᵀ of the kernel gradient, or `None` where det Mᵢ is below
/// [`RENORMALISATION_MIN_DET`] (the guarded inverse; the caller falls back to Cᵢ = I).
pub fn renormalisation<const D: usize>(m: &Tensor<D>) -> Option<Tensor<D>> {
    let at = |a: usize, b: usize| m[(a, b)];
    let (det, adj_t): (f64, Tensor<D>) = match D {
        1 => (at(0, 0), Tensor::<D>::from_element(1.0)),
        2 => (
            at(0, 0) * at(1, 1) - at(0, 1) * at(1, 0),
            // the cofactor matrix (= adjugate transposed)
            Tensor::<D>::from_fn(|a, b| match (a, b) {
                (0, 0) => at(1, 1),
                (0, 1) => -at(1, 0),
                (1, 0) => -at(0, 1),
                _ => at(0, 0),
            }),
        ),
        _ => {
            let cof = |a: usize, b: usize| {
                let (r0, r1) = ((a + 1) % 3, (a + 2) % 3);
                let (c0, c1) = ((b + 1) % 3, (b + 2) % 3);
                at(r0, c0) * at(r1, c1) - at(r0, c1) * at(r1, c0)
            };
            let det = at(0, 0) * cof(0, 0) + at(0, 1) * cof(0, 1) + at(0, 2) * cof(0, 2);
            (det, Tensor::<D>::from_fn(cof))
        }
    };
    if !(det.is_finite() && det >= RENORMALISATION_MIN_DET) {
        return None;
    }
    // M⁻¹ = adj(M)/det, so M⁻ᵀ = cof(M)/det
    let c = adj_t / det;
    c.iter().all(|v| v.is_finite()).then_some(c)
}

impl Iform {
    /// LS-DYNA's number for this form.
    pub fn number(self) -> i32 {
        match self {
            Iform::Standard => 0,
            Iform::Symmetric => 2,
            Iform::Fluid => 5,
            Iform::StandardRenormalised => 1,
            Iform::SymmetricRenormalised => 3,
            Iform::FluidRenormalised => 6,
        }
    }

    /// Whether the kernel gradients are renormalised (IFORM 1, 3, 6).
    pub fn is_renormalised(self) -> bool {
        matches!(
            self,
            Iform::StandardRenormalised | Iform::SymmetricRenormalised | Iform::FluidRenormalised
        )
    }

    /// The plain form this one renormalises (itself for 0, 2, 5).
    pub fn base(self) -> Iform {
        match self {
            Iform::StandardRenormalised => Iform::Standard,
            Iform::SymmetricRenormalised => Iform::Symmetric,
            Iform::FluidRenormalised => Iform::Fluid,
            other => other,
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
            1 => Ok(Iform::StandardRenormalised),
            3 => Ok(Iform::SymmetricRenormalised),
            6 => Ok(Iform::FluidRenormalised),
            4 | 7..=16 => Err(CoreError::NotSupported(format!(
                "IFORM {v} (sph implements IFORM 0, 1, 2, 3, 5 and 6)"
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
