//! LS-DYNA decks through the command line: the reference decks written by LS-PrePost (the bird of
//! `bird.k`, the incompressible deck `isph.k`), the shipped Taylor-bar deck against its converted case
//! (bit-identical runs), and the cases of `examples/` written as decks.

use std::path::Path;

#[path = "common/cli.rs"]
mod cli;
use cli::*;

#[test]
fn the_bird_deck_is_refused_with_the_list_then_runs_when_allowed() {
    let bird = shared_input("bird.k");
    let dir = temp_dir("bird");
    let out = dir.join("run");
    let o = sph(&["run", s(&bird), "-o", s(&out)]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    for needle in [
        "*CONTACT_AUTOMATIC_NODES_TO_SURFACE_TITLE at",
        "*ELEMENT_SHELL at",
        "bird.k:78",
        "--allow-unsupported",
    ] {
        assert!(err.contains(needle), "no `{needle}` in:\n{err}");
    }
    assert!(!err.contains("panicked"));
    assert!(!out.exists(), "a refused deck must not create output");
    let o = sph(&[
        "run",
        s(&bird),
        "--allow-unsupported",
        "--end-time",
        "1e-4",
        "-o",
        s(&out),
    ]);
    let err = stderr(&o);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("running WITHOUT"), "{err}");
    assert!(
        err.contains("imply a density of about 1562"),
        "the bird's masses imply 1562 kg/m³:\n{err}"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).expect("summary"))
            .expect("json");
    assert_eq!(summary["particles"], 4160, "{summary}");
    let resolved = std::fs::read_to_string(out.join("resolved_case.json")).expect("case");
    assert!(resolved.contains("\"null\"") && resolved.contains("gruneisen"));
    // its BOXID 101 is the case's box, from the deck's *DEFINE_BOX
    let resolved: serde_json::Value = serde_json::from_str(&resolved).expect("json");
    assert_eq!(
        resolved["control"]["box"]["min"],
        serde_json::json!([0.56, -0.22, -0.049])
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_incompressible_deck_is_refused_clearly() {
    let isph = shared_input("isph.k");
    for extra in [&[][..], &["--allow-unsupported"][..]] {
        let mut args = vec!["run", s(&isph)];
        args.extend_from_slice(extra);
        let o = sph(&args);
        assert_eq!(o.status.code(), Some(2));
        let err = stderr(&o);
        // its *DEFINE_SPH_MESH_BOX is read now (the water it fills is *MAT_SPH_INCOMPRESSIBLE_FLUID)
        assert!(
            err.contains("FORM 13") && !err.contains("*DEFINE_SPH_MESH_BOX"),
            "{err}"
        );
        assert!(!err.contains("panicked"), "{err}");
    }
}

/// The particle files of two run folders are byte for byte the same.
fn same_particle_files(a: &Path, b: &Path) -> usize {
    let mut n = 0;
    for e in std::fs::read_dir(a).expect("run folder") {
        let name = e.expect("entry").file_name();
        let name = name.to_string_lossy();
        if name.ends_with(".vtu") || name == "history.csv" {
            let x = std::fs::read(a.join(&*name)).expect("file");
            let y = std::fs::read(b.join(&*name)).unwrap_or_default();
            assert!(
                x == y,
                "{name} differs between {} and {}",
                a.display(),
                b.display()
            );
            n += 1;
        }
    }
    n
}

#[test]
fn the_taylor_deck_and_its_converted_case_run_bit_for_bit_alike() {
    let dir = temp_dir("taylor");
    let deck = root().join("examples/taylor_bar_deck.k");
    let case = dir.join("taylor.json");
    let o = sph(&["convert", s(&deck), "-o", s(&case)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.join("taylor.particles.k").exists());
    let (a, b) = (dir.join("deck_run"), dir.join("case_run"));
    for (input, out) in [(&deck, &a), (&case, &b)] {
        let o = sph(&["run", s(input), "--end-time", "1e-5", "-o", s(out), "-q"]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    assert!(same_particle_files(&a, &b) >= 3);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn shipped_cases_write_decks_that_run() {
    let dir = temp_dir("to_deck");
    for name in ["dam_break_2d", "oscillating_plate", "still_water"] {
        let case = root().join(format!("examples/{name}.json"));
        let deck = dir.join(format!("{name}.k"));
        let o = sph(&["convert", s(&case), "-o", s(&deck)]);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        let text = std::fs::read_to_string(&deck).expect("deck");
        assert!(text.starts_with("*KEYWORD") && text.trim_end().ends_with("*END"));
        for kw in [
            "*CONTROL_SPH",
            "*SECTION_SPH",
            "*PART",
            "*NODE",
            "*ELEMENT_SPH",
        ] {
            assert!(text.contains(kw), "{name}: no {kw}");
        }
        let o = sph(&["info", s(&case)]);
        assert!(o.status.success());
        // the deck runs (a few steps)
        let out = dir.join(format!("{name}_run"));
        let o = sph(&["run", s(&deck), "--end-time", "1e-6", "-o", s(&out), "-q"]);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
    }
    // an ideal gas has no LS-DYNA counterpart here: refused, nothing written
    let deck = dir.join("sod.k");
    let o = sph(&[
        "convert",
        s(&root().join("examples/sod_shock_tube.json")),
        "-o",
        s(&deck),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("not supported yet"), "{}", stderr(&o));
    assert!(!deck.exists());
    std::fs::remove_dir_all(&dir).ok();
}

/// An axisymmetric case written as a deck has IDIM = -2 and its masses per radian, and runs as the case
/// does: the same steps and energies to the deck's 9-digit rounding.
#[test]
fn an_axisymmetric_case_and_its_deck_run_alike() {
    let dir = temp_dir("axisymmetric_deck");
    let case = root().join("examples/taylor_bar_axisymmetric.json");
    let deck = dir.join("taylor.k");
    let o = sph(&["convert", s(&case), "-o", s(&deck)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&deck).expect("deck");
    let control = text.split("*CONTROL_SPH").nth(1).expect("*CONTROL_SPH");
    let card = control
        .lines()
        .find(|l| !l.starts_with('$') && !l.trim().is_empty());
    let idim = card.expect("card").split_whitespace().nth(3);
    assert_eq!(idim, Some("-2"));
    let end = ["--end-time", "4e-6"];
    let a = last_history_row(&case, &dir.join("case"), &end);
    let b = last_history_row(&deck, &dir.join("deck"), &end);
    // time, step, dt, kinetic, internal, potential, total
    assert_same_run(&a, &b, &[3, 4, 6]);
    std::fs::remove_dir_all(&dir).ok();
}

/// Runs `input` into `out` with the extra arguments `args`; the last row of its `history.csv`.
fn last_history_row(input: &Path, out: &Path, args: &[&str]) -> Vec<f64> {
    let mut all = vec!["run", s(input), "-o", s(out), "-q"];
    all.extend_from_slice(args);
    let o = sph(&all);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(out.join("history.csv")).expect("history");
    let row = text.lines().last().expect("a row");
    row.split(',').map(|v| v.parse().expect("number")).collect()
}

/// Two history rows of the same run: the same step, and the `columns` equal to 1e-6.
fn assert_same_run(a: &[f64], b: &[f64], columns: &[usize]) {
    assert_eq!(a[1], b[1], "steps");
    for &k in columns {
        assert!(
            (a[k] / b[k] - 1.0).abs() < 1e-6,
            "column {k}: {} vs {}",
            a[k],
            b[k]
        );
    }
}

/// A plane block spun up about z through an off-centre point: its deck has `*LOAD_BODY_RZ` with the
/// centre and the spin-up curve, and runs as the case does (the same steps and energies, the potential of
/// the rotation included, to the deck's rounding).
#[test]
fn a_spinning_case_and_its_deck_run_alike() {
    let dir = temp_dir("rotation_deck");
    let case = dir.join("spin.json");
    std::fs::write(
        &case,
        r#"{ "schema_version": 1, "title": "spinning plate",
  "control": { "idim": 2, "end_time": 2e-5,
    "rotation": { "axis": "z", "centre": [0.02, 0.01], "omega": 500.0, "curve": [[0, 0], [2e-5, 1]] } },
  "parts": [ { "id": 1, "geometry": { "box": { "min": [0, 0], "max": [0.01, 0.01], "spacing": 0.001 } },
    "material": { "model": "elastic", "ro": 7850.0, "e": 2.1e11, "pr": 0.3 } } ],
  "output": { "history_interval": 1e-6 } }"#,
    )
    .expect("case");
    let deck = dir.join("spin.k");
    let o = sph(&["convert", s(&case), "-o", s(&deck)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&deck).expect("deck");
    let load = text.split("*LOAD_BODY_RZ").nth(1).expect("*LOAD_BODY_RZ");
    let card: Vec<&str> = load
        .lines()
        .find(|l| !l.starts_with('$') && !l.trim().is_empty())
        .expect("card")
        .split_whitespace()
        .collect();
    assert_eq!(card[..2], ["2", "500"], "{card:?}");
    assert_eq!(card[3..5], ["0.02", "0.01"], "{card:?}");
    let a = last_history_row(&case, &dir.join("case"), &[]);
    let b = last_history_row(&deck, &dir.join("deck"), &[]);
    // time, step, dt, kinetic, internal, potential, total
    assert_same_run(&a, &b, &[3, 4, 5, 6]);
    assert!(a[5] < 0.0, "the rotation's potential {}", a[5]);
    // the summary books the spin-up's work, so the drift is the scheme's, not the load's
    let summary = std::fs::read_to_string(dir.join("case/summary.json")).expect("summary");
    let summary: serde_json::Value = serde_json::from_str(&summary).expect("json");
    let drift = summary["energy"]["relative_drift"].as_f64().expect("drift");
    let work = summary["energy"]["work_in"].as_f64().expect("work");
    assert!(drift.abs() < 1e-6, "relative drift {drift}");
    assert!(
        (work / a[6] - 1.0).abs() < 1e-6,
        "work {work} against the total {}",
        a[6]
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A deck of water with LS-DYNA's box generator (XMIN YMIN ZMIN XLEN YLEN ZLEN / IPID NX NY NZ IDSEG SFSP).
fn mesh_box_deck(boxes: &str) -> String {
    format!(
        "*KEYWORD\n*CONTROL_TERMINATION\n1e-4\n*CONTROL_SPH\n1,0,0,3\n*PART\nwater\n6,6,6,6\n\
         *SECTION_SPH\n6,1.2\n*MAT_NULL\n6,1000.0\n*EOS_MURNAGHAN\n6,7.0,2.2e9\n{boxes}*END\n"
    )
}

/// `*DEFINE_SPH_MESH_BOX` fills its box with NX × NY × NZ particles at the cells' centres, each with its
/// cell's mass (isph.k's water box: 98 × 98 × 17 particles 12 mm apart), and what it cannot do is said.
#[test]
fn the_mesh_box_generator_fills_its_box_with_the_cells_mass() {
    let dir = temp_dir("mesh_box");
    let deck = dir.join("box.k");
    std::fs::write(
        &deck,
        mesh_box_deck("*DEFINE_SPH_MESH_BOX\n0.0,0.0,0.0,0.2,0.1,0.05\n6,20,10,5,0,0.0\n"),
    )
    .expect("write");
    let o = sph(&["info", s(&deck), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let info: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    assert_eq!(info["particles"], 1000, "{info}");
    let mass = info["parts"][0]["mass"].as_f64().expect("mass");
    assert!(
        (mass / (1000.0 * 0.2 * 0.1 * 0.05) - 1.0).abs() < 1e-12,
        "{mass}"
    );
    let out = dir.join("run");
    let o = sph(&["run", s(&deck), "-o", s(&out), "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    // the cells' centres: 5 mm from the box's faces, 10 mm apart
    let frame = std::fs::read_to_string(out.join("resolved_case.json")).expect("case");
    assert!(frame.contains("\"counts\""), "{frame}");
    // a segment set that removes particles is not supported yet; an undefined part is an error
    for (name, boxes, says) in [
        (
            "segments",
            "*DEFINE_SPH_MESH_BOX\n0.0,0.0,0.0,0.2,0.1,0.05\n6,20,10,5,3,0.0\n",
            "IDSEG 3",
        ),
        (
            "no_part",
            "*DEFINE_SPH_MESH_BOX\n0.0,0.0,0.0,0.2,0.1,0.05\n9,20,10,5,0,0.0\n",
            "part 9 is not defined",
        ),
        (
            "empty",
            "*DEFINE_SPH_MESH_BOX\n0.0,0.0,0.0,0.2,0.1,0.05\n6,20,0,5,0,0.0\n",
            "NY 0",
        ),
    ] {
        let deck = dir.join(format!("{name}.k"));
        std::fs::write(&deck, mesh_box_deck(boxes)).expect("write");
        let o = sph(&["run", s(&deck), "-o", s(&dir.join(name))]);
        assert_eq!(o.status.code(), Some(2), "{name}");
        assert!(stderr(&o).contains(says), "{name}: {}", stderr(&o));
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_malformed_deck_exits_2_with_file_and_line() {
    let dir = temp_dir("malformed");
    let deck = dir.join("bad.k");
    std::fs::write(
        &deck,
        "*KEYWORD\n*CONTROL_TERMINATION\n      1e-3\n*PART\nbar\n         1         1         1\n\
         *SECTION_SPH\n         1\n*MAT_ELASTIC\n         1    7.8e-9    2.0e+5       0.3\n\
         *NODE\n       1             0.0             0.0             0.0\n\
         *ELEMENT_SPH\n       1       1        1.0e-3x\n*END\n",
    )
    .expect("deck");
    let o = sph(&["run", s(&deck), "-o", s(&dir.join("out"))]);
    assert_eq!(o.status.code(), Some(2));
    let err = stderr(&o);
    assert!(err.contains("bad.k:14") && err.contains("MASS"), "{err}");
    assert!(!err.contains("panicked"));
    std::fs::remove_dir_all(&dir).ok();
}

/// Johnson–Cook damage constants go through both conversions: the copper bar with Johnson & Cook's (1985)
/// OFHC constants, written as a deck (D1–D4 on the third card, D5 and EFMIN on the fourth) and read back,
/// keeps them, and its run writes the `damage` field.
#[test]
fn johnson_cook_damage_survives_case_to_deck_to_case() {
    let dir = temp_dir("jc_damage");
    let text =
        std::fs::read_to_string(root().join("examples/taylor_bar_copper.json")).expect("case");
    let mut case: serde_json::Value = serde_json::from_str(&text).expect("json");
    let d = [0.54, 4.89, -3.03, 0.014, 1.12];
    let material = &mut case["parts"][0]["material"];
    for (k, v) in d.iter().enumerate() {
        material[format!("d{}", k + 1)] = serde_json::json!(v);
    }
    material["efmin"] = serde_json::json!(0.01);
    let json = dir.join("copper.json");
    std::fs::write(&json, serde_json::to_string(&case).expect("json")).expect("write");
    let deck = dir.join("copper.k");
    let o = sph(&["convert", s(&json), "-o", s(&deck)]);
    assert!(o.status.success(), "{}", stderr(&o));
    // card 4 of *MAT_JOHNSON_COOK: D5, C2/P, EROD 1 (failed particles keep their pressure), EFMIN
    let text = std::fs::read_to_string(&deck).expect("deck");
    let after = text.split("*MAT_JOHNSON_COOK").nth(1).expect("a MAT_015");
    let card4 = after
        .lines()
        .filter(|l| !l.starts_with('$'))
        .nth(4)
        .expect("card 4");
    let fields: Vec<f64> = card4
        .as_bytes()
        .chunks(10)
        .map(|c| {
            std::str::from_utf8(c)
                .expect("ascii")
                .trim()
                .parse()
                .expect("a number")
        })
        .collect();
    assert_eq!(fields, vec![1.12, 0.0, 1.0, 0.01], "{card4}");
    let back = dir.join("back.json");
    let o = sph(&["convert", s(&deck), "-o", s(&back)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let again: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&back).expect("back")).expect("json");
    let m = &again["parts"][0]["material"];
    for (k, v) in d.iter().enumerate() {
        assert_eq!(
            m[format!("d{}", k + 1)].as_f64(),
            Some(*v),
            "D{}: {m}",
            k + 1
        );
    }
    assert_eq!(m["efmin"].as_f64(), Some(0.01), "{m}");
    let out = dir.join("run");
    let o = sph(&["run", s(&back), "--end-time", "2e-6", "-o", s(&out), "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let vtu = std::fs::read(out.join("particles_00000.vtu")).expect("vtu");
    let name = b"Name=\"damage\"";
    assert!(
        vtu.windows(name.len()).any(|w| w == name),
        "no damage field"
    );
    std::fs::remove_dir_all(&dir).ok();
}
