//! `cargo xtask fingerprint [-o FILE]`: a digest of everything the shipped examples and the benchmark
//! cases compute, to show that a change which should move no bit moved none.
//!
//! Every case file in `examples/` (`.json`, and `.k` decks) runs on one thread into a fresh folder; each file
//! it writes is hashed (`summary.json` without its timing fields). Two examples are cut short with
//! `--end-time` so that the whole set runs in a few minutes. Every benchmark case then runs at 10⁴
//! particles for 20 steps (the throughput example's `--digest`) and the bits of its final state are hashed.
//! The lines go to stdout, or to FILE; compare two such files with `diff`.

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::{build_release, root};

/// Examples whose full run takes minutes, and the end time they are cut to.
const CUT_SHORT: &[(&str, &str)] = &[("oscillating_plate", "0.05"), ("still_water", "0.3")];

/// The benchmark cases (benches/common/mod.rs), with the lists rebuilt every step as a second variant.
const BENCH_CASES: &[&str] = &[
    "fluid3d",
    "dambreak2d",
    "taylor3d_iform0",
    "taylor3d_iform1",
    "taylor3d_jc",
    "fluid3d+rebuild",
    "taylor3d_jc+rebuild",
];

/// Keys of `summary.json` that measure the machine, not the computation.
const TIMING_KEYS: &[&str] = &[
    "\"wall_seconds\"",
    "\"particle_steps_per_second\"",
    "\"phase_seconds\"",
    "\"threads\"",
];

/// FNV-1a, 64 bit.
fn fnv(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h = (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// `summary.json` less the lines of its timing fields (the file is written one key a line; an object
/// value such as the phases' seconds is skipped to its closing brace).
fn without_timing(text: &str) -> String {
    let mut out = String::new();
    let mut skipping = 0usize;
    for line in text.lines() {
        let t = line.trim_start();
        if skipping > 0 {
            skipping += line.matches('{').count();
            skipping -= line.matches('}').count().min(skipping);
            continue;
        }
        if TIMING_KEYS.iter().any(|k| t.starts_with(k)) {
            let open = line.matches('{').count();
            let close = line.matches('}').count();
            skipping = open.saturating_sub(close);
            continue;
        }
        out.push_str(line);
        out.push('\n');
    }
    out
}

fn files_under(dir: &Path, out: &mut Vec<PathBuf>) -> Result<(), String> {
    let entries = std::fs::read_dir(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    for entry in entries {
        let path = entry.map_err(|e| e.to_string())?.path();
        if path.is_dir() {
            files_under(&path, out)?;
        } else {
            out.push(path);
        }
    }
    Ok(())
}

/// One line per output file of `case` (its path under the output folder and its digest).
fn example_lines(sph: &Path, case: &Path, scratch: &Path) -> Result<Vec<String>, String> {
    let name = case
        .file_name()
        .and_then(|s| s.to_str())
        .unwrap_or_default();
    let stem = case
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or_default();
    let out = scratch.join(name);
    let mut cmd = Command::new(sph);
    cmd.arg("run")
        .arg(case)
        .arg("-o")
        .arg(&out)
        .args(["--threads", "1", "--quiet"])
        .current_dir(root());
    if let Some((_, end)) = CUT_SHORT.iter().find(|(name, _)| *name == stem) {
        cmd.args(["--end-time", end]);
    }
    eprintln!("$ sph run {} -o {}", case.display(), out.display());
    let status = cmd.status().map_err(|e| format!("cannot run sph: {e}"))?;
    let mut lines = vec![format!("{name}: exit {}", status.code().unwrap_or(-1))];
    if !out.is_dir() {
        return Ok(lines);
    }
    let mut files = Vec::new();
    files_under(&out, &mut files)?;
    files.sort();
    for f in files {
        let bytes = std::fs::read(&f).map_err(|e| format!("{}: {e}", f.display()))?;
        let rel = f.strip_prefix(&out).unwrap_or(&f).display().to_string();
        let digest = if rel == "summary.json" {
            fnv(without_timing(&String::from_utf8_lossy(&bytes)).as_bytes())
        } else {
            fnv(&bytes)
        };
        lines.push(format!("{name}/{rel}: {digest:016x}"));
    }
    Ok(lines)
}

pub fn fingerprint() -> Result<(), String> {
    let args: Vec<String> = std::env::args().collect();
    let target = args
        .iter()
        .position(|a| a == "-o")
        .and_then(|i| args.get(i + 1))
        .map(PathBuf::from);
    build_release()?;
    let release = root().join("target/release");
    let scratch = root().join("target/fingerprint");
    let _ = std::fs::remove_dir_all(&scratch);
    std::fs::create_dir_all(&scratch).map_err(|e| format!("{}: {e}", scratch.display()))?;

    let mut cases: Vec<PathBuf> = std::fs::read_dir(root().join("examples"))
        .map_err(|e| format!("examples/: {e}"))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json" || x == "k"))
        .collect();
    cases.sort();
    let mut lines = Vec::new();
    for case in &cases {
        lines.extend(example_lines(&release.join("sph"), case, &scratch)?);
    }
    for case in BENCH_CASES {
        eprintln!("$ throughput {case} 10000 20 --digest");
        let out = Command::new(release.join("examples/throughput"))
            .args([case, "10000", "20", "--digest"])
            .env("RAYON_NUM_THREADS", "1")
            .output()
            .map_err(|e| format!("cannot run the throughput example: {e}"))?;
        if !out.status.success() {
            return Err(format!(
                "throughput {case}: {}",
                String::from_utf8_lossy(&out.stderr)
            ));
        }
        lines.push(String::from_utf8_lossy(&out.stdout).trim().to_string());
    }
    let text = lines.join("\n") + "\n";
    match target {
        Some(path) => std::fs::write(&path, text).map_err(|e| format!("{}: {e}", path.display())),
        None => {
            print!("{text}");
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The timing keys go, an object value with them, and every other line stays.
    #[test]
    fn summary_timing_fields_are_left_out() {
        let text = "{\n  \"steps\": 10,\n  \"wall_seconds\": 1.5,\n  \"phase_seconds\": {\n    \"a\": 1.0\n  },\n  \"end_time\": 0.2\n}\n";
        assert_eq!(
            without_timing(text),
            "{\n  \"steps\": 10,\n  \"end_time\": 0.2\n}\n"
        );
    }
}
