//! `sph info`: what a particle file holds and how regular it is; what a case will run (`case.rs`); a run
//! folder's summary.

use anyhow::anyhow;
use serde_json::json;
use sph_prepost::regularity::regularity;

use crate::cli::InfoArgs;
use crate::failure::{bad_input, CmdResult};
use crate::human;
use crate::particle_io::{is_mesh, read_particles};

/// Entry point of `sph info`: the report goes to stdout in one write (a closed pipe is not an error).
pub fn info(a: &InfoArgs) -> CmdResult {
    let text = report(a)?;
    let mut out = std::io::stdout().lock();
    let _ = std::io::Write::write_all(&mut out, text.as_bytes());
    Ok(())
}

macro_rules! say {
    ($o:ident, $($t:tt)*) => {{
        use std::fmt::Write as _;
        let _ = writeln!($o, $($t)*);
    }};
}

mod case;

fn report(a: &InfoArgs) -> CmdResult<String> {
    let mut o = String::new();
    let path = &a.file;
    if path.is_dir() {
        run_folder(&mut o, a)?;
        return Ok(o);
    }
    if !path.is_file() {
        return Err(bad_input(anyhow!(
            "{}: no such file or folder",
            path.display()
        )));
    }
    let ext = crate::paths::extension(path);
    if ext == "json" {
        case::case_file(&mut o, path)?;
        return Ok(o);
    }
    if ext == "sphstate" {
        restart_state(&mut o, a)?;
        return Ok(o);
    }
    #[cfg(feature = "hdf5")]
    if ext == "h5" && !a.json {
        let steps = sph_post::h5part::steps(path).map_err(|e| bad_input(anyhow!(e)))?;
        let states = sph_post::h5part::restart_steps(path).map_err(|e| bad_input(anyhow!(e)))?;
        say!(
            o,
            "H5Part steps: {} (t = {:e} to {:e}), {} with a restart state{}",
            steps.len(),
            steps.first().map(|s| s.1).unwrap_or(0.0),
            steps.last().map(|s| s.1).unwrap_or(0.0),
            states.len(),
            states
                .last()
                .map(|s| format!(" (the last at Step#{}, t = {:e})", s.0, s.1))
                .unwrap_or_default()
        );
        say!(o, "the particles below are those of the last step");
    }
    if !(a.cslh.is_finite() && a.cslh > 0.0) {
        return Err(bad_input(anyhow!(
            "--cslh {}: expected a positive factor",
            a.cslh
        )));
    }
    let set = if is_mesh(path)? {
        let mesh = sph_prepost::mesh::read_mesh(path).map_err(|e| bad_input(anyhow!(e)))?;
        let set = sph_prepost::mesh::hex_to_particles(&mesh, 1, |_| 1.0, 1, |_| true)
            .map_err(|e| bad_input(anyhow!(e)))?;
        if !a.json {
            say!(
                o,
                "mesh: {} hexahedra on {} nodes",
                mesh.elements.len(),
                mesh.nodes.len()
            );
            for s in &mesh.skipped {
                say!(o, "skipped: {s}");
            }
            say!(
                o,
                "(the particle figures below are for one particle per element at density 1)"
            );
        }
        set
    } else {
        read_particles(path, a.density)?
    };
    let r = regularity(&set, a.cslh);
    if a.json {
        say!(o, "{}", particles_json(path, &set, &r));
    } else {
        particles_text(&mut o, a, &set, &r);
    }
    Ok(o)
}

/// A run's folder: its `summary.json`.
fn run_folder(o: &mut String, a: &InfoArgs) -> CmdResult {
    let path = &a.file;
    let summary = path.join("summary.json");
    let s = sph_post::Summary::read(&summary).map_err(|e| bad_input(anyhow!(e)))?;
    if a.json {
        say!(
            o,
            "{}",
            serde_json::to_string_pretty(&s).unwrap_or_default()
        );
    } else {
        say!(o, "run: {} ({})", s.title, s.status);
        if let Some(e) = &s.error {
            say!(o, "error: {e}");
        }
        let units = run_units(path);
        say!(o, "particles: {}", human::count(s.particles as u128));
        say!(
            o,
            "steps: {} to t = {}",
            s.steps,
            human::time(s.end_time, units.map(|u| u.time_unit()))
        );
        for r in &s.restarts {
            say!(o, "restarted from {} at step {}", r.file, r.step);
        }
        say!(
            o,
            "wall time: {} s, {} particle-steps/s on {} thread{}",
            human::number(s.wall_seconds),
            human::number(s.particle_steps_per_second),
            s.threads,
            if s.threads == 1 { "" } else { "s" }
        );
        let energy_unit = units.map(|u| u.unit(sph_prepost::case::units::ENERGY));
        say!(
            o,
            "energy: initial {}, final {}, put in by a changing body force {}; drift {} of the scale {}",
            human::quantity(s.energy.initial, energy_unit),
            human::quantity(s.energy.r#final, energy_unit),
            human::quantity(s.energy.work_in, energy_unit),
            human::number(s.energy.relative_drift),
            human::quantity(s.energy.scale, energy_unit),
        );
        let m = &s.momentum;
        let vector = |v: &[f64; 3]| {
            format!(
                "({})",
                v.iter()
                    .map(|c| human::number(*c))
                    .collect::<Vec<_>>()
                    .join(", ")
            )
        };
        say!(
            o,
            "momentum: initial {}, final {}, body-force impulse {}; {}",
            vector(&m.initial),
            vector(&m.r#final),
            vector(&m.body_impulse),
            match m.relative_change {
                Some(c) => format!(
                    "change in the {} direction(s) no boundary pushes along {} of the scale {}",
                    m.free_directions,
                    human::number(c),
                    human::number(m.scale)
                ),
                None => "not judged: symmetry planes or walls push along every direction".into(),
            }
        );
        for w in &s.warnings {
            say!(o, "warning: {w}");
        }
    }
    Ok(())
}

/// The unit system of the case a run folder ran (its `resolved_case.json`), if it has one.
fn run_units(dir: &std::path::Path) -> Option<sph_prepost::case::Units> {
    let text = std::fs::read_to_string(dir.join("resolved_case.json")).ok()?;
    sph_prepost::case::parse_case(&text, dir).ok()?.units
}

/// A restart state: its case, size and time.
fn restart_state(o: &mut String, a: &InfoArgs) -> CmdResult {
    let path = &a.file;
    let s = sph_post::state_file::read_state(path).map_err(|e| bad_input(anyhow!(e)))?;
    let title = sph_prepost::case::parse_case(&s.case, path)
        .map(|c| c.title)
        .unwrap_or_default();
    let n = s.columns.first().map(|c| c.data.rows()).unwrap_or(0);
    if a.json {
        let v = json!({
            "file": path.display().to_string(),
            "restart_state": true,
            "dimension": s.dimension,
            "particles": n,
            "time": s.time,
            "step": s.step,
            "dt": s.dt,
            "case_title": title,
            "columns": s.columns.iter().map(|c| c.name.clone()).collect::<Vec<_>>(),
        });
        say!(
            o,
            "{}",
            serde_json::to_string_pretty(&v).unwrap_or_default()
        );
    } else {
        say!(o, "restart state: {}", path.display());
        say!(o, "case: {title} ({}-D)", s.dimension);
        say!(o, "particles: {n}");
        say!(
            o,
            "time: {:e} after {} steps; next dt {:e}",
            s.time,
            s.step,
            s.dt
        );
        say!(o, "continue with: sph run --restart {}", path.display());
    }
    Ok(())
}

/// A particle set's figures as JSON.
fn particles_json(
    path: &std::path::Path,
    set: &sph_prepost::ParticleSet,
    r: &sph_prepost::regularity::RegularityReport,
) -> String {
    let v = json!({
        "file": path.display().to_string(),
        "dimension": set.dim,
        "particles": r.count,
        "total_mass": r.total_mass,
        "total_volume": r.total_volume,
        "bounding_box": { "min": r.bbox.0, "max": r.bbox.1 },
        "spacing": r.spacing,
        "nearest_neighbour": { "min": r.nn[0], "median": r.nn[1], "max": r.nn[2] },
        "mass_cv": r.mass_cv,
        "mass_ratio": r.mass_ratio,
        "neighbours": { "min": r.neighbours[0], "mean": r.neighbours[1], "max": r.neighbours[2] },
        "shepard": { "min": r.shepard[0], "mean": r.shepard[1], "max": r.shepard[2], "interior": r.interior },
        "regular": r.is_regular(),
        "reasons": r.reasons,
    });
    serde_json::to_string_pretty(&v).unwrap_or_default()
}

/// A particle set's figures as text, with the verdict on its lattice.
fn particles_text(
    o: &mut String,
    a: &InfoArgs,
    set: &sph_prepost::ParticleSet,
    r: &sph_prepost::regularity::RegularityReport,
) {
    let path = &a.file;
    let mut parts: Vec<(u32, usize)> = Vec::new();
    for &p in &set.parts {
        match parts.iter_mut().find(|(q, _)| *q == p) {
            Some(e) => e.1 += 1,
            None => parts.push((p, 1)),
        }
    }
    parts.sort_unstable();
    say!(o, "file: {}", path.display());
    say!(o, "dimension: {}", set.dim);
    say!(o, "particles: {}", r.count);
    say!(
        o,
        "parts: {}",
        parts
            .iter()
            .map(|(p, n)| format!("{p} ({n})"))
            .collect::<Vec<_>>()
            .join(", ")
    );
    say!(o, "total mass: {:e}", r.total_mass);
    if r.total_volume > 0.0 {
        say!(o, "total volume: {:e}", r.total_volume);
    }
    say!(
        o,
        "bounding box: [{:e}, {:e}, {:e}] to [{:e}, {:e}, {:e}]",
        r.bbox.0[0],
        r.bbox.0[1],
        r.bbox.0[2],
        r.bbox.1[0],
        r.bbox.1[1],
        r.bbox.1[2]
    );
    say!(o, "spacing: {:e}", r.spacing);
    say!(
        o,
        "nearest neighbour / spacing: min {:.4}, median {:.4}, max {:.4}",
        r.nn[0],
        r.nn[1],
        r.nn[2]
    );
    say!(
        o,
        "mass: coefficient of variation {:.3e}, max/min {:.4}",
        r.mass_cv,
        r.mass_ratio
    );
    say!(
        o,
        "neighbours within 2h (h = {} x spacing): min {}, mean {:.1}, max {}",
        a.cslh,
        r.neighbours[0],
        r.neighbours[1],
        r.neighbours[2]
    );
    if r.interior > 0 {
        say!(
            o,
            "Shepard sum over {} interior particles: min {:.4}, mean {:.4}, max {:.4}",
            r.interior,
            r.shepard[0],
            r.shepard[1],
            r.shepard[2]
        );
    }
    if set.volume.iter().any(|&v| v <= 0.0) {
        say!(
            o,
            "(some volumes are unknown — a .k particle file holds masses only — so the Shepard sum takes \
             spacing^{} for them; give --density RHO for the real volumes)",
            set.dim
        );
    }
    if r.is_regular() {
        say!(o, "lattice: regular");
    } else {
        say!(o, "lattice: irregular");
        for reason in &r.reasons {
            say!(o, "  - {reason}");
        }
        say!(
            o,
            "what it means: sph runs any particle set, but kernel sums far from 1 or uneven spacing make \
             a uniform state look non-uniform, so the first steps set off pressure waves from the lattice \
             itself, and a body's response is less accurate (the LS-DYNA talk's irregular Taylor bar). \
             Prefer a lattice (sph generate cube/revolve, or a geometry box/revolve in the case); IFORM 1 (renormalised gradients) corrects the first-order error"
        );
    }
}
