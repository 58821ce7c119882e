//! The load keywords: `*LOAD_BODY_X/Y/Z` and `*LOAD_BODY_RX/RY/RZ`.

use sph_core::defaults;

use super::super::cards::positional;
use super::builder::{BodyLoad, Builder, Kw};
use super::notes::NoteKind;
use crate::case::schema::RotationSpec;
use crate::error::Result;

/// `*LOAD_BODY_X/Y/Z` (LCID SF LCIDDR XC YC ZC CID; SF 0 → 1) → `gravity` = −SF along that axis (LS-DYNA
/// applies body loads opposite to the given acceleration) and `gravity_curve` = the curve LCID; all the axes
/// must use one curve ([`apply_body_loads`]).
pub(super) fn load_body(b: &mut Builder, at: &Kw) -> Result<()> {
    let kw = at.kw;
    let axis = match kw.name.as_str() {
        "LOAD_BODY_X" => 0,
        "LOAD_BODY_Y" => 1,
        _ => 2,
    };
    if let Some(c1) = positional(&kw.cards).first() {
        let f = at.fields(c1, 7);
        let lcid = f.id(0, "LCID")?;
        b.index.curve(lcid, &f)?;
        let sf = f.real_nz(1, "SF", defaults::LOAD_BODY_SF)?;
        note_unread_fields(b, at, c1, &f)?;
        b.body_loads.push(BodyLoad {
            axis,
            sf,
            lcid,
            kw: at.index,
            line: c1.line,
        });
    }
    Ok(())
}

/// The body loads as the case's gravity and its curve (the first load's).
pub(super) fn apply_body_loads(b: &mut Builder) {
    let Some(first) = b.body_loads.first().copied() else {
        return;
    };
    let lc0 = first.lcid;
    let mut g = vec![0.0; 3];
    for load in &b.body_loads {
        let lcid = load.lcid;
        if lcid != lc0 && b.index.curves.get(&lcid) != b.index.curves.get(&lc0) {
            b.notes.at(NoteKind::Unsupported, b.keyword(load.kw), load.line, format!("curve {lcid} differs from curve {lc0} of the other *LOAD_BODY: sph scales all axes with one curve ({lc0})"));
        }
        g[load.axis] += -load.sf;
    }
    b.control.gravity = g;
    b.control.gravity_curve = b.index.curves.get(&lc0).cloned().unwrap_or_default();
}

/// `*LOAD_BODY_RX/RY/RZ` (LCID SF LCIDDR XC YC ZC CID; SF 0 → 1) → `rotation`: the centrifugal load of an
/// angular velocity SF × curve LCID (radians per unit time) about the line through (XC, YC, ZC) along x,
/// y or z. One per deck.
pub(super) fn load_body_rotation(b: &mut Builder, at: &Kw) -> Result<()> {
    let kw = at.kw;
    let axis = match kw.name.as_str() {
        "LOAD_BODY_RX" => "x",
        "LOAD_BODY_RY" => "y",
        _ => "z",
    };
    let cards = positional(&kw.cards);
    let Some(c1) = cards.first() else {
        return Ok(());
    };
    let f = at.fields(c1, 7);
    let lcid = f.id(0, "LCID")?;
    let curve = b.index.curve(lcid, &f)?.clone();
    let omega = f.real_nz(1, "SF", defaults::LOAD_BODY_SF)?;
    note_unread_fields(b, at, c1, &f)?;
    if b.control.rotation.is_some() {
        b.notes.card(
            NoteKind::Unsupported,
            kw,
            c1,
            "a second *LOAD_BODY_RX/RY/RZ: sph takes one body rotation",
        );
        return Ok(());
    }
    let centre = vec![
        f.real(3, "XC", 0.0)?,
        f.real(4, "YC", 0.0)?,
        f.real(5, "ZC", 0.0)?,
    ];
    b.control.rotation = Some(RotationSpec {
        axis: axis.into(),
        centre,
        omega,
        curve,
    });
    Ok(())
}

/// The fields of a `*LOAD_BODY_…` card sph does not use, noted: LCIDDR (dynamic relaxation) and a CID.
fn note_unread_fields(
    b: &mut Builder,
    at: &Kw,
    c1: &super::super::Card,
    f: &super::super::fields::CardFields,
) -> Result<()> {
    if f.int(2, "LCIDDR", 0)? != 0 {
        b.notes
            .card(NoteKind::Ignored, at.kw, c1, "LCIDDR: dynamic relaxation");
    }
    if f.int(6, "CID", 0)? != 0 {
        b.notes.card(
            NoteKind::Unsupported,
            at.kw,
            c1,
            "CID: a body load in a local coordinate system",
        );
    }
    Ok(())
}
