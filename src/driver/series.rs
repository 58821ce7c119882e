//! A restart that continues its run's series in the run's own folder: the frames, the history rows and
//! the HDF5 steps up to the restart time are kept, and the continuation's follow them (frame numbers,
//! `particles.pvd` and `history.csv` go on). What the folder holds after the restart time — a run that
//! went on past the checkpoint — is listed, so that the caller can refuse to replace it unless asked.

use std::path::Path;

use sph_post::summary::RestartRecord;
use sph_post::{History, PostError, Summary};

use super::records::{particle_table, probe_table, wall_table, Kept};
use super::summary::Ledger;
use sph_core::Diagnostics;
use sph_prepost::case::schema::ProbeSpec;

/// The part of an earlier run's series that a continuation keeps.
#[derive(Debug, Default)]
pub struct Continuation {
    /// The `particles.pvd` entries up to the restart time.
    pub(super) frames: Vec<(f64, String)>,
    /// The number of the next frame file.
    pub(super) next_frame: usize,
    /// The HDF5 steps up to the restart time (with the `hdf5` feature; 0 without a `particles.h5`).
    pub(super) h5_steps: usize,
    /// The history rows up to the restart time.
    pub(super) history: History,
    /// The rows of `rigid_walls.csv`, `particles_history.csv` and `probes.csv` up to the restart time.
    pub(super) kept: Kept,
    /// The earlier run's summary, whose books the continuation carries on.
    pub(super) earlier: Option<Summary>,
    /// The restart itself, for the summary.
    pub(super) record: Option<RestartRecord>,
}

/// Whether time `a` is at or before time `t` (to round-off of the output times).
fn at_or_before(a: f64, t: f64) -> bool {
    a <= t + 1e-12 * t.abs().max(f64::MIN_POSITIVE)
}

/// The frame number in a name `particles_NNNNN.vtu`.
fn frame_number(name: &str) -> Option<usize> {
    name.strip_prefix("particles_")?
        .strip_suffix(".vtu")?
        .parse()
        .ok()
}

impl Continuation {
    /// Reads what `dir` holds of a series, to continue it from the state at time `t` read from `file` (a
    /// run of a case with `probes`). Returns the continuation and the names of the files in `dir` that
    /// hold output after `t` (frames the continuation would renumber over, or rows past `t` of
    /// `history.csv`, the other histories or `particles.h5`).
    pub fn read(
        dir: &Path,
        (t, step): (f64, u64),
        file: &Path,
        probes: &[ProbeSpec],
    ) -> Result<(Self, Vec<String>), PostError> {
        let mut c = Continuation {
            record: Some(RestartRecord {
                file: file.display().to_string(),
                time: t,
                step,
            }),
            ..Continuation::default()
        };
        let mut later = Vec::new();
        let pvd = dir.join("particles.pvd");
        if pvd.is_file() {
            for (time, name) in sph_post::pvd::read_pvd(&pvd)? {
                if at_or_before(time, t) {
                    c.next_frame = c.next_frame.max(frame_number(&name).map_or(0, |k| k + 1));
                    c.frames.push((time, name));
                } else {
                    later.push(name);
                }
            }
            c.next_frame = c.next_frame.max(c.frames.len());
        }
        // frame files on disk that the new frames would be written over
        if let Ok(entries) = std::fs::read_dir(dir) {
            for e in entries.flatten() {
                let name = e.file_name().to_string_lossy().to_string();
                if frame_number(&name).is_some_and(|k| k >= c.next_frame) && !later.contains(&name)
                {
                    later.push(name);
                }
            }
        }
        let history = dir.join("history.csv");
        if history.is_file() {
            let all = History::read(&history)?;
            let kept = all.rows.iter().filter(|r| at_or_before(r.time, t)).count();
            if kept < all.rows.len() {
                later.push("history.csv".into());
            }
            c.history.rows = all.rows[..kept].to_vec();
        }
        let kept = &mut c.kept;
        for (name, empty, slot) in [
            ("rigid_walls.csv", wall_table(), &mut kept.walls),
            (
                "particles_history.csv",
                particle_table(),
                &mut kept.followed,
            ),
            ("probes.csv", probe_table(probes), &mut kept.probes),
        ] {
            let path = dir.join(name);
            if path.is_file() {
                let mut table = empty.read_like(&path)?;
                if table.keep_until(t) {
                    later.push(name.into());
                }
                *slot = Some(table);
            }
        }
        #[cfg(feature = "hdf5")]
        {
            let h5 = dir.join("particles.h5");
            if h5.is_file() {
                let steps = sph_post::h5part::steps(&h5)?;
                c.h5_steps = steps.iter().filter(|s| at_or_before(s.1, t)).count();
                if c.h5_steps < steps.len() {
                    later.push("particles.h5".into());
                }
            }
        }
        let summary = dir.join("summary.json");
        if summary.is_file() {
            c.earlier = Summary::read(&summary).ok();
        }
        later.sort();
        Ok((c, later))
    }

    /// Whether the series has frames before the restart. Its continuation then writes no frame at the
    /// restart time: the frames stay those of the output schedule, as in a run that was never stopped (a
    /// run stopped by a signal or a failure wrote its last state as a frame already).
    pub(super) fn has_frames(&self) -> bool {
        !self.frames.is_empty() || self.h5_steps > 0
    }

    /// The series' first state (for the summary's initial energy and momentum), the books carried on
    /// from the earlier run, and the momentum scale so far; `d0` is the restart's state and `mass` the
    /// particles' total mass.
    pub(super) fn opening(&self, d0: &Diagnostics, mass: f64) -> (Diagnostics, Ledger, f64) {
        let first = self.history.rows.first().copied().unwrap_or(*d0);
        let mut ledger = Ledger::resume(&first, d0, mass);
        for r in &self.history.rows {
            ledger.see(r);
        }
        let mut momentum_scale = 0.0;
        if let Some(s) = &self.earlier {
            ledger.work_in = s.energy.work_in;
            ledger.body_impulse = s.momentum.body_impulse;
            momentum_scale = s.momentum.scale;
        }
        (first, ledger, momentum_scale)
    }

    /// The restarts of the series, this one last.
    pub(super) fn restarts(&self) -> Vec<RestartRecord> {
        let mut all = self
            .earlier
            .as_ref()
            .map(|s| s.restarts.clone())
            .unwrap_or_default();
        all.extend(self.record.clone());
        all
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_numbers_are_read_from_their_names() {
        assert_eq!(frame_number("particles_00012.vtu"), Some(12));
        assert_eq!(frame_number("particles_x.vtu"), None);
        assert_eq!(frame_number("history.csv"), None);
        assert!(at_or_before(0.1 + 0.2, 0.3));
        assert!(!at_or_before(0.31, 0.3));
    }
}
