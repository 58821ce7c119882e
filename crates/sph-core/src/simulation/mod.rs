//! The simulation driver: one explicit time step in named phases.
//!
//! Time integration is the leapfrog of Monaghan (1989) in its kick–drift–kick form, with the rates of the
//! previous evaluation used to predict the state at which the new rates are evaluated:
//!
//! ```text
//! v½ = vⁿ + dt/2 aⁿ,   ρ½ = ρⁿ + dt/2 ρ̇ⁿ,   e½ = eⁿ + dt/2 ėⁿ
//! xⁿ⁺¹ = xⁿ + dt v½,   hⁿ⁺¹ = law(hⁿ, ∇·vⁿ, dt) bounded by [HMIN, HMAX]·h₀
//! predicted vⁿ⁺¹, ρⁿ⁺¹, eⁿ⁺¹ = half-step values + dt/2 × old rates  →  new rates aⁿ⁺¹, ρ̇ⁿ⁺¹, ėⁿ⁺¹
//! vⁿ⁺¹ = v½ + dt/2 aⁿ⁺¹,  ρⁿ⁺¹ = ρ½ + dt/2 ρ̇ⁿ⁺¹,  eⁿ⁺¹ = e½ + dt/2 ėⁿ⁺¹
//! ```
//!
//! one force evaluation per step, second order, time-reversible for pressure forces. The half-step v½, ρ½
//! and e½ are not stored: the start of the step is kept anyway (a failed step is rolled back to it), and
//! since the prediction adds the same dt/2 × old rates twice, v½ = (vⁿ + predicted vⁿ⁺¹)/2 (equal to
//! round-off; likewise ρ½ and e½). Only a particle that a rigid wall reflected in the prediction keeps its
//! reflected v½. The time step is the
//! CFL condition of LS-DYNA with Monaghan's viscous correction and a force criterion:
//! `dt = TSSFAC · minᵢ min( hᵢ / (cᵢ + |vᵢ| + 0.6 (α cᵢ + β max|μᵢⱼ|)), √(hᵢ/|aᵢ|) )`.
//!
//! Solids integrate their deviatoric stress S (and the back stress α of kinematic hardening) in the same
//! way, S½ = Sⁿ + dt/2 Ṡⁿ, …, and return it to the yield surface after the prediction (without committing
//! plastic strain) and after the correction (committing plastic strain, temperature and failure); see
//! [`crate::solid`].
//!
//! Phases of an evaluation (`evaluate.rs`): equation of state → ghosts → neighbours → (summation density) →
//! gradients (renormalisation matrices, velocity gradient → stress rates, viscous stress, artificial
//! stress from the neighbourhood's averaged pressure; only when the model needs them) → interactions →
//! time step. With the density from the continuity equation the lists are half lists, and the gradient
//! pass and the pair loop take each pair of real particles once and add it to both, slab by slab
//! (`crate::exec`); the summation density reads full lists, and its pair loop gathers, each particle
//! writing only its own rates. Both are rayon-parallel, and nothing in a step depends on the number of
//! threads.
//!
//! The rooms: this file holds the [`Simulation`] with its fields grouped by what fills them, and its public
//! API (construction, resume, state, accessors, the memory report); `step.rs` the step as a sequence,
//! `predictor.rs` and `corrector.rs` its two halves, `evaluate.rs` the phase order, `timestep.rs` the CFL
//! step, `rollback.rs` the saved start of a step and the checks after it, `lists.rs` the Verlet lists,
//! `ghosts.rs` the mirror and wall ghosts, `axisymmetric.rs` the planar fields and hoop terms of IDIM = −2, `gradients.rs` the gradient pass, `averaged_pressure.rs` the
//! artificial stress's pressure, `fluid_pairs.rs` and `general_pairs.rs` the two families of pair loops
//! over `pair_arrays.rs`, with the physics of one pair in `pair_terms.rs`; the threads' chunks and slabs
//! are `crate::exec`'s.

mod averaged_pressure;
mod axisymmetric;
mod corrector;
mod evaluate;
mod fluid_pairs;
mod general_pairs;
mod ghosts;
mod gradients;
mod lists;
mod pair_arrays;
mod pair_terms;
mod predictor;
mod probes;
mod rates;
mod rollback;
mod step;
#[cfg(test)]
mod tests;
mod timestep;
mod wall_loads;

use std::marker::PhantomData;
use std::time::Duration;

use crate::diagnostics::Diagnostics;
use crate::error::{CoreError, Result};
use crate::exec::UPDATE_CHUNK;
use crate::kernel::{CubicSpline, Kernel};
use crate::model::Model;
use crate::neighbours::{CellList, RowBuf, Rows};
use crate::packed::SymTensors;
use crate::permutation::Cycles;
use crate::state::{Rates, State};
use crate::types::Tensor;
use axisymmetric::Axisymmetry;
use ghosts::Ghosts;
use gradients::Gradients;
use lists::VerletLists;
use pair_arrays::Inverses;
use predictor::HalfStep;
use rates::{Rate, StressRate};
use rollback::Saved;
use wall_loads::WallBooks;

pub use crate::exec::PARALLEL_PAIRS;
pub use probes::{ProbeSample, Probes};
pub use wall_loads::WallLoad;

/// Time spent in each phase since the start.
#[derive(Debug, Clone, Copy, Default)]
pub struct PhaseTimes {
    /// Equation of state and ghost particles.
    pub eos_ghosts: Duration,
    /// Neighbour search.
    pub neighbours: Duration,
    /// Pair interactions.
    pub interactions: Duration,
    /// Integration and checks.
    pub update: Duration,
}

/// An explicit SPH simulation of a [`Model`] with kernel `K`: the model and its particles (real ones, then
/// the ghosts appended), the rates of the last evaluation, and the named parts of the machinery that
/// computes them.
#[derive(Debug)]
pub struct Simulation<const D: usize, K: Kernel = CubicSpline> {
    model: Model<D>,
    n_real: usize,
    /// What the model's parts need (solids, viscosity, artificial stress, walls, hardening, heating).
    needs: Needs,
    /// The pair loops' rates of every real particle.
    rates: Vec<Rate<D>>,
    /// The gradient pass's rates of the real particles (empty unless a part is solid or viscous or the form
    /// is renormalised: the half lists' pass sums L₀ in them first), and α̇, packed (empty unless a part
    /// hardens kinematically).
    stress_rates: Vec<StressRate<D>>,
    dalpha: SymTensors<D>,
    /// The gradient pass's per-particle results besides the rates.
    grad: Gradients<D>,
    /// The half-step values the corrector reads.
    half: HalfStep<D>,
    /// The state at the step's start, for a failed step's rollback.
    saved: Saved<D>,
    ghosts: Ghosts<D>,
    /// The force and impulse every rigid wall takes.
    walls: WallBooks<D>,
    /// The planar fields and hoop terms of an axisymmetric model.
    axis: Axisymmetry<D>,
    lists: VerletLists<D>,
    scratch: Scratch,
    threads: ThreadPolicy,
    time: f64,
    step: u64,
    dt: f64,
    /// The id of the particle that set the time step.
    dt_particle: u64,
    /// Directed pairs of real particles in the last evaluation.
    pairs: usize,
    times: PhaseTimes,
    _kernel: PhantomData<K>,
}

/// What the model's parts need, decided once: each flag turns on the buffers and terms of its kind.
#[derive(Debug, Clone, Copy, Default)]
struct Needs {
    /// Some part is a solid (deviatoric stress, plastic strain).
    solid: bool,
    /// Some part has a viscosity (`*MAT_NULL` MU).
    viscous: bool,
    /// Some part has an artificial stress.
    artificial: bool,
    /// Some plane is a rigid wall.
    walls: bool,
    /// Some part hardens kinematically: only then are α̇, the half-step α and α's rollback copy kept.
    kinematic: bool,
    /// Some part heats with plastic work (Johnson–Cook) / accumulates damage: only then does the rollback
    /// copy keep temperatures / damage.
    heats: bool,
    damages: bool,
}

/// Reused buffers, empty in meaning between the passes that fill them (so that a step allocates nothing
/// once they have grown).
#[derive(Debug, Default)]
struct Scratch {
    /// The cell order of a resumed state, applied at the first step if it sorts by cell.
    pending_order: Option<Vec<u32>>,
    /// The cell sort's order and its listed cycles.
    order: Vec<u32>,
    cycles: Cycles,
    /// The summation density's output.
    summed: Vec<f64>,
    /// The inverses the pair loops read.
    inv: Inverses,
}

/// How a step shares its work among rayon's threads.
#[derive(Debug, Clone, Copy)]
struct ThreadPolicy {
    /// Whether the current step runs its passes on the calling thread alone (see [`PARALLEL_PAIRS`]).
    serial: bool,
    /// The fewest pairs for which a step splits its passes.
    parallel_pairs: usize,
    /// The smallest chunk of particles the step's updates give a thread ([`UPDATE_CHUNK`]; the tests make
    /// small models split).
    update_chunk: usize,
    /// The steps that split their passes among threads (the rest ran on the calling thread alone).
    parallel_steps: u64,
}

/// The default Verlet skin: a tenth of the largest support radius.
pub const DEFAULT_SKIN_FRACTION: f64 = 0.1;

/// The smallest time step any run accepts, as a fraction of its end time (a run never needs 1e12 steps).
pub const MIN_DT_FRACTION_OF_END_TIME: f64 = 1e-12;

impl<const D: usize, K: Kernel> Simulation<D, K> {
    /// Validates the model, evaluates the initial rates and the first time step.
    pub fn new(model: Model<D>) -> Result<Self> {
        let mut sim = Self::prepare(model)?;
        sim.check_coincident()?;
        sim.evaluate();
        sim.dt = sim.next_dt()?;
        // LS-DYNA's DTMIN: a fraction of the first time step; from here on an absolute floor (a resumed run
        // carries the absolute value in its control)
        let c = &mut sim.model.control;
        if c.dt_min_factor > 0.0 {
            c.dt_min = c.dt_min.max(c.dt_min_factor * sim.dt);
        }
        sim.check_finite()?;
        Ok(sim)
    }

    /// Continues from a saved [`State`] of a run of `model` (whose particles are replaced by the state's):
    /// the next step is bit for bit the one the saved run would have taken.
    pub fn resume(mut model: Model<D>, state: State<D>) -> Result<Self> {
        let n = state.particles.len();
        let lens = [
            ("rate_a", state.rates.acceleration.len()),
            ("rate_rho", state.rates.density.len()),
            ("rate_e", state.rates.energy.len()),
            ("rate_div_v", state.rates.velocity_divergence.len()),
            ("rate_mu_max", state.rates.mu_max.len()),
            ("rate_s", state.rates.stress.len()),
            ("rate_alpha", state.rates.back_stress.len()),
            ("rate_eps", state.rates.strain_rate.len()),
        ];
        for (field, len) in lens {
            if len != n {
                return Err(CoreError::LengthMismatch {
                    field,
                    len,
                    expected: n,
                });
            }
        }
        model.particles = state.particles;
        let mut sim = Self::prepare(model)?;
        let r = &state.rates;
        for i in 0..n {
            sim.rates[i] = Rate {
                a: r.acceleration[i],
                drho: r.density[i],
                de: r.energy[i],
                div_v: r.velocity_divergence[i],
                mu_max: r.mu_max[i],
            };
        }
        for (i, sr) in sim.stress_rates.iter_mut().enumerate() {
            *sr = StressRate {
                ds: r.stress[i],
                eps_rate: r.strain_rate[i],
            };
        }
        for i in 0..sim.dalpha.len() {
            sim.dalpha.set(i, &r.back_stress[i]);
        }
        sim.time = state.time;
        sim.step = state.step;
        sim.dt = state.dt;
        if state.next_order.len() == n {
            sim.scratch.pending_order = Some(state.next_order.clone());
        }
        // the lists of the saved run are rebuilt from the positions they were built at, so the resumed run
        // reuses the same lists for as long as the saved run would have
        if state.list_x.len() == n && state.list_h.len() == n {
            let h_max = state.list_h.iter().cloned().fold(0.0_f64, f64::max);
            // the skin the saved run's lists were built with (the same arithmetic as at a build)
            sim.lists.skin = sim.lists.skin_fraction * K::SUPPORT * h_max;
            sim.lists.x = state.list_x;
            sim.lists.h = state.list_h;
            sim.lists.built = false;
        }
        let planes = sim.model.planes.len();
        match state.wall_force.len() {
            0 => {}
            k if k == planes => {
                sim.walls.force = state.wall_force;
                sim.walls.impulse = state.wall_impulse;
            }
            k => {
                return Err(CoreError::LengthMismatch {
                    field: "wall_force",
                    len: k,
                    expected: planes,
                })
            }
        }
        sim.check_finite()?;
        Ok(sim)
    }

    /// The complete state (real particles, last rates, time, step, next time step), from which
    /// [`Simulation::resume`] continues exactly.
    pub fn state(&self) -> State<D> {
        let n = self.n_real;
        let mut particles = self.model.particles.clone();
        particles.truncate(n);
        let r = &self.rates[..n];
        State {
            particles,
            rates: Rates {
                acceleration: r.iter().map(|r| r.a).collect(),
                density: r.iter().map(|r| r.drho).collect(),
                energy: r.iter().map(|r| r.de).collect(),
                velocity_divergence: r.iter().map(|r| r.div_v).collect(),
                mu_max: r.iter().map(|r| r.mu_max).collect(),
                stress: (0..n).map(|i| self.stress_rate(i).ds).collect(),
                back_stress: (0..n)
                    .map(|i| {
                        if i < self.dalpha.len() {
                            self.dalpha.get(i)
                        } else {
                            Tensor::<D>::zeros()
                        }
                    })
                    .collect(),
                strain_rate: (0..n).map(|i| self.stress_rate(i).eps_rate).collect(),
            },
            next_order: match &self.scratch.pending_order {
                Some(order) => order.clone(),
                None => self.cell_order_iter().collect(),
            },
            time: self.time,
            step: self.step,
            dt: self.dt,
            list_x: self.lists.x.clone(),
            list_h: self.lists.h.clone(),
            wall_force: self.walls.force.clone(),
            wall_impulse: self.walls.impulse.clone(),
        }
    }

    /// Validates the model and allocates the solver's arrays (no evaluation).
    fn prepare(model: Model<D>) -> Result<Self> {
        if !(1..=3).contains(&D) {
            return Err(CoreError::InvalidParameter {
                what: "dimension".into(),
                message: format!("{D} (must be 1, 2 or 3)"),
            });
        }
        model.validate()?;
        let n = model.particles.len();
        let mut cells = CellList::new();
        cells.reserve(n, model.control.nnei);
        let mut sim = Self {
            model,
            n_real: n,
            needs: Needs::default(),
            rates: vec![Rate::default(); n],
            stress_rates: Vec::new(),
            dalpha: SymTensors::new(),
            grad: Gradients::default(),
            half: HalfStep::default(),
            saved: Saved::default(),
            ghosts: Ghosts::default(),
            walls: WallBooks::default(),
            axis: Axisymmetry::default(),
            lists: VerletLists::new(cells),
            scratch: Scratch {
                // (sized here, so that the first sort by cell, some steps into the run, allocates nothing)
                order: Vec::with_capacity(n),
                cycles: Cycles::with_capacity(n),
                ..Scratch::default()
            },
            threads: ThreadPolicy {
                serial: false,
                parallel_pairs: PARALLEL_PAIRS,
                update_chunk: UPDATE_CHUNK,
                parallel_steps: 0,
            },
            time: 0.0,
            step: 0,
            dt: 0.0,
            dt_particle: 0,
            pairs: 0,
            times: PhaseTimes::default(),
            _kernel: PhantomData,
        };
        sim.needs.viscous = sim.model.parts.iter().any(|p| p.material.viscosity() > 0.0);
        sim.needs.solid = sim.model.parts.iter().any(|p| p.material.is_solid());
        // (and with the renormalised forms: the half lists' gradient pass sums L₀ in them)
        if sim.needs.solid || sim.needs.viscous || sim.model.control.iform.is_renormalised() {
            sim.stress_rates = vec![StressRate::default(); n];
        }
        if sim.needs.solid {
            // the half-step stresses are only ever read for solid particles
            sim.half.s = SymTensors::zeros(n);
        }
        sim.needs.kinematic = sim.model.parts.iter().any(|p| p.material.has_back_stress());
        for part in &sim.model.parts {
            if let crate::material::Material::JohnsonCook(m) = &part.material {
                sim.needs.heats = true;
                sim.needs.damages |= m.has_damage();
            }
        }
        if sim.needs.kinematic {
            sim.dalpha = SymTensors::zeros(n);
            sim.half.alpha = SymTensors::zeros(n);
        }
        // the particles carry a deviatoric stress only where a part can have one, and a back stress only
        // where one hardens kinematically (empty arrays stand for zero)
        let p = &mut sim.model.particles;
        if sim.needs.solid || sim.needs.viscous {
            p.s.resize(n);
        } else {
            p.s = SymTensors::new();
        }
        if sim.needs.kinematic {
            p.alpha.resize(n);
        } else {
            p.alpha = SymTensors::new();
        }
        // BOXID: the particles outside the box take no part from the start
        if let Some(b) = sim.model.control.active_box {
            let p = &mut sim.model.particles;
            for i in 0..sim.n_real {
                if !b.contains(&p.x[i]) {
                    p.active[i] = false;
                }
            }
        }
        if sim.model.control.axisymmetric {
            sim.axis.on = true;
            sim.add_axis_plane()?;
        }
        sim.needs.walls = sim.model.planes.iter().any(|p| p.wall);
        sim.walls = WallBooks::new(sim.model.planes.len());
        sim.needs.artificial = sim
            .model
            .parts
            .iter()
            .any(|p| p.section.artificial_stress > 0.0);
        Ok(sim)
    }

    /// The model with the current particle state. Its particle arrays hold the real particles first
    /// (`0..n_particles()`) and then the ghosts of the last evaluation.
    pub fn model(&self) -> &Model<D> {
        &self.model
    }

    /// The particle arrays: real particles, then ghosts.
    pub fn particles(&self) -> &crate::particles::Particles<D> {
        &self.model.particles
    }

    /// Limits the next time step to at most `max_dt` (to land exactly on an end time).
    pub fn limit_dt(&mut self, max_dt: f64) {
        if max_dt > 0.0 && max_dt < self.dt {
            self.dt = max_dt;
        }
    }

    /// Current time.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken.
    pub fn step_count(&self) -> u64 {
        self.step
    }

    /// The time step the next step will take.
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Number of real particles.
    pub fn n_particles(&self) -> usize {
        self.n_real
    }

    /// Directed neighbour pairs of the last evaluation.
    pub fn pairs(&self) -> usize {
        self.pairs
    }

    /// Number of ghost particles of the last evaluation.
    pub fn n_ghosts(&self) -> usize {
        self.ghosts.of.len()
    }

    /// Particles whose renormalisation matrix was near-singular in the last evaluation (they used the plain
    /// kernel gradient; see [`crate::formulation`]).
    pub fn renormalisation_fallbacks(&self) -> usize {
        self.grad.fallbacks
    }

    /// The heap bytes the simulation's buffers use (their lengths), by group: the particles (reals and
    /// ghosts), the neighbour lists, the neighbour search, the pair loops' rates and per-particle inputs, the
    /// leapfrog's half-step state (the solids' stresses, the reflected velocities), the copy of the step's
    /// start state that a failed step is rolled back to, the Verlet lists' reference positions, and the
    /// ghosts' bookkeeping.
    pub fn memory(&self) -> crate::memory::MemoryUse {
        use crate::memory::used;
        let (lists, search) = self.lists.cells.heap_bytes();
        let s = &self.saved;
        let saved = used(&s.x)
            + used(&s.v)
            + used(&s.rho)
            + used(&s.e)
            + used(&s.h)
            + used(&s.active)
            + s.s.bytes()
            + s.alpha.bytes()
            + used(&s.eps_p)
            + used(&s.temperature)
            + used(&s.damage)
            + used(&s.failed);
        let groups = vec![
            ("particles", self.model.particles.heap_bytes()),
            ("neighbour lists", lists),
            ("neighbour search", search),
            ("rates", used(&self.rates)),
            ("stress rates", used(&self.stress_rates)),
            (
                "gradients",
                used(&self.grad.corr) + self.grad.art.bytes() + used(&self.grad.art_on),
            ),
            (
                "pair inputs",
                used(&self.scratch.inv.h)
                    + used(&self.scratch.inv.grad)
                    + used(&self.scratch.inv.rho)
                    + used(&self.lists.interacts)
                    + used(&self.scratch.summed),
            ),
            (
                "half step",
                self.half.s.bytes()
                    + self.half.alpha.bytes()
                    + self.dalpha.bytes()
                    + used(&self.half.reflected),
            ),
            ("saved step", saved),
            ("list positions", used(&self.lists.x) + used(&self.lists.h)),
            (
                "ghosts and order",
                used(&self.ghosts.of)
                    + used(&self.ghosts.reflection)
                    + used(&self.ghosts.sign)
                    + used(&self.ghosts.velocity_map)
                    + used(&self.ghosts.velocity_offset)
                    + used(&self.ghosts.wall)
                    + used(&self.ghosts.parent)
                    + used(&self.ghosts.plane)
                    + used(&self.ghosts.live)
                    + used(&self.scratch.order)
                    + self.scratch.cycles.bytes()
                    + used(&self.lists.slabs),
            ),
        ];
        crate::memory::MemoryUse { groups }
    }

    /// Time per phase so far.
    pub fn phase_times(&self) -> PhaseTimes {
        self.times
    }

    /// Σᵢ mᵢ |vᵢ| over the real particles: the scale against which a change of the total momentum is
    /// judged (it is zero only when everything is at rest).
    pub fn momentum_scale(&self) -> f64 {
        let p = &self.model.particles;
        (0..self.n_real).map(|i| p.mass[i] * p.v[i].norm()).sum()
    }

    /// Diagnostics of the current state.
    pub fn diagnostics(&self) -> Diagnostics {
        Diagnostics::compute(
            &self.model.particles,
            self.n_real,
            &self.model.gravity_at(self.time),
            self.model
                .control
                .rotation
                .as_ref()
                .map(|r| (r, r.omega2_at(self.time))),
            self.time,
            self.step,
            self.dt,
        )
    }

    /// Particles closer than 1e-6 of their smoothing length are an input error.
    fn check_coincident(&mut self) -> Result<()> {
        self.invalidate_lists();
        self.lists.cells.set_skin(0.0);
        // half lists hold every pair once, and touch half the memory a full list would (memory the
        // lists would otherwise keep for the whole run)
        self.lists.cells.set_half(true);
        let p = &self.model.particles;
        self.lists
            .cells
            .build_all(&p.x, &p.h, K::SUPPORT, self.n_real);
        let (list, mut buf) = (&self.lists.cells.list, RowBuf::default());
        for i in 0..self.n_real {
            let mut cursor = list.start(i);
            while let Some(row) = list.next_chunk(&mut cursor, &mut buf) {
                for &j in row {
                    let j = j as usize;
                    let r = (p.x[i] - p.x[j]).norm();
                    if r < 1e-6 * 0.5 * (p.h[i] + p.h[j]) {
                        let name = |k: usize| {
                            let part = &self.model.parts[p.part[k]];
                            let plain = format!("part {}", part.id);
                            if part.name == plain || part.name.is_empty() {
                                plain
                            } else {
                                format!("{plain} \"{}\"", part.name)
                            }
                        };
                        return Err(CoreError::Coincident {
                            a: p.id[i],
                            b: p.id[j],
                            distance: r,
                            part_a: name(i),
                            part_b: name(j),
                        });
                    }
                }
            }
        }
        Ok(())
    }

    /// Sorts the real particles by the cells of the last neighbour build (`*CONTROL_SPH` NCBS), so that
    /// neighbours are near each other in memory. Ids stay with their particles; the rates of the last
    /// evaluation are permuted with them, so the next step is the same up to round-off.
    fn reorder_by_cell(&mut self, pending: Option<Vec<u32>>) {
        let n = self.n_real;
        let mut order = std::mem::take(&mut self.scratch.order);
        match pending {
            Some(p) => order = p,
            None => {
                order.clear();
                order.extend(self.cell_order_iter());
            }
        }
        if order.len() == n && order.iter().enumerate().any(|(k, &i)| k != i as usize) {
            self.invalidate_lists();
            self.model.particles.truncate(n);
            self.ghosts.of.clear();
            let cycles = &mut self.scratch.cycles;
            cycles.plan(&mut order);
            self.model.particles.permute_along(cycles);
            cycles.apply(&mut self.rates);
            if !self.stress_rates.is_empty() {
                cycles.apply(&mut self.stress_rates);
            }
            self.dalpha.permute_along(cycles);
        }
        self.scratch.order = order;
    }

    /// The real particles in the cell order of the last neighbour build.
    fn cell_order_iter(&self) -> impl Iterator<Item = u32> + '_ {
        let n = self.n_real;
        self.lists
            .cells
            .cell_order()
            .iter()
            .copied()
            .filter(move |&k| (k as usize) < n)
    }
}
