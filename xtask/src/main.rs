//! Developer tasks: `cargo xtask ci | bench | validate`.
//!
//! - `ci`: what `.ci/run` does (tests, fmt, clippy, the hdf5 feature if the system library is there, the
//!   README's main command).
//! - `bench`: release runs of the shipped examples on 1 and 2 threads; writes BENCH.md.
//! - `validate`: the validation cases at full resolution (the `validation` tests in release mode), with
//!   the output kept in validation/REPORT.md.

use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};
use std::time::Instant;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .map(Path::to_path_buf)
        .unwrap_or_default()
}

fn cargo(args: &[&str]) -> Result<String, String> {
    let (text, ok) = cargo_output(args)?;
    if ok {
        Ok(text)
    } else {
        Err(format!("cargo {} failed", args.join(" ")))
    }
}

/// Runs cargo; returns its output and whether it succeeded.
fn cargo_output(args: &[&str]) -> Result<(String, bool), String> {
    eprintln!("$ cargo {}", args.join(" "));
    let out = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
        .args(args)
        .current_dir(root())
        .output()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    eprint!("{text}");
    Ok((text, out.status.success()))
}

fn ci() -> Result<(), String> {
    let status = Command::new("bash")
        .arg(".ci/run")
        .current_dir(root())
        .status()
        .map_err(|e| format!("cannot run .ci/run: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(".ci/run failed".into())
    }
}

fn bench() -> Result<(), String> {
    cargo(&["build", "--release", "--bin", "sph"])?;
    let sph = root().join("target/release/sph");
    let cases = [
        "examples/sod_shock_tube.json",
        "examples/dam_break_2d.json",
        "examples/still_water.json",
    ];
    let mut rows = Vec::new();
    for case in cases {
        for threads in ["1", "2"] {
            let out = std::env::temp_dir().join(format!("sph-bench-{}", std::process::id()));
            let t0 = Instant::now();
            let status = Command::new(&sph)
                .args(["run", case, "-q", "--overwrite", "--threads", threads, "-o"])
                .arg(&out)
                .current_dir(root())
                .status()
                .map_err(|e| e.to_string())?;
            if !status.success() {
                return Err(format!("{case} failed"));
            }
            let wall = t0.elapsed().as_secs_f64();
            let summary =
                std::fs::read_to_string(out.join("summary.json")).map_err(|e| e.to_string())?;
            let field = |key: &str| -> String {
                summary
                    .lines()
                    .find(|l| l.trim_start().starts_with(&format!("\"{key}\"")))
                    .and_then(|l| l.split(':').nth(1))
                    .map(|v| v.trim().trim_end_matches(',').to_string())
                    .unwrap_or_default()
            };
            rows.push(format!(
                "| {case} | {} | {threads} | {} | {} | {wall:.2} |",
                field("particles"),
                field("steps"),
                field("particle_steps_per_second")
                    .split('.')
                    .next()
                    .unwrap_or("")
            ));
            let _ = std::fs::remove_dir_all(&out);
        }
    }
    let mut md = String::from(
        "# Benchmarks\n\nWritten by `cargo xtask bench` (release build, output included).\n\n",
    );
    md.push_str("| case | particles | threads | steps | particle-steps/s | wall s |\n|---|---|---|---|---|---|\n");
    for r in rows {
        md.push_str(&r);
        md.push('\n');
    }
    std::fs::write(root().join("BENCH.md"), &md).map_err(|e| e.to_string())?;
    print!("{md}");
    Ok(())
}

fn validate() -> Result<(), String> {
    // the free-surface cases at twice the CI resolution (Sod runs at the reference resolution in CI already)
    std::env::set_var("SPH_VALIDATE_FULL", "1");
    // the report is written whether or not every criterion holds; the failures are listed in it
    let (text, passed) = cargo_output(&[
        "test",
        "--release",
        "--no-fail-fast",
        "--test",
        "sod_shock_tube",
        "--test",
        "free_surface_flows",
        "--test",
        "taylor_bar",
        "--test",
        "oscillating_plate",
        "--",
        "--nocapture",
    ])?;
    let dir = root().join("validation");
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let failed: Vec<&str> = text
        .lines()
        .filter(|l| l.starts_with("test ") && l.ends_with("FAILED"))
        .collect();
    let measured: Vec<&str> = text
        .lines()
        .filter(|l| {
            l.starts_with("Sod")
                || l.starts_with("T =")
                || l.starts_with("worst")
                || l.starts_with("still")
                || l.starts_with("Taylor bar")
                || l.starts_with("oscillating plate")
        })
        .collect();
    let report = format!(
        "# Validation report\n\nWritten by `cargo xtask validate`. References and pass criteria: the project's \
         validation notes (Sod: Toro's exact solution; dam break: Koshizuka & Oka 1996, Martin & Moyce 1952; \
         still water: p = ρ0 g (H − y); oscillating plate: thin-plate theory, Gray, Monaghan & Swift 2001; \
         Taylor bar: Johnson & Cook 1983, Lf = 16.21 mm, Df = 13.56 mm).\n\n```text\n{}\n```\n\n{}\n",
        measured.join("\n"),
        if failed.is_empty() {
            "Every criterion asserted at this resolution holds.".to_string()
        } else {
            format!(
                "Criteria not met at this resolution:\n\n{}",
                failed
                    .iter()
                    .map(|l| format!("- `{l}`"))
                    .collect::<Vec<_>>()
                    .join("\n")
            )
        }
    );
    std::fs::write(dir.join("REPORT.md"), report).map_err(|e| e.to_string())?;
    println!("wrote validation/REPORT.md");
    if passed {
        Ok(())
    } else {
        Err("some validation criteria are not met (listed in validation/REPORT.md)".into())
    }
}

fn main() -> ExitCode {
    let task = std::env::args().nth(1).unwrap_or_default();
    let result = match task.as_str() {
        "ci" => ci(),
        "bench" => bench(),
        "validate" => validate(),
        _ => Err("usage: cargo xtask ci | bench | validate".into()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}
