//! A body leaving a rigid wall: an elastic steel bar in uniaxial strain at 10 m/s onto a
//! `rigid_wall` is in contact for 2L/c and leaves stress-free at 10 m/s. The run must give that back
//! after it has left: the rebound speed, the total energy, and an internal energy that never goes
//! negative (a wall pair that kept its kinematics after the bar left stretched the bar as its mirror
//! image receded: +3 % speed, +1.6 % energy and an internal energy down to −1.5 times the impact's).
//! A bar that yields leaves slower, at the speed a row of finite elements of the same material gives
//! (`sph_reference::uniaxial_fe`).

#[path = "common/cli.rs"]
mod cli;
use cli::*;

/// The history of a bar of length 0.1 m at `spacing`, in `dim` dimensions (across it as many particles
/// as `across`, between symmetry planes), run to 1.2 × 2L/c: (time, momentum along the bar, kinetic,
/// internal, total) per row.
fn bar_history(dir: &std::path::Path, dim: usize, spacing: f64, across: usize) -> Vec<[f64; 5]> {
    bar_history_of(dir, (dim, spacing, across), ELASTIC, 1.2)
}

const ELASTIC: &str = r#"{ "model": "elastic", "ro": 7850.0, "e": 2.1e11, "pr": 0.3 }"#;
const PLASTIC: &str = r#"{ "model": "plastic_kinematic", "ro": 7850.0, "e": 2.1e11, "pr": 0.3, "sigy": 2.0e8, "etan": 0.0 }"#;

/// [`bar_history`] of a bar of `material` (JSON), run to `ends` × 2L/c.
fn bar_history_of(
    dir: &std::path::Path,
    (dim, spacing, across): (usize, f64, usize),
    material: &str,
    ends: f64,
) -> Vec<[f64; 5]> {
    let width = spacing * across as f64;
    let (min, max, v, wall_head, mut planes): (String, String, String, String, Vec<String>) =
        match dim {
            1 => (
                "[0]".into(),
                "[0.1]".into(),
                "[-10]".into(),
                "[1]".into(),
                vec![],
            ),
            2 => (
                "[0, 0]".into(),
                format!("[{width}, 0.1]"),
                "[0, -10]".into(),
                "[0, 1]".into(),
                vec![
                    "[0, 0], \"head\": [1, 0]".into(),
                    format!("[{width}, 0], \"head\": [{}, 0]", width - spacing),
                ],
            ),
            _ => (
                "[0, 0, 0]".into(),
                format!("[{width}, 0.1, {width}]"),
                "[0, -10, 0]".into(),
                "[0, 1, 0]".into(),
                vec![
                    "[0, 0, 0], \"head\": [1, 0, 0]".into(),
                    format!("[{width}, 0, 0], \"head\": [{}, 0, 0]", width - spacing),
                    "[0, 0, 0], \"head\": [0, 0, 1]".into(),
                    format!("[0, 0, {width}], \"head\": [0, 0, {}]", width - spacing),
                ],
            ),
        };
    let origin = match dim {
        1 => "[0]",
        2 => "[0, 0]",
        _ => "[0, 0, 0]",
    };
    planes = planes
        .iter()
        .map(|p| format!("{{ \"symmetry_plane\": {{ \"tail\": {p} }} }}"))
        .collect();
    planes.push(format!(
        "{{ \"rigid_wall\": {{ \"tail\": {origin}, \"head\": {wall_head} }} }}"
    ));
    let c = (2.1e11 * 0.7 / (1.3 * 0.4) / 7850.0f64).sqrt();
    let case = format!(
        r#"{{ "schema_version": 1, "units": "si", "title": "bar leaving a wall",
  "control": {{ "idim": {dim}, "end_time": {end} }},
  "parts": [ {{ "id": 1, "geometry": {{ "box": {{ "min": {min}, "max": {max}, "spacing": {spacing} }} }},
    "material": {material}, "initial_velocity": {v} }} ],
  "boundaries": [ {} ],
  "output": {{ "interval": {end}, "history_interval": 0 }} }}"#,
        planes.join(", "),
        end = ends * 2.0 * 0.1 / c,
    );
    let path = dir.join(format!("bar{dim}.json"));
    std::fs::write(&path, case).expect("case");
    let out = dir.join(format!("bar{dim}"));
    let o = sph(&["run", s(&path), "-q", "-o", s(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(out.join("history.csv")).expect("history");
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().expect("header").split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name).expect(name);
    let axis = if dim == 1 { "momentum_x" } else { "momentum_y" };
    let cols = [
        col("time"),
        col(axis),
        col("kinetic"),
        col("internal"),
        col("total"),
    ];
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().expect("number")).collect();
            cols.map(|c| v[c])
        })
        .collect()
}

/// The wall's rows of the last bar run in `dim` dimensions: (time, normal force, normal impulse).
fn wall_history(dir: &std::path::Path, dim: usize) -> Vec<[f64; 3]> {
    let text =
        std::fs::read_to_string(dir.join(format!("bar{dim}/rigid_walls.csv"))).expect("walls");
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().expect("header").split(',').collect();
    let col = |name: &str| head.iter().position(|h| *h == name).expect(name);
    let cols = [col("time"), col("normal_force"), col("normal_impulse")];
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.parse().expect("number")).collect();
            cols.map(|c| v[c])
        })
        .collect()
}

/// Asserts that the wall of the bar run in `dim` dimensions (cross-section `area`, `mass`, leaving at
/// `rebound` of the impact speed) took ρ c v₀ A while the bar pressed on it (the mean over the middle of
/// the contact, within `force_tol`) and the impulse the bar's momentum changed by, m v₀ (1 + rebound),
/// which is 2 m v₀ for an elastic bar (within 1 % once it has left).
fn assert_wall_took(
    dir: &std::path::Path,
    dim: usize,
    (area, mass): (f64, f64),
    rebound: f64,
    force_tol: f64,
) {
    let walls = wall_history(dir, dim);
    let c = (2.1e11 * 0.7 / (1.3 * 0.4) / 7850.0f64).sqrt();
    let contact = 2.0 * 0.1 / c;
    let middle: Vec<f64> = walls
        .iter()
        .filter(|r| r[0] > 0.25 * contact && r[0] < 0.75 * contact)
        .map(|r| r[1])
        .collect();
    let force = middle.iter().sum::<f64>() / middle.len() as f64;
    let expected = 7850.0 * c * 10.0 * area;
    let impulse = walls.last().expect("rows")[2];
    println!(
        "{dim}-D wall: force {:.5} of ρcvA, impulse {:.5} of m v0 (1 + rebound), {:.5} of 2 m v0",
        force / expected,
        impulse / (mass * 10.0 * (1.0 + rebound)),
        impulse / (2.0 * mass * 10.0)
    );
    assert!(
        (force / expected - 1.0).abs() < force_tol,
        "{dim}-D: contact force {force}, ρcvA {expected}"
    );
    assert!(
        (impulse / (mass * 10.0 * (1.0 + rebound)) - 1.0).abs() < 1e-6,
        "{dim}-D: the wall took {impulse}, the bar's momentum changed by {}",
        mass * 10.0 * (1.0 + rebound)
    );
}

/// Asserts that the bar of history `rows` and `mass` left the wall at `expected` of the impact speed
/// (within the fraction `speed_tol`), with its total energy kept within `energy_tol` and its internal
/// energy never negative; returns the rebound speed over the impact speed.
fn assert_leaves(
    label: &str,
    (rows, mass): (&[[f64; 5]], f64),
    expected: f64,
    (speed_tol, energy_tol): (f64, f64),
) -> f64 {
    let (first, last) = (rows[0], rows[rows.len() - 1]);
    let lowest = rows.iter().map(|r| r[3]).fold(f64::INFINITY, f64::min) / first[2];
    let (v, energy) = (last[1] / mass / 10.0, last[4] / first[4]);
    println!("{label}: {v:.5} of the impact speed (expected {expected:.5}); energy {energy:.5}");
    assert!(
        (v / expected - 1.0).abs() < speed_tol,
        "{label}: rebound {v} of the impact speed, expected {expected}"
    );
    assert!(
        (energy - 1.0).abs() < energy_tol,
        "{label}: energy {energy} of the initial"
    );
    assert!(
        lowest >= 0.0,
        "{label}: internal energy down to {lowest} of the impact's"
    );
    v
}

#[test]
fn an_elastic_bar_leaves_the_wall_at_its_impact_speed_in_1d() {
    let dir = temp_dir("wall_release_1d");
    // 800 particles: the unloading front's smear leaves 0.7 % of the speed behind, as a finite-element
    // row of 1000 elements does (0.65 %; `sph_reference::uniaxial_fe`)
    let rows = bar_history(&dir, 1, 1.25e-4, 1);
    let rebound = assert_leaves("1-D", (&rows, 7850.0 * 0.1), 1.0, (0.01, 0.005));
    // the contact force's plateau is 1.023 ρcvA and the contact lasts 0.975 × 2L/c: the particles'
    // wave runs 2.3 % fast (the lattice's kernel sums at CSLH 1.2), and the impulse is the same
    assert_wall_took(&dir, 1, (1.0, 7850.0 * 0.1), rebound, 0.03);
    let impulse = wall_history(&dir, 1).last().expect("rows")[2];
    assert!(
        (impulse / (2.0 * 785.0 * 10.0) - 1.0).abs() < 0.01,
        "impulse {impulse}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn an_elastic_bar_leaves_the_wall_in_2d_and_3d_between_symmetry_planes() {
    let dir = temp_dir("wall_release_3d");
    // coarse (1 mm, 100 along): 2.2 % of the speed stays behind in the smeared front, as in 1-D
    for (dim, across) in [(2, 4), (3, 4)] {
        let rows = bar_history(&dir, dim, 1e-3, across);
        let width = 1e-3 * across as f64;
        let mass = 7850.0 * 0.1 * width.powi(dim as i32 - 1);
        let rebound = assert_leaves(&format!("{dim}-D"), (&rows, mass), 1.0, (0.03, 0.01));
        // (0.992 and 0.982 of ρcvA)
        assert_wall_took(&dir, dim, (width.powi(dim as i32 - 1), mass), rebound, 0.03);
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// The rebound speed over the impact speed of the same bar on a row of `elements` finite elements.
fn reference_rebound(elements: usize, end: f64) -> f64 {
    let bar = sph_reference::uniaxial_fe::steel_bar(Some(2.0e8), elements);
    let out = sph_reference::uniaxial_fe::run_uniaxial(&bar, end, 0.5).expect("the reference runs");
    out.mean_velocity / 10.0
}

#[test]
fn a_bar_that_yields_leaves_at_the_finite_element_bar_s_speed() {
    let dir = temp_dir("wall_release_plastic");
    let c = (2.1e11 * 0.7 / (1.3 * 0.4) / 7850.0f64).sqrt();
    let ends = 1.5;
    // the plastic wave is slower: 1.5 × 2L/c, when both have left the wall
    let reference = reference_rebound(800, ends * 2.0 * 0.1 / c);
    // 800 particles in 1-D: 0.8879 against 800 elements' 0.8868 (the rule before: 0.9106, energy +6.7 %)
    let rows = bar_history_of(&dir, (1, 1.25e-4, 1), PLASTIC, ends);
    let v = assert_leaves(
        "1-D plastic",
        (&rows, 7850.0 * 0.1),
        reference,
        (0.01, 0.005),
    );
    assert!(v < 0.95, "a yielding bar left at {v} of the impact speed");
    // 2-D and 3-D between symmetry planes at 1 mm, 4 across: 0.8753 and 0.8747, 1.3 and 1.4 % slow,
    // energy +0.15 and +0.22 % (the rule before, 3-D: 0.9022, internal energy down to −0.3 of the
    // impact's)
    for dim in [2, 3] {
        let rows = bar_history_of(&dir, (dim, 1e-3, 4), PLASTIC, ends);
        let mass = 7850.0 * 0.1 * 4e-3f64.powi(dim as i32 - 1);
        let name = format!("{dim}-D plastic");
        assert_leaves(&name, (&rows, mass), reference, (0.03, 0.01));
    }
    std::fs::remove_dir_all(&dir).ok();
}
