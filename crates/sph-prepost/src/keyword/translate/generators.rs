//! LS-DYNA's own particle generators in decks: `*DEFINE_SPH_MESH_BOX`.

use super::super::cards::positional;
use super::builder::{Builder, Defined, Kw};
use super::notes::NoteKind;
use crate::error::Result;

/// The particles a `*DEFINE_SPH_MESH_BOX` card makes for its part: NX × NY × NZ cells of the box from
/// (XMIN, YMIN, ZMIN) with edges (XLEN, YLEN, ZLEN), one particle at each cell's centre with the mass of
/// the cell's volume of the part's material.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct MeshBox {
    pub(super) min: [f64; 3],
    pub(super) len: [f64; 3],
    pub(super) counts: [usize; 3],
}

/// `*DEFINE_SPH_MESH_BOX` (XMIN YMIN ZMIN XLEN YLEN ZLEN / IPID NX NY NZ IDSEG SFSP): the lattice of part
/// IPID as a `box` geometry with `counts`. IDSEG (a segment set whose side's particles are removed) and
/// SFSP are not supported yet; a second box for one part is an error.
pub(super) fn mesh_box(b: &mut Builder, at: &Kw) -> Result<()> {
    let kw = at.kw;
    let cs = positional(&kw.cards);
    let (Some(c1), Some(c2)) = (cs.first(), cs.get(1)) else {
        return Err(at.missing("2 (IPID NX NY NZ IDSEG SFSP)"));
    };
    let f = at.fields(c1, 6);
    let names = ["XMIN", "YMIN", "ZMIN", "XLEN", "YLEN", "ZLEN"];
    let v: Vec<f64> = (0..6)
        .map(|k| f.real(k, names[k], 0.0))
        .collect::<Result<_>>()?;
    let g = at.fields(c2, 6);
    let ipid = g.id(0, "IPID")?;
    let mut counts = [0usize; 3];
    for (k, name) in ["NX", "NY", "NZ"].iter().enumerate() {
        let n = g.int(k + 1, name, 0)?;
        if n < 1 {
            return Err(g.error(format!("{name} {n}: expected at least 1 particle")));
        }
        counts[k] = n as usize;
    }
    let len = [v[3], v[4], v[5]];
    if let Some(k) = (0..3).find(|&k| !(len[k].is_finite() && len[k] > 0.0)) {
        return Err(f.error(format!(
            "{} {}: expected a positive length",
            names[3 + k],
            len[k]
        )));
    }
    let idseg = g.int(4, "IDSEG", 0)?;
    let sfsp = g.real(5, "SFSP", 0.0)?;
    if idseg != 0 || sfsp != 0.0 {
        b.notes.card(
            NoteKind::Unsupported,
            kw,
            c2,
            format!(
                "IDSEG {idseg}, SFSP {sfsp}: removing the box's particles by a segment set is not \
                 supported yet (the whole box is filled)"
            ),
        );
    }
    let made = MeshBox {
        min: [v[0], v[1], v[2]],
        len,
        counts,
    };
    if b.mesh_boxes.contains_key(&ipid) {
        return Err(g.error(format!(
            "part {ipid} has a second *DEFINE_SPH_MESH_BOX (one box per part)"
        )));
    }
    b.mesh_boxes.insert(
        ipid,
        Defined {
            value: made,
            kw: at.index,
            line: c2.line,
        },
    );
    Ok(())
}

impl MeshBox {
    /// The box's particle count.
    pub(super) fn count(&self) -> usize {
        self.counts.iter().product()
    }

    /// The case's `box` geometry of the `dim` first axes.
    pub(super) fn spec(&self, dim: usize) -> crate::case::schema::BoxSpec {
        crate::case::schema::BoxSpec {
            min: self.min[..dim].to_vec(),
            max: (0..dim).map(|a| self.min[a] + self.len[a]).collect(),
            spacing: None,
            counts: Some(self.counts[..dim].to_vec()),
            fill: None,
        }
    }
}
