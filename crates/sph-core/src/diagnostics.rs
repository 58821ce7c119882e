//! Global diagnostics: energies, momentum, extremes. Sums run in particle order on one thread, so they are
//! bit-identical whatever the number of threads.

use crate::extrema::{larger, smaller};
use crate::particles::Particles;
use crate::types::Vector;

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
    /// Potential energy in the body forces, −Σ m g·x − ½ ω² Σ m |r⊥|² (0 without them).
    pub potential: f64,
    /// kinetic + internal + potential.
    pub total: f64,
    /// Σ m v (3 components, zero-padded below 3-D).
    pub momentum: [f64; 3],
    /// Σ m x, the mass times the centre of mass (zero-padded; not in `history.csv`). A body force that
    /// changes in time puts in −ġ·Σ m x per unit time.
    pub mass_moment: [f64; 3],
    /// Σ m |r⊥|² about the axis of the body rotation (0 without one; not in `history.csv`). A rotation
    /// that speeds up puts in ½ d(ω²)/dt · Σ m |r⊥|² per unit time.
    pub spin_moment: f64,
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
        rotation: Option<(&crate::model::BodyRotation, f64)>,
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
            mass_moment: [0.0; 3],
            spin_moment: 0.0,
            active: 0,
            rho_min: f64::INFINITY,
            rho_max: f64::NEG_INFINITY,
            p_min: f64::INFINITY,
            p_max: f64::NEG_INFINITY,
            v_max: 0.0,
        };
        // (cut to one length, so that one bounds check serves every array)
        let n = n_real;
        let (mass, x, v, e) = (&p.mass[..n], &p.x[..n], &p.v[..n], &p.e[..n]);
        let (rho, pressure, active) = (&p.rho[..n], &p.p[..n], &p.active[..n]);
        // the largest |v|², whose root is the largest |v| (the root is monotone and correctly rounded)
        let mut v2_max: f64 = 0.0;
        for i in 0..n {
            let m = mass[i];
            let v2 = v[i].norm_squared();
            d.kinetic += 0.5 * m * v2;
            d.internal += m * e[i];
            d.potential -= m * gravity.dot(&x[i]);
            for a in 0..D {
                d.momentum[a] += m * v[i][a];
                d.mass_moment[a] += m * x[i][a];
            }
            if active[i] {
                d.active += 1;
                d.rho_min = smaller(d.rho_min, rho[i]);
                d.rho_max = larger(d.rho_max, rho[i]);
                d.p_min = smaller(d.p_min, pressure[i]);
                d.p_max = larger(d.p_max, pressure[i]);
                v2_max = larger(v2_max, v2);
            }
        }
        d.v_max = v2_max.sqrt();
        if let Some((r, omega2)) = rotation {
            d.spin_moment = (0..n).map(|i| mass[i] * r.arm(&x[i]).norm_squared()).sum();
            d.potential -= 0.5 * omega2 * d.spin_moment;
        }
        d.total = d.kinetic + d.internal + d.potential;
        d
    }
}
