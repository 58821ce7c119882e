//! The run's histories besides `history.csv`, recorded at the history interval and written with every
//! output: `rigid_walls.csv` (the force and impulse each rigid wall takes, LS-DYNA's RWFORC in spirit),
//! `particles_history.csv` (the state of the particles `output.history_particles` names, LS-DYNA's
//! `*DATABASE_HISTORY_NODE`) and `probes.csv` (the fields at `output.probes`' points and the free surface
//! along their lines, DualSPHysics' gauges in spirit).

use std::path::Path;

use sph_core::{Simulation, Vector};
use sph_post::table::Table;
use sph_post::PostError;
use sph_prepost::case::schema::{ProbeSpec, PROBE_FIELDS};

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

/// The columns of one probe's field: `NAME:FIELD`, with `_x`, `_y`, `_z` for the velocity and the six
/// components for the stress.
fn field_columns(name: &str, field: &str) -> Vec<String> {
    let parts: &[&str] = match field {
        "velocity" => &["velocity_x", "velocity_y", "velocity_z"],
        "stress" => &[
            "stress_xx",
            "stress_yy",
            "stress_zz",
            "stress_xy",
            "stress_yz",
            "stress_xz",
        ],
        other => return vec![format!("{name}:{other}")],
    };
    parts.iter().map(|p| format!("{name}:{p}")).collect()
}

/// The fields a point probe reads.
fn probe_fields(p: &ProbeSpec) -> Vec<String> {
    p.fields
        .clone()
        .unwrap_or_else(|| PROBE_FIELDS.iter().map(|f| f.to_string()).collect())
}

/// An empty `probes.csv` for `probes`: `time, step`, then each point probe's fields and each line probe's
/// `NAME:height`.
pub(crate) fn probe_table(probes: &[ProbeSpec]) -> Table {
    let mut columns = vec!["time".to_string(), "step".to_string()];
    for p in probes {
        if p.line.is_some() {
            columns.push(format!("{}:height", p.name));
        } else {
            for f in probe_fields(p) {
                columns.extend(field_columns(&p.name, &f));
            }
        }
    }
    let names: Vec<&str> = columns.iter().map(String::as_str).collect();
    Table::new(&names, &["step"])
}

/// A case's point as a solver vector (its first D coordinates).
fn point<const D: usize>(v: &[f64]) -> Vector<D> {
    Vector::<D>::from_fn(|a, _| v.get(a).copied().unwrap_or(0.0))
}

/// The values of point probe `p` at the state of `probes` (NaN where no particle reaches).
fn probe_values<const D: usize>(
    probes: &sph_core::simulation::Probes<'_, D, sph_core::CubicSpline>,
    p: &ProbeSpec,
    row: &mut Vec<f64>,
) {
    let fields = probe_fields(p);
    let sample = probes.sample(&point::<D>(p.point.as_deref().unwrap_or_default()));
    for f in &fields {
        let Some(s) = sample else {
            row.extend(std::iter::repeat_n(f64::NAN, field_columns("", f).len()));
            continue;
        };
        match f.as_str() {
            "velocity" => row.extend(padded(&s.velocity)),
            "stress" => {
                let t = sph_core::solid::stress3(&s.deviatoric_stress, s.pressure);
                row.extend([t[0][0], t[1][1], t[2][2], t[0][1], t[1][2], t[0][2]]);
            }
            "density" => row.push(s.density),
            "pressure" => row.push(s.pressure),
            "internal_energy" => row.push(s.internal_energy),
            "plastic_strain" => row.push(s.plastic_strain),
            _ => row.push(s.temperature),
        }
    }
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
    probes: Option<(Vec<ProbeSpec>, Table)>,
}

/// The rows a restart keeps of each record (`None`: the file was not there).
#[derive(Debug, Default, Clone)]
pub(super) struct Kept {
    pub(super) walls: Option<Table>,
    pub(super) followed: Option<Table>,
    pub(super) probes: Option<Table>,
}

fn padded<const D: usize>(v: &sph_core::Vector<D>) -> [f64; 3] {
    std::array::from_fn(|a| if a < D { v[a] } else { 0.0 })
}

impl Records {
    /// The records of `sim` with the particles `ids` and the `probes`, after the rows a restart keeps.
    pub(super) fn create<const D: usize>(
        sim: &Simulation<D>,
        (ids, probes): (&[u64], &[ProbeSpec]),
        kept: Kept,
    ) -> Self {
        let has_walls = sim.model().planes.iter().any(|p| p.wall);
        Self {
            walls: has_walls.then(|| kept.walls.unwrap_or_else(wall_table)),
            particles: (!ids.is_empty()).then(|| Followed {
                ids: ids.to_vec(),
                at: vec![usize::MAX; ids.len()],
                table: kept.followed.unwrap_or_else(particle_table),
            }),
            probes: (!probes.is_empty()).then(|| {
                let table = kept.probes.unwrap_or_else(|| probe_table(probes));
                (probes.to_vec(), table)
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
        if let Some((specs, table)) = self.probes.as_mut() {
            let probes = sim.probes();
            let mut row = vec![t, step];
            for p in specs.iter() {
                match &p.line {
                    Some(l) => row.push(
                        probes
                            .surface_along(&point::<D>(&l.from), &point::<D>(&l.to))
                            .unwrap_or(f64::NAN),
                    ),
                    None => probe_values(&probes, p, &mut row),
                }
            }
            table.push(row);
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
        if let Some((_, table)) = &self.probes {
            table.write(&dir.join("probes.csv"))?;
        }
        Ok(())
    }

    /// The last write, with the plots; the names of the files.
    pub(super) fn finish(
        &self,
        dir: &Path,
        title: &str,
        (labels, units): (&sph_post::plot::Labels, Option<sph_prepost::case::Units>),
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
        if let Some((_, table)) = &self.probes {
            sph_post::plot::write_probes_png(
                &dir.join("probes.png"),
                table,
                title,
                labels,
                &|f| super::field_label(f, units),
            )?;
            out.extend(["probes.csv".to_string(), "probes.png".to_string()]);
        }
        Ok(out)
    }
}
