//! The run driver: what `sph run` does between a built simulation and its finished output folder, as a
//! library that the binary, tests and examples share. A [`RunPlan`] holds the case and the folder; its
//! [`RunPlan::run`] steps the simulation to the end time, writing the frames, the history and checkpoints
//! on their schedules, then the last frame, the history plot and `summary.json`. The caller keeps what is
//! the terminal's: parsing the command line, the signals and the progress bar, through an [`Observer`].

mod checkpoints;
mod frames;
mod records;
mod schedule;
mod series;
mod summary;

use std::path::{Path, PathBuf};
use std::time::Instant;

use sph_core::{Diagnostics, Simulation};
use sph_post::state_file::SavedState;
use sph_post::summary::fnv1a_hex;
use sph_post::{PostError, Summary};
use sph_prepost::case::schema::Case;

use checkpoints::Checkpoints;
use frames::Frames;
use schedule::Schedule;
use summary::{Ledger, SummaryInput};

pub use series::Continuation;

/// Why a run stopped early.
#[derive(Debug, thiserror::Error)]
pub enum DriverError {
    /// Writing the output failed.
    #[error(transparent)]
    Output(#[from] PostError),
    /// The case could not be serialised.
    #[error("{path}: {source}")]
    Json {
        /// The file being written.
        path: PathBuf,
        /// What serde_json said.
        source: serde_json::Error,
    },
}

/// What the caller sees of a run while it goes on.
pub trait Observer {
    /// A signal that asks the run to stop after the current step (its number, e.g. SIGINT), or 0.
    fn stop_requested(&self) -> usize {
        0
    }

    /// Called after every step.
    fn progress<const D: usize>(&mut self, _sim: &Simulation<D>, _end_time: f64) {}
}

/// An observer that sees nothing: the run goes to its end.
pub struct Quiet;

impl Observer for Quiet {}

/// How a run ended.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Ending {
    /// At the end time (or cycle).
    Completed,
    /// A step failed (the message); the last good state was written.
    Failed(String),
    /// The observer asked it to stop (the signal's number).
    Interrupted(usize),
}

/// What a finished run gives its caller.
#[derive(Debug)]
pub struct Outcome {
    /// How it ended.
    pub ending: Ending,
    /// The summary written to `summary.json`.
    pub summary: Summary,
    /// The last checkpoint written (its path), if any.
    pub last_checkpoint: Option<PathBuf>,
}

/// A run of a case into a folder.
pub struct RunPlan<'a> {
    /// The case as it runs (with the time-step floor in effect).
    pub case: Case,
    /// The folder the output goes to; it must exist.
    pub dir: &'a Path,
    /// Warnings from building the model, carried into the summary.
    pub warnings: Vec<String>,
    /// A name for the signal numbers the observer gives (for the summary).
    pub signal_name: fn(usize) -> String,
    /// The earlier series a restart continues in the same folder, if it does.
    pub continuation: Option<Continuation>,
}

/// The saved form of the simulation's state, with the case it runs.
pub fn saved_state<const D: usize>(sim: &Simulation<D>, case_json: &str) -> SavedState {
    let st = sim.state();
    SavedState {
        dimension: D,
        time: st.time,
        step: st.step,
        dt: st.dt,
        case: case_json.to_string(),
        columns: st.columns(),
    }
}

impl RunPlan<'_> {
    /// The plan of `case` for `sim` into `dir`: the case records the time-step floor the simulation runs
    /// with (DTMIN × the first step of a fresh run), so that a restart from it stops where this run would.
    pub fn new<'d, const D: usize>(case: &Case, sim: &Simulation<D>, dir: &'d Path) -> RunPlan<'d> {
        let mut case = case.clone();
        case.control.dt_min = sim.model().control.dt_min;
        RunPlan {
            case,
            dir,
            warnings: Vec::new(),
            signal_name: |sig| format!("signal {sig}"),
            continuation: None,
        }
    }

    /// Runs `sim` to the case's end: the resolved case first, the first frame, then the steps with their
    /// outputs, and at the end the last frame, the history (CSV and plot) and the summary. A failed step
    /// or a stop the observer asks for ends the loop early; the output is complete either way.
    pub fn run<const D: usize>(
        self,
        sim: &mut Simulation<D>,
        observer: &mut impl Observer,
    ) -> Result<Outcome, DriverError> {
        let (case, dir) = (&self.case, self.dir);
        write_json(&dir.join("resolved_case.json"), case)?;
        let case_json = serde_json::to_string(case).unwrap_or_default();
        let continuation = self.continuation.as_ref();
        let mut frames = Frames::create(dir, case, &case_json, continuation, sim)?;
        let d0 = sim.diagnostics();
        let mass: f64 = sim.particles().mass[..sim.n_particles()].iter().sum();
        let (series_d0, mut ledger, mut momentum_scale) = match continuation {
            Some(c) => c.opening(&d0, mass),
            None => (d0, Ledger::open(&d0, mass), 0.0),
        };
        momentum_scale = f64::max(momentum_scale, sim.momentum_scale());
        frames.record(sim, d0);
        if !continuation.is_some_and(|c| c.has_frames()) {
            frames.write(sim)?;
        }
        // (the body force apart from the simulation, which each step borrows)
        let (g_vector, g_curve) = (sim.model().gravity, sim.model().gravity_curve.clone());
        let gravity = |t: f64| {
            let scale = sph_core::model::curve_value(&g_curve, t);
            std::array::from_fn(|a| if a < D { g_vector[a] * scale } else { 0.0 })
        };
        let rotation = sim.model().control.rotation.clone();
        let start_step = sim.step_count();
        let end_time = case.control.end_time;
        let end_cycle = case.control.end_cycle;
        let mut schedule = Schedule::new(case, sim.time());
        let mut checkpoints = Checkpoints::of(&case.output);
        let started = Instant::now();
        let mut last = d0;
        let mut ending = Ending::Completed;
        while sim.time() < end_time * (1.0 - 1e-12)
            && (end_cycle == 0 || sim.step_count() < end_cycle)
        {
            let signal = observer.stop_requested();
            if signal != 0 {
                ending = Ending::Interrupted(signal);
                break;
            }
            sim.limit_dt(end_time - sim.time());
            match sim.step() {
                Ok(d) => {
                    ledger.step(&d, gravity, rotation.as_ref());
                    last = d;
                    if ledger.blown_up(&d) {
                        ending = Ending::Failed(blow_up_message(sim, &d, ledger.supplied()));
                        break;
                    }
                }
                Err(e) => {
                    ending = Ending::Failed(e.to_string());
                    break;
                }
            }
            let t = sim.time();
            if schedule.history_due(t) {
                frames.record(sim, last);
            }
            if schedule.output_due(t, end_time) {
                frames.write(sim)?;
            }
            if checkpoints.due(sim.step_count()) {
                checkpoints.write(dir, sim, &case_json)?;
            }
            observer.progress(sim, end_time);
        }
        let wall = started.elapsed().as_secs_f64();
        momentum_scale = momentum_scale.max(sim.momentum_scale());
        frames.record(sim, last);
        // the final (or last good) state; a checkpoint of it if checkpoints are on or the run did not finish
        frames.write(sim)?;
        if ending != Ending::Completed || checkpoints.enabled() {
            checkpoints.write(dir, sim, &case_json)?;
        }
        let history = frames.history.clone();
        let labels = plot_labels(case);
        let recorded = frames
            .records
            .finish(dir, &case.title, (&labels, case.units))?;
        let picture = frames.picture(sim, case)?;
        let mut outputs = frames.finish()?;
        outputs.extend(recorded);
        outputs.push(picture);
        outputs.extend(checkpoints.written.iter().cloned());
        history.write(&dir.join("history.csv"))?;
        sph_post::plot::write_history_png(
            &dir.join("history.png"),
            &history,
            &case.title,
            &labels,
        )?;
        let mut warnings = self.warnings;
        if sim.renormalisation_fallbacks() > 0 {
            let w = format!(
                "IFORM {}: {} of {} particles had a near-singular renormalisation matrix in the last step and used the plain kernel gradient",
                case.control.iform,
                sim.renormalisation_fallbacks(),
                sim.n_particles()
            );
            log::warn!("{w}");
            warnings.push(w);
        }
        let (error, interrupted) = match &ending {
            Ending::Completed => (None, None),
            Ending::Failed(e) => (Some(e.clone()), None),
            Ending::Interrupted(sig) => (None, Some((self.signal_name)(*sig))),
        };
        let summary = summary::make(SummaryInput {
            title: &case.title,
            d0: &series_d0,
            last: &last,
            momentum_scale,
            ledger,
            normals: sim
                .model()
                .planes
                .iter()
                .map(|p| std::array::from_fn(|a| if a < D { p.normal[a] } else { 0.0 }))
                .collect(),
            dim: D,
            parallel_steps: sim.parallel_steps(),
            steps: sim.step_count(),
            steps_here: sim.step_count() - start_step,
            restarts: continuation.map(|c| c.restarts()).unwrap_or_default(),
            wall,
            particles: sim.n_particles(),
            warnings,
            outputs,
            phases: summary::phases(sim),
            case_hash: fnv1a_hex(case_json.as_bytes()),
            error,
            interrupted,
        });
        summary.write(&dir.join("summary.json"))?;
        Ok(Outcome {
            ending,
            summary,
            last_checkpoint: checkpoints.written.last().map(|n| dir.join(n)),
        })
    }
}

/// The plots' axis labels, with the case's units if it states them.
fn plot_labels(case: &Case) -> sph_post::plot::Labels {
    use sph_prepost::case::units;
    let label = |name: &str, d: units::Dimension| match case.units {
        Some(u) => format!("{name} [{}]", u.unit(d)),
        None => name.to_string(),
    };
    sph_post::plot::Labels {
        time: label("time", units::TIME),
        energy: label("energy", units::ENERGY),
        momentum: label("momentum", units::IMPULSE),
        force: label("force", units::FORCE),
    }
}

/// A field's label with its unit where the run states units and the field has one: `pressure [Pa]`,
/// `velocity_x [m/s]`, `height [m]`, `von Mises stress [MPa]` (for `stress` and `von_mises` drawn as one
/// value), `internal_energy [J/kg]`.
pub fn field_label(field: &str, units: Option<sph_prepost::case::Units>) -> String {
    use sph_prepost::case::units;
    // a component's suffix (`_x`, `_xy`) names no other field
    let base = match field.rsplit_once('_') {
        Some((b, c)) if c.len() <= 2 && c.chars().all(|c| "xyz".contains(c)) => b,
        _ => field,
    };
    let (name, dimension) = match base {
        "stress" if field == "stress" => ("von Mises stress", Some(units::STRESS)),
        "von_mises" => ("von Mises stress", Some(units::STRESS)),
        "height" => (field, Some(units::LENGTH)),
        _ => (field, units::of_field(base)),
    };
    match (units, dimension, base) {
        (Some(u), _, "internal_energy") => {
            format!("{name} [{}/{}]", u.unit(units::ENERGY), u.unit(units::MASS))
        }
        (Some(u), Some(d), _) => format!("{name} [{}]", u.unit(d)),
        _ => name.to_string(),
    }
}

fn write_json(path: &Path, value: &impl serde::Serialize) -> Result<(), DriverError> {
    let text = serde_json::to_string_pretty(value).map_err(|source| DriverError::Json {
        path: path.to_path_buf(),
        source,
    })?;
    sph_post::atomic::write_bytes(path, format!("{text}\n").as_bytes())?;
    Ok(())
}

/// Why a run whose energy grew past [`summary::ENERGY_GROWTH_LIMIT`] times what it was supplied stopped:
/// the energies, the step and time, and the particle with the most energy per mass.
fn blow_up_message<const D: usize>(sim: &Simulation<D>, d: &Diagnostics, supplied: f64) -> String {
    let p = sim.particles();
    let specific = |i: usize| 0.5 * p.v[i].norm_squared() + p.e[i].abs();
    let top = (0..sim.n_particles()).max_by(|&a, &b| specific(a).total_cmp(&specific(b)));
    format!(
        "the energy grew past {} times what the run started with and was given ({supplied:e}): \
         kinetic {:e}, internal {:e} at step {}, time {:e}{}; an instability (lower TSSFAC, raise the \
         viscosity)",
        summary::ENERGY_GROWTH_LIMIT,
        d.kinetic,
        d.internal,
        d.step,
        d.time,
        top.map(|i| format!(
            " (particle {} holds the most per mass: speed {:e}, internal energy {:e})",
            p.id[i],
            p.v[i].norm(),
            p.e[i]
        ))
        .unwrap_or_default()
    )
}
