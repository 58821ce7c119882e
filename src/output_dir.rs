//! The run's output folder: created if missing; an existing one is reused only if everything in it is an
//! earlier run's output (whose files are then removed, so old frames never mix with new ones), unless
//! `--overwrite` allows foreign files to stay beside the new output.

use std::path::{Path, PathBuf};

use anyhow::anyhow;

use crate::failure::{bad_input, run_failed, CmdResult};

/// Whether a file name is one that `sph run` writes.
pub fn is_run_output(name: &str) -> bool {
    matches!(
        name,
        "particles.pvd"
            | "history.csv"
            | "history.png"
            | "resolved_case.json"
            | "summary.json"
            | "particles.h5"
    ) || (name.starts_with("particles_") && name.ends_with(".vtu"))
        || (name.starts_with("checkpoint_") && name.ends_with(".sphstate"))
        || name.contains(".tmp-")
}

/// The default output folder of a case: next to it, named after it.
pub fn default_for(case: &Path) -> PathBuf {
    let stem = case
        .file_stem()
        .map(|s| s.to_os_string())
        .unwrap_or_else(|| "sph-run".into());
    case.parent().unwrap_or(Path::new(".")).join(stem)
}

/// The default output folder of a run restarted from `file`: beside the file's run folder `DIR`, named
/// `DIR-restart`.
pub fn default_for_restart(file: &Path) -> PathBuf {
    let run_dir = file
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    // a named folder keeps its relative path; `.` or `..` are resolved to find a name
    let run_dir = match run_dir.file_name() {
        Some(_) => run_dir.to_path_buf(),
        None => run_dir
            .canonicalize()
            .unwrap_or_else(|_| PathBuf::from("sph-run")),
    };
    let mut name = run_dir
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_else(|| "sph-run".into());
    name.push("-restart");
    run_dir.with_file_name(name)
}

/// Makes `dir` ready for a new run.
pub fn prepare(dir: &Path, overwrite: bool) -> CmdResult {
    if !dir.exists() {
        return std::fs::create_dir_all(dir).map_err(|e| {
            run_failed(anyhow!(
                "cannot create output folder {}: {e}",
                dir.display()
            ))
        });
    }
    if !dir.is_dir() {
        return Err(bad_input(anyhow!(
            "output {} exists and is not a folder",
            dir.display()
        )));
    }
    let entries = std::fs::read_dir(dir)
        .map_err(|e| bad_input(anyhow!("cannot read output folder {}: {e}", dir.display())))?;
    let mut ours = Vec::new();
    let mut foreign = Vec::new();
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().to_string();
        let is_file = entry.file_type().map(|t| t.is_file()).unwrap_or(false);
        if is_file && is_run_output(&name) {
            ours.push(entry.path());
        } else {
            foreign.push(name);
        }
    }
    if !foreign.is_empty() && !overwrite {
        foreign.sort();
        return Err(bad_input(anyhow!(
            "output folder {} holds files that are not sph run output ({}{}); choose another folder with -o or pass --overwrite",
            dir.display(),
            foreign.iter().take(3).cloned().collect::<Vec<_>>().join(", "),
            if foreign.len() > 3 { ", …" } else { "" }
        )));
    }
    for p in ours {
        std::fs::remove_file(&p)
            .map_err(|e| run_failed(anyhow!("cannot remove old output {}: {e}", p.display())))?;
    }
    Ok(())
}
