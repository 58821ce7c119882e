//! `sph-post`: everything `sph` writes. A [`Frame`] is the dimension-free view of one output time built from
//! `sph-core`'s particle state; the writers turn frames into VTK `.vtu` files with a `.pvd` time series for
//! ParaView and pyvista, and the run's `history.csv` and `summary.json`. Every file is written to a temporary
//! name and renamed when complete ([`atomic`]), so no reader ever sees a truncated file.

pub mod atomic;
pub mod error;
pub mod frame;
#[cfg(feature = "hdf5")]
pub mod h5part;
pub mod history;
pub mod picture;
pub mod plot;
pub mod pvd;
pub mod state_file;
pub mod summary;
pub mod table;
pub mod vtu;

pub use error::PostError;
pub use frame::{Field, FieldValues, Frame, ALL_FIELDS};
pub use history::History;
pub use summary::Summary;
pub use vtu::{read_vtu, write_vtu, Encoding};
