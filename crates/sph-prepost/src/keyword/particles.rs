//! Reading SPH particles from a deck: `*ELEMENT_SPH[_VOLUME]` (NID I8 | PID I8 | MASS E16 | NEND I8) placed
//! at the coordinates of their `*NODE` (NID I8 | X Y Z E16 | TC RC I8; 20-column fields in long format).
//! `*NODE` may come before or after the elements. MASS < 0, or any MASS with `_VOLUME`, is a volume: the
//! mass is then volume × the density of the part's material, which the caller supplies. NEND > NID makes
//! the particles NID..=NEND with the same PID and MASS. The translational constraint code TC of a node
//! (0 free, 1 x, 2 y, 3 z, 4 x+y, 5 y+z, 6 z+x, 7 all) holds those velocity components of its particle at
//! zero; RC (rotations) means nothing to a particle. Initial velocities come from the deck's
//! initial-velocity keywords (see [`super::sets`]).

use std::collections::HashMap;
use std::path::PathBuf;

use super::deck::Deck;
use super::fields::CardFields;
use super::sets::{initial_velocities, DeckIndex, VelocityTarget};
use crate::error::{PrepostError, Result};
use crate::particle_set::ParticleSet;

/// What `*ELEMENT_SPH` says about a particle's mass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MassSpec {
    /// A mass.
    Mass(f64),
    /// A volume (mass = volume × part density).
    Volume(f64),
}

/// Particles read from a deck, before masses given as volumes are resolved.
#[derive(Debug, Clone, Default)]
pub struct SphParticles {
    /// Node ids.
    pub ids: Vec<u64>,
    /// Part ids.
    pub parts: Vec<u32>,
    /// Positions.
    pub x: Vec<[f64; 3]>,
    /// Mass or volume.
    pub mass: Vec<MassSpec>,
    /// Initial velocity.
    pub velocity: Vec<[f64; 3]>,
    /// Constrained velocity components (bit 0 x, 1 y, 2 z), from the node's TC.
    pub constraint: Vec<u8>,
    /// Where each particle's element card is (file, line).
    pub origin: Vec<(PathBuf, usize)>,
}

impl SphParticles {
    /// Resolves masses: `density(pid)` gives the part density for particles given by volume. Volumes are
    /// mass / density where the density is known, else unknown (0).
    pub fn into_set(self, density: impl Fn(u32) -> Option<f64>) -> Result<ParticleSet> {
        let mut set = ParticleSet::new(3);
        for k in 0..self.ids.len() {
            let pid = self.parts[k];
            let rho = density(pid);
            let (m, vol) = match self.mass[k] {
                MassSpec::Mass(m) => (m, rho.map(|r| m / r).unwrap_or(0.0)),
                MassSpec::Volume(v) => match rho {
                    Some(r) => (v * r, v),
                    None => {
                        let (file, line) = &self.origin[k];
                        return Err(PrepostError::Parse {
                            path: file.clone(),
                            line: *line,
                            message: format!(
                                "particle {} is given by volume but part {pid} has no density",
                                self.ids[k]
                            ),
                        });
                    }
                },
            };
            let spacing = if vol > 0.0 { vol.cbrt() } else { 0.0 };
            set.push(self.ids[k], pid, self.x[k], m, vol, spacing);
            set.velocity[k] = self.velocity[k];
            set.constraint[k] = self.constraint[k];
        }
        Ok(set)
    }
}

/// One `*NODE`.
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    /// Position.
    pub x: [f64; 3],
    /// Constrained translations as bits (x 1, y 2, z 4), from TC.
    pub constraint: u8,
    /// Where its card is (file, line).
    pub origin: (PathBuf, usize),
}

/// Nodes by id.
pub type NodeTable = HashMap<i64, Node>;

/// The constraint bits (x 1, y 2, z 4) of LS-DYNA's translational constraint code TC.
pub fn tc_bits(tc: i64) -> Option<u8> {
    Some(match tc {
        0 => 0,
        1 => 1,
        2 => 2,
        3 => 4,
        4 => 3,
        5 => 6,
        6 => 5,
        7 => 7,
        _ => return None,
    })
}

/// LS-DYNA's TC for constraint bits (x 1, y 2, z 4).
pub fn bits_tc(bits: u8) -> i64 {
    match bits & 7 {
        0 => 0,
        1 => 1,
        2 => 2,
        4 => 3,
        3 => 4,
        6 => 5,
        5 => 6,
        _ => 7,
    }
}

/// All nodes of a deck by id.
pub fn read_nodes_table(deck: &Deck) -> Result<NodeTable> {
    let mut nodes = HashMap::new();
    for kw in deck.find("NODE") {
        if kw.name != "NODE" {
            continue;
        }
        for card in &kw.cards {
            if card.text.trim().is_empty() {
                continue;
            }
            let f = CardFields::new(card, "NODE", &[8, 16, 16, 16, 8, 8], kw.long, &deck.params);
            let nid = f.id(0, "NID")?;
            let mut x = [0.0; 3];
            for a in 0..3 {
                x[a] = f.real(1 + a, ["X", "Y", "Z"][a], 0.0)?;
            }
            let tc = f.int(4, "TC", 0)?;
            let constraint = tc_bits(tc)
                .ok_or_else(|| f.error(format!("TC {tc}: expected a code from 0 to 7")))?;
            let node = Node {
                x,
                constraint,
                origin: (card.file.clone(), card.line),
            };
            if nodes.insert(nid, node).is_some() {
                return Err(f.error(format!("node {nid} is defined twice")));
            }
        }
    }
    Ok(nodes)
}

/// Reads every `*ELEMENT_SPH` particle of a deck, with its node's constraints and its initial velocity.
pub fn read_sph_particles(deck: &Deck) -> Result<SphParticles> {
    let nodes = read_nodes_table(deck)?;
    let mut out = SphParticles::default();
    let mut seen: HashMap<u64, (PathBuf, usize)> = HashMap::new();
    for kw in deck.find("ELEMENT_SPH") {
        let by_volume = kw.name.contains("_VOLUME");
        if kw.name != "ELEMENT_SPH" && !by_volume {
            return Err(PrepostError::Parse {
                path: kw.file.clone(),
                line: kw.line,
                message: format!(
                    "*{} is not supported (only *ELEMENT_SPH and *ELEMENT_SPH_VOLUME)",
                    kw.name
                ),
            });
        }
        for card in &kw.cards {
            if card.text.trim().is_empty() {
                continue;
            }
            let f = CardFields::new(card, &kw.name, &[8, 8, 16, 8], kw.long, &deck.params);
            let nid = f.id(0, "NID")?;
            let pid = f.id(1, "PID")?;
            let mass = f.real(2, "MASS", 0.0)?;
            if mass == 0.0 {
                return Err(f.error(
                    "MASS is 0 or blank: give the particle's mass, or its volume as a negative number",
                ));
            }
            let nend = f.int(3, "NEND", 0)?;
            if pid <= 0 || pid > u32::MAX as i64 {
                return Err(f.error(format!("PID {pid} must be a positive part id")));
            }
            if nid <= 0 {
                return Err(f.error(format!("node id {nid} must be positive")));
            }
            let spec = if by_volume || mass < 0.0 {
                MassSpec::Volume(mass.abs())
            } else {
                MassSpec::Mass(mass)
            };
            let last = if nend > nid { nend } else { nid };
            if last - nid > 100_000_000 {
                return Err(f.error(format!(
                    "NEND {nend} would generate more than 1e8 particles"
                )));
            }
            for id in nid..=last {
                let node = nodes.get(&id).ok_or_else(|| {
                    f.error(format!("SPH particle {id} has no *NODE with that id"))
                })?;
                if let Some((file, line)) = seen.insert(id as u64, (card.file.clone(), card.line)) {
                    return Err(f.error(format!(
                        "SPH particle {id} is defined twice (first at {}:{line})",
                        file.display()
                    )));
                }
                out.ids.push(id as u64);
                out.parts.push(pid as u32);
                out.x.push(node.x);
                out.mass.push(spec);
                out.constraint.push(node.constraint);
                out.origin.push((card.file.clone(), card.line));
            }
        }
    }
    let index = DeckIndex::new(deck)?;
    out.velocity = initial_velocities(
        deck,
        &index,
        &VelocityTarget {
            ids: &out.ids,
            parts: &out.parts,
            x: &out.x,
        },
    )?;
    Ok(out)
}
