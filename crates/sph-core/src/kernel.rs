//! Smoothing kernels.
//!
//! The cubic B-spline of the LS-DYNA SPH talk (Lacombe 2004, "Smoothing function"; Monaghan & Lattanzio 1985):
//!
//! ```text
//! W(r, h) = θ(r/h) / h^D
//! θ(q) = C (1 − 3/2 q² + 3/4 q³)   for 0 ≤ q ≤ 1
//!        C/4 (2 − q)³             for 1 ≤ q ≤ 2
//!        0                        for q > 2
//! C = 2/3 (D = 1), 10/(7π) (D = 2), 1/π (D = 3)
//! ```
//!
//! so the support radius is 2h. Kernels are a trait of associated functions used as a type parameter, so the
//! interaction loops are monomorphised (static dispatch) and the quintic or Wendland kernels can follow.

use crate::types::Vector;

/// A radially symmetric smoothing kernel of compact support `SUPPORT · h`.
pub trait Kernel: Send + Sync + 'static {
    /// Support radius in units of h.
    const SUPPORT: f64;
    /// Short name, as used in case files and output.
    const NAME: &'static str;

    /// W(r, h) in `dim` dimensions.
    fn w(r: f64, h: f64, dim: usize) -> f64;

    /// W(r, h) from 1/h, for loops that hold the inverse already: equal to `w(r, h)` up to round-off, with
    /// no division.
    #[inline(always)]
    fn w_of_inv_h(r: f64, inv_h: f64, dim: usize) -> f64 {
        Self::w(r, 1.0 / inv_h, dim)
    }

    /// ∂W/∂r (r, h) in `dim` dimensions (≤ 0 on the support).
    fn dw_dr(r: f64, h: f64, dim: usize) -> f64;

    /// ∇ᵢ W(xᵢ − xⱼ, h) for `rij = xᵢ − xⱼ` of length `r` (r may be 0: the gradient is then 0).
    #[inline(always)]
    fn gradient<const D: usize>(rij: &Vector<D>, r: f64, h: f64) -> Vector<D> {
        if r <= 0.0 {
            return Vector::<D>::zeros();
        }
        rij * (Self::dw_dr(r, h, D) / r)
    }

    /// (∂W/∂r)/r from r, 1/r and 1/h: the factor that turns xᵢ − xⱼ into ∇ᵢW, for loops that hold the
    /// inverses already (`inv_r = 0` gives 0, as [`Kernel::gradient`] does at r = 0). Equal to
    /// `dw_dr(r, h) / r` up to round-off.
    #[inline(always)]
    fn dw_dr_over_r(r: f64, inv_r: f64, inv_h: f64, dim: usize) -> f64 {
        Self::dw_dr_over_r_scaled(r, inv_r, inv_h, Self::gradient_scale(inv_h, dim))
    }

    /// The factor of (∂W/∂r)/r that depends on h alone, from 1/h: a kernel W = θ(r/h)/h^D has
    /// ∂W/∂r = θ′(r/h)/h^(D+1), and a loop can take 1/h^(D+1) (with any normalisation) once per particle
    /// instead of once per pair, for [`Kernel::dw_dr_over_r_scaled`].
    fn gradient_scale(inv_h: f64, dim: usize) -> f64;

    /// [`Kernel::dw_dr_over_r`] from r, 1/r, 1/h and `scale = gradient_scale(1/h)`: bit for bit the same.
    fn dw_dr_over_r_scaled(r: f64, inv_r: f64, inv_h: f64, scale: f64) -> f64;

    /// W(r, h) / W(s, h) (the artificial stress's f), for W(s, h) > 0. Equal to the quotient up to
    /// round-off; kernels of the form θ(r/h)/h^D need no normalisation for it.
    #[inline(always)]
    fn w_ratio(r: f64, s: f64, h: f64, dim: usize) -> f64 {
        Self::w(r, h, dim) / Self::w(s, h, dim)
    }
}

/// The cubic B-spline kernel (LS-DYNA's default, `SPHKERN = 0`).
#[derive(Debug, Clone, Copy, Default)]
pub struct CubicSpline;

impl CubicSpline {
    /// The normalisation constant C of θ in `dim` dimensions.
    #[inline(always)]
    pub fn normalisation(dim: usize) -> f64 {
        match dim {
            1 => 2.0 / 3.0,
            2 => 10.0 / (7.0 * std::f64::consts::PI),
            _ => 1.0 / std::f64::consts::PI,
        }
    }
}

#[inline(always)]
fn powi_dim(h: f64, dim: usize) -> f64 {
    match dim {
        1 => h,
        2 => h * h,
        _ => h * h * h,
    }
}

/// θ(q) of the cubic spline, without its normalisation.
#[inline(always)]
fn cubic_theta(q: f64) -> f64 {
    if q < 1.0 {
        1.0 - 1.5 * q * q + 0.75 * q * q * q
    } else if q < 2.0 {
        let t = 2.0 - q;
        0.25 * t * t * t
    } else {
        0.0
    }
}

/// dθ/dq of the cubic spline.
#[inline(always)]
fn cubic_dtheta(q: f64) -> f64 {
    if q < 1.0 {
        -3.0 * q + 2.25 * q * q
    } else if q < 2.0 {
        let t = 2.0 - q;
        -0.75 * t * t
    } else {
        0.0
    }
}

impl Kernel for CubicSpline {
    const SUPPORT: f64 = 2.0;
    const NAME: &'static str = "cubic_spline";

    #[inline(always)]
    fn w(r: f64, h: f64, dim: usize) -> f64 {
        Self::normalisation(dim) * cubic_theta(r / h) / powi_dim(h, dim)
    }

    #[inline(always)]
    fn w_of_inv_h(r: f64, inv_h: f64, dim: usize) -> f64 {
        Self::normalisation(dim) * cubic_theta(r * inv_h) * powi_dim(inv_h, dim)
    }

    #[inline(always)]
    fn w_ratio(r: f64, s: f64, h: f64, _dim: usize) -> f64 {
        let inv_h = 1.0 / h;
        cubic_theta(r * inv_h) / cubic_theta(s * inv_h)
    }

    #[inline(always)]
    fn dw_dr(r: f64, h: f64, dim: usize) -> f64 {
        Self::normalisation(dim) * cubic_dtheta(r / h) / (powi_dim(h, dim) * h)
    }

    #[inline(always)]
    fn gradient_scale(inv_h: f64, dim: usize) -> f64 {
        Self::normalisation(dim) * (powi_dim(inv_h, dim) * inv_h)
    }

    #[inline(always)]
    fn dw_dr_over_r_scaled(r: f64, inv_r: f64, inv_h: f64, scale: f64) -> f64 {
        cubic_dtheta(r * inv_h) * scale * inv_r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// ∫ W dV by the midpoint rule on a fine grid covering the support.
    fn integral(dim: usize, h: f64, n: usize) -> f64 {
        let l = 2.0 * h;
        let d = 2.0 * l / n as f64;
        let mut sum = 0.0;
        let coord = |k: usize| -l + (k as f64 + 0.5) * d;
        match dim {
            1 => {
                for i in 0..n {
                    sum += CubicSpline::w(coord(i).abs(), h, 1) * d;
                }
            }
            2 => {
                for i in 0..n {
                    for j in 0..n {
                        let r = (coord(i).powi(2) + coord(j).powi(2)).sqrt();
                        sum += CubicSpline::w(r, h, 2) * d * d;
                    }
                }
            }
            _ => {
                for i in 0..n {
                    for j in 0..n {
                        for k in 0..n {
                            let r = (coord(i).powi(2) + coord(j).powi(2) + coord(k).powi(2)).sqrt();
                            sum += CubicSpline::w(r, h, 3) * d * d * d;
                        }
                    }
                }
            }
        }
        sum
    }

    /// W from 1/h is W from h to round-off, across the support and beyond it, in every dimension.
    #[test]
    fn w_from_the_inverse_of_h_is_w() {
        for dim in 1..=3 {
            for h in [1e-3, 0.37, 2.0, 45.0] {
                let peak = CubicSpline::w(0.0, h, dim);
                for k in 0..=50 {
                    let r = 0.05 * k as f64 * h;
                    let (fast, slow) = (
                        CubicSpline::w_of_inv_h(r, 1.0 / h, dim),
                        CubicSpline::w(r, h, dim),
                    );
                    assert!(
                        (fast - slow).abs() <= 1e-14 * peak,
                        "dim {dim}, h {h}, r {r}: {fast} vs {slow}"
                    );
                    if r >= 2.0 * h {
                        assert_eq!(fast, 0.0);
                    }
                }
            }
        }
    }

    #[test]
    fn kernel_integrates_to_one() {
        // 1-D and 2-D are cheap at high resolution; the midpoint rule error is O(d²).
        assert!((integral(1, 0.7, 20_000) - 1.0).abs() < 1e-6);
        assert!((integral(2, 0.7, 2_000) - 1.0).abs() < 1e-6);
        // 3-D: integrate radially, ∫ 4π r² W dr, with Simpson's rule on each smooth piece.
        let h = 0.7;
        let simpson = |a: f64, b: f64, n: usize| {
            let f = |r: f64| 4.0 * std::f64::consts::PI * r * r * CubicSpline::w(r, h, 3);
            let dx = (b - a) / n as f64;
            let mut s = f(a) + f(b);
            for k in 1..n {
                s += if k % 2 == 1 { 4.0 } else { 2.0 } * f(a + k as f64 * dx);
            }
            s * dx / 3.0
        };
        let total = simpson(0.0, h, 200) + simpson(h, 2.0 * h, 200);
        assert!((total - 1.0).abs() < 1e-10, "3-D integral {total}");
        // and the brute-force grid agrees to its own accuracy
        assert!((integral(3, h, 120) - 1.0).abs() < 2e-3);
    }

    #[test]
    fn gradient_integrates_to_zero_and_matches_finite_differences() {
        let h = 0.5;
        // ∫ ∇W = 0 in 2-D by symmetric quadrature
        let n = 800;
        let l = 2.0 * h;
        let d = 2.0 * l / n as f64;
        let mut g = Vector::<2>::zeros();
        for i in 0..n {
            for j in 0..n {
                let x = Vector::<2>::new(-l + (i as f64 + 0.37) * d, -l + (j as f64 + 0.61) * d);
                g += CubicSpline::gradient(&x, x.norm(), h) * d * d;
            }
        }
        assert!(g.norm() < 1e-6, "∫∇W = {g}");
        // dW/dr against central differences, both branches, every dimension
        for dim in 1..=3 {
            for &r in &[0.05, 0.3, 0.49, 0.51, 0.8, 0.99] {
                let e = 1e-6;
                let fd =
                    (CubicSpline::w(r + e, h, dim) - CubicSpline::w(r - e, h, dim)) / (2.0 * e);
                let an = CubicSpline::dw_dr(r, h, dim);
                assert!(
                    (fd - an).abs() < 1e-6 * (1.0 + an.abs()),
                    "dim {dim} r {r}: {fd} vs {an}"
                );
            }
        }
        assert_eq!(CubicSpline::w(2.0 * h, h, 3), 0.0);
        assert_eq!(CubicSpline::dw_dr(2.0 * h + 1e-12, h, 3), 0.0);
    }

    /// The division-free gradient factor agrees with ∂W/∂r / r to round-off on both branches, in every
    /// dimension, and is 0 at r = 0 (inv_r = 0) and beyond the support.
    #[test]
    fn gradient_factor_from_inverses_matches_dw_dr() {
        let h = 0.37;
        for dim in 1..=3 {
            for &r in &[1e-3, 0.1, 0.36, 0.38, 0.6, 0.73, 0.75] {
                let want = CubicSpline::dw_dr(r, h, dim) / r;
                let got = CubicSpline::dw_dr_over_r(r, 1.0 / r, 1.0 / h, dim);
                assert!(
                    (got - want).abs() <= 1e-13 * want.abs().max(1e-300),
                    "dim {dim} r {r}: {got} vs {want}"
                );
            }
            // the per-particle scale gives the same bits
            for &r in &[1e-3, 0.36, 0.6] {
                let inv_h = 1.0 / h;
                assert_eq!(
                    CubicSpline::dw_dr_over_r_scaled(
                        r,
                        1.0 / r,
                        inv_h,
                        CubicSpline::gradient_scale(inv_h, dim)
                    ),
                    CubicSpline::dw_dr_over_r(r, 1.0 / r, inv_h, dim)
                );
            }
            assert_eq!(CubicSpline::dw_dr_over_r(0.0, 0.0, 1.0 / h, dim), 0.0);
            assert_eq!(CubicSpline::dw_dr_over_r(0.8, 1.0 / 0.8, 1.0 / h, dim), 0.0);
        }
    }

    /// The ratio W(r)/W(s) without normalisation equals the quotient of the two kernel values.
    #[test]
    fn kernel_ratio_matches_the_quotient() {
        let h = 0.37;
        for dim in 1..=3 {
            for &s in &[0.2, 0.37 / 1.2, 0.5] {
                for &r in &[0.0, 1e-3, 0.1, 0.36, 0.38, 0.6, 0.73, 0.75] {
                    let want = CubicSpline::w(r, h, dim) / CubicSpline::w(s, h, dim);
                    let got = CubicSpline::w_ratio(r, s, h, dim);
                    // near q = 2 the rounding of q is amplified by 3/(2 − q)
                    assert!(
                        (got - want).abs() <= 1e-12 * want.abs().max(1e-300),
                        "dim {dim} r {r} s {s}: {got} vs {want}"
                    );
                }
            }
        }
    }

    /// The discrete moments on a 1-D lattice of spacing Δx with h = 1.2 Δx (CSLH's default): the zeroth
    /// Σⱼ Δx W = 1.00180 and the first −Σⱼ Δx (xⱼ − xᵢ) ∂W/∂xⱼ = 1.02238 (by hand from the spline:
    /// (4/3)(Δx/h)² (0.9375 + 2 · 0.08333)), whatever Δx is. This is why the plain forms carry a
    /// resolution-independent error at a fixed h/Δx, which the renormalised ones (B = M⁻¹) remove.
    #[test]
    fn lattice_moments_at_cslh_1_2_do_not_depend_on_the_spacing() {
        for dx in [1e-3, 0.1, 7.0] {
            let h = 1.2 * dx;
            let (mut m0, mut m1) = (0.0, 0.0);
            for j in -3i32..=3 {
                let r = f64::from(j) * dx;
                m0 += dx * CubicSpline::w(r.abs(), h, 1);
                m1 -= dx * r * CubicSpline::dw_dr(r.abs(), h, 1) * r.signum();
            }
            assert!((m0 - 1.001_800).abs() < 1e-6, "zeroth moment {m0}");
            assert!((m1 - 1.022_377).abs() < 1e-6, "first moment {m1}");
        }
    }
}
