//! `summary.json`: how the run ended, its size and speed, and how well it kept energy and momentum.

use std::collections::BTreeMap;

use sph_core::{Diagnostics, Simulation};
use sph_post::summary::{EnergySummary, MomentumSummary};
use sph_post::Summary;

/// The scale an energy drift is measured against: the largest |kinetic| + |internal| + |potential| seen.
pub(super) struct EnergyScale(f64);

impl EnergyScale {
    /// The scale at the first state.
    pub(super) fn of(d: &Diagnostics) -> Self {
        Self(Self::magnitude(d))
    }

    fn magnitude(d: &Diagnostics) -> f64 {
        d.kinetic.abs() + d.internal.abs() + d.potential.abs()
    }

    /// Takes a later state into account.
    pub(super) fn see(&mut self, d: &Diagnostics) {
        self.0 = self.0.max(Self::magnitude(d));
    }

    pub(super) fn scale(&self) -> f64 {
        self.0
    }
}

/// What the summary is made of.
pub(super) struct SummaryInput<'a> {
    pub(super) title: &'a str,
    pub(super) d0: &'a Diagnostics,
    pub(super) last: &'a Diagnostics,
    /// Σ m|v| at its largest, at the start or the end.
    pub(super) momentum_scale: f64,
    pub(super) energy_scale: f64,
    pub(super) steps: u64,
    pub(super) wall: f64,
    pub(super) particles: usize,
    pub(super) warnings: Vec<String>,
    pub(super) outputs: Vec<String>,
    pub(super) phases: BTreeMap<String, f64>,
    pub(super) case_hash: String,
    pub(super) error: Option<String>,
    pub(super) interrupted: Option<String>,
}

/// The seconds spent in each phase of the step.
pub(super) fn phases<const D: usize>(sim: &Simulation<D>) -> BTreeMap<String, f64> {
    let times = sim.phase_times();
    let mut phases = BTreeMap::new();
    phases.insert("eos_ghosts".to_string(), times.eos_ghosts.as_secs_f64());
    phases.insert("neighbours".to_string(), times.neighbours.as_secs_f64());
    phases.insert("interactions".to_string(), times.interactions.as_secs_f64());
    phases.insert("update".to_string(), times.update.as_secs_f64());
    phases
}

/// The summary of a run.
pub(super) fn make(s: SummaryInput) -> Summary {
    let dp: f64 = (0..3)
        .map(|a| (s.last.momentum[a] - s.d0.momentum[a]).powi(2))
        .sum::<f64>()
        .sqrt();
    Summary {
        status: if s.error.is_some() {
            "failed".to_string()
        } else if s.interrupted.is_some() {
            "interrupted".to_string()
        } else {
            "completed".to_string()
        },
        error: s
            .error
            .or(s.interrupted.map(|sig| format!("interrupted by {sig}"))),
        title: s.title.to_string(),
        steps: s.steps,
        end_time: s.last.time,
        wall_seconds: s.wall,
        particle_steps_per_second: if s.wall > 0.0 {
            s.particles as f64 * s.steps as f64 / s.wall
        } else {
            0.0
        },
        particles: s.particles,
        threads: rayon::current_num_threads(),
        energy: EnergySummary {
            initial: s.d0.total,
            r#final: s.last.total,
            relative_drift: (s.last.total - s.d0.total) / s.energy_scale.max(1e-300),
        },
        momentum: MomentumSummary {
            initial: s.d0.momentum,
            r#final: s.last.momentum,
            relative_change: dp / s.momentum_scale.max(1e-300),
        },
        warnings: s.warnings,
        outputs: s.outputs,
        phase_seconds: s.phases,
        case_hash: s.case_hash,
        version: env!("CARGO_PKG_VERSION").to_string(),
    }
}
