//! Reading SPH particles from a deck: `*ELEMENT_SPH[_VOLUME]` (NID I8 | PID I8 | MASS E16 | NEND I8) placed
//! at the coordinates of their `*NODE` (NID I8 | X Y Z E16 | TC RC I8; 20-column fields in long format).
//! `*NODE` may come before or after the elements. MASS < 0, or any MASS with `_VOLUME`, is a volume: the
//! mass is then volume × the density of the part's material, which the caller supplies. NEND > NID makes
//! the particles NID..=NEND with the same PID and MASS.

use std::collections::HashMap;
use std::path::PathBuf;

use super::deck::{Card, Deck};
use super::fields::{parse_int, parse_real, split_fields};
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
        }
        Ok(set)
    }
}

fn err(card: &Card, message: String) -> PrepostError {
    PrepostError::Parse {
        path: card.file.clone(),
        line: card.line,
        message,
    }
}

fn real(card: &Card, f: &str, what: &str) -> Result<Option<f64>> {
    parse_real(f).map_err(|m| err(card, format!("{what}: {m}")))
}

fn int(card: &Card, f: &str, what: &str) -> Result<Option<i64>> {
    parse_int(f).map_err(|m| err(card, format!("{what}: {m}")))
}

/// Nodes by id: position and where the node card is (file, line).
pub type NodeTable = HashMap<i64, ([f64; 3], (PathBuf, usize))>;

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
            let f = split_fields(&card.text, &[8, 16, 16, 16, 8, 8], kw.long);
            let nid = int(card, f[0], "NID")?.ok_or_else(|| err(card, "NID is blank".into()))?;
            let mut x = [0.0; 3];
            for a in 0..3 {
                x[a] = real(card, f[1 + a], ["X", "Y", "Z"][a])?.unwrap_or(0.0);
            }
            if nodes
                .insert(nid, (x, (card.file.clone(), card.line)))
                .is_some()
            {
                return Err(err(card, format!("node {nid} is defined twice")));
            }
        }
    }
    Ok(nodes)
}

/// Reads every `*ELEMENT_SPH` particle of a deck.
pub fn read_sph_particles(deck: &Deck) -> Result<SphParticles> {
    let nodes = read_nodes_table(deck)?;
    let mut out = SphParticles::default();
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
            let f = split_fields(&card.text, &[8, 8, 16, 8], kw.long);
            let nid = int(card, f[0], "NID")?.ok_or_else(|| err(card, "NID is blank".into()))?;
            let pid = int(card, f[1], "PID")?.ok_or_else(|| err(card, "PID is blank".into()))?;
            let mass = real(card, f[2], "MASS")?.unwrap_or(0.0);
            let nend = int(card, f[3], "NEND")?.unwrap_or(0);
            if pid <= 0 || pid > u32::MAX as i64 {
                return Err(err(card, format!("PID {pid} must be a positive part id")));
            }
            let spec = if by_volume || mass < 0.0 {
                MassSpec::Volume(mass.abs())
            } else {
                MassSpec::Mass(mass)
            };
            let last = if nend > nid { nend } else { nid };
            if last - nid > 100_000_000 {
                return Err(err(
                    card,
                    format!("NEND {nend} would generate more than 1e8 particles"),
                ));
            }
            for id in nid..=last {
                let (x, _) = nodes.get(&id).ok_or_else(|| {
                    err(card, format!("SPH particle {id} has no *NODE with that id"))
                })?;
                if id <= 0 {
                    return Err(err(card, format!("node id {id} must be positive")));
                }
                out.ids.push(id as u64);
                out.parts.push(pid as u32);
                out.x.push(*x);
                out.mass.push(spec);
                out.origin.push((card.file.clone(), card.line));
            }
        }
    }
    Ok(out)
}
