//! Box lattices: particles at the cell centres of a regular grid, so the body is partitioned exactly.
//!
//! For a box [min, max] with n_a cells along axis a, the spacing is d_a = (max_a − min_a)/n_a, the particles
//! sit at min_a + (k + ½) d_a and each carries the volume Π d_a and mass ρ Π d_a: N · Π d_a is the box volume
//! and the total mass is ρ × volume, to round-off. When a spacing d is given, n_a = round(L_a / d); if that
//! does not divide L_a exactly the spacing along that axis is adjusted to L_a / n_a (and reported).

use crate::particle_set::ParticleSet;

/// A box lattice request.
#[derive(Debug, Clone, PartialEq)]
pub struct BoxLattice {
    /// Lower corner (first `dim` components used).
    pub min: [f64; 3],
    /// Upper corner.
    pub max: [f64; 3],
    /// Cells along each axis.
    pub counts: [usize; 3],
    /// Dimension 1, 2 or 3.
    pub dim: usize,
}

/// Why a lattice request is not acceptable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LatticeError {
    /// max ≤ min along an axis.
    #[error("max[{axis}] = {max} must be greater than min[{axis}] = {min}")]
    EmptyBox { axis: usize, min: f64, max: f64 },
    /// Spacing not positive/finite.
    #[error("spacing {0} must be positive and finite")]
    BadSpacing(f64),
    /// The lattice would be absurdly large.
    #[error("the lattice would have {0:.3e} particles, more than the 1e8 a generator makes (about 1 kB each in a run); use a larger spacing")]
    TooMany(f64),
    /// The spacing exceeds the box along an axis (the box would hold less than one particle there).
    #[error(
        "spacing {spacing} is larger than the box along axis {axis} ({length}): it would hold less than \
         one particle there; use a spacing of at most {length}"
    )]
    SpacingLargerThanBox {
        axis: usize,
        spacing: f64,
        length: f64,
    },
    /// A count is zero.
    #[error("counts must be at least 1 along every axis")]
    ZeroCount,
    /// A fill request outside the box's axes or (0, 100] %.
    #[error(
        "fill {percent} % along axis {axis}: expected an axis of the box and 0 < percent <= 100"
    )]
    BadFill { axis: usize, percent: f64 },
}

impl BoxLattice {
    /// From corners and a spacing d.
    pub fn with_spacing(
        dim: usize,
        min: [f64; 3],
        max: [f64; 3],
        d: f64,
    ) -> Result<Self, LatticeError> {
        if !(d.is_finite() && d > 0.0) {
            return Err(LatticeError::BadSpacing(d));
        }
        let mut counts = [1usize; 3];
        let mut total = 1.0;
        for a in 0..dim {
            let l = max[a] - min[a];
            if !(l.is_finite() && l > 0.0) {
                return Err(LatticeError::EmptyBox {
                    axis: a,
                    min: min[a],
                    max: max[a],
                });
            }
            // (a spacing within round-off of the length still gives one layer)
            if d > l * (1.0 + 1e-9) {
                return Err(LatticeError::SpacingLargerThanBox {
                    axis: a,
                    spacing: d,
                    length: l,
                });
            }
            // the whole product, so that the count refused is the count asked for
            let n = (l / d).round().max(1.0);
            total *= n;
            counts[a] = n.min(usize::MAX as f64) as usize;
        }
        if total > crate::MAX_GENERATED_PARTICLES {
            return Err(LatticeError::TooMany(total));
        }
        Ok(Self {
            min,
            max,
            counts,
            dim,
        })
    }

    /// From corners and cell counts.
    pub fn with_counts(
        dim: usize,
        min: [f64; 3],
        max: [f64; 3],
        counts: [usize; 3],
    ) -> Result<Self, LatticeError> {
        let mut total = 1.0;
        for a in 0..dim {
            if !(max[a] - min[a] > 0.0 && (max[a] - min[a]).is_finite()) {
                return Err(LatticeError::EmptyBox {
                    axis: a,
                    min: min[a],
                    max: max[a],
                });
            }
            if counts[a] == 0 {
                return Err(LatticeError::ZeroCount);
            }
            total *= counts[a] as f64;
        }
        if total > crate::MAX_GENERATED_PARTICLES {
            return Err(LatticeError::TooMany(total));
        }
        Ok(Self {
            min,
            max,
            counts,
            dim,
        })
    }

    /// LS-PrePost's fill percentage: keeps the first `percent` % of the cells along `axis` (rounded to whole
    /// cells, at least one), so the filled part starts at `min` and the spacing is unchanged.
    pub fn fill(mut self, axis: usize, percent: f64) -> Result<Self, LatticeError> {
        if axis >= self.dim || !(percent > 0.0 && percent <= 100.0) {
            return Err(LatticeError::BadFill { axis, percent });
        }
        let d = (self.max[axis] - self.min[axis]) / self.counts[axis] as f64;
        let n = ((self.counts[axis] as f64 * percent / 100.0).round() as usize).max(1);
        self.counts[axis] = n;
        self.max[axis] = self.min[axis] + n as f64 * d;
        Ok(self)
    }

    /// Spacing along each axis.
    pub fn spacing(&self) -> [f64; 3] {
        let mut d = [0.0; 3];
        for a in 0..self.dim {
            d[a] = (self.max[a] - self.min[a]) / self.counts[a] as f64;
        }
        d
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.counts[..self.dim].iter().product()
    }

    /// Whether the lattice is empty (never, once constructed).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Volume of the box.
    pub fn volume(&self) -> f64 {
        (0..self.dim).map(|a| self.max[a] - self.min[a]).product()
    }

    /// Generates the particles of part `part` with density `rho`, ids from `first_id` on; x varies fastest.
    pub fn generate(&self, rho: f64, part: u32, first_id: u64) -> ParticleSet {
        let d = self.spacing();
        let cell_volume: f64 = d[..self.dim].iter().product();
        let local = cell_volume.powf(1.0 / self.dim as f64);
        let n = self.len();
        let mut set = ParticleSet::new(self.dim);
        set.ids.reserve(n);
        let [nx, ny, nz] = [
            self.counts[0],
            if self.dim > 1 { self.counts[1] } else { 1 },
            if self.dim > 2 { self.counts[2] } else { 1 },
        ];
        let mut id = first_id;
        let coord = |a: usize, k: usize| self.min[a] + (k as f64 + 0.5) * d[a];
        for k in 0..nz {
            for j in 0..ny {
                for i in 0..nx {
                    let mut x = [0.0; 3];
                    x[0] = coord(0, i);
                    if self.dim > 1 {
                        x[1] = coord(1, j);
                    }
                    if self.dim > 2 {
                        x[2] = coord(2, k);
                    }
                    set.push(id, part, x, rho * cell_volume, cell_volume, local);
                    id += 1;
                }
            }
        }
        set
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        #[test]
        fn counts_and_mass_are_exact(dim in 1usize..=3, n in proptest::collection::vec(1usize..12, 3),
                                     lo in proptest::collection::vec(-5.0..5.0f64, 3),
                                     len in proptest::collection::vec(0.1..3.0f64, 3), rho in 0.1..1e4f64) {
            let min = [lo[0], lo[1], lo[2]];
            let max = [lo[0] + len[0], lo[1] + len[1], lo[2] + len[2]];
            let b = BoxLattice::with_counts(dim, min, max, [n[0], n[1], n[2]]).unwrap();
            let set = b.generate(rho, 1, 1);
            let expect: usize = n[..dim].iter().product();
            prop_assert_eq!(set.len(), expect);
            let vol = b.volume();
            prop_assert!((set.total_volume() - vol).abs() <= 1e-12 * vol);
            prop_assert!((set.total_mass() - rho * vol).abs() <= 1e-12 * rho * vol);
            let (bl, bh) = set.bounding_box().unwrap();
            let d = b.spacing();
            for a in 0..dim {
                prop_assert!((bl[a] - (min[a] + 0.5 * d[a])).abs() < 1e-12 * (1.0 + min[a].abs()));
                prop_assert!((bh[a] - (max[a] - 0.5 * d[a])).abs() < 1e-12 * (1.0 + max[a].abs()));
            }
        }
    }

    #[test]
    fn fill_percentage_keeps_whole_cells_from_min() {
        let b = BoxLattice::with_spacing(2, [0.0; 3], [1.0, 2.0, 0.0], 0.1)
            .unwrap()
            .fill(1, 50.0)
            .unwrap();
        assert_eq!(b.counts[..2], [10, 10]);
        let set = b.generate(1000.0, 1, 1);
        assert!((set.total_mass() - 1000.0).abs() < 1e-9);
        assert!(set.x.iter().all(|p| p[1] < 1.0));
        assert!(BoxLattice::with_spacing(2, [0.0; 3], [1.0; 3], 0.1)
            .unwrap()
            .fill(2, 50.0)
            .is_err());
        assert!(BoxLattice::with_spacing(2, [0.0; 3], [1.0; 3], 0.1)
            .unwrap()
            .fill(0, 0.0)
            .is_err());
    }

    /// A spacing larger than the box is refused, and a huge count is counted in full.
    #[test]
    fn a_spacing_larger_than_the_box_or_a_huge_count_is_refused() {
        let e = BoxLattice::with_spacing(2, [0.0; 3], [1.0, 0.1, 0.0], 0.2).unwrap_err();
        assert!(
            matches!(e, LatticeError::SpacingLargerThanBox { axis: 1, .. }),
            "{e}"
        );
        assert!(BoxLattice::with_spacing(2, [0.0; 3], [1.0, 0.1, 0.0], 0.1).is_ok());
        let e = BoxLattice::with_spacing(3, [0.0; 3], [1.0; 3], 1e-5).unwrap_err();
        assert!(e.to_string().contains("1.000e15"), "{e}");
    }

    #[test]
    fn spacing_rounds_to_whole_cells() {
        let b = BoxLattice::with_spacing(3, [0.0; 3], [1.0, 0.5, 0.25], 0.05).unwrap();
        assert_eq!(b.counts, [20, 10, 5]);
        assert_eq!(b.len(), 1000);
        assert!(BoxLattice::with_spacing(2, [0.0; 3], [1.0, -1.0, 0.0], 0.1).is_err());
        assert!(BoxLattice::with_spacing(2, [0.0; 3], [1.0, 1.0, 0.0], -0.1).is_err());
    }
}
