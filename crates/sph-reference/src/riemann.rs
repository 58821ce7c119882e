//! Exact solution of the Riemann problem for the ideal-gas Euler equations (Toro, *Riemann Solvers and
//! Numerical Methods for Fluid Dynamics*, 3rd ed., ch. 4): Newton iteration for the star pressure with the
//! shock/rarefaction functions f_K(p), then sampling of the self-similar solution at ξ = (x − x0)/t.

/// A primitive state.
#[derive(Debug, Clone, Copy)]
pub struct State {
    pub rho: f64,
    pub u: f64,
    pub p: f64,
}

/// The exact solution of one Riemann problem.
#[derive(Debug, Clone, Copy)]
pub struct Riemann {
    pub left: State,
    pub right: State,
    pub gamma: f64,
    pub p_star: f64,
    pub u_star: f64,
}

fn sound(s: &State, g: f64) -> f64 {
    (g * s.p / s.rho).sqrt()
}

/// f_K and its derivative (Toro eq. 4.6, 4.7, 4.37).
fn f_k(p: f64, s: &State, g: f64) -> (f64, f64) {
    let c = sound(s, g);
    if p > s.p {
        let a = 2.0 / ((g + 1.0) * s.rho);
        let b = (g - 1.0) / (g + 1.0) * s.p;
        let q = (a / (p + b)).sqrt();
        ((p - s.p) * q, q * (1.0 - 0.5 * (p - s.p) / (b + p)))
    } else {
        let e = (g - 1.0) / (2.0 * g);
        let f = 2.0 * c / (g - 1.0) * ((p / s.p).powf(e) - 1.0);
        let df = (p / s.p).powf(-(g + 1.0) / (2.0 * g)) / (s.rho * c);
        (f, df)
    }
}

impl Riemann {
    /// Solves the problem.
    pub fn new(left: State, right: State, gamma: f64) -> Self {
        let du = right.u - left.u;
        let mut p = 0.5 * (left.p + right.p);
        for _ in 0..100 {
            let (fl, dl) = f_k(p, &left, gamma);
            let (fr, dr) = f_k(p, &right, gamma);
            let next = (p - (fl + fr + du) / (dl + dr)).max(1e-12);
            let done = (next - p).abs() < 1e-14 * p;
            p = next;
            if done {
                break;
            }
        }
        let (fl, _) = f_k(p, &left, gamma);
        let (fr, _) = f_k(p, &right, gamma);
        let u = 0.5 * (left.u + right.u) + 0.5 * (fr - fl);
        Self {
            left,
            right,
            gamma,
            p_star: p,
            u_star: u,
        }
    }

    /// Star-region densities (left, right of the contact).
    pub fn rho_star(&self) -> (f64, f64) {
        let g = self.gamma;
        let side = |s: &State| {
            if self.p_star > s.p {
                let r = self.p_star / s.p;
                let k = (g - 1.0) / (g + 1.0);
                s.rho * (r + k) / (k * r + 1.0)
            } else {
                s.rho * (self.p_star / s.p).powf(1.0 / g)
            }
        };
        (side(&self.left), side(&self.right))
    }

    /// Right-moving shock speed (if the right wave is a shock).
    pub fn right_shock_speed(&self) -> f64 {
        let g = self.gamma;
        let c = sound(&self.right, g);
        self.right.u
            + c * ((g + 1.0) / (2.0 * g) * self.p_star / self.right.p + (g - 1.0) / (2.0 * g))
                .sqrt()
    }

    /// The state at ξ = (x − x0)/t.
    pub fn sample(&self, xi: f64) -> State {
        let g = self.gamma;
        let (rl, rr) = self.rho_star();
        if xi <= self.u_star {
            let s = &self.left;
            let c = sound(s, g);
            if self.p_star > s.p {
                let sh = s.u
                    - c * ((g + 1.0) / (2.0 * g) * self.p_star / s.p + (g - 1.0) / (2.0 * g))
                        .sqrt();
                if xi < sh {
                    *s
                } else {
                    State {
                        rho: rl,
                        u: self.u_star,
                        p: self.p_star,
                    }
                }
            } else {
                let head = s.u - c;
                let c_star = c * (self.p_star / s.p).powf((g - 1.0) / (2.0 * g));
                let tail = self.u_star - c_star;
                if xi < head {
                    *s
                } else if xi > tail {
                    State {
                        rho: rl,
                        u: self.u_star,
                        p: self.p_star,
                    }
                } else {
                    let k = 2.0 / (g + 1.0) + (g - 1.0) / ((g + 1.0) * c) * (s.u - xi);
                    State {
                        rho: s.rho * k.powf(2.0 / (g - 1.0)),
                        u: 2.0 / (g + 1.0) * (c + (g - 1.0) / 2.0 * s.u + xi),
                        p: s.p * k.powf(2.0 * g / (g - 1.0)),
                    }
                }
            }
        } else {
            let s = &self.right;
            let c = sound(s, g);
            if self.p_star > s.p {
                let sh = self.right_shock_speed();
                if xi > sh {
                    *s
                } else {
                    State {
                        rho: rr,
                        u: self.u_star,
                        p: self.p_star,
                    }
                }
            } else {
                let head = s.u + c;
                let c_star = c * (self.p_star / s.p).powf((g - 1.0) / (2.0 * g));
                let tail = self.u_star + c_star;
                if xi > head {
                    *s
                } else if xi < tail {
                    State {
                        rho: rr,
                        u: self.u_star,
                        p: self.p_star,
                    }
                } else {
                    let k = 2.0 / (g + 1.0) - (g - 1.0) / ((g + 1.0) * c) * (s.u - xi);
                    State {
                        rho: s.rho * k.powf(2.0 / (g - 1.0)),
                        u: 2.0 / (g + 1.0) * (-c + (g - 1.0) / 2.0 * s.u + xi),
                        p: s.p * k.powf(2.0 * g / (g - 1.0)),
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn toro_s_five_problems_have_his_star_states() {
        // Toro, Table 4.2: p* and u* of the tests of Table 4.1 (γ = 1.4)
        let s = |rho, u, p| State { rho, u, p };
        let cases = [
            (s(1.0, 0.0, 1.0), s(0.125, 0.0, 0.1), 0.30313, 0.92745),
            (s(1.0, -2.0, 0.4), s(1.0, 2.0, 0.4), 0.00189, 0.0),
            (s(1.0, 0.0, 1000.0), s(1.0, 0.0, 0.01), 460.894, 19.5975),
            (s(1.0, 0.0, 0.01), s(1.0, 0.0, 100.0), 46.0950, -6.19633),
            (
                s(5.99924, 19.5975, 460.894),
                s(5.99242, -6.19633, 46.0950),
                1691.64,
                8.68975,
            ),
        ];
        for (k, (l, r, p, u)) in cases.into_iter().enumerate() {
            let x = Riemann::new(l, r, 1.4);
            // (to the digits Toro prints)
            assert!(
                (x.p_star - p).abs() < 5e-4 * p + 1e-5,
                "test {}: p* {}",
                k + 1,
                x.p_star
            );
            assert!(
                (x.u_star - u).abs() < 1e-4 * u.abs().max(1.0),
                "test {}: u* {}",
                k + 1,
                x.u_star
            );
        }
    }
}
