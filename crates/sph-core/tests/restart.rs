//! Resuming from a saved state continues bit for bit: a run of 2N steps equals a run of N steps whose
//! state is flattened to columns, rebuilt and resumed for N more. The model exercises everything the state
//! must carry: a symmetry plane (ghosts), sorting by cell every 3 steps (the pending order), the artificial
//! viscosity (μ_max in the time step), variable h and the energy equation.

use sph_core::eos::{Eos, IdealGas};
use sph_core::state::State;
use sph_core::{
    Control, Iform, Material, Model, NullMaterial, Part, Particles, Section, Simulation,
    SymmetryPlane, Vector,
};

fn model(ncbs: u32) -> Model<2> {
    let d = 0.05;
    let mut p = Particles::<2>::new();
    let mut id = 1;
    for i in 0..14 {
        for j in 0..9 {
            let x = Vector::<2>::new((i as f64 + 0.5) * d, (j as f64 + 0.5) * d);
            p.push(id, 0, x, d * d, 1.0, 1.3 * d);
            let k = p.len() - 1;
            // a converging flow toward the wall x = 0, and a shear
            p.v[k] = Vector::<2>::new(-1.0 + 0.3 * (j as f64 * 0.7).sin(), 0.2 * (i as f64).cos());
            p.e[k] = 2.5;
            id += 1;
        }
    }
    // shuffle the input order so that the cell sort has work to do
    let n = p.len();
    let order: Vec<usize> = (0..n).map(|k| (k * 37) % n).collect();
    p.permute(&order);
    Model {
        particles: p,
        parts: vec![Part {
            id: 1,
            name: "gas".into(),
            material: Material::Null(NullMaterial {
                rho0: 1.0,
                pc: f64::NEG_INFINITY,
                mu: 0.0,
                eos: Eos::IdealGas(IdealGas { gamma: 1.4 }),
            }),
            section: Section::default(),
        }],
        control: Control {
            iform: Iform::Standard,
            ncbs,
            end_time: 1.0,
            ..Control::default()
        },
        planes: vec![SymmetryPlane::<2>::from_tail_head(
            Vector::<2>::zeros(),
            Vector::<2>::new(1.0, 0.0),
        )
        .expect("plane")],
        gravity: Vector::<2>::new(0.0, -1.0),
        gravity_curve: vec![],
    }
}

/// An elastic-plastic block (kinematic hardening, IFORM 1) thrown at a rigid wall: the state must also
/// carry the deviatoric and back stresses, their rates, plastic strain and the strain rate.
fn solid_model(ncbs: u32) -> Model<2> {
    let d = 0.01;
    let mut p = Particles::<2>::new();
    let mut id = 1;
    for i in 0..12 {
        for j in 0..8 {
            let x = Vector::<2>::new(0.002 + (i as f64 + 0.5) * d, (j as f64 + 0.5) * d);
            p.push(id, 0, x, 7850.0 * d * d, 7850.0, 1.2 * d);
            let k = p.len() - 1;
            p.v[k] = Vector::<2>::new(-200.0, 30.0 * (j as f64 * 0.9).sin());
            id += 1;
        }
    }
    let n = p.len();
    let order: Vec<usize> = (0..n).map(|k| (k * 29) % n).collect();
    p.permute(&order);
    let section = Section {
        artificial_stress: 0.3,
        ..Section::default()
    };
    Model {
        particles: p,
        parts: vec![Part {
            id: 1,
            name: "steel".into(),
            material: Material::PlasticKinematic(sph_core::PlasticKinematic {
                rho0: 7850.0,
                e: 200e9,
                pr: 0.3,
                sigy: 300e6,
                etan: 2e9,
                beta: 0.5,
                src: 40.0,
                srp: 5.0,
                fs: 1e20,
            }),
            section,
        }],
        control: Control {
            iform: Iform::StandardRenormalised,
            ncbs,
            end_time: 1.0,
            ..Control::default()
        },
        planes: vec![SymmetryPlane::<2>::rigid_wall(
            Vector::<2>::zeros(),
            Vector::<2>::new(1.0, 0.0),
        )
        .expect("wall")],
        gravity: Vector::<2>::zeros(),
        gravity_curve: vec![],
    }
}

#[test]
fn a_resumed_solid_run_continues_bit_for_bit() {
    let mut whole = Simulation::<2>::new(solid_model(4)).expect("valid model");
    let mut first = Simulation::<2>::new(solid_model(4)).expect("valid model");
    for _ in 0..40 {
        whole.step().expect("step");
        first.step().expect("step");
    }
    let st = first.state();
    assert!(
        st.particles.eps_p.iter().any(|&e| e > 0.0),
        "the block must yield before the restart"
    );
    let rebuilt =
        State::<2>::from_columns(st.time, st.step, st.dt, &st.columns()).expect("columns");
    let mut resumed = Simulation::<2>::resume(solid_model(4), rebuilt).expect("resume");
    for _ in 0..40 {
        whole.step().expect("step");
        resumed.step().expect("step");
    }
    assert_eq!(bits(&resumed), bits(&whole), "resumed solid run differs");
}

fn bits(sim: &Simulation<2>) -> Vec<u64> {
    let st = sim.state();
    let mut out = vec![st.time.to_bits(), st.step, st.dt.to_bits()];
    for c in st.columns() {
        match c.data {
            sph_core::state::ColumnData::F64 { data, .. } => {
                out.extend(data.iter().map(|x| x.to_bits()))
            }
            sph_core::state::ColumnData::U64(v) => out.extend(v),
            sph_core::state::ColumnData::U32(v) => out.extend(v.iter().map(|&x| x as u64)),
            sph_core::state::ColumnData::U8(v) => out.extend(v.iter().map(|&x| x as u64)),
        }
    }
    out
}

#[test]
fn a_resumed_run_continues_bit_for_bit() {
    for (ncbs, n_steps) in [(3u32, 30usize), (1, 20), (1_000_000, 25)] {
        let mut whole = Simulation::<2>::new(model(ncbs)).expect("valid model");
        let mut first = Simulation::<2>::new(model(ncbs)).expect("valid model");
        for _ in 0..n_steps {
            whole.step().expect("step");
            first.step().expect("step");
        }
        let st = first.state();
        assert!(first.n_ghosts() > 0, "the plane must make ghosts");
        let rebuilt =
            State::<2>::from_columns(st.time, st.step, st.dt, &st.columns()).expect("columns");
        let mut resumed = Simulation::<2>::resume(model(ncbs), rebuilt).expect("resume");
        assert_eq!(
            bits(&resumed),
            bits(&first),
            "resumed state differs before stepping"
        );
        for _ in 0..n_steps {
            whole.step().expect("step");
            resumed.step().expect("step");
        }
        assert_eq!(whole.step_count(), 2 * n_steps as u64);
        assert_eq!(
            bits(&resumed),
            bits(&whole),
            "NCBS {ncbs}: resumed run differs"
        );
    }
}

#[test]
fn resuming_without_the_rates_is_not_the_same_run() {
    // the rates are part of the state: zeroing them changes the continuation (the test above would pass
    // trivially if the state's rates were ignored)
    let mut whole = Simulation::<2>::new(model(3)).expect("valid model");
    for _ in 0..10 {
        whole.step().expect("step");
    }
    let mut st = whole.state();
    for a in st.rates.acceleration.iter_mut() {
        *a = Vector::<2>::zeros();
    }
    let mut resumed = Simulation::<2>::resume(model(3), st).expect("resume");
    whole.step().expect("step");
    resumed.step().expect("step");
    assert_ne!(bits(&resumed), bits(&whole));
}

#[test]
fn a_state_of_the_wrong_size_is_an_error() {
    let sim = Simulation::<2>::new(model(3)).expect("valid model");
    let mut st = sim.state();
    st.rates.energy.pop();
    let e = Simulation::<2>::resume(model(3), st).unwrap_err();
    assert!(e.to_string().contains("rate_e"), "{e}");
}

/// The model above as a slow liquid (`*EOS_LINEAR_POLYNOMIAL`, Mach ≈ 0.05): the neighbour lists outlive
/// several steps, so the state is saved while they are being reused.
fn slow_liquid(ncbs: u32) -> Model<2> {
    let mut m = model(ncbs);
    for v in m.particles.v.iter_mut() {
        *v *= 0.05;
    }
    m.gravity *= 0.01;
    m.parts[0].material = Material::Null(NullMaterial {
        rho0: 1.0,
        pc: f64::NEG_INFINITY,
        mu: 0.0,
        eos: Eos::LinearPolynomial(sph_core::eos::LinearPolynomial {
            c: [0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            e0: 0.0,
            v0: 1.0,
        }),
    });
    m
}

#[test]
fn a_run_resumed_while_its_lists_are_reused_continues_bit_for_bit() {
    for (ncbs, n_steps) in [(1u32, 13usize), (3, 17)] {
        let mut whole = Simulation::<2>::new(slow_liquid(ncbs)).expect("valid model");
        let mut first = Simulation::<2>::new(slow_liquid(ncbs)).expect("valid model");
        for _ in 0..n_steps {
            whole.step().expect("step");
            first.step().expect("step");
        }
        assert!(
            first.neighbour_builds() < n_steps as u64 / 2,
            "the lists must be reused: {} builds in {n_steps} steps",
            first.neighbour_builds()
        );
        let st = first.state();
        assert_eq!(
            st.list_x.len(),
            st.particles.len(),
            "the state carries the lists' positions"
        );
        let rebuilt =
            State::<2>::from_columns(st.time, st.step, st.dt, &st.columns()).expect("columns");
        let mut resumed = Simulation::<2>::resume(slow_liquid(ncbs), rebuilt).expect("resume");
        for _ in 0..n_steps {
            whole.step().expect("step");
            resumed.step().expect("step");
        }
        assert_eq!(
            bits(&resumed),
            bits(&whole),
            "NCBS {ncbs}: resumed run differs"
        );
        // the state without the lists' positions (an older restart file) resumes too, to round-off
        let mut st = first.state();
        st.list_x.clear();
        st.list_h.clear();
        let mut fresh = Simulation::<2>::resume(slow_liquid(ncbs), st).expect("resume");
        for _ in 0..n_steps {
            fresh.step().expect("step");
        }
        // (the particles may be in another order: compare by id)
        let (a, b) = (fresh.state().particles, whole.state().particles);
        for (k, id) in b.id.iter().enumerate() {
            let j = a.id.iter().position(|i| i == id).expect("id");
            let (pa, pb) = (a.x[j], b.x[k]);
            assert!(
                (pa - pb).norm() < 1e-12,
                "NCBS {ncbs}, id {id}: {pa} vs {pb}"
            );
        }
    }
}
