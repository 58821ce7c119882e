//! The material keywords: `*MAT_…` and `*EOS_…`. Values are taken in the deck's units, unconverted.
//!
//! - `*MAT_ELASTIC`/`001` (RO E PR), `*MAT_PLASTIC_KINEMATIC`/`003` (RO E PR SIGY ETAN BETA / SRC SRP FS VP;
//!   FS 0 → no failure; VP ≠ 0 unsupported), `*MAT_NULL`/`009` (RO PC MU TEROD CEROD YM PR; PC blank → 0,
//!   LS-DYNA's "no tension"; TEROD, CEROD ≠ 0 unsupported), `*MAT_JOHNSON_COOK`/`015` (RO G E PR DTF VP
//!   RATEOP / A B N C M TM TR EPSO / CP PC SPALL IT D1 D2 D3 D4 / D5 C2/P EROD EFMIN; PC 0 → no cut-off;
//!   EFMIN 0 → 1e-6; VP, RATEOP ≠ 0 unsupported). Another `*MAT_` on an SPH part: the part is unsupported
//!   and, if allowed, left out.
//! - `*EOS_LINEAR_POLYNOMIAL`/`001` (C0…C6 / E0 V0), `*EOS_GRUNEISEN`/`004` (C S1 S2 S3 GAMAO A E0 / V0),
//!   `*EOS_MURNAGHAN` (GAMMA K0 V0; V0 other than 1 unsupported). V0 0 → 1.
//!
//! The notes a definition raises are kept with it and given when an SPH part uses it (`parts.rs`).

use sph_core::defaults;

use super::super::cards::{positional, Card};
use super::super::fields::CardFields;
use super::builder::{Builder, DeferredNotes, Defined, EosDef, Kw, Mat};
use super::notes::NoteKind;
use crate::case::schema::*;
use crate::error::Result;

/// A `*MAT_…` keyword: its material under its MID.
pub(super) fn material(b: &mut Builder, at: &Kw) -> Result<()> {
    let cs = positional(at.cards);
    let Some(c1) = cs.first() else {
        return Ok(());
    };
    let f = at.fields(c1, 8);
    let mid = f.id(0, "MID")?;
    let value = read_material(at, &cs)?;
    let def = Defined {
        value,
        kw: at.index,
        line: c1.line,
    };
    if b.materials.insert(mid, def).is_some() {
        return Err(f.error(format!("material {mid} is defined twice")));
    }
    Ok(())
}

/// An `*EOS_…` keyword: its equation of state under its EOSID.
pub(super) fn eos(b: &mut Builder, at: &Kw) -> Result<()> {
    let cs = positional(at.cards);
    let Some(c1) = cs.first() else {
        return Ok(());
    };
    let f = at.fields(c1, 8);
    let id = f.id(0, "EOSID")?;
    let value = read_eos(at, &cs)?;
    let def = Defined {
        value,
        kw: at.index,
        line: c1.line,
    };
    if b.eoses.insert(id, def).is_some() {
        return Err(f.error(format!("equation of state {id} is defined twice")));
    }
    Ok(())
}

/// The material of keyword `at` (cards `cs`): one sph has, with the notes it raises, or another.
fn read_material(at: &Kw, cs: &[&Card]) -> Result<Mat> {
    let kw = at.kw;
    let card = |k: usize| -> Option<CardFields> { cs.get(k).map(|c| at.fields(c, 8)) };
    let Some(f) = card(0) else {
        return Err(at.missing("1"));
    };
    let mut notes: DeferredNotes = Vec::new();
    let line = |k: usize| cs.get(k).map_or(kw.line, |c| c.line);
    let mat = match at.base {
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
            let fs = g.as_ref().map_or(Ok(defaults::PLASTIC_KINEMATIC_FS), |g| {
                g.real_nz(2, "FS", defaults::PLASTIC_KINEMATIC_FS)
            })?;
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
                pc: f.real(2, "PC", defaults::NULL_PC)?,
                mu: f.real(3, "MU", 0.0)?,
            })
        }
        "MAT_JOHNSON_COOK" | "MAT_015" => {
            let (Some(g), Some(h)) = (card(1), card(2)) else {
                return Err(at.missing("2 or 3 (A B N C M TM TR EPSO / CP PC SPALL …)"));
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
                Some(i) => (
                    i.real(0, "D5", 0.0)?,
                    i.real_nz(3, "EFMIN", defaults::JOHNSON_COOK_EFMIN)?,
                ),
                None => (0.0, defaults::JOHNSON_COOK_EFMIN),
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
                pc: h.real_nz(1, "PC", defaults::NO_PRESSURE_CUTOFF)?,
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

/// The equation of state of keyword `at` (cards `cs`, at least one): one sph has, with the notes it raises,
/// or another.
fn read_eos(at: &Kw, cs: &[&Card]) -> Result<EosDef> {
    let f = at.fields(cs[0], 8);
    let g = cs.get(1).map(|c| at.fields(c, 8));
    let v0 = |k: usize| -> Result<f64> {
        g.as_ref().map_or(Ok(defaults::EOS_V0), |g| {
            g.real_nz(k, "V0", defaults::EOS_V0)
        })
    };
    let mut notes: DeferredNotes = Vec::new();
    let eos = match at.base {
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
            let v0 = f.real_nz(3, "V0", defaults::EOS_V0)?;
            if v0 != defaults::EOS_V0 {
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
