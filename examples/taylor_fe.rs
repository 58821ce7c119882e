//! A finite-element reference for the copper Taylor bar: the same bar, material and equation of state as
//! `examples/taylor_bar_copper.json`, read from that file and evaluated by the same `sph-core` code (the
//! Johnson–Cook return map, the adiabatic heating, the Grüneisen pressure), but discretised by an explicit
//! axisymmetric Lagrangian mesh instead of particles. What it gives apart from the SPH bar is the SPH's
//! error; what it gives apart from the experiment is the model's. See `validation/taylor_bar.md`.
//!
//! `cargo run --release --example taylor_fe -- [nr=N] [qh=X] [q1=X] [q2=X] [tssfac=X] [end=S] [profile=1]
//! [bar=copper|bilinear]`
//!
//! - `nr`: elements across the radius (default 16; along the axis as many as make them square);
//! - `qh`: viscous hourglass coefficient (default 0.1, as LS-DYNA's QH);
//! - `q1`, `q2`: the bulk viscosity's quadratic and linear coefficients (default 1.5 and 0.06, LS-DYNA's);
//! - `tssfac`: the time-step scale factor (default 0.6);
//! - `end`: the end time (default 80 µs, the case's);
//! - `speed`: the impact speed in m/s (default the case's);
//! - `profile=1`: also print the outer surface r(z);
//! - `bar=bilinear`: instead of the copper bar, the classic finite-element benchmark that checks this
//!   mesh: a bar of 32.4 mm length and 3.2 mm radius at 227 m/s, `*MAT_PLASTIC_KINEMATIC` with RO = 8930
//!   kg/m³, E = 117 GPa, PR = 0.35, SIGY = 400 MPa, ETAN = 100 MPa, isotropic hardening, to 80 µs.
//!
//! The mesh and what it checks: `crates/sph-reference/src/axisym_fe.rs`.

use anyhow::{anyhow, bail, Context, Result};
use sph::prepost::case::load_case;
use sph_reference::axisym_fe as fe;
use sph_reference::taylor as measure;

fn main() -> std::process::ExitCode {
    match run() {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("taylor_fe: {e:#}");
            std::process::ExitCode::from(2)
        }
    }
}

/// What the arguments ask for.
struct Asked {
    options: fe::Options,
    profile: bool,
    bilinear: bool,
    speed: Option<f64>,
}

fn options() -> Result<Asked> {
    let mut o = fe::Options::default();
    let (mut profile, mut bilinear, mut speed) = (false, false, None);
    for arg in std::env::args().skip(1) {
        let (key, value) = arg
            .split_once('=')
            .ok_or_else(|| anyhow!("argument `{arg}`: expected KEY=VALUE"))?;
        if key == "bar" {
            bilinear = match value {
                "copper" => false,
                "bilinear" => true,
                _ => bail!("argument `{arg}`: expected bar=copper or bar=bilinear"),
            };
            continue;
        }
        let x: f64 = value
            .parse()
            .with_context(|| format!("argument `{arg}`: expected a number after `=`"))?;
        if !x.is_finite() || x < 0.0 {
            bail!("argument `{arg}`: expected a number >= 0");
        }
        match key {
            "nr" if x >= 1.0 && x.fract() == 0.0 => o.nr = x as usize,
            "nr" => bail!("argument `{arg}`: expected a whole number of elements >= 1"),
            "qh" => o.qh = x,
            "q1" => o.q1 = x,
            "q2" => o.q2 = x,
            "tssfac" if x > 0.0 && x <= 1.0 => o.tssfac = x,
            "tssfac" => bail!("argument `{arg}`: expected 0 < tssfac <= 1"),
            "end" => o.end = x,
            "profile" => profile = x != 0.0,
            "speed" => speed = Some(x),
            _ => bail!(
                "argument `{arg}`: unknown key (nr, qh, q1, q2, tssfac, end, speed, profile, bar)"
            ),
        }
    }
    Ok(Asked {
        options: o,
        profile,
        bilinear,
        speed,
    })
}

/// The copper bar of `examples/taylor_bar_copper.json`: its revolved profile, impact speed and material.
fn copper(root: &std::path::Path) -> Result<fe::Bar> {
    let path = root.join("examples/taylor_bar_copper.json");
    let loaded = load_case(&path)?;
    fe::from_case(&loaded).map_err(|e| anyhow!("{}: {e}", path.display()))
}

fn run() -> Result<()> {
    let Asked {
        options: o,
        profile,
        bilinear,
        speed,
    } = options()?;
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut bar = if bilinear {
        fe::bilinear()
    } else {
        copper(root)?
    };
    if let Some(v) = speed {
        bar.speed = v;
    }
    let out = fe::run(&bar, &o).map_err(|e| anyhow!(e))?;
    // the experiment (Johnson & Cook 1983) for the copper bar
    let measured = (!bilinear && speed.is_none()).then_some((16.21e-3, 13.56e-3));
    let compared = |x: f64, measured: Option<f64>| match measured {
        Some(m) => format!("{:.2} mm ({:+.1} %)", x * 1e3, 100.0 * (x / m - 1.0)),
        None => format!("{:.2} mm", x * 1e3),
    };
    println!(
        "{} x {} elements ({:.3} mm), {} steps: Lf = {}, Df = {} (mushroom radius {:.2} mm), max plastic strain {:.2}",
        out.nr,
        out.nz,
        bar.radius / out.nr as f64 * 1e3,
        out.steps,
        compared(out.length, measured.map(|m| m.0)),
        compared(out.diameter, measured.map(|m| m.1)),
        0.5 * out.diameter * 1e3,
        out.eps_max,
    );
    let percent = |x: f64| 100.0 * x / out.kinetic0;
    let heat = match (out.heat, out.t_max) {
        (Some(h), Some(t)) => format!(", plastic work (from T) {:.1} (max T {t:.0} K)", percent(h)),
        _ => String::new(),
    };
    println!(
        "energy (% of the kinetic {:.3} J per radian): kinetic {:.1}, internal {:.1}{heat}, hourglass {:.2}, taken by the wall (the rest) {:.2}",
        out.kinetic0,
        percent(out.kinetic),
        percent(out.internal),
        percent(out.hourglass),
        percent(out.kinetic0 - out.kinetic - out.internal - out.hourglass)
    );
    if measured.is_some() {
        let csv = measure::profile_path(root);
        if let Some(points) = measure::read_profile(&csv).map_err(|e| anyhow!(e))? {
            let rms = measure::profile_rms(&out.surface, &points)
                .ok_or_else(|| anyhow!("{}: no point within the bar", csv.display()))?;
            println!(
                "profile RMS distance from the experiment: {:.2} mm",
                rms * 1e3
            );
        }
    }
    if profile {
        println!("z_mm,r_mm");
        for (z, r) in &out.surface {
            println!("{:.4},{:.4}", z * 1e3, r * 1e3);
        }
    }
    Ok(())
}
