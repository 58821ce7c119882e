//! Solid mechanics in the solver: the renormalised velocity gradient is exact for linear fields, elastic
//! blocks conserve momentum, and an elastic bar hitting a rigid wall gives the contact stress ρ c v and the
//! contact time 2L/c of one-dimensional wave theory.

use sph_core::{
    Control, ElasticMaterial, Iform, Material, Model, Part, Particles, Section, Simulation,
    SymmetryPlane, Tensor, Vector,
};

fn elastic(rho0: f64, e: f64, pr: f64) -> Material {
    Material::Elastic(ElasticMaterial { rho0, e, pr })
}

fn part(id: u32, material: Material) -> Part {
    Part {
        id,
        name: format!("part {id}"),
        material,
        section: Section::default(),
    }
}

fn model<const D: usize>(particles: Particles<D>, parts: Vec<Part>, iform: Iform) -> Model<D> {
    Model {
        particles,
        parts,
        control: Control {
            iform,
            end_time: 1.0,
            ..Control::default()
        },
        planes: vec![],
        gravity: Vector::<D>::zeros(),
        gravity_curve: vec![],
    }
}

/// A 2-D irregular cloud (a lattice with ±20 % random-like offsets) moving with v = A x, A symmetric.
fn cloud(a: Tensor<2>) -> Particles<2> {
    let d = 0.1;
    let mut p = Particles::<2>::new();
    let mut id = 1;
    for i in 0..20 {
        for j in 0..20 {
            // deterministic pseudo-random offsets
            let s = ((i * 7919 + j * 104_729) % 1000) as f64 / 1000.0 - 0.5;
            let t = ((i * 3571 + j * 7907) % 1000) as f64 / 1000.0 - 0.5;
            let x = Vector::<2>::new((i as f64 + 0.4 * s) * d, (j as f64 + 0.4 * t) * d);
            p.push(id, 0, x, 1000.0 * d * d, 1000.0, 1.3 * d);
            let k = p.len() - 1;
            p.v[k] = a * x;
            id += 1;
        }
    }
    p
}

#[test]
fn renormalised_gradients_differentiate_linear_fields_exactly() {
    let a = Tensor::<2>::new(0.3, 0.1, 0.1, -0.2);
    let (e, pr) = (1e6, 0.25);
    let g = e / (2.0 * (1.0 + pr));
    let exact = sph_core::solid::deviator(&a) * (2.0 * g);
    let worst = |iform: Iform| {
        let sim = Simulation::<2>::new(model(
            cloud(a),
            vec![part(1, elastic(1000.0, e, pr))],
            iform,
        ))
        .expect("valid model");
        let st = sim.state();
        // particles whose support lies inside the cloud (the renormalisation also fixes the boundary
        // deficiency, but the plain form's boundary error would dominate the comparison)
        let mut worst: f64 = 0.0;
        for (k, x) in st.particles.x.iter().enumerate() {
            if x.iter().all(|&c| c > 0.45 && c < 1.45) {
                worst = worst.max((st.rates.stress[k] - exact).norm() / exact.norm());
            }
        }
        (worst, sim.renormalisation_fallbacks())
    };
    for iform in [
        Iform::StandardRenormalised,
        Iform::SymmetricRenormalised,
        Iform::FluidRenormalised,
    ] {
        let (w, fallbacks) = worst(iform);
        println!(
            "IFORM {}: relative error of 2G dev D {w:.2e}, {fallbacks} fallbacks",
            iform.number()
        );
        assert!(w < 1e-10, "IFORM {}: {w}", iform.number());
    }
    let (plain, _) = worst(Iform::Standard);
    println!("IFORM 0 on the same cloud: {plain:.2e}");
    assert!(
        plain > 1e-2,
        "the plain gradient should be measurably wrong here: {plain}"
    );
}

/// Two elastic blocks colliding in free space: the symmetric and renormalised forms conserve momentum to
/// round-off.
#[test]
fn colliding_elastic_blocks_conserve_momentum() {
    for iform in [
        Iform::Symmetric,
        Iform::SymmetricRenormalised,
        Iform::Standard,
        Iform::StandardRenormalised,
    ] {
        let d = 0.01;
        let mut p = Particles::<2>::new();
        let mut id = 1;
        for (part, x0, nx, vx) in [(0usize, 0.0, 10, 20.0), (1, 0.105, 8, -30.0)] {
            for i in 0..nx {
                for j in 0..10 {
                    let x = Vector::<2>::new(x0 + (i as f64 + 0.5) * d, (j as f64 + 0.5) * d);
                    p.push(id, part, x, 2700.0 * d * d, 2700.0, 1.2 * d);
                    let k = p.len() - 1;
                    p.v[k] = Vector::<2>::new(vx, 0.3 * vx);
                    id += 1;
                }
            }
        }
        let section = Section {
            artificial_stress: 0.3,
            ..Section::default()
        };
        let parts = (1..=2)
            .map(|id| Part {
                section: section.clone(),
                ..part(id, elastic(2700.0, 70e9, 0.33))
            })
            .collect();
        let mut sim = Simulation::<2>::new(model(p, parts, iform)).expect("valid model");
        let d0 = sim.diagnostics();
        let scale = sim.momentum_scale();
        let mut worst: f64 = 0.0;
        let mut d = d0;
        for _ in 0..300 {
            d = sim.step().expect("step");
            for a in 0..2 {
                worst = worst.max((d.momentum[a] - d0.momentum[a]).abs() / scale);
            }
        }
        let drift = (d.total - d0.total) / d0.total;
        println!(
            "IFORM {}: momentum {worst:.1e}, energy drift {drift:.2e} over 300 steps",
            iform.number()
        );
        assert!(worst < 1e-12, "IFORM {}: {worst}", iform.number());
        assert!(
            drift.abs() < 1e-2,
            "IFORM {}: energy drift {drift}",
            iform.number()
        );
    }
}

/// A 1-D elastic bar (ν = 0, so the uniaxial-strain modulus is E and c = √(E/ρ)) hits a rigid wall at
/// speed v: the wall stress is ρ c v and the bar leaves the wall after 2L/c. On a symmetry plane instead
/// (which holds tension: the mirror bar pulls back) it never leaves.
#[test]
fn elastic_bar_on_a_rigid_wall() {
    let (stress, expected, left, t_contact) = bar_impact(true);
    let t_left = left.expect("the bar leaves the wall");
    println!(
        "wall stress {stress:.4e} vs ρcv {expected:.4e} ({:+.2} %); contact {t_left:.4e} s vs 2L/c {t_contact:.4e} s ({:+.2} %)",
        100.0 * (stress / expected - 1.0),
        100.0 * (t_left / t_contact - 1.0)
    );
    assert!((stress / expected - 1.0).abs() < 0.05);
    assert!((t_left / t_contact - 1.0).abs() < 0.05);
    let (stress, _, left, _) = bar_impact(false);
    assert!((stress / expected - 1.0).abs() < 0.05);
    assert_eq!(left, None, "a symmetry plane holds the bar");
}

/// (mean wall stress over the middle of the contact, ρcv, the time the bar leaves, 2L/c).
fn bar_impact(wall: bool) -> (f64, f64, Option<f64>, f64) {
    let (rho, e, v0, len): (f64, f64, f64, f64) = (7800.0, 200e9, 5.0, 0.1);
    let c = (e / rho).sqrt();
    let n = 200;
    let d = len / n as f64;
    let mut p = Particles::<1>::new();
    for i in 0..n {
        p.push(
            i as u64 + 1,
            0,
            Vector::<1>::new((i as f64 + 0.5) * d),
            rho * d,
            rho,
            1.2 * d,
        );
        p.v[i] = Vector::<1>::new(-v0);
    }
    let mut m = model(p, vec![part(1, elastic(rho, e, 0.0))], Iform::Standard);
    m.planes = vec![if wall {
        SymmetryPlane::<1>::rigid_wall(Vector::<1>::zeros(), Vector::<1>::new(1.0))
    } else {
        SymmetryPlane::<1>::from_tail_head(Vector::<1>::zeros(), Vector::<1>::new(1.0))
    }
    .expect("plane")];
    let mut sim = Simulation::<1>::new(m).expect("valid model");
    let t_contact = 2.0 * len / c;
    let mut stresses = Vec::new();
    let mut left_at = None;
    while sim.time() < 1.5 * t_contact {
        sim.step().expect("step");
        let p = sim.particles();
        // the particle at the wall: the smallest x
        let k = (0..sim.n_particles())
            .min_by(|&a, &b| p.x[a][0].total_cmp(&p.x[b][0]))
            .expect("particles");
        let t = sim.time();
        if t > 0.2 * t_contact && t < 0.8 * t_contact {
            stresses.push(p.deviatoric_stress(k)[(0, 0)] - p.p[k]);
        }
        if left_at.is_none() && t > 0.5 * t_contact && p.v[k][0] > 0.5 * v0 {
            left_at = Some(t);
        }
    }
    let mean = stresses.iter().sum::<f64>() / stresses.len() as f64;
    (mean, -rho * c * v0, left_at, t_contact)
}

/// A particle that crosses a rigid wall within a step is put back at its mirror image with its velocity
/// mirrored too, whole: the half-step velocity the corrector starts from is the reflected one, not the
/// mean of the start's and the reflected prediction (which would leave it no normal velocity). With no
/// forces (the particles interact only from a time after the run) the velocity is mirrored to the bit,
/// and stays so on the way out.
#[test]
fn a_particle_through_a_rigid_wall_comes_back_with_its_velocity_mirrored() {
    let mut p = Particles::<2>::new();
    p.push(1, 0, Vector::<2>::new(0.01, 0.3), 1e-3, 1000.0, 0.05);
    p.v[0] = Vector::<2>::new(-1.0, 0.5);
    p.push(2, 0, Vector::<2>::new(0.5, 0.3), 1e-3, 1000.0, 0.05);
    p.v[1] = Vector::<2>::new(-1.0, 0.5);
    let mut m = model(
        p,
        vec![part(1, elastic(1000.0, 1e-3, 0.3))],
        Iform::Standard,
    );
    m.control.start = 1e9;
    m.planes =
        vec![
            SymmetryPlane::<2>::rigid_wall(Vector::<2>::zeros(), Vector::<2>::new(1.0, 0.0))
                .expect("wall"),
        ];
    let mut sim = Simulation::<2>::new(m).expect("valid model");
    let dt = sim.dt();
    assert!(
        dt > 0.01 && dt < 0.5,
        "the first step crosses the wall: dt {dt}"
    );
    sim.step().expect("step");
    let p = sim.particles();
    assert_eq!(p.v[0], Vector::<2>::new(1.0, 0.5), "mirrored velocity");
    let x = Vector::<2>::new(dt - 0.01, 0.3 + 0.5 * dt);
    assert!(
        (p.x[0] - x).norm() < 1e-15,
        "mirrored position {:?}",
        p.x[0]
    );
    // the particle that did not reach the wall keeps its velocity
    assert_eq!(p.v[1], Vector::<2>::new(-1.0, 0.5));
    sim.step().expect("step");
    assert_eq!(sim.particles().v[0], Vector::<2>::new(1.0, 0.5));
}
