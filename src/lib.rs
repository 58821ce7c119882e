//! `sph`: explicit Smoothed Particle Hydrodynamics in the way LS-DYNA does it.
//!
//! This facade re-exports the three libraries of the workspace: [`core`] (the solver), [`prepost`]
//! (particle generation, LS-DYNA keyword files, the JSON case) and [`post`] (VTK/ParaView output,
//! histories, summaries). The `sph` command-line program is built on them, and on [`driver`], the run
//! driver it shares with the tests and examples.

pub mod driver;

pub use sph_core as core;
pub use sph_post as post;
pub use sph_prepost as prepost;

/// Makes the calling thread one of rayon's global pool, of `threads` (or as many as `RAYON_NUM_THREADS` or
/// the machine gives), so that the steps it runs start their parallel passes on it instead of handing them
/// to another thread and waiting for that one to wake up. With one thread it is the only one. Fails if the
/// pool exists already.
pub fn join_thread_pool(threads: Option<usize>) -> Result<(), rayon::ThreadPoolBuildError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or(0))
        .use_current_thread()
        .build_global()
}
