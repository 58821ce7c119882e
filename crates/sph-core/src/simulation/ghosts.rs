//! Ghost particles of symmetry planes and rigid walls: made when the lists are built, moved with their
//! parents between builds.

use super::Simulation;
use crate::kernel::Kernel;
use crate::memory::keep_room;
use crate::types::Tensor;

impl<const D: usize, K: Kernel> Simulation<D, K> {
    /// Moves every ghost to the image of its parent's current state (lists reused), and marks the ghosts
    /// whose parents are out of the plane's range (made for the skin) as not interacting.
    pub(super) fn refresh_ghosts(&mut self) {
        let n = self.n_real;
        let p = &mut self.model.particles;
        for g in 0..self.ghost_parent.len() {
            let k = self.ghost_parent[g];
            let plane = &self.model.planes[self.ghost_plane[g]];
            let d = plane.distance(&p.x[k]);
            let x = plane.reflect_point(&p.x[k]);
            let v = plane.reflect_vector(&p.v[k]);
            // (no reflection of a stress the particles do not carry: set_image keeps none)
            let s = if p.s.is_empty() {
                Tensor::<D>::zeros()
            } else {
                plane.reflect_tensor(&p.s.get(k))
            };
            p.set_image(n + g, k, x, v, s);
            self.ghost_live[g] = p.active[k]
                && d >= 0.0
                && d < K::SUPPORT * p.h[k]
                && (k < n || self.ghost_live[k - n]);
        }
    }

    /// Mirrors every particle within the support (plus `margin`) of each plane (ghosts of ghosts at
    /// corners).
    pub(super) fn make_ghosts(&mut self, margin: f64) {
        let before = [
            self.ghost_of.capacity(),
            self.ghost_reflection.capacity(),
            self.ghost_wall.capacity(),
            self.ghost_parent.capacity(),
            self.ghost_plane.capacity(),
            self.ghost_live.capacity(),
        ];
        self.ghost_of.clear();
        self.ghost_reflection.clear();
        self.ghost_wall.clear();
        self.ghost_parent.clear();
        self.ghost_plane.clear();
        self.ghost_live.clear();
        let n = self.n_real;
        let p = &mut self.model.particles;
        for (plane_index, plane) in self.model.planes.iter().enumerate() {
            let m = p.len();
            for k in 0..m {
                if !p.active[k] {
                    continue;
                }
                let d = plane.distance(&p.x[k]);
                // with a margin, also the particles just behind the plane (one may come back in front before
                // the lists are rebuilt); a ghost interacts only while its parent is in front and in range
                if d >= -margin && d < K::SUPPORT * p.h[k] + margin {
                    self.ghost_parent.push(k);
                    self.ghost_plane.push(plane_index);
                    self.ghost_live.push(
                        d >= 0.0 && d < K::SUPPORT * p.h[k] && (k < n || self.ghost_live[k - n]),
                    );
                    let src = if k < n { k } else { self.ghost_of[k - n] };
                    let parent = if k < n {
                        Tensor::<D>::identity()
                    } else {
                        self.ghost_reflection[k - n]
                    };
                    let r = Tensor::<D>::identity() - plane.normal * plane.normal.transpose() * 2.0;
                    self.ghost_reflection.push(r * parent);
                    let x = plane.reflect_point(&p.x[k]);
                    let v = plane.reflect_vector(&p.v[k]);
                    let s = plane.reflect_tensor(&p.deviatoric_stress(k));
                    p.push_image(k, x, v, s);
                    self.ghost_of.push(src);
                    let wall = if plane.wall {
                        Some(plane.normal)
                    } else if k >= n {
                        self.ghost_wall[k - n].map(|w| plane.reflect_vector(&w))
                    } else {
                        None
                    };
                    self.ghost_wall.push(wall);
                }
            }
        }
        // room for the builds that make more ghosts (one more layer of a lattice within the support of a
        // plane, as a bar upsets on a wall, or a body spreading along it)
        keep_room(&mut self.ghost_of, before[0]);
        keep_room(&mut self.ghost_reflection, before[1]);
        keep_room(&mut self.ghost_wall, before[2]);
        keep_room(&mut self.ghost_parent, before[3]);
        keep_room(&mut self.ghost_plane, before[4]);
        keep_room(&mut self.ghost_live, before[5]);
    }
}
