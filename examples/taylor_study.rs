//! The copper Taylor bar (`examples/taylor_bar_copper.json`) with numerical parameters changed, for the
//! sensitivity study in `validation/taylor_bar.md`:
//!
//! `cargo run --release --example taylor_study -- [spacing=M] [cslh=X] [alpha=X] [beta=X]
//! [artificial_stress=X] [iform=N] [tssfac=X]`
//!
//! It runs the bar to rest (80 µs) and prints its final length and mushroom diameter (measured as
//! `tests/taylor_bar.rs` measures them), the largest plastic strain and temperature, the RMS distance of its
//! profile from the digitised experimental one (`taylor_cu_190ms_profile.csv` of the shared validation
//! data, if present), and where the impact's kinetic energy went: the internal energy, and the plastic work
//! that the temperature rise counts (Σ m CP (T − TR)), in all and by 0.5 mm slice from the impact face.

use anyhow::{anyhow, bail, Context, Result};
use sph::core::{Material, Simulation};
use sph::prepost::case::schema::GeometrySpec;
use sph::prepost::case::{build_model, load_case};
use sph_reference::taylor as measure;

fn main() -> std::process::ExitCode {
    match study() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("taylor_study: {e:#}");
            std::process::ExitCode::from(2)
        }
    }
}

fn study() -> Result<()> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut loaded = load_case(&root.join("examples/taylor_bar_copper.json"))?;
    let mut spacing = 0.000635;
    for arg in std::env::args().skip(1) {
        let (key, value) = arg
            .split_once('=')
            .ok_or_else(|| anyhow!("argument `{arg}`: expected KEY=VALUE"))?;
        let x: f64 = value
            .parse()
            .with_context(|| format!("argument `{arg}`: expected a number after `=`"))?;
        let case = &mut loaded.case;
        match key {
            "spacing" => spacing = x,
            "cslh" => case.parts[0].section.cslh = x,
            "alpha" => case.control.viscosity.alpha = Some(x),
            "beta" => case.control.viscosity.beta = Some(x),
            "artificial_stress" => case.parts[0].section.artificial_stress = Some(x),
            "iform" => case.control.iform = x as i32,
            "tssfac" => case.control.tssfac = x,
            _ => bail!(
                "argument `{arg}`: unknown key (spacing, cslh, alpha, beta, artificial_stress, iform, tssfac)"
            ),
        }
    }
    if let GeometrySpec::Revolve(r) = &mut loaded.case.parts[0].geometry {
        r.spacing = spacing;
    }
    let built = build_model::<3>(&loaded)?;
    let mut sim = Simulation::<3>::new(built.model)?;
    let end = loaded.case.control.end_time;
    let p = sim.particles();
    let n = sim.n_particles();
    let internal = |p: &sph::core::Particles<3>| (0..n).map(|i| p.mass[i] * p.e[i]).sum::<f64>();
    let (ke0, ie0) = (measure::kinetic_energy(&sim), internal(p));
    while sim.time() < end * (1.0 - 1e-12) {
        sim.limit_dt(end - sim.time());
        sim.step()?;
    }
    let shape = measure::measure(&sim, spacing);
    let p = sim.particles();
    if !matches!(&sim.model().parts[0].material, Material::JohnsonCook(_)) {
        bail!("the study's bar is Johnson–Cook copper");
    }
    let t_max = p.temperature[..n].iter().cloned().fold(0.0, f64::max);
    let ie = internal(p) - ie0;
    let work = measure::plastic_heat(&sim);
    println!(
        "spacing {:.3} mm: Lf = {:.2} mm ({:+.1} %), Df = {:.2} mm ({:+.1} %), max plastic strain {:.2}, max T {:.0} K",
        spacing * 1e3,
        shape.length * 1e3,
        100.0 * (shape.length * 1e3 / 16.21 - 1.0),
        shape.diameter * 1e3,
        100.0 * (shape.diameter * 1e3 / 13.56 - 1.0),
        shape.eps_max,
        t_max
    );
    println!(
        "energy: kinetic {ke0:.2} J -> {:.2} J, internal +{ie:.2} J, plastic work (from T) {work:.2} J ({:.0} % of the kinetic energy)",
        measure::kinetic_energy(&sim),
        100.0 * work / ke0
    );
    let slices: Vec<String> = measure::plastic_heat_by_slice(&sim, 12)
        .iter()
        .map(|w| format!("{w:.1}"))
        .collect();
    println!(
        "plastic work (J) by 0.5 mm slice from the face (the last slice: the rest): {}",
        slices.join(" ")
    );
    let csv = measure::profile_path(root);
    if let Some(points) = measure::read_profile(&csv).map_err(|e| anyhow!(e))? {
        let rms = measure::profile_rms(&shape.profile, &points)
            .ok_or_else(|| anyhow!("{}: no point within the bar", csv.display()))?;
        println!(
            "profile RMS distance from the experiment: {:.2} mm",
            rms * 1e3
        );
        for &(r, z) in points.iter().filter(|&&(r, _)| r > 0.0).take(8) {
            let sim_r = shape
                .profile
                .iter()
                .find(|&&(zk, _)| zk >= z)
                .map_or(f64::NAN, |&(_, rk)| rk);
            println!(
                "  z = {:5.2} mm: r = {:.2} mm (experiment {:.2})",
                z * 1e3,
                sim_r * 1e3,
                r * 1e3
            );
        }
    }
    Ok(())
}
