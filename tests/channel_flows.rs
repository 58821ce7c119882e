//! Channel flows started from rest (Morris, Fox & Zhu 1997): Poiseuille and Couette flow.
//!
//! Poiseuille flow (`examples/poiseuille.json`): water between
//! no-slip plates L = 1 mm apart, periodic along them, driven by a body force F = 1e-4 m/s²; ν = 1e-6 m²/s,
//! peak speed v₀ = F L²/(8ν) = 1.25e-5 m/s, Re = 0.0125. The exact series:
//! u(y, t) = F y (L − y)/(2ν) − Σₙ 4 F L²/(ν π³ (2n+1)³) sin((2n+1) π y/L) exp(−(2n+1)² π² ν t/L²).
//!
//! Measured (`cargo test --release --test channel_flows -- --nocapture`), the RMS error over v₀ with Morris's
//! viscous term and IFORM 1, at 20 / 40 / 80 particles across:
//! - at t = 0.5 s (steady to 0.7 %): 3.1e-3, 8.2e-4, 2.5e-4, second order;
//! - at Morris's times 0.0225, 0.045, 0.1125 and 0.225 s: at most 2.4e-3, 6.4e-4, 1.9e-4.
//!
//! The viscosity as a stress (S = 2μ dev D, two kernel sums) leaves a velocity alternating layer by layer
//! next to the plates that its sums cannot see: 9.3 %, 4.6 % and 3.0 % at the same resolutions (measured
//! with `sph run` on the example, 8 particles along; 4.6 % here at 40).

use sph::core::Simulation;
use sph::prepost::case::schema::{BoundarySpec, GeometrySpec, ViscousTermSpec};
use sph::prepost::case::{build_model, load_case, LoadedCase};

const L: f64 = 1e-3;
const NU: f64 = 1e-6;
const F: f64 = 1e-4;

/// The exact velocity at height y and time t.
fn exact(y: f64, t: f64) -> f64 {
    let pi = std::f64::consts::PI;
    let transient: f64 = (0..100)
        .map(|n| {
            let m = (2 * n + 1) as f64;
            4.0 * F * L * L / (NU * pi.powi(3) * m.powi(3))
                * (m * pi * y / L).sin()
                * (-(m * m) * pi * pi * NU * t / (L * L)).exp()
        })
        .sum();
    F / (2.0 * NU) * y * (L - y) - transient
}

/// Couette flow's exact velocity with the upper plate at `V0`.
fn couette(y: f64, t: f64) -> f64 {
    let pi = std::f64::consts::PI;
    let transient: f64 = (1..400)
        .map(|n| {
            let m = n as f64;
            2.0 * V0 / (m * pi)
                * if n % 2 == 0 { 1.0 } else { -1.0 }
                * (m * pi * y / L).sin()
                * (-(m * m) * pi * pi * NU * t / (L * L)).exp()
        })
        .sum();
    V0 * y / L + transient
}

/// The upper plate's speed in Couette flow (Morris et al.'s).
const V0: f64 = 1.25e-5;

/// Which flow: driven by the body force, or by the upper plate sliding at V0.
#[derive(Clone, Copy, PartialEq)]
enum Flow {
    Poiseuille,
    Couette,
}

/// The example turned into `flow`.
fn case_of(flow: Flow) -> LoadedCase {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/poiseuille.json");
    let mut loaded = load_case(&path).expect("example loads");
    if flow == Flow::Couette {
        loaded.case.control.gravity = vec![0.0, 0.0];
        if let BoundarySpec::SymmetryPlane(lid) = &mut loaded.case.boundaries[2] {
            lid.velocity = Some(vec![V0, 0.0]);
        }
    }
    loaded
}

/// The RMS error over v₀ at each of `times` (the step that reaches it), at `across` particles between the
/// plates and with the viscous term `term`.
fn run(across: usize, term: ViscousTermSpec, times: &[f64]) -> Vec<f64> {
    run_flow(Flow::Poiseuille, across, term, times)
}

fn run_flow(flow: Flow, across: usize, term: ViscousTermSpec, times: &[f64]) -> Vec<f64> {
    let mut loaded = case_of(flow);
    let dx = L / across as f64;
    // a strip five particles long per 25 across, as the example's 8 by 40
    let columns = (across / 5).max(4);
    let length = columns as f64 * dx;
    loaded.case.control.viscous_term = term;
    loaded.case.control.end_time = times[times.len() - 1];
    if let GeometrySpec::Box(b) = &mut loaded.case.parts[0].geometry {
        b.counts = Some(vec![columns, across]);
        b.max[0] = length;
    }
    if let BoundarySpec::Periodic(p) = &mut loaded.case.boundaries[0] {
        p.max = length;
    }
    let built = build_model::<2>(&loaded).expect("model");
    let mut sim = Simulation::<2>::new(built.model).expect("simulation");
    let (v0, exact): (f64, fn(f64, f64) -> f64) = match flow {
        Flow::Poiseuille => (F * L * L / (8.0 * NU), exact),
        Flow::Couette => (V0, couette),
    };
    let mut errors = Vec::new();
    for &t_k in times {
        while sim.time() < t_k {
            sim.step().expect("step");
        }
        let (p, n, t) = (sim.particles(), sim.n_particles(), sim.time());
        let sq: f64 = (0..n)
            .map(|i| (p.v[i][0] - exact(p.x[i][1], t)).powi(2))
            .sum();
        errors.push((sq / n as f64).sqrt() / v0);
    }
    errors
}

#[test]
fn poiseuille_flow_converges_to_the_series_solution() {
    let times = [0.0225, 0.045, 0.1125, 0.225, 0.5];
    let errors: Vec<Vec<f64>> = [20, 40, 80]
        .iter()
        .map(|&n| run(n, ViscousTermSpec::Morris, &times))
        .collect();
    for (n, e) in [20, 40, 80].iter().zip(&errors) {
        let shown: Vec<String> = e.iter().map(|x| format!("{x:.2e}")).collect();
        println!("Poiseuille, {n} across, RMS error / v0 at {times:?} s: {shown:?}");
    }
    // the criteria: 2 % of the peak at steady state, 5 % in the transient, at every resolution
    for e in &errors {
        assert!(e[4] < 0.02, "{e:?}");
        assert!(e[..4].iter().all(|&x| x < 0.05), "{e:?}");
    }
    // and falling with the spacing
    for k in 0..times.len() {
        assert!(errors[1][k] < 0.5 * errors[0][k], "{errors:?}");
        assert!(errors[2][k] < errors[1][k], "{errors:?}");
    }
    assert!(errors[2][4] < 1e-3, "{errors:?}");
}

/// The viscosity as a stress: an alternating layer velocity by the plates that its two kernel sums cannot
/// damp, first order in the spacing.
#[test]
fn the_stress_form_leaves_a_layered_error_by_the_walls() {
    let stress = run(40, ViscousTermSpec::Stress, &[0.5])[0];
    let morris = run(40, ViscousTermSpec::Morris, &[0.5])[0];
    println!("Poiseuille at 40 across, t = 0.5 s: stress {stress:.2e}, Morris {morris:.2e}");
    assert!(stress > 0.02 && morris < 0.1 * stress, "{stress} {morris}");
}

/// Couette flow: the upper plate slides at V0 = 1.25e-5 m/s, no body force; the exact series
/// u = V0 y/L + Σₙ 2V0 (−1)ⁿ/(nπ) sin(nπy/L) exp(−n²π²νt/L²).
#[test]
fn couette_flow_converges_to_the_series_solution() {
    let times = [0.0225, 0.045, 0.1125, 0.225, 0.5];
    // (`cargo xtask validate`: a third resolution)
    let resolutions: &[usize] = if std::env::var_os("SPH_VALIDATE_FULL").is_some() {
        &[20, 40, 80]
    } else {
        &[20, 40]
    };
    let errors: Vec<Vec<f64>> = resolutions
        .iter()
        .map(|&n| run_flow(Flow::Couette, n, ViscousTermSpec::Morris, &times))
        .collect();
    for (n, e) in resolutions.iter().zip(&errors) {
        let shown: Vec<String> = e.iter().map(|x| format!("{x:.2e}")).collect();
        println!("Couette, {n} across, RMS error / V0 at {times:?} s: {shown:?}");
    }
    for e in &errors {
        assert!(e[4] < 0.02, "{e:?}");
        assert!(e[..4].iter().all(|&x| x < 0.05), "{e:?}");
    }
    for pair in errors.windows(2) {
        for k in 0..times.len() {
            assert!(pair[1][k] < pair[0][k], "{errors:?}");
        }
    }
}
