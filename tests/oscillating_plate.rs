//! The oscillating cantilever plate (validation case 4; Gray, Monaghan & Swift 2001): an elastic plate,
//! clamped over a quarter of its length, released with the first bending mode's velocity. Thin-plate theory:
//! period 0.2540 s, tip amplitude 0.0231 m at V_f = 0.01. The shipped example (10 particles through the
//! thickness, IFORM 1, artificial stress ε = 0.3) is run here for 1.3 periods; `cargo xtask validate`
//! (SPH_VALIDATE_FULL) runs 20 particles through the thickness and asserts the validation criteria.
//!
//! Measured: with IFORM 1 the period comes out 1.10× the thin-plate value and the tip amplitude 7.7 %
//! high at 10 particles through the thickness, 1.045× and 4.5 % high at 20. The plain gradient (IFORM 0)
//! makes the plate too soft in bending (1.21× / +18 % at 10 particles, 1.14× / +12 % at 20): at the two
//! free surfaces, where the bending stress is largest, the truncated kernel underestimates the strain
//! rate, and the renormalisation repairs it. Without the artificial stress the plate is softer still
//! (IFORM 1: 1.37×), the tensile side starting to pair up. Published SPH codes give 1.08–1.15×.

use sph::core::Simulation;
use sph::prepost::case::{build_model, load_case};

#[test]
fn oscillating_plate_period_amplitude_energy_and_no_clumping() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/oscillating_plate.json");
    let mut loaded = load_case(&path).expect("example loads");
    let full = std::env::var_os("SPH_VALIDATE_FULL").is_some();
    let spacing = if full { 0.001 } else { 0.002 };
    for part in loaded.case.parts.iter_mut() {
        if let sph::prepost::case::schema::GeometrySpec::Box(b) = &mut part.geometry {
            b.spacing = Some(spacing);
        }
    }
    let built = build_model::<2>(&loaded).expect("model");
    let mut sim = Simulation::<2>::new(built.model).expect("simulation");
    // the tip particle on the mid-plane
    let (tip_id, y0) = {
        let p = sim.particles();
        let n = sim.n_particles();
        let xmax = (0..n).map(|i| p.x[i][0]).fold(f64::NEG_INFINITY, f64::max);
        let k = (0..n)
            .filter(|&i| (p.x[i][0] - xmax).abs() < 1e-12)
            .min_by(|&a, &b| p.x[a][1].abs().total_cmp(&p.x[b][1].abs()))
            .expect("a tip particle");
        (p.id[k], p.x[k][1])
    };
    let d0 = sim.diagnostics();
    let t_theory = 0.2540;
    let mut last = (0.0, 0.0);
    let mut crossings = Vec::new();
    let mut amplitude: f64 = 0.0;
    let mut drift: f64 = 0.0;
    while sim.time() < 1.3 * t_theory {
        let d = sim.step().expect("step");
        drift = drift.max(((d.total - d0.total) / d0.total).abs());
        let p = sim.particles();
        let k = (0..sim.n_particles())
            .find(|&i| p.id[i] == tip_id)
            .expect("tip");
        let y = p.x[k][1] - y0;
        let t = sim.time();
        amplitude = amplitude.max(y.abs());
        if last.1 * y < 0.0 {
            crossings.push(last.0 + (t - last.0) * last.1 / (last.1 - y));
        }
        last = (t, y);
    }
    // released at y = 0 moving up: the first crossing is half a period in, the second a full period
    assert!(crossings.len() >= 2, "crossings {crossings:?}");
    let period = crossings[1];
    // no clumping: the closest pair stays well apart (tensile instability pairs particles up)
    let p = sim.particles();
    let n = sim.n_particles();
    let mut closest = f64::INFINITY;
    for i in 0..n {
        for j in i + 1..n {
            closest = closest.min((p.x[i] - p.x[j]).norm());
        }
    }
    println!(
        "oscillating plate, {} particles through the thickness: period {period:.4} s ({:.3} x 0.2540), tip amplitude {amplitude:.5} m ({:+.1} % of 0.0231), energy drift {drift:.1e}, closest pair {:.2} spacings",
        (0.02 / spacing).round(),
        period / t_theory,
        100.0 * (amplitude / 0.0231 - 1.0),
        closest / spacing
    );
    // the validation criteria at 20 particles; at the CI resolution what it reaches, with a margin
    let (period_max, amplitude_tol) = if full { (1.15, 0.05) } else { (1.15, 0.10) };
    assert!(
        period / t_theory > 1.0 && period / t_theory < period_max,
        "period {period}"
    );
    assert!(
        (amplitude / 0.0231 - 1.0).abs() < amplitude_tol,
        "amplitude {amplitude}"
    );
    assert!(drift < 0.05, "energy drift {drift}");
    assert!(closest > 0.5 * spacing, "particles clump: {closest}");
}
