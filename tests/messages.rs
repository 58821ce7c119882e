//! What a new user meets before a run: the units checks, the spacing and count checks, `sph info CASE`
//! and the wording of the messages for common mistakes. Each refused case is exit 2 with the file and
//! the JSON path, and nothing is written.

#[path = "common/cli.rs"]
mod cli;

use cli::{s, sph, stderr, temp_dir};

const STEEL: &str = r#"{
  "schema_version": 1,
  "units": "si",
  "title": "steel block",
  "control": { "idim": 3, "end_time": 1e-5 },
  "parts": [
    {
      "id": 1,
      "name": "block",
      "geometry": { "box": { "min": [0, 0, 0], "max": [0.01, 0.01, 0.01], "spacing": 0.001 } },
      "material": { "model": "elastic", "ro": 7850.0, "e": 2.1e11, "pr": 0.3 },
      "initial_velocity": [0, 0, -10]
    }
  ]
}"#;

/// Writes `json` as `NAME.json` in `dir` and runs it; the exit code and the message.
fn run_case(dir: &std::path::Path, name: &str, json: &str) -> (i32, String) {
    let path = dir.join(format!("{name}.json"));
    std::fs::write(&path, json).expect("write");
    let o = sph(&["run", s(&path), "-q"]);
    let err = stderr(&o);
    assert!(!err.contains("panicked"), "{name}: {err}");
    (o.status.code().unwrap_or(-1), err)
}

#[test]
fn implausible_materials_in_stated_units_are_refused_with_the_units_they_fit() {
    let dir = temp_dir("units");
    // steel's density in g/cm³ given in SI: 164 km/s waves, refused before the run
    let (code, err) = run_case(&dir, "light_steel", &STEEL.replace("7850.0", "7.85"));
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("parts[0].material.ro")
            && err.contains("7.85 kg/m³")
            && err.contains("\"g-cm-us\""),
        "{err}"
    );
    assert!(
        !dir.join("light_steel").exists(),
        "a refused case wrote output"
    );
    // a modulus in GPa given in SI
    let (code, err) = run_case(&dir, "soft_steel", &STEEL.replace("2.1e11", "210"));
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("parts[0].material.e") && err.contains("\"kg-mm-ms\""),
        "{err}"
    );
    // the same numbers in units where they are right run
    let tmms = STEEL
        .replace("\"si\"", "\"t-mm-s\"")
        .replace("7850.0", "7.85e-9")
        .replace("2.1e11", "2.1e5")
        .replace("0.01, 0.01, 0.01", "10, 10, 10")
        .replace("\"spacing\": 0.001", "\"spacing\": 1")
        .replace("1e-5", "1e-6")
        .replace("-10]", "-10000]");
    let (code, err) = run_case(&dir, "tmms", &tmms);
    assert_eq!(code, 0, "{err}");
    // an unknown unit system lists the known ones
    let (code, err) = run_case(&dir, "furlongs", &STEEL.replace("\"si\"", "\"furlong\""));
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("units") && err.contains("t-mm-s"), "{err}");
    // without units nothing is checked: decks and unit-free cases run as given
    let (code, err) = run_case(
        &dir,
        "unitless",
        &STEEL
            .replace("  \"units\": \"si\",\n", "")
            .replace("7850.0", "7.85"),
    );
    assert_eq!(code, 0, "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn spacings_and_counts_that_make_no_body_are_refused_and_counted_right() {
    let dir = temp_dir("spacing");
    let (code, err) = run_case(
        &dir,
        "coarse",
        &STEEL.replace("\"spacing\": 0.001", "\"spacing\": 0.02"),
    );
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("parts[0].geometry.box") && err.contains("larger than the box"),
        "{err}"
    );
    // 1e-5 in a 1 m cube is 1e15 particles, not the product of the first two axes
    let (code, err) = run_case(
        &dir,
        "fine",
        &STEEL
            .replace("0.01, 0.01, 0.01", "1, 1, 1")
            .replace("\"spacing\": 0.001", "\"spacing\": 1e-5"),
    );
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("1.000e15"), "{err}");
    // a vector with the wrong number of components says what it expected, once
    let (code, err) = run_case(&dir, "velocity", &STEEL.replace("[0, 0, -10]", "[0, -10]"));
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("parts[0].initial_velocity") && err.contains("expected 3 components, got 2"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A sphere's radii, centre and size are checked at their JSON paths, and a good one runs with the mass of
/// its lattice cells.
#[test]
fn sphere_geometries_are_checked_at_their_keys() {
    let dir = temp_dir("sphere");
    let box_ = r#""box": { "min": [0, 0, 0], "max": [0.01, 0.01, 0.01], "spacing": 0.001 }"#;
    let sphere = |inside: &str| STEEL.replace(box_, &format!("\"sphere\": {{ {inside} }}"));
    for (name, inside, key, says) in [
        (
            "inverted",
            r#""centre": [0, 0, 0], "radius": 0.005, "inner_radius": 0.006, "spacing": 0.001"#,
            "parts[0].geometry.sphere.inner_radius",
            "expected 0 <= inner_radius < radius",
        ),
        (
            "flat",
            r#""centre": [0, 0], "radius": 0.005, "spacing": 0.001"#,
            "parts[0].geometry.sphere.centre",
            "expected 3 components, got 2",
        ),
        (
            "huge",
            r#""centre": [0, 0, 0], "radius": 1.0, "spacing": 1e-5"#,
            "parts[0].geometry.sphere",
            "particles",
        ),
    ] {
        let (code, err) = run_case(&dir, name, &sphere(inside));
        assert_eq!(code, 2, "{name}: {err}");
        assert!(err.contains(key) && err.contains(says), "{name}: {err}");
    }
    let path = dir.join("ball.json");
    let ball = r#""centre": [0, 0, 0], "radius": 0.005, "inner_radius": 0.002, "spacing": 0.001"#;
    std::fs::write(&path, sphere(ball)).expect("write");
    let o = sph(&["info", s(&path)]);
    let out = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(o.status.success(), "{}", stderr(&o));
    // the cells of 1 mm³ whose centres lie 2 to 5 mm from the centre: 4π/3 (5³ − 2³) mm³ = 490 mm³ exact
    let count: usize = (-5..5)
        .flat_map(|i| (-5..5).flat_map(move |j| (-5..5).map(move |k| [i, j, k])))
        .filter(|c| {
            let r2: f64 = c.iter().map(|&a| (a as f64 + 0.5).powi(2)).sum();
            (4.0..25.0).contains(&r2)
        })
        .count();
    assert!((400..560).contains(&count), "{count}");
    assert!(
        out.contains(&format!("{count} particles")),
        "{count}: {out}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// An axisymmetric case (idim = -2) lies in x > 0, takes its revolved profile about y over the whole
/// revolution, and says what its terms do not cover yet, each at its JSON path; a good one reports the
/// mass per radian of its rings.
#[test]
fn axisymmetric_cases_are_checked_at_their_keys() {
    let dir = temp_dir("axisymmetric");
    let base = STEEL
        .replace(r#""idim": 3"#, r#""idim": -2"#)
        .replace(
            r#""min": [0, 0, 0], "max": [0.01, 0.01, 0.01]"#,
            r#""min": [0, 0], "max": [0.01, 0.01]"#,
        )
        .replace("[0, 0, -10]", "[0, -10]");
    let revolve = |axis: &str, angle: &str| {
        base.replace(
            r#""box": { "min": [0, 0], "max": [0.01, 0.01], "spacing": 0.001 }"#,
            &format!(
                r#""revolve": {{ "profile": [[0, 0], [0.01, 0], [0.01, 0.01], [0, 0.01]], "axis": "{axis}", "spacing": 0.001{angle} }}"#
            ),
        )
    };
    for (name, json, code_wanted, key, says) in [
        (
            "across_the_axis",
            base.replace(r#""min": [0, 0]"#, r#""min": [-0.005, 0]"#),
            2,
            "parts[0].geometry",
            "lies in x > 0",
        ),
        (
            "about_x",
            revolve("x", ""),
            2,
            "parts[0].geometry.revolve.axis",
            "axis is y",
        ),
        (
            "sector",
            revolve("y", r#", "angle": 90"#),
            2,
            "parts[0].geometry.revolve.angle",
            "expected 360",
        ),
        (
            "artificial_stress",
            base.replace(
                r#""initial_velocity""#,
                r#""section": { "artificial_stress": 0.3 }, "initial_velocity""#,
            ),
            2,
            "parts[0].section.artificial_stress",
            "not supported yet",
        ),
        (
            "summation",
            base.replace(
                r#""end_time": 1e-5"#,
                r#""end_time": 1e-5, "density_update": "summation""#,
            ),
            2,
            "control.density_update",
            "not supported yet",
        ),
        (
            "spin_about_x",
            base.replace(
                r#""end_time": 1e-5"#,
                r#""end_time": 1e-5, "rotation": { "axis": "x", "omega": 10 }"#,
            ),
            2,
            "control.rotation",
            "spins about its own axis only",
        ),
    ] {
        let (code, err) = run_case(&dir, name, &json);
        assert_eq!(code, code_wanted, "{name}: {err}");
        assert!(err.contains(key) && err.contains(says), "{name}: {err}");
    }
    // the 10 × 10 rings of a 1 cm square profile: 2π Σ m = ρ π R² L = 7850 π 1e-6 kg
    let path = dir.join("rings.json");
    std::fs::write(&path, revolve("y", "")).expect("write");
    let o = sph(&["info", s(&path), "--json"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let info: serde_json::Value = serde_json::from_slice(&o.stdout).expect("json");
    let mass = info["parts"][0]["mass"].as_f64().expect("mass");
    let exact = 7850.0 * std::f64::consts::PI * 1e-6 / (2.0 * std::f64::consts::PI);
    assert!(
        (mass / exact - 1.0).abs() < 1e-12,
        "{mass} per radian, exact {exact}"
    );
    assert_eq!(info["particles"], 100);
    // and says so, and reads the rings as the lattice they are in the half-plane
    let o = sph(&["info", s(&path)]);
    let text = String::from_utf8_lossy(&o.stdout).to_string();
    assert!(
        text.contains("kg per radian") && text.contains("lattice: regular"),
        "{text}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// The artificial stress's pressure is one of two names.
#[test]
fn an_unknown_artificial_stress_pressure_is_refused() {
    let dir = temp_dir("as-pressure");
    let json = STEEL.replace(
        "\"initial_velocity\"",
        "\"section\": { \"artificial_stress_pressure\": \"own\" },\n      \"initial_velocity\"",
    );
    assert!(json.contains("\"own\""), "the case changed");
    let (code, err) = run_case(&dir, "own", &json);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("parts[0].section.artificial_stress_pressure")
            && err.contains("expected neighbourhood or particle"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// Periodic boundaries are checked at their keys: an axis the case lacks, an axis twice, a span the
/// bodies cross; and a case with one is not written as a deck (LS-DYNA's SPH has no such keyword). A
/// no-slip rigid wall is refused.
#[test]
fn periodic_boundaries_are_checked_at_their_keys() {
    let dir = temp_dir("periodic");
    let with = |boundaries: &str| {
        STEEL.replace(
            "\n  ]\n}",
            &format!("\n  ],\n  \"boundaries\": [{boundaries}]\n}}"),
        )
    };
    let x = r#"{ "periodic": { "axis": "x", "min": 0.0, "max": 0.01 } }"#;
    for (name, boundaries, key, says) in [
        (
            "axis",
            r#"{ "periodic": { "axis": "w", "min": 0.0, "max": 0.01 } }"#.to_string(),
            "boundaries[0].periodic.axis",
            "expected one of the case's 3 axes (xyz), got `w`",
        ),
        (
            "twice",
            format!("{x}, {x}"),
            "boundaries[1].periodic.axis",
            "axis x is already periodic",
        ),
        (
            "short",
            r#"{ "periodic": { "axis": "y", "min": 0.0, "max": 0.005 } }"#.to_string(),
            "boundaries[0].periodic",
            "outside the periodic span [0, 0.005)",
        ),
        (
            "sticky",
            r#"{ "rigid_wall": { "tail": [0, 0, 0], "head": [0, 0, 1], "no_slip": true } }"#
                .to_string(),
            "boundaries[0].rigid_wall.no_slip",
            "not supported yet",
        ),
        (
            "lifting",
            r#"{ "symmetry_plane": { "tail": [0, 0, 0], "head": [0, 0, 1], "no_slip": true, "velocity": [0, 0, 1] } }"#
                .to_string(),
            "boundaries[0].symmetry_plane.velocity",
            "must be normal to tail → head",
        ),
    ] {
        let json = with(&boundaries);
        assert!(json.contains(boundaries.as_str()), "the case changed");
        let (code, err) = run_case(&dir, name, &json);
        assert_eq!(code, 2, "{name}: {err}");
        assert!(err.contains(key) && err.contains(says), "{name}: {err}");
    }
    let case = dir.join("box.json");
    std::fs::write(&case, with(x)).expect("write");
    let deck = dir.join("box.k");
    let o = sph(&["convert", s(&case), "-o", s(&deck)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("boundaries[0].periodic") && !deck.exists(),
        "{}",
        stderr(&o)
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A body rotation is checked at its keys.
#[test]
fn a_body_rotation_is_checked_at_its_keys() {
    let dir = temp_dir("rotation");
    let with = |rotation: &str| {
        STEEL.replace(
            r#""end_time": 1e-5"#,
            &format!(r#""end_time": 1e-5, "rotation": {rotation}"#),
        )
    };
    for (name, rotation, key, says) in [
        (
            "axis",
            r#"{ "axis": "w", "omega": 10 }"#,
            "control.rotation.axis",
            "expected \"x\"",
        ),
        (
            "centre",
            r#"{ "axis": "z", "centre": [0, 0], "omega": 10 }"#,
            "control.rotation.centre",
            "expected 3 components",
        ),
        (
            "curve",
            r#"{ "axis": "z", "omega": 10, "curve": [[1, 1], [0, 1]] }"#,
            "control.rotation.curve[1][0]",
            "must not decrease",
        ),
    ] {
        let json = with(rotation);
        let (code, err) = run_case(&dir, name, &json);
        assert_eq!(code, 2, "{name}: {err}");
        assert!(err.contains(key) && err.contains(says), "{name}: {err}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn overlapping_parts_are_named_by_their_parts() {
    let dir = temp_dir("overlap");
    let second = r#",
    {
      "id": 2,
      "name": "twin",
      "geometry": { "box": { "min": [0, 0, 0], "max": [0.01, 0.01, 0.01], "spacing": 0.001 } },
      "material": { "model": "elastic", "ro": 7850.0, "e": 2.1e11, "pr": 0.3 }
    }
  ]"#;
    let json = STEEL.replace("\n  ]", second);
    assert!(json.contains("twin"), "the case changed");
    let (code, err) = run_case(&dir, "twins", &json.replace("\"first_id\": 1", ""));
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("part 1 \"block\"")
            && err.contains("part 2 \"twin\"")
            && err.contains("overlap"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn info_on_a_case_prints_parts_wave_speeds_and_the_time_step_before_a_run() {
    let dir = temp_dir("info");
    let path = dir.join("steel.json");
    std::fs::write(&path, STEEL).expect("write");
    let o = sph(&["info", s(&path)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout).to_string();
    // 10 × 10 × 10 particles of 1 mm³ steel: 7.85 g in all
    assert!(out.contains("part 1 \"block\": 1 000 particles"), "{out}");
    assert!(out.contains("mass 0.00785 kg"), "{out}");
    // the p-wave speed of steel, √(E(1−ν)/((1+ν)(1−2ν)ρ)) = 6001 m/s
    let speed: f64 = out
        .split("wave speed ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|v| v.trim_end_matches(',').parse().ok())
        .expect("a wave speed");
    let exact = (2.1e11 * 0.7 / (1.3 * 0.4 * 7850.0f64)).sqrt();
    assert!(
        (speed / exact - 1.0).abs() < 0.02,
        "{speed} against {exact}"
    );
    // the first step from the CFL condition, and the step count it implies
    let dt: f64 = out
        .split("first time step: ")
        .nth(1)
        .and_then(|r| r.split(' ').next())
        .and_then(|v| v.parse().ok())
        .expect("a time step");
    assert!(out.contains(" s (TSSFAC 0.3"), "no unit on the step: {out}");
    assert!(dt > 0.0 && dt < 1e-3 / exact, "{dt}");
    assert!(out.contains("steps to the end time 1e-5 s"), "{out}");
    assert!(!dir.join("steel").exists(), "info ran the case");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn decks_and_files_that_cannot_run_say_what_to_do() {
    let dir = temp_dir("decks");
    // an empty deck says it is empty, not that a keyword is missing at line 0
    let empty = dir.join("empty.k");
    std::fs::write(&empty, "").expect("write");
    let o = sph(&["run", s(&empty)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("the deck is empty"), "{}", stderr(&o));
    // a mesh deck given to run points at sph convert
    let mesh = cli::root().join("examples/taylor_bar_mesh.k");
    let o = sph(&["run", s(&mesh)]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        stderr(&o).contains("*ELEMENT_SOLID") && stderr(&o).contains("sph convert"),
        "{}",
        stderr(&o)
    );
    // a tab in a fixed-format card is named
    let deck =
        std::fs::read_to_string(cli::root().join("examples/taylor_bar_deck.k")).expect("deck");
    let line = deck
        .lines()
        .position(|l| l.starts_with("*MAT_"))
        .expect("a material")
        + 1;
    let mut lines: Vec<String> = deck.lines().map(str::to_string).collect();
    let card = (line..lines.len())
        .find(|&k| !lines[k].starts_with('$'))
        .expect("a card");
    lines[card] = lines[card].trim_start().replacen(' ', "\t", 1);
    let tabbed = dir.join("tabbed.k");
    std::fs::write(&tabbed, lines.join("\n")).expect("write");
    let o = sph(&["run", s(&tabbed)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("<TAB>") && stderr(&o).contains("read by column"),
        "{}",
        stderr(&o)
    );
    // a missing file reads the same in every command
    let missing = dir.join("nothere");
    for args in [
        vec!["run", "X.json"],
        vec!["run", "X.k"],
        vec!["convert", "X.vtk", "--density", "1", "-o", "out.k"],
    ] {
        let args: Vec<String> = args.iter().map(|a| a.replace('X', s(&missing))).collect();
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let o = sph(&args);
        assert_eq!(o.status.code(), Some(2));
        assert!(
            stderr(&o).contains(": no such file"),
            "{args:?}: {}",
            stderr(&o)
        );
        assert!(!stderr(&o).contains("os error"), "{args:?}: {}", stderr(&o));
    }
    // convert makes the output's folder
    let out = dir.join("new/folder/bar.json");
    let o = sph(&[
        "convert",
        s(&cli::root().join("examples/taylor_bar_deck.k")),
        "-o",
        s(&out),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(out.is_file());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn an_unknown_field_is_placed_at_its_key() {
    let dir = temp_dir("unknown_field");
    // a material is read whole before its fields are looked at: the position must still be the key's
    let json = STEEL.replace("\"pr\": 0.3 }", "\"pr\": 0.3,\n        \"youngs\": 2 }");
    let (code, err) = run_case(&dir, "material", &json);
    assert_eq!(code, 2, "{err}");
    let line = json
        .lines()
        .position(|l| l.contains("youngs"))
        .expect("key")
        + 1;
    assert!(
        err.contains("parts[0].material")
            && err.contains(&format!("(line {line}, column 9)"))
            && err.contains("unknown field `youngs`"),
        "{err}"
    );
    // an unknown key of a plain object, and one at the root
    for (name, json, key) in [
        (
            "control",
            STEEL.replace("\"idim\": 3,", "\"idim\": 3, \"tend\": 1,"),
            "tend",
        ),
        (
            "root",
            STEEL.replace("\"title\"", "\"titel\": 1,\n  \"title\""),
            "titel",
        ),
    ] {
        let (code, err) = run_case(&dir, name, &json);
        assert_eq!(code, 2, "{err}");
        let (line, column) = json
            .lines()
            .enumerate()
            .find_map(|(k, l)| l.find(&format!("\"{key}\"")).map(|c| (k + 1, c + 1)))
            .expect("key");
        assert!(
            err.contains(&format!("(line {line}, column {column})")),
            "{name}: {err}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn probes_that_cannot_be_sampled_are_refused_at_their_json_path() {
    let dir = temp_dir("probes");
    let with = |probes: &str| {
        STEEL.replace(
            "\"initial_velocity\": [0, 0, -10]\n    }\n  ]",
            &format!(
                "\"initial_velocity\": [0, 0, -10]\n    }}\n  ],\n  \"output\": {{ \"probes\": [{probes}] }}"
            ),
        )
    };
    for (name, probes, at, says) in [
        (
            "both",
            r#"{ "name": "a", "point": [0, 0, 0], "line": { "from": [0, 0, 0], "to": [0, 0, 1] } }"#,
            "output.probes[0]",
            "either a `point`",
        ),
        (
            "field",
            r#"{ "name": "a", "point": [0, 0, 0], "fields": ["pressure", "vorticity"] }"#,
            "output.probes[0].fields[1]",
            "unknown field `vorticity`",
        ),
        (
            "twice",
            r#"{ "name": "a", "point": [0, 0, 0] }, { "name": "a", "point": [0, 0, 0.005] }"#,
            "output.probes[1].name",
            "another probe is called `a`",
        ),
        (
            "comma",
            r#"{ "name": "a,b", "point": [0, 0, 0] }"#,
            "output.probes[0].name",
            "without commas",
        ),
        (
            "short",
            r#"{ "name": "a", "point": [0, 0] }"#,
            "output.probes[0].point",
            "expected 3 components, got 2",
        ),
        (
            "dot",
            r#"{ "name": "g", "line": { "from": [0, 0, 0], "to": [0, 0, 0] } }"#,
            "output.probes[0].line.to",
            "must differ",
        ),
    ] {
        let text = with(probes);
        assert!(text.contains("probes"), "the case changed");
        let (code, err) = run_case(&dir, name, &text);
        assert_eq!(code, 2, "{name}: {err}");
        assert!(err.contains(at) && err.contains(says), "{name}: {err}");
    }
    std::fs::remove_dir_all(&dir).ok();
}
