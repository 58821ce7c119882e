//! The general pair loops (deviatoric stress, renormalised gradients, artificial stress, artificial
//! viscosity, rigid walls), and the stress rates of solids from the velocity gradient.

use std::marker::PhantomData;

use rayon::prelude::*;

use super::pair_arrays::{FluidArrays, RowDistances};
use super::pair_terms::{
    artificial_stress_weight, continuity_term, energy_term, gradient_factors, morris_factor,
    stress_terms,
};
use super::rates::{Rate, StressRate};
use super::Simulation;
use crate::exec::task_len;
use crate::exec::{slab_waves, SlabOut};
use crate::extrema::larger;
use crate::formulation::Iform;
use crate::kernel::Kernel;
use crate::neighbours::{Exact, RowBuf, Rows};
use crate::packed::SymTensors;
use crate::types::{Tensor, Vector};

/// Where the general pair loops put the plain velocity gradient L₀ = Σⱼ Vⱼ (vⱼ − vᵢ) ⊗ ∇ᵢW of solids: the
/// stress rates' `ds`, which [`Simulation::finish_stress_rates`] then turns into Ṡ; or nowhere (`()`, the
/// sums compiled out: models without solids, and the renormalised forms, whose gradient pass sums L₀ with M).
pub(super) trait VelocityGradient<const D: usize>: Send {
    const SUMS: bool;
    fn put(&mut self, l0: Tensor<D>);
    fn add(&mut self, l0: Tensor<D>);
}

impl<const D: usize> VelocityGradient<D> for StressRate<D> {
    const SUMS: bool = true;
    #[inline(always)]
    fn put(&mut self, l0: Tensor<D>) {
        self.ds = l0;
    }
    #[inline(always)]
    fn add(&mut self, l0: Tensor<D>) {
        self.ds += l0;
    }
}

impl<const D: usize> VelocityGradient<D> for () {
    const SUMS: bool = false;
    #[inline(always)]
    fn put(&mut self, _: Tensor<D>) {}
    #[inline(always)]
    fn add(&mut self, _: Tensor<D>) {}
}

/// What the general pair loops read: every model (deviatoric stress, renormalised gradients, artificial
/// stress, artificial viscosity, rigid walls).
pub(super) struct GeneralPairs<'a, const D: usize, K: Kernel> {
    pub(super) p: &'a crate::particles::Particles<D>,
    /// The particles' arrays and the inverses (see [`Self::cut`]).
    pub(super) a: FluidArrays<'a, D>,
    /// Each particle's part.
    pub(super) part: &'a [usize],
    pub(super) list: Exact<'a>,
    pub(super) corr: &'a [Tensor<D>],
    /// The Rᵢ, packed, and whether each is not zero.
    pub(super) art: &'a SymTensors<D>,
    pub(super) art_on: &'a [bool],
    /// Every particle's h₀ and, when every part has the same, the CSLH (at least 1e-300): the initial
    /// spacing Δp = h₀ / CSLH of the artificial stress (see [`Self::spacing`]).
    pub(super) h0: &'a [f64],
    pub(super) cslh: Option<f64>,
    pub(super) parts: &'a [crate::model::Part],
    /// The artificial stress's exponent n when every part has the same one (the mean of a pair's is then
    /// n itself, to the bit), so that no pair looks up its neighbour's part.
    pub(super) art_n: Option<f64>,
    pub(super) form: Iform,
    pub(super) renorm: bool,
    /// Whether L₀ takes i's own density, Σⱼ (mⱼ/ρᵢ) (vⱼ − vᵢ) ⊗ ∇ᵢW: the velocity gradient the energy
    /// equation of IFORM 0–3 implies, for an axisymmetric model, whose planar density varies too much for
    /// Vⱼ (the stress would do other work than the internal energy takes; see `axisymmetric.rs`).
    pub(super) l_own_density: bool,
    pub(super) visc: crate::monaghan_viscosity::MonaghanViscosity,
    /// Morris's pair term for the physical viscosity (see [`crate::model::ViscousTerm`]).
    pub(super) morris: bool,
    pub(super) n: usize,
    pub(super) artificial: bool,
    pub(super) walls: bool,
    pub(super) ghosts: &'a super::ghosts::Ghosts<D>,
    pub(super) slabs: &'a [usize],
    pub(super) _kernel: PhantomData<K>,
}

/// A particle's own values in the general pair loops.
pub(super) struct GeneralSide<const D: usize> {
    pub(super) x: Vector<D>,
    pub(super) v: Vector<D>,
    pub(super) h: f64,
    pub(super) inv_h: f64,
    /// [`Kernel::gradient_scale`] of 1/h.
    pub(super) g: f64,
    pub(super) rho: f64,
    pub(super) inv_rho: f64,
    pub(super) mass: f64,
    pub(super) c: f64,
    pub(super) p: f64,
    /// σᵢ = Sᵢ − pᵢ I (zero unless deviatoric).
    pub(super) sigma: Tensor<D>,
    /// Cᵢ (identity for the plain forms).
    pub(super) corr: Tensor<D>,
    /// The artificial stress's exponent n of its part, its Rᵢ and its initial spacing (zero without an
    /// artificial stress).
    pub(super) art_n: f64,
    pub(super) art: Tensor<D>,
    pub(super) art_on: bool,
    pub(super) spacing: f64,
    /// The rigid walls i stands off by more than half its spacing (see [`super::ghosts::Ghosts::left`]).
    pub(super) off_walls: u64,
    /// Its dynamic viscosity, for Morris's term (zero without it).
    pub(super) mu: f64,
}

/// One pair's terms, as particle i sees them; j's are the same with the two swapped:
/// - `force`: i's acceleration per unit mⱼ (stress, artificial stress, artificial viscosity); j's is
///   −`force` per unit mᵢ;
/// - `wi`, `wj`: the energy rates per unit mⱼ and per unit mᵢ;
/// - `vg_i`, `vg_j`: vᵢⱼ · tᵢ and vᵢⱼ · tⱼ (tᵢ = Cᵢ ∇ᵢW with i's smoothing length), the continuity terms;
/// - `mu`: |μᵢⱼ| of the artificial viscosity (0 if it does not act);
/// - `vij`, `gi`, `gj`: vᵢⱼ and the plain kernel gradients as i and j see them at xᵢⱼ (∇ⱼW(xⱼᵢ) = −`gj`),
///   for the velocity gradient.
pub(super) struct PairTerms<const D: usize> {
    pub(super) force: Vector<D>,
    pub(super) wi: f64,
    pub(super) wj: f64,
    pub(super) vg_i: f64,
    pub(super) vg_j: f64,
    pub(super) mu: f64,
    pub(super) vij: Vector<D>,
    pub(super) gi: Vector<D>,
    pub(super) gj: Vector<D>,
}

impl<const D: usize> PairTerms<D> {
    /// No terms at all: a pair that takes no part.
    #[inline(always)]
    fn none() -> Self {
        Self {
            force: Vector::<D>::zeros(),
            wi: 0.0,
            wj: 0.0,
            vg_i: 0.0,
            vg_j: 0.0,
            mu: 0.0,
            vij: Vector::<D>::zeros(),
            gi: Vector::<D>::zeros(),
            gj: Vector::<D>::zeros(),
        }
    }
}

impl<const D: usize, K: Kernel> GeneralPairs<'_, D, K> {
    #[inline(always)]
    pub(super) fn side<const DEVIATORIC: bool>(&self, i: usize) -> GeneralSide<D> {
        let p = &self.a;
        GeneralSide {
            x: p.x[i],
            v: p.v[i],
            h: p.h[i],
            inv_h: p.inv_h[i],
            g: p.g[i],
            rho: p.rho[i],
            inv_rho: p.inv_rho[i],
            mass: p.mass[i],
            c: p.c[i],
            p: p.p[i],
            sigma: if DEVIATORIC {
                self.p.s.get(i) - Tensor::<D>::identity() * p.p[i]
            } else {
                Tensor::<D>::zeros()
            },
            corr: if self.renorm {
                self.corr[i]
            } else {
                Tensor::<D>::identity()
            },
            art_n: self.parts[self.part[i]].section.artificial_stress_n,
            art: if self.artificial {
                self.art.get(i)
            } else {
                Tensor::<D>::zeros()
            },
            art_on: self.artificial && self.art_on[i],
            spacing: if self.artificial {
                self.spacing(i)
            } else {
                0.0
            },
            off_walls: self.ghosts.off_walls.get(i).copied().unwrap_or(0),
            mu: if self.morris {
                self.parts[self.part[i]].material.viscosity()
            } else {
                0.0
            },
        }
    }

    /// Particle j's initial spacing Δp = h₀ / CSLH (its part's), for the artificial stress.
    #[inline(always)]
    pub(super) fn spacing(&self, j: usize) -> f64 {
        let cslh = match self.cslh {
            Some(c) => c,
            None => self.parts[self.part[j]].section.cslh.max(1e-300),
        };
        self.h0[j] / cslh
    }

    /// The terms of pair i, j ([`PairTerms`]); `me` is i's side.
    #[inline(always)]
    pub(super) fn pair<const DEVIATORIC: bool>(
        &self,
        me: &GeneralSide<D>,
        j: usize,
        (r2, r, inv_r): (f64, f64, f64),
    ) -> PairTerms<D> {
        let p = &self.a;
        let xij = me.x - p.x[j];
        let vij = me.v - p.v[j];
        let h_bar = 0.5 * (me.h + p.h[j]);
        let inv_rhoj = p.inv_rho[j];
        let (i_h, j_h) = ((me.inv_h, me.g), (p.inv_h[j], p.g[j]));
        let (fi, fj) = gradient_factors::<K, D>(self.form, r, inv_r, i_h, j_h, h_bar);
        let (gi, gj) = (xij * fi, xij * fj);
        // the gradients as each particle sees them (renormalised for IFORM 1/3/6)
        let (ti, tj) = if self.renorm {
            (me.corr * gi, self.corr[j] * gj)
        } else {
            (gi, gj)
        };
        // σᵢ·tᵢ and σⱼ·tⱼ
        let (st_i, st_j) = if DEVIATORIC {
            // σⱼ·tⱼ = Sⱼ·tⱼ − pⱼ tⱼ, without forming σⱼ
            (me.sigma * ti, self.p.s.mul_vec(j, &tj) - tj * p.p[j])
        } else {
            (ti * -me.p, tj * -p.p[j])
        };
        let (phi_i, phi_j) = stress_terms(self.form, (st_i, st_j), (me.inv_rho, inv_rhoj));
        // a ghost is one-sided, with the rigid wall's rule
        let pulls_to_wall = self.walls
            && j >= self.n
            && self.ghosts.wall[j - self.n].is_some_and(|w| (phi_i + phi_j).dot(&w) < 0.0);
        if pulls_to_wall && self.ghosts.left(me.off_walls, j - self.n) {
            // the body has left the wall: the pair is gone from every sum
            return PairTerms::none();
        }
        let mut t = PairTerms {
            force: Vector::<D>::zeros(),
            wi: 0.0,
            wj: 0.0,
            vg_i: vij.dot(&ti),
            vg_j: vij.dot(&tj),
            mu: 0.0,
            vij,
            gi,
            gj,
        };
        if !pulls_to_wall {
            t.force = phi_i + phi_j;
            t.wi = energy_term(&vij, &phi_i);
            t.wj = energy_term(&vij, &phi_j);
        }
        let g_bar = (gi + gj) * 0.5;
        if self.artificial && (me.art_on || self.art_on[j]) {
            // Monaghan (2000): (Rᵢ + Rⱼ) fⁿ, f = W(r)/W(Δp), with Δp the initial spacing
            let rsum = me.art + self.art.get(j);
            if rsum != Tensor::<D>::zeros() {
                let dp = 0.5 * (me.spacing + self.spacing(j));
                let f = K::w_ratio(r, dp, h_bar, D);
                let nn = match self.art_n {
                    Some(n) => n,
                    None => 0.5 * (me.art_n + self.parts[self.part[j]].section.artificial_stress_n),
                };
                let fnn = artificial_stress_weight(f, nn);
                let phi = rsum * g_bar * fnn;
                t.force += phi;
                let w = 0.5 * vij.dot(&phi);
                t.wi -= w;
                t.wj -= w;
            }
        }
        let vr = vij.dot(&xij);
        if vr < 0.0 {
            let (pi, mu) = self.visc.pi(
                vr,
                r2,
                h_bar,
                0.5 * (me.c + p.c[j]),
                0.5 * (me.rho + p.rho[j]),
            );
            t.force -= g_bar * pi;
            let w = 0.5 * pi * vij.dot(&g_bar);
            t.wi += w;
            t.wj += w;
            t.mu = mu.abs();
        }
        if self.morris {
            let mu_sum = me.mu + self.parts[self.part[j]].material.viscosity();
            if mu_sum > 0.0 {
                // with the renormalised gradients where the form has them: their second moment is exact
                let x_dot_grad = xij.dot(&((ti + tj) * 0.5));
                let k = morris_factor(mu_sum, x_dot_grad, (me.rho, p.rho[j]), r2, h_bar);
                t.force += vij * k;
                let w = -0.5 * k * vij.dot(&vij);
                t.wi += w;
                t.wj += w;
            }
        }
        t
    }

    /// Adds pair i, j's terms to i's sums (and, if `G` sums them, to its plain velocity gradient).
    #[inline(always)]
    pub(super) fn add_to_i<G: VelocityGradient<D>>(
        &self,
        (sum, l0): (&mut Rate<D>, &mut Tensor<D>),
        me: &GeneralSide<D>,
        t: &PairTerms<D>,
        j: usize,
    ) {
        let mj = self.a.mass[j];
        let inv_rhoj = self.a.inv_rho[j];
        if G::SUMS {
            let inv_rho = if self.l_own_density {
                me.inv_rho
            } else {
                inv_rhoj
            };
            *l0 -= t.vij * (t.gi.transpose() * (mj * inv_rho));
        }
        sum.a += t.force * mj;
        sum.de += mj * t.wi;
        sum.drho += continuity_term(self.form, me.rho, mj, inv_rhoj, t.vg_i);
        sum.div_v -= mj * inv_rhoj * t.vg_i;
        sum.mu_max = larger(sum.mu_max, t.mu);
    }

    /// Particle i's rates (and into `l`, its plain velocity gradient) gathered over its full list (`buf` and
    /// `dist`: the row buffers of the caller's task).
    #[inline(always)]
    pub(super) fn gather<const DEVIATORIC: bool, G: VelocityGradient<D>>(
        &self,
        i: usize,
        gravity: Vector<D>,
        out: &mut Rate<D>,
        l: &mut G,
        (buf, dist): &mut (RowBuf, RowDistances),
    ) {
        let this = self.cut();
        let me = this.side::<DEVIATORIC>(i);
        let mut sum = Rate::default();
        let mut l0 = Tensor::<D>::zeros();
        let mut cursor = this.list.start(i);
        while let Some(row) = this.list.next_chunk(&mut cursor, buf) {
            let (r2s, rs, inv_rs) = dist.fill(row, this.a.x, &me.x);
            for (&j, ((&r2, &r), &inv_r)) in row.iter().zip(r2s.iter().zip(rs).zip(inv_rs)) {
                let j = j as usize;
                let t = this.pair::<DEVIATORIC>(&me, j, (r2, r, inv_r));
                this.add_to_i::<G>((&mut sum, &mut l0), &me, &t, j);
            }
        }
        sum.a += gravity;
        *out = sum;
        l.put(l0);
    }

    /// These pairs with every per-particle array the pairs read cut to one length, the particles' and
    /// ghosts' number (the arrays of unused terms stay as they are): built in a loop's function, one bounds
    /// check on a neighbour's index then serves every array, as in [`FluidArrays`].
    #[inline(always)]
    pub(super) fn cut(&self) -> Self {
        let n = self.a.x.len();
        Self {
            a: self.a.cut(),
            part: &self.part[..n],
            art_on: if self.artificial {
                &self.art_on[..n]
            } else {
                self.art_on
            },
            corr: if self.renorm {
                &self.corr[..n]
            } else {
                self.corr
            },
            h0: &self.h0[..n],
            ..*self
        }
    }

    /// These pairs with the plain form `form`, renormalised if `renorm`, and cut ([`Self::cut`]): called
    /// with constants, the copy's tests of both fold away.
    #[inline(always)]
    pub(super) fn with_form(&self, form: Iform, renorm: bool) -> Self {
        Self {
            form,
            renorm,
            ..self.cut()
        }
    }

    /// The pairs of slab `s`, whose first particle is `base`: `rates`, `counts` and `l` (the plain velocity
    /// gradients) hold slabs s and s + 1.
    pub(super) fn slab<const DEVIATORIC: bool, G: VelocityGradient<D>>(
        &self,
        s: usize,
        base: usize,
        out: SlabOut<Rate<D>, u32, G>,
    ) {
        // one copy of the loop for each plain form, renormalised or not, so that none of them tests either
        // per pair
        let fixed = |form, renorm| self.with_form(form, renorm);
        let (sym, fluid, standard) = (Iform::Symmetric, Iform::Fluid, Iform::Standard);
        match (self.form, self.renorm) {
            (Iform::Symmetric, false) => fixed(sym, false).slab_of::<DEVIATORIC, G>(s, base, out),
            (Iform::Symmetric, true) => fixed(sym, true).slab_of::<DEVIATORIC, G>(s, base, out),
            (Iform::Fluid, false) => fixed(fluid, false).slab_of::<DEVIATORIC, G>(s, base, out),
            (Iform::Fluid, true) => fixed(fluid, true).slab_of::<DEVIATORIC, G>(s, base, out),
            (_, false) => fixed(standard, false).slab_of::<DEVIATORIC, G>(s, base, out),
            (_, true) => fixed(standard, true).slab_of::<DEVIATORIC, G>(s, base, out),
        }
    }

    /// [`Self::slab`], for one form.
    #[inline(always)]
    pub(super) fn slab_of<const DEVIATORIC: bool, G: VelocityGradient<D>>(
        &self,
        s: usize,
        base: usize,
        (rates, counts, l): SlabOut<Rate<D>, u32, G>,
    ) {
        let (p, n) = (&self.a, self.n);
        let mut buf = RowBuf::default();
        let mut dist = RowDistances::default();
        for i in self.slabs[s]..self.slabs[s + 1] {
            let me = self.side::<DEVIATORIC>(i);
            let vol_i = me.mass * me.inv_rho;
            let mut sum = Rate::default();
            let mut l0 = Tensor::<D>::zeros();
            let mut listed = 0;
            let mut cursor = self.list.start(i);
            while let Some(row) = self.list.next_chunk(&mut cursor, &mut buf) {
                listed += row.len();
                let (r2s, rs, inv_rs) = dist.fill(row, p.x, &me.x);
                for (&j, ((&r2, &r), &inv_r)) in row.iter().zip(r2s.iter().zip(rs).zip(inv_rs)) {
                    let j = j as usize;
                    let t = self.pair::<DEVIATORIC>(&me, j, (r2, r, inv_r));
                    self.add_to_i::<G>((&mut sum, &mut l0), &me, &t, j);
                    if j < n {
                        if G::SUMS {
                            let w = if self.l_own_density {
                                me.mass * p.inv_rho[j]
                            } else {
                                vol_i
                            };
                            l[j - base].add(-(t.vij * (t.gj.transpose() * w)));
                        }
                        // j sees xⱼᵢ = −xᵢⱼ, vⱼᵢ = −vᵢⱼ and its own gradient −tⱼ
                        let rj = &mut rates[j - base];
                        rj.a -= t.force * me.mass;
                        rj.de += me.mass * t.wj;
                        rj.drho +=
                            continuity_term(self.form, p.rho[j], me.mass, me.inv_rho, t.vg_j);
                        rj.div_v -= me.mass * me.inv_rho * t.vg_j;
                        rj.mu_max = larger(rj.mu_max, t.mu);
                        counts[j - base] += 1;
                    }
                }
            }
            rates[i - base].accumulate(&sum);
            counts[i - base] += listed as u32;
            l[i - base].add(l0);
        }
    }
}

impl<const D: usize, K: Kernel> Simulation<D, K> {
    /// Whether the general pair loops sum the solids' plain velocity gradients (with the plain forms; the
    /// renormalised ones sum them with M in the gradient pass).
    pub(super) fn pair_loop_sums_l(&self) -> bool {
        self.needs.solid && (!self.model.control.iform.is_renormalised() || self.l_own_density())
    }

    /// Whether the solids' L₀ takes each particle's own density ([`GeneralPairs::l_own_density`]; the pair
    /// loop then sums it for the renormalised forms too).
    pub(super) fn l_own_density(&self) -> bool {
        self.axis.on
            && matches!(
                self.model.control.iform.base(),
                Iform::Standard | Iform::Symmetric
            )
    }

    /// The stress rates of solid particles from the plain velocity gradients L₀ left in `ds` (by the pair
    /// loop, or by the gradient pass for the renormalised forms):
    /// L = L₀ Cᵀ (renormalised forms), D = ½ (L + Lᵀ), Ω = ½ (L − Lᵀ), Ṡ = 2G dev D + (Ω S − S Ω), α̇ its
    /// Jaumann part, the effective strain rate (dev D with the hoop strain rate in an axisymmetric model);
    /// the other particles' slots go back to zero.
    pub(super) fn finish_stress_rates(&mut self) {
        let n = self.n_real;
        let renorm = self.model.control.iform.is_renormalised();
        let (p, parts, corr) = (&self.model.particles, &self.model.parts, &self.grad.corr);
        // (axisymmetric models: the hoop strain rates D_θθ; empty otherwise)
        let hoop = &self.axis.hoop_rate;
        // particle i's Ṡ and ε̄̇ into `rate`, and α̇ into `dalpha` where the model keeps it
        let finish = |i: usize, rate: &mut StressRate<D>, dalpha: Option<&mut [f64]>| {
            let material = &parts[p.part[i]].material;
            let l0 = rate.ds;
            *rate = StressRate::default();
            let mut da = Tensor::<D>::zeros();
            if material.is_solid() {
                let l = if renorm { l0 * corr[i].transpose() } else { l0 };
                let d = (l + l.transpose()) * 0.5;
                let w = (l - l.transpose()) * 0.5;
                let dev = match hoop.get(i) {
                    Some(&d_tt) => {
                        rate.eps_rate = crate::solid::effective_strain_rate_with_hoop(&d, d_tt);
                        crate::solid::deviator_with_hoop(&d, d_tt)
                    }
                    None => {
                        rate.eps_rate = crate::solid::effective_strain_rate(&d);
                        crate::solid::deviator(&d)
                    }
                };
                if !p.failed[i] {
                    rate.ds = dev * (2.0 * material.shear_modulus())
                        + crate::solid::jaumann(&p.s.get(i), &w);
                    if dalpha.is_some() {
                        da = crate::solid::jaumann(&p.alpha.get(i), &w);
                    }
                }
            }
            if let Some(out) = dalpha {
                crate::packed::pack(&da, out);
            }
        };
        if self.needs.kinematic {
            self.stress_rates[..n]
                .par_iter_mut()
                .zip(
                    self.dalpha.as_mut_slice()[..n * SymTensors::<D>::STRIDE]
                        .par_chunks_mut(SymTensors::<D>::STRIDE),
                )
                .with_min_len(task_len(self.threads.serial, 256))
                .enumerate()
                .for_each(|(i, (rate, da))| finish(i, rate, Some(da)));
        } else {
            self.stress_rates[..n]
                .par_iter_mut()
                .with_min_len(task_len(self.threads.serial, 256))
                .enumerate()
                .for_each(|(i, rate)| finish(i, rate, None));
        }
    }

    /// The general pair loop reading full lists: each real particle gathers the pair terms of its
    /// neighbours. `DEVIATORIC = false` is only for models whose deviatoric stress is zero everywhere: σ·t
    /// is then −p t.
    pub(super) fn interactions<const DEVIATORIC: bool>(&mut self) {
        // (the outputs are moved out for the pass, which borrows the rest)
        let (mut rates, mut l) = (
            std::mem::take(&mut self.rates),
            std::mem::take(&mut self.stress_rates),
        );
        let pass = self.general_pairs();
        let n = pass.n;
        let gravity = self.model.gravity_at(self.time);
        if self.pair_loop_sums_l() {
            rates[..n]
                .par_iter_mut()
                .zip(l[..n].par_iter_mut())
                .with_min_len(task_len(self.threads.serial, 256))
                .enumerate()
                .for_each_init(Default::default, |bufs, (i, (out, l))| {
                    pass.gather::<DEVIATORIC, _>(i, gravity, out, l, bufs)
                });
        } else {
            rates[..n]
                .par_iter_mut()
                .with_min_len(task_len(self.threads.serial, 256))
                .enumerate()
                .for_each_init(Default::default, |bufs, (i, out)| {
                    pass.gather::<DEVIATORIC, ()>(i, gravity, out, &mut (), bufs)
                });
        }
        (self.rates, self.stress_rates) = (rates, l);
    }

    /// The half-pair passes add into the rates and the real particles' neighbour counts: both start at zero.
    pub(super) fn start_half_pass(&mut self) {
        let n = self.n_real;
        for r in self.rates[..n].iter_mut() {
            *r = Rate::default();
        }
        self.model.particles.neighbours[..n].fill(0);
    }

    /// Adds the body force to the rates the half-pair passes summed.
    pub(super) fn add_gravity(&mut self) {
        let gravity = self.model.gravity_at(self.time);
        for r in self.rates[..self.n_real].iter_mut() {
            r.a += gravity;
        }
    }

    /// [`Self::interactions`] over half lists: each pair of real particles evaluated once, from its lower
    /// index, and added to both (ghosts stay one-sided), slab by slab as [`slab_waves`] runs them.
    pub(super) fn interactions_half<const DEVIATORIC: bool>(&mut self) {
        let n = self.n_real;
        self.start_half_pass();
        let (mut rates, mut counts, mut l) = (
            std::mem::take(&mut self.rates),
            std::mem::take(&mut self.model.particles.neighbours),
            std::mem::take(&mut self.stress_rates),
        );
        let sums_l = self.pair_loop_sums_l();
        let pass = self.general_pairs();
        if sums_l {
            for r in l[..n].iter_mut() {
                r.ds = Tensor::<D>::zeros();
            }
            slab_waves(
                pass.slabs,
                n,
                self.threads.serial,
                (&mut rates, &mut counts, &mut l),
                &|s, base, out| pass.slab::<DEVIATORIC, StressRate<D>>(s, base, out),
            );
        } else {
            let mut none = vec![(); n];
            slab_waves(
                pass.slabs,
                n,
                self.threads.serial,
                (&mut rates, &mut counts, &mut none),
                &|s, base, out| pass.slab::<DEVIATORIC, ()>(s, base, out),
            );
        }
        (
            self.rates,
            self.model.particles.neighbours,
            self.stress_rates,
        ) = (rates, counts, l);
        self.add_gravity();
    }

    /// The artificial stress's exponent n if every part has the same one and the mean of n and n is n.
    pub(super) fn uniform_artificial_stress_n(&self) -> Option<f64> {
        self.shared_by_every_part(|s| s.artificial_stress_n)
            .filter(|&n| 0.5 * (n + n) == n)
    }

    /// The CSLH of every part if all have the same (at least 1e-300, as [`GeneralPairs::spacing`] takes it).
    pub(super) fn uniform_cslh(&self) -> Option<f64> {
        self.shared_by_every_part(|s| s.cslh).map(|c| c.max(1e-300))
    }

    /// A section value if every part has it, to the bit.
    pub(super) fn shared_by_every_part(
        &self,
        of: impl Fn(&crate::model::Section) -> f64,
    ) -> Option<f64> {
        let mut values = self.model.parts.iter().map(|part| of(&part.section));
        let first = values.next()?;
        values
            .all(|v| v.to_bits() == first.to_bits())
            .then_some(first)
    }

    /// What the general pair loops read (the inverses filled before the gradient pass).
    pub(super) fn general_pairs(&self) -> GeneralPairs<'_, D, K> {
        let p = &self.model.particles;
        GeneralPairs {
            p,
            a: FluidArrays::of(p, &self.scratch.inv),
            part: &p.part,
            list: self.lists.cells.exact(),
            corr: &self.grad.corr,
            art: &self.grad.art,
            art_on: &self.grad.art_on,
            h0: &p.h0,
            cslh: self.uniform_cslh(),
            parts: &self.model.parts,
            art_n: self.uniform_artificial_stress_n(),
            form: self.model.control.iform.base(),
            renorm: self.model.control.iform.is_renormalised(),
            l_own_density: self.l_own_density(),
            visc: self.model.control.viscosity,
            morris: self.needs.viscous
                && self.model.control.viscous_term == crate::model::ViscousTerm::Morris,
            n: self.n_real,
            artificial: self.needs.artificial,
            walls: self.needs.walls,
            ghosts: &self.ghosts,
            slabs: &self.lists.slabs,
            _kernel: PhantomData,
        }
    }
}
