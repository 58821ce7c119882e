//! Probes: the particles' fields at a point, interpolated with the kernel and Shepard-normalised,
//!
//! ```text
//! f(x) = Σⱼ fⱼ Vⱼ W(|x − xⱼ|, hⱼ) / Σⱼ Vⱼ W(|x − xⱼ|, hⱼ),   Vⱼ = mⱼ / ρⱼ,
//! ```
//!
//! over the active particles and the ghosts of the planes (each ghost with its real particle's current
//! values, vectors and tensors reflected), so that a probe beside a wall or symmetry plane sees the field
//! the plane mirrors. The denominator alone, Σⱼ Vⱼ W, is the body's volume fraction at x (1 inside, ½ at a
//! free surface, 0 away from it): a free-surface gauge is the last point of a line where it is at least ½
//! (DualSPHysics' gauges in spirit). A point no particle reaches has no value. A point probe looks at
//! every particle once (a distance test: a few probes cost less than a pair pass), a gauge only at the
//! particles within reach of its line.

use super::Simulation;
use crate::kernel::Kernel;
use crate::types::{Tensor, Vector};

/// The fields at a probe's point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ProbeSample<const D: usize> {
    /// Density.
    pub density: f64,
    /// Pressure.
    pub pressure: f64,
    /// Velocity.
    pub velocity: Vector<D>,
    /// Specific internal energy.
    pub internal_energy: f64,
    /// Deviatoric stress.
    pub deviatoric_stress: Tensor<D>,
    /// Effective plastic strain.
    pub plastic_strain: f64,
    /// Temperature.
    pub temperature: f64,
}

/// The particles and ghosts a probe looks at: the active real particles and the ghosts of active ones.
pub struct Probes<'a, const D: usize, K: Kernel> {
    sim: &'a Simulation<D, K>,
    members: Vec<usize>,
}

impl<const D: usize, K: Kernel> Simulation<D, K> {
    /// The current particles and ghosts, for probing.
    pub fn probes(&self) -> Probes<'_, D, K> {
        let n = self.n_real;
        let p = &self.model.particles;
        let total = n + self.ghosts.of.len();
        let members: Vec<usize> = (0..total.min(p.len()))
            .filter(|&j| p.active[if j < n { j } else { self.ghosts.of[j - n] }])
            .collect();
        Probes { sim: self, members }
    }
}

impl<const D: usize, K: Kernel> Probes<'_, D, K> {
    /// These probes with only the members within reach of the segment from `a` to `b`.
    fn near_segment(&self, a: &Vector<D>, b: &Vector<D>) -> Self {
        let p = &self.sim.model.particles;
        let ab = b - a;
        let len2 = ab.norm_squared().max(f64::MIN_POSITIVE);
        let members = self
            .members
            .iter()
            .copied()
            .filter(|&j| {
                let s = ((p.x[j] - a).dot(&ab) / len2).clamp(0.0, 1.0);
                (p.x[j] - (a + ab * s)).norm() < K::SUPPORT * p.h[j]
            })
            .collect();
        Self {
            sim: self.sim,
            members,
        }
    }

    /// Calls `visit(j, k, Vⱼ Wⱼ)` for every particle or ghost j whose support holds `x`, with k the real
    /// particle whose current values it carries.
    fn each_near(&self, x: &Vector<D>, mut visit: impl FnMut(usize, usize, f64)) {
        let (n, p) = (self.sim.n_real, &self.sim.model.particles);
        for &j in &self.members {
            let r2 = (x - p.x[j]).norm_squared();
            let reach = K::SUPPORT * p.h[j];
            if r2 < reach * reach {
                let w = K::w(r2.sqrt(), p.h[j], D);
                let k = if j < n { j } else { self.sim.ghosts.of[j - n] };
                if w > 0.0 {
                    visit(j, k, p.mass[k] / p.rho[k] * w);
                }
            }
        }
    }

    /// The body's volume fraction at `x`: Σⱼ Vⱼ W(|x − xⱼ|, hⱼ).
    pub fn volume_fraction(&self, x: &Vector<D>) -> f64 {
        let mut sum = 0.0;
        self.each_near(x, |_, _, vw| sum += vw);
        sum
    }

    /// The fields at `x`, Shepard-normalised; none where no particle's support reaches.
    pub fn sample(&self, x: &Vector<D>) -> Option<ProbeSample<D>> {
        let sim = self.sim;
        let (n, p) = (sim.n_real, &sim.model.particles);
        let mut weight = 0.0;
        let mut s = ProbeSample {
            density: 0.0,
            pressure: 0.0,
            velocity: Vector::<D>::zeros(),
            internal_energy: 0.0,
            deviatoric_stress: Tensor::<D>::zeros(),
            plastic_strain: 0.0,
            temperature: 0.0,
        };
        self.each_near(x, |j, k, vw| {
            // a ghost carries its real particle's current values, reflected
            let (v, dev) = (p.v[k], p.deviatoric_stress(k));
            let (v, dev) = if j >= n {
                let g = j - n;
                let (r, sign) = (sim.ghosts.reflection[g], sim.ghosts.sign[g]);
                let v = sim.ghosts.velocity_map[g] * v + sim.ghosts.velocity_offset[g];
                (v, r * dev * r.transpose() * sign)
            } else {
                (v, dev)
            };
            weight += vw;
            s.density += vw * p.rho[k];
            s.pressure += vw * p.p[k];
            s.velocity += v * vw;
            s.internal_energy += vw * p.e[k];
            s.deviatoric_stress += dev * vw;
            s.plastic_strain += vw * p.eps_p[k];
            s.temperature += vw * p.temperature[k];
        });
        if weight <= 0.0 {
            return None;
        }
        let inv = 1.0 / weight;
        s.density *= inv;
        s.pressure *= inv;
        s.velocity *= inv;
        s.internal_energy *= inv;
        s.deviatoric_stress *= inv;
        s.plastic_strain *= inv;
        s.temperature *= inv;
        Some(s)
    }

    /// The free surface along the line from `from` to `to`: the distance from `from` of the last point
    /// where the volume fraction is at least ½, found on steps of a quarter of the smallest smoothing
    /// length and refined linearly between the two samples around it; none if the line is dry throughout.
    pub fn surface_along(&self, from: &Vector<D>, to: &Vector<D>) -> Option<f64> {
        let p = &self.sim.model.particles;
        let near = self.near_segment(from, to);
        let length = (to - from).norm();
        let h_min = near
            .members
            .iter()
            .map(|&j| p.h[j])
            .fold(f64::INFINITY, f64::min);
        if !(length > 0.0 && h_min.is_finite()) {
            return None;
        }
        let steps = ((length / (0.25 * h_min)).ceil() as usize).clamp(1, 1_000_000);
        let at = |k: usize| from + (to - from) * (k as f64 / steps as f64);
        let mut last: Option<(usize, f64)> = None;
        let mut previous = near.volume_fraction(&at(0));
        if previous >= 0.5 {
            last = Some((0, previous));
        }
        let mut after = None;
        for k in 1..=steps {
            let f = near.volume_fraction(&at(k));
            if f >= 0.5 {
                last = Some((k, f));
                after = None;
            } else if previous >= 0.5 {
                after = Some(f);
            }
            previous = f;
        }
        let (k, f) = last?;
        let ds = length / steps as f64;
        Some(match after {
            // between the wet sample k and the dry one after it, where the fraction crosses ½
            Some(g) if f > g => (k as f64 + (f - 0.5) / (f - g)) * ds,
            _ => k as f64 * ds,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{colliding_blocks_model, Fill};
    use super::*;
    use crate::formulation::Iform;

    /// A probe inside a block reads its particles' values back (one value everywhere: exactly), a probe
    /// far away reads nothing, and the surface of a block standing on a plane is found at its top.
    #[test]
    fn probes_read_the_particles_back() {
        let mut model = colliding_blocks_model::<2>(Iform::Standard, 0.0, Fill::Gas);
        let p = &mut model.particles;
        for i in 0..p.len() {
            p.rho[i] = 1.5;
            p.v[i] = Vector::<2>::new(0.25, 0.0);
            p.e[i] = 2.0;
        }
        let sim = Simulation::<2>::new(model).expect("valid model");
        let probes = sim.probes();
        // beside the wall at y = 0 (its ghosts mirror the particles)
        let s = probes.sample(&Vector::<2>::new(0.2, 0.01)).expect("inside");
        assert!((s.density - 1.5).abs() < 1e-12, "{}", s.density);
        assert!((s.velocity - Vector::<2>::new(0.25, 0.0)).norm() < 1e-12);
        assert!((s.pressure - sim.particles().p[0]).abs() < 1e-12 * s.pressure.abs());
        assert!(probes.sample(&Vector::<2>::new(5.0, 5.0)).is_none());
        // the blocks are 8 rows of 0.05: their top at 0.4, the fraction ½ within a spacing of it
        let top = probes
            .surface_along(&Vector::<2>::new(0.2, 0.0), &Vector::<2>::new(0.2, 1.0))
            .expect("wet");
        assert!((top - 0.4).abs() < 0.05, "surface at {top}");
        assert!(probes
            .surface_along(&Vector::<2>::new(3.0, 0.0), &Vector::<2>::new(3.0, 1.0))
            .is_none());
    }
}
