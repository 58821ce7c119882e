//! `sph`: explicit Smoothed Particle Hydrodynamics in the way LS-DYNA does it.
//!
//! This facade re-exports the three libraries of the workspace: [`core`] (the solver), [`prepost`]
//! (particle generation, LS-DYNA keyword files, the JSON case) and [`post`] (VTK/ParaView output,
//! histories, summaries). The `sph` command-line program is built on them.

pub use sph_core as core;
pub use sph_post as post;
pub use sph_prepost as prepost;
