//! `sph-prepost`: everything that turns geometry and input files into an `sph-core` model. Box lattices
//! with exact masses ([`lattice`]), LS-DYNA keyword decks ([`keyword`]: reader with includes and the
//! fixed/free/long formats, `*NODE` + `*ELEMENT_SPH` particles, deck writer), the JSON case file
//! ([`case`]: schema, checks with JSON paths, conversion into a [`sph_core::Model`]) and a report on how
//! regular a particle set is ([`regularity`]), since SPH is only accurate on regular lattices; numbers
//! written for people ([`human`]).

pub mod case;
pub mod error;
pub mod human;
pub mod keyword;
pub mod lattice;
pub mod mesh;
pub mod particle_set;
pub mod regularity;
pub mod revolve;
pub mod sphere;

pub use error::PrepostError;

/// The most particles a lattice or revolve generator makes: 10⁸ particles take about 100 GB in a 3-D run,
/// so a mistyped spacing is refused before it allocates anything.
pub const MAX_GENERATED_PARTICLES: f64 = 1e8;
pub use particle_set::ParticleSet;
