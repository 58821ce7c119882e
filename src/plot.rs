//! `sph plot RUN_DIR|SERIES.pvd|FRAME.vtu`: the particles of a frame coloured by a field as a PNG, or the
//! whole series as an animated GIF (`sph_post::picture` draws them). Written into the run folder unless
//! `-o` says where; an input that is not there, a field the frames lack or an option that makes no sense
//! is exit 2 naming it.

use std::path::{Path, PathBuf};

use anyhow::anyhow;
use sph_post::picture::{default_field, write_picture, PictureSpec, Slice, View};
use sph_post::Frame;
use sph_prepost::case::units;
use sph_prepost::human;

use crate::cli::{PlotArgs, ViewArg};
use crate::failure::{bad_input, CmdResult};

/// The frames of `input` as (time, file), and the folder they are in.
fn series(input: &Path) -> CmdResult<(Vec<(f64, PathBuf)>, PathBuf)> {
    let pvd = if input.is_dir() {
        input.join("particles.pvd")
    } else {
        input.to_path_buf()
    };
    let dir = pvd.parent().map(Path::to_path_buf).unwrap_or_default();
    let is_pvd = pvd.extension().is_some_and(|e| e == "pvd");
    if !pvd.is_file() {
        return Err(bad_input(anyhow!(
            "{}: no such file{}",
            pvd.display(),
            if input.is_dir() {
                " (is the folder a run's output?)"
            } else {
                ""
            }
        )));
    }
    if !is_pvd {
        // one frame: its own time
        let frame = crate::particle_io::read_frame(&pvd)?;
        return Ok((vec![(frame.time, pvd)], dir));
    }
    let entries = sph_post::pvd::read_pvd(&pvd).map_err(|e| bad_input(anyhow!(e)))?;
    if entries.is_empty() {
        return Err(bad_input(anyhow!("{}: lists no frame", pvd.display())));
    }
    Ok((
        entries.into_iter().map(|(t, f)| (t, dir.join(f))).collect(),
        dir,
    ))
}

/// The frames `--time` picks.
fn pick(all: Vec<(f64, PathBuf)>, time: &str) -> CmdResult<Vec<(f64, PathBuf)>> {
    match time {
        "all" => Ok(all),
        "last" => Ok(all.into_iter().last().into_iter().collect()),
        t => {
            let t: f64 = t
                .parse()
                .map_err(|_| bad_input(anyhow!("--time {t}: expected a time, `last` or `all`")))?;
            let nearest = all
                .into_iter()
                .min_by(|a, b| (a.0 - t).abs().total_cmp(&(b.0 - t).abs()));
            Ok(nearest.into_iter().collect())
        }
    }
}

/// `--slice AXIS=VALUE`.
fn slice(text: &str) -> CmdResult<Slice> {
    let bad = || {
        bad_input(anyhow!(
            "--slice {text}: expected AXIS=VALUE with AXIS x, y or z, e.g. z=0.01"
        ))
    };
    let (axis, value) = text.split_once('=').ok_or_else(bad)?;
    let axis = ["x", "y", "z"]
        .iter()
        .position(|a| *a == axis.trim())
        .ok_or_else(bad)?;
    let value: f64 = value.trim().parse().map_err(|_| bad())?;
    Ok(Slice { axis, value })
}

/// `--range MIN,MAX`.
fn range(text: &str) -> CmdResult<(f64, f64)> {
    let bad = || bad_input(anyhow!("--range {text}: expected MIN,MAX with MIN < MAX"));
    let (a, b) = text.split_once(',').ok_or_else(bad)?;
    let (a, b): (f64, f64) = (
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    );
    if !(a < b) {
        return Err(bad());
    }
    Ok((a, b))
}

/// The case a run folder ran (its `resolved_case.json`), if it is there and reads.
fn resolved_case(dir: &Path) -> Option<sph_prepost::case::Case> {
    let text = std::fs::read_to_string(dir.join("resolved_case.json")).ok()?;
    sph_prepost::case::parse_case(&text, dir).ok()
}

/// The run's dimension: its case's, else what the positions span.
fn dimension(case: Option<&sph_prepost::case::Case>, frame: &Frame) -> usize {
    if let Some(c) = case {
        return c.control.dimension();
    }
    let spans = |a: usize| frame.points.iter().any(|p| p[a] != 0.0);
    if spans(2) {
        3
    } else if spans(1) {
        2
    } else {
        1
    }
}

/// Refuses a slice of a run that is not 3-D, or one that cuts none of the particles of `frames`.
fn check_slice(text: &str, s: Slice, dimension: usize, frames: &[Frame]) -> CmdResult {
    if dimension != 3 {
        return Err(bad_input(anyhow!(
            "--slice {text}: the run is {dimension}-D; a slice cuts a 3-D run (a 2-D run is drawn in its plane)"
        )));
    }
    let cuts = frames.iter().any(|f| {
        let spacing = sph_post::picture::spacings(f, 3);
        f.points
            .iter()
            .zip(&spacing)
            .any(|(p, h)| (p[s.axis] - s.value).abs() <= *h)
    });
    if !cuts {
        let axis = ["x", "y", "z"][s.axis];
        let (lo, hi) = frames
            .iter()
            .flat_map(|f| f.points.iter().map(|p| p[s.axis]))
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
                (a.min(x), b.max(x))
            });
        return Err(bad_input(anyhow!(
            "--slice {text}: the plane cuts no particle; they lie between {axis} = {lo} and {hi}"
        )));
    }
    Ok(())
}

/// `sph plot`.
pub fn plot(a: &PlotArgs) -> CmdResult {
    let (all, dir) = series(&a.input)?;
    let picked = pick(all, &a.time)?;
    let animate = a.time == "all";
    if let Some(o) = &a.output {
        let ext = o
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("")
            .to_ascii_lowercase();
        if ext != "png" && ext != "gif" {
            return Err(bad_input(anyhow!(
                "-o {}: expected a .png or .gif file",
                o.display()
            )));
        }
        if animate != (ext == "gif") {
            return Err(bad_input(anyhow!(
                "-o {}: {}",
                o.display(),
                if animate {
                    "--time all draws every frame: an animation needs a .gif"
                } else {
                    "a .gif is an animation of the series: give --time all"
                }
            )));
        }
    }
    let mut frames = Vec::new();
    for (t, file) in &picked {
        if !file.is_file() {
            return Err(bad_input(anyhow!(
                "{}: the series lists it, but it is not there",
                file.display()
            )));
        }
        let mut f = crate::particle_io::read_frame(file)?;
        f.time = *t;
        frames.push(f);
    }
    let last = frames
        .last()
        .ok_or_else(|| bad_input(anyhow!("no frame to draw")))?;
    let field = a
        .field
        .clone()
        .unwrap_or_else(|| default_field(last).to_string());
    if sph_post::picture::scalar_field(last, &field).is_none() {
        let names: Vec<&str> = last.fields.iter().map(|f| f.name.as_str()).collect();
        return Err(bad_input(anyhow!(
            "--field {field}: the frames have no such field; they have {} (and velocity_x…, stress_xx…, von_mises)",
            names.join(", ")
        )));
    }
    let case = resolved_case(&dir);
    let units = case.as_ref().and_then(|c| c.units);
    let dimension = dimension(case.as_ref(), last);
    let title = case
        .as_ref()
        .map_or_else(|| a.input.display().to_string(), |c| c.title.clone());
    let cut = a.slice.as_deref().map(slice).transpose()?;
    if let (Some(text), Some(s)) = (&a.slice, cut) {
        check_slice(text, s, dimension, &frames)?;
    }
    let length = units.map(|u| u.unit(units::LENGTH));
    let spec = PictureSpec {
        label: sph::driver::field_label(&field, units),
        field: field.clone(),
        title,
        x_label: match length {
            Some(l) => format!("x [{l}]"),
            None => "x".into(),
        },
        dimension,
        view: match a.view {
            ViewArg::Xy => View::Xy,
            ViewArg::Xz => View::Xz,
            ViewArg::Yz => View::Yz,
            ViewArg::Iso => View::Iso,
        },
        slice: cut,
        range: a.range.as_deref().map(range).transpose()?,
    };
    let out = a.output.clone().unwrap_or_else(|| {
        dir.join(format!(
            "plot_{field}.{}",
            if animate { "gif" } else { "png" }
        ))
    });
    let time_unit = units.map(|u| u.time_unit());
    let labelled: Vec<(&Frame, String)> = frames
        .iter()
        .map(|f| (f, format!("t = {}", human::time(f.time, time_unit))))
        .collect();
    write_picture(&out, &labelled, &spec, a.delay)
        .map_err(|e| crate::failure::run_failed(anyhow!(e)))?;
    eprintln!(
        "wrote {} ({} frame{})",
        out.display(),
        frames.len(),
        if frames.len() == 1 { "" } else { "s" }
    );
    Ok(())
}
