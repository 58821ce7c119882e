//! Pictures of the particles: each particle a disc of its spacing (m/ρ)^(1/D), coloured by a field on
//! LS-PrePost's fringe scale (blue, cyan, green, yellow, red) with a colour bar, the title and time on the
//! sheet. A 2-D run is drawn in its plane; a 3-D run as a projection along a view axis or the isometric
//! direction (the nearer particles drawn over the farther ones), or as a slice through it; a 1-D run as
//! the field against x. A PNG holds one frame, a GIF all of them at one colour range. Headless: plotters'
//! bitmap backend with the embedded font.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::error::{PostError, Result};
use crate::frame::{FieldValues, Frame};
use crate::plot::{fitted_title, register_font, tick, Curve, Panel, PALETTE};

/// The sheet's size in pixels.
pub const SIZE: (u32, u32) = (1200, 900);

/// Where a 3-D run is looked at from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum View {
    /// Along −z: x to the right, y up.
    Xy,
    /// Along +y: x to the right, z up.
    Xz,
    /// Along −x: y to the right, z up.
    Yz,
    /// From (1, 1, 1), y up.
    Iso,
}

impl View {
    /// The screen's right and up directions and the direction toward the viewer.
    fn axes(self) -> [[f64; 3]; 3] {
        match self {
            View::Xy => [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            View::Xz => [[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]],
            View::Yz => [[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]],
            View::Iso => {
                let s = 1.0 / 3f64.sqrt();
                let d = [s, s, s];
                // right = up × d with up = y, then up' = d × right
                let r = normalise([d[2], 0.0, -d[0]]);
                let u = [
                    d[1] * r[2] - d[2] * r[1],
                    d[2] * r[0] - d[0] * r[2],
                    d[0] * r[1] - d[1] * r[0],
                ];
                [r, u, d]
            }
        }
    }
}

fn normalise(v: [f64; 3]) -> [f64; 3] {
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    [v[0] / n, v[1] / n, v[2] / n]
}

fn dot(a: &[f64; 3], b: &[f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// A cut through a 3-D run: the particles within one spacing of the plane `axis` = `value`, seen along
/// its normal with the ones nearest the plane drawn over the others (so that a lattice whose layers
/// straddle the plane, or a revolved one whose rings do, shows whole).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Slice {
    /// 0, 1 or 2 for x, y, z.
    pub axis: usize,
    /// Where the plane stands.
    pub value: f64,
}

/// What to draw and how.
#[derive(Debug, Clone)]
pub struct PictureSpec {
    /// The field (see [`scalar_field`]).
    pub field: String,
    /// The colour bar's (or the y axis') label: the field and its unit.
    pub label: String,
    /// The sheet's title.
    pub title: String,
    /// The x axis' label of a 1-D run (`x [m]`).
    pub x_label: String,
    /// The run's dimension.
    pub dimension: usize,
    /// The view of a 3-D run.
    pub view: View,
    /// A cut through a 3-D run.
    pub slice: Option<Slice>,
    /// The colour range (default: the field's over every frame drawn).
    pub range: Option<(f64, f64)>,
}

/// LS-PrePost's fringe colours from blue (`t` = 0) through cyan, green and yellow to red (`t` = 1).
pub fn fringe(t: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] = [
        (0.0, 0.0, 1.0),
        (0.0, 1.0, 1.0),
        (0.0, 1.0, 0.0),
        (1.0, 1.0, 0.0),
        (1.0, 0.0, 0.0),
    ];
    let t = if t.is_finite() {
        t.clamp(0.0, 1.0)
    } else {
        0.0
    };
    let x = t * 4.0;
    let k = (x.floor() as usize).min(3);
    let f = x - k as f64;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let c = |p: f64, q: f64| ((p + (q - p) * f) * 255.0).round() as u8;
    RGBColor(c(a.0, b.0), c(a.1, b.1), c(a.2, b.2))
}

/// The scalar a picture shows for `name`: a scalar field itself; a vector's size (`velocity`) or one
/// component (`velocity_x`, `_y`, `_z`); the stress's von Mises value (`stress` or `von_mises`) or one
/// component (`stress_xx`, …, `stress_xz`). None if the frame has no such field.
pub fn scalar_field(frame: &Frame, name: &str) -> Option<Vec<f64>> {
    let von_mises = |s: &[f64]| {
        let (xx, yy, zz, xy, yz, xz) = (s[0], s[1], s[2], s[3], s[4], s[5]);
        (0.5 * ((xx - yy).powi(2) + (yy - zz).powi(2) + (zz - xx).powi(2))
            + 3.0 * (xy * xy + yz * yz + xz * xz))
            .sqrt()
    };
    let (base, component) = match name {
        "von_mises" => ("stress", None),
        _ => match name.rsplit_once('_') {
            Some((b, c)) if frame.field(name).is_none() && frame.field(b).is_some() => (b, Some(c)),
            _ => (name, None),
        },
    };
    let values = frame.field(base)?;
    Some(match values {
        FieldValues::F64 { components, data } => {
            let per = (*components).max(1);
            let rows = data.chunks_exact(per);
            match (per, component) {
                (1, None) => data.clone(),
                (6, None) => rows.map(von_mises).collect(),
                (_, None) => rows
                    .map(|r| r.iter().map(|v| v * v).sum::<f64>().sqrt())
                    .collect(),
                (3, Some(c)) => {
                    let a = ["x", "y", "z"].iter().position(|&x| x == c)?;
                    rows.map(|r| r[a]).collect()
                }
                (6, Some(c)) => {
                    let a = ["xx", "yy", "zz", "xy", "yz", "xz"]
                        .iter()
                        .position(|&x| x == c)?;
                    rows.map(|r| r[a]).collect()
                }
                _ => return None,
            }
        }
        FieldValues::I64(v) => v.iter().map(|&x| x as f64).collect(),
        FieldValues::I32(v) => v.iter().map(|&x| x as f64).collect(),
        FieldValues::U8(v) => v.iter().map(|&x| x as f64).collect(),
    })
}

/// Each particle's spacing (m/ρ)^(1/D), or its smoothing length / 1.2 where the frame lacks mass or
/// density.
pub fn spacings(frame: &Frame, dimension: usize) -> Vec<f64> {
    let d = dimension.clamp(1, 3) as i32;
    let f1 = |name: &str| match frame.field(name) {
        Some(FieldValues::F64 {
            components: 1,
            data,
        }) => Some(data),
        _ => None,
    };
    match (f1("mass"), f1("density"), f1("smoothing_length")) {
        (Some(m), Some(rho), _) => m
            .iter()
            .zip(rho)
            .map(|(m, r)| (m / r).abs().powf(1.0 / f64::from(d)))
            .collect(),
        (_, _, Some(h)) => h.iter().map(|h| h / 1.2).collect(),
        _ => vec![0.0; frame.points.len()],
    }
}

/// One particle as the picture draws it: screen coordinates (world units), depth toward the viewer,
/// radius (world units) and value.
#[derive(Debug, Clone, Copy)]
struct Disc {
    u: f64,
    v: f64,
    depth: f64,
    radius: f64,
    value: f64,
}

/// The discs of `frame` as `spec` sees them, farthest first (a ghost is left out).
fn discs(frame: &Frame, spec: &PictureSpec, values: &[f64]) -> Vec<Disc> {
    let spacing = spacings(frame, spec.dimension);
    let ghost = match frame.field("ghost") {
        Some(FieldValues::U8(g)) => g.clone(),
        _ => Vec::new(),
    };
    let axes = match (spec.dimension, spec.slice) {
        (3, Some(s)) => match s.axis {
            0 => View::Yz,
            1 => View::Xz,
            _ => View::Xy,
        }
        .axes(),
        (3, None) => spec.view.axes(),
        _ => View::Xy.axes(),
    };
    let mut out: Vec<Disc> = (0..frame.points.len())
        .filter(|&i| ghost.get(i) != Some(&1) && values[i].is_finite())
        .filter(|&i| match (spec.dimension, spec.slice) {
            (3, Some(s)) => (frame.points[i][s.axis] - s.value).abs() <= spacing[i],
            _ => true,
        })
        .map(|i| {
            let x = &frame.points[i];
            Disc {
                u: dot(x, &axes[0]),
                v: dot(x, &axes[1]),
                depth: match (spec.dimension, spec.slice) {
                    (3, Some(s)) => -(x[s.axis] - s.value).abs(),
                    _ => dot(x, &axes[2]),
                },
                radius: 0.5 * spacing[i],
                value: values[i],
            }
        })
        .collect();
    out.sort_by(|a, b| a.depth.total_cmp(&b.depth));
    out
}

/// Where the world goes on the sheet: the plot area and the colour bar in pixels, and the world's bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Layout {
    /// The plot area: left, top, right, bottom pixels.
    pub area: (i32, i32, i32, i32),
    /// The colour bar: left, top, right, bottom pixels (its top is the range's top).
    pub bar: (i32, i32, i32, i32),
    /// The world's centre on the screen axes, and pixels per world unit.
    centre: (f64, f64),
    scale: f64,
}

impl Layout {
    /// The layout for screen-axis bounds `(u0, u1, v0, v1)` (equal scales on both axes).
    pub fn fit(bounds: (f64, f64, f64, f64)) -> Self {
        let area = (40, 70, SIZE.0 as i32 - 230, SIZE.1 as i32 - 40);
        let bar = (
            SIZE.0 as i32 - 190,
            110,
            SIZE.0 as i32 - 160,
            SIZE.1 as i32 - 110,
        );
        let (du, dv) = (
            (bounds.1 - bounds.0).max(1e-300),
            (bounds.3 - bounds.2).max(1e-300),
        );
        let w = f64::from(area.2 - area.0);
        let h = f64::from(area.3 - area.1);
        Self {
            area,
            bar,
            centre: (0.5 * (bounds.0 + bounds.1), 0.5 * (bounds.2 + bounds.3)),
            scale: (w / du).min(h / dv),
        }
    }

    /// The pixel of screen point (u, v).
    pub fn pixel(&self, u: f64, v: f64) -> (i32, i32) {
        let cx = 0.5 * f64::from(self.area.0 + self.area.2);
        let cy = 0.5 * f64::from(self.area.1 + self.area.3);
        (
            (cx + (u - self.centre.0) * self.scale).round() as i32,
            (cy - (v - self.centre.1) * self.scale).round() as i32,
        )
    }
}

/// The bounds of `discs` with their radii, for every frame drawn.
fn bounds(all: &[Vec<Disc>]) -> (f64, f64, f64, f64) {
    let mut b = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for d in all.iter().flatten() {
        b = (
            b.0.min(d.u - d.radius),
            b.1.max(d.u + d.radius),
            b.2.min(d.v - d.radius),
            b.3.max(d.v + d.radius),
        );
    }
    if !b.0.is_finite() {
        return (-1.0, 1.0, -1.0, 1.0);
    }
    b
}

/// The colour range: `spec`'s, or that of the values drawn over every frame (a single value gets a range
/// around it).
fn colour_range<'v>(spec: &PictureSpec, values: impl Iterator<Item = &'v f64>) -> (f64, f64) {
    if let Some(r) = spec.range {
        return r;
    }
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values.filter(|v| v.is_finite()) {
        lo = lo.min(*v);
        hi = hi.max(*v);
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    if hi <= lo {
        let pad = if lo == 0.0 { 1.0 } else { 0.01 * lo.abs() };
        return (lo - pad, hi + pad);
    }
    (lo, hi)
}

type Drawn = std::result::Result<(), String>;

/// Draws one frame of discs with the colour bar and the title onto `root`.
fn draw_discs<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    discs: &[Disc],
    layout: &Layout,
    (spec, range, time): (&PictureSpec, (f64, f64), &str),
) -> Drawn {
    root.fill(&WHITE).map_err(|x| x.to_string())?;
    let span = range.1 - range.0;
    for d in discs {
        let (x, y) = layout.pixel(d.u, d.v);
        let r = ((d.radius * layout.scale).round() as i32).max(1);
        let colour = fringe((d.value - range.0) / span);
        root.draw(&Circle::new((x, y), r, colour.filled()))
            .map_err(|x| x.to_string())?;
    }
    let font = |size: u32| ("sans-serif", size).into_font().color(&BLACK);
    let (title, size) = fitted_title(root, &spec.title, SIZE.0);
    root.draw(&Text::new(title, (20, 12), font(size)))
        .map_err(|x| x.to_string())?;
    root.draw(&Text::new(time.to_string(), (20, 42), font(18)))
        .map_err(|x| x.to_string())?;
    // the colour bar: the range's bottom at the bar's bottom, its top at the top
    let (x0, y0, x1, y1) = layout.bar;
    for y in y0..=y1 {
        let t = f64::from(y1 - y) / f64::from(y1 - y0);
        root.draw(&PathElement::new(vec![(x0, y), (x1, y)], fringe(t)))
            .map_err(|x| x.to_string())?;
    }
    root.draw(&Rectangle::new([(x0, y0), (x1, y1)], BLACK))
        .map_err(|x| x.to_string())?;
    for k in 0..=4 {
        let t = f64::from(k) / 4.0;
        let y = y1 - (t * f64::from(y1 - y0)).round() as i32;
        root.draw(&PathElement::new(vec![(x1, y), (x1 + 6, y)], BLACK))
            .map_err(|x| x.to_string())?;
        let label = tick(range.0 + t * span, span);
        root.draw(&Text::new(label, (x1 + 10, y - 8), font(16)))
            .map_err(|x| x.to_string())?;
    }
    root.draw(&Text::new(spec.label.clone(), (x0 - 20, y0 - 40), font(18)))
        .map_err(|x| x.to_string())?;
    Ok(())
}

/// The 1-D picture of one frame: the field against x.
fn curve_panel(frame: &Frame, values: &[f64], spec: &PictureSpec, y: (f64, f64)) -> Panel {
    let mut points: Vec<(f64, f64)> = frame
        .points
        .iter()
        .zip(values)
        .filter(|(_, v)| v.is_finite())
        .map(|(p, v)| (p[0], *v))
        .collect();
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    Panel {
        y_label: spec.label.clone(),
        curves: vec![Curve {
            label: spec.field.clone(),
            color: PALETTE[1],
            points,
        }],
        y_range: Some(y),
    }
}

/// Draws `frames` (each with its time's text) as `spec` says into `path`: a PNG of the first frame, or a
/// GIF of them all with `delay_ms` between frames (`.gif`).
pub fn write_picture(
    path: &Path,
    frames: &[(&Frame, String)],
    spec: &PictureSpec,
    delay_ms: u32,
) -> Result<()> {
    let fail = |m: String| PostError::Format {
        path: path.to_path_buf(),
        message: m,
    };
    register_font().map_err(fail)?;
    let values: Vec<Vec<f64>> = frames
        .iter()
        .map(|(f, _)| {
            scalar_field(f, &spec.field)
                .ok_or_else(|| fail(format!("the frames have no field `{}`", spec.field)))
        })
        .collect::<Result<_>>()?;
    let gif = path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("gif"));
    let tmp =
        crate::atomic::temp_name(path).with_extension(if gif { "tmp.gif" } else { "tmp.png" });
    let shown = if gif {
        frames.len()
    } else {
        frames.len().min(1)
    };
    let all: Vec<Vec<Disc>> = (0..shown)
        .map(|k| discs(frames[k].0, spec, &values[k]))
        .collect();
    let layout = Layout::fit(bounds(&all));
    // the range of what is seen: the curves of a 1-D run, the discs (in the slice) otherwise
    let range = if spec.dimension == 1 {
        colour_range(spec, values[..shown].iter().flatten())
    } else {
        colour_range(spec, all.iter().flatten().map(|d| &d.value))
    };
    let draw = |root: &DrawingArea<BitMapBackend, Shift>, k: usize| -> Drawn {
        let (frame, time) = &frames[k];
        if spec.dimension == 1 {
            root.fill(&WHITE).map_err(|e| e.to_string())?;
            let (title, size) = fitted_title(root, &format!("{}, {time}", spec.title), SIZE.0);
            let root = root
                .titled(&title, ("sans-serif", size))
                .map_err(|e| e.to_string())?;
            let panel = curve_panel(frame, &values[k], spec, range);
            crate::plot::draw_panel(&root, &spec.x_label, &panel)
        } else {
            draw_discs(root, &all[k], &layout, (spec, range, time))
        }
    };
    let result = (|| -> Drawn {
        if frames.is_empty() {
            return Err("no frame to draw".into());
        }
        let backend = if gif {
            BitMapBackend::gif(&tmp, SIZE, delay_ms).map_err(|e| e.to_string())?
        } else {
            BitMapBackend::new(&tmp, SIZE)
        };
        let root = backend.into_drawing_area();
        for k in 0..shown {
            draw(&root, k)?;
            root.present().map_err(|e| e.to_string())?;
        }
        Ok(())
    })();
    if let Err(m) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(fail(m));
    }
    std::fs::rename(&tmp, path).map_err(|e| PostError::io(path, e))
}

/// The field that matters most in `frame`: the plastic strain where a body has yielded, else the von
/// Mises stress where a body carries shear, else the pressure.
pub fn default_field(frame: &Frame) -> &'static str {
    let largest = |name: &str| {
        scalar_field(frame, name).map_or(0.0, |v| v.iter().fold(0.0_f64, |m, x| m.max(x.abs())))
    };
    let pressure = largest("pressure");
    if largest("plastic_strain") > 0.0 {
        "plastic_strain"
    } else if largest("von_mises") > 1e-9 * pressure.max(f64::MIN_POSITIVE) {
        "von_mises"
    } else {
        "pressure"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::frame::Field;

    fn scalar(name: &str, data: Vec<f64>) -> Field {
        Field {
            name: name.into(),
            values: FieldValues::F64 {
                components: 1,
                data,
            },
        }
    }

    /// Particles at `points` of spacing 0.1 in `dimension` D (mass = 0.1^D, density 1) with `pressure`.
    fn frame(points: Vec<[f64; 3]>, pressure: Vec<f64>, dimension: i32) -> Frame {
        let n = points.len();
        Frame {
            time: 0.0,
            step: 0,
            points,
            fields: vec![
                scalar("mass", vec![0.1_f64.powi(dimension); n]),
                scalar("density", vec![1.0; n]),
                scalar("pressure", pressure),
            ],
        }
    }

    fn spec(dimension: usize) -> PictureSpec {
        PictureSpec {
            field: "pressure".into(),
            label: "pressure [Pa]".into(),
            title: "a test".into(),
            x_label: "x [m]".into(),
            dimension,
            view: View::Iso,
            slice: None,
            range: None,
        }
    }

    fn scratch(name: &str) -> std::path::PathBuf {
        let dir = std::env::temp_dir().join(format!("sph-picture-{}-{name}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn read_png(path: &Path) -> image::RgbImage {
        image::open(path).unwrap().to_rgb8()
    }

    fn close(a: [u8; 3], b: RGBColor, tolerance: i32) -> bool {
        let b = [b.0, b.1, b.2];
        (0..3).all(|k| (i32::from(a[k]) - i32::from(b[k])).abs() <= tolerance)
    }

    /// Where particle `i` of `frame` lands on the sheet `spec` draws.
    fn pixel_of(frame: &Frame, spec: &PictureSpec, i: usize) -> (u32, u32) {
        let values = scalar_field(frame, &spec.field).unwrap();
        let all = vec![discs(frame, spec, &values)];
        let layout = Layout::fit(bounds(&all));
        let d = discs(&frame_of(frame, i), spec, &values[i..=i])[0];
        let (x, y) = layout.pixel(d.u, d.v);
        (x as u32, y as u32)
    }

    /// `frame`'s particle `i` alone.
    fn frame_of(frame: &Frame, i: usize) -> Frame {
        let pick = |f: &Field| match &f.values {
            FieldValues::F64 { data, .. } => scalar(&f.name, vec![data[i]]),
            _ => unreachable!(),
        };
        Frame {
            time: frame.time,
            step: frame.step,
            points: vec![frame.points[i]],
            fields: frame.fields.iter().map(pick).collect(),
        }
    }

    #[test]
    fn the_fringe_runs_from_blue_through_green_to_red() {
        assert_eq!(fringe(0.0), RGBColor(0, 0, 255));
        assert_eq!(fringe(0.25), RGBColor(0, 255, 255));
        assert_eq!(fringe(0.5), RGBColor(0, 255, 0));
        assert_eq!(fringe(0.75), RGBColor(255, 255, 0));
        assert_eq!(fringe(1.0), RGBColor(255, 0, 0));
        assert_eq!(fringe(2.0), RGBColor(255, 0, 0));
        assert_eq!(fringe(f64::NAN), RGBColor(0, 0, 255));
    }

    #[test]
    fn each_particle_wears_the_colour_of_its_value_and_the_bar_spans_the_range() {
        // a 2-D 4 × 3 block, pressure 0..11 Pa along the ids
        let points: Vec<[f64; 3]> = (0..12)
            .map(|k| [0.1 * (k % 4) as f64, 0.1 * (k / 4) as f64, 0.0])
            .collect();
        let pressure: Vec<f64> = (0..12).map(f64::from).collect();
        let f = frame(points, pressure, 2);
        let s = spec(2);
        let path = scratch("2d").join("p.png");
        write_picture(&path, &[(&f, "t = 0 s".into())], &s, 0).unwrap();
        let img = read_png(&path);
        assert_eq!(img.dimensions(), SIZE);
        for i in 0..12 {
            let (x, y) = pixel_of(&f, &s, i);
            let got = img.get_pixel(x, y).0;
            let want = fringe(i as f64 / 11.0);
            assert!(
                close(got, want, 1),
                "particle {i} at ({x}, {y}): {got:?}, want {want:?}"
            );
        }
        // the bar: red at its top, blue at its bottom, green half way
        let layout = Layout::fit((0.0, 1.0, 0.0, 1.0));
        let (x0, y0, x1, y1) = layout.bar;
        let xm = ((x0 + x1) / 2) as u32;
        assert!(close(img.get_pixel(xm, (y0 + 1) as u32).0, fringe(1.0), 2));
        assert!(close(img.get_pixel(xm, (y1 - 1) as u32).0, fringe(0.0), 2));
        assert!(close(
            img.get_pixel(xm, ((y0 + y1) / 2) as u32).0,
            fringe(0.5),
            2
        ));
        // between the particles' discs of spacing 0.1 and outside the block: the white sheet
        let (xa, ya) = pixel_of(&f, &s, 0);
        assert_eq!(img.get_pixel(xa, ya + 200).0, [255, 255, 255]);
        std::fs::remove_dir_all(path.parent().unwrap()).unwrap();
    }

    #[test]
    fn a_nearer_particle_hides_a_farther_one_and_a_slice_keeps_only_its_plane() {
        // two particles on the isometric line of sight: the one nearer the viewer at (1, 1, 1) shows
        let f = frame(
            vec![
                [0.0, 0.0, 0.0],
                [0.3, 0.3, 0.3],
                [1.0, 0.0, 0.0],
                [0.0, 0.0, 0.08],
            ],
            vec![0.0, 10.0, 5.0, 10.0],
            3,
        );
        let s = spec(3);
        let dir = scratch("3d");
        write_picture(&dir.join("iso.png"), &[(&f, String::new())], &s, 0).unwrap();
        let img = read_png(&dir.join("iso.png"));
        let (x0, y0) = pixel_of(&f, &s, 0);
        assert_eq!(pixel_of(&f, &s, 1), (x0, y0));
        assert!(close(img.get_pixel(x0, y0).0, fringe(1.0), 1));
        // the slice z = 0 leaves the particle at z = 0.3 out, and the one on the plane shows over the
        // one a little off it, though that is nearer the viewer
        let cut = PictureSpec {
            slice: Some(Slice {
                axis: 2,
                value: 0.0,
            }),
            ..s
        };
        write_picture(&dir.join("cut.png"), &[(&f, String::new())], &cut, 0).unwrap();
        let img = read_png(&dir.join("cut.png"));
        assert_eq!(pixel_of(&f, &cut, 3), pixel_of(&f, &cut, 0));
        for (i, t) in [(0, 0.0), (2, 0.5)] {
            let (x, y) = pixel_of(&f, &cut, i);
            assert!(close(img.get_pixel(x, y).0, fringe(t), 1), "particle {i}");
        }
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn an_animation_has_one_frame_per_time_the_delay_asked_and_one_colour_range() {
        let points: Vec<[f64; 3]> = (0..5).map(|k| [0.1 * k as f64, 0.0, 0.0]).collect();
        let frames: Vec<Frame> = (1..=3)
            .map(|m| {
                let p = (0..5).map(|k| f64::from(k * m)).collect();
                frame(points.clone(), p, 2)
            })
            .collect();
        let shown: Vec<(&Frame, String)> = frames
            .iter()
            .enumerate()
            .map(|(k, f)| (f, format!("t = {k} s")))
            .collect();
        let s = spec(2);
        let dir = scratch("gif");
        let path = dir.join("a.gif");
        write_picture(&path, &shown, &s, 150).unwrap();

        let mut options = gif::DecodeOptions::new();
        options.set_color_output(gif::ColorOutput::RGBA);
        let mut decoder = options
            .read_info(std::fs::File::open(&path).unwrap())
            .unwrap();
        assert_eq!(
            (u32::from(decoder.width()), u32::from(decoder.height())),
            SIZE
        );
        let (x, y) = pixel_of(&frames[0], &s, 4);
        let mut tops = Vec::new();
        while let Some(g) = decoder.read_next_frame().unwrap() {
            assert_eq!(g.delay, 15, "centiseconds");
            let at = 4 * (y as usize * usize::from(g.width) + x as usize);
            tops.push([g.buffer[at], g.buffer[at + 1], g.buffer[at + 2]]);
        }
        assert_eq!(tops.len(), 3);
        // the last particle holds 4, 8 and 12 of the range 0..12: cyan-green, yellow, red (the GIF's
        // palette is quantised, so near)
        for (k, top) in tops.iter().enumerate() {
            let want = fringe(4.0 * (k + 1) as f64 / 12.0);
            assert!(close(*top, want, 24), "frame {k}: {top:?}, want {want:?}");
        }
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn a_missing_field_is_refused_and_leaves_no_file() {
        let f = frame(vec![[0.0; 3]], vec![1.0], 2);
        let dir = scratch("missing");
        let path = dir.join("p.png");
        let s = PictureSpec {
            field: "plastic_strain".into(),
            ..spec(2)
        };
        let e = write_picture(&path, &[(&f, String::new())], &s, 0).unwrap_err();
        assert!(e.to_string().contains("plastic_strain"), "{e}");
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
        std::fs::remove_dir_all(dir).unwrap();
    }

    #[test]
    fn the_default_field_is_plastic_strain_then_von_mises_then_pressure() {
        let mut f = frame(vec![[0.0; 3]; 2], vec![1.0, 2.0], 2);
        assert_eq!(default_field(&f), "pressure");
        f.fields.push(Field {
            name: "stress".into(),
            values: FieldValues::F64 {
                components: 6,
                data: vec![
                    -1.0, -1.0, -1.0, 0.5, 0.0, 0.0, -2.0, -2.0, -2.0, 0.0, 0.0, 0.0,
                ],
            },
        });
        assert_eq!(default_field(&f), "von_mises");
        let vm = scalar_field(&f, "von_mises").unwrap();
        assert!((vm[0] - 3f64.sqrt() * 0.5).abs() < 1e-15 && vm[1] == 0.0);
        f.fields.push(scalar("plastic_strain", vec![0.0, 0.1]));
        assert_eq!(default_field(&f), "plastic_strain");
    }
}
