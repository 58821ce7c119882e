//! The part keywords: `*PART` (and `*PART_…` with options), `*SECTION_…`, and the assembly of the SPH parts
//! from the deck's particles and the definitions they use.
//!
//! `*PART` with a `*SECTION_SPH` (CSLH 0 → 1.2, HMIN 0 → 0.2, HMAX 0 → 2.0, SPHINI, DEATH 0 → 1e20, START;
//! SPHKERN ≠ 0 and `_ELLIPSE` fatal; `_USER` unsupported: sph's built-in h law is used) is one part. Its
//! particles stay in the deck: the part reads them with a `particles` geometry (`file` = the deck,
//! `file_part` = the part id), so initial velocities and `*NODE` constraints come with them exactly. A
//! section's START/DEATH other than the defaults fold into the global ones when all SPH parts agree; so do
//! the parts' `*HOURGLASS` Q1/Q2. Elements other than `*ELEMENT_SPH`, and the parts, sections and materials
//! only they use, are ignored.

use std::collections::{BTreeMap, HashMap};
use std::path::PathBuf;

use sph_core::defaults;

use super::super::cards::{data_cards, Keyword};
use super::super::particles::read_sph_particles;
use super::builder::{Builder, Defined, EosDef, Kw, Mat, PartCard, Section, SphSection};
use super::notes::NoteKind;
use crate::case::schema::*;
use crate::error::{PrepostError, Result};

/// `*PART`: heading, then PID SECID MID EOSID HGID, for each part of the keyword.
pub(super) fn part(b: &mut Builder, at: &Kw) -> Result<()> {
    let cs = data_cards(&at.kw.cards, true);
    let mut k = 0;
    while k < cs.len() {
        if cs[k..].iter().all(|c| c.text.trim().is_empty()) {
            break;
        }
        let Some(c) = cs.get(k + 1) else {
            return Err(PrepostError::Parse {
                path: cs[k].file.clone(),
                line: cs[k].line,
                message: "*PART: the card PID SECID MID … after the heading is missing".into(),
            });
        };
        let f = at.fields(c, 8);
        b.part_cards.push(PartCard {
            pid: f.id(0, "PID")?,
            heading: cs[k].text.trim().to_string(),
            secid: f.int(1, "SECID", 0)?,
            mid: f.int(2, "MID", 0)?,
            eosid: f.int(3, "EOSID", 0)?,
            hgid: f.int(4, "HGID", 0)?,
            kw: at.index,
            line: c.line,
        });
        k += 2;
    }
    Ok(())
}

/// `*PART_…` (inertia, contact, …): recorded; an SPH part with options is unsupported (see
/// [`assemble_parts`]), a non-SPH one ignored.
pub(super) fn part_with_options(b: &mut Builder, at: &Kw) -> Result<()> {
    let cs = data_cards(&at.kw.cards, true);
    if let Some(c) = cs.get(1) {
        let f = at.fields(c, 8);
        if let Ok(pid) = f.id(0, "PID") {
            b.part_cards.push(PartCard {
                pid,
                heading: cs[0].text.trim().to_string(),
                secid: f.int(1, "SECID", 0)?,
                mid: f.int(2, "MID", 0)?,
                eosid: f.int(3, "EOSID", 0)?,
                hgid: f.int(4, "HGID", 0)?,
                kw: at.index,
                line: c.line,
            });
        }
    }
    Ok(())
}

/// `*SECTION_…`: an SPH section under its SECID; another kind's id is recorded so that the parts using it
/// are known to be non-SPH.
pub(super) fn section(b: &mut Builder, at: &Kw) -> Result<()> {
    let (kw, base) = (at.kw, at.base);
    let sph = base.starts_with("SECTION_SPH");
    let title = kw.name.ends_with("_TITLE");
    if !sph {
        if let Some(c) = data_cards(at.cards, false).first() {
            if let Ok(Some(id)) = at.fields(c, 8).int_opt(0, "SECID") {
                let value = Section::Other(base.to_string());
                let def = Defined {
                    value,
                    kw: at.index,
                    line: c.line,
                };
                b.sections.insert(id, def);
            }
        }
        return Ok(());
    }
    let all = data_cards(&kw.cards, true);
    let per = if base == "SECTION_SPH_ELLIPSE" { 2 } else { 1 } + usize::from(title);
    for group in all.chunks(per) {
        if group.iter().all(|c| c.text.trim().is_empty()) {
            continue;
        }
        let c = group[usize::from(title).min(group.len() - 1)];
        let f = at.fields(c, 8);
        let id = f.id(0, "SECID")?;
        let notes = &mut b.notes;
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
            cslh: f.real_nz(1, "CSLH", defaults::CSLH)?,
            hmin: f.real_nz(2, "HMIN", defaults::HMIN)?,
            hmax: f.real_nz(3, "HMAX", defaults::HMAX)?,
            sphini: f.real(4, "SPHINI", defaults::SPHINI)?,
            ..SectionSpec::default()
        };
        let value = Section::Sph(SphSection {
            spec,
            death: f.real_nz(5, "DEATH", defaults::SECTION_DEATH)?,
            start: f.real(6, "START", defaults::START)?,
        });
        let def = Defined {
            value,
            kw: at.index,
            line: c.line,
        };
        if b.sections.insert(id, def).is_some() {
            return Err(f.error(format!("section {id} is defined twice")));
        }
    }
    Ok(())
}

/// The SPH parts of the deck, with their particle counts and the node ids of their particles.
pub(super) struct Assembled {
    pub(super) parts: Vec<PartSpec>,
    pub(super) counts: BTreeMap<u32, usize>,
    pub(super) sph_ids: Vec<i64>,
}

/// One SPH part the case keeps: its spec, its viscosity coefficients and its start and death times.
struct Kept {
    spec: PartSpec,
    q: (f64, f64),
    start_death: (f64, f64),
}

/// Assembles the SPH parts: every `*PART` with `*ELEMENT_SPH` particles and a section, material and EOS
/// sph has; notes the parts left out, the definitions no SPH part uses, and the viscosities and start and
/// death times that the parts would set apart.
pub(super) fn assemble_parts(b: &mut Builder) -> Result<Assembled> {
    let particles = read_sph_particles(b.deck)?;
    let mut counts: BTreeMap<u32, usize> = BTreeMap::new();
    let mut first_card: HashMap<u32, (PathBuf, usize)> = HashMap::new();
    for (k, &p) in particles.parts.iter().enumerate() {
        *counts.entry(p).or_default() += 1;
        first_card
            .entry(p)
            .or_insert_with(|| particles.origin[k].clone());
    }
    let part_cards = std::mem::take(&mut b.part_cards);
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
    for (pid, m) in &b.mesh_boxes {
        if !by_pid.contains_key(pid) {
            return Err(PrepostError::Parse {
                path: b.keyword(m.kw).file.clone(),
                line: m.line,
                message: format!("*DEFINE_SPH_MESH_BOX: part {pid} is not defined by a *PART"),
            });
        }
    }
    // a mesh box's particles are numbered after the deck's own
    let mut next_box_id = particles.ids.iter().max().map_or(1, |&id| id + 1);
    let mut parts = Vec::new();
    let mut kept_pids: Vec<i64> = Vec::new();
    let mut qs: Vec<(f64, f64, i64)> = Vec::new();
    let mut start_death: Vec<(f64, f64)> = Vec::new();
    for pc in &part_cards {
        let n = counts.get(&(pc.pid as u32)).copied().unwrap_or(0);
        let n = n + b.mesh_boxes.get(&pc.pid).map_or(0, |m| m.value.count());
        if let Some(mut kept) = kept_part(b, pc, n)? {
            if let GeometrySpec::Box(_) = kept.spec.geometry {
                kept.spec.first_id = Some(next_box_id);
                next_box_id += n as u64;
            }
            qs.push((kept.q.0, kept.q.1, pc.pid));
            start_death.push(kept.start_death);
            kept_pids.push(pc.pid);
            parts.push(kept.spec);
        }
    }
    note_unused(b, &part_cards, &kept_pids);
    fold_viscosity(b, &qs);
    fold_start_death(b, &start_death);
    let sph_ids: Vec<i64> = particles
        .ids
        .iter()
        .zip(&particles.parts)
        .filter(|(_, p)| kept_pids.contains(&(**p as i64)))
        .map(|(id, _)| *id as i64)
        .collect();
    Ok(Assembled {
        parts,
        counts,
        sph_ids,
    })
}

/// The error of part card `pc`.
fn part_error(b: &Builder, pc: &PartCard, message: String) -> PrepostError {
    let kw = b.keyword(pc.kw);
    PrepostError::Parse {
        path: kw.file.clone(),
        line: pc.line,
        message: format!("*{}: {message}", kw.name),
    }
}

/// Part card `pc` with its `n` particles as a part of the case, or `None` (noted) when it is left out.
fn kept_part(b: &mut Builder, pc: &PartCard, n: usize) -> Result<Option<Kept>> {
    let kw = b.keyword(pc.kw);
    let Some(section) = sph_section(b, pc, n)? else {
        return Ok(None);
    };
    if n == 0 {
        let what = format!("SPH part {} has no *ELEMENT_SPH particles", pc.pid);
        b.notes.at(NoteKind::Ignored, kw, pc.line, what);
        return Ok(None);
    }
    if kw.name != "PART" {
        b.notes.at(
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
        .map_err(|_| part_error(b, pc, format!("part id {} is out of range", pc.pid)))?;
    let Some(material) = material(b, pc, n)? else {
        return Ok(None);
    };
    let needs_eos = matches!(
        material,
        MaterialSpec::Null(_) | MaterialSpec::JohnsonCook(_)
    );
    let eos = if pc.eosid != 0 {
        match equation_of_state(b, pc, n, needs_eos)? {
            Some(eos) => eos,
            None => return Ok(None),
        }
    } else {
        None
    };
    if needs_eos && eos.is_none() {
        let what = format!(
            "part {}: its material needs an equation of state (EOSID is 0)",
            pc.pid
        );
        return Err(part_error(b, pc, what));
    }
    let q = viscosity(b, pc)?;
    let file = b
        .path
        .file_name()
        .map(|f| f.to_string_lossy().into_owned())
        .unwrap_or_default();
    let geometry = match b.mesh_boxes.get(&pc.pid) {
        Some(m) if n > m.value.count() => {
            let what = format!(
                "part {}: both *ELEMENT_SPH particles and a *DEFINE_SPH_MESH_BOX (one or the other)",
                pc.pid
            );
            return Err(part_error(b, pc, what));
        }
        Some(m) => GeometrySpec::Box(m.value.spec(b.control.dimension())),
        None => GeometrySpec::Particles(ParticleFileSpec {
            file,
            file_part: Some(pid),
        }),
    };
    let spec = PartSpec {
        id: pid,
        name: pc.heading.clone(),
        geometry,
        section: section.spec,
        material,
        eos,
        initial_velocity: Vec::new(),
        initial_velocity_curve: None,
        fixed: String::new(),
        initial_internal_energy: None,
        initial_pressure: None,
        first_id: None,
    };
    Ok(Some(Kept {
        spec,
        q,
        start_death: (section.start, section.death),
    }))
}

/// The SPH section of part card `pc` (with `n` particles), or `None` (noted) for a part that is not SPH.
fn sph_section(b: &mut Builder, pc: &PartCard, n: usize) -> Result<Option<SphSection>> {
    let kw = b.keyword(pc.kw);
    let what = match b.sections.get(&pc.secid).map(|d| &d.value) {
        Some(Section::Sph(s)) => return Ok(Some(s.clone())),
        Some(Section::Other(what)) => {
            if n > 0 {
                let message = format!(
                    "part {} has SPH particles but section {} is a *{what}",
                    pc.pid, pc.secid
                );
                return Err(part_error(b, pc, message));
            }
            format!("part {} ({what}) is not an SPH part", pc.pid)
        }
        None => {
            if n > 0 {
                let message = format!("part {}: section {} is not defined", pc.pid, pc.secid);
                return Err(part_error(b, pc, message));
            }
            format!("part {} has no section sph knows", pc.pid)
        }
    };
    b.notes.at(NoteKind::Ignored, kw, pc.line, what);
    Ok(None)
}

/// The material of part card `pc` (with `n` particles), its notes given; `None` (noted) for one sph does
/// not have.
fn material(b: &mut Builder, pc: &PartCard, n: usize) -> Result<Option<MaterialSpec>> {
    let Some(def) = b.materials.get(&pc.mid) else {
        let what = format!("part {}: material {} is not defined", pc.pid, pc.mid);
        return Err(part_error(b, pc, what));
    };
    let (kw, line) = (b.keyword(def.kw), def.line);
    match def.value.clone() {
        Mat::Ok(m, notes) => {
            for (kind, at, what) in notes {
                b.notes.at(kind, kw, at.max(line), what);
            }
            Ok(Some(m))
        }
        Mat::Other(what) => {
            left_out(b, (kw, line), &what, pc, n);
            Ok(None)
        }
    }
}

/// The equation of state EOSID ≠ 0 of part card `pc` (with `n` particles), its notes given: `Some(None)`
/// when the material takes no EOS (noted), `None` (noted) for one sph does not have.
fn equation_of_state(
    b: &mut Builder,
    pc: &PartCard,
    n: usize,
    needs_eos: bool,
) -> Result<Option<Option<EosSpec>>> {
    let Some(def) = b.eoses.get(&pc.eosid) else {
        let what = format!(
            "part {}: equation of state {} is not defined",
            pc.pid, pc.eosid
        );
        return Err(part_error(b, pc, what));
    };
    let (kw, line) = (b.keyword(def.kw), def.line);
    match def.value.clone() {
        EosDef::Ok(e, notes) => {
            for (kind, at, what) in notes {
                b.notes.at(kind, kw, at, what);
            }
            if needs_eos {
                Ok(Some(Some(e)))
            } else {
                let part_kw = b.keyword(pc.kw);
                b.notes.at(
                    NoteKind::Ignored,
                    part_kw,
                    pc.line,
                    format!(
                        "EOSID {}: this material takes its pressure from its elastic response",
                        pc.eosid
                    ),
                );
                Ok(Some(None))
            }
        }
        EosDef::Other(what) => {
            left_out(b, (kw, line), &what, pc, n);
            Ok(None)
        }
    }
}

/// Notes that SPH part `pc` (with `n` particles) is left out for the definition `*WHAT` (keyword `kw`
/// at `line`) that sph does not have.
fn left_out(b: &mut Builder, (kw, line): (&Keyword, usize), what: &str, pc: &PartCard, n: usize) {
    let what = format!(
        "*{what} is not supported yet: SPH part {} ({n} particles) is left out",
        pc.pid
    );
    b.notes.at(NoteKind::Unsupported, kw, line, what);
}

/// Q1, Q2 of part card `pc`: the global ones, replaced by its `*HOURGLASS`'s where it gives them.
fn viscosity(b: &Builder, pc: &PartCard) -> Result<(f64, f64)> {
    let (mut q1, mut q2) = (b.control.viscosity.q1, b.control.viscosity.q2);
    if pc.hgid != 0 {
        let q = b.hourglass.get(&pc.hgid).copied().ok_or_else(|| {
            let what = format!("part {}: *HOURGLASS {} is not defined", pc.pid, pc.hgid);
            part_error(b, pc, what)
        })?;
        q1 = q.q1.unwrap_or(q1);
        q2 = q.q2.unwrap_or(q2);
    }
    Ok((q1, q2))
}

/// Notes the sections, materials and equations of state that no kept SPH part uses, in deck order.
fn note_unused(b: &mut Builder, part_cards: &[PartCard], kept_pids: &[i64]) {
    let used = |pick: fn(&PartCard) -> i64| -> Vec<i64> {
        part_cards
            .iter()
            .filter(|p| kept_pids.contains(&p.pid))
            .map(pick)
            .collect()
    };
    let (used_sec, used_mat, used_eos) = (used(|p| p.secid), used(|p| p.mid), used(|p| p.eosid));
    let mut unused: Vec<(usize, usize, String)> = Vec::new();
    unused_of(&b.sections, &used_sec, "section", &mut unused);
    unused_of(&b.materials, &used_mat, "material", &mut unused);
    unused_of(&b.eoses, &used_eos, "equation of state", &mut unused);
    unused.sort();
    for (k, line, what) in unused {
        b.notes.at(NoteKind::Ignored, b.keyword(k), line, what);
    }
}

/// The definitions of `defs` whose ids are not in `used`, as (keyword, line, "WHAT ID is used by no SPH
/// part").
fn unused_of<T>(
    defs: &HashMap<i64, Defined<T>>,
    used: &[i64],
    what: &str,
    out: &mut Vec<(usize, usize, String)>,
) {
    for (id, def) in defs {
        if !used.contains(id) {
            out.push((
                def.kw,
                def.line,
                format!("{what} {id} is used by no SPH part"),
            ));
        }
    }
}

/// One viscosity for every part (sph has one pair of coefficients): the first part's, noted when another
/// part's differs.
fn fold_viscosity(b: &mut Builder, qs: &[(f64, f64, i64)]) {
    let Some(&(q1, q2, _)) = qs.first() else {
        return;
    };
    if let Some(&(a, q, pid)) = qs.iter().find(|q| q.0 != q1 || q.1 != q2) {
        b.notes.deck(NoteKind::Unsupported, "HOURGLASS", b.path.to_path_buf(), format!("SPH parts have different viscosity coefficients (part {pid}: Q1 {a}, Q2 {q}); sph uses one pair for all: Q1 {q1}, Q2 {q2}"));
    }
    b.control.viscosity.q1 = q1;
    b.control.viscosity.q2 = q2;
}

/// The sections' start and death times folded into the global ones when all SPH parts agree (noted
/// otherwise).
fn fold_start_death(b: &mut Builder, start_death: &[(f64, f64)]) {
    let Some(&(s0, d0)) = start_death.first() else {
        return;
    };
    if start_death.iter().all(|&(s, d)| s == s0 && d == d0) {
        b.control.start = b.control.start.max(s0);
        b.control.death_time = b.control.death_time.min(d0);
    } else {
        b.notes.deck(NoteKind::Unsupported, "SECTION_SPH", b.path.to_path_buf(), "SPH sections with different START/DEATH times: sph uses the *CONTROL_SPH ones for all parts".into());
    }
}
