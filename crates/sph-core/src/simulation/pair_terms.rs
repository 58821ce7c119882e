//! The physics of one pair of particles i, j, as small pure functions that every pair loop calls: the
//! kernel-gradient factors of each IFORM, the stress terms of the momentum equation, the energy and
//! continuity terms that go with them, and the artificial stress's weight. The equations are those of
//! [`crate::formulation`] (the seed's "Summary of IFORM variable"); the loops, slabs and threads that visit
//! the pairs are elsewhere (`fluid_pairs.rs`, `general_pairs.rs`).

use std::ops::Mul;

use super::pair_arrays::{FluidArrays, FluidSide};
use crate::formulation::Iform;
use crate::kernel::Kernel;
use crate::monaghan_viscosity::MonaghanViscosity;
use crate::types::Vector;

/// The stress terms Φᵢ, Φⱼ of pair i, j, with dvᵢ/dt = Σⱼ mⱼ (Φᵢ + Φⱼ), from σᵢ·tᵢ and σⱼ·tⱼ (`st`: each
/// particle's stress times the kernel gradient as it sees it, tᵢ = Aᵢⱼ, or ∇W(h̄ᵢⱼ) for IFORM 2; a vector,
/// or the scalar −p of a pure pressure whose gradient is xᵢⱼ F) and 1/ρᵢ, 1/ρⱼ:
/// Φᵢ = σᵢ tᵢ/ρᵢ², Φⱼ = σⱼ tⱼ/ρⱼ² for IFORM 0 and 2, Φᵢ = σᵢ tᵢ/(ρᵢρⱼ), Φⱼ = σⱼ tⱼ/(ρᵢρⱼ) for IFORM 5.
#[inline(always)]
pub(super) fn stress_terms<T: Mul<f64, Output = T>>(
    form: Iform,
    (st_i, st_j): (T, T),
    (inv_rho_i, inv_rho_j): (f64, f64),
) -> (T, T) {
    match form {
        Iform::Fluid => {
            let f = inv_rho_i * inv_rho_j;
            (st_i * f, st_j * f)
        }
        _ => (
            st_i * (inv_rho_i * inv_rho_i),
            st_j * (inv_rho_j * inv_rho_j),
        ),
    }
}

/// Particle i's energy rate per unit mⱼ from its stress term Φᵢ: −vᵢⱼ · Φᵢ (deᵢ/dt = −Σⱼ mⱼ vᵢⱼ · Φᵢ, which
/// with the matching continuity term conserves kinetic + internal energy pair by pair).
#[inline(always)]
pub(super) fn energy_term<const D: usize>(vij: &Vector<D>, phi_i: &Vector<D>) -> f64 {
    -vij.dot(phi_i)
}

/// η²/h̄² of Morris's term, which keeps it finite as r → 0. Morris et al. take η = 0.1 h, which softens
/// the nearest pairs (r ≈ h/1.2) by 1.4 %: in Poiseuille flow at 20–80 particles across that was the whole
/// of the error left (0.7 % of the peak, not falling); with η = 0.01 h the error falls at second order.
pub(super) const MORRIS_ETA2: f64 = 1e-4;

/// Morris, Fox & Zhu's (1997) viscous factor of pair i, j: aᵢ += mⱼ k vᵢⱼ with
/// k = (μᵢ + μⱼ) xᵢⱼ·∇Wᵢⱼ / (ρᵢρⱼ (r² + η²)) ≤ 0, the pair's heating −½ k |vᵢⱼ|² per unit mass of the
/// other (so kinetic + internal energy is kept pair by pair).
#[inline(always)]
pub(super) fn morris_factor(
    mu_sum: f64,
    x_dot_grad: f64,
    (rho_i, rho_j): (f64, f64),
    r2: f64,
    h_bar: f64,
) -> f64 {
    mu_sum * x_dot_grad / (rho_i * rho_j * (r2 + MORRIS_ETA2 * h_bar * h_bar))
}

/// Particle i's continuity term of pair i, j from vg = vᵢⱼ · tᵢ: mⱼ vg (IFORM 0, 2), ρᵢ (mⱼ/ρⱼ) vg (IFORM 5,
/// LS-DYNA's default continuity form).
#[inline(always)]
pub(super) fn continuity_term(form: Iform, rho_i: f64, mj: f64, inv_rho_j: f64, vg: f64) -> f64 {
    match form {
        Iform::Fluid => rho_i * mj * inv_rho_j * vg,
        _ => mj * vg,
    }
}

/// Monaghan's Πᵢⱼ and μᵢⱼ of a plain-fluid pair at the pair's mean sound speed and density (both zero
/// when the particles separate).
#[inline(always)]
pub(super) fn fluid_viscosity<const D: usize>(
    visc: &MonaghanViscosity,
    t: &FluidPair<D>,
    (ci, cj): (f64, f64),
    (rhoi, rhoj): (f64, f64),
) -> (f64, f64) {
    visc.pi(t.vr, t.r2, t.h_bar, 0.5 * (ci + cj), 0.5 * (rhoi + rhoj))
}

/// The weight fⁿ of Monaghan's (2000) artificial stress, f = W(r)/W(Δp) (n = 4 by two squarings, the same
/// to the bit as f⁴ and without a call).
#[inline(always)]
pub(super) fn artificial_stress_weight(f: f64, n: f64) -> f64 {
    if n == 4.0 {
        (f * f) * (f * f)
    } else {
        f.powf(n)
    }
}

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
    let (qi, qj) = stress_terms(form, (-me.p, -p.p[j]), (me.inv_rho, inv_rhoj));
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kernel::CubicSpline;
    use crate::types::Tensor;

    type K = CubicSpline;

    /// One pair in 3-D: positions, velocities, masses, densities, smoothing lengths and stresses, chosen
    /// without symmetry so that a term written with the wrong particle's value shows.
    struct Pair {
        x: [Vector<3>; 2],
        v: [Vector<3>; 2],
        m: [f64; 2],
        rho: [f64; 2],
        h: [f64; 2],
        sigma: [Tensor<3>; 2],
    }

    fn pair() -> Pair {
        let s = |a: f64, b: f64, c: f64, d: f64, e: f64, f: f64| {
            Tensor::<3>::new(a, d, e, d, b, f, e, f, c)
        };
        Pair {
            x: [
                Vector::<3>::new(0.1, 0.2, -0.05),
                Vector::<3>::new(0.35, 0.05, 0.12),
            ],
            v: [
                Vector::<3>::new(1.0, -0.5, 0.25),
                Vector::<3>::new(-0.3, 0.8, -0.6),
            ],
            m: [1.3, 0.7],
            rho: [1050.0, 980.0],
            h: [0.21, 0.26],
            sigma: [
                s(-2.0e5, -1.5e5, -2.5e5, 3.0e4, -1.0e4, 2.0e4),
                s(-1.0e5, -3.0e5, -0.5e5, -2.0e4, 4.0e4, 1.0e4),
            ],
        }
    }

    /// ∇ᵢW(xᵢ − xⱼ, h) by central differences of W itself, independent of the kernel's derivative.
    fn numerical_gradient(xij: &Vector<3>, h: f64) -> Vector<3> {
        let d = 1e-6 * h;
        Vector::<3>::from_fn(|a, _| {
            let mut p = *xij;
            let mut q = *xij;
            p[a] += d;
            q[a] -= d;
            (K::w(p.norm(), h, 3) - K::w(q.norm(), h, 3)) / (2.0 * d)
        })
    }

    /// The gradients tᵢ, tⱼ as the loops compute them (xᵢⱼ times the factors of [`gradient_factors`]).
    fn loop_gradients(form: Iform, p: &Pair) -> (Vector<3>, Vector<3>) {
        let xij = p.x[0] - p.x[1];
        let r = xij.norm();
        let side = |h: f64| (1.0 / h, K::gradient_scale(1.0 / h, 3));
        let h_bar = 0.5 * (p.h[0] + p.h[1]);
        let (fi, fj) =
            gradient_factors::<K, 3>(form, r, 1.0 / r, side(p.h[0]), side(p.h[1]), h_bar);
        (xij * fi, xij * fj)
    }

    fn relative(a: &Vector<3>, b: &Vector<3>) -> f64 {
        (a - b).norm() / b.norm()
    }

    /// The momentum terms agree with the seed's equations of IFORM 0, 2 and 5, each written out with its
    /// own gradients, differentiated numerically.
    #[test]
    fn stress_terms_are_the_seeds_momentum_equations() {
        let p = pair();
        let xij = p.x[0] - p.x[1];
        let a_ij = numerical_gradient(&xij, p.h[0]);
        let a_ji = numerical_gradient(&xij, p.h[1]);
        let a_bar = numerical_gradient(&xij, 0.5 * (p.h[0] + p.h[1]));
        let (s, rho, mj) = (&p.sigma, &p.rho, p.m[1]);
        let seed = [
            // IFORM 0: mⱼ (σᵢ/ρᵢ² Aᵢⱼ + σⱼ/ρⱼ² Aⱼᵢ)
            (
                Iform::Standard,
                (s[0] * a_ij / (rho[0] * rho[0]) + s[1] * a_ji / (rho[1] * rho[1])) * mj,
            ),
            // IFORM 2: mⱼ (σᵢ/ρᵢ² + σⱼ/ρⱼ²) ∇W(h̄)
            (
                Iform::Symmetric,
                (s[0] / (rho[0] * rho[0]) + s[1] / (rho[1] * rho[1])) * a_bar * mj,
            ),
            // IFORM 5: mⱼ/(ρᵢρⱼ) (σᵢ Aᵢⱼ + σⱼ Aⱼᵢ)
            (
                Iform::Fluid,
                (s[0] * a_ij + s[1] * a_ji) * (mj / (rho[0] * rho[1])),
            ),
        ];
        for (form, expected) in seed {
            let (ti, tj) = loop_gradients(form, &p);
            let inv_rho = (1.0 / rho[0], 1.0 / rho[1]);
            let (phi_i, phi_j) = stress_terms(form, (s[0] * ti, s[1] * tj), inv_rho);
            let got = (phi_i + phi_j) * mj;
            assert!(
                relative(&got, &expected) < 1e-7,
                "{form:?}: {got:?} against {expected:?}"
            );
        }
    }

    /// The rates of one pair, seen from i and from j (the loops' j side is i's with the two swapped).
    fn rates(form: Iform, p: &Pair, i: usize) -> (Vector<3>, f64, f64) {
        let j = 1 - i;
        let swapped = Pair {
            x: [p.x[i], p.x[j]],
            v: [p.v[i], p.v[j]],
            m: [p.m[i], p.m[j]],
            rho: [p.rho[i], p.rho[j]],
            h: [p.h[i], p.h[j]],
            sigma: [p.sigma[i], p.sigma[j]],
        };
        let (ti, tj) = loop_gradients(form, &swapped);
        let inv_rho = (1.0 / p.rho[i], 1.0 / p.rho[j]);
        let st = (p.sigma[i] * ti, p.sigma[j] * tj);
        let (phi_i, phi_j) = stress_terms(form, st, inv_rho);
        let vij = p.v[i] - p.v[j];
        let a = (phi_i + phi_j) * p.m[j];
        let de = p.m[j] * energy_term(&vij, &phi_i);
        let drho = continuity_term(form, p.rho[i], p.m[j], inv_rho.1, vij.dot(&ti));
        (a, de, drho)
    }

    /// Every form's pair conserves momentum (mᵢaᵢ + mⱼaⱼ = 0) and kinetic + internal energy
    /// (Σ mᵢ vᵢ · aᵢ + mᵢ ėᵢ = 0) to round-off.
    #[test]
    fn a_pair_conserves_momentum_and_energy() {
        let p = pair();
        for form in [Iform::Standard, Iform::Symmetric, Iform::Fluid] {
            let (ai, dei, _) = rates(form, &p, 0);
            let (aj, dej, _) = rates(form, &p, 1);
            let momentum = ai * p.m[0] + aj * p.m[1];
            let scale = (ai * p.m[0]).norm();
            assert!(momentum.norm() < 1e-14 * scale, "{form:?}: {momentum:?}");
            let kinetic = p.m[0] * p.v[0].dot(&ai) + p.m[1] * p.v[1].dot(&aj);
            let internal = p.m[0] * dei + p.m[1] * dej;
            assert!(
                (kinetic + internal).abs() < 1e-12 * kinetic.abs(),
                "{form:?}: kinetic {kinetic}, internal {internal}"
            );
        }
    }

    /// For a pure pressure each particle's energy term and continuity term obey the first law,
    /// deᵢ/dt = (pᵢ/ρᵢ²) dρᵢ/dt, pair by pair.
    #[test]
    fn a_pressure_pair_obeys_the_first_law() {
        let mut p = pair();
        p.sigma = [
            Tensor::<3>::identity() * -2.0e5,
            Tensor::<3>::identity() * -0.7e5,
        ];
        for form in [Iform::Standard, Iform::Symmetric, Iform::Fluid] {
            for i in 0..2 {
                let (_, de, drho) = rates(form, &p, i);
                let pressure = -p.sigma[i][(0, 0)];
                let first_law = pressure / (p.rho[i] * p.rho[i]) * drho;
                assert!(
                    (de - first_law).abs() < 1e-12 * de.abs(),
                    "{form:?}, particle {i}: {de} against {first_law}"
                );
            }
        }
    }

    /// The artificial stress's weight is fⁿ, n = 4 included.
    #[test]
    fn artificial_stress_weight_is_the_power() {
        for f in [0.0, 0.3, 0.9, 1.0] {
            for n in [4.0, 2.5] {
                let w = artificial_stress_weight(f, n);
                assert!((w - f64::powf(f, n)).abs() < 1e-15, "{f}^{n}: {w}");
            }
        }
    }
}
