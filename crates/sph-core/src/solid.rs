//! Solid mechanics at one particle: the deviatoric stress rate, invariants, and the plastic return maps of
//! `*MAT_PLASTIC_KINEMATIC` (003) and `*MAT_JOHNSON_COOK` (015).
//!
//! Kinematics (Gray, Monaghan & Swift 2001; Libersky et al. 1993). With the SPH velocity gradient
//! Lᵢ = Σⱼ (mⱼ/ρⱼ) (vⱼ − vᵢ) ⊗ ∇̃ᵢWᵢⱼ (∇̃ the renormalised gradient for IFORM 1/3/6, the plain one otherwise),
//! the strain rate is D = ½ (L + Lᵀ) and the spin Ω = ½ (L − Lᵀ), (L)ₐᵦ = ∂vₐ/∂xᵦ. The deviatoric stress S
//! follows the Jaumann rate, which is objective:
//!
//! ```text
//! dS/dt = 2 G dev(D) + Ω S − S Ω          (= 2 G dev D + S Ωᵀ + Ω S, Ω skew)
//! ```
//!
//! so that a rigid rotation x ↦ R x turns S into R S Rᵀ. The total stress is σ = −p I + S, tension positive.
//!
//! Reduced dimensions: a 2-D model is in plane strain (D_zz = 0) and a 1-D model in uniaxial strain. S is
//! stored as a D×D tensor; the out-of-plane components of the 3-D deviator are implied by tr S₃ = 0:
//! S_zz = −(S_xx + S_yy) in 2-D, S_yy = S_zz = −S_xx/2 in 1-D. Invariants ([`j2`], [`von_mises`]) and the
//! output stress ([`stress3`]) include them, and scaling S scales them, so radial return works on S alone.
//!
//! Plasticity: J2 flow with radial return (Wilkins 1964; Simo & Hughes 1998, box 3.1). With the trial stress
//! ξ = S − α (α the back stress) and q = √(3/2 ξ:ξ), the plastic strain increment Δε̄ solves
//! q − (3G + (1−β) Eₚ) Δε̄ = σ_y(ε̄ + Δε̄), the stress returns along ξ: S ← S − 3G Δε̄ ξ/q, and the back stress
//! moves α ← α + (1−β) Eₚ Δε̄ ξ/q.

use crate::types::Tensor;

/// The 3-D deviator of a D×D strain-rate tensor: D − (tr D / 3) I (in-plane part; plane strain in 2-D).
#[inline]
pub fn deviator<const D: usize>(d: &Tensor<D>) -> Tensor<D> {
    d - Tensor::<D>::identity() * (d.trace() / 3.0)
}

/// The in-plane part of the 3-D deviator of a 2-D strain rate `d` with the out-of-plane normal component
/// `hoop` (D_θθ = v_r / r of an axisymmetric model): D − ((tr D + D_θθ) / 3) I. Its own out-of-plane part
/// is −tr of the result, as [`full_contraction`] and [`stress3`] take it.
#[inline]
pub fn deviator_with_hoop<const D: usize>(d: &Tensor<D>, hoop: f64) -> Tensor<D> {
    d - Tensor::<D>::identity() * ((d.trace() + hoop) / 3.0)
}

/// [`effective_strain_rate`] of a 2-D strain rate with the out-of-plane normal component `hoop`.
#[inline]
pub fn effective_strain_rate_with_hoop<const D: usize>(d: &Tensor<D>, hoop: f64) -> f64 {
    let dev = deviator_with_hoop(d, hoop);
    let out = dev.trace();
    (2.0 / 3.0 * (dev.component_mul(&dev).sum() + out * out)).sqrt()
}

/// S:S of the full 3-D deviator whose in-plane part is `s` (the implied out-of-plane components included).
#[inline]
pub fn full_contraction<const D: usize>(s: &Tensor<D>) -> f64 {
    let inner = s.component_mul(s).sum();
    match D {
        3 => inner,
        // S_zz = −tr S
        2 => inner + s.trace() * s.trace(),
        // S_yy = S_zz = −S_xx / 2
        _ => inner + 0.5 * s.trace() * s.trace(),
    }
}

/// The second invariant J₂ = ½ S:S of the 3-D deviator.
#[inline]
pub fn j2<const D: usize>(s: &Tensor<D>) -> f64 {
    0.5 * full_contraction(s)
}

/// The von Mises stress √(3 J₂).
#[inline]
pub fn von_mises<const D: usize>(s: &Tensor<D>) -> f64 {
    (3.0 * j2(s)).sqrt()
}

/// The effective strain rate √(2/3 dev D : dev D) of the 3-D deviator of `d`.
#[inline]
pub fn effective_strain_rate<const D: usize>(d: &Tensor<D>) -> f64 {
    let dev = deviator(d);
    // the out-of-plane strain rate is zero, so its deviator is −tr D / 3 in 2-D (twice in 1-D)
    let extra = match D {
        3 => 0.0,
        2 => (d.trace() / 3.0).powi(2),
        _ => 2.0 * (d.trace() / 3.0).powi(2),
    };
    (2.0 / 3.0 * (dev.component_mul(&dev).sum() + extra)).sqrt()
}

/// The Jaumann correction Ω S − S Ω of the stress rate.
#[inline]
pub fn jaumann<const D: usize>(s: &Tensor<D>, omega: &Tensor<D>) -> Tensor<D> {
    omega * s - s * omega
}

/// The full 3×3 Cauchy stress σ = −p I + S with the implied out-of-plane components.
pub fn stress3<const D: usize>(s: &Tensor<D>, p: f64) -> [[f64; 3]; 3] {
    let mut out = [[0.0; 3]; 3];
    for a in 0..D {
        for b in 0..D {
            out[a][b] = s[(a, b)];
        }
    }
    match D {
        2 => out[2][2] = -s.trace(),
        1 => {
            out[1][1] = -0.5 * s.trace();
            out[2][2] = -0.5 * s.trace();
        }
        _ => {}
    }
    for (a, row) in out.iter_mut().enumerate() {
        row[a] -= p;
    }
    out
}

/// The largest principal value of the 3-D stress −p I + S.
pub fn max_principal<const D: usize>(s: &Tensor<D>, p: f64) -> f64 {
    let m = stress3(s, p);
    let t = nalgebra::Matrix3::from_fn(|a, b| m[a][b]);
    t.symmetric_eigenvalues().max()
}

/// Gershgorin's bound on the eigenvalues of the symmetric n × n matrix `m(a, b)`: every one is at most the
/// largest σₐₐ + Σ_{b≠a} |σₐᵦ|.
fn gershgorin_max(n: usize, m: impl Fn(usize, usize) -> f64) -> f64 {
    (0..n)
        .map(|a| {
            m(a, a)
                + (0..n)
                    .filter(|&b| b != a)
                    .map(|b| m(a, b).abs())
                    .sum::<f64>()
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Whether the largest principal value of the 3-D stress −p I + S is at least `threshold`: the test of
/// [`max_principal`] without its eigen-decomposition wherever a bound decides it. The largest principal
/// value is at least every diagonal entry (its Rayleigh quotient on an axis) and at most the largest
/// σₐₐ + Σ_{b≠a} |σₐᵦ| (Gershgorin); only a threshold between the two needs the eigenvalues.
pub fn max_principal_reaches<const D: usize>(s: &Tensor<D>, p: f64, threshold: f64) -> bool {
    let m = stress3(s, p);
    let lower = (0..3).map(|a| m[a][a]).fold(f64::NEG_INFINITY, f64::max);
    let upper = gershgorin_max(3, |a, b| m[a][b]);
    if lower >= threshold {
        true
    } else if upper < threshold {
        false
    } else {
        max_principal(s, p) >= threshold
    }
}

/// Monaghan's (2000) artificial stress of one particle: in the principal frame of σ, Rₐ = −ε σₐ / ρ² for
/// tensile principal stresses σₐ > 0, zero otherwise; rotated back to the particle's axes. (The solver
/// passes σ = −p̄ I + S with the neighbourhood's averaged pressure p̄.)
pub fn artificial_stress<const D: usize>(sigma: &Tensor<D>, rho: f64, epsilon: f64) -> Tensor<D> {
    if epsilon == 0.0 {
        return Tensor::<D>::zeros();
    }
    // no eigen-decomposition where no principal stress can be tensile (a body under compression, or at
    // rest)
    if gershgorin_max(D, |a, b| sigma[(a, b)]) <= 0.0 {
        return Tensor::<D>::zeros();
    }
    // in a zero-padded 3×3 (nalgebra's eigen solver needs a fixed size); the padding adds zero
    // eigenvalues, which are not tensile
    let m = nalgebra::Matrix3::from_fn(|a, b| if a < D && b < D { sigma[(a, b)] } else { 0.0 });
    let eig = m.symmetric_eigen();
    let mut r3 = nalgebra::Matrix3::<f64>::zeros();
    for a in 0..3 {
        let s = eig.eigenvalues[a];
        if s > 0.0 {
            let q = eig.eigenvectors.column(a).into_owned();
            r3 += q * q.transpose() * (-epsilon * s / (rho * rho));
        }
    }
    Tensor::<D>::from_fn(|a, b| r3[(a, b)])
}

/// What a return map did at one particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Returned<const D: usize> {
    /// The deviatoric stress after the return.
    pub s: Tensor<D>,
    /// The back stress after the return.
    pub alpha: Tensor<D>,
    /// The plastic strain increment Δε̄ ≥ 0.
    pub d_eps_p: f64,
    /// The yield stress the state returned to (0 when elastic).
    pub yield_stress: f64,
}

/// `*MAT_PLASTIC_KINEMATIC` (003): bilinear hardening with tangent modulus ETAN, mixed by BETA (0 kinematic,
/// 1 isotropic), Cowper–Symonds rate scaling of the yield stress by 1 + (ε̇/SRC)^(1/SRP), failure strain FS.
#[derive(Debug, Clone, PartialEq)]
pub struct PlasticKinematic {
    /// Density RO.
    pub rho0: f64,
    /// Young's modulus E.
    pub e: f64,
    /// Poisson's ratio PR.
    pub pr: f64,
    /// Yield stress SIGY.
    pub sigy: f64,
    /// Tangent modulus ETAN (< E).
    pub etan: f64,
    /// Hardening parameter BETA.
    pub beta: f64,
    /// Cowper–Symonds C (0: no rate effect).
    pub src: f64,
    /// Cowper–Symonds P (0: no rate effect).
    pub srp: f64,
    /// Effective plastic strain at failure FS.
    pub fs: f64,
}

impl PlasticKinematic {
    /// The plastic hardening modulus Eₚ = E ETAN / (E − ETAN).
    pub fn hardening_modulus(&self) -> f64 {
        self.e * self.etan / (self.e - self.etan)
    }

    /// The Cowper–Symonds factor at effective strain rate `rate`.
    pub fn rate_factor(&self, rate: f64) -> f64 {
        if self.src > 0.0 && self.srp > 0.0 && rate > 0.0 {
            1.0 + (rate / self.src).powf(1.0 / self.srp)
        } else {
            1.0
        }
    }

    /// Radial return of the trial deviatoric stress `s` (shear modulus `g`).
    pub fn return_map<const D: usize>(
        &self,
        g: f64,
        s: Tensor<D>,
        alpha: Tensor<D>,
        eps_p: f64,
        rate: f64,
    ) -> Returned<D> {
        let ep = self.hardening_modulus();
        let f = self.rate_factor(rate);
        let xi = s - alpha;
        let q = von_mises(&xi);
        let sigma_y = f * (self.sigy + self.beta * ep * eps_p);
        if q <= sigma_y {
            return Returned {
                s,
                alpha,
                d_eps_p: 0.0,
                yield_stress: 0.0,
            };
        }
        let d = (q - sigma_y) / (3.0 * g + (1.0 - self.beta) * ep + f * self.beta * ep);
        let n = xi / q;
        Returned {
            s: s - n * (3.0 * g * d),
            alpha: alpha + n * ((1.0 - self.beta) * ep * d),
            d_eps_p: d,
            yield_stress: f * (self.sigy + self.beta * ep * (eps_p + d)),
        }
    }
}

/// `*MAT_JOHNSON_COOK` (015): σ_y = (A + B ε̄ⁿ)(1 + C ln ε̇*)(1 − T*ᵐ) with ε̇* = max(ε̇/EPSO, 1) and
/// T* = (T − TR)/(TM − TR); adiabatic heating ΔT = σ_y Δε̄ / (ρ CP); pressure from the part's EOS with the
/// cut-off PC and the spall model SPALL (1: p ≥ PC; 2, the default: the particle fails when the largest
/// principal stress exceeds −PC; 3: it fails when p < PC; failed particles carry no shear and no tension).
/// Damage (Johnson & Cook 1985): D = Σ Δε̄ / ε_f with the failure strain
/// ε_f = max([D1 + D2 exp(D3 σ*)] [1 + D4 ln ε̇*] [1 + D5 T*], EFMIN), σ* = σ_m / σ̄ the stress triaxiality
/// (mean stress −p over the von Mises stress, positive in tension, so that the published constants with
/// D3 < 0 lower the failure strain in tension), ε̇* and T* (from 0) as in the flow stress; the particle
/// fails when D reaches 1. All of D1–D5 zero: no damage.
#[derive(Debug, Clone, PartialEq)]
pub struct JohnsonCook {
    /// Density RO.
    pub rho0: f64,
    /// Shear modulus G.
    pub g: f64,
    /// A, B, N, C, M.
    pub a: f64,
    /// Hardening modulus B.
    pub b: f64,
    /// Hardening exponent N.
    pub n: f64,
    /// Strain-rate coefficient C.
    pub c: f64,
    /// Thermal softening exponent M.
    pub m: f64,
    /// Melt temperature TM.
    pub tm: f64,
    /// Room temperature TR.
    pub tr: f64,
    /// Reference strain rate EPSO.
    pub epso: f64,
    /// Specific heat CP.
    pub cp: f64,
    /// Pressure cut-off / spall stress PC (≤ 0).
    pub pc: f64,
    /// Spall type (1, 2 or 3).
    pub spall: u8,
    /// Damage constants D1–D5 (all zero: no damage).
    pub d: [f64; 5],
    /// The smallest failure strain EFMIN.
    pub efmin: f64,
    /// The equation of state.
    pub eos: crate::eos::Eos,
}

impl JohnsonCook {
    /// Whether damage accumulates (some of D1–D5 is not zero).
    pub fn has_damage(&self) -> bool {
        self.d.iter().any(|&d| d != 0.0)
    }

    /// The failure strain ε_f at stress triaxiality `triaxiality` (σ_m / σ̄), effective strain rate `rate`
    /// and temperature `t`.
    pub fn failure_strain(&self, triaxiality: f64, rate: f64, t: f64) -> f64 {
        let [d1, d2, d3, d4, d5] = self.d;
        let rate_star = (rate / self.epso).max(1.0);
        let t_star = ((t - self.tr) / (self.tm - self.tr)).max(0.0);
        let eps_f = (d1 + d2 * (d3 * triaxiality).exp())
            * (1.0 + d4 * rate_star.ln())
            * (1.0 + d5 * t_star);
        eps_f.max(self.efmin)
    }

    /// The flow stress at plastic strain `eps_p`, effective strain rate `rate` and temperature `t`.
    pub fn flow_stress(&self, eps_p: f64, rate: f64, t: f64) -> f64 {
        let hardening = self.a + self.b * eps_p.max(0.0).powf(self.n);
        let rate_star = (rate / self.epso).max(1.0);
        let rate_term = 1.0 + self.c * rate_star.ln();
        let t_star = (t - self.tr) / (self.tm - self.tr);
        let thermal = if t_star <= 0.0 {
            1.0
        } else if t_star >= 1.0 {
            0.0
        } else {
            1.0 - t_star.powf(self.m)
        };
        hardening * rate_term * thermal
    }

    /// Radial return: Δε̄ from q − 3G Δε̄ = σ_y(ε̄ + Δε̄) by a safeguarded secant (Illinois) iteration on the
    /// bracket [0, q/3G].
    pub fn return_map<const D: usize>(
        &self,
        s: Tensor<D>,
        eps_p: f64,
        rate: f64,
        t: f64,
    ) -> Returned<D> {
        let q = von_mises(&s);
        let sy0 = self.flow_stress(eps_p, rate, t);
        let none = Returned {
            s,
            alpha: Tensor::<D>::zeros(),
            d_eps_p: 0.0,
            yield_stress: 0.0,
        };
        if q <= sy0 {
            return none;
        }
        let g3 = 3.0 * self.g;
        let f = |d: f64| q - g3 * d - self.flow_stress(eps_p + d, rate, t);
        let (mut lo, mut hi) = (0.0, q / g3);
        let (mut flo, mut fhi) = (f(lo), f(hi));
        let mut d = lo;
        let mut side = 0i8;
        for _ in 0..60 {
            d = (lo * fhi - hi * flo) / (fhi - flo);
            if !(d > lo && d < hi) {
                d = 0.5 * (lo + hi);
            }
            let fd = f(d);
            if fd.abs() <= 1e-12 * q || (hi - lo) <= 1e-14 * hi {
                break;
            }
            if fd > 0.0 {
                lo = d;
                flo = fd;
                if side == 1 {
                    fhi *= 0.5;
                }
                side = 1;
            } else {
                hi = d;
                fhi = fd;
                if side == -1 {
                    flo *= 0.5;
                }
                side = -1;
            }
        }
        let sy = (q - g3 * d).max(0.0);
        Returned {
            s: s * (sy / q),
            alpha: Tensor::<D>::zeros(),
            d_eps_p: d,
            yield_stress: sy,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Matrix3};

    fn rot3(angle: f64) -> Matrix3<f64> {
        let (s, c) = angle.sin_cos();
        Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
    }

    fn rk4<const D: usize>(
        s: Tensor<D>,
        f: impl Fn(&Tensor<D>) -> Tensor<D>,
        dt: f64,
    ) -> Tensor<D> {
        let k1 = f(&s);
        let k2 = f(&(s + k1 * (0.5 * dt)));
        let k3 = f(&(s + k2 * (0.5 * dt)));
        let k4 = f(&(s + k3 * dt));
        s + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0)
    }

    /// Integrating the Jaumann rate alone under a rigid rotation keeps every invariant of S.
    #[test]
    fn jaumann_rotation_keeps_the_invariants() {
        let w = 3.0;
        let omega = Matrix3::new(0.0, -w, 0.0, w, 0.0, 0.0, 0.0, 0.0, 0.0);
        let s0 = Matrix3::new(2.0, 0.7, -0.3, 0.7, -1.5, 0.4, -0.3, 0.4, -0.5);
        let mut s = s0;
        let steps = 2_000;
        let dt = 1.0 / steps as f64;
        for _ in 0..steps {
            s = rk4(s, |x| jaumann(x, &omega), dt);
        }
        let exact = rot3(w) * s0 * rot3(w).transpose();
        assert!((s - exact).norm() < 1e-8, "{}", (s - exact).norm());
        assert!((von_mises(&s) - von_mises(&s0)).abs() < 1e-8);
        assert!(s.trace().abs() < 1e-12);
        // 2-D: the in-plane part rotates and the implied S_zz stays
        let s2 = Matrix2::new(1.0, 0.5, 0.5, 0.2);
        let om2 = Matrix2::new(0.0, -w, w, 0.0);
        let mut s = s2;
        for _ in 0..steps {
            s = rk4(s, |x| jaumann(x, &om2), dt);
        }
        assert!((von_mises(&s) - von_mises(&s2)).abs() < 1e-8);
        assert!((s.trace() - s2.trace()).abs() < 1e-12);
    }

    #[test]
    fn reduced_dimensions_imply_the_out_of_plane_deviator() {
        // a 3-D deviator diag(2, -1, -1) seen in 1-D and (with its xx, yy part) in 2-D
        let s3 = Matrix3::new(2.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0);
        let s1 = nalgebra::Matrix1::new(2.0);
        let s2 = Matrix2::new(2.0, 0.0, 0.0, -1.0);
        assert!((von_mises(&s1) - von_mises(&s3)).abs() < 1e-14);
        assert!((von_mises(&s2) - von_mises(&s3)).abs() < 1e-14);
        assert!((von_mises(&s3) - 3.0).abs() < 1e-14);
        let st = stress3(&s2, 1.0);
        assert_eq!(st[2][2], -1.0 - 1.0);
        assert!((max_principal(&s2, 1.0) - 1.0).abs() < 1e-12);
    }

    /// The bounded test answers as the eigenvalues do, for thresholds below, between and above its bounds,
    /// in 1-D, 2-D and 3-D.
    #[test]
    fn the_hoop_strain_rate_enters_the_deviator_as_the_third_normal_component() {
        // D = diag(a, b, c) in 3-D against its in-plane part with the hoop rate c
        let (a, b, c) = (0.3, -0.7, 0.25);
        let d2 = Matrix2::new(a, 0.1, 0.1, b);
        let d3 = Matrix3::new(a, 0.1, 0.0, 0.1, b, 0.0, 0.0, 0.0, c);
        let dev2 = deviator_with_hoop(&d2, c);
        let dev3 = deviator(&d3);
        for (i, j) in [(0, 0), (0, 1), (1, 1)] {
            assert!((dev2[(i, j)] - dev3[(i, j)]).abs() < 1e-15);
        }
        // the implied out-of-plane component is the 3-D deviator's
        assert!((-dev2.trace() - dev3[(2, 2)]).abs() < 1e-15);
        assert!(
            (effective_strain_rate_with_hoop(&d2, c) - effective_strain_rate(&d3)).abs() < 1e-15
        );
        // without a hoop rate it is plane strain
        assert_eq!(deviator_with_hoop(&d2, 0.0), deviator(&d2));
    }

    #[test]
    fn principal_threshold_matches_the_eigenvalues() {
        let mut seed = 12345u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        let mut decided_by_eigenvalues = 0;
        for _ in 0..2000 {
            let a = Matrix3::from_fn(|_, _| next());
            let s3 = deviator(&(a + a.transpose()));
            let p = 0.5 * next();
            let exact = max_principal(&s3, p);
            for threshold in [exact - 0.3, exact - 1e-9, exact + 1e-9, exact + 0.3, 0.0] {
                assert_eq!(
                    max_principal_reaches(&s3, p, threshold),
                    exact >= threshold,
                    "{s3} p {p} threshold {threshold}"
                );
            }
            let m = stress3(&s3, p);
            let lower = (0..3).map(|k| m[k][k]).fold(f64::NEG_INFINITY, f64::max);
            if lower < exact - 1e-9 {
                decided_by_eigenvalues += 1;
            }
            let s2 = Matrix2::new(s3[(0, 0)], s3[(0, 1)], s3[(0, 1)], s3[(1, 1)]);
            let e2 = max_principal(&s2, p);
            assert!(max_principal_reaches(&s2, p, e2 - 1e-9));
            assert!(!max_principal_reaches(&s2, p, e2 + 1e-9));
            let s1 = nalgebra::Matrix1::new(s3[(0, 0)]);
            let e1 = max_principal(&s1, p);
            assert!(!max_principal_reaches(&s1, p, e1 + 1e-9));
        }
        // (most random stresses are not diagonal: the test reaches the eigen-decomposition)
        assert!(decided_by_eigenvalues > 1000);
    }

    fn pk(beta: f64) -> PlasticKinematic {
        PlasticKinematic {
            rho0: 7850.0,
            e: 200e9,
            pr: 0.3,
            sigy: 250e6,
            etan: 2e9,
            beta,
            src: 0.0,
            srp: 0.0,
            fs: 1e20,
        }
    }

    /// The returned stress lies exactly on the (moved) yield surface, along the trial direction.
    /// Rₐ = −ε σₐ/ρ² on the tensile principal directions only: a compressed state (with shear) has none, and
    /// a state whose diagonal is compressive but whose shear makes one principal stress tensile has it.
    #[test]
    fn artificial_stress_acts_on_tensile_principal_stresses_only() {
        let (rho, eps) = (2.0, 0.3);
        let compressed = Matrix2::new(-3.0, 1.0, 1.0, -2.0);
        assert_eq!(artificial_stress(&compressed, rho, eps), Matrix2::zeros());
        assert_eq!(
            artificial_stress(&Matrix3::<f64>::zeros(), rho, eps),
            Matrix3::zeros()
        );
        // eigenvalues 1 (along (1, 1)/√2) and −3
        let sheared = Matrix2::new(-1.0, 2.0, 2.0, -1.0);
        let r = artificial_stress(&sheared, rho, eps);
        let want = Matrix2::new(0.5, 0.5, 0.5, 0.5) * (-eps * 1.0 / (rho * rho));
        assert!((r - want).norm() < 1e-14, "{r} vs {want}");
        // uniaxial tension in 3-D
        let tension = Matrix3::new(4.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, -1.0);
        let r = artificial_stress(&tension, rho, eps);
        assert!((r[(0, 0)] + eps * 4.0 / (rho * rho)).abs() < 1e-14);
        assert!(r[(1, 1)].abs() < 1e-14 && r[(2, 2)].abs() < 1e-14);
    }

    #[test]
    fn radial_return_lands_on_the_yield_surface() {
        let g = 200e9 / (2.0 * 1.3);
        let trial = Matrix3::new(600e6, 100e6, 0.0, 100e6, -200e6, 50e6, 0.0, 50e6, -400e6);
        for beta in [0.0, 0.4, 1.0] {
            let m = pk(beta);
            let alpha = Matrix3::new(10e6, 0.0, 0.0, 0.0, -5e6, 0.0, 0.0, 0.0, -5e6);
            let r = m.return_map(g, trial, alpha, 0.02, 0.0);
            let ep = m.hardening_modulus();
            let sy = m.sigy + beta * ep * (0.02 + r.d_eps_p);
            let q = von_mises(&(r.s - r.alpha));
            assert!((q - sy).abs() < 1e-6 * sy, "beta {beta}: {q} vs {sy}");
            assert!((r.yield_stress - sy).abs() < 1e-6 * sy);
            // the flow direction is the trial's
            let d0 = (trial - alpha) / von_mises(&(trial - alpha));
            let d1 = (r.s - r.alpha) / q;
            assert!((d0 - d1).norm() < 1e-12);
        }
        // elastic inside the surface
        let small = Matrix3::new(100e6, 0.0, 0.0, 0.0, -50e6, 0.0, 0.0, 0.0, -50e6);
        let r = pk(1.0).return_map(g, small, Matrix3::zeros(), 0.0, 0.0);
        assert_eq!(r.d_eps_p, 0.0);
        assert_eq!(r.s, small);
        // Johnson–Cook: on its flow stress at the new plastic strain
        let jc = copper([0.0; 5]);
        let r = jc.return_map(trial, 0.1, 1e4, 400.0);
        let sy = jc.flow_stress(0.1 + r.d_eps_p, 1e4, 400.0);
        assert!(
            (von_mises(&r.s) - sy).abs() < 1e-9 * sy,
            "{} vs {sy}",
            von_mises(&r.s)
        );
    }

    /// Johnson & Cook's (1983) OFHC copper with damage constants `d` (an ideal-gas EOS: unused here).
    fn copper(d: [f64; 5]) -> JohnsonCook {
        JohnsonCook {
            rho0: 8960.0,
            g: 46e9,
            a: 90e6,
            b: 292e6,
            n: 0.31,
            c: 0.025,
            m: 1.09,
            tm: 1356.0,
            tr: 294.0,
            epso: 1.0,
            cp: 383.0,
            pc: -1e20,
            spall: 1,
            d,
            efmin: 1e-6,
            eos: crate::eos::Eos::IdealGas(crate::eos::IdealGas { gamma: 1.4 }),
        }
    }

    /// ε_f = max([D1 + D2 exp(D3 σ*)] [1 + D4 ln ε̇*] [1 + D5 T*], EFMIN), with Johnson & Cook's (1985)
    /// OFHC copper constants: tension (σ* > 0) lowers it, compression raises it; rates below EPSO and
    /// temperatures below TR change nothing; EFMIN bounds it from below.
    #[test]
    fn failure_strain_follows_johnson_cook_1985() {
        let mut jc = copper([0.54, 4.89, -3.03, 0.014, 1.12]);
        assert!(jc.has_damage());
        let exact = |s: f64, rate: f64, t: f64| {
            (0.54 + 4.89 * (-3.03 * s).exp())
                * (1.0 + 0.014 * rate.max(1.0).ln())
                * (1.0 + 1.12 * ((t - 294.0) / (1356.0 - 294.0)).max(0.0))
        };
        for (s, rate, t) in [
            (1.0 / 3.0, 1.0, 294.0),
            (1.0 / 3.0, 1e4, 600.0),
            (-0.5, 1e3, 294.0),
            (0.0, 0.01, 200.0),
        ] {
            let e = jc.failure_strain(s, rate, t);
            assert!((e - exact(s, rate, t)).abs() < 1e-14 * e, "{e}");
        }
        // uniaxial tension at room temperature and the reference rate: 0.54 + 4.89 e^(−1.01) = 2.32
        assert!((jc.failure_strain(1.0 / 3.0, 1.0, 294.0) - 2.3210).abs() < 1e-3);
        assert!(jc.failure_strain(0.5, 1.0, 294.0) < jc.failure_strain(-0.5, 1.0, 294.0));
        jc.efmin = 5.0;
        assert_eq!(jc.failure_strain(1.0 / 3.0, 1.0, 294.0), 5.0);
        jc.d = [0.0; 5];
        assert!(!jc.has_damage());
    }

    /// Uniaxial strain in 1-D, driven at a constant rate: the axial stress follows the analytic
    /// elastic–plastic curve σ = −p + S with p = −K ε, S = (4/3) G ε up to yield and then S on the
    /// hardening surface (|S| = 2/3 σ_y in 1-D uniaxial strain, q = 3/2 |S|).
    #[test]
    fn uniaxial_strain_follows_the_bilinear_curve() {
        let m = pk(1.0);
        let g = m.e / (2.0 * (1.0 + m.pr));
        let ep = m.hardening_modulus();
        let rate = 1.0; // strain rate of the axial stretch
        let dt = 1e-6;
        let mut s = nalgebra::Matrix1::new(0.0);
        let alpha = nalgebra::Matrix1::new(0.0);
        let mut eps_p = 0.0;
        for k in 1..=20_000 {
            let d = nalgebra::Matrix1::new(rate);
            s += deviator(&d) * (2.0 * g * dt);
            let r = m.return_map(g, s, alpha, eps_p, 0.0);
            s = r.s;
            eps_p += r.d_eps_p;
            let eps = rate * dt * k as f64;
            // analytic: elastic S = 4/3 G ε until q = 3/2 S reaches σ_y; after that
            // 3/2 S = σ_y0 + Eₚ ε̄, dε̄ = (2/3 · 2G·(2/3) dε ... ) solved in closed form below
            let eps_y = m.sigy / (2.0 * g);
            let q_exact = if eps <= eps_y {
                2.0 * g * eps
            } else {
                // dq = 3G (2/3 dε) − 3G dε̄ and dq = Eₚ dε̄  ⇒  dq = 2G Eₚ/(3G + Eₚ) dε
                m.sigy + 2.0 * g * ep / (3.0 * g + ep) * (eps - eps_y)
            };
            let q = von_mises(&s);
            assert!(
                (q - q_exact).abs() < 1e-6 * m.sigy,
                "step {k}: q {q} vs {q_exact}"
            );
        }
        assert!(eps_p > 0.0);
    }
}
