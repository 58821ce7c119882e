//! Pictures from the command line: every shipped example's run leaves `particles.png`, and `sph plot`
//! draws a run's frame or its whole series (an animated GIF) with the options a user gives, refusing
//! the ones that make no sense with exit 2 and without touching the run's files.

#[path = "common/cli.rs"]
mod cli;
use cli::*;

use std::path::Path;

/// The pixels of a PNG.
fn png(path: &Path) -> image::RgbImage {
    image::open(path)
        .unwrap_or_else(|e| panic!("{}: {e}", path.display()))
        .to_rgb8()
}

/// How many pixels of `img` are strongly coloured (the fringe's hues, not the white sheet, the black
/// text or the grey grid).
fn coloured(img: &image::RgbImage) -> usize {
    img.pixels()
        .filter(|p| {
            let (lo, hi) = (p.0.iter().min().unwrap(), p.0.iter().max().unwrap());
            hi - lo > 150
        })
        .count()
}

/// Runs `case` into `out` to a twentieth of its end time (as `sph info` reports it).
fn short_run(case: &Path, out: &Path) {
    let o = sph(&["info", s(case)]);
    let info = String::from_utf8_lossy(&o.stdout).to_string();
    let end: f64 = info
        .split("to the end time ")
        .nth(1)
        .and_then(|t| t.split_whitespace().next())
        .and_then(|t| t.parse().ok())
        .unwrap_or_else(|| panic!("{}: no end time in\n{info}", case.display()));
    let end = format!("{}", end / 20.0);
    let o = sph(&["run", s(case), "-o", s(out), "--end-time", &end, "--quiet"]);
    assert!(o.status.success(), "{}: {}", case.display(), stderr(&o));
}

#[test]
fn every_shipped_example_leaves_a_picture_of_its_particles() {
    let dir = temp_dir("plot-examples");
    let mut cases: Vec<_> = std::fs::read_dir(root().join("examples"))
        .expect("examples")
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|e| e == "json" || e == "k"))
        // (a .k there may be a mesh a case reads rather than a deck to run)
        .filter(|p| {
            String::from_utf8_lossy(&sph(&["info", s(p)]).stdout).starts_with("deck:")
                || p.extension().is_some_and(|e| e == "json")
        })
        .collect();
    cases.sort();
    assert!(cases.len() >= 7, "{cases:?}");
    for case in &cases {
        let name = case.file_name().unwrap().to_string_lossy().to_string();
        let out = dir.join(&name);
        short_run(case, &out);
        let img = png(&out.join("particles.png"));
        assert_eq!(img.dimensions(), (1200, 900), "{name}");
        // the particles and the colour bar (a 1-D run: its curve, drawn in blue)
        assert!(
            coloured(&img) > 2000,
            "{name}: {} coloured pixels",
            coloured(&img)
        );
        let summary = json(&out.join("summary.json"));
        let outputs: Vec<&str> = summary["outputs"]
            .as_array()
            .expect("outputs")
            .iter()
            .filter_map(|v| v.as_str())
            .collect();
        assert!(outputs.contains(&"particles.png"), "{name}: {outputs:?}");
    }
    std::fs::remove_dir_all(dir).unwrap();
}

/// The dam break of the examples to 0.1 s, with frames every 0.02 s.
fn dam_break(dir: &Path) -> std::path::PathBuf {
    let out = dir.join("dam");
    let o = sph(&[
        "run",
        s(&root().join("examples/dam_break_2d.json")),
        "-o",
        s(&out),
        "--end-time",
        "0.1",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    out
}

#[test]
fn plot_draws_a_frame_or_the_series_into_the_run_folder() {
    let dir = temp_dir("plot-cli");
    let run = dam_break(&dir);
    let frames = std::fs::read_dir(&run)
        .unwrap()
        .flatten()
        .filter(|e| e.file_name().to_string_lossy().ends_with(".vtu"))
        .count();
    assert_eq!(frames, 6, "t = 0, 0.02, …, 0.1");

    // the default: the last frame's pressure (a fluid), beside the run's files
    let o = sph(&["plot", s(&run)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let default = png(&run.join("plot_pressure.png"));
    assert_eq!(default.dimensions(), (1200, 900));
    assert!(coloured(&default) > 20_000);

    // a time picks the nearest frame
    let early = dir.join("early.png");
    let o = sph(&[
        "plot",
        s(&run.join("particles.pvd")),
        "--time",
        "0.019",
        "--field",
        "velocity_y",
        "-o",
        s(&early),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_ne!(png(&early), png(&run.join("plot_pressure.png")));
    // one frame as a .vtu gives the same picture as picking it from the series
    let same = dir.join("same.png");
    let o = sph(&[
        "plot",
        s(&run.join("particles_00001.vtu")),
        "--field",
        "velocity_y",
        "-o",
        s(&same),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (a, b) = (png(&early), png(&same));
    let differing = a.pixels().zip(b.pixels()).filter(|(p, q)| p != q).count();
    // (the title differs: the folder's case against the file's name)
    assert!(differing < 20_000, "{differing} pixels differ");

    // the series as an animation, every frame at the delay asked
    let o = sph(&["plot", s(&run), "--time", "all", "--delay", "500"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let mut options = gif::DecodeOptions::new();
    options.set_color_output(gif::ColorOutput::RGBA);
    let mut decoder = options
        .read_info(std::fs::File::open(run.join("plot_pressure.gif")).unwrap())
        .unwrap();
    let mut count = 0;
    while let Some(f) = decoder.read_next_frame().unwrap() {
        assert_eq!(f.delay, 50, "centiseconds");
        count += 1;
    }
    assert_eq!(count, frames);
    // `sph info` names the pictures
    let info = String::from_utf8_lossy(&sph(&["info", s(&run)]).stdout).to_string();
    for line in [
        "particles.png: the particles at the last frame",
        "plot_pressure.png: a picture `sph plot` drew",
        "plot_pressure.gif: an animation `sph plot --time all` drew",
    ] {
        assert!(info.contains(line), "{line} is not in\n{info}");
    }
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn plot_refuses_what_it_cannot_draw_and_leaves_the_run_alone() {
    let dir = temp_dir("plot-refused");
    let run = dam_break(&dir);
    let before = snapshot(&run);
    let cases: &[(&[&str], &str)] = &[
        (&["--field", "plastic_strain"], "--field plastic_strain"),
        (&["--time", "soon"], "--time soon"),
        (&["--slice", "z=0"], "the run is 2-D"),
        (&["--slice", "w=1"], "AXIS=VALUE"),
        (&["--range", "5,1"], "MIN < MAX"),
        (&["--range", "1"], "MIN,MAX"),
        (&["--time", "all", "-o", "a.png"], "needs a .gif"),
        (&["-o", "a.gif"], "give --time all"),
        (&["-o", "a.jpg"], ".png or .gif"),
    ];
    for (args, says) in cases {
        let mut all = vec!["plot", s(&run)];
        all.extend_from_slice(args);
        let o = sph(&all);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(says), "{args:?}: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
    }
    let o = sph(&["plot", s(&dir.join("nothing"))]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("nothing"), "{}", stderr(&o));
    assert_eq!(
        snapshot(&run),
        before,
        "a refused plot changed the run's files"
    );
    std::fs::remove_dir_all(dir).unwrap();
}

#[test]
fn a_slice_of_a_3d_run_shows_the_plane_and_one_that_misses_is_refused() {
    let dir = temp_dir("plot-slice");
    let out = dir.join("taylor");
    short_run(&root().join("examples/taylor_bar_copper.json"), &out);
    // the bar stands along y from the wall at y = 0: the plane z = 0 holds its axis
    let cut = dir.join("cut.png");
    let o = sph(&[
        "plot",
        s(&out),
        "--slice",
        "z=0",
        "--view",
        "xy",
        "-o",
        s(&cut),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let whole = dir.join("whole.png");
    let o = sph(&["plot", s(&out), "--view", "xy", "-o", s(&whole)]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_ne!(png(&cut), png(&whole));
    assert!(coloured(&png(&cut)) > 2000);
    let o = sph(&["plot", s(&out), "--slice", "z=1"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("cuts no particle"), "{}", stderr(&o));
    std::fs::remove_dir_all(dir).unwrap();
}
