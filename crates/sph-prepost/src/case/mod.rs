//! The JSON case file: its schema ([`schema`]), reading with errors that name the JSON path, line and column
//! and semantic checks ([`load`]), and the conversion into an `sph-core` [`sph_core::Model`] ([`build`]).

pub mod build;
mod json_keys;
pub mod load;
pub mod schema;
pub mod units;

pub use build::{build_model, build_model_without_particles, BuiltModel};
pub use load::{checked_case, load_case, parse_case, saved_case, LoadedCase};
pub use schema::{Case, SCHEMA_VERSION};
pub use units::Units;
