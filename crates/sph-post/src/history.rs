//! `history.csv`: one line per recorded step with the global diagnostics. Kept in memory and rewritten
//! atomically at every output, so the file on disk is always complete.

use std::io::Write;
use std::path::Path;

use sph_core::Diagnostics;

use crate::atomic::write_atomic;
use crate::error::Result;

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
