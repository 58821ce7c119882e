//! The control and output keywords: `*CONTROL_SPH`, `*CONTROL_TERMINATION`, `*CONTROL_TIMESTEP`,
//! `*CONTROL_BULK_VISCOSITY`, `*HOURGLASS`, `*DATABASE_BINARY_D3PLOT`, `*DATABASE_GLSTAT`. "0 → d" means a
//! 0 or blank field takes LS-DYNA's default d (`sph_core::defaults`).

use sph_core::defaults;

use super::super::cards::{data_cards, positional};
use super::builder::{Builder, HourglassQ, Kw};
use super::notes::NoteKind;
use crate::case::schema::ActiveBoxSpec;
use crate::error::Result;

/// `*CONTROL_SPH` NCBS (0 → 1) → `ncbs`; BOXID → `box` (its `*DEFINE_BOX`); DT (0 → 1e20) → `death_time`; IDIM
/// (0 → 3; −2 axisymmetric, masses per radian) → `idim`; NMNEIGH (0 → 150) → `nnei`; FORM → `iform` (other than 0, 1, 2, 3, 5, 6
/// fatal); START → `start`; MAXV (0 → 1e15; < 0 unsupported) → `maxvel`; CONT → `cont`; DERIV, IEROD,
/// IAVIS, ISTAB, QL, ISHIFT ≠ 0 unsupported; INI, ISHOW, ICONT, ISYMP, ITHK, SPHSORT ignored.
pub(super) fn control_sph(b: &mut Builder, at: &Kw) -> Result<()> {
    let kw = at.kw;
    let cs = positional(&kw.cards);
    let Some(c1) = cs.first() else {
        return Ok(());
    };
    let (control, notes, index) = (&mut b.control, &mut b.notes, &b.index);
    let f = at.fields(c1, 8);
    control.ncbs = f.int(0, "NCBS", 0)?.max(0) as u32;
    if control.ncbs == 0 {
        control.ncbs = defaults::NCBS;
    }
    let boxid = f.int(1, "BOXID", 0)?;
    // (XMN XMX YMN YMX ZMN ZMX, cut to IDIM below)
    let active_box = if boxid != 0 {
        Some(index.get_box(boxid, &f)?)
    } else {
        None
    };
    control.death_time = f.real_nz(2, "DT", defaults::DEATH_TIME)?;
    control.idim = match f.int(3, "IDIM", 0)? {
        0 => defaults::IDIM,
        3 => 3,
        2 => 2,
        1 => 1,
        // axisymmetric: x the radius, y the axis, *ELEMENT_SPH MASS per radian
        -2 => -2,
        v => return Err(f.error(format!("IDIM {v}: expected 3, 2, -2 or 1"))),
    };
    control.active_box = active_box.map(|bx| {
        let dim = control.dimension();
        ActiveBoxSpec {
            min: (0..dim).map(|a| bx[2 * a]).collect(),
            max: (0..dim).map(|a| bx[2 * a + 1]).collect(),
        }
    });
    let nnei = f.int(4, "NMNEIGH", 0)?;
    control.nnei = if nnei > 0 {
        nnei as usize
    } else {
        defaults::NNEI
    };
    let form = f.int(5, "FORM", 0)?;
    control.iform = form as i32;
    if sph_core::Iform::try_from(form as i32).is_err() {
        notes.card(NoteKind::Fatal, kw, c1, format!("FORM {form}: this particle approximation is not supported yet (sph has 0, 1, 2, 3, 5, 6)"));
        control.iform = defaults::IFORM;
    }
    control.start = f.real(6, "START", defaults::START)?;
    let maxv = f.real(7, "MAXV", 0.0)?;
    control.maxvel = if maxv > 0.0 { maxv } else { defaults::MAXV };
    if maxv < 0.0 {
        notes.card(NoteKind::Unsupported, kw, c1, "MAXV < 0 (clamp the velocity instead of deactivating): sph deactivates particles faster than |MAXV|");
        control.maxvel = -maxv;
    }
    if let Some(c2) = cs.get(1) {
        let g = at.fields(c2, 8);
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
        let g = at.fields(c3, 8);
        let why = "not supported yet";
        notes.nonzero(
            NoteKind::Unsupported,
            kw,
            &g,
            &[(1, "ISTAB", why), (2, "QL", why), (5, "ISHIFT", why)],
        )?;
    }
    Ok(())
}

/// `*CONTROL_TERMINATION` ENDTIM → `end_time`, ENDCYC → `end_cycle`, DTMIN → `dtmin`; ENDENG, ENDMAS
/// ignored.
pub(super) fn control_termination(b: &mut Builder, at: &Kw) -> Result<()> {
    let kw = at.kw;
    let cs = positional(&kw.cards);
    let Some(c1) = cs.first() else {
        return Ok(());
    };
    let f = at.fields(c1, 6);
    b.control.end_time = f.real(0, "ENDTIM", 0.0)?;
    b.have_termination = true;
    b.control.end_cycle = f.int(1, "ENDCYC", 0)?.max(0) as u64;
    b.control.dtmin = f.real(2, "DTMIN", 0.0)?;
    let why = "the run ends at ENDTIM";
    b.notes.nonzero(
        NoteKind::Ignored,
        kw,
        &f,
        &[(3, "ENDENG", why), (4, "ENDMAS", why)],
    )
}

/// `*CONTROL_TIMESTEP` TSSFAC (0 → sph's default) → `tssfac`; DT2MS, LCTM ≠ 0 unsupported; DTINIT and the
/// rest ignored.
pub(super) fn control_timestep(b: &mut Builder, at: &Kw) -> Result<()> {
    let kw = at.kw;
    let cs = positional(&kw.cards);
    let Some(c1) = cs.first() else {
        return Ok(());
    };
    let f = at.fields(c1, 8);
    b.notes.nonzero(
        NoteKind::Ignored,
        kw,
        &f,
        &[(0, "DTINIT", "sph starts with the CFL time step")],
    )?;
    b.control.tssfac = f.real_nz(1, "TSSFAC", defaults::TSSFAC)?;
    b.notes.nonzero(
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
    )
}

/// `*CONTROL_BULK_VISCOSITY` Q1, Q2 (blank → 1.5, 0.06) → `viscosity`; a part's `*HOURGLASS` (HGID) Q1/Q2
/// replace them for that part, and all SPH parts must end up with the same values (see `parts.rs`).
pub(super) fn control_bulk_viscosity(b: &mut Builder, at: &Kw) -> Result<()> {
    let cs = positional(&at.kw.cards);
    let Some(c1) = cs.first() else {
        return Ok(());
    };
    let f = at.fields(c1, 4);
    b.control.viscosity.q1 = f.real(0, "Q1", defaults::Q1)?;
    b.control.viscosity.q2 = f.real(1, "Q2", defaults::Q2)?;
    Ok(())
}

/// `*HOURGLASS` HGID, Q1, Q2: kept for the parts that name it.
pub(super) fn hourglass(b: &mut Builder, at: &Kw) -> Result<()> {
    for c in data_cards(at.cards, false) {
        let f = at.fields(c, 8);
        let id = f.id(0, "HGID")?;
        let q = HourglassQ {
            q1: f.real_opt(4, "Q1")?,
            q2: f.real_opt(5, "Q2")?,
        };
        b.hourglass.insert(id, q);
    }
    Ok(())
}

/// `*DATABASE_BINARY_D3PLOT` DT → `output.interval`.
pub(super) fn d3plot(b: &mut Builder, at: &Kw) -> Result<()> {
    if let Some(c1) = positional(&at.kw.cards).first() {
        let dt = at.fields(c1, 5).real(0, "DT", 0.0)?;
        if dt > 0.0 {
            b.output.interval = Some(dt);
        }
    }
    Ok(())
}

/// `*DATABASE_GLSTAT` DT → `output.history_interval`.
pub(super) fn glstat(b: &mut Builder, at: &Kw) -> Result<()> {
    if let Some(c1) = positional(&at.kw.cards).first() {
        let dt = at.fields(c1, 4).real(0, "DT", 0.0)?;
        if dt > 0.0 {
            b.output.history_interval = dt;
        }
    }
    Ok(())
}
