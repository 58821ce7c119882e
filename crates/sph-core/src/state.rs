//! The complete state of a running simulation, for restarts and checkpoints.
//!
//! The leapfrog step of [`crate::Simulation`] starts from the rates evaluated at the *predicted* state of the
//! previous step, so the particle fields alone do not determine the next step: a [`State`] also carries those
//! rates, the next time step, the time and step count, and the particle order the next cell sort will apply.
//! Resuming from a state therefore continues bit for bit as if the run had never stopped.
//!
//! This crate does no I/O: [`State::columns`] flattens the state into named, typed columns and
//! [`State::from_columns`] rebuilds it, checking every name, type and length, so that any file format (the
//! HDF5 restart groups, the project's own binary state file) stores it without knowing the solver's types.

use crate::error::{CoreError, Result};
use crate::packed::SymTensors;
use crate::particles::Particles;
use crate::types::{Tensor, Vector};

/// One column of a flattened state: `count × components` values, row-major.
#[derive(Debug, Clone, PartialEq)]
pub enum ColumnData {
    /// Floating-point values with `components` per particle.
    F64 {
        /// Values per particle.
        components: usize,
        /// `count × components` values.
        data: Vec<f64>,
    },
    /// Unsigned 64-bit integers, one per particle.
    U64(Vec<u64>),
    /// Unsigned 32-bit integers, one per particle.
    U32(Vec<u32>),
    /// Bytes (flags), one per particle.
    U8(Vec<u8>),
}

impl ColumnData {
    /// Number of rows (particles).
    pub fn rows(&self) -> usize {
        match self {
            ColumnData::F64 { components, data } => data.len() / (*components).max(1),
            ColumnData::U64(v) => v.len(),
            ColumnData::U32(v) => v.len(),
            ColumnData::U8(v) => v.len(),
        }
    }

    /// A short name of the type, for error messages and file headers.
    pub fn kind(&self) -> &'static str {
        match self {
            ColumnData::F64 { .. } => "f64",
            ColumnData::U64(_) => "u64",
            ColumnData::U32(_) => "u32",
            ColumnData::U8(_) => "u8",
        }
    }
}

/// A named column.
#[derive(Debug, Clone, PartialEq)]
pub struct Column {
    /// The column's name (stable across versions of the file formats).
    pub name: String,
    /// Its values.
    pub data: ColumnData,
}

/// The per-particle rates of the last evaluation (at the predicted state of the last step).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Rates<const D: usize> {
    /// Acceleration dv/dt, including gravity.
    pub acceleration: Vec<Vector<D>>,
    /// dρ/dt.
    pub density: Vec<f64>,
    /// de/dt (specific internal energy).
    pub energy: Vec<f64>,
    /// ∇·v (drives the smoothing-length law).
    pub velocity_divergence: Vec<f64>,
    /// Largest |μᵢⱼ| of the artificial viscosity (enters the time step).
    pub mu_max: Vec<f64>,
    /// dS/dt, the Jaumann-rate update of the deviatoric stress (solids).
    pub stress: Vec<Tensor<D>>,
    /// dα/dt, the rotation of the back stress (kinematic hardening).
    pub back_stress: Vec<Tensor<D>>,
    /// The effective strain rate (rate-dependent yield).
    pub strain_rate: Vec<f64>,
}

/// Everything needed to continue a run exactly.
#[derive(Debug, Clone, PartialEq)]
pub struct State<const D: usize> {
    /// The real particles (no ghosts), in the solver's current memory order.
    pub particles: Particles<D>,
    /// Their rates from the last evaluation.
    pub rates: Rates<D>,
    /// The order (indices into `particles`) the next cell sort will apply; empty for none.
    pub next_order: Vec<u32>,
    /// Time.
    pub time: f64,
    /// Steps taken.
    pub step: u64,
    /// The time step of the next step.
    pub dt: f64,
    /// The positions and smoothing lengths of `particles` when the solver's neighbour lists (with their
    /// Verlet skin) were last built; empty for none. A resumed run rebuilds the same lists from them.
    pub list_x: Vec<Vector<D>>,
    /// See `list_x`.
    pub list_h: Vec<f64>,
    /// Per plane of the model (zero for symmetry planes): the force each rigid wall took at the last
    /// evaluation, and its impulse so far; empty for none (states written before the solver kept them).
    pub wall_force: Vec<Vector<D>>,
    /// See `wall_force`.
    pub wall_impulse: Vec<Vector<D>>,
}

fn f64_col(name: &str, components: usize, data: Vec<f64>) -> Column {
    Column {
        name: name.into(),
        data: ColumnData::F64 { components, data },
    }
}

fn vectors<const D: usize>(v: &[Vector<D>]) -> Vec<f64> {
    v.iter().flat_map(|x| x.iter().copied()).collect()
}

fn tensors<const D: usize>(v: impl IntoIterator<Item = Tensor<D>>) -> Vec<f64> {
    // row-major: component (a, b) at a·D + b
    v.into_iter()
        .flat_map(|t| (0..D * D).map(move |k| t[(k / D, k % D)]))
        .collect()
}

/// Symmetric tensors, packed (their upper triangles); none when every entry is +0 (as a state of particles
/// that carry none writes them), which is what an empty array stands for.
fn packed<const D: usize>(ts: Vec<Tensor<D>>) -> SymTensors<D> {
    let mut out = SymTensors::new();
    if ts.iter().any(|t| t.iter().any(|x| x.to_bits() != 0)) {
        out.extend_from(&ts);
    }
    out
}

impl<const D: usize> State<D> {
    /// The state as named columns (the rates prefixed `rate_`). Scalars (time, step, dt) are not columns.
    pub fn columns(&self) -> Vec<Column> {
        let p = &self.particles;
        let r = &self.rates;
        vec![
            Column {
                name: "id".into(),
                data: ColumnData::U64(p.id.clone()),
            },
            Column {
                name: "part".into(),
                data: ColumnData::U64(p.part.iter().map(|&k| k as u64).collect()),
            },
            f64_col("x", D, vectors(&p.x)),
            f64_col("v", D, vectors(&p.v)),
            f64_col("mass", 1, p.mass.clone()),
            f64_col("rho", 1, p.rho.clone()),
            f64_col("e", 1, p.e.clone()),
            f64_col("h", 1, p.h.clone()),
            f64_col("h0", 1, p.h0.clone()),
            f64_col("p", 1, p.p.clone()),
            f64_col("c", 1, p.c.clone()),
            f64_col(
                "s",
                D * D,
                tensors((0..p.len()).map(|i| p.deviatoric_stress(i))),
            ),
            f64_col(
                "alpha",
                D * D,
                tensors((0..p.len()).map(|i| p.back_stress(i))),
            ),
            f64_col("eps_p", 1, p.eps_p.clone()),
            f64_col("temperature", 1, p.temperature.clone()),
            f64_col("damage", 1, p.damage.clone()),
            Column {
                name: "failed".into(),
                data: ColumnData::U8(p.failed.iter().map(|&a| a as u8).collect()),
            },
            Column {
                name: "constraint".into(),
                data: ColumnData::U8(p.constraint.clone()),
            },
            Column {
                name: "active".into(),
                data: ColumnData::U8(p.active.iter().map(|&a| a as u8).collect()),
            },
            Column {
                name: "neighbours".into(),
                data: ColumnData::U32(p.neighbours.clone()),
            },
            f64_col("rate_a", D, vectors(&r.acceleration)),
            f64_col("rate_rho", 1, r.density.clone()),
            f64_col("rate_e", 1, r.energy.clone()),
            f64_col("rate_div_v", 1, r.velocity_divergence.clone()),
            f64_col("rate_mu_max", 1, r.mu_max.clone()),
            f64_col("rate_s", D * D, tensors(r.stress.iter().copied())),
            f64_col("rate_alpha", D * D, tensors(r.back_stress.iter().copied())),
            f64_col("rate_eps", 1, r.strain_rate.clone()),
            Column {
                name: "next_order".into(),
                data: ColumnData::U32(self.next_order.clone()),
            },
            f64_col("list_x", D, vectors(&self.list_x)),
            f64_col("list_h", 1, self.list_h.clone()),
            f64_col("wall_force", D, vectors(&self.wall_force)),
            f64_col("wall_impulse", D, vectors(&self.wall_impulse)),
        ]
    }

    /// Rebuilds a state from columns; every column of [`State::columns`] must be present with its type,
    /// component count and the particle count of `id` (`next_order` may be empty; `list_x` and `list_h` may be
    /// empty or missing, as in states written before the solver kept them).
    pub fn from_columns(time: f64, step: u64, dt: f64, columns: &[Column]) -> Result<Self> {
        let r = ColumnReader::new(columns)?;
        let n = r.n;
        let particles = Particles {
            id: r.u64s("id")?,
            part: r
                .u64s("part")?
                .into_iter()
                .map(|k| usize::try_from(k).unwrap_or(usize::MAX))
                .collect(),
            x: r.vectors("x")?,
            v: r.vectors("v")?,
            mass: r.f64s("mass", 1)?,
            rho: r.f64s("rho", 1)?,
            e: r.f64s("e", 1)?,
            h: r.f64s("h", 1)?,
            h0: r.f64s("h0", 1)?,
            p: r.f64s("p", 1)?,
            c: r.f64s("c", 1)?,
            s: packed(r.tensors("s")?),
            alpha: packed(r.tensors("alpha")?),
            eps_p: r.f64s("eps_p", 1)?,
            temperature: r.f64s("temperature", 1)?,
            // states written before Johnson–Cook damage existed have none: no damage
            damage: if columns.iter().any(|c| c.name == "damage") {
                r.f64s("damage", 1)?
            } else {
                vec![0.0; n]
            },
            failed: r.u8s("failed")?.into_iter().map(|a| a != 0).collect(),
            constraint: r.u8s("constraint")?,
            active: r.u8s("active")?.into_iter().map(|a| a != 0).collect(),
            neighbours: r.u32s("neighbours", n)?,
        };
        let rates = Rates {
            acceleration: r.vectors("rate_a")?,
            density: r.f64s("rate_rho", 1)?,
            energy: r.f64s("rate_e", 1)?,
            velocity_divergence: r.f64s("rate_div_v", 1)?,
            mu_max: r.f64s("rate_mu_max", 1)?,
            stress: r.tensors("rate_s")?,
            back_stress: r.tensors("rate_alpha")?,
            strain_rate: r.f64s("rate_eps", 1)?,
        };
        let next_order = r.next_order()?;
        // the positions the neighbour lists were built at: both with n rows, or none
        let list_x: Vec<Vector<D>> = r
            .optional("list_x", D)?
            .chunks_exact(D)
            .map(Vector::<D>::from_column_slice)
            .collect();
        let list_h = r.optional("list_h", 1)?;
        if list_x.len() != list_h.len() {
            return Err(bad(format!(
                "columns `list_x` and `list_h` have {} and {} rows, expected the same",
                list_x.len(),
                list_h.len()
            )));
        }
        let (wall_force, wall_impulse) = (r.per_plane("wall_force")?, r.per_plane("wall_impulse")?);
        if wall_force.len() != wall_impulse.len() {
            return Err(bad(format!(
                "columns `wall_force` and `wall_impulse` have {} and {} rows, expected the same",
                wall_force.len(),
                wall_impulse.len()
            )));
        }
        if !(time.is_finite() && dt.is_finite() && dt > 0.0) {
            return Err(bad(format!(
                "time {time} and time step {dt} must be finite, the step positive"
            )));
        }
        Ok(Self {
            particles,
            rates,
            next_order,
            time,
            step,
            dt,
            list_x,
            list_h,
            wall_force,
            wall_impulse,
        })
    }
}

/// Reads the columns of a state by name, each checked for its type, components and rows (`n`, those of
/// `id`).
struct ColumnReader<'a> {
    columns: &'a [Column],
    n: usize,
}

impl<'a> ColumnReader<'a> {
    fn new(columns: &'a [Column]) -> Result<Self> {
        let mut r = Self { columns, n: 0 };
        r.n = match r.find("id")? {
            ColumnData::U64(v) => v.len(),
            other => {
                return Err(bad(format!(
                    "column `id` is {}, expected u64",
                    other.kind()
                )))
            }
        };
        Ok(r)
    }

    fn find(&self, name: &str) -> Result<&'a ColumnData> {
        self.lookup(name)
            .ok_or_else(|| bad(format!("column `{name}` is missing")))
    }

    /// The column `name`, if the state has it.
    fn lookup(&self, name: &str) -> Option<&'a ColumnData> {
        self.columns
            .iter()
            .find(|c| c.name == name)
            .map(|c| &c.data)
    }

    fn f64s(&self, name: &str, components: usize) -> Result<Vec<f64>> {
        let n = self.n;
        match self.find(name)? {
            ColumnData::F64 {
                components: c,
                data,
            } if *c == components => {
                if data.len() != n * components {
                    Err(bad(format!(
                        "column `{name}` has {} values, expected {}",
                        data.len(),
                        n * components
                    )))
                } else {
                    Ok(data.clone())
                }
            }
            ColumnData::F64 { components: c, .. } => Err(bad(format!(
                "column `{name}` has {c} components, expected {components} (a state of another dimension?)"
            ))),
            other => Err(bad(format!(
                "column `{name}` is {}, expected f64",
                other.kind()
            ))),
        }
    }

    fn u64s(&self, name: &str) -> Result<Vec<u64>> {
        match self.find(name)? {
            ColumnData::U64(v) => rows(name, v, self.n),
            other => Err(bad(format!(
                "column `{name}` is {}, expected u64",
                other.kind()
            ))),
        }
    }

    fn u32s(&self, name: &str, len: usize) -> Result<Vec<u32>> {
        match self.find(name)? {
            ColumnData::U32(v) => rows(name, v, len),
            other => Err(bad(format!(
                "column `{name}` is {}, expected u32",
                other.kind()
            ))),
        }
    }

    fn u8s(&self, name: &str) -> Result<Vec<u8>> {
        match self.find(name)? {
            ColumnData::U8(v) => rows(name, v, self.n),
            other => Err(bad(format!(
                "column `{name}` is {}, expected u8",
                other.kind()
            ))),
        }
    }

    fn vectors<const D: usize>(&self, name: &str) -> Result<Vec<Vector<D>>> {
        Ok(self
            .f64s(name, D)?
            .chunks_exact(D)
            .map(Vector::<D>::from_column_slice)
            .collect())
    }

    fn tensors<const D: usize>(&self, name: &str) -> Result<Vec<Tensor<D>>> {
        Ok(self
            .f64s(name, D * D)?
            .chunks_exact(D * D)
            .map(|c| Tensor::<D>::from_fn(|a, b| c[a * D + b]))
            .collect())
    }

    /// A column that may be missing or empty (then empty), else of `n` rows.
    fn optional(&self, name: &str, components: usize) -> Result<Vec<f64>> {
        match self.lookup(name) {
            None => Ok(Vec::new()),
            Some(ColumnData::F64 { data, .. }) if data.is_empty() => Ok(Vec::new()),
            Some(_) => self.f64s(name, components),
        }
    }

    /// Vectors of one row per plane (any number of rows), or none when the column is missing.
    fn per_plane<const D: usize>(&self, name: &str) -> Result<Vec<Vector<D>>> {
        match self.lookup(name) {
            None => Ok(Vec::new()),
            Some(ColumnData::F64 { components, data }) if *components == D => Ok(data
                .chunks_exact(D)
                .map(Vector::<D>::from_column_slice)
                .collect()),
            Some(other) => Err(bad(format!(
                "column `{name}` is {} with {} values per row, expected f64 with {D}",
                other.kind(),
                match other {
                    ColumnData::F64 { components, .. } => *components,
                    _ => 1,
                }
            ))),
        }
    }

    /// The cell order the next sort applies: empty, or a permutation of the `n` particles.
    fn next_order(&self) -> Result<Vec<u32>> {
        let n = self.n;
        let next_order = match self.find("next_order")? {
            ColumnData::U32(v) if v.is_empty() || v.len() == n => v.clone(),
            ColumnData::U32(v) => {
                return Err(bad(format!(
                    "column `next_order` has {} rows, expected 0 or {n}",
                    v.len()
                )))
            }
            other => {
                return Err(bad(format!(
                    "column `next_order` is {}, expected u32",
                    other.kind()
                )))
            }
        };
        if !next_order.is_empty() {
            let mut seen = vec![false; n];
            for &k in &next_order {
                let k = k as usize;
                if k >= n || seen[k] {
                    return Err(bad("column `next_order` is not a permutation".into()));
                }
                seen[k] = true;
            }
        }
        Ok(next_order)
    }
}

/// `v` as a column of `n` rows.
fn rows<T: Clone>(name: &str, v: &[T], n: usize) -> Result<Vec<T>> {
    if v.len() != n {
        return Err(bad(format!(
            "column `{name}` has {} rows, expected {n}",
            v.len()
        )));
    }
    Ok(v.to_vec())
}

fn bad(message: String) -> CoreError {
    CoreError::InvalidParameter {
        what: "restart state".into(),
        message,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> State<2> {
        let mut p = Particles::<2>::new();
        for i in 0..5 {
            p.push(10 + i, 0, Vector::<2>::new(i as f64, 0.5), 1.0, 2.0, 0.3);
        }
        p.s.resize(5);
        for i in 0..5 {
            p.s.set(i, &Tensor::<2>::new(1.0, 2.0, 2.0, i as f64));
        }
        p.active[3] = false;
        let r = Rates {
            acceleration: vec![Vector::<2>::new(0.1, -0.2); 5],
            density: vec![1e-3; 5],
            energy: vec![-2.0; 5],
            velocity_divergence: vec![0.25; 5],
            mu_max: vec![0.0; 5],
            stress: vec![Tensor::<2>::new(1.0, -2.0, -2.0, 0.5); 5],
            back_stress: vec![Tensor::<2>::zeros(); 5],
            strain_rate: vec![3.0; 5],
        };
        State {
            particles: p,
            rates: r,
            next_order: vec![4, 3, 2, 1, 0],
            time: 0.125,
            step: 9,
            dt: 1e-4,
            list_x: (0..5)
                .map(|i| Vector::<2>::new(i as f64 - 0.01, 0.5))
                .collect(),
            list_h: vec![0.3; 5],
            // three planes: more rows than none, fewer than the particles
            wall_force: vec![
                Vector::<2>::new(0.0, -3.5),
                Vector::<2>::zeros(),
                Vector::<2>::new(1.0, 2.0),
            ],
            wall_impulse: vec![
                Vector::<2>::new(0.0, -0.25),
                Vector::<2>::zeros(),
                Vector::<2>::new(1e-3, 0.0),
            ],
        }
    }

    #[test]
    fn columns_round_trip_exactly() {
        let s = sample();
        let back = State::<2>::from_columns(s.time, s.step, s.dt, &s.columns()).unwrap();
        assert_eq!(back, s);
    }

    #[test]
    fn missing_or_mistyped_columns_are_errors() {
        let s = sample();
        let mut cols = s.columns();
        cols.retain(|c| c.name != "h0");
        let e = State::<2>::from_columns(0.0, 0, 1.0, &cols).unwrap_err();
        assert!(e.to_string().contains("`h0` is missing"), "{e}");
        // a 2-D state read as 3-D
        let e = State::<3>::from_columns(0.0, 0, 1.0, &s.columns()).unwrap_err();
        assert!(e.to_string().contains("components"), "{e}");
        let mut cols = s.columns();
        for c in cols.iter_mut() {
            if c.name == "next_order" {
                c.data = ColumnData::U32(vec![0, 0, 1, 2, 3]);
            }
        }
        let e = State::<2>::from_columns(0.0, 0, 1.0, &cols).unwrap_err();
        assert!(e.to_string().contains("permutation"), "{e}");
        let e = State::<2>::from_columns(0.0, 0, 0.0, &s.columns()).unwrap_err();
        assert!(e.to_string().contains("positive"), "{e}");
        // a state written before the lists were kept has no list columns: it reads, with no lists
        let mut cols = s.columns();
        cols.retain(|c| c.name != "list_x" && c.name != "list_h");
        let old = State::<2>::from_columns(s.time, s.step, s.dt, &cols).unwrap();
        assert!(old.list_x.is_empty() && old.list_h.is_empty());
        // nor wall columns: no books, which a resumed run starts at zero
        cols.retain(|c| !c.name.starts_with("wall_"));
        let old = State::<2>::from_columns(s.time, s.step, s.dt, &cols).unwrap();
        assert!(old.wall_force.is_empty() && old.wall_impulse.is_empty());
        let mut cols = s.columns();
        cols.retain(|c| c.name != "wall_impulse");
        let e = State::<2>::from_columns(s.time, s.step, s.dt, &cols).unwrap_err();
        assert!(
            e.to_string().contains("`wall_impulse` have 3 and 0 rows"),
            "{e}"
        );
        // one list column without the other
        let mut cols = s.columns();
        cols.retain(|c| c.name != "list_h");
        let e = State::<2>::from_columns(s.time, s.step, s.dt, &cols).unwrap_err();
        assert!(e.to_string().contains("list_h"), "{e}");
    }
}
