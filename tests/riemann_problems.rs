//! Toro's five 1-D Riemann problems (*Riemann Solvers and Numerical Methods for Fluid Dynamics*, §4.3.3,
//! Table 4.1; γ = 1.4, x0 = 0.5) against the exact solution: Sod's tube (1), two rarefactions leaving a
//! near-vacuum (2, "123"), the left and right halves of Woodward and Colella's blast (3, 4) and the
//! collision of the strong shocks that come out of them (5). Each runs with the shipped Sod
//! example's numerics (IFORM 6, continuity density, α = 1, β = 2, TSSFAC 0.2; HMAX 50, so that h can follow
//! a density that falls 45-fold) at two resolutions, on equal-mass particles (the
//! spacing jumps where the density does), between free ends far enough out that nothing they send reaches
//! [0, 1] by the end time. Density and pressure stay positive throughout; the L1 error of the density over
//! [0, 1] is reported and must fall with the spacing.

use sph::core::Simulation;
use sph::prepost::case::{build_model, load_case};
use sph_reference::riemann::{Riemann, State};

const GAMMA: f64 = 1.4;

/// One of Toro's problems: the two states, where they meet and when it is judged.
struct Problem {
    number: u32,
    left: State,
    right: State,
    x0: f64,
    t: f64,
}

fn state(rho: f64, u: f64, p: f64) -> State {
    State { rho, u, p }
}

fn problems() -> [Problem; 5] {
    let problem = |number, left, right, t| Problem {
        number,
        left,
        right,
        x0: 0.5,
        t,
    };
    [
        problem(1, state(1.0, 0.0, 1.0), state(0.125, 0.0, 0.1), 0.25),
        problem(2, state(1.0, -2.0, 0.4), state(1.0, 2.0, 0.4), 0.15),
        problem(3, state(1.0, 0.0, 1000.0), state(1.0, 0.0, 0.01), 0.012),
        problem(4, state(1.0, 0.0, 0.01), state(1.0, 0.0, 100.0), 0.035),
        problem(
            5,
            state(5.99924, 19.5975, 460.894),
            state(5.99242, -6.19633, 46.0950),
            0.035,
        ),
    ]
}

/// How much gas a side needs beyond [0, 1] so that its free end's rarefaction (its head running into the
/// gas at the sound speed, the end moving with the flow) stays outside [0, 1] until time t.
fn reach(s: &State, t: f64) -> f64 {
    let c = (GAMMA * s.p / s.rho).sqrt();
    1.2 * (s.u.abs() + c) * t + 0.05
}

/// The numerics a problem runs with: the IFORM, and whether the tube's ends are walls (symmetry planes)
/// rather than free.
#[derive(Clone, Copy)]
struct Numerics {
    iform: i32,
    walls: bool,
}

/// The shipped Sod example's.
const SOD_NUMERICS: Numerics = Numerics {
    iform: 6,
    walls: false,
};

/// The case of problem `pb` with `n` particles per unit length at density 1 (n ρ per unit length
/// elsewhere: equal masses).
fn case(pb: &Problem, n: usize, num: Numerics) -> String {
    let (a, b) = (-reach(&pb.left, pb.t), 1.0 + reach(&pb.right, pb.t));
    let side = |id: u32, lo: f64, hi: f64, s: &State| {
        let count = ((hi - lo) * n as f64 * s.rho).round() as usize;
        let e = s.p / ((GAMMA - 1.0) * s.rho);
        format!(
            r#"{{ "id": {id}, "geometry": {{ "box": {{ "min": [{lo}], "max": [{hi}], "counts": [{count}] }} }},
      "section": {{ "hmax": 50.0 }}, "material": {{ "model": "null", "ro": {} }}, "eos": {{ "model": "ideal_gas", "gamma": {GAMMA} }},
      "initial_internal_energy": {e}, "initial_velocity": [{}] }}"#,
            s.rho, s.u
        )
    };
    let walls = if num.walls {
        let plane = |tail: f64, head: f64| {
            format!(r#"{{ "symmetry_plane": {{ "tail": [{tail}], "head": [{head}] }} }}"#)
        };
        format!(
            r#", "boundaries": [ {}, {} ]"#,
            plane(a, a + 1.0),
            plane(b, b - 1.0)
        )
    } else {
        String::new()
    };
    format!(
        r#"{{ "schema_version": 1, "title": "Toro test {}",
  "control": {{ "idim": 1, "iform": {}, "end_time": {}, "tssfac": 0.2,
    "viscosity": {{ "alpha": 1.0, "beta": 2.0 }} }},
  "parts": [ {}, {} ]{walls} }}"#,
        pb.number,
        num.iform,
        pb.t,
        side(1, a, pb.x0, &pb.left),
        side(2, pb.x0, b, &pb.right)
    )
}

/// Runs problem `pb` at `n` particles per unit length; returns L1(ρ) over [0, 1] (each particle standing
/// for m/ρ) and the run's energy drift, checking density and pressure positive after every step.
fn run(pb: &Problem, n: usize) -> (f64, f64) {
    let (sim, drift) = simulate(pb, n, SOD_NUMERICS);
    let exact = Riemann::new(pb.left, pb.right, GAMMA);
    let p = sim.particles();
    let l1: f64 = (0..sim.n_particles())
        .filter(|&i| (0.0..=1.0).contains(&p.x[i][0]))
        .map(|i| {
            let xi = (p.x[i][0] - pb.x0) / pb.t;
            (p.rho[i] - exact.sample(xi).rho).abs() * p.mass[i] / p.rho[i]
        })
        .sum();
    (l1, drift)
}

/// Problem `pb` at `n` particles per unit length with `num`, to its time: the end state and its energy
/// drift, density and pressure checked positive after every step.
fn simulate(pb: &Problem, n: usize, num: Numerics) -> (Simulation<1>, f64) {
    let path = std::env::temp_dir().join(format!(
        "sph-toro-{}-{}-{n}.json",
        std::process::id(),
        pb.number
    ));
    std::fs::write(&path, case(pb, n, num)).expect("case");
    let loaded = load_case(&path).expect("case");
    std::fs::remove_file(&path).ok();
    let built = build_model::<1>(&loaded).expect("model");
    let mut sim = Simulation::<1>::new(built.model).expect("simulation");
    let e0 = sim.diagnostics().total;
    while sim.time() < pb.t * (1.0 - 1e-12) {
        sim.limit_dt(pb.t - sim.time());
        sim.step()
            .unwrap_or_else(|e| panic!("test {} at {n}: {e}", pb.number));
        let p = sim.particles();
        let n_real = sim.n_particles();
        assert!(
            (0..n_real).all(|i| p.rho[i] > 0.0 && p.p[i] > 0.0),
            "test {}: a density or pressure ≤ 0 at t = {}",
            pb.number,
            sim.time()
        );
    }
    let drift = (sim.diagnostics().total - e0) / e0;
    (sim, drift)
}

/// Problem `number` at `n` and 2`n` particles per unit length of unit density: it finishes with density
/// and pressure positive, its energy kept to 1e-5, and the density's L1 error falling with the spacing to
/// below `bound` (about 1.3 times what it measures).
fn check(number: u32, n: usize, bound: f64) {
    let pb = problems()
        .into_iter()
        .find(|p| p.number == number)
        .expect("problem");
    let (coarse, drift_c) = run(&pb, n);
    let (fine, drift_f) = run(&pb, 2 * n);
    println!(
        "Toro test {number}: L1(ρ) {coarse:.3e} at {n} particles per unit length, {fine:.3e} at {} ({:.2}×); energy {drift_c:+.1e} / {drift_f:+.1e}",
        2 * n,
        coarse / fine
    );
    assert!(
        drift_c.abs() < 1e-5 && drift_f.abs() < 1e-5,
        "energy {drift_c} / {drift_f}"
    );
    assert!(fine < coarse, "L1 {coarse} → {fine}");
    assert!(fine < bound, "L1 {fine} at {}, above {bound}", 2 * n);
}

#[test]
fn toro_1_sod_s_shock_tube() {
    // 1.36e-2 → 7.1e-3 (1.91×)
    check(1, 200, 9e-3);
}

#[test]
fn toro_2_two_rarefactions_leave_a_near_vacuum() {
    // The centre's density falls 45-fold: h must grow with it, so the case's HMAX is 50 (at LS-DYNA's
    // default 2 the particles lose their neighbours and leave a hole: L1 4.3e-2, not falling)
    // 9.7e-3 → 4.7e-3 (2.06×)
    check(2, 200, 6e-3);
}

#[test]
fn toro_3_the_left_half_of_the_blast_wave() {
    // 2.6e-2 → 1.53e-2 (1.71×)
    check(3, 200, 2e-2);
}

#[test]
fn toro_4_the_right_half_of_the_blast_wave() {
    // 2.56e-2 → 1.50e-2 (1.71×)
    check(4, 200, 2e-2);
}

#[test]
fn toro_5_the_two_strong_shocks_collide() {
    // the continuity density of the shocked plateau right of the contact is 3.3 % low (30.03 against
    // 31.04, its pressure low alike, its velocity exact) at every spacing, so the error hardly falls. It is
    // the continuity's volume form ρᵢ Σⱼ Vⱼ vᵢⱼ·∇W (IFORM 5: 34.2, +10 %); IFORM 0's mass form gives 31.00
    // but empties the tube's free ends to a negative density at 200 per unit length (the test below runs it
    // between walls);
    // with summation density that plateau is within 0.3 % and L1 3.7e-2 at 400. (Half the resolution of
    // the others: the gas is six times denser.)
    // 0.174 → 0.157 (1.11×)
    check(5, 100, 0.2);
}

/// The collision's plateau right of the contact (exact 31.04) depends on the continuity's form: the
/// volume form ρᵢ Σⱼ Vⱼ vᵢⱼ·∇W of IFORM 6 leaves it 3.4 % low (IFORM 5: 10 % high), the mass form
/// Σⱼ mⱼ vᵢⱼ·∇W of IFORM 0, the summation density's own rate, within 0.1 % (31.003 at 100, 31.028 at 200
/// per unit length). The mass form empties a free end to a negative density, so the tube's ends are walls.
#[test]
fn toro_5_plateau_under_the_mass_form_of_continuity() {
    let pb = problems()
        .into_iter()
        .find(|p| p.number == 5)
        .expect("problem");
    let plateau = |num| {
        let (sim, _) = simulate(&pb, 200, num);
        let exact = Riemann::new(pb.left, pb.right, GAMMA);
        let p = sim.particles();
        let inside: Vec<f64> = (0..sim.n_particles())
            .filter(|&i| {
                let xi = (p.x[i][0] - pb.x0) / pb.t;
                (0.0..=1.0).contains(&p.x[i][0]) && (exact.sample(xi).rho - 31.04).abs() < 0.1
            })
            .map(|i| p.rho[i])
            .collect();
        inside.iter().sum::<f64>() / inside.len().max(1) as f64
    };
    let mass_form = plateau(Numerics {
        iform: 0,
        walls: true,
    });
    let volume_form = plateau(SOD_NUMERICS);
    println!("Toro 5's plateau: mass form {mass_form:.3}, volume form (IFORM 6) {volume_form:.3}, exact 31.04");
    assert!(
        (mass_form / 31.04 - 1.0).abs() < 0.005,
        "mass form {mass_form}"
    );
}
