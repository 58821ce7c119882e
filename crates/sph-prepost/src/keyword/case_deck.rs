//! Writing a case as an LS-DYNA deck (`sph convert CASE.json -o DECK.k`), and a model's particles as a
//! particle deck (`*NODE` with TC + `*ELEMENT_SPH` + `*INITIAL_VELOCITY_NODE`, the side file of
//! `sph convert DECK.k -o CASE.json`).
//!
//! Every number is written with the fewest digits that read back as the same `f64`: a card whose values
//! all fit their columns is written in fixed format, any other card comma-separated (free format, which
//! LS-DYNA reads too), so nothing is rounded. What a deck cannot say (sph's own options: the h law, the
//! artificial stress, summation density, an ideal gas, …) is returned as a list of warnings, or refused
//! when the deck would run something else.

use std::fmt::Write as _;
use std::path::Path;

use sph_core::{defaults, Model, Vector};

use super::particles::bits_tc;
use crate::case::schema::*;
use crate::error::{PrepostError, Result};

/// One field of a card.
#[derive(Debug, Clone)]
enum V {
    I(i64),
    R(f64),
}

/// The shortest text that parses back to `v` exactly.
pub fn real_text(v: f64) -> String {
    let plain = format!("{v}");
    let sci = format!("{v:e}");
    if sci.len() < plain.len() {
        sci
    } else {
        plain
    }
}

fn text(v: &V) -> String {
    match v {
        V::I(i) => i.to_string(),
        V::R(r) => real_text(*r),
    }
}

/// Appends one card: fixed columns of `widths` when every value leaves a blank column, else free format.
fn card(out: &mut String, vals: &[V], widths: &[usize]) {
    let texts: Vec<String> = vals.iter().map(text).collect();
    if texts.iter().zip(widths).all(|(t, &w)| t.len() < w) {
        for (t, &w) in texts.iter().zip(widths) {
            let _ = write!(out, "{t:>w$}");
        }
    } else {
        out.push_str(&texts.join(","));
    }
    out.push('\n');
}

fn card10(out: &mut String, vals: &[V]) {
    card(out, vals, &[10; 8]);
}

fn r(v: f64) -> V {
    V::R(v)
}

fn i(v: impl Into<i64>) -> V {
    V::I(v.into())
}

fn not_expressible(path: &Path, at: &str, what: &str) -> PrepostError {
    PrepostError::NotSupported {
        path: path.to_path_buf(),
        json_path: at.to_string(),
        what: format!("{what} in an LS-DYNA deck"),
    }
}

/// Appends `*NODE`, `*ELEMENT_SPH` and `*INITIAL_VELOCITY_NODE` for the particles of `model`.
fn particle_cards<const D: usize>(s: &mut String, model: &Model<D>, part_ids: &[u32]) {
    let p = &model.particles;
    let pad = |x: &Vector<D>| -> [f64; 3] {
        let mut o = [0.0; 3];
        for a in 0..D {
            o[a] = x[a];
        }
        o
    };
    s.push_str("*NODE\n$#   nid               x               y               z      tc      rc\n");
    for k in 0..p.len() {
        let x = pad(&p.x[k]);
        let tc = bits_tc(p.constraint[k]);
        let mut vals = vec![i(p.id[k] as i64), r(x[0]), r(x[1]), r(x[2])];
        if tc != 0 {
            vals.push(i(tc));
        }
        card(s, &vals, &[8, 16, 16, 16, 8, 8]);
    }
    s.push_str("*ELEMENT_SPH\n$#   nid     pid            mass\n");
    for k in 0..p.len() {
        card(
            s,
            &[i(p.id[k] as i64), i(part_ids[p.part[k]]), r(p.mass[k])],
            &[8, 8, 16],
        );
    }
    let moving: Vec<usize> = (0..p.len())
        .filter(|&k| p.v[k].iter().any(|c| *c != 0.0))
        .collect();
    if !moving.is_empty() {
        s.push_str("*INITIAL_VELOCITY_NODE\n$#     nid        vx        vy        vz\n");
        for k in moving {
            let v = pad(&p.v[k]);
            card10(s, &[i(p.id[k] as i64), r(v[0]), r(v[1]), r(v[2])]);
        }
    }
}

fn write_text(path: &Path, s: &str) -> Result<()> {
    super::writer::atomic_write(path, s.as_bytes())
}

/// Writes the particles of `model` (ids, part ids, positions, masses, constraints, initial velocities) as
/// a particle deck that a `particles` geometry reads back exactly.
pub fn write_particle_file<const D: usize>(
    path: &Path,
    model: &Model<D>,
    title: &str,
) -> Result<()> {
    let part_ids: Vec<u32> = model.parts.iter().map(|p| p.id).collect();
    let mut s = String::with_capacity(100 * model.particles.len() + 200);
    s.push_str("*KEYWORD\n*TITLE\n");
    let _ = writeln!(s, "{}", title.chars().take(80).collect::<String>());
    particle_cards(&mut s, model, &part_ids);
    s.push_str("*END\n");
    write_text(path, &s)
}

/// Writes `case` with the particles of its built `model` as an LS-DYNA deck at `path`. Returns what the
/// deck does not carry (sph options with no LS-DYNA keyword); refuses what would run differently.
pub fn write_case_deck<const D: usize>(
    path: &Path,
    case_path: &Path,
    case: &Case,
    model: &Model<D>,
) -> Result<Vec<String>> {
    let mut warnings = Vec::new();
    let c = &case.control;
    let mut s = String::with_capacity(100 * model.particles.len() + 4000);
    s.push_str("*KEYWORD\n*TITLE\n");
    let title = if case.title.is_empty() {
        "sph case"
    } else {
        &case.title
    };
    let _ = writeln!(s, "{}", title.chars().take(80).collect::<String>());
    s.push_str("$ written by sph convert; units are the case's\n");
    // the active box as *DEFINE_BOX 1 (sph's decks define no other box)
    if let Some(b) = &c.active_box {
        s.push_str(
            "*DEFINE_BOX\n$#   boxid       xmn       xmx       ymn       ymx       zmn       zmx\n",
        );
        let corner = |v: &[f64], a: usize, far: f64| v.get(a).copied().unwrap_or(far);
        let mut fields = vec![i(1)];
        for a in 0..3 {
            fields.push(r(corner(&b.min, a, -1e20)));
            fields.push(r(corner(&b.max, a, 1e20)));
        }
        card10(&mut s, &fields);
    }
    s.push_str("*CONTROL_SPH\n$#    ncbs     boxid        dt      idim   nmneigh      form     start      maxv\n");
    card10(
        &mut s,
        &[
            i(c.ncbs),
            i(if c.active_box.is_some() { 1 } else { 0 }),
            r(c.death_time),
            i(c.idim),
            i(c.nnei as i64),
            i(c.iform),
            r(c.start),
            r(c.maxvel),
        ],
    );
    s.push_str(
        "$#    cont     deriv       ini     ishow     ierod     icont     iavis     isymp\n",
    );
    card10(
        &mut s,
        &[i(c.cont), i(0), i(0), i(0), i(0), i(0), i(0), i(100)],
    );
    s.push_str("*CONTROL_TERMINATION\n$#  endtim    endcyc     dtmin\n");
    card10(&mut s, &[r(c.end_time), i(c.end_cycle as i64), r(c.dtmin)]);
    if c.dt_min > 0.0 {
        warnings.push(format!(
            "control.dt_min = {}: LS-DYNA has no absolute time-step floor (DTMIN is a factor); left out",
            c.dt_min
        ));
    }
    s.push_str("*CONTROL_TIMESTEP\n$#  dtinit    tssfac\n");
    card10(&mut s, &[r(0.0), r(c.tssfac)]);
    let v = &c.viscosity;
    s.push_str("*CONTROL_BULK_VISCOSITY\n$#      q1        q2\n");
    card10(
        &mut s,
        &[r(v.beta.unwrap_or(v.q1)), r(v.alpha.unwrap_or(v.q2))],
    );
    if c.density_update == DensityUpdateSpec::Summation {
        return Err(not_expressible(
            case_path,
            "control.density_update",
            "summation density",
        ));
    }
    let interval = case.output.interval.or(c.output_interval);
    if let Some(dt) = interval {
        s.push_str("*DATABASE_BINARY_D3PLOT\n$#      dt\n");
        card10(&mut s, &[r(dt)]);
    }
    if case.output.history_interval > 0.0 {
        s.push_str("*DATABASE_GLSTAT\n$#      dt\n");
        card10(&mut s, &[r(case.output.history_interval)]);
    }
    if !case.output.history_particles.is_empty() {
        s.push_str("*DATABASE_HISTORY_NODE\n$#     id1       id2       id3       id4       id5       id6       id7       id8\n");
        for ids in case.output.history_particles.chunks(8) {
            let ids: Vec<V> = ids.iter().map(|&id| i(id as i64)).collect();
            card10(&mut s, &ids);
        }
    }
    for (k, part) in case.parts.iter().enumerate() {
        part_keywords(
            &mut s,
            (case_path, case.control.axisymmetric()),
            k,
            part,
            &mut warnings,
        )?;
    }
    for (k, b) in case.boundaries.iter().enumerate() {
        let (at, what) = match b {
            BoundarySpec::Periodic(_) => ("periodic", "a periodic boundary"),
            BoundarySpec::SymmetryPlane(p) if p.no_slip => {
                ("symmetry_plane.no_slip", "a no-slip symmetry plane")
            }
            _ => continue,
        };
        return Err(not_expressible(
            case_path,
            &format!("boundaries[{k}].{at}"),
            what,
        ));
    }
    boundary_cards(&mut s, case);
    body_load_cards(&mut s, c);
    let part_ids: Vec<u32> = case.parts.iter().map(|p| p.id).collect();
    particle_cards(&mut s, model, &part_ids);
    s.push_str("*END\n");
    write_text(path, &s)?;
    Ok(warnings)
}

/// `*PART`, `*SECTION_SPH`, the material and the EOS of part `k` of the case; notes in `warnings` what
/// the deck does not carry, refuses what would run differently.
fn part_keywords(
    s: &mut String,
    (case_path, axisymmetric): (&Path, bool),
    k: usize,
    part: &PartSpec,
    warnings: &mut Vec<String>,
) -> Result<()> {
    let at = format!("parts[{k}]");
    let pid = part.id as i64;
    let has_eos = part.eos.is_some()
        && matches!(
            part.material,
            MaterialSpec::Null(_) | MaterialSpec::JohnsonCook(_)
        );
    s.push_str("*PART\n");
    // the heading as it is (a blank line for none)
    let _ = writeln!(s, "{}", part.name.chars().take(70).collect::<String>());
    s.push_str("$#     pid     secid       mid     eosid      hgid\n");
    card10(
        s,
        &[
            i(pid),
            i(pid),
            i(pid),
            i(if has_eos { pid } else { 0 }),
            i(0),
        ],
    );
    let sec = &part.section;
    s.push_str(
        "*SECTION_SPH\n$#   secid      cslh      hmin      hmax    sphini     death     start\n",
    );
    card10(
        s,
        &[
            i(pid),
            r(sec.cslh),
            r(sec.hmin),
            r(sec.hmax),
            r(sec.sphini),
            r(defaults::SECTION_DEATH),
            r(defaults::START),
        ],
    );
    if sec.h_law != "divergence" {
        warnings.push(format!(
            "{at}.section.h_law = `{}`: a deck has LS-DYNA's dh/dt law only; left out",
            sec.h_law
        ));
    }
    let default_as = SectionSpec::default_artificial_stress(&part.material, axisymmetric);
    if sec.artificial_stress.unwrap_or(default_as) != default_as
        || sec.artificial_stress_n != 4.0
        || sec.artificial_stress_pressure != "neighbourhood"
    {
        warnings.push(format!(
            "{at}.section.artificial_stress: sph's own option, not in a deck (sph uses ε = {default_as}, n = 4 \
             and the neighbourhood's pressure for decks)"
        ));
    }
    material_cards(s, pid, &part.material);
    if has_eos {
        eos_cards(s, case_path, &at, pid, part)?;
    }
    if part.initial_internal_energy.is_some() || part.initial_pressure.is_some() {
        return Err(not_expressible(
            case_path,
            &format!("{at}.initial_internal_energy"),
            "an initial internal energy or pressure per part",
        ));
    }
    Ok(())
}

/// The material keyword of a part (MID `pid`).
fn material_cards(s: &mut String, pid: i64, material: &MaterialSpec) {
    match material {
        MaterialSpec::Null(m) => {
            s.push_str("*MAT_NULL\n$#     mid        ro        pc        mu\n");
            card10(s, &[i(pid), r(m.ro), r(m.pc), r(m.mu)]);
        }
        MaterialSpec::Elastic(m) => {
            s.push_str("*MAT_ELASTIC\n$#     mid        ro         e        pr\n");
            card10(s, &[i(pid), r(m.ro), r(m.e), r(m.pr)]);
        }
        MaterialSpec::PlasticKinematic(m) => {
            s.push_str(
                "*MAT_PLASTIC_KINEMATIC\n$#     mid        ro         e        pr      sigy      etan      beta\n",
            );
            card10(
                s,
                &[
                    i(pid),
                    r(m.ro),
                    r(m.e),
                    r(m.pr),
                    r(m.sigy),
                    r(m.etan),
                    r(m.beta),
                ],
            );
            s.push_str("$#     src       srp        fs\n");
            card10(s, &[r(m.src), r(m.srp), r(m.fs)]);
        }
        MaterialSpec::JohnsonCook(m) => {
            s.push_str("*MAT_JOHNSON_COOK\n$#     mid        ro         g         e        pr\n");
            card10(s, &[i(pid), r(m.ro), r(m.g), r(m.e), r(m.pr)]);
            s.push_str("$#       a         b         n         c         m        tm        tr      epso\n");
            card10(
                s,
                &[
                    r(m.a),
                    r(m.b),
                    r(m.n),
                    r(m.c),
                    r(m.m),
                    r(m.tm),
                    r(m.tr),
                    r(m.epso),
                ],
            );
            s.push_str(
                "$#      cp        pc     spall        it        d1        d2        d3        d4\n",
            );
            card10(
                s,
                &[
                    r(m.cp),
                    r(m.pc),
                    r(m.spall),
                    r(0.0),
                    r(m.d1),
                    r(m.d2),
                    r(m.d3),
                    r(m.d4),
                ],
            );
            // EROD 1: a failed particle keeps carrying compression, as sph's do
            let damage = [m.d1, m.d2, m.d3, m.d4, m.d5].iter().any(|d| *d != 0.0);
            let erod = if damage { 1.0 } else { 0.0 };
            s.push_str("$#      d5      c2/p      erod     efmin\n");
            card10(s, &[r(m.d5), r(0.0), r(erod), r(m.efmin)]);
        }
    }
}

/// The EOS keyword of part `part` (EOSID `pid`, at JSON path `at`); the ideal gas has none.
fn eos_cards(s: &mut String, case_path: &Path, at: &str, pid: i64, part: &PartSpec) -> Result<()> {
    let rho0 = crate::case::build::material_density(&part.material);
    match part.eos.as_ref() {
        Some(EosSpec::LinearPolynomial(e)) => {
            s.push_str("*EOS_LINEAR_POLYNOMIAL\n$#   eosid        c0        c1        c2        c3        c4        c5        c6\n");
            card10(
                s,
                &[
                    i(pid),
                    r(e.c0),
                    r(e.c1),
                    r(e.c2),
                    r(e.c3),
                    r(e.c4),
                    r(e.c5),
                    r(e.c6),
                ],
            );
            s.push_str("$#      e0        v0\n");
            card10(s, &[r(e.e0), r(e.v0)]);
        }
        Some(EosSpec::Gruneisen(e)) => {
            s.push_str("*EOS_GRUNEISEN\n$#   eosid         c        s1        s2        s3     gamao         a        e0\n");
            card10(
                s,
                &[
                    i(pid),
                    r(e.c),
                    r(e.s1),
                    r(e.s2),
                    r(e.s3),
                    r(e.gamma0),
                    r(e.a),
                    r(e.e0),
                ],
            );
            s.push_str("$#      v0\n");
            card10(s, &[r(e.v0)]);
        }
        Some(EosSpec::Murnaghan(e)) => {
            let k0 =
                e.k0.unwrap_or_else(|| rho0 * e.c0.unwrap_or(0.0).powi(2) / e.gamma);
            s.push_str("*EOS_MURNAGHAN\n$#   eosid     gamma        k0        v0\n");
            card10(s, &[i(pid), r(e.gamma), r(k0), r(1.0)]);
        }
        Some(EosSpec::IdealGas(_)) => {
            return Err(not_expressible(
                case_path,
                &format!("{at}.eos"),
                "the ideal-gas EOS of sph (γ-law on specific internal energy)",
            ))
        }
        None => {}
    }
    Ok(())
}

/// The symmetry planes and rigid walls.
fn boundary_cards(s: &mut String, case: &Case) {
    for b in &case.boundaries {
        match b {
            BoundarySpec::SymmetryPlane(p) => {
                s.push_str("*BOUNDARY_SPH_SYMMETRY_PLANE\n$#     vtx       vty       vtz       vhx       vhy       vhz\n");
                let t = pad3(&p.tail);
                let h = pad3(&p.head);
                card10(s, &[r(t[0]), r(t[1]), r(t[2]), r(h[0]), r(h[1]), r(h[2])]);
            }
            BoundarySpec::RigidWall(p) => {
                s.push_str("*RIGIDWALL_PLANAR\n$#    nsid    nsidex     boxid\n");
                card10(s, &[i(0), i(0), i(0)]);
                s.push_str(
                    "$#      xt        yt        zt        xh        yh        zh      fric\n",
                );
                let t = pad3(&p.tail);
                let h = pad3(&p.head);
                card10(
                    s,
                    &[r(t[0]), r(t[1]), r(t[2]), r(h[0]), r(h[1]), r(h[2]), r(0.0)],
                );
            }
            // refused before the deck is begun
            BoundarySpec::Periodic(_) => {}
        }
    }
}

/// Gravity as `*LOAD_BODY_X/Y/Z` with its curve 1, the body rotation as `*LOAD_BODY_RX/RY/RZ` with its
/// curve 2.
fn body_load_cards(s: &mut String, c: &ControlSpec) {
    gravity_cards(s, c);
    if let Some(rot) = &c.rotation {
        let _ = writeln!(
            s,
            "*LOAD_BODY_R{}\n$#    lcid        sf    lciddr        xc        yc        zc",
            rot.axis.to_uppercase()
        );
        let o = pad3(&rot.centre);
        card10(s, &[i(2), r(rot.omega), i(0), r(o[0]), r(o[1]), r(o[2])]);
        curve_cards(s, 2, &rot.curve, c.end_time);
    }
}

/// `*DEFINE_CURVE` `lcid` with the points of `curve` (scale 1 throughout when it is empty).
fn curve_cards(s: &mut String, lcid: i64, curve: &[[f64; 2]], end_time: f64) {
    s.push_str("*DEFINE_CURVE\n$#    lcid      sidr       sfa       sfo      offa      offo\n");
    card10(s, &[i(lcid), i(0), r(1.0), r(1.0), r(0.0), r(0.0)]);
    let pts: Vec<[f64; 2]> = if curve.is_empty() {
        vec![[0.0, 1.0], [end_time, 1.0]]
    } else {
        curve.to_vec()
    };
    for p in pts {
        card(s, &[r(p[0]), r(p[1])], &[20, 20]);
    }
}

/// Gravity as `*LOAD_BODY_X/Y/Z` with its curve 1.
fn gravity_cards(s: &mut String, c: &ControlSpec) {
    let g = pad3(&c.gravity);
    if g.iter().any(|x| *x != 0.0) {
        for (a, name) in ["X", "Y", "Z"].iter().enumerate() {
            if g[a] != 0.0 {
                let _ = writeln!(s, "*LOAD_BODY_{name}\n$#    lcid        sf");
                // LS-DYNA applies the body force opposite to the given acceleration
                card10(s, &[i(1), r(-g[a])]);
            }
        }
        curve_cards(s, 1, &c.gravity_curve, c.end_time);
    }
}

fn pad3(v: &[f64]) -> [f64; 3] {
    let mut o = [0.0; 3];
    for (a, x) in v.iter().take(3).enumerate() {
        o[a] = *x;
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reals_round_trip_exactly() {
        for v in [
            0.0,
            -0.0,
            1.0,
            0.1,
            1.0 / 3.0,
            1e20,
            -1e-300,
            6.02214076e23,
            0.9525000000000001,
            f64::MIN_POSITIVE,
            f64::MAX,
        ] {
            let t = real_text(v);
            assert_eq!(super::super::parse_real(&t).unwrap(), Some(v), "{v} -> {t}");
        }
        assert_eq!(real_text(1e20), "1e20");
        assert_eq!(real_text(0.5), "0.5");
    }

    #[test]
    fn cards_fall_back_to_free_format() {
        let mut s = String::new();
        card10(&mut s, &[i(1), r(0.5), r(1.0 / 3.0)]);
        assert_eq!(s, "1,0.5,0.3333333333333333\n");
        s.clear();
        card10(&mut s, &[i(1), r(0.5), r(2.0)]);
        assert_eq!(s, "         1       0.5         2\n");
    }
}
