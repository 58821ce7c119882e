//! The run's output folder: created if missing, used if empty. One that holds anything — an earlier run,
//! or files of the user's — is refused (exit 2, nothing touched) unless `--overwrite` says to replace the
//! earlier run's output (other files stay beside the new output). A restart continues its run's series in
//! the run's folder (see `sph::driver::Continuation`).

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

/// The folder a restart file lies in (the run it continues).
pub fn folder_of(file: &Path) -> PathBuf {
    file.parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."))
        .to_path_buf()
}

/// Whether two paths name the same folder (one that does not exist yet is compared by its path).
pub fn same_folder(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => a == b,
    }
}

/// Checks that files can be created in `dir` (an existing folder), before anything is run.
pub fn check_writable(dir: &Path) -> CmdResult {
    let probe = dir.join(format!(".sph-write-test-{}", std::process::id()));
    match std::fs::write(&probe, b"") {
        Ok(()) => {
            let _ = std::fs::remove_file(&probe);
            Ok(())
        }
        Err(e) => Err(bad_input(anyhow!(
            "cannot write into the output folder {}: {e}; choose another folder with -o DIR",
            dir.display()
        ))),
    }
}

/// Makes `dir` ready for a new run: creates it, or checks that it is empty, or with `overwrite` removes
/// an earlier run's files from it.
pub fn prepare(dir: &Path, overwrite: bool) -> CmdResult {
    if !dir.exists() {
        return std::fs::create_dir_all(dir).map_err(|e| {
            bad_input(anyhow!(
                "cannot create the output folder {}: {e}; choose another folder with -o DIR",
                dir.display()
            ))
        });
    }
    if !dir.is_dir() {
        return Err(bad_input(anyhow!(
            "the output {} exists and is not a folder; choose another with -o DIR",
            dir.display()
        )));
    }
    let entries = std::fs::read_dir(dir).map_err(|e| {
        bad_input(anyhow!(
            "cannot read the output folder {}: {e}",
            dir.display()
        ))
    })?;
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
    let empty = ours.is_empty() && foreign.is_empty();
    if !(overwrite || empty) {
        let what = if ours.is_empty() {
            foreign.sort();
            format!(
                "holds files that are not sph output ({}{})",
                foreign
                    .iter()
                    .take(3)
                    .cloned()
                    .collect::<Vec<_>>()
                    .join(", "),
                if foreign.len() > 3 { ", …" } else { "" }
            )
        } else {
            let frames = ours.iter().filter(|p| is_frame(p)).count();
            format!(
                "holds an earlier run ({frames} frames and {} other files)",
                ours.len() - frames
            )
        };
        return Err(bad_input(anyhow!(
            "the output folder {} {what}; nothing was changed. Choose another folder with -o DIR, or \
             pass --overwrite to replace the earlier output",
            dir.display()
        )));
    }
    check_writable(dir)?;
    for p in ours {
        std::fs::remove_file(&p).map_err(|e| {
            run_failed(anyhow!("cannot remove the old output {}: {e}", p.display()))
        })?;
    }
    Ok(())
}

fn is_frame(p: &Path) -> bool {
    p.file_name()
        .and_then(|n| n.to_str())
        .is_some_and(|n| n.starts_with("particles_") && n.ends_with(".vtu"))
}

/// Removes the files a continued series replaces (its output after the restart time), or refuses.
pub fn replace_later(
    dir: &Path,
    later: &[String],
    restart_time: f64,
    overwrite: bool,
) -> CmdResult {
    if later.is_empty() {
        return Ok(());
    }
    if !overwrite {
        return Err(bad_input(anyhow!(
            "the run in {} went on past the restart time {} ({}{}); continuing from there would \
             replace that output, so nothing was changed. Pass --overwrite to replace it, or -o DIR to \
             write the continuation into another folder",
            dir.display(),
            sph_prepost::human::time(restart_time, None),
            later.iter().take(3).cloned().collect::<Vec<_>>().join(", "),
            if later.len() > 3 { ", …" } else { "" }
        )));
    }
    for name in later.iter().filter(|n| n.ends_with(".vtu")) {
        let p = dir.join(name);
        std::fs::remove_file(&p).map_err(|e| {
            run_failed(anyhow!("cannot remove the old output {}: {e}", p.display()))
        })?;
    }
    Ok(())
}
