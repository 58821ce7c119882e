//! The run's histories besides `history.csv`, recorded at the history interval and written with every
//! output: `rigid_walls.csv` (the force and impulse each rigid wall takes, LS-DYNA's RWFORC in spirit) and
//! `particles_history.csv` (the state of the particles `output.history_particles` names, LS-DYNA's
//! `*DATABASE_HISTORY_NODE`).

use std::path::Path;

use sph_core::Simulation;
use sph_post::table::Table;
use sph_post::PostError;

/// `rigid_walls.csv`: per history time and wall (numbered 1, 2, … in the order of the case's boundaries),
/// the force the body exerts on the wall, its normal part (positive while the body presses on it) and
/// tangential size, and the impulse the wall has taken since the start, with its normal part.
pub(crate) const WALL_COLUMNS: [&str; 12] = [
    "time",
    "step",
    "wall",
    "force_x",
    "force_y",
    "force_z",
    "normal_force",
    "tangential_force",
    "impulse_x",
    "impulse_y",
    "impulse_z",
    "normal_impulse",
];

/// `particles_history.csv`: per history time and asked-for particle, its state (the stress is the Cauchy
/// stress −p I + S in VTK's order, as in the frames).
pub(crate) const PARTICLE_COLUMNS: [&str; 20] = [
    "time",
    "step",
    "id",
    "x",
    "y",
    "z",
    "velocity_x",
    "velocity_y",
    "velocity_z",
    "density",
    "pressure",
    "internal_energy",
    "stress_xx",
    "stress_yy",
    "stress_zz",
    "stress_xy",
    "stress_yz",
    "stress_xz",
    "plastic_strain",
    "temperature",
];

/// An empty `rigid_walls.csv`.
pub(crate) fn wall_table() -> Table {
    Table::new(&WALL_COLUMNS, &["step", "wall"])
}

/// An empty `particles_history.csv`.
pub(crate) fn particle_table() -> Table {
    Table::new(&PARTICLE_COLUMNS, &["step", "id"])
}

/// The particles a run follows: their ids as asked, where each was found last (the solver reorders its
/// particles), and their rows.
struct Followed {
    ids: Vec<u64>,
    at: Vec<usize>,
    table: Table,
}

/// What a run records besides `history.csv`.
pub(super) struct Records {
    walls: Option<Table>,
    particles: Option<Followed>,
}

fn padded<const D: usize>(v: &sph_core::Vector<D>) -> [f64; 3] {
    std::array::from_fn(|a| if a < D { v[a] } else { 0.0 })
}

impl Records {
    /// The records of `sim` with the particles `ids`, after the rows a restart keeps (`walls`, `followed`).
    pub(super) fn create<const D: usize>(
        sim: &Simulation<D>,
        ids: &[u64],
        walls: Option<Table>,
        followed: Option<Table>,
    ) -> Self {
        let has_walls = sim.model().planes.iter().any(|p| p.wall);
        Self {
            walls: has_walls.then(|| walls.unwrap_or_else(wall_table)),
            particles: (!ids.is_empty()).then(|| Followed {
                ids: ids.to_vec(),
                at: vec![usize::MAX; ids.len()],
                table: followed.unwrap_or_else(particle_table),
            }),
        }
    }

    /// Records the current state of `sim`.
    pub(super) fn record<const D: usize>(&mut self, sim: &Simulation<D>) {
        let (t, step) = (sim.time(), sim.step_count() as f64);
        if let Some(table) = self.walls.as_mut() {
            for (k, load) in sim.wall_loads().iter().enumerate() {
                let (f, j) = (padded(&load.force), padded(&load.impulse));
                let normal_impulse = -load.impulse.dot(&load.normal);
                table.push(vec![
                    t,
                    step,
                    (k + 1) as f64,
                    f[0],
                    f[1],
                    f[2],
                    load.normal_force(),
                    load.tangential_force(),
                    j[0],
                    j[1],
                    j[2],
                    normal_impulse,
                ]);
            }
        }
        if let Some(f) = self.particles.as_mut() {
            let p = sim.particles();
            let n = sim.n_particles();
            // the solver sorts its particles by cell: look again for those that moved in memory
            if f.at
                .iter()
                .zip(&f.ids)
                .any(|(&i, &id)| i >= n || p.id[i] != id)
            {
                for (slot, &id) in f.at.iter_mut().zip(&f.ids) {
                    *slot = (0..n).find(|&i| p.id[i] == id).unwrap_or(usize::MAX);
                }
            }
            for (&i, &id) in f.at.iter().zip(&f.ids) {
                if i >= n {
                    continue;
                }
                let (x, v) = (padded(&p.x[i]), padded(&p.v[i]));
                let s = sph_core::solid::stress3(&p.deviatoric_stress(i), p.p[i]);
                f.table.push(vec![
                    t,
                    step,
                    id as f64,
                    x[0],
                    x[1],
                    x[2],
                    v[0],
                    v[1],
                    v[2],
                    p.rho[i],
                    p.p[i],
                    p.e[i],
                    s[0][0],
                    s[1][1],
                    s[2][2],
                    s[0][1],
                    s[1][2],
                    s[0][2],
                    p.eps_p[i],
                    p.temperature[i],
                ]);
            }
        }
    }

    /// Writes the records into `dir`.
    pub(super) fn write(&self, dir: &Path) -> Result<(), PostError> {
        if let Some(table) = &self.walls {
            table.write(&dir.join("rigid_walls.csv"))?;
        }
        if let Some(f) = &self.particles {
            f.table.write(&dir.join("particles_history.csv"))?;
        }
        Ok(())
    }

    /// The last write, with the plots; the names of the files.
    pub(super) fn finish(
        &self,
        dir: &Path,
        title: &str,
        labels: &sph_post::plot::Labels,
    ) -> Result<Vec<String>, PostError> {
        self.write(dir)?;
        let mut out = Vec::new();
        if let Some(table) = &self.walls {
            sph_post::plot::write_walls_png(&dir.join("rigid_walls.png"), table, title, labels)?;
            out.extend(["rigid_walls.csv".to_string(), "rigid_walls.png".to_string()]);
        }
        if self.particles.is_some() {
            out.push("particles_history.csv".into());
        }
        Ok(out)
    }
}
