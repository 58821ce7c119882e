//! Ghost particles of symmetry planes, rigid walls and periodic faces: made when the lists are built, moved
//! with their parents between builds.

use super::Simulation;
use crate::kernel::Kernel;
use crate::memory::keep_room;
use crate::types::{Tensor, Vector};

/// The ghosts appended to the particles, one entry each: the real particle whose state it carries, the
/// reflection that made it from that one, the sign its deviatoric stress takes (−1 after an odd number
/// of no-slip planes) and the affine map its velocity takes (v ↦ M v + o), the rigid wall's normal
/// (into the body) if it images one, the particle it was mirrored from (real or ghost), the plane, and
/// whether it is in the plane's range now (a ghost made for the skin but out of range interacts with
/// nothing). With rigid walls, `lifted` holds for each ghost the walls (bit k: plane k) its particle
/// stands off by more than half its spacing, and `off_walls` the same for each real particle: a pair of
/// the two has left the wall ([`Self::left`]).
#[derive(Debug, Default)]
pub(super) struct Ghosts<const D: usize> {
    pub(super) of: Vec<usize>,
    pub(super) reflection: Vec<Tensor<D>>,
    pub(super) sign: Vec<f64>,
    pub(super) velocity_map: Vec<Tensor<D>>,
    pub(super) velocity_offset: Vec<Vector<D>>,
    pub(super) wall: Vec<Option<Vector<D>>>,
    pub(super) parent: Vec<usize>,
    pub(super) plane: Vec<usize>,
    pub(super) live: Vec<bool>,
    pub(super) lifted: Vec<u64>,
    pub(super) off_walls: Vec<u64>,
}

/// The bit of plane `k` in the masks of walls (none beyond the 64th plane: such a wall is never left).
fn wall_bit(k: usize) -> u64 {
    if k < 64 {
        1 << k
    } else {
        0
    }
}

impl<const D: usize> Ghosts<D> {
    /// Whether the pair of real particle `i` (its `off_walls`) and ghost `g` has left the wall the ghost
    /// images: both stand off it by more than half a spacing, so a gap has opened between the body and
    /// the wall (a particle resting on a lattice sits at half a spacing, one pressed on it closer).
    #[inline(always)]
    pub(super) fn left(&self, off_walls: u64, g: usize) -> bool {
        self.lifted[g] & off_walls != 0
    }
}

impl<const D: usize, K: Kernel> Simulation<D, K> {
    /// Moves every ghost to the image of its parent's current state (lists reused), and marks the ghosts
    /// whose parents are out of the plane's range (made for the skin) as not interacting.
    pub(super) fn refresh_ghosts(&mut self) {
        let n = self.n_real;
        let p = &mut self.model.particles;
        for g in 0..self.ghosts.parent.len() {
            let k = self.ghosts.parent[g];
            let plane = &self.model.planes[self.ghosts.plane[g]];
            let d = plane.distance(&p.x[k]);
            let x = plane.image_point(&p.x[k]);
            let v = plane.image_vector(&p.v[k]);
            // (no reflection of a stress the particles do not carry: set_image keeps none)
            let s = if p.s.is_empty() {
                Tensor::<D>::zeros()
            } else {
                plane.image_tensor(&p.s.get(k))
            };
            p.set_image(n + g, k, x, v, s);
            self.ghosts.live[g] = p.active[k]
                && d >= 0.0
                && d < K::SUPPORT * p.h[k]
                && (k < n || self.ghosts.live[k - n]);
        }
        self.find_gaps();
    }

    /// Mirrors every particle within the support (plus `margin`) of each plane (ghosts of ghosts at
    /// corners).
    pub(super) fn make_ghosts(&mut self, margin: f64) {
        let before = [
            self.ghosts.of.capacity(),
            self.ghosts.reflection.capacity(),
            self.ghosts.sign.capacity(),
            self.ghosts.velocity_map.capacity(),
            self.ghosts.velocity_offset.capacity(),
            self.ghosts.wall.capacity(),
            self.ghosts.parent.capacity(),
            self.ghosts.plane.capacity(),
            self.ghosts.live.capacity(),
        ];
        self.ghosts.of.clear();
        self.ghosts.reflection.clear();
        self.ghosts.sign.clear();
        self.ghosts.velocity_map.clear();
        self.ghosts.velocity_offset.clear();
        self.ghosts.wall.clear();
        self.ghosts.parent.clear();
        self.ghosts.plane.clear();
        self.ghosts.live.clear();
        let n = self.n_real;
        let p = &mut self.model.particles;
        for (plane_index, plane) in self.model.planes.iter().enumerate() {
            let m = p.len();
            for k in 0..m {
                // (a periodic face leaves its partner's ghosts alone: it would move them back onto their
                // particles)
                if !p.active[k]
                    || (k >= n && plane.is_partner_of(&self.model.planes[self.ghosts.plane[k - n]]))
                {
                    continue;
                }
                let d = plane.distance(&p.x[k]);
                // with a margin, also the particles just behind the plane (one may come back in front before
                // the lists are rebuilt); a ghost interacts only while its parent is in front and in range
                if d >= -margin && d < K::SUPPORT * p.h[k] + margin {
                    self.ghosts.parent.push(k);
                    self.ghosts.plane.push(plane_index);
                    self.ghosts.live.push(
                        d >= 0.0 && d < K::SUPPORT * p.h[k] && (k < n || self.ghosts.live[k - n]),
                    );
                    let src = if k < n { k } else { self.ghosts.of[k - n] };
                    let parent = if k < n {
                        Tensor::<D>::identity()
                    } else {
                        self.ghosts.reflection[k - n]
                    };
                    self.ghosts.reflection.push(plane.image_matrix() * parent);
                    let sign = if k < n { 1.0 } else { self.ghosts.sign[k - n] };
                    self.ghosts.sign.push(plane.image_sign() * sign);
                    let (map, offset) = if k < n {
                        (Tensor::<D>::identity(), Vector::<D>::zeros())
                    } else {
                        (
                            self.ghosts.velocity_map[k - n],
                            self.ghosts.velocity_offset[k - n],
                        )
                    };
                    let m = plane.velocity_matrix();
                    self.ghosts.velocity_map.push(m * map);
                    self.ghosts
                        .velocity_offset
                        .push(m * offset + plane.velocity_offset());
                    let x = plane.image_point(&p.x[k]);
                    let v = plane.image_vector(&p.v[k]);
                    let s = plane.image_tensor(&p.deviatoric_stress(k));
                    p.push_image(k, x, v, s);
                    self.ghosts.of.push(src);
                    let wall = if plane.wall {
                        Some(plane.normal)
                    } else if k >= n {
                        // (a direction: mirrored by a mirror of either kind, kept across a periodic face)
                        self.ghosts.wall[k - n].map(|w| match plane.shift {
                            Some(_) => w,
                            None => plane.reflect_vector(&w),
                        })
                    } else {
                        None
                    };
                    self.ghosts.wall.push(wall);
                }
            }
        }
        // room for the builds that make more ghosts (one more layer of a lattice within the support of a
        // plane, as a bar upsets on a wall, or a body spreading along it)
        keep_room(&mut self.ghosts.of, before[0]);
        keep_room(&mut self.ghosts.reflection, before[1]);
        keep_room(&mut self.ghosts.sign, before[2]);
        keep_room(&mut self.ghosts.velocity_map, before[3]);
        keep_room(&mut self.ghosts.velocity_offset, before[4]);
        keep_room(&mut self.ghosts.wall, before[5]);
        keep_room(&mut self.ghosts.parent, before[6]);
        keep_room(&mut self.ghosts.plane, before[7]);
        keep_room(&mut self.ghosts.live, before[8]);
        self.find_gaps();
    }

    /// Which walls each real particle and each ghost's particle stand off by more than half their
    /// spacing h₀ / CSLH (see [`Ghosts::left`]); nothing without rigid walls.
    fn find_gaps(&mut self) {
        let (lifted, off_walls) = (&mut self.ghosts.lifted, &mut self.ghosts.off_walls);
        lifted.clear();
        off_walls.clear();
        if !self.needs.walls {
            return;
        }
        let n = self.n_real;
        let p = &self.model.particles;
        let parts = &self.model.parts;
        let off = |k: usize, plane: &crate::symmetry_plane::SymmetryPlane<D>| {
            let half = 0.5 * p.h0[k] / parts[p.part[k]].section.cslh.max(1e-300);
            plane.distance(&p.x[k]) > half
        };
        off_walls.extend((0..n).map(|i| {
            let mut mask = 0;
            for (k, plane) in self.model.planes.iter().enumerate() {
                if plane.wall && off(i, plane) {
                    mask |= wall_bit(k);
                }
            }
            mask
        }));
        for g in 0..self.ghosts.parent.len() {
            let (k, index) = (self.ghosts.parent[g], self.ghosts.plane[g]);
            let plane = &self.model.planes[index];
            let inherited = if k < n { 0 } else { lifted[k - n] };
            let own = if plane.wall && off(k, plane) {
                wall_bit(index)
            } else {
                0
            };
            lifted.push(inherited | own);
        }
    }
}
