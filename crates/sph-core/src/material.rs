//! Materials of SPH parts.
//!
//! `*MAT_NULL` (LS-DYNA 009): a fluid whose pressure comes from an equation of state, with a pressure cut-off
//! PC (the most negative pressure allowed, ≤ 0) and a dynamic viscosity MU (deviatoric stress S = 2 μ dev D,
//! computed by the simulation from the SPH velocity gradient). Solids: `*MAT_ELASTIC` (001),
//! `*MAT_PLASTIC_KINEMATIC` (003) and `*MAT_JOHNSON_COOK` (015), whose deviatoric stress the simulation
//! integrates with the Jaumann rate and returns to the yield surface (see [`crate::solid`]).

use crate::eos::Eos;
use crate::error::{CoreError, Result};
use crate::solid::Returned;
pub use crate::solid::{JohnsonCook, PlasticKinematic};
use crate::types::Tensor;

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

/// `*MAT_ELASTIC` (001): isotropic linear elasticity, hypoelastic in the Jaumann rate, with the pressure
/// p = K (ρ/ρ₀ − 1) from the bulk modulus K = E / (3 (1 − 2ν)) (shear modulus G = E / (2 (1 + ν))).
#[derive(Debug, Clone, PartialEq)]
pub struct ElasticMaterial {
    /// Density RO.
    pub rho0: f64,
    /// Young's modulus E.
    pub e: f64,
    /// Poisson's ratio PR.
    pub pr: f64,
}

/// A part's material.
#[derive(Debug, Clone, PartialEq)]
pub enum Material {
    /// `*MAT_NULL` + EOS.
    Null(NullMaterial),
    /// `*MAT_ELASTIC`.
    Elastic(ElasticMaterial),
    /// `*MAT_PLASTIC_KINEMATIC`; its pressure is the elastic bulk response, as for `*MAT_ELASTIC`.
    PlasticKinematic(PlasticKinematic),
    /// `*MAT_JOHNSON_COOK` + EOS.
    JohnsonCook(JohnsonCook),
}

fn shear(e: f64, pr: f64) -> f64 {
    e / (2.0 * (1.0 + pr))
}

fn bulk(e: f64, pr: f64) -> f64 {
    e / (3.0 * (1.0 - 2.0 * pr))
}

impl Material {
    /// Reference density.
    pub fn rho0(&self) -> f64 {
        match self {
            Material::Null(m) => m.rho0,
            Material::Elastic(m) => m.rho0,
            Material::PlasticKinematic(m) => m.rho0,
            Material::JohnsonCook(m) => m.rho0,
        }
    }

    /// Dynamic viscosity (MU of `*MAT_NULL`; 0 for inviscid fluids and for solids).
    pub fn viscosity(&self) -> f64 {
        match self {
            Material::Null(m) => m.mu,
            _ => 0.0,
        }
    }

    /// Whether the material carries a deviatoric stress integrated in time (a solid).
    pub fn is_solid(&self) -> bool {
        !matches!(self, Material::Null(_))
    }

    /// Whether the material hardens kinematically, and so carries a back stress α (`*MAT_PLASTIC_KINEMATIC`
    /// with BETA < 1); every other material keeps α = 0.
    pub fn has_back_stress(&self) -> bool {
        matches!(self, Material::PlasticKinematic(m) if m.beta < 1.0)
    }

    /// Whether the material has plastic strain (and so a `plastic_strain` output field).
    pub fn is_plastic(&self) -> bool {
        matches!(
            self,
            Material::PlasticKinematic(_) | Material::JohnsonCook(_)
        )
    }

    /// The shear modulus G (0 for fluids).
    pub fn shear_modulus(&self) -> f64 {
        match self {
            Material::Null(_) => 0.0,
            Material::Elastic(m) => shear(m.e, m.pr),
            Material::PlasticKinematic(m) => shear(m.e, m.pr),
            Material::JohnsonCook(m) => m.g,
        }
    }

    /// The equation of state, for materials that have one.
    pub fn eos(&self) -> Option<&Eos> {
        match self {
            Material::Null(m) => Some(&m.eos),
            Material::JohnsonCook(m) => Some(&m.eos),
            _ => None,
        }
    }

    /// Pressure and sound speed at (ρ, e). For solids the sound speed is the longitudinal wave speed
    /// √((K + 4G/3)/ρ), K the bulk response (the EOS's ρc² for Johnson–Cook).
    #[inline(always)]
    pub fn pressure(&self, rho: f64, e: f64) -> (f64, f64) {
        match self {
            Material::Null(m) => {
                let s = m.eos.evaluate(rho, e, m.rho0);
                (s.p.max(m.pc), s.sound_speed(rho))
            }
            Material::Elastic(ElasticMaterial { rho0, e: ym, pr })
            | Material::PlasticKinematic(PlasticKinematic {
                rho0, e: ym, pr, ..
            }) => {
                let k = bulk(*ym, *pr);
                let g = shear(*ym, *pr);
                let p = k * (rho / rho0 - 1.0);
                (p, ((k + 4.0 / 3.0 * g) / rho).max(1e-300).sqrt())
            }
            Material::JohnsonCook(m) => {
                let s = m.eos.evaluate(rho, e, m.rho0);
                let c = s.sound_speed(rho);
                let p = if m.spall == 1 { s.p.max(m.pc) } else { s.p };
                (p, (c * c + 4.0 / 3.0 * m.g / rho).sqrt())
            }
        }
    }

    /// The equation of state's c² at `rho` and `e` before any floor, for the equations whose c² can turn
    /// negative at a positive density and energy (the linear polynomial's, Grüneisen's); `None` for the
    /// others (the elastic moduli's, Murnaghan's, and the ideal gas's γ(γ − 1)e, negative only with e).
    pub fn sound_speed_squared(&self, rho: f64, e: f64) -> Option<f64> {
        match self {
            Material::Null(NullMaterial { eos, rho0, .. })
            | Material::JohnsonCook(JohnsonCook { eos, rho0, .. })
                if matches!(
                    eos,
                    crate::eos::Eos::LinearPolynomial(_) | crate::eos::Eos::Gruneisen(_)
                ) =>
            {
                Some(eos.evaluate(rho, e, *rho0).sound_speed_squared(rho))
            }
            _ => None,
        }
    }

    /// Whether the specific internal energy must stay non-negative: an ideal gas's, whose pressure
    /// (γ − 1) ρ e would turn negative with it.
    pub fn needs_positive_energy(&self) -> bool {
        matches!(
            self,
            Material::Null(NullMaterial {
                eos: crate::eos::Eos::IdealGas(_),
                ..
            })
        )
    }

    /// Returns a trial deviatoric stress `s` (back stress `alpha`) to the yield surface at plastic strain
    /// `eps_p`, effective strain rate `rate` and temperature `t`; elastic materials and fluids return it
    /// unchanged, failed material has no deviatoric stress.
    pub fn return_map<const D: usize>(
        &self,
        s: Tensor<D>,
        alpha: Tensor<D>,
        eps_p: f64,
        rate: f64,
        t: f64,
        failed: bool,
    ) -> Returned<D> {
        if failed {
            return Returned {
                s: Tensor::<D>::zeros(),
                alpha: Tensor::<D>::zeros(),
                d_eps_p: 0.0,
                yield_stress: 0.0,
            };
        }
        match self {
            Material::PlasticKinematic(m) => m.return_map(shear(m.e, m.pr), s, alpha, eps_p, rate),
            Material::JohnsonCook(m) => m.return_map(s, eps_p, rate, t),
            _ => Returned {
                s,
                alpha,
                d_eps_p: 0.0,
                yield_stress: 0.0,
            },
        }
    }

    /// Checks the parameters; `what` names the material in messages.
    pub fn validate(&self, what: &str) -> Result<()> {
        let bad = |message: String| {
            Err(CoreError::InvalidParameter {
                what: what.into(),
                message,
            })
        };
        if !(self.rho0().is_finite() && self.rho0() > 0.0) {
            return bad(format!("density RO = {} must be positive", self.rho0()));
        }
        let elastic = |e: f64, pr: f64| -> Result<()> {
            if !(e.is_finite() && e > 0.0) {
                return bad(format!("Young's modulus E = {e} must be positive"));
            }
            if !(pr > -1.0 && pr < 0.5) {
                return bad(format!("Poisson's ratio PR = {pr} must be in (-1, 0.5)"));
            }
            Ok(())
        };
        match self {
            Material::Null(m) => {
                if !(m.pc.is_finite() || m.pc == f64::NEG_INFINITY) || m.pc > 0.0 {
                    return bad(format!("pressure cut-off PC = {} must be <= 0", m.pc));
                }
                if !(m.mu.is_finite() && m.mu >= 0.0) {
                    return bad(format!("viscosity MU = {} must be >= 0", m.mu));
                }
                m.eos.validate(what)
            }
            Material::Elastic(m) => elastic(m.e, m.pr),
            Material::PlasticKinematic(m) => {
                elastic(m.e, m.pr)?;
                if !(m.sigy.is_finite() && m.sigy > 0.0) {
                    return bad(format!("yield stress SIGY = {} must be positive", m.sigy));
                }
                if !(m.etan.is_finite() && m.etan >= 0.0 && m.etan < m.e) {
                    return bad(format!(
                        "tangent modulus ETAN = {} must be in [0, E)",
                        m.etan
                    ));
                }
                if !(0.0..=1.0).contains(&m.beta) {
                    return bad(format!("BETA = {} must be in [0, 1]", m.beta));
                }
                if !(m.src >= 0.0 && m.srp >= 0.0 && m.src.is_finite() && m.srp.is_finite()) {
                    return bad("SRC and SRP must be >= 0".into());
                }
                if !(m.fs > 0.0) {
                    return bad(format!("failure strain FS = {} must be positive", m.fs));
                }
                Ok(())
            }
            Material::JohnsonCook(m) => {
                if !(m.g.is_finite() && m.g > 0.0) {
                    return bad(format!("shear modulus G = {} must be positive", m.g));
                }
                for (name, v) in [("A", m.a), ("B", m.b), ("N", m.n), ("C", m.c), ("M", m.m)] {
                    if !(v.is_finite() && v >= 0.0) {
                        return bad(format!("{name} = {v} must be >= 0"));
                    }
                }
                if !(m.a > 0.0 || m.b > 0.0) {
                    return bad("A or B must be positive".into());
                }
                if !(m.tm.is_finite() && m.tr.is_finite() && m.tm > m.tr) {
                    return bad(format!(
                        "melt temperature TM = {} must exceed room temperature TR = {}",
                        m.tm, m.tr
                    ));
                }
                if !(m.epso.is_finite() && m.epso > 0.0) {
                    return bad(format!("EPSO = {} must be positive", m.epso));
                }
                if !(m.cp.is_finite() && m.cp > 0.0) {
                    return bad(format!("specific heat CP = {} must be positive", m.cp));
                }
                if !(m.pc <= 0.0) {
                    return bad(format!("PC = {} must be <= 0", m.pc));
                }
                if !(1..=3).contains(&m.spall) {
                    return bad(format!("SPALL = {} must be 1, 2 or 3", m.spall));
                }
                if let Some(k) = m.d.iter().position(|d| !d.is_finite()) {
                    return bad(format!("D{} = {} must be finite", k + 1, m.d[k]));
                }
                if !(m.efmin.is_finite() && m.efmin > 0.0) {
                    return bad(format!("EFMIN = {} must be positive", m.efmin));
                }
                m.eos.validate(what)
            }
        }
    }
}
