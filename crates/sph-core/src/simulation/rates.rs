//! The per-particle rates the pair loops sum (acceleration, density and energy rates, ∇·v, the
//! largest μ of the artificial viscosity) and the gradient pass's stress rates.

use crate::extrema::larger;
use crate::types::{Tensor, Vector};

/// The rates of the pair loops, for every particle.
#[derive(Debug, Clone, Copy)]
pub(super) struct Rate<const D: usize> {
    pub(super) a: Vector<D>,
    pub(super) drho: f64,
    pub(super) de: f64,
    pub(super) div_v: f64,
    pub(super) mu_max: f64,
}

impl<const D: usize> Default for Rate<D> {
    fn default() -> Self {
        Self {
            a: Vector::<D>::zeros(),
            drho: 0.0,
            de: 0.0,
            div_v: 0.0,
            mu_max: 0.0,
        }
    }
}

impl<const D: usize> Rate<D> {
    /// Adds the sums `s` of one particle's pairs (μ: the larger of the two).
    #[inline(always)]
    pub(super) fn accumulate(&mut self, s: &Rate<D>) {
        self.a += s.a;
        self.drho += s.drho;
        self.de += s.de;
        self.div_v += s.div_v;
        self.mu_max = larger(self.mu_max, s.mu_max);
    }
}

/// The rates of the gradient pass: Ṡ and the effective strain rate of solids (`ds` carries the viscous
/// stress of `*MAT_NULL` MU to the particles). Kept only when a part is solid or viscous; α̇ is kept apart,
/// only when a part hardens kinematically.
#[derive(Debug, Clone, Copy)]
pub(super) struct StressRate<const D: usize> {
    pub(super) ds: Tensor<D>,
    pub(super) eps_rate: f64,
}

impl<const D: usize> Default for StressRate<D> {
    fn default() -> Self {
        Self {
            ds: Tensor::<D>::zeros(),
            eps_rate: 0.0,
        }
    }
}
