//! LS-DYNA keyword files: the deck reader (keywords, cards, comments, `*INCLUDE`, long format), the field
//! parsers (fixed columns, comma free format, Fortran exponents) and the particle reader/writer
//! (`*NODE` + `*ELEMENT_SPH`). Card layouts follow the project's keyword reference notes.

mod deck;
mod fields;
mod particles;
mod writer;

pub use deck::{read_deck, read_deck_with, Card, Deck, Keyword};
pub use fields::{parse_int, parse_real, split_fields};
pub use particles::{read_nodes_table, read_sph_particles, NodeTable, SphParticles};
pub use writer::{write_particle_deck, DeckSection};
