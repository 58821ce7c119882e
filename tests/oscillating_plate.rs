//! The oscillating cantilever plate (validation case 4; Gray, Monaghan & Swift 2001): an elastic plate,
//! clamped over a quarter of its length, released with the first bending mode's velocity. Thin-plate theory:
//! period 0.2540 s, tip amplitude 0.0231 m at V_f = 0.01. The shipped example (10 particles through the
//! thickness, IFORM 1, artificial stress ε = 0.3) is run here to the end of its first period; `cargo xtask
//! validate` (SPH_VALIDATE_FULL) runs 20 particles through the thickness for 1.3 periods and asserts the
//! validation criteria, and runs the example for four full periods to check the energy.
//!
//! Measured: with IFORM 1 the period comes out 1.10× the thin-plate value and the tip amplitude 7.7 %
//! high at 10 particles through the thickness, 1.045× and 4.5 % high at 20. The plain gradient (IFORM 0)
//! makes the plate too soft in bending (1.21× / +18 % at 10 particles, 1.14× / +12 % at 20): at the two
//! free surfaces, where the bending stress is largest, the truncated kernel underestimates the strain
//! rate, and the renormalisation repairs it. Without the artificial stress the plate is softer still
//! (IFORM 1: 1.37×), the tensile side starting to pair up. Published SPH codes give 1.08–1.15×. Over four
//! periods at 10 particles each period is 0.2791–0.2792 s, the total energy stays within 9.6e-7 of its
//! start and the closest pair 0.97 spacings apart.

use sph::core::Simulation;
use sph::prepost::case::{build_model, load_case};

/// What one run of the plate gives.
struct Plate {
    /// Particles through the thickness.
    layers: f64,
    /// Zero crossings of the tip's deflection (two per period).
    crossings: Vec<f64>,
    /// Largest tip deflection.
    amplitude: f64,
    /// Largest relative change of the total energy.
    drift: f64,
    /// Closest pair at the end, in spacings.
    closest: f64,
}

/// Runs the shipped example at `spacing` to `t_end`, or until the tip has crossed its rest position
/// `crossings_wanted` times.
fn run_plate(spacing: f64, t_end: f64, crossings_wanted: usize) -> Plate {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/oscillating_plate.json");
    let mut loaded = load_case(&path).expect("example loads");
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
    let mut last = (0.0, 0.0);
    let mut crossings = Vec::new();
    let mut amplitude: f64 = 0.0;
    let mut drift: f64 = 0.0;
    while sim.time() < t_end && crossings.len() < crossings_wanted {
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
    // no clumping: the closest pair stays well apart (tensile instability pairs particles up)
    let p = sim.particles();
    let n = sim.n_particles();
    let mut closest = f64::INFINITY;
    for i in 0..n {
        for j in i + 1..n {
            closest = closest.min((p.x[i] - p.x[j]).norm());
        }
    }
    Plate {
        layers: (0.02 / spacing).round(),
        crossings,
        amplitude,
        drift,
        closest: closest / spacing,
    }
}

const T_THEORY: f64 = 0.2540;

/// Asserts the criteria on a run over its first period, with the amplitude tolerance given.
fn check_first_period(plate: &Plate, amplitude_tol: f64) {
    // released at y = 0 moving up: the first crossing is half a period in, the second a full period
    assert!(
        plate.crossings.len() >= 2,
        "crossings {:?}",
        plate.crossings
    );
    let period = plate.crossings[1];
    let amplitude = plate.amplitude;
    println!(
        "oscillating plate, {} particles through the thickness: period {period:.4} s ({:.3} x 0.2540), tip amplitude {amplitude:.5} m ({:+.1} % of 0.0231), energy drift {:.1e}, closest pair {:.2} spacings",
        plate.layers,
        period / T_THEORY,
        100.0 * (amplitude / 0.0231 - 1.0),
        plate.drift,
        plate.closest
    );
    assert!(
        period / T_THEORY > 1.0 && period / T_THEORY < 1.15,
        "period {period}"
    );
    assert!(
        (amplitude / 0.0231 - 1.0).abs() < amplitude_tol,
        "amplitude {amplitude}"
    );
    assert!(plate.drift < 0.05, "energy drift {}", plate.drift);
    assert!(plate.closest > 0.5, "particles clump: {}", plate.closest);
}

#[test]
fn oscillating_plate_period_amplitude_energy_and_no_clumping() {
    if std::env::var_os("SPH_VALIDATE_FULL").is_some() {
        // the validation criteria at 20 particles through the thickness (over 1.3 periods, as reported)
        check_first_period(&run_plate(0.001, 1.3 * T_THEORY, usize::MAX), 0.05);
    } else {
        // at the CI resolution what it reaches, with a margin, to the end of the first period (the second
        // crossing; both extremes of the tip come before it)
        check_first_period(&run_plate(0.002, 1.3 * T_THEORY, 2), 0.10);
    }
}

/// The energy criterion over four full periods (eight zero crossings of the tip), at 10 particles through
/// the thickness; run by `cargo xtask validate` only (about 20 minutes on one core).
#[test]
fn oscillating_plate_keeps_its_energy_over_four_periods() {
    if std::env::var_os("SPH_VALIDATE_FULL").is_none() {
        return;
    }
    let plate = run_plate(0.002, 4.6 * T_THEORY, usize::MAX);
    let c = &plate.crossings;
    // each period from the crossing two before (the first from the release)
    let periods: Vec<String> = (1..c.len())
        .step_by(2)
        .map(|k| format!("{:.4}", c[k] - if k >= 2 { c[k - 2] } else { 0.0 }))
        .collect();
    println!(
        "oscillating plate, {} particles through the thickness, {} crossings to {:.3} s: periods {} s, energy drift {:.1e}, closest pair {:.2} spacings",
        plate.layers,
        c.len(),
        c.last().copied().unwrap_or(0.0),
        periods.join(" / "),
        plate.drift,
        plate.closest
    );
    assert!(c.len() >= 8, "crossings {c:?}");
    assert!(plate.drift < 0.05, "energy drift {}", plate.drift);
    assert!(plate.closest > 0.5, "particles clump: {}", plate.closest);
}
