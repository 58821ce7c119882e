//! Sod's shock tube against the exact Riemann solution (validation case 1): the shipped example
//! `examples/sod_shock_tube.json` at full resolution (640 left / 80 right particles, cheap in 1-D), and the
//! convergence of L1(ρ) when both counts double.
//!
//! The example uses IFORM 6 (the renormalised fluid form). The plain forms do not converge here at a fixed
//! h/Δx: on a lattice with h = 1.2 Δx the cubic spline's discrete first moment Σⱼ Vⱼ (xⱼ − xᵢ) ∂W/∂x is
//! 1.022 instead of 1 (asserted in the kernel's tests), so every pressure force is 2 % too large at every
//! resolution. The IFORM 5 numbers are printed next to IFORM 6 for the validation report.

use sph::core::Simulation;
use sph::prepost::case::{build_model, load_case};
use sph_reference::riemann::{Riemann, State};

struct Result {
    l1: f64,
    p_plateau: f64,
    u_plateau: f64,
    rho_l: f64,
    rho_r: f64,
    shock: f64,
    right_spacing: f64,
    energy_drift: f64,
}

fn run(scale: usize, plain_fluid_form: bool) -> Result {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/sod_shock_tube.json");
    let mut loaded = load_case(&path).expect("example loads");
    for part in loaded.case.parts.iter_mut() {
        if let sph::prepost::case::schema::GeometrySpec::Box(b) = &mut part.geometry {
            let n = b.counts.as_mut().expect("counts");
            n[0] *= scale;
        }
    }
    if plain_fluid_form {
        loaded.case.control.iform = 5;
        loaded.case.control.density_update =
            sph::prepost::case::schema::DensityUpdateSpec::Summation;
    }
    let built = build_model::<1>(&loaded).expect("model builds");
    let mut sim = Simulation::<1>::new(built.model).expect("simulation");
    let e0 = sim.diagnostics().total;
    let t_end = 0.2;
    while sim.time() < t_end * (1.0 - 1e-12) {
        sim.limit_dt(t_end - sim.time());
        sim.step().expect("step");
    }
    let e1 = sim.diagnostics().total;
    let exact = Riemann::new(
        State {
            rho: 1.0,
            u: 0.0,
            p: 1.0,
        },
        State {
            rho: 0.125,
            u: 0.0,
            p: 0.1,
        },
        1.4,
    );
    let p = sim.particles();
    let n = sim.n_particles();
    let mut idx: Vec<usize> = (0..n).collect();
    idx.sort_by(|&a, &b| p.x[a][0].total_cmp(&p.x[b][0]));
    // L1 = ∫ |ρ − ρ_exact| dx / 0.9 over 0.05 ≤ x ≤ 0.95, each particle standing for m/ρ
    let mut l1 = 0.0;
    let plateau = |lo: f64, hi: f64, f: &dyn Fn(usize) -> f64| {
        let v: Vec<f64> = idx
            .iter()
            .filter(|&&i| p.x[i][0] > lo && p.x[i][0] < hi)
            .map(|&i| f(i))
            .collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    let (c_pos, s_pos) = (
        0.5 + exact.u_star * t_end,
        0.5 + exact.right_shock_speed() * t_end,
    );
    let rho_star = exact.rho_star();
    let tail = 0.485945;
    let p_plateau = plateau(tail + 0.03, s_pos - 0.03, &|i| p.p[i]);
    let u_plateau = plateau(tail + 0.03, s_pos - 0.03, &|i| p.v[i][0]);
    let rho_l = plateau(tail + 0.03, c_pos - 0.03, &|i| p.rho[i]);
    let rho_r = plateau(c_pos + 0.03, s_pos - 0.03, &|i| p.rho[i]);
    for &i in &idx {
        let x = p.x[i][0];
        if (0.05..=0.95).contains(&x) {
            let e = exact.sample((x - 0.5) / t_end);
            l1 += (p.rho[i] - e.rho).abs() * p.mass[i] / p.rho[i];
        }
    }
    l1 /= 0.9;
    // shock position: where the density crosses the mid value between ρ*R and ρ_R, scanning from the right
    let mid = 0.5 * (rho_star.1 + 0.125);
    let mut shock = 0.0;
    for w in idx.windows(2).rev() {
        let (a, b) = (w[0], w[1]);
        if p.rho[a] >= mid && p.rho[b] < mid {
            let t = (p.rho[a] - mid) / (p.rho[a] - p.rho[b]);
            shock = p.x[a][0] + t * (p.x[b][0] - p.x[a][0]);
            break;
        }
    }
    Result {
        l1,
        p_plateau,
        u_plateau,
        rho_l,
        rho_r,
        shock,
        right_spacing: 0.5 / (80 * scale) as f64,
        energy_drift: ((e1 - e0) / e0).abs(),
    }
}

#[test]
fn exact_riemann_solver_matches_the_published_star_state() {
    let r = Riemann::new(
        State {
            rho: 1.0,
            u: 0.0,
            p: 1.0,
        },
        State {
            rho: 0.125,
            u: 0.0,
            p: 0.1,
        },
        1.4,
    );
    assert!((r.p_star - 0.303130).abs() < 1e-6, "p* {}", r.p_star);
    assert!((r.u_star - 0.927453).abs() < 1e-6, "u* {}", r.u_star);
    let (l, rr) = r.rho_star();
    assert!((l - 0.426319).abs() < 1e-6 && (rr - 0.265574).abs() < 1e-6);
    assert!((0.5 + 0.2 * r.right_shock_speed() - 0.850431).abs() < 1e-6);
    // the published table at t = 0.2
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/validation/sod_t0.20.csv");
    let table = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("{}: {e} (it belongs to the repository)", path.display()));
    for line in table.lines().skip(1) {
        let v: Vec<f64> = line
            .split(',')
            .map(|s| s.parse().expect("number"))
            .collect();
        let s = r.sample((v[0] - 0.5) / 0.2);
        // skip points within 1e-3 of a discontinuity, where the table's rounding of x decides the side
        if [0.685491f64, 0.850431]
            .iter()
            .any(|d| (v[0] - d).abs() < 1.5e-3)
        {
            continue;
        }
        assert!(
            (s.rho - v[1]).abs() < 2e-6,
            "rho at x = {}: {} vs {}",
            v[0],
            s.rho,
            v[1]
        );
        assert!(
            (s.u - v[2]).abs() < 2e-6 && (s.p - v[3]).abs() < 2e-6,
            "u/p at x = {}",
            v[0]
        );
    }
}

#[test]
fn sod_shock_tube_meets_the_validation_criteria() {
    let a = run(1, false);
    let b = run(2, false);
    println!(
        "Sod 640/80 (IFORM 6): L1(rho) = {:.3e}, p* = {:.5}, u* = {:.5}, rho*L = {:.5}, rho*R = {:.5}, shock at {:.5}, energy drift {:.2e}",
        a.l1, a.p_plateau, a.u_plateau, a.rho_l, a.rho_r, a.shock, a.energy_drift
    );
    println!(
        "Sod 1280/160 (IFORM 6): L1(rho) = {:.3e} (ratio {:.2}), p* = {:.5}, energy drift {:.2e}",
        b.l1,
        a.l1 / b.l1,
        b.p_plateau,
        b.energy_drift
    );
    let (a5, b5) = (run(1, true), run(2, true));
    println!(
        "Sod IFORM 5 with summation density (reported, not a criterion): L1(rho) = {:.3e} at 640/80, \
         {:.3e} at 1280/160 (ratio {:.2}), p* = {:.5}",
        a5.l1,
        b5.l1,
        a5.l1 / b5.l1,
        a5.p_plateau
    );
    let within = |got: f64, want: f64, tol: f64| ((got - want) / want).abs() < tol;
    assert!(
        within(a.p_plateau, 0.303130, 0.02),
        "p plateau {}",
        a.p_plateau
    );
    assert!(
        within(a.u_plateau, 0.927453, 0.02),
        "u plateau {}",
        a.u_plateau
    );
    assert!(within(a.rho_l, 0.426319, 0.02), "rho*L {}", a.rho_l);
    assert!(within(a.rho_r, 0.265574, 0.02), "rho*R {}", a.rho_r);
    assert!(
        (a.shock - 0.850431).abs() < 2.0 * a.right_spacing,
        "shock at {}",
        a.shock
    );
    // the validation README's criteria, in full (measured: 2.7e-3, 1.94x, drift 6e-7)
    assert!(a.l1 < 5e-3, "L1 {}", a.l1);
    assert!(a.l1 / b.l1 >= 1.7, "L1 falls only {:.2}x", a.l1 / b.l1);
    assert!(a.energy_drift < 1e-6, "energy drift {}", a.energy_drift);
    assert!(b.energy_drift < 1e-6, "energy drift {}", b.energy_drift);
    assert!(
        within(b.p_plateau, 0.303130, 0.02),
        "p plateau {}",
        b.p_plateau
    );
}
