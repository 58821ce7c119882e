//! `history.csv`: one line per recorded step with the global diagnostics. Kept in memory and rewritten
//! atomically at every output, so the file on disk is always complete.

use std::io::Write;
use std::path::Path;

use sph_core::Diagnostics;

use crate::atomic::write_atomic;
use crate::error::{PostError, Result};

/// Column names of `history.csv`.
pub const COLUMNS: &str =
    "time,step,dt,kinetic,internal,potential,total,momentum_x,momentum_y,momentum_z,\
active,rho_min,rho_max,p_min,p_max,v_max";

/// The time history of a run.
#[derive(Debug, Default, Clone)]
pub struct History {
    /// Recorded diagnostics, in time order.
    pub rows: Vec<Diagnostics>,
}

impl History {
    /// Appends a row.
    pub fn record(&mut self, d: Diagnostics) {
        self.rows.push(d);
    }

    /// Reads a `history.csv` written by [`History::write`] (the rows a restart continues).
    pub fn read(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|e| PostError::io(path, e))?;
        let bad = |line: usize, message: String| PostError::Format {
            path: path.to_path_buf(),
            message: format!("line {line}: {message}"),
        };
        let mut lines = text.lines();
        if lines.next().map(str::trim) != Some(COLUMNS) {
            return Err(bad(1, format!("expected the header {COLUMNS}")));
        }
        let mut rows = Vec::new();
        for (k, line) in lines.enumerate() {
            let cells: Vec<&str> = line.split(',').collect();
            if cells.len() != 16 {
                return Err(bad(k + 2, format!("{} values, expected 16", cells.len())));
            }
            let mut v = [0.0; 16];
            for (slot, cell) in v.iter_mut().zip(&cells) {
                *slot = cell
                    .trim()
                    .parse()
                    .map_err(|_| bad(k + 2, format!("'{cell}' is not a number")))?;
            }
            rows.push(Diagnostics {
                time: v[0],
                step: v[1] as u64,
                dt: v[2],
                kinetic: v[3],
                internal: v[4],
                potential: v[5],
                total: v[6],
                momentum: [v[7], v[8], v[9]],
                mass_moment: [0.0; 3],
                spin_moment: 0.0,
                active: v[10] as usize,
                rho_min: v[11],
                rho_max: v[12],
                p_min: v[13],
                p_max: v[14],
                v_max: v[15],
            });
        }
        Ok(Self { rows })
    }

    /// Writes the whole history to `path`.
    pub fn write(&self, path: &Path) -> Result<()> {
        write_atomic(path, |w| {
            writeln!(w, "{COLUMNS}")?;
            for d in &self.rows {
                writeln!(
                    w,
                    "{:e},{},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{:e},{},{:e},{:e},{:e},{:e},{:e}",
                    d.time,
                    d.step,
                    d.dt,
                    d.kinetic,
                    d.internal,
                    d.potential,
                    d.total,
                    d.momentum[0],
                    d.momentum[1],
                    d.momentum[2],
                    d.active,
                    d.rho_min,
                    d.rho_max,
                    d.p_min,
                    d.p_max,
                    d.v_max
                )?;
            }
            Ok(())
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A history reads back as written (every column but the mass moment, which the file does not hold).
    #[test]
    fn a_history_reads_back_what_was_written() {
        let dir = std::env::temp_dir().join(format!("sph-history-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("history.csv");
        let row = |k: u32| Diagnostics {
            time: 0.1 * f64::from(k),
            step: u64::from(k) * 7,
            dt: 1e-3 / 3.0,
            kinetic: 1.0 / 7.0,
            internal: -2.5e-17,
            potential: 3.0,
            total: 3.0 + 1.0 / 7.0,
            momentum: [1.0, -2.0, 1e-300],
            mass_moment: [0.0; 3],
            spin_moment: 0.0,
            active: 12,
            rho_min: 0.9,
            rho_max: 1.1,
            p_min: -5.0,
            p_max: 5.0,
            v_max: 2.0,
        };
        let h = History {
            rows: vec![row(0), row(1), row(2)],
        };
        h.write(&path).unwrap();
        assert_eq!(History::read(&path).unwrap().rows, h.rows);
        std::fs::write(&path, format!("{COLUMNS}\n1,2,3\n")).unwrap();
        let e = History::read(&path).unwrap_err().to_string();
        assert!(e.contains("line 2") && e.contains("3 values"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
