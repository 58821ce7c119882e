//! `sph info` on what a run leaves and on decks: a `.pvd` series with its last frame's fields, and a
//! runnable deck's case report with what sph leaves out of it.

#[path = "common/cli.rs"]
mod cli;
use cli::*;

use sph::post::FieldValues;

/// `sph info ARGS` succeeds; its standard output.
fn info(args: &[&str]) -> String {
    let mut all = vec!["info"];
    all.extend_from_slice(args);
    let o = sph(&all);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// The smallest and largest value of a scalar field of a frame file.
fn range_of(frame: &std::path::Path, name: &str) -> (f64, f64) {
    let f = sph::post::read_vtu(frame).expect("frame");
    match f.field(name) {
        Some(FieldValues::F64 {
            components: 1,
            data,
        }) => data
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            }),
        _ => panic!("no {name} in {}", frame.display()),
    }
}

#[test]
fn a_series_reports_its_frames_and_the_last_frame_s_fields() {
    let dir = temp_dir("info_series");
    let out = dir.join("bar");
    // the copper Taylor bar (units "si") over its first quarter
    let case = root().join("examples/taylor_bar_copper.json");
    let o = sph(&["run", s(&case), "--end-time", "2e-5", "-o", s(&out), "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let pvd = out.join("particles.pvd");
    let frames = sph::post::pvd::read_pvd(&pvd).expect("pvd");
    let last = out.join(&frames.last().expect("frames").1);
    let text = info(&[s(&pvd)]);
    let t_end = frames.last().expect("frames").0;
    assert!(
        text.contains(&format!(
            "{} frames from t = 0 s to t = {} s",
            frames.len(),
            sph::prepost::human::number(t_end)
        )),
        "{text}"
    );
    // the density range of the last frame, as the file holds it, in the case's units
    let (lo, hi) = range_of(&last, "density");
    let line = text
        .lines()
        .find(|l| l.trim_start().starts_with("density:"))
        .expect("a density line");
    let numbers: Vec<f64> = line
        .split([' ', ':'])
        .filter_map(|w| w.parse().ok())
        .collect();
    assert_eq!(numbers.len(), 2, "{line}");
    assert!(
        (numbers[0] / lo - 1.0).abs() < 1e-5 && (numbers[1] / hi - 1.0).abs() < 1e-5,
        "{line} against {lo} to {hi}"
    );
    assert!(line.ends_with("kg/m³"), "{line}");
    assert!(text.contains("velocity: magnitude"), "{text}");
    // JSON carries the exact range
    let v: serde_json::Value = serde_json::from_str(&info(&[s(&pvd), "--json"])).expect("json");
    assert_eq!(v["frames"], frames.len());
    assert_eq!(
        v["last_frame"]["fields"]["density"]["min"].as_f64(),
        Some(lo)
    );
    assert_eq!(
        v["last_frame"]["fields"]["density"]["max"].as_f64(),
        Some(hi)
    );
    assert_eq!(v["last_frame"]["particles"], 1120);
    // a lost frame is named, and a lost last frame leaves the report to the one before it
    std::fs::remove_file(&last).expect("remove");
    let text = info(&[s(&pvd)]);
    let before = &frames[frames.len() - 2].1;
    assert!(
        text.contains(&format!(
            "missing: 1 of the listed files ({})",
            frames.last().expect("f").1
        )),
        "{text}"
    );
    assert!(
        text.contains(&format!("the last frame, {before}:")),
        "{text}"
    );
    // a series whose frames are all gone is refused by name
    for (_, f) in &frames {
        std::fs::remove_file(out.join(f)).ok();
    }
    let o = sph(&["info", s(&pvd)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("none of its"), "{}", stderr(&o));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_runnable_deck_gets_the_case_report_and_what_is_left_out() {
    let deck = root().join("examples/taylor_bar_deck.k");
    let text = info(&[s(&deck)]);
    for needle in [
        "case: ",
        "part 1 \"copper bar\": 1 120 particles",
        "first time step: ",
        "lattice: regular",
    ] {
        assert!(text.contains(needle), "no `{needle}` in:\n{text}");
    }
    let v: serde_json::Value = serde_json::from_str(&info(&[s(&deck), "--json"])).expect("json");
    assert_eq!(v["particles"], 1120);
    assert!(v["first_dt"].as_f64().is_some_and(|dt| dt > 0.0), "{v}");
    // the bird: what `sph run` would refuse without --allow-unsupported is listed, then its case
    let text = info(&[s(&shared_input("bird.k"))]);
    assert!(
        text.contains("refuses these unless --allow-unsupported")
            && text.contains("*CONTACT_AUTOMATIC_NODES_TO_SURFACE_TITLE")
            && text.contains("particles: 4 160"),
        "{text}"
    );
    // the incompressible deck cannot run: the report says why and stops there
    let text = info(&[s(&shared_input("isph.k"))]);
    assert!(
        text.contains("sph cannot run this deck") && text.contains("FORM 13"),
        "{text}"
    );
    assert!(!text.contains("first time step"), "{text}");
    // a particle file (no *CONTROL_TERMINATION) still gets the particle report
    let dir = temp_dir("info_deck");
    let k = dir.join("block.k");
    let o = sph(&[
        "generate",
        "cube",
        "--min",
        "0,0,0",
        "--max",
        "1,1,1",
        "--spacing",
        "0.25",
        "--density",
        "1000",
        "-o",
        s(&k),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = info(&[s(&k)]);
    assert!(
        text.contains("particles: 64") && text.contains("lattice: regular"),
        "{text}"
    );
    std::fs::remove_dir_all(&dir).ok();
}
