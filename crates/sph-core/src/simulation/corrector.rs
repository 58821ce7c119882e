//! The corrector of the leapfrog step: from the half-step values and the rates evaluated at the predicted
//! state, vⁿ⁺¹ = v½ + dt/2 aⁿ⁺¹ (likewise ρ, e), the stress returned to the yield surface with its plastic
//! strain committed (adiabatic heating, damage and failure, spall), the pressure, and the time step each
//! particle allows at its new state.

use super::predictor::{constrain, stress_at_end};
use super::rates::{Rate, StressRate};
use super::timestep::{kept_corrections, Corrected, StepLimits};
use super::Simulation;
use crate::exec::{chunk_of, for_chunks, task_len};
use crate::formulation::DensityUpdate;
use crate::kernel::Kernel;
use crate::material::Material;
use crate::model::Part;
use crate::packed::{SymSliceMut, SymTensors};
use crate::solid::Returned;
use crate::types::{Tensor, Vector};

/// What the corrector writes, per particle: v, ρ, e, p, c, whether active; εₚ, T, damage, whether failed;
/// S, α.
type CorrectorOut<'a, const D: usize> = (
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

/// What the corrector reads besides its outputs: the real particles' other arrays, the step's start, the
/// half step, this evaluation's rates, and the step's constants.
struct CorrectorInputs<'a, const D: usize> {
    part: &'a [usize],
    constraint: &'a [u8],
    h: &'a [f64],
    rates: &'a [Rate<D>],
    stress_rates: &'a [StressRate<D>],
    /// The start of the step: v, ρ, e.
    v0: &'a [Vector<D>],
    rho0: &'a [f64],
    e0: &'a [f64],
    s_half: &'a SymTensors<D>,
    alpha_half: &'a SymTensors<D>,
    dalpha: &'a SymTensors<D>,
    /// The particles a rigid wall reflected, with their half-step velocities, in index order.
    reflected: &'a [(usize, Vector<D>)],
    corr: &'a [Tensor<D>],
    parts: &'a [Part],
    limits: StepLimits<'a>,
    kinematic: bool,
    summation: bool,
    maxvel: f64,
    /// The positions at the step's end, for the active box.
    x: &'a [Vector<D>],
    active_box: Option<crate::model::ActiveBox>,
    dt: f64,
}

/// Pressure and sound speed of a particle; failed material carries no tension.
#[inline]
pub(super) fn eos_of(material: &Material, rho: f64, e: f64, failed: bool) -> (f64, f64) {
    let (p, c) = material.pressure(rho, e);
    if failed {
        (p.max(0.0), c)
    } else {
        (p, c)
    }
}

/// Commits the plastic strain increment of the return map `ret` (at the stress rates `sr`, density `rho`
/// and the step's start pressure `p`) to a particle's εₚ, temperature, damage and failure: failure at FS
/// (`*MAT_PLASTIC_KINEMATIC`); adiabatic heating ΔT = σ_y Δεₚ / (ρ c_p) and the Johnson–Cook damage
/// D += Δεₚ / ε_f(σ*, ε̇, T), failing at D ≥ 1 (`*MAT_JOHNSON_COOK`).
#[inline]
fn commit_plastic_strain<const D: usize>(
    material: &Material,
    ret: &Returned<D>,
    sr: &StressRate<D>,
    (rho, p): (f64, f64),
    (eps_p, temperature, damage, failed): (&mut f64, &mut f64, &mut f64, &mut bool),
) {
    if ret.d_eps_p <= 0.0 {
        return;
    }
    *eps_p += ret.d_eps_p;
    match material {
        Material::PlasticKinematic(m) if *eps_p > m.fs => {
            *failed = true;
        }
        Material::JohnsonCook(m) => {
            // adiabatic: all plastic work heats the material
            *temperature += ret.yield_stress * ret.d_eps_p / (rho * m.cp);
            if m.has_damage() {
                // the triaxiality from the step's start pressure (none in molten material, which has no
                // flow stress)
                let triaxiality = if ret.yield_stress > 0.0 {
                    -p / ret.yield_stress
                } else {
                    0.0
                };
                let eps_f = m.failure_strain(triaxiality, sr.eps_rate, *temperature);
                *damage += ret.d_eps_p / eps_f;
                if *damage >= 1.0 {
                    *failed = true;
                }
            }
        }
        _ => {}
    }
}

/// Johnson–Cook spall (SPALL 2: the largest principal stress of σ = `s()` − p I reaches −PC; 3: the
/// pressure falls below PC): a particle that spalls fails and keeps no tension. Returns the pressure.
#[inline]
fn spall<const D: usize>(
    material: &Material,
    s: impl FnOnce() -> Tensor<D>,
    p: f64,
    failed: &mut bool,
) -> f64 {
    let Material::JohnsonCook(m) = material else {
        return p;
    };
    let spalls = match m.spall {
        2 => crate::solid::max_principal_reaches(&s(), p, -m.pc),
        3 => p < m.pc,
        _ => false,
    };
    if spalls && !*failed {
        *failed = true;
        return p.max(0.0);
    }
    p
}

impl<const D: usize> CorrectorInputs<'_, D> {
    /// Corrects the particles `base..base + len`; `out` holds their outputs, particle k of the chunk at k.
    /// Returns what the chunk found: a deactivated particle, the smallest time step.
    #[inline(always)]
    fn chunk(&self, base: usize, len: usize, out: CorrectorOut<D>) -> Corrected {
        let (
            (v, rho, e, pressure, sound_speed, active),
            (eps_p, temperature, damage, failed),
            (mut s, mut alpha),
        ) = out;
        let dt = self.dt;
        // the chunk's particles base..base + len, particle k of the chunk at k in every array
        let (v, rho, e) = (&mut v[..len], &mut rho[..len], &mut e[..len]);
        let (pressure, sound_speed) = (&mut pressure[..len], &mut sound_speed[..len]);
        let active = &mut active[..len];
        let (eps_p, temperature) = (&mut eps_p[..len], &mut temperature[..len]);
        let (damage, failed) = (&mut damage[..len], &mut failed[..len]);
        let (part, constraint) = (
            &self.part[base..base + len],
            &self.constraint[base..base + len],
        );
        let (h, corr) = (&self.h[base..base + len], chunk_of(self.corr, base, len));
        let x = &self.x[base..base + len];
        let rates = &self.rates[base..base + len];
        let stress_rates = chunk_of(self.stress_rates, base, len);
        let (v0, rho0, e0) = (
            &self.v0[base..base + len],
            &self.rho0[base..base + len],
            &self.e0[base..base + len],
        );
        let (s_half, alpha_half) = (
            self.s_half.chunk(base, len),
            self.alpha_half.chunk(base, len),
        );
        let dalpha = self.dalpha.chunk(base, len);
        // the chunk's reflected particles, in the order of their (whole-model) indices
        let from = self.reflected.partition_point(|&(i, _)| i < base);
        let to = self.reflected.partition_point(|&(i, _)| i < base + len);
        let mut reflected = self.reflected[from..to].iter().peekable();
        let mut found = Corrected::default();
        for k in 0..len {
            if !active[k] {
                continue;
            }
            let r = &rates[k];
            // the half step's values, the means of the start's and the predicted end's (vₙ + Δt/2 aₙ =
            // (vₙ + ṽₙ₊₁)/2 with ṽₙ₊₁ = vₙ + Δt aₙ), but where a wall reflected the particle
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
            if !self.summation {
                rho[k] = 0.5 * (rho0[k] + rho[k]) + 0.5 * dt * r.drho;
            }
            e[k] = 0.5 * (e0[k] + e[k]) + 0.5 * dt * r.de;
            let material = &self.parts[part[k]].material;
            if material.is_solid() {
                let sr = &stress_rates[k];
                let alpha_end = if self.kinematic {
                    alpha_half.get(k) + dalpha.get(k) * (0.5 * dt)
                } else {
                    Tensor::<D>::zeros()
                };
                let state = (eps_p[k], temperature[k], failed[k]);
                let ret = stress_at_end(material, s_half.get(k), alpha_end, sr, state, dt);
                s.set(k, &ret.s);
                if self.kinematic {
                    alpha.set(k, &ret.alpha);
                }
                let committed = (
                    &mut eps_p[k],
                    &mut temperature[k],
                    &mut damage[k],
                    &mut failed[k],
                );
                commit_plastic_strain(material, &ret, sr, (rho[k], pressure[k]), committed);
            }
            let (pr, c) = eos_of(material, rho[k], e[k], failed[k]);
            let pr = spall(material, || s.get(k), pr, &mut failed[k]);
            if failed[k] {
                s.set_if_carried(k, &Tensor::<D>::zeros());
                alpha.set_if_carried(k, &Tensor::<D>::zeros());
            }
            pressure[k] = pr;
            sound_speed[k] = c;
            let outside = self.active_box.is_some_and(|b| !b.contains(&x[k]));
            if active[k] && (v[k].norm() > self.maxvel || outside) {
                active[k] = false;
                found.deactivated = true;
            } else {
                // the time step it allows at its new state (the rates are this evaluation's)
                let state = (c, &v[k], h[k], rho[k]);
                found.offer(
                    self.limits.dt(state, &x[k], part[k], r, corr.get(k)),
                    base + k,
                );
            }
        }
        found
    }
}

impl<const D: usize, K: Kernel> Simulation<D, K> {
    /// The corrector over the real particles, chunk by chunk among the threads; returns what it found
    /// (a deactivated particle, the smallest time step and the particle that allows it).
    pub(super) fn correct(&mut self) -> Corrected {
        let n = self.n_real;
        // the particle arrays taken apart, as in the predictor
        let crate::particles::Particles {
            x,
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
        let control = &self.model.control;
        let saved = &self.saved;
        let inputs = CorrectorInputs {
            part: &part[..n],
            constraint: &constraint[..n],
            h: &h[..n],
            rates: &self.rates[..n],
            stress_rates: &self.stress_rates[..],
            v0: &saved.v[..n],
            rho0: &saved.rho[..n],
            e0: &saved.e[..n],
            s_half: &self.half.s,
            alpha_half: &self.half.alpha,
            dalpha: &self.dalpha,
            reflected: &self.half.reflected[..],
            corr: kept_corrections(control, &self.grad.corr, n),
            parts: &self.model.parts,
            limits: StepLimits::of(
                control,
                &self.model.parts,
                self.needs.viscous,
                0.5 * K::SUPPORT,
            ),
            kinematic: self.needs.kinematic,
            summation: control.density == DensityUpdate::Summation,
            maxvel: control.maxvel,
            x: &x[..n],
            active_box: control.active_box,
            dt: self.dt,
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
        let chunk = |base: usize, len: usize, out: CorrectorOut<D>| inputs.chunk(base, len, out);
        let min_len = task_len(self.threads.serial, self.threads.update_chunk);
        for_chunks(0, n, min_len, out, &chunk)
    }
}
