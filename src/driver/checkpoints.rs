//! Checkpoints: `checkpoint_NNNNNNNN.sphstate` every `output.checkpoint_steps` steps or
//! `output.checkpoint_wall_seconds` seconds, the last two kept.

use std::path::Path;
use std::time::Instant;

use sph_core::Simulation;
use sph_post::PostError;
use sph_prepost::case::schema::OutputSpec;

use super::saved_state;

/// The checkpoints of a run and when the next is due.
pub(super) struct Checkpoints {
    steps: u64,
    wall: f64,
    last: Instant,
    /// The files written and kept, oldest first.
    pub(super) written: Vec<String>,
}

impl Checkpoints {
    /// The checkpoint schedule of `output`.
    pub(super) fn of(output: &OutputSpec) -> Self {
        Self {
            steps: output.checkpoint_steps,
            wall: output.checkpoint_wall_seconds,
            last: Instant::now(),
            written: Vec::new(),
        }
    }

    /// Whether the case asks for checkpoints.
    pub(super) fn enabled(&self) -> bool {
        self.steps > 0 || self.wall > 0.0
    }

    /// Whether one is due after step `step`.
    pub(super) fn due(&self, step: u64) -> bool {
        (self.steps > 0 && step.is_multiple_of(self.steps))
            || (self.wall > 0.0 && self.last.elapsed().as_secs_f64() >= self.wall)
    }

    /// Writes the state of `sim` into `dir` (once per step), and removes all but the last two.
    pub(super) fn write<const D: usize>(
        &mut self,
        dir: &Path,
        sim: &Simulation<D>,
        case_json: &str,
    ) -> Result<(), PostError> {
        let name = format!("checkpoint_{:08}.sphstate", sim.step_count());
        if self.written.last() == Some(&name) {
            return Ok(());
        }
        sph_post::state_file::write_state(&dir.join(&name), &saved_state(sim, case_json))?;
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
