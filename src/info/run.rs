//! `sph info RUN_DIR` and `sph info STATE.sphstate`: a run's summary, and what a restart state holds.

use anyhow::anyhow;
use serde_json::json;
use sph_prepost::human;

use crate::cli::InfoArgs;
use crate::failure::{bad_input, CmdResult};

/// A run's folder: its `summary.json`.
pub(super) fn folder(o: &mut String, a: &InfoArgs) -> CmdResult {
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
        files(o, path);
    }
    Ok(())
}

/// What a run folder's files hold, one line each, for those that are there.
fn files(o: &mut String, dir: &std::path::Path) {
    // the data lines of a CSV file, and its header's columns after `time, step`
    let csv = |name: &str| -> Option<(usize, Vec<String>)> {
        let text = std::fs::read_to_string(dir.join(name)).ok()?;
        let mut lines = text.lines();
        let head = lines.next()?.split(',').skip(2).map(String::from).collect();
        Some((lines.count(), head))
    };
    let rows = |name: &str| csv(name).map_or(0, |(r, _)| r);
    let mut listed: Vec<(String, String)> = Vec::new();
    let mut add = |name: &str, what: String| {
        if dir.join(name).is_file() {
            listed.push((name.to_string(), what));
        }
    };
    let frames = sph_post::pvd::read_pvd(&dir.join("particles.pvd")).map_or(0, |f| f.len());
    add(
        "particles.pvd",
        format!("the series of {frames} particle frames (particles_NNNNN.vtu), for ParaView"),
    );
    add(
        "particles.h5",
        "the frames and restart states as H5Part".into(),
    );
    add(
        "history.csv",
        format!(
            "{} rows: energies, momentum, particle count, density and pressure range, top speed",
            rows("history.csv")
        ),
    );
    add("history.png", "energies and momentum against time".into());
    add(
        "rigid_walls.csv",
        format!(
            "{} rows: the force each rigid wall takes (normal, tangential) and its impulse",
            rows("rigid_walls.csv")
        ),
    );
    add(
        "rigid_walls.png",
        "each wall's force and impulse against time".into(),
    );
    let followed = std::fs::read_to_string(dir.join("particles_history.csv"))
        .map(|t| {
            let mut ids: Vec<&str> = Vec::new();
            for l in t.lines().skip(1) {
                let id = l.split(',').nth(2).unwrap_or("");
                if ids.contains(&id) {
                    break;
                }
                ids.push(id);
            }
            ids.join(", ")
        })
        .unwrap_or_default();
    add(
        "particles_history.csv",
        format!(
            "{} rows: the state of particles {followed}",
            rows("particles_history.csv")
        ),
    );
    let probes = csv("probes.csv").map(|(r, head)| {
        let mut names: Vec<String> = Vec::new();
        for h in head {
            let name = h.split(':').next().unwrap_or("").to_string();
            if !names.contains(&name) {
                names.push(name);
            }
        }
        (r, names.join(", "))
    });
    if let Some((r, names)) = probes {
        add(
            "probes.csv",
            format!("{r} rows: probes {names} (an empty cell: no particle there)"),
        );
    }
    add("probes.png", "the probes' fields against time".into());
    add("particles.png", "the particles at the last frame".into());
    add(
        "resolved_case.json",
        "the case as it ran, every default filled in".into(),
    );
    add("summary.json", "this summary".into());
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .map(|d| {
            d.flatten()
                .map(|e| e.file_name().to_string_lossy().to_string())
                .collect()
        })
        .unwrap_or_default();
    names.sort();
    for c in names.iter().filter(|n| n.ends_with(".sphstate")) {
        add(c, "a restart state (sph run --restart)".into());
    }
    for p in names.iter().filter(|n| n.starts_with("plot_")) {
        let what = if p.ends_with(".gif") {
            "an animation `sph plot --time all` drew"
        } else {
            "a picture `sph plot` drew"
        };
        add(p, what.into());
    }
    say!(o, "files:");
    for (name, what) in listed {
        say!(o, "  {name}: {what}");
    }
}

/// The unit system of the case a run folder ran (its `resolved_case.json`), if it has one.
pub(super) fn run_units(dir: &std::path::Path) -> Option<sph_prepost::case::Units> {
    let text = std::fs::read_to_string(dir.join("resolved_case.json")).ok()?;
    sph_prepost::case::parse_case(&text, dir).ok()?.units
}

/// A restart state: its case, size and time.
pub(super) fn restart_state(o: &mut String, a: &InfoArgs) -> CmdResult {
    let path = &a.file;
    let s = sph_post::state_file::read_state(path).map_err(|e| bad_input(anyhow!(e)))?;
    let case = sph_prepost::case::parse_case(&s.case, path).ok();
    let title = case.as_ref().map(|c| c.title.clone()).unwrap_or_default();
    let time_unit = case.and_then(|c| c.units).map(|u| u.time_unit());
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
        say!(o, "particles: {}", human::count(n as u128));
        say!(
            o,
            "time: {} after {} steps; next dt {}",
            human::time(s.time, time_unit),
            s.step,
            human::time(s.dt, time_unit)
        );
        say!(o, "continue with: sph run --restart {}", path.display());
    }
    Ok(())
}
