//! The Verlet neighbour lists: when they are rebuilt (skin used up), built and refined to the exact
//! pairs.

use super::{Simulation, DEFAULT_SKIN_FRACTION};
use crate::exec::SLAB_MIN;
use crate::extrema::larger;
use crate::formulation::DensityUpdate;
use crate::kernel::Kernel;
use crate::memory::room_for;
use crate::neighbours::CellList;
use crate::types::Vector;

/// The neighbour lists and when to rebuild them.
#[derive(Debug)]
pub(super) struct VerletLists<const D: usize> {
    /// The cell list and the lists it built.
    pub(super) cells: CellList<D>,
    /// The skin as a fraction of the largest support radius, and the skin of the current lists (absolute).
    pub(super) skin_fraction: f64,
    pub(super) skin: f64,
    /// Builds so far.
    pub(super) builds: u64,
    /// The positions and smoothing lengths of the real particles when the lists were built (empty: no lists
    /// to reuse). `built` is false when the lists must be rebuilt from those saved positions (a resumed run).
    pub(super) x: Vec<Vector<D>>,
    pub(super) h: Vec<f64>,
    pub(super) built: bool,
    /// Whether each particle and ghost takes part in the pairs (the reals and the ghosts in range).
    pub(super) interacts: Vec<bool>,
    /// Whether an evaluation whose only pass over the lists is the plain-fluid half loop skips refining the
    /// exact lists (see [`Simulation::loop_narrows`]). That loop narrows the Verlet lists itself either way
    /// (the exact lists mark the same pairs in the same order), so the results are the same to the bit. On
    /// by default; off for the tests that compare the two.
    pub(super) narrow_in_loop: bool,
    /// Whether the current evaluation's pair loop narrows the Verlet lists (no exact lists refined).
    pub(super) narrowing: bool,
    /// Half-pair evaluation (the lists hold each pair of reals once when `cells.is_half()`): the slabs of
    /// the last build's lists (empty for full lists).
    pub(super) slabs: Vec<usize>,
}

impl<const D: usize> VerletLists<D> {
    /// No lists yet, on `cells`, with the default skin.
    pub(super) fn new(cells: CellList<D>) -> Self {
        Self {
            cells,
            skin_fraction: DEFAULT_SKIN_FRACTION,
            skin: 0.0,
            builds: 0,
            x: Vec::new(),
            h: Vec::new(),
            built: false,
            interacts: Vec::new(),
            narrow_in_loop: true,
            narrowing: false,
            slabs: Vec::new(),
        }
    }
}

impl<const D: usize, K: Kernel> Simulation<D, K> {
    /// Sets the Verlet skin of the neighbour lists as a fraction of the largest support radius (default
    /// [`super::DEFAULT_SKIN_FRACTION`]; 0 rebuilds the lists at every evaluation). The lists then hold every pair
    /// within the support plus the skin and are rebuilt once the particles have moved (or their smoothing
    /// lengths grown) by more than the skin allows; at every evaluation they are narrowed to the pairs within
    /// the support (refined to exact lists, or tested pair by pair in the plain-fluid half loop), so the
    /// results are those of lists rebuilt at every step up to round-off (the summation order differs).
    pub fn set_neighbour_skin(&mut self, fraction: f64) {
        self.lists.skin_fraction = if fraction.is_finite() {
            fraction.max(0.0)
        } else {
            0.0
        };
        self.invalidate_lists();
    }

    /// The lists must be rebuilt at the next evaluation (particles renumbered, deactivated or restored).
    pub(super) fn invalidate_lists(&mut self) {
        self.lists.built = false;
        self.lists.x.clear();
        self.lists.h.clear();
        self.lists.slabs.clear();
    }

    /// Whether the pair loops evaluate each pair of real particles once (Newton's third law, pair by
    /// pair): with the density from the continuity equation (the summation reads full lists).
    pub(super) fn halves_pairs(&self) -> bool {
        self.model.control.density != DensityUpdate::Summation
    }

    /// Whether the model takes the scalar pair loop ([`Self::interactions_plain_fluid`]).
    pub(super) fn scalar_pair_loop(&self) -> bool {
        !(self.needs.solid
            || self.needs.viscous
            || self.model.control.iform.is_renormalised()
            || self.needs.artificial)
    }

    /// Whether the pair loop of an evaluation (`interacting` or not) tests the Verlet lists' candidates
    /// itself rather than reading refined exact lists: the plain-fluid half loop, the only pass that reads
    /// lists in its models, with lists that have a skin. It reads the candidates once, which a refinement
    /// would read and copy first, and needs no exact lists (the hoop terms of an axisymmetric model read
    /// them).
    pub(super) fn loop_narrows(&self, interacting: bool) -> bool {
        interacting
            && !self.axis.on
            && self.lists.narrow_in_loop
            && self.lists.cells.is_half()
            && self.scalar_pair_loop()
            && self.lists.cells.candidates().is_some()
    }

    /// Which particles and ghosts take part in the pairs: every real, and the ghosts in range.
    pub(super) fn fill_interacts(&mut self) {
        let n = self.n_real;
        self.lists.interacts.clear();
        room_for(&mut self.lists.interacts, n + self.ghosts.live.len());
        self.lists.interacts.resize(n, true);
        self.lists.interacts.extend_from_slice(&self.ghosts.live);
    }

    /// Refines the Verlet lists to the exact lists of the current positions (half lists if they are).
    pub(super) fn refine_lists(&mut self) {
        self.fill_interacts();
        let p = &self.model.particles;
        self.lists
            .cells
            .refine(&p.x, &p.h, K::SUPPORT, &self.lists.interacts);
    }

    /// The largest displacement of an active real particle since the lists were built, and the largest
    /// growth of a smoothing length.
    pub(super) fn list_drift(&self) -> (f64, f64) {
        let p = &self.model.particles;
        let mut d2: f64 = 0.0;
        let mut dh: f64 = 0.0;
        let n = self.n_real.min(self.lists.x.len()).min(self.lists.h.len());
        let (x, h, active) = (&p.x[..n], &p.h[..n], &p.active[..n]);
        let (list_x, list_h) = (&self.lists.x[..n], &self.lists.h[..n]);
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
        if self.lists.x.len() != self.n_real || self.lists.skin <= 0.0 {
            return true;
        }
        let (d, dh) = self.list_drift();
        2.0 * (d + lookahead) + K::SUPPORT * dh >= self.lists.skin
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
        self.lists.builds
    }

    /// Builds the neighbour lists of the real particles among all particles and ghosts, with `skin`; half
    /// lists (each pair of reals once) with their slabs if `half`.
    pub(super) fn build_lists(&mut self, skin: f64, half: bool) {
        self.lists.builds += 1;
        let n = self.n_real;
        let control = &self.model.control;
        let p = &self.model.particles;
        let parts_interact = control.parts_interact;
        let active = &p.active;
        let part = &p.part;
        self.lists.cells.set_skin(skin);
        self.lists.cells.set_half(half);
        // the filter costs a call per pair: skip it when it would keep every pair
        let one_part = part
            .first()
            .is_none_or(|&first| part.iter().all(|&q| q == first));
        if active.iter().all(|&a| a) && (parts_interact || one_part) {
            self.lists.cells.build_all(&p.x, &p.h, K::SUPPORT, n);
        } else {
            self.lists.cells.build(&p.x, &p.h, K::SUPPORT, n, |i, j| {
                active[i] && active[j] && (parts_interact || part[i] == part[j])
            });
        }
        if self.lists.cells.is_half() {
            self.lists
                .cells
                .built_lists()
                .slabs(n, SLAB_MIN, &mut self.lists.slabs);
        } else {
            self.lists.slabs.clear();
        }
    }
}
