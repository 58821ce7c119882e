//! From a loaded case to an `sph-core` [`Model`]: geometry → particles (exact masses), material + EOS,
//! section (h₀ = CSLH × local spacing unless SPHINI), initial state, symmetry planes, controls.

use std::sync::Arc;

use sph_core::eos::{Eos, Gruneisen, IdealGas, LinearPolynomial, Murnaghan};
use sph_core::monaghan_viscosity::MonaghanViscosity;
use sph_core::smoothing_length::{ConstantLaw, DensityLaw, DivergenceLaw, SmoothingLengthLaw};
use sph_core::{
    ArtificialStressPressure, Control, DensityUpdate, ElasticMaterial, Iform, JohnsonCook,
    Material, Model, NullMaterial, Part, Particles, PlasticKinematic, Section, SymmetryPlane,
    Vector, ViscousTerm,
};

use super::load::LoadedCase;
use super::schema::*;
use crate::error::{PrepostError, Result};
use crate::keyword::{read_deck, read_sph_particles, SphParticles};
use crate::lattice::BoxLattice;
use crate::particle_set::ParticleSet;

/// A model built from a case, with the warnings raised on the way.
#[derive(Debug, Clone)]
pub struct BuiltModel<const D: usize> {
    /// The model.
    pub model: Model<D>,
    /// Warnings (lattice adjustments, implied densities, …).
    pub warnings: Vec<String>,
}

fn vec_d<const D: usize>(v: &[f64]) -> Vector<D> {
    let mut out = Vector::<D>::zeros();
    for a in 0..D.min(v.len()) {
        out[a] = v[a];
    }
    out
}

fn pad3(v: &[f64]) -> [f64; 3] {
    let mut out = [0.0; 3];
    for (a, x) in v.iter().take(3).enumerate() {
        out[a] = *x;
    }
    out
}

/// Particle files already read while building one model, by path: the parts of a deck all read the same
/// file, which is parsed (and its initial velocities resolved) once.
pub type ParticleFiles = std::collections::HashMap<std::path::PathBuf, SphParticles>;

/// The particles a part's geometry makes (dimension `dim`), for the case builder.
pub fn part_particles(
    loaded: &LoadedCase,
    k: usize,
    first_id: u64,
    files: &mut ParticleFiles,
    warnings: &mut Vec<String>,
) -> Result<ParticleSet> {
    let case = &loaded.case;
    let part = &case.parts[k];
    let g = PartGeometry {
        loaded,
        part,
        at: format!("parts[{k}].geometry"),
        dim: case.control.dimension(),
        rho: material_density(&part.material),
    };
    let mut set = match &part.geometry {
        GeometrySpec::Box(b) => box_particles(&g, b, first_id, warnings),
        GeometrySpec::Particles(p) => file_particles(&g, p, files),
        GeometrySpec::Mesh(m) => mesh_particles(&g, m, first_id, warnings),
        GeometrySpec::Revolve(r) => revolve_particles(&g, r, first_id),
        GeometrySpec::Sphere(s) => sphere_particles(&g, s, first_id),
    }?;
    if case.control.axisymmetric() {
        per_radian(&g, &mut set)?;
    }
    // a geometry coarser than its spacing makes nothing (a file's particles are taken as given, and it
    // says where it has none)
    if set.is_empty() && !matches!(part.geometry, GeometrySpec::Particles(_)) {
        return Err(PrepostError::Invalid {
            path: loaded.path.clone(),
            json_path: g.at.clone(),
            message: "the geometry yields no particle: use a smaller spacing".into(),
        });
    }
    Ok(set)
}

/// What every geometry's particles are made for: the case, the part (its JSON path), the space dimension
/// and the material's density.
struct PartGeometry<'a> {
    loaded: &'a LoadedCase,
    part: &'a PartSpec,
    at: String,
    dim: usize,
    rho: f64,
}

/// An axisymmetric case's particles: in the half-plane x > 0 (x the radius), the planar lattices' masses
/// and volumes made per radian (ρ A r, exact for a lattice cell, whose centroid radius is r; a revolved
/// profile's and a file's are per radian already, a file's spacing taken from its area).
fn per_radian(g: &PartGeometry, set: &mut ParticleSet) -> Result<()> {
    if let Some(i) = set.x.iter().position(|x| !(x[0] > 0.0)) {
        return Err(PrepostError::Invalid {
            path: g.loaded.path.clone(),
            json_path: g.at.clone(),
            message: format!(
                "particle {} lies at x = {}: an axisymmetric case (idim = -2) lies in x > 0, x the radius \
                 and y the axis",
                set.ids[i], set.x[i][0]
            ),
        });
    }
    match g.part.geometry {
        GeometrySpec::Box(_) | GeometrySpec::Sphere(_) => set.scale_by_radius(false),
        GeometrySpec::Particles(_) => {
            // a file's spacing from its area in the half-plane, m / (ρ r), not from its volume per radian
            for ((x, v), d) in set.x.iter().zip(&set.volume).zip(&mut set.spacing) {
                *d = (v / x[0]).sqrt();
            }
        }
        _ => {}
    }
    Ok(())
}

/// "not supported yet" at the part's geometry.
fn not_yet(g: &PartGeometry, what: &str) -> PrepostError {
    PrepostError::NotSupported {
        path: g.loaded.path.clone(),
        json_path: g.at.clone(),
        what: what.to_string(),
    }
}

/// A box's lattice, by spacing (adjusted to fill the box, with a warning) or by counts, filled to a
/// percentage along an axis if asked.
fn box_particles(
    g: &PartGeometry,
    b: &BoxSpec,
    first_id: u64,
    warnings: &mut Vec<String>,
) -> Result<ParticleSet> {
    let (part, at, dim, rho) = (g.part, &g.at, g.dim, g.rho);
    let min = pad3(&b.min);
    let max = pad3(&b.max);
    let lattice = match (&b.spacing, &b.counts) {
        (Some(d), _) => {
            let l = BoxLattice::with_spacing(dim, min, max, *d);
            if let Ok(l) = &l {
                let s = l.spacing();
                for a in 0..dim {
                    if ((s[a] - d) / d).abs() > 1e-9 {
                        warnings.push(format!(
                            "part {}: spacing along axis {a} adjusted from {d} to {} so that {} cells fill the box",
                            part.id, s[a], l.counts[a]
                        ));
                    }
                }
            }
            l
        }
        (None, Some(n)) => {
            let mut c = [1usize; 3];
            for (a, v) in n.iter().take(3).enumerate() {
                c[a] = *v;
            }
            BoxLattice::with_counts(dim, min, max, c)
        }
        (None, None) => return unreachable_geometry(g.loaded, &g.at),
    }
    .and_then(|l| match &b.fill {
        Some(f) => l.fill(axis_index(&f.axis), f.percent),
        None => Ok(l),
    })
    .map_err(|e| PrepostError::Invalid {
        path: g.loaded.path.clone(),
        json_path: format!("{at}.box"),
        message: e.to_string(),
    })?;
    Ok(lattice.generate(rho, part.id, first_id))
}

/// A (hollow) sphere, disc or segment cut from a lattice centred on it.
fn sphere_particles(g: &PartGeometry, s: &SphereSpec, first_id: u64) -> Result<ParticleSet> {
    let lattice = crate::sphere::SphereLattice::new(
        g.dim,
        pad3(&s.centre),
        s.radius,
        s.inner_radius,
        s.spacing,
    )
    .map_err(|e| PrepostError::Invalid {
        path: g.loaded.path.clone(),
        json_path: format!("{}.sphere", g.at),
        message: e.to_string(),
    })?;
    Ok(lattice.generate(g.rho, g.part.id, first_id))
}

/// The `*ELEMENT_SPH` particles of an LS-DYNA file (each file read once per case), of one of its parts if
/// asked.
fn file_particles(
    g: &PartGeometry,
    p: &ParticleFileSpec,
    files: &mut ParticleFiles,
) -> Result<ParticleSet> {
    let (part, at, dim, rho) = (g.part, &g.at, g.dim, g.rho);
    let file = g.loaded.resolve_path(&p.file);
    let ext = file
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    if ext != "k" && ext != "key" && ext != "dyn" {
        return Err(not_yet(
            g,
            &format!("particle files of type `.{ext}` (only LS-DYNA .k so far)"),
        ));
    }
    let raw = match files.get(&file) {
        Some(raw) => raw.clone(),
        None => {
            let raw = read_sph_particles(&read_deck(&file)?)?;
            files.insert(file.clone(), raw.clone());
            raw
        }
    };
    let mut set = raw.into_set(|_| Some(rho))?;
    if let Some(fp) = p.file_part {
        let keep: Vec<usize> = (0..set.len()).filter(|&i| set.parts[i] == fp).collect();
        set = subset(&set, &keep);
    }
    if set.is_empty() {
        return Err(PrepostError::Invalid {
            path: g.loaded.path.clone(),
            json_path: format!("{at}.particles.file"),
            message: format!(
                "`{}` holds no *ELEMENT_SPH particles for this part",
                file.display()
            ),
        });
    }
    set.dim = dim;
    for i in 0..set.len() {
        set.parts[i] = part.id;
        set.volume[i] = set.mass[i] / rho;
        set.spacing[i] = set.volume[i].powf(1.0 / dim as f64);
    }
    Ok(set)
}

/// n³ particles per hexahedron of a mesh, with exact volumes.
fn mesh_particles(
    g: &PartGeometry,
    m: &MeshSpec,
    first_id: u64,
    warnings: &mut Vec<String>,
) -> Result<ParticleSet> {
    let (part, at, dim, rho) = (g.part, &g.at, g.dim, g.rho);
    if dim != 3 {
        return Err(PrepostError::Invalid {
            path: g.loaded.path.clone(),
            json_path: format!("{at}.mesh"),
            message: format!("hexahedral meshes make 3-D particles; this case has idim = {dim}"),
        });
    }
    let file = g.loaded.resolve_path(&m.file);
    let search: Vec<std::path::PathBuf> = m
        .include_paths
        .iter()
        .map(|p| g.loaded.resolve_path(p))
        .collect();
    let mesh = crate::mesh::read_mesh_with(&file, &search)?;
    for s in &mesh.skipped {
        warnings.push(format!(
            "part {}: {} ignored in {}",
            part.id,
            s,
            file.display()
        ));
    }
    let mut set = crate::mesh::hex_to_particles(
        &mesh,
        m.per_element,
        |_| rho,
        first_id,
        |e| m.mesh_part.is_none_or(|p| e.part == p),
    )?;
    if set.is_empty() {
        return Err(PrepostError::Invalid {
            path: g.loaded.path.clone(),
            json_path: format!("{at}.mesh"),
            message: format!("`{}` has no hexahedra for this part", file.display()),
        });
    }
    for p in set.parts.iter_mut() {
        *p = part.id;
    }
    Ok(set)
}

/// A profile revolved about an axis, with Pappus masses.
fn revolve_particles(g: &PartGeometry, r: &RevolveSpec, first_id: u64) -> Result<ParticleSet> {
    let (part, at, dim, rho) = (g.part, &g.at, g.dim, g.rho);
    let axisymmetric = g.loaded.case.control.axisymmetric();
    if dim != 3 && !axisymmetric {
        return Err(PrepostError::Invalid {
            path: g.loaded.path.clone(),
            json_path: format!("{at}.revolve"),
            message: format!(
                "revolved bodies are 3-D, or the profile of an axisymmetric case (idim = -2); this case \
                 has idim = {dim}"
            ),
        });
    }
    let profile = match (&r.profile, &r.profile_file) {
        (Some(p), _) => p.clone(),
        (None, Some(f)) => {
            let file = g.loaded.resolve_path(f);
            let text = std::fs::read_to_string(&file).map_err(|e| PrepostError::io(&file, e))?;
            crate::revolve::parse_profile(&text).map_err(|(line, message)| PrepostError::Parse {
                path: file.clone(),
                line,
                message,
            })?
        }
        (None, None) => return Err(not_yet(g, "a revolve geometry without a profile")),
    };
    let axis = match &r.axis {
        AxisSpec::Named(a) if a == "x" => crate::revolve::Axis::X,
        AxisSpec::Named(a) if a == "y" => crate::revolve::Axis::Y,
        AxisSpec::Named(_) => crate::revolve::Axis::Z,
        AxisSpec::Line(l) => crate::revolve::Axis::Line {
            point: l.point,
            direction: l.direction,
        },
    };
    let made = if axisymmetric {
        if !matches!(&r.axis, AxisSpec::Named(a) if a == "y") {
            return Err(PrepostError::Invalid {
                path: g.loaded.path.clone(),
                json_path: format!("{at}.revolve.axis"),
                message: "an axisymmetric case's axis is y (x the radius): expected \"y\"".into(),
            });
        }
        if r.angle != 360.0 {
            return Err(PrepostError::Invalid {
                path: g.loaded.path.clone(),
                json_path: format!("{at}.revolve.angle"),
                message: format!(
                    "an axisymmetric case models the whole revolution (masses per radian): expected \
                     360, got {}",
                    r.angle
                ),
            });
        }
        crate::revolve::profile_lattice(&profile, r.spacing, rho, part.id, first_id)
    } else {
        crate::revolve::revolve(&profile, axis, r.spacing, r.angle, rho, part.id, first_id)
    };
    made.map_err(|e| PrepostError::Invalid {
        path: g.loaded.path.clone(),
        json_path: format!("{at}.revolve"),
        message: e.to_string(),
    })
}

/// The density that the particles' masses imply on their lattice: ρ₀ / r^D with r the median nearest-
/// neighbour distance over the spacing the masses give ((m/ρ₀)^(1/D)). `None` without a measure.
fn implied_density(
    report: &crate::regularity::RegularityReport,
    rho0: f64,
    dim: usize,
) -> Option<f64> {
    let r = report.nn[1];
    (report.count >= 2 && r.is_finite() && r > 0.0).then(|| rho0 / r.powi(dim as i32))
}

/// 0, 1, 2 for `x`, `y`, `z` (3 for anything else, which the lattice rejects).
fn axis_index(a: &str) -> usize {
    match a {
        "x" => 0,
        "y" => 1,
        "z" => 2,
        _ => 3,
    }
}

fn unreachable_geometry(loaded: &LoadedCase, at: &str) -> Result<ParticleSet> {
    Err(PrepostError::Invalid {
        path: loaded.path.clone(),
        json_path: at.to_string(),
        message: "give exactly one of `spacing` and `counts`".into(),
    })
}

fn subset(set: &ParticleSet, keep: &[usize]) -> ParticleSet {
    let mut out = ParticleSet::new(set.dim);
    for &i in keep {
        out.push_from(set, i);
    }
    out
}

/// The reference density of a material spec.
pub fn material_density(m: &MaterialSpec) -> f64 {
    match m {
        MaterialSpec::Null(n) => n.ro,
        MaterialSpec::Elastic(e) => e.ro,
        MaterialSpec::PlasticKinematic(p) => p.ro,
        MaterialSpec::JohnsonCook(j) => j.ro,
    }
}

fn eos_of(e: &EosSpec, rho0: f64) -> Eos {
    match e {
        EosSpec::IdealGas(g) => Eos::IdealGas(IdealGas { gamma: g.gamma }),
        EosSpec::Murnaghan(m) => Eos::Murnaghan(match (m.k0, m.c0) {
            (Some(k0), _) => Murnaghan { gamma: m.gamma, k0 },
            (None, c0) => Murnaghan::from_sound_speed(m.gamma, c0.unwrap_or(0.0), rho0),
        }),
        EosSpec::LinearPolynomial(l) => Eos::LinearPolynomial(LinearPolynomial {
            c: [l.c0, l.c1, l.c2, l.c3, l.c4, l.c5, l.c6],
            e0: l.e0,
            v0: l.v0,
        }),
        EosSpec::Gruneisen(g) => Eos::Gruneisen(Gruneisen {
            c: g.c,
            s1: g.s1,
            s2: g.s2,
            s3: g.s3,
            gamma0: g.gamma0,
            a: g.a,
            e0: g.e0,
        }),
    }
}

/// Builds the `D`-dimensional model of a loaded case. `D` must equal `control.idim`.
pub fn build_model<const D: usize>(loaded: &LoadedCase) -> Result<BuiltModel<D>> {
    build(loaded, true)
}

/// The model of a case without its particles (parts, materials, sections, controls, planes, gravity), for
/// resuming from a saved state that brings its own particles. Names no file and reads none.
pub fn build_model_without_particles<const D: usize>(loaded: &LoadedCase) -> Result<Model<D>> {
    build(loaded, false).map(|b| b.model)
}

fn build<const D: usize>(loaded: &LoadedCase, with_particles: bool) -> Result<BuiltModel<D>> {
    let case = &loaded.case;
    let path = &loaded.path;
    let mut warnings = Vec::new();
    let control = control_of(&case.control, path)?;
    let mut parts = Vec::new();
    let mut particles = Particles::<D>::new();
    let mut next_id = 1u64;
    let mut files = ParticleFiles::new();
    for (k, spec) in case.parts.iter().enumerate() {
        let at = format!("parts[{k}]");
        let rho0 = material_density(&spec.material);
        let material = material_of(spec, rho0, &at, path)?;
        let part_index = parts.len();
        if case.control.axisymmetric() && material.is_solid() && !control.iform.is_renormalised() {
            warnings.push(format!(
                "{at}: an axisymmetric solid under IFORM {} carries half its hoop strain at free surfaces \
                 parallel to the axis (the plain SPH gradient of r is halved there); IFORM 1, 3 or 6 \
                 renormalise it (Lamé's spinning cylinder: 46 % off under IFORM 0, 0.4 % under IFORM 1)",
                case.control.iform
            ));
        }
        parts.push(Part {
            id: spec.id,
            name: if spec.name.is_empty() {
                format!("part {}", spec.id)
            } else {
                spec.name.clone()
            },
            material: material.clone(),
            section: section_of(spec, case.control.axisymmetric()),
        });
        if !with_particles {
            continue;
        }
        let first = spec.first_id.unwrap_or(next_id);
        let set = part_particles(loaded, k, first, &mut files, &mut warnings)?;
        // the regularity report and the neighbour search need finite positions
        if let Some(i) = (0..set.len()).find(|&i| {
            set.x[i]
                .iter()
                .chain([&set.mass[i]])
                .any(|v| !v.is_finite())
        }) {
            return Err(PrepostError::Invalid {
                path: path.clone(),
                json_path: format!("{at}.geometry"),
                message: format!(
                    "particle {} has a position or mass that is not a finite number",
                    set.ids[i]
                ),
            });
        }
        let e0 = initial_energy(spec, rho0, material.eos(), &at, path)?;
        if case.control.axisymmetric() {
            // a lattice in the half-plane: masses and volumes per unit length of it
            let mut planar = set.clone();
            planar.scale_by_radius(true);
            report_regularity::<D>(spec, &planar, rho0, &mut warnings);
        } else {
            report_regularity::<D>(spec, &set, rho0, &mut warnings);
        }
        let start = PartStart {
            part_index,
            rho0,
            e0,
            constraint: spec.fixed.chars().fold(0u8, |m, c| {
                m | match c {
                    'x' => 1,
                    'y' => 2,
                    _ => 4,
                }
            }),
            temperature: match &material {
                Material::JohnsonCook(j) => j.tr,
                _ => 0.0,
            },
        };
        push_particles(&mut particles, spec, &set, &start, &mut next_id);
    }
    check_unique_ids(&particles, path)?;
    if with_particles {
        check_followed_ids(&case.output.history_particles, &particles, path)?;
        check_inside_periodic(case, &particles, path)?;
    }
    let c = &case.control;
    let model = Model {
        particles,
        parts,
        control,
        planes: planes_of(case, path)?,
        gravity: vec_d(&c.gravity),
        gravity_curve: c.gravity_curve.iter().map(|p| (p[0], p[1])).collect(),
    };
    if !with_particles {
        return Ok(BuiltModel { model, warnings });
    }
    model.validate().map_err(|e| match e {
        sph_core::CoreError::NotSupported(what) => not_supported(path, "parts", &what),
        source => PrepostError::Model {
            path: path.clone(),
            source,
        },
    })?;
    Ok(BuiltModel { model, warnings })
}

/// Every particle lies within the span [min, max) of each periodic boundary: one outside would be imaged
/// onto the far side's particles.
fn check_inside_periodic<const D: usize>(
    case: &Case,
    particles: &Particles<D>,
    path: &std::path::Path,
) -> Result<()> {
    for (k, b) in case.boundaries.iter().enumerate() {
        let BoundarySpec::Periodic(s) = b else {
            continue;
        };
        let a = axis_index(&s.axis);
        if let Some(i) =
            (0..particles.len()).find(|&i| !(s.min..s.max).contains(&particles.x[i][a]))
        {
            return Err(PrepostError::Invalid {
                path: path.to_path_buf(),
                json_path: format!("boundaries[{k}].periodic"),
                message: format!(
                    "particle {} lies at {} = {}, outside the periodic span [{}, {}); the bodies must fill \
                     the span from min, not cross it",
                    particles.id[i],
                    s.axis,
                    crate::human::number(particles.x[i][a]),
                    crate::human::number(s.min),
                    crate::human::number(s.max)
                ),
            });
        }
    }
    Ok(())
}

/// Every id `output.history_particles` names is a particle's.
fn check_followed_ids<const D: usize>(
    ids: &[u64],
    particles: &Particles<D>,
    path: &std::path::Path,
) -> Result<()> {
    if ids.is_empty() {
        return Ok(());
    }
    let known: std::collections::HashSet<u64> = particles.id.iter().copied().collect();
    match ids.iter().position(|id| !known.contains(id)) {
        None => Ok(()),
        Some(k) => Err(PrepostError::Invalid {
            path: path.to_path_buf(),
            json_path: format!("output.history_particles[{k}]"),
            message: format!(
                "no particle has id {}; the case's ids run from {} to {}",
                ids[k],
                particles.id.iter().min().copied().unwrap_or(0),
                particles.id.iter().max().copied().unwrap_or(0)
            ),
        }),
    }
}

/// The solver's controls from the case's.
fn control_of(c: &ControlSpec, path: &std::path::Path) -> Result<Control> {
    let iform = Iform::try_from(c.iform).map_err(|e| PrepostError::Model {
        path: path.to_path_buf(),
        source: e,
    })?;
    let visc = &c.viscosity;
    Ok(Control {
        axisymmetric: c.axisymmetric(),
        iform,
        ncbs: c.ncbs,
        nnei: c.nnei,
        start: c.start,
        death: c.death_time,
        maxvel: c.maxvel,
        active_box: c.active_box.as_ref().map(|b| sph_core::ActiveBox {
            min: std::array::from_fn(|a| b.min.get(a).copied().unwrap_or(f64::NEG_INFINITY)),
            max: std::array::from_fn(|a| b.max.get(a).copied().unwrap_or(f64::INFINITY)),
        }),
        parts_interact: c.cont == 0,
        end_time: c.end_time,
        tssfac: c.tssfac,
        dt_min: c.dt_min,
        dt_min_factor: c.dtmin,
        density: match c.density_update {
            DensityUpdateSpec::Continuity => DensityUpdate::Continuity,
            DensityUpdateSpec::Summation => DensityUpdate::Summation,
        },
        viscosity: MonaghanViscosity {
            alpha: visc.alpha.unwrap_or(visc.q2),
            beta: visc.beta.unwrap_or(visc.q1),
        },
        rotation: c.rotation.as_ref().map(|r| sph_core::model::BodyRotation {
            axis: r.axis_index().unwrap_or(2),
            centre: std::array::from_fn(|a| r.centre.get(a).copied().unwrap_or(0.0)),
            omega: r.omega,
            curve: r.curve.iter().map(|p| (p[0], p[1])).collect(),
        }),
        viscous_term: match c.viscous_term {
            ViscousTermSpec::Stress => ViscousTerm::Stress,
            ViscousTermSpec::Morris => ViscousTerm::Morris,
        },
    })
}

/// The material of part `spec` (at JSON path `at`) of reference density `rho0`, checked.
fn material_of(spec: &PartSpec, rho0: f64, at: &str, path: &std::path::Path) -> Result<Material> {
    let material = match &spec.material {
        MaterialSpec::Null(n) => Material::Null(NullMaterial {
            rho0,
            pc: n.pc,
            mu: n.mu,
            eos: eos_of(spec.eos.as_ref().ok_or_else(|| PrepostError::Invalid {
                path: path.to_path_buf(),
                json_path: format!("{at}.eos"),
                message: "a null material needs an equation of state".into(),
            })?, rho0),
        }),
        MaterialSpec::Elastic(m) => Material::Elastic(ElasticMaterial {
            rho0,
            e: m.e,
            pr: m.pr,
        }),
        MaterialSpec::PlasticKinematic(m) => Material::PlasticKinematic(PlasticKinematic {
            rho0,
            e: m.e,
            pr: m.pr,
            sigy: m.sigy,
            etan: m.etan,
            beta: m.beta,
            src: m.src,
            srp: m.srp,
            fs: m.fs,
        }),
        MaterialSpec::JohnsonCook(m) => Material::JohnsonCook(JohnsonCook {
            rho0,
            // LS-DYNA: G is the shear modulus; E and PR are only used for other element types
            g: m.g,
            a: m.a,
            b: m.b,
            n: m.n,
            c: m.c,
            m: m.m,
            tm: m.tm,
            tr: m.tr,
            epso: m.epso,
            cp: m.cp,
            pc: m.pc,
            spall: if m.spall == 0.0 { 2 } else { m.spall as u8 },
            d: [m.d1, m.d2, m.d3, m.d4, m.d5],
            efmin: m.efmin,
            eos: eos_of(spec.eos.as_ref().ok_or_else(|| PrepostError::Invalid {
                path: path.to_path_buf(),
                json_path: format!("{at}.eos"),
                message: "a johnson_cook material needs an equation of state (gruneisen or linear_polynomial)".into(),
            })?, rho0),
        }),
    };
    material
        .validate(&format!("part {}", spec.id))
        .map_err(|e| match e {
            sph_core::CoreError::NotSupported(what) => {
                not_supported(path, &format!("{at}.material"), &what)
            }
            other => PrepostError::Invalid {
                path: path.to_path_buf(),
                json_path: format!("{at}.material"),
                message: other.to_string(),
            },
        })?;
    Ok(material)
}

/// The solver's section of a part of `material` from the case's.
/// A part's section (its artificial stress by default [`SectionSpec::default_artificial_stress`]).
fn section_of(spec: &PartSpec, axisymmetric: bool) -> Section {
    let s = &spec.section;
    let law: Arc<dyn SmoothingLengthLaw> = match s.h_law.as_str() {
        "constant" => Arc::new(ConstantLaw),
        "density" => Arc::new(DensityLaw),
        _ => Arc::new(DivergenceLaw),
    };
    Section {
        cslh: s.cslh,
        hmin: s.hmin,
        hmax: s.hmax,
        sphini: s.sphini,
        law,
        artificial_stress: s.artificial_stress.unwrap_or_else(|| {
            SectionSpec::default_artificial_stress(&spec.material, axisymmetric)
        }),
        artificial_stress_n: s.artificial_stress_n,
        artificial_stress_pressure: if s.artificial_stress_pressure == "particle" {
            ArtificialStressPressure::Particle
        } else {
            ArtificialStressPressure::Neighbourhood
        },
    }
}

/// The initial specific internal energy of part `spec`: given, from the initial pressure through the
/// equation of state, or the EOS's own (E0/ρ₀).
fn initial_energy(
    spec: &PartSpec,
    rho0: f64,
    eos: Option<&Eos>,
    at: &str,
    path: &std::path::Path,
) -> Result<f64> {
    Ok(
        match (spec.initial_internal_energy, spec.initial_pressure, eos) {
            (Some(e), _, _) => e,
            (None, Some(_), None) => {
                return Err(PrepostError::Invalid {
                    path: path.to_path_buf(),
                    json_path: format!("{at}.initial_pressure"),
                    message:
                        "this material has no equation of state; its pressure is set by the density"
                            .into(),
                })
            }
            (None, Some(p), Some(eos)) => {
                let s0 = eos.evaluate(rho0, 0.0, rho0);
                if s0.dp_de.abs() < 1e-300 {
                    return Err(PrepostError::Invalid {
                    path: path.to_path_buf(),
                    json_path: format!("{at}.initial_pressure"),
                    message: "this equation of state does not depend on internal energy; its pressure is set by the density".into(),
                });
                }
                (p - s0.p) / s0.dp_de
            }
            (None, None, Some(eos)) => eos.initial_energy(rho0),
            (None, None, None) => 0.0,
        },
    )
}

/// Logs how regular part `spec`'s particles are, and warns when they are not a lattice or their masses
/// imply another density than the material's.
fn report_regularity<const D: usize>(
    spec: &PartSpec,
    set: &ParticleSet,
    rho0: f64,
    warnings: &mut Vec<String>,
) {
    let s = &spec.section;
    let report = crate::regularity::regularity(set, s.cslh);
    log::info!(
        "part {}: {} particles, nearest neighbour / spacing {:.3}..{:.3}, {}",
        spec.id,
        report.count,
        report.nn[0],
        report.nn[2],
        if report.is_regular() {
            "regular"
        } else {
            "irregular"
        }
    );
    for reason in &report.reasons {
        warnings.push(format!(
            "part {} is not a regular lattice: {reason}",
            spec.id
        ));
    }
    if let (GeometrySpec::Particles(_), Some(implied)) =
        (&spec.geometry, implied_density(&report, rho0, D))
    {
        if (implied / rho0 - 1.0).abs() > 0.05 {
            warnings.push(format!(
                "part {}: the particle masses imply a density of about {implied:.4} (mean mass / \
                 nearest-neighbour spacing^{D}), not the material's {rho0}: h₀ = CSLH·(m/ρ)^(1/{D}) \
                 is {:.3} particle spacings instead of CSLH = {}",
                spec.id,
                s.cslh / report.nn[1],
                s.cslh,
            ));
        }
    }
}

/// What every particle of a part starts with besides its own position, mass and velocity.
struct PartStart {
    part_index: usize,
    rho0: f64,
    e0: f64,
    constraint: u8,
    temperature: f64,
}

/// Appends the particles of `set` (part `spec`) to `particles`, with the initial velocity (and its
/// curve), energy, constraints and temperature; `next_id` moves past their ids.
fn push_particles<const D: usize>(
    particles: &mut Particles<D>,
    spec: &PartSpec,
    set: &ParticleSet,
    start: &PartStart,
    next_id: &mut u64,
) {
    let s = &spec.section;
    let v0: Vector<D> = vec_d(&spec.initial_velocity);
    for i in 0..set.len() {
        let h = if s.sphini > 0.0 {
            s.sphini
        } else {
            s.cslh * set.spacing[i]
        };
        particles.push(
            set.ids[i],
            start.part_index,
            vec_d(&set.x[i]),
            set.mass[i],
            start.rho0,
            h,
        );
        let n = particles.len() - 1;
        particles.v[n] = v0 + vec_d::<D>(&set.velocity[i]);
        if let Some(curve) = &spec.initial_velocity_curve {
            let along = axis_index(&curve.along);
            let comp = axis_index(&curve.component);
            if along < D && comp < D {
                let table: Vec<(f64, f64)> = curve.points.iter().map(|p| (p[0], p[1])).collect();
                particles.v[n][comp] += sph_core::model::curve_value(&table, particles.x[n][along]);
            }
        }
        particles.e[n] = start.e0;
        particles.constraint[n] = start.constraint | set.constraint[i];
        particles.temperature[n] = start.temperature;
        *next_id = (*next_id).max(set.ids[i] + 1);
    }
}

/// Duplicate particle ids across parts would make output ambiguous.
fn check_unique_ids<const D: usize>(
    particles: &Particles<D>,
    path: &std::path::Path,
) -> Result<()> {
    let mut ids: Vec<u64> = particles.id.clone();
    ids.sort_unstable();
    if let Some(w) = ids.windows(2).find(|w| w[0] == w[1]) {
        return Err(PrepostError::Invalid {
            path: path.to_path_buf(),
            json_path: "parts".into(),
            message: format!(
                "particle id {} is used twice (set first_id of the parts apart)",
                w[0]
            ),
        });
    }
    Ok(())
}

/// The symmetry planes, rigid walls and periodic faces of the case, in its order (a periodic boundary as
/// its two faces).
fn planes_of<const D: usize>(case: &Case, path: &std::path::Path) -> Result<Vec<SymmetryPlane<D>>> {
    let mut planes = Vec::new();
    for (k, b) in case.boundaries.iter().enumerate() {
        match b {
            BoundarySpec::SymmetryPlane(s) | BoundarySpec::RigidWall(s) => {
                let wall = matches!(b, BoundarySpec::RigidWall(_));
                let plane = SymmetryPlane::<D>::from_tail_head(vec_d(&s.tail), vec_d(&s.head))
                    .map(|p| SymmetryPlane {
                        wall,
                        no_slip: s.no_slip,
                        velocity: s.velocity.as_deref().map_or_else(Vector::<D>::zeros, vec_d),
                        ..p
                    })
                    .map_err(|e| PrepostError::Invalid {
                        path: path.to_path_buf(),
                        json_path: format!(
                            "boundaries[{k}].{}",
                            if wall { "rigid_wall" } else { "symmetry_plane" }
                        ),
                        message: e.to_string(),
                    })?;
                planes.push(plane);
            }
            BoundarySpec::Periodic(s) => {
                let pair = SymmetryPlane::<D>::periodic_pair(axis_index(&s.axis), s.min, s.max)
                    .map_err(|e| PrepostError::Invalid {
                        path: path.to_path_buf(),
                        json_path: format!("boundaries[{k}].periodic"),
                        message: e.to_string(),
                    })?;
                planes.extend(pair);
            }
        }
    }
    Ok(planes)
}

fn not_supported(path: &std::path::Path, at: &str, what: &str) -> PrepostError {
    PrepostError::NotSupported {
        path: path.to_path_buf(),
        json_path: at.to_string(),
        what: what.to_string(),
    }
}
