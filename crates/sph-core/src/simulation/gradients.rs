//! The gradient pass (renormalisation, velocity gradient, stress rates, viscous stress, artificial
//! stress) and the neighbourhood's averaged pressure of the artificial stress.

use std::marker::PhantomData;

use super::pair_arrays::{distance, FluidArrays, Inverses, RowDistances};
use super::rates::{Rate, StressRate};
use super::Simulation;
use crate::exec::task_len;
use crate::exec::{for_chunks, slab_waves, SlabOut};
use crate::formulation::Iform;
use crate::kernel::Kernel;
use crate::memory::room_for;
use crate::model::{ArtificialStressPressure, Part, ViscousTerm};
use crate::neighbours::{Exact, RowBuf, Rows};
use crate::packed::{SymSliceMut, SymTensors};
use crate::particles::Particles;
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
        // (Morris's viscous term is a pair term of the rates: it needs no viscous stress)
        let viscous_stress =
            self.needs.viscous && self.model.control.viscous_term == ViscousTerm::Stress;
        if !(renorm || self.needs.solid || viscous_stress || self.needs.artificial) {
            return;
        }
        // the half lists' pass below sums M into `corr` and L₀ into the stress rates, and the averaged
        // pressure's sums into the rates when the model needs them (one sweep over the pairs for both)
        let accumulate = self.lists.cells.is_half() && (renorm || viscous_stress);
        let fused = accumulate && self.needs.artificial;
        if self.needs.artificial && !fused {
            self.smoothed_pressure();
        }
        self.size_gradient_outputs(renorm || accumulate);
        let pass = GradientPass::<D, K> {
            p: &self.model.particles,
            parts: &self.model.parts,
            inv: &self.scratch.inv,
            list: self.lists.cells.exact(),
            slabs: &self.lists.slabs,
            n,
            renorm,
            symmetric: form.base() == Iform::Symmetric,
            fused,
            viscous_stress,
            _kernel: PhantomData,
        };
        if accumulate {
            self.grad.corr[..n].fill(Tensor::<D>::zeros());
            for r in self.stress_rates[..n].iter_mut() {
                r.ds = Tensor::<D>::zeros();
            }
            if fused {
                Self::begin_pressure_sums(pass.p, pass.inv, &mut self.rates[..n]);
            }
            let slab = |s: usize, base: usize, out: SlabOut<Tensor<D>, StressRate<D>, Rate<D>>| {
                pass.half_slab(s, base, out)
            };
            let out = (
                &mut self.grad.corr[..],
                &mut self.stress_rates[..],
                &mut self.rates[..],
            );
            slab_waves(pass.slabs, n, self.threads.serial, out, &slab);
            if fused {
                Self::end_pressure_sums(&mut self.rates[..n]);
            }
        }
        let rates = &self.rates;
        // written in place, into the outputs the model has (the half lists' sums are read from them first)
        let write = |i: usize,
                     c: Option<&mut Tensor<D>>,
                     a: Option<&mut [f64]>,
                     r: Option<&mut StressRate<D>>| {
            let summed = match (accumulate, c.as_deref(), r.as_deref()) {
                (true, Some(&m), Some(r)) => (m, r.ds),
                _ => pass.sums(i),
            };
            let (corr, art, rate, fallback) = pass.particle(i, summed, rates);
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
        self.move_viscous_stress();
        self.reflect_gradients_to_ghosts();
        self.grad.art_on.clear();
        if self.needs.artificial {
            room_for(&mut self.grad.art_on, self.model.particles.len());
            self.grad.art_on.extend(self.grad.art.nonzero());
        }
    }

    /// Clears the gradient pass's outputs and sizes them for every particle and ghost: C (identity) when
    /// `corrections`, R with an artificial stress.
    fn size_gradient_outputs(&mut self, corrections: bool) {
        let total = self.model.particles.len();
        self.grad.corr.clear();
        if corrections {
            room_for(&mut self.grad.corr, total);
            self.grad.corr.resize(total, Tensor::<D>::identity());
        }
        self.grad.art.clear();
        if self.needs.artificial {
            self.grad.art.room_for(total);
            self.grad.art.resize(total);
        }
    }

    /// The viscous stress of `*MAT_NULL` MU, left in the stress rates by the pass, moved to the particles'
    /// deviatoric stress.
    fn move_viscous_stress(&mut self) {
        if !self.needs.viscous {
            return;
        }
        let (p, parts) = (&mut self.model.particles, &self.model.parts);
        for (i, rate) in self.stress_rates[..self.n_real].iter_mut().enumerate() {
            let material = &parts[p.part[i]].material;
            if !material.is_solid() && material.viscosity() > 0.0 {
                p.s.set(i, &std::mem::replace(&mut rate.ds, Tensor::<D>::zeros()));
            }
        }
    }

    /// Every ghost's C, R and viscous stress: its source's, reflected (R C Rᵀ with R the reflection that
    /// made it; the viscous stress with its sign, opposite after a no-slip plane).
    fn reflect_gradients_to_ghosts(&mut self) {
        let n = self.n_real;
        let (p, parts) = (&mut self.model.particles, &self.model.parts);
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
                let sign = self.ghosts.sign[g];
                p.s.set(k, &(r * p.s.get(src) * r.transpose() * sign));
            }
        }
    }
}

/// What the gradient pass reads, and its sums and per-particle results.
struct GradientPass<'a, const D: usize, K: Kernel> {
    p: &'a Particles<D>,
    parts: &'a [Part],
    inv: &'a Inverses,
    list: Exact<'a>,
    slabs: &'a [usize],
    /// The real particles.
    n: usize,
    renorm: bool,
    /// IFORM 2/3: the kernel gradient at the pair's mean smoothing length.
    symmetric: bool,
    /// Whether the half lists' sweep also sums the averaged pressure.
    fused: bool,
    /// Whether `*MAT_NULL` MU enters as a stress (not as Morris's pair term).
    viscous_stress: bool,
    _kernel: PhantomData<K>,
}

impl<const D: usize, K: Kernel> GradientPass<'_, D, K> {
    /// 1/h of the kernel gradient of pair i, j as i sees it.
    #[inline(always)]
    fn inv_h_of(&self, i: usize, j: usize) -> f64 {
        if self.symmetric {
            1.0 / (0.5 * (self.p.h[i] + self.p.h[j]))
        } else {
            self.inv.h[i]
        }
    }

    /// Whether particle i sums the plain velocity gradient L₀ = Σ V (vⱼ − vᵢ) ⊗ ∇W here: viscous fluids
    /// (their forces need it now) and solids with the renormalised forms (along with M; the renormalised
    /// gradient is L = L₀ Cᵀ). With the plain forms the pair loop sums the solids' L₀ itself: their forces
    /// need only the stress they have.
    #[inline(always)]
    fn needs_l(&self, i: usize) -> bool {
        let material = &self.parts[self.p.part[i]].material;
        if material.is_solid() {
            self.renorm
        } else {
            self.viscous_stress && material.viscosity() > 0.0
        }
    }

    /// Mᵢ = Σ V (xⱼ − xᵢ) ⊗ ∇W and L₀ of particle i over its full list (zero where not needed).
    fn sums(&self, i: usize) -> (Tensor<D>, Tensor<D>) {
        let (p, list) = (self.p, self.list);
        let inv_rho = &self.inv.rho;
        let mut m = Tensor::<D>::zeros();
        let mut l0 = Tensor::<D>::zeros();
        let needs_l = self.needs_l(i);
        if self.renorm || needs_l {
            let xi = p.x[i];
            let mut buf = RowBuf::default();
            let mut cursor = list.start(i);
            while let Some(row) = list.next_chunk(&mut cursor, &mut buf) {
                for &j in row {
                    let j = j as usize;
                    let xij = xi - p.x[j];
                    let (r, inv_r) = distance(xij.norm_squared());
                    let grad = xij * K::dw_dr_over_r(r, inv_r, self.inv_h_of(i, j), D);
                    let gt = grad.transpose() * (p.mass[j] * inv_rho[j]);
                    if self.renorm {
                        m += (p.x[j] - xi) * gt;
                    }
                    if needs_l {
                        l0 += (p.v[j] - p.v[i]) * gt;
                    }
                }
            }
        }
        (m, l0)
    }

    /// The half lists' sums of slab `s` (first particle `base`): each pair once, added to both, M into
    /// `out_m` and L₀ into the stress rates' `ds` until [`Self::particle`] turns them into Cᵢ and the rates
    /// (j sees xⱼᵢ = −xᵢⱼ, vⱼᵢ = −vᵢⱼ and its own gradient, ∇ⱼW = −xᵢⱼ W′(r, hⱼ)/r), and with `fused` the
    /// averaged pressure's sums into `out_p`. (Both sums for every pair: a branch per sum in this loop costs
    /// more than the sum.)
    fn half_slab(
        &self,
        s: usize,
        base: usize,
        (out_m, out_l, out_p): SlabOut<Tensor<D>, StressRate<D>, Rate<D>>,
    ) {
        let (list, n, symmetric, fused) = (self.list, self.n, self.symmetric, self.fused);
        let a = FluidArrays::of(self.p, self.inv);
        let mut buf = RowBuf::default();
        let mut dist = RowDistances::default();
        for i in self.slabs[s]..self.slabs[s + 1] {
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
                        // the averaged pressure's sums, as [`Simulation::smoothed_pressure`] takes them
                        // (the same numbers, to the bit)
                        let w = K::w_of_inv_h(r, 2.0 / (a.h[i] + a.h[j]), D);
                        let own = (&mut p_sum, &mut w_sum);
                        let theirs = (n, base, &mut *out_p);
                        Simulation::<D, K>::pressure_pair(&a, (i, j), (vol_i, w), own, theirs);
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
                    if j < n && (self.renorm || self.needs_l(j)) {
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
    }

    /// Particle i's Cᵢ, Rᵢ, stress rates (the viscous stress for `*MAT_NULL` MU, moved to the particles
    /// later; L₀ of solids with the renormalised forms; zero otherwise: the solids' rates come after the
    /// pair loop) and whether its renormalisation fell back, from its sums M and L₀ (`rates` hold the
    /// averaged pressure).
    #[inline(always)]
    fn particle(
        &self,
        i: usize,
        (m, l0): (Tensor<D>, Tensor<D>),
        rates: &[Rate<D>],
    ) -> (Tensor<D>, Tensor<D>, StressRate<D>, bool) {
        let p = self.p;
        let part = &self.parts[p.part[i]];
        let material = &part.material;
        let mu = material.viscosity();
        let needs_l = self.needs_l(i);
        let mut corr = Tensor::<D>::identity();
        let mut fallback = false;
        if self.renorm {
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
            let l = if self.renorm {
                l0 * corr.transpose()
            } else {
                l0
            };
            let d = (l + l.transpose()) * 0.5;
            s_out = crate::solid::deviator(&d) * (2.0 * mu);
        }
        let eps = part.section.artificial_stress;
        let art = if eps > 0.0 {
            // with the neighbourhood's pressure by default: see [`Simulation::smoothed_pressure`]
            let p_bar = match part.section.artificial_stress_pressure {
                ArtificialStressPressure::Neighbourhood => Simulation::<D, K>::p_bar(rates, i),
                ArtificialStressPressure::Particle => p.p[i],
            };
            let sigma = p.deviatoric_stress(i) - Tensor::<D>::identity() * p_bar;
            crate::solid::artificial_stress(&sigma, p.rho[i], eps)
        } else {
            Tensor::<D>::zeros()
        };
        let rate = StressRate {
            ds: s_out,
            ..StressRate::default()
        };
        (corr, art, rate, fallback)
    }
}
