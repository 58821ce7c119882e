//! `sph run --restart`: a run continued from a checkpoint (or from its HDF5 file with the `hdf5` feature)
//! ends bit for bit where the uninterrupted run ends; bad restart files are exit 2 with the file named.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

#[path = "common/cli.rs"]
mod common;
use common::snapshot;

fn sph(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(args)
        .output()
        .expect("the sph binary runs")
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sph-restart-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

fn err(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).to_string()
}

/// The dam break (three symmetry planes: ghosts and ghosts of ghosts, cell sorting every step) with
/// frequent outputs and checkpoints.
fn case(dir: &Path, formats: &str) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(root.join("examples/dam_break_2d.json")).expect("example");
    let text = text.replace(
        "\"output\": { \"interval\": 0.02 }",
        &format!(
            "\"output\": {{ \"interval\": 0.002, \"checkpoint_steps\": 25, \"formats\": [{formats}], \"history_particles\": [700, 1, 1250] }}"
        ),
    );
    assert!(text.contains("checkpoint_steps"), "the example changed");
    let path = dir.join("dam.json");
    std::fs::write(&path, text).expect("write");
    path
}

fn run(args: &[&str]) {
    let o = sph(args);
    assert!(o.status.success(), "sph {args:?}: {}", err(&o));
}

fn last_frame(dir: &Path) -> Vec<u8> {
    let pvd = std::fs::read_to_string(dir.join("particles.pvd")).expect("pvd");
    let name = pvd
        .lines()
        .rev()
        .find_map(|l| l.split("file=\"").nth(1))
        .and_then(|r| r.split('"').next())
        .expect("a frame")
        .to_string();
    std::fs::read(dir.join(name)).expect("frame")
}

fn first_history_step(dir: &Path) -> u64 {
    let text = std::fs::read_to_string(dir.join("history.csv")).expect("history");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let col = header
        .iter()
        .position(|h| *h == "step")
        .expect("a step column");
    lines
        .next()
        .expect("a row")
        .split(',')
        .nth(col)
        .expect("step")
        .parse()
        .expect("number")
}

fn checkpoints(dir: &Path) -> Vec<String> {
    let mut c: Vec<String> = std::fs::read_dir(dir)
        .expect("dir")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().to_string())
        .filter(|n| n.ends_with(".sphstate"))
        .collect();
    c.sort();
    c
}

#[test]
fn a_run_restarted_from_a_checkpoint_ends_bit_for_bit_where_the_whole_run_ends() {
    let dir = temp_dir("checkpoint");
    let case = case(&dir, "\"vtu\"");
    let whole = dir.join("whole");
    let s = |p: &Path| p.to_str().expect("utf-8").to_string();
    run(&[
        "run",
        &s(&case),
        "-q",
        "--end-time",
        "0.01",
        "-o",
        &s(&whole),
    ]);
    // the last two checkpoints are kept: one of the schedule and the final state
    let kept = checkpoints(&whole);
    assert_eq!(kept.len(), 2, "{kept:?}");
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(whole.join("summary.json")).expect("summary"),
    )
    .expect("json");
    let steps = summary["steps"].as_u64().expect("steps");
    assert_eq!(kept[1], format!("checkpoint_{steps:08}.sphstate"));
    let from = whole.join(&kept[0]);
    let step: u64 = kept[0]["checkpoint_".len()..kept[0].len() - ".sphstate".len()]
        .parse()
        .expect("step in the name");
    assert!(
        step.is_multiple_of(25) && step > 0 && step < steps,
        "{kept:?}"
    );
    let o = sph(&["info", &s(&from)]);
    let info = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(
        info.contains("restart state")
            && info.contains("particles: 1 250")
            && info.contains(&format!("after {step} steps")),
        "{info}"
    );
    // a restart continues the series in its run's folder. This copy of the run went on past the
    // checkpoint, so continuing from it is refused, and nothing changes
    let series = dir.join("series");
    copy_dir(&whole, &series);
    let from = series.join(&kept[0]);
    let before = snapshot(&series);
    let o = sph(&["run", "--restart", &s(&from), "-q"]);
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert!(
        err(&o).contains("went on past") && err(&o).contains("--overwrite"),
        "{}",
        err(&o)
    );
    assert!(
        before == snapshot(&series),
        "a refused restart changed the run"
    );
    // told to, it replaces what followed the checkpoint, ending bit for bit where the whole run ends,
    // with the same frames (names and times) and the same history rows
    run(&["run", "--restart", &s(&from), "-q", "--overwrite"]);
    assert!(
        last_frame(&whole) == last_frame(&series),
        "the restarted run's last frame differs from the whole run's"
    );
    assert_eq!(pvd_entries(&series), pvd_entries(&whole));
    assert_eq!(history_steps(&series), history_steps(&whole));
    // the followed particles' rows too, though the particles are sorted by cell every step
    let followed = |d: &Path| std::fs::read(d.join("particles_history.csv")).expect("followed");
    assert!(
        followed(&series) == followed(&whole),
        "the followed particles' rows differ"
    );
    let summary = json(&series.join("summary.json"));
    assert_eq!(summary["steps"].as_u64(), Some(steps));
    assert_eq!(summary["restarts"][0]["step"].as_u64(), Some(step));
    assert_eq!(
        summary["energy"]["initial"],
        json(&whole.join("summary.json"))["energy"]["initial"],
        "the series' initial energy is its first state's"
    );
    // a restart from the end has nothing to do, says so, and writes nothing
    let end = series.join(format!("checkpoint_{steps:08}.sphstate"));
    let before = snapshot(&series);
    let o = sph(&["run", "--restart", &s(&end)]);
    assert!(o.status.success(), "{}", err(&o));
    assert!(err(&o).contains("nothing to do"), "{}", err(&o));
    assert!(
        before == snapshot(&series),
        "a restart with nothing to do wrote"
    );
    // going on past the end time: frame numbers, particles.pvd and history.csv go on
    let frames_before = pvd_entries(&series);
    run(&["run", "--restart", &s(&end), "-q", "--end-time", "0.012"]);
    let frames_after = pvd_entries(&series);
    assert_eq!(frames_after[..frames_before.len()], frames_before[..]);
    assert!(frames_after.len() > frames_before.len(), "{frames_after:?}");
    assert_eq!(
        frames_after[frames_before.len()].1,
        format!("particles_{:05}.vtu", frames_before.len())
    );
    let rows = history_steps(&series);
    assert!(
        rows.windows(2).all(|w| w[0] < w[1]),
        "history rows repeat: {rows:?}"
    );
    assert_eq!(rows[0], 0);
    let summary = json(&series.join("summary.json"));
    assert!((summary["end_time"].as_f64().unwrap_or(0.0) - 0.012).abs() < 1e-12);
    assert_eq!(summary["restarts"].as_array().map(|r| r.len()), Some(2));
    // into another folder, a restart starts a series of its own there
    let longer = dir.join("longer");
    run(&[
        "run",
        "--restart",
        &s(&whole.join(&kept[0])),
        "-q",
        "--end-time",
        "0.012",
        "-o",
        &s(&longer),
    ]);
    let summary = json(&longer.join("summary.json"));
    assert!((summary["end_time"].as_f64().unwrap_or(0.0) - 0.012).abs() < 1e-12);
    assert_eq!(first_history_step(&longer), step);
    std::fs::remove_dir_all(&dir).ok();
}

fn json(p: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(p).expect("file")).expect("json")
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).expect("mkdir");
    for e in std::fs::read_dir(from).expect("dir").flatten() {
        std::fs::copy(e.path(), to.join(e.file_name())).expect("copy");
    }
}

/// The (time, file) entries of a run's particles.pvd.
fn pvd_entries(dir: &Path) -> Vec<(String, String)> {
    let pvd = std::fs::read_to_string(dir.join("particles.pvd")).expect("pvd");
    pvd.lines()
        .filter(|l| l.contains("<DataSet"))
        .map(|l| {
            let attr = |name: &str| {
                l.split(&format!("{name}=\""))
                    .nth(1)
                    .and_then(|r| r.split('"').next())
                    .expect("attribute")
                    .to_string()
            };
            (attr("timestep"), attr("file"))
        })
        .collect()
}

/// The step column of a run's history.csv.
fn history_steps(dir: &Path) -> Vec<u64> {
    let text = std::fs::read_to_string(dir.join("history.csv")).expect("history");
    text.lines()
        .skip(1)
        .map(|l| l.split(',').nth(1).expect("step").parse().expect("number"))
        .collect()
}

#[test]
fn bad_restart_files_exit_2_naming_the_file() {
    let dir = temp_dir("bad");
    let case = case(&dir, "\"vtu\"");
    let whole = dir.join("whole");
    let s = |p: &Path| p.to_str().expect("utf-8").to_string();
    run(&[
        "run",
        &s(&case),
        "-q",
        "--end-time",
        "0.004",
        "-o",
        &s(&whole),
    ]);
    let kept = checkpoints(&whole);
    let good = std::fs::read(whole.join(&kept[0])).expect("read");
    let cut = dir.join("cut.sphstate");
    std::fs::write(&cut, &good[..good.len() / 2]).expect("write");
    let mut flipped = good.clone();
    let k = flipped.len() * 3 / 4;
    flipped[k] ^= 1;
    let flip = dir.join("flip.sphstate");
    std::fs::write(&flip, &flipped).expect("write");
    let not_state = dir.join("case.sphstate");
    std::fs::write(&not_state, b"{}").expect("write");
    for (file, expect) in [
        (&cut, "truncated"),
        (&flip, "checksum"),
        (&not_state, "not an sph state file"),
    ] {
        let out = dir.join("out");
        let o = sph(&["run", "--restart", &s(file), "-q", "-o", &s(&out)]);
        assert_eq!(o.status.code(), Some(2), "{}", err(&o));
        assert!(
            err(&o).contains(&s(file)) && err(&o).contains(expect),
            "{}",
            err(&o)
        );
        assert!(!out.exists(), "nothing is written for a bad restart file");
    }
    let o = sph(&["run", "--restart", &s(&whole.join(&kept[0])), "--step", "2"]);
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert!(err(&o).contains("--step"), "{}", err(&o));
    let o = sph(&["run", &s(&case), "--restart", &s(&whole.join(&kept[0]))]);
    assert_eq!(
        o.status.code(),
        Some(2),
        "a case and --restart together: {}",
        err(&o)
    );
    if !cfg!(feature = "hdf5") {
        let h5 = dir.join("x.h5");
        std::fs::write(&h5, b"").expect("write");
        let o = sph(&["run", "--restart", &s(&h5)]);
        assert_eq!(o.status.code(), Some(2), "{}", err(&o));
        assert!(err(&o).contains("--features hdf5"), "{}", err(&o));
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[cfg(feature = "hdf5")]
#[test]
fn a_run_restarted_from_its_hdf5_file_ends_bit_for_bit_where_the_whole_run_ends() {
    let dir = temp_dir("h5");
    let case = case(&dir, "\"vtu\", \"h5\"");
    let whole = dir.join("whole");
    let s = |p: &Path| p.to_str().expect("utf-8").to_string();
    run(&[
        "run",
        &s(&case),
        "-q",
        "--end-time",
        "0.01",
        "-o",
        &s(&whole),
    ]);
    let h5 = whole.join("particles.h5");
    for step in ["2", "4"] {
        let out = dir.join(format!("from{step}"));
        run(&[
            "run",
            "--restart",
            &s(&h5),
            "--step",
            step,
            "-q",
            "-o",
            &s(&out),
        ]);
        assert!(first_history_step(&out) > 0, "Step#{step} is not the start");
        assert!(
            last_frame(&whole) == last_frame(&out),
            "restart from Step#{step}: the last frame differs"
        );
    }
    // continued in its own folder, the HDF5 series keeps its steps up to the restart and goes on
    let series = dir.join("series");
    copy_dir(&whole, &series);
    run(&[
        "run",
        "--restart",
        &s(&series.join("particles.h5")),
        "--step",
        "2",
        "-q",
        "--overwrite",
    ]);
    let steps = |d: &Path| sph::post::h5part::steps(&d.join("particles.h5")).expect("steps");
    assert_eq!(steps(&series), steps(&whole));
    assert!(last_frame(&whole) == last_frame(&series));
    assert_eq!(pvd_entries(&series), pvd_entries(&whole));
    let o = sph(&["run", "--restart", &s(&h5), "--step", "999"]);
    assert_eq!(o.status.code(), Some(2), "{}", err(&o));
    assert!(err(&o).contains("Step#999"), "{}", err(&o));
    std::fs::remove_dir_all(&dir).ok();
}
