//! Axisymmetry (LS-DYNA's IDIM = −2): a body of revolution as a 2-D model in the (r, z) half-plane, x the
//! radius and y the axis, every mass per radian (a particle stands for a ring of mass 2π m).
//!
//! With the planar density η = ρ r (mass per radian per unit area of the half-plane) and the planar stress
//! σ̃ = r σ of the in-plane components, the equations of a body of revolution are the 2-D ones plus the
//! hoop terms (Petschek & Libersky 1993):
//!
//! ```text
//! dη/dt = −η ∇₂·v                              (the 2-D continuity equation)
//! η dv/dt = ∇₂·σ̃ − σ_θθ e_r                    (∇₂·(rσ) = r ∇₂·σ + σ·e_r)
//! de/dt = (σ̃ : ∇₂v + σ_θθ v_r) / η              (σ : D / ρ, with D_θθ = v_r / r)
//! ```
//!
//! So the pair loops run unchanged on planar fields: [`Simulation::enter_planar`] swaps η, p̃ = r p and
//! S̃ = r S in for ρ, p and S (every ghost takes its source's radius) for the gradient pass and the pair
//! loop, and [`Simulation::leave_planar`] swaps the true fields back, untouched. Ghosts mirrored across the
//! axis (r → −r, v_r → −v_r, S_rz → −S_rz) complete the kernel's support there. This volume-weighted form
//! keeps kinetic + internal energy per radian to round-off, pair by pair; the area-weighted one (the plane
//! pair terms with masses m/r and the hoop terms as sources) does not, and its discrete gradient and
//! divergence are then not adjoint: an elastic or fluid tube at rest with a little noise gains energy
//! without bound (`validation/axisymmetric.md`).
//!
//! The hoop terms use a discrete 1/r, kᵢ = Lᵢ / rᵢ with Lᵢ = Σⱼ Vⱼ (rⱼ − rᵢ) [tᵢⱼ]_r the radial SPH
//! gradient of r (Vⱼ = mⱼ/ηⱼ, tᵢⱼ the form's kernel gradient as i sees it; rⱼ of a ghost its source's).
//! The pair sum of a uniform stress is then −p (2 sᵢ/ρᵢ + Lᵢ/ηᵢ) with sᵢ = Σⱼ Vⱼ tᵢⱼ, which vanishes in
//! a lattice's interior, and the hoop term +p Lᵢ/ηᵢ: a uniform stress is in equilibrium to round-off up
//! to the axis, where the mirrored ghosts make the sums of r too small (at the first ring of a lattice
//! with h = 1.2 Δ, k r = 0.47), and at a free surface the plane surface force remains. k stays finite as
//! r → 0. The same k gives the hoop strain rate D_θθ = k v_r and continuity's −ρ k v_r, so that the hoop
//! force does exactly the work the internal energy takes. Next to the axis the rings are light (m ∝ r)
//! and stiff: the time step takes [`super::timestep::axis_stiffening`].

use super::pair_arrays::RowDistances;
use super::pair_terms::gradient_factors;
use super::Simulation;
use crate::exec::{slab_waves, task_len, SlabOut};
use crate::formulation::Iform;
use crate::kernel::Kernel;
use crate::neighbours::{Exact, RowBuf, Rows};
use crate::packed::SymTensors;
use crate::types::{Tensor, Vector};
use rayon::prelude::*;

/// The axisymmetric model's per-evaluation buffers (all empty for other models).
#[derive(Debug, Default)]
pub(super) struct Axisymmetry<const D: usize> {
    /// Whether the model is axisymmetric.
    pub(super) on: bool,
    /// Every particle's and ghost's radius (its source's, for a ghost).
    radius: Vec<f64>,
    /// While the pair loops run: the true ρ, p and S (swapped with the particles' planar ones).
    rho: Vec<f64>,
    p: Vec<f64>,
    s: SymTensors<D>,
    /// Every real particle's Γᵢ = kᵢ/ρᵢ = Lᵢ/ηᵢ.
    gamma: Vec<f64>,
    /// Every real particle's hoop strain rate D_θθ = kᵢ v_r, for the stress rates.
    pub(super) hoop_rate: Vec<f64>,
}

/// The hoop terms of particle i with its hoop stress σ_θθ = −p + S_θθ, radial velocity v_r, density ρ and
/// Γ = k/ρ: the radial acceleration −σ_θθ Γ, the energy rate σ_θθ Γ v_r (the same work, so that the pair
/// conserves energy), the hoop strain rate D_θθ = k v_r and continuity's −ρ D_θθ.
#[inline]
pub(super) fn hoop_terms(sigma_tt: f64, v_r: f64, rho: f64, gamma: f64) -> HoopTerms {
    let d_tt = rho * gamma * v_r;
    HoopTerms {
        a_r: -sigma_tt * gamma,
        de: sigma_tt * gamma * v_r,
        d_tt,
        drho: -rho * d_tt,
    }
}

/// See [`hoop_terms`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct HoopTerms {
    pub(super) a_r: f64,
    pub(super) de: f64,
    pub(super) d_tt: f64,
    pub(super) drho: f64,
}

/// What the pass that sums Lᵢ reads.
struct RadiusGradient<'a, const D: usize, K: Kernel> {
    x: &'a [Vector<D>],
    mass: &'a [f64],
    radius: &'a [f64],
    inv_h: &'a [f64],
    g: &'a [f64],
    inv_eta: &'a [f64],
    h: &'a [f64],
    corr: &'a [Tensor<D>],
    form: Iform,
    renorm: bool,
    list: Exact<'a>,
    _kernel: std::marker::PhantomData<K>,
}

impl<const D: usize, K: Kernel> RadiusGradient<'_, D, K> {
    /// Pair i, j's terms of Lᵢ per unit Vⱼ and of Lⱼ per unit Vᵢ: (rⱼ − rᵢ) times the radial kernel
    /// gradient as each particle sees it (tᵢ, and −tⱼ for j: the same sign for the two).
    #[inline(always)]
    fn pair(&self, i: usize, j: usize, (r, inv_r): (f64, f64)) -> (f64, f64) {
        let xij = self.x[i] - self.x[j];
        let h_bar = 0.5 * (self.h[i] + self.h[j]);
        let (fi, fj) = gradient_factors::<K, D>(
            self.form,
            r,
            inv_r,
            (self.inv_h[i], self.g[i]),
            (self.inv_h[j], self.g[j]),
            h_bar,
        );
        let (mut ti, mut tj) = (xij * fi, xij * fj);
        if self.renorm {
            (ti, tj) = (self.corr[i] * ti, self.corr[j] * tj);
        }
        let dr = self.radius[j] - self.radius[i];
        (dr * ti[0], dr * tj[0])
    }

    /// Vⱼ = mⱼ/ηⱼ.
    #[inline(always)]
    fn volume(&self, j: usize) -> f64 {
        self.mass[j] * self.inv_eta[j]
    }

    /// Lᵢ gathered over i's full list.
    fn gather(&self, i: usize, (buf, dist): &mut (RowBuf, RowDistances)) -> f64 {
        let mut sum = 0.0;
        let mut cursor = self.list.start(i);
        while let Some(row) = self.list.next_chunk(&mut cursor, buf) {
            let (_, rs, inv_rs) = dist.fill(row, self.x, &self.x[i]);
            for ((&j, &r), &inv_r) in row.iter().zip(rs).zip(inv_rs) {
                sum += self.volume(j as usize) * self.pair(i, j as usize, (r, inv_r)).0;
            }
        }
        sum
    }

    /// The half lists' pairs of slab `s` (first particle `base`), added to both sides.
    fn slab(&self, s: usize, base: usize, slabs: &[usize], n: usize, l: &mut [f64]) {
        let mut buf = RowBuf::default();
        let mut dist = RowDistances::default();
        for i in slabs[s]..slabs[s + 1] {
            let mut sum = 0.0;
            let mut cursor = self.list.start(i);
            while let Some(row) = self.list.next_chunk(&mut cursor, &mut buf) {
                let (_, rs, inv_rs) = dist.fill(row, self.x, &self.x[i]);
                for ((&j, &r), &inv_r) in row.iter().zip(rs).zip(inv_rs) {
                    let j = j as usize;
                    let (fi, fj) = self.pair(i, j, (r, inv_r));
                    sum += self.volume(j) * fi;
                    if j < n {
                        l[j - base] += self.volume(i) * fj;
                    }
                }
            }
            l[i - base] += sum;
        }
    }
}

impl<const D: usize, K: Kernel> Simulation<D, K> {
    /// The axis as a symmetry plane (x = 0, normal +x), unless the model has it already.
    pub(super) fn add_axis_plane(&mut self) -> crate::error::Result<()> {
        let has_axis =
            self.model.planes.iter().any(|pl| {
                !pl.wall && pl.shift.is_none() && pl.point[0] == 0.0 && pl.normal[0] == 1.0
            });
        if !has_axis {
            let mut head = Vector::<D>::zeros();
            head[0] = 1.0;
            let axis =
                crate::symmetry_plane::SymmetryPlane::from_tail_head(Vector::<D>::zeros(), head)?;
            self.model.planes.push(axis);
        }
        Ok(())
    }

    /// Swaps the planar fields η = ρ r, p̃ = r p and S̃ = r S in for ρ, p and S, for reals and ghosts alike.
    pub(super) fn enter_planar(&mut self) {
        let n = self.n_real;
        let p = &mut self.model.particles;
        let total = p.len();
        let axis = &mut self.axis;
        axis.radius.clear();
        axis.radius.extend((0..total).map(|k| {
            let src = if k < n { k } else { self.ghosts.of[k - n] };
            p.x[src][0]
        }));
        let r = &axis.radius;
        axis.rho.clear();
        axis.rho.extend(p.rho.iter().zip(r).map(|(rho, r)| rho * r));
        axis.p.clear();
        axis.p.extend(p.p.iter().zip(r).map(|(pr, r)| pr * r));
        axis.s
            .assign_first(&p.s, if p.s.is_empty() { 0 } else { total });
        for (t, r) in axis
            .s
            .as_mut_slice()
            .chunks_exact_mut(SymTensors::<D>::STRIDE)
            .zip(r)
        {
            t.iter_mut().for_each(|v| *v *= r);
        }
        std::mem::swap(&mut p.rho, &mut axis.rho);
        std::mem::swap(&mut p.p, &mut axis.p);
        std::mem::swap(&mut p.s, &mut axis.s);
    }

    /// Γᵢ = Lᵢ/ηᵢ of every real particle (see the module doc), from the planar fields and the inverses.
    pub(super) fn hoop_factors(&mut self) {
        let n = self.n_real;
        let p = &self.model.particles;
        let inv = &self.scratch.inv;
        let form = self.model.control.iform;
        let pass = RadiusGradient::<D, K> {
            x: &p.x,
            mass: &p.mass,
            radius: &self.axis.radius,
            inv_h: &inv.h,
            g: &inv.grad,
            inv_eta: &inv.rho,
            h: &p.h,
            corr: &self.grad.corr,
            form: form.base(),
            renorm: form.is_renormalised(),
            list: self.lists.cells.exact(),
            _kernel: std::marker::PhantomData,
        };
        let mut gamma = std::mem::take(&mut self.axis.gamma);
        gamma.clear();
        gamma.resize(n, 0.0);
        if self.lists.cells.is_half() {
            let (mut b, mut c) = (vec![(); n], vec![(); n]);
            let slabs = &self.lists.slabs;
            let slab = |s: usize, base: usize, out: SlabOut<f64, (), ()>| {
                pass.slab(s, base, slabs, n, out.0)
            };
            slab_waves(
                slabs,
                n,
                self.threads.serial,
                (&mut gamma, &mut b, &mut c),
                &slab,
            );
        } else {
            gamma
                .par_iter_mut()
                .with_min_len(task_len(self.threads.serial, 256))
                .enumerate()
                .for_each_init(Default::default, |bufs, (i, out)| {
                    *out = pass.gather(i, bufs)
                });
        }
        for (g, inv_eta) in gamma.iter_mut().zip(&inv.rho) {
            *g *= inv_eta;
        }
        self.axis.gamma = gamma;
    }

    /// Swaps the true ρ, p and S back.
    pub(super) fn leave_planar(&mut self) {
        let p = &mut self.model.particles;
        std::mem::swap(&mut p.rho, &mut self.axis.rho);
        std::mem::swap(&mut p.p, &mut self.axis.p);
        std::mem::swap(&mut p.s, &mut self.axis.s);
    }

    /// The pair loops' planar continuity rate dη/dt made dρ/dt = (dη/dt)/r, and the hoop terms added to
    /// every real particle's rates; the hoop strain rates kept for the stress rates.
    pub(super) fn add_hoop_terms(&mut self) {
        let n = self.n_real;
        let p = &self.model.particles;
        let axis = &mut self.axis;
        axis.hoop_rate.clear();
        axis.hoop_rate.resize(n, 0.0);
        for i in 0..n {
            // S_θθ = −tr S of the in-plane deviator
            let s_tt = -p.s.get_or_zero(i).trace();
            let t = hoop_terms(s_tt - p.p[i], p.v[i][0], p.rho[i], axis.gamma[i]);
            let rate = &mut self.rates[i];
            rate.a[0] += t.a_r;
            rate.de += t.de;
            rate.drho = rate.drho / p.x[i][0] + t.drho;
            axis.hoop_rate[i] = t.d_tt;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::eos::{Eos, IdealGas};
    use crate::formulation::Iform;
    use crate::material::{ElasticMaterial, Material, NullMaterial};
    use crate::model::{Control, Model, Part, Section};
    use crate::particles::Particles;
    use crate::symmetry_plane::SymmetryPlane;

    const FORMS: [Iform; 5] = [
        Iform::Standard,
        Iform::Symmetric,
        Iform::Fluid,
        Iform::StandardRenormalised,
        Iform::FluidRenormalised,
    ];

    /// A cylinder of `material` between the radii `n0` and `nr` spacings (n0 = 0: solid, up to the axis),
    /// periodic along the axis over `nz` spacings, at rest, masses per radian; IFORM `iform`.
    fn cylinder(
        material: Material,
        (n0, nr, nz): (usize, usize, usize),
        iform: Iform,
    ) -> Simulation<2> {
        let mut p = Particles::<2>::new();
        let mut id = 1;
        for j in 0..nz {
            for i in n0..nr {
                let r = i as f64 + 0.5;
                p.push(id, 0, Vector::<2>::new(r, j as f64 + 0.5), r, 1.0, 1.2);
                // (a gas at pressure 1)
                let k = p.len() - 1;
                p.e[k] = if matches!(material, Material::Null(_)) {
                    2.5
                } else {
                    0.0
                };
                id += 1;
            }
        }
        let model = Model {
            particles: p,
            parts: vec![Part {
                id: 1,
                name: "cylinder".into(),
                material,
                section: Section::default(),
            }],
            control: Control {
                iform,
                end_time: 1e9,
                axisymmetric: true,
                ..Control::default()
            },
            planes: SymmetryPlane::periodic_pair(1, 0.0, nz as f64)
                .expect("faces")
                .to_vec(),
            gravity: Vector::<2>::zeros(),
            gravity_curve: vec![],
        };
        Simulation::<2>::new(model).expect("valid model")
    }

    fn gas() -> Material {
        Material::Null(NullMaterial {
            rho0: 1.0,
            pc: f64::NEG_INFINITY,
            mu: 0.0,
            eos: Eos::IdealGas(IdealGas { gamma: 1.4 }),
        })
    }

    fn elastic() -> Material {
        Material::Elastic(ElasticMaterial {
            rho0: 1.0,
            e: 1.0,
            pr: 0.3,
        })
    }

    /// A gas cylinder at pressure 1.
    fn gas_cylinder(iform: Iform) -> Simulation<2> {
        cylinder(gas(), (0, 16, 8), iform)
    }

    /// Noise in the velocities, the same for every run: v_r ∝ r, and a shear.
    fn stir(sim: &mut Simulation<2>, amplitude: f64) {
        for i in 0..sim.n_particles() {
            let x = sim.model.particles.x[i];
            sim.model.particles.v[i] = Vector::<2>::new(
                amplitude * x[0] / 12.0 * (1.0 + 0.3 * ((7 * i) % 5) as f64),
                amplitude * (0.7 * x[0]).sin() * (0.5 * x[1]).cos(),
            );
        }
    }

    #[test]
    fn hoop_force_does_the_work_the_internal_energy_takes() {
        let t = hoop_terms(-3.0, 0.7, 2.0, 0.25);
        // per unit mass: v_r a_r + de = 0
        assert_eq!(0.7 * t.a_r + t.de, 0.0);
        assert_eq!(t.d_tt, 2.0 * 0.25 * 0.7);
        assert_eq!(t.drho, -2.0 * t.d_tt);
        // a compressed ring (σ_θθ < 0) pushes outward
        assert!(t.a_r > 0.0);
    }

    #[test]
    fn a_uniform_pressure_is_in_equilibrium_up_to_the_axis() {
        for iform in FORMS {
            let sim = gas_cylinder(iform);
            let p = sim.particles();
            let (mut inside, mut surface) = (0.0_f64, f64::INFINITY);
            for i in 0..sim.n_particles() {
                let a = sim.rates[i].a;
                if p.x[i][0] < 12.0 {
                    inside = inside.max(a.norm());
                } else if p.x[i][0] > 15.0 {
                    // the outer free surface is pushed out, as in the plane
                    surface = surface.min(a[0]);
                }
            }
            // against p / (ρ r) = 2 at the first ring
            assert!(inside < 1e-12, "{iform:?}: |a| = {inside} inside");
            assert!(surface > 0.1, "{iform:?}: a_r = {surface} at the surface");
        }
    }

    #[test]
    fn a_uniform_expansion_compresses_the_rings_by_the_discrete_hoop_rate() {
        // v_r = ε r: dρ/dt = −2ερ in the interior; next to the axis the hoop part is k v_r
        let mut sim = gas_cylinder(Iform::Fluid);
        for i in 0..sim.n_particles() {
            sim.model.particles.v[i][0] = 0.01 * sim.model.particles.x[i][0];
        }
        sim.evaluate();
        let p = sim.particles();
        for i in (0..sim.n_particles()).filter(|&i| p.x[i][0] < 12.0) {
            let (r, rate) = (p.x[i][0], &sim.rates[i]);
            let k_r = sim.axis.hoop_rate[i] / 0.01;
            let expected = rate.div_v / 0.01 + k_r;
            assert!((rate.drho / p.rho[i] / 0.01 + expected).abs() < 1e-12);
            if r > 3.0 {
                // the lattice's own error of the gradient of r: 0.9 %
                assert!((k_r - 1.0).abs() < 0.01, "k r = {k_r} at r = {r}");
                assert!((expected - 2.0).abs() < 0.02);
            } else if r < 1.0 {
                assert!((0.4..0.5).contains(&k_r), "k r = {k_r} at the first ring");
            }
        }
    }

    #[test]
    fn kinetic_plus_internal_energy_is_kept_to_round_off_pair_by_pair() {
        for material in [gas(), elastic()] {
            for iform in FORMS {
                let mut sim = cylinder(material.clone(), (0, 12, 6), iform);
                stir(&mut sim, 1e-2);
                for _ in 0..20 {
                    sim.step().expect("step");
                }
                sim.evaluate();
                let p = sim.particles();
                let (mut rate, mut scale) = (0.0, 0.0);
                for i in 0..sim.n_particles() {
                    let r = &sim.rates[i];
                    rate += p.mass[i] * (p.v[i].dot(&r.a) + r.de);
                    scale += p.mass[i] * r.de.abs();
                }
                assert!(
                    scale > 0.0 && rate.abs() < 1e-12 * scale,
                    "{iform:?}: dE/dt = {rate:e} of {scale:e}"
                );
            }
        }
    }

    #[test]
    fn the_stress_does_the_work_the_internal_energy_takes() {
        // de/dt = σ : D / ρ particle by particle, with D the stress rates' (dev D from Ṡ, tr D from ρ̇); the
        // velocity gradient of the plain V-weighted sums would not do it for IFORM 0 and 2
        for iform in FORMS {
            let mut sim = cylinder(elastic(), (3, 12, 6), iform);
            sim.model.control.viscosity = crate::monaghan_viscosity::MonaghanViscosity {
                alpha: 0.0,
                beta: 0.0,
            };
            stir(&mut sim, 1e-3);
            for _ in 0..30 {
                sim.step().expect("step");
            }
            sim.evaluate();
            let g = sim.model.parts[0].material.shear_modulus();
            let p = sim.particles();
            for i in 0..sim.n_particles() {
                let (s, ds) = (p.s.get(i), sim.stress_rates[i].ds);
                // S : Ṡ / 2G = S : dev D (the Jaumann part does no work), S_θθ = −tr S
                let dev = (s.component_mul(&ds).sum() + s.trace() * ds.trace()) / (2.0 * g);
                let work = (dev + p.p[i] * sim.rates[i].drho / p.rho[i]) / p.rho[i];
                let de = sim.rates[i].de;
                assert!(
                    (de - work).abs() < 1e-12 * de.abs().max(1e-9),
                    "{iform:?}, particle {i}: de/dt {de:e}, σ:D/ρ {work:e}"
                );
            }
        }
    }

    #[test]
    fn an_elastic_cylinder_keeps_its_energy_next_to_the_axis() {
        // without the light rings' time step the first rings' modes grow without bound (IFORM 5 at
        // TSSFAC 0.3 gains 10⁴× in 500 steps)
        for iform in [Iform::Standard, Iform::Fluid] {
            let mut sim = cylinder(elastic(), (0, 12, 6), iform);
            stir(&mut sim, 1e-3);
            let e0 = sim.diagnostics().total;
            for _ in 0..3000 {
                sim.step().expect("step");
            }
            let e = sim.diagnostics().total;
            assert!(
                (e / e0 - 1.0).abs() < 1e-2,
                "{iform:?}: energy {e0:e} -> {e:e}"
            );
        }
    }
}
