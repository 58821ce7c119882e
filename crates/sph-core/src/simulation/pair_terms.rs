//! The terms of one pair of particles shared by the pair loops: the kernel-gradient factors of each IFORM
//! and the plain-fluid pair's pressure factors.

use super::pair_arrays::{FluidArrays, FluidSide};
use crate::formulation::Iform;
use crate::kernel::Kernel;
use crate::types::Vector;

/// The factors Fᵢ, Fⱼ that turn xᵢⱼ into the kernel gradients ∇ᵢW as particles i and j see them: W′(r, hᵢ)/r
/// and W′(r, hⱼ)/r, or both with h̄ᵢⱼ for the symmetric form (IFORM 2/3). Each particle comes with its 1/h
/// and its [`Kernel::gradient_scale`].
#[inline(always)]
pub(super) fn gradient_factors<K: Kernel, const D: usize>(
    form: Iform,
    r: f64,
    inv_r: f64,
    (inv_hi, gi): (f64, f64),
    (inv_hj, gj): (f64, f64),
    h_bar: f64,
) -> (f64, f64) {
    match form {
        Iform::Symmetric => {
            let f = K::dw_dr_over_r(r, inv_r, 1.0 / h_bar, D);
            (f, f)
        }
        _ => (
            K::dw_dr_over_r_scaled(r, inv_r, inv_hi, gi),
            K::dw_dr_over_r_scaled(r, inv_r, inv_hj, gj),
        ),
    }
}

/// What both plain-fluid pair loops compute first for a pair i, j: the separation xᵢⱼ, r², vᵢⱼ · xᵢⱼ, h̄,
/// the gradient factors Fᵢ, Fⱼ (∇ᵢW = xᵢⱼ F), the pressure factors qᵢ = −pᵢ/ρᵢ² and qⱼ (or −p/(ρᵢρⱼ) for
/// IFORM 5), mⱼ and 1/ρⱼ, from the pair's r², r and 1/r (see [`super::pair_arrays::RowDistances`]).
pub(super) struct FluidPair<const D: usize> {
    pub(super) xij: Vector<D>,
    pub(super) r2: f64,
    pub(super) vr: f64,
    pub(super) h_bar: f64,
    pub(super) fi: f64,
    pub(super) fj: f64,
    pub(super) qi: f64,
    pub(super) qj: f64,
    pub(super) mj: f64,
    pub(super) inv_rhoj: f64,
}

#[inline(always)]
pub(super) fn fluid_pair<K: Kernel, const D: usize>(
    form: Iform,
    me: &FluidSide<D>,
    p: &FluidArrays<D>,
    j: usize,
    (r2, r, inv_r): (f64, f64, f64),
) -> FluidPair<D> {
    let xij = me.x - p.x[j];
    let vij = me.v - p.v[j];
    let vr = vij.dot(&xij);
    let h_bar = 0.5 * (me.h + p.h[j]);
    let mj = p.mass[j];
    let inv_rhoj = p.inv_rho[j];
    let (i_h, j_h) = ((me.inv_h, me.g), (p.inv_h[j], p.g[j]));
    let (fi, fj) = gradient_factors::<K, D>(form, r, inv_r, i_h, j_h, h_bar);
    // φᵢ = −pᵢ ∇ᵢW / ρᵢ² (or / ρᵢρⱼ for IFORM 5) = xᵢⱼ qᵢ Fᵢ, the same for j
    let (qi, qj) = match form {
        Iform::Fluid => {
            let f = me.inv_rho * inv_rhoj;
            (-me.p * f, -p.p[j] * f)
        }
        _ => (
            -me.p * (me.inv_rho * me.inv_rho),
            -p.p[j] * (inv_rhoj * inv_rhoj),
        ),
    };
    FluidPair {
        xij,
        r2,
        vr,
        h_bar,
        fi,
        fj,
        qi,
        qj,
        mj,
        inv_rhoj,
    }
}
