//! `sph info CASE.json` and `sph info DECK.k` (a deck with `*CONTROL_TERMINATION`): what a case will run,
//! before it runs: each part with its particle count and mass, the wave speed that sets the time step,
//! the first time step and about how many steps the end time takes, and how regular the particles' lattice
//! is. Values carry units when the case has `units`. A deck's report starts with what sph leaves out of it.

use anyhow::anyhow;
use serde_json::json;
use sph_core::Simulation;
use sph_prepost::case::units::{Units, ENERGY, MASS, SPEED};
use sph_prepost::case::{build_model, checked_case, load_case, LoadedCase};
use sph_prepost::human;
use sph_prepost::keyword::{translate, Deck, NoteKind};
use sph_prepost::regularity::{regularity, RegularityReport};
use sph_prepost::ParticleSet;

use crate::cli::InfoArgs;
use crate::failure::{bad_input, input_error, CmdResult};

/// The report on a case file.
pub(super) fn case_file(o: &mut String, a: &InfoArgs) -> CmdResult {
    let loaded = load_case(&a.file).map_err(input_error)?;
    by_dimension(o, a, &loaded, json!({}))
}

/// The report on a runnable deck: what is left out of it, then the case it translates to, unless it
/// cannot run at all.
pub(super) fn deck(o: &mut String, a: &InfoArgs, deck: &Deck) -> CmdResult {
    let path = &a.file;
    let dc = translate(deck, path, None).map_err(|e| crate::deck::explained(path, e))?;
    let fatal = dc.report(&[NoteKind::Fatal]);
    let unsupported = dc.report(&[NoteKind::Unsupported]);
    let ignored = dc.report(&[NoteKind::Ignored]);
    let notes =
        json!({ "cannot_run": fatal, "needs_allow_unsupported": unsupported, "not_used": ignored });
    if !a.json {
        say!(o, "deck: {}", path.display());
        let lists = [
            (
                &fatal,
                "sph cannot run this deck: it needs what sph does not have",
            ),
            (
                &unsupported,
                "sph run refuses these unless --allow-unsupported (it would run without them)",
            ),
            (&ignored, "not used (they do not change the SPH parts)"),
        ];
        for (list, what) in lists {
            if !list.is_empty() {
                say!(o, "{what}:");
                for line in list {
                    say!(o, "  {line}");
                }
            }
        }
    }
    if !fatal.is_empty() {
        if a.json {
            let v = json!({ "file": path.display().to_string(), "deck": notes });
            say!(
                o,
                "{}",
                serde_json::to_string_pretty(&v).unwrap_or_default()
            );
        }
        return Ok(());
    }
    let loaded = checked_case(dc.case, path).map_err(input_error)?;
    by_dimension(o, a, &loaded, json!({ "deck": notes }))
}

fn by_dimension(
    o: &mut String,
    a: &InfoArgs,
    loaded: &LoadedCase,
    extra: serde_json::Value,
) -> CmdResult {
    match loaded.case.control.dimension() {
        1 => report::<1>(o, a, loaded, extra),
        2 => report::<2>(o, a, loaded, extra),
        _ => report::<3>(o, a, loaded, extra),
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

/// The particles of a simulation as a set for the regularity report, with volumes m/ρ, and the median
/// ratio of h to the spacing those volumes give (an axisymmetric model's masses per unit length of its
/// half-plane, m / r, so that a lattice there reads as one).
fn particle_set<const D: usize>(sim: &Simulation<D>) -> (ParticleSet, f64) {
    let p = sim.particles();
    let parts = &sim.model().parts;
    let mut set = ParticleSet::new(D);
    let mut ratios = Vec::with_capacity(sim.n_particles());
    for i in 0..sim.n_particles() {
        let mut x = [0.0; 3];
        for (a, c) in x.iter_mut().enumerate().take(D) {
            *c = p.x[i][a];
        }
        let mass = if sim.model().control.axisymmetric {
            p.mass[i] / p.x[i][0]
        } else {
            p.mass[i]
        };
        let volume = mass / p.rho[i];
        let spacing = volume.powf(1.0 / D as f64);
        set.push(p.id[i], parts[p.part[i]].id, x, mass, volume, spacing);
        ratios.push(p.h[i] / spacing);
    }
    (set, super::particles::median_cslh(ratios.into_iter()))
}

fn report<const D: usize>(
    o: &mut String,
    a: &InfoArgs,
    loaded: &LoadedCase,
    mut extra: serde_json::Value,
) -> CmdResult {
    let c = &loaded.case;
    let units = c.units;
    let unit = |d| units.map(|u: Units| u.unit(d));
    let time_unit = units.map(|u| u.time_unit());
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
    let d = sim.diagnostics();
    let end = c.control.end_time;
    let steps = (end / sim.dt()).ceil();
    let (set, cslh) = particle_set(&sim);
    let lattice = regularity(&set, cslh);
    if a.json {
        extra["file"] = json!(loaded.path.display().to_string());
        extra["title"] = json!(c.title);
        extra["dimension"] = json!(c.control.idim);
        extra["iform"] = json!(c.control.iform);
        extra["units"] = json!(units.map(|u| u.name()));
        extra["particles"] = json!(sim.n_particles());
        extra["parts"] = parts
            .iter()
            .zip(&figures)
            .map(|(part, f)| {
                json!({ "id": part.id, "name": part.name, "particles": f.count, "mass": f.mass,
                        "wave_speed": f.wave_speed, "initial_speed": f.speed })
            })
            .collect();
        extra["kinetic_energy"] = json!(d.kinetic);
        extra["internal_energy"] = json!(d.internal);
        extra["first_dt"] = json!(sim.dt());
        extra["end_time"] = json!(end);
        extra["estimated_steps"] = json!(steps);
        extra["regular"] = json!(lattice.is_regular());
        extra["reasons"] = json!(lattice.reasons);
        extra["warnings"] = json!(built.warnings);
        say!(
            o,
            "{}",
            serde_json::to_string_pretty(&extra).unwrap_or_default()
        );
        return Ok(());
    }
    say!(
        o,
        "case: {} (schema {}, {}, IFORM {}{})",
        c.title,
        c.schema_version,
        if c.control.axisymmetric() {
            "axisymmetric 2-D (x the radius, y the axis, masses per radian)".to_string()
        } else {
            format!("{}-D", c.control.idim)
        },
        c.control.iform,
        units.map_or(String::new(), |u| format!(", units \"{}\"", u.name()))
    );
    say!(o, "particles: {}", human::count(sim.n_particles() as u128));
    for (part, f) in parts.iter().zip(&figures) {
        say!(
            o,
            "part {} \"{}\": {} particles, mass {}{}, wave speed {}{}",
            part.id,
            part.name,
            human::count(f.count as u128),
            human::quantity(f.mass, unit(MASS)),
            if c.control.axisymmetric() {
                " per radian"
            } else {
                ""
            },
            human::quantity(f.wave_speed, unit(SPEED)),
            if f.speed > 0.0 {
                format!(", initial speed {}", human::quantity(f.speed, unit(SPEED)))
            } else {
                String::new()
            }
        );
    }
    say!(
        o,
        "energy at the start: kinetic {}, internal {}{}",
        human::quantity(d.kinetic, unit(ENERGY)),
        human::quantity(d.internal, unit(ENERGY)),
        if c.control.axisymmetric() {
            " (per radian)"
        } else {
            ""
        }
    );
    say!(
        o,
        "first time step: {} (TSSFAC {} × the smallest h / (c + |v|)); about {} steps to the end time {} \
         if it stays so",
        human::time(sim.dt(), time_unit),
        human::number(c.control.tssfac),
        human::count(steps as u128),
        human::time(end, time_unit),
    );
    lattice_text(o, &lattice, cslh);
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

/// The lattice verdict of the case's particles, with the smoothing length it was judged with.
fn lattice_text(o: &mut String, lattice: &RegularityReport, cslh: f64) {
    say!(
        o,
        "particles' lattice, with h = {} × the spacing (m/ρ)^(1/D):",
        human::number(cslh)
    );
    super::particles::verdict(o, lattice);
}
