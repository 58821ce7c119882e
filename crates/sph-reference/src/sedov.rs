//! The Sedov–Taylor point blast: the self-similar flow an energy E released at a point (ν = 3), along a
//! line (ν = 2, E per unit length) or in a plane (ν = 1, E per unit area) drives into a cold ideal gas of
//! density ρ₀. The shock stands at R(t) = ξ₀ (E t² / ρ₀)^(1/(ν+2)); behind it
//!
//! u = Ṙ f(λ), ρ = ρ₀ g(λ), p = ρ₀ Ṙ² h(λ), λ = r / R,
//!
//! where f, g, h solve the ordinary differential equations that mass, momentum and entropy give in λ (with
//! δ = 2/(ν+2) the exponent of R ∝ t^δ and w = f − λ):
//!
//! (δ−1)/δ f + w f′ + h′/g = 0,  w g′ + g (f′ + (ν−1) f/λ) = 0,  2(δ−1)/δ + w (h′/h − γ g′/g) = 0,
//!
//! from the strong-shock values f = 2/(γ+1), g = (γ+1)/(γ−1), h = 2/(γ+1) at λ = 1 inward. ξ₀ follows
//! from the energy integral E = σ_ν ρ₀ Ṙ² R^ν ∫₀¹ (g f²/2 + h/(γ−1)) λ^(ν−1) dλ (σ = 2, 2π, 4π), i.e.
//! ξ₀ = (σ_ν δ² I)^(−1/(ν+2)). The profiles are integrated with fourth-order Runge–Kutta in ln λ.

/// The self-similar solution for one γ and geometry, tabulated from the shock (λ = 1) inward.
#[derive(Debug, Clone)]
pub struct Sedov {
    /// 1 planar, 2 cylindrical, 3 spherical.
    pub nu: u32,
    /// The ratio of specific heats.
    pub gamma: f64,
    /// R = ξ₀ (E t² / ρ₀)^(1/(ν+2)).
    pub xi0: f64,
    /// λ, decreasing from 1, with f, g, h there.
    table: Vec<[f64; 4]>,
}

/// f′, g′, h′ (derivatives in λ) at λ for the state (f, g, h).
fn slopes(nu: f64, gamma: f64, lambda: f64, [f, g, h]: [f64; 3]) -> [f64; 3] {
    let delta = 2.0 / (nu + 2.0);
    let k = (delta - 1.0) / delta;
    let w = f - lambda;
    let c2 = gamma * h / g;
    // from the momentum equation with g′ and h′ taken from the other two
    let df = (-k * f + c2 / w * (nu - 1.0) * f / lambda + 2.0 * k * h / (g * w)) / (w - c2 / w);
    let dg = -g * (df + (nu - 1.0) * f / lambda) / w;
    let dh = h * (gamma * dg / g - 2.0 * k / w);
    [df, dg, dh]
}

impl Sedov {
    /// The solution for `gamma` > 1 in `nu` = 1, 2 or 3 dimensions.
    pub fn new(nu: u32, gamma: f64) -> Self {
        assert!((1..=3).contains(&nu) && gamma > 1.0);
        let n = f64::from(nu);
        let mut y = [
            2.0 / (gamma + 1.0),
            (gamma + 1.0) / (gamma - 1.0),
            2.0 / (gamma + 1.0),
        ];
        // in s = ln λ: dy/ds = λ dy/dλ, from s = 0 down to λ = 1e-8
        let steps = 40_000;
        let s_end = (1e-8f64).ln();
        let ds = s_end / f64::from(steps);
        let rhs = |s: f64, y: [f64; 3]| {
            let l = s.exp();
            slopes(n, gamma, l, y).map(|d| d * l)
        };
        let add =
            |y: [f64; 3], d: [f64; 3], c: f64| [y[0] + c * d[0], y[1] + c * d[1], y[2] + c * d[2]];
        let mut table = vec![[1.0, y[0], y[1], y[2]]];
        let mut s = 0.0;
        for _ in 0..steps {
            let k1 = rhs(s, y);
            let k2 = rhs(s + 0.5 * ds, add(y, k1, 0.5 * ds));
            let k3 = rhs(s + 0.5 * ds, add(y, k2, 0.5 * ds));
            let k4 = rhs(s + ds, add(y, k3, ds));
            for a in 0..3 {
                y[a] += ds / 6.0 * (k1[a] + 2.0 * k2[a] + 2.0 * k3[a] + k4[a]);
            }
            s += ds;
            if !y.iter().all(|v| v.is_finite()) {
                break;
            }
            table.push([s.exp(), y[0], y[1], y[2]]);
        }
        // the energy integral by the trapezoidal rule over the table (λ decreasing)
        let integrand = |r: &[f64; 4]| {
            (0.5 * r[2] * r[1] * r[1] + r[3] / (gamma - 1.0)) * r[0].powi(nu as i32 - 1)
        };
        let integral: f64 = table
            .windows(2)
            .map(|w| 0.5 * (integrand(&w[0]) + integrand(&w[1])) * (w[0][0] - w[1][0]))
            .sum();
        let sigma = match nu {
            1 => 2.0,
            2 => 2.0 * std::f64::consts::PI,
            _ => 4.0 * std::f64::consts::PI,
        };
        let delta = 2.0 / (n + 2.0);
        let xi0 = (sigma * delta * delta * integral).powf(-1.0 / (n + 2.0));
        Self {
            nu,
            gamma,
            xi0,
            table,
        }
    }

    /// The shock radius at time `t` of a blast of energy `e` in a gas of density `rho0`.
    pub fn radius(&self, e: f64, rho0: f64, t: f64) -> f64 {
        self.xi0 * (e * t * t / rho0).powf(1.0 / (f64::from(self.nu) + 2.0))
    }

    /// (f, g, h) at λ = r/R (the cold gas ahead of the shock: no velocity, g = 1, no pressure).
    pub fn profile(&self, lambda: f64) -> (f64, f64, f64) {
        if lambda > 1.0 {
            return (0.0, 1.0, 0.0);
        }
        // the table runs from λ = 1 down, evenly in ln λ
        let last = self.table.len() - 1;
        let ds = self.table[1][0].ln();
        let x = (lambda.max(self.table[last][0]).ln() / ds).clamp(0.0, last as f64);
        let k = (x.floor() as usize).min(last.saturating_sub(1));
        let a = x - k as f64;
        let (p, q) = (&self.table[k], &self.table[k + 1]);
        let mix = |i: usize| p[i] + a * (q[i] - p[i]);
        (mix(1), mix(2), mix(3))
    }

    /// The density at radius `r` and time `t` of a blast of energy `e` in a gas of density `rho0`.
    pub fn density(&self, e: f64, rho0: f64, t: f64, r: f64) -> f64 {
        rho0 * self.profile(r / self.radius(e, rho0, t)).1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_blast_constants_are_the_published_ones() {
        // Sedov (1959), Landau & Lifshitz §106, Kamm & Timmes (2007): spherical air ξ₀ = 1.033, a
        // monatomic gas 1.152; cylindrical air 1.004
        let cases = [(3, 1.4, 1.0328), (3, 5.0 / 3.0, 1.1517), (2, 1.4, 1.0040)];
        for (nu, gamma, xi0) in cases {
            let s = Sedov::new(nu, gamma);
            assert!(
                (s.xi0 / xi0 - 1.0).abs() < 2e-3,
                "ν = {nu}, γ = {gamma}: ξ₀ = {}, published {xi0}",
                s.xi0
            );
        }
    }

    #[test]
    fn the_profile_starts_at_the_shock_jump_and_empties_the_centre() {
        let s = Sedov::new(3, 1.4);
        let (f, g, h) = s.profile(1.0);
        assert!(
            (f - 2.0 / 2.4).abs() < 1e-12
                && (g - 6.0).abs() < 1e-12
                && (h - 2.0 / 2.4).abs() < 1e-12
        );
        // density falls toward the centre, where the gas is at rest
        let (f0, g0, _) = s.profile(0.05);
        assert!(g0 < 1e-3 && f0 < 0.05, "f = {f0}, g = {g0}");
        let densities: Vec<f64> = (1..=20).map(|k| s.profile(f64::from(k) / 20.0).1).collect();
        assert!(densities.windows(2).all(|w| w[1] > w[0]), "{densities:?}");
        // mass is conserved: the swept-up gas ∫ g λ² dλ · 4π equals the sphere's 4π/3
        let n = 20_000;
        let mass: f64 = (0..n)
            .map(|k| {
                let l = (f64::from(k) + 0.5) / f64::from(n);
                s.profile(l).1 * l * l / f64::from(n)
            })
            .sum();
        assert!(
            (mass * 3.0 - 1.0).abs() < 1e-3,
            "3 ∫ g λ² dλ = {}",
            3.0 * mass
        );
    }
}
