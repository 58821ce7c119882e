//! `sph info`: what a particle file holds and how regular it is; a case's parts; a run folder's summary.

use anyhow::anyhow;
use serde_json::json;
use sph_prepost::regularity::regularity;

use crate::cli::InfoArgs;
use crate::failure::{bad_input, CmdResult};
use crate::particle_io::read_particles;

/// Entry point of `sph info`.
pub fn info(a: &InfoArgs) -> CmdResult {
    let path = &a.file;
    if path.is_dir() {
        let summary = path.join("summary.json");
        let s = sph_post::Summary::read(&summary).map_err(|e| bad_input(anyhow!(e)))?;
        if a.json {
            println!("{}", serde_json::to_string_pretty(&s).unwrap_or_default());
        } else {
            println!("run: {} ({})", s.title, s.status);
            if let Some(e) = &s.error {
                println!("error: {e}");
            }
            println!("particles: {}", s.particles);
            println!("steps: {} to t = {:e}", s.steps, s.end_time);
            println!(
                "wall time: {:.3} s, {:.3e} particle-steps/s on {} thread(s)",
                s.wall_seconds, s.particle_steps_per_second, s.threads
            );
            println!(
                "energy: initial {:e}, final {:e}, relative drift {:.3e}",
                s.energy.initial, s.energy.r#final, s.energy.relative_drift
            );
            println!(
                "momentum: initial {:?}, final {:?}",
                s.momentum.initial, s.momentum.r#final
            );
            for w in &s.warnings {
                println!("warning: {w}");
            }
        }
        return Ok(());
    }
    if !path.is_file() {
        return Err(bad_input(anyhow!(
            "{}: no such file or folder",
            path.display()
        )));
    }
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    if ext == "json" {
        let loaded = sph_prepost::case::load_case(path).map_err(|e| bad_input(anyhow!(e)))?;
        let c = &loaded.case;
        println!(
            "case: {} (schema {}, {}-D, IFORM {})",
            c.title, c.schema_version, c.control.idim, c.control.iform
        );
        println!("end time: {:e}", c.control.end_time);
        for p in &c.parts {
            println!("part {}: {}", p.id, p.name);
        }
        return Ok(());
    }
    if !(a.cslh.is_finite() && a.cslh > 0.0) {
        return Err(bad_input(anyhow!(
            "--cslh {}: expected a positive factor",
            a.cslh
        )));
    }
    let set = read_particles(path, None)?;
    let r = regularity(&set, a.cslh);
    if a.json {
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
        println!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
        return Ok(());
    }
    let mut parts = set.parts.clone();
    parts.sort_unstable();
    parts.dedup();
    println!("file: {}", path.display());
    println!("dimension: {}", set.dim);
    println!("particles: {}", r.count);
    println!(
        "parts: {}",
        parts
            .iter()
            .map(|p| p.to_string())
            .collect::<Vec<_>>()
            .join(", ")
    );
    println!("total mass: {:e}", r.total_mass);
    if r.total_volume > 0.0 {
        println!("total volume: {:e}", r.total_volume);
    }
    println!(
        "bounding box: [{:e}, {:e}, {:e}] to [{:e}, {:e}, {:e}]",
        r.bbox.0[0], r.bbox.0[1], r.bbox.0[2], r.bbox.1[0], r.bbox.1[1], r.bbox.1[2]
    );
    println!("spacing: {:e}", r.spacing);
    println!(
        "nearest neighbour / spacing: min {:.4}, median {:.4}, max {:.4}",
        r.nn[0], r.nn[1], r.nn[2]
    );
    println!(
        "mass: coefficient of variation {:.3e}, max/min {:.4}",
        r.mass_cv, r.mass_ratio
    );
    println!(
        "neighbours within 2h (h = {} x spacing): min {}, mean {:.1}, max {}",
        a.cslh, r.neighbours[0], r.neighbours[1], r.neighbours[2]
    );
    if r.interior > 0 {
        println!(
            "Shepard sum over {} interior particles: min {:.4}, mean {:.4}, max {:.4}",
            r.interior, r.shepard[0], r.shepard[1], r.shepard[2]
        );
    }
    if r.is_regular() {
        println!("lattice: regular");
    } else {
        println!("lattice: irregular");
        for reason in &r.reasons {
            println!("  - {reason}");
        }
    }
    Ok(())
}
