//! `*CONTROL_SPH` BOXID and the case's `control.box`: particles outside the box at the start, or once
//! they leave it, are deactivated and kept in the output with `active` = 0; decks carry the box as
//! `*DEFINE_BOX` both ways.

#[path = "common/cli.rs"]
mod cli;
use cli::*;

use sph::post::FieldValues;

/// A 10 × 10 block of water at rest pressure with spacing 0.1 in [0, 1]², flying at 10 m/s along x,
/// with the box [0.1, 1.3] × [−1, 2]: the first column starts outside it, and over 0.05 s the block
/// moves 0.5, so that the last two columns leave it.
const FLYING_BLOCK: &str = r#"{ "schema_version": 1, "units": "si",
  "control": { "idim": 2, "end_time": 0.05, "box": { "min": [0.1, -1.0], "max": [1.3, 2.0] } },
  "parts": [ { "id": 1, "geometry": { "box": { "min": [0.0, 0.0], "max": [1.0, 1.0], "spacing": 0.1 } },
    "material": { "model": "null", "ro": 1000.0 }, "eos": { "model": "murnaghan", "gamma": 7.0, "c0": 20.0 },
    "initial_velocity": [10.0, 0.0] } ],
  "output": { "interval": 0.05 } }"#;

/// The `active` flags and x of a frame.
fn active_and_x(frame: &std::path::Path) -> Vec<(u8, f64)> {
    let f = sph::post::read_vtu(frame).expect("frame");
    match f.field("active") {
        Some(FieldValues::U8(a)) => a.iter().zip(&f.points).map(|(&a, x)| (a, x[0])).collect(),
        _ => panic!("no active flags in {}", frame.display()),
    }
}

#[test]
fn particles_outside_the_box_are_deactivated_and_kept_in_the_output() {
    let dir = temp_dir("active_box");
    let case = dir.join("block.json");
    std::fs::write(&case, FLYING_BLOCK).expect("case");
    let out = dir.join("out");
    let o = sph(&["run", s(&case), "-q", "-o", s(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let first = active_and_x(&out.join("particles_00000.vtu"));
    let last = active_and_x(&out.join("particles_00001.vtu"));
    assert_eq!(first.len(), 100);
    assert_eq!(last.len(), 100, "deactivated particles stay in the output");
    // at the start, the column at x = 0.05 is outside
    for &(a, x) in &first {
        assert_eq!(a == 0, x < 0.1, "x = {x} at the start");
    }
    // at the end, those and the two columns now beyond x = 1.3 (0.85 + 0.5 and 0.95 + 0.5)
    let inactive = last.iter().filter(|(a, _)| *a == 0).count();
    assert_eq!(inactive, 30, "{last:?}");
    let moved = last.iter().filter(|(a, x)| *a == 1 && *x > 1.3).count();
    assert_eq!(moved, 0, "an active particle outside the box");
    // a box that is not a box is refused with its JSON path
    let bad = FLYING_BLOCK.replace("\"max\": [1.3, 2.0]", "\"max\": [0.0, 2.0]");
    std::fs::write(&case, bad).expect("case");
    let o = sph(&["run", s(&case), "-q", "-o", s(&dir.join("bad"))]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("control.box.max[0]"), "{}", stderr(&o));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn decks_carry_the_box_as_define_box() {
    let dir = temp_dir("active_box_deck");
    let case = dir.join("block.json");
    std::fs::write(&case, FLYING_BLOCK).expect("case");
    let deck = dir.join("block.k");
    let o = sph(&["convert", s(&case), "-o", s(&deck), "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&deck).expect("deck");
    assert!(text.contains("*DEFINE_BOX"), "{text}");
    // and back: the same box
    let again = dir.join("again.json");
    let o = sph(&["convert", s(&deck), "-o", s(&again), "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let v = json(&again);
    assert_eq!(v["control"]["box"]["min"], serde_json::json!([0.1, -1.0]));
    assert_eq!(v["control"]["box"]["max"], serde_json::json!([1.3, 2.0]));
    std::fs::remove_dir_all(&dir).ok();
}
