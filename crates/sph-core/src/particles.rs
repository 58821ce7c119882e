//! The particle state: a struct of arrays, one `Vec` per field, indexed by particle.
//!
//! Real particles occupy `0..n_real`; symmetry-plane ghosts are appended after them while the solver runs
//! (see [`crate::symmetry_plane`]) and are never integrated. Every particle keeps a stable `id` for output
//! while the arrays may be reordered for memory locality.

use crate::error::{CoreError, Result};
use crate::packed::SymTensors;
use crate::permutation::Cycles;
use crate::types::{Tensor, Vector};

/// The names of the per-particle output fields, in output order (the project's point-data contract).
pub const FIELD_NAMES: &[&str] = &[
    "id",
    "part",
    "mass",
    "density",
    "pressure",
    "velocity",
    "smoothing_length",
    "internal_energy",
    "stress",
    "plastic_strain",
    "temperature",
    "damage",
    "neighbours",
    "active",
];

/// Particle fields. All vectors have the same length, except the two stress tensors, which are either empty
/// (zero for every particle: the model carries none) or of that length.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Particles<const D: usize> {
    /// Stable particle (node) id.
    pub id: Vec<u64>,
    /// Index of the particle's part in [`crate::Model::parts`].
    pub part: Vec<usize>,
    /// Position.
    pub x: Vec<Vector<D>>,
    /// Velocity.
    pub v: Vec<Vector<D>>,
    /// Mass.
    pub mass: Vec<f64>,
    /// Density.
    pub rho: Vec<f64>,
    /// Specific internal energy (per unit mass).
    pub e: Vec<f64>,
    /// Smoothing length h (support radius 2h).
    pub h: Vec<f64>,
    /// Initial smoothing length h0 (HMIN and HMAX are relative to it).
    pub h0: Vec<f64>,
    /// Pressure (compression positive), from the equation of state.
    pub p: Vec<f64>,
    /// Sound speed.
    pub c: Vec<f64>,
    /// Deviatoric stress S (σ = −p I + S, tension positive), symmetric, packed. Empty (zero) until a
    /// simulation sizes it, and empty for models of inviscid fluids only; read it with
    /// [`Self::deviatoric_stress`].
    pub s: SymTensors<D>,
    /// Back stress α of kinematic hardening (deviatoric, packed). Empty (zero) unless a material of the model
    /// hardens kinematically; read it with [`Self::back_stress`].
    pub alpha: SymTensors<D>,
    /// Effective plastic strain.
    pub eps_p: Vec<f64>,
    /// Temperature (Johnson–Cook's adiabatic heating; the room temperature TR otherwise).
    pub temperature: Vec<f64>,
    /// Johnson–Cook damage D = Σ Δε̄ / ε_f (0 for other materials; the particle fails at 1).
    pub damage: Vec<f64>,
    /// Whether the material has failed (failure strain FS or spall): no deviatoric stress, no tension.
    pub failed: Vec<bool>,
    /// Translational constraints: bit a (1 = x, 2 = y, 4 = z) keeps that velocity component at zero.
    pub constraint: Vec<u8>,
    /// Whether the particle takes part in the computation (MAXVEL deactivates it).
    pub active: Vec<bool>,
    /// Number of neighbours found in the last step.
    pub neighbours: Vec<u32>,
}

impl<const D: usize> Particles<D> {
    /// An empty particle set.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Whether there are no particles.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Heap bytes the fields use.
    pub fn heap_bytes(&self) -> usize {
        use crate::memory::used;
        used(&self.id)
            + used(&self.part)
            + used(&self.x)
            + used(&self.v)
            + used(&self.mass)
            + used(&self.rho)
            + used(&self.e)
            + used(&self.h)
            + used(&self.h0)
            + used(&self.p)
            + used(&self.c)
            + self.s.bytes()
            + self.alpha.bytes()
            + used(&self.eps_p)
            + used(&self.temperature)
            + used(&self.damage)
            + used(&self.failed)
            + used(&self.constraint)
            + used(&self.active)
            + used(&self.neighbours)
    }

    /// The deviatoric stress of particle `i` (zero when the particles carry none).
    #[inline]
    pub fn deviatoric_stress(&self, i: usize) -> Tensor<D> {
        self.s.get_or_zero(i)
    }

    /// The back stress of particle `i` (zero when the particles carry none).
    #[inline]
    pub fn back_stress(&self, i: usize) -> Tensor<D> {
        self.alpha.get_or_zero(i)
    }

    /// Appends one particle at rest with zero energy and no stress; `h` is also its initial smoothing
    /// length. (The stress tensors stay as they are: a simulation sizes them for its model.)
    pub fn push(&mut self, id: u64, part: usize, x: Vector<D>, mass: f64, rho: f64, h: f64) {
        self.id.push(id);
        self.part.push(part);
        self.x.push(x);
        self.v.push(Vector::<D>::zeros());
        self.mass.push(mass);
        self.rho.push(rho);
        self.e.push(0.0);
        self.h.push(h);
        self.h0.push(h);
        self.p.push(0.0);
        self.c.push(0.0);
        self.s.push_if_carried(&Tensor::<D>::zeros());
        self.alpha.push_if_carried(&Tensor::<D>::zeros());
        self.eps_p.push(0.0);
        self.temperature.push(0.0);
        self.damage.push(0.0);
        self.failed.push(false);
        self.constraint.push(0);
        self.active.push(true);
        self.neighbours.push(0);
    }

    /// Appends a copy of particle `k` with a new position, velocity and deviatoric stress (a mirror ghost).
    pub fn push_image(&mut self, k: usize, x: Vector<D>, v: Vector<D>, s: Tensor<D>) {
        self.id.push(self.id[k]);
        self.part.push(self.part[k]);
        self.x.push(x);
        self.v.push(v);
        self.mass.push(self.mass[k]);
        self.rho.push(self.rho[k]);
        self.e.push(self.e[k]);
        self.h.push(self.h[k]);
        self.h0.push(self.h0[k]);
        self.p.push(self.p[k]);
        self.c.push(self.c[k]);
        self.s.push_if_carried(&s);
        self.alpha.push_if_carried(&Tensor::<D>::zeros());
        self.eps_p.push(self.eps_p[k]);
        self.temperature.push(self.temperature[k]);
        self.damage.push(self.damage[k]);
        self.failed.push(self.failed[k]);
        self.constraint.push(0);
        self.active.push(self.active[k]);
        self.neighbours.push(0);
    }

    /// Overwrites particle `g` (an image made by [`Self::push_image`]) with the image of particle `k` at
    /// `x`, `v`, `s`: the same fields as `push_image` copies, so a refreshed ghost equals a new one.
    pub fn set_image(&mut self, g: usize, k: usize, x: Vector<D>, v: Vector<D>, s: Tensor<D>) {
        self.x[g] = x;
        self.v[g] = v;
        self.mass[g] = self.mass[k];
        self.rho[g] = self.rho[k];
        self.e[g] = self.e[k];
        self.h[g] = self.h[k];
        self.h0[g] = self.h0[k];
        self.p[g] = self.p[k];
        self.c[g] = self.c[k];
        self.s.set_if_carried(g, &s);
        self.alpha.set_if_carried(g, &Tensor::<D>::zeros());
        self.eps_p[g] = self.eps_p[k];
        self.temperature[g] = self.temperature[k];
        self.damage[g] = self.damage[k];
        self.failed[g] = self.failed[k];
        self.constraint[g] = 0;
        self.active[g] = self.active[k];
        self.neighbours[g] = 0;
    }

    /// Truncates every field to `n` particles.
    pub fn truncate(&mut self, n: usize) {
        self.id.truncate(n);
        self.part.truncate(n);
        self.x.truncate(n);
        self.v.truncate(n);
        self.mass.truncate(n);
        self.rho.truncate(n);
        self.e.truncate(n);
        self.h.truncate(n);
        self.h0.truncate(n);
        self.p.truncate(n);
        self.c.truncate(n);
        self.s.truncate(n);
        self.alpha.truncate(n);
        self.eps_p.truncate(n);
        self.temperature.truncate(n);
        self.damage.truncate(n);
        self.failed.truncate(n);
        self.constraint.truncate(n);
        self.active.truncate(n);
        self.neighbours.truncate(n);
    }

    /// Reorders every field so that new index `k` holds old particle `order[k]` (a permutation of
    /// `0..len`).
    pub fn permute(&mut self, order: &[usize]) {
        let mut cycles = Cycles::default();
        cycles.plan(&mut order.iter().map(|&k| k as u32).collect::<Vec<_>>());
        self.permute_along(&cycles);
    }

    /// [`Particles::permute`] in place, field by field along the listed cycles of a permutation: no
    /// allocation, and no second copy of the particles.
    pub(crate) fn permute_along(&mut self, cycles: &Cycles) {
        cycles.apply(&mut self.id);
        cycles.apply(&mut self.part);
        cycles.apply(&mut self.x);
        cycles.apply(&mut self.v);
        cycles.apply(&mut self.mass);
        cycles.apply(&mut self.rho);
        cycles.apply(&mut self.e);
        cycles.apply(&mut self.h);
        cycles.apply(&mut self.h0);
        cycles.apply(&mut self.p);
        cycles.apply(&mut self.c);
        self.s.permute_along(cycles);
        self.alpha.permute_along(cycles);
        cycles.apply(&mut self.eps_p);
        cycles.apply(&mut self.temperature);
        cycles.apply(&mut self.damage);
        cycles.apply(&mut self.failed);
        cycles.apply(&mut self.constraint);
        cycles.apply(&mut self.active);
        cycles.apply(&mut self.neighbours);
    }

    /// Checks that all fields have the same length (the stress tensors that, or none) and that mass, density and h are positive and finite,
    /// positions, velocities and energies finite, and part indices below `n_parts`.
    pub fn validate(&self, n_parts: usize) -> Result<()> {
        let n = self.x.len();
        let lens: [(&'static str, usize); 17] = [
            ("id", self.id.len()),
            ("part", self.part.len()),
            ("v", self.v.len()),
            ("mass", self.mass.len()),
            ("rho", self.rho.len()),
            ("e", self.e.len()),
            ("h", self.h.len()),
            ("h0", self.h0.len()),
            ("p", self.p.len()),
            ("c", self.c.len()),
            ("eps_p", self.eps_p.len()),
            ("temperature", self.temperature.len()),
            ("damage", self.damage.len()),
            ("failed", self.failed.len()),
            ("constraint", self.constraint.len()),
            ("active", self.active.len()),
            ("neighbours", self.neighbours.len()),
        ];
        let tensors = [("s", self.s.len()), ("alpha", self.alpha.len())];
        for (field, len) in lens
            .into_iter()
            .chain(tensors.into_iter().filter(|t| t.1 > 0))
        {
            if len != n {
                return Err(CoreError::LengthMismatch {
                    field,
                    len,
                    expected: n,
                });
            }
        }
        for i in 0..n {
            let id = self.id[i];
            for (field, value) in [
                ("mass", self.mass[i]),
                ("density", self.rho[i]),
                ("smoothing length", self.h[i]),
            ] {
                if !(value.is_finite() && value > 0.0) {
                    return Err(CoreError::NonPositive { field, id, value });
                }
            }
            if !self.x[i].iter().all(|c| c.is_finite()) {
                return Err(CoreError::NonFiniteInput {
                    field: "position",
                    id,
                });
            }
            if !self.v[i].iter().all(|c| c.is_finite()) {
                return Err(CoreError::NonFiniteInput {
                    field: "velocity",
                    id,
                });
            }
            if !self.e[i].is_finite() {
                return Err(CoreError::NonFiniteInput {
                    field: "internal energy",
                    id,
                });
            }
            if self.part[i] >= n_parts {
                return Err(CoreError::UnknownPart {
                    id,
                    part: self.part[i],
                    parts: n_parts,
                });
            }
        }
        Ok(())
    }

    /// Total mass.
    pub fn total_mass(&self) -> f64 {
        self.mass.iter().sum()
    }
}
