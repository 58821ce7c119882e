//! Two ideal-gas blocks colliding in free space: linear momentum is conserved to round-off by every
//! formulation (all pair terms are antisymmetric) and total energy up to the time-integration error.

use sph_core::eos::{Eos, IdealGas};
use sph_core::{
    Control, Iform, Material, Model, NullMaterial, Part, Particles, Section, Simulation, Vector,
};

fn blocks(iform: Iform) -> Model<2> {
    blocks_of(iform, false)
}

/// The two blocks, of gas or (`solid`) of a `*MAT_PLASTIC_KINEMATIC` material with mixed hardening (BETA
/// 0.5: a back stress) that yields where they hit.
fn blocks_of(iform: Iform, solid: bool) -> Model<2> {
    let d = 0.05;
    let mut p = Particles::<2>::new();
    let mut id = 1;
    // block A: 10×10 at rest density 1, moving right; block B: 8×12, denser, moving left
    for (part, x0, nx, ny, rho, vx) in [(0usize, 0.0, 10, 10, 1.0, 1.0), (1, 0.6, 8, 12, 2.0, -0.4)]
    {
        for i in 0..nx {
            for j in 0..ny {
                let x = Vector::<2>::new(x0 + (i as f64 + 0.5) * d, (j as f64 + 0.5) * d);
                p.push(id, part, x, rho * d * d, rho, 1.2 * d);
                let k = p.len() - 1;
                p.v[k] = Vector::<2>::new(vx, 0.1 * vx);
                p.e[k] = 1.0 / (0.4 * rho); // p = 1 in both
                id += 1;
            }
        }
    }
    let gas = |rho0: f64| {
        Material::Null(NullMaterial {
            rho0,
            pc: f64::NEG_INFINITY,
            mu: 0.0,
            eos: Eos::IdealGas(IdealGas { gamma: 1.4 }),
        })
    };
    let plastic = |rho0: f64| {
        Material::PlasticKinematic(sph_core::solid::PlasticKinematic {
            rho0,
            e: 10.0,
            pr: 0.3,
            sigy: 0.05,
            etan: 1.0,
            beta: 0.5,
            src: 0.0,
            srp: 0.0,
            fs: 1e20,
        })
    };
    let part = |id: u32, rho0: f64| Part {
        id,
        name: format!("block {id}"),
        material: if solid { plastic(rho0) } else { gas(rho0) },
        section: Section::default(),
    };
    Model {
        particles: p,
        parts: vec![part(1, 1.0), part(2, 2.0)],
        control: Control {
            iform,
            end_time: 1.0,
            viscosity: sph_core::monaghan_viscosity::MonaghanViscosity {
                alpha: 1.0,
                beta: 2.0,
            },
            ..Control::default()
        },
        planes: vec![],
        gravity: Vector::<2>::zeros(),
        gravity_curve: vec![],
    }
}

fn run(iform: Iform, steps: usize) -> (f64, f64) {
    let mut sim = Simulation::<2>::new(blocks(iform)).expect("valid model");
    let d0 = sim.diagnostics();
    let scale = sim.momentum_scale();
    let mut worst_p: f64 = 0.0;
    let mut d = d0;
    for _ in 0..steps {
        d = sim.step().expect("step");
        for a in 0..2 {
            worst_p = worst_p.max((d.momentum[a] - d0.momentum[a]).abs() / scale);
        }
    }
    let drift = (d.total - d0.total).abs() / d0.total.abs();
    (worst_p, drift)
}

/// Sorting particles by cell (NCBS) changes only the summation order: every particle, found by its id,
/// ends where it ends without sorting, to round-off, gas and hardening solid (its stress and back stress
/// too: every per-particle rate follows its particle).
#[test]
fn sorting_by_cell_changes_nothing_but_round_off() {
    for solid in [false, true] {
        sorting_changes_nothing(solid);
    }
}

fn sorting_changes_nothing(solid: bool) {
    let run = |ncbs: u32| {
        let mut m = blocks_of(Iform::Standard, solid);
        m.control.ncbs = ncbs;
        // shuffle the input order so that the sort has work to do
        let n = m.particles.len();
        let order: Vec<usize> = (0..n).map(|k| (k * 37) % n).collect();
        m.particles.permute(&order);
        let mut sim = Simulation::<2>::new(m).expect("valid model");
        for _ in 0..200 {
            sim.step().expect("step");
        }
        let p = sim.particles();
        if solid {
            assert!(p.eps_p.iter().any(|&e| e > 0.0), "the blocks yield");
        }
        // (the deviatoric and back stresses as a fraction of the yield stress)
        let mut by_id: Vec<(u64, [f64; 2], f64, f64, f64)> = (0..sim.n_particles())
            .map(|i| {
                (
                    p.id[i],
                    [p.x[i][0], p.x[i][1]],
                    p.rho[i],
                    p.deviatoric_stress(i).norm() / 0.05,
                    p.back_stress(i).norm() / 0.05,
                )
            })
            .collect();
        by_id.sort_by_key(|t| t.0);
        (by_id, p.id[..sim.n_particles()].to_vec())
    };
    let (sorted, order_sorted) = run(1);
    let (unsorted, order_unsorted) = run(1_000_000);
    assert_ne!(
        order_sorted, order_unsorted,
        "NCBS = 1 did not reorder anything"
    );
    let mut worst: f64 = 0.0;
    for (a, b) in sorted.iter().zip(&unsorted) {
        assert_eq!(a.0, b.0);
        worst = worst
            .max((a.1[0] - b.1[0]).abs())
            .max((a.1[1] - b.1[1]).abs());
        worst = worst.max((a.2 - b.2).abs() / a.2);
        worst = worst.max((a.3 - b.3).abs()).max((a.4 - b.4).abs());
    }
    if solid {
        assert!(sorted.iter().any(|t| t.4 > 0.0), "no back stress");
    }
    println!("largest difference sorted vs unsorted after 200 steps: {worst:e}");
    assert!(worst < 1e-10, "{worst}");
}

#[test]
fn symmetric_form_conserves_momentum_and_energy() {
    let (p, e) = run(Iform::Symmetric, 1000);
    println!("IFORM 2: momentum error {p:e}, energy drift {e:e}");
    assert!(p < 1e-12, "momentum error {p:e}");
    assert!(e < 1e-3, "energy drift {e:e}");
}

#[test]
fn standard_and_fluid_forms_conserve_momentum_and_report_energy_drift() {
    for form in [Iform::Standard, Iform::Fluid] {
        let (p, e) = run(form, 1000);
        println!(
            "IFORM {}: momentum error {p:e}, energy drift {e:e}",
            form.number()
        );
        assert!(p < 1e-12, "IFORM {}: momentum error {p:e}", form.number());
        // variable h breaks exact energy conservation a little; the drift these forms really have:
        assert!(e < 1e-3, "IFORM {}: energy drift {e:e}", form.number());
    }
}
