//! `summary.json`: what a run did, for people and scripts (the contract of the project's DESIGN).

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::atomic::write_bytes;
use crate::error::{PostError, Result};

/// Initial and final energy, the energy put in from outside, and the drift against a stated scale.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct EnergySummary {
    /// Total energy (kinetic + internal + potential) at the start.
    pub initial: f64,
    /// Total energy at the end.
    pub r#final: f64,
    /// Energy put in by a body force that changes in time (a ramped gravity: ∫ −ġ·Σ m x dt); 0 for a
    /// constant one, whose work is already the change of the potential energy.
    #[serde(default)]
    pub work_in: f64,
    /// The scale of the drift: the energy the run was given, |kinetic| + |internal| + |potential| at the
    /// series' start plus |work_in|; where that is 0, the largest |kinetic| + |internal| + |potential|
    /// seen. It is 0 only for a run where nothing moves.
    #[serde(default)]
    pub scale: f64,
    /// (final − initial − work_in) / scale: the energy the scheme made or lost, as a fraction of what the
    /// run was given, so that a blow-up reads as one (0 when the scale is 0).
    pub relative_drift: f64,
}

/// Initial and final linear momentum, what the body force gave, and the change no boundary explains.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct MomentumSummary {
    /// Σ m v at the start.
    pub initial: [f64; 3],
    /// Σ m v at the end.
    pub r#final: [f64; 3],
    /// The largest Σ m |v| at the start or the end, the scale of `relative_change`.
    #[serde(default)]
    pub scale: f64,
    /// ∫ Σ m g dt: the impulse of the body force.
    #[serde(default)]
    pub body_impulse: [f64; 3],
    /// How many directions no symmetry plane or rigid wall pushes along (the dimension less the rank of
    /// their normals): the directions in which momentum must be conserved.
    #[serde(default)]
    pub free_directions: usize,
    /// |final − initial − body_impulse| in those directions / the momentum scale, the largest Σ m |v| at
    /// the start or the end; `null` when boundaries push along every direction (the change is then their
    /// impulse, not an error).
    pub relative_change: Option<f64>,
}

/// A restart of the series: the state it continued from.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct RestartRecord {
    /// The restart file, as given.
    pub file: String,
    /// Its time.
    pub time: f64,
    /// Its step number.
    pub step: u64,
}

/// Contents of `summary.json`.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct Summary {
    /// `completed`, `failed`, or `interrupted`.
    pub status: String,
    /// Why the run stopped, if not completed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub error: Option<String>,
    /// Case title.
    pub title: String,
    /// The step number reached (counted from the start of the series, restarts included).
    pub steps: u64,
    /// Simulated time reached.
    pub end_time: f64,
    /// Wall-clock seconds of this invocation's run loop.
    pub wall_seconds: f64,
    /// particles × the steps this invocation took / its wall seconds.
    pub particle_steps_per_second: f64,
    /// Number of real particles.
    pub particles: usize,
    /// Threads the steps ran on: 1 when every step was too small to split (see sph-core's
    /// `Simulation::parallel_steps`), else the size of the thread pool.
    pub threads: usize,
    /// Energies.
    pub energy: EnergySummary,
    /// Momentum.
    pub momentum: MomentumSummary,
    /// The restarts the series went through, oldest first.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub restarts: Vec<RestartRecord>,
    /// Warnings raised while building and running the case.
    pub warnings: Vec<String>,
    /// Output files written (relative to the run folder).
    pub outputs: Vec<String>,
    /// Seconds per solver phase.
    pub phase_seconds: std::collections::BTreeMap<String, f64>,
    /// FNV-1a hash of the resolved case, hex.
    pub case_hash: String,
    /// The sph version.
    pub version: String,
}

impl Summary {
    /// Writes the summary as pretty JSON, atomically.
    pub fn write(&self, path: &Path) -> Result<()> {
        let text = serde_json::to_string_pretty(self).map_err(|e| PostError::Json {
            path: path.to_path_buf(),
            source: e,
        })?;
        write_bytes(path, format!("{text}\n").as_bytes())
    }

    /// Reads a summary back.
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| PostError::io(path, e))?;
        serde_json::from_str(&text).map_err(|e| PostError::Json {
            path: path.to_path_buf(),
            source: e,
        })
    }
}

/// 64-bit FNV-1a of some bytes, as 16 hex digits (the case hash).
pub fn fnv1a_hex(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf29ce484222325;
    for &b in bytes {
        h ^= b as u64;
        h = h.wrapping_mul(0x100000001b3);
    }
    format!("{h:016x}")
}
