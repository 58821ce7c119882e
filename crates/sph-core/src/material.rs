//! Materials of SPH parts.
//!
//! `*MAT_NULL` (LS-DYNA 009): a fluid whose pressure comes from an equation of state, with a pressure cut-off
//! PC (the most negative pressure allowed, ≤ 0) and a dynamic viscosity MU (deviatoric stress S = 2 μ dev D,
//! computed by the simulation from the SPH velocity gradient). Solids (`*MAT_ELASTIC`,
//! `*MAT_PLASTIC_KINEMATIC`, `*MAT_JOHNSON_COOK`) come with the solid-mechanics work.

use crate::eos::Eos;
use crate::error::{CoreError, Result};

/// `*MAT_NULL` with its equation of state.
#[derive(Debug, Clone, PartialEq)]
pub struct NullMaterial {
    /// Reference density RO.
    pub rho0: f64,
    /// Pressure cut-off PC (≤ 0): pressures below it are set to it.
    pub pc: f64,
    /// Dynamic viscosity MU (0: inviscid).
    pub mu: f64,
    /// The equation of state.
    pub eos: Eos,
}

/// A part's material.
#[derive(Debug, Clone, PartialEq)]
pub enum Material {
    /// `*MAT_NULL` + EOS.
    Null(NullMaterial),
}

impl Material {
    /// Reference density.
    pub fn rho0(&self) -> f64 {
        match self {
            Material::Null(m) => m.rho0,
        }
    }

    /// Dynamic viscosity (MU of `*MAT_NULL`; 0 for inviscid).
    pub fn viscosity(&self) -> f64 {
        match self {
            Material::Null(m) => m.mu,
        }
    }

    /// The equation of state.
    pub fn eos(&self) -> &Eos {
        match self {
            Material::Null(m) => &m.eos,
        }
    }

    /// Pressure and sound speed at (ρ, e).
    #[inline]
    pub fn pressure(&self, rho: f64, e: f64) -> (f64, f64) {
        match self {
            Material::Null(m) => {
                let s = m.eos.evaluate(rho, e, m.rho0);
                (s.p.max(m.pc), s.sound_speed(rho))
            }
        }
    }

    /// Checks the parameters; `what` names the material in messages.
    pub fn validate(&self, what: &str) -> Result<()> {
        match self {
            Material::Null(m) => {
                if !(m.rho0.is_finite() && m.rho0 > 0.0) {
                    return Err(CoreError::InvalidParameter {
                        what: what.into(),
                        message: format!("density RO = {} must be positive", m.rho0),
                    });
                }
                if !(m.pc.is_finite() || m.pc == f64::NEG_INFINITY) || m.pc > 0.0 {
                    return Err(CoreError::InvalidParameter {
                        what: what.into(),
                        message: format!("pressure cut-off PC = {} must be <= 0", m.pc),
                    });
                }
                if !(m.mu.is_finite() && m.mu >= 0.0) {
                    return Err(CoreError::InvalidParameter {
                        what: what.into(),
                        message: format!("viscosity MU = {} must be >= 0", m.mu),
                    });
                }
                m.eos.validate(what)
            }
        }
    }
}
