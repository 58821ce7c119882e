//! Every keyword the translator knows, once: what it does with it, in the order it looks (the first entry
//! that matches a keyword decides). A keyword no entry matches is ignored as not used by sph.

use super::boundaries::{rigid_wall, symmetry_plane};
use super::builder::{Builder, Kw};
use super::control::{
    control_bulk_viscosity, control_sph, control_termination, control_timestep, d3plot, glstat,
    hourglass,
};
use super::generators::mesh_box;
use super::histories::{history_node, history_node_set};
use super::loads::{load_body, load_body_rotation};
use super::materials::{eos, material};
use super::notes::NoteKind;
use super::parts::{part, part_with_options, section};
use crate::error::Result;

/// Reads a keyword into the translation.
pub(super) type Handler = fn(&mut Builder, &Kw) -> Result<()>;

/// Which names an entry's key matches.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Matches {
    /// The name itself.
    Name,
    /// The name, or the name with `_TITLE`.
    Titled,
    /// Every name that starts with the key, `_TITLE` taken off first.
    Prefix,
}

/// What the translator does with a keyword.
#[derive(Clone, Copy)]
pub(super) enum Action {
    /// Translated into the case by the handler.
    Translate(Handler),
    /// Read by another reader of the deck (the deck reader, the particle reader, the sets' reader): nothing
    /// to note.
    ReadElsewhere,
    /// Left out, noted with this kind and reason.
    Note(NoteKind, &'static str),
}

/// One row of the table.
pub(super) struct Entry {
    pub(super) key: &'static str,
    pub(super) matches: Matches,
    pub(super) action: Action,
}

const fn row(key: &'static str, matches: Matches, action: Action) -> Entry {
    Entry {
        key,
        matches,
        action,
    }
}

use Action::{Note, ReadElsewhere, Translate};
use Matches::{Name, Prefix, Titled};

const GENERATORS: &str =
    "particle generators and SPH definitions of this kind are not supported yet";
const MAY_ACT: &str = "not supported yet; it may act on SPH particles";

/// The table, in lookup order.
pub(super) const TABLE: &[Entry] = &[
    row("CONTROL_SPH", Name, Translate(control_sph)),
    row("CONTROL_TERMINATION", Name, Translate(control_termination)),
    row("CONTROL_TIMESTEP", Name, Translate(control_timestep)),
    row(
        "CONTROL_BULK_VISCOSITY",
        Name,
        Translate(control_bulk_viscosity),
    ),
    row("HOURGLASS", Titled, Translate(hourglass)),
    row("DATABASE_BINARY_D3PLOT", Name, Translate(d3plot)),
    row("DATABASE_GLSTAT", Name, Translate(glstat)),
    row("DATABASE_HISTORY_NODE", Name, Translate(history_node)),
    row(
        "DATABASE_HISTORY_NODE_SET",
        Name,
        Translate(history_node_set),
    ),
    row("PART", Name, Translate(part)),
    row(
        "BOUNDARY_SPH_SYMMETRY_PLANE",
        Name,
        Translate(symmetry_plane),
    ),
    row("RIGIDWALL_PLANAR", Name, Translate(rigid_wall)),
    row("RIGIDWALL_PLANAR_ID", Name, Translate(rigid_wall)),
    row("LOAD_BODY_X", Name, Translate(load_body)),
    row("LOAD_BODY_Y", Name, Translate(load_body)),
    row("LOAD_BODY_Z", Name, Translate(load_body)),
    row("LOAD_BODY_RX", Name, Translate(load_body_rotation)),
    row("LOAD_BODY_RY", Name, Translate(load_body_rotation)),
    row("LOAD_BODY_RZ", Name, Translate(load_body_rotation)),
    row("SECTION_", Prefix, Translate(section)),
    row("MAT_", Prefix, Translate(material)),
    row("EOS_", Prefix, Translate(eos)),
    // the deck reader's
    row("KEYWORD", Titled, ReadElsewhere),
    row("TITLE", Titled, ReadElsewhere),
    row("PARAMETER", Titled, ReadElsewhere),
    row("INCLUDE", Titled, ReadElsewhere),
    row("INCLUDE_PATH", Titled, ReadElsewhere),
    row("INCLUDE_PATH_RELATIVE", Titled, ReadElsewhere),
    // the particle reader's (particles.rs, with the initial velocities of sets.rs)
    row("NODE", Titled, ReadElsewhere),
    row("ELEMENT_SPH", Titled, ReadElsewhere),
    row("ELEMENT_SPH_VOLUME", Titled, ReadElsewhere),
    row("INITIAL_VELOCITY", Titled, ReadElsewhere),
    row("INITIAL_VELOCITY_GENERATION", Titled, ReadElsewhere),
    row("INITIAL_VELOCITY_NODE", Titled, ReadElsewhere),
    // the sets, boxes and curves (sets.rs)
    row("SET_NODE", Titled, ReadElsewhere),
    row("SET_NODE_LIST", Titled, ReadElsewhere),
    row("SET_NODE_LIST_GENERATE", Titled, ReadElsewhere),
    row("SET_PART", Titled, ReadElsewhere),
    row("SET_PART_LIST", Titled, ReadElsewhere),
    row("SET_PART_LIST_GENERATE", Titled, ReadElsewhere),
    row("DEFINE_BOX", Titled, ReadElsewhere),
    row("DEFINE_CURVE", Titled, ReadElsewhere),
    row("PART_", Prefix, Translate(part_with_options)),
    row(
        "ELEMENT_",
        Prefix,
        Note(NoteKind::Ignored, "non-SPH elements are ignored"),
    ),
    row(
        "BOUNDARY_PRESCRIBED_MOTION_RIGID",
        Name,
        Note(NoteKind::Ignored, "acts on rigid (non-SPH) parts"),
    ),
    row(
        "CONTACT_",
        Prefix,
        Note(
            NoteKind::Unsupported,
            "contact is not supported yet (it may involve SPH particles)",
        ),
    ),
    row("DEFINE_SPH_MESH_BOX", Titled, Translate(mesh_box)),
    row(
        "DEFINE_SPH",
        Prefix,
        Note(NoteKind::Unsupported, GENERATORS),
    ),
    row(
        "DEFINE_ADAPTIVE_SOLID_TO_SPH",
        Prefix,
        Note(NoteKind::Unsupported, GENERATORS),
    ),
    row("BOUNDARY_", Prefix, Note(NoteKind::Unsupported, MAY_ACT)),
    row("CONSTRAINED_", Prefix, Note(NoteKind::Unsupported, MAY_ACT)),
    row("LOAD_", Prefix, Note(NoteKind::Unsupported, MAY_ACT)),
    row("INITIAL_", Prefix, Note(NoteKind::Unsupported, MAY_ACT)),
    row("RIGIDWALL_", Prefix, Note(NoteKind::Unsupported, MAY_ACT)),
    row("DAMPING_", Prefix, Note(NoteKind::Unsupported, MAY_ACT)),
    row("CONTROL_SPH", Prefix, Note(NoteKind::Unsupported, MAY_ACT)),
];

/// What a keyword that no entry matches gets.
const UNKNOWN: Action = Note(NoteKind::Ignored, "not used by sph");

impl Entry {
    /// Whether this entry takes the keyword `name` (`base`: without `_TITLE`).
    fn takes(&self, name: &str, base: &str) -> bool {
        match self.matches {
            Name => name == self.key,
            Titled => name == self.key || base == self.key,
            Prefix => base.starts_with(self.key),
        }
    }
}

/// What the translator does with keyword `name` (`base`: without `_TITLE`).
pub(super) fn lookup(name: &str, base: &str) -> Action {
    TABLE
        .iter()
        .find(|e| e.takes(name, base))
        .map_or(UNKNOWN, |e| e.action)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn kind(name: &str) -> String {
        let base = name.strip_suffix("_TITLE").unwrap_or(name);
        match lookup(name, base) {
            Translate(_) => "translated".into(),
            ReadElsewhere => "read elsewhere".into(),
            Note(kind, _) => kind.tag().into(),
        }
    }

    /// No key stands twice with the same kind of match: each keyword is in the table once.
    #[test]
    fn every_keyword_is_listed_once() {
        for (k, e) in TABLE.iter().enumerate() {
            for f in &TABLE[k + 1..] {
                assert!(
                    !(e.key == f.key && e.matches == f.matches),
                    "{} twice",
                    e.key
                );
            }
        }
    }

    /// The table's order decides between entries that both match.
    #[test]
    fn keywords_get_the_first_matching_entry() {
        assert_eq!(kind("CONTROL_SPH"), "translated");
        assert_eq!(kind("HOURGLASS_TITLE"), "translated");
        assert_eq!(kind("MAT_ELASTIC_TITLE"), "translated");
        assert_eq!(kind("SET_NODE_LIST_TITLE"), "read elsewhere");
        assert_eq!(kind("ELEMENT_SPH"), "read elsewhere");
        assert_eq!(kind("ELEMENT_SOLID"), "ignored");
        assert_eq!(kind("BOUNDARY_PRESCRIBED_MOTION_RIGID"), "ignored");
        assert_eq!(kind("BOUNDARY_SPH_NON_REFLECTING"), "changes the physics");
        assert_eq!(kind("DEFINE_SPH_MESH_BOX"), "translated");
        assert_eq!(kind("DEFINE_SPH_MESH_SURFACE"), "changes the physics");
        assert_eq!(kind("PART_CONTACT"), "translated");
        assert_eq!(kind("DATABASE_SPHOUT"), "ignored");
        // a translated keyword has no _TITLE form: one in a deck is not read, and says so
        assert_eq!(kind("CONTROL_SPH_TITLE"), "changes the physics");
        assert_eq!(kind("CONTROL_TERMINATION_TITLE"), "ignored");
    }
}
