//! The gradient pass (renormalisation, velocity gradient, stress rates, viscous stress, artificial
//! stress) and the neighbourhood's averaged pressure of the artificial stress.

use rayon::prelude::*;

use super::pair_arrays::{distance, FluidArrays, Inverses, RowDistances};
use super::rates::{Rate, StressRate};
use super::Simulation;
use crate::exec::task_len;
use crate::exec::{for_chunks, slab_waves, SlabOut};
use crate::formulation::Iform;
use crate::kernel::Kernel;
use crate::memory::room_for;
use crate::neighbours::{RowBuf, Rows};
use crate::packed::{SymSliceMut, SymTensors};
use crate::types::Tensor;

/// The gradient pass's per-particle results besides the stress rates, for every particle and ghost
/// (ghosts take their source's, reflected): Cᵢ, the renormalisation of the kernel gradient (empty for the
/// plain forms, unless the half lists' pass sums M in it); Monaghan's artificial stress Rᵢ, packed (empty
/// without one), and whether each is not zero (a pair whose two are zero skips the artificial stress without
/// reading either tensor, as most pairs of a body in compression do); and how many particles of the last
/// pass fell back to the plain gradient.
#[derive(Debug, Default)]
pub(super) struct Gradients<const D: usize> {
    pub(super) corr: Vec<Tensor<D>>,
    pub(super) art: SymTensors<D>,
    pub(super) art_on: Vec<bool>,
    pub(super) fallbacks: usize,
}

/// Runs `f(i, corrᵢ, Rᵢ, rateᵢ)` for the particles `base..base + len` in parallel (in the chunks of
/// [`for_chunks`], of at least `min_len` particles), each output either of length `len` or empty (then its
/// slot is `None`; Rᵢ is packed), and returns the sum of what `f` returns.
pub(super) fn for_each_slot<const D: usize, F>(
    base: usize,
    len: usize,
    min_len: usize,
    out: (&mut [Tensor<D>], SymSliceMut<D>, &mut [StressRate<D>]),
    f: &F,
) -> usize
where
    F: Fn(usize, Option<&mut Tensor<D>>, Option<&mut [f64]>, Option<&mut StressRate<D>>) -> usize
        + Sync,
{
    let chunk =
        |base: usize,
         len: usize,
         (corr, mut art, rates): (&mut [Tensor<D>], SymSliceMut<D>, &mut [StressRate<D>])| {
            let (mut corr, mut rates, mut art) =
                (corr.iter_mut(), rates.iter_mut(), art.slots_mut());
            (base..base + len)
                .map(|i| f(i, corr.next(), art.next(), rates.next()))
                .sum()
        };
    for_chunks(base, len, min_len, out, &chunk)
}

impl<const D: usize, K: Kernel> Simulation<D, K> {
    /// The gradient pass, run when the model needs it (renormalised form, solids, `*MAT_NULL` MU, artificial
    /// stress). Per real particle i:
    /// - the renormalisation Cᵢ = Mᵢ⁻ᵀ, Mᵢ = Σⱼ (mⱼ/ρⱼ) (xⱼ − xᵢ) ⊗ ∇ᵢWᵢⱼ (IFORM 1/3/6; the plain gradient,
    ///   counted as a fallback, where det Mᵢ < [`crate::formulation::RENORMALISATION_MIN_DET`]);
    /// - the velocity gradient Lᵢ = Σⱼ (mⱼ/ρⱼ) (vⱼ − vᵢ) ⊗ Cᵢ∇ᵢWᵢⱼ, D = sym L, Ω = skew L;
    /// - solids: the stress rates Ṡ = 2G dev D + Ω S − S Ω and α̇ = Ω α − α Ω, and the effective strain rate;
    /// - `*MAT_NULL` MU: the viscous stress S = 2μ dev D (plane strain in 2-D);
    /// - the artificial stress Rᵢ of Monaghan (2000) from σᵢ = −pᵢ I + Sᵢ.
    ///
    /// Ghosts take R C Rᵀ, R S Rᵀ and R Rᵢ Rᵀ of their source (R the reflection that made them).
    pub(super) fn gradients(&mut self) {
        let n = self.n_real;
        let form = self.model.control.iform;
        let renorm = form.is_renormalised();
        if !(renorm || self.needs.solid || self.needs.viscous || self.needs.artificial) {
            return;
        }
        let symmetric = form.base() == Iform::Symmetric;
        let half = self.lists.cells.is_half();
        // the half lists' pass below sums M into `corr` and L₀ into the stress rates, and the averaged
        // pressure's sums into the rates when the model needs them (one sweep over the pairs for both)
        let accumulate = half && (renorm || self.needs.viscous);
        let fused = accumulate && self.needs.artificial;
        if self.needs.artificial && !fused {
            self.smoothed_pressure();
        }
        let list = self.lists.cells.exact();
        let p = &self.model.particles;
        let parts = &self.model.parts;
        let inv = &self.scratch.inv;
        let (inv_h, inv_rho) = (&inv.h, &inv.rho);
        let total = p.len();
        self.grad.corr.clear();
        if renorm || accumulate {
            room_for(&mut self.grad.corr, total);
            self.grad.corr.resize(total, Tensor::<D>::identity());
        }
        self.grad.art.clear();
        if self.needs.artificial {
            self.grad.art.room_for(total);
            self.grad.art.resize(total);
        }
        // 1/h of the kernel gradient of pair i, j as i sees it
        let inv_h_of = |i: usize, j: usize| {
            if symmetric {
                1.0 / (0.5 * (p.h[i] + p.h[j]))
            } else {
                inv_h[i]
            }
        };
        // M = Σ V (xⱼ − xᵢ) ⊗ ∇W and the plain velocity gradient L₀ = Σ V (vⱼ − vᵢ) ⊗ ∇W of viscous fluids
        // (their forces need it now) and of solids with the renormalised forms (along with M); the
        // renormalised gradient is L = L₀ Cᵀ. With the plain forms the pair loop sums the solids' L₀ itself:
        // their forces need only the stress they have.
        let needs_l_of = |i: usize| {
            let material = &parts[p.part[i]].material;
            if material.is_solid() {
                renorm
            } else {
                material.viscosity() > 0.0
            }
        };
        let sums = |i: usize| -> (Tensor<D>, Tensor<D>) {
            let mut m = Tensor::<D>::zeros();
            let mut l0 = Tensor::<D>::zeros();
            let needs_l = needs_l_of(i);
            if renorm || needs_l {
                let xi = p.x[i];
                let mut buf = RowBuf::default();
                let mut cursor = list.start(i);
                while let Some(row) = list.next_chunk(&mut cursor, &mut buf) {
                    for &j in row {
                        let j = j as usize;
                        let xij = xi - p.x[j];
                        let (r, inv_r) = distance(xij.norm_squared());
                        let grad = xij * K::dw_dr_over_r(r, inv_r, inv_h_of(i, j), D);
                        let gt = grad.transpose() * (p.mass[j] * inv_rho[j]);
                        if renorm {
                            m += (p.x[j] - xi) * gt;
                        }
                        if needs_l {
                            l0 += (p.v[j] - p.v[i]) * gt;
                        }
                    }
                }
            }
            (m, l0)
        };
        if accumulate {
            // half lists: each pair once, added to both, M into `corr` and L₀ into the stress rates' `ds`
            // until the per-particle pass below turns them into Cᵢ and the rates (j sees xⱼᵢ = −xᵢⱼ,
            // vⱼᵢ = −vᵢⱼ and its own gradient, ∇ⱼW = −xᵢⱼ W′(r, hⱼ)/r)
            // (both sums for every pair: a branch per sum in this loop costs more than the sum)
            let n_sums = |i: usize| renorm || needs_l_of(i);
            let slab =
                |s: usize,
                 base: usize,
                 (out_m, out_l, out_p): SlabOut<Tensor<D>, StressRate<D>, Rate<D>>| {
                    let a = FluidArrays::of(p, inv);
                    let mut buf = RowBuf::default();
                    let mut dist = RowDistances::default();
                    for i in self.lists.slabs[s]..self.lists.slabs[s + 1] {
                        let (xi, vi) = (a.x[i], a.v[i]);
                        // i's 1/h and gradient scale (the pair's mean h instead for the symmetric form)
                        let (inv_hi, gi) = (a.inv_h[i], a.g[i]);
                        let vol_i = a.mass[i] * a.inv_rho[i];
                        let (mut m, mut l0) = (Tensor::<D>::zeros(), Tensor::<D>::zeros());
                        let (mut p_sum, mut w_sum) = (0.0, 0.0);
                        let mut cursor = list.start(i);
                        while let Some(row) = list.next_chunk(&mut cursor, &mut buf) {
                            let (_, rs, inv_rs) = dist.fill(row, a.x, &xi);
                            for (&j, (&r, &inv_r)) in row.iter().zip(rs.iter().zip(inv_rs)) {
                                let j = j as usize;
                                if fused {
                                    // the averaged pressure's sums, as [`Self::smoothed_pressure`] takes
                                    // them (the same numbers, to the bit)
                                    let w = K::w_of_inv_h(r, 2.0 / (a.h[i] + a.h[j]), D);
                                    let own = (&mut p_sum, &mut w_sum);
                                    let theirs = (n, base, &mut *out_p);
                                    Self::pressure_pair(&a, (i, j), (vol_i, w), own, theirs);
                                }
                                let xij = xi - a.x[j];
                                let vij = vi - a.v[j];
                                let fi = if symmetric {
                                    K::dw_dr_over_r(r, inv_r, 1.0 / (0.5 * (a.h[i] + a.h[j])), D)
                                } else {
                                    K::dw_dr_over_r_scaled(r, inv_r, inv_hi, gi)
                                };
                                let gt = (xij * fi).transpose() * (a.mass[j] * a.inv_rho[j]);
                                m -= xij * gt;
                                l0 -= vij * gt;
                                if j < n && n_sums(j) {
                                    let fj = if symmetric {
                                        fi
                                    } else {
                                        K::dw_dr_over_r_scaled(r, inv_r, a.inv_h[j], a.g[j])
                                    };
                                    let gt_j = (xij * fj).transpose() * vol_i;
                                    out_m[j - base] -= xij * gt_j;
                                    out_l[j - base].ds -= vij * gt_j;
                                }
                            }
                        }
                        out_m[i - base] += m;
                        out_l[i - base].ds += l0;
                        if fused {
                            out_p[i - base].drho += p_sum;
                            out_p[i - base].de += w_sum;
                        }
                    }
                };
            self.grad.corr[..n].fill(Tensor::<D>::zeros());
            for r in self.stress_rates[..n].iter_mut() {
                r.ds = Tensor::<D>::zeros();
            }
            if fused {
                Self::begin_pressure_sums(p, inv, &mut self.rates[..n]);
            }
            slab_waves(
                &self.lists.slabs,
                n,
                self.threads.serial,
                (&mut self.grad.corr, &mut self.stress_rates, &mut self.rates),
                &slab,
            );
            if fused {
                Self::end_pressure_sums(&mut self.rates[..n]);
            }
        }
        let rates = &self.rates;
        // particle i's Cᵢ, Rᵢ, stress rates (the viscous stress for `*MAT_NULL` MU, moved to the particles
        // below; L₀ of solids with the renormalised forms; zero otherwise: the solids' rates come after the
        // pair loop) and whether its renormalisation fell back, from its sums
        let eval = |i: usize,
                    (m, l0): (Tensor<D>, Tensor<D>)|
         -> (Tensor<D>, Tensor<D>, StressRate<D>, bool) {
            let part = &parts[p.part[i]];
            let material = &part.material;
            let mu = material.viscosity();
            let needs_l = needs_l_of(i);
            let mut corr = Tensor::<D>::identity();
            let mut fallback = false;
            if renorm {
                match crate::formulation::renormalisation(&m) {
                    Some(c) => corr = c,
                    None => fallback = true,
                }
            }
            let mut s_out = Tensor::<D>::zeros();
            if needs_l && material.is_solid() {
                // L₀, for the stress rates after the pair loop
                s_out = l0;
            } else if needs_l {
                let l = if renorm { l0 * corr.transpose() } else { l0 };
                let d = (l + l.transpose()) * 0.5;
                s_out = crate::solid::deviator(&d) * (2.0 * mu);
            }
            let eps = part.section.artificial_stress;
            let art = if eps > 0.0 {
                // with the neighbourhood's pressure: see [`Self::smoothed_pressure`]
                let sigma =
                    p.deviatoric_stress(i) - Tensor::<D>::identity() * Self::p_bar(rates, i);
                crate::solid::artificial_stress(&sigma, p.rho[i], eps)
            } else {
                Tensor::<D>::zeros()
            };
            (
                corr,
                art,
                StressRate {
                    ds: s_out,
                    ..StressRate::default()
                },
                fallback,
            )
        };
        // written in place, into the outputs the model has (the half lists' sums are read from them first)
        let write = |i: usize,
                     c: Option<&mut Tensor<D>>,
                     a: Option<&mut [f64]>,
                     r: Option<&mut StressRate<D>>| {
            let summed = match (accumulate, c.as_deref(), r.as_deref()) {
                (true, Some(&m), Some(r)) => (m, r.ds),
                _ => sums(i),
            };
            let (corr, art, rate, fallback) = eval(i, summed);
            if let Some(c) = c {
                *c = corr;
            }
            if let Some(a) = a {
                crate::packed::pack(&art, a);
            }
            if let Some(r) = r {
                *r = rate;
            }
            fallback as usize
        };
        let rates_len = self.stress_rates.len().min(n);
        let corr_len = self.grad.corr.len().min(n);
        self.grad.fallbacks = for_each_slot(
            0,
            n,
            task_len(self.threads.serial, 512),
            (
                &mut self.grad.corr[..corr_len],
                self.grad.art.first_mut(n),
                &mut self.stress_rates[..rates_len],
            ),
            &write,
        );
        let p = &mut self.model.particles;
        if self.needs.viscous {
            for (i, rate) in self.stress_rates[..n].iter_mut().enumerate() {
                let material = &parts[p.part[i]].material;
                if !material.is_solid() && material.viscosity() > 0.0 {
                    p.s.set(i, &std::mem::replace(&mut rate.ds, Tensor::<D>::zeros()));
                }
            }
        }
        for (g, &src) in self.ghosts.of.iter().enumerate() {
            let r = self.ghosts.reflection[g];
            let k = n + g;
            if !self.grad.corr.is_empty() {
                self.grad.corr[k] = r * self.grad.corr[src] * r.transpose();
            }
            if !self.grad.art.is_empty() {
                self.grad
                    .art
                    .set(k, &(r * self.grad.art.get(src) * r.transpose()));
            }
            if parts[p.part[src]].material.viscosity() > 0.0 {
                p.s.set(k, &(r * p.s.get(src) * r.transpose()));
            }
        }
        self.grad.art_on.clear();
        if self.needs.artificial {
            room_for(&mut self.grad.art_on, total);
            self.grad.art_on.extend(self.grad.art.nonzero());
        }
    }

    /// The pressure the artificial stress of particle i is computed with: the Shepard average over i and its
    /// neighbours (ghosts included), p̄ᵢ = Σⱼ Vⱼ pⱼ Wᵢⱼ / Σⱼ Vⱼ Wᵢⱼ, with W at the pair's mean smoothing
    /// length (so that a pair weighs the same both ways), kept until the pair loop in the rates (see
    /// [`Self::p_bar`]).
    ///
    /// Monaghan's Rᵢ acts on the tensile principal stresses of σᵢ = −pᵢ I + Sᵢ. In a dense solid under
    /// impact the particle pressures scatter about their mean (a 1 % scatter of the density is 1.4 GPa in
    /// copper), so with pᵢ itself Rᵢ switches on and off from particle to particle in material that is in
    /// compression, and the time-varying repulsion pumps energy into the lattice: the copper Taylor bar's
    /// plastic work came out at 166 % of its kinetic energy. The averaged pressure keeps the remedy for
    /// tension on the scale of the kernel, which is what the tensile instability is, and leaves the
    /// particle-scale scatter alone (`validation/taylor_bar.md`).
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
