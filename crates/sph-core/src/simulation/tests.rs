//! Tests of the step against the reference paths: general against fastest loops, full against half
//! lists, skins against rebuilt lists, chunked against one-pass updates, and the rollback.

use super::evaluate::PairLoop;
use super::rates::{Rate, StressRate};
use super::{Simulation, DEFAULT_SKIN_FRACTION};

use crate::eos::{Eos, IdealGas};
use crate::error::CoreError;
use crate::formulation::Iform;
use crate::material::{Material, NullMaterial};
use crate::model::Model;
use crate::model::{ArtificialStressPressure, Control, Part, Section};
use crate::packed::SymTensors;
use crate::particles::Particles;
use crate::symmetry_plane::SymmetryPlane;
use crate::types::{Tensor, Vector};

/// Two gas blocks of different density and smoothing length running into each other (the artificial
/// viscosity acts) next to a rigid wall (ghosts, the wall-pair rule), a few steps in.
fn colliding_blocks<const D: usize>(iform: Iform) -> Simulation<D> {
    colliding_blocks_at::<D>(iform, 1.0, Fill::Gas)
}

/// What the colliding blocks are made of.
#[derive(Clone, Copy)]
pub(super) enum Fill {
    Gas,
    /// `*EOS_LINEAR_POLYNOMIAL` p = C1 μ, no pressure at rest.
    Liquid(f64),
    /// `*MAT_PLASTIC_KINEMATIC` with the artificial stress, yielding on impact.
    Solid,
}

/// A free 2-D block of Johnson–Cook material (plane strain) in simple shear v_x = γ̇ y, without
/// viscosity, heating or artificial stress, yielding at once (A = 0.01, B = 0): its inside shears
/// plastically at ε̄̇ = γ̇ / √3 with almost no pressure, so the damage constants `d` set a known failure
/// strain.
fn sheared_johnson_cook_block(d: [f64; 5], steps: usize) -> Simulation<2> {
    let spacing = 1.0;
    let mut p = Particles::<2>::new();
    let mut id = 1;
    for i in 0..14 {
        for j in 0..14 {
            let x = Vector::<2>::new((i as f64 + 0.5) * spacing, (j as f64 - 6.5) * spacing);
            p.push(id, 0, x, 1.0, 1.0, 1.2 * spacing);
            let q = p.len() - 1;
            p.v[q][0] = 0.1 * x[1];
            p.temperature[q] = 300.0;
            id += 1;
        }
    }
    let material = Material::JohnsonCook(crate::solid::JohnsonCook {
        rho0: 1.0,
        g: 100.0,
        a: 0.01,
        b: 0.0,
        n: 1.0,
        c: 0.0,
        m: 1.0,
        tm: 1e6,
        tr: 300.0,
        epso: 0.01,
        cp: 1e30,
        pc: -1e20,
        spall: 1,
        d,
        efmin: 1e-6,
        eos: Eos::LinearPolynomial(crate::eos::LinearPolynomial {
            c: [0.0, 200.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            e0: 0.0,
            v0: 1.0,
        }),
    });
    let model = Model {
        particles: p,
        parts: vec![Part {
            id: 1,
            name: "sheared block".into(),
            material,
            section: Section {
                artificial_stress: 0.0,
                ..Section::default()
            },
        }],
        control: Control {
            end_time: 100.0,
            viscosity: crate::monaghan_viscosity::MonaghanViscosity {
                alpha: 0.0,
                beta: 0.0,
            },
            ..Control::default()
        },
        planes: vec![],
        gravity: Vector::<2>::zeros(),
        gravity_curve: vec![],
    };
    let mut sim = Simulation::<2>::new(model).expect("valid model");
    for _ in 0..steps {
        sim.step().expect("step");
    }
    sim
}

/// The particles at least three spacings inside the sheared block.
fn inside(p: &Particles<2>, i: usize) -> bool {
    p.x[i][0] > 3.0 && p.x[i][0] < 11.0 && p.x[i][1].abs() < 4.0
}

/// Johnson–Cook damage: the particles fail when their plastic strain reaches the failure strain, here
/// D1 + D2 with the rate term 1 + D4 ln(ε̇/EPSO) (D3 = 0: the yield stress is so small that the
/// block's slight pressure would move the triaxiality term; `failure_strain_follows_johnson_cook_1985`
/// checks that term); failed particles carry no deviatoric stress; without damage constants nothing
/// fails.
#[test]
fn johnson_cook_damage_fails_particles_at_the_failure_strain() {
    // ε̄̇ = 0.1/√3 against EPSO = 0.01: ε_f = (0.04 + 0.06) (1 + 0.5 ln 5.77) = 0.1877
    let eps_f = 0.1 * (1.0 + 0.5 * (0.1 / 3f64.sqrt() / 0.01).ln());
    // about 3.25 time units of shear to fail
    let mut sim = sheared_johnson_cook_block([0.04, 0.06, 0.0, 0.5, 0.0], 0);
    let (mut first, mut last) = (None, 0.0);
    for _ in 0..400 {
        let before: Vec<f64> = sim.particles().eps_p.clone();
        sim.step().expect("step");
        let p = sim.particles();
        for i in (0..sim.n_particles()).filter(|&i| inside(p, i)) {
            if p.failed[i] && first.is_none() {
                first = Some((before[i], p.eps_p[i], p.damage[i]));
            }
        }
        last = sim.time();
        if first.is_some() {
            break;
        }
    }
    let (before, at, damage) = first.expect("an inside particle fails");
    assert!(
        before < eps_f && at >= eps_f * (1.0 - 1e-3),
        "failed between plastic strains {before} and {at}, failure strain {eps_f} (t = {last})"
    );
    assert!(damage >= 1.0 && damage < 1.0 + (at - before) / eps_f * 1.01);
    let p = sim.particles();
    for i in (0..sim.n_particles()).filter(|&i| inside(p, i)) {
        // the same failure strain throughout: D = ε̄ / ε_f (the triaxiality stays near zero)
        assert!(
            (p.damage[i] - p.eps_p[i] / eps_f).abs() < 0.01,
            "particle {i}: D {} vs {}",
            p.damage[i],
            p.eps_p[i] / eps_f
        );
        if p.failed[i] {
            assert_eq!(p.deviatoric_stress(i), Tensor::<2>::zeros());
        }
    }
    // no damage constants: the block shears on, nothing fails
    let sim = sheared_johnson_cook_block([0.0; 5], 200);
    let p = sim.particles();
    assert!(p.eps_p.iter().cloned().fold(0.0, f64::max) > eps_f);
    assert!(p.failed.iter().all(|&f| !f) && p.damage.iter().all(|&d| d == 0.0));
}

/// A step that fails (here: below DTMIN) leaves the real particles as they were before it, bit for bit
/// (pressure and sound speed, which the rollback evaluates again, included): a plastically sheared,
/// damaging Johnson–Cook block, and solid and gas blocks hitting a rigid wall (ghosts).
#[test]
fn a_failed_step_leaves_the_state_it_started_from() {
    let sims = [
        sheared_johnson_cook_block([0.5, 0.0, 0.0, 0.0, 0.0], 60),
        colliding_blocks_at::<2>(Iform::Fluid, 1.0, Fill::Solid),
        colliding_blocks_at::<2>(Iform::Fluid, 1.0, Fill::Gas),
    ];
    for (k, mut sim) in sims.into_iter().enumerate() {
        let n = sim.n_particles();
        let mut before = sim.particles().clone();
        before.truncate(n);
        if k < 2 {
            assert!(before.eps_p.iter().any(|&e| e > 0.0), "sim {k}: yields");
        }
        if k == 0 {
            assert!(before.damage.iter().any(|&d| d > 0.0), "damages");
        }
        let (time, step) = (sim.time(), sim.step_count());
        sim.model.control.dt_min = 1e30;
        assert!(matches!(
            sim.step(),
            Err(CoreError::TimeStepTooSmall { .. })
        ));
        let mut after = sim.particles().clone();
        after.truncate(n);
        // (the step may have sorted the particles by cell before it failed)
        for p in [&mut before, &mut after] {
            let mut order: Vec<usize> = (0..n).collect();
            order.sort_by_key(|&i| p.id[i]);
            p.permute(&order);
        }
        // (the neighbour counts are the failed step's)
        after.neighbours.clone_from(&before.neighbours);
        assert!(after == before, "sim {k}: the state moved");
        assert_eq!((sim.time(), sim.step_count()), (time, step));
    }
}

/// The memory report counts every particle field of the reals and ghosts, and only the buffers the
/// model needs: no stress rates or gradient-pass outputs for an inviscid fluid, no renormalisation for
/// IFORM 0, and both for a renormalised solid.
#[test]
fn memory_report_counts_what_the_model_holds() {
    // in 2-D: id, part, mass, ρ, e, h, h₀, p, c, ε̄, T, D (8 bytes each), x and v (16), failed,
    // constraint, active (1), the neighbour count (4); an inviscid fluid carries neither S nor α
    let per_particle = 12 * 8 + 2 * 16 + 3 + 4;
    let tensor = 4 * 8;
    let packed = 3 * 8;
    let all = |s: &Simulation<2>| s.n_particles() + s.n_ghosts();
    let gas = colliding_blocks_at::<2>(Iform::Fluid, 1.0, Fill::Gas);
    let m = gas.memory();
    assert!(gas.n_ghosts() > 0);
    assert_eq!(m.of("particles"), all(&gas) * per_particle);
    // (the lists hold each pair once or twice, in 16 bits at least, besides the Verlet lists)
    assert!(m.of("neighbour lists") >= 2 * gas.pairs() / 2);
    assert_eq!(m.of("stress rates") + m.of("gradients"), 0);
    assert!(m.total() > m.of("particles") + m.of("neighbour lists"));
    // the artificial stress Rᵢ, packed, with its flag of a nonzero Rᵢ, and no Cᵢ (the initial spacings
    // are h₀ / CSLH, and the averaged pressure is kept in the rates until the pair loop)
    let solid = colliding_blocks_at::<2>(Iform::Fluid, 1.0, Fill::Solid);
    // a kinematically hardening solid carries S and α, each packed
    assert_eq!(
        solid.memory().of("particles"),
        all(&solid) * (per_particle + 2 * packed)
    );
    // Johnson–Cook hardens isotropically: S only
    let jc = sheared_johnson_cook_block([0.0; 5], 0);
    assert_eq!(
        jc.memory().of("particles"),
        all(&jc) * (per_particle + packed)
    );
    assert_eq!(solid.memory().of("gradients"), all(&solid) * (packed + 1));
    // Cᵢ too
    let mut renormalised = colliding_blocks_at::<2>(Iform::FluidRenormalised, 1.0, Fill::Solid);
    renormalised.step().expect("step");
    assert_eq!(
        renormalised.memory().of("gradients"),
        all(&renormalised) * (tensor + packed + 1)
    );
}

/// The pair loops take the artificial stress's exponent n without a neighbour's part only when every
/// part has the same n (the pair's mean is then n to the bit).
#[test]
fn a_shared_artificial_stress_exponent_is_taken_only_when_every_part_has_it() {
    let mut sim = colliding_blocks_at::<2>(Iform::Fluid, 1.0, Fill::Solid);
    assert_eq!(sim.uniform_artificial_stress_n(), Some(4.0));
    sim.model.parts[1].section.artificial_stress_n = 3.0;
    assert_eq!(sim.uniform_artificial_stress_n(), None);
    sim.model.parts[0].section.artificial_stress_n = 3.0;
    assert_eq!(sim.uniform_artificial_stress_n(), Some(3.0));
    // (n + n)/2 overflows for the largest exponents: the pairs then take the mean as before
    for part in &mut sim.model.parts {
        part.section.artificial_stress_n = f64::MAX;
    }
    assert_eq!(sim.uniform_artificial_stress_n(), None);
}

/// The artificial stress reads the kernel-averaged pressure: a block at rest, compressed by 1 % on
/// average with a checkerboard of ±2 % in its density, has tensile particle pressures in every other
/// particle but no tension on the scale of the kernel, so its inside carries no Rᵢ; a block in uniform
/// tension carries the Rᵢ of its particles' own stress. Asked for the particle's own pressure (Gray et al.),
/// the checkerboard's tensile particles carry theirs.
#[test]
fn artificial_stress_ignores_particle_scale_pressure_scatter() {
    let block = |rho_of: &dyn Fn(usize, usize) -> f64, pressure: ArtificialStressPressure| {
        let mut p = Particles::<2>::new();
        let mut id = 1;
        for i in 0..14 {
            for j in 0..14 {
                let x = Vector::<2>::new(i as f64 + 0.5, j as f64 + 0.5);
                p.push(id, 0, x, 1.0, rho_of(i, j), 1.2);
                id += 1;
            }
        }
        let model = Model {
            particles: p,
            parts: vec![Part {
                id: 1,
                name: "block".into(),
                material: Material::Elastic(crate::material::ElasticMaterial {
                    rho0: 1.0,
                    e: 100.0,
                    pr: 0.3,
                }),
                section: Section {
                    artificial_stress: 0.3,
                    artificial_stress_pressure: pressure,
                    ..Section::default()
                },
            }],
            control: Control {
                end_time: 1.0,
                ..Control::default()
            },
            planes: vec![],
            gravity: Vector::<2>::zeros(),
            gravity_curve: vec![],
        };
        let mut sim = Simulation::<2>::new(model).expect("valid model");
        // p̄ again, as the evaluation computed it before the pair loop took its place
        sim.smoothed_pressure();
        sim
    };
    let inside = |sim: &Simulation<2>, i: usize| {
        let x = sim.particles().x[i];
        (3.0..11.0).contains(&x[0]) && (3.0..11.0).contains(&x[1])
    };
    let checkerboard = |i: usize, j: usize| {
        1.01 + if (i + j).is_multiple_of(2) {
            0.02
        } else {
            -0.02
        }
    };
    let scattered = block(&checkerboard, ArtificialStressPressure::Neighbourhood);
    let p = scattered.particles();
    let n = scattered.n_particles();
    let (mut tensile, mut count) = (0, 0);
    for i in (0..n).filter(|&i| inside(&scattered, i)) {
        count += 1;
        // the particle's own stress is tensile in every other particle...
        let own = Tensor::<2>::identity() * -p.p[i];
        if crate::solid::artificial_stress(&own, p.rho[i], 0.3) != Tensor::<2>::zeros() {
            tensile += 1;
        }
        // ...its neighbourhood's is compressive
        let p_bar = Simulation::<2>::p_bar(&scattered.rates, i);
        assert!(p_bar > 0.0, "{p_bar}");
        assert_eq!(
            scattered.grad.art.get(i),
            Tensor::<2>::zeros(),
            "particle {i}"
        );
    }
    assert!(2 * tensile >= count && count > 0, "{tensile} of {count}");
    let own_pressure = block(&checkerboard, ArtificialStressPressure::Particle);
    let p = own_pressure.particles();
    let mut carried = 0;
    for i in (0..n).filter(|&i| inside(&own_pressure, i)) {
        let own =
            crate::solid::artificial_stress(&(Tensor::<2>::identity() * -p.p[i]), p.rho[i], 0.3);
        assert!(
            (own_pressure.grad.art.get(i) - own).norm() <= 1e-12 * own.norm(),
            "particle {i}"
        );
        carried += usize::from(own != Tensor::<2>::zeros());
    }
    assert_eq!(carried, tensile);
    // uniform tension: the averaged pressure is the particles' own to round-off, and so is Rᵢ
    let stretched = block(&|_, _| 0.99, ArtificialStressPressure::Neighbourhood);
    let p = stretched.particles();
    for i in (0..stretched.n_particles()).filter(|&i| inside(&stretched, i)) {
        assert!(p.p[i] < 0.0);
        assert!((Simulation::<2>::p_bar(&stretched.rates, i) / p.p[i] - 1.0).abs() < 1e-12);
        let own =
            crate::solid::artificial_stress(&(Tensor::<2>::identity() * -p.p[i]), p.rho[i], 0.3);
        assert!(
            (stretched.grad.art.get(i) - own).norm() < 1e-12 * own.norm(),
            "particle {i}"
        );
    }
}

/// [`colliding_blocks`] with the velocities scaled by `speed`, and optionally of a liquid (`*EOS_LINEAR_POLYNOMIAL`
/// p = C1 μ, no pressure at rest) instead of the gas.
fn colliding_blocks_at<const D: usize>(iform: Iform, speed: f64, fill: Fill) -> Simulation<D> {
    let mut sim =
        Simulation::<D>::new(colliding_blocks_model(iform, speed, fill)).expect("valid model");
    for _ in 0..5 {
        sim.step().expect("step");
    }
    sim
}

/// The model of [`colliding_blocks_at`], before its first step.
pub(super) fn colliding_blocks_model<const D: usize>(
    iform: Iform,
    speed: f64,
    fill: Fill,
) -> Model<D> {
    let d = 0.05;
    let mut p = Particles::<D>::new();
    let mut id = 1;
    let layers = if D == 3 { 4 } else { 1 };
    for (part, x0, nx, rho, vx, h) in [(0, 0.0, 8, 1.0, 1.0, 1.2), (1, 0.42, 6, 2.0, -0.6, 1.5)] {
        for i in 0..nx {
            for j in 0..8 {
                for k in 0..layers {
                    let mut x = Vector::<D>::zeros();
                    x[0] = x0 + (i as f64 + 0.5) * d;
                    x[1] = (j as f64 + 0.5) * d;
                    if D == 3 {
                        x[2] = (k as f64 + 0.5) * d;
                    }
                    p.push(
                        id,
                        part,
                        x,
                        rho * d.powi(D as i32),
                        rho,
                        h * d * (1.0 + 0.01 * (id % 7) as f64),
                    );
                    let q = p.len() - 1;
                    p.v[q][0] = vx * speed;
                    p.v[q][1] = (-0.3 + 0.05 * (id % 5) as f64) * speed;
                    p.e[q] = (1.0 + 0.1 * (id % 3) as f64) / (0.4 * rho);
                    id += 1;
                }
            }
        }
    }
    let part = |id: u32, rho0: f64| Part {
        id,
        name: format!("block {id}"),
        material: match fill {
            Fill::Solid => Material::PlasticKinematic(crate::solid::PlasticKinematic {
                rho0,
                e: 10.0,
                pr: 0.3,
                sigy: 0.3,
                etan: 1.0,
                beta: 0.5,
                src: 0.0,
                srp: 0.0,
                fs: 1e20,
            }),
            Fill::Gas | Fill::Liquid(_) => Material::Null(NullMaterial {
                rho0,
                pc: f64::NEG_INFINITY,
                mu: 0.0,
                eos: match fill {
                    Fill::Liquid(k) => Eos::LinearPolynomial(crate::eos::LinearPolynomial {
                        c: [0.0, k, 0.0, 0.0, 0.0, 0.0, 0.0],
                        e0: 0.0,
                        v0: 1.0,
                    }),
                    _ => Eos::IdealGas(IdealGas { gamma: 1.4 }),
                },
            }),
        },
        section: Section {
            artificial_stress: if matches!(fill, Fill::Solid) {
                0.3
            } else {
                0.0
            },
            ..Section::default()
        },
    };
    let mut head = Vector::<D>::zeros();
    head[1] = 1.0;
    Model {
        particles: p,
        parts: vec![part(1, 1.0), part(2, 2.0)],
        control: Control {
            iform,
            end_time: 1.0,
            viscosity: crate::monaghan_viscosity::MonaghanViscosity {
                alpha: 1.0,
                beta: 2.0,
            },
            ..Control::default()
        },
        planes: vec![SymmetryPlane::rigid_wall(Vector::<D>::zeros(), head).expect("plane")],
        gravity: Vector::<D>::zeros(),
        gravity_curve: vec![],
    }
}

fn same_rates<const D: usize>(iform: Iform) {
    let sim = colliding_blocks::<D>(iform);
    assert!(sim.needs.walls);
    same_rates_of(iform, sim);
    // and by a symmetry plane, whose ghosts have no wall's rule (the loops' copies without walls)
    let mut model = colliding_blocks::<D>(iform).model;
    for plane in &mut model.planes {
        plane.wall = false;
    }
    let mut sim = Simulation::<D>::new(model).expect("valid model");
    for _ in 0..5 {
        sim.step().expect("step");
    }
    assert!(!sim.needs.walls);
    same_rates_of(iform, sim);
}

/// The pair loops of `sim` give the general loop's rates (and the gradient pass the full lists'
/// gradients and stress rates) over full and over half lists, to round-off, and the same neighbour counts.
fn same_rates_of<const D: usize>(iform: Iform, mut sim: Simulation<D>) {
    // (split among the threads, however small the model: the serial passes are compared at the end)
    sim.set_serial(false);
    // in cell order (as sorting by cell leaves them), so that the half-pair loop has many slabs
    sim.reorder_by_cell(None);
    sim.evaluate();
    assert!(sim.n_ghosts() > 0);
    let n = sim.n_real;
    sim.fill_inverses();
    let skin = sim.lists.skin;
    assert!(skin > 0.0);
    sim.build_lists(skin, false);
    sim.refine_lists();
    assert!(!sim.lists.cells.is_half());
    let exact = sim.lists.cells.exact();
    let full_counts: Vec<u32> = (0..n).map(|i| exact.count(i) as u32).collect();
    sim.gradients();
    let full_grads = (sim.grad.corr.clone(), sim.grad.art.clone());
    sim.pair_loop(PairLoop::General);
    // (the pair loop sums the solids' velocity gradients)
    let full_stress_rates = sim.stress_rates.clone();
    let general = sim.rates.clone();
    sim.pair_loop(PairLoop::Fastest);
    let scalar = sim.rates.clone();
    // the half-pair loop, over slabs small enough that there are several: both parities run, and
    // the first writes across a slab boundary
    sim.build_lists(skin, true);
    sim.lists
        .cells
        .built_lists()
        .slabs(n, 8, &mut sim.lists.slabs);
    assert!(sim.lists.slabs.len() >= 4, "slabs {:?}", sim.lists.slabs);
    sim.refine_lists();
    assert!(sim.lists.cells.is_half());
    sim.gradients();
    sim.pair_loop(PairLoop::Fastest);
    compare_gradients(
        iform,
        (n, sim.needs.solid),
        ((&full_grads.0, &full_grads.1), &full_stress_rates),
        ((&sim.grad.corr, &sim.grad.art), &sim.stress_rates),
    );
    let half = sim.rates.clone();
    assert_eq!(
        sim.model.particles.neighbours[..n],
        full_counts,
        "{iform:?}: neighbour counts"
    );
    for (name, fastest) in [("scalar", scalar), ("half pairs", half)] {
        compare_rates(iform, name, n, &general, &fastest);
    }
    // the same passes on the calling thread alone, slab after slab: the same bits
    let split = format!(
        "{:?}",
        (&sim.rates, &sim.grad.corr, &sim.grad.art, &sim.stress_rates)
    );
    sim.set_serial(true);
    sim.build_lists(skin, true);
    sim.lists
        .cells
        .built_lists()
        .slabs(n, 8, &mut sim.lists.slabs);
    sim.refine_lists();
    sim.gradients();
    sim.pair_loop(PairLoop::Fastest);
    let serial = format!(
        "{:?}",
        (&sim.rates, &sim.grad.corr, &sim.grad.art, &sim.stress_rates)
    );
    assert!(split == serial, "{iform:?}: serial passes differ");
}

/// The gradient pass's Cᵢ and Rᵢ.
type GradientSlices<'a, const D: usize> = (&'a [Tensor<D>], &'a SymTensors<D>);

/// Asserts that the gradient pass and the pair loop over half lists give the full lists' corrections,
/// artificial stresses and stress rates to 1e-13 of each one's largest value (skipping those the model
/// does not have).
fn compare_gradients<const D: usize>(
    iform: Iform,
    (n, solid): (usize, bool),
    full: (GradientSlices<D>, &[StressRate<D>]),
    half: (GradientSlices<D>, &[StressRate<D>]),
) {
    type Field<'a, const D: usize> = (&'a str, Vec<Tensor<D>>, Vec<Tensor<D>>);
    let rates = |r: &[StressRate<D>], f: &dyn Fn(&StressRate<D>) -> Tensor<D>| {
        r.iter().take(n).map(f).collect::<Vec<_>>()
    };
    let unpacked = |t: &SymTensors<D>| (0..t.len().min(n)).map(|i| t.get(i)).collect();
    let fields: [Field<D>; 4] = [
        (
            "C",
            full.0 .0.iter().take(n).copied().collect(),
            half.0 .0.iter().take(n).copied().collect(),
        ),
        ("R", unpacked(full.0 .1), unpacked(half.0 .1)),
        ("dS", rates(full.1, &|r| r.ds), rates(half.1, &|r| r.ds)),
        (
            "eps rate",
            rates(full.1, &|r| Tensor::<D>::identity() * r.eps_rate),
            rates(half.1, &|r| Tensor::<D>::identity() * r.eps_rate),
        ),
    ];
    // (the solids of these tests have the artificial stress)
    // (the plain forms have no Cᵢ, the renormalised ones must)
    assert_eq!(
        fields[0].1.is_empty(),
        !iform.is_renormalised(),
        "{iform:?}: C"
    );
    for (name, a, b) in fields {
        // (a model without it: the half lists' pass may keep the buffer it summed M or L₀ in, which
        // nothing reads)
        if a.is_empty() {
            continue;
        }
        assert_eq!(a.len(), b.len(), "{name}");
        let s = a.iter().map(|t| t.norm()).fold(0.0, f64::max);
        assert!(
            !(solid && !a.is_empty() && s == 0.0),
            "{iform:?}: {name} is zero everywhere: the test exercises nothing"
        );
        for i in 0..a.len() {
            let diff = (a[i] - b[i]).norm();
            assert!(
                diff <= 1e-13 * s,
                "{iform:?}, half lists: {name} of particle {i}: {diff:e} of {s:e}"
            );
        }
    }
}

/// Asserts `fastest` equals `general` to 1e-13 of each rate's largest value.
fn compare_rates<const D: usize>(
    iform: Iform,
    loop_name: &str,
    n: usize,
    general: &[Rate<D>],
    fastest: &[Rate<D>],
) {
    let scale =
        |f: &dyn Fn(&Rate<D>) -> f64| general[..n].iter().map(|r| f(r).abs()).fold(0.0, f64::max);
    type Field<'a, const D: usize> = (&'a str, &'a dyn Fn(&Rate<D>) -> f64);
    let fields: [Field<D>; 5] = [
        ("|a|", &|r| r.a.norm()),
        ("drho", &|r| r.drho),
        ("de", &|r| r.de),
        ("div v", &|r| r.div_v),
        ("mu max", &|r| r.mu_max),
    ];
    for (name, f) in fields {
        let s = scale(f);
        assert!(
            s > 0.0,
            "{name} is zero everywhere: the test exercises nothing"
        );
        for i in 0..n {
            let diff = if name == "|a|" {
                (general[i].a - fastest[i].a).norm()
            } else {
                (f(&general[i]) - f(&fastest[i])).abs()
            };
            assert!(
                diff <= 1e-13 * s,
                "{iform:?}, {loop_name} loop: {name} of particle {i}: {diff:e} of {s:e}"
            );
        }
    }
}

/// Runs `steps` steps of the colliding blocks with the default skin and with lists rebuilt at every step:
/// the same particles (by id) to round-off, and the skin's run built its lists fewer times.
fn skin_changes_nothing_but_round_off<const D: usize>(iform: Iform, steps: usize) {
    // liquid blocks meeting at about Mach 0.1 (a weakly compressible flow): the skin lasts some steps
    let mut reused = colliding_blocks_at::<D>(iform, 0.1, Fill::Liquid(1.0));
    let mut rebuilt = colliding_blocks_at::<D>(iform, 0.1, Fill::Liquid(1.0));
    rebuilt.set_neighbour_skin(0.0);
    reused.set_neighbour_skin(DEFAULT_SKIN_FRACTION);
    let (b0, r0) = (reused.neighbour_builds(), rebuilt.neighbour_builds());
    for _ in 0..steps {
        reused.step().expect("step");
        rebuilt.step().expect("step");
    }
    let builds = reused.neighbour_builds() - b0;
    assert_eq!(rebuilt.neighbour_builds() - r0, steps as u64);
    assert!(
        builds < steps as u64 / 2,
        "{iform:?}: {builds} builds in {steps} steps"
    );
    // (the time steps follow the rates, equal to round-off: the half lists' slabs, and with them the
    // order of the sums, differ between lists reused and rebuilt)
    assert!((reused.time() / rebuilt.time() - 1.0).abs() < 1e-12);
    let (a, b) = (reused.particles(), rebuilt.particles());
    let n = reused.n_particles();
    let by_id =
        |p: &crate::particles::Particles<D>, id: u64| (0..n).find(|&k| p.id[k] == id).expect("id");
    let scale_v = (0..n).map(|k| b.v[k].norm()).fold(0.0, f64::max);
    let scale_e = (0..n).map(|k| b.e[k].abs()).fold(0.0, f64::max);
    for i in 0..n {
        let j = by_id(a, b.id[i]);
        assert!(
            (a.x[j] - b.x[i]).norm() < 1e-12,
            "{iform:?} x of id {}",
            b.id[i]
        );
        assert!(
            (a.v[j] - b.v[i]).norm() < 1e-10 * scale_v,
            "{iform:?} v of id {}",
            b.id[i]
        );
        assert!(
            (a.rho[j] - b.rho[i]).abs() < 1e-10 * b.rho[i],
            "{iform:?} rho of id {}",
            b.id[i]
        );
        assert!(
            (a.e[j] - b.e[i]).abs() < 1e-10 * scale_e,
            "{iform:?} e of id {}",
            b.id[i]
        );
        assert_eq!(
            a.neighbours[j], b.neighbours[i],
            "{iform:?} neighbours of id {}",
            b.id[i]
        );
    }
}

/// Verlet lists (reused while the particles stay within the skin, refined to the exact pairs at every
/// step, ghosts moved with their parents) give the run of lists rebuilt at every step, to round-off.
#[test]
fn verlet_lists_give_the_run_of_lists_rebuilt_every_step() {
    for iform in [Iform::Standard, Iform::FluidRenormalised] {
        skin_changes_nothing_but_round_off::<2>(iform, 40);
        skin_changes_nothing_but_round_off::<3>(iform, 20);
    }
}

/// A run of the plain-fluid half loop without exact lists is, to the bit, the run that refines them at
/// every step: each form, a rigid wall's ghosts and a symmetry plane's (some made for the skin only,
/// out of range), lists reused and rebuilt. (That the exact lists mark the pairs the loop's own test
/// keeps, in the same order, is the neighbour search's test.)
#[test]
fn narrowing_the_verlet_lists_in_the_loop_changes_no_bit() {
    fn run<const D: usize>(iform: Iform, wall: bool, steps: usize) {
        let model = || {
            let mut model = colliding_blocks_at::<D>(iform, 0.1, Fill::Liquid(1.0)).model;
            for plane in &mut model.planes {
                plane.wall = wall;
            }
            model
        };
        let mut narrowed = Simulation::<D>::new(model()).expect("valid model");
        let mut refined = Simulation::<D>::new(model()).expect("valid model");
        refined.lists.narrow_in_loop = false;
        let (mut skin_ghosts, b0) = (0, narrowed.neighbour_builds());
        for _ in 0..steps {
            narrowed.step().expect("step");
            refined.step().expect("step");
            assert!(
                narrowed.lists.narrowing && !refined.lists.narrowing,
                "{iform:?}"
            );
            // no exact lists kept where the loop narrows
            assert!(narrowed.lists.cells.exact().is_empty());
            assert!(!refined.lists.cells.exact().is_empty());
            skin_ghosts += narrowed.ghosts.live.iter().filter(|&&live| !live).count();
            let (a, b) = (narrowed.particles(), refined.particles());
            assert_eq!(
                narrowed.time().to_bits(),
                refined.time().to_bits(),
                "{iform:?}"
            );
            let n = narrowed.n_particles();
            for i in 0..n {
                assert_eq!(a.id[i], b.id[i]);
                for k in 0..D {
                    assert_eq!(a.x[i][k].to_bits(), b.x[i][k].to_bits(), "{iform:?} x");
                    assert_eq!(a.v[i][k].to_bits(), b.v[i][k].to_bits(), "{iform:?} v");
                }
                assert_eq!(a.rho[i].to_bits(), b.rho[i].to_bits(), "{iform:?} rho");
                assert_eq!(a.e[i].to_bits(), b.e[i].to_bits(), "{iform:?} e");
                assert_eq!(a.h[i].to_bits(), b.h[i].to_bits(), "{iform:?} h");
                assert_eq!(a.p[i].to_bits(), b.p[i].to_bits(), "{iform:?} p");
                assert_eq!(a.neighbours[i], b.neighbours[i], "{iform:?} neighbours");
            }
            assert_eq!(narrowed.pairs, refined.pairs);
        }
        // the lists were reused (so narrowed) and rebuilt, and some ghosts were out of range
        let builds = narrowed.neighbour_builds() - b0;
        assert!(
            builds > 0 && builds < steps as u64 / 2,
            "{iform:?}: {builds} builds"
        );
        assert!(skin_ghosts > 0, "{iform:?}: no ghost out of range");
    }
    for iform in [Iform::Standard, Iform::Symmetric, Iform::Fluid] {
        for wall in [true, false] {
            run::<2>(iform, wall, 40);
            run::<3>(iform, wall, 15);
        }
    }
}

/// The scalar pair loop of the plain fluid forms gives the general loop's rates to round-off.
#[test]
fn plain_fluid_pair_loop_matches_the_general_one() {
    for iform in [Iform::Standard, Iform::Symmetric, Iform::Fluid] {
        same_rates::<2>(iform);
        same_rates::<3>(iform);
    }
}

/// Over half lists, the general pair loop and the gradient pass of solids (every approximation, the
/// artificial stress, plastic flow, a rigid wall's ghosts) give what they give over full lists, to
/// round-off; and renormalised fluids too.
#[test]
fn half_lists_give_the_full_lists_rates_for_solids() {
    for iform in [
        Iform::Standard,
        Iform::StandardRenormalised,
        Iform::Symmetric,
        Iform::SymmetricRenormalised,
        Iform::Fluid,
        Iform::FluidRenormalised,
    ] {
        for fill in [Fill::Solid, Fill::Gas] {
            same_rates_of(iform, colliding_blocks_at::<2>(iform, 1.0, fill));
            same_rates_of(iform, colliding_blocks_at::<3>(iform, 1.0, fill));
        }
    }
}

/// The general pair loops skip the artificial stress of a pair whose Rᵢ and Rⱼ are both zero without
/// reading either: the same rates, to the bit, as summing every pair's (Rᵢ + Rⱼ) fⁿ. Colliding blocks of
/// metal, where some particles have an Rᵢ and others none, plain and renormalised (whose gradient pass
/// sums the averaged pressure itself).
#[test]
fn pairs_without_artificial_stress_skip_it_exactly() {
    fn run<const D: usize>(iform: Iform) {
        let mut sim = colliding_blocks_at::<D>(iform, 1.0, Fill::Solid);
        for _ in 0..20 {
            sim.step().expect("step");
        }
        assert!(sim.lists.cells.is_half());
        sim.gradients();
        let total = sim.grad.art_on.len();
        let on = sim.grad.art_on.iter().filter(|&&on| on).count();
        assert!(
            on > 0 && on < total,
            "{iform:?}: {on} of {total} with an Rᵢ"
        );
        for (k, on) in sim.grad.art.nonzero().enumerate() {
            assert_eq!(sim.grad.art_on[k], on);
        }
        sim.pair_loop(PairLoop::Fastest);
        let skipping = format!("{:?}", (&sim.rates, &sim.stress_rates));
        sim.gradients();
        sim.grad.art_on.fill(true);
        sim.pair_loop(PairLoop::Fastest);
        let summing = format!("{:?}", (&sim.rates, &sim.stress_rates));
        assert!(skipping == summing, "{iform:?}: the skip changed the rates");
    }
    for iform in [Iform::Standard, Iform::StandardRenormalised] {
        run::<2>(iform);
        run::<3>(iform);
    }
}

/// The step's updates (the predictor, and the corrector with the stress return, the EOS, the rigid
/// wall's reflected particles and the next time step) give the same bits in chunks of a few particles
/// on several threads as in one pass: blocks of kinematically hardening metal and of gas thrown at a
/// rigid wall. The time step the corrector finds is the one the new state gives.
#[test]
fn chunked_updates_give_the_one_pass_bits() {
    fn run<const D: usize>(iform: Iform, fill: Fill, steps: usize) {
        // the blocks moved 3/5 of a spacing through the wall (at y = 0): the bottom row, spread over the
        // whole array, is reflected at once and the rows above it after
        let through_the_wall = || {
            let mut sim = colliding_blocks_at::<D>(iform, 1.0, fill);
            for x in &mut sim.model.particles.x[..sim.n_real] {
                x[1] -= 0.03;
            }
            sim.invalidate_lists();
            sim
        };
        let mut one = through_the_wall();
        one.set_parallel_pairs(usize::MAX);
        let mut split = through_the_wall();
        split.set_parallel_pairs(0);
        split.threads.update_chunk = 8;
        if matches!(fill, Fill::Solid) {
            assert!(split.needs.kinematic && !split.half.alpha.is_empty());
        }
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(3)
            .build()
            .expect("pool");
        // the reflected particles beyond the first chunk
        let mut reflected = 0;
        for _ in 0..steps {
            one.step().expect("step");
            pool.install(|| split.step().expect("step"));
            reflected += split
                .half
                .reflected
                .iter()
                .filter(|&&(i, _)| i >= 8)
                .count();
            // the corrector's time step is the one the particles' new state gives
            let dt = split.dt();
            assert_eq!(split.next_dt().expect("dt"), dt);
        }
        assert!(reflected >= 5, "{reflected} reflected");
        assert_eq!(one.time(), split.time());
        assert!(
            format!("{:?}", one.particles()) == format!("{:?}", split.particles()),
            "{D}-D: the particles differ"
        );
    }
    run::<2>(Iform::Standard, Fill::Solid, 40);
    run::<3>(Iform::Standard, Fill::Solid, 20);
    // (the gas pushed through the wall turns a density negative at step 37, which stops a run)
    run::<2>(Iform::Standard, Fill::Gas, 30);
    // (a renormalised form's corrections stiffen the time step)
    run::<2>(Iform::StandardRenormalised, Fill::Solid, 40);
}
