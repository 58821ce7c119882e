//! The histories a run writes besides `history.csv`: `rigid_walls.csv` (the force and impulse each rigid
//! wall takes) and `particles_history.csv` (the particles `output.history_particles` names), end to end
//! through `sph run`, with the physics they must show: the Taylor bar's impulse is its momentum change,
//! still water weighs on its floor, and followed particles are the ones asked for.

#[path = "common/cli.rs"]
mod cli;
use cli::*;

/// The numbers of a CSV file by column name.
struct Csv {
    head: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Csv {
    fn read(path: &std::path::Path) -> Self {
        let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
        let mut lines = text.lines();
        let head = lines
            .next()
            .expect("header")
            .split(',')
            .map(String::from)
            .collect();
        let rows = lines
            .map(|l| {
                // (an empty cell is no value: NaN)
                l.split(',')
                    .map(|x| {
                        if x.is_empty() {
                            f64::NAN
                        } else {
                            x.parse().expect("number")
                        }
                    })
                    .collect()
            })
            .collect();
        Self { head, rows }
    }

    fn col(&self, name: &str) -> usize {
        self.head.iter().position(|h| h == name).expect(name)
    }

    fn column(&self, name: &str) -> Vec<f64> {
        let c = self.col(name);
        self.rows.iter().map(|r| r[c]).collect()
    }
}

/// The copper Taylor bar of the examples at 1.27 mm, to `end` seconds, following three particles.
fn taylor_case(dir: &std::path::Path, end: f64, output: &str) -> std::path::PathBuf {
    let text =
        std::fs::read_to_string(root().join("examples/taylor_bar_copper.json")).expect("example");
    let text = text
        .replace("\"spacing\": 0.000635", "\"spacing\": 0.00127")
        .replace("\"end_time\": 8e-5", &format!("\"end_time\": {end}"))
        .replace(
            "\"output\": { \"interval\": 8e-6 }",
            &format!("\"output\": {output}"),
        );
    assert!(
        text.contains("0.00127") && text.contains(output),
        "the example changed"
    );
    let path = dir.join("taylor.json");
    std::fs::write(&path, text).expect("case");
    path
}

#[test]
fn the_taylor_bar_s_wall_takes_the_bar_s_momentum_change() {
    let dir = temp_dir("histories_taylor");
    let output = r#"{ "interval": 1e-5, "history_particles": [40, 3, 17] }"#;
    let case = taylor_case(&dir, 4e-5, output);
    let out = dir.join("run");
    let o = sph(&["run", s(&case), "-q", "-o", s(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let history = Csv::read(&out.join("history.csv"));
    let walls = Csv::read(&out.join("rigid_walls.csv"));
    // one wall, a row at every history row
    assert_eq!(
        walls.column("wall").iter().filter(|&&w| w != 1.0).count(),
        0
    );
    assert_eq!(walls.rows.len(), history.rows.len());
    assert_eq!(walls.column("step"), history.column("step"));
    // the bar moves along −y onto the wall at y = 0: what the wall took along its normal is what the
    // bar's momentum changed by (the symmetry planes act along x and z only)
    let p = history.column("momentum_y");
    let change = p[p.len() - 1] - p[0];
    let impulse = walls.column("normal_impulse");
    let taken = impulse[impulse.len() - 1];
    println!("momentum change {change:e}, wall impulse {taken:e}");
    assert!(
        (taken / change - 1.0).abs() < 1e-9,
        "the wall took {taken}, the bar's momentum changed by {change}"
    );
    // the impulse grows while the bar presses on the wall
    let normal = walls.column("normal_force");
    assert!(
        normal.iter().skip(1).all(|&f| f >= 0.0),
        "the wall pulled the bar"
    );
    assert!(impulse.windows(2).all(|w| w[1] >= w[0]));
    for name in ["rigid_walls.png", "history.png"] {
        let png = std::fs::read(out.join(name)).expect(name);
        assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n", "{name}");
    }
    // the followed particles, as asked, at every history time
    let followed = Csv::read(&out.join("particles_history.csv"));
    let ids = followed.column("id");
    assert_eq!(ids.len(), 3 * history.rows.len());
    for (k, chunk) in ids.chunks(3).enumerate() {
        assert_eq!(chunk, [40.0, 3.0, 17.0], "row group {k}");
    }
    // a copper particle's state: its density near copper's, its temperature from 294 K up
    let rho = followed.column("density");
    assert!(
        rho.iter().all(|&r| (r / 8960.0 - 1.0).abs() < 0.1),
        "{rho:?}"
    );
    assert!(followed.column("temperature").iter().all(|&t| t >= 294.0));
    // `sph info` says what each file holds
    let o = sph(&["info", s(&out)]);
    let info = String::from_utf8_lossy(&o.stdout).to_string();
    let rows = history.rows.len();
    for line in [
        format!("rigid_walls.csv: {rows} rows: the force each rigid wall takes"),
        format!(
            "particles_history.csv: {} rows: the state of particles 40, 3, 17",
            3 * rows
        ),
        "rigid_walls.png: each wall's force and impulse".to_string(),
    ] {
        assert!(info.contains(&line), "{line} is not in\n{info}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_restarted_run_continues_the_wall_s_books() {
    let dir = temp_dir("histories_restart");
    let output = r#"{ "interval": 1e-5, "checkpoint_steps": 100, "history_particles": [5] }"#;
    let case = taylor_case(&dir, 3e-5, output);
    let whole = dir.join("whole");
    let o = sph(&["run", s(&case), "-q", "-o", s(&whole)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut checkpoints: Vec<String> = std::fs::read_dir(&whole)
        .expect("dir")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().to_string())
        .filter(|n| n.ends_with(".sphstate"))
        .collect();
    checkpoints.sort();
    let restarted = dir.join("restarted");
    let o = sph(&[
        "run",
        "--restart",
        s(&whole.join(&checkpoints[0])),
        "-q",
        "-o",
        s(&restarted),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    // the restart's own series starts at the checkpoint and ends on the whole run's last rows, bit for bit
    for name in ["rigid_walls.csv", "particles_history.csv"] {
        let (a, b) = (
            std::fs::read_to_string(whole.join(name)).expect(name),
            std::fs::read_to_string(restarted.join(name)).expect(name),
        );
        assert_eq!(a.lines().last(), b.lines().last(), "{name}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn still_water_weighs_on_its_floor() {
    let dir = temp_dir("histories_still_water");
    let text = std::fs::read_to_string(root().join("examples/still_water.json")).expect("example");
    // the floor a rigid wall, coarser, to 1 s (gravity is in from 0.5 s)
    let text = text
        .replace(
            r#"{ "symmetry_plane": { "tail": [0.0, 0.0], "head": [0.0, 1.0] } }"#,
            r#"{ "rigid_wall": { "tail": [0.0, 0.0], "head": [0.0, 1.0] } }"#,
        )
        .replace("\"spacing\": 0.0125", "\"spacing\": 0.025")
        .replace("\"end_time\": 1.5", "\"end_time\": 1.0")
        .replace(
            "\"output\": { \"interval\": 0.1 }",
            r#""output": { "interval": 0.1, "probes": [
                { "name": "deep", "point": [0.5, 0.1] },
                { "name": "middle", "point": [0.5, 0.2], "fields": ["pressure"] },
                { "name": "shallow", "point": [0.5, 0.3], "fields": ["pressure"] },
                { "name": "air", "point": [0.5, 0.8] },
                { "name": "gauge", "line": { "from": [0.3, 0.0], "to": [0.3, 1.0] } } ] }"#,
        );
    assert!(
        text.contains("rigid_wall") && text.contains("gauge"),
        "the example changed"
    );
    let case = dir.join("water.json");
    std::fs::write(&case, text).expect("case");
    let out = dir.join("run");
    let o = sph(&["run", s(&case), "-q", "-o", s(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let walls = Csv::read(&out.join("rigid_walls.csv"));
    let (t, f) = (walls.column("time"), walls.column("normal_force"));
    let late: Vec<f64> = t
        .iter()
        .zip(&f)
        .filter(|(t, _)| **t > 0.7)
        .map(|(_, f)| *f)
        .collect();
    let mean = late.iter().sum::<f64>() / late.len() as f64;
    // the weight of a 1 m wide, 0.5 m deep column, per metre of depth
    let weight = 1000.0 * 9.81 * 0.5 * 1.0;
    println!("floor force {mean:.1} N/m, weight {weight:.1} N/m");
    assert!(
        (mean / weight - 1.0).abs() < 0.02,
        "the floor carries {mean}, the water weighs {weight}"
    );
    // the probes: hydrostatic pressure at three depths, nothing in the air, the surface at 0.5 m
    let probes = Csv::read(&out.join("probes.csv"));
    let late = |name: &str| {
        let (t, v) = (probes.column("time"), probes.column(name));
        let v: Vec<f64> = t
            .iter()
            .zip(&v)
            .filter(|(t, _)| **t > 0.7)
            .map(|(_, v)| *v)
            .collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    // (the column stands 0.5 % lower than 0.5 m, compressed by its weight at c0 = 22 m/s: about −24 Pa
    // at every depth, 1.2 % of the shallowest probe's)
    for (name, y) in [("deep", 0.1), ("middle", 0.2), ("shallow", 0.3)] {
        let p = late(&format!("{name}:pressure"));
        let exact = 1000.0 * 9.81 * (0.5 - y);
        println!("{name}: {p:.1} Pa, rho0 g (H - y) = {exact:.1} Pa");
        assert!(
            (p / exact - 1.0).abs() < 0.02,
            "{name}: {p} Pa, hydrostatic {exact}"
        );
    }
    assert!(
        probes.column("air:density").iter().all(|v| v.is_nan()),
        "a probe in the air read a value"
    );
    let text = std::fs::read_to_string(out.join("probes.csv")).expect("probes");
    let first = text.lines().nth(1).expect("a row");
    assert!(
        first.contains(",,,,,,"),
        "no particles is an empty cell: {first}"
    );
    let height = late("gauge:height");
    println!("gauge: surface at {height:.4} m");
    assert!(
        (height - 0.5).abs() < 0.025,
        "the gauge reads {height}, the water stands 0.5 deep"
    );
    // measured from the surface the gauge finds, the pressure is hydrostatic to 0.2 %
    for (name, y) in [("deep", 0.1), ("middle", 0.2), ("shallow", 0.3)] {
        let p = late(&format!("{name}:pressure"));
        let exact = 1000.0 * 9.81 * (height - y);
        assert!(
            (p / exact - 1.0).abs() < 0.005,
            "{name}: {p} Pa, below the gauge's surface {exact}"
        );
    }
    assert_eq!(
        probes.head[2..6],
        [
            "deep:pressure",
            "deep:density",
            "deep:velocity_x",
            "deep:velocity_y"
        ]
    );
    let png = std::fs::read(out.join("probes.png")).expect("probes.png");
    assert_eq!(&png[..8], b"\x89PNG\r\n\x1a\n");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_followed_particle_that_does_not_exist_is_named() {
    let dir = temp_dir("histories_bad_id");
    let case = taylor_case(
        &dir,
        1e-6,
        r#"{ "interval": 1e-6, "history_particles": [1, 999999] }"#,
    );
    let out = dir.join("run");
    let o = sph(&["run", s(&case), "-q", "-o", s(&out)]);
    assert_eq!(o.status.code(), Some(2), "{}", stderr(&o));
    let e = stderr(&o);
    assert!(
        e.contains("output.history_particles[1]") && e.contains("no particle has id 999999"),
        "{e}"
    );
    assert!(!out.exists(), "nothing is written for a bad case");
    std::fs::remove_dir_all(&dir).ok();
}
