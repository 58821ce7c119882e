//! One leapfrog step as a sequence: the predictor (`predictor.rs`), the evaluation at the predicted state
//! (`evaluate.rs`), the corrector, which also finds the next time step (`corrector.rs`), the checks, and the
//! rollback of a step that failed (`rollback.rs`).

use std::time::Instant;

use super::Simulation;
use crate::diagnostics::Diagnostics;
use crate::error::Result;
use crate::kernel::Kernel;

impl<const D: usize, K: Kernel> Simulation<D, K> {
    /// Advances one time step. On error the state of the last good step is restored.
    ///
    /// A step splits its passes among rayon's threads when the last evaluation had at least
    /// [`Self::set_parallel_pairs`] pairs and there is more than one thread; otherwise it runs on the
    /// calling thread alone. Either way every sum is taken in the same order: the results do not depend on
    /// the number of threads.
    pub fn step(&mut self) -> Result<Diagnostics> {
        self.set_serial(
            self.pairs < self.threads.parallel_pairs || rayon::current_num_threads() == 1,
        );
        if self.threads.serial {
            self.step_in_pool()
        } else {
            self.threads.parallel_steps += 1;
            // the whole step on one of rayon's threads: its parallel passes then start from inside the
            // pool, instead of each handing its work to the pool and sleeping until it is done
            rayon::scope(|_| self.step_in_pool())
        }
    }

    /// How many of this simulation's steps split their passes among threads (0: every step ran on one
    /// thread, as small models do).
    pub fn parallel_steps(&self) -> u64 {
        self.threads.parallel_steps
    }

    /// Sets the fewest directed pairs of real particles (counted in the last evaluation) for which a step
    /// splits its work among rayon's threads (default [`super::PARALLEL_PAIRS`]; 0: always, when there are
    /// several). The results are the same either way, to the bit.
    pub fn set_parallel_pairs(&mut self, pairs: usize) {
        self.threads.parallel_pairs = pairs;
    }

    /// Runs the passes, the neighbour search's too, on the calling thread alone (`serial`) or split among
    /// rayon's threads.
    pub(super) fn set_serial(&mut self, serial: bool) {
        self.threads.serial = serial;
        self.lists.cells.set_serial(serial);
    }

    /// [`Self::step`], on a thread of the pool: sort by cell when due, keep the start, predict, evaluate
    /// the rates at the predicted state, correct, check, and roll back if a check fails.
    pub(super) fn step_in_pool(&mut self) -> Result<Diagnostics> {
        let t0 = Instant::now();
        let ncbs = self.model.control.ncbs.max(1) as u64;
        let pending = self.scratch.pending_order.take();
        // sorting renumbers the particles and so discards the neighbour lists: sort only when they are about
        // to be rebuilt anyway
        if self.step > 0 && self.step.is_multiple_of(ncbs) && self.rebuild_due_soon() {
            self.reorder_by_cell(pending);
        }
        self.save();
        self.predict();
        self.time += self.dt;
        self.times.update += t0.elapsed();
        self.evaluate();
        let t1 = Instant::now();
        let corrected = self.correct();
        if corrected.deactivated {
            // the lists were built for the active particles only
            self.invalidate_lists();
        }
        self.step += 1;
        let result = self
            .check_finite()
            .and_then(|_| self.check_physical())
            .and_then(|_| self.check_h_collapse())
            .and_then(|_| self.finish_dt(corrected));
        self.times.update += t1.elapsed();
        match result {
            Ok(dt_next) => {
                self.walls.close_step(self.dt);
                self.dt = dt_next;
                Ok(self.diagnostics())
            }
            Err(e) => {
                self.restore();
                Err(e)
            }
        }
    }
}
