//! What a translation gathers from the keywords before it assembles the case: the controls and output as
//! they are read, and every definition (sections, materials, equations of state, parts, walls, body
//! loads) with where it stands in the deck.

use std::collections::HashMap;
use std::path::Path;

use sph_core::defaults;

use super::super::cards::{Card, Keyword};
use super::super::deck::Deck;
use super::super::fields::CardFields;
use super::super::sets::DeckIndex;
use super::notes::{NoteKind, Notes};
use crate::case::schema::*;
use crate::error::{PrepostError, Result};

/// One keyword as a handler sees it: its place in the deck, its name without `_TITLE` and the cards after
/// the title card.
pub(super) struct Kw<'a> {
    pub(super) index: usize,
    pub(super) kw: &'a Keyword,
    pub(super) base: &'a str,
    pub(super) cards: &'a [Card],
    pub(super) deck: &'a Deck,
}

impl<'a> Kw<'a> {
    /// The first `n` fields of `card`, 10 columns each (20 in long format), `&name` parameters resolved.
    pub(super) fn fields(&self, card: &'a Card, n: usize) -> CardFields<'a> {
        let widths = vec![10; n];
        CardFields::new(
            card,
            &self.kw.name,
            &widths,
            self.kw.long,
            &self.deck.params,
        )
    }

    /// The error for a missing card.
    pub(super) fn missing(&self, what: &str) -> PrepostError {
        PrepostError::Parse {
            path: self.kw.file.clone(),
            line: self.kw.line,
            message: format!("*{}: card {what} is missing", self.kw.name),
        }
    }
}

/// A definition read from the deck, with the keyword (its index) and line it came from.
#[derive(Debug, Clone)]
pub(super) struct Defined<T> {
    pub(super) value: T,
    pub(super) kw: usize,
    pub(super) line: usize,
}

/// A `*SECTION_SPH`: the case's section, and the part's death and start times.
#[derive(Debug, Clone)]
pub(super) struct SphSection {
    pub(super) spec: SectionSpec,
    pub(super) death: f64,
    pub(super) start: f64,
}

/// A section: SPH, or another kind (its keyword), which makes a part that uses it non-SPH.
#[derive(Debug, Clone)]
pub(super) enum Section {
    Sph(SphSection),
    Other(String),
}

/// Notes a definition raises (kind, line, what) when a part uses it.
pub(super) type DeferredNotes = Vec<(NoteKind, usize, String)>;

/// A material sph has, with the notes it raises; or another one (its keyword).
#[derive(Debug, Clone)]
pub(super) enum Mat {
    Ok(MaterialSpec, DeferredNotes),
    Other(String),
}

/// An equation of state sph has, with the notes it raises; or another one (its keyword).
#[derive(Debug, Clone)]
pub(super) enum EosDef {
    Ok(EosSpec, DeferredNotes),
    Other(String),
}

/// A `*PART` card (or a `*PART_…` with options).
#[derive(Debug, Clone)]
pub(super) struct PartCard {
    pub(super) pid: i64,
    pub(super) heading: String,
    pub(super) secid: i64,
    pub(super) mid: i64,
    pub(super) eosid: i64,
    pub(super) hgid: i64,
    pub(super) kw: usize,
    pub(super) line: usize,
}

/// A `*RIGIDWALL_PLANAR`: its plane, slave and exempted node sets, and where it is.
#[derive(Debug, Clone)]
pub(super) struct Wall {
    pub(super) plane: SymmetryPlaneSpec,
    pub(super) nsid: Option<i64>,
    pub(super) nsidex: Option<i64>,
    pub(super) kw: usize,
    pub(super) line: usize,
}

/// A node (or node set) whose history `*DATABASE_HISTORY_NODE[_SET]` asks for, and where it is.
#[derive(Debug, Clone, Copy)]
pub(super) struct HistoryRequest {
    pub(super) id: i64,
    pub(super) set: bool,
    pub(super) kw: usize,
    pub(super) line: usize,
}

/// A `*LOAD_BODY_X/Y/Z`: the axis, the scale factor SF and the curve LCID, and where it is.
#[derive(Debug, Clone, Copy)]
pub(super) struct BodyLoad {
    pub(super) axis: usize,
    pub(super) sf: f64,
    pub(super) lcid: i64,
    pub(super) kw: usize,
    pub(super) line: usize,
}

/// A `*HOURGLASS`'s Q1 and Q2, where it gives them.
#[derive(Debug, Clone, Copy)]
pub(super) struct HourglassQ {
    pub(super) q1: Option<f64>,
    pub(super) q2: Option<f64>,
}

/// Everything the keyword handlers gather, in the deck's order.
pub(super) struct Builder<'a> {
    pub(super) deck: &'a Deck,
    pub(super) path: &'a Path,
    /// The deck's sets, boxes and curves.
    pub(super) index: DeckIndex,
    pub(super) notes: Notes,
    pub(super) control: ControlSpec,
    pub(super) output: OutputSpec,
    pub(super) sections: HashMap<i64, Defined<Section>>,
    pub(super) materials: HashMap<i64, Defined<Mat>>,
    pub(super) eoses: HashMap<i64, Defined<EosDef>>,
    pub(super) hourglass: HashMap<i64, HourglassQ>,
    pub(super) part_cards: Vec<PartCard>,
    /// The `*DEFINE_SPH_MESH_BOX` of each part that has one.
    pub(super) mesh_boxes: HashMap<i64, Defined<super::generators::MeshBox>>,
    pub(super) boundaries: Vec<BoundarySpec>,
    pub(super) walls: Vec<Wall>,
    pub(super) body_loads: Vec<BodyLoad>,
    pub(super) histories: Vec<HistoryRequest>,
    /// Whether the deck has a `*CONTROL_TERMINATION` (for the error when it gives no end time).
    pub(super) have_termination: bool,
}

impl<'a> Builder<'a> {
    /// An empty translation of `deck` (read from `path`): LS-DYNA's defaults for every control.
    pub(super) fn new(deck: &'a Deck, path: &'a Path) -> Result<Self> {
        Ok(Self {
            deck,
            path,
            index: DeckIndex::new(deck)?,
            notes: Notes::default(),
            control: ControlSpec {
                idim: defaults::IDIM,
                iform: defaults::IFORM,
                ncbs: defaults::NCBS,
                nnei: defaults::NNEI,
                start: defaults::START,
                death_time: defaults::DEATH_TIME,
                maxvel: defaults::MAXV,
                active_box: None,
                cont: 0,
                end_time: 0.0,
                end_cycle: 0,
                tssfac: defaults::TSSFAC,
                dt_min: 0.0,
                dtmin: 0.0,
                output_interval: None,
                gravity: Vec::new(),
                gravity_curve: Vec::new(),
                rotation: None,
                density_update: DensityUpdateSpec::Continuity,
                viscosity: ViscositySpec::default(),
                viscous_term: Default::default(),
            },
            output: OutputSpec::default(),
            sections: HashMap::new(),
            materials: HashMap::new(),
            eoses: HashMap::new(),
            hourglass: HashMap::new(),
            part_cards: Vec::new(),
            mesh_boxes: HashMap::new(),
            boundaries: Vec::new(),
            walls: Vec::new(),
            body_loads: Vec::new(),
            histories: Vec::new(),
            have_termination: false,
        })
    }

    /// Keyword `index` of the deck.
    pub(super) fn keyword(&self, index: usize) -> &'a Keyword {
        &self.deck.keywords[index]
    }
}
