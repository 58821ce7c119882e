//! `summary.json`: how the run ended, its size and speed, and how well it kept energy and momentum.

use std::collections::BTreeMap;

use sph_core::model::BodyRotation;
use sph_core::{Diagnostics, Simulation};
use sph_post::summary::{EnergySummary, MomentumSummary};
use sph_post::Summary;

/// The run's books beside the state: the energy a ramped body force puts in, the body force's impulse,
/// and the scales drifts are judged against. Both integrals use the trapezoid rule over each step, as the
/// leapfrog's kick vⁿ⁺¹ = vⁿ + dt (aⁿ + aⁿ⁺¹)/2 does, so the impulse matches the velocity update to
/// round-off.
#[derive(Debug, Clone, Copy)]
pub(super) struct Ledger {
    /// ∫ −ġ·Σ m x dt so far.
    pub(super) work_in: f64,
    /// ∫ g Σ m dt so far.
    pub(super) body_impulse: [f64; 3],
    /// |kinetic| + |internal| + |potential| at the series' start, and the largest seen since.
    opening: f64,
    largest: f64,
    mass: f64,
    last: Diagnostics,
}

/// A run whose |kinetic| + |internal| + |potential| grows past this many times the energy it started
/// with and was given ([`Ledger::supplied`]) stops: no formulation makes energy, so such growth is an
/// instability, and the steps after it would only make numbers that mean nothing.
pub const ENERGY_GROWTH_LIMIT: f64 = 10.0;

impl Ledger {
    /// The books of a run that starts at `d0` with particles of total mass `mass`.
    pub(super) fn open(d0: &Diagnostics, mass: f64) -> Self {
        Self::resume(d0, d0, mass)
    }

    /// The books of a series that started at `first` and goes on from `now` (a restart).
    pub(super) fn resume(first: &Diagnostics, now: &Diagnostics, mass: f64) -> Self {
        Self {
            work_in: 0.0,
            body_impulse: [0.0; 3],
            opening: magnitude(first),
            largest: magnitude(first).max(magnitude(now)),
            mass,
            last: *now,
        }
    }

    /// Books the step from the last state seen to `d`, under the body force `g(t)` (zero-padded to 3)
    /// and the body rotation, if any.
    pub(super) fn step(
        &mut self,
        d: &Diagnostics,
        g: impl Fn(f64) -> [f64; 3],
        rotation: Option<&BodyRotation>,
    ) {
        let (g0, g1) = (g(self.last.time), g(d.time));
        let dt = d.time - self.last.time;
        for a in 0..3 {
            let moment = 0.5 * (self.last.mass_moment[a] + d.mass_moment[a]);
            self.work_in -= (g1[a] - g0[a]) * moment;
            self.body_impulse[a] += self.mass * 0.5 * (g0[a] + g1[a]) * dt;
        }
        if let Some(r) = rotation {
            // the potential −½ ω² Σ m |r⊥|² changes with ω; the force ω² Σ m r⊥ = ω² (Σ m x − M c)⊥
            let (w0, w1) = (r.omega2_at(self.last.time), r.omega2_at(d.time));
            self.work_in -= 0.5 * (w1 - w0) * 0.5 * (self.last.spin_moment + d.spin_moment);
            for a in (0..3).filter(|&a| a != r.axis) {
                let arm = |s: &Diagnostics| s.mass_moment[a] - self.mass * r.centre[a];
                self.body_impulse[a] += 0.5 * (w0 * arm(&self.last) + w1 * arm(d)) * dt;
            }
        }
        self.see(d);
        self.last = *d;
    }

    /// Takes a state into the largest energy seen only (a history row of the series a restart continues).
    pub(super) fn see(&mut self, d: &Diagnostics) {
        self.largest = self.largest.max(magnitude(d));
    }

    /// The energy the run started with and was given: |kinetic| + |internal| + |potential| at its start
    /// plus |∫ −ġ·Σ m x dt|.
    pub(super) fn supplied(&self) -> f64 {
        self.opening + self.work_in.abs()
    }

    /// The scale the energy drift is judged against: [`Self::supplied`], so that energy a run makes reads
    /// as a large drift however large it grows; the largest energy seen where nothing was supplied.
    pub(super) fn energy_scale(&self) -> f64 {
        match self.supplied() {
            s if s > 0.0 => s,
            _ => self.largest,
        }
    }

    /// Whether the state `d` holds more than [`ENERGY_GROWTH_LIMIT`] times the energy supplied.
    pub(super) fn blown_up(&self, d: &Diagnostics) -> bool {
        let s = self.supplied();
        s > 0.0 && magnitude(d) > ENERGY_GROWTH_LIMIT * s
    }
}

fn magnitude(d: &Diagnostics) -> f64 {
    d.kinetic.abs() + d.internal.abs() + d.potential.abs()
}

/// The momentum change (final − initial − body impulse) in the directions no boundary normal spans, as
/// the norm of what is left after removing its components along an orthonormal basis of the normals; with
/// the number of those directions. `None` when the normals span all `dim` directions.
pub(super) fn unexplained_momentum(
    change: [f64; 3],
    normals: &[[f64; 3]],
    dim: usize,
) -> (usize, Option<f64>) {
    let mut basis: Vec<[f64; 3]> = Vec::new();
    for n in normals {
        let mut u = *n;
        for b in &basis {
            let along: f64 = (0..3).map(|a| u[a] * b[a]).sum();
            (0..3).for_each(|a| u[a] -= along * b[a]);
        }
        let len = u.iter().map(|c| c * c).sum::<f64>().sqrt();
        let scale = n.iter().map(|c| c * c).sum::<f64>().sqrt();
        if len > 1e-9 * scale {
            basis.push(u.map(|c| c / len));
        }
    }
    let free = dim.saturating_sub(basis.len());
    if free == 0 {
        return (0, None);
    }
    let mut rest = change;
    for b in &basis {
        let along: f64 = (0..3).map(|a| rest[a] * b[a]).sum();
        (0..3).for_each(|a| rest[a] -= along * b[a]);
    }
    (free, Some(rest.iter().map(|c| c * c).sum::<f64>().sqrt()))
}

/// What the summary is made of.
pub(super) struct SummaryInput<'a> {
    pub(super) title: &'a str,
    pub(super) d0: &'a Diagnostics,
    pub(super) last: &'a Diagnostics,
    /// Σ m|v| at its largest, at the start or the end.
    pub(super) momentum_scale: f64,
    pub(super) ledger: Ledger,
    /// The normals of the symmetry planes and rigid walls (zero-padded to 3).
    pub(super) normals: Vec<[f64; 3]>,
    pub(super) dim: usize,
    /// The steps that ran split among threads.
    pub(super) parallel_steps: u64,
    /// The steps this invocation took (the rate's numerator).
    pub(super) steps_here: u64,
    pub(super) restarts: Vec<sph_post::summary::RestartRecord>,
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
    let l = &s.ledger;
    let change: [f64; 3] =
        std::array::from_fn(|a| s.last.momentum[a] - s.d0.momentum[a] - l.body_impulse[a]);
    let (free_directions, unexplained) = unexplained_momentum(change, &s.normals, s.dim);
    let energy_scale = l.energy_scale();
    let energy_change = s.last.total - s.d0.total - l.work_in;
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
            s.particles as f64 * s.steps_here as f64 / s.wall
        } else {
            0.0
        },
        particles: s.particles,
        threads: if s.parallel_steps > 0 {
            rayon::current_num_threads()
        } else {
            1
        },
        energy: EnergySummary {
            initial: s.d0.total,
            r#final: s.last.total,
            work_in: l.work_in,
            scale: energy_scale,
            relative_drift: if energy_scale > 0.0 {
                energy_change / energy_scale
            } else {
                0.0
            },
        },
        momentum: MomentumSummary {
            initial: s.d0.momentum,
            r#final: s.last.momentum,
            scale: s.momentum_scale,
            body_impulse: l.body_impulse,
            free_directions,
            relative_change: unexplained.map(|dp| {
                if s.momentum_scale > 0.0 {
                    dp / s.momentum_scale
                } else {
                    0.0
                }
            }),
        },
        restarts: s.restarts,
        warnings: s.warnings,
        outputs: s.outputs,
        phase_seconds: s.phases,
        case_hash: s.case_hash,
        version: env!("CARGO_PKG_VERSION").to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Momentum along a plane's normal is the plane's to change; across it, it must be kept.
    #[test]
    fn only_directions_free_of_boundaries_are_judged() {
        let change = [3.0, 4.0, 12.0];
        assert_eq!(unexplained_momentum(change, &[], 3), (3, Some(13.0)));
        let (free, left) = unexplained_momentum(change, &[[2.0, 0.0, 0.0]], 3);
        assert_eq!(free, 2);
        assert!((left.unwrap() - (16.0f64 + 144.0).sqrt()).abs() < 1e-12);
        // two planes with the same normal (a tube's two ends) take one direction
        let ends = [[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]];
        assert_eq!(unexplained_momentum([5.0, 0.0, 0.0], &ends, 1), (0, None));
        assert_eq!(unexplained_momentum([5.0, 0.0, 0.0], &ends, 2).0, 1);
        // an oblique normal: what is left is the part across it
        let n = [1.0, 1.0, 0.0];
        let (_, left) = unexplained_momentum([1.0, -1.0, 0.0], &[n], 2);
        assert!((left.unwrap() - 2f64.sqrt()).abs() < 1e-12);
        let (_, left) = unexplained_momentum([1.0, 1.0, 0.0], &[n], 2);
        assert!(left.unwrap() < 1e-12);
    }

    /// A state at time `t` with kinetic energy `kinetic` and mass 2 at height `y`.
    fn state(t: f64, kinetic: f64, y: f64) -> Diagnostics {
        Diagnostics {
            time: t,
            step: 0,
            dt: 0.0,
            kinetic,
            internal: 0.0,
            potential: 0.0,
            total: kinetic,
            momentum: [0.0; 3],
            mass_moment: [0.0, 2.0 * y, 0.0],
            spin_moment: 0.0,
            active: 1,
            rho_min: 1.0,
            rho_max: 1.0,
            p_min: 0.0,
            p_max: 0.0,
            v_max: 0.0,
        }
    }

    /// A ramped body force: the work booked is −∫ġ·Σ m x dt, the impulse ∫ g M dt.
    #[test]
    fn the_ledger_books_a_ramp_s_work_and_impulse() {
        let at = |t: f64, y: f64| state(t, 0.0, y);
        // mass 2 held at y = 0.5 while g goes from 0 to −10 over one second, then stays
        let g = |t: f64| [0.0, -10.0 * t.min(1.0), 0.0];
        let mut l = Ledger::open(&at(0.0, 0.5), 2.0);
        for k in 1..=20 {
            l.step(&at(0.1 * k as f64, 0.5), g, None);
        }
        // the potential m g y went from 0 to 10 with nothing moving: the ramp put in 10
        assert!((l.work_in - 10.0).abs() < 1e-12, "{}", l.work_in);
        // ∫ g dt = −5 over the ramp, −10 over the next second; times the mass
        assert!(
            (l.body_impulse[1] + 30.0).abs() < 1e-12,
            "{:?}",
            l.body_impulse
        );
        // what it was given is the scale: the start's energy (none) and the ramp's work
        assert!((l.energy_scale() - 10.0).abs() < 1e-12);
        assert!(!l.blown_up(&at(2.1, 0.5)));
    }

    #[test]
    fn energy_a_run_makes_reads_as_drift_and_stops_it_past_the_limit() {
        let at = |t: f64, kinetic: f64| state(t, kinetic, 0.0);
        let mut l = Ledger::open(&at(0.0, 2.0), 1.0);
        // an energy that grew to 1000 times the start's is judged against the start's, not itself
        l.step(&at(1.0, 2000.0), |_| [0.0; 3], None);
        assert_eq!(l.energy_scale(), 2.0);
        assert!(l.blown_up(&at(1.0, 2000.0)));
        assert!(!l.blown_up(&at(1.0, ENERGY_GROWTH_LIMIT * 2.0)));
        // with nothing supplied the largest energy seen is the scale, and nothing trips
        let mut l = Ledger::open(&at(0.0, 0.0), 1.0);
        l.step(&at(1.0, 3.0), |_| [0.0; 3], None);
        assert_eq!(l.energy_scale(), 3.0);
        assert!(!l.blown_up(&at(1.0, 3.0)));
    }
}
