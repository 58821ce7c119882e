//! Axisymmetric models (IDIM = −2): the copper Taylor bar of `examples/taylor_bar_axisymmetric.json`
//! (12 particles across the radius) against the same model on a converged axisymmetric finite-element mesh
//! (`sph_reference::axisym_fe`), the criteria: final length within 2 %, foot diameter within 5 %,
//! plastic work 95–105 % of the impact energy (at the example's spacing at least 93 %: see
//! `validation/axisymmetric.md`). `cargo xtask validate` (SPH_VALIDATE_FULL) runs both cases at finer
//! spacings and asks for the criteria themselves.

use sph::core::Simulation;
use sph::prepost::case::schema::GeometrySpec;
use sph::prepost::case::{build_model, load_case, LoadedCase};

fn full() -> bool {
    std::env::var_os("SPH_VALIDATE_FULL").is_some()
}

/// A shipped example.
fn example(name: &str) -> LoadedCase {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("examples")
        .join(name);
    load_case(&path).expect("example loads")
}
use sph_reference::axisym_fe as fe;
use sph_reference::taylor as measure;

#[test]
fn axisymmetric_taylor_bar_matches_its_finite_element_reference() {
    // the artificial viscosity's heat is the rest of the internal energy (6 % at 0.3175 mm, 4.5 % at
    // 0.254 mm)
    taylor_bar(0, if full() { 0.95 } else { 0.93 });
}

/// The same bar under IFORM 1 meets every criterion at the example's spacing (Lf +0.7 %, Df −1.8 %,
/// plastic work 97.0 %): the renormalised gradient of r is exact at the bar's free surface, where IFORM
/// 0's is halved, and so is its hoop strain there (`validation/axisymmetric.md`).
#[test]
fn axisymmetric_taylor_bar_under_iform_1_meets_the_criteria() {
    taylor_bar(1, 0.95);
}

/// The example's bar under IFORM `iform` against the finite-element reference: length within 2 %, foot
/// within 5 %, plastic work from `least` to 105 % of the impact energy.
fn taylor_bar(iform: i32, least: f64) {
    let mut loaded = example("taylor_bar_axisymmetric.json");
    loaded.case.control.iform = iform;
    let spacing = if full() { 0.000254 } else { 0.0003175 };
    if let GeometrySpec::Revolve(r) = &mut loaded.case.parts[0].geometry {
        r.spacing = spacing;
    }
    let built = build_model::<2>(&loaded).expect("model");
    let mut sim = Simulation::<2>::new(built.model).expect("simulation");
    let kinetic = measure::kinetic_energy(&sim);
    let e0 = sim.diagnostics().total;
    let end = loaded.case.control.end_time;
    while sim.time() < end * (1.0 - 1e-12) {
        sim.limit_dt(end - sim.time());
        sim.step().expect("step");
    }
    let shape = measure::measure(&sim, spacing);
    let heat = measure::plastic_heat(&sim) / kinetic;
    let d = sim.diagnostics();
    let reference = fe::run(
        &fe::from_case(&loaded).expect("the copper bar"),
        &fe::Options::default(),
    )
    .expect("the finite-element reference runs");
    let (l, df) = (shape.length * 1e3, shape.diameter * 1e3);
    let (lr, dr) = (reference.length * 1e3, reference.diameter * 1e3);
    println!(
        "axisymmetric Taylor bar, IFORM {iform}, {} particles, {} steps: Lf = {l:.2} mm ({:+.1} % of the mesh's {lr:.2}), Df = {df:.2} mm ({:+.1} % of {dr:.2}), plastic work {:.1} % of the impact energy (internal energy {:.1} %, kinetic left {:.1} %), energy drift {:.1e}",
        sim.n_particles(),
        sim.step_count(),
        100.0 * (l / lr - 1.0),
        100.0 * (df / dr - 1.0),
        100.0 * heat,
        100.0 * d.internal / kinetic,
        100.0 * d.kinetic / kinetic,
        d.total / e0 - 1.0,
    );
    assert!((l / lr - 1.0).abs() < 0.02, "Lf {l} mm, reference {lr} mm");
    assert!(
        (df / dr - 1.0).abs() < 0.05,
        "Df {df} mm, reference {dr} mm"
    );
    assert!((least..1.05).contains(&heat), "plastic work {heat}");
    assert!(
        (d.total / e0 - 1.0).abs() < 1e-3,
        "energy {e0} -> {}",
        d.total
    );
    // every particle's internal energy stays positive (the plastic work heats; an axisymmetric artificial
    // stress from the planar fields drove the rings next to the axis to −10⁶ J/kg)
    let p = sim.particles();
    let e_min = p.e[..sim.n_particles()]
        .iter()
        .cloned()
        .fold(f64::INFINITY, f64::min);
    assert!(e_min >= 0.0, "internal energy {e_min} J/kg");
}

/// The mean density of the particles in radial bins of `width` from the axis.
fn radial_density(sim: &Simulation<2>, width: f64, bins: usize) -> Vec<f64> {
    let p = sim.particles();
    let mut sum = vec![(0.0, 0usize); bins];
    for i in 0..sim.n_particles() {
        let k = (p.x[i][0] / width) as usize;
        if k < bins {
            sum[k].0 += p.rho[i];
            sum[k].1 += 1;
        }
    }
    sum.iter().map(|&(s, n)| s / n.max(1) as f64).collect()
}

/// Noh's cylindrical implosion (`examples/noh_cylindrical.json`): cold gas at unit speed toward the axis,
/// γ = 5/3. Exact: a shock at r = t/3 with density 16 behind it, (1 + t/r) ahead. At 0.01 (shock 20
/// spacings out at t = 0.6) the shock is where it should be and the gas ahead of it as dense as it should
/// be (within 1 %); behind it the density is 12–14 away from the axis (−15 %; 13.6–14.1 at 0.005) and 8.5 on the axis
/// (the wall heating the artificial viscosity leaves there).
#[test]
fn cylindrical_noh_implosion_puts_the_shock_at_a_third_of_the_time() {
    let mut loaded = example("noh_cylindrical.json");
    // (validation: half the spacing, and the exact density behind the shock within 5 %)
    let spacing = if full() { 0.005 } else { 0.01 };
    if let GeometrySpec::Box(b) = &mut loaded.case.parts[0].geometry {
        b.spacing = Some(spacing);
    }
    let built = build_model::<2>(&loaded).expect("model");
    let mut sim = Simulation::<2>::new(built.model).expect("simulation");
    let e0 = sim.diagnostics().total;
    let end = loaded.case.control.end_time;
    while sim.time() < end * (1.0 - 1e-12) {
        sim.limit_dt(end - sim.time());
        sim.step().expect("step");
    }
    let width = 0.02;
    let rho = radial_density(&sim, width, 25);
    println!("Noh, spacing {spacing}, t = {end}: density in bins of {width}: {rho:.2?}");
    // the shock: where the density falls through half of 16 + 3 (the exact values either side at t = 0.6)
    let k = rho.iter().skip(2).position(|&r| r < 9.5).expect("a shock") + 2;
    let shock = k as f64 * width;
    assert!(
        (shock - end / 3.0).abs() <= 2.0 * spacing + width,
        "shock at {shock}"
    );
    // behind it, away from the axis: 16 within 5 % for the validation
    let behind = if full() { 15.2..16.8 } else { 11.5..16.5 };
    for (k, &r) in rho.iter().enumerate().take(k - 1).skip(3) {
        assert!(behind.contains(&r), "bin {k}: density {r}");
    }
    // ahead of it: 1 + t/r
    for (k, &r) in rho.iter().enumerate().skip(k + 2).take(5) {
        let exact = 1.0 + end / ((k as f64 + 0.5) * width);
        assert!(
            (r / exact - 1.0).abs() < 0.03,
            "bin {k}: density {r}, exact {exact}"
        );
    }
    let drift = sim.diagnostics().total / e0 - 1.0;
    assert!(drift.abs() < 1e-3, "energy drift {drift}");
}

/// An axisymmetric solid under a plain form is warned of its free surfaces' hoop strain (see
/// `tests/spinning_cylinder.rs` and `validation/axisymmetric.md`); under IFORM 1 it is not.
#[test]
fn an_axisymmetric_solid_under_iform_0_is_warned_of_its_hoop_strain() {
    let hoop = |iform: i32| {
        let mut loaded = example("taylor_bar_axisymmetric.json");
        loaded.case.control.iform = iform;
        let built = build_model::<2>(&loaded).expect("model");
        built
            .warnings
            .iter()
            .any(|w| w.starts_with("parts[0]") && w.contains("half its hoop strain"))
    };
    assert!(hoop(0), "no warning under IFORM 0");
    assert!(!hoop(1), "a warning under IFORM 1");
}
