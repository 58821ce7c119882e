//! An LS-DYNA deck as a case: what `sph run DECK.k` runs and `sph convert DECK.k -o CASE.json` writes.
//!
//! Every keyword of the deck ends up in one of four places: translated into the case; listed as a
//! [`DeckNote`] of kind [`NoteKind::Ignored`] (it cannot change the SPH parts: shells, output requests,
//! other `*CONTROL_` cards); or of kind [`NoteKind::Unsupported`] (it would change the physics of the SPH
//! parts — contact, materials sph does not have, `*DEFINE_SPH_…` generators — and the run refuses unless
//! the user accepts that it is left out); or [`NoteKind::Fatal`] (nothing sensible can run without it: an
//! approximation or kernel sph does not have). Values are taken in the deck's units, unconverted.
//!
//! The rooms: `table.rs` lists every keyword the translator knows, once, with what it does with it; the
//! handlers it names read a keyword into a `Builder` (`builder.rs`) and say field by field how LS-DYNA's
//! fields map onto the case's (`control.rs`, `parts.rs`, `materials.rs`, `boundaries.rs`, `loads.rs`,
//! `histories.rs`); [`translate`] runs them in the deck's order and then assembles the parts, walls, body
//! loads and history requests, which need the whole deck. Initial velocities, sets, boxes and curves are read by their own readers (`sets.rs`,
//! `particles.rs`).

mod boundaries;
mod builder;
mod control;
mod generators;
mod histories;
mod loads;
mod materials;
mod notes;
mod parts;
mod table;

use std::collections::BTreeMap;
use std::path::Path;

use super::cards::untitled;
use super::deck::{read_deck, Deck};
use crate::case::schema::*;
use crate::error::{PrepostError, Result};
use builder::{Builder, Kw};
use table::Action;

pub use notes::{DeckNote, NoteKind};

/// A deck translated into a case.
#[derive(Debug, Clone)]
pub struct DeckCase {
    /// The case: its SPH parts read their particles from the deck itself.
    pub case: Case,
    /// What was not translated.
    pub notes: Vec<DeckNote>,
    /// Particles in each SPH part of the case.
    pub particle_counts: BTreeMap<u32, usize>,
}

impl DeckCase {
    /// Whether any note of `kind` exists.
    pub fn has(&self, kind: NoteKind) -> bool {
        self.notes.iter().any(|n| n.kind == kind)
    }

    /// The notes of `kinds`, one line per keyword and reason (the first place it occurs, and how often).
    pub fn report(&self, kinds: &[NoteKind]) -> Vec<String> {
        notes::report(&self.notes, kinds)
    }
}

/// Reads the deck at `path` and translates it. `end_time` replaces ENDTIM when given.
pub fn deck_to_case(path: &Path, end_time: Option<f64>) -> Result<DeckCase> {
    let deck = read_deck(path)?;
    translate(&deck, path, end_time)
}

/// Translates a deck read from `path`.
pub fn translate(deck: &Deck, path: &Path, end_time: Option<f64>) -> Result<DeckCase> {
    let mut b = Builder::new(deck, path)?;
    for (index, kw) in deck.keywords.iter().enumerate() {
        let (base, cards) = untitled(kw);
        match table::lookup(&kw.name, base) {
            Action::Translate(handler) => {
                let at = Kw {
                    index,
                    kw,
                    base,
                    cards,
                    deck,
                };
                handler(&mut b, &at)?;
            }
            Action::ReadElsewhere => {}
            Action::Note(kind, what) => b.notes.kw(kind, kw, what),
        }
    }
    let assembled = parts::assemble_parts(&mut b)?;
    boundaries::resolve_walls(&mut b, &assembled.sph_ids);
    histories::resolve_histories(&mut b, &assembled.sph_ids);
    loads::apply_body_loads(&mut b);
    finish(b, assembled, end_time)
}

/// The case from what the translation gathered: the end time (`end_time` replaces ENDTIM), and a fatal
/// note when no SPH part is left.
fn finish(mut b: Builder, assembled: parts::Assembled, end_time: Option<f64>) -> Result<DeckCase> {
    let mut control = b.control;
    control.end_time = end_time.unwrap_or(control.end_time);
    if control.end_time <= 0.0 {
        let what = if b.have_termination {
            "ENDTIM is 0"
        } else {
            "there is no *CONTROL_TERMINATION"
        };
        return Err(PrepostError::Parse {
            path: b.path.to_path_buf(),
            line: 0,
            message: format!("{what}: the deck gives no end time (give ENDTIM, or --end-time)"),
        });
    }
    let parts = assembled.parts;
    if parts.is_empty() && !b.notes.0.iter().any(|n| n.kind == NoteKind::Fatal) {
        let what = "the deck has no SPH part that sph can run".into();
        b.notes
            .deck(NoteKind::Fatal, "ELEMENT_SPH", b.path.to_path_buf(), what);
    }
    let particle_counts = parts
        .iter()
        .map(|p| (p.id, assembled.counts.get(&p.id).copied().unwrap_or(0)))
        .collect();
    let case = Case {
        schema_version: SCHEMA_VERSION,
        units: None,
        title: b.deck.title(),
        control,
        parts,
        boundaries: b.boundaries,
        output: b.output,
    };
    Ok(DeckCase {
        case,
        notes: b.notes.0,
        particle_counts,
    })
}
