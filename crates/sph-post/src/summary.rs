//! `summary.json`: what a run did, for people and scripts (the contract of the project's DESIGN).

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::atomic::write_bytes;
use crate::error::{PostError, Result};

/// Initial and final energy with the relative drift (final − initial) / |initial|.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct EnergySummary {
    /// Total energy (kinetic + internal + potential) at the start.
    pub initial: f64,
    /// Total energy at the end.
    pub r#final: f64,
    /// (final − initial) / E_scale, E_scale the largest |kinetic| + |internal| + |potential| of the run
    /// (= |initial| when all energies are positive and start largest).
    pub relative_drift: f64,
}

/// Initial and final linear momentum.
#[derive(Debug, Clone, Serialize, Deserialize, PartialEq)]
pub struct MomentumSummary {
    /// Σ m v at the start.
    pub initial: [f64; 3],
    /// Σ m v at the end.
    pub r#final: [f64; 3],
    /// |final − initial| / max(Σ m |v| at the start, tiny).
    pub relative_change: f64,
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
    /// Time steps taken.
    pub steps: u64,
    /// Simulated time reached.
    pub end_time: f64,
    /// Wall-clock seconds of the run loop.
    pub wall_seconds: f64,
    /// particles × steps / wall seconds.
    pub particle_steps_per_second: f64,
    /// Number of real particles.
    pub particles: usize,
    /// Rayon threads used.
    pub threads: usize,
    /// Energies.
    pub energy: EnergySummary,
    /// Momentum.
    pub momentum: MomentumSummary,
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
