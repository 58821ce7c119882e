//! Particle files by extension: `.k` (LS-DYNA `*NODE` + `*ELEMENT_SPH`), `.vtu` (sph's VTK layout) and,
//! with the `hdf5` feature, `.h5` (H5Part: written as one `/Step#0`, read from the last step).

use std::path::Path;

use anyhow::anyhow;
use sph_post::{Field, FieldValues, Frame};
use sph_prepost::keyword::{read_deck, read_sph_particles, write_particle_deck, DeckSection};
use sph_prepost::ParticleSet;

use crate::failure::{bad_input, run_failed, CmdResult};

use crate::paths::extension as ext;

/// Writes a particle set; h = `cslh` × spacing goes into `.vtu` files and the `*SECTION_SPH` of decks.
pub fn write_particles(path: &Path, set: &ParticleSet, cslh: f64, title: &str) -> CmdResult {
    match ext(path).as_str() {
        "k" | "key" | "dyn" => write_particle_deck(
            path,
            set,
            title,
            DeckSection {
                cslh,
                ..DeckSection::default()
            },
        )
        .map_err(|e| run_failed(anyhow!(e))),
        "vtu" => sph_post::write_vtu(path, &set_frame(set, cslh), sph_post::Encoding::default())
            .map_err(|e| run_failed(anyhow!(e))),
        "h5" => write_h5(path, &set_frame(set, cslh)),
        other => Err(bad_input(anyhow!(
            "{}: unknown output type `.{other}`; expected .k, .vtu or .h5",
            path.display()
        ))),
    }
}

#[cfg(feature = "hdf5")]
fn write_h5(path: &Path, frame: &Frame) -> CmdResult {
    sph_post::h5part::H5PartWriter::create(path)
        .and_then(|mut w| {
            w.write(frame)?;
            w.finish()
        })
        .map_err(|e| run_failed(anyhow!(e)))
}

#[cfg(not(feature = "hdf5"))]
fn write_h5(path: &Path, _frame: &Frame) -> CmdResult {
    Err(bad_input(no_hdf5(path)))
}

#[cfg(not(feature = "hdf5"))]
fn no_hdf5(path: &Path) -> anyhow::Error {
    anyhow!(
        "{}: HDF5 particle files need sph built with `--features hdf5`",
        path.display()
    )
}

/// The frame of a particle file: id, part, mass, volume, density and h = `cslh` × spacing.
fn set_frame(set: &ParticleSet, cslh: f64) -> Frame {
    let n = set.len();
    let f = |name: &str, data: Vec<f64>| Field {
        name: name.into(),
        values: FieldValues::F64 {
            components: 1,
            data,
        },
    };
    Frame {
        time: 0.0,
        step: 0,
        points: set.x.clone(),
        fields: vec![
            Field {
                name: "id".into(),
                values: FieldValues::I64(set.ids.iter().map(|&i| i as i64).collect()),
            },
            Field {
                name: "part".into(),
                values: FieldValues::I32(set.parts.iter().map(|&p| p as i32).collect()),
            },
            f("mass", set.mass.clone()),
            f("volume", set.volume.clone()),
            f(
                "density",
                (0..n)
                    .map(|i| {
                        if set.volume[i] > 0.0 {
                            set.mass[i] / set.volume[i]
                        } else {
                            0.0
                        }
                    })
                    .collect(),
            ),
            f(
                "smoothing_length",
                set.spacing.iter().map(|s| cslh * s).collect(),
            ),
        ],
    }
}

/// Writes a particle set and, unless `quiet`, says what was written.
pub fn write_and_report(
    path: &Path,
    set: &ParticleSet,
    cslh: f64,
    title: &str,
    quiet: bool,
) -> CmdResult {
    write_particles(path, set, cslh, title)?;
    if !quiet {
        println!(
            "{} particles, total mass {}, total volume {}, written to {}",
            sph_prepost::human::count(set.len() as u128),
            sph_prepost::human::number(set.total_mass()),
            sph_prepost::human::number(set.total_volume()),
            path.display()
        );
    }
    Ok(())
}

/// Whether a deck holds solid elements (a mesh to convert) rather than SPH particles.
pub fn deck_has_solids(deck: &sph_prepost::keyword::Deck) -> bool {
    deck.find("ELEMENT_SOLID").next().is_some()
}

/// Whether a file is a hexahedral mesh (`.vtk`; `.k` with `*ELEMENT_SOLID` and no `*ELEMENT_SPH`; `.vtu`
/// without a `mass` array, i.e. not a particle file of sph).
pub fn is_mesh(path: &Path) -> CmdResult<bool> {
    Ok(match ext(path).as_str() {
        "vtk" => true,
        "k" | "key" | "dyn" => {
            let deck = read_deck(path).map_err(|e| bad_input(anyhow!(e)))?;
            deck_has_solids(&deck) && deck.find("ELEMENT_SPH").next().is_none()
        }
        "vtu" => {
            let head =
                std::fs::read(path).map_err(|e| bad_input(anyhow!("{}: {e}", path.display())))?;
            let head = &head[..head.len().min(1 << 16)];
            let pat = b"Name=\"mass\"";
            !head.windows(pat.len()).any(|w| w == pat)
        }
        _ => false,
    })
}

/// Reads a particle file. `density` resolves particles given by volume and sets volumes from masses.
pub fn read_particles(path: &Path, density: Option<f64>) -> CmdResult<ParticleSet> {
    match ext(path).as_str() {
        "k" | "key" | "dyn" => {
            let deck = read_deck(path).map_err(|e| bad_input(anyhow!(e)))?;
            if deck.find("ELEMENT_SPH").next().is_none() {
                if deck_has_solids(&deck) {
                    return Err(bad_input(anyhow!(
                        "{}: this deck holds hexahedra (*ELEMENT_SOLID), not particles: convert it with \
                         `sph convert {} --density RHO -o particles.k`",
                        path.display(),
                        path.display()
                    )));
                }
                return Err(bad_input(anyhow!(
                    "{}: no *ELEMENT_SPH particles in this deck",
                    path.display()
                )));
            }
            let raw = read_sph_particles(&deck).map_err(|e| bad_input(anyhow!(e)))?;
            let mut set = raw
                .into_set(|_| density)
                .map_err(|e| bad_input(anyhow!(e)))?;
            set.dim = infer_dim(&set);
            fix_spacing(&mut set);
            Ok(set)
        }
        "vtu" | "h5" => frame_set(&read_frame(path)?, path),
        other => Err(bad_input(anyhow!(
            "{}: unknown particle file type `.{other}`; expected .k, .vtu or .h5",
            path.display()
        ))),
    }
}

/// The frame of a `.vtu` file, or the last step of an `.h5` file.
pub fn read_frame(path: &Path) -> CmdResult<Frame> {
    match ext(path).as_str() {
        "h5" => read_h5(path),
        _ => sph_post::read_vtu(path).map_err(|e| bad_input(anyhow!(e))),
    }
}

#[cfg(feature = "hdf5")]
fn read_h5(path: &Path) -> CmdResult<Frame> {
    sph_post::h5part::read_frame(path, None).map_err(|e| bad_input(anyhow!(e)))
}

#[cfg(not(feature = "hdf5"))]
fn read_h5(path: &Path) -> CmdResult<Frame> {
    Err(bad_input(no_hdf5(path)))
}

/// The particles of a frame (from `.vtu` or `.h5`): `mass` is required; volumes from `volume` or
/// `density`; ids and parts default to 1.. and 1.
pub fn frame_set(frame: &Frame, path: &Path) -> CmdResult<ParticleSet> {
    let n = frame.points.len();
    let f64s = |name: &str| match frame.field(name) {
        Some(FieldValues::F64 {
            components: 1,
            data,
        }) => Some(data.clone()),
        _ => None,
    };
    let mass = f64s("mass")
        .ok_or_else(|| bad_input(anyhow!("{}: no `mass` point data", path.display())))?;
    let ids: Vec<u64> = match frame.field("id") {
        Some(FieldValues::I64(v)) => v.iter().map(|&i| i as u64).collect(),
        _ => (1..=n as u64).collect(),
    };
    let parts: Vec<u32> = match frame.field("part") {
        Some(FieldValues::I32(v)) => v.iter().map(|&p| p as u32).collect(),
        _ => vec![1; n],
    };
    let volume = f64s("volume")
        .or_else(|| f64s("density").map(|rho| (0..n).map(|i| mass[i] / rho[i]).collect()))
        .unwrap_or_else(|| vec![0.0; n]);
    let mut set = ParticleSet::new(3);
    for i in 0..n {
        set.push(ids[i], parts[i], frame.points[i], mass[i], volume[i], 0.0);
    }
    set.dim = infer_dim(&set);
    fix_spacing(&mut set);
    Ok(set)
}

/// 3-D unless every z (and y) is zero.
fn infer_dim(set: &ParticleSet) -> usize {
    let zero = |a: usize| set.x.iter().all(|p| p[a] == 0.0);
    if !zero(2) {
        3
    } else if !zero(1) {
        2
    } else if set.len() > 1 {
        1
    } else {
        3
    }
}

fn fix_spacing(set: &mut ParticleSet) {
    let d = set.dim as f64;
    for i in 0..set.len() {
        if set.volume[i] > 0.0 {
            set.spacing[i] = set.volume[i].powf(1.0 / d);
        }
    }
}
