//! Smoothing-length evolution (`*SECTION_SPH` CSLH, HMIN, HMAX, SPHINI; `*SECTION_SPH_USER`).
//!
//! LS-DYNA's default law keeps the number of neighbours roughly constant:
//!
//! dh/dt = (1/D) h ∇·v
//!
//! and h stays within [HMIN·h₀, HMAX·h₀] (HMIN = HMAX = 1 gives a constant h). `*SECTION_SPH_USER` lets the
//! user define their own law: here that is the [`SmoothingLengthLaw`] trait, which a library user implements
//! (see `examples/user_smoothing_length.rs`); case files choose the built-in laws by name.

/// The state a law sees for one particle.
#[derive(Debug, Clone, Copy)]
pub struct HState {
    /// Current smoothing length.
    pub h: f64,
    /// Initial smoothing length.
    pub h0: f64,
    /// Current density.
    pub rho: f64,
    /// The material's reference density.
    pub rho0: f64,
    /// ∇·v at the particle (SPH estimate).
    pub div_v: f64,
    /// Space dimension D.
    pub dim: usize,
    /// Time.
    pub time: f64,
}

/// A law for h. `advance` returns the smoothing length after a step of `dt`; the solver then bounds it
/// by HMIN·h₀ and HMAX·h₀.
pub trait SmoothingLengthLaw: Send + Sync + std::fmt::Debug {
    /// A short name, written to the resolved case.
    fn name(&self) -> &str;
    /// h after a step of `dt`.
    fn advance(&self, s: &HState, dt: f64) -> f64;
}

/// dh/dt = (1/D) h ∇·v, integrated exactly over the step for constant ∇·v: h ← h·exp(dt ∇·v / D).
#[derive(Debug, Clone, Copy, Default)]
pub struct DivergenceLaw;

impl SmoothingLengthLaw for DivergenceLaw {
    fn name(&self) -> &str {
        "divergence"
    }
    fn advance(&self, s: &HState, dt: f64) -> f64 {
        s.h * (dt * s.div_v / s.dim as f64).exp()
    }
}

/// h stays h₀.
#[derive(Debug, Clone, Copy, Default)]
pub struct ConstantLaw;

impl SmoothingLengthLaw for ConstantLaw {
    fn name(&self) -> &str {
        "constant"
    }
    fn advance(&self, s: &HState, _dt: f64) -> f64 {
        s.h0
    }
}

/// h = h₀ (ρ₀/ρ)^(1/D): the smoothing length follows the local spacing through the density.
#[derive(Debug, Clone, Copy, Default)]
pub struct DensityLaw;

impl SmoothingLengthLaw for DensityLaw {
    fn name(&self) -> &str {
        "density"
    }
    fn advance(&self, s: &HState, _dt: f64) -> f64 {
        s.h0 * root(s.rho0 / s.rho, s.dim)
    }
}

/// x^(1/D): the square or cube root (correctly rounded or within an ulp, and without the call to `pow`
/// that took 7 % of a 2-D dam break's run), `powf` in other dimensions.
#[inline]
fn root(x: f64, dim: usize) -> f64 {
    match dim {
        1 => x,
        2 => x.sqrt(),
        3 => x.cbrt(),
        d => x.powf(1.0 / d as f64),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The density law's h follows the spacing (ρ₀/ρ = 8: h × 8 in 1-D, × √8 in 2-D, × 2 in 3-D), and its
    /// roots agree with `powf` to within two ulps.
    #[test]
    fn density_law_takes_the_dimension_s_root() {
        let state = |dim| HState {
            h: 1.0,
            h0: 1.5,
            rho: 125.0,
            rho0: 1000.0,
            div_v: 0.0,
            dim,
            time: 0.0,
        };
        for (dim, factor) in [(1, 8.0), (2, 8f64.sqrt()), (3, 2.0)] {
            let h = DensityLaw.advance(&state(dim), 0.0);
            assert!(
                (h - 1.5 * factor).abs() <= 1.5 * factor * f64::EPSILON,
                "{dim}-D: {h}"
            );
        }
        for x in [0.37, 0.999, 1.0, 1.013, 7.9] {
            for dim in [2, 3] {
                let r = root(x, dim);
                let p = x.powf(1.0 / dim as f64);
                assert!(
                    (r - p).abs() <= 2.0 * p * f64::EPSILON,
                    "{x}^(1/{dim}): {r} against {p}"
                );
            }
        }
    }

    #[test]
    fn divergence_law_keeps_neighbour_count_under_uniform_expansion() {
        // uniform expansion in 3-D: ∇·v = 3 k, spacing grows like exp(k t), so must h
        let k = 0.3;
        let mut s = HState {
            h: 1.0,
            h0: 1.0,
            rho: 1.0,
            rho0: 1.0,
            div_v: 3.0 * k,
            dim: 3,
            time: 0.0,
        };
        for _ in 0..100 {
            s.h = DivergenceLaw.advance(&s, 0.01);
        }
        assert!((s.h - (k * 1.0f64).exp()).abs() < 1e-12);
    }
}
