//! A finite-element reference for Taylor bars: an explicit axisymmetric Lagrangian mesh evaluated by the
//! same `sph-core` material code as the particles (the return maps, the adiabatic heating, the equations of
//! state). What it gives apart from an SPH bar of the same material is the SPH's error; what it gives
//! apart from an experiment is the model's. Shared by `tests/taylor_bar.rs` and `examples/taylor_fe.rs`.
//!
//! The mesh: four-node quadrilaterals in (r, z), one-point quadrature, volume weighting (an element's
//! volume per radian is its area times the mean radius of its nodes; the hoop strain rate is the mean radial
//! velocity over the mean radius), lumped masses, central differences in time. The stress is integrated as
//! in the SPH solver: the Jaumann rate Ṡ = 2G dev D + Ω S − S Ω, then the return to the yield surface and,
//! for Johnson–Cook, ΔT = σ_y Δε̄ / (ρ CP). Hourglass modes are resisted by a viscous force on the
//! Flanagan–Belytschko hourglass velocity, compression by the von Neumann–Richtmyer bulk viscosity (LS-DYNA's
//! form). The wall at z = 0 is rigid and frictionless: a node that would pass it stops on it, and leaves it
//! freely. Forces are consistent with the strain rates, so the energy balance checks the mesh: kinetic,
//! internal and hourglass energy account for the impact's kinetic energy less what the nodes that stop on
//! the wall take with them.

use sph_core::{Material, Tensor};

/// A bar: radius, length, impact speed (toward the wall) and material.
pub struct Bar {
    pub radius: f64,
    pub length: f64,
    pub speed: f64,
    pub material: Material,
}

/// The bilinear benchmark bar of the finite-element literature: 32.4 mm long, 3.2 mm radius, 227 m/s,
/// `*MAT_PLASTIC_KINEMATIC` with RO = 8930 kg/m³, E = 117 GPa, PR = 0.35, SIGY = 400 MPa, ETAN = 100 MPa,
/// isotropic hardening.
pub fn bilinear() -> Bar {
    Bar {
        radius: 3.2e-3,
        length: 32.4e-3,
        speed: 227.0,
        material: Material::PlasticKinematic(sph_core::PlasticKinematic {
            rho0: 8930.0,
            e: 117e9,
            pr: 0.35,
            sigy: 400e6,
            etan: 100e6,
            beta: 1.0,
            src: 0.0,
            srp: 0.0,
            fs: f64::INFINITY,
        }),
    }
}

/// The bar of a case whose first part is a revolved profile (as `examples/taylor_bar_copper.json`): its
/// radius and length, the speed of its initial velocity and its material.
pub fn from_case(loaded: &sph_prepost::case::LoadedCase) -> Result<Bar, String> {
    let part = &loaded.case.parts[0];
    let sph_prepost::case::schema::GeometrySpec::Revolve(revolve) = &part.geometry else {
        return Err("the bar is expected as a revolved profile".into());
    };
    let profile = revolve
        .profile
        .as_ref()
        .ok_or("the bar is expected with an inline profile")?;
    // (the material alone: the bar may be a 3-D or an axisymmetric case)
    let material = match loaded.case.control.dimension() {
        2 => sph_prepost::case::build_model_without_particles::<2>(loaded)
            .map(|m| m.parts[0].material.clone()),
        _ => sph_prepost::case::build_model_without_particles::<3>(loaded)
            .map(|m| m.parts[0].material.clone()),
    }
    .map_err(|e| e.to_string())?;
    Ok(Bar {
        radius: profile.iter().map(|p| p[0]).fold(0.0, f64::max),
        length: profile.iter().map(|p| p[1]).fold(0.0, f64::max),
        speed: part
            .initial_velocity
            .iter()
            .map(|v| v * v)
            .sum::<f64>()
            .sqrt(),
        material,
    })
}

/// Numerical parameters.
pub struct Options {
    /// Elements across the radius (along the axis as many as make them square).
    pub nr: usize,
    /// Viscous hourglass coefficient (LS-DYNA's QH).
    pub qh: f64,
    /// Bulk viscosity: quadratic and linear coefficients (LS-DYNA's Q1, Q2).
    pub q1: f64,
    pub q2: f64,
    /// Time-step scale factor.
    pub tssfac: f64,
    /// End time.
    pub end: f64,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            nr: 16,
            qh: 0.1,
            q1: 1.5,
            q2: 0.06,
            tssfac: 0.6,
            end: 8e-5,
        }
    }
}

/// What a run gives. Energies are per radian.
pub struct Outcome {
    pub nr: usize,
    pub nz: usize,
    pub steps: usize,
    /// Final length and mushroom diameter (the widest node's radius, twice).
    pub length: f64,
    pub diameter: f64,
    pub eps_max: f64,
    /// The largest temperature (Johnson–Cook only).
    pub t_max: Option<f64>,
    /// Kinetic energy at the start and the end, internal energy, work of the hourglass forces.
    pub kinetic0: f64,
    pub kinetic: f64,
    pub internal: f64,
    pub hourglass: f64,
    /// The plastic work the temperature counts, Σ m CP (T − TR) (Johnson–Cook only).
    pub heat: Option<f64>,
    /// The outer surface: (z from the face, r) at each node of the outer column.
    pub surface: Vec<(f64, f64)>,
}

/// The mesh and its state. Nodes (i, j), i across the radius, j along the axis, are numbered
/// j (nr + 1) + i; element (i, j) has the nodes (i, j), (i+1, j), (i+1, j+1), (i, j+1), counter-clockwise
/// in the (r, z) plane. Masses, volumes and forces are per radian.
struct Mesh {
    nr: usize,
    x: Vec<[f64; 2]>,
    v: Vec<[f64; 2]>,
    node_mass: Vec<f64>,
    /// Element mass, deviatoric stress (components r, z, θ), pressure, bulk viscosity, density, specific
    /// internal energy, plastic strain, temperature.
    mass: Vec<f64>,
    s: Vec<Tensor<3>>,
    alpha: Vec<Tensor<3>>,
    p: Vec<f64>,
    q: Vec<f64>,
    rho: Vec<f64>,
    e: Vec<f64>,
    eps_p: Vec<f64>,
    temp: Vec<f64>,
}

/// An element's geometry: node numbers, area, mean radius, ∂N/∂r and ∂N/∂z at the centre.
struct Geometry {
    nodes: [usize; 4],
    area: f64,
    rc: f64,
    br: [f64; 4],
    bz: [f64; 4],
}

impl Mesh {
    fn nodes(&self, k: usize) -> [usize; 4] {
        let (i, j) = (k % self.nr, k / self.nr);
        let w = self.nr + 1;
        [
            j * w + i,
            j * w + i + 1,
            (j + 1) * w + i + 1,
            (j + 1) * w + i,
        ]
    }

    fn geometry(&self, k: usize, x: &[[f64; 2]]) -> Result<Geometry, String> {
        let nodes = self.nodes(k);
        let r = nodes.map(|n| x[n][0]);
        let z = nodes.map(|n| x[n][1]);
        let two_a = (r[2] - r[0]) * (z[3] - z[1]) + (r[1] - r[3]) * (z[2] - z[0]);
        if two_a <= 0.0 {
            return Err(format!(
                "element ({}, {}) turned inside out",
                k % self.nr,
                k / self.nr
            ));
        }
        let br = [z[1] - z[3], z[2] - z[0], z[3] - z[1], z[0] - z[2]].map(|b| b / two_a);
        let bz = [r[3] - r[1], r[0] - r[2], r[1] - r[3], r[2] - r[0]].map(|b| b / two_a);
        Ok(Geometry {
            nodes,
            area: 0.5 * two_a,
            rc: 0.25 * r.iter().sum::<f64>(),
            br,
            bz,
        })
    }
}

/// The Flanagan–Belytschko hourglass shape vector: h = (1, −1, 1, −1) less its linear part, so that it is
/// orthogonal to every linear velocity field.
fn hourglass_vector(g: &Geometry, x: &[[f64; 2]]) -> [f64; 4] {
    let h = [1.0, -1.0, 1.0, -1.0];
    let hr: f64 = (0..4).map(|a| h[a] * x[g.nodes[a]][0]).sum();
    let hz: f64 = (0..4).map(|a| h[a] * x[g.nodes[a]][1]).sum();
    [0, 1, 2, 3].map(|a| h[a] - hr * g.br[a] - hz * g.bz[a])
}

/// The shortest length a wave crosses an element in: its area over its longer diagonal.
fn characteristic_length(g: &Geometry, x: &[[f64; 2]]) -> f64 {
    let d = |a: usize, b: usize| {
        let (p, q) = (x[g.nodes[a]], x[g.nodes[b]]);
        ((p[0] - q[0]).powi(2) + (p[1] - q[1]).powi(2)).sqrt()
    };
    g.area / d(0, 2).max(d(1, 3))
}

/// Runs `bar` to the end time on a mesh of `o.nr` elements across the radius; an error names the
/// element that turned inside out.
pub fn run(bar: &Bar, o: &Options) -> Result<Outcome, String> {
    let mut mesh = Mesh::new(bar, o.nr)?;
    let (nr, nz) = (o.nr, mesh.mass.len() / o.nr);
    let end = o.end;
    let ke0 = mesh.kinetic();
    let (mut time, mut dt_prev, mut steps) = (0.0, 0.0, 0usize);
    let mut hourglass_work = 0.0;
    let nn = mesh.x.len();
    let mut force = vec![[0.0; 2]; nn];
    let mut x_mid = vec![[0.0; 2]; nn];
    let mut dt = f64::INFINITY;
    // the first time step, from the undeformed mesh
    for k in 0..nr * nz {
        let g = mesh.geometry(k, &mesh.x)?;
        let c = bar.material.pressure(mesh.rho[k], mesh.e[k]).1;
        dt = dt.min(o.tssfac * characteristic_length(&g, &mesh.x) / c);
    }
    while time < end * (1.0 - 1e-12) {
        dt = dt.min(end - time);
        // forces at x^n from σ^n, hourglass forces from v^{n−½}
        mesh.forces(bar, o, dt, &mut force, &mut hourglass_work)?;
        // velocities to n+½, the axis and the wall, positions to n+1
        let dt_v = if steps == 0 {
            0.5 * dt
        } else {
            0.5 * (dt + dt_prev)
        };
        mesh.kick_and_drift(&force, (dt_v, dt), &mut x_mid);
        // strain rates at n+½, stresses, energy and pressure at n+1
        let mut dt_next = f64::INFINITY;
        for k in 0..nr * nz {
            dt_next = dt_next.min(mesh.update_element(k, bar, o, dt, &x_mid)?);
        }
        time += dt;
        steps += 1;
        dt_prev = dt;
        dt = dt_next;
    }
    Ok(mesh.outcome(bar, (nr, nz), steps, ke0, hourglass_work))
}

/// Room temperature and specific heat: the adiabatic heating of Johnson–Cook.
fn heating(material: &Material) -> Option<(f64, f64)> {
    match material {
        Material::JohnsonCook(jc) => Some((jc.tr, jc.cp)),
        _ => None,
    }
}

impl Mesh {
    /// The undeformed bar on `nr` elements across the radius and as many along the axis as make them
    /// square, moving at the impact speed.
    fn new(bar: &Bar, nr: usize) -> Result<Self, String> {
        let rho0 = bar.material.rho0();
        let tr = heating(&bar.material).map_or(0.0, |h| h.0);
        let nz = ((bar.length / bar.radius) * nr as f64).round().max(1.0) as usize;
        let mut mesh = Mesh {
            nr,
            x: Vec::new(),
            v: Vec::new(),
            node_mass: vec![0.0; (nr + 1) * (nz + 1)],
            mass: Vec::new(),
            s: vec![Tensor::<3>::zeros(); nr * nz],
            alpha: vec![Tensor::<3>::zeros(); nr * nz],
            p: vec![0.0; nr * nz],
            q: vec![0.0; nr * nz],
            rho: vec![rho0; nr * nz],
            e: vec![0.0; nr * nz],
            eps_p: vec![0.0; nr * nz],
            temp: vec![tr; nr * nz],
        };
        for j in 0..=nz {
            for i in 0..=nr {
                mesh.x.push([
                    bar.radius * i as f64 / nr as f64,
                    bar.length * j as f64 / nz as f64,
                ]);
                mesh.v.push([0.0, -bar.speed]);
            }
        }
        for k in 0..nr * nz {
            let g = mesh.geometry(k, &mesh.x)?;
            let m = rho0 * g.area * g.rc;
            mesh.mass.push(m);
            for n in g.nodes {
                mesh.node_mass[n] += 0.25 * m;
            }
        }
        for k in 0..nr * nz {
            mesh.p[k] = bar.material.pressure(mesh.rho[k], mesh.e[k]).0;
        }
        Ok(mesh)
    }

    /// The kinetic energy (per radian).
    fn kinetic(&self) -> f64 {
        (0..self.x.len())
            .map(|n| 0.5 * self.node_mass[n] * (self.v[n][0].powi(2) + self.v[n][1].powi(2)))
            .sum()
    }

    /// The nodal forces of the stresses (and the hourglass forces, their work over `dt` added to
    /// `hourglass_work`) into `force`.
    fn forces(
        &self,
        bar: &Bar,
        o: &Options,
        dt: f64,
        force: &mut [[f64; 2]],
        hourglass_work: &mut f64,
    ) -> Result<(), String> {
        force.iter_mut().for_each(|f| *f = [0.0; 2]);
        for k in 0..self.mass.len() {
            let g = self.geometry(k, &self.x)?;
            let s = &self.s[k];
            let pq = self.p[k] + self.q[k];
            let (srr, szz, stt, srz) = (s[(0, 0)] - pq, s[(1, 1)] - pq, s[(2, 2)] - pq, s[(0, 1)]);
            let vol = g.area * g.rc;
            for a in 0..4 {
                let n = g.nodes[a];
                force[n][0] -= (srr * g.br[a] + srz * g.bz[a]) * vol + 0.25 * stt * g.area;
                force[n][1] -= (srz * g.br[a] + szz * g.bz[a]) * vol;
            }
            if o.qh > 0.0 {
                let gamma = hourglass_vector(&g, &self.x);
                let c = bar.material.pressure(self.rho[k], self.e[k]).1;
                let coefficient = 0.25 * o.qh * self.rho[k] * c * g.area.sqrt() * g.rc;
                for d in 0..2 {
                    let rate: f64 = (0..4).map(|a| gamma[a] * self.v[g.nodes[a]][d]).sum();
                    for a in 0..4 {
                        let f = coefficient * gamma[a] * rate;
                        force[g.nodes[a]][d] -= f;
                        *hourglass_work += f * self.v[g.nodes[a]][d] * dt;
                    }
                }
            }
        }
        Ok(())
    }

    /// Velocities to n+½ (over `dt_v`), held on the axis and stopped at the wall, positions to n+1 (over
    /// `dt`) and at the half step into `x_mid`.
    fn kick_and_drift(
        &mut self,
        force: &[[f64; 2]],
        (dt_v, dt): (f64, f64),
        x_mid: &mut [[f64; 2]],
    ) {
        for n in 0..self.x.len() {
            for d in 0..2 {
                self.v[n][d] += dt_v * force[n][d] / self.node_mass[n];
            }
            if n % (self.nr + 1) == 0 {
                self.v[n][0] = 0.0;
            }
            let z_new = self.x[n][1] + dt * self.v[n][1];
            if z_new < 0.0 {
                self.v[n][1] = -self.x[n][1] / dt;
            }
            x_mid[n] = [
                self.x[n][0] + 0.5 * dt * self.v[n][0],
                self.x[n][1] + 0.5 * dt * self.v[n][1],
            ];
            self.x[n][0] += dt * self.v[n][0];
            self.x[n][1] += dt * self.v[n][1];
        }
    }

    /// Element `k`'s strain rate at the half step (`x_mid`), its stress returned to the yield surface, its
    /// bulk viscosity, energy, pressure and density at n+1; returns the time step it allows.
    fn update_element(
        &mut self,
        k: usize,
        bar: &Bar,
        o: &Options,
        dt: f64,
        x_mid: &[[f64; 2]],
    ) -> Result<f64, String> {
        let shear = bar.material.shear_modulus();
        let heating = heating(&bar.material);
        let gm = self.geometry(k, x_mid)?;
        let vr: [f64; 4] = gm.nodes.map(|n| self.v[n][0]);
        let vz: [f64; 4] = gm.nodes.map(|n| self.v[n][1]);
        let dot = |b: &[f64; 4], u: &[f64; 4]| (0..4).map(|a| b[a] * u[a]).sum::<f64>();
        let (lrr, lrz, lzr, lzz) = (
            dot(&gm.br, &vr),
            dot(&gm.bz, &vr),
            dot(&gm.br, &vz),
            dot(&gm.bz, &vz),
        );
        let ltt = 0.25 * vr.iter().sum::<f64>() / gm.rc;
        let mut d = Tensor::<3>::zeros();
        d[(0, 0)] = lrr;
        d[(1, 1)] = lzz;
        d[(2, 2)] = ltt;
        d[(0, 1)] = 0.5 * (lrz + lzr);
        d[(1, 0)] = d[(0, 1)];
        let mut w = Tensor::<3>::zeros();
        w[(0, 1)] = 0.5 * (lrz - lzr);
        w[(1, 0)] = -w[(0, 1)];
        let g_new = self.geometry(k, &self.x)?;
        let rho_mid = self.mass[k] / (gm.area * gm.rc);
        let rho_new = self.mass[k] / (g_new.area * g_new.rc);
        let trace = d.trace();
        let c = bar.material.pressure(self.rho[k], self.e[k]).1;
        let l = characteristic_length(&g_new, &self.x);
        self.q[k] = if trace < 0.0 {
            rho_mid * l * (o.q1 * o.q1 * l * trace * trace - o.q2 * c * trace)
        } else {
            0.0
        };
        let s_old = self.s[k];
        let trial = s_old
            + (sph_core::solid::deviator(&d) * (2.0 * shear)
                + sph_core::solid::jaumann(&s_old, &w))
                * dt;
        let alpha_trial = self.alpha[k] + sph_core::solid::jaumann(&self.alpha[k], &w) * dt;
        let rate = sph_core::solid::effective_strain_rate(&d);
        let ret = bar.material.return_map::<3>(
            trial,
            alpha_trial,
            self.eps_p[k],
            rate,
            self.temp[k],
            false,
        );
        self.s[k] = ret.s;
        self.alpha[k] = ret.alpha;
        if ret.d_eps_p > 0.0 {
            self.eps_p[k] += ret.d_eps_p;
            if let Some((_, cp)) = heating {
                self.temp[k] += ret.yield_stress * ret.d_eps_p / (rho_new * cp);
            }
        }
        // e: deviatoric work at the mean stress, volume work at the mean pressure (one correction)
        let s_mean = (s_old + self.s[k]) * 0.5;
        let deviatoric = s_mean.component_mul(&d).sum();
        let e_predicted = self.e[k] + dt / rho_mid * (deviatoric - (self.p[k] + self.q[k]) * trace);
        let p_predicted = bar.material.pressure(rho_new, e_predicted).0;
        let p_mean = 0.5 * (self.p[k] + p_predicted);
        self.e[k] += dt / rho_mid * (deviatoric - (p_mean + self.q[k]) * trace);
        let (p_new, c_new) = bar.material.pressure(rho_new, self.e[k]);
        self.p[k] = p_new;
        self.rho[k] = rho_new;
        let qv = o.q1 * o.q1 * l * (-trace).max(0.0) + o.q2 * c_new;
        Ok(o.tssfac * l / (qv + (qv * qv + c_new * c_new).sqrt()))
    }

    /// What the run measured at its end.
    fn outcome(
        &self,
        bar: &Bar,
        (nr, nz): (usize, usize),
        steps: usize,
        ke0: f64,
        hourglass_work: f64,
    ) -> Outcome {
        let mesh = self;
        let heating = heating(&bar.material);
        let zmin = mesh.x.iter().map(|x| x[1]).fold(f64::INFINITY, f64::min);
        let zmax = mesh.x.iter().map(|x| x[1]).fold(0.0, f64::max);
        let rmax = mesh.x.iter().map(|x| x[0]).fold(0.0, f64::max);
        let heat = heating.map(|(tr, cp)| {
            (0..nr * nz)
                .map(|k| mesh.mass[k] * cp * (mesh.temp[k] - tr))
                .sum()
        });
        Outcome {
            nr,
            nz,
            steps,
            length: zmax - zmin,
            diameter: 2.0 * rmax,
            eps_max: mesh.eps_p.iter().cloned().fold(0.0, f64::max),
            t_max: heating.map(|_| mesh.temp.iter().cloned().fold(0.0, f64::max)),
            kinetic0: ke0,
            kinetic: mesh.kinetic(),
            internal: (0..nr * nz).map(|k| mesh.mass[k] * mesh.e[k]).sum(),
            hourglass: hourglass_work,
            heat,
            surface: (0..=nz)
                .map(|j| {
                    let x = mesh.x[j * (nr + 1) + nr];
                    (x[1] - zmin, x[0])
                })
                .collect(),
        }
    }
}
