//! The Verlet neighbour lists: when they are rebuilt (skin used up), built and refined to the exact
//! pairs.

use super::Simulation;
use crate::exec::SLAB_MIN;
use crate::extrema::larger;
use crate::formulation::DensityUpdate;
use crate::kernel::Kernel;
use crate::memory::room_for;

impl<const D: usize, K: Kernel> Simulation<D, K> {
    /// Sets the Verlet skin of the neighbour lists as a fraction of the largest support radius (default
    /// [`super::DEFAULT_SKIN_FRACTION`]; 0 rebuilds the lists at every evaluation). The lists then hold every pair
    /// within the support plus the skin and are rebuilt once the particles have moved (or their smoothing
    /// lengths grown) by more than the skin allows; at every evaluation they are narrowed to the pairs within
    /// the support (refined to exact lists, or tested pair by pair in the plain-fluid half loop), so the
    /// results are those of lists rebuilt at every step up to round-off (the summation order differs).
    pub fn set_neighbour_skin(&mut self, fraction: f64) {
        self.skin_fraction = if fraction.is_finite() {
            fraction.max(0.0)
        } else {
            0.0
        };
        self.invalidate_lists();
    }

    /// The lists must be rebuilt at the next evaluation (particles renumbered, deactivated or restored).
    pub(super) fn invalidate_lists(&mut self) {
        self.lists_built = false;
        self.list_x.clear();
        self.list_h.clear();
        self.slabs.clear();
    }

    /// Whether the pair loops evaluate each pair of real particles once (Newton's third law, pair by
    /// pair): with the density from the continuity equation (the summation reads full lists).
    pub(super) fn halves_pairs(&self) -> bool {
        self.model.control.density != DensityUpdate::Summation
    }

    /// Whether the model takes the scalar pair loop ([`Self::interactions_plain_fluid`]).
    pub(super) fn scalar_pair_loop(&self) -> bool {
        !(self.solid
            || self.viscous
            || self.model.control.iform.is_renormalised()
            || self.artificial)
    }

    /// Whether the pair loop of an evaluation (`interacting` or not) tests the Verlet lists' candidates
    /// itself rather than reading refined exact lists: the plain-fluid half loop, the only pass that reads
    /// lists in its models, with lists that have a skin. It reads the candidates once, which a refinement
    /// would read and copy first, and needs no exact lists.
    pub(super) fn loop_narrows(&self, interacting: bool) -> bool {
        interacting
            && self.narrow_in_loop
            && self.cells.is_half()
            && self.scalar_pair_loop()
            && self.cells.candidates().is_some()
    }

    /// Which particles and ghosts take part in the pairs: every real, and the ghosts in range.
    pub(super) fn fill_interacts(&mut self) {
        let n = self.n_real;
        self.interacts.clear();
        room_for(&mut self.interacts, n + self.ghost_live.len());
        self.interacts.resize(n, true);
        self.interacts.extend_from_slice(&self.ghost_live);
    }

    /// Refines the Verlet lists to the exact lists of the current positions (half lists if they are).
    pub(super) fn refine_lists(&mut self) {
        self.fill_interacts();
        let p = &self.model.particles;
        self.cells.refine(&p.x, &p.h, K::SUPPORT, &self.interacts);
    }

    /// The largest displacement of an active real particle since the lists were built, and the largest
    /// growth of a smoothing length.
    pub(super) fn list_drift(&self) -> (f64, f64) {
        let p = &self.model.particles;
        let mut d2: f64 = 0.0;
        let mut dh: f64 = 0.0;
        let n = self.n_real.min(self.list_x.len()).min(self.list_h.len());
        let (x, h, active) = (&p.x[..n], &p.h[..n], &p.active[..n]);
        let (list_x, list_h) = (&self.list_x[..n], &self.list_h[..n]);
        for i in 0..n {
            if active[i] {
                d2 = larger(d2, (x[i] - list_x[i]).norm_squared());
                dh = larger(dh, h[i] - list_h[i]);
            }
        }
        (d2.sqrt(), dh)
    }

    /// Whether the lists may miss a pair now: a pair within the support now was within the support plus the
    /// skin when the lists were built as long as 2 · (largest displacement) + SUPPORT · (largest growth of h)
    /// stays below the skin.
    pub(super) fn lists_stale(&self) -> bool {
        self.skin_used_up(0.0)
    }

    /// Whether 2 · (largest displacement + `lookahead`) + SUPPORT · (largest growth of h) reaches the skin (or
    /// there are no lists to reuse).
    pub(super) fn skin_used_up(&self, lookahead: f64) -> bool {
        if self.list_x.len() != self.n_real || self.list_skin <= 0.0 {
            return true;
        }
        let (d, dh) = self.list_drift();
        2.0 * (d + lookahead) + K::SUPPORT * dh >= self.list_skin
    }

    /// Whether the lists will (probably) be rebuilt in the coming step: stale already, or within twice the
    /// coming step's largest displacement of it. Sorting by cell waits for this, since it discards the lists.
    pub(super) fn rebuild_due_soon(&self) -> bool {
        let p = &self.model.particles;
        let v_max = (0..self.n_real)
            .filter(|&i| p.active[i])
            .map(|i| p.v[i].norm())
            .fold(0.0_f64, f64::max);
        // (stale already implies this: the lookahead only adds)
        self.skin_used_up(2.0 * v_max * self.dt)
    }

    /// How many times the neighbour lists have been built (the lists are reused between builds).
    pub fn neighbour_builds(&self) -> u64 {
        self.list_builds
    }

    /// Builds the neighbour lists of the real particles among all particles and ghosts, with `skin`; half
    /// lists (each pair of reals once) with their slabs if `half`.
    pub(super) fn build_lists(&mut self, skin: f64, half: bool) {
        self.list_builds += 1;
        let n = self.n_real;
        let control = &self.model.control;
        let p = &self.model.particles;
        let parts_interact = control.parts_interact;
        let active = &p.active;
        let part = &p.part;
        self.cells.set_skin(skin);
        self.cells.set_half(half);
        // the filter costs a call per pair: skip it when it would keep every pair
        let one_part = part
            .first()
            .is_none_or(|&first| part.iter().all(|&q| q == first));
        if active.iter().all(|&a| a) && (parts_interact || one_part) {
            self.cells.build_all(&p.x, &p.h, K::SUPPORT, n);
        } else {
            self.cells.build(&p.x, &p.h, K::SUPPORT, n, |i, j| {
                active[i] && active[j] && (parts_interact || part[i] == part[j])
            });
        }
        if self.cells.is_half() {
            self.cells.built_lists().slabs(n, SLAB_MIN, &mut self.slabs);
        } else {
            self.slabs.clear();
        }
    }
}
