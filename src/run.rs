//! `sph run CASE`: load and check the case, build the model, then step it, writing frames at the output
//! interval, the history, the resolved case and the summary. Nothing is written before the case has passed
//! every check, so bad input never touches an earlier run's output.

use std::io::IsTerminal;
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Arc;
use std::time::{Duration, Instant};

use anyhow::anyhow;
use indicatif::{ProgressBar, ProgressStyle};
use sph::driver::{Continuation, Ending, Observer, RunPlan};
use sph_core::Simulation;
use sph_post::state_file::SavedState;
use sph_prepost::case::{
    build_model, build_model_without_particles, load_case, saved_case, LoadedCase,
};

use crate::cli::RunArgs;
use crate::failure::{bad_input, input_error, run_failed, CmdResult};
use crate::output_dir;
use sph_prepost::human;

/// Where a restart writes: its run's folder, continuing the series (unless `-o` names another folder,
/// which then starts its own); `None` when the state is already at the end and there is nothing to do.
fn restart_folder<const D: usize>(
    loaded: &LoadedCase,
    sim: &Simulation<D>,
    args: &RunArgs,
    units: Option<&str>,
) -> CmdResult<Option<(std::path::PathBuf, Option<Continuation>)>> {
    let control = &loaded.case.control;
    let at_end = sim.time() >= control.end_time * (1.0 - 1e-12)
        || (control.end_cycle > 0 && sim.step_count() >= control.end_cycle);
    if at_end {
        eprintln!(
            "nothing to do: {} is at t = {} (step {}), which is the case's end; nothing was written. \
             Pass --end-time T to go further",
            loaded.path.display(),
            human::time(sim.time(), units),
            sim.step_count()
        );
        return Ok(None);
    }
    let own = output_dir::folder_of(&loaded.path);
    let dir = args.output.clone().unwrap_or_else(|| own.clone());
    if !output_dir::same_folder(&dir, &own) {
        output_dir::prepare(&dir, args.overwrite)?;
        return Ok(Some((dir, None)));
    }
    let (continuation, later) = Continuation::read(
        &dir,
        (sim.time(), sim.step_count()),
        &loaded.path,
        &loaded.case.output.probes,
    )
    .map_err(|e| bad_input(anyhow!("cannot continue the run in {}: {e}", dir.display())))?;
    output_dir::replace_later(&dir, &later, sim.time(), args.overwrite)?;
    output_dir::check_writable(&dir)?;
    Ok(Some((dir, Some(continuation))))
}

/// Reads a restart state: a `.sphstate` checkpoint, or an H5Part file's `/Step#N/restart` group.
fn read_saved(path: &Path, step: Option<usize>) -> CmdResult<SavedState> {
    let ext = crate::paths::extension(path);
    if ext == "h5" || ext == "hdf5" || ext == "h5part" {
        #[cfg(feature = "hdf5")]
        return sph_post::h5part::read_state(path, step).map_err(|e| bad_input(anyhow!(e)));
        #[cfg(not(feature = "hdf5"))]
        return Err(bad_input(anyhow!(
            "{}: restarting from HDF5 needs sph built with `--features hdf5` (or restart from a \
             .sphstate checkpoint)",
            path.display()
        )));
    }
    if step.is_some() {
        return Err(bad_input(anyhow!(
            "{}: --step selects a step of an HDF5 file; a .sphstate checkpoint holds one state",
            path.display()
        )));
    }
    sph_post::state_file::read_state(path).map_err(|e| bad_input(anyhow!(e)))
}

/// Entry point of `sph run`.
pub fn run(args: &RunArgs, quiet: bool) -> CmdResult {
    let (mut loaded, saved) = match (&args.case, &args.restart) {
        (_, Some(file)) => {
            let saved = read_saved(file, args.step)?;
            let loaded = saved_case(&saved.case, file).map_err(input_error)?;
            if saved.dimension != loaded.case.control.dimension() {
                return Err(bad_input(anyhow!(
                    "{}: the state is {}-D but its case says control.idim = {}",
                    file.display(),
                    saved.dimension,
                    loaded.case.control.idim
                )));
            }
            (loaded, Some(saved))
        }
        (Some(case), None) => {
            if crate::deck::is_deck(case) {
                (
                    crate::deck::load_deck(case, args.end_time, args.allow_unsupported)?,
                    None,
                )
            } else {
                (load_case(case).map_err(input_error)?, None)
            }
        }
        (None, None) => return Err(bad_input(anyhow!("give a case file or --restart FILE"))),
    };
    if let Some(t) = args.end_time {
        if !(t.is_finite() && t > 0.0) {
            return Err(bad_input(anyhow!(
                "--end-time {t}: expected a positive time"
            )));
        }
        loaded.case.control.end_time = t;
    }
    for (k, f) in loaded.case.output.formats.iter().enumerate() {
        if f == "h5" && !cfg!(feature = "hdf5") {
            return Err(bad_input(anyhow!(
                "{}: at `output.formats[{k}]`: HDF5 output needs sph built with `--features hdf5`",
                loaded.path.display()
            )));
        }
    }
    if args.threads == Some(0) {
        return Err(bad_input(anyhow!("--threads must be at least 1")));
    }
    if let (Err(e), Some(n)) = (sph::join_thread_pool(args.threads), args.threads) {
        return Err(run_failed(anyhow!("cannot start {n} threads: {e}")));
    }
    match loaded.case.control.dimension() {
        1 => run_dim::<1>(&loaded, saved, args, quiet),
        2 => run_dim::<2>(&loaded, saved, args, quiet),
        _ => run_dim::<3>(&loaded, saved, args, quiet),
    }
}

fn run_dim<const D: usize>(
    loaded: &LoadedCase,
    saved: Option<SavedState>,
    args: &RunArgs,
    quiet: bool,
) -> CmdResult {
    let in_file = |e: sph_core::CoreError| bad_input(anyhow!("{}: {e}", loaded.path.display()));
    let restarting = saved.is_some();
    let (mut sim, warnings) = match saved {
        None => {
            let built = build_model::<D>(loaded).map_err(input_error)?;
            for w in &built.warnings {
                log::warn!("{w}");
            }
            (
                Simulation::<D>::new(built.model).map_err(in_file)?,
                built.warnings,
            )
        }
        Some(s) => {
            let model = build_model_without_particles::<D>(loaded).map_err(input_error)?;
            let state = sph_core::State::<D>::from_columns(s.time, s.step, s.dt, &s.columns)
                .map_err(in_file)?;
            let sim = Simulation::<D>::resume(model, state).map_err(in_file)?;
            log::info!(
                "restarting from {} at t = {}, step {}",
                loaded.path.display(),
                human::number(sim.time()),
                sim.step_count()
            );
            (sim, Vec::new())
        }
    };
    let units = loaded.case.units.as_ref().map(|u| u.time_unit());
    let plan_dir = if restarting {
        match restart_folder(loaded, &sim, args, units)? {
            Some(found) => found,
            None => return Ok(()),
        }
    } else {
        let dir = args
            .output
            .clone()
            .unwrap_or_else(|| output_dir::default_for(&loaded.path));
        output_dir::prepare(&dir, args.overwrite)?;
        (dir, None)
    };
    let (dir, continuation) = plan_dir;
    let mut plan = RunPlan::new(&loaded.case, &sim, &dir);
    plan.warnings = warnings;
    plan.signal_name = signal_name;
    plan.continuation = continuation;
    let mut terminal = Terminal::new(quiet, sim.n_particles());
    let outcome = plan
        .run(&mut sim, &mut terminal)
        .map_err(|e| run_failed(anyhow!(e)))?;
    terminal.bar.finish_and_clear();
    if log::log_enabled!(log::Level::Info) {
        for (k, v) in &outcome.summary.phase_seconds {
            log::info!("phase {k}: {v:.3} s");
        }
    }
    let checkpoint = outcome
        .last_checkpoint
        .as_ref()
        .map(|p| p.display().to_string())
        .unwrap_or_default();
    let summary = &outcome.summary;
    match &outcome.ending {
        Ending::Interrupted(caught) => Err(crate::failure::Failure {
            code: if *caught == signal_hook::consts::SIGTERM as usize {
                143
            } else {
                130
            },
            error: anyhow!(
                "{}: interrupted by {} at t = {} (step {}); the output so far is complete in {}; \
                 continue with `sph run --restart {checkpoint}`",
                loaded.path.display(),
                signal_name(*caught),
                human::number(sim.time()),
                summary.steps,
                dir.display(),
            ),
        }),
        Ending::Failed(e) => Err(run_failed(anyhow!(
            "{}: the run stopped: {e}; the last good state is in {} (restart state {checkpoint})",
            loaded.path.display(),
            dir.display(),
        ))),
        Ending::Completed => {
            if !quiet {
                println!(
                    "{} steps to t = {} in {} s ({} particle-steps/s, {} particles on {} thread{}); \
                     energy drift {} of its scale; output in {}",
                    summary.steps,
                    human::time(sim.time(), units),
                    human::number(summary.wall_seconds),
                    human::number(summary.particle_steps_per_second),
                    human::count(summary.particles as u128),
                    summary.threads,
                    if summary.threads == 1 { "" } else { "s" },
                    human::number(summary.energy.relative_drift),
                    dir.display()
                );
            }
            Ok(())
        }
    }
}

/// The terminal's side of a run: the progress bar (hidden when quiet or not a terminal) and SIGINT /
/// SIGTERM, which finish the step, write the output and the summary and exit 130 / 143 (a second signal
/// ends the process at once).
struct Terminal {
    bar: ProgressBar,
    signal: Arc<AtomicUsize>,
    last_draw: Instant,
    particles: usize,
}

impl Terminal {
    fn new(quiet: bool, particles: usize) -> Self {
        let bar = if quiet || !std::io::stderr().is_terminal() {
            ProgressBar::hidden()
        } else {
            let b = ProgressBar::new(1000);
            b.set_style(
                ProgressStyle::with_template("{bar:30} {percent:>3}% {msg} ETA {eta}")
                    .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            b
        };
        let signal = Arc::new(AtomicUsize::new(0));
        let armed = Arc::new(AtomicBool::new(false));
        for (sig, code) in [
            (signal_hook::consts::SIGINT, 130),
            (signal_hook::consts::SIGTERM, 143),
        ] {
            let registered =
                signal_hook::flag::register_conditional_shutdown(sig, code, armed.clone())
                    .and_then(|_| signal_hook::flag::register(sig, armed.clone()))
                    .and_then(|_| {
                        signal_hook::flag::register_usize(sig, signal.clone(), sig as usize)
                    });
            if let Err(e) = registered {
                log::warn!("cannot handle signal {sig}: {e}");
            }
        }
        Self {
            bar,
            signal,
            last_draw: Instant::now(),
            particles,
        }
    }
}

impl Observer for Terminal {
    fn stop_requested(&self) -> usize {
        self.signal.load(Ordering::Relaxed)
    }

    fn progress<const D: usize>(&mut self, sim: &Simulation<D>, end_time: f64) {
        if self.last_draw.elapsed() > Duration::from_millis(100) {
            self.last_draw = Instant::now();
            let t = sim.time();
            self.bar.set_position((1000.0 * t / end_time) as u64);
            self.bar.set_message(format!(
                "t={t:.3e}/{end_time:.3e} step {} dt={:.2e} N={}",
                sim.step_count(),
                sim.dt(),
                self.particles
            ));
        }
    }
}

fn signal_name(sig: usize) -> String {
    if sig == signal_hook::consts::SIGTERM as usize {
        "SIGTERM".into()
    } else {
        "SIGINT".into()
    }
}
