//! LS-DYNA keyword files: the deck reader (keywords, cards, comments, `*INCLUDE`, long format), the field
//! parsers (fixed columns, comma free format, Fortran exponents) and the particle reader/writer
//! (`*NODE` + `*ELEMENT_SPH`). Card layouts follow the project's keyword reference notes.

mod cards;
mod case_deck;
mod deck;
mod fields;
mod particles;
pub mod sets;
pub mod translate;
mod writer;

pub use cards::{Card, Keyword};
pub use case_deck::{real_text, write_case_deck, write_particle_file};
pub use deck::{read_deck, read_deck_with, Deck};
pub use fields::{parse_int, parse_real, read_parameters, split_fields, CardFields, Params};
pub use particles::{
    bits_tc, read_nodes_table, read_sph_particles, tc_bits, Node, NodeTable, SphParticles,
};
pub use translate::{deck_to_case, translate, DeckCase, DeckNote, NoteKind};
pub use writer::{write_particle_deck, DeckSection};
