//! An LS-DYNA deck as a case: what `sph run DECK.k` runs and `sph convert DECK.k -o CASE.json` writes.
//!
//! Every keyword of the deck ends up in one of three places: translated into the case; listed as a
//! [`DeckNote`] of kind [`NoteKind::Ignored`] (it cannot change the SPH parts: shells, output requests,
//! other `*CONTROL_` cards); or of kind [`NoteKind::Unsupported`] (it would change the physics of the SPH
//! parts — contact, materials sph does not have, `*DEFINE_SPH_…` generators — and the run refuses unless
//! the user accepts that it is left out); or [`NoteKind::Fatal`] (nothing sensible can run without it: an
//! approximation or kernel sph does not have). Values are taken in the deck's units, unconverted.
//!
//! The particles stay in the deck: each SPH part of the case reads them with a `particles` geometry
//! (`file` = the deck, `file_part` = the part id), so initial velocities and `*NODE` constraints come with
//! them exactly (see [`super::read_sph_particles`]).
//!
//! Mapping (LS-DYNA field → case field; "0 → d" means a 0 or blank field takes LS-DYNA's default d):
//! - `*CONTROL_SPH` NCBS (0 → 1) → `ncbs`; BOXID ≠ 0 unsupported; DT (0 → 1e20) → `death_time`; IDIM
//!   (0 → 3; −2 fatal) → `idim`; NMNEIGH (0 → 150) → `nnei`; FORM → `iform` (other than 0, 1, 2, 3, 5, 6
//!   fatal); START → `start`; MAXV (0 → 1e15; < 0 unsupported) → `maxvel`; CONT → `cont`; DERIV, IEROD,
//!   IAVIS, ISTAB, QL, ISHIFT ≠ 0 unsupported; INI, ISHOW, ICONT, ISYMP, ITHK, SPHSORT ignored.
//! - `*CONTROL_TERMINATION` ENDTIM → `end_time`, ENDCYC → `end_cycle`, DTMIN → `dtmin`; ENDENG, ENDMAS
//!   ignored.
//! - `*CONTROL_TIMESTEP` TSSFAC (0 → sph's default) → `tssfac`; DT2MS, LCTM ≠ 0 unsupported; DTINIT and the
//!   rest ignored.
//! - `*CONTROL_BULK_VISCOSITY` Q1, Q2 (blank → 1.5, 0.06) → `viscosity`; a part's `*HOURGLASS` (HGID) Q1/Q2
//!   replace them for that part; all SPH parts must end up with the same values.
//! - `*DATABASE_BINARY_D3PLOT` DT → `output.interval`; `*DATABASE_GLSTAT` DT → `output.history_interval`.
//! - `*PART` with a `*SECTION_SPH` (CSLH 0 → 1.2, HMIN 0 → 0.2, HMAX 0 → 2.0, SPHINI, DEATH 0 → 1e20,
//!   START; SPHKERN ≠ 0 and `_ELLIPSE` fatal; `_USER` unsupported: sph's built-in h law is used): one part.
//!   A section's START/DEATH other than the defaults fold into the global ones when all SPH parts agree.
//! - Materials: `*MAT_ELASTIC`/`001` (RO E PR), `*MAT_PLASTIC_KINEMATIC`/`003` (RO E PR SIGY ETAN BETA /
//!   SRC SRP FS VP; FS 0 → no failure; VP ≠ 0 unsupported), `*MAT_NULL`/`009` (RO PC MU TEROD CEROD YM PR;
//!   PC blank → 0, LS-DYNA's "no tension"; TEROD, CEROD ≠ 0 unsupported), `*MAT_JOHNSON_COOK`/`015` (RO G E
//!   PR DTF VP RATEOP / A B N C M TM TR EPSO / CP PC SPALL IT D1 D2 D3 D4 / D5 C2/P EROD EFMIN; PC 0 → no
//!   cut-off; EFMIN 0 → 1e-6; VP, RATEOP ≠ 0 unsupported). Another `*MAT_` on an SPH part: the part is unsupported and,
//!   if allowed, left out.
//! - Equations of state: `*EOS_LINEAR_POLYNOMIAL`/`001` (C0…C6 / E0 V0), `*EOS_GRUNEISEN`/`004`
//!   (C S1 S2 S3 GAMAO A E0 / V0), `*EOS_MURNAGHAN` (GAMMA K0 V0; V0 other than 1 unsupported). V0 0 → 1.
//! - `*BOUNDARY_SPH_SYMMETRY_PLANE` (VTX VTY VTZ VHX VHY VHZ, one plane per card) → `symmetry_plane`;
//!   `*RIGIDWALL_PLANAR[_ID]` (NSID NSIDEX BOXID OFFSET BIRTH DEATH RWKSF / XT YT ZT XH YH ZH FRIC) →
//!   `rigid_wall` when its slave nodes are every SPH particle (NSID 0 or a set holding them all); one
//!   holding none is ignored, one holding some, a box, a birth/death time or friction are unsupported.
//! - `*LOAD_BODY_X/Y/Z` (LCID SF LCIDDR XC YC ZC CID; SF 0 → 1) → `gravity` = −SF along that axis (LS-DYNA
//!   applies body loads opposite to the given acceleration) and `gravity_curve` = the curve LCID; all the
//!   axes must use one curve.
//! - Elements other than `*ELEMENT_SPH`, and the parts, sections and materials only they use, are ignored.

use std::collections::{BTreeMap, HashMap};
use std::path::{Path, PathBuf};

use super::deck::{read_deck, Card, Deck, Keyword};
use super::fields::CardFields;
use super::particles::read_sph_particles;
use super::sets::{untitled, DeckIndex, IdSet};
use crate::case::schema::*;
use crate::error::{PrepostError, Result};

/// How a keyword of the deck was treated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum NoteKind {
    /// Left out; cannot change the SPH parts.
    Ignored,
    /// Left out, and it would change the physics of the SPH parts: a run needs the user's consent.
    Unsupported,
    /// The deck cannot be run without it.
    Fatal,
}

/// A keyword, or a value in one, that is not translated.
#[derive(Debug, Clone, PartialEq)]
pub struct DeckNote {
    /// How it is treated.
    pub kind: NoteKind,
    /// The keyword, without `*`.
    pub keyword: String,
    /// Where it is.
    pub file: PathBuf,
    /// Its line.
    pub line: usize,
    /// What is left out and why.
    pub what: String,
}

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
        let mut seen: Vec<(NoteKind, String, String, &DeckNote, usize)> = Vec::new();
        for n in self.notes.iter().filter(|n| kinds.contains(&n.kind)) {
            match seen
                .iter_mut()
                .find(|s| s.0 == n.kind && s.1 == n.keyword && s.2 == n.what)
            {
                Some(s) => s.4 += 1,
                None => seen.push((n.kind, n.keyword.clone(), n.what.clone(), n, 1)),
            }
        }
        seen.sort_by_key(|s| std::cmp::Reverse(s.0));
        seen.iter()
            .map(|(kind, kw, what, n, count)| {
                let tag = match kind {
                    NoteKind::Fatal => "cannot run",
                    NoteKind::Unsupported => "changes the physics",
                    NoteKind::Ignored => "ignored",
                };
                let times = if *count > 1 {
                    format!(" (and {} more)", count - 1)
                } else {
                    String::new()
                };
                format!(
                    "[{tag}] *{kw} at {}:{}{times}: {what}",
                    n.file.display(),
                    n.line
                )
            })
            .collect()
    }
}

struct Notes(Vec<DeckNote>);

impl Notes {
    fn at(&mut self, kind: NoteKind, kw: &Keyword, line: usize, what: impl Into<String>) {
        self.0.push(DeckNote {
            kind,
            keyword: kw.name.clone(),
            file: kw.file.clone(),
            line,
            what: what.into(),
        });
    }
    fn kw(&mut self, kind: NoteKind, kw: &Keyword, what: impl Into<String>) {
        self.at(kind, kw, kw.line, what);
    }
    fn card(&mut self, kind: NoteKind, kw: &Keyword, card: &Card, what: impl Into<String>) {
        self.at(kind, kw, card.line, what);
    }
    /// Reads the fields `(index, NAME, why)` of a card and notes, as `kind`, each one that is not 0:
    /// "NAME value: why" (or "NAME value" without a reason).
    fn nonzero(
        &mut self,
        kind: NoteKind,
        kw: &Keyword,
        f: &CardFields,
        fields: &[(usize, &str, &str)],
    ) -> Result<()> {
        for &(k, name, why) in fields {
            let v = f.real(k, name, 0.0)?;
            if v != 0.0 {
                let what = if why.is_empty() {
                    format!("{name} {v}")
                } else {
                    format!("{name} {v}: {why}")
                };
                self.card(kind, kw, f.card(), what);
            }
        }
        Ok(())
    }
}

fn missing(kw: &Keyword, what: &str) -> PrepostError {
    PrepostError::Parse {
        path: kw.file.clone(),
        line: kw.line,
        message: format!("*{}: card {what} is missing", kw.name),
    }
}

/// The cards of a card-by-card keyword: a blank card that is present counts (its fields take their
/// defaults); blank lines after the last card do not.
pub(crate) fn positional(cards: &[Card]) -> Vec<&Card> {
    let end = cards
        .iter()
        .rposition(|c| !c.text.trim().is_empty())
        .map_or(0, |k| k + 1);
    cards[..end].iter().collect()
}

/// The cards of a keyword that carry data (blank lines dropped, unless `keep_blank`).
fn data_cards(cards: &[Card], keep_blank: bool) -> Vec<&Card> {
    cards
        .iter()
        .filter(|c| keep_blank || !c.text.trim().is_empty())
        .collect()
}

#[derive(Debug, Clone)]
struct SphSection {
    spec: SectionSpec,
    death: f64,
    start: f64,
}

#[derive(Debug, Clone)]
enum Section {
    Sph(SphSection),
    Other(String),
}

#[derive(Debug, Clone)]
struct PartCard {
    pid: i64,
    heading: String,
    secid: i64,
    mid: i64,
    eosid: i64,
    hgid: i64,
    kw: usize,
    line: usize,
}

/// A `*RIGIDWALL_PLANAR`: its plane, slave and exempted node sets, and where it is.
#[derive(Debug, Clone)]
struct Wall {
    plane: SymmetryPlaneSpec,
    nsid: Option<i64>,
    nsidex: Option<i64>,
    kw: usize,
    line: usize,
}

#[derive(Debug, Clone)]
enum Mat {
    Ok(MaterialSpec, Vec<(NoteKind, usize, String)>),
    Other(String),
}

#[derive(Debug, Clone)]
enum EosDef {
    Ok(EosSpec, Vec<(NoteKind, usize, String)>),
    Other(String),
}

/// Keywords that are translated (or read as part of others: sets, boxes, curves, nodes, particles).
fn is_handled(name: &str) -> bool {
    matches!(
        name,
        "KEYWORD"
            | "TITLE"
            | "PARAMETER"
            | "INCLUDE"
            | "INCLUDE_PATH"
            | "INCLUDE_PATH_RELATIVE"
            | "CONTROL_SPH"
            | "CONTROL_TERMINATION"
            | "CONTROL_TIMESTEP"
            | "CONTROL_BULK_VISCOSITY"
            | "HOURGLASS"
            | "DATABASE_BINARY_D3PLOT"
            | "DATABASE_GLSTAT"
            | "PART"
            | "NODE"
            | "ELEMENT_SPH"
            | "ELEMENT_SPH_VOLUME"
            | "BOUNDARY_SPH_SYMMETRY_PLANE"
            | "RIGIDWALL_PLANAR"
            | "RIGIDWALL_PLANAR_ID"
            | "INITIAL_VELOCITY"
            | "INITIAL_VELOCITY_GENERATION"
            | "INITIAL_VELOCITY_NODE"
            | "SET_NODE"
            | "SET_NODE_LIST"
            | "SET_NODE_LIST_GENERATE"
            | "SET_PART"
            | "SET_PART_LIST"
            | "SET_PART_LIST_GENERATE"
            | "DEFINE_BOX"
            | "DEFINE_CURVE"
            | "LOAD_BODY_X"
            | "LOAD_BODY_Y"
            | "LOAD_BODY_Z"
    ) || name.starts_with("SECTION_")
        || name.starts_with("MAT_")
        || name.starts_with("EOS_")
}

/// Keywords sph does not translate that may act on SPH particles.
fn may_change_sph(name: &str) -> bool {
    const PREFIXES: [&str; 12] = [
        "CONTACT_",
        "DEFINE_SPH",
        "DEFINE_ADAPTIVE_SOLID_TO_SPH",
        "BOUNDARY_",
        "CONSTRAINED_",
        "LOAD_",
        "INITIAL_",
        "RIGIDWALL_",
        "DAMPING_",
        "ELEMENT_SPH",
        "CONTROL_SPH",
        "DEFINE_SPH_TO_SPH",
    ];
    PREFIXES.iter().any(|p| name.starts_with(p)) && name != "BOUNDARY_PRESCRIBED_MOTION_RIGID"
}

fn fields<'a>(kw: &'a Keyword, card: &'a Card, deck: &'a Deck, n: usize) -> CardFields<'a> {
    let widths = vec![10; n];
    CardFields::new(card, &kw.name, &widths, kw.long, &deck.params)
}

/// Reads the deck at `path` and translates it. `end_time` replaces ENDTIM when given.
pub fn deck_to_case(path: &Path, end_time: Option<f64>) -> Result<DeckCase> {
    let deck = read_deck(path)?;
    translate(&deck, path, end_time)
}

/// Translates a deck read from `path`.
pub fn translate(deck: &Deck, path: &Path, end_time: Option<f64>) -> Result<DeckCase> {
    let index = DeckIndex::new(deck)?;
    let mut notes = Notes(Vec::new());
    let mut control = ControlSpec {
        idim: 3,
        iform: 0,
        ncbs: 1,
        nnei: 150,
        start: 0.0,
        death_time: 1e20,
        maxvel: 1e15,
        cont: 0,
        end_time: 0.0,
        end_cycle: 0,
        tssfac: sph_core::defaults::TSSFAC,
        dt_min: 0.0,
        dtmin: 0.0,
        output_interval: None,
        gravity: Vec::new(),
        gravity_curve: Vec::new(),
        density_update: DensityUpdateSpec::Continuity,
        viscosity: ViscositySpec::default(),
    };
    let mut output = OutputSpec::default();
    let mut sections: HashMap<i64, (Section, usize, usize)> = HashMap::new();
    let mut mats: HashMap<i64, (Mat, usize, usize)> = HashMap::new();
    let mut eoses: HashMap<i64, (EosDef, usize, usize)> = HashMap::new();
    let mut hourglass: HashMap<i64, (Option<f64>, Option<f64>)> = HashMap::new();
    let mut part_cards: Vec<PartCard> = Vec::new();
    let mut boundaries: Vec<(BoundarySpec, usize, usize)> = Vec::new();
    let mut walls: Vec<Wall> = Vec::new();
    let mut body: Vec<(usize, f64, i64, usize, usize)> = Vec::new();
    let mut have_termination = false;

    for (ki, kw) in deck.keywords.iter().enumerate() {
        let (base, cards) = untitled(kw);
        let name = kw.name.as_str();
        match name {
            "CONTROL_SPH" => {
                let cs = positional(&kw.cards);
                let Some(c1) = cs.first() else {
                    continue;
                };
                let f = fields(kw, c1, deck, 8);
                control.ncbs = f.int(0, "NCBS", 0)?.max(0) as u32;
                if control.ncbs == 0 {
                    control.ncbs = 1;
                }
                let boxid = f.int(1, "BOXID", 0)?;
                if boxid != 0 {
                    notes.card(NoteKind::Unsupported, kw, c1, format!("BOXID {boxid}: particles leaving box {boxid} are not deactivated (no SPH box)"));
                }
                control.death_time = f.real_nz(2, "DT", 1e20)?;
                control.idim = match f.int(3, "IDIM", 0)? {
                    0 | 3 => 3,
                    2 => 2,
                    1 => 1,
                    -2 => {
                        notes.card(
                            NoteKind::Fatal,
                            kw,
                            c1,
                            "IDIM -2: axisymmetric SPH is not supported yet",
                        );
                        3
                    }
                    v => return Err(f.error(format!("IDIM {v}: expected 3, 2, -2 or 1"))),
                };
                let nnei = f.int(4, "NMNEIGH", 0)?;
                control.nnei = if nnei > 0 { nnei as usize } else { 150 };
                let form = f.int(5, "FORM", 0)?;
                control.iform = form as i32;
                if sph_core::Iform::try_from(form as i32).is_err() {
                    notes.card(NoteKind::Fatal, kw, c1, format!("FORM {form}: this particle approximation is not supported yet (sph has 0, 1, 2, 3, 5, 6)"));
                    control.iform = 0;
                }
                control.start = f.real(6, "START", 0.0)?;
                let maxv = f.real(7, "MAXV", 0.0)?;
                control.maxvel = if maxv > 0.0 { maxv } else { 1e15 };
                if maxv < 0.0 {
                    notes.card(NoteKind::Unsupported, kw, c1, "MAXV < 0 (clamp the velocity instead of deactivating): sph deactivates particles faster than |MAXV|");
                    control.maxvel = -maxv;
                }
                if let Some(c2) = cs.get(1) {
                    let g = fields(kw, c2, deck, 8);
                    control.cont = g.int(0, "CONT", 0)? as i32;
                    notes.nonzero(
                        NoteKind::Unsupported,
                        kw,
                        &g,
                        &[
                            (1, "DERIV", "another time integration of the smoothing length"),
                            (4, "IEROD", "another treatment of failed particles (sph keeps them with no deviatoric stress and no tension)"),
                            (6, "IAVIS", "another artificial viscosity (sph has Monaghan's)"),
                        ],
                    )?;
                    notes.nonzero(
                        NoteKind::Ignored,
                        kw,
                        &g,
                        &[(2, "INI", ""), (3, "ISHOW", ""), (5, "ICONT", "")],
                    )?;
                }
                if let Some(c3) = cs.get(2) {
                    let g = fields(kw, c3, deck, 8);
                    let why = "not supported yet";
                    notes.nonzero(
                        NoteKind::Unsupported,
                        kw,
                        &g,
                        &[(1, "ISTAB", why), (2, "QL", why), (5, "ISHIFT", why)],
                    )?;
                }
            }
            "CONTROL_TERMINATION" => {
                let cs = positional(&kw.cards);
                let Some(c1) = cs.first() else { continue };
                let f = fields(kw, c1, deck, 6);
                control.end_time = f.real(0, "ENDTIM", 0.0)?;
                have_termination = true;
                control.end_cycle = f.int(1, "ENDCYC", 0)?.max(0) as u64;
                control.dtmin = f.real(2, "DTMIN", 0.0)?;
                let why = "the run ends at ENDTIM";
                notes.nonzero(
                    NoteKind::Ignored,
                    kw,
                    &f,
                    &[(3, "ENDENG", why), (4, "ENDMAS", why)],
                )?;
            }
            "CONTROL_TIMESTEP" => {
                let cs = positional(&kw.cards);
                let Some(c1) = cs.first() else { continue };
                let f = fields(kw, c1, deck, 8);
                notes.nonzero(
                    NoteKind::Ignored,
                    kw,
                    &f,
                    &[(0, "DTINIT", "sph starts with the CFL time step")],
                )?;
                control.tssfac = f.real_nz(1, "TSSFAC", sph_core::defaults::TSSFAC)?;
                notes.nonzero(
                    NoteKind::Unsupported,
                    kw,
                    &f,
                    &[
                        (4, "DT2MS", "mass scaling is not supported yet"),
                        (
                            5,
                            "LCTM",
                            "a curve limiting the time step is not supported yet",
                        ),
                    ],
                )?;
            }
            "CONTROL_BULK_VISCOSITY" => {
                let cs = positional(&kw.cards);
                let Some(c1) = cs.first() else { continue };
                let f = fields(kw, c1, deck, 4);
                control.viscosity.q1 = f.real(0, "Q1", 1.5)?;
                control.viscosity.q2 = f.real(1, "Q2", 0.06)?;
            }
            "HOURGLASS" | "HOURGLASS_TITLE" => {
                for c in data_cards(cards, false) {
                    let f = fields(kw, c, deck, 8);
                    let id = f.id(0, "HGID")?;
                    hourglass.insert(id, (f.real_opt(4, "Q1")?, f.real_opt(5, "Q2")?));
                }
            }
            "DATABASE_BINARY_D3PLOT" => {
                if let Some(c1) = positional(&kw.cards).first() {
                    let dt = fields(kw, c1, deck, 5).real(0, "DT", 0.0)?;
                    if dt > 0.0 {
                        output.interval = Some(dt);
                    }
                }
            }
            "DATABASE_GLSTAT" => {
                if let Some(c1) = positional(&kw.cards).first() {
                    let dt = fields(kw, c1, deck, 4).real(0, "DT", 0.0)?;
                    if dt > 0.0 {
                        output.history_interval = dt;
                    }
                }
            }
            "PART" => {
                let cs = data_cards(&kw.cards, true);
                let mut k = 0;
                while k < cs.len() {
                    if cs[k..].iter().all(|c| c.text.trim().is_empty()) {
                        break;
                    }
                    let Some(c) = cs.get(k + 1) else {
                        return Err(PrepostError::Parse {
                            path: cs[k].file.clone(),
                            line: cs[k].line,
                            message: "*PART: the card PID SECID MID … after the heading is missing"
                                .into(),
                        });
                    };
                    let f = fields(kw, c, deck, 8);
                    part_cards.push(PartCard {
                        pid: f.id(0, "PID")?,
                        heading: cs[k].text.trim().to_string(),
                        secid: f.int(1, "SECID", 0)?,
                        mid: f.int(2, "MID", 0)?,
                        eosid: f.int(3, "EOSID", 0)?,
                        hgid: f.int(4, "HGID", 0)?,
                        kw: ki,
                        line: c.line,
                    });
                    k += 2;
                }
            }
            "BOUNDARY_SPH_SYMMETRY_PLANE" => {
                for c in data_cards(&kw.cards, false) {
                    let f = fields(kw, c, deck, 6);
                    let v: Vec<f64> = (0..6)
                        .map(|k| f.real(k, ["VTX", "VTY", "VTZ", "VHX", "VHY", "VHZ"][k], 0.0))
                        .collect::<Result<_>>()?;
                    boundaries.push((
                        BoundarySpec::SymmetryPlane(SymmetryPlaneSpec {
                            tail: v[..3].to_vec(),
                            head: v[3..].to_vec(),
                        }),
                        ki,
                        c.line,
                    ));
                }
            }
            "RIGIDWALL_PLANAR" | "RIGIDWALL_PLANAR_ID" => {
                let mut cs = positional(&kw.cards);
                if name == "RIGIDWALL_PLANAR_ID" && !cs.is_empty() {
                    cs.remove(0);
                }
                let (Some(c1), Some(c2)) = (cs.first(), cs.get(1)) else {
                    return Err(missing(kw, "2 (XT YT ZT XH YH ZH FRIC)"));
                };
                let f = fields(kw, c1, deck, 7);
                let nsid = f.int(0, "NSID", 0)?;
                let nsidex = f.int(1, "NSIDEX", 0)?;
                let boxid = f.int(2, "BOXID", 0)?;
                if boxid != 0 {
                    notes.card(NoteKind::Unsupported, kw, c1, format!("BOXID {boxid}: the wall acts on every SPH particle, not only those in the box"));
                }
                let offset = f.real(3, "OFFSET", 0.0)?;
                if offset != 0.0 {
                    notes.card(NoteKind::Ignored, kw, c1, format!("OFFSET {offset}"));
                }
                let birth = f.real(4, "BIRTH", 0.0)?;
                let death = f.real_nz(5, "DEATH", 1e20)?;
                if birth != 0.0 || death < 1e20 {
                    notes.card(
                        NoteKind::Unsupported,
                        kw,
                        c1,
                        "BIRTH/DEATH: the wall acts for the whole run",
                    );
                }
                let g = fields(kw, c2, deck, 8);
                let v: Vec<f64> = (0..6)
                    .map(|k| g.real(k, ["XT", "YT", "ZT", "XH", "YH", "ZH"][k], 0.0))
                    .collect::<Result<_>>()?;
                let fric = g.real(6, "FRIC", 0.0)?;
                if fric != 0.0 {
                    notes.card(
                        NoteKind::Unsupported,
                        kw,
                        c2,
                        format!("FRIC {fric}: sph's rigid wall is frictionless"),
                    );
                }
                if nsid != 0 {
                    index.node_set(nsid, &f)?;
                }
                if nsidex != 0 {
                    index.node_set(nsidex, &f)?;
                }
                walls.push(Wall {
                    plane: SymmetryPlaneSpec {
                        tail: v[..3].to_vec(),
                        head: v[3..].to_vec(),
                    },
                    nsid: (nsid != 0).then_some(nsid),
                    nsidex: (nsidex != 0).then_some(nsidex),
                    kw: ki,
                    line: c1.line,
                });
            }
            "LOAD_BODY_X" | "LOAD_BODY_Y" | "LOAD_BODY_Z" => {
                let axis = match name {
                    "LOAD_BODY_X" => 0,
                    "LOAD_BODY_Y" => 1,
                    _ => 2,
                };
                if let Some(c1) = positional(&kw.cards).first() {
                    let f = fields(kw, c1, deck, 7);
                    let lcid = f.id(0, "LCID")?;
                    index.curve(lcid, &f)?;
                    let sf = f.real_nz(1, "SF", 1.0)?;
                    if f.int(2, "LCIDDR", 0)? != 0 {
                        notes.card(NoteKind::Ignored, kw, c1, "LCIDDR: dynamic relaxation");
                    }
                    if f.int(6, "CID", 0)? != 0 {
                        notes.card(
                            NoteKind::Unsupported,
                            kw,
                            c1,
                            "CID: a body load in a local coordinate system",
                        );
                    }
                    body.push((axis, sf, lcid, ki, c1.line));
                }
            }
            _ if base.starts_with("SECTION_") => {
                let sph = base.starts_with("SECTION_SPH");
                let title = kw.name.ends_with("_TITLE");
                let all = data_cards(&kw.cards, true);
                let per = if base == "SECTION_SPH_ELLIPSE" { 2 } else { 1 } + usize::from(title);
                if !sph {
                    // record the id so that parts using it are known to be non-SPH
                    if let Some(c) = data_cards(cards, false).first() {
                        if let Ok(Some(id)) = fields(kw, c, deck, 8).int_opt(0, "SECID") {
                            sections.insert(id, (Section::Other(base.to_string()), ki, c.line));
                        }
                    }
                    continue;
                }
                for group in all.chunks(per) {
                    if group.iter().all(|c| c.text.trim().is_empty()) {
                        continue;
                    }
                    let c = group[usize::from(title).min(group.len() - 1)];
                    let f = fields(kw, c, deck, 8);
                    let id = f.id(0, "SECID")?;
                    if base == "SECTION_SPH_ELLIPSE" {
                        notes.card(
                            NoteKind::Fatal,
                            kw,
                            c,
                            "elliptic (tensor) smoothing lengths are not supported yet",
                        );
                    } else if base == "SECTION_SPH_USER" {
                        notes.card(NoteKind::Unsupported, kw, c, "a user smoothing-length law (a library user plugs one into sph-core); the built-in dh/dt law is used");
                    } else if base != "SECTION_SPH" && base != "SECTION_SPH_INTERACTION" {
                        notes.card(NoteKind::Fatal, kw, c, format!("*{base} is not supported"));
                    }
                    let kern = f.int(7, "SPHKERN", 0)?;
                    if kern != 0 {
                        notes.card(
                            NoteKind::Fatal,
                            kw,
                            c,
                            format!("SPHKERN {kern}: sph has the cubic B-spline kernel (0) only"),
                        );
                    }
                    let spec = SectionSpec {
                        cslh: f.real_nz(1, "CSLH", 1.2)?,
                        hmin: f.real_nz(2, "HMIN", 0.2)?,
                        hmax: f.real_nz(3, "HMAX", 2.0)?,
                        sphini: f.real(4, "SPHINI", 0.0)?,
                        ..SectionSpec::default()
                    };
                    let s = SphSection {
                        spec,
                        death: f.real_nz(5, "DEATH", 1e20)?,
                        start: f.real(6, "START", 0.0)?,
                    };
                    if sections.insert(id, (Section::Sph(s), ki, c.line)).is_some() {
                        return Err(f.error(format!("section {id} is defined twice")));
                    }
                }
            }
            _ if base.starts_with("MAT_") => {
                let cs = positional(cards);
                let Some(c1) = cs.first() else { continue };
                let f = fields(kw, c1, deck, 8);
                let mid = f.id(0, "MID")?;
                let mat = read_material(kw, base, &cs, deck)?;
                if mats.insert(mid, (mat, ki, c1.line)).is_some() {
                    return Err(f.error(format!("material {mid} is defined twice")));
                }
            }
            _ if base.starts_with("EOS_") => {
                let cs = positional(cards);
                let Some(c1) = cs.first() else { continue };
                let f = fields(kw, c1, deck, 8);
                let id = f.id(0, "EOSID")?;
                let eos = read_eos(kw, base, &cs, deck)?;
                if eoses.insert(id, (eos, ki, c1.line)).is_some() {
                    return Err(f.error(format!("equation of state {id} is defined twice")));
                }
            }
            _ if is_handled(name) || is_handled(base) => {}
            _ if base.starts_with("PART_") => {
                // a part with options (inertia, contact, …): record it; translated only if it is not SPH
                let cs = data_cards(&kw.cards, true);
                if let Some(c) = cs.get(1) {
                    let f = fields(kw, c, deck, 8);
                    if let Ok(pid) = f.id(0, "PID") {
                        part_cards.push(PartCard {
                            pid,
                            heading: cs[0].text.trim().to_string(),
                            secid: f.int(1, "SECID", 0)?,
                            mid: f.int(2, "MID", 0)?,
                            eosid: f.int(3, "EOSID", 0)?,
                            hgid: f.int(4, "HGID", 0)?,
                            kw: ki,
                            line: c.line,
                        });
                    }
                }
            }
            _ if name.starts_with("ELEMENT_") => {
                notes.kw(NoteKind::Ignored, kw, "non-SPH elements are ignored");
            }
            _ if name == "BOUNDARY_PRESCRIBED_MOTION_RIGID" => {
                notes.kw(NoteKind::Ignored, kw, "acts on rigid (non-SPH) parts");
            }
            _ if may_change_sph(name) => {
                let what = if name.starts_with("CONTACT_") {
                    "contact is not supported yet (it may involve SPH particles)"
                } else if name.starts_with("DEFINE_SPH") || name.starts_with("DEFINE_ADAPTIVE") {
                    "particle generators and SPH definitions of this kind are not supported yet"
                } else {
                    "not supported yet; it may act on SPH particles"
                };
                notes.kw(NoteKind::Unsupported, kw, what);
            }
            _ => notes.kw(NoteKind::Ignored, kw, "not used by sph"),
        }
    }

    // the particles and their parts
    let particles = read_sph_particles(deck)?;
    let mut counts: BTreeMap<u32, usize> = BTreeMap::new();
    let mut first_card: HashMap<u32, (PathBuf, usize)> = HashMap::new();
    for (k, &p) in particles.parts.iter().enumerate() {
        *counts.entry(p).or_default() += 1;
        first_card
            .entry(p)
            .or_insert_with(|| particles.origin[k].clone());
    }
    let by_pid: HashMap<i64, &PartCard> = part_cards.iter().map(|p| (p.pid, p)).collect();
    for (pid, (file, line)) in &first_card {
        if !by_pid.contains_key(&(*pid as i64)) {
            return Err(PrepostError::Parse {
                path: file.clone(),
                line: *line,
                message: format!("*ELEMENT_SPH: part {pid} is not defined by a *PART"),
            });
        }
    }
    let mut parts = Vec::new();
    let mut kept_pids: Vec<i64> = Vec::new();
    let mut qs: Vec<(f64, f64, i64)> = Vec::new();
    let mut start_death: Vec<(f64, f64)> = Vec::new();
    for pc in &part_cards {
        let kw = &deck.keywords[pc.kw];
        let perr = |message: String| PrepostError::Parse {
            path: kw.file.clone(),
            line: pc.line,
            message: format!("*{}: {message}", kw.name),
        };
        let n = counts.get(&(pc.pid as u32)).copied().unwrap_or(0);
        let section = match sections.get(&pc.secid) {
            Some((Section::Sph(s), _, _)) => s.clone(),
            Some((Section::Other(what), _, _)) => {
                if n > 0 {
                    return Err(perr(format!(
                        "part {} has SPH particles but section {} is a *{what}",
                        pc.pid, pc.secid
                    )));
                }
                notes.at(
                    NoteKind::Ignored,
                    kw,
                    pc.line,
                    format!("part {} ({what}) is not an SPH part", pc.pid),
                );
                continue;
            }
            None => {
                if n > 0 {
                    return Err(perr(format!(
                        "part {}: section {} is not defined",
                        pc.pid, pc.secid
                    )));
                }
                notes.at(
                    NoteKind::Ignored,
                    kw,
                    pc.line,
                    format!("part {} has no section sph knows", pc.pid),
                );
                continue;
            }
        };
        if n == 0 {
            notes.at(
                NoteKind::Ignored,
                kw,
                pc.line,
                format!("SPH part {} has no *ELEMENT_SPH particles", pc.pid),
            );
            continue;
        }
        if kw.name != "PART" {
            notes.at(
                NoteKind::Unsupported,
                kw,
                pc.line,
                format!(
                    "*{} options of SPH part {} are not supported yet",
                    kw.name, pc.pid
                ),
            );
        }
        let pid = u32::try_from(pc.pid)
            .map_err(|_| perr(format!("part id {} is out of range", pc.pid)))?;
        let (material, mat_notes, mkw, mline) = match mats.get(&pc.mid) {
            Some((Mat::Ok(m, ns), k, line)) => (m.clone(), ns.clone(), *k, *line),
            Some((Mat::Other(what), k, line)) => {
                notes.at(
                    NoteKind::Unsupported,
                    &deck.keywords[*k],
                    *line,
                    format!(
                        "*{what} is not supported yet: SPH part {} ({n} particles) is left out",
                        pc.pid
                    ),
                );
                continue;
            }
            None => {
                return Err(perr(format!(
                    "part {}: material {} is not defined",
                    pc.pid, pc.mid
                )))
            }
        };
        for (kind, line, what) in mat_notes {
            notes.at(kind, &deck.keywords[mkw], line.max(mline), what);
        }
        let needs_eos = matches!(
            material,
            MaterialSpec::Null(_) | MaterialSpec::JohnsonCook(_)
        );
        let eos = if pc.eosid != 0 {
            match eoses.get(&pc.eosid) {
                Some((EosDef::Ok(e, ns), k, _)) => {
                    for (kind, line, what) in ns {
                        notes.at(*kind, &deck.keywords[*k], *line, what.clone());
                    }
                    if needs_eos {
                        Some(e.clone())
                    } else {
                        notes.at(NoteKind::Ignored, kw, pc.line, format!("EOSID {}: this material takes its pressure from its elastic response", pc.eosid));
                        None
                    }
                }
                Some((EosDef::Other(what), k, line)) => {
                    notes.at(
                        NoteKind::Unsupported,
                        &deck.keywords[*k],
                        *line,
                        format!(
                            "*{what} is not supported yet: SPH part {} ({n} particles) is left out",
                            pc.pid
                        ),
                    );
                    continue;
                }
                None => {
                    return Err(perr(format!(
                        "part {}: equation of state {} is not defined",
                        pc.pid, pc.eosid
                    )))
                }
            }
        } else {
            None
        };
        if needs_eos && eos.is_none() {
            return Err(perr(format!(
                "part {}: its material needs an equation of state (EOSID is 0)",
                pc.pid
            )));
        }
        let (mut q1, mut q2) = (control.viscosity.q1, control.viscosity.q2);
        if pc.hgid != 0 {
            let (a, b) = hourglass.get(&pc.hgid).copied().ok_or_else(|| {
                perr(format!(
                    "part {}: *HOURGLASS {} is not defined",
                    pc.pid, pc.hgid
                ))
            })?;
            q1 = a.unwrap_or(q1);
            q2 = b.unwrap_or(q2);
        }
        qs.push((q1, q2, pc.pid));
        start_death.push((section.start, section.death));
        kept_pids.push(pc.pid);
        parts.push(PartSpec {
            id: pid,
            name: pc.heading.clone(),
            geometry: GeometrySpec::Particles(ParticleFileSpec {
                file: path
                    .file_name()
                    .map(|f| f.to_string_lossy().into_owned())
                    .unwrap_or_default(),
                file_part: Some(pid),
            }),
            section: section.spec,
            material,
            eos,
            initial_velocity: Vec::new(),
            initial_velocity_curve: None,
            fixed: String::new(),
            initial_internal_energy: None,
            initial_pressure: None,
            first_id: None,
        });
    }
    // definitions no SPH part uses
    let used = |pick: fn(&PartCard) -> i64| -> Vec<i64> {
        part_cards
            .iter()
            .filter(|p| kept_pids.contains(&p.pid))
            .map(pick)
            .collect()
    };
    let (used_sec, used_mat, used_eos) = (used(|p| p.secid), used(|p| p.mid), used(|p| p.eosid));
    let mut unused: Vec<(usize, usize, String)> = Vec::new();
    for (id, (_, k, line)) in &sections {
        if !used_sec.contains(id) {
            unused.push((*k, *line, format!("section {id} is used by no SPH part")));
        }
    }
    for (id, (_, k, line)) in &mats {
        if !used_mat.contains(id) {
            unused.push((*k, *line, format!("material {id} is used by no SPH part")));
        }
    }
    for (id, (_, k, line)) in &eoses {
        if !used_eos.contains(id) {
            unused.push((
                *k,
                *line,
                format!("equation of state {id} is used by no SPH part"),
            ));
        }
    }
    unused.sort();
    for (k, line, what) in unused {
        notes.at(NoteKind::Ignored, &deck.keywords[k], line, what);
    }
    if let Some(&(q1, q2, _)) = qs.first() {
        if let Some(&(a, b, pid)) = qs.iter().find(|q| q.0 != q1 || q.1 != q2) {
            notes.0.push(DeckNote {
                kind: NoteKind::Unsupported,
                keyword: "HOURGLASS".into(),
                file: path.to_path_buf(),
                line: 0,
                what: format!("SPH parts have different viscosity coefficients (part {pid}: Q1 {a}, Q2 {b}); sph uses one pair for all: Q1 {q1}, Q2 {q2}"),
            });
        }
        control.viscosity.q1 = q1;
        control.viscosity.q2 = q2;
    }
    if let Some(&(s0, d0)) = start_death.first() {
        if start_death.iter().all(|&(s, d)| s == s0 && d == d0) {
            control.start = control.start.max(s0);
            control.death_time = control.death_time.min(d0);
        } else {
            notes.0.push(DeckNote {
                kind: NoteKind::Unsupported,
                keyword: "SECTION_SPH".into(),
                file: path.to_path_buf(),
                line: 0,
                what: "SPH sections with different START/DEATH times: sph uses the *CONTROL_SPH ones for all parts".into(),
            });
        }
    }
    // rigid walls: only those whose slave nodes are the SPH particles
    let sph_ids: Vec<i64> = particles
        .ids
        .iter()
        .zip(&particles.parts)
        .filter(|(_, p)| kept_pids.contains(&(**p as i64)))
        .map(|(id, _)| *id as i64)
        .collect();
    let count_in = |s: &IdSet| sph_ids.iter().filter(|&&id| s.contains(id)).count();
    for Wall {
        plane,
        nsid,
        nsidex,
        kw: ki,
        line,
    } in walls
    {
        let kw = &deck.keywords[ki];
        let inside = nsid
            .and_then(|s| index.node_sets.get(&s))
            .map_or(sph_ids.len(), count_in);
        let exempt = nsidex
            .and_then(|s| index.node_sets.get(&s))
            .map_or(0, count_in);
        let acting = inside.saturating_sub(exempt);
        if acting == 0 {
            notes.at(
                NoteKind::Ignored,
                kw,
                line,
                "its slave nodes hold no SPH particle",
            );
            continue;
        }
        if acting < sph_ids.len() {
            notes.at(
                NoteKind::Unsupported,
                kw,
                line,
                format!(
                    "its slave nodes hold {acting} of the {} SPH particles; sph's wall acts on all",
                    sph_ids.len()
                ),
            );
        }
        boundaries.push((BoundarySpec::RigidWall(plane), ki, line));
    }
    // body loads
    if let Some(&(_, _, lc0, _, _)) = body.first() {
        let mut g = vec![0.0; 3];
        for &(axis, sf, lcid, ki, line) in &body {
            if lcid != lc0 && index.curves.get(&lcid) != index.curves.get(&lc0) {
                notes.at(NoteKind::Unsupported, &deck.keywords[ki], line, format!("curve {lcid} differs from curve {lc0} of the other *LOAD_BODY: sph scales all axes with one curve ({lc0})"));
            }
            g[axis] += -sf;
        }
        control.gravity = g;
        control.gravity_curve = index.curves.get(&lc0).cloned().unwrap_or_default();
    }
    control.end_time = end_time.unwrap_or(control.end_time);
    if control.end_time <= 0.0 {
        let what = if have_termination {
            "ENDTIM is 0"
        } else {
            "there is no *CONTROL_TERMINATION"
        };
        return Err(PrepostError::Parse {
            path: path.to_path_buf(),
            line: 0,
            message: format!("{what}: the deck gives no end time (give ENDTIM, or --end-time)"),
        });
    }
    if parts.is_empty() && !notes.0.iter().any(|n| n.kind == NoteKind::Fatal) {
        notes.0.push(DeckNote {
            kind: NoteKind::Fatal,
            keyword: "ELEMENT_SPH".into(),
            file: path.to_path_buf(),
            line: 0,
            what: "the deck has no SPH part that sph can run".into(),
        });
    }
    let particle_counts = parts
        .iter()
        .map(|p| (p.id, counts.get(&p.id).copied().unwrap_or(0)))
        .collect();
    let case = Case {
        schema_version: SCHEMA_VERSION,
        title: deck.title(),
        control,
        parts,
        boundaries: boundaries.into_iter().map(|b| b.0).collect(),
        output,
    };
    Ok(DeckCase {
        case,
        notes: notes.0,
        particle_counts,
    })
}

type Notes3 = Vec<(NoteKind, usize, String)>;

fn read_material(kw: &Keyword, base: &str, cs: &[&Card], deck: &Deck) -> Result<Mat> {
    let card = |k: usize| -> Option<CardFields> { cs.get(k).map(|c| fields(kw, c, deck, 8)) };
    let Some(f) = card(0) else {
        return Err(missing(kw, "1"));
    };
    let mut notes: Notes3 = Vec::new();
    let line = |k: usize| cs.get(k).map_or(kw.line, |c| c.line);
    let mat = match base {
        "MAT_ELASTIC" | "MAT_001" => MaterialSpec::Elastic(ElasticSpec {
            ro: f.real(1, "RO", 0.0)?,
            e: f.real(2, "E", 0.0)?,
            pr: f.real(3, "PR", 0.0)?,
        }),
        "MAT_PLASTIC_KINEMATIC" | "MAT_003" => {
            let g = card(1);
            let get = |k: usize, name: &str, d: f64| -> Result<f64> {
                g.as_ref().map_or(Ok(d), |g| g.real(k, name, d))
            };
            let vp = get(4, "VP", 0.0)?;
            if vp != 0.0 {
                notes.push((NoteKind::Unsupported, line(1), format!("VP {vp}: the viscoplastic formulation is not supported yet (rate effects scale the yield stress)")));
            }
            let fs = g.as_ref().map_or(Ok(1e20), |g| g.real_nz(2, "FS", 1e20))?;
            MaterialSpec::PlasticKinematic(PlasticKinematicSpec {
                ro: f.real(1, "RO", 0.0)?,
                e: f.real(2, "E", 0.0)?,
                pr: f.real(3, "PR", 0.0)?,
                sigy: f.real(4, "SIGY", 0.0)?,
                etan: f.real(5, "ETAN", 0.0)?,
                beta: f.real(6, "BETA", 0.0)?,
                src: get(0, "SRC", 0.0)?,
                srp: get(1, "SRP", 0.0)?,
                fs,
            })
        }
        "MAT_NULL" | "MAT_009" => {
            for (k, field) in [(4, "TEROD"), (5, "CEROD")] {
                let v = f.real(k, field, 0.0)?;
                if v != 0.0 {
                    notes.push((
                        NoteKind::Unsupported,
                        line(0),
                        format!("{field} {v}: erosion is not supported yet"),
                    ));
                }
            }
            MaterialSpec::Null(NullSpec {
                ro: f.real(1, "RO", 0.0)?,
                pc: f.real(2, "PC", 0.0)?,
                mu: f.real(3, "MU", 0.0)?,
            })
        }
        "MAT_JOHNSON_COOK" | "MAT_015" => {
            let (Some(g), Some(h)) = (card(1), card(2)) else {
                return Err(missing(kw, "2 or 3 (A B N C M TM TR EPSO / CP PC SPALL …)"));
            };
            for (k, field) in [(6, "VP"), (7, "RATEOP")] {
                let v = f.real(k, field, 0.0)?;
                if v != 0.0 {
                    notes.push((
                        NoteKind::Unsupported,
                        line(0),
                        format!("{field} {v}: not supported yet"),
                    ));
                }
            }
            // card 4: D5 C2/P EROD EFMIN NUMINT (C2/P only serves RATEOP ≠ 0, NUMINT elements with
            // several integration points; a failed particle keeps carrying compression whatever EROD)
            let (d5, efmin) = match card(3) {
                Some(i) => (i.real(0, "D5", 0.0)?, i.real_nz(3, "EFMIN", 1e-6)?),
                None => (0.0, 1e-6),
            };
            MaterialSpec::JohnsonCook(JohnsonCookSpec {
                ro: f.real(1, "RO", 0.0)?,
                g: f.real(2, "G", 0.0)?,
                e: f.real(3, "E", 0.0)?,
                pr: f.real(4, "PR", 0.0)?,
                a: g.real(0, "A", 0.0)?,
                b: g.real(1, "B", 0.0)?,
                n: g.real(2, "N", 0.0)?,
                c: g.real(3, "C", 0.0)?,
                m: g.real(4, "M", 0.0)?,
                tm: g.real(5, "TM", 0.0)?,
                tr: g.real(6, "TR", 0.0)?,
                epso: g.real(7, "EPSO", 0.0)?,
                cp: h.real(0, "CP", 0.0)?,
                pc: h.real_nz(1, "PC", -1e20)?,
                spall: h.real(2, "SPALL", 0.0)?,
                d1: h.real(4, "D1", 0.0)?,
                d2: h.real(5, "D2", 0.0)?,
                d3: h.real(6, "D3", 0.0)?,
                d4: h.real(7, "D4", 0.0)?,
                d5,
                efmin,
            })
        }
        other => return Ok(Mat::Other(other.to_string())),
    };
    // the constants card 1 holds, checked here so that the error names the deck's line
    let (ro, modulus, pr) = match &mat {
        MaterialSpec::Elastic(m) => (m.ro, Some(("E", m.e)), Some(m.pr)),
        MaterialSpec::PlasticKinematic(m) => (m.ro, Some(("E", m.e)), Some(m.pr)),
        MaterialSpec::JohnsonCook(m) => (m.ro, Some(("G", m.g)), None),
        MaterialSpec::Null(m) => (m.ro, None, None),
    };
    let positive = |name: &str, v: f64| {
        if v > 0.0 {
            Ok(())
        } else {
            Err(f.error(format!("{name} = {v}: expected a positive value")))
        }
    };
    positive("RO", ro)?;
    if let Some((name, v)) = modulus {
        positive(name, v)?;
    }
    if let Some(pr) = pr {
        if !(-1.0..0.5).contains(&pr) {
            return Err(f.error(format!("PR = {pr}: expected -1 <= PR < 0.5")));
        }
    }
    Ok(Mat::Ok(mat, notes))
}

fn read_eos(kw: &Keyword, base: &str, cs: &[&Card], deck: &Deck) -> Result<EosDef> {
    let f = fields(kw, cs[0], deck, 8);
    let g = cs.get(1).map(|c| fields(kw, c, deck, 8));
    let v0 = |k: usize| -> Result<f64> { g.as_ref().map_or(Ok(1.0), |g| g.real_nz(k, "V0", 1.0)) };
    let mut notes: Notes3 = Vec::new();
    let eos = match base {
        "EOS_LINEAR_POLYNOMIAL" | "EOS_001" => EosSpec::LinearPolynomial(LinearPolynomialSpec {
            c0: f.real(1, "C0", 0.0)?,
            c1: f.real(2, "C1", 0.0)?,
            c2: f.real(3, "C2", 0.0)?,
            c3: f.real(4, "C3", 0.0)?,
            c4: f.real(5, "C4", 0.0)?,
            c5: f.real(6, "C5", 0.0)?,
            c6: f.real(7, "C6", 0.0)?,
            e0: g.as_ref().map_or(Ok(0.0), |g| g.real(0, "E0", 0.0))?,
            v0: v0(1)?,
        }),
        "EOS_GRUNEISEN" | "EOS_004" => EosSpec::Gruneisen(GruneisenSpec {
            c: f.real(1, "C", 0.0)?,
            s1: f.real(2, "S1", 0.0)?,
            s2: f.real(3, "S2", 0.0)?,
            s3: f.real(4, "S3", 0.0)?,
            gamma0: f.real(5, "GAMAO", 0.0)?,
            a: f.real(6, "A", 0.0)?,
            e0: f.real(7, "E0", 0.0)?,
            v0: v0(0)?,
        }),
        "EOS_MURNAGHAN" => {
            let v0 = f.real_nz(3, "V0", 1.0)?;
            if v0 != 1.0 {
                notes.push((
                    NoteKind::Unsupported,
                    cs[0].line,
                    format!("V0 {v0}: sph's Murnaghan EOS starts at the reference density"),
                ));
            }
            EosSpec::Murnaghan(MurnaghanSpec {
                gamma: f.real(1, "GAMMA", 0.0)?,
                k0: Some(f.real(2, "K0", 0.0)?),
                c0: None,
            })
        }
        other => return Ok(EosDef::Other(other.to_string())),
    };
    Ok(EosDef::Ok(eos, notes))
}
