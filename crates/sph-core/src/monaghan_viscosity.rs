//! Monaghan's artificial viscosity (Monaghan & Gingold 1983; Monaghan 1992):
//!
//! ```text
//! Πᵢⱼ = ( −α c̄ᵢⱼ μᵢⱼ + β μᵢⱼ² ) / ρ̄ᵢⱼ   if vᵢⱼ · xᵢⱼ < 0 (approaching), else 0
//! μᵢⱼ = h̄ᵢⱼ vᵢⱼ · xᵢⱼ / ( |xᵢⱼ|² + 0.01 h̄ᵢⱼ² )
//! dvᵢ/dt −= Σⱼ mⱼ Πᵢⱼ ∇̄Wᵢⱼ,   deᵢ/dt += ½ Σⱼ mⱼ Πᵢⱼ vᵢⱼ · ∇̄Wᵢⱼ
//! ```
//!
//! with bars for pair averages and ∇̄W the pair gradient of the formulation (symmetric in i, j), so the
//! viscous work goes exactly into internal energy.
//!
//! LS-DYNA reads Q1 (quadratic, default 1.5) and Q2 (linear, default 0.06) from `*CONTROL_BULK_VISCOSITY`.
//! How LS-DYNA maps them onto α and β for SPH is not published; sph uses **β = Q1 and α = Q2** (the quadratic
//! coefficient to the quadratic term, the linear one to the linear term). Case files may give α and β directly.

/// Coefficients of the Monaghan viscosity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MonaghanViscosity {
    /// Linear coefficient α.
    pub alpha: f64,
    /// Quadratic coefficient β.
    pub beta: f64,
}

impl MonaghanViscosity {
    /// From LS-DYNA's bulk-viscosity coefficients: β = Q1, α = Q2.
    pub fn from_q1_q2(q1: f64, q2: f64) -> Self {
        Self {
            alpha: q2,
            beta: q1,
        }
    }

    /// LS-DYNA's defaults Q1 = 1.5, Q2 = 0.06.
    pub fn lsdyna_default() -> Self {
        Self::from_q1_q2(crate::defaults::Q1, crate::defaults::Q2)
    }

    /// Πᵢⱼ and μᵢⱼ for one pair; `vr = vᵢⱼ · xᵢⱼ`, `r2 = |xᵢⱼ|²`.
    #[inline(always)]
    pub fn pi(&self, vr: f64, r2: f64, h_bar: f64, c_bar: f64, rho_bar: f64) -> (f64, f64) {
        if vr >= 0.0 {
            return (0.0, 0.0);
        }
        let mu = h_bar * vr / (r2 + 0.01 * h_bar * h_bar);
        (
            (-self.alpha * c_bar * mu + self.beta * mu * mu) / rho_bar,
            mu,
        )
    }
}
