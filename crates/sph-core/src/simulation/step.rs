//! One leapfrog step: the predictor, the evaluation at the predicted state, the corrector (which also
//! finds the next time step), and the rollback of a step that failed.

use std::time::Instant;

use super::rates::StressRate;
use super::timestep::{kept_corrections, Corrected, StepLimits};
use super::Simulation;
use crate::diagnostics::Diagnostics;
use crate::error::Result;
use crate::exec::task_len;
use crate::exec::{chunk_of, for_chunks};
use crate::formulation::DensityUpdate;
use crate::kernel::Kernel;
use crate::packed::{SymSliceMut, SymTensors};
use crate::smoothing_length::HState;
use crate::types::{Tensor, Vector};

/// What the predictor writes, per particle: x, v, ρ, e, h; S, S½, α, α½ (see [`for_chunks`]).
pub(super) type PredictorOut<'a, const D: usize> = (
    (
        &'a mut [Vector<D>],
        &'a mut [Vector<D>],
        &'a mut [f64],
        &'a mut [f64],
        &'a mut [f64],
    ),
    (
        SymSliceMut<'a, D>,
        SymSliceMut<'a, D>,
        SymSliceMut<'a, D>,
        SymSliceMut<'a, D>,
    ),
);

/// What the corrector writes, per particle: v, ρ, e, p, c, whether active; εₚ, T, damage, whether failed;
/// S, α.
pub(super) type CorrectorOut<'a, const D: usize> = (
    (
        &'a mut [Vector<D>],
        &'a mut [f64],
        &'a mut [f64],
        &'a mut [f64],
        &'a mut [f64],
        &'a mut [bool],
    ),
    (&'a mut [f64], &'a mut [f64], &'a mut [f64], &'a mut [bool]),
    (SymSliceMut<'a, D>, SymSliceMut<'a, D>),
);

/// Pressure and sound speed of a particle; failed material carries no tension.
#[inline]
pub(super) fn eos_of(
    material: &crate::material::Material,
    rho: f64,
    e: f64,
    failed: bool,
) -> (f64, f64) {
    let (p, c) = material.pressure(rho, e);
    if failed {
        (p.max(0.0), c)
    } else {
        (p, c)
    }
}

/// The stress at the end of a step from its half-step value and the rates `r` (and the back stress at the
/// end, `alpha`), returned to the yield surface at the particle's plastic strain, temperature and failure
/// state.
#[inline]
pub(super) fn stress_at_end<const D: usize>(
    material: &crate::material::Material,
    s_half: Tensor<D>,
    alpha: Tensor<D>,
    r: &StressRate<D>,
    (eps_p, temperature, failed): (f64, f64, bool),
    dt: f64,
) -> crate::solid::Returned<D> {
    material.return_map(
        s_half + r.ds * (0.5 * dt),
        alpha,
        eps_p,
        r.eps_rate,
        temperature,
        failed,
    )
}

/// The half-step velocity v + dt/2 a, constrained (bit a of `mask`).
#[inline]
pub(super) fn half_kick<const D: usize>(
    v: &Vector<D>,
    a: &Vector<D>,
    dt: f64,
    mask: u8,
) -> Vector<D> {
    let mut v_half = v + a * (0.5 * dt);
    constrain(&mut v_half, mask);
    v_half
}

/// Zeroes the constrained components (bit a of `mask`) of a vector.
#[inline]
pub(super) fn constrain<const D: usize>(v: &mut Vector<D>, mask: u8) {
    if mask != 0 {
        for a in 0..D {
            if mask & (1 << a) != 0 {
                v[a] = 0.0;
            }
        }
    }
}

/// The half-step values the corrector reads besides the saved start: the deviatoric stresses and back
/// stresses (packed; α½ only with kinematic hardening), and the particles a rigid wall reflected in the
/// prediction, in order, with their reflected half-step velocities.
#[derive(Debug, Default)]
pub(super) struct HalfStep<const D: usize> {
    pub(super) s: SymTensors<D>,
    pub(super) alpha: SymTensors<D>,
    pub(super) reflected: Vec<(usize, Vector<D>)>,
}

impl<const D: usize, K: Kernel> Simulation<D, K> {
    /// Advances one time step. On error the state of the last good step is restored.
    ///
    /// A step splits its passes among rayon's threads when the last evaluation had at least
    /// [`Self::set_parallel_pairs`] pairs and there is more than one thread; otherwise it runs on the
    /// calling thread alone. Either way every sum is taken in the same order: the results do not depend on
    /// the number of threads.
    pub fn step(&mut self) -> Result<Diagnostics> {
        self.set_serial(
            self.pairs < self.threads.parallel_pairs || rayon::current_num_threads() == 1,
        );
        if self.threads.serial {
            self.step_in_pool()
        } else {
            // the whole step on one of rayon's threads: its parallel passes then start from inside the
            // pool, instead of each handing its work to the pool and sleeping until it is done
            rayon::scope(|_| self.step_in_pool())
        }
    }

    /// Sets the fewest directed pairs of real particles (counted in the last evaluation) for which a step
    /// splits its work among rayon's threads (default [`super::PARALLEL_PAIRS`]; 0: always, when there are
    /// several). The results are the same either way, to the bit.
    pub fn set_parallel_pairs(&mut self, pairs: usize) {
        self.threads.parallel_pairs = pairs;
    }

    /// Runs the passes, the neighbour search's too, on the calling thread alone (`serial`) or split among
    /// rayon's threads.
    pub(super) fn set_serial(&mut self, serial: bool) {
        self.threads.serial = serial;
        self.lists.cells.set_serial(serial);
    }

    /// [`Self::step`], on a thread of the pool.
    pub(super) fn step_in_pool(&mut self) -> Result<Diagnostics> {
        let t0 = Instant::now();
        let ncbs = self.model.control.ncbs.max(1) as u64;
        let pending = self.scratch.pending_order.take();
        // sorting renumbers the particles and so discards the neighbour lists: sort only when they are about
        // to be rebuilt anyway
        if self.step > 0 && self.step.is_multiple_of(ncbs) && self.rebuild_due_soon() {
            self.reorder_by_cell(pending);
        }
        self.save();
        let dt = self.dt;
        let n = self.n_real;
        let summation = self.model.control.density == DensityUpdate::Summation;
        {
            // the particle arrays, taken apart: the outputs cut to the real particles, for the threads'
            // chunks
            let crate::particles::Particles {
                x,
                v,
                rho,
                e,
                h,
                h0,
                part,
                active,
                constraint,
                s,
                alpha,
                eps_p,
                temperature,
                failed,
                ..
            } = &mut self.model.particles;
            let (h0, part, active, constraint) =
                (&h0[..n], &part[..n], &active[..n], &constraint[..n]);
            let (eps_p, temperature, failed) = (&eps_p[..n], &temperature[..n], &failed[..n]);
            let (rates, stress_rates) = (&self.rates[..n], &self.stress_rates[..]);
            let (parts, kinematic, time) = (&self.model.parts, self.needs.kinematic, self.time);
            let dalpha = &self.dalpha;
            let first = |base: usize, len: usize, out: PredictorOut<D>| {
                let ((x, v, rho, e, h), (mut s, mut s_half, mut alpha, mut alpha_half)) = out;
                // the chunk's particles base..base + len, particle k of the chunk at k in every array
                let (x, v, rho, e, h) = (
                    &mut x[..len],
                    &mut v[..len],
                    &mut rho[..len],
                    &mut e[..len],
                    &mut h[..len],
                );
                let (h0, part) = (&h0[base..base + len], &part[base..base + len]);
                let (active, constraint) =
                    (&active[base..base + len], &constraint[base..base + len]);
                let (eps_p, temperature, failed) = (
                    &eps_p[base..base + len],
                    &temperature[base..base + len],
                    &failed[base..base + len],
                );
                let rates = &rates[base..base + len];
                let stress_rates = chunk_of(stress_rates, base, len);
                let dalpha = dalpha.chunk(base, len);
                for k in 0..len {
                    if !active[k] {
                        continue;
                    }
                    let r = &rates[k];
                    // (the half-step velocity, density and energy are not kept: the corrector takes them
                    // as the means of the start's, kept for a rollback, and the predicted end's)
                    let v_half = half_kick(&v[k], &r.a, dt, constraint[k]);
                    let rho_half = rho[k] + 0.5 * dt * r.drho;
                    let e_half = e[k] + 0.5 * dt * r.de;
                    x[k] += v_half * dt;
                    let part = &parts[part[k]];
                    let section = &part.section;
                    let hs = HState {
                        h: h[k],
                        h0: h0[k],
                        rho: rho[k],
                        rho0: part.material.rho0(),
                        div_v: r.div_v,
                        dim: D,
                        time,
                    };
                    let h_new = section.law.advance(&hs, dt);
                    h[k] = h_new.clamp(section.hmin * h0[k], section.hmax * h0[k]);
                    v[k] = v_half + r.a * (0.5 * dt);
                    constrain(&mut v[k], constraint[k]);
                    if !summation {
                        rho[k] = rho_half + 0.5 * dt * r.drho;
                    }
                    e[k] = e_half + 0.5 * dt * r.de;
                    let material = &part.material;
                    if material.is_solid() {
                        let sr = &stress_rates[k];
                        let s_mid = s.get(k) + sr.ds * (0.5 * dt);
                        s_half.set(k, &s_mid);
                        // (α̇ and α are zero without kinematic hardening)
                        let alpha_end = if kinematic {
                            let da = dalpha.get(k) * (0.5 * dt);
                            let alpha_mid = alpha.get(k) + da;
                            alpha_half.set(k, &alpha_mid);
                            alpha_mid + da
                        } else {
                            Tensor::<D>::zeros()
                        };
                        // the predicted stress, returned to the yield surface without committing plastic
                        // strain
                        let state = (eps_p[k], temperature[k], failed[k]);
                        let ret = stress_at_end(material, s_mid, alpha_end, sr, state, dt);
                        s.set(k, &ret.s);
                        if kinematic {
                            alpha.set(k, &ret.alpha);
                        }
                    }
                }
            };
            let out = (
                (
                    &mut x[..n],
                    &mut v[..n],
                    &mut rho[..n],
                    &mut e[..n],
                    &mut h[..n],
                ),
                (
                    s.first_mut(n),
                    self.half.s.first_mut(n),
                    alpha.first_mut(n),
                    self.half.alpha.first_mut(n),
                ),
            );
            for_chunks(
                0,
                n,
                task_len(self.threads.serial, self.threads.update_chunk),
                out,
                &first,
            );
            let (x, v) = (&mut x[..n], &mut v[..n]);
            // rigid walls: particles that crossed a plane are reflected back, each plane in turn; the
            // corrector cannot take a reflected half-step velocity from the start's, so it is kept
            self.half.reflected.clear();
            let planes = &self.model.planes;
            if !planes.is_empty() {
                let saved_v = &self.saved.v[..n];
                for i in 0..n {
                    let mut v_half = None;
                    for plane in planes {
                        if plane.distance(&x[i]) < 0.0 {
                            x[i] = plane.reflect_point(&x[i]);
                            v[i] = plane.reflect_vector(&v[i]);
                            // (the predictor's, as it computed it from the same start)
                            let vh = v_half.unwrap_or_else(|| {
                                half_kick(&saved_v[i], &rates[i].a, dt, constraint[i])
                            });
                            v_half = Some(plane.reflect_vector(&vh));
                        }
                    }
                    if let Some(vh) = v_half {
                        self.half.reflected.push((i, vh));
                    }
                }
            }
        }
        self.time += dt;
        self.times.update += t0.elapsed();
        self.evaluate();
        let t1 = Instant::now();
        let corrected: Corrected = {
            // (taken apart as in the first half step)
            let crate::particles::Particles {
                v,
                rho,
                e,
                h,
                p: pressure,
                c: sound_speed,
                part,
                active,
                constraint,
                s,
                alpha,
                eps_p,
                temperature,
                damage,
                failed,
                ..
            } = &mut self.model.particles;
            let (part, constraint, h) = (&part[..n], &constraint[..n], &h[..n]);
            let (rates, stress_rates) = (&self.rates[..n], &self.stress_rates[..]);
            let saved = &self.saved;
            let (v0, rho0, e0) = (&saved.v[..n], &saved.rho[..n], &saved.e[..n]);
            let (s_half, alpha_half, dalpha) = (&self.half.s, &self.half.alpha, &self.dalpha);
            let reflected = &self.half.reflected[..];
            let (parts, kinematic) = (&self.model.parts, self.needs.kinematic);
            let maxvel = self.model.control.maxvel;
            let (control, viscous) = (&self.model.control, self.needs.viscous);
            let limits = StepLimits::of(control, &self.model.parts, viscous);
            let corr = kept_corrections(control, &self.grad.corr, n);
            let last = |base: usize, len: usize, out: CorrectorOut<D>| {
                let (
                    (v, rho, e, pressure, sound_speed, active),
                    (eps_p, temperature, damage, failed),
                    (mut s, mut alpha),
                ) = out;
                // the chunk's particles base..base + len, particle k of the chunk at k in every array
                let (v, rho, e) = (&mut v[..len], &mut rho[..len], &mut e[..len]);
                let (pressure, sound_speed) = (&mut pressure[..len], &mut sound_speed[..len]);
                let active = &mut active[..len];
                let (eps_p, temperature) = (&mut eps_p[..len], &mut temperature[..len]);
                let (damage, failed) = (&mut damage[..len], &mut failed[..len]);
                let (part, constraint) = (&part[base..base + len], &constraint[base..base + len]);
                let (h, corr) = (&h[base..base + len], chunk_of(corr, base, len));
                let rates = &rates[base..base + len];
                let stress_rates = chunk_of(stress_rates, base, len);
                let (v0, rho0, e0) = (
                    &v0[base..base + len],
                    &rho0[base..base + len],
                    &e0[base..base + len],
                );
                let (s_half, alpha_half) = (s_half.chunk(base, len), alpha_half.chunk(base, len));
                let dalpha = dalpha.chunk(base, len);
                // the chunk's reflected particles, in the order of their (whole-model) indices
                let from = reflected.partition_point(|&(i, _)| i < base);
                let to = reflected.partition_point(|&(i, _)| i < base + len);
                let mut reflected = reflected[from..to].iter().peekable();
                let mut found = Corrected::default();
                for k in 0..len {
                    if !active[k] {
                        continue;
                    }
                    let r = &rates[k];
                    // the half step's values, the means of the start's and the predicted end's (vₙ + Δt/2 aₙ
                    // = (vₙ + ṽₙ₊₁)/2 with ṽₙ₊₁ = vₙ + Δt aₙ), but where a wall reflected the particle
                    let i = base + k;
                    while reflected.next_if(|&&(j, _)| j < i).is_some() {}
                    let v_half = match reflected.next_if(|&&(j, _)| j == i) {
                        Some(&(_, vh)) => vh,
                        None => {
                            let mut vh = (v0[k] + v[k]) * 0.5;
                            constrain(&mut vh, constraint[k]);
                            vh
                        }
                    };
                    v[k] = v_half + r.a * (0.5 * dt);
                    constrain(&mut v[k], constraint[k]);
                    if !summation {
                        rho[k] = 0.5 * (rho0[k] + rho[k]) + 0.5 * dt * r.drho;
                    }
                    e[k] = 0.5 * (e0[k] + e[k]) + 0.5 * dt * r.de;
                    let material = &parts[part[k]].material;
                    if material.is_solid() {
                        let sr = &stress_rates[k];
                        let alpha_end = if kinematic {
                            alpha_half.get(k) + dalpha.get(k) * (0.5 * dt)
                        } else {
                            Tensor::<D>::zeros()
                        };
                        let state = (eps_p[k], temperature[k], failed[k]);
                        let ret = stress_at_end(material, s_half.get(k), alpha_end, sr, state, dt);
                        s.set(k, &ret.s);
                        if kinematic {
                            alpha.set(k, &ret.alpha);
                        }
                        if ret.d_eps_p > 0.0 {
                            eps_p[k] += ret.d_eps_p;
                            match material {
                                crate::material::Material::PlasticKinematic(m)
                                    if eps_p[k] > m.fs =>
                                {
                                    failed[k] = true;
                                }
                                crate::material::Material::JohnsonCook(m) => {
                                    // adiabatic: all plastic work heats the material
                                    temperature[k] +=
                                        ret.yield_stress * ret.d_eps_p / (rho[k] * m.cp);
                                    if m.has_damage() {
                                        // the triaxiality from the step's start pressure (none in
                                        // molten material, which has no flow stress)
                                        let triaxiality = if ret.yield_stress > 0.0 {
                                            -pressure[k] / ret.yield_stress
                                        } else {
                                            0.0
                                        };
                                        let eps_f = m.failure_strain(
                                            triaxiality,
                                            sr.eps_rate,
                                            temperature[k],
                                        );
                                        damage[k] += ret.d_eps_p / eps_f;
                                        if damage[k] >= 1.0 {
                                            failed[k] = true;
                                        }
                                    }
                                }
                                _ => {}
                            }
                        }
                    }
                    let (mut pr, c) = eos_of(material, rho[k], e[k], failed[k]);
                    if let crate::material::Material::JohnsonCook(m) = material {
                        let spalls = match m.spall {
                            2 => crate::solid::max_principal_reaches(&s.get(k), pr, -m.pc),
                            3 => pr < m.pc,
                            _ => false,
                        };
                        if spalls && !failed[k] {
                            failed[k] = true;
                            pr = pr.max(0.0);
                        }
                    }
                    if failed[k] {
                        s.set_if_carried(k, &Tensor::<D>::zeros());
                        alpha.set_if_carried(k, &Tensor::<D>::zeros());
                    }
                    pressure[k] = pr;
                    sound_speed[k] = c;
                    if v[k].norm() > maxvel && active[k] {
                        active[k] = false;
                        found.deactivated = true;
                    } else {
                        // the time step it allows at its new state (the rates are this evaluation's)
                        let state = (c, &v[k], h[k], rho[k]);
                        found.offer(limits.dt(state, part[k], r, corr.get(k)), base + k);
                    }
                }
                found
            };
            let out = (
                (
                    &mut v[..n],
                    &mut rho[..n],
                    &mut e[..n],
                    &mut pressure[..n],
                    &mut sound_speed[..n],
                    &mut active[..n],
                ),
                (
                    &mut eps_p[..n],
                    &mut temperature[..n],
                    &mut damage[..n],
                    &mut failed[..n],
                ),
                (s.first_mut(n), alpha.first_mut(n)),
            );
            for_chunks(
                0,
                n,
                task_len(self.threads.serial, self.threads.update_chunk),
                out,
                &last,
            )
        };
        if corrected.deactivated {
            // the lists were built for the active particles only
            self.invalidate_lists();
        }
        self.step += 1;
        let result = self
            .check_finite()
            .and_then(|_| self.check_h_collapse())
            .and_then(|_| self.finish_dt(corrected));
        self.times.update += t1.elapsed();
        match result {
            Ok(dt_next) => {
                self.dt = dt_next;
                Ok(self.diagnostics())
            }
            Err(e) => {
                self.restore();
                Err(e)
            }
        }
    }
}
