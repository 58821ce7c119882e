//! Spheres, discs and their hollow versions cut from a lattice: the cells of a regular grid of spacing d,
//! with a cell corner at the centre, whose centres lie at distances r_i ≤ |x − c| < r_o from the centre
//! (LS-PrePost's sphere shape of its SPH generation; in 2-D a disc or an annulus, in 1-D a segment).
//!
//! Every particle carries the cell volume d^D and mass ρ d^D, so the lattice is uniform to the surface and
//! the summation density is ρ inside; the total is ρ N d^D, which tends to ρ × the exact volume as d → 0 (its
//! error is the staircase of the cut, of order the surface × d). The set is symmetric under reflection
//! through the centre along every axis.

use crate::lattice::LatticeError;
use crate::particle_set::ParticleSet;

/// A sphere (disc in 2-D, segment in 1-D), hollow when `inner_radius` > 0.
#[derive(Debug, Clone, PartialEq)]
pub struct SphereLattice {
    /// Centre (first `dim` components used).
    pub centre: [f64; 3],
    /// Outer radius r_o.
    pub radius: f64,
    /// Inner radius r_i (0: solid).
    pub inner_radius: f64,
    /// Spacing d.
    pub spacing: f64,
    /// Dimension 1, 2 or 3.
    pub dim: usize,
}

/// Why a sphere request is not acceptable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SphereError {
    /// A radius that is not positive, or an inner radius not below the outer one.
    #[error("expected 0 <= inner_radius < radius, got inner_radius {inner} and radius {outer}")]
    BadRadii { inner: f64, outer: f64 },
    /// The lattice itself is refused (spacing, size).
    #[error(transparent)]
    Lattice(#[from] LatticeError),
}

impl SphereLattice {
    /// Checks the request: positive radii with r_i < r_o, a positive spacing, and no more particles than a
    /// generator makes.
    pub fn new(
        dim: usize,
        centre: [f64; 3],
        radius: f64,
        inner_radius: f64,
        spacing: f64,
    ) -> Result<Self, SphereError> {
        if !(radius.is_finite() && radius > 0.0 && inner_radius >= 0.0 && inner_radius < radius) {
            return Err(SphereError::BadRadii {
                inner: inner_radius,
                outer: radius,
            });
        }
        if !(spacing.is_finite() && spacing > 0.0) {
            return Err(LatticeError::BadSpacing(spacing).into());
        }
        let cells = (2.0 * radius / spacing).ceil().powi(dim as i32);
        if cells > crate::MAX_GENERATED_PARTICLES {
            return Err(LatticeError::TooMany(cells).into());
        }
        Ok(Self {
            centre,
            radius,
            inner_radius,
            spacing,
            dim,
        })
    }

    /// The exact volume of the (hollow) sphere: 2(r_o − r_i), π(r_o² − r_i²) or 4π/3 (r_o³ − r_i³).
    pub fn volume(&self) -> f64 {
        let (ro, ri) = (self.radius, self.inner_radius);
        match self.dim {
            1 => 2.0 * (ro - ri),
            2 => std::f64::consts::PI * (ro * ro - ri * ri),
            _ => 4.0 / 3.0 * std::f64::consts::PI * (ro.powi(3) - ri.powi(3)),
        }
    }

    /// Generates the particles of part `part` with density `rho`, ids from `first_id` on; x varies fastest.
    pub fn generate(&self, rho: f64, part: u32, first_id: u64) -> ParticleSet {
        let (d, dim) = (self.spacing, self.dim);
        let cell_volume = d.powi(dim as i32);
        // cells per half-axis: the centres (k + ½) d for k < n reach past r_o
        let n = (self.radius / d).ceil() as i64;
        let offsets: Vec<f64> = (-n..n).map(|k| (k as f64 + 0.5) * d).collect();
        let span = |a: usize| {
            if a < dim {
                offsets.as_slice()
            } else {
                &[0.0][..]
            }
        };
        let (ro2, ri2) = (
            self.radius * self.radius,
            self.inner_radius * self.inner_radius,
        );
        let mut set = ParticleSet::new(dim);
        let mut id = first_id;
        for &z in span(2) {
            for &y in span(1) {
                for &x in span(0) {
                    let r2 = x * x + y * y + z * z;
                    if r2 < ri2 || r2 >= ro2 {
                        continue;
                    }
                    let c = self.centre;
                    let mut p = [c[0] + x, c[1] + y, c[2] + z];
                    for v in p.iter_mut().skip(dim) {
                        *v = 0.0;
                    }
                    set.push(id, part, p, rho * cell_volume, cell_volume, d);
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

    /// The cut lattice's volume tends to the exact one at first order in d, in every dimension, hollow or
    /// not, and the set is symmetric about the centre.
    #[test]
    fn volume_converges_and_the_set_is_symmetric() {
        for dim in 1..=3 {
            for inner in [0.0, 0.6] {
                let err = |d: f64| {
                    let s = SphereLattice::new(dim, [0.3, -0.2, 0.1], 1.0, inner, d).unwrap();
                    let set = s.generate(2.0, 1, 1);
                    assert!((set.total_mass() - 2.0 * set.total_volume()).abs() < 1e-9);
                    let c = [0.3, -0.2, 0.1];
                    let mut mirrored: Vec<[i64; 3]> = set
                        .x
                        .iter()
                        .map(|p| std::array::from_fn(|a| (-(p[a] - c[a]) / d * 2.0).round() as i64))
                        .map(|k: [i64; 3]| std::array::from_fn(|a| if a < dim { k[a] } else { 0 }))
                        .collect();
                    let mut own: Vec<[i64; 3]> = set
                        .x
                        .iter()
                        .map(|p| {
                            std::array::from_fn(|a| {
                                if a < dim {
                                    ((p[a] - c[a]) / d * 2.0).round() as i64
                                } else {
                                    0
                                }
                            })
                        })
                        .collect();
                    own.sort();
                    mirrored.sort();
                    assert_eq!(own, mirrored, "dim {dim}: not symmetric about the centre");
                    (set.total_volume() - s.volume()).abs() / s.volume()
                };
                let (coarse, fine) = (err(0.1), err(0.025));
                assert!(
                    fine < 0.03,
                    "dim {dim}, inner {inner}: volume off by {fine}"
                );
                assert!(
                    fine < coarse || fine < 1e-12,
                    "dim {dim}, inner {inner}: {coarse} -> {fine}"
                );
            }
        }
    }

    #[test]
    fn radii_and_spacing_are_checked() {
        assert!(matches!(
            SphereLattice::new(2, [0.0; 3], 1.0, 1.0, 0.1),
            Err(SphereError::BadRadii { .. })
        ));
        assert!(SphereLattice::new(2, [0.0; 3], -1.0, 0.0, 0.1).is_err());
        assert!(SphereLattice::new(2, [0.0; 3], 1.0, 0.0, 0.0).is_err());
        assert!(matches!(
            SphereLattice::new(3, [0.0; 3], 1.0, 0.0, 1e-4),
            Err(SphereError::Lattice(LatticeError::TooMany(_)))
        ));
    }
}
