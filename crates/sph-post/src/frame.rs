//! A particle frame: the dimension-free view of one output time that every writer and reader shares.
//!
//! Point data names are the contract of the project's DESIGN: `id`, `part`, `mass`, `density`, `pressure`,
//! `velocity` (3 components, zero-padded in 1-D/2-D), `smoothing_length`, `internal_energy`, `stress`
//! (the Cauchy stress −p I + S, symmetric, 6 components in VTK's order XX, YY, ZZ, XY, YZ, XZ; in 2-D and 1-D
//! with the out-of-plane components of plane and uniaxial strain), `plastic_strain` and `temperature` (only
//! for models with plastic / Johnson–Cook parts), `damage` (only for Johnson–Cook parts with D1–D5),
//! `neighbours`, `active`, and `ghost` when ghosts are written. Fields a model does not have are left out,
//! not written as zeros. Writers take the particles in the order given (the binary writes them in id
//! order).

use sph_core::{Model, Particles, Tensor};

/// The values of one point-data array.
#[derive(Debug, Clone, PartialEq)]
pub enum FieldValues {
    /// 64-bit integers (ids).
    I64(Vec<i64>),
    /// 32-bit integers (part ids, neighbour counts).
    I32(Vec<i32>),
    /// Bytes (flags).
    U8(Vec<u8>),
    /// f64 with `components` values per point.
    F64 {
        /// Components per point.
        components: usize,
        /// `components × points` values, point-major.
        data: Vec<f64>,
    },
}

impl FieldValues {
    /// Values per point.
    pub fn components(&self) -> usize {
        match self {
            FieldValues::F64 { components, .. } => *components,
            _ => 1,
        }
    }

    /// Number of points.
    pub fn points(&self) -> usize {
        match self {
            FieldValues::I64(v) => v.len(),
            FieldValues::I32(v) => v.len(),
            FieldValues::U8(v) => v.len(),
            FieldValues::F64 { components, data } => data.len() / (*components).max(1),
        }
    }
}

/// A named point-data array.
#[derive(Debug, Clone, PartialEq)]
pub struct Field {
    /// Array name.
    pub name: String,
    /// Values.
    pub values: FieldValues,
}

/// Every field name the solver can write, in output order.
pub const ALL_FIELDS: &[&str] = sph_core::particles::FIELD_NAMES;

/// One output time: positions (always 3-D) and point data.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// Simulated time.
    pub time: f64,
    /// Step number.
    pub step: u64,
    /// Positions, zero-padded to 3 components.
    pub points: Vec<[f64; 3]>,
    /// Point data, in output order.
    pub fields: Vec<Field>,
}

fn pad<const D: usize>(v: &sph_core::Vector<D>) -> [f64; 3] {
    let mut out = [0.0; 3];
    for a in 0..D {
        out[a] = v[a];
    }
    out
}

/// The 6 components XX, YY, ZZ, XY, YZ, XZ of a symmetric D×D tensor (zero-padded).
pub fn voigt6<const D: usize>(t: &Tensor<D>) -> [f64; 6] {
    let g = |i: usize, j: usize| if i < D && j < D { t[(i, j)] } else { 0.0 };
    [g(0, 0), g(1, 1), g(2, 2), g(0, 1), g(1, 2), g(0, 2)]
}

impl Frame {
    /// A frame of the particles `indices` (into `particles`; indices ≥ `n_real` are ghosts and get a `ghost`
    /// flag field), with the fields named in `fields` (unknown names are ignored; the caller validates them).
    pub fn from_particles<const D: usize>(
        model: &Model<D>,
        particles: &Particles<D>,
        indices: &[usize],
        n_real: usize,
        time: f64,
        step: u64,
        fields: &[&str],
    ) -> Self {
        let p = particles;
        let points = indices.iter().map(|&i| pad(&p.x[i])).collect();
        let mut out = Vec::new();
        let f64s = |f: &dyn Fn(usize) -> f64| FieldValues::F64 {
            components: 1,
            data: indices.iter().map(|&i| f(i)).collect(),
        };
        for &name in fields {
            let values = match name {
                "id" => FieldValues::I64(indices.iter().map(|&i| p.id[i] as i64).collect()),
                "part" => FieldValues::I32(
                    indices
                        .iter()
                        .map(|&i| model.parts[p.part[i]].id as i32)
                        .collect(),
                ),
                "mass" => f64s(&|i| p.mass[i]),
                "density" => f64s(&|i| p.rho[i]),
                "pressure" => f64s(&|i| p.p[i]),
                "velocity" => FieldValues::F64 {
                    components: 3,
                    data: indices.iter().flat_map(|&i| pad(&p.v[i])).collect(),
                },
                "smoothing_length" => f64s(&|i| p.h[i]),
                "internal_energy" => f64s(&|i| p.e[i]),
                "stress" => FieldValues::F64 {
                    components: 6,
                    data: indices
                        .iter()
                        .flat_map(|&i| {
                            let s = sph_core::solid::stress3(&p.deviatoric_stress(i), p.p[i]);
                            [s[0][0], s[1][1], s[2][2], s[0][1], s[1][2], s[0][2]]
                        })
                        .collect(),
                },
                "plastic_strain" if model.parts.iter().any(|q| q.material.is_plastic()) => {
                    f64s(&|i| p.eps_p[i])
                }
                "temperature"
                    if model
                        .parts
                        .iter()
                        .any(|q| matches!(q.material, sph_core::Material::JohnsonCook(_))) =>
                {
                    f64s(&|i| p.temperature[i])
                }
                "damage"
                    if model.parts.iter().any(|q| {
                        matches!(&q.material, sph_core::Material::JohnsonCook(m) if m.has_damage())
                    }) =>
                {
                    f64s(&|i| p.damage[i])
                }
                "neighbours" => {
                    FieldValues::I32(indices.iter().map(|&i| p.neighbours[i] as i32).collect())
                }
                "active" => FieldValues::U8(indices.iter().map(|&i| p.active[i] as u8).collect()),
                _ => continue,
            };
            out.push(Field {
                name: name.to_string(),
                values,
            });
        }
        if indices.iter().any(|&i| i >= n_real) {
            out.push(Field {
                name: "ghost".into(),
                values: FieldValues::U8(indices.iter().map(|&i| (i >= n_real) as u8).collect()),
            });
        }
        Frame {
            time,
            step,
            points,
            fields: out,
        }
    }

    /// The field called `name`.
    pub fn field(&self, name: &str) -> Option<&FieldValues> {
        self.fields
            .iter()
            .find(|f| f.name == name)
            .map(|f| &f.values)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use sph_core::{Control, Material, Part, Section, Vector};

    /// A one-particle model of Johnson–Cook copper with damage constants `d`.
    fn copper(d: [f64; 5]) -> Model<3> {
        let mut particles = Particles::<3>::new();
        particles.push(7, 0, Vector::<3>::zeros(), 1.0, 8960.0, 1e-3);
        particles.damage[0] = 0.25;
        Model {
            particles,
            parts: vec![Part {
                id: 1,
                name: "copper".into(),
                material: Material::JohnsonCook(sph_core::JohnsonCook {
                    rho0: 8960.0,
                    g: 46e9,
                    a: 90e6,
                    b: 292e6,
                    n: 0.31,
                    c: 0.025,
                    m: 1.09,
                    tm: 1356.0,
                    tr: 294.0,
                    epso: 1.0,
                    cp: 383.0,
                    pc: -1e20,
                    spall: 2,
                    d,
                    efmin: 1e-6,
                    eos: sph_core::eos::Eos::IdealGas(sph_core::eos::IdealGas { gamma: 1.4 }),
                }),
                section: Section::default(),
            }],
            control: Control::default(),
            planes: vec![],
            gravity: Vector::<3>::zeros(),
            gravity_curve: vec![],
        }
    }

    /// The `damage` field is written for Johnson–Cook parts with damage constants, and only for them.
    #[test]
    fn damage_is_written_where_damage_accumulates() {
        let with = copper([0.54, 4.89, -3.03, 0.014, 1.12]);
        let frame = Frame::from_particles(&with, &with.particles, &[0], 1, 0.0, 0, ALL_FIELDS);
        assert_eq!(
            frame.field("damage"),
            Some(&FieldValues::F64 {
                components: 1,
                data: vec![0.25]
            })
        );
        assert!(frame.field("temperature").is_some());
        let without = copper([0.0; 5]);
        let frame =
            Frame::from_particles(&without, &without.particles, &[0], 1, 0.0, 0, ALL_FIELDS);
        assert!(frame.field("damage").is_none());
        assert!(frame.field("temperature").is_some());
    }
}
