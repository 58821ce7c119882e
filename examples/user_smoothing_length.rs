//! `*SECTION_SPH_USER` in sph: plug your own smoothing-length law into the solver.
//!
//! LS-DYNA lets a user define the variation of h in a Fortran subroutine; in sph it is a Rust type that
//! implements `SmoothingLengthLaw`. This one sets h = h₀ (ρ₀/ρ)^(1/D), so h follows the local spacing
//! through the density, and is used on a 2-D block of gas expanding into vacuum.
//!
//! Run it with `cargo run --release --example user_smoothing_length`.

use std::sync::Arc;

use sph::core::eos::{Eos, IdealGas};
use sph::core::smoothing_length::{HState, SmoothingLengthLaw};
use sph::core::{
    Control, Material, Model, NullMaterial, Part, Particles, Section, Simulation, Vector,
};

/// h = h₀ (ρ₀/ρ)^(1/D), with a floor at half of h₀.
#[derive(Debug)]
struct FollowDensity;

impl SmoothingLengthLaw for FollowDensity {
    fn name(&self) -> &str {
        "follow-density"
    }
    fn advance(&self, s: &HState, _dt: f64) -> f64 {
        (s.h0 * (s.rho0 / s.rho).powf(1.0 / s.dim as f64)).max(0.5 * s.h0)
    }
}

fn main() -> Result<(), sph::core::CoreError> {
    let d = 0.02;
    let mut particles = Particles::<2>::new();
    let mut id = 1;
    for i in 0..20 {
        for j in 0..20 {
            let x = Vector::<2>::new((i as f64 + 0.5) * d, (j as f64 + 0.5) * d);
            particles.push(id, 0, x, d * d, 1.0, 1.2 * d);
            let k = particles.len() - 1;
            particles.e[k] = 2.5; // p = 1
            id += 1;
        }
    }
    let model = Model {
        particles,
        parts: vec![Part {
            id: 1,
            name: "gas".into(),
            material: Material::Null(NullMaterial {
                rho0: 1.0,
                pc: f64::NEG_INFINITY,
                mu: 0.0,
                eos: Eos::IdealGas(IdealGas { gamma: 1.4 }),
            }),
            section: Section {
                hmax: 4.0,
                law: Arc::new(FollowDensity),
                ..Section::default()
            },
        }],
        control: Control {
            end_time: 0.05,
            ..Control::default()
        },
        planes: vec![],
        gravity: Vector::<2>::zeros(),
        gravity_curve: vec![],
    };
    let mut sim = Simulation::<2>::new(model)?;
    let e0 = sim.diagnostics().total;
    while sim.time() < 0.05 {
        sim.limit_dt(0.05 - sim.time());
        sim.step()?;
    }
    let p = sim.particles();
    let n = sim.n_particles();
    let (hmin, hmax) = (0..n).fold((f64::INFINITY, 0.0f64), |(a, b), i| {
        (a.min(p.h[i]), b.max(p.h[i]))
    });
    let d1 = sim.diagnostics();
    println!(
        "{} steps to t = {:.3}: h from {hmin:.4} to {hmax:.4} (h0 = {:.4}), energy drift {:.2e}",
        sim.step_count(),
        sim.time(),
        1.2 * d,
        (d1.total - e0) / e0
    );
    Ok(())
}
