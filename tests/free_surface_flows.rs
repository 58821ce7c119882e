//! The 2-D water examples at a resolution CI affords: the dam break against Koshizuka & Oka's MPS front
//! and Martin & Moyce's experiment (validation case 3), and still water against the hydrostatic pressure
//! (validation case 2). Each asserts the tolerance this resolution really reaches; `cargo xtask validate`
//! runs the full resolution.

use sph::core::Simulation;
use sph::prepost::case::schema::GeometrySpec;
use sph::prepost::case::{build_model, load_case};

fn example(name: &str, spacing: f64) -> Simulation<2> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name);
    let mut loaded = load_case(&path).expect("example loads");
    if let GeometrySpec::Box(b) = &mut loaded.case.parts[0].geometry {
        b.spacing = Some(spacing);
    }
    Simulation::new(build_model::<2>(&loaded).expect("model").model).expect("simulation")
}

/// `cargo xtask validate` sets `SPH_VALIDATE_FULL` to run these cases at twice the CI resolution.
fn full() -> bool {
    std::env::var_os("SPH_VALIDATE_FULL").is_some()
}

fn run_to(sim: &mut Simulation<2>, t: f64) {
    while sim.time() < t * (1.0 - 1e-12) {
        sim.limit_dt(t - sim.time());
        sim.step().expect("step");
    }
}

fn interp(table: &[(f64, f64)], x: f64) -> f64 {
    for w in table.windows(2) {
        if x >= w[0].0 && x <= w[1].0 {
            return w[0].1 + (w[1].1 - w[0].1) * (x - w[0].0) / (w[1].0 - w[0].0);
        }
    }
    f64::NAN
}

/// A published reference of `tests/data/validation/` (`x,y` rows after a header).
fn table(name: &str) -> Vec<(f64, f64)> {
    let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/validation")
        .join(name);
    let text = std::fs::read_to_string(&p)
        .unwrap_or_else(|e| panic!("{}: {e} (it belongs to the repository)", p.display()));
    text.lines()
        .skip(1)
        .filter_map(|l| {
            let mut it = l.split(',').map(|s| s.trim().parse::<f64>());
            Some((it.next()?.ok()?, it.next()?.ok()?))
        })
        .collect()
}

#[test]
fn dam_break_front_follows_the_references() {
    let (mps, exp) = (
        table("koshizuka_oka_mps.csv"),
        table("martin_moyce_n2_2_a2.25in.csv"),
    );
    // column L = 0.25 m; 20 x 40 particles (40 x 80 in `cargo xtask validate`)
    let l: f64 = 0.25;
    let mut sim = example("dam_break_2d.json", if full() { 0.00625 } else { 0.0125 });
    let scale = (2.0 * 9.81 / l).sqrt();
    let mut worst_mps: f64 = 0.0;
    let mut lead = Vec::new();
    for k in 1..=10 {
        let big_t = 0.3 * k as f64; // T = 0.3 … 3.0
        run_to(&mut sim, big_t / scale);
        let p = sim.particles();
        let front = (0..sim.n_particles())
            .map(|i| p.x[i][0])
            .fold(0.0, f64::max);
        let z = front / l;
        if big_t >= 0.5 {
            let z_mps = interp(&mps, big_t);
            worst_mps = worst_mps.max(((z - z_mps) / z_mps).abs());
            let z_exp = interp(&exp, big_t);
            if z_exp.is_finite() {
                lead.push((big_t, (z - z_exp) / z_exp));
            }
        }
        println!(
            "T = {big_t:.1}: Z = {z:.3} (MPS {:.3})",
            interp(&mps, big_t)
        );
    }
    println!(
        "worst deviation from MPS {:.1} %, lead over experiment {lead:?}",
        100.0 * worst_mps
    );
    assert!(
        worst_mps < 0.05,
        "front deviates {:.1} % from MPS",
        100.0 * worst_mps
    );
    for (t, r) in lead {
        assert!(
            (0.0..=0.20).contains(&r),
            "at T = {t} the front leads the experiment by {:.1} %",
            100.0 * r
        );
    }
}

#[test]
fn still_water_is_hydrostatic() {
    // IFORM 1, 1 m x 0.5 m tank, 40 x 20 particles (80 x 40 in `cargo xtask validate`), gravity ramped in over
    // 0.5 s, checked at 1.5 s
    let mut sim = example("still_water.json", if full() { 0.0125 } else { 0.025 });
    run_to(&mut sim, 1.5);
    let (h, g, rho0): (f64, f64, f64) = (0.5, 9.81, 1000.0);
    let p = sim.particles();
    let n = sim.n_particles();
    let mut l2 = 0.0;
    let mut vmax: f64 = 0.0;
    for i in 0..n {
        let y = p.x[i][1];
        l2 += (p.p[i] - rho0 * g * (h - y)).powi(2);
        vmax = vmax.max(p.v[i].norm());
        assert!(
            p.x[i][0] >= 0.0 && p.x[i][0] <= 1.0 && p.x[i][1] >= 0.0,
            "particle {} left the tank",
            p.id[i]
        );
    }
    let l2 = (l2 / n as f64).sqrt() / (rho0 * g * h);
    let v_rel = vmax / (g * h).sqrt();
    println!(
        "still water: L2(p) = {:.2} % of rho g H, max |v| = {:.3} % of sqrt(gH)",
        100.0 * l2,
        100.0 * v_rel
    );
    // The validation README asks 2 %. The example uses IFORM 1 (renormalised gradients): 1.7 % here; the
    // plain IFORM 0 gives 3.4 % (3.2 % at twice the resolution), the kernel-gradient error at the bottom.
    assert!(l2 < 0.02, "L2 {l2}");
    assert!(v_rel < 0.01, "max |v| {v_rel}");
}
