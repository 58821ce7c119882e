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
//!
//! Two variants share the machinery. A no-slip plane (`no_slip`) is a mirror whose ghosts carry the
//! opposite of the whole velocity and deviatoric stress, so the velocity vanishes on it. A periodic
//! boundary is a pair of faces ([`SymmetryPlane::periodic_pair`]) whose ghosts are their particles moved by
//! the period, and through which a particle that leaves one face comes in at the other.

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
    /// A no-slip plane at rest: its ghosts carry the opposite of their particle's whole velocity (and so of
    /// its deviatoric stress), so the velocity vanishes on the plane rather than only its normal part.
    pub no_slip: bool,
    /// The velocity a no-slip plane slides at, along itself (zero: at rest; a Couette flow's moving plate).
    pub velocity: Vector<D>,
    /// A face of a periodic pair rather than a mirror: the translation to the partner face's side. Its
    /// ghosts are the particles in front of it moved by `shift` (velocity and stress unchanged), and a
    /// particle that crosses it moves by `shift` too.
    pub shift: Option<Vector<D>>,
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
            no_slip: false,
            velocity: Vector::<D>::zeros(),
            shift: None,
        })
    }

    /// The two faces of a periodic boundary along `axis` between `min` and `max`: the lower face (normal
    /// +e, shift +L) and the upper (normal −e, shift −L), L = max − min. Listed in this order and next to
    /// each other, so that neither images the other's ghosts back onto their particles.
    pub fn periodic_pair(axis: usize, min: f64, max: f64) -> Result<[Self; 2]> {
        let length = max - min;
        if !(axis < D && min.is_finite() && length.is_finite() && length > 0.0) {
            return Err(CoreError::InvalidParameter {
                what: "periodic boundary".into(),
                message: format!(
                    "expected an axis below {D} and min < max, got axis {axis}, [{min}, {max}]"
                ),
            });
        }
        let e = Vector::<D>::from_fn(|a, _| if a == axis { 1.0 } else { 0.0 });
        let face = |at: f64, sign: f64| Self {
            point: e * at,
            normal: e * sign,
            wall: false,
            no_slip: false,
            velocity: Vector::<D>::zeros(),
            shift: Some(e * (sign * length)),
        };
        Ok([face(min, 1.0), face(max, -1.0)])
    }

    /// Whether `other` is this face's partner in a periodic pair (its shift undoes this one's).
    pub fn is_partner_of(&self, other: &Self) -> bool {
        matches!((self.shift, other.shift), (Some(a), Some(b)) if a == -b)
    }

    /// The ghost of a point: its mirror image, or the point moved by the periodic shift.
    #[inline(always)]
    pub fn image_point(&self, x: &Vector<D>) -> Vector<D> {
        match self.shift {
            Some(t) => x + t,
            None => self.reflect_point(x),
        }
    }

    /// The ghost of a velocity: mirrored; at a no-slip plane its opposite about the plane's own velocity,
    /// 2 v_w − v (normal and tangential parts reversed, so the mean on the plane is v_w); or unchanged
    /// across a periodic face.
    #[inline(always)]
    pub fn image_vector(&self, v: &Vector<D>) -> Vector<D> {
        match (self.shift, self.no_slip) {
            (Some(_), _) => *v,
            (None, true) => self.velocity * 2.0 - v,
            (None, false) => self.reflect_vector(v),
        }
    }

    /// The constant part of [`Self::image_vector`], which is `velocity_matrix() · v + velocity_offset()`:
    /// twice a no-slip plane's own velocity, else zero.
    pub fn velocity_offset(&self) -> Vector<D> {
        if self.no_slip && self.shift.is_none() {
            self.velocity * 2.0
        } else {
            Vector::<D>::zeros()
        }
    }

    /// The linear part of [`Self::image_vector`]: R, −I at a no-slip plane, or I across a periodic face.
    pub fn velocity_matrix(&self) -> Tensor<D> {
        match (self.shift, self.no_slip) {
            (Some(_), _) => Tensor::<D>::identity(),
            (None, true) => -Tensor::<D>::identity(),
            (None, false) => self.image_matrix(),
        }
    }

    /// The ghost of a deviatoric stress: R S R, its opposite at a no-slip plane, or unchanged across a
    /// periodic face. (At a no-slip plane the velocity continues oddly, v ↦ −v at the mirror point: a shear
    /// along the plane continues unchanged, which −R S R gives.)
    #[inline(always)]
    pub fn image_tensor(&self, s: &Tensor<D>) -> Tensor<D> {
        match self.shift {
            Some(_) => *s,
            None => self.reflect_tensor(s) * self.image_sign(),
        }
    }

    /// −1 at a no-slip plane, whose ghosts carry the opposite deviatoric stress; else 1.
    #[inline(always)]
    pub fn image_sign(&self) -> f64 {
        if self.no_slip {
            -1.0
        } else {
            1.0
        }
    }

    /// The linear part of the image map: R = I − 2 n nᵀ, or I across a periodic face.
    pub fn image_matrix(&self) -> Tensor<D> {
        match self.shift {
            Some(_) => Tensor::<D>::identity(),
            None => Tensor::<D>::identity() - self.normal * self.normal.transpose() * 2.0,
        }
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
    fn periodic_faces_shift_and_no_slip_planes_reverse() {
        let [lower, upper] = SymmetryPlane::<2>::periodic_pair(0, 1.0, 3.0).unwrap();
        let x = Vector::<2>::new(1.25, 0.5);
        assert_eq!(lower.distance(&x), 0.25);
        assert_eq!(lower.image_point(&x), Vector::<2>::new(3.25, 0.5));
        assert_eq!(
            upper.image_point(&Vector::<2>::new(2.5, 0.5)),
            Vector::<2>::new(0.5, 0.5)
        );
        let v = Vector::<2>::new(2.0, -1.0);
        assert_eq!(lower.image_vector(&v), v);
        assert_eq!(lower.image_matrix(), Tensor::<2>::identity());
        assert!(lower.is_partner_of(&upper) && !lower.is_partner_of(&lower));
        assert!(SymmetryPlane::<2>::periodic_pair(2, 0.0, 1.0).is_err());
        assert!(SymmetryPlane::<2>::periodic_pair(0, 1.0, 1.0).is_err());
        let floor = SymmetryPlane::<2> {
            no_slip: true,
            ..SymmetryPlane::from_tail_head(Vector::<2>::zeros(), Vector::<2>::new(0.0, 1.0))
                .unwrap()
        };
        assert_eq!(floor.image_vector(&v), -v);
        let lid = SymmetryPlane::<2> {
            velocity: Vector::<2>::new(3.0, 0.0),
            ..floor
        };
        assert_eq!(lid.image_vector(&v), Vector::<2>::new(4.0, 1.0));
        assert_eq!(
            lid.velocity_matrix() * v + lid.velocity_offset(),
            lid.image_vector(&v)
        );
        let s = Tensor::<2>::new(1.0, 0.5, 0.5, -1.0);
        assert_eq!(
            floor.image_tensor(&s),
            Tensor::<2>::new(-1.0, 0.5, 0.5, 1.0)
        );
    }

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
