//! `sph info PARTICLES`: a particle file's count, mass, box and spacing, how regular its lattice is and
//! what that means, and for a frame of a run (`.vtu`, `.h5`) the range of each field it holds.

use std::path::Path;

use anyhow::anyhow;
use serde_json::{json, Value};
use sph_post::{FieldValues, Frame};
use sph_prepost::case::units::{of_field, Units, LENGTH, MASS};
use sph_prepost::human;
use sph_prepost::regularity::{regularity, RegularityReport};
use sph_prepost::ParticleSet;

use crate::cli::InfoArgs;
use crate::failure::{bad_input, CmdResult};
use crate::particle_io::{frame_set, is_mesh, read_frame, read_particles};

/// The report on a particle file, a mesh or one frame of a run.
pub(super) fn particle_file(o: &mut String, a: &InfoArgs) -> CmdResult {
    let path = &a.file;
    let ext = crate::paths::extension(path);
    #[cfg(feature = "hdf5")]
    if ext == "h5" && !a.json {
        h5_steps(o, path)?;
    }
    if is_mesh(path)? {
        let mesh = sph_prepost::mesh::read_mesh(path).map_err(|e| bad_input(anyhow!(e)))?;
        let set = sph_prepost::mesh::hex_to_particles(&mesh, 1, |_| 1.0, 1, |_| true)
            .map_err(|e| bad_input(anyhow!(e)))?;
        if !a.json {
            say!(
                o,
                "mesh: {} hexahedra on {} nodes",
                human::count(mesh.elements.len() as u128),
                human::count(mesh.nodes.len() as u128)
            );
            for s in &mesh.skipped {
                say!(o, "skipped: {s}");
            }
            say!(
                o,
                "(the particle figures below are for one particle per element at density 1)"
            );
        }
        return set_report(o, a, &set, None);
    }
    if ext == "vtu" || ext == "h5" {
        let frame = read_frame(path)?;
        let set = frame_set(&frame, path)?;
        return set_report(o, a, &set, Some(&frame));
    }
    let set = read_particles(path, a.density)?;
    set_report(o, a, &set, None)
}

/// The steps of an H5Part file, before the report on its last.
#[cfg(feature = "hdf5")]
fn h5_steps(o: &mut String, path: &Path) -> CmdResult {
    let steps = sph_post::h5part::steps(path).map_err(|e| bad_input(anyhow!(e)))?;
    let states = sph_post::h5part::restart_steps(path).map_err(|e| bad_input(anyhow!(e)))?;
    say!(
        o,
        "H5Part steps: {} (t = {} to {}), {} with a restart state{}",
        steps.len(),
        human::number(steps.first().map(|s| s.1).unwrap_or(0.0)),
        human::number(steps.last().map(|s| s.1).unwrap_or(0.0)),
        states.len(),
        states
            .last()
            .map(|s| format!(" (the last at Step#{}, t = {})", s.0, human::number(s.1)))
            .unwrap_or_default()
    );
    say!(o, "the particles below are those of the last step");
    Ok(())
}

/// The figures of `set` (and the fields of `frame`, if it is a run's frame), as text or JSON.
pub(super) fn set_report(
    o: &mut String,
    a: &InfoArgs,
    set: &ParticleSet,
    frame: Option<&Frame>,
) -> CmdResult {
    if a.json {
        let v = frame_json(&a.file, a.cslh, set, frame);
        say!(
            o,
            "{}",
            serde_json::to_string_pretty(&v).unwrap_or_default()
        );
    } else {
        frame_text(o, &a.file, a.cslh, set, frame);
    }
    Ok(())
}

/// The CSLH to judge a set with: the one asked for; else, for a run's frame, the median ratio of its
/// `smoothing_length` to the spacing its volumes give; else 1.2, LS-DYNA's default.
fn judging_cslh(asked: Option<f64>, set: &ParticleSet, frame: Option<&Frame>) -> f64 {
    if let Some(c) = asked {
        return c;
    }
    let h = frame.and_then(|f| match f.field("smoothing_length") {
        Some(FieldValues::F64 {
            components: 1,
            data,
        }) => Some(data),
        _ => None,
    });
    let Some(h) = h else { return 1.2 };
    median_cslh(h.iter().zip(&set.spacing).map(|(h, s)| h / s))
}

/// The median of the ratios h / spacing that are positive and finite; 1.2 (LS-DYNA's CSLH) if none is.
pub(super) fn median_cslh(ratios: impl Iterator<Item = f64>) -> f64 {
    let mut ratios: Vec<f64> = ratios.filter(|r| r.is_finite() && *r > 0.0).collect();
    ratios.sort_by(f64::total_cmp);
    ratios.get(ratios.len() / 2).copied().unwrap_or(1.2)
}

/// A set's (and its frame's) figures as JSON.
pub(super) fn frame_json(
    path: &Path,
    cslh: Option<f64>,
    set: &ParticleSet,
    frame: Option<&Frame>,
) -> Value {
    let cslh = judging_cslh(cslh, set, frame);
    let mut v = set_json(path, set, &regularity(set, cslh));
    v["cslh"] = json!(cslh);
    if let Some(f) = frame {
        v["time"] = json!(f.time);
        v["fields"] = fields_json(f);
    }
    v
}

/// A set's (and its frame's) figures as text, with units where the run beside the file states them.
pub(super) fn frame_text(
    o: &mut String,
    path: &Path,
    cslh: Option<f64>,
    set: &ParticleSet,
    frame: Option<&Frame>,
) {
    let cslh = judging_cslh(cslh, set, frame);
    let r = regularity(set, cslh);
    let units = super::units_beside(path);
    set_text(o, (path, units), cslh, set, &r);
    match frame {
        Some(f) if f.time > 0.0 => flow_verdict(o, &r),
        _ => verdict(o, &r),
    }
    if let Some(f) = frame {
        fields_text(o, f, units);
    }
}

/// A particle set's figures as JSON.
pub(super) fn set_json(path: &Path, set: &ParticleSet, r: &RegularityReport) -> Value {
    json!({
        "file": path.display().to_string(),
        "dimension": set.dim,
        "particles": r.count,
        "total_mass": r.total_mass,
        "total_volume": r.total_volume,
        "bounding_box": { "min": r.bbox.0, "max": r.bbox.1 },
        "spacing": r.spacing,
        "nearest_neighbour": { "min": r.nn[0], "median": r.nn[1], "max": r.nn[2] },
        "mass_cv": r.mass_cv,
        "mass_ratio": r.mass_ratio,
        "neighbours": { "min": r.neighbours[0], "mean": r.neighbours[1], "max": r.neighbours[2] },
        "shepard": { "min": r.shepard[0], "mean": r.shepard[1], "max": r.shepard[2], "interior": r.interior },
        "regular": r.is_regular(),
        "reasons": r.reasons,
    })
}

/// The parts of a set with their particle counts, in part order.
fn part_counts(set: &ParticleSet) -> Vec<(u32, usize)> {
    let mut parts: Vec<(u32, usize)> = Vec::new();
    for &p in &set.parts {
        match parts.iter_mut().find(|(q, _)| *q == p) {
            Some(e) => e.1 += 1,
            None => parts.push((p, 1)),
        }
    }
    parts.sort_unstable();
    parts
}

/// A particle set's figures as text, with the verdict on its lattice.
pub(super) fn set_text(
    o: &mut String,
    (path, units): (&Path, Option<Units>),
    cslh: f64,
    set: &ParticleSet,
    r: &RegularityReport,
) {
    let dim = set.dim;
    let unit = |d| units.map(|u: Units| u.unit(d));
    say!(o, "file: {}", path.display());
    say!(o, "dimension: {dim}");
    say!(o, "particles: {}", human::count(r.count as u128));
    say!(
        o,
        "parts: {}",
        part_counts(set)
            .iter()
            .map(|(p, n)| format!("{p} ({})", human::count(*n as u128)))
            .collect::<Vec<_>>()
            .join(", ")
    );
    say!(
        o,
        "total mass: {}",
        human::quantity(r.total_mass, unit(MASS))
    );
    if r.total_volume > 0.0 {
        say!(o, "total volume: {}", human::number(r.total_volume));
    }
    say!(
        o,
        "bounding box: {} to {}{}",
        human::point(&r.bbox.0, dim),
        human::point(&r.bbox.1, dim),
        unit(LENGTH).map(|u| format!(" {u}")).unwrap_or_default()
    );
    say!(o, "spacing: {}", human::quantity(r.spacing, unit(LENGTH)));
    say!(
        o,
        "nearest neighbour / spacing: min {:.4}, median {:.4}, max {:.4}",
        r.nn[0],
        r.nn[1],
        r.nn[2]
    );
    say!(
        o,
        "mass: coefficient of variation {}, max/min {:.4}",
        human::number(r.mass_cv),
        r.mass_ratio
    );
    say!(
        o,
        "neighbours within 2h (h = {} x spacing): min {}, mean {:.1}, max {}",
        human::number(cslh),
        r.neighbours[0],
        r.neighbours[1],
        r.neighbours[2]
    );
    if r.interior > 0 {
        say!(
            o,
            "Shepard sum over {} interior particles: min {:.4}, mean {:.4}, max {:.4}",
            human::count(r.interior as u128),
            r.shepard[0],
            r.shepard[1],
            r.shepard[2]
        );
    }
    if set.volume.iter().any(|&v| v <= 0.0) {
        say!(
            o,
            "(some volumes are unknown — a .k particle file holds masses only — so the Shepard sum takes \
             spacing^{dim} for them; give --density RHO for the real volumes)"
        );
    }
}

/// The lattice of a frame after the start: a flow's particles leave their lattice, so the reasons are
/// listed without the advice for initial states.
fn flow_verdict(o: &mut String, r: &RegularityReport) {
    if r.is_regular() {
        say!(o, "lattice: still regular");
        return;
    }
    say!(
        o,
        "lattice: no longer regular (as a flowing or deforming body's particles become)"
    );
    for reason in &r.reasons {
        say!(o, "  - {reason}");
    }
}

/// "lattice: regular", or what is irregular and what that means for a run.
pub(super) fn verdict(o: &mut String, r: &RegularityReport) {
    if r.is_regular() {
        say!(o, "lattice: regular");
        return;
    }
    say!(o, "lattice: irregular");
    for reason in &r.reasons {
        say!(o, "  - {reason}");
    }
    say!(
        o,
        "what it means: sph runs any particle set, but kernel sums far from 1 or uneven spacing make \
         a uniform state look non-uniform, so the first steps set off pressure waves from the lattice \
         itself, and a body's response is less accurate (the LS-DYNA talk's irregular Taylor bar). \
         Prefer a lattice (sph generate cube/revolve, or a geometry box/revolve in the case); IFORM 1 \
         (renormalised gradients) corrects the first-order error"
    );
}

/// A field's range: the values for a scalar, the magnitude for a vector, the von Mises stress for a
/// stress tensor; `None` for identifiers.
fn field_range(name: &str, values: &FieldValues) -> Option<(String, f64, f64)> {
    let range = |it: &mut dyn Iterator<Item = f64>| {
        it.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| {
            (lo.min(x), hi.max(x))
        })
    };
    let (what, (lo, hi)) = match (name, values) {
        ("id" | "part", _) => return None,
        (
            _,
            FieldValues::F64 {
                components: 1,
                data,
            },
        ) => (String::new(), range(&mut data.iter().copied())),
        (
            _,
            FieldValues::F64 {
                components: 6,
                data,
            },
        ) => (
            "von Mises ".into(),
            range(&mut data.chunks_exact(6).map(von_mises)),
        ),
        (_, FieldValues::F64 { components, data }) => {
            let c = (*components).max(1);
            (
                "magnitude ".into(),
                range(
                    &mut data
                        .chunks_exact(c)
                        .map(|v| v.iter().map(|x| x * x).sum::<f64>().sqrt()),
                ),
            )
        }
        (_, FieldValues::I64(v)) => (String::new(), range(&mut v.iter().map(|&x| x as f64))),
        (_, FieldValues::I32(v)) => (String::new(), range(&mut v.iter().map(|&x| x as f64))),
        (_, FieldValues::U8(v)) => (String::new(), range(&mut v.iter().map(|&x| x as f64))),
    };
    lo.is_finite().then_some((what, lo, hi))
}

/// The von Mises stress of the components XX, YY, ZZ, XY, YZ, XZ.
fn von_mises(s: &[f64]) -> f64 {
    let normal = (s[0] - s[1]).powi(2) + (s[1] - s[2]).powi(2) + (s[2] - s[0]).powi(2);
    let shear = s[3] * s[3] + s[4] * s[4] + s[5] * s[5];
    (0.5 * normal + 3.0 * shear).sqrt()
}

/// The frame's time and the range of each field, with units where the run's case states them.
pub(super) fn fields_text(o: &mut String, frame: &Frame, units: Option<Units>) {
    say!(
        o,
        "fields at t = {}:",
        human::time(frame.time, units.map(|u| u.time_unit()))
    );
    for field in &frame.fields {
        let Some((what, lo, hi)) = field_range(&field.name, &field.values) else {
            continue;
        };
        let unit = units.zip(of_field(&field.name)).map(|(u, d)| u.unit(d));
        say!(
            o,
            "  {}: {what}{} to {}",
            field.name,
            human::number(lo),
            human::quantity(hi, unit)
        );
    }
}

/// The range of each field, as JSON.
pub(super) fn fields_json(frame: &Frame) -> Value {
    let mut out = serde_json::Map::new();
    for field in &frame.fields {
        if let Some((what, lo, hi)) = field_range(&field.name, &field.values) {
            out.insert(
                field.name.clone(),
                json!({ "of": what.trim(), "min": lo, "max": hi }),
            );
        }
    }
    Value::Object(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn von_mises_of_uniaxial_stress_and_pure_shear() {
        assert!((von_mises(&[3.0, 0.0, 0.0, 0.0, 0.0, 0.0]) - 3.0).abs() < 1e-12);
        assert!((von_mises(&[0.0, 0.0, 0.0, 2.0, 0.0, 0.0]) - 2.0 * 3f64.sqrt()).abs() < 1e-12);
        // a pressure has no von Mises stress
        assert!(von_mises(&[-5.0, -5.0, -5.0, 0.0, 0.0, 0.0]).abs() < 1e-12);
    }

    #[test]
    fn vectors_range_over_their_magnitude() {
        let v = FieldValues::F64 {
            components: 3,
            data: vec![3.0, 4.0, 0.0, 0.0, 0.0, 1.0],
        };
        assert_eq!(
            field_range("velocity", &v),
            Some(("magnitude ".into(), 1.0, 5.0))
        );
        assert_eq!(field_range("id", &FieldValues::I64(vec![1, 2])), None);
    }
}
