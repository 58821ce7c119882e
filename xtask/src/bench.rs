//! `cargo xtask bench [--large]`: the benchmark cases one per process on 1 and 2 threads, the shipped
//! examples' whole runs, and BENCH.md written from them with the targets first.

use std::path::Path;
use std::process::Command;
use std::time::Instant;

use crate::{build_release, root};

/// One line of the throughput example's output: the value of `key`.
pub(crate) fn json_field(line: &str, key: &str) -> f64 {
    line.split(&format!("\"{key}\":"))
        .nth(1)
        .and_then(|r| r.split([',', '}']).next())
        .and_then(|v| v.trim().trim_matches('"').parse().ok())
        .unwrap_or(f64::NAN)
}

/// The groups of `Simulation::memory`, in its order.
const MEMORY_GROUPS: [&str; 11] = [
    "particles",
    "neighbour lists",
    "neighbour search",
    "rates",
    "stress rates",
    "gradients",
    "pair inputs",
    "half step",
    "saved step",
    "list positions",
    "ghosts and order",
];

/// A row of the memory table from a `throughput` JSON line.
fn memory_row(case: &str, line: &str) -> String {
    let f = |k: &str| json_field(line, k);
    // the groups from the `used` object (its "particles" is a group, not the particle count)
    let used = line.split("\"used\":").nth(1).unwrap_or("");
    let groups: Vec<String> = MEMORY_GROUPS
        .iter()
        .map(|g| format!("{:.0}", json_field(used, g)))
        .collect();
    format!(
        "| {case} | {} | {:.0} | {:.0} | {} |",
        f("particles"),
        f("bytes_per_particle"),
        f("used_total"),
        groups.join(" | ")
    )
}

pub(crate) fn machine() -> String {
    let cpu = std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("model name"))
                .and_then(|l| l.split(':').nth(1))
                .map(|v| v.trim().to_string())
        })
        .unwrap_or_else(|| "unknown CPU".into());
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let mem = std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("MemTotal"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|v| v.parse::<f64>().ok())
        })
        .map_or(String::new(), |kb| format!(", {:.0} GiB", kb / 1048576.0));
    format!("{cpu}, {cores} logical cores{mem}")
}

/// Rounds of the bench's runs below 10⁶ particles and of its whole runs; each line is the fastest of its
/// case's.
const REPEATS: usize = 3;

/// The reference column of the solids' lines.
const SOLID_TARGETS: &str = "target ≥ 5e5 at 10⁵; ≤ 600 B/particle at 10⁶";

/// One timed run of the benchmark: case, variant ("" or "+rebuild"), particles asked for, threads.
type Run<'a> = (&'a str, &'a str, usize, &'a str);

/// The issue's targets against the measured lines (`lines[k]` is the fastest JSON line of `runs[k]`): a
/// table of what each asks, what was measured and whether it is met; `large`: the 10⁶ runs were made.
fn targets(runs: &[Run], lines: &[Option<String>], large: bool) -> String {
    let line = |case: &str, variant: &str, n: usize, threads: &str| {
        runs.iter()
            .zip(lines)
            .find(|((c, v, m, t), _)| *c == case && *v == variant && *m == n && *t == threads)
            .and_then(|(_, l)| l.as_deref())
    };
    let speed = |l: &str| json_field(l, "particle_steps_per_second");
    let mut rows = Vec::new();
    let mut row = |what: String, measured: String, met: Option<bool>| {
        let verdict = match met {
            Some(true) => "met",
            Some(false) => "**not met**",
            None => "not measured (`--large`)",
        };
        rows.push(format!("| {what} | {measured} | {verdict} |"));
    };
    // speed targets, 1 thread: (case, sizes, at least)
    let speeds: [(&str, &[usize], f64, &str); 5] = [
        (
            "fluid3d",
            &[100_000, 1_000_000],
            1.5e6,
            "3-D fluid block at 10⁵ and 10⁶",
        ),
        (
            "dambreak2d",
            &[20_000],
            6.4e6,
            "2-D dam break, 20,000 particles (5 × PySPH's 1.28e6)",
        ),
        (
            "taylor3d_iform0",
            &[100_000],
            5e5,
            "Taylor bar, IFORM 0, at 10⁵",
        ),
        (
            "taylor3d_iform1",
            &[100_000],
            5e5,
            "Taylor bar, IFORM 1, at 10⁵",
        ),
        (
            "taylor3d_jc",
            &[100_000],
            5e5,
            "Johnson–Cook Taylor bar at 10⁵",
        ),
    ];
    for (case, sizes, least, what) in speeds {
        let found: Vec<f64> = sizes
            .iter()
            .filter_map(|&n| line(case, "", n, "1").map(speed))
            .collect();
        let measured: Vec<String> = found.iter().map(|v| format!("{v:.3e}")).collect();
        let met = (found.len() == sizes.len()).then(|| found.iter().all(|&v| v >= least));
        row(
            format!("{what}: ≥ {least:.1e} particle-steps/s, 1 thread (`{case}`)"),
            measured.join(" / "),
            met,
        );
    }
    // 2 threads never slower than 1, on every case and size
    let mut ups = Vec::new();
    for &(case, variant, n, threads) in runs {
        if threads == "2" {
            if let (Some(one), Some(two)) =
                (line(case, variant, n, "1"), line(case, variant, n, "2"))
            {
                ups.push((speed(two) / speed(one), format!("{case}{variant} {n}")));
            }
        }
    }
    ups.sort_by(|a, b| a.0.total_cmp(&b.0));
    if let (Some(low), Some(high)) = (ups.first(), ups.last()) {
        row(
            "2 threads never slower than 1 (speed-up of every case and size)".into(),
            format!("{:.2}× ({}) to {:.2}× ({})", low.0, low.1, high.0, high.1),
            Some(low.0 >= 1.0),
        );
    }
    // scaling: the dearest particle-step of a case against its cheapest, 10⁴ to 10⁶
    let mut worst: Option<(f64, &str)> = None;
    for case in [
        "fluid3d",
        "taylor3d_iform0",
        "taylor3d_iform1",
        "taylor3d_jc",
    ] {
        let found: Vec<f64> = [10_000, 100_000, 1_000_000]
            .iter()
            .filter_map(|&n| line(case, "", n, "1").map(speed))
            .collect();
        if found.len() == 3 {
            let most = found.iter().cloned().fold(f64::MIN, f64::max);
            let least = found.iter().cloned().fold(f64::MAX, f64::min);
            if worst.is_none_or(|w| most / least > w.0) {
                worst = Some((most / least, case));
            }
        }
    }
    row(
        "Cost per particle-step within 1.3× from 10⁴ to 10⁶ (the widest spread of a case)".into(),
        worst.map_or(String::new(), |(r, case)| format!("{r:.2}× ({case})")),
        worst.map(|(r, _)| r <= 1.3),
    );
    // memory of the solids at 10⁶
    let mut most: Option<(f64, &str)> = None;
    for case in ["taylor3d_iform0", "taylor3d_iform1", "taylor3d_jc"] {
        if let Some(l) = line(case, "", 1_000_000, "1") {
            let b = json_field(l, "bytes_per_particle");
            if most.is_none_or(|m| b > m.0) {
                most = Some((b, case));
            }
        }
    }
    row(
        "≤ 600 bytes per particle for 3-D solids at 10⁶ (peak RSS / N, the largest)".into(),
        most.map_or(String::new(), |(b, case)| format!("{b:.0} ({case})")),
        if large {
            most.map(|(b, _)| b <= 600.0)
        } else {
            None
        },
    );
    // allocations in the timed steps, every line
    let allocated: f64 = lines
        .iter()
        .flatten()
        .map(|l| json_field(l, "allocations_per_step"))
        .fold(0.0, f64::max);
    row(
        "No allocation in a time step after the first (the most per step of any line)".into(),
        format!("{allocated:.2}"),
        Some(allocated == 0.0),
    );
    format!(
        "## Targets\n\nThe targets of the performance issue against the lines below.\n\n\
         | target | measured | |\n|---|---|---|\n{}\n\n",
        rows.join("\n")
    )
}

pub fn bench() -> Result<(), String> {
    if std::env::args().any(|a| a == "--peers") {
        return crate::peers::peers();
    }
    let large = std::env::args().any(|a| a == "--large");
    build_release()?;
    let exe = root().join("target/release/examples/throughput");
    // (case, sizes, what it is compared with)
    let mut sizes = vec![10_000usize, 100_000];
    // the solids' speed target is set at 10⁵ particles, their memory target at 10⁶ (and 10⁴ for the
    // scaling target)
    let mut solid_sizes = vec![10_000usize, 100_000];
    if large {
        sizes.push(1_000_000);
        solid_sizes.push(1_000_000);
    }
    let cases: Vec<(&str, Vec<usize>, &str)> = vec![
        ("fluid3d", sizes.clone(), "target ≥ 1.5e6 (1 thread)"),
        (
            "dambreak2d",
            vec![20_000],
            "PySPH 1.0b2: 1.28e6; target ≥ 6.4e6",
        ),
        ("taylor3d_iform0", solid_sizes.clone(), SOLID_TARGETS),
        ("taylor3d_iform1", solid_sizes.clone(), SOLID_TARGETS),
        ("taylor3d_jc", solid_sizes, SOLID_TARGETS),
    ];
    // every run (case, variant, size, threads), in the tables' order
    let mut runs_of = Vec::new();
    for (case, ns, reference) in &cases {
        for &n in ns {
            // with the lists' skin on 1 and 2 threads, and on 1 thread with lists rebuilt every step (the
            // timed steps start near rest, where the lists are rarely rebuilt: the second line bounds a
            // developed flow's neighbour cost)
            for (threads, variant) in [("1", ""), ("2", ""), ("1", "+rebuild")] {
                runs_of.push((*case, variant, n, threads, *reference));
            }
        }
    }
    let best = step_rounds(&exe, &runs_of)?;
    let (rows, memory, scaling) = step_tables(&cases, &runs_of, &best);
    let runs = whole_runs()?;
    let best_lines = best;
    let mut md = format!(
        "# Benchmarks\n\nWritten by `cargo xtask bench{}` on {} (release build). Compare the 1-thread \
         lines: the two vCPUs of this machine class share one core's throughput unevenly, so the second \
         thread is a bonus whose size varies from run to run.\n\n\
         ## Time steps (no output)\n\nThe cases of `benches/common/mod.rs`: a 3-D water column in a tank \
         (IFORM 0, CSLH 1.2, variable h, Monaghan viscosity, four symmetry planes with ghosts), PySPH's 2-D dam \
         break (h = 1.3 dx), a `*MAT_PLASTIC_KINEMATIC` Taylor bar at 300 m/s on a rigid wall (IFORM 0 and 1), \
         the Johnson–Cook copper bar of `examples/taylor_bar_copper.json` whole (IFORM 0). \
         Counted: every phase of a step (neighbour search, ghosts, interactions, integration, checks, \
         diagnostics) after two warm-up steps. Each line is the fastest of {REPEATS} rounds of all the runs \
         below 10⁶ particles (at 10⁶, whose runs are long, two rounds of the 1-thread lines and one of the \
         others), so that a slow spell of the host does not fall on one size only. Bytes per particle: the process's peak resident memory over the \
         particle count (at 10⁴ particles the program itself dominates). Allocations per step: heap \
         allocations and reallocations counted by the benchmark binary's global allocator (`stats_alloc`) \
         over the timed steps. The buffers are reused from step to step, and one that a step must grow (more \
         neighbours, cells or ghosts than ever before: a body that compresses or spreads) is given room to grow \
         by half as much again or more (twice for the lists and the ghosts), so the steps after it allocate \
         nothing until it has (`tests/allocations.rs` counts the steps of these cases at a few thousand \
         particles). List \
         builds per step: the neighbour lists carry a skin of a tenth of the support and are rebuilt only when a \
         particle has moved (or its h grown) by more than the skin allows, and refined to the exact pairs at \
         every step; the timed steps start near rest, so the `+rebuild` lines (skin 0, lists built at every \
         step) bound the cost in a developed flow.\n\n",
        if large { " --large" } else { "" },
        machine()
    );
    md.push_str("| case | particles | threads | steps | particle-steps/s | pairs/s | bytes/particle | allocations/step | list builds/step | % neighbours / interactions / update / EOS+ghosts | reference |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
    for r in rows {
        md.push_str(&r);
        md.push('\n');
    }
    md.push_str(
        "\n## Scaling (1 thread)\n\nThe cost of a particle-step at each size against its cost at the case's \
         largest (target: within 1.3× from 10⁴ to 10⁶ particles).\n\n\
         | case | particles | particle-steps/s | cost against the largest size |\n|---|---|---|---|\n",
    );
    for (case, points) in &scaling {
        let largest = points.last().map_or(f64::NAN, |p| p.1);
        for (n, speed) in points {
            md.push_str(&format!(
                "| {case} | {n} | {speed:.3e} | {:.2}× |\n",
                largest / speed
            ));
        }
    }
    md.push_str(&format!(
        "\n## Where the memory goes (1 thread, bytes per particle)\n\nHeap bytes each group of buffers \
         uses after the timed steps (`Simulation::memory`: lengths, ghosts included), against the peak \
         resident memory (which also counts the set-up, the program and the allocator's slack), at each \
         case's largest size (with `--large` 10⁶ for the solids too, where their memory target is set).\n\n\
         | case | particles | peak RSS | in use | {} |\n|---|---|---|---|{}\n",
        MEMORY_GROUPS.join(" | "),
        "---|".repeat(MEMORY_GROUPS.len())
    ));
    for r in memory {
        md.push_str(&r);
        md.push('\n');
    }
    md.push_str(&format!("\n## Whole runs of shipped examples (output included)\n\n`sph run CASE --threads N`, wall time, the fastest of {REPEATS} interleaved rounds.\n\n"));
    md.push_str("| case | particles | threads | steps | particle-steps/s | wall s |\n|---|---|---|---|---|---|\n");
    for r in runs {
        md.push_str(&r);
        md.push('\n');
    }
    // the side-by-side runs of `--peers`, as last measured, then the log
    md.push_str(&std::fs::read_to_string(root().join("benches/peers.md")).unwrap_or_default());
    md.push_str(&std::fs::read_to_string(root().join("benches/log.md")).unwrap_or_default());
    // the targets first, with what limits those not met
    let plain: Vec<Run> = runs_of
        .iter()
        .map(|&(case, variant, n, threads, _)| (case, variant, n, threads))
        .collect();
    let mut head = targets(&plain, &best_lines, large);
    head.push_str(&std::fs::read_to_string(root().join("benches/limits.md")).unwrap_or_default());
    head.push('\n');
    let md = match md.find("## Time steps") {
        Some(k) => format!("{}{head}{}", &md[..k], &md[k..]),
        None => md,
    };
    std::fs::write(root().join("BENCH.md"), &md).map_err(|e| e.to_string())?;
    print!("{md}");
    Ok(())
}

/// One bench run: the case, its variant, the particles, the threads and what it is compared with.
type Planned<'a> = (&'a str, &'a str, usize, &'a str, &'a str);

/// The fastest line of each run over REPEATS rounds of all of them (one round at 10⁶, whose runs are
/// long): this host's speed wanders by 15–25 % over minutes, and rounds interleave the sizes so that a slow
/// spell does not fall on one of them only.
fn step_rounds(exe: &Path, runs_of: &[Planned]) -> Result<Vec<Option<String>>, String> {
    let mut best: Vec<Option<String>> = vec![None; runs_of.len()];
    for round in 0..REPEATS {
        for (k, &(case, variant, n, threads, _)) in runs_of.iter().enumerate() {
            // (a second round at 10⁶ for the 1-thread lines, which the targets are set on)
            if n >= 1_000_000
                && (round > 1 || (round == 1 && (threads != "1" || !variant.is_empty())))
            {
                continue;
            }
            let steps = (2_000_000 / n).clamp(5, 50);
            let case = format!("{case}{variant}");
            eprintln!("$ RAYON_NUM_THREADS={threads} throughput {case} {n} {steps}");
            let out = Command::new(exe)
                .args([case.to_string(), n.to_string(), steps.to_string()])
                .env("RAYON_NUM_THREADS", threads)
                .current_dir(root())
                .output()
                .map_err(|e| format!("cannot run {}: {e}", exe.display()))?;
            let line = String::from_utf8_lossy(&out.stdout).trim().to_string();
            if !out.status.success() {
                return Err(format!(
                    "{case} {n}: {}",
                    String::from_utf8_lossy(&out.stderr)
                ));
            }
            eprintln!("{line}");
            let speed = |l: &str| json_field(l, "particle_steps_per_second");
            if best[k].as_deref().is_none_or(|b| speed(&line) > speed(b)) {
                best[k] = Some(line);
            }
        }
    }
    Ok(best)
}

/// The step table's rows, the memory rows (each case's 1-thread line at its largest size) and the 1-thread
/// speeds of each case at each size for the scaling table.
#[allow(clippy::type_complexity)]
fn step_tables<'a>(
    cases: &[(&'a str, Vec<usize>, &str)],
    runs_of: &[Planned<'a>],
    best: &[Option<String>],
) -> (Vec<String>, Vec<String>, Vec<(&'a str, Vec<(f64, f64)>)>) {
    let mut rows = Vec::new();
    // where each case's memory goes: the 1-thread line at its largest size
    let mut memory = Vec::new();
    // the 1-thread speeds of each case at each size, for the scaling table
    let mut scaling: Vec<(&str, Vec<(f64, f64)>)> = Vec::new();
    for (&(case, variant, n, threads, reference), line) in runs_of.iter().zip(best) {
        let line = line.as_deref().unwrap_or("");
        let f = |k: &str| json_field(line, k);
        let phases = ["neighbours", "interactions", "update", "eos_ghosts"].map(&f);
        let total: f64 = phases.iter().sum::<f64>().max(1e-300);
        let name = format!("{case}{variant}");
        rows.push(format!(
            "| {name} | {} | {threads} | {} | {:.3e} | {:.3e} | {:.0} | {:.2} | {:.2} | {:.0} / {:.0} / {:.0} / {:.0} | {reference} |",
            f("particles"),
            f("steps"),
            f("particle_steps_per_second"),
            f("pairs_per_second"),
            f("bytes_per_particle"),
            f("allocations_per_step"),
            f("list_builds_per_step"),
            100.0 * phases[0] / total,
            100.0 * phases[1] / total,
            100.0 * phases[2] / total,
            100.0 * phases[3] / total,
        ));
        let sizes = cases
            .iter()
            .find(|c| c.0 == case)
            .map_or(&[][..], |c| &c.1[..]);
        if threads == "1" && variant.is_empty() {
            if Some(&n) == sizes.last() {
                memory.push(memory_row(&name, line));
            }
            if sizes.len() > 1 {
                let point = (f("particles"), f("particle_steps_per_second"));
                match scaling.iter_mut().find(|s| s.0 == case) {
                    Some(s) => s.1.push(point),
                    None => scaling.push((case, vec![point])),
                }
            }
        }
    }
    (rows, memory, scaling)
}

/// End-to-end runs of shipped examples, output included: the fastest of REPEATS interleaved rounds (a single
/// run of a couple of seconds is at the host's mercy).
fn whole_runs() -> Result<Vec<String>, String> {
    let sph = root().join("target/release/sph");
    let whole = [
        ("examples/dam_break_2d.json", "1"),
        ("examples/dam_break_2d.json", "2"),
        ("examples/taylor_bar_copper.json", "1"),
        ("examples/taylor_bar_copper.json", "2"),
    ];
    let mut best: Vec<Option<(f64, String)>> = vec![None; whole.len()];
    for _ in 0..REPEATS {
        for (k, &(case, threads)) in whole.iter().enumerate() {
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
            let line = format!(
                "| {case} | {} | {threads} | {} | {} | {wall:.2} |",
                field("particles"),
                field("steps"),
                field("particle_steps_per_second")
                    .split('.')
                    .next()
                    .unwrap_or("")
            );
            if best[k].as_ref().is_none_or(|(w, _)| wall < *w) {
                best[k] = Some((wall, line));
            }
            let _ = std::fs::remove_dir_all(&out);
        }
    }
    Ok(best.into_iter().flatten().map(|(_, line)| line).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A field is read from compact JSON and from JSON with spaces after the colons (Python's `json`).
    #[test]
    fn json_fields_are_read_with_or_without_spaces() {
        assert_eq!(json_field(r#"{"steps":57,"wall":1.5}"#, "wall"), 1.5);
        assert_eq!(json_field(r#"{"steps": 57, "wall": 1.5}"#, "steps"), 57.0);
        assert!(json_field(r#"{"steps": 57}"#, "wall").is_nan());
    }

    /// A memory row takes the particle count from the line and the groups from its `used` object.
    #[test]
    fn memory_row_reads_the_groups_from_the_used_object() {
        let line = r#"{"case":"c","particles":1000,"bytes_per_particle":1600,"used_total":1295.4,"used":{"particles":302.0,"neighbour lists":280.2,"neighbour search":68.0,"rates":60.0,"stress rates":80.0,"gradients":82.0,"pair inputs":17.0,"half step":184.0,"saved step":178.0,"list positions":32.0,"ghosts and order":12.0}}"#;
        assert_eq!(
            memory_row("c", line),
            "| c | 1000 | 1600 | 1295 | 302 | 280 | 68 | 60 | 80 | 82 | 17 | 184 | 178 | 32 | 12 |"
        );
    }

    /// The targets table reads each target's lines: a speed below its target is not met, a speed-up
    /// below 1 is not met, and a target whose lines were not run (10⁶ without `--large`) is not measured.
    #[test]
    fn targets_compare_the_lines_with_the_issue() {
        let line = |speed: f64, bytes: f64, allocations: f64| {
            Some(format!(
                r#"{{"particle_steps_per_second":{speed},"bytes_per_particle":{bytes},"allocations_per_step":{allocations}}}"#
            ))
        };
        let runs: Vec<Run> = vec![
            ("fluid3d", "", 100_000, "1"),
            ("fluid3d", "", 100_000, "2"),
            ("dambreak2d", "", 20_000, "1"),
            ("dambreak2d", "", 20_000, "2"),
            ("taylor3d_jc", "", 100_000, "1"),
        ];
        let lines = vec![
            line(1.6e6, 900.0, 0.0),
            line(2.4e6, 900.0, 0.0),
            line(4.0e6, 700.0, 0.0),
            line(3.9e6, 700.0, 0.5),
            line(5.1e5, 800.0, 0.0),
        ];
        let t = targets(&runs, &lines, false);
        let verdict = |what: &str| {
            t.lines()
                .find(|l| l.contains(what))
                .map(|l| l.rsplit('|').nth(1).unwrap_or("").trim().to_string())
                .unwrap_or_default()
        };
        // the fluid's 10⁶ line was not run
        assert_eq!(verdict("3-D fluid"), "not measured (`--large`)", "{t}");
        assert_eq!(verdict("2-D dam break"), "**not met**", "{t}");
        assert_eq!(verdict("Johnson–Cook"), "met", "{t}");
        assert_eq!(verdict("IFORM 1"), "not measured (`--large`)", "{t}");
        assert_eq!(verdict("2 threads"), "**not met**", "{t}");
        assert!(t.contains("0.97× (dambreak2d 20000)"), "{t}");
        assert_eq!(verdict("No allocation"), "**not met**", "{t}");
        assert_eq!(verdict("600 bytes"), "not measured (`--large`)", "{t}");
    }
}
