//! The neighbourhood's averaged pressure that Monaghan's artificial stress is computed with, and the pair
//! terms of its sums that both the sweep of its own and the gradient pass's add.

use rayon::prelude::*;

use super::pair_arrays::{FluidArrays, Inverses, RowDistances};
use super::rates::Rate;
use super::Simulation;
use crate::exec::{slab_waves, task_len, SlabOut};
use crate::kernel::Kernel;
use crate::neighbours::{RowBuf, Rows};

impl<const D: usize, K: Kernel> Simulation<D, K> {
    /// The pressure the artificial stress of particle i is computed with: the Shepard average over i and its
    /// neighbours (ghosts included), p̄ᵢ = Σⱼ Vⱼ pⱼ Wᵢⱼ / Σⱼ Vⱼ Wᵢⱼ, with W at the pair's mean smoothing
    /// length (so that a pair weighs the same both ways), kept until the pair loop in the rates (see
    /// [`Self::p_bar`]).
    ///
    /// Monaghan's Rᵢ acts on the tensile principal stresses of σᵢ = −pᵢ I + Sᵢ. In a dense solid under
    /// impact the particle pressures scatter about their mean (a 1 % scatter of the density is 1.4 GPa in
    /// copper), so with pᵢ itself Rᵢ switches on and off from particle to particle in material that is in
    /// compression, and the time-varying repulsion pumps energy into the lattice (the copper Taylor bar's
    /// plastic work: `validation/taylor_bar.md`). The averaged pressure keeps the remedy for tension on the
    /// scale of the kernel, which is what the tensile instability is, and leaves the particle-scale scatter
    /// alone.
    pub(super) fn smoothed_pressure(&mut self) {
        let n = self.n_real;
        let p = &self.model.particles;
        let (inv, list) = (&self.scratch.inv, self.lists.cells.exact());
        let inv_rho = &inv.rho;
        // the sums in the rates' `drho` (Σⱼ Vⱼ pⱼ Wᵢⱼ) and `de` (Σⱼ Vⱼ Wᵢⱼ), which hold nothing until the pair
        // loop writes them: see [`Self::p_bar`]
        let mut sums = std::mem::take(&mut self.rates);
        Self::begin_pressure_sums(p, inv, &mut sums[..n]);
        // W of each pair at the mean smoothing length, from r and 1/h̄ (the row's, see
        // [`RowDistances::fill_mean_h`]: no division in the pair's own chain)
        if self.lists.cells.is_half() {
            // each pair once, added to both (a ghost's sums are not needed)
            let slab = |s: usize, base: usize, (sums, _, _): SlabOut<Rate<D>, (), ()>| {
                // (cut to one length: one bounds check on j for every array)
                let q = FluidArrays::of(p, inv);
                let mut buf = RowBuf::default();
                let mut dist = RowDistances::default();
                for i in self.lists.slabs[s]..self.lists.slabs[s + 1] {
                    let vol_i = q.mass[i] * q.inv_rho[i];
                    let (mut a, mut b) = (0.0, 0.0);
                    let mut cursor = list.start(i);
                    while let Some(row) = list.next_chunk(&mut cursor, &mut buf) {
                        let (rs, inv_hs) = dist.fill_mean_h(row, (q.x, q.h), (&q.x[i], q.h[i]));
                        for (&j, (&r, &inv_h)) in row.iter().zip(rs.iter().zip(inv_hs)) {
                            let j = j as usize;
                            let w = K::w_of_inv_h(r, inv_h, D);
                            let theirs = (n, base, &mut *sums);
                            Self::pressure_pair(&q, (i, j), (vol_i, w), (&mut a, &mut b), theirs);
                        }
                    }
                    sums[i - base].drho += a;
                    sums[i - base].de += b;
                }
            };
            let (mut none_b, mut none_c) = (vec![(); n], vec![(); n]);
            slab_waves(
                &self.lists.slabs,
                n,
                self.threads.serial,
                (&mut sums, &mut none_b, &mut none_c),
                &slab,
            );
        } else {
            sums[..n]
                .par_iter_mut()
                .with_min_len(task_len(self.threads.serial, 256))
                .enumerate()
                .for_each_init(Default::default, |(buf, dist), (i, r)| {
                    let mut cursor = list.start(i);
                    while let Some(row) = list.next_chunk(&mut cursor, buf) {
                        let dist: &mut RowDistances = dist;
                        let (rs, inv_hs) = dist.fill_mean_h(row, (&p.x, &p.h), (&p.x[i], p.h[i]));
                        for (&j, (&rij, &inv_h)) in row.iter().zip(rs.iter().zip(inv_hs)) {
                            let j = j as usize;
                            let vw = p.mass[j] * inv_rho[j] * K::w_of_inv_h(rij, inv_h, D);
                            r.drho += vw * p.p[j];
                            r.de += vw;
                        }
                    }
                });
        }
        Self::end_pressure_sums(&mut sums[..n]);
        self.rates = sums;
    }

    /// Pair i, j's terms of the averaged pressure's sums over half lists, from i's volume `vol_i` and the
    /// pair's W: Vⱼ pⱼ W and Vⱼ W into i's running sums `own`, and, when j is real (below `n`), Vᵢ pᵢ W and
    /// Vᵢ W into j's `drho` and `de` in `sums`, which start at particle `base`. Both passes that take the
    /// sums (their own sweep, or the gradient pass's) add them here, so they give the same numbers.
    #[inline(always)]
    pub(super) fn pressure_pair(
        q: &FluidArrays<D>,
        (i, j): (usize, usize),
        (vol_i, w): (f64, f64),
        (p_sum, w_sum): (&mut f64, &mut f64),
        (n, base, sums): (usize, usize, &mut [Rate<D>]),
    ) {
        let vw = q.mass[j] * q.inv_rho[j] * w;
        *p_sum += vw * q.p[j];
        *w_sum += vw;
        if j < n {
            let sj = &mut sums[j - base];
            sj.drho += vol_i * w * q.p[i];
            sj.de += vol_i * w;
        }
    }

    /// The averaged pressure's sums of [`Self::smoothed_pressure`] started with each particle's own weight:
    /// `drho` = Vᵢ pᵢ W(0, hᵢ) and `de` = Vᵢ W(0, hᵢ) for the real particles `sums` holds.
    pub(super) fn begin_pressure_sums(
        p: &crate::particles::Particles<D>,
        inv: &Inverses,
        sums: &mut [Rate<D>],
    ) {
        for (i, r) in sums.iter_mut().enumerate() {
            let own = p.mass[i] * inv.rho[i] * K::w(0.0, p.h[i], D);
            r.drho = own * p.p[i];
            r.de = own;
        }
    }

    /// p̄ᵢ = Σⱼ Vⱼ pⱼ Wᵢⱼ / Σⱼ Vⱼ Wᵢⱼ from the finished sums, into `drho` (the weight includes i's own, which
    /// is positive).
    pub(super) fn end_pressure_sums(sums: &mut [Rate<D>]) {
        for r in sums.iter_mut() {
            r.drho /= r.de;
        }
    }

    /// p̄ᵢ of [`Self::smoothed_pressure`], between it and the pair loop (which overwrites the rates it is
    /// kept in).
    #[inline]
    pub(super) fn p_bar(rates: &[Rate<D>], i: usize) -> f64 {
        rates[i].drho
    }
}
