//! Global diagnostics: energies, momentum, extremes. Sums run in particle order on one thread, so they are
//! bit-identical whatever the number of threads.

use crate::particles::Particles;
use crate::Vector;

/// Global quantities of the real particles at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Diagnostics {
    /// Time.
    pub time: f64,
    /// Step number.
    pub step: u64,
    /// Time step that will be (or was last) taken.
    pub dt: f64,
    /// Σ ½ m |v|².
    pub kinetic: f64,
    /// Σ m e.
    pub internal: f64,
    /// Potential energy in the body force, −Σ m g·x (0 without gravity).
    pub potential: f64,
    /// kinetic + internal + potential.
    pub total: f64,
    /// Σ m v (3 components, zero-padded below 3-D).
    pub momentum: [f64; 3],
    /// Active particles.
    pub active: usize,
    /// Smallest and largest density.
    pub rho_min: f64,
    /// See `rho_min`.
    pub rho_max: f64,
    /// Smallest and largest pressure.
    pub p_min: f64,
    /// See `p_min`.
    pub p_max: f64,
    /// Largest speed.
    pub v_max: f64,
}

impl Diagnostics {
    /// Computes the diagnostics of the first `n_real` particles.
    pub fn compute<const D: usize>(
        p: &Particles<D>,
        n_real: usize,
        gravity: &Vector<D>,
        time: f64,
        step: u64,
        dt: f64,
    ) -> Self {
        let mut d = Diagnostics {
            time,
            step,
            dt,
            kinetic: 0.0,
            internal: 0.0,
            potential: 0.0,
            total: 0.0,
            momentum: [0.0; 3],
            active: 0,
            rho_min: f64::INFINITY,
            rho_max: f64::NEG_INFINITY,
            p_min: f64::INFINITY,
            p_max: f64::NEG_INFINITY,
            v_max: 0.0,
        };
        for i in 0..n_real {
            let m = p.mass[i];
            let v2 = p.v[i].norm_squared();
            d.kinetic += 0.5 * m * v2;
            d.internal += m * p.e[i];
            d.potential -= m * gravity.dot(&p.x[i]);
            for a in 0..D {
                d.momentum[a] += m * p.v[i][a];
            }
            if p.active[i] {
                d.active += 1;
                d.rho_min = d.rho_min.min(p.rho[i]);
                d.rho_max = d.rho_max.max(p.rho[i]);
                d.p_min = d.p_min.min(p.p[i]);
                d.p_max = d.p_max.max(p.p[i]);
                d.v_max = d.v_max.max(v2.sqrt());
            }
        }
        d.total = d.kinetic + d.internal + d.potential;
        d
    }
}
