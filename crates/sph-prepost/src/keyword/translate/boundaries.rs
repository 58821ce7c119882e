//! The boundary keywords: `*BOUNDARY_SPH_SYMMETRY_PLANE` and `*RIGIDWALL_PLANAR[_ID]`.

use sph_core::defaults;

use super::super::cards::{data_cards, positional};
use super::super::sets::IdSet;
use super::builder::{Builder, Kw, Wall};
use super::notes::NoteKind;
use crate::case::schema::*;
use crate::error::Result;

/// `*BOUNDARY_SPH_SYMMETRY_PLANE` (VTX VTY VTZ VHX VHY VHZ, one plane per card) → `symmetry_plane`.
pub(super) fn symmetry_plane(b: &mut Builder, at: &Kw) -> Result<()> {
    for c in data_cards(&at.kw.cards, false) {
        let f = at.fields(c, 6);
        let v: Vec<f64> = (0..6)
            .map(|k| f.real(k, ["VTX", "VTY", "VTZ", "VHX", "VHY", "VHZ"][k], 0.0))
            .collect::<Result<_>>()?;
        b.boundaries
            .push(BoundarySpec::SymmetryPlane(SymmetryPlaneSpec {
                tail: v[..3].to_vec(),
                head: v[3..].to_vec(),
                no_slip: false,
                velocity: None,
            }));
    }
    Ok(())
}

/// `*RIGIDWALL_PLANAR[_ID]` (NSID NSIDEX BOXID OFFSET BIRTH DEATH RWKSF / XT YT ZT XH YH ZH FRIC) →
/// `rigid_wall` when its slave nodes are every SPH particle (NSID 0 or a set holding them all); one holding
/// none is ignored, one holding some, a box, a birth/death time or friction are unsupported. The sets are
/// resolved once the SPH parts are known ([`resolve_walls`]).
pub(super) fn rigid_wall(b: &mut Builder, at: &Kw) -> Result<()> {
    let kw = at.kw;
    let mut cs = positional(&kw.cards);
    if kw.name == "RIGIDWALL_PLANAR_ID" && !cs.is_empty() {
        cs.remove(0);
    }
    let (Some(c1), Some(c2)) = (cs.first(), cs.get(1)) else {
        return Err(at.missing("2 (XT YT ZT XH YH ZH FRIC)"));
    };
    let notes = &mut b.notes;
    let f = at.fields(c1, 7);
    let nsid = f.int(0, "NSID", 0)?;
    let nsidex = f.int(1, "NSIDEX", 0)?;
    let boxid = f.int(2, "BOXID", 0)?;
    if boxid != 0 {
        notes.card(
            NoteKind::Unsupported,
            kw,
            c1,
            format!(
                "BOXID {boxid}: the wall acts on every SPH particle, not only those in the box"
            ),
        );
    }
    let offset = f.real(3, "OFFSET", 0.0)?;
    if offset != 0.0 {
        notes.card(NoteKind::Ignored, kw, c1, format!("OFFSET {offset}"));
    }
    let birth = f.real(4, "BIRTH", 0.0)?;
    let death = f.real_nz(5, "DEATH", defaults::RIGIDWALL_DEATH)?;
    if birth != 0.0 || death < defaults::RIGIDWALL_DEATH {
        notes.card(
            NoteKind::Unsupported,
            kw,
            c1,
            "BIRTH/DEATH: the wall acts for the whole run",
        );
    }
    let g = at.fields(c2, 8);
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
        b.index.node_set(nsid, &f)?;
    }
    if nsidex != 0 {
        b.index.node_set(nsidex, &f)?;
    }
    b.walls.push(Wall {
        plane: SymmetryPlaneSpec {
            tail: v[..3].to_vec(),
            head: v[3..].to_vec(),
            no_slip: false,
            velocity: None,
        },
        nsid: (nsid != 0).then_some(nsid),
        nsidex: (nsidex != 0).then_some(nsidex),
        kw: at.index,
        line: c1.line,
    });
    Ok(())
}

/// The rigid walls whose slave nodes are the SPH particles (`sph_ids`, the node ids of the kept parts'
/// particles) become boundaries; the others are noted.
pub(super) fn resolve_walls(b: &mut Builder, sph_ids: &[i64]) {
    let count_in = |s: &IdSet| sph_ids.iter().filter(|&&id| s.contains(id)).count();
    for Wall {
        plane,
        nsid,
        nsidex,
        kw: ki,
        line,
    } in std::mem::take(&mut b.walls)
    {
        let kw = b.keyword(ki);
        let inside = nsid
            .and_then(|s| b.index.node_sets.get(&s))
            .map_or(sph_ids.len(), count_in);
        let exempt = nsidex
            .and_then(|s| b.index.node_sets.get(&s))
            .map_or(0, count_in);
        let acting = inside.saturating_sub(exempt);
        if acting == 0 {
            b.notes.at(
                NoteKind::Ignored,
                kw,
                line,
                "its slave nodes hold no SPH particle",
            );
            continue;
        }
        if acting < sph_ids.len() {
            b.notes.at(
                NoteKind::Unsupported,
                kw,
                line,
                format!(
                    "its slave nodes hold {acting} of the {} SPH particles; sph's wall acts on all",
                    sph_ids.len()
                ),
            );
        }
        b.boundaries.push(BoundarySpec::RigidWall(plane));
    }
}
