//! `cargo xtask bench --peers`: PySPH 1.0b2's 2-D dam break beside sph's on one thread each, to the same
//! physical time, interleaved, the fastest of three rounds; the table goes into `benches/peers.md`, which
//! BENCH.md shows before its log. PySPH is installed, pinned, into a venv under `target/peers/` the first
//! time (numpy, Cython, …, then PySPH itself built against them, a few minutes).

use std::path::{Path, PathBuf};
use std::process::Command;

use crate::bench::{json_field, machine};
use crate::{build_release, root};

/// What PySPH is built with (the versions it was first measured with), then PySPH.
const PINS: &[&str] = &[
    "setuptools==65.5.0",
    "wheel==0.48.0",
    "numpy==2.4.6",
    "cython==3.3.2",
    "mako==1.4.3",
    "cyarray==1.2",
    "compyle==0.9.1",
    "pytools==2026.1.1",
    "beaker==1.14.1",
    "meshio==5.3.5",
];
const PEER: &str = "pysph==1.0b2";
const ROUNDS: usize = 3;

/// One run: the solve's wall time, its steps, the fluid particles and the front (largest x of the fluid).
#[derive(Debug, Clone, Copy)]
struct Timing {
    wall: f64,
    steps: f64,
    particles: f64,
    front: f64,
}

fn run(cmd: &mut Command, what: &str) -> Result<String, String> {
    let out = cmd
        .output()
        .map_err(|e| format!("cannot run {what}: {e}"))?;
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    if out.status.success() {
        Ok(text)
    } else {
        Err(format!(
            "{what} failed:\n{text}{}",
            String::from_utf8_lossy(&out.stderr)
        ))
    }
}

/// The venv's python with PySPH in it, installed first if it is not.
fn pysph() -> Result<PathBuf, String> {
    let venv = root().join("target/peers/pysph");
    let python = venv.join("bin/python");
    let ready = Command::new(&python)
        .args(["-c", "import pysph, meshio"])
        .output()
        .is_ok_and(|o| o.status.success());
    if !ready {
        eprintln!("installing {PEER} into {}", venv.display());
        run(
            Command::new("python3").arg("-m").arg("venv").arg(&venv),
            "python3 -m venv",
        )?;
        run(
            Command::new(&python)
                .args(["-m", "pip", "install", "-q"])
                .args(PINS),
            "pip install (PySPH's build dependencies)",
        )?;
        run(
            Command::new(&python).args([
                "-m",
                "pip",
                "install",
                "-q",
                "--no-build-isolation",
                PEER,
            ]),
            "pip install pysph",
        )?;
    }
    Ok(python)
}

/// PySPH's run, in `dir` (where it keeps its output folder), on one thread.
fn run_pysph(python: &Path, dir: &Path) -> Result<Timing, String> {
    let script = root().join("xtask/peers/pysph_dam_break.py");
    let text = run(
        Command::new(python)
            .arg(&script)
            .args(["--tf", "0.14", "--disable-output", "-q"])
            .env("OMP_NUM_THREADS", "1")
            .current_dir(dir),
        "PySPH's dam break",
    )?;
    let line = text.lines().last().unwrap_or("");
    Ok(Timing {
        wall: json_field(line, "wall_seconds"),
        steps: json_field(line, "steps"),
        particles: json_field(line, "particles"),
        front: json_field(line, "front"),
    })
}

/// sph's run of the same column, on one thread; its front read from the last frame with meshio.
fn run_sph(python: &Path, dir: &Path) -> Result<Timing, String> {
    let case = root().join("xtask/peers/dam_break_sph.json");
    let out = dir.join("sph");
    run(
        Command::new(root().join("target/release/sph"))
            .arg("run")
            .arg(&case)
            .args(["-q", "--overwrite", "--threads", "1", "-o"])
            .arg(&out),
        "sph's dam break",
    )?;
    let summary = std::fs::read_to_string(out.join("summary.json"))
        .map_err(|e| format!("{}: {e}", out.join("summary.json").display()))?;
    let one_line = summary.replace('\n', " ");
    let frame = out.join("particles_00001.vtu");
    let front = run(
        Command::new(python)
            .args([
                "-c",
                "import sys, meshio; print(meshio.read(sys.argv[1]).points[:, 0].max())",
            ])
            .arg(&frame),
        "meshio on sph's last frame",
    )?;
    Ok(Timing {
        wall: json_field(&one_line, "wall_seconds"),
        steps: json_field(&one_line, "steps"),
        particles: json_field(&one_line, "particles"),
        front: front.trim().parse().unwrap_or(f64::NAN),
    })
}

/// The section of BENCH.md from the fastest runs of each code.
fn section(pysph: &Timing, sph: &Timing) -> String {
    let rate = |t: &Timing| t.particles * t.steps / t.wall;
    let date = run(Command::new("date").arg("-u").arg("+%F"), "date").unwrap_or_default();
    let row = |name: &str, t: &Timing| {
        format!(
            "| {name} | {:.0} | {:.0} | {:.1} | {:.3e} | {:.2}× | {:.2}× | {:.3} |",
            t.particles,
            t.steps,
            t.wall,
            rate(t),
            rate(t) / rate(pysph),
            pysph.wall / t.wall,
            t.front
        )
    };
    format!(
        "## Side by side with PySPH (`cargo xtask bench --peers`)\n\n\
         Written on {} on {}. PySPH 1.0b2's weakly compressible 2-D dam break \
         (`xtask/peers/pysph_dam_break.py`: 1 × 2 m column in a 4 m tank, dx 0.01, h = 1.3 dx evolved with \
         the density, Tait γ = 7, c₀ = 62.64 m/s, α = 0.1, Wendland quintic, PEC at CFL 0.3, four layers of \
         wall particles) and the same column in sph (`xtask/peers/dam_break_sph.json`: CSLH 1.3, `h_law` \
         \"density\", symmetry-plane walls, the same EOS, c₀, α and TSSFAC), both to t = 0.14 s on one \
         thread (`OMP_NUM_THREADS=1`, `--threads 1`), interleaved, the fastest of {ROUNDS} rounds. Wall: the \
         solve (PySPH's compilation and set-up left out, sph's `wall_seconds`), list rebuilds included. \
         Per step: fluid particle-steps/s against PySPH's; time to solution: PySPH's wall over the code's.\n\n\
         | code | fluid particles | steps | wall s | fluid particle-steps/s | per step | time to solution | front at 0.14 s (m) |\n\
         |---|---|---|---|---|---|---|---|\n{}\n{}\n\n",
        date.trim(),
        machine(),
        row("PySPH 1.0b2", pysph),
        row("sph", sph)
    )
}

pub fn peers() -> Result<(), String> {
    build_release()?;
    let python = pysph()?;
    let dir = root().join("target/peers/runs");
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let fastest = |best: Option<Timing>, t: Timing| match best {
        Some(b) if b.wall <= t.wall => Some(b),
        _ => Some(t),
    };
    let (mut best_pysph, mut best_sph) = (None, None);
    for round in 1..=ROUNDS {
        let p = run_pysph(&python, &dir)?;
        let s = run_sph(&python, &dir)?;
        eprintln!(
            "round {round}: PySPH {:.1} s ({} steps), sph {:.1} s ({} steps)",
            p.wall, p.steps, s.wall, s.steps
        );
        best_pysph = fastest(best_pysph, p);
        best_sph = fastest(best_sph, s);
    }
    let (Some(p), Some(s)) = (best_pysph, best_sph) else {
        return Err("no rounds".into());
    };
    let text = section(&p, &s);
    std::fs::write(root().join("benches/peers.md"), &text).map_err(|e| e.to_string())?;
    // into BENCH.md as it stands, before its log (a later `cargo xtask bench` puts it there again)
    let path = root().join("BENCH.md");
    let md = std::fs::read_to_string(&path).map_err(|e| e.to_string())?;
    let md = match md.find("## Side by side with PySPH") {
        Some(a) => {
            let b = md[a..].find("\n## ").map_or(md.len(), |k| a + k + 1);
            format!("{}{text}{}", &md[..a], &md[b..])
        }
        None => match md.find("## Log") {
            Some(k) => format!("{}{text}{}", &md[..k], &md[k..]),
            None => format!("{md}\n{text}"),
        },
    };
    std::fs::write(&path, md).map_err(|e| e.to_string())?;
    eprintln!("{text}");
    Ok(())
}
