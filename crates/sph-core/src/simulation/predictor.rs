//! The predictor of the leapfrog step: from the start of the step and the last evaluation's rates, the
//! half kick v½ = vⁿ + dt/2 aⁿ, the drift xⁿ⁺¹ = xⁿ + dt v½, the new smoothing length, and the predicted end
//! values vⁿ⁺¹ = v½ + dt/2 aⁿ (likewise ρ, e, S and α) at which the rates are evaluated next; then the
//! rigid walls reflect the particles that crossed them.

use super::rates::{Rate, StressRate};
use super::Simulation;
use crate::exec::{chunk_of, for_chunks, task_len};
use crate::formulation::DensityUpdate;
use crate::kernel::Kernel;
use crate::material::Material;
use crate::model::Part;
use crate::packed::{SymSliceMut, SymTensors};
use crate::smoothing_length::HState;
use crate::solid::Returned;
use crate::types::{Tensor, Vector};

/// What the predictor writes, per particle: x, v, ρ, e, h; S, S½, α, α½ (see [`for_chunks`]).
type PredictorOut<'a, const D: usize> = (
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

/// The half-step values the corrector reads besides the saved start: the deviatoric stresses and back
/// stresses (packed; α½ only with kinematic hardening), and the particles a rigid wall reflected in the
/// prediction, in order, with their reflected half-step velocities.
#[derive(Debug, Default)]
pub(super) struct HalfStep<const D: usize> {
    pub(super) s: SymTensors<D>,
    pub(super) alpha: SymTensors<D>,
    pub(super) reflected: Vec<(usize, Vector<D>)>,
}

/// What the predictor reads besides its outputs: the real particles' other arrays, the last rates and the
/// step's constants.
struct PredictorInputs<'a, const D: usize> {
    h0: &'a [f64],
    part: &'a [usize],
    active: &'a [bool],
    constraint: &'a [u8],
    eps_p: &'a [f64],
    temperature: &'a [f64],
    failed: &'a [bool],
    rates: &'a [Rate<D>],
    stress_rates: &'a [StressRate<D>],
    dalpha: &'a SymTensors<D>,
    parts: &'a [Part],
    kinematic: bool,
    summation: bool,
    time: f64,
    dt: f64,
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

/// The stress at the end of a step from its half-step value and the rates `r` (and the back stress at the
/// end, `alpha`), returned to the yield surface at the particle's plastic strain, temperature and failure
/// state.
#[inline]
pub(super) fn stress_at_end<const D: usize>(
    material: &Material,
    s_half: Tensor<D>,
    alpha: Tensor<D>,
    r: &StressRate<D>,
    (eps_p, temperature, failed): (f64, f64, bool),
    dt: f64,
) -> Returned<D> {
    material.return_map(
        s_half + r.ds * (0.5 * dt),
        alpha,
        eps_p,
        r.eps_rate,
        temperature,
        failed,
    )
}

impl<const D: usize> PredictorInputs<'_, D> {
    /// Predicts the particles `base..base + len`; `out` holds their outputs, particle k of the chunk at k.
    #[inline(always)]
    fn chunk(&self, base: usize, len: usize, out: PredictorOut<D>) {
        let ((x, v, rho, e, h), (mut s, mut s_half, mut alpha, mut alpha_half)) = out;
        let dt = self.dt;
        // the chunk's particles base..base + len, particle k of the chunk at k in every array
        let (x, v, rho, e, h) = (
            &mut x[..len],
            &mut v[..len],
            &mut rho[..len],
            &mut e[..len],
            &mut h[..len],
        );
        let (h0, part) = (&self.h0[base..base + len], &self.part[base..base + len]);
        let (active, constraint) = (
            &self.active[base..base + len],
            &self.constraint[base..base + len],
        );
        let (eps_p, temperature, failed) = (
            &self.eps_p[base..base + len],
            &self.temperature[base..base + len],
            &self.failed[base..base + len],
        );
        let rates = &self.rates[base..base + len];
        let stress_rates = chunk_of(self.stress_rates, base, len);
        let dalpha = self.dalpha.chunk(base, len);
        for k in 0..len {
            if !active[k] {
                continue;
            }
            let r = &rates[k];
            // (the half-step velocity, density and energy are not kept: the corrector takes them as the
            // means of the start's, kept for a rollback, and the predicted end's)
            let v_half = half_kick(&v[k], &r.a, dt, constraint[k]);
            let rho_half = rho[k] + 0.5 * dt * r.drho;
            let e_half = e[k] + 0.5 * dt * r.de;
            x[k] += v_half * dt;
            let part = &self.parts[part[k]];
            h[k] = self.next_h(part, (h[k], h0[k], rho[k]), r.div_v);
            v[k] = v_half + r.a * (0.5 * dt);
            constrain(&mut v[k], constraint[k]);
            if !self.summation {
                rho[k] = rho_half + 0.5 * dt * r.drho;
            }
            e[k] = e_half + 0.5 * dt * r.de;
            let material = &part.material;
            if material.is_solid() {
                let sr = &stress_rates[k];
                let s_mid = s.get(k) + sr.ds * (0.5 * dt);
                s_half.set(k, &s_mid);
                // (α̇ and α are zero without kinematic hardening)
                let alpha_end = if self.kinematic {
                    let da = dalpha.get(k) * (0.5 * dt);
                    let alpha_mid = alpha.get(k) + da;
                    alpha_half.set(k, &alpha_mid);
                    alpha_mid + da
                } else {
                    Tensor::<D>::zeros()
                };
                // the predicted stress, returned to the yield surface without committing plastic strain
                let state = (eps_p[k], temperature[k], failed[k]);
                let ret = stress_at_end(material, s_mid, alpha_end, sr, state, dt);
                s.set(k, &ret.s);
                if self.kinematic {
                    alpha.set(k, &ret.alpha);
                }
            }
        }
    }

    /// The smoothing length at the end of the step of a particle of `part` with h, h₀ and ρ at its start
    /// and the rate's ∇·v: the section's law, bounded by [HMIN, HMAX]·h₀.
    #[inline(always)]
    fn next_h(&self, part: &Part, (h, h0, rho): (f64, f64, f64), div_v: f64) -> f64 {
        let section = &part.section;
        let hs = HState {
            h,
            h0,
            rho,
            rho0: part.material.rho0(),
            div_v,
            dim: D,
            time: self.time,
        };
        let h_new = section.law.advance(&hs, self.dt);
        h_new.clamp(section.hmin * h0, section.hmax * h0)
    }
}

impl<const D: usize, K: Kernel> Simulation<D, K> {
    /// The predictor over the real particles, chunk by chunk among the threads, then the rigid walls'
    /// reflections.
    pub(super) fn predict(&mut self) {
        let dt = self.dt;
        let n = self.n_real;
        // the particle arrays, taken apart: the outputs cut to the real particles, for the threads' chunks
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
        let inputs = PredictorInputs {
            h0: &h0[..n],
            part: &part[..n],
            active: &active[..n],
            constraint: &constraint[..n],
            eps_p: &eps_p[..n],
            temperature: &temperature[..n],
            failed: &failed[..n],
            rates: &self.rates[..n],
            stress_rates: &self.stress_rates[..],
            dalpha: &self.dalpha,
            parts: &self.model.parts,
            kinematic: self.needs.kinematic,
            summation: self.model.control.density == DensityUpdate::Summation,
            time: self.time,
            dt,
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
        let chunk = |base: usize, len: usize, out: PredictorOut<D>| inputs.chunk(base, len, out);
        for_chunks(
            0,
            n,
            task_len(self.threads.serial, self.threads.update_chunk),
            out,
            &chunk,
        );
        self.reflect_at_walls();
    }

    /// Rigid walls: particles that crossed a plane are reflected back, each plane in turn, and those that
    /// crossed a periodic face come in through its partner. The corrector cannot take a reflected half-step
    /// velocity from the start's, so it is kept.
    fn reflect_at_walls(&mut self) {
        let (dt, n) = (self.dt, self.n_real);
        self.half.reflected.clear();
        let planes = &self.model.planes;
        if planes.is_empty() {
            return;
        }
        let p = &mut self.model.particles;
        let (x, v, constraint) = (&mut p.x[..n], &mut p.v[..n], &p.constraint[..n]);
        let (rates, saved_v) = (&self.rates[..n], &self.saved.v[..n]);
        let (mass, kicks) = (&p.mass[..n], &mut self.walls.kicks);
        for i in 0..n {
            let mut v_half = None;
            for (k, plane) in planes.iter().enumerate() {
                let behind = plane.distance(&x[i]) < 0.0;
                if !behind {
                    continue;
                }
                if let Some(shift) = plane.shift {
                    // out through a periodic face, in through its partner (the lists see the jump and are
                    // rebuilt)
                    x[i] += shift;
                } else {
                    x[i] = plane.reflect_point(&x[i]);
                    v[i] = plane.reflect_vector(&v[i]);
                    // (the predictor's, as it computed it from the same start)
                    let vh = v_half
                        .unwrap_or_else(|| half_kick(&saved_v[i], &rates[i].a, dt, constraint[i]));
                    let reflected = plane.reflect_vector(&vh);
                    // the plane took the opposite of the particle's kick
                    kicks[k] -= (reflected - vh) * mass[i];
                    v_half = Some(reflected);
                }
            }
            if let Some(vh) = v_half {
                self.half.reflected.push((i, vh));
            }
        }
    }
}
