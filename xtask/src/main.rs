//! Developer tasks: `cargo xtask ci | bench | validate | fuzz [--minutes N] | soak [--steps N] |
//! fingerprint [-o FILE]`.
//!
//! - `ci`: what `.ci/run` does (tests, fmt, clippy, the hdf5 feature if the system library is there, the
//!   README's main command).
//! - `bench`: release runs of the shipped examples on 1 and 2 threads; writes BENCH.md. `bench --peers`:
//!   PySPH 1.0b2's dam break beside sph's (installed into `target/peers/` when missing; `peers.rs`).
//! - `validate`: the validation cases at full resolution (the `validation` tests in release mode), with
//!   the output kept in validation/REPORT.md.
//! - `fuzz`: rounds of the seeded mutation test of the readers (keyword decks, VTK files, case files) with
//!   new seeds, for N minutes (default 10); a panicking input is minimised into `target/fuzz-failures/`.
//! - `soak`: a small water tank for N steps (default 10⁵) in a release build: the process's resident
//!   memory must not grow and the total energy must stay bounded.
//! - `fingerprint`: digests of every file the shipped examples write and of the benchmark cases' states,
//!   to compare before and after a change that should move no bit (`fingerprint.rs`).

mod bench;
mod fingerprint;
mod peers;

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

/// Builds the release binary and the throughput example the bench and the fingerprint run.
fn build_release() -> Result<String, String> {
    cargo(&[
        "build",
        "--release",
        "--bin",
        "sph",
        "--example",
        "throughput",
    ])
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
        "--test",
        "blasts",
        "--test",
        "riemann_problems",
        "--test",
        "axisymmetric",
        "--test",
        "channel_flows",
        "--test",
        "periodic",
        "--test",
        "spinning_cylinder",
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
                || l.starts_with("Sedov")
                || l.starts_with("Toro")
                || l.starts_with("axisymmetric Taylor")
                || l.starts_with("Noh")
                || l.starts_with("Poiseuille")
                || l.starts_with("Couette")
                || l.starts_with("shear wave")
        })
        .collect();
    let report = format!(
        "# Validation report\n\nWritten by `cargo xtask validate`. References and pass criteria: the project's \
         validation notes (Sod: Toro's exact solution; dam break: Koshizuka & Oka 1996, Martin & Moyce 1952; \
         still water: p = ρ0 g (H − y); oscillating plate: thin-plate theory, Gray, Monaghan & Swift 2001; \
         Taylor bar: Johnson & Cook 1983, Lf = 16.21 mm, Df = 13.56 mm; Sedov–Taylor blast: \
         the self-similar solution; Toro's five Riemann problems: the exact solution; the axisymmetric Taylor bar: \
         the same model on a converged finite-element mesh; Noh's cylindrical implosion: Noh 1987; \
         Poiseuille and Couette flow: Morris, Fox & Zhu 1997; the shear wave: exp(−ν k² t)).\n\n```text\n{}\n```\n\n{}\n",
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

/// The value after `--name` on the command line, or `default`.
fn option(name: &str, default: f64) -> Result<f64, String> {
    let args: Vec<String> = std::env::args().collect();
    match args.iter().position(|a| a == name) {
        None => Ok(default),
        Some(k) => args
            .get(k + 1)
            .and_then(|v| v.parse::<f64>().ok())
            .filter(|v| v.is_finite() && *v > 0.0)
            .ok_or_else(|| format!("{name}: expected a positive number")),
    }
}

fn fuzz() -> Result<(), String> {
    let minutes = option("--minutes", 10.0)?;
    let deadline = Instant::now() + std::time::Duration::from_secs_f64(minutes * 60.0);
    cargo(&[
        "test",
        "--release",
        "-p",
        "sph-prepost",
        "--test",
        "malformed",
        "--no-run",
    ])?;
    let (mut rounds, mut inputs) = (0u64, 0u64);
    while Instant::now() < deadline {
        rounds += 1;
        let seed = 1_000_000 * rounds;
        let out = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
            .args([
                "test",
                "-q",
                "--release",
                "-p",
                "sph-prepost",
                "--test",
                "malformed",
                "mutated_reference_files_never_panic",
                "--",
                "--nocapture",
            ])
            .env("SPH_FUZZ_SEED", seed.to_string())
            .env("SPH_FUZZ_SCALE", "10")
            .current_dir(root())
            .output()
            .map_err(|e| format!("cannot run cargo: {e}"))?;
        let text = String::from_utf8_lossy(&out.stdout).into_owned()
            + &String::from_utf8_lossy(&out.stderr);
        if !out.status.success() {
            eprint!("{text}");
            return Err(format!(
                "round {rounds} (SPH_FUZZ_SEED={seed}, SPH_FUZZ_SCALE=10) failed; a panicking input is \
                 minimised in target/fuzz-failures/ — add it to crates/sph-prepost/tests/regressions/"
            ));
        }
        let n: u64 = text
            .lines()
            .find_map(|l| {
                l.split(" mutated files")
                    .next()
                    .filter(|_| l.contains(" mutated files"))
            })
            .and_then(|v| v.trim().parse().ok())
            .unwrap_or(0);
        inputs += n;
        eprintln!("round {rounds}: {n} mutated inputs, none panicked");
    }
    println!("fuzz: {rounds} rounds, {inputs} mutated inputs in {minutes} minutes, none panicked");
    Ok(())
}

/// Resident memory of a process in kB (Linux), if it can be read.
fn rss_kb(pid: u32) -> Option<u64> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    status
        .lines()
        .find(|l| l.starts_with("VmRSS:"))?
        .split_whitespace()
        .nth(1)?
        .parse()
        .ok()
}

fn soak() -> Result<(), String> {
    let steps = option("--steps", 1e5)? as u64;
    cargo(&["build", "--release", "--bin", "sph"])?;
    let dir = root().join("target/soak");
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let case = dir.join("tank.json");
    // water sloshing in a closed tank (200 particles), gravity, Monaghan viscosity: the energy can only
    // fall; memory must stay flat over the whole run
    std::fs::write(
        &case,
        format!(
            r#"{{ "schema_version": 1, "title": "soak: water sloshing in a tank",
  "control": {{ "idim": 2, "end_time": 1e3, "end_cycle": {steps}, "gravity": [0.0, -9.81],
    "viscosity": {{ "alpha": 0.1, "beta": 0.0 }} }},
  "parts": [ {{ "id": 1, "geometry": {{ "box": {{ "min": [0.0, 0.0], "max": [0.25, 0.5], "spacing": 0.025 }} }},
    "material": {{ "model": "null", "ro": 1000.0 }}, "eos": {{ "model": "murnaghan", "gamma": 7.0, "c0": 25.0 }} }} ],
  "boundaries": [
    {{ "symmetry_plane": {{ "tail": [0.0, 0.0], "head": [1.0, 0.0] }} }},
    {{ "symmetry_plane": {{ "tail": [0.0, 0.0], "head": [0.0, 1.0] }} }},
    {{ "symmetry_plane": {{ "tail": [1.0, 0.0], "head": [0.0, 0.0] }} }} ],
  "output": {{ "interval": 1e3, "history_interval": 0.05, "checkpoint_steps": {} }} }}"#,
            steps / 4
        ),
    )
    .map_err(|e| e.to_string())?;
    let out = dir.join("run");
    let t0 = Instant::now();
    let mut child = Command::new(root().join("target/release/sph"))
        .args(["run", "-q", "--overwrite", "--threads", "1", "-o"])
        .arg(&out)
        .arg(&case)
        .spawn()
        .map_err(|e| format!("cannot start sph: {e}"))?;
    let mut samples: Vec<(f64, u64)> = Vec::new();
    let status = loop {
        if let Some(s) = child.try_wait().map_err(|e| e.to_string())? {
            break s;
        }
        if let Some(kb) = rss_kb(child.id()) {
            samples.push((t0.elapsed().as_secs_f64(), kb));
        }
        std::thread::sleep(std::time::Duration::from_millis(200));
    };
    let wall = t0.elapsed().as_secs_f64();
    if !status.success() {
        return Err(format!("the soak run failed ({status})"));
    }
    // memory: the largest resident size of the last half against the one at a tenth of the run
    let at = |f: f64| {
        samples
            .iter()
            .find(|(t, _)| *t >= f * wall)
            .map(|s| s.1)
            .unwrap_or(0)
    };
    let early = at(0.1);
    let late = samples
        .iter()
        .filter(|(t, _)| *t >= 0.5 * wall)
        .map(|s| s.1)
        .max()
        .unwrap_or(0);
    // energy: history.csv's total against its start
    let history = std::fs::read_to_string(out.join("history.csv")).map_err(|e| e.to_string())?;
    let rows: Vec<Vec<f64>> = history
        .lines()
        .skip(1)
        .map(|l| l.split(',').filter_map(|v| v.parse().ok()).collect())
        .collect();
    let total: Vec<f64> = rows.iter().filter_map(|r| r.get(6).copied()).collect();
    let step_count = rows.last().and_then(|r| r.get(1)).copied().unwrap_or(0.0);
    let e0 = total.first().copied().unwrap_or(0.0);
    let scale = rows
        .iter()
        .map(|r| r[3].abs() + r[4].abs() + r[5].abs())
        .fold(0.0, f64::max);
    let e_max = total.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    let e_end = total.last().copied().unwrap_or(0.0);
    let growth = (e_max - e0) / scale.max(1e-300);
    println!(
        "soak: {step_count} steps of 200 particles in {wall:.1} s; resident memory {early} kB at 10 % of the \
         run, at most {late} kB in its second half ({} samples); total energy {e0:.6e} → {e_end:.6e}, \
         at most {growth:+.2e} of the energy scale above the start",
        samples.len()
    );
    if step_count as u64 != steps {
        return Err(format!("the run took {step_count} steps, not {steps}"));
    }
    if early > 0 && late > early + early / 20 + 1024 {
        return Err(format!("memory grew from {early} kB to {late} kB"));
    }
    // bounded, not conserved: a weakly compressible fluid at rest against ghost walls slowly gains
    // internal energy (its density creeps up at the walls); measured 0.9 % of the scale in 10⁵ steps
    if !total.iter().all(|e| e.is_finite()) || growth > 2e-2 {
        return Err(format!("the energy grew by {growth:e} of its scale"));
    }
    Ok(())
}

fn main() -> ExitCode {
    let task = std::env::args().nth(1).unwrap_or_default();
    let result = match task.as_str() {
        "ci" => ci(),
        "bench" => bench::bench(),
        "validate" => validate(),
        "fuzz" => fuzz(),
        "soak" => soak(),
        "fingerprint" => fingerprint::fingerprint(),
        _ => Err("usage: cargo xtask ci | bench [--large | --peers] | validate | fuzz [--minutes N] | soak [--steps N] | fingerprint [-o FILE]".into()),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("xtask: {e}");
            ExitCode::FAILURE
        }
    }
}
