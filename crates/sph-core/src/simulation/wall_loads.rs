//! The load each rigid wall takes: the force the body exerts on it at the last evaluation and the impulse
//! since the start, in the spirit of LS-DYNA's RWFORC.
//!
//! A wall acts on the body only through its ghosts, so the force on wall w is minus the sum of the pair
//! forces its ghosts exert on the real particles, Fʷ = −Σᵢ Σ_{g ∈ w} mᵢ mᵍ fᵢᵍ (the general pair loop's
//! terms, which every faster loop equals to round-off). A ghost of a ghost at a corner belongs to the last
//! wall in its chain of reflections. Over a leapfrog step the body's momentum changes by
//! dt/2 (Fⁿ + Fⁿ⁺¹) from the ghosts plus the kicks of the particles the wall reflected in the prediction,
//! so the impulse the wall takes is booked as minus both: it equals the momentum the body receives from
//! the wall to round-off.

use super::pair_arrays::RowDistances;
use super::Simulation;
use crate::kernel::Kernel;
use crate::neighbours::{RowBuf, Rows, Within};
use crate::types::Vector;

/// The books of every plane (zero for symmetry planes): the force on it at the last evaluation, at the one
/// before this step's (for a rollback and the step's impulse), the kicks of this step's reflections, and
/// the impulse so far.
#[derive(Debug, Default, Clone)]
pub(super) struct WallBooks<const D: usize> {
    pub(super) force: Vec<Vector<D>>,
    pub(super) previous: Vec<Vector<D>>,
    pub(super) kicks: Vec<Vector<D>>,
    pub(super) impulse: Vec<Vector<D>>,
}

impl<const D: usize> WallBooks<D> {
    /// Books for `planes` planes, all zero.
    pub(super) fn new(planes: usize) -> Self {
        let zero = vec![Vector::<D>::zeros(); planes];
        Self {
            force: zero.clone(),
            previous: zero.clone(),
            kicks: zero.clone(),
            impulse: zero,
        }
    }

    /// The start of a step: the force of the last evaluation is the step's first, and no kicks yet.
    pub(super) fn open_step(&mut self) {
        self.previous.copy_from_slice(&self.force);
        self.kicks.fill(Vector::<D>::zeros());
    }

    /// A step of `dt` that succeeded: its impulse, dt/2 (Fⁿ + Fⁿ⁺¹) plus the reflections' kicks.
    pub(super) fn close_step(&mut self, dt: f64) {
        for k in 0..self.impulse.len() {
            self.impulse[k] += (self.previous[k] + self.force[k]) * (0.5 * dt) + self.kicks[k];
        }
    }

    /// A step that failed: the force is the last good evaluation's again.
    pub(super) fn roll_back(&mut self) {
        self.force.copy_from_slice(&self.previous);
    }
}

/// What one rigid wall takes from the body (see the module's doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallLoad<const D: usize> {
    /// The plane's index in [`crate::Model::planes`].
    pub plane: usize,
    /// The wall's unit normal, pointing into the body.
    pub normal: Vector<D>,
    /// The force the body exerts on the wall at the last evaluation.
    pub force: Vector<D>,
    /// The impulse the wall has taken since the start of the run.
    pub impulse: Vector<D>,
}

impl<const D: usize> WallLoad<D> {
    /// The normal force, positive while the body presses on the wall: −F · n.
    pub fn normal_force(&self) -> f64 {
        -self.force.dot(&self.normal)
    }

    /// The size of the force's part along the wall.
    pub fn tangential_force(&self) -> f64 {
        (self.force - self.normal * self.force.dot(&self.normal)).norm()
    }
}

impl<const D: usize, K: Kernel> Simulation<D, K> {
    /// What every rigid wall takes, in the order of the model's planes.
    pub fn wall_loads(&self) -> Vec<WallLoad<D>> {
        let planes = &self.model.planes;
        planes
            .iter()
            .enumerate()
            .filter(|(_, p)| p.wall)
            .map(|(k, p)| WallLoad {
                plane: k,
                normal: p.normal,
                force: self
                    .walls
                    .force
                    .get(k)
                    .copied()
                    .unwrap_or_else(Vector::<D>::zeros),
                impulse: self
                    .walls
                    .impulse
                    .get(k)
                    .copied()
                    .unwrap_or_else(Vector::<D>::zeros),
            })
            .collect()
    }

    /// The wall a ghost images: the last rigid wall in its chain of reflections.
    fn wall_of_ghost(&self, mut g: usize) -> Option<usize> {
        let n = self.n_real;
        loop {
            let plane = self.ghosts.plane[g];
            if self.model.planes[plane].wall {
                return Some(plane);
            }
            let parent = self.ghosts.parent[g];
            if parent < n {
                return None;
            }
            g = parent - n;
        }
    }

    /// The force on every wall at the current evaluation (after the pair loop: the same state and pairs).
    pub(super) fn wall_forces(&mut self) {
        let mut force = std::mem::take(&mut self.walls.force);
        force.clear();
        force.resize(self.model.planes.len(), Vector::<D>::zeros());
        if self.needs.solid || self.needs.viscous {
            self.add_wall_forces::<true>(&mut force);
        } else {
            self.add_wall_forces::<false>(&mut force);
        }
        self.walls.force = force;
    }

    /// [`Self::wall_forces`] with the general pairs' stress terms (`DEVIATORIC` as the pair loop's). Only
    /// real particles within reach of some plane can have a wall ghost as a neighbour: a live ghost stands
    /// behind the last plane that made it, so a neighbour of it is within the support of that plane.
    fn add_wall_forces<const DEVIATORIC: bool>(&self, force: &mut [Vector<D>]) {
        let n = self.n_real;
        let p = &self.model.particles;
        let h_max = p.h.iter().cloned().fold(0.0_f64, f64::max);
        let pass = self.general_pairs();
        let pass = pass.cut();
        let list = self.lists.cells.built_lists();
        let within = Within::new(K::SUPPORT, &self.lists.interacts);
        let (mut buf, mut dist) = (RowBuf::default(), RowDistances::default());
        for i in 0..n {
            let reach = 0.5 * K::SUPPORT * (p.h[i] + h_max);
            if !p.active[i]
                || !self
                    .model
                    .planes
                    .iter()
                    .any(|q| q.distance(&p.x[i]) < reach)
            {
                continue;
            }
            let me = pass.side::<DEVIATORIC>(i);
            let mut cursor = list.start(i);
            while let Some(row) = list.next_chunk(&mut cursor, &mut buf) {
                let (r2s, rs, inv_rs) = dist.fill(row, &p.x, &p.x[i]);
                for (&j, ((&r2, &r), &inv_r)) in row.iter().zip(r2s.iter().zip(rs).zip(inv_rs)) {
                    let j = j as usize;
                    if j < n || !within.admits(&p.h, p.h[i], j, r2) {
                        continue;
                    }
                    if let Some(w) = self.wall_of_ghost(j - n) {
                        let t = pass.pair::<DEVIATORIC>(&me, j, (r2, r, inv_r));
                        force[w] -= t.force * (p.mass[i] * p.mass[j]);
                    }
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::{colliding_blocks_model, Fill};
    use super::*;
    use crate::formulation::Iform;
    use crate::symmetry_plane::SymmetryPlane;

    fn momentum<const D: usize>(sim: &Simulation<D>) -> Vector<D> {
        let p = sim.particles();
        (0..sim.n_particles()).fold(Vector::<D>::zeros(), |s, i| s + p.v[i] * p.mass[i])
    }

    /// Blocks of gas, liquid and solid running onto a rigid wall, alone and beside a symmetry plane across
    /// it (corner ghosts), or moved 3/5 of a spacing through it (the wall reflects them): what the body
    /// gains along the wall's normal is what the wall's impulse lost, to round-off, whichever pair loop ran.
    fn balance<const D: usize>(iform: Iform, fill: Fill, mirrored: Option<bool>, through: bool) {
        let speed = if through { 1.0 } else { 3.0 };
        let mut model = colliding_blocks_model::<D>(iform, speed, fill);
        if let Some(mirrored_first) = mirrored {
            let mut head = Vector::<D>::zeros();
            head[0] = 1.0;
            let plane = SymmetryPlane::from_tail_head(Vector::<D>::zeros(), head).expect("plane");
            // (before the wall, the corner ghosts are the wall's images of its ghosts; after it, its
            // images of the wall's)
            let at = if mirrored_first { 0 } else { 1 };
            model.planes.insert(at, plane);
        }
        let mut sim = Simulation::<D>::new(model).expect("valid model");
        if through {
            for x in &mut sim.model.particles.x[..sim.n_real] {
                x[1] -= 0.03;
            }
            sim.invalidate_lists();
        }
        let p0 = momentum(&sim);
        let scale = sim.momentum_scale();
        let (mut pressed, mut reflected) = (0.0_f64, 0);
        // (pressed into the wall, the blocks spring back hard: a few steps show the reflections)
        let steps = if through { 12 } else { 40 };
        for _ in 0..steps {
            sim.step().expect("step");
            pressed = pressed.max(sim.wall_loads()[0].normal_force());
            reflected += sim.half.reflected.len();
        }
        assert_eq!(reflected > 0, through, "{reflected} reflections");
        let load = sim.wall_loads()[0];
        assert!(pressed > 0.0, "the blocks never pressed on the wall");
        let gained = momentum(&sim) - p0;
        // along the wall's normal (y); with no other plane, every component
        let axes: &[usize] = if mirrored.is_some() { &[1] } else { &[0, 1] };
        for &a in axes {
            let miss = (gained[a] + load.impulse[a]).abs();
            assert!(
                miss < 1e-12 * scale,
                "{D}-D {iform:?}: axis {a}: body gained {:e}, wall took {:e}",
                gained[a],
                load.impulse[a]
            );
        }
        assert!(
            load.impulse[1] < 0.0,
            "the wall is pushed away from the body"
        );
    }

    #[test]
    fn the_wall_takes_the_impulse_the_body_gains() {
        let cases = [
            (None, false),
            (Some(true), false),
            (Some(false), false),
            (None, true),
        ];
        for (mirrored, through) in cases {
            // (a liquid pressed 3/5 of a spacing into the wall goes into tension as it springs back)
            let liquid = (!through).then_some(Fill::Liquid(40.0));
            for fill in [Some(Fill::Gas), liquid, Some(Fill::Solid)]
                .into_iter()
                .flatten()
            {
                balance::<2>(Iform::Standard, fill, mirrored, through);
                balance::<3>(Iform::Standard, fill, mirrored, through);
            }
            balance::<2>(Iform::StandardRenormalised, Fill::Solid, mirrored, through);
            balance::<2>(Iform::Fluid, Fill::Gas, mirrored, through);
        }
    }
}
