//! The `sph` binary driven as a user would: help texts, exit codes, error messages, output folders,
//! generate → info.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

#[path = "common/cli.rs"]
mod common;
use common::snapshot;

fn sph(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(args)
        .output()
        .expect("sph runs")
}

fn text(o: &Output) -> (String, String) {
    (
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sph-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

#[test]
fn help_lists_every_command_and_option() {
    let o = sph(&["--help"]);
    assert!(o.status.success());
    let (out, _) = text(&o);
    for c in [
        "run",
        "generate",
        "convert",
        "info",
        "plot",
        "--verbose",
        "--quiet",
    ] {
        assert!(out.contains(c), "sph --help lacks {c}:\n{out}");
    }
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["run", "--help"],
            &[
                "--output",
                "--threads",
                "--end-time",
                "--overwrite",
                "default",
            ],
        ),
        (&["generate", "--help"], &["cube", "revolve"]),
        (
            &["plot", "--help"],
            &[
                "--field", "--time", "--view", "--slice", "--range", "--delay",
            ],
        ),
        (
            &["generate", "cube", "--help"],
            &[
                "--min",
                "--max",
                "--spacing",
                "--density",
                "--part",
                "--output",
                "default",
            ],
        ),
        (
            &["generate", "revolve", "--help"],
            &["--profile", "--axis", "--spacing", "--density", "--angle"],
        ),
        (
            &["convert", "--help"],
            &["--density", "--per-element", "--output"],
        ),
        (&["info", "--help"], &["--cslh", "--json", "--density"]),
    ];
    for (args, words) in cases {
        let o = sph(args);
        assert!(o.status.success(), "{args:?}");
        let (out, _) = text(&o);
        // each default said once: by clap, not again in the text
        for line in out.lines() {
            assert!(
                line.matches("[default:").count() <= 1,
                "`sph {}` says a default twice: {line}",
                args.join(" ")
            );
        }
        for w in *words {
            assert!(
                out.contains(w),
                "`sph {}` lacks {w}:\n{out}",
                args.join(" ")
            );
        }
    }
}

const GOOD: &str = r#"{
  "schema_version": 1,
  "title": "water block",
  "control": { "idim": 2, "end_time": 0.001 },
  "parts": [
    {
      "id": 1,
      "geometry": { "box": { "min": [0, 0], "max": [0.1, 0.1], "spacing": 0.01 } },
      "material": { "model": "null", "ro": 1000.0 },
      "eos": { "model": "murnaghan", "gamma": 7, "c0": 20 }
    }
  ]
}"#;

fn bad_case(dir: &Path, name: &str, json: &str) -> (i32, String) {
    let p = dir.join(format!("{name}.json"));
    std::fs::write(&p, json).expect("write case");
    let o = sph(&["run", p.to_str().expect("utf-8"), "-q"]);
    let (_, err) = text(&o);
    assert!(!err.contains("panicked"), "{name}: panic\n{err}");
    assert!(
        err.contains(&format!("{name}.json")),
        "{name}: the message does not name the file:\n{err}"
    );
    (o.status.code().unwrap_or(-1), err)
}

#[test]
fn bad_case_files_exit_2_with_file_and_json_path() {
    let dir = temp_dir("bad");
    let cases = [
        (
            "unknown_field",
            GOOD.replace("\"title\"", "\"titel\""),
            "titel",
        ),
        (
            "wrong_type",
            GOOD.replace("\"end_time\": 0.001", "\"end_time\": \"soon\""),
            "control.end_time",
        ),
        (
            "missing_field",
            GOOD.replace("\"end_time\": 0.001", "\"iform\": 0"),
            "end_time",
        ),
        (
            "negative_density",
            GOOD.replace("1000.0", "-1000.0"),
            "parts[0].material.ro",
        ),
        (
            "missing_mesh",
            GOOD.replace(
                r#""box": { "min": [0, 0], "max": [0.1, 0.1], "spacing": 0.01 }"#,
                r#""mesh": { "file": "no_such_mesh.k" }"#,
            ),
            "parts[0].geometry.mesh.file",
        ),
        (
            "duplicate_part",
            GOOD.replace(
                "  ]\n}",
                &format!(
                    ",{}\n  ]\n}}",
                    &GOOD[GOOD.find("    {").unwrap()..GOOD.rfind("    }").unwrap() + 5]
                ),
            ),
            "parts[1].id",
        ),
        ("truncated", GOOD[..GOOD.len() / 2].to_string(), "line"),
        (
            "bad_iform",
            GOOD.replace("\"idim\": 2,", "\"idim\": 2, \"iform\": 11,"),
            "control.iform",
        ),
        (
            "bad_gravity",
            GOOD.replace("\"idim\": 2,", "\"idim\": 2, \"gravity\": [0, -9.81, 1],"),
            "control.gravity[2]",
        ),
    ];
    for (name, json, needle) in cases {
        let (code, err) = bad_case(&dir, name, &json);
        assert_eq!(code, 2, "{name}: exit code\n{err}");
        assert!(
            err.contains(needle),
            "{name}: the message lacks `{needle}`:\n{err}"
        );
    }
    // truncated JSON names line and column
    let (_, err) = bad_case(&dir, "truncated", &GOOD[..GOOD.len() / 2]);
    assert!(err.contains("column"), "{err}");
    // unsupported physics says so, and never runs something else
    let (code, err) = bad_case(
        &dir,
        "axisymmetric",
        &GOOD.replace(
            "\"idim\": 2,",
            "\"idim\": -2, \"density_update\": \"summation\",",
        ),
    );
    assert_eq!(code, 2);
    assert!(
        err.contains("not supported yet") && err.contains("axisymmetric"),
        "{err}"
    );
    let (code, err) = bad_case(
        &dir,
        "iform4",
        &GOOD.replace("\"idim\": 2,", "\"idim\": 2, \"iform\": 4,"),
    );
    assert_eq!(code, 2);
    assert!(
        err.contains("not supported yet") && err.contains("IFORM 4"),
        "{err}"
    );
    // a material that needs an EOS without one
    let (code, err) = bad_case(
        &dir,
        "jc_without_eos",
        &GOOD.replace(
            r#""model": "null", "ro": 1000.0"#,
            r#""model": "johnson_cook", "ro": 8960.0, "g": 46e9, "a": 90e6, "b": 292e6, "n": 0.31, "c": 0.025, "m": 1.09, "tm": 1356, "tr": 294, "cp": 383"#,
        )
        .replace(
            ",\n      \"eos\": { \"model\": \"murnaghan\", \"gamma\": 7, \"c0\": 20 }",
            "",
        ),
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("equation of state"), "{err}");
    // no output folder was made for any of them
    assert!(!dir.join("negative_density").exists());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn run_writes_its_outputs_and_refuses_foreign_folders() {
    let dir = temp_dir("run");
    let case = dir.join("block.json");
    std::fs::write(&case, GOOD).expect("write");
    let o = sph(&["run", case.to_str().expect("utf-8"), "-q"]);
    let (_, err) = text(&o);
    assert!(o.status.success(), "{err}");
    let out = dir.join("block");
    for f in [
        "particles.pvd",
        "particles_00000.vtu",
        "history.csv",
        "resolved_case.json",
        "summary.json",
    ] {
        assert!(out.join(f).is_file(), "missing {f}");
    }
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).expect("summary"))
            .expect("json");
    for k in [
        "steps",
        "end_time",
        "wall_seconds",
        "particle_steps_per_second",
        "particles",
        "energy",
        "momentum",
        "warnings",
        "version",
    ] {
        assert!(summary.get(k).is_some(), "summary lacks {k}");
    }
    assert_eq!(summary["particles"], 100);
    // frames list the particles in id order, whatever order the solver keeps them in
    let last = sph::post::read_vtu(&out.join("particles_00001.vtu")).expect("frame");
    let Some(sph::post::FieldValues::I64(ids)) = last.field("id") else {
        panic!("no id field")
    };
    assert!(ids.windows(2).all(|w| w[0] < w[1]), "ids not in order");
    assert!((summary["end_time"].as_f64().unwrap_or(0.0) - 0.001).abs() < 1e-15);
    let resolved: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("resolved_case.json")).expect("resolved"),
    )
    .expect("json");
    // every default filled in
    assert_eq!(resolved["control"]["tssfac"].as_f64(), Some(0.3));
    assert_eq!(resolved["parts"][0]["section"]["cslh"].as_f64(), Some(1.2));
    assert_eq!(
        resolved["control"]["viscosity"]["alpha"].as_f64(),
        Some(0.06)
    );
    // a second run into the same folder is refused, and leaves the earlier run byte for byte
    let before = snapshot(&out);
    let o = sph(&["run", case.to_str().expect("utf-8"), "-q"]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains(out.to_str().expect("utf-8"))
            && err.contains("earlier run")
            && err.contains("--overwrite")
            && err.contains("-o DIR"),
        "{err}"
    );
    assert!(
        before == snapshot(&out),
        "a refused run changed the earlier output"
    );
    // a folder with someone else's file is refused and left alone
    std::fs::write(out.join("notes.txt"), "mine").expect("write");
    let fresh = dir.join("fresh");
    std::fs::create_dir_all(&fresh).expect("mkdir");
    std::fs::write(fresh.join("notes.txt"), "mine").expect("write");
    let o = sph(&[
        "run",
        case.to_str().expect("utf-8"),
        "-q",
        "-o",
        fresh.to_str().expect("utf-8"),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).1.contains("notes.txt"), "{}", text(&o).1);
    assert_eq!(
        std::fs::read_to_string(out.join("notes.txt")).expect("kept"),
        "mine"
    );
    // unless asked: the earlier run is replaced, the user's file stays
    assert!(
        sph(&["run", case.to_str().expect("utf-8"), "-q", "--overwrite"])
            .status
            .success()
    );
    assert!(out.join("notes.txt").is_file());
    // an output folder that cannot be made is bad input (exit 2), named
    let blocked = dir.join("a-file");
    std::fs::write(&blocked, "x").expect("write");
    let target = blocked.join("sub");
    let o = sph(&[
        "run",
        case.to_str().expect("utf-8"),
        "-q",
        "-o",
        target.to_str().expect("utf-8"),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o).1.contains("cannot create the output folder"),
        "{}",
        text(&o).1
    );
    // bad input never touches earlier output
    let bad = dir.join("bad.json");
    std::fs::write(&bad, GOOD.replace("1000.0", "0.0")).expect("write");
    let before = std::fs::read(out.join("summary.json")).expect("read");
    let o = sph(&[
        "run",
        bad.to_str().expect("utf-8"),
        "-o",
        out.to_str().expect("utf-8"),
        "--overwrite",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert_eq!(
        std::fs::read(out.join("summary.json")).expect("read"),
        before
    );
    std::fs::remove_dir_all(&dir).ok();
}

fn number_after(out: &str, key: &str) -> f64 {
    let line = out
        .lines()
        .find(|l| l.starts_with(key))
        .unwrap_or_else(|| panic!("no `{key}` in\n{out}"));
    // a count's thousands are separated by spaces ("2 000"): the digits up to what follows them
    let rest = line[key.len()..].trim_start();
    let end = rest
        .find(|c: char| !(c.is_ascii_digit() || " .-+e".contains(c)))
        .unwrap_or(rest.len());
    rest[..end].replace(' ', "").parse().unwrap_or(f64::NAN)
}

#[test]
fn generate_cube_then_info_reports_what_was_asked() {
    let dir = temp_dir("gen");
    for (ext, dims) in [("k", "3"), ("vtu", "3"), ("k", "2")] {
        let out = dir.join(format!("cube{dims}.{ext}"));
        let out_s = out.to_str().expect("utf-8");
        let (min, max) = if dims == "3" {
            ("-1,0,0", "1,0.5,0.25")
        } else {
            ("-1,0", "1,0.5")
        };
        let o = sph(&[
            "generate",
            "cube",
            "--min",
            min,
            "--max",
            max,
            "--spacing",
            "0.05",
            "--density",
            "7850",
            "-o",
            out_s,
        ]);
        assert!(o.status.success(), "{}", text(&o).1);
        let o = sph(&["info", out_s]);
        let (info, err) = text(&o);
        assert!(o.status.success(), "{err}");
        let (n, volume) = if dims == "3" {
            (40 * 10 * 5, 2.0 * 0.5 * 0.25)
        } else {
            (40 * 10, 2.0 * 0.5)
        };
        assert_eq!(number_after(&info, "particles:") as usize, n, "{info}");
        let mass = number_after(&info, "total mass:");
        assert!((mass - 7850.0 * volume).abs() < 1e-9 * mass, "{info}");
        let bb = info
            .lines()
            .find(|l| l.starts_with("bounding box:"))
            .expect("bbox");
        assert!(bb.contains("(-0.975, 0.025"), "{bb}");
        assert!(info.contains("lattice: regular"), "{info}");
        // JSON form agrees
        let o = sph(&["info", out_s, "--json"]);
        let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
        assert_eq!(v["particles"], n);
        assert_eq!(v["regular"], true);
    }
    // bad numbers are errors, not panics
    let o = sph(&[
        "generate",
        "cube",
        "--min",
        "0,0",
        "--max",
        "1",
        "--spacing",
        "0.1",
        "--density",
        "1",
        "-o",
        "x.k",
    ]);
    assert_eq!(o.status.code(), Some(2));
    let o = sph(&[
        "generate",
        "cube",
        "--min",
        "0",
        "--max",
        "1",
        "--spacing",
        "-0.1",
        "--density",
        "1",
        "-o",
        "x.k",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(!text(&o).1.contains("panicked"));
    let o = sph(&["info", dir.join("nothing.k").to_str().expect("utf-8")]);
    assert_eq!(o.status.code(), Some(2));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn decks_and_missing_features_say_not_supported_yet() {
    let dir = temp_dir("unsupported");
    let deck = dir.join("deck.k");
    std::fs::write(&deck, "*KEYWORD\n*END\n").expect("write");
    let o = sph(&["run", deck.to_str().expect("utf-8")]);
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o).1;
    assert!(err.contains("deck.k") && err.contains("end time"), "{err}");
    std::fs::write(
        &deck,
        "*KEYWORD\n*CONTROL_TERMINATION\n1e-3\n*CONTROL_SPH\n1,0,0,3,150,4\n*END\n",
    )
    .expect("write");
    let o = sph(&["run", deck.to_str().expect("utf-8"), "--allow-unsupported"]);
    assert_eq!(o.status.code(), Some(2));
    let err = text(&o).1;
    assert!(
        err.contains("FORM 4: this particle approximation is not supported yet"),
        "{err}"
    );
    let o = sph(&[
        "generate",
        "revolve",
        "--profile",
        "no_such_profile.csv",
        "--axis",
        "z",
        "--spacing",
        "0.1",
        "--density",
        "1",
        "-o",
        "x.k",
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).1.contains("no_such_profile.csv"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn the_documented_cases_are_valid() {
    let dir = temp_dir("docs");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for (doc, k) in [("docs/case-file.md", 0), ("README.md", 0)] {
        let text = std::fs::read_to_string(root.join(doc)).expect("doc");
        let block = text
            .split("```json")
            .nth(k + 1)
            .and_then(|b| b.split("```").next())
            .expect("a json block");
        let case = dir.join(format!("{}.json", doc.replace('/', "_")));
        std::fs::write(&case, block).expect("write");
        let o = sph(&["info", case.to_str().expect("utf-8")]);
        assert!(o.status.success(), "{doc}: {}", text_of(&o));
    }
    std::fs::remove_dir_all(&dir).ok();
}

fn text_of(o: &Output) -> String {
    text(o).1
}

/// A real input file written by another tool (`tests/data/inputs/`, see `tests/data/SOURCES.md`).
fn shared_input(name: &str) -> PathBuf {
    let p = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/inputs")
        .join(name);
    assert!(
        p.is_file(),
        "{} is missing from the repository",
        p.display()
    );
    p
}

#[test]
fn convert_meshes_to_particles_and_between_formats() {
    let mesh = shared_input("taylor_bar_mesh.k");
    let dir = temp_dir("convert");
    let k = dir.join("bar.k");
    let o = sph(&[
        "convert",
        mesh.to_str().expect("utf-8"),
        "--density",
        "7.85e-9",
        "--per-element",
        "2",
        "-o",
        k.to_str().expect("utf-8"),
    ]);
    assert!(o.status.success(), "{}", text(&o).1);
    let o = sph(&["info", k.to_str().expect("utf-8"), "--json"]);
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    assert_eq!(v["particles"], 6144);
    let mass = v["total_mass"].as_f64().expect("mass");
    assert!(
        (mass - 7.85e-9 * 374.573).abs() < 1e-4 * mass,
        "mass {mass}"
    );
    // .k → .vtu → .k keeps every particle
    let vtu = dir.join("bar.vtu");
    let k2 = dir.join("bar2.k");
    assert!(sph(&[
        "convert",
        k.to_str().expect("utf-8"),
        "--density",
        "7.85e-9",
        "-o",
        vtu.to_str().expect("utf-8")
    ])
    .status
    .success());
    assert!(sph(&[
        "convert",
        vtu.to_str().expect("utf-8"),
        "-o",
        k2.to_str().expect("utf-8")
    ])
    .status
    .success());
    let a: serde_json::Value =
        serde_json::from_slice(&sph(&["info", k.to_str().expect("utf-8"), "--json"]).stdout)
            .expect("json");
    let b: serde_json::Value =
        serde_json::from_slice(&sph(&["info", k2.to_str().expect("utf-8"), "--json"]).stdout)
            .expect("json");
    assert_eq!(a["particles"], b["particles"]);
    let (ma, mb) = (
        a["total_mass"].as_f64().unwrap_or(0.0),
        b["total_mass"].as_f64().unwrap_or(1.0),
    );
    assert!((ma - mb).abs() < 1e-9 * ma);
    assert_eq!(a["bounding_box"], b["bounding_box"]);
    // .vtu → .h5 → .vtu: the same particles, bit for bit (or a clear "needs the feature")
    let h5 = dir.join("bar.h5");
    let vtu2 = dir.join("bar2.vtu");
    let o = sph(&[
        "convert",
        vtu.to_str().expect("utf-8"),
        "-o",
        h5.to_str().expect("utf-8"),
    ]);
    if cfg!(feature = "hdf5") {
        assert!(o.status.success(), "{}", text(&o).1);
        let o = sph(&[
            "convert",
            h5.to_str().expect("utf-8"),
            "-o",
            vtu2.to_str().expect("utf-8"),
        ]);
        assert!(o.status.success(), "{}", text(&o).1);
        let f1 = sph::post::read_vtu(&vtu).expect("vtu");
        let f2 = sph::post::read_vtu(&vtu2).expect("vtu");
        assert_eq!(f1.points, f2.points);
        for name in ["id", "part", "mass", "volume"] {
            assert_eq!(f1.field(name), f2.field(name), "{name}");
        }
        let o = sph(&["info", h5.to_str().expect("utf-8")]);
        assert!(text(&o).0.contains("particles: 6 144"), "{}", text(&o).0);
    } else {
        assert_eq!(o.status.code(), Some(2));
        assert!(text(&o).1.contains("--features hdf5"), "{}", text(&o).1);
    }
    // a mesh needs a density; a missing mesh and a bad per-element count are input errors
    let o = sph(&[
        "convert",
        mesh.to_str().expect("utf-8"),
        "-o",
        k.to_str().expect("utf-8"),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).1.contains("--density"));
    let o = sph(&[
        "convert",
        mesh.to_str().expect("utf-8"),
        "--density",
        "1",
        "--per-element",
        "0",
        "-o",
        k.to_str().expect("utf-8"),
    ]);
    assert_eq!(o.status.code(), Some(2));
    // the LS-PrePost mesh is not a regular lattice, and info says why
    let o = sph(&["info", mesh.to_str().expect("utf-8")]);
    let (out, _) = text(&o);
    assert!(
        out.contains("lattice: irregular") && out.contains("nearest-neighbour"),
        "{out}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_case_part_from_a_mesh() {
    let mesh = shared_input("taylor_bar_mesh.k");
    let dir = temp_dir("meshcase");
    let case = format!(
        r#"{{ "schema_version": 1, "control": {{ "idim": 3, "end_time": 1e-6 }},
            "parts": [{{ "id": 7, "geometry": {{ "mesh": {{ "file": "{}", "per_element": 2 }} }},
                        "material": {{ "model": "null", "ro": 7.85e-9 }},
                        "eos": {{ "model": "murnaghan", "gamma": 7, "c0": 5e6 }} }}] }}"#,
        mesh.display()
    );
    let path = dir.join("bar.json");
    std::fs::write(&path, case).expect("write");
    let loaded = sph::prepost::case::load_case(&path).expect("loads");
    let built = sph::prepost::case::build_model::<3>(&loaded).expect("builds");
    let p = &built.model.particles;
    assert_eq!(p.len(), 6144);
    assert!(
        built
            .warnings
            .iter()
            .any(|w| w.contains("part 7 is not a regular lattice")),
        "{:?}",
        built.warnings
    );
    let mass: f64 = p.mass.iter().sum();
    assert!((mass - 7.85e-9 * 374.573).abs() < 1e-4 * mass);
    // h = CSLH × (sub-cell volume)^(1/3)
    assert!(p
        .h
        .iter()
        .zip(&p.mass)
        .all(|(h, m)| (h - 1.2 * (m / 7.85e-9).cbrt()).abs() < 1e-9 * h));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn h5_output_with_and_without_the_feature() {
    let dir = temp_dir("h5");
    let case = dir.join("h5.json");
    std::fs::write(
        &case,
        GOOD.replace(
            "  ]\n}",
            "  ],\n  \"output\": { \"formats\": [\"vtu\", \"h5\"] }\n}",
        ),
    )
    .expect("write");
    let out = dir.join("out");
    let o = sph(&[
        "run",
        case.to_str().expect("utf-8"),
        "-q",
        "-o",
        out.to_str().expect("utf-8"),
    ]);
    if cfg!(feature = "hdf5") {
        assert!(o.status.success(), "{}", text(&o).1);
        assert!(out.join("particles.h5").is_file());
        let leftovers: Vec<_> = std::fs::read_dir(&out)
            .expect("dir")
            .flatten()
            .filter(|e| e.file_name().to_string_lossy().contains(".tmp-"))
            .collect();
        assert!(leftovers.is_empty(), "temporary files left: {leftovers:?}");
    } else {
        assert_eq!(o.status.code(), Some(2));
        assert!(text(&o).1.contains("--features hdf5"), "{}", text(&o).1);
        assert!(!out.exists(), "nothing is written for bad input");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn one_two_and_four_threads_give_identical_bytes() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = temp_dir("threads");
    let case = root.join("examples/dam_break_2d.json");
    let mut outs = Vec::new();
    for threads in ["1", "2", "4"] {
        let out = dir.join(format!("t{threads}"));
        let o = sph(&[
            "run",
            case.to_str().expect("utf-8"),
            "-q",
            "--end-time",
            "0.01",
            "--threads",
            threads,
            "-o",
            out.to_str().expect("utf-8"),
        ]);
        assert!(o.status.success(), "{}", text(&o).1);
        outs.push(out);
    }
    for f in ["particles_00000.vtu", "particles_00001.vtu", "history.csv"] {
        let a = std::fs::read(outs[0].join(f)).expect("read");
        for (k, other) in outs.iter().enumerate().skip(1) {
            let b = std::fs::read(other.join(f)).expect("read");
            assert!(a == b, "{f} differs between 1 and {} threads", [1, 2, 4][k]);
        }
    }
    // a 3-D solid (Johnson–Cook, return maps, symmetry planes and a rigid wall) too
    let case = root.join("examples/taylor_bar_copper.json");
    let mut frames = Vec::new();
    for threads in ["1", "2"] {
        let out = dir.join(format!("solid{threads}"));
        let o = sph(&[
            "run",
            case.to_str().expect("utf-8"),
            "-q",
            "--end-time",
            "4e-6",
            "--threads",
            threads,
            "-o",
            out.to_str().expect("utf-8"),
        ]);
        assert!(o.status.success(), "{}", text(&o).1);
        frames.push(std::fs::read(out.join("particles_00001.vtu")).expect("read"));
    }
    assert!(
        frames[0] == frames[1],
        "the solid differs between 1 and 2 threads"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn generate_revolve_makes_a_cylinder_with_the_exact_mass() {
    let dir = temp_dir("revolve");
    let csv = dir.join("rect.csv");
    std::fs::write(&csv, "r,z\n0,0\n0.5,0\n0.5,2\n0,2\n").expect("write");
    let out = dir.join("cyl.k");
    let o = sph(&[
        "generate",
        "revolve",
        "--profile",
        csv.to_str().expect("utf-8"),
        "--axis",
        "y",
        "--spacing",
        "0.05",
        "--density",
        "8960",
        "-o",
        out.to_str().expect("utf-8"),
    ]);
    assert!(o.status.success(), "{}", text(&o).1);
    let v: serde_json::Value =
        serde_json::from_slice(&sph(&["info", out.to_str().expect("utf-8"), "--json"]).stdout)
            .expect("json");
    let mass = v["total_mass"].as_f64().expect("mass");
    let exact = 8960.0 * std::f64::consts::PI * 0.25 * 2.0;
    assert!(
        (mass - exact).abs() < 1e-6 * exact,
        "mass {mass} vs {exact}"
    );
    // the axis is y: radial coordinates x and z within the radius
    let bb = &v["bounding_box"];
    assert!(
        bb["max"][0].as_f64().unwrap_or(9.0) <= 0.5 && bb["max"][1].as_f64().unwrap_or(9.0) < 2.0
    );
    // the same profile's own lattice for an axisymmetric model: 10 × 40 rings, 2π Σ m the same mass
    let rings = dir.join("rings.k");
    let axisymmetric = |axis: &str, out: &Path| {
        sph(&[
            "generate",
            "revolve",
            "--profile",
            csv.to_str().expect("utf-8"),
            "--axis",
            axis,
            "--spacing",
            "0.05",
            "--density",
            "8960",
            "--axisymmetric",
            "-o",
            out.to_str().expect("utf-8"),
        ])
    };
    let o = axisymmetric("y", &rings);
    assert!(o.status.success(), "{}", text(&o).1);
    let v: serde_json::Value =
        serde_json::from_slice(&sph(&["info", rings.to_str().expect("utf-8"), "--json"]).stdout)
            .expect("json");
    let per_radian = v["total_mass"].as_f64().expect("mass");
    let ring_mass = 2.0 * std::f64::consts::PI * per_radian;
    assert!(
        (ring_mass / exact - 1.0).abs() < 1e-12,
        "{ring_mass} vs {exact}"
    );
    assert_eq!(v["particles"], 400, "{v}");
    let o = axisymmetric("x", &dir.join("about_x.k"));
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).1.contains("--axis y"), "{}", text(&o).1);
    // a bad profile line is named
    std::fs::write(&csv, "0,0\n0.5,zero\n0.5,2\n").expect("write");
    let o = sph(&[
        "generate",
        "revolve",
        "--profile",
        csv.to_str().expect("utf-8"),
        "--axis",
        "y",
        "--spacing",
        "0.05",
        "--density",
        "1",
        "-o",
        out.to_str().expect("utf-8"),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o).1.contains("rect.csv:2"), "{}", text(&o).1);
    std::fs::remove_dir_all(&dir).ok();
}

#[cfg(unix)]
#[test]
fn sigint_finishes_the_step_writes_everything_and_exits_130() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let dir = temp_dir("sigint");
    let out = dir.join("out");
    let child = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args([
            "run",
            root.join("examples/dam_break_2d.json")
                .to_str()
                .expect("utf-8"),
            "-q",
            "-o",
        ])
        .arg(&out)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("spawn");
    // wait for the run to be under way
    let t0 = std::time::Instant::now();
    while !out.join("particles_00001.vtu").exists() && t0.elapsed().as_secs() < 60 {
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    let status = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("kill");
    assert!(status.success());
    let o = child.wait_with_output().expect("wait");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{err}");
    assert!(err.contains("interrupted by SIGINT"), "{err}");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).expect("summary"))
            .expect("json");
    assert_eq!(summary["status"], "interrupted");
    assert!(summary["end_time"].as_f64().unwrap_or(1.0) < 0.4);
    for f in [
        "history.csv",
        "history.png",
        "particles.pvd",
        "resolved_case.json",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let mut frames = 0;
    for e in std::fs::read_dir(&out).expect("dir").flatten() {
        let name = e.file_name().to_string_lossy().to_string();
        assert!(!name.contains(".tmp-"), "temporary file {name} left");
        if name.ends_with(".vtu") {
            sph::post::read_vtu(&e.path())
                .unwrap_or_else(|e| panic!("{name} is not complete: {e}"));
            frames += 1;
        }
    }
    assert!(frames >= 3, "the last state was written too");
    // and a restart state of it
    let states: Vec<_> = std::fs::read_dir(&out)
        .expect("dir")
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().ends_with(".sphstate"))
        .collect();
    assert_eq!(states.len(), 1, "one checkpoint of the last state");
    assert!(err.contains("--restart"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_collapsing_time_step_stops_the_run_with_exit_1_and_the_last_good_state() {
    let dir = temp_dir("collapse");
    // gravity is multiplied by 1e30 after 0.5 ms: the force criterion drives dt below dt_min
    let case = GOOD.replace(
        "\"end_time\": 0.001",
        "\"end_time\": 0.001, \"dt_min\": 1e-9, \"maxvel\": 1e40, \"gravity\": [0, -9.81], \"gravity_curve\": [[0, 1], [0.0005, 1], [0.0006, 1e30]]",
    );
    let path = dir.join("collapse.json");
    std::fs::write(&path, case).expect("write");
    let out = dir.join("out");
    let o = sph(&[
        "run",
        path.to_str().expect("utf-8"),
        "-q",
        "-o",
        out.to_str().expect("utf-8"),
    ]);
    let (_, err) = text(&o);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("time step") && err.contains("particle") && err.contains("step"),
        "{err}"
    );
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).expect("summary"))
            .expect("json");
    assert_eq!(summary["status"], "failed");
    let t = summary["end_time"].as_f64().unwrap_or(1.0);
    assert!(t > 0.0002 && t < 0.0006, "stopped at {t}");
    // the last good state is on disk and complete
    let pvd = std::fs::read_to_string(out.join("particles.pvd")).expect("pvd");
    let last = pvd
        .lines()
        .rev()
        .find_map(|l| l.split("file=\"").nth(1))
        .and_then(|r| r.split('"').next())
        .expect("a frame");
    let frame = sph::post::read_vtu(&out.join(last)).expect("complete frame");
    assert_eq!(frame.points.len(), 100);
    assert!(frame.points.iter().all(|p| p.iter().all(|c| c.is_finite())));
    std::fs::remove_dir_all(&dir).ok();
}
