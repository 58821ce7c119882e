//! The state at a step's start, kept so that a failed step leaves the last good state, and the checks
//! after a step (non-finite values, states physics does not allow, smoothing lengths collapsed to HMIN).

use super::corrector::eos_of;
use super::Simulation;
use crate::error::{CoreError, Result};
use crate::kernel::Kernel;
use crate::packed::SymTensors;
use crate::types::Vector;

const DENSITY_WHY: &str = "the continuity density cannot turn negative in a flow the time step \
     resolves: a strong shock or an expansion into near-vacuum outran it (lower TSSFAC, raise the \
     viscosity, or take the density by summation)";
const ENERGY_WHY: &str =
    "an ideal gas cannot have negative internal energy: a strong expansion or too weak \
     a viscosity in a shock (lower TSSFAC or raise the viscosity)";
const SOUND_WHY: &str =
    "the equation of state has left the range it holds in (check its coefficients \
     for this compression or expansion)";

/// The real particles' state at the step's start: a failed step goes back to it, and the corrector takes the
/// half-step values as the means of it and the predicted end.
#[derive(Debug, Clone, Default)]
pub(super) struct Saved<const D: usize> {
    /// The time at the step's start (t + Δt − Δt need not give t back).
    pub(super) time: f64,
    pub(super) x: Vec<Vector<D>>,
    pub(super) v: Vec<Vector<D>>,
    pub(super) rho: Vec<f64>,
    pub(super) e: Vec<f64>,
    pub(super) h: Vec<f64>,
    pub(super) active: Vec<bool>,
    pub(super) s: SymTensors<D>,
    pub(super) alpha: SymTensors<D>,
    pub(super) eps_p: Vec<f64>,
    pub(super) temperature: Vec<f64>,
    pub(super) damage: Vec<f64>,
    pub(super) failed: Vec<bool>,
}

impl<const D: usize, K: Kernel> Simulation<D, K> {
    pub(super) fn save(&mut self) {
        let (heats, damages) = (self.needs.heats, self.needs.damages);
        let p = &self.model.particles;
        let n = self.n_real;
        self.walls.open_step();
        let s = &mut self.saved;
        s.time = self.time;
        s.x.clear();
        s.x.extend_from_slice(&p.x[..n]);
        s.v.clear();
        s.v.extend_from_slice(&p.v[..n]);
        s.rho.clear();
        s.rho.extend_from_slice(&p.rho[..n]);
        s.e.clear();
        s.e.extend_from_slice(&p.e[..n]);
        s.h.clear();
        s.h.extend_from_slice(&p.h[..n]);
        s.active.clear();
        s.active.extend_from_slice(&p.active[..n]);
        // (pressure and sound speed are the equation of state's at the saved density, energy and failure
        // state: [`Self::restore`] evaluates it again)
        // inviscid fluids carry no deviatoric stress, only solids a back stress and plastic strain, only
        // Johnson–Cook heats, and only its damage constants damage
        let copy = |to: &mut Vec<f64>, from: &[f64], when: bool| {
            to.clear();
            if when {
                to.extend_from_slice(&from[..n]);
            }
        };
        // (the stress tensors are empty where the model carries none)
        s.s.assign_first(&p.s, n);
        s.alpha.assign_first(&p.alpha, n);
        copy(&mut s.eps_p, &p.eps_p, self.needs.solid);
        copy(&mut s.temperature, &p.temperature, heats);
        copy(&mut s.damage, &p.damage, damages);
        s.failed.clear();
        s.failed.extend_from_slice(&p.failed[..n]);
    }

    pub(super) fn restore(&mut self) {
        let n = self.n_real;
        self.invalidate_lists();
        let p = &mut self.model.particles;
        p.truncate(n);
        self.ghosts.of.clear();
        let s = &self.saved;
        p.x.copy_from_slice(&s.x);
        p.v.copy_from_slice(&s.v);
        p.rho.copy_from_slice(&s.rho);
        p.e.copy_from_slice(&s.e);
        p.h.copy_from_slice(&s.h);
        p.active.copy_from_slice(&s.active);
        p.s.assign_first(&s.s, n);
        p.alpha.assign_first(&s.alpha, n);
        for (to, from) in [
            (&mut p.eps_p, &s.eps_p),
            (&mut p.temperature, &s.temperature),
            (&mut p.damage, &s.damage),
        ] {
            if !from.is_empty() {
                to.copy_from_slice(from);
            }
        }
        p.failed.copy_from_slice(&s.failed);
        let parts = &self.model.parts;
        for i in 0..n {
            (p.p[i], p.c[i]) = eos_of(&parts[p.part[i]].material, p.rho[i], p.e[i], p.failed[i]);
        }
        self.walls.roll_back();
        self.time = self.saved.time;
        self.step -= 1;
    }

    pub(super) fn check_finite(&self) -> Result<()> {
        let p = &self.model.particles;
        let n = self.n_real;
        // first all at once: a finite value times zero is ±0, an infinite or NaN one NaN, so the sum of
        // these products is zero exactly when every value is finite; only then is it worth looking for the
        // culprit
        let (x, v, h) = (&p.x[..n], &p.v[..n], &p.h[..n]);
        let (rho, e, pressure) = (&p.rho[..n], &p.e[..n], &p.p[..n]);
        let mut probe = 0.0;
        for i in 0..n {
            let mut s = rho[i] * 0.0 + e[i] * 0.0 + h[i] * 0.0 + pressure[i] * 0.0;
            for a in 0..D {
                s += x[i][a] * 0.0 + v[i][a] * 0.0;
            }
            probe += s;
        }
        if probe == 0.0 {
            return Ok(());
        }
        for i in 0..n {
            let bad = if !p.x[i].iter().all(|c| c.is_finite()) {
                Some("position")
            } else if !p.v[i].iter().all(|c| c.is_finite()) {
                Some("velocity")
            } else if !p.rho[i].is_finite() {
                Some("density")
            } else if !p.e[i].is_finite() {
                Some("internal energy")
            } else if !p.h[i].is_finite() {
                Some("smoothing length")
            } else if !p.p[i].is_finite() {
                Some("pressure")
            } else {
                None
            };
            if let Some(field) = bad {
                return Err(CoreError::NonFinite {
                    field,
                    id: p.id[i],
                    step: self.step,
                    time: self.time,
                });
            }
        }
        Ok(())
    }

    /// Fails at the first active particle whose state has left what its physics allows: a density that is
    /// not positive, an ideal gas's negative internal energy, a negative c² of its equation of state.
    /// (Each would go on as a state with no meaning: a negative mass per volume, a gas pulling on itself,
    /// an imaginary sound speed floored to zero, which lets the time step grow without bound.)
    pub(super) fn check_physical(&self) -> Result<()> {
        let p = &self.model.particles;
        let parts = &self.model.parts;
        for i in 0..self.n_real {
            if !p.active[i] {
                continue;
            }
            let material = &parts[p.part[i]].material;
            let bad = if p.rho[i] <= 0.0 {
                Some(("density", p.rho[i], DENSITY_WHY))
            } else if p.e[i] < 0.0 && material.needs_positive_energy() {
                Some(("internal energy", p.e[i], ENERGY_WHY))
            } else {
                let c2 = material.sound_speed_squared(p.rho[i], p.e[i]);
                c2.filter(|c2| *c2 < 0.0)
                    .map(|c2| ("sound speed squared", c2, SOUND_WHY))
            };
            if let Some((field, value, why)) = bad {
                return Err(CoreError::Unphysical {
                    field,
                    id: p.id[i],
                    value,
                    step: self.step,
                    time: self.time,
                    why,
                });
            }
        }
        Ok(())
    }

    /// Fails when every active particle whose h may vary sits at its lower bound HMIN·h₀: the body has been
    /// compressed (or its h law driven) past what the section allows everywhere, and h no longer follows it.
    pub(super) fn check_h_collapse(&self) -> Result<()> {
        let p = &self.model.particles;
        let mut first = None;
        for i in 0..self.n_real {
            if !p.active[i] {
                continue;
            }
            let s = &self.model.parts[p.part[i]].section;
            if s.hmin >= s.hmax {
                continue;
            }
            if p.h[i] > s.hmin * p.h0[i] * (1.0 + 1e-12) {
                return Ok(());
            }
            first.get_or_insert((i, s.hmin));
        }
        match first {
            Some((i, hmin)) => Err(CoreError::SmoothingLengthCollapse {
                id: p.id[i],
                hmin,
                step: self.step,
                time: self.time,
            }),
            None => Ok(()),
        }
    }
}
