//! `sph run CASE`: load and check the case, build the model, then step it, writing frames at the output
//! interval, the history, the resolved case and the summary. Nothing is written before the case has passed
//! every check, so bad input never touches an earlier run's output.

use std::collections::BTreeMap;
use std::io::IsTerminal;
use std::path::Path;
use std::time::{Duration, Instant};

use anyhow::anyhow;
use indicatif::{ProgressBar, ProgressStyle};
use sph_core::{Diagnostics, Simulation};
use sph_post::state_file::SavedState;
use sph_post::summary::{fnv1a_hex, EnergySummary, MomentumSummary};
use sph_post::{Encoding, Frame, History, Summary};
use sph_prepost::case::{
    build_model, build_model_without_particles, load_case, saved_case, LoadedCase,
};
use sph_prepost::PrepostError;

use crate::cli::RunArgs;
use crate::failure::{bad_input, run_failed, CmdResult};
use crate::output_dir;

/// Maps a pre-processor error to exit code 2 (bad input, including "not supported yet").
pub fn input_error(e: PrepostError) -> crate::failure::Failure {
    bad_input(anyhow!(e))
}

/// Reads a restart state: a `.sphstate` checkpoint, or an H5Part file's `/Step#N/restart` group.
fn read_saved(path: &Path, step: Option<usize>) -> CmdResult<SavedState> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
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
            if saved.dimension != loaded.case.control.idim as usize {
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
    match loaded.case.control.idim {
        1 => run_dim::<1>(&loaded, saved, args, quiet),
        2 => run_dim::<2>(&loaded, saved, args, quiet),
        _ => run_dim::<3>(&loaded, saved, args, quiet),
    }
}

fn write_json(path: &Path, value: &impl serde::Serialize) -> CmdResult {
    let text = serde_json::to_string_pretty(value)
        .map_err(|e| run_failed(anyhow!("{}: {e}", path.display())))?;
    sph_post::atomic::write_bytes(path, format!("{text}\n").as_bytes())
        .map_err(|e| run_failed(anyhow!(e)))
}

/// The saved form of the simulation's state, with the case it runs.
fn saved_state<const D: usize>(sim: &Simulation<D>, case_json: &str) -> SavedState {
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

/// Checkpoints: `checkpoint_NNNNNNNN.sphstate` every `steps` steps or `wall` seconds; the last two kept.
struct Checkpoints {
    steps: u64,
    wall: f64,
    last: Instant,
    written: Vec<String>,
}

impl Checkpoints {
    fn due(&self, step: u64) -> bool {
        (self.steps > 0 && step.is_multiple_of(self.steps))
            || (self.wall > 0.0 && self.last.elapsed().as_secs_f64() >= self.wall)
    }

    fn write<const D: usize>(
        &mut self,
        dir: &Path,
        sim: &Simulation<D>,
        case_json: &str,
    ) -> CmdResult {
        let name = format!("checkpoint_{:08}.sphstate", sim.step_count());
        if self.written.last() == Some(&name) {
            return Ok(());
        }
        sph_post::state_file::write_state(&dir.join(&name), &saved_state(sim, case_json))
            .map_err(|e| run_failed(anyhow!(e)))?;
        self.last = Instant::now();
        self.written.push(name);
        while self.written.len() > 2 {
            let old = self.written.remove(0);
            if let Err(e) = std::fs::remove_file(dir.join(&old)) {
                log::warn!("cannot remove the old checkpoint {old}: {e}");
            }
        }
        Ok(())
    }
}

struct Writer<'a> {
    dir: &'a Path,
    #[cfg_attr(not(feature = "hdf5"), allow(dead_code))]
    case_json: &'a str,
    vtu: bool,
    #[cfg(feature = "hdf5")]
    h5: Option<sph_post::h5part::H5PartWriter>,
    fields: Vec<&'a str>,
    ghosts: bool,
    encoding: Encoding,
    frames: usize,
    pvd: Vec<(f64, String)>,
    history: History,
}

impl Writer<'_> {
    fn frame<const D: usize>(&mut self, sim: &Simulation<D>) -> CmdResult {
        // real particles in id order (the solver sorts them by cell), then the ghosts if asked for
        let n_real = sim.n_particles();
        let ids = &sim.particles().id;
        let mut indices: Vec<usize> = (0..n_real).collect();
        indices.sort_by_key(|&i| ids[i]);
        if self.ghosts {
            indices.extend(n_real..n_real + sim.n_ghosts());
        }
        let frame = Frame::from_particles(
            sim.model(),
            sim.particles(),
            &indices,
            n_real,
            sim.time(),
            sim.step_count(),
            &self.fields,
        );
        #[cfg(feature = "hdf5")]
        if let Some(h5) = self.h5.as_mut() {
            h5.write(&frame)
                .and_then(|_| h5.write_state(&saved_state(sim, self.case_json)))
                .map_err(|e| run_failed(anyhow!(e)))?;
        }
        let name = format!("particles_{:05}.vtu", self.frames);
        self.frames += 1;
        if self.vtu {
            sph_post::write_vtu(&self.dir.join(&name), &frame, self.encoding)
                .map_err(|e| run_failed(anyhow!(e)))?;
            self.pvd.push((sim.time(), name));
            sph_post::pvd::write_pvd(&self.dir.join("particles.pvd"), &self.pvd)
                .map_err(|e| run_failed(anyhow!(e)))?;
        }
        self.history
            .write(&self.dir.join("history.csv"))
            .map_err(|e| run_failed(anyhow!(e)))
    }

    /// Closes files that stay open during the run; returns the names of every particle file written.
    fn finish(self) -> CmdResult<Vec<String>> {
        #[allow(unused_mut)]
        let mut outputs: Vec<String> = self.pvd.iter().map(|(_, f)| f.clone()).collect();
        #[cfg(feature = "hdf5")]
        if let Some(h5) = self.h5 {
            h5.finish().map_err(|e| run_failed(anyhow!(e)))?;
            outputs.push("particles.h5".into());
        }
        Ok(outputs)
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
    let (mut sim, mut warnings) = match saved {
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
                "restarting from {} at t = {:e}, step {}",
                loaded.path.display(),
                sim.time(),
                sim.step_count()
            );
            (sim, Vec::new())
        }
    };
    let dir = args.output.clone().unwrap_or_else(|| {
        if restarting {
            output_dir::default_for_restart(&loaded.path)
        } else {
            output_dir::default_for(&loaded.path)
        }
    });
    output_dir::prepare(&dir, args.overwrite)?;
    // the resolved case holds the time-step floor in effect (DTMIN × the first step of a fresh run), so that
    // a restart from it stops where this run would
    let mut effective = loaded.case.clone();
    effective.control.dt_min = sim.model().control.dt_min;
    let case = &effective;
    write_json(&dir.join("resolved_case.json"), case)?;
    let case_json = serde_json::to_string(case).unwrap_or_default();
    let case_hash = fnv1a_hex(case_json.as_bytes());
    let end_time = case.control.end_time;
    let interval = case.output.interval.unwrap_or(end_time / 20.0);
    let history_interval = case.output.history_interval;
    let fields: Vec<&str> = case
        .output
        .fields
        .as_ref()
        .map(|f| f.iter().map(|s| s.as_str()).collect())
        .unwrap_or_else(|| sph_post::ALL_FIELDS.to_vec());
    let formats = &case.output.formats;
    let mut writer = Writer {
        dir: &dir,
        case_json: &case_json,
        vtu: formats.iter().any(|f| f == "vtu"),
        #[cfg(feature = "hdf5")]
        h5: if formats.iter().any(|f| f == "h5") {
            Some(
                sph_post::h5part::H5PartWriter::create_with(
                    &dir.join("particles.h5"),
                    (case.output.h5_compression != "none").then_some(1),
                )
                .and_then(|mut w| w.set_case(&case_json).map(|_| w))
                .map_err(|e| run_failed(anyhow!(e)))?,
            )
        } else {
            None
        },
        frames: 0,
        fields,
        ghosts: case.output.ghosts,
        encoding: if case.output.compression == "none" {
            Encoding::Raw
        } else {
            Encoding::default()
        },
        pvd: Vec::new(),
        history: History::default(),
    };
    let d0 = sim.diagnostics();
    let scale: f64 = {
        let p = sim.particles();
        (0..sim.n_particles())
            .map(|i| p.mass[i] * p.v[i].norm())
            .sum()
    };
    writer.history.record(d0);
    writer.frame(&sim)?;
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
    let n = sim.n_particles();
    // SIGINT / SIGTERM: finish the step, write the output and the summary, exit 130 / 143; a second signal
    // ends the process at once
    let signal = std::sync::Arc::new(std::sync::atomic::AtomicUsize::new(0));
    let armed = std::sync::Arc::new(std::sync::atomic::AtomicBool::new(false));
    for (sig, code) in [
        (signal_hook::consts::SIGINT, 130),
        (signal_hook::consts::SIGTERM, 143),
    ] {
        let registered = signal_hook::flag::register_conditional_shutdown(sig, code, armed.clone())
            .and_then(|_| signal_hook::flag::register(sig, armed.clone()))
            .and_then(|_| signal_hook::flag::register_usize(sig, signal.clone(), sig as usize));
        if let Err(e) = registered {
            log::warn!("cannot handle signal {sig}: {e}");
        }
    }
    let started = Instant::now();
    // the output and history schedules continue those of the run a restart continues
    let t_start = sim.time();
    let next_after = |every: f64| {
        if every > 0.0 {
            every * ((t_start / every) * (1.0 + 1e-12)).floor() + every
        } else {
            t_start
        }
    };
    let mut next_output = next_after(interval);
    let mut next_history = next_after(history_interval);
    let mut checkpoints = Checkpoints {
        steps: case.output.checkpoint_steps,
        wall: case.output.checkpoint_wall_seconds,
        last: Instant::now(),
        written: Vec::new(),
    };
    let mut last = d0;
    let mut failure: Option<String> = None;
    let mut last_draw = Instant::now();
    // the energy scale for the relative drift: the largest |kinetic| + |internal| + |potential| seen
    let magnitude = |d: &Diagnostics| d.kinetic.abs() + d.internal.abs() + d.potential.abs();
    let mut energy_scale = magnitude(&d0);
    let mut caught = 0usize;
    let end_cycle = case.control.end_cycle;
    while sim.time() < end_time * (1.0 - 1e-12) && (end_cycle == 0 || sim.step_count() < end_cycle)
    {
        let s = signal.load(std::sync::atomic::Ordering::Relaxed);
        if s != 0 {
            caught = s;
            break;
        }
        sim.limit_dt(end_time - sim.time());
        match sim.step() {
            Ok(d) => {
                energy_scale = energy_scale.max(magnitude(&d));
                last = d;
            }
            Err(e) => {
                failure = Some(e.to_string());
                break;
            }
        }
        let t = sim.time();
        if history_interval == 0.0 || t >= next_history {
            writer.history.record(last);
            while next_history <= t {
                next_history += history_interval.max(f64::MIN_POSITIVE);
                if history_interval == 0.0 {
                    break;
                }
            }
        }
        if t >= next_output * (1.0 - 1e-12) && t < end_time * (1.0 - 1e-12) {
            writer.frame(&sim)?;
            while next_output <= t * (1.0 + 1e-12) {
                next_output += interval;
            }
        }
        if checkpoints.due(sim.step_count()) {
            checkpoints.write(&dir, &sim, &case_json)?;
        }
        if last_draw.elapsed() > Duration::from_millis(100) {
            last_draw = Instant::now();
            bar.set_position((1000.0 * t / end_time) as u64);
            bar.set_message(format!(
                "t={t:.3e}/{end_time:.3e} step {} dt={:.2e} N={n}",
                sim.step_count(),
                sim.dt()
            ));
        }
    }
    let wall = started.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let scale = {
        let p = sim.particles();
        let end: f64 = (0..n).map(|i| p.mass[i] * p.v[i].norm()).sum();
        scale.max(end)
    };
    if writer.history.rows.last().map(|r| r.step) != Some(last.step) {
        writer.history.record(last);
    }
    // the final (or last good) state; a checkpoint of it if checkpoints are on or the run did not finish
    writer.frame(&sim)?;
    if failure.is_some()
        || caught != 0
        || case.output.checkpoint_steps > 0
        || case.output.checkpoint_wall_seconds > 0.0
    {
        checkpoints.write(&dir, &sim, &case_json)?;
    }
    let history = writer.history.clone();
    let mut outputs = writer.finish()?;
    outputs.extend(checkpoints.written.iter().cloned());
    history
        .write(&dir.join("history.csv"))
        .map_err(|e| run_failed(anyhow!(e)))?;
    sph_post::plot::write_history_png(&dir.join("history.png"), &history, &case.title)
        .map_err(|e| run_failed(anyhow!(e)))?;
    let times = sim.phase_times();
    let mut phases = BTreeMap::new();
    phases.insert("eos_ghosts".to_string(), times.eos_ghosts.as_secs_f64());
    phases.insert("neighbours".to_string(), times.neighbours.as_secs_f64());
    phases.insert("interactions".to_string(), times.interactions.as_secs_f64());
    phases.insert("update".to_string(), times.update.as_secs_f64());
    let steps = sim.step_count();
    if sim.renormalisation_fallbacks() > 0 {
        let w = format!(
            "IFORM {}: {} of {} particles had a near-singular renormalisation matrix in the last step and used the plain kernel gradient",
            case.control.iform,
            sim.renormalisation_fallbacks(),
            n
        );
        log::warn!("{w}");
        warnings.push(w);
    }
    let summary = make_summary(SummaryInput {
        title: &case.title,
        d0: &d0,
        last: &last,
        scale,
        energy_scale,
        steps,
        wall,
        particles: n,
        warnings,
        outputs,
        phases,
        case_hash,
        error: failure.clone(),
        interrupted: (caught != 0).then(|| signal_name(caught)),
    });
    summary
        .write(&dir.join("summary.json"))
        .map_err(|e| run_failed(anyhow!(e)))?;
    if log::log_enabled!(log::Level::Info) {
        for (k, v) in &summary.phase_seconds {
            log::info!("phase {k}: {v:.3} s");
        }
    }
    if caught != 0 {
        return Err(crate::failure::Failure {
            code: if caught == signal_hook::consts::SIGTERM as usize {
                143
            } else {
                130
            },
            error: anyhow!(
                "{}: interrupted by {} at t = {:e} (step {}); the output so far is complete in {}; \
                 continue with `sph run --restart {}`",
                loaded.path.display(),
                signal_name(caught),
                sim.time(),
                steps,
                dir.display(),
                last_checkpoint(&dir, &checkpoints)
            ),
        });
    }
    if let Some(e) = failure {
        return Err(run_failed(anyhow!(
            "{}: the run stopped: {e}; the last good state is in {} (restart state {})",
            loaded.path.display(),
            dir.display(),
            last_checkpoint(&dir, &checkpoints)
        )));
    }
    if !quiet {
        println!(
            "{} steps to t = {:.4e} in {:.2} s ({:.3e} particle-steps/s, {} particles); energy drift {:.2e}; output in {}",
            steps,
            sim.time(),
            wall,
            summary.particle_steps_per_second,
            n,
            summary.energy.relative_drift,
            dir.display()
        );
    }
    Ok(())
}

fn last_checkpoint(dir: &Path, c: &Checkpoints) -> String {
    c.written
        .last()
        .map(|n| dir.join(n).display().to_string())
        .unwrap_or_default()
}

struct SummaryInput<'a> {
    title: &'a str,
    d0: &'a Diagnostics,
    last: &'a Diagnostics,
    scale: f64,
    energy_scale: f64,
    steps: u64,
    wall: f64,
    particles: usize,
    warnings: Vec<String>,
    outputs: Vec<String>,
    phases: BTreeMap<String, f64>,
    case_hash: String,
    error: Option<String>,
    interrupted: Option<String>,
}

fn signal_name(sig: usize) -> String {
    if sig == signal_hook::consts::SIGTERM as usize {
        "SIGTERM".into()
    } else {
        "SIGINT".into()
    }
}

fn make_summary(s: SummaryInput) -> Summary {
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
            relative_change: dp / s.scale.max(1e-300),
        },
        warnings: s.warnings,
        outputs: s.outputs,
        phase_seconds: s.phases,
        case_hash: s.case_hash,
        version: env!("CARGO_PKG_VERSION").to_string(),
    }
}
