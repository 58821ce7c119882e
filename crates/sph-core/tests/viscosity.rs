//! `*MAT_NULL` MU: the viscous stress of a linear shear flow, and viscous heating that conserves total energy.

use sph_core::eos::{Eos, Murnaghan};
use sph_core::{
    Control, Iform, Material, Model, NullMaterial, Part, Particles, Section, Simulation, Vector,
};

fn shear_block(mu: f64, rate: f64) -> Model<2> {
    let d = 0.05;
    let n = 20;
    let mut p = Particles::<2>::new();
    for i in 0..n {
        for j in 0..n {
            let x = Vector::<2>::new((i as f64 + 0.5) * d, (j as f64 + 0.5) * d);
            p.push(
                (i * n + j + 1) as u64,
                0,
                x,
                1000.0 * d * d,
                1000.0,
                1.2 * d,
            );
            let k = p.len() - 1;
            p.v[k] = Vector::<2>::new(rate * (x[1] - 0.5), 0.0);
        }
    }
    Model {
        particles: p,
        parts: vec![Part {
            id: 1,
            name: "oil".into(),
            material: Material::Null(NullMaterial {
                rho0: 1000.0,
                pc: f64::NEG_INFINITY,
                mu,
                eos: Eos::Murnaghan(Murnaghan::from_sound_speed(7.0, 20.0, 1000.0)),
            }),
            section: Section::default(),
        }],
        control: Control {
            iform: Iform::Symmetric,
            end_time: 1.0,
            viscosity: sph_core::monaghan_viscosity::MonaghanViscosity {
                alpha: 0.0,
                beta: 0.0,
            },
            ..Control::default()
        },
        planes: vec![],
        gravity: Vector::<2>::zeros(),
        gravity_curve: vec![],
    }
}

#[test]
fn linear_shear_gives_s_xy_equal_mu_times_shear_rate() {
    let (mu, rate) = (2.0, 3.0);
    let sim = Simulation::<2>::new(shear_block(mu, rate)).expect("model");
    let p = sim.particles();
    let mut checked = 0;
    for i in 0..sim.n_particles() {
        let x = p.x[i];
        // interior particles: full kernel support inside the block
        if (0.15..0.85).contains(&x[0]) && (0.15..0.85).contains(&x[1]) {
            let sxy = p.deviatoric_stress(i)[(0, 1)];
            assert!(
                (sxy - mu * rate).abs() < 0.02 * mu * rate,
                "S_xy = {sxy} at {x:?}"
            );
            let s = p.deviatoric_stress(i);
            assert!(s[(0, 0)].abs() < 1e-9 && s[(1, 1)].abs() < 1e-9);
            checked += 1;
        }
    }
    assert!(checked > 100);
}

#[test]
fn viscous_work_goes_into_internal_energy() {
    let mut sim = Simulation::<2>::new(shear_block(50.0, 3.0)).expect("model");
    let d0 = sim.diagnostics();
    let mut last_kinetic = d0.kinetic;
    for _ in 0..300 {
        let d = sim.step().expect("step");
        assert!(
            d.kinetic <= last_kinetic * (1.0 + 1e-9),
            "kinetic energy grew"
        );
        last_kinetic = d.kinetic;
    }
    let d1 = sim.diagnostics();
    let lost = d0.kinetic - d1.kinetic;
    println!(
        "viscous shear: kinetic {:.4e} -> {:.4e}, internal +{:.4e}, total drift {:.2e}",
        d0.kinetic,
        d1.kinetic,
        d1.internal - d0.internal,
        (d1.total - d0.total) / d0.total
    );
    assert!(lost > 0.01 * d0.kinetic, "viscosity did not act");
    assert!(((d1.total - d0.total) / d0.total).abs() < 1e-3);
}
