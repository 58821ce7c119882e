//! The rates at the current state, phase by phase: EOS → ghosts → neighbours → (summation density) →
//! gradients → pair loop.

use std::time::Instant;

use rayon::prelude::*;

use super::corrector::eos_of;
use super::pair_arrays::RowDistances;
use super::rates::{Rate, StressRate};
use super::Simulation;
use crate::exec::for_chunks;
use crate::exec::task_len;
use crate::formulation::DensityUpdate;
use crate::kernel::Kernel;
use crate::memory::room_for;
use crate::neighbours::{RowBuf, Rows};
use crate::packed::SymTensors;
use crate::types::{Tensor, Vector};

/// Which pair loop [`Simulation`] runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum PairLoop {
    /// The fastest loop that is exact for the model.
    Fastest,
    /// The general loop (every term as a vector or tensor), the reference of the others.
    #[cfg_attr(not(test), allow(dead_code))]
    General,
}

impl<const D: usize, K: Kernel> Simulation<D, K> {
    /// Rates at the current (predicted) state, phase by phase.
    pub(super) fn evaluate(&mut self) {
        let t0 = Instant::now();
        self.update_eos();
        let interacting =
            self.time >= self.model.control.start && self.time <= self.model.control.death;
        let t1 = self.ghosts_and_lists(t0);
        // the exact lists of the current positions, from the Verlet lists; or none, where the pair loop
        // tests the Verlet lists' candidates itself
        self.lists.narrowing = self.loop_narrows(interacting);
        if self.lists.narrowing {
            self.fill_interacts();
            // (their memory, from the check for coincident particles or an evaluation that refined)
            self.lists.cells.free_exact_lists();
        } else {
            self.refine_lists();
        }
        let t2 = Instant::now();
        self.times.neighbours += t2 - t1;
        if interacting {
            if self.model.control.density == DensityUpdate::Summation {
                self.summation_density();
            }
            if self.axis.on {
                self.enter_planar();
            }
            self.fill_inverses();
            self.gradients();
            self.pair_loop(PairLoop::Fastest);
        } else {
            self.ballistic_rates();
            self.walls.force.fill(Vector::<D>::zeros());
        }
        self.add_body_rotation();
        self.count_neighbours(interacting);
        self.zero_inactive_rates();
        self.times.interactions += t2.elapsed();
    }

    /// Pressure and sound speed of every real particle from its equation of state.
    fn update_eos(&mut self) {
        let n = self.n_real;
        let parts = &self.model.parts;
        let p = &mut self.model.particles;
        // (cut to one length, so that one bounds check serves every array)
        let (part, rho, e, failed) = (&p.part[..n], &p.rho[..n], &p.e[..n], &p.failed[..n]);
        let eos = |base: usize, len: usize, (pressure, sound_speed): (&mut [f64], &mut [f64])| {
            // (the chunk's particles, cut to one length)
            let (pressure, sound_speed) = (&mut pressure[..len], &mut sound_speed[..len]);
            let (part, rho) = (&part[base..base + len], &rho[base..base + len]);
            let (e, failed) = (&e[base..base + len], &failed[base..base + len]);
            for k in 0..len {
                let (pr, c) = eos_of(&parts[part[k]].material, rho[k], e[k], failed[k]);
                pressure[k] = pr;
                sound_speed[k] = c;
            }
        };
        let out = (&mut p.p[..n], &mut p.c[..n]);
        let min_len = task_len(self.threads.serial, self.threads.update_chunk);
        for_chunks(0, n, min_len, out, &eos);
    }

    /// The ghosts and the neighbour lists for the current positions: the lists kept (the ghosts follow
    /// their parents), a resumed run's lists rebuilt from the positions they were built at, or new ones.
    /// Counts the time since `t0` to its phases; returns when it ended.
    fn ghosts_and_lists(&mut self, t0: Instant) -> Instant {
        let n = self.n_real;
        let stale = self.lists_stale();
        if self.lists.built && !stale {
            // the lists hold every pair within the support: the ghosts follow their parents
            self.refresh_ghosts();
            let t1 = Instant::now();
            self.times.eos_ghosts += t1 - t0;
            t1
        } else if !self.lists.built && !self.lists.x.is_empty() && !stale {
            // a resumed run: the saved run's lists, rebuilt from the positions they were built at
            let p = &mut self.model.particles;
            p.truncate(n);
            std::mem::swap(&mut p.x, &mut self.lists.x);
            std::mem::swap(&mut p.h, &mut self.lists.h);
            let skin = self.lists.skin;
            self.make_ghosts(skin);
            self.build_lists(skin, self.halves_pairs());
            let p = &mut self.model.particles;
            std::mem::swap(&mut p.x, &mut self.lists.x);
            std::mem::swap(&mut p.h, &mut self.lists.h);
            self.lists.x.truncate(n);
            self.lists.h.truncate(n);
            let ghosts = self.ghosts.of.len();
            // the ghosts' own slots, refreshed below from their parents' current values
            p.x.resize(n + ghosts, Vector::<D>::zeros());
            p.h.resize(n + ghosts, 1.0);
            self.lists.built = true;
            self.refresh_ghosts();
            let t1 = Instant::now();
            self.times.neighbours += t1 - t0;
            t1
        } else {
            self.model.particles.truncate(n);
            let h_max = self.model.particles.h[..n]
                .iter()
                .cloned()
                .fold(0.0_f64, f64::max);
            let skin = self.lists.skin_fraction * K::SUPPORT * h_max;
            self.make_ghosts(skin);
            let tg = Instant::now();
            self.times.eos_ghosts += tg - t0;
            self.build_lists(skin, self.halves_pairs());
            let p = &self.model.particles;
            self.lists.x.clear();
            self.lists.x.extend_from_slice(&p.x[..n]);
            self.lists.h.clear();
            self.lists.h.extend_from_slice(&p.h[..n]);
            self.lists.skin = skin;
            self.lists.built = true;
            let t1 = Instant::now();
            self.times.neighbours += t1 - tg;
            t1
        }
    }

    /// The rates outside the SPH's active time (before START, after the death time): gravity only.
    fn ballistic_rates(&mut self) {
        let gravity = self.model.gravity_at(self.time);
        for r in self.rates.iter_mut() {
            *r = Rate {
                a: gravity,
                ..Rate::default()
            };
        }
        for sr in self.stress_rates.iter_mut() {
            *sr = StressRate::default();
        }
        self.dalpha.fill_zero();
    }

    /// Every real particle's neighbour count and the evaluation's pair count (directed pairs, as full lists
    /// count them). The half-pair loops counted them as they ran; without interactions they are counted
    /// from the lists here.
    fn count_neighbours(&mut self, interacting: bool) {
        let n = self.n_real;
        let p = &mut self.model.particles;
        let cells = &self.lists.cells;
        if cells.is_half() && !interacting {
            let counts = &mut p.neighbours[..n];
            counts.fill(0);
            let mut buf = RowBuf::default();
            for i in 0..n {
                let exact = cells.exact();
                counts[i] += exact.count(i) as u32;
                let mut cursor = exact.start(i);
                while let Some(row) = exact.next_chunk(&mut cursor, &mut buf) {
                    for &j in row {
                        if (j as usize) < n {
                            counts[j as usize] += 1;
                        }
                    }
                }
            }
        }
        if cells.is_half() {
            self.pairs = p.neighbours[..n].iter().map(|&c| c as usize).sum();
        } else {
            let exact = cells.exact();
            self.pairs = exact.pairs();
            for i in 0..n {
                p.neighbours[i] = exact.count(i) as u32;
            }
        }
    }

    /// The body rotation's centrifugal acceleration ω² r⊥, added to every real particle's.
    fn add_body_rotation(&mut self) {
        let Some(r) = &self.model.control.rotation else {
            return;
        };
        let omega2 = r.omega2_at(self.time);
        let x = &self.model.particles.x;
        for (rate, x) in self.rates[..self.n_real].iter_mut().zip(x) {
            rate.a += r.arm(x) * omega2;
        }
    }

    /// An inactive particle has no rates.
    fn zero_inactive_rates(&mut self) {
        let p = &self.model.particles;
        for i in 0..self.n_real {
            if !p.active[i] {
                self.rates[i] = Rate::default();
                if let Some(sr) = self.stress_rates.get_mut(i) {
                    *sr = StressRate::default();
                }
                if i < self.dalpha.len() {
                    self.dalpha.set(i, &Tensor::<D>::zeros());
                }
            }
        }
    }

    /// The gradient pass's rates of real particle `i` (zero for models that have none).
    pub(super) fn stress_rate(&self, i: usize) -> StressRate<D> {
        self.stress_rates.get(i).copied().unwrap_or_default()
    }

    /// 1/h, its gradient scale and 1/ρ of every particle and ghost, for the pair loops.
    pub(super) fn fill_inverses(&mut self) {
        let p = &self.model.particles;
        let inv = &mut self.scratch.inv;
        let total = p.len();
        for v in [&mut inv.h, &mut inv.grad, &mut inv.rho] {
            v.clear();
            room_for(v, total);
        }
        inv.h.extend(p.h.iter().map(|&h| 1.0 / h));
        inv.grad
            .extend(inv.h.iter().map(|&inv_h| K::gradient_scale(inv_h, D)));
        inv.rho.extend(p.rho.iter().map(|&rho| 1.0 / rho));
    }

    /// ρᵢ = Σⱼ mⱼ W(|xᵢ − xⱼ|, hᵢ) including i itself; then the EOS again, and the ghosts copy their sources.
    pub(super) fn summation_density(&mut self) {
        let n = self.n_real;
        let list = self.lists.cells.exact();
        let p = &self.model.particles;
        let mut rho = std::mem::take(&mut self.scratch.summed);
        rho.clear();
        rho.resize(n, 0.0);
        rho.par_iter_mut()
            .with_min_len(task_len(self.threads.serial, 256))
            .enumerate()
            .for_each_init(Default::default, |(buf, dist), (i, out)| {
                let dist: &mut RowDistances = dist;
                let mut s = p.mass[i] * K::w(0.0, p.h[i], D);
                // (W from 1/hᵢ: no division per pair)
                let inv_h = 1.0 / p.h[i];
                let mut cursor = list.start(i);
                while let Some(row) = list.next_chunk(&mut cursor, buf) {
                    let (_, rs, _) = dist.fill(row, &p.x, &p.x[i]);
                    for (&j, &r) in row.iter().zip(rs) {
                        s += p.mass[j as usize] * K::w_of_inv_h(r, inv_h, D);
                    }
                }
                *out = s;
            });
        let parts = &self.model.parts;
        let p = &mut self.model.particles;
        for i in 0..n {
            p.rho[i] = rho[i];
            let (pr, c) = eos_of(&parts[p.part[i]].material, p.rho[i], p.e[i], p.failed[i]);
            p.p[i] = pr;
            p.c[i] = c;
        }
        for (g, &src) in self.ghosts.of.iter().enumerate() {
            p.rho[n + g] = p.rho[src];
            p.p[n + g] = p.p[src];
            p.c[n + g] = p.c[src];
        }
        self.scratch.summed = rho;
    }

    /// Runs the pair loop (the fastest one that is exact for the model, or the general one), then the rigid
    /// walls' loads, the hoop terms of an axisymmetric model and the solids' stress rates.
    pub(super) fn pair_loop(&mut self, choice: PairLoop) {
        let plain = !(self.needs.solid || self.needs.viscous);
        let scalar = self.scalar_pair_loop();
        let half = self.lists.cells.is_half();
        debug_assert!(
            !half || choice == PairLoop::Fastest,
            "the reference loop reads full lists"
        );
        match choice {
            PairLoop::Fastest if half && scalar => self.interactions_plain_fluid_half(),
            PairLoop::Fastest if half && plain => self.interactions_half::<false>(),
            PairLoop::Fastest if half => self.interactions_half::<true>(),
            PairLoop::Fastest if scalar => self.interactions_plain_fluid(),
            PairLoop::Fastest if plain => self.interactions::<false>(),
            _ if plain => {
                // the reference loop reads every particle's S, which an inviscid model does not carry: zero
                // for the loop's length
                let total = self.model.particles.len();
                self.model.particles.s.resize(total);
                self.interactions::<true>();
                self.model.particles.s = SymTensors::new();
            }
            _ => self.interactions::<true>(),
        }
        if self.needs.walls {
            self.wall_forces();
        }
        if self.axis.on {
            // (an axisymmetric evaluation entered the planar fields before the gradient pass)
            self.hoop_factors();
            self.leave_planar();
            self.add_hoop_terms();
        }
        if self.needs.solid {
            self.finish_stress_rates();
        }
    }
}
