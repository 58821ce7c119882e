//! The run's guards, one case built to trip each: an absurdly fast particle, coincident particles, a body
//! compressed until h sits at HMIN everywhere, a time step below DTMIN × the first one, ENDCYC, a density
//! that turns negative, an energy that grows past ten times what the run was given; and a run killed with
//! SIGKILL, which must leave only complete files and restart bit for bit.

use std::path::Path;
use std::process::{Command, Output};

#[path = "common/cli.rs"]
mod cli;
use cli::*;

const WATER: &str = r#""material": { "model": "null", "ro": 1000.0 }, "eos": { "model": "murnaghan", "gamma": 7.0, "c0": 25.0 }"#;

fn two_blocks(second_min: &str, second_max: &str, velocity: &str, extra_control: &str) -> String {
    format!(
        r#"{{ "schema_version": 1,
  "control": {{ "idim": 2, "end_time": 0.01, "gravity": [0.0, -9.81]{extra_control} }},
  "parts": [
    {{ "id": 1, "geometry": {{ "box": {{ "min": [0.0, 0.0], "max": [0.25, 0.25], "spacing": 0.025 }} }}, {WATER} }},
    {{ "id": 2, "geometry": {{ "box": {{ "min": {second_min}, "max": {second_max}, "spacing": 0.025 }} }}, {WATER},
      "initial_velocity": {velocity} }}
  ],
  "boundaries": [ {{ "symmetry_plane": {{ "tail": [0.0, 0.0], "head": [0.0, 1.0] }} }} ] }}"#
    )
}

#[test]
fn an_absurdly_fast_particle_is_refused_before_the_run() {
    let dir = temp_dir("fast");
    let case = dir.join("fast.json");
    std::fs::write(
        &case,
        two_blocks("[0.1, 0.25]", "[0.125, 0.275]", "[1e30, 0.0]", ""),
    )
    .expect("case");
    let out = dir.join("out");
    let o = sph(&["run", s(&case), "-o", s(&out)]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("time step") && err.contains("particle 101") && err.contains("fast.json"),
        "{err}"
    );
    assert!(!out.exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn coincident_particles_are_refused() {
    let dir = temp_dir("coincident");
    let case = dir.join("same.json");
    std::fs::write(
        &case,
        two_blocks("[0.0, 0.0]", "[0.025, 0.025]", "[0.0, 0.0]", ""),
    )
    .expect("case");
    let o = sph(&["run", s(&case), "-o", s(&dir.join("out"))]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("coincident") && err.contains("particles 1"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A 1-D column squeezed from both ends faster than sound: h reaches HMIN = 0.9 h0 everywhere.
fn squeeze(extra_control: &str, hmin: f64, speed: f64) -> String {
    format!(
        r#"{{ "schema_version": 1,
  "control": {{ "idim": 1, "end_time": 0.05{extra_control} }},
  "parts": [ {{ "id": 1, "geometry": {{ "box": {{ "min": [0.0], "max": [1.0], "spacing": 0.02 }} }},
    "section": {{ "hmin": {hmin} }},
    "material": {{ "model": "null", "ro": 1000.0 }}, "eos": {{ "model": "murnaghan", "gamma": 7.0, "c0": 10.0 }},
    "initial_velocity_curve": {{ "along": "x", "component": "x", "points": [[0.0, {speed}], [1.0, -{speed}]] }} }} ],
  "output": {{ "interval": 0.001 }} }}"#
    )
}

/// The run failed with exit 1, said `needle`, and left a complete last frame, a summary that says why,
/// and a checkpoint to restart from.
fn failed_with_state(o: &Output, out: &Path, needle: &str) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains(needle) && err.contains("step") && err.contains("time"),
        "{err}"
    );
    let summary = json(&out.join("summary.json"));
    assert_eq!(summary["status"], "failed");
    assert!(
        summary["error"].as_str().unwrap_or("").contains(needle),
        "{summary}"
    );
    let checkpoint = std::fs::read_dir(out)
        .expect("run folder")
        .flatten()
        .map(|e| e.path())
        .find(|p| p.extension().is_some_and(|e| e == "sphstate"))
        .expect("a checkpoint of the last good state");
    let st = sph::post::state_file::read_state(&checkpoint).expect("complete checkpoint");
    assert!(st.step > 0);
    for e in std::fs::read_dir(out).expect("run folder").flatten() {
        if e.path().extension().is_some_and(|x| x == "vtu") {
            let f = sph::post::read_vtu(&e.path()).expect("complete frame");
            assert!(f.points.iter().all(|p| p.iter().all(|c| c.is_finite())));
        }
    }
}

#[test]
fn h_at_hmin_everywhere_stops_the_run() {
    let dir = temp_dir("hmin");
    let case = dir.join("squeeze.json");
    std::fs::write(&case, squeeze("", 0.9, 20.0)).expect("case");
    let out = dir.join("out");
    let o = sph(&["run", s(&case), "-q", "-o", s(&out)]);
    failed_with_state(&o, &out, "HMIN = 0.9");
    // the same squeeze, gentler, ends normally: the guard is not a false alarm
    std::fs::write(&case, squeeze("", 0.9, 2.0)).expect("case");
    let o = sph(&["run", s(&case), "-q", "-o", s(&dir.join("gentle"))]);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::remove_dir_all(&dir).ok();
}

/// An octant of a point blast (Sedov–Taylor): an ideal gas as `*EOS_LINEAR_POLYNOMIAL` (C4 = C5 = 0.4)
/// at rest at a pressure of 1e-5, with the blast's energy 1/8 in the particle at the corner, between three
/// symmetry planes.
fn point_blast() -> String {
    let gas = r#""material": { "model": "null", "ro": 1.0 }, "eos": { "model": "linear_polynomial", "c4": 0.4, "c5": 0.4 }"#;
    let sp = 0.05;
    let ambient = 1e-5 / 0.4;
    let blast = 0.125 / (sp * sp * sp);
    let part = |id: u32, min: [f64; 3], max: [f64; 3], e: f64| {
        format!(
            r#"{{ "id": {id}, "geometry": {{ "box": {{ "min": {min:?}, "max": {max:?}, "spacing": {sp} }} }},
      {gas}, "initial_internal_energy": {e} }}"#
        )
    };
    let parts = [
        part(1, [sp, 0.0, 0.0], [1.0, 1.0, 1.0], ambient),
        part(2, [0.0, sp, 0.0], [sp, 1.0, 1.0], ambient),
        part(3, [0.0, 0.0, sp], [sp, sp, 1.0], ambient),
        part(4, [0.0, 0.0, 0.0], [sp, sp, sp], blast),
    ];
    format!(
        r#"{{ "schema_version": 1,
  "control": {{ "idim": 3, "end_time": 0.1 }},
  "parts": [ {} ],
  "boundaries": [
    {{ "symmetry_plane": {{ "tail": [0, 0, 0], "head": [1, 0, 0] }} }},
    {{ "symmetry_plane": {{ "tail": [0, 0, 0], "head": [0, 1, 0] }} }},
    {{ "symmetry_plane": {{ "tail": [0, 0, 0], "head": [0, 0, 1] }} }} ],
  "output": {{ "interval": 0.01 }} }}"#,
        parts.join(",\n    ")
    )
}

#[test]
fn a_density_that_turns_negative_stops_the_run() {
    let dir = temp_dir("negative_density");
    let case = dir.join("blast.json");
    std::fs::write(&case, point_blast()).expect("case");
    let out = dir.join("out");
    let o = sph(&["run", s(&case), "-q", "-o", s(&out)]);
    failed_with_state(&o, &out, "density of particle");
    assert!(
        stderr(&o).contains("cannot turn negative"),
        "{}",
        stderr(&o)
    );
    // the state it stopped at has no negative density: it is the last good one
    let pvd = sph::post::pvd::read_pvd(&out.join("particles.pvd")).expect("pvd");
    let last = sph::post::read_vtu(&out.join(&pvd.last().expect("frames").1)).expect("frame");
    match last.field("density") {
        Some(sph::post::FieldValues::F64 { data, .. }) => {
            assert!(
                data.iter().all(|&r| r > 0.0),
                "a negative density was written"
            )
        }
        _ => panic!("no density"),
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn an_energy_that_grows_tenfold_stops_the_run_and_reads_as_a_drift() {
    let dir = temp_dir("energy_growth");
    // an elastic bar stepped at twice the stable time step: the energy grows without bound
    let bar = |tssfac: f64| {
        format!(
            r#"{{ "schema_version": 1,
  "control": {{ "idim": 1, "end_time": 2e-5, "tssfac": {tssfac} }},
  "parts": [ {{ "id": 1, "geometry": {{ "box": {{ "min": [0.0], "max": [0.1], "spacing": 0.001 }} }},
    "material": {{ "model": "elastic", "ro": 7850.0, "e": 2.1e11, "pr": 0.3 }}, "initial_velocity": [-10.0] }} ],
  "boundaries": [ {{ "symmetry_plane": {{ "tail": [0.0], "head": [1.0] }} }} ] }}"#
        )
    };
    let case = dir.join("bar.json");
    std::fs::write(&case, bar(2.0)).expect("case");
    let out = dir.join("out");
    let o = sph(&["run", s(&case), "-q", "-o", s(&out)]);
    failed_with_state(&o, &out, "energy grew past 10 times");
    // the drift is judged against the energy the run was given, so the growth reads as one
    let summary = json(&out.join("summary.json"));
    let drift = summary["energy"]["relative_drift"].as_f64().expect("drift");
    assert!(drift > 1.0, "{summary}");
    assert_eq!(
        summary["energy"]["scale"].as_f64(),
        summary["energy"]["initial"].as_f64()
    );
    // at the stable step the same bar runs to its end
    std::fs::write(&case, bar(0.3)).expect("case");
    let o = sph(&["run", s(&case), "-q", "-o", s(&dir.join("stable"))]);
    assert!(o.status.success(), "{}", stderr(&o));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn dtmin_stops_the_run_at_a_fraction_of_the_first_time_step() {
    let dir = temp_dir("dtmin");
    let case = dir.join("squeeze.json");
    std::fs::write(&case, squeeze(r#", "dtmin": 0.8"#, 0.2, 5.0)).expect("case");
    let out = dir.join("out");
    let o = sph(&["run", s(&case), "-q", "-o", s(&out)]);
    failed_with_state(&o, &out, "fell below the minimum");
    // the floor in effect is 0.8 × the first step, and the resolved case records it for restarts
    let first_dt: f64 = std::fs::read_to_string(out.join("history.csv"))
        .expect("history")
        .lines()
        .nth(1)
        .and_then(|l| l.split(',').nth(2))
        .and_then(|v| v.parse().ok())
        .expect("first dt");
    let floor = json(&out.join("resolved_case.json"))["control"]["dt_min"]
        .as_f64()
        .expect("dt_min");
    assert!(
        (floor / (0.8 * first_dt) - 1.0).abs() < 1e-12,
        "{floor} vs {first_dt}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn end_cycle_ends_the_run_after_that_many_steps() {
    let dir = temp_dir("endcyc");
    let case = dir.join("squeeze.json");
    std::fs::write(&case, squeeze(r#", "end_cycle": 17"#, 0.2, 1.0)).expect("case");
    let out = dir.join("out");
    let o = sph(&["run", s(&case), "-q", "-o", s(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(json(&out.join("summary.json"))["steps"], 17);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn sigkill_leaves_complete_files_and_the_checkpoint_restarts_bit_for_bit() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = temp_dir("sigkill");
    let text = std::fs::read_to_string(root.join("examples/dam_break_2d.json")).expect("example");
    let case = dir.join("dam.json");
    std::fs::write(
        &case,
        text.replace("\"end_time\": 0.4", "\"end_time\": 0.1")
            .replace(
                "\"output\": { \"interval\": 0.02 }",
                "\"output\": { \"interval\": 0.005, \"checkpoint_steps\": 40 }",
            ),
    )
    .expect("case");
    assert!(std::fs::read_to_string(&case)
        .expect("case")
        .contains("checkpoint_steps"));
    // the uninterrupted run
    let full = dir.join("full");
    let o = sph(&["run", s(&case), "-q", "-o", s(&full)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let frames = |d: &Path| {
        let mut v: Vec<String> = std::fs::read_dir(d)
            .expect("run folder")
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".vtu"))
            .collect();
        v.sort();
        v
    };
    let last_full = frames(&full).pop().expect("frames");
    // killed while it writes: wait for a few frames and a checkpoint, then SIGKILL
    let killed = dir.join("killed");
    let mut child = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(["run", s(&case), "-q", "-o", s(&killed)])
        .spawn()
        .expect("spawn");
    let t0 = std::time::Instant::now();
    let has_checkpoint = |d: &Path| {
        std::fs::read_dir(d).is_ok_and(|r| {
            r.flatten()
                .any(|e| e.path().extension().is_some_and(|x| x == "sphstate"))
        })
    };
    while !has_checkpoint(&killed) && t0.elapsed().as_secs() < 120 {
        std::thread::sleep(std::time::Duration::from_millis(5));
    }
    std::thread::sleep(std::time::Duration::from_millis(30));
    child.kill().expect("SIGKILL");
    child.wait().expect("wait");
    if killed.join("summary.json").exists() {
        eprintln!("the run finished before it was killed; nothing more to check");
        return;
    }
    // every final-named file is complete; only temporary files may be partial
    let mut checkpoints = Vec::new();
    for e in std::fs::read_dir(&killed).expect("run folder").flatten() {
        let p = e.path();
        let name = e.file_name().to_string_lossy().into_owned();
        if name.contains(".tmp-") {
            continue;
        }
        if name.ends_with(".vtu") {
            sph::post::read_vtu(&p).unwrap_or_else(|e| panic!("{name}: {e}"));
        } else if name.ends_with(".sphstate") {
            sph::post::state_file::read_state(&p).unwrap_or_else(|e| panic!("{name}: {e}"));
            checkpoints.push(p);
        } else if name.ends_with(".pvd") {
            let t = std::fs::read_to_string(&p).expect("pvd");
            assert!(t.trim_end().ends_with("</VTKFile>"), "{name} is cut short");
        } else if name.ends_with(".json") {
            json(&p);
        }
    }
    checkpoints.sort();
    let last = checkpoints.pop().expect("a checkpoint");
    let again = dir.join("again");
    let o = sph(&["run", "--restart", s(&last), "-q", "-o", s(&again)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let last_again = frames(&again).pop().expect("frames");
    let a = sph::post::read_vtu(&full.join(&last_full)).expect("full");
    let b = sph::post::read_vtu(&again.join(&last_again)).expect("restarted");
    assert_eq!(a.time, b.time);
    assert_eq!(a.points, b.points, "the restarted run ends elsewhere");
    std::fs::remove_dir_all(&dir).ok();
}
