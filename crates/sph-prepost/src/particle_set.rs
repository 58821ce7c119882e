//! A dimension-free set of generated or read particles: what the generators produce and the writers take,
//! before a part's material and section turn it into `sph-core` particles.

/// Particles with their ids, parts, positions (zero-padded to 3-D), masses and local spacing.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ParticleSet {
    /// Space dimension of the positions (1, 2 or 3).
    pub dim: usize,
    /// Node (particle) ids.
    pub ids: Vec<u64>,
    /// Part id of each particle.
    pub parts: Vec<u32>,
    /// Positions; components beyond `dim` are 0.
    pub x: Vec<[f64; 3]>,
    /// Masses.
    pub mass: Vec<f64>,
    /// Volume each particle represents.
    pub volume: Vec<f64>,
    /// Local particle spacing (d for lattices, volume^(1/D) for converted elements); 0 if unknown.
    pub spacing: Vec<f64>,
    /// Initial smoothing length if already fixed (0: CSLH × spacing decides).
    pub h: Vec<f64>,
    /// Initial velocity the source gives each particle (zero for generated lattices).
    pub velocity: Vec<[f64; 3]>,
    /// Velocity components the source holds at zero: bit 0 x, bit 1 y, bit 2 z (LS-DYNA's `*NODE` TC).
    pub constraint: Vec<u8>,
}

impl ParticleSet {
    /// An empty set in `dim` dimensions.
    pub fn new(dim: usize) -> Self {
        Self {
            dim,
            ..Self::default()
        }
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Appends one particle.
    pub fn push(&mut self, id: u64, part: u32, x: [f64; 3], mass: f64, volume: f64, spacing: f64) {
        self.ids.push(id);
        self.parts.push(part);
        self.x.push(x);
        self.mass.push(mass);
        self.volume.push(volume);
        self.spacing.push(spacing);
        self.h.push(0.0);
        self.velocity.push([0.0; 3]);
        self.constraint.push(0);
    }

    /// Copies particle `i` of `other` (every field) to the end of this set.
    pub fn push_from(&mut self, other: &ParticleSet, i: usize) {
        self.push(
            other.ids[i],
            other.parts[i],
            other.x[i],
            other.mass[i],
            other.volume[i],
            other.spacing[i],
        );
        let n = self.len() - 1;
        self.h[n] = other.h[i];
        self.velocity[n] = other.velocity[i];
        self.constraint[n] = other.constraint[i];
    }

    /// Σ mass.
    pub fn total_mass(&self) -> f64 {
        self.mass.iter().sum()
    }

    /// Multiplies every mass and volume by its particle's radius x: a planar lattice's made per radian, for
    /// an axisymmetric model (with `inverse`, divided: per radian made per unit area of the half-plane).
    pub fn scale_by_radius(&mut self, inverse: bool) {
        for ((x, m), v) in self.x.iter().zip(&mut self.mass).zip(&mut self.volume) {
            if inverse {
                (*m, *v) = (*m / x[0], *v / x[0]);
            } else {
                (*m, *v) = (*m * x[0], *v * x[0]);
            }
        }
    }

    /// Σ volume.
    pub fn total_volume(&self) -> f64 {
        self.volume.iter().sum()
    }

    /// Axis-aligned bounding box (min, max) of the positions, or `None` if empty.
    pub fn bounding_box(&self) -> Option<([f64; 3], [f64; 3])> {
        let first = *self.x.first()?;
        let mut lo = first;
        let mut hi = first;
        for p in &self.x {
            for a in 0..3 {
                lo[a] = lo[a].min(p[a]);
                hi[a] = hi[a].max(p[a]);
            }
        }
        Some((lo, hi))
    }
}
