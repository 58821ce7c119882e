//! Symmetry planes (`*BOUNDARY_SPH_SYMMETRY_PLANE`) with ghost particles.
//!
//! A plane is given by LS-DYNA's tail and head vectors: the tail lies on the plane and the normal points from
//! the tail to the head, into the body. Every particle within the kernel support (2h) of the plane gets a
//! mirror ghost: position reflected, normal velocity reversed, scalars copied, the stress reflected as
//! R σ R with R = I − 2 n nᵀ. Planes are applied in order to the real particles *and* to the ghosts already
//! made, so corners get ghosts of ghosts (a tank corner, a quarter model). Ghosts are rebuilt every step.
//! A real particle that crosses a plane is reflected back (specular).
//!
//! A symmetry plane holds the body in tension as well as in compression (the mirror half pulls back). A
//! rigid wall (`*RIGIDWALL_PLANAR`, frictionless) is the same plane with [`SymmetryPlane::wall`] set: its
//! ghosts push but never pull. A stress term between a real particle and a wall ghost that would draw the
//! particle toward the wall is left out while the body touches the wall (the pair keeps its kinematics:
//! particles sliding on the wall keep its free-slip condition), so a body in contact separates when its
//! contact stress turns tensile (an elastic bar leaves the wall after 2L/c). Once both particles of such
//! a pair stand off the wall by more than half their spacing, the body has left it, and the pair is left
//! out of every sum — continuity and velocity gradient too — as a free surface: a mirror image that
//! recedes would otherwise stretch the particle, and that tension would give energy to the body.

use crate::error::{CoreError, Result};
use crate::types::{Tensor, Vector};

/// A symmetry plane: a point on it and the unit normal into the body.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SymmetryPlane<const D: usize> {
    /// A point on the plane (LS-DYNA's tail VTX, VTY, VTZ).
    pub point: Vector<D>,
    /// Unit normal pointing into the body.
    pub normal: Vector<D>,
    /// A rigid wall (pushes only) rather than a symmetry plane.
    pub wall: bool,
}

impl<const D: usize> SymmetryPlane<D> {
    /// From LS-DYNA's tail and head vectors.
    pub fn from_tail_head(tail: Vector<D>, head: Vector<D>) -> Result<Self> {
        let n = head - tail;
        let len = n.norm();
        if !(len.is_finite() && len > 0.0) {
            return Err(CoreError::InvalidParameter {
                what: "symmetry plane".into(),
                message: "tail and head must be distinct finite points".into(),
            });
        }
        Ok(Self {
            point: tail,
            normal: n / len,
            wall: false,
        })
    }

    /// A rigid frictionless wall through `tail`, its normal toward `head` (into the body).
    pub fn rigid_wall(tail: Vector<D>, head: Vector<D>) -> Result<Self> {
        Self::from_tail_head(tail, head).map(|p| Self { wall: true, ..p })
    }

    /// Signed distance of `x` from the plane, positive inside the body.
    #[inline(always)]
    pub fn distance(&self, x: &Vector<D>) -> f64 {
        (x - self.point).dot(&self.normal)
    }

    /// Mirror image of a point.
    #[inline(always)]
    pub fn reflect_point(&self, x: &Vector<D>) -> Vector<D> {
        x - self.normal * (2.0 * self.distance(x))
    }

    /// Mirror image of a vector (velocity).
    #[inline(always)]
    pub fn reflect_vector(&self, v: &Vector<D>) -> Vector<D> {
        v - self.normal * (2.0 * v.dot(&self.normal))
    }

    /// Mirror image of a tensor, R σ R.
    #[inline(always)]
    pub fn reflect_tensor(&self, s: &Tensor<D>) -> Tensor<D> {
        let r = Tensor::<D>::identity() - self.normal * self.normal.transpose() * 2.0;
        r * s * r
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reflection_of_tensor_keeps_invariants_and_flips_shear() {
        let p = SymmetryPlane::<2>::from_tail_head(
            Vector::<2>::new(0.0, 0.0),
            Vector::<2>::new(1.0, 0.0),
        )
        .unwrap();
        let s = Tensor::<2>::new(1.0, 0.5, 0.5, -2.0);
        let r = p.reflect_tensor(&s);
        assert_eq!(r[(0, 0)], 1.0);
        assert_eq!(r[(1, 1)], -2.0);
        assert_eq!(r[(0, 1)], -0.5);
        assert_eq!(
            p.reflect_point(&Vector::<2>::new(0.25, 3.0)),
            Vector::<2>::new(-0.25, 3.0)
        );
        assert_eq!(
            p.reflect_vector(&Vector::<2>::new(2.0, 1.0)),
            Vector::<2>::new(-2.0, 1.0)
        );
    }
}
