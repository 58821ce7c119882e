//! The scalar pair loops of plain fluids (stress −p I, plain kernel gradient, no artificial stress):
//! full lists gathered, or half lists slab by slab.

use std::marker::PhantomData;

use rayon::prelude::*;

use super::pair_arrays::{distance, FluidArrays, FluidSide, Inverses, RowDistances};
use super::pair_terms::{continuity_term, fluid_pair, fluid_viscosity};
use super::rates::Rate;
use super::Simulation;
use crate::exec::slab_waves;
use crate::exec::task_len;
use crate::extrema::larger;
use crate::formulation::Iform;
use crate::kernel::Kernel;
use crate::neighbours::{RowBuf, Rows, Within};
use crate::types::Vector;

/// What the half-pair loop of plain fluids reads.
pub(super) struct HalfPairs<'a, const D: usize, K: Kernel> {
    pub(super) p: &'a crate::particles::Particles<D>,
    pub(super) inv: &'a Inverses,
    pub(super) list: &'a crate::neighbours::NeighbourList,
    /// The test that narrows `list`, the Verlet lists, to the pairs within the support as the loop reads
    /// them; none when `list` holds exactly those pairs.
    pub(super) within: Option<Within<'a>>,
    pub(super) form: Iform,
    pub(super) visc: crate::monaghan_viscosity::MonaghanViscosity,
    pub(super) n: usize,
    pub(super) walls: bool,
    pub(super) ghosts: &'a super::ghosts::Ghosts<D>,
    pub(super) slabs: &'a [usize],
    pub(super) _kernel: PhantomData<K>,
}

impl<const D: usize, K: Kernel> HalfPairs<'_, D, K> {
    /// The pairs of slab `s`, whose first particle is `base`: `rates` and `counts` hold slabs s and s + 1.
    pub(super) fn slab(&self, s: usize, base: usize, rates: &mut [Rate<D>], counts: &mut [u32]) {
        // (a copy of the loop that tests the candidates, and one that reads exact lists)
        match self.within {
            Some(within) => self.slab_forms::<true>(s, base, (rates, counts), within),
            None => {
                let none = Within::new(0.0, &[]);
                self.slab_forms::<false>(s, base, (rates, counts), none)
            }
        }
    }

    /// [`Self::slab`], testing each candidate with `within` if `TESTS`.
    #[inline(always)]
    pub(super) fn slab_forms<const TESTS: bool>(
        &self,
        s: usize,
        base: usize,
        out: (&mut [Rate<D>], &mut [u32]),
        within: Within,
    ) {
        // one copy of the loop for each form and for walls or none (as the general loop's), so that none of
        // them tests either per pair
        let fixed = |form, walls| Self {
            form,
            walls,
            ..*self
        };
        let (sym, fluid, standard) = (Iform::Symmetric, Iform::Fluid, Iform::Standard);
        let w = within;
        match (self.form, self.walls) {
            (Iform::Symmetric, false) => fixed(sym, false).slab_of::<TESTS>(s, base, out, w),
            (Iform::Symmetric, true) => fixed(sym, true).slab_of::<TESTS>(s, base, out, w),
            (Iform::Fluid, false) => fixed(fluid, false).slab_of::<TESTS>(s, base, out, w),
            (Iform::Fluid, true) => fixed(fluid, true).slab_of::<TESTS>(s, base, out, w),
            (_, false) => fixed(standard, false).slab_of::<TESTS>(s, base, out, w),
            (_, true) => fixed(standard, true).slab_of::<TESTS>(s, base, out, w),
        }
    }

    /// [`Self::slab`], for one form.
    #[inline(always)]
    pub(super) fn slab_of<const TESTS: bool>(
        &self,
        s: usize,
        base: usize,
        (rates, counts): (&mut [Rate<D>], &mut [u32]),
        within: Within,
    ) {
        let p = FluidArrays::of(self.p, self.inv);
        let within = if TESTS { within.cut(p.x.len()) } else { within };
        let (form, visc, n) = (self.form, self.visc, self.n);
        let mut buf = RowBuf::default();
        let mut dist = RowDistances::default();
        for i in self.slabs[s]..self.slabs[s + 1] {
            let me = FluidSide::of(&p, i);
            let (mi, rhoi, ci) = (p.mass[i], p.rho[i], p.c[i]);
            let mut a = Vector::<D>::zeros();
            let mut drho = 0.0;
            let mut de = 0.0;
            let mut div_v = 0.0;
            let mut mu_max: f64 = 0.0;
            let mut count = 0;
            let off_walls = self.ghosts.off_walls.get(i).copied().unwrap_or(0);
            let mut cursor = self.list.start(i);
            while let Some(row) = self.list.next_chunk(&mut cursor, &mut buf) {
                let (r2s, rs, inv_rs) = dist.fill(row, p.x, &me.x);
                for (&j, ((&r2, &r), &inv_r)) in row.iter().zip(r2s.iter().zip(rs).zip(inv_rs)) {
                    let j = j as usize;
                    if TESTS && !within.admits(p.h, me.h, j, r2) {
                        continue;
                    }
                    count += 1;
                    let t = fluid_pair::<K, D>(form, &me, &p, j, (r2, r, inv_r));
                    // the pressure scalar, the same for both particles (each times the other's mass)
                    let sp = t.qi * t.fi + t.qj * t.fj;
                    // a ghost is one-sided, with the rigid wall's rule
                    let pulls_to_wall = self.walls
                        && j >= n
                        && self.ghosts.wall[j - n].is_some_and(|w| sp * t.xij.dot(&w) < 0.0);
                    if pulls_to_wall && self.ghosts.left(off_walls, j - n) {
                        continue;
                    }
                    let (mut visc_term, mut mu) = (0.0, 0.0);
                    if t.vr < 0.0 {
                        let (pi, m) = fluid_viscosity(&visc, &t, (ci, p.c[j]), (rhoi, p.rho[j]));
                        visc_term = 0.5 * (t.fi + t.fj) * pi;
                        mu = m.abs();
                    }
                    mu_max = larger(mu_max, mu);
                    let mut scale = 0.0;
                    if !pulls_to_wall {
                        scale = sp * t.mj;
                        de -= t.mj * t.qi * t.fi * t.vr;
                    }
                    drho += continuity_term(form, rhoi, t.mj, t.inv_rhoj, t.fi * t.vr);
                    div_v -= t.mj * t.inv_rhoj * (t.fi * t.vr);
                    scale -= visc_term * t.mj;
                    de += 0.5 * t.mj * visc_term * t.vr;
                    a += t.xij * scale;
                    if j < n {
                        // j sees xⱼᵢ = −xᵢⱼ and the same vᵢⱼ · xᵢⱼ
                        let inv_rhoi = me.inv_rho;
                        let rj = &mut rates[j - base];
                        let scale_j = sp * mi - visc_term * mi;
                        rj.a -= t.xij * scale_j;
                        rj.de += 0.5 * mi * visc_term * t.vr - mi * t.qj * t.fj * t.vr;
                        rj.drho += continuity_term(form, p.rho[j], mi, inv_rhoi, t.fj * t.vr);
                        rj.div_v -= mi * inv_rhoi * (t.fj * t.vr);
                        rj.mu_max = larger(rj.mu_max, mu);
                        counts[j - base] += 1;
                    }
                }
            }
            rates[i - base].accumulate(&Rate {
                a,
                drho,
                de,
                div_v,
                mu_max,
            });
            counts[i - base] += count;
        }
    }
}

impl<const D: usize, K: Kernel> Simulation<D, K> {
    /// The pair loop of [`Self::interactions`] for the commonest model: stress −p I only, the plain kernel
    /// gradient (IFORM 0, 2, 5) and no artificial stress. Every pair vector is then xᵢⱼ times a scalar
    /// (∇ᵢWᵢⱼ = xᵢⱼ Fᵢ with Fᵢ = W′(r, hᵢ)/r), so the loop works on scalars and multiplies by xᵢⱼ once per
    /// sum: the same terms as the general loop, equal to round-off.
    pub(super) fn interactions_plain_fluid(&mut self) {
        // the evaluation's inverses (filled before the gradient pass)
        let (particles, inv) = (&self.model.particles, &self.scratch.inv);
        let list = self.lists.cells.exact();
        let form = self.model.control.iform.base();
        let visc = self.model.control.viscosity;
        let gravity = self.model.gravity_at(self.time);
        let n = self.n_real;
        let walls = self.needs.walls;
        let ghosts = &self.ghosts;
        self.rates[..n]
            .par_iter_mut()
            .with_min_len(task_len(self.threads.serial, 256))
            .enumerate()
            .for_each_init(RowBuf::default, |buf, (i, out)| {
                let p = FluidArrays::of(particles, inv);
                let me = FluidSide::of(&p, i);
                let (rhoi, ci) = (p.rho[i], p.c[i]);
                let off_walls = ghosts.off_walls.get(i).copied().unwrap_or(0);
                // a = Σ xᵢⱼ × (the pair's pressure and viscous scalar)
                let mut a = Vector::<D>::zeros();
                let mut drho = 0.0;
                let mut de = 0.0;
                let mut div_v = 0.0;
                let mut mu_max: f64 = 0.0;
                let mut cursor = list.start(i);
                while let Some(row) = list.next_chunk(&mut cursor, buf) {
                    for &j in row {
                        let j = j as usize;
                        let r2 = (me.x - p.x[j]).norm_squared();
                        let (r, inv_r) = distance(r2);
                        let t = fluid_pair::<K, D>(form, &me, &p, j, (r2, r, inv_r));
                        let s = t.qi * t.fi + t.qj * t.fj;
                        let pulls_to_wall = walls
                            && j >= n
                            && ghosts.wall[j - n].is_some_and(|w| s * t.xij.dot(&w) < 0.0);
                        if pulls_to_wall && ghosts.left(off_walls, j - n) {
                            continue;
                        }
                        let mut scale = 0.0;
                        if !pulls_to_wall {
                            scale = s * t.mj;
                            de -= t.mj * t.qi * t.fi * t.vr;
                        }
                        let vg = t.fi * t.vr;
                        drho += continuity_term(form, rhoi, t.mj, t.inv_rhoj, vg);
                        div_v -= t.mj * t.inv_rhoj * vg;
                        if t.vr < 0.0 {
                            let (pi, mu) =
                                fluid_viscosity(&visc, &t, (ci, p.c[j]), (rhoi, p.rho[j]));
                            let f_bar = 0.5 * (t.fi + t.fj);
                            scale -= f_bar * t.mj * pi;
                            de += 0.5 * t.mj * pi * f_bar * t.vr;
                            mu_max = larger(mu_max, mu.abs());
                        }
                        a += t.xij * scale;
                    }
                }
                out.a = a + gravity;
                out.drho = drho;
                out.de = de;
                out.div_v = div_v;
                out.mu_max = mu_max;
            });
    }

    /// [`Self::interactions_plain_fluid`] with each pair of real particles evaluated once, from its lower
    /// index, and added to both (the pair terms of j are those of i with the two swapped; ghosts stay
    /// one-sided), slab by slab as [`slab_waves`] runs them.
    pub(super) fn interactions_plain_fluid_half(&mut self) {
        let n = self.n_real;
        self.start_half_pass();
        let mut counts = std::mem::take(&mut self.model.particles.neighbours);
        let p = &self.model.particles;
        // the Verlet lists, narrowed pair by pair (also where exact lists were refined for other passes:
        // the same pairs in the same order, and the loop then reads plain slices), or the built lists,
        // which are exact without a skin
        let (list, within) = match self.lists.cells.candidates() {
            Some(candidates) => (
                candidates,
                Some(Within::new(K::SUPPORT, &self.lists.interacts)),
            ),
            None => (self.lists.cells.built_lists(), None),
        };
        let pass = HalfPairs::<D, K> {
            p,
            inv: &self.scratch.inv,
            list,
            within,
            form: self.model.control.iform.base(),
            visc: self.model.control.viscosity,
            n,
            walls: self.needs.walls,
            ghosts: &self.ghosts,
            slabs: &self.lists.slabs,
            _kernel: PhantomData,
        };
        let mut none = vec![(); n];
        slab_waves(
            &self.lists.slabs,
            n,
            self.threads.serial,
            (&mut self.rates, &mut counts, &mut none),
            &|s, base, (rates, counts, _)| pass.slab(s, base, rates, counts),
        );
        self.model.particles.neighbours = counts;
        self.add_gravity();
    }
}
