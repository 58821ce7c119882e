//! The time step: LS-DYNA's CFL condition with Monaghan's viscous correction, the viscous diffusion limit
//! and the force criterion, and the floor below which a run stops.

use super::rates::Rate;
use super::{Simulation, MIN_DT_FRACTION_OF_END_TIME};
use crate::error::{CoreError, Result};
use crate::exec::Merge;
use crate::kernel::Kernel;
use crate::types::{Tensor, Vector};

/// What limits a particle's time step besides its own state.
#[derive(Debug, Clone, Copy)]
pub(super) struct StepLimits<'a> {
    pub(super) visc: crate::monaghan_viscosity::MonaghanViscosity,
    /// Whether some part has a viscosity (`*MAT_NULL` MU).
    pub(super) viscous: bool,
    pub(super) tssfac: f64,
    pub(super) parts: &'a [crate::model::Part],
    /// An axisymmetric model's half kernel support (in h): see [`axis_stiffening`].
    pub(super) axis: Option<f64>,
}

/// How much the rings next to the axis of an axisymmetric model are stiffened: a particle's mass is ∝ r,
/// and its pair forces are those of the rings around it, out to r + support, so its highest frequency
/// grows like √(1 + ½ support / r) (a ring at r = Δ/2 with h = 1.2 Δ: 1.8×). The CFL signal speed is scaled
/// by this factor; far from the axis it tends to 1.
#[inline(always)]
pub(super) fn axis_stiffening(half_support: f64, h: f64, radius: f64) -> f64 {
    (1.0 + half_support * h / radius).sqrt()
}

impl<'a> StepLimits<'a> {
    /// The limits of a model's `control` and `parts`; `viscous`: whether some part has a viscosity.
    pub(super) fn of(
        control: &crate::model::Control,
        parts: &'a [crate::model::Part],
        viscous: bool,
        half_support: f64,
    ) -> Self {
        Self {
            visc: control.viscosity,
            viscous,
            tssfac: control.tssfac,
            parts,
            axis: control.axisymmetric.then_some(half_support),
        }
    }

    /// The time step (before TSSFAC) a particle of sound speed c, velocity v, smoothing length h and
    /// density ρ allows (`state`), of part `part`, with its rates `r` and renormalisation correction `corr`
    /// if it has one (and its position `x`, for an axisymmetric model's [`axis_stiffening`]): h over the
    /// signal speed, the viscous diffusion limit and √(h/|a|).
    #[inline(always)]
    pub(super) fn dt<const D: usize>(
        &self,
        (c, v, h, rho): (f64, &Vector<D>, f64, f64),
        x: &Vector<D>,
        part: usize,
        r: &Rate<D>,
        corr: Option<&Tensor<D>>,
    ) -> f64 {
        // a renormalised gradient stiffens the particle by up to the size of its correction Cᵢ
        let mut stiffening = match corr {
            Some(corr) => (corr.norm() / (D as f64).sqrt()).max(1.0),
            None => 1.0,
        };
        if let Some(half_support) = self.axis {
            stiffening *= axis_stiffening(half_support, h, x[0]);
        }
        let visc = self.visc;
        let signal = c * stiffening + v.norm() + 0.6 * (visc.alpha * c + visc.beta * r.mu_max);
        let mut dt = h / signal;
        // (only `*MAT_NULL` has a viscosity)
        let mu = if self.viscous {
            self.parts[part].material.viscosity()
        } else {
            0.0
        };
        if mu > 0.0 {
            // viscous diffusion limit (Morris, Fox & Zhu 1997), before the TSSFAC factor
            dt = dt.min(0.125 * h * h * rho / mu / self.tssfac.max(1e-300));
        }
        let a = r.a.norm();
        if a > 0.0 {
            dt = dt.min((h / a).sqrt());
        }
        dt
    }
}

/// The first `n` renormalisation corrections Cᵢ of `corr` with a renormalised form of `control`, which
/// stiffen the particles (see [`StepLimits::dt`]); none otherwise (nor before the first evaluation).
pub(super) fn kept_corrections<'a, const D: usize>(
    control: &crate::model::Control,
    corr: &'a [Tensor<D>],
    n: usize,
) -> &'a [Tensor<D>] {
    if control.iform.is_renormalised() && corr.len() >= n {
        &corr[..n]
    } else {
        &[]
    }
}

/// What the corrector finds besides the particles' new state: whether it deactivated a particle, and the
/// smallest time step a particle allows (before TSSFAC) with the first particle that allows it.
#[derive(Debug, Clone, Copy)]
pub(super) struct Corrected {
    pub(super) deactivated: bool,
    pub(super) dt: f64,
    pub(super) who: usize,
}

impl Default for Corrected {
    fn default() -> Self {
        Self {
            deactivated: false,
            dt: f64::INFINITY,
            who: 0,
        }
    }
}

impl Corrected {
    /// Particle `i`'s time step `dt`, taken if it is below the smallest so far (the first of equal ones
    /// stays, and a NaN is passed over).
    #[inline(always)]
    pub(super) fn offer(&mut self, dt: f64, i: usize) {
        if dt < self.dt {
            self.dt = dt;
            self.who = i;
        }
    }
}

impl Merge for Corrected {
    fn merge(self, later: Self) -> Self {
        // (the earlier chunk's particle wins a tie, as it does in one pass)
        let (dt, who) = if later.dt < self.dt {
            (later.dt, later.who)
        } else {
            (self.dt, self.who)
        };
        Self {
            deactivated: self.deactivated | later.deactivated,
            dt,
            who,
        }
    }
}

impl<const D: usize, K: Kernel> Simulation<D, K> {
    /// The CFL time step of the current state (a step's corrector finds it as it updates the particles,
    /// [`Corrected`]; this pass serves the first step).
    pub(super) fn next_dt(&mut self) -> Result<f64> {
        let p = &self.model.particles;
        let limits = StepLimits::of(
            &self.model.control,
            &self.model.parts,
            self.needs.viscous,
            0.5 * K::SUPPORT,
        );
        let mut best = Corrected::default();
        // (cut to one length, so that one bounds check serves every array)
        let n = self.n_real;
        let (active, c, v, h) = (&p.active[..n], &p.c[..n], &p.v[..n], &p.h[..n]);
        let (rho, part, rates) = (&p.rho[..n], &p.part[..n], &self.rates[..n]);
        let corr = kept_corrections(&self.model.control, &self.grad.corr, n);
        for i in 0..n {
            if active[i] {
                let state = (c[i], &v[i], h[i], rho[i]);
                best.offer(
                    limits.dt(state, &p.x[i], part[i], &rates[i], corr.get(i)),
                    i,
                );
            }
        }
        self.finish_dt(best)
    }

    /// The next time step from the smallest that a particle allows, `best` (before TSSFAC), and that
    /// particle: TSSFAC times it, or an error if it is below the floor.
    pub(super) fn finish_dt(&mut self, best: Corrected) -> Result<f64> {
        let dt = self.model.control.tssfac * best.dt;
        self.dt_particle = self.model.particles.id.get(best.who).copied().unwrap_or(0);
        let c = &self.model.control;
        if !dt.is_finite() {
            // nothing limits the step (no active particle, no signal): cover the remaining time at once
            return Ok((c.end_time - self.time).max(f64::MIN_POSITIVE));
        }
        // besides the case's floor, no run may need more than 1e12 steps: a step below 1e-12 of the end
        // time means the run has collapsed (or a particle is absurdly fast) and would never finish
        let floor = c.dt_min.max(MIN_DT_FRACTION_OF_END_TIME * c.end_time);
        if dt < floor || dt <= 0.0 {
            return Err(CoreError::TimeStepTooSmall {
                dt,
                dt_min: floor,
                step: self.step,
                time: self.time,
                id: self.dt_particle,
            });
        }
        Ok(dt)
    }
}
