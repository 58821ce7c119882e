//! `sph info particles.pvd`: a run's series (how many frames, over which times, which files are missing)
//! and the report on its last frame: its particles and the range of each field.

use anyhow::anyhow;
use serde_json::json;
use sph_prepost::human;

use crate::cli::InfoArgs;
use crate::failure::{bad_input, CmdResult};
use crate::particle_io::{frame_set, read_frame};

/// The report on a `.pvd` collection.
pub(super) fn series(o: &mut String, a: &InfoArgs) -> CmdResult {
    let path = &a.file;
    let entries = sph_post::pvd::read_pvd(path).map_err(|e| bad_input(anyhow!(e)))?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => std::path::PathBuf::from("."),
    };
    let missing: Vec<&str> = entries
        .iter()
        .filter(|(_, f)| !dir.join(f).is_file())
        .map(|(_, f)| f.as_str())
        .collect();
    let Some((_, file)) = entries.iter().rev().find(|(_, f)| dir.join(f).is_file()) else {
        return Err(bad_input(anyhow!(
            "{}: {}",
            path.display(),
            if entries.is_empty() {
                "the series lists no frame".to_string()
            } else {
                format!(
                    "none of its {} frames is in {}",
                    entries.len(),
                    dir.display()
                )
            }
        )));
    };
    let frame_path = dir.join(file);
    let frame = read_frame(&frame_path)?;
    let set = frame_set(&frame, &frame_path)?;
    let units = super::units_beside(path);
    let (first, last) = (entries[0].0, entries[entries.len() - 1].0);
    if a.json {
        let last_frame = super::particles::frame_json(&frame_path, a.cslh, &set, Some(&frame));
        let v = json!({
            "file": path.display().to_string(),
            "frames": entries.len(),
            "first_time": first,
            "last_time": last,
            "missing": missing,
            "last_frame": last_frame,
        });
        say!(
            o,
            "{}",
            serde_json::to_string_pretty(&v).unwrap_or_default()
        );
        return Ok(());
    }
    let time_unit = units.map(|u| u.time_unit());
    say!(
        o,
        "series: {}: {} frame{} from t = {} to t = {} ({} to {})",
        path.display(),
        entries.len(),
        if entries.len() == 1 { "" } else { "s" },
        human::time(first, time_unit),
        human::time(last, time_unit),
        entries[0].1,
        entries[entries.len() - 1].1
    );
    if !missing.is_empty() {
        let shown: Vec<&str> = missing.iter().take(5).copied().collect();
        say!(
            o,
            "missing: {} of the listed files ({}{})",
            missing.len(),
            shown.join(", "),
            if missing.len() > shown.len() {
                ", ..."
            } else {
                ""
            }
        );
    }
    say!(o, "the last frame, {file}:");
    super::particles::frame_text(o, &frame_path, a.cslh, &set, Some(&frame));
    Ok(())
}
