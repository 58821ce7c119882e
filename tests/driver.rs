//! The run driver as a library: the Sod shock tube run in-process through `sph::driver::RunPlan`, to its
//! end and stopped by its observer, with the output each leaves.

use std::path::{Path, PathBuf};

use sph::core::Simulation;
use sph::driver::{Ending, Observer, Quiet, RunPlan};
use sph::prepost::case::{build_model, load_case};

fn fresh_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sph-driver-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

fn sod() -> (sph::prepost::case::LoadedCase, Simulation<1>) {
    let case = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/sod_shock_tube.json");
    let mut loaded = load_case(&case).expect("the example loads");
    loaded.case.control.end_time = 0.02;
    loaded.case.output.interval = Some(0.005);
    let model = build_model::<1>(&loaded).expect("the model builds").model;
    (loaded, Simulation::<1>::new(model).expect("the model runs"))
}

/// Asks to stop after `after` steps, as a signal would.
struct StopAfter {
    after: u64,
    steps: u64,
}

impl Observer for StopAfter {
    fn stop_requested(&self) -> usize {
        if self.steps >= self.after {
            2
        } else {
            0
        }
    }

    fn progress<const D: usize>(&mut self, sim: &Simulation<D>, _end_time: f64) {
        self.steps = sim.step_count();
    }
}

#[test]
fn a_plan_runs_the_case_to_its_end_and_writes_every_output() {
    let (loaded, mut sim) = sod();
    let dir = fresh_dir("end");
    let outcome = RunPlan::new(&loaded.case, &sim, &dir)
        .run(&mut sim, &mut Quiet)
        .expect("the run writes its output");
    assert_eq!(outcome.ending, Ending::Completed);
    assert!((sim.time() - 0.02).abs() < 1e-12, "t = {}", sim.time());
    let s = &outcome.summary;
    assert_eq!(s.status, "completed");
    assert_eq!(s.steps, sim.step_count());
    // the first frame, one every 0.005 before the end, and the last; the picture of the last
    assert_eq!(s.outputs.len(), 6, "{:?}", s.outputs);
    assert_eq!(s.outputs.last().map(String::as_str), Some("particles.png"));
    for f in &s.outputs {
        assert!(dir.join(f).is_file(), "{f}");
    }
    for f in [
        "particles.pvd",
        "history.csv",
        "history.png",
        "resolved_case.json",
        "summary.json",
    ] {
        assert!(dir.join(f).is_file(), "{f}");
    }
    // the history holds the first state and every step after it (history_interval 0)
    let history = std::fs::read_to_string(dir.join("history.csv")).expect("history");
    assert_eq!(history.lines().count() as u64, 1 + 1 + sim.step_count());
    // energy is conserved to the scheme's accuracy, momentum changes only through the walls
    assert!(
        s.energy.relative_drift.abs() < 1e-4,
        "{}",
        s.energy.relative_drift
    );
    assert!(outcome.last_checkpoint.is_none());
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_stop_the_observer_asks_for_leaves_a_checkpoint_and_a_complete_output() {
    let (loaded, mut sim) = sod();
    let dir = fresh_dir("stop");
    let mut plan = RunPlan::new(&loaded.case, &sim, &dir);
    plan.signal_name = |sig| format!("signal {sig}");
    let mut observer = StopAfter { after: 5, steps: 0 };
    let outcome = plan
        .run(&mut sim, &mut observer)
        .expect("the run writes its output");
    assert_eq!(outcome.ending, Ending::Interrupted(2));
    assert_eq!(sim.step_count(), 5);
    assert_eq!(outcome.summary.status, "interrupted");
    assert_eq!(
        outcome.summary.error.as_deref(),
        Some("interrupted by signal 2")
    );
    let checkpoint = outcome
        .last_checkpoint
        .expect("a checkpoint of the last state");
    assert!(
        checkpoint.ends_with("checkpoint_00000005.sphstate"),
        "{checkpoint:?}"
    );
    assert!(checkpoint.is_file());
    let _ = std::fs::remove_dir_all(&dir);
}
