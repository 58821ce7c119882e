//! `sph-core`: the explicit Smoothed Particle Hydrodynamics solver of `sph`, in the way LS-DYNA does it.
//!
//! A [`Model`] (particles, parts with their materials and sections, `*CONTROL_SPH`-style controls, symmetry
//! planes, gravity) is advanced by a [`Simulation`]: cubic B-spline kernel, cell-list neighbour search,
//! continuity (or summation) density, the momentum and energy equations of LS-DYNA's IFORM 0, 2 and 5,
//! Monaghan artificial viscosity, variable smoothing length, equations of state, ghost particles for
//! symmetry planes, leapfrog integration with a CFL time step. The crate does no file I/O: it computes, and
//! reports through return values and [`Diagnostics`]. Dimension is a const generic `D` (1, 2 or 3).

pub mod defaults;
pub mod diagnostics;
pub mod eos;
pub mod error;
mod exec;
mod extrema;
pub mod formulation;
pub mod kernel;
pub mod material;
pub mod memory;
pub mod model;
pub mod monaghan_viscosity;
pub mod neighbours;
pub mod packed;
pub mod particles;
pub(crate) mod permutation;
pub mod simulation;
pub mod smoothing_length;
pub mod solid;
pub mod state;
pub mod symmetry_plane;
pub mod types;

pub use diagnostics::Diagnostics;
pub use error::CoreError;
pub use formulation::{DensityUpdate, Iform};
pub use kernel::{CubicSpline, Kernel};
pub use material::{ElasticMaterial, JohnsonCook, Material, NullMaterial, PlasticKinematic};
pub use model::{ActiveBox, ArtificialStressPressure, Control, Model, Part, Section, ViscousTerm};
pub use particles::Particles;
pub use simulation::Simulation;
pub use state::State;
pub use symmetry_plane::SymmetryPlane;
pub use types::{Tensor, Vector};

/// The version of the solver, for output headers.
pub const VERSION: &str = env!("CARGO_PKG_VERSION");
