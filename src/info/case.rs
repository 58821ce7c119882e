//! `sph info CASE.json`: what a case will run, before it runs: each part with its particle count and
//! mass, the wave speed that sets the time step, the first time step and about how many steps the end
//! time takes. Values carry units when the case has `units`.

use std::path::Path;

use anyhow::anyhow;
use sph_core::Simulation;
use sph_prepost::case::units::{Units, ENERGY, MASS, SPEED};
use sph_prepost::case::{build_model, load_case, LoadedCase};

use crate::failure::{bad_input, input_error, CmdResult};
use crate::human;

/// The report on a case file.
pub(super) fn case_file(o: &mut String, path: &Path) -> CmdResult {
    let loaded = load_case(path).map_err(input_error)?;
    match loaded.case.control.idim {
        1 => report::<1>(o, &loaded),
        2 => report::<2>(o, &loaded),
        _ => report::<3>(o, &loaded),
    }
}

/// What one part holds at the start.
#[derive(Default)]
struct PartFigures {
    count: usize,
    mass: f64,
    wave_speed: f64,
    speed: f64,
}

fn report<const D: usize>(o: &mut String, loaded: &LoadedCase) -> CmdResult {
    let c = &loaded.case;
    let units = c.units;
    let unit = |d| units.map(|u: Units| u.unit(d));
    let time_unit = units.map(|u| u.time_unit());
    say!(
        o,
        "case: {} (schema {}, {}-D, IFORM {}{})",
        c.title,
        c.schema_version,
        c.control.idim,
        c.control.iform,
        units.map_or(String::new(), |u| format!(", units \"{}\"", u.name()))
    );
    let built = build_model::<D>(loaded).map_err(input_error)?;
    let sim = Simulation::<D>::new(built.model)
        .map_err(|e| bad_input(anyhow!("{}: {e}", loaded.path.display())))?;
    let p = sim.particles();
    let parts = &sim.model().parts;
    let mut figures: Vec<PartFigures> = parts.iter().map(|_| PartFigures::default()).collect();
    for i in 0..sim.n_particles() {
        let f = &mut figures[p.part[i]];
        f.count += 1;
        f.mass += p.mass[i];
        f.wave_speed = f.wave_speed.max(p.c[i]);
        f.speed = f.speed.max(p.v[i].norm());
    }
    say!(o, "particles: {}", human::count(sim.n_particles() as u128));
    for (part, f) in parts.iter().zip(&figures) {
        say!(
            o,
            "part {} \"{}\": {} particles, mass {}, wave speed {}{}",
            part.id,
            part.name,
            human::count(f.count as u128),
            human::quantity(f.mass, unit(MASS)),
            human::quantity(f.wave_speed, unit(SPEED)),
            if f.speed > 0.0 {
                format!(", initial speed {}", human::quantity(f.speed, unit(SPEED)))
            } else {
                String::new()
            }
        );
    }
    let d = sim.diagnostics();
    say!(
        o,
        "energy at the start: kinetic {}, internal {}",
        human::quantity(d.kinetic, unit(ENERGY)),
        human::quantity(d.internal, unit(ENERGY))
    );
    let end = c.control.end_time;
    let steps = (end / sim.dt()).ceil();
    say!(
        o,
        "first time step: {} (TSSFAC {} × the smallest h / (c + |v|)); about {} steps to the end time {} \
         if it stays so",
        human::time(sim.dt(), time_unit),
        human::number(c.control.tssfac),
        human::count(steps as u128),
        human::time(end, time_unit),
    );
    if units.is_none() {
        say!(
            o,
            "(no `units` in the case: values are in its own consistent units, unchecked against real \
             materials)"
        );
    }
    for w in &built.warnings {
        say!(o, "warning: {w}");
    }
    Ok(())
}
